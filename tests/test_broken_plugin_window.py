"""A plugin author's loop in the window: a plugin whose effect.py does not load opens anyway,
showing its error over the background, and saving a fixed effect.py opens the effect; a plugin
fixed or added while the window runs shows up in the effect list (QA: both needed a restart).
Driven through the real app on the headless window, with real file events."""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import numpy as np

from tests.gui_input import frames, headless_app

FIXTURE = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"


def _broken_copy(d: Path, name: str) -> Path:
    shutil.copytree(FIXTURE, d / name)
    py = d / name / "effect.py"
    good = py.read_text()
    py.write_text(good.replace("\nclass ", "\nclas ", 1))  # a syntax error, line known
    return py


def _save_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _until(app, cond, timeout: float = 20.0) -> None:
    deadline = time.perf_counter() + timeout
    while not cond():
        assert time.perf_counter() < deadline, "timed out"
        app.wake()
        frames(app)
        time.sleep(0.02)


def test_a_plugin_that_does_not_load_opens_and_loads_once_fixed(tmp_path):
    fx = tmp_path / "fx"
    py = _broken_copy(fx, "syn")
    good = (FIXTURE / "effect.py").read_text()
    app, wnd = headless_app(fx, (1000, 700), effect="syn", watch=True, reload_helper=False)
    try:
        frames(app, 2)
        live = app.live
        assert live.placeholder and app.state.values == {}
        err = live.errors[0]
        assert err.kind == "python" and Path(err.file).name == "effect.py", str(err)
        assert "effect.py has not loaded yet" in app.panels._keeps_running()
        _save_atomic(py, good)
        _until(app, lambda: not app.live.placeholder)
        frames(app, 2)
        assert not app.live.errors and "brick_color" in app.state.values
        assert not app.state.dirty
        # its parameters are not "new parameter" notes: the user never saw the placeholder's
        assert not [n for n in app.live.notes if "new parameter" in n], app.live.notes
        x, y, w, h = app.viewport_px
        img = np.frombuffer(app.wnd.fbo.read(viewport=(x + w // 4, y + h // 4, w // 2, h // 2),
                                             components=3), np.uint8).reshape(h // 2, w // 2, 3)
        assert (img[..., 0].astype(int) - img[..., 2] > 80).mean() > 0.1, "no red brick drawn"
        entry = next(e for e in app.effect_entries() if e["name"] == "syn")
        assert not entry["error"] and entry["title"] != "syn"  # the list knows it loads now
    finally:
        app.shutdown()
        wnd.destroy()


def test_a_plugin_fixed_or_added_while_the_window_runs_shows_in_the_list(tmp_path):
    fx = tmp_path / "fx"
    py = _broken_copy(fx, "later")
    app, wnd = headless_app(fx, (1000, 700), effect="brick", watch=False)
    try:
        frames(app, 2)
        entries = {e["name"]: e for e in app.effect_entries()}
        assert entries["later"]["error"] and "newone" not in entries
        _save_atomic(py, (FIXTURE / "effect.py").read_text())
        shutil.copytree(FIXTURE, fx / "newone")
        app.refresh_effects()  # what opening the effect list (or F5) does
        entries = {e["name"]: e for e in app.effect_entries()}
        assert not entries["later"]["error"] and not entries["newone"]["error"]
        assert app.open_effect("newone") and not app.live.placeholder
    finally:
        app.shutdown()
        wnd.destroy()


def test_run_opens_a_plugin_that_does_not_load_and_render_refuses_it(tmp_path):
    import subprocess
    import sys

    fx = tmp_path / "fx"
    _broken_copy(fx, "syn")
    root = Path(__file__).resolve().parents[1]

    def sp(*args):
        return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args, "--effects-dir",
                               str(fx)], cwd=root, capture_output=True, text=True, timeout=120)

    shot = tmp_path / "w.png"
    r = sp("run", "syn", "--window", "headless", "--frames", "2", "--screenshot", str(shot))
    assert r.returncode == 0 and shot.is_file(), r.stderr
    assert "effect.py:6" in r.stderr and "fixed and saved" in r.stderr and "Traceback" not in r.stderr
    for args in (("run", "syn", "--window", "headless", "--param", "specular=1"),
                 ("render", "syn", "--out", str(tmp_path / "r.png"))):
        r = sp(*args)
        assert r.returncode == 2 and "effect.py:6" in r.stderr and "Traceback" not in r.stderr


def test_a_broken_plugin_chosen_from_the_list_opens_showing_its_error(tmp_path):
    """Its '(failed to load)' entry was disabled; chosen now, it opens as the placeholder (an
    effect switched to by name is still refused, keeping the running effect: test_plugin_zoo)."""
    fx = tmp_path / "fx"
    _broken_copy(fx, "syn")
    app, wnd = headless_app(fx, (1000, 700), effect="brick", watch=True, reload_helper=False)
    try:
        frames(app, 2)
        assert not app.open_effect("syn") and app.state.effect_name == "brick"
        app.panels.switch_to("broken-effect", "syn")
        frames(app, 2)
        assert app.state.effect_name == "syn" and app.live.placeholder
        assert Path(app.live.errors[0].file).name == "effect.py"
        _save_atomic(fx / "syn" / "effect.py", (FIXTURE / "effect.py").read_text())
        _until(app, lambda: not app.live.placeholder)
        assert "brick_color" in app.state.values
    finally:
        app.shutdown()
        wnd.destroy()
