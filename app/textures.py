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

    8-bit images come as uint8 RGBA, greyscale ones (``L``, ``1``) as uint8 with one channel (a
    quarter of the bytes to convert, filter into mip levels and upload); 16-bit greyscale PNGs (``I;16``: Pillow would clip them to
    8 bits if converted) as uint16 with one channel; 32-bit float TIFFs (``F``) as float32 with
    one channel; ``.npy`` files as stored ((H, W) or (H, W, C), uint8/uint16/float16/float32),
    rows taken as bottom first, as a texture stores them.
    """
    path = Path(path)
    if path.suffix.lower() == ".npy":
        try:
            with open(path, "rb") as f:  # the header first: a shape that claims too much is
                version = np.lib.format.read_magic(f)          # refused before any allocation
                shape = (np.lib.format.read_array_header_1_0(f) if version == (1, 0) else
                         np.lib.format.read_array_header_2_0(f))[0]
            check_texel_count(path, shape[1] if len(shape) > 1 else 1, shape[0] if shape else 1,
                              int(np.prod(shape[2:])) if len(shape) > 2 else 1)
            a = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError, MemoryError) as e:
            raise UserError(f"texture {path} could not be read as a .npy array: {e}.") from None
        if a.ndim == 2:
            a = a[..., None]
        if a.ndim != 3 or not 1 <= a.shape[2] <= 4 or a.dtype not in (
                np.uint8, np.uint16, np.float16, np.float32):
            raise UserError(f"texture {path}: a .npy texture is (H, W) or (H, W, 1..4) of uint8, "
                            f"uint16, float16 or float32; this one is {a.shape} {a.dtype}.")
        return np.ascontiguousarray(a)
    import warnings

    from PIL import Image

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            im = Image.open(path)
    except (Image.DecompressionBombError, Image.DecompressionBombWarning) as e:
        raise UserError(f"texture {path}: {e} Image files over {MAX_TEXELS / 1e6:.0f} million "
                        "texels (8192x8192) are refused.") from None
    except (OSError, ValueError, SyntaxError) as e:
        raise UserError(f"texture {path} could not be read as an image: {e}.") from None
    try:
        with im:
            check_texel_count(path, *im.size)
            if im.mode in ("I;16", "I;16B", "I;16L", "I;16N"):
                a = np.asarray(im, dtype=np.uint16)[..., None]
            elif im.mode == "I":  # 16-bit PNGs sometimes open as 32-bit int
                a = np.clip(np.asarray(im, dtype=np.int64), 0, 65535).astype(np.uint16)[..., None]
            elif im.mode == "F":
                a = np.asarray(im, dtype=np.float32)[..., None]
            elif im.mode in ("L", "1"):
                a = np.asarray(im.convert("L"), dtype=np.uint8)[..., None]
            else:
                a = np.asarray(im.convert("RGBA"), dtype=np.uint8)
    except (OSError, ValueError, SyntaxError, MemoryError) as e:
        raise UserError(f"texture {path} could not be read as an image: {e}.") from None
    return np.ascontiguousarray(a[::-1])


#: the most texels an image file may hold (2^26: 8192 x 8192); checked from the header, before
#: a byte of pixel data is decoded
MAX_TEXELS = 1 << 26


def check_texel_count(path: Path, w: int, h: int, layers: int = 1) -> None:
    if w * h * layers > MAX_TEXELS:
        raise UserError(f"texture {path} is {w}x{h}{f'x{layers}' if layers > 1 else ''} "
                        f"({w * h * layers / 1e6:.0f} million texels); image files over "
                        f"{MAX_TEXELS / 1e6:.0f} million texels (8192x8192) are refused.")


def check_gl_size(ctx: Any, path: Path, w: int, h: int) -> None:
    """A texture wider or taller than the driver takes would silently render black."""
    limit = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 0) or 0)
    if limit and max(w, h) > limit:
        raise UserError(f"texture {path} is {w}x{h}; this OpenGL driver takes textures of at "
                        f"most {limit}x{limit} (GL_MAX_TEXTURE_SIZE).")


def load_texture(ctx: Any, name: str, search: list[Path]) -> Any:
    """Upload a texture file at its own precision, with mipmaps and repeat wrapping.

    A one-channel texture (16-bit or float height maps) reads as grey: ``.rgb`` all the value.
    """
    from shaderplay.resources import Sampler, upload_texture

    path = resolve_texture(name, search)
    a = read_data(path)
    check_gl_size(ctx, path, a.shape[1], a.shape[0])
    # no anisotropic filtering: on llvmpipe it multiplies the cost of a gloss frame by ~5
    tex = upload_texture(ctx, a, "2d", Sampler(mipmaps=True), what=f"texture {path}")
    if a.shape[2] == 1:
        tex.swizzle = "RRR1"
    return tex
