"""Where the project's data lives, in a checkout and in an installed package alike.

In a checkout (and an editable install) the built-in effects and assets are the folders beside
``app/``; a wheel installs them inside the ``shaderplay`` package as ``_effects`` and
``_assets``, so an installed shaderplay claims no top-level import name but its own.
"""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def _data_dir(name: str) -> Path:
    inside = PACKAGE_DIR / f"_{name}"
    return inside if inside.is_dir() else PACKAGE_DIR.parent / name


GLSL_DIR = PACKAGE_DIR / "glsl"
EFFECTS_DIR = _data_dir("effects")
ASSETS_DIR = _data_dir("assets")
