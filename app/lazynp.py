"""numpy, imported on first use: ``from shaderplay.lazynp import np``.

``import numpy`` is the largest single cost of a short process on the project's 2-core machines
(``benchmarks/bench_startup.py`` prints it: 0.133 s alone, of a warm ``shaderplay render brick``
that takes 0.339 s without it, on 2026-12-22), and a render of a mesh read back from the mesh
cache needs no numpy at all: its buffers go to the GPU as bytes, its matrices are plain floats,
its PNG is encoded from the read-back bytes.
Modules on that path bind ``np`` to :data:`np`, a stand-in that imports numpy the first time
any of its attributes is read; then every module's ``np`` that is still the stand-in is bound
to numpy itself, so later uses cost nothing extra. ``benchmarks/bench_startup.py`` measures the
process; ``tests/test_startup.py`` checks that such a render leaves numpy unimported.
"""

from __future__ import annotations

import sys
from typing import Any


def rebind(name: str, stand_in: Any, real: Any) -> None:
    """Every loaded module's global ``name`` that is ``stand_in`` becomes ``real`` (a lazy
    stand-in's first use: later uses go straight to the real object)."""
    for mod in list(sys.modules.values()):
        d = getattr(mod, "__dict__", None)
        if type(d) is dict and d.get(name) is stand_in:
            d[name] = real


class _LazyNumpy:
    """Stands in for the numpy module until one of its attributes is read."""

    __slots__ = ()

    def __getattr__(self, name: str) -> Any:
        import numpy

        rebind("np", self, numpy)
        return getattr(numpy, name)

    def __repr__(self) -> str:
        return "<numpy, imported on first use>"


np: Any = _LazyNumpy()
