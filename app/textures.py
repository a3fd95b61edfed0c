"""Data textures (gloss, height, noise maps): loaded with pillow as *linear* data, upright.

A decoded image file is kept in the texture cache (``texcache``'s folder, under its limit
``SHADERPLAY_TEXTURE_CACHE_MB``), keyed by the file's bytes: the next process that draws it reads
the texels back with numpy instead of importing Pillow and decoding again (~60 ms of a gloss
render's 0.6 s).

Image row 0 is the top of the picture; OpenGL's t = 0 is the bottom, so rows are flipped once
here and a mesh's UV (0, 0) samples the picture's bottom-left corner, as every DCC tool expects.
"""

from __future__ import annotations

import hashlib
import struct
from pathlib import Path
from typing import Any

from shaderplay.errors import UserError
from shaderplay.lazynp import np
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
    data = _read_bytes(path)
    entry = _cache_entry(path, data)
    if entry is not None:
        a = _cached(entry)
        if a is not None:
            return a
    a = _decode(path, data)
    if entry is not None:
        from shaderplay import texcache

        texcache.save(entry, a)
    return a


def _read_bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError as e:
        raise UserError(f"texture {path} could not be read as an image: {e}.") from None


def _cache_entry(path: Path, data: bytes) -> Path | None:
    """Where the decoded texels of an image file holding ``data`` are cached (None: the texture
    cache is off). Keyed by the file's bytes, the sources of this module, of the mip chain
    (resources.py) and of the upload (glraw.py), and the installed Pillow and numpy, so an
    edited image, decoder, filter or library never reads an old entry (nor its ``.mips``)."""
    from shaderplay import diskcache, texcache

    if texcache.limit_bytes() == 0:
        return None
    global _decoder_digest
    if _decoder_digest is None:
        h = hashlib.blake2b(f"image format {IMAGE_FORMAT}\n".encode(), digest_size=16)
        here = Path(__file__).resolve().parent
        for name in ("textures.py", "resources.py", "glraw.py"):  # decoder, mip chain, upload
            h.update((here / name).read_bytes())
        h.update(diskcache.library("PIL", "pillow").encode())
        h.update(diskcache.library("numpy", "numpy").encode())  # without importing it
        _decoder_digest = h.hexdigest()
    h = hashlib.blake2b(_decoder_digest.encode(), digest_size=20)
    h.update(path.suffix.lower().encode() + b"\0")
    h.update(data)
    return texcache.cache_dir() / f"image.{h.hexdigest()}.npy"


def _cached(entry: Path) -> np.ndarray | None:
    from shaderplay import texcache

    a = texcache.load(entry)
    if a is None or a.ndim != 3 or not 1 <= a.shape[2] <= 4 or a.dtype not in (
            np.uint8, np.uint16, np.float32) or a.shape[0] * a.shape[1] > MAX_TEXELS:
        return None  # not what _decode makes: decoded again
    return a


#: layout of the decoded-image entries (bump when _decode's output changes)
IMAGE_FORMAT = 1
_decoder_digest: str | None = None


def _decode(path: Path, data: bytes) -> np.ndarray:
    """An image file's bytes decoded with Pillow (see :func:`read_data`)."""
    import io
    import warnings

    from PIL import Image

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            im = Image.open(io.BytesIO(data))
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
    An image file's texels and mip levels are kept in the texture cache as the GPU takes them
    (:func:`_uploaded`): a later process uploads those bytes without numpy or Pillow.
    """
    from shaderplay.resources import Sampler, mip_chain, upload_texture

    path = resolve_texture(name, search)
    entry = None
    if path.suffix.lower() != ".npy":
        entry = _cache_entry(path, _read_bytes(path))
        tex = _uploaded(ctx, path, entry) if entry is not None else None
        if tex is not None:
            return tex
    a = read_data(path)
    check_gl_size(ctx, path, a.shape[1], a.shape[0])
    levels = mip_chain(a, "2d")
    # no anisotropic filtering: on llvmpipe it multiplies the cost of a gloss frame by ~5
    tex = upload_texture(ctx, a, "2d", Sampler(mipmaps=True), what=f"texture {path}",
                         levels=levels)
    if a.shape[2] == 1:
        tex.swizzle = "RRR1"
    if entry is not None:
        _save_uploaded(_mips_entry(entry), a, levels)
    return tex


#: an uploaded image's entry (diskcache.pack_entry): a header (magic, width, height,
#: components, moderngl dtype), the digest, the levels (0, 1, ... down to 1x1, each as
#: glTexImage2D takes it)
_MIPS_MAGIC = b"SPMIPS1\0"
_MIPS_HEAD = struct.Struct("<8sIII4s")
_TEXEL_BYTES = {"f1": 1, "nu2": 2, "f4": 4}
_GL_TYPE = {"f1": "uint8", "nu2": "uint16", "f4": "float32"}


def _mips_entry(entry: Path) -> Path:
    return entry.with_suffix(".mips")


def _level_sizes(w: int, h: int) -> list[tuple[int, int]]:
    out = [(w, h)]
    while out[-1] != (1, 1):
        out.append((max(1, out[-1][0] // 2), max(1, out[-1][1] // 2)))
    return out


def _save_uploaded(path: Path, a: np.ndarray, levels: list[np.ndarray]) -> None:
    from shaderplay import diskcache, texcache

    dt = {"uint8": "f1", "uint16": "nu2", "float32": "f4"}.get(a.dtype.name)
    if dt is None or len(levels) + 1 != len(_level_sizes(a.shape[1], a.shape[0])):
        return
    body = b"".join(np.ascontiguousarray(x).tobytes() for x in (a, *levels))
    if len(body) > texcache.limit_bytes():
        return
    head = _MIPS_HEAD.pack(_MIPS_MAGIC, a.shape[1], a.shape[0], a.shape[2], dt.encode())
    entry = diskcache.pack_entry(head, body)
    if diskcache.write_atomic(path, lambda f: f.write(entry)) is None:
        texcache.prune()


def _uploaded(ctx: Any, path: Path, entry: Path) -> Any:
    """The texture from its uploaded entry (level 0 and every mip level as bytes), or None
    (missing, unreadable or inconsistent: decoded and uploaded again)."""
    from shaderplay import diskcache
    from shaderplay.glraw import GLRawError, Level2D, upload_mip_levels
    from shaderplay.resources import Sampler

    mips = _mips_entry(entry)
    got = diskcache.read_entry(mips, _MIPS_MAGIC, _MIPS_HEAD)
    if got is None:
        return None
    (_, w, h, comps, dt), body = got
    dt = dt.rstrip(b"\0").decode("ascii", "replace")
    if dt not in _TEXEL_BYTES or not 1 <= comps <= 4 or not 0 < w * h <= MAX_TEXELS:
        return None
    sizes = _level_sizes(w, h)
    parts = diskcache.split(body, [lw * lh * comps * _TEXEL_BYTES[dt] for lw, lh in sizes])
    if parts is None:
        return None
    check_gl_size(ctx, path, w, h)
    tex = ctx.texture((w, h), comps, parts[0], dtype=dt)
    levels = [Level2D(lw, lh, comps, _GL_TYPE[dt], b) for (lw, lh), b in zip(sizes[1:], parts[1:],
                                                                          strict=True)]
    try:
        upload_mip_levels(tex, levels)
        built = True
    except (GLRawError, OSError, AttributeError):
        built = False
    Sampler(mipmaps=True).apply(tex, axes=2, mipmaps_built=built)
    if comps == 1:
        tex.swizzle = "RRR1"
    diskcache.touch(mips)
    return tex
