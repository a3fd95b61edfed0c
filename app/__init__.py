"""shaderplay — an interactive shader playground; this package is also the plugin API.

A plugin imports everything it needs from here::

    from shaderplay import Effect, Program, Target, Sampler, Float, Int, Bool, Enum, Color, Vec, Texture

``docs/plugins.md`` is the plugin author's guide. The names resolve lazily, so importing
``shaderplay`` (the CLI does on every start) costs nothing until a plugin uses them.
"""

from __future__ import annotations

import time as _time
from typing import TYPE_CHECKING, Any

#: when this process imported shaderplay (shaderplay.texcache trusts the package's sources on
#: disk only if none changed since)
IMPORTED_AT = _time.time()

__all__ = ["Effect", "Program", "Target", "Bake", "Sampler", "DrawState", "Frame", "MeshData",
           "Param", "Float", "Int", "Bool", "Enum", "Color", "Vec", "Texture",
           "UserError", "EffectError"]

_WHERE = {
    "Effect": "effect", "Program": "effect", "Target": "effect", "Bake": "effect",
    "Sampler": "resources", "DrawState": "drawstate", "Frame": "renderer",
    "MeshData": "attributes",
    "Param": "params", "Float": "params", "Int": "params", "Bool": "params", "Enum": "params",
    "Color": "params", "Vec": "params", "Texture": "params",
    "UserError": "errors", "EffectError": "errors",
}

if TYPE_CHECKING:  # pragma: no cover
    from shaderplay.attributes import MeshData
    from shaderplay.drawstate import DrawState
    from shaderplay.effect import Bake, Effect, Program, Target
    from shaderplay.errors import EffectError, UserError
    from shaderplay.params import Bool, Color, Enum, Float, Int, Param, Texture, Vec
    from shaderplay.renderer import Frame
    from shaderplay.resources import Sampler


def __getattr__(name: str) -> Any:
    mod = _WHERE.get(name)
    if mod is None:
        raise AttributeError(f"module 'shaderplay' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f"shaderplay.{mod}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
