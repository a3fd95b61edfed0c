"""A PNG encoder for renders: 8-bit RGB / RGBA / grey arrays with text metadata, in one
``zlib`` call.

Every render is saved through here (``render``, ``watch``, captures, sweeps and galleries): a
one-PNG ``shaderplay render`` then never imports Pillow (~45 ms of a 0.5 s process: ``PIL.Image``,
its PNG and GIF plugins and ``logging``), and the encode itself is ~3x faster than Pillow's at
its fastest level (rows unfiltered, zlib level 1: speed over size, as before; about the same
size as Pillow's at that level). Reading images (textures, ``render --from``) still uses Pillow.

Text chunks are written the way Pillow's ``PngInfo.add_text`` writes them: ``tEXt`` when key
and value are Latin-1, else an uncompressed ``iTXt`` (UTF-8), so Pillow and every other reader
see the same ``im.text``.
"""

from __future__ import annotations

import struct
import zlib
from typing import Any

SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOUR_TYPE = {1: 0, 2: 4, 3: 2, 4: 6}  # channels -> PNG colour type (grey, grey+A, RGB, RGBA)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + \
        struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)) & 0xFFFFFFFF)


def text_chunk(key: str, value: str) -> bytes:
    """One ``tEXt`` chunk, or ``iTXt`` when the value is not Latin-1 (ValueError for a key
    PNG does not allow: 1-79 Latin-1 characters)."""
    k = key.encode("latin-1")
    if not 1 <= len(k) <= 79:
        raise ValueError(f"PNG text key {key!r} must be 1-79 characters.")
    try:
        return _chunk(b"tEXt", k + b"\0" + value.encode("latin-1"))
    except UnicodeEncodeError:
        # keyword, no compression, method 0, no language tag, no translated keyword, UTF-8 text
        return _chunk(b"iTXt", k + b"\0\0\0\0\0" + value.encode("utf-8"))


def encode(pixels: Any, text: dict[str, str] | None = None, level: int = 1) -> bytes:
    """The PNG file of an 8-bit image: a ``(height, width)`` or ``(height, width, channels)``
    uint8 array, row 0 at the top, 1-4 channels (grey, grey+alpha, RGB, RGBA)."""
    import numpy as np

    a = np.asarray(pixels)
    if a.dtype != np.uint8:
        raise ValueError(f"a PNG takes 8-bit pixels, not {a.dtype}.")
    if a.ndim == 2:
        a = a[:, :, None]
    if a.ndim != 3 or a.shape[2] not in _COLOUR_TYPE or 0 in a.shape:
        raise ValueError(f"cannot write an image of shape {a.shape} as a PNG.")
    h, w, c = a.shape
    rows = np.empty((h, 1 + w * c), np.uint8)
    rows[:, 0] = 0  # filter type None on every row
    rows[:, 1:] = a.reshape(h, w * c)
    head = _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, _COLOUR_TYPE[c], 0, 0, 0))
    meta = b"".join(text_chunk(k, v) for k, v in (text or {}).items())
    return b"".join((SIGNATURE, head, meta, _chunk(b"IDAT", zlib.compress(rows.data, level)),
                     _chunk(b"IEND", b"")))


def pixels_of(image: Any) -> Any:
    """The uint8 array :func:`encode` takes, from an array or a Pillow image (converted to RGB
    unless it is grey, grey+alpha, RGB or RGBA already)."""
    import numpy as np

    if isinstance(image, np.ndarray):
        return image
    if image.mode not in ("L", "LA", "RGB", "RGBA"):
        image = image.convert("RGBA" if "A" in image.getbands() else "RGB")
    return np.asarray(image)
