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


class Pixels:
    """An 8-bit image as bytes, row 0 at the top, ``channels`` bytes a pixel: what a render
    reads back, encoded without numpy (``np.asarray`` makes it a ``(height, width, channels)``
    array)."""

    __slots__ = ("width", "height", "channels", "data")

    def __init__(self, width: int, height: int, channels: int, data: bytes) -> None:
        if len(data) != width * height * channels:
            raise ValueError(f"{len(data)} bytes are not a {width}x{height} image of "
                             f"{channels} channels.")
        self.width, self.height, self.channels, self.data = width, height, channels, data

    @classmethod
    def bottom_up(cls, width: int, height: int, channels: int, data: bytes) -> Pixels:
        """From rows bottom first (as OpenGL reads a framebuffer back), tightly packed."""
        stride = width * channels
        return cls(width, height, channels, b"".join(
            data[i * stride:(i + 1) * stride] for i in range(height - 1, -1, -1)))

    @property
    def shape(self) -> tuple[int, int, int]:
        return (self.height, self.width, self.channels)

    def __array__(self, dtype: Any = None, copy: Any = None) -> Any:
        import numpy as np

        a = np.frombuffer(self.data, np.uint8).reshape(self.shape)
        return a.astype(dtype) if dtype is not None else a.copy()


def encode(pixels: Any, text: dict[str, str] | None = None, level: int = 1) -> bytes:
    """The PNG file of an 8-bit image: :class:`Pixels`, or a ``(height, width)`` or ``(height,
    width, channels)`` uint8 array, row 0 at the top, 1-4 channels (grey, grey+alpha, RGB,
    RGBA)."""
    if isinstance(pixels, Pixels):
        return _encode_rows(pixels.width, pixels.height, pixels.channels, pixels.data, text,
                            level)
    import numpy as np

    a = np.asarray(pixels)
    if a.dtype != np.uint8:
        raise ValueError(f"a PNG takes 8-bit pixels, not {a.dtype}.")
    if a.ndim == 2:
        a = a[:, :, None]
    if a.ndim != 3 or a.shape[2] not in _COLOUR_TYPE or 0 in a.shape:
        raise ValueError(f"cannot write an image of shape {a.shape} as a PNG.")
    h, w, c = a.shape
    return _encode_rows(w, h, c, np.ascontiguousarray(a).tobytes(), text, level)


def _encode_rows(w: int, h: int, c: int, data: bytes, text: dict[str, str] | None,
                 level: int) -> bytes:
    if c not in _COLOUR_TYPE or 0 in (w, h):
        raise ValueError(f"cannot write an image of shape {(h, w, c)} as a PNG.")
    stride = w * c  # filter type None (a zero byte) before every row
    rows = b"\0" + b"\0".join(data[i * stride:(i + 1) * stride] for i in range(h))
    head = _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, _COLOUR_TYPE[c], 0, 0, 0))
    meta = b"".join(text_chunk(k, v) for k, v in (text or {}).items())
    return b"".join((SIGNATURE, head, meta, _chunk(b"IDAT", zlib.compress(rows, level)),
                     _chunk(b"IEND", b"")))


def pixels_of(image: Any) -> Any:
    """The uint8 array :func:`encode` takes, from an array or a Pillow image (converted to RGB
    unless it is grey, grey+alpha, RGB or RGBA already)."""
    if isinstance(image, Pixels):
        return image
    import numpy as np

    if isinstance(image, np.ndarray):
        return image
    if image.mode not in ("L", "LA", "RGB", "RGBA"):
        image = image.convert("RGBA" if "A" in image.getbands() else "RGB")
    return np.asarray(image)
