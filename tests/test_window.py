"""`shaderplay run`: the real window under Xvfb, the headless backend, and the user's mistakes
(no display, a bad backend, a bad preset) as one line each, never a traceback."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def shaderplay(*args: str, env: dict | None = None, timeout: float = 120):
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


def _check_screenshot(path: Path, size: tuple[int, int]) -> np.ndarray:
    im = Image.open(path)
    assert im.size == size
    a = np.asarray(im.convert("RGB")).astype(np.int16)
    # non-trivial: the brick colours in the middle, GUI text on the left panel
    assert len(np.unique(a.reshape(-1, 3), axis=0)) > 200
    mid = a[size[1] // 3: 2 * size[1] // 3, size[0] // 2 - 40: size[0] // 2 + 40]
    assert (mid[..., 0] - mid[..., 2] > 80).mean() > 0.2, "no red brick in the viewport"
    return a


def test_real_glfw_window_under_xvfb(xvfb, tmp_path):
    """Slow on purpose (3-5 s): the real app in a new process, a glfw window on Xvfb, five
    frames and a screenshot."""
    env = {**os.environ, "DISPLAY": xvfb}
    env.pop("WAYLAND_DISPLAY", None)
    out = tmp_path / "x.png"
    res = shaderplay("run", "brick", "--frames", "5", "--size", "1000x640", "--screenshot",
                     str(out), env=env)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "Traceback" not in res.stderr
    _check_screenshot(out, (1000, 640))
    assert Image.open(out).text["shaderplay:capture"] == "window"


def test_headless_backend_screenshot(tmp_path):
    out = tmp_path / "h.png"
    res = shaderplay("run", "brick", "--window", "headless", "--frames", "2", "--size",
                     "1000x640", "--screenshot", str(out))
    assert res.returncode == 0, res.stderr
    _check_screenshot(out, (1000, 640))


def test_no_display_says_so_in_one_line():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    res = shaderplay("run", "brick", env=env, timeout=60)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr
    assert "no display" in lines[0] and "shaderplay render" in lines[0] \
        and "--window headless" in lines[0]


@pytest.mark.parametrize("args, words", [
    (["run", "brick", "--window", "nosuchbackend"], ["nosuchbackend", "headless"]),
    (["run", "nosuch-effect", "--window", "headless"], ["unknown effect"]),
    (["run", "brick", "--preset", "nope", "--window", "headless"], ["no preset 'nope'"]),
    (["run", "brick", "--mesh", "/nonexistent.obj", "--window", "headless"], ["does not exist"]),
    (["run", "brick", "--window", "headless", "--screenshot", "x.jpg"], ["must end in .png"]),
])
def test_user_mistakes_are_one_message(args, words):
    res = shaderplay(*args, timeout=60)
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr
    for w in words:
        assert w in res.stderr


def test_render_never_imports_the_gui_stack(tmp_path):
    code = ("import sys; from shaderplay.cli import main; "
            f"rc = main(['render', 'brick', '--size', '32x32', '--out', r'{tmp_path / 'r.png'}']); "
            "bad = [m for m in sys.modules if m.split('.')[0] in "
            "('imgui_bundle', 'moderngl_window', 'glfw', 'pyglet')]; "
            "print(bad); sys.exit(rc or (1 if bad else 0))")
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stdout + res.stderr


def test_layout_kept_between_runs_in_the_xdg_config_folder(xvfb, tmp_path):
    """Window size and position, panel widths and which panels show are saved on exit into
    $XDG_CONFIG_HOME/shaderplay (imgui.ini too), never the working directory, and used by the
    next run (an explicit --size wins). Slow on purpose (4-7 s): three runs of the real app
    in glfw windows on Xvfb, each a new process."""
    import json

    config, work = tmp_path / "config", tmp_path / "work"
    work.mkdir()
    env = {**os.environ, "DISPLAY": xvfb, "XDG_CONFIG_HOME": str(config)}
    env.pop("WAYLAND_DISPLAY", None)

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "shaderplay.cli", "run", "brick", *args],
                              cwd=work, env=env, capture_output=True, text=True, timeout=120)

    res = run("--frames", "3")
    assert res.returncode == 0, res.stderr
    saved = config / "shaderplay" / "window.json"
    assert saved.is_file() and (config / "shaderplay" / "imgui.ini").is_file()
    assert list(work.iterdir()) == []
    data = json.loads(saved.read_text())
    assert data["size"] == [1280, 800] and data["panels"]["show_left"] is True
    # as a user leaves it: smaller, moved, a narrow left panel, no scene panel
    data.update(size=[900, 600], position=[40, 30])
    data["panels"].update(left_w=300.0, show_right=False, left_sized_by_user=True)
    saved.write_text(json.dumps(data))
    shot = tmp_path / "shot.png"
    res = run("--frames", "3", "--screenshot", str(shot))
    assert res.returncode == 0, res.stderr
    assert Image.open(shot).size == (900, 600)
    again = json.loads(saved.read_text())
    assert again["size"] == [900, 600] and again["position"] == [40, 30]
    assert again["panels"]["left_w"] == 300.0 and again["panels"]["show_right"] is False
    a = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    panel = a[300, 880]  # where the scene panel would be: the viewport's effect instead
    assert tuple(panel) != tuple(a[300, 150])
    res = run("--frames", "2", "--size", "700x500", "--screenshot", str(shot))
    assert res.returncode == 0, res.stderr
    assert Image.open(shot).size == (700, 500)
    assert list(work.iterdir()) == []


_IDLE_PROBE = r"""
import json, os, subprocess, sys, threading, time
import moderngl_window.context.glfw.window as gw

