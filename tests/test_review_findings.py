"""Review of the reload helper, still frames, pacing and the resolve pass (2026-12-18): each
test is a bug a user could meet, driven through the real app on the headless window."""

from __future__ import annotations

import time

import numpy as np

from tests.gui_input import frames, run_on_display
from tests.test_reload_helper import (
    MAGENTA,
    app,  # noqa: F401 - the fixture
    centre,
    frag,
    run_until,
    save,
    with_colour,
)


def test_turning_watching_off_while_the_helper_compiles_does_not_spin_or_lose_the_save(
        app, tmp_path):  # noqa: F811
    save(frag(tmp_path), with_colour(frag(tmp_path).read_text(), "1.0, 0.0, 1.0"))
    run_until(app, lambda: app.live.warming, what="the helper to start")
    job = app.live._warming[2]
    app.set_watching(False)  # the Watch checkbox, while the helper still compiles
    deadline = time.monotonic() + 60
    while job.proc.poll() is None and time.monotonic() < deadline:
        frames(app)
        time.sleep(0.01)
    frames(app, 2)
    # not stuck "compiling": the window paces itself as usual (before: the finished job made
    # pace() return at once, every frame, and the window ran flat out until watching came back)
    assert not app.live.warming
    app.pace(time.perf_counter())  # a wake-up the save left pending
    t0 = time.perf_counter()
    app.pace(t0)
    assert time.perf_counter() - t0 >= 0.9 / 60
    # the save is not lost: watching on again applies it
    app.set_watching(True)
    run_until(app, lambda: np.array_equal(centre(app), MAGENTA), what="the deferred save")


def test_reading_the_multisampled_output_mid_frame_leaves_the_output_bound(session):
    """Frame.read() of a multisampled output resolves it (since today with a shader pass of
    ours, before with glBlitFramebuffer, which put the bound framebuffer back). A plugin that
    reads and then draws with its own moderngl calls (``frame.program``: "for what a draw
    method doesn't cover") must still draw into the output, in the default state."""
    from pathlib import Path

    from shaderplay.headless import Session
    from shaderplay.registry import discover
    from shaderplay.renderer import Frame
    from shaderplay.scene import Camera, Scene

    fx = Session(discover([Path(__file__).resolve().parent / "fixtures" / "effects"],
                          entry_points=False))
    r, size = fx.renderer, (64, 64)
    r.msaa = 4
    rt = fx.runtime("flatfill")
    mesh = fx.mesh("cube")
    frame = Frame(r, rt, rt.schema.defaults(), r.gpu_mesh(mesh),
                  Scene(camera=Camera(yaw=30.0, pitch=20.0, distance=6.0)), size, 0.0,
                  r.output_target(size))
    frame.clear(color=(0.0, 0.0, 0.0, 1.0))
    assert frame.read()[..., :3].max() == 0.0
    assert r.ctx.fbo is frame.output.fbo
    assert tuple(r.ctx.viewport) == (0, 0, *size)
    # the plugin's own draw of the mesh after the read
    prog = frame.program("main")
    frame.mesh.vao(prog, "triangles").render()
    assert frame.read()[..., 0].max() == 1.0, "the raw draw went somewhere else"


PYGLET_IDLE_SCRIPT = r"""
import threading, time
from pyglet.libs.x11 import xlib
from shaderplay.window import AppOptions, ShaderplayApp, create_window
opts = AppOptions(effect="brick", backend="pyglet", watch=False, fixed_dt=1 / 60)
wnd = create_window(opts)
app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=opts)
wnd.config = app
native = wnd._window

def frame():
    wnd.use(); wnd.render(0.0, 1 / 60); wnd.swap_buffers()

def move():  # the pointer moves over the window (a second X connection, as a user's mouse)
    d = xlib.XOpenDisplay(None)
    xlib.XWarpPointer(d, 0, native._window, 0, 0, 0, 0, 321, 234)
    xlib.XFlush(d); xlib.XCloseDisplay(d)

for _ in range(5):
    frame()
app._last_input -= 5  # nothing for seconds: the window idles at 10 Hz
frame()
print("period", app.frame_period())
t0 = time.perf_counter()
threading.Timer(0.02, move).start()
app.pace(t0)
print("waited_ms", round((time.perf_counter() - t0) * 1e3))
"""


def test_pyglet_input_ends_an_idle_wait_at_once(xvfb):
    """glfw's wait wakes on input; pyglet's wait slept the whole idle period (100 ms) with the
    mouse moving, its events dispatched only at the next swap."""
    r = run_on_display(PYGLET_IDLE_SCRIPT, xvfb)
    assert r.returncode == 0, r.stderr
    assert "period 0.1" in r.stdout, r.stdout + r.stderr
    waited = int(r.stdout.split("waited_ms")[1])
    assert waited < 70, r.stdout
