"""The PNG encoder every render is saved with (``shaderplay.png``): Pillow and every other
reader see the same pixels and text metadata; a one-PNG ``shaderplay render`` never imports
Pillow."""

from __future__ import annotations

import os
import subprocess
import sys
import zlib

import numpy as np
import pytest
from PIL import Image
from shaderplay import png
from shaderplay.headless import save_png


@pytest.mark.parametrize("shape,mode", [((7, 5), "L"), ((7, 5, 2), "LA"), ((7, 5, 3), "RGB"),
                                        ((7, 5, 4), "RGBA"), ((1, 1, 3), "RGB")])
def test_pillow_reads_back_every_pixel(tmp_path, shape, mode):
    a = np.random.default_rng(1).integers(0, 256, shape, dtype=np.uint8)
    path = tmp_path / "x.png"
    path.write_bytes(png.encode(a))
    with Image.open(path) as im:
        assert im.format == "PNG" and im.mode == mode and im.size == (shape[1], shape[0])
        assert np.array_equal(np.asarray(im), a)


def test_a_flipped_view_is_written_as_it_looks(tmp_path):
    a = np.random.default_rng(2).integers(0, 256, (9, 4, 3), dtype=np.uint8)
    path = tmp_path / "x.png"
    save_png(a[::-1, ::-1], path)  # negative strides: a render's flipped read-back
    assert np.array_equal(np.asarray(Image.open(path)), a[::-1, ::-1])


def test_text_metadata_latin1_and_unicode(tmp_path):
    text = {"shaderplay:effect": "brick", "shaderplay:mesh": "/home/zoë/モデル/cow.obj",
            "shaderplay:params": '{"mortar": "0.1"}', "empty": ""}
    path = tmp_path / "x.png"
    save_png(np.zeros((2, 2, 3), np.uint8), path, text)
    with Image.open(path) as im:
        im.load()
        assert dict(im.text) == text
    data = path.read_bytes()
    assert b"tEXtshaderplay:effect\0brick" in data and b"iTXtshaderplay:mesh\0" in data


def test_every_chunk_has_a_valid_crc(tmp_path):
    data = png.encode(np.full((3, 3, 3), 200, np.uint8), {"k": "v"})
    assert data.startswith(png.SIGNATURE)
    i, kinds = len(png.SIGNATURE), []
    while i < len(data):
        n = int.from_bytes(data[i:i + 4], "big")
        kind, body = data[i + 4:i + 8], data[i + 8:i + 8 + n]
        assert int.from_bytes(data[i + 8 + n:i + 12 + n], "big") == zlib.crc32(kind + body)
        kinds.append(kind)
        i += 12 + n
    assert kinds == [b"IHDR", b"tEXt", b"IDAT", b"IEND"]


def test_a_pillow_image_is_written_too(tmp_path):
    im = Image.new("P", (4, 3), 5)
    im.putpalette([0, 0, 0] * 5 + [10, 20, 30] + [0, 0, 0] * 250)
    path = tmp_path / "x.png"
    save_png(im, path)
    assert np.array_equal(np.asarray(Image.open(path)), np.tile([10, 20, 30], (3, 4, 1)))


@pytest.mark.parametrize("a,what", [(np.zeros((2, 2, 3), np.float32), "8-bit pixels"),
                                    (np.zeros((2, 2, 5), np.uint8), "shape (2, 2, 5)"),
                                    (np.zeros((0, 2, 3), np.uint8), "shape (0, 2, 3)")])
def test_what_is_not_an_image_is_named(a, what):
    with pytest.raises(ValueError, match=what.replace("(", r"\(").replace(")", r"\)")):
        png.encode(a)


def test_a_text_key_png_does_not_allow_is_refused():
    with pytest.raises(ValueError, match="1-79"):
        png.text_chunk("k" * 80, "v")


def test_render_writes_its_png_without_importing_pillow(tmp_path):
    """``shaderplay render brick`` as a process: the PNG, its metadata, and no ``PIL`` import
    (Pillow's import is ~45 ms of a 0.5 s render), nor the sweep and gallery modules (their
    argument tables are built only for their own commands and --help)."""
    out = tmp_path / "b.png"
    r = subprocess.run([sys.executable, "-X", "importtime", "-m", "shaderplay.cli", "render",
                        "brick", "--size", "64x48", "--msaa", "0", "--out", str(out)],
                       capture_output=True, text=True, env=os.environ)
    assert r.returncode == 0, r.stderr
    for module in ("PIL", "shaderplay.sweep", "shaderplay.gallery"):
        assert not [ln for ln in r.stderr.splitlines() if ln.rstrip().endswith(f"| {module}")]
    with Image.open(out) as im:
        im.load()
        assert im.size == (64, 48) and im.text["shaderplay:effect"] == "brick"
        assert np.asarray(im).std() > 0


@pytest.mark.parametrize("channels", [1, 2, 3, 4])
def test_pixels_read_back_bottom_up_are_the_flipped_array(tmp_path, channels):
    """What ``render`` saves without numpy (rows as OpenGL reads them, bottom first) is the file
    the flipped array gives, byte for byte."""
    rng = np.random.default_rng(channels)
    a = rng.integers(0, 256, size=(7, 5, channels), dtype=np.uint8)
    gl_rows = a[::-1].tobytes()  # bottom row first
    px = png.Pixels.bottom_up(5, 7, channels, gl_rows)
    assert px.shape == a.shape and np.array_equal(np.asarray(px), a)
    assert png.encode(px, {"k": "v"}) == png.encode(a, {"k": "v"})
    save_png(px, tmp_path / "p.png")
    assert np.array_equal(np.asarray(Image.open(tmp_path / "p.png")).reshape(a.shape), a)
    with pytest.raises(ValueError, match="not a 5x7 image"):
        png.Pixels(5, 7, channels, gl_rows[1:])
