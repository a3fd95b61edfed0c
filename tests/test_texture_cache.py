"""The disk cache of generated textures (``texture_from_array(..., cache=True)``,
shaderplay.texcache), through the fixture tests/fixtures/effects/gentex: a 4x4 texture made by
``gen.pattern`` (which logs each call to GENTEX_LOG) drawn full screen, texel for texel.

What a user relies on: a second process draws the same pixels without running the generator;
an edit of the plugin's Python makes the array again; a broken or unwritable cache never
breaks a render; the folder stays within its limit."""

from __future__ import annotations

import importlib.util
import logging
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from shaderplay import texcache

ROOT = Path(__file__).resolve().parents[1]
FIXTURE = ROOT / "tests" / "fixtures" / "effects" / "gentex"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private, empty cache folder (XDG_CACHE_HOME) for this test."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.delenv(texcache.LIMIT_ENV, raising=False)
    return tmp_path / "xdg" / "shaderplay" / "textures"


@pytest.fixture
def plugin(tmp_path):
    """A copy of the fixture effect the test may edit: (effects dir, plugin folder)."""
    d = tmp_path / "fx"
    shutil.copytree(FIXTURE, d / "gentex")
    return d, d / "gentex"


def expected(version: int = 0, level: int = 200) -> np.ndarray:
    """The 8x8 linear frame the fixture draws: texel (i, j) covers a 2x2 pixel block."""
    i, j = np.mgrid[0:4, 0:4]
    tex = np.zeros((4, 4, 3), np.float32)
    tex[..., 0] = level / 255.0
    tex[..., 1] = (16 * i + 4 * j + version) / 255.0
    return tex.repeat(2, axis=0).repeat(2, axis=1)


def render(effects: Path, log: Path, out: Path, *args: str) -> np.ndarray:
    """``shaderplay render gentex`` in a new process; the frame as linear floats."""
    env = {**os.environ, "GENTEX_LOG": str(log)}
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "gentex",
                        "--effects-dir", str(effects), "--size", "8x8", "--msaa", "0",
                        "--out", str(out), *args], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    from PIL import Image

    c = np.asarray(Image.open(out).convert("RGB"), np.float64) / 255.0
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return lin[::-1].astype(np.float32)  # row 0 at the bottom


def calls(log: Path) -> list[str]:
    return log.read_text().splitlines() if log.exists() else []


def test_a_second_process_draws_the_cached_array_without_the_generator(cache, plugin, tmp_path):
    """Three real `shaderplay render` processes, as a user runs them."""
    effects, folder = plugin
    log = tmp_path / "calls.log"
    first = render(effects, log, tmp_path / "a.png")
    assert calls(log) == ["pattern(0)"]
    np.testing.assert_allclose(first, expected(), atol=1.5 / 255)
    assert len(list(cache.glob("gentex.pattern.*.npy"))) == 1
    second = render(effects, log, tmp_path / "b.png")
    assert calls(log) == ["pattern(0)"]             # read from disk: the generator did not run
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    np.testing.assert_array_equal(first, second)
    # an edit of the plugin's Python (here its helper module) makes the array again
    gen = folder / "gen.py"
    gen.write_text(gen.read_text().replace("LEVEL = 200", "LEVEL = 40"))
    third = render(effects, log, tmp_path / "c.png")
    assert calls(log) == ["pattern(0)", "pattern(0)"]
    np.testing.assert_allclose(third, expected(level=40), atol=1.5 / 255)


def test_version_is_part_of_the_key_and_the_session_draws_it(cache, plugin, tmp_path,
                                                             monkeypatch):
    effects, _ = plugin
    log = tmp_path / "calls.log"
    monkeypatch.setenv("GENTEX_LOG", str(log))
    from shaderplay.headless import Session
    from shaderplay.registry import discover

    s = Session(registry=discover([effects], entry_points=False))
    for v in (0, 3, 0):  # in one process: the version change rebuilds, going back rebuilds
        img = s.render_array("gentex", {"version": v}, size=(8, 8), linear=True, msaa=0)
        # top row first; the output is half float
        np.testing.assert_allclose(img[::-1], expected(version=v), atol=1e-3)
    assert calls(log) == ["pattern(0)", "pattern(3)"]  # ... and the third came from disk
    assert len(list(cache.glob("gentex.pattern.*.npy"))) == 2


