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
    a = read_data(path)
    if a.dtype != np.float32:
        a = a.astype(np.float32) / float(np.iinfo(a.dtype).max)
    if a.shape[2] == 1:
        a = np.concatenate([a, a, a, np.ones_like(a)], axis=2)
    elif a.shape[2] == 2:
        a = np.concatenate([a[..., :1]] * 3 + [a[..., 1:]], axis=2)
    elif a.shape[2] == 3:
        a = np.concatenate([a, np.ones_like(a[..., :1])], axis=2)
    return a


def read_data(path: Path) -> np.ndarray:
    """An image file's texels at their own precision, (H, W, C), bottom row first.

    8-bit images come as uint8 RGBA; 16-bit greyscale PNGs (``I;16``: Pillow would clip them to
    8 bits if converted) as uint16 with one channel; 32-bit float TIFFs (``F``) as float32 with
    one channel; ``.npy`` files as stored ((H, W) or (H, W, C), uint8/uint16/float16/float32),
    rows taken as bottom first, as a texture stores them.
    """
    path = Path(path)
    if path.suffix.lower() == ".npy":
        try:
            a = np.load(path, allow_pickle=False)
        except (OSError, ValueError) as e:
            raise UserError(f"texture {path} could not be read as a .npy array: {e}.") from None
        if a.ndim == 2:
            a = a[..., None]
        if a.ndim != 3 or not 1 <= a.shape[2] <= 4 or a.dtype not in (
                np.uint8, np.uint16, np.float16, np.float32):
            raise UserError(f"texture {path}: a .npy texture is (H, W) or (H, W, 1..4) of uint8, "
                            f"uint16, float16 or float32; this one is {a.shape} {a.dtype}.")
        return np.ascontiguousarray(a)
    from PIL import Image

    try:
        with Image.open(path) as im:
            if im.mode in ("I;16", "I;16B", "I;16L", "I;16N"):
                a = np.asarray(im, dtype=np.uint16)[..., None]
            elif im.mode == "I":  # 16-bit PNGs sometimes open as 32-bit int
                a = np.clip(np.asarray(im, dtype=np.int64), 0, 65535).astype(np.uint16)[..., None]
            elif im.mode == "F":
                a = np.asarray(im, dtype=np.float32)[..., None]
            else:
                a = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    except (OSError, ValueError) as e:
        raise UserError(f"texture {path} could not be read as an image: {e}.") from None
    return np.ascontiguousarray(a[::-1])


def load_texture(ctx: Any, name: str, search: list[Path]) -> Any:
    """Upload a texture file at its own precision, with mipmaps and repeat wrapping.

    A one-channel texture (16-bit or float height maps) reads as grey: ``.rgb`` all the value.
    """
    from shaderplay.resources import Sampler, upload_texture

    path = resolve_texture(name, search)
    a = read_data(path)
    # no anisotropic filtering: on llvmpipe it multiplies the cost of a gloss frame by ~5
    tex = upload_texture(ctx, a, "2d", Sampler(mipmaps=True), what=f"texture {path}")
    if a.shape[2] == 1:
        tex.swizzle = "RRR1"
    return tex
