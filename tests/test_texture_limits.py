"""Image files that would exhaust memory or silently render black: a decompression bomb, a
45-byte header claiming 100,000 x 100,000, a .npy header claiming too much, an image wider
than GL_MAX_TEXTURE_SIZE -- each one message naming the file and the limit."""

from __future__ import annotations

import re
import shutil
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shaderplay.errors import UserError
from shaderplay.textures import MAX_TEXELS, load_texture, read_data

ROOT = Path(__file__).resolve().parents[1]


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def fake_png(w: int, h: int) -> bytes:
    """A PNG header claiming w x h and no pixel data at all (45 bytes)."""
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + _chunk(b"IEND", b""))


def bomb_png(side: int) -> bytes:
    """A real, valid greyscale PNG of side x side zeros: a few kB that inflate to side^2."""
    raw = zlib.compress(b"\x00" * ((side + 1) * side), 9)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 0, 0,
                                                                  0, 0))
            + _chunk(b"IDAT", raw) + _chunk(b"IEND", b""))


def test_fake_header_of_100000_squared(tmp_path):
    p = tmp_path / "huge.png"
    p.write_bytes(fake_png(100_000, 100_000))
    assert p.stat().st_size == 45
    with pytest.raises(UserError, match=r"huge\.png: .*10000000000 pixels.* 67 million texels"):
        read_data(p)


def test_decompression_bomb(tmp_path):
    p = tmp_path / "bomb.png"
    p.write_bytes(bomb_png(9000))
    assert p.stat().st_size < 200_000
    with pytest.raises(UserError, match=r"bomb\.png is 9000x9000 \(81 million texels\); image "
                                        r"files over 67 million texels \(8192x8192\) are refused"):
        read_data(p)


def test_npy_header_claiming_too_much(tmp_path):
    p = tmp_path / "big.npy"
    header = {"descr": "<f4", "fortran_order": False, "shape": (50_000, 50_000, 4)}
    with open(p, "wb") as f:
        np.lib.format.write_array_header_1_0(f, header)
        f.write(b"\x00" * 64)
    with pytest.raises(UserError, match=r"big\.npy is 50000x50000x4 .* are refused"):
        read_data(p)


def test_just_under_the_limit_is_read(tmp_path):
    p = tmp_path / "ok.png"
    Image.new("L", (MAX_TEXELS // 4096, 4096)).save(p)
    assert read_data(p).shape == (4096, MAX_TEXELS // 4096, 1)  # greyscale: one channel


def test_wider_than_the_driver_takes(tmp_path):
    from shaderplay.headless import get_context

    ctx = get_context()
    limit = int(ctx.info["GL_MAX_TEXTURE_SIZE"])
    p = tmp_path / "wide.png"
    Image.new("L", (limit + 1, 2), 200).save(p)
    with pytest.raises(UserError, match=rf"wide\.png is {limit + 1}x2; this OpenGL driver takes "
                                        rf"textures of at most {limit}x{limit} "
                                        r"\(GL_MAX_TEXTURE_SIZE\)"):
        load_texture(ctx, str(p), [])


def test_bomb_through_render_is_exit_2(tmp_path):
    """A texture parameter given a bomb: one message, exit 2, no image."""
    d = tmp_path / "fx" / "glosscopy"
    shutil.copytree(ROOT / "effects" / "gloss", d)
    (d / "map.png").write_bytes(fake_png(100_000, 100_000))
    src = re.sub(r'Texture\("gloss_map", "gloss/splotches.png", MAPS',
                 'Texture("gloss_map", "map.png", ("map.png",) + MAPS',
                 (d / "effect.py").read_text())
    (d / "effect.py").write_text(src)
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "glosscopy",
                        "--effects-dir", str(d.parent), "--size", "16x16", "--out",
                        str(tmp_path / "o.png")], capture_output=True, text=True, timeout=120,
                       cwd=ROOT)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert "map.png" in r.stderr and "67 million texels" in r.stderr
    assert not (tmp_path / "o.png").exists()
