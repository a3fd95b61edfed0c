"""Decoded image files are kept in the texture cache (shaderplay.textures.read_data): a second
read, or a second process, gets the same texels without Pillow; an edit of the file — even one
that keeps its size and time stamp — is decoded again; a corrupt entry is decoded again; the
cache off writes nothing."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shaderplay import texcache, textures

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.delenv(texcache.LIMIT_ENV, raising=False)
    return tmp_path / "xdg" / "shaderplay" / "textures"


def _no_decode(*a):
    raise AssertionError("decoded with Pillow again")


@pytest.mark.parametrize("mode,dtype,channels", [("L", np.uint8, 1), ("RGBA", np.uint8, 4),
                                                 ("RGB", np.uint8, 4), ("I;16", np.uint16, 1)])
def test_a_second_read_is_the_same_texels_from_the_cache(cache, tmp_path, monkeypatch, mode,
                                                         dtype, channels):
    rng = np.random.default_rng(3)
    path = tmp_path / "map.png"
    if mode == "I;16":
        Image.fromarray(rng.integers(0, 65536, (6, 5), dtype=np.uint16)).save(path)
    else:
        bands = len(mode)
        Image.fromarray(rng.integers(0, 256, (6, 5, bands), dtype=np.uint8).squeeze(),
                        mode).save(path)
    first = textures.read_data(path)
    assert first.dtype == dtype and first.shape == (6, 5, channels)
    assert len(list(cache.glob("image.*.npy"))) == 1
    monkeypatch.setattr(textures, "_decode", _no_decode)
    again = textures.read_data(path)
    assert again.dtype == first.dtype and np.array_equal(again, first)


def test_an_edit_that_keeps_size_and_time_stamp_is_decoded_again(cache, tmp_path):
    path = tmp_path / "map.png"
    Image.fromarray(np.full((4, 4), 10, np.uint8)).save(path)
    st = path.stat()
    assert textures.read_data(path).max() == 10
    Image.fromarray(np.full((4, 4), 20, np.uint8)).save(path)
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert path.stat().st_size == st.st_size
    assert textures.read_data(path).max() == 20


def test_a_corrupt_entry_is_decoded_again(cache, tmp_path):
    path = tmp_path / "map.png"
    Image.fromarray(np.full((4, 4), 77, np.uint8)).save(path)
    textures.read_data(path)
    (entry,) = cache.glob("image.*.npy")
    entry.write_bytes(b"\x93NUMPY garbage")
    assert textures.read_data(path).max() == 77
    np.save(entry, np.zeros((2, 2), np.float64))  # an array, but not what decoding makes
    assert textures.read_data(path).shape == (4, 4, 1)


def test_with_the_cache_off_nothing_is_written(cache, tmp_path, monkeypatch):
    monkeypatch.setenv(texcache.LIMIT_ENV, "0")
    path = tmp_path / "map.png"
    Image.fromarray(np.full((4, 4), 5, np.uint8)).save(path)
    assert textures.read_data(path).max() == 5
    assert not cache.exists() or not list(cache.iterdir())


def test_a_broken_image_file_still_says_what_is_wrong(cache, tmp_path):
    path = tmp_path / "map.png"
    path.write_bytes(b"not a png at all")
    with pytest.raises(textures.UserError, match="map.png could not be read as an image"):
        textures.read_data(path)
    assert not list(cache.glob("image.*.npy"))


def test_a_second_gloss_render_does_not_import_pillow(tmp_path):
    """Two ``shaderplay render gloss`` processes (its gloss map is a PNG): the second reads the
    decoded map from the cache, imports no Pillow and writes the same pixels."""
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "xdg")}
    env.pop(texcache.LIMIT_ENV, None)
    pixels = []
    for i in range(2):
        out = tmp_path / f"{i}.png"
        r = subprocess.run([sys.executable, "-X", "importtime", "-m", "shaderplay.cli", "render",
                            "gloss", "--size", "64x64", "--msaa", "0", "--out", str(out)],
                           capture_output=True, text=True, env=env)
        assert r.returncode == 0, r.stderr
        imported = any(ln.rstrip().endswith("| PIL") for ln in r.stderr.splitlines())
        assert imported == (i == 0)
        pixels.append(np.asarray(Image.open(out)))
    assert np.array_equal(pixels[0], pixels[1]) and pixels[0].std() > 0


@pytest.mark.parametrize("mode,size", [("RGBA", (8, 4)), ("L", (5, 6)), ("I;16", (3, 7))])
def test_a_texture_uploaded_from_the_cache_has_every_mip_level_of_a_fresh_upload(
        cache, tmp_path, monkeypatch, mode, size):
    """The second load uploads the cached bytes (no decode, no numpy mip chain) and the texture
    is the same at every level; a corrupt entry is uploaded afresh and written again."""
    from shaderplay.headless import get_context

    ctx = get_context()
    rng = np.random.default_rng(9)
    w, h = size
    path = tmp_path / "map.png"
    if mode == "I;16":
        Image.fromarray(rng.integers(0, 65536, (h, w), dtype=np.uint16)).save(path)
    else:
        Image.fromarray(rng.integers(0, 256, (h, w, len(mode)), dtype=np.uint8).squeeze(),
                        mode).save(path)

    from shaderplay.resources import mip_chain
    from test_mipmaps import gl_level, gl_max_level

    data = textures.read_data(path)
    shapes = [data, *mip_chain(data, "2d")]

    def levels(tex):
        assert gl_max_level(tex, "2d") == len(shapes) - 1
        return [gl_level(tex, "2d", k, like).tobytes() for k, like in enumerate(shapes)]

    fresh = textures.load_texture(ctx, str(path), [])
    want = levels(fresh)
    (mips,) = cache.glob("image.*.mips")
    good = mips.read_bytes()
    monkeypatch.setattr(textures, "_decode", _no_decode)
    monkeypatch.setattr(textures, "read_data", _no_decode)
    again = textures.load_texture(ctx, str(path), [])
    assert levels(again) == want and again.swizzle == fresh.swizzle
    assert again.filter == fresh.filter and again.repeat_x and again.repeat_y
    monkeypatch.undo()
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    for bad in (b"", good[:-1], good[:-1] + bytes([good[-1] ^ 1])):
        mips.write_bytes(bad)
        assert levels(textures.load_texture(ctx, str(path), [])) == want
        assert mips.read_bytes() == good  # written again
    for t in (fresh, again):
        t.release()


def test_the_key_covers_the_code_that_makes_and_uploads_the_mip_levels(cache, tmp_path,
                                                                        monkeypatch):
    """An edit of the mip filter (resources.py) or of the upload (glraw.py) must not reuse old
    levels: both files' sources are part of an image entry's key."""
    path = tmp_path / "map.png"
    Image.fromarray(np.full((4, 4), 10, np.uint8)).save(path)
    data = path.read_bytes()
    read = []
    real = Path.read_bytes

    def recording(self):
        read.append(self.name)
        return real(self)

    monkeypatch.setattr(textures, "_decoder_digest", None)
    monkeypatch.setattr(Path, "read_bytes", recording)
    key = textures._cache_entry(path, data)
    monkeypatch.setattr(Path, "read_bytes", real)
    assert {"textures.py", "resources.py", "glraw.py"} <= set(read)
    monkeypatch.setattr(textures, "_decoder_digest", None)
    monkeypatch.setattr(Path, "read_bytes", lambda self: real(self) + b"# edited"
                        if self.name == "resources.py" else real(self))  # an edited filter
    assert textures._cache_entry(path, data) != key
