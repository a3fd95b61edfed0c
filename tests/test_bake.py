"""Bakes (shaderplay.bake) through the fixture effect tests/fixtures/effects/bakefix: a
per-vertex height (y+1)/2 * scale baked in chunks (with a GPU probe in the job), cached on disk,
bound automatically as ``in_height``; colour = tint * height, so pixels show the result."""

from __future__ import annotations

import os
import pty
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shaderplay.bake import cache_dir
from shaderplay.scene import Camera, Scene

from tests.gui_input import center, click, frames

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "effects"
SIZE = (64, 64)


@pytest.fixture(scope="module")
def bsession():
    from shaderplay.headless import Session
    from shaderplay.registry import discover
    return Session(registry=discover([FIXTURES], entry_points=False))


def fx(s):
    return s.runtime("bakefix").effect


def render(s, mesh="plane", **values):
    scene = Scene(camera=Camera(yaw=0.0, pitch=0.0, distance=3.0), background=(0.0, 0.0, 0.0))
    # no MSAA: the plane's edge rows would be partly covered (exact values are asserted)
    return s.render_array("bakefix", values, mesh=mesh, scene=scene, size=SIZE, linear=True,
                          msaa=0)


def column(img):
    """The red channel down the middle column, bottom row first (y from -1 up to 1)."""
    return img[::-1, SIZE[0] // 2, 0]


def test_result_bound_as_vertex_attribute_and_visible(bsession):
    img = render(bsession, scale=1.0)
    col = column(img)
    lit = col[col > 0.0]
    # the plane fills the middle rows; its height goes linearly from ~0 (bottom) to ~1 (top)
    assert np.all(np.diff(lit) >= -1e-3)
    assert lit[0] < 0.2 and lit[-1] > 0.8
    assert abs(img[SIZE[1] // 2, SIZE[0] // 2, 0] - 0.5) < 0.03
    assert isinstance(fx(bsession).last[0], np.ndarray)  # headless: frame.bake blocks


def test_listed_param_rebakes_other_params_do_not(bsession):
    runs = fx(bsession).runs
    render(bsession, scale=1.0)
    n = len(runs)
    tinted = render(bsession, scale=1.0, tint=(1.0, 0.0, 0.0), delay=0.001)
    assert len(runs) == n, "a colour / unlisted change must not re-bake"
    assert tinted[..., 1].max() == 0.0
    doubled = render(bsession, scale=2.0)
    assert len(runs) == n + 1, "a listed parameter change re-bakes"
    # the GPU probe in the job carried the new scale: height doubled in the pixels
    assert abs(doubled[SIZE[1] // 2, SIZE[0] // 2, 0] - 1.0) < 0.05
    render(bsession, scale=1.0)  # back: from the disk cache, not baked again
    assert len(runs) == n + 1
    assert bsession.runtime("bakefix").bakes.states["height"].from_cache
    render(bsession, mesh="sphere", scale=1.0)  # another mesh re-bakes
    assert len(runs) == n + 2


def test_disk_cache_reloads_identical_values(bsession):
    from shaderplay.renderer import EffectRuntime

    render(bsession, scale=1.5)
    rt = bsession.runtime("bakefix")
    st = rt.bakes.states["height"]
    files = list(cache_dir().glob(f"bakefix.height.{st.key}.npz"))
    assert str(cache_dir()).startswith(os.environ["XDG_CACHE_HOME"])
    assert len(files) == 1
    fresh = EffectRuntime(bsession.renderer, type(rt.effect)(), rt.folder)
    try:
        assert fresh.build().ok
        n = len(fx(bsession).runs)
        bsession.runtimes["bakefix"], old = fresh, rt
        render(bsession, scale=1.5)
        st2 = fresh.bakes.states["height"]
        assert st2.from_cache and len(fx(bsession).runs) == n
        assert np.array_equal(st2.result, st.result)
    finally:
        bsession.runtimes["bakefix"] = old
        fresh.release()


def test_chunked_mode_progress_cancel_restart(bsession):
    r = bsession.renderer
    r.bake_mode = "chunked"
    try:
        img = render(bsession, scale=0.5, chunks=40, delay=0.02)
        st = bsession.runtime("bakefix").bakes.states["height"]
        assert st.status == "running" and fx(bsession).last[0] is None
        # while it runs the attribute is ones: the plane is drawn in the plain tint
        assert abs(img[SIZE[1] // 2, SIZE[0] // 2, 0] - 1.0) < 0.01
        # 20 ms chunks > the frame budget: exactly one chunk per frame
        c = st.chunks
        for _ in range(3):
            render(bsession, scale=0.5, chunks=40, delay=0.02)
        assert st.chunks == c + 3 and 0 < st.progress < 1 and st.eta() > 0
        render(bsession, scale=0.5, chunks=40, delay=0.02, tint=(0.5, 0.5, 0.5))
        assert bsession.runtime("bakefix").bakes.states["height"] is st  # not restarted
        bsession.runtime("bakefix").bakes.cancel("height")
        p = st.progress
        render(bsession, scale=0.5, chunks=40, delay=0.02)
        assert st.status == "cancelled" and st.progress == p and st.job.cancelled
        bsession.runtime("bakefix").bakes.restart("height")
        render(bsession, scale=0.5, chunks=40, delay=0.0)
        st = bsession.runtime("bakefix").bakes.states["height"]
        for _ in range(100):
            if st.status == "done":
                break
            render(bsession, scale=0.5, chunks=40, delay=0.0)
        assert st.status == "done"
        img = render(bsession, scale=0.5, chunks=40)
        assert abs(img[SIZE[1] // 2, SIZE[0] // 2, 0] - 0.25) < 0.03
    finally:
        r.bake_mode = "block"


def _cli(args, cache, tty):
    env = {**os.environ, "XDG_CACHE_HOME": str(cache)}
    cmd = [sys.executable, "-m", "shaderplay.cli", *args]
    if not tty:
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
        return res.returncode, res.stderr
    master, slave = pty.openpty()
    proc = subprocess.Popen(cmd, env=env, stdin=slave, stdout=slave, stderr=slave)
    os.close(slave)
    chunks = []
    while True:
        try:
            b = os.read(master, 4096)
        except OSError:
            break
        if not b:
            break
        chunks.append(b)
    os.close(master)
    return proc.wait(60), b"".join(chunks).decode(errors="replace")


def test_progress_bar_with_eta_only_on_a_terminal(tmp_path):
    args = ["render", "--effects-dir", str(FIXTURES), "bakefix", "--size", "32x32",
            "-p", "chunks=12", "-p", "delay=0.05", "-o", str(tmp_path / "a.png")]
    rc, text = _cli(args, tmp_path / "c1", tty=True)
    assert rc == 0, text
    assert "baking bakefix/height [" in text and "ETA" in text and "100%" in text
    rc, err = _cli(args, tmp_path / "c2", tty=False)
    assert rc == 0, err
    assert "baking" not in err and "ETA" not in err
    assert len(list((tmp_path / "c2" / "shaderplay" / "bakes").glob("bakefix.height.*.npz"))) == 1


@pytest.fixture
def app():
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    wnd = Window(size=(900, 600), backend="egl", gl_version=(4, 1))
    a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="bakefix", effects_dirs=[FIXTURES], watch=False, fixed_dt=1 / 60,
        backend="headless", values={"chunks": 60, "delay": 0.02, "scale": 0.75}))
    a.t = 0.0
    yield a
    a.shutdown()
    wnd.destroy()


def test_window_bakes_between_frames_with_progress_and_cancel(app):
    frames(app, 2)
    bakes = app.live.runtime.bakes
    st = bakes.states["height"]
    assert st.status == "running"
    assert "bake.progress.height" in app.panels.rects and "bake.cancel.height" in app.panels.rects
    c = st.chunks
    frames(app, 4)
    assert st.chunks == c + 4  # one 20 ms chunk a frame: the window keeps drawing
    assert 0 < st.progress < 1
    click(app, *center(app.panels.rects["bake.cancel.height"]))
    assert st.status == "cancelled"
    p = st.progress
    frames(app, 3)
    assert st.progress == p
    assert "bake.restart.height" in app.panels.rects
    app.state.values["delay"] = 0.0
    click(app, *center(app.panels.rects["bake.restart.height"]))
    for _ in range(200):
        frames(app)
        st = bakes.states.get("height")
        if st is not None and st.status == "done":
            break
    assert st.status == "done" and not st.from_cache
    frames(app)
    assert "bake.cancel.height" not in app.panels.rects
