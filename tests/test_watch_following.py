"""``shaderplay watch`` keeps following after every failed input: a texture corrupted then
restored, a user preset and a preset given by path (both outside the effect's folder), a preset
that fails to parse (an error line, never ``reloaded``, the last good image kept)."""

from __future__ import annotations

import json
import os
import queue
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def save_atomic(path: Path, data: bytes | str) -> None:
    tmp = path.parent / f".{path.name}.tmp"
    tmp.write_bytes(data.encode() if isinstance(data, str) else data)
    os.replace(tmp, path)


class Watch:
    """A running ``shaderplay watch EFFECT`` with its stdout lines in a queue."""

    def __init__(self, effect: str, effects_dir: Path, out: Path, *extra: str,
                 env: dict | None = None) -> None:
        e = {**os.environ, "PYTHONPATH": str(ROOT), **(env or {})}
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "shaderplay.cli", "watch", effect, "--effects-dir",
             str(effects_dir), "--out", str(out), "--size", "48x48", "--msaa", "0", *extra],
            cwd=ROOT, env=e, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.lines: queue.Queue[str] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.put(line.rstrip("\n"))

    def line(self, timeout: float = 30.0) -> str:
        try:
            return self.lines.get(timeout=timeout)
        except queue.Empty:
            self.proc.kill()
            raise AssertionError("no output; stderr: " + self.proc.stderr.read()) from None

    def stop(self) -> str:
        self.proc.terminate()
        self.proc.wait(20)
        return self.proc.stderr.read()


def pixels(p: Path) -> np.ndarray:
    with Image.open(p) as im:
        return np.asarray(im.convert("RGB")).copy()


@pytest.fixture
def glosscopy(tmp_path):
    """The gloss effect as a plugin whose gloss map is a file in its own folder."""
    d = tmp_path / "fx" / "glosscopy"
    shutil.copytree(ROOT / "effects" / "gloss", d)
    shutil.copy(ROOT / "assets" / "textures" / "gloss" / "checker.png", d / "map.png")
    src = (d / "effect.py").read_text()
    src = re.sub(r'Texture\("gloss_map", "gloss/splotches.png", MAPS',
                 'Texture("gloss_map", "map.png", ("map.png",) + MAPS', src)
    assert '"map.png"' in src
    (d / "effect.py").write_text(src)
    return d


def test_texture_corrupted_then_restored_renders_again(glosscopy, tmp_path):
    out = tmp_path / "o.png"
    w = Watch("glosscopy", glosscopy.parent, out)
    try:
        assert w.line().startswith(f"wrote {out}")
        good_png, good = (glosscopy / "map.png").read_bytes(), pixels(out)
        for bad in (b"not a png at all", good_png[:60]):  # garbage, then a truncated file
            save_atomic(glosscopy / "map.png", bad)
            line = w.line()
            assert line.startswith("error: ") and "map.png" in line, line
            assert np.array_equal(pixels(out), good)  # the last good image stays
            save_atomic(glosscopy / "map.png", good_png)
            line = w.line()
            assert line.startswith("reloaded glosscopy in "), line
            assert np.array_equal(pixels(out), good)
    finally:
        w.stop()


@pytest.fixture
def brickcopy(tmp_path):
    d = tmp_path / "fx" / "brickcopy"
    shutil.copytree(ROOT / "tests" / "reload_fixture" / "brickcopy", d)
    return d


def _preset(color) -> str:
    return json.dumps({"effect": "brickcopy", "schema": 1, "values": {"brick_color": color}})


@pytest.mark.parametrize("where", ["user", "path"])
def test_watch_follows_a_preset_outside_the_effect_folder(brickcopy, tmp_path, where):
    config = tmp_path / "config"
    if where == "user":
        preset = config / "shaderplay" / "presets" / "brickcopy" / "mine.json"
        arg = "mine"
    else:
        preset = tmp_path / "elsewhere" / "look.json"
        arg = str(preset)
    preset.parent.mkdir(parents=True)
    preset.write_text(_preset([1.0, 0.0, 0.0]))
    out = tmp_path / "o.png"
    w = Watch("brickcopy", brickcopy.parent, out, "--preset", arg,
              env={"XDG_CONFIG_HOME": str(config)})
    try:
        assert w.line().startswith(f"wrote {out}")
        red = pixels(out)
        save_atomic(preset, _preset([0.0, 0.0, 1.0]))
        assert w.line().startswith("reloaded brickcopy in ")
        blue = pixels(out)
        assert (blue[..., 2].astype(int) - red[..., 2]).max() > 100  # the bricks turned blue

        save_atomic(preset, '{"values": {"brick_color": [0, 0, ')  # a save that fails to parse
        line = w.line()
        assert line.startswith("error: preset file ") and "not valid JSON" in line, line
        assert np.array_equal(pixels(out), blue)
        save_atomic(preset, _preset([1.0, 0.0, 0.0]))  # fixed: the next save renders
        assert w.line().startswith("reloaded brickcopy in ")
        assert np.array_equal(pixels(out), red)
    finally:
        w.stop()
