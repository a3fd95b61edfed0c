"""The misbehaving-plugin zoo (tests/fixtures/plugin_zoo): plugins raising at import, at class
creation, in ``__init__``, ``on_load`` and ``render`` -- SystemExit and KeyboardInterrupt
included -- and plugins whose ``programs``/``params`` are malformed. Through ``list``,
``render``, ``watch`` and the window's effect switch each is named as broken with its location
(file:line where there is a line), and everything else keeps working."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
ZOO = ROOT / "tests" / "fixtures" / "plugin_zoo"
MEMBERS = sorted(p.name for p in ZOO.iterdir() if (p / "effect.py").is_file())
#: faults found when the class is loaded (list shows them BROKEN), with the line they are on
LOAD_FAULTS = {
    "import_raises": ":5: RuntimeError: zoo: import failed",
    "import_exits": ":5: SystemExit: 3",
    "import_interrupts": ":5: KeyboardInterrupt",
    "class_body_exits": ":12: SystemExit: zoo: class body",
    "subclass_hook_raises": ":8: RuntimeError: zoo: __init_subclass__",
    "programs_str": "programs must be a dict of name -> Program(...), not 'main'",
    "programs_values": "programs must be a dict",
    "programs_none": "programs must be a dict",
    "params_ints": "params must be a list of parameters (Float(...), Color(...), ...), not [1, 2]",
    "params_str": "params must be a list",
    "params_dict": "params must be a list",
}
#: faults found only when the effect is made or drawn
RUN_FAULTS = {
    "init_raises": "__init__ raised at *{f}:13: RuntimeError: zoo: __init__",
    "init_exits": "__init__ raised at *{f}:13: SystemExit: zoo: __init__ exits",
    "on_load_raises": "on_load raised at *{f}:13: ValueError: zoo: on_load",
    "on_load_interrupts": "on_load raised at *{f}:13: KeyboardInterrupt",
    "render_raises": "{f}:14: render raised ZeroDivisionError",
    "render_exits": "{f}:14: render raised SystemExit: zoo: render exits",
}


def test_the_zoo_is_complete():
    assert set(MEMBERS) == set(LOAD_FAULTS) | set(RUN_FAULTS)


def sp(*args: str, timeout: float = 120):
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def test_list_names_every_broken_plugin_with_its_location_and_the_rest():
    r = sp("list", "--effects-dir", str(ZOO))
    assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    rows = {ln.split()[0]: ln for ln in r.stdout.splitlines() if ln.strip()}
    for name, needle in LOAD_FAULTS.items():
        assert "BROKEN" in rows[name] and str(ZOO / name / "effect.py") in rows[name], rows[name]
        assert needle in rows[name], rows[name]
    for name in [*RUN_FAULTS, "brick", "gloss", "silhouette"]:
        assert "BROKEN" not in rows[name], rows[name]
    data = json.loads(sp("list", "--json", "--effects-dir", str(ZOO)).stdout)
    by_name = {e["name"]: e for e in data["effects"]}
    assert all("error" in by_name[n] for n in LOAD_FAULTS)
    assert by_name["brick"]["params"]


@pytest.mark.parametrize("name", MEMBERS)
def test_render_of_a_broken_plugin_is_one_located_message(tmp_path, name):
    out = tmp_path / "o.png"
    r = sp("render", name, "--effects-dir", str(ZOO), "--size", "16x16", "--out", str(out))
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr and not out.exists()
    first = r.stderr.splitlines()[0]
    f = f"plugin_zoo/{name}/effect.py"  # absolute, or relative to the working directory
    if name in LOAD_FAULTS:
        assert LOAD_FAULTS[name] in first, first
    else:  # "at *" : at the absolute path
        head, _, tail = RUN_FAULTS[name].format(f=f).rpartition("*")
        assert head in first and tail in first and first.index(head) <= first.index(tail), first
    assert first.startswith("shaderplay render: error: "), first
    assert f in first


def test_everything_else_renders_beside_the_zoo(tmp_path):
    out = tmp_path / "brick.png"
    r = sp("render", "brick", "--effects-dir", str(ZOO), "--size", "32x32", "--out", str(out))
    assert r.returncode == 0 and out.is_file(), r.stderr


@pytest.mark.parametrize("name", ["render_exits", "render_raises"])
def test_watch_of_a_plugin_whose_render_raises_stays_alive(tmp_path, name):
    out = tmp_path / "o.png"
    p = subprocess.Popen([sys.executable, "-m", "shaderplay.cli", "watch", name, "--effects-dir",
                          str(ZOO), "--size", "16x16", "--out", str(out)], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        first, second = p.stdout.readline(), p.stdout.readline()
        assert first.startswith("error: ") and "effect.py:14: render raised" in first, first
        assert second.startswith("watching "), second
        assert p.poll() is None  # still watching
    finally:
        p.terminate()
        rc = p.wait(30)
    assert rc == 0  # (watch puts the plugin's traceback on stderr, by design)


# --- the window's effect switch ---------------------------------------------------------------
@pytest.fixture(scope="module")
def app():
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    from tests.gui_input import frames

    wnd = Window(size=(480, 320), backend="egl", gl_version=(4, 1))
    a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brick", watch=False, fixed_dt=1 / 60, backend="headless", effects_dirs=[ZOO]))
    a.t = 0.0
    frames(a, 2)
    yield a
    a.shutdown()
    wnd.destroy()


def _viewport(app) -> np.ndarray:
    return np.asarray(app.last_frame_pixels).copy() if app.last_frame_pixels is not None else None


@pytest.mark.parametrize("name", MEMBERS)
def test_window_switch_to_a_broken_plugin_keeps_the_app_and_its_values(app, name):
    from tests.gui_input import frames

    if app.state.effect_name != "brick":
        assert app.open_effect("brick")
    app.live.values["brick_color"] = (0.1, 0.9, 0.2)  # an unsaved edit
    frames(app, 2)
    opened = app.open_effect(name)
    frames(app, 3)  # the app keeps drawing frames
    msg = app.state.last_message.text if app.state.last_message else ""
    if name in LOAD_FAULTS or name.startswith(("init_", "on_load_")):
        assert not opened and app.state.effect_name == "brick"
        assert name in msg and str(ZOO / name / "effect.py") in msg, msg
        assert app.live.values["brick_color"] == (0.1, 0.9, 0.2)  # nothing lost
    else:  # opens; its render fails, located, every frame without taking the app down
        assert opened and app.state.effect_name == name
        errs = app.effect_errors()
        assert errs and errs[0].line == 14 and "render raised" in errs[0].message
        assert app.open_effect("brick")
        frames(app, 2)
        assert not app.effect_errors()