def _load_generator(folder: Path, name: str = "gen"):
    spec = importlib.util.spec_from_file_location(f"_texcache_test_{name}_{time.time_ns()}",
                                                  folder / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _cached(fn, key="k", version=None, mesh_key=None, made=None):
    made = [] if made is None else made

    def make():
        made.append(1)
        return np.asarray(fn())
    return texcache.cached_array("fx", key, "2d", version, mesh_key, fn, make), made


def test_key_version_mesh_and_code_each_make_a_new_entry(cache, tmp_path):
    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text("import numpy as np\ndef f():\n    return np.full((2, 2), 7, np.uint8)\n")
    f = _load_generator(folder).f
    made: list[int] = []
    a, _ = _cached(f, made=made)
    b, _ = _cached(f, made=made)
    assert len(made) == 1 and np.array_equal(a, b) and a.dtype == np.uint8
    for kw in ({"key": "other"}, {"version": 2}, {"mesh_key": "m1"}):
        _cached(f, made=made, **kw)
    assert len(made) == 4
    assert len(list(cache.glob("*.npy"))) == 4
    # any .py in the generator's folder is part of the key, not only the generator's own file
    (folder / "helper.py").write_text("X = 1\n")
    _cached(f, made=made)
    assert len(made) == 5


def test_a_corrupt_entry_is_made_again(cache, tmp_path):
    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text("import numpy as np\ndef f():\n    return np.arange(6, dtype=np.float32)\n")
    f = _load_generator(folder).f
    _cached(f)
    (entry,) = cache.glob("*.npy")
    entry.write_bytes(b"not an array")
    arr, made = _cached(f)
    assert made == [1]
    np.testing.assert_array_equal(arr, np.arange(6, dtype=np.float32))
    assert np.array_equal(np.load(entry), arr)  # rewritten


def test_an_unwritable_cache_only_warns(tmp_path, monkeypatch, caplog):
    blocker = tmp_path / "xdg"
    blocker.write_text("a file where the cache folder would go")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
    monkeypatch.setattr(texcache, "_warned_unwritable", False)
    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text("import numpy as np\ndef f():\n    return np.ones(3, np.uint8)\n")
    f = _load_generator(folder).f
    with caplog.at_level(logging.WARNING, logger="shaderplay"):
        for _ in range(3):
            arr, made = _cached(f)
            assert made == [1] and arr.tolist() == [1, 1, 1]
    warnings = [r for r in caplog.records if "texture cache" in r.getMessage()]
    assert len(warnings) == 1 and "not written" in warnings[0].getMessage()


def test_off_and_unkeyable_generators_are_not_cached(cache, tmp_path, monkeypatch):
    import functools

    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text("import numpy as np\ndef f(n=2):\n    return np.zeros(n, np.uint8)\n")
    f = _load_generator(folder).f
    monkeypatch.setenv(texcache.LIMIT_ENV, "0")
    _, made = _cached(f)
    _, made2 = _cached(f)
    assert made == made2 == [1] and not cache.exists()
    monkeypatch.delenv(texcache.LIMIT_ENV)
    p = functools.partial(f, 3)  # no code of its own: nothing to key it by
    _, made = _cached(p)
    _, made2 = _cached(p)
    assert made == made2 == [1] and not cache.exists()


def test_the_folder_keeps_within_its_limit_oldest_use_first_out(cache, tmp_path, monkeypatch):
    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text("import numpy as np\ndef f():\n    return np.zeros(2**18, np.uint8)\n")
    f = _load_generator(folder).f
    monkeypatch.setenv(texcache.LIMIT_ENV, "1")  # 1 MiB: three entries of 256 KiB fit, not four
    for k in ("a", "b", "c"):
        _cached(f, key=k)
    old = time.time() - 100
    for i, k in enumerate(("a", "b", "c")):  # a is the oldest use ...
        (entry,) = cache.glob(f"fx.{k}.*.npy")
        os.utime(entry, (old + i, old + i))
    _, made = _cached(f, key="a")  # ... until it is read again: now b is
    assert made == []
    _cached(f, key="d")
    assert sorted(p.name.split(".")[1] for p in cache.glob("*.npy")) == ["a", "c", "d"]
    assert sum(p.stat().st_size for p in cache.glob("*.npy")) <= 2**20


def test_an_array_made_by_code_older_than_the_file_is_not_filed_under_the_new_source(
        cache, plugin, tmp_path, monkeypatch):
    """A long-lived session keeps the code it imported; the user edits the generator; the
    session's next build (old code) must not become what a new process reads for the new code."""
    effects, folder = plugin
    log = tmp_path / "calls.log"
    monkeypatch.setenv("GENTEX_LOG", str(log))
    from shaderplay.headless import Session
    from shaderplay.registry import discover

    s = Session(registry=discover([effects], entry_points=False))
    s.render_array("gentex", {"version": 0}, size=(8, 8), linear=True, msaa=0)
    gen = folder / "gen.py"
    gen.write_text(gen.read_text().replace("LEVEL = 200", "LEVEL = 40"))
    old = s.render_array("gentex", {"version": 1}, size=(8, 8), linear=True, msaa=0)
    np.testing.assert_allclose(old[::-1], expected(version=1), atol=1e-3)  # the old code's red
    fresh = render(effects, log, tmp_path / "new.png", "--param", "version=1")
    np.testing.assert_allclose(fresh, expected(version=1, level=40), atol=1.5 / 255)


def test_captured_values_are_part_of_the_key_and_unplain_ones_are_not_cached(cache, tmp_path):
    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text(
        "import numpy as np\n"
        "def maker(n):\n"
        "    return lambda: np.full(2, n, np.uint8)\n"
        "def arr_maker(a):\n"
        "    return lambda: a.astype(np.uint8)\n"
        "class Holder:\n"
        "    def __init__(self, n):\n"
        "        self.n = n\n"
        "    def make(self):\n"
        "        return np.full(2, self.n, np.uint8)\n")
    mod = _load_generator(folder)
    a, made = _cached(mod.maker(1))
    b, made2 = _cached(mod.maker(7))  # same code, same key and version: the captured n differs
    assert a.tolist() == [1, 1] and b.tolist() == [7, 7] and made == made2 == [1]
    for fn in (mod.arr_maker(np.array([3, 4])), mod.Holder(5).make):
        _, m1 = _cached(fn)
        _, m2 = _cached(fn)
        assert m1 == m2 == [1]  # made each time: nothing in the key could tell them apart
    _, m1 = _cached(mod.maker(2), version=np.arange(3))  # an array version: abridged repr
    _, m2 = _cached(mod.maker(2), version=np.arange(3))
    assert m1 == m2 == [1]
    assert len(list(cache.glob("*.npy"))) == 2


def test_an_editor_lock_link_in_the_plugin_folder_does_not_break_the_render(cache, tmp_path):
    folder = tmp_path / "plug"
    folder.mkdir()
    (folder / "gen.py").write_text("import numpy as np\ndef f():\n    return np.ones(2, np.uint8)\n")
    (folder / ".#gen.py").symlink_to("user@host.1234:1700000000")  # Emacs: dangling
    (folder / "broken.py").symlink_to(folder / "missing.py")
    f = _load_generator(folder).f
    arr, made = _cached(f)
    assert arr.tolist() == [1, 1] and made == [1]