swaps = [0]
_swap = gw.Window.swap_buffers


def swap(self):
    swaps[0] += 1
    _swap(self)


gw.Window.swap_buffers = swap
from shaderplay import window

skipped = [0]  # consecutive frames skipped
_render = window.ShaderplayApp.on_render


def on_render(self, *a):
    _render(self, *a)
    skipped[0] = skipped[0] + 1 if self.frame_skipped else 0


window.ShaderplayApp.on_render = on_render


def probe():
    out = {"settled": False}
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # until the app has drawn and then skipped 5 frames
        time.sleep(0.05)
        if swaps[0] > 0 and skipped[0] >= 5:
            out["settled"] = True
            break
    n0 = swaps[0]
    time.sleep(1.5)
    out["idle"] = swaps[0] - n0
    n1 = swaps[0]
    subprocess.run(["xdotool", "mousemove", "300", "300", "mousemove", "320", "310"],
                   check=False)
    time.sleep(1.0)
    out["after_input"] = swaps[0] - n1
    print("PROBE " + json.dumps(out), flush=True)
    os._exit(0)


threading.Thread(target=probe, daemon=True).start()
from shaderplay.cli import main
sys.exit(main(["run", "brick", "--size", "900x600"]))
"""


def test_an_idle_real_window_presents_nothing_until_input(xvfb, tmp_path):
    """Slow on purpose (4-6 s): the real app in a glfw window on Xvfb. Once nothing changes it
    presents no frame at all (it used to present ten a second: 84% of a core on llvmpipe at
    1280x800), and moving the mouse over it presents frames again at once."""
    if shutil.which("xdotool") is None:
        pytest.skip("xdotool is not installed (apt-get install -y xdotool)")
    env = {**os.environ, "DISPLAY": xvfb, "XDG_CONFIG_HOME": str(tmp_path / "config")}
    env.pop("WAYLAND_DISPLAY", None)
    res = subprocess.run([sys.executable, "-c", _IDLE_PROBE], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=120)
    line = next((ln for ln in res.stdout.splitlines() if ln.startswith("PROBE ")), None)
    assert line is not None, res.stdout + res.stderr
    got = json.loads(line[6:])
    assert got["settled"], f"the idle window kept presenting frames: {got}"
    assert got["idle"] == 0, got
    assert got["after_input"] >= 1, got
