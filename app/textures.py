"""Data textures (gloss, height, noise maps): loaded with pillow as *linear* data, upright.

Image row 0 is the top of the picture; OpenGL's t = 0 is the bottom, so rows are flipped once
here and a mesh's UV (0, 0) samples the picture's bottom-left corner, as every DCC tool expects.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from shaderplay.errors import UserError
from shaderplay.paths import ASSETS_DIR


def resolve_texture(name: str, search: list[Path]) -> Path:
    for base in [*search, ASSETS_DIR / "textures", ASSETS_DIR]:
        p = Path(base) / name
        if p.is_file():
            return p
    p = Path(name).expanduser()
    if p.is_file():
        return p
    raise UserError(f"texture '{name}' not found in " +
                    ", ".join(str(b) for b in [*search, ASSETS_DIR / 'textures']) + ".")


def read_image(path: Path) -> np.ndarray:
    """Pixels as float32 (H, W, 4) in [0, 1], bottom row first, values untouched (linear)."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            im = im.convert("RGBA")
            a = np.asarray(im, dtype=np.float32) / 255.0
    except (OSError, ValueError) as e:
        raise UserError(f"texture {path} could not be read as an image: {e}.") from None
    return np.ascontiguousarray(a[::-1])


def load_texture(ctx: Any, name: str, search: list[Path]) -> Any:
    """Upload a texture with mipmaps and repeat wrapping."""
    import moderngl

    a = read_image(resolve_texture(name, search))
    h, w = a.shape[:2]
    tex = ctx.texture((w, h), 4, (a * 255.0 + 0.5).astype(np.uint8).tobytes())
    tex.build_mipmaps()
    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    # no anisotropic filtering: on llvmpipe it multiplies the cost of a gloss frame by ~5
    return tex
