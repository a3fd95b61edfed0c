"""A still effect is drawn once and its image presented again while nothing it depends on
changes (an idle window costs the GUI only); anything that changes the image draws it again.

Driven through the real app on the headless window; asserted: whether the effect was drawn
(the renderer's render count) and the viewport's pixels.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from tests.gui_input import frames, headless_app

FIXTURE = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"


def _app(tmp_path, effect="brickcopy", watch=False, **kw):
    if effect == "brickcopy":
        shutil.copytree(FIXTURE, tmp_path / "brickcopy")
    a, wnd = headless_app(tmp_path, (1100, 720), effect=effect, watch=watch, **kw)
    a.panels.show_hud = False  # its frame-time text changes every frame, over the viewport
    frames(a, 2)
    return a, wnd


@pytest.fixture
def app(tmp_path):
    a, wnd = _app(tmp_path)
    yield a
    a.shutdown()
    wnd.destroy()


def viewport(app) -> np.ndarray:
    """The middle of the viewport (the mesh; the status messages sit along its edges)."""
    x, y, w, h = app.viewport_px
    x, y, w, h = x + w // 4, y + h // 4, w // 2, h // 2
    data = app.wnd.fbo.read(viewport=(x, y, w, h), components=3)
    return np.frombuffer(data, np.uint8).reshape(h, w, 3)


def renders(app, n=3) -> int:
    """How many times the effect was drawn in ``n`` frames."""
    before = app.renderer.render_serial
    frames(app, n)
    return app.renderer.render_serial - before


def test_an_idle_still_effect_is_drawn_once_and_shown_unchanged(app):
    img = viewport(app)
    assert renders(app, 5) == 0
    assert np.array_equal(viewport(app), img)
    assert not app.effect_redrawn


@pytest.mark.parametrize("change", ["value", "camera", "light", "background", "msaa",
                                    "wireframe", "mesh"])
def test_whatever_changes_the_image_draws_it_again(app, change):
    img = viewport(app)
    st = app.state
    if change == "value":
        st.set_value("brick_color", (0.1, 0.2, 0.9))
    elif change == "camera":
        st.scene.camera.orbit(25.0, 0.0)
    elif change == "light":
        st.scene.light.direction = (-0.6, 0.2, 0.7)
    elif change == "background":
        st.scene.background = (0.6, 0.7, 0.8)
    elif change == "msaa":
        st.msaa = 0 if st.msaa else 4
    elif change == "wireframe":
        st.wireframe = True
    elif change == "mesh":
        assert app.set_mesh("torus")
    # drawn again (twice at most: the panels' widgets hand a value typed in here back as a
    # 32-bit float), then still again
    assert 1 <= renders(app, 3) <= 2
    assert renders(app, 3) == 0
    assert not np.array_equal(viewport(app), img)


def test_a_render_elsewhere_draws_the_window_image_again(app, tmp_path):
    img = viewport(app)
    app.capture_render(tmp_path / "c.png", size=(64, 64))  # F12 renders into the output
    assert renders(app, 3) == 1
    assert np.array_equal(viewport(app), img)


def test_accurate_timing_draws_every_frame(app):
    app.state.accurate_timing = True
    assert renders(app, 3) == 3


def test_an_animated_effect_draws_every_frame(tmp_path):
    """noise (animated): every frame is drawn, none presented again (fur took 4 s here)."""
    a, wnd = _app(tmp_path, effect="noise")
    try:
        assert a.live.effect.animated
        assert renders(a, 3) == 3
    finally:
        a.shutdown()
        wnd.destroy()


def test_an_effect_can_ask_for_every_frame(app):
    type(app.live.effect).redraw_every_frame = True
    try:
        assert renders(app, 3) == 3
    finally:
        type(app.live.effect).redraw_every_frame = False


def test_a_reload_draws_the_new_program(app, tmp_path):
    img = viewport(app)
    frag = tmp_path / "brickcopy" / "brick.frag"
    text = frag.read_text()
    end = text.rindex("}")
    frag.write_text(text[:end] + "    f_color = vec4(1.0, 0.0, 1.0, 1.0);\n" + text[end:])
    app.live.reload({frag.resolve()})
    assert renders(app, 3) == 1
    assert not np.array_equal(viewport(app), img)


def test_a_running_bake_draws_every_frame(tmp_path):
    # a feeler no other test bakes with: the bake cannot come from the bake cache
    a, wnd = _app(tmp_path, effect="ao-bake", values={"feeler": 0.4321})
    try:
        assert a.live.runtime.bakes.running(), "the bake should still be running"
        assert renders(a, 2) == 2
    finally:
        a.live.runtime.bakes.cancel()
        a.shutdown()
        wnd.destroy()


def test_an_idle_window_slows_down_and_input_or_a_file_change_wakes_it(app, monkeypatch):
    import threading
    import time

    from shaderplay import window

    frames(app, 2)
    app.on_mouse_position_event(5, 5, 0, 0)  # input just now (not the fixture's frames: on a
    assert app.frame_period() == pytest.approx(1 / 60)  # loaded machine they take over 0.5 s)
    app._last_input -= 1.0  # nothing for a second
    assert app.frame_period() == window.IDLE_FRAME_PERIOD
    app.on_mouse_position_event(10, 10, 0, 0)
    assert app.frame_period() == pytest.approx(1 / 60)

    # a long idle period, cut short by wake() from another thread (what a file change does)
    app._last_input -= 1.0
    monkeypatch.setattr(window, "IDLE_FRAME_PERIOD", 30.0)
    t0 = time.perf_counter()
    threading.Timer(0.05, app.wake).start()
    app.pace(t0)
    assert time.perf_counter() - t0 < 20.0


def test_the_watcher_wakes_the_window(tmp_path):
    a, wnd = _app(tmp_path, watch=True)
    try:
        assert a.live.watcher.on_change == a.wake
    finally:
        a.shutdown()
        wnd.destroy()


def test_a_stream_of_input_does_not_spin_the_loop_past_60_hz(app):
    import time

    frames(app, 2)
    t0 = time.perf_counter()
    n = 0
    while time.perf_counter() - t0 < 0.25:  # mouse events between every frame
        t_prev = time.perf_counter()  # a frame starts; input arrives during it
        app.on_mouse_position_event(10 + n % 7, 10, 1, 0)
        app.pace(t_prev)
        n += 1
    assert n <= 0.25 * 60 + 3  # each wait took its 1/60 s


def window_pixels(app) -> np.ndarray:
    """The whole window as it would be presented (panels, HUD, viewport)."""
    w, h = app.wnd.buffer_size
    return np.frombuffer(app.wnd.fbo.read(components=3), np.uint8).reshape(h, w, 3)


def drawn(app, n: int) -> int:
    """How many of ``n`` frames were drawn and presented (not skipped)."""
    count = 0
    for _ in range(n):
        frames(app)
        count += not app.frame_skipped
    return count


def quiet(app) -> None:
    """No input for a second (the fixture's frames may have taken less)."""
    import time

    app._last_input = time.perf_counter() - 1.0


def test_an_idle_window_presents_nothing_new_until_something_changes(app):
    """An idle window used to build, draw and present the same frame ten times a second (84% of
    a core on llvmpipe for a 1280x800 window under Xvfb). A frame whose GUI draws exactly what
    the screen shows, over the same still image, is skipped now: nothing drawn or presented.
    Whatever would change a pixel (a value, a message, the window's contents lost, input) draws
    again, and what the skipped frames left on screen is what a full frame draws."""
    app.panels.show_hud = True
    frames(app, 2)
    quiet(app)
    frames(app, 2)  # the first idle frame draws and notes what it showed (on a loaded machine
    shown = window_pixels(app)  # the fixture's frames may have been idle already)
    serial, pushed = app.renderer.render_serial, app.stats.count
    for _ in range(3):
        frames(app)
        assert app.frame_skipped
    assert app.renderer.render_serial == serial and app.stats.count == pushed
    assert np.array_equal(window_pixels(app), shown)

    app.show_again()  # glfw's refresh callback, pyglet's on_expose
    frames(app)
    assert not app.frame_skipped
    assert np.array_equal(window_pixels(app), shown)  # a full frame draws the same pixels
    frames(app)
    assert app.frame_skipped

    app.state.info("a message")  # the toast appears over the viewport (imgui shows a new
    app.state.messages[-1].at += 600  # window from its second frame); it stays while tested
    assert drawn(app, 3) >= 1
    assert not np.array_equal(window_pixels(app), shown)
    assert drawn(app, 2) == 0

    app.state.set_value("specular", 0.9)  # no input event: a script, a preset loaded
    frames(app)
    assert not app.frame_skipped and app.effect_redrawn
    frames(app, 3)  # the HUD shows the new frame's timings; then the idle frames again
    assert drawn(app, 2) == 0

    app.on_mouse_position_event(40, 40, 0, 0)  # input: every frame is drawn again
    frames(app, 2)
    assert not app.frame_skipped


@pytest.mark.parametrize("opts", [{"frames": 50}, {"backend": "pygame2"}])
def test_no_frame_is_skipped_where_skipping_would_stop_the_events(tmp_path, opts):
    """A review finding: moderngl-window's pygame2/sdl2/pyqt5/tk windows read their events only
    in swap_buffers, and ``--frames N`` never waits in pace(): skipped frames stopped all input
    (the window froze once idle). Those draw every frame as before."""
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    shutil.copytree(FIXTURE, tmp_path / "brickcopy")
    wnd = Window(size=(900, 600), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(**{
        "effect": "brickcopy", "effects_dirs": [tmp_path], "watch": False, "fixed_dt": 1 / 60,
        "backend": "headless", **opts}))
    app.t = 0.0
    try:
        frames(app, 2)
        quiet(app)
        assert drawn(app, 4) == 4
    finally:
        app.shutdown()
        wnd.destroy()
