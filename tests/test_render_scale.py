"""The window's render scale (shaderplay.render_scale): the effect drawn at 1/N of the viewport's
pixels per axis, each pixel shown as an N x N block; ``auto`` picks N from the frame time.

Asserted on the real app (headless window): the viewport's pixels are exactly the effect's
render at the smaller size, each repeated N x N times; auto coarsens on slow frames, refines on
fast ones and draws a still image sharp once the window is idle; bad --render-scale values get
one clear line."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shaderplay import render_scale as rs
from shaderplay.errors import UserError

from tests.gui_input import frames, headless_app

FIXTURE = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"


@pytest.fixture
def app(tmp_path):
    shutil.copytree(FIXTURE, tmp_path / "brickcopy")
    a, wnd = headless_app(tmp_path, (700, 460), effect="brickcopy", watch=False)
    a.panels.show_hud = False  # its text changes every frame, over the viewport
    frames(a, 2)
    yield a
    a.shutdown()
    wnd.destroy()


def viewport(app) -> np.ndarray:
    x, y, w, h = app.viewport_px
    data = app.wnd.fbo.read(viewport=(x, y, w, h), components=3)
    return np.frombuffer(data, np.uint8).reshape(h, w, 3)


def render_at(app, size) -> np.ndarray:
    """The effect through the app's own renderer at ``size``, presented 1:1 (row 0 bottom)."""
    ctx = app.ctx
    fbo = ctx.simple_framebuffer(size, components=4)
    try:
        st = app.state
        assert app.live.render(fbo, st.mesh, st.scene, size, st.clock.time)
        data = fbo.read(components=3)
    finally:
        fbo.release()
    return np.frombuffer(data, np.uint8).reshape(size[1], size[0], 3)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_each_pixel_of_the_smaller_render_fills_an_n_by_n_block(app, n):
    full = viewport(app)
    app.state.render_scale = n
    frames(app, 2)
    assert app.drawn_divisor == n
    shown = viewport(app)
    h, w = shown.shape[:2]
    small = render_at(app, rs.scaled_size((w, h), n))
    assert small.shape[:2] == (-(-h // n), -(-w // n))
    blocks = small.repeat(n, axis=0).repeat(n, axis=1)[:h, :w]
    assert np.array_equal(shown, blocks)
    assert not np.array_equal(shown, full)  # coarser, visibly: the brick edges are blocky
    app.state.render_scale = 1
    frames(app, 2)
    assert np.array_equal(viewport(app), full)


def test_parse_render_scale():
    for text, want in [("1", 1), ("1/2", 2), ("1/3", 3), ("1/4", 4), ("2", 2), ("0.5", 2),
                       ("0.25", 4), (" AUTO ", "auto")]:
        assert rs.parse_render_scale(text) == want
    for bad in ("5", "1/5", "0", "-2", "0.3", "x", "", "1/0", "nan", "inf"):
        with pytest.raises(UserError, match="--render-scale .* must be auto, 1, 1/2, 1/3 or 1/4"):
            rs.parse_render_scale(bad)


def test_a_bad_render_scale_is_one_line_and_exit_2():
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "run", "brick", "--window",
                        "headless", "--frames", "1", "--render-scale", "1/8"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert "--render-scale '1/8' must be auto, 1, 1/2, 1/3 or 1/4" in r.stderr


def test_auto_coarsens_after_slow_frames_and_tries_finer_after_fast_ones():
    a = rs.AutoScale()
    assert a.update(0.2) == 1 and a.update(0.2) == 1  # one or two slow frames: a compile
    assert a.update(0.2) == 2                          # three in a row: coarser
    for _ in range(3 * 3):
        a.update(0.2)
    assert a.divisor == 4                              # never beyond 1/4
    # between FAST_S and SLOW_S: stays
    for _ in range(100):
        assert a.update(0.035) == 4
    # fast, but the finer step would clearly be too slow (GUI 1 ms, 29 ms of it scaling:
    # 1 + 29 * (4/3)^2 = 52.6 ms is not hopeless; 29.9 ms at 1/2 with no GUI: 120 ms is)
    for _ in range(rs.FAST_FRAMES - 1):
        assert a.update(0.029, fixed_s=0.001) == 4
    assert a.update(0.029, fixed_s=0.001) == 3
    a.divisor = 2
    for _ in range(100):
        assert a.update(0.0299) == 2


def test_auto_backs_off_when_the_finer_step_is_too_slow_and_resets_once_it_holds():
    a = rs.AutoScale()
    a.divisor = 2

    def fast_until_refined() -> int:
        n = 0
        while a.divisor == 2:
            a.update(0.010)
            n += 1
        return n

    waits = []
    for _ in range(4):  # each try at full size is slow at once: the wait doubles
        waits.append(fast_until_refined())
        for _ in range(rs.SLOW_FRAMES):
            a.update(0.2)
        assert a.divisor == 2
    assert waits == [rs.FAST_FRAMES, 2 * rs.FAST_FRAMES, 4 * rs.FAST_FRAMES, 8 * rs.FAST_FRAMES]
    fast_until_refined()
    for _ in range(rs.FAST_FRAMES):  # this time full size holds: the wait is reset
        a.update(0.010)
    for _ in range(rs.SLOW_FRAMES):  # a hiccup much later: coarser again ...
        a.update(0.2)
    assert a.divisor == 2
    assert fast_until_refined() == rs.FAST_FRAMES  # ... and back after the short wait
    a.reset()
    assert a.divisor == 1


def test_auto_in_the_window(app, monkeypatch):
    """Slow frames coarsen the viewport; the still image is drawn sharp once the window idles."""
    import shaderplay.window as window

    app.state.render_scale = rs.AUTO
    frames(app, 1)
    assert app.drawn_divisor == 1
    app.state.clock.playing = True
    monkeypatch.setattr(type(app.live.effect), "animated", True, raising=False)
    for _ in range(rs.SLOW_FRAMES):  # as if the frames took 0.2 s each
        app._frame_t0 -= 0.2
        frames(app, 1)
    frames(app, 1)
    assert app.render_divisor() == 2 and app.drawn_divisor == 2
    # from here on no real frame counts as slow or fast, however busy the machine
    monkeypatch.setattr(rs, "SLOW_S", 1e9)
    monkeypatch.setattr(rs, "FAST_S", 0.0)
    monkeypatch.setattr(type(app.live.effect), "animated", False, raising=False)
    frames(app, 1)
    app.state.scene.camera.yaw += 10.0  # a change of a still image shows at once, coarse ...
    frames(app, 1)
    assert app.drawn_divisor == 2
    coarse = viewport(app)
    monkeypatch.setattr(window, "IDLE_AFTER", 0.0)
    app._last_input = app._last_draw = -1e9  # ... and once the window is idle
    frames(app, 2)
    assert app.drawn_divisor == 1  # sharp ...
    assert not np.array_equal(viewport(app), coarse)
    assert app.render_divisor() == 2  # ... while interaction would draw at 1/2 again


def test_auto_counts_a_frames_work_not_the_wait_and_skips_frames_that_do_more(app, monkeypatch,
                                                                             tmp_path):
    app.state.render_scale = rs.AUTO
    monkeypatch.setattr(type(app.live.effect), "animated", True, raising=False)
    app.state.clock.playing = True
    frames(app, 3)
    seen: list[tuple[float, float]] = []
    monkeypatch.setattr(app.auto_scale, "update",
                        lambda frame_s, fixed_s=0.0: seen.append((frame_s, fixed_s)) or 1)
    frames(app, 1)
    # as if the main loop had waited 0.3 s for the next frame (pace): not the frame's work
    app._frame_t0 -= 0.3
    app._pace_wait = 0.3
    frames(app, 1)
    assert len(seen) == 2 and seen[-1][0] < 0.3
    assert 0.0 <= seen[-1][1] <= seen[-1][0]
    # a frame that also renders something else (a render capture): its time does not count
    app.capture_render(tmp_path / "x.png")  # not the capture folder: that is the cwd
    frames(app, 2)
    assert len(seen) == 3  # the capture's frame skipped, the next one counted


def test_auto_draws_a_coarse_frame_without_multisampling_and_the_sharp_one_with_it(
        tmp_path, monkeypatch):
    """On llvmpipe multisampling costs per triangle, not per pixel, so at 1/N a mesh-heavy
    effect stayed slow: a coarse frame is drawn without MSAA (its edges
    are N x N blocks anyway); the sharp still image and a render capture keep the 4 samples.
    Seen on a white cube over black: multisampled edges have grey pixels, plain ones none."""
    import shaderplay.window as window
    from PIL import Image

    fixtures = Path(__file__).resolve().parent / "fixtures" / "effects"
    app, wnd = headless_app(fixtures, (700, 460), effect="flatfill", watch=False, msaa=4)
    try:
        app.panels.show_hud = False
        monkeypatch.setattr(rs, "SLOW_S", 1e9)  # no real frame counts as slow or fast
        monkeypatch.setattr(rs, "FAST_S", 0.0)
        app.state.render_scale = rs.AUTO
        frames(app, 2)

        def greys() -> int:
            v = viewport(app).astype(int)
            return int(((v > 8) & (v < 247)).any(axis=2).sum())

        assert app.drawn_divisor == 1 and greys() > 50     # sharp: multisampled edges
        app.auto_scale.divisor = 2
        app.state.scene.camera.yaw += 15.0                  # interaction: coarse
        frames(app, 1)
        assert app.drawn_divisor == 2 and greys() == 0      # no sample blended in
        assert app.state.msaa == 4 and app.renderer.msaa == 4  # the user's choice is kept
        app.capture_render(tmp_path / "cap.png")             # a capture: every pixel, 4x
        frames(app, 1)
        cap = np.asarray(Image.open(tmp_path / "cap.png").convert("RGB")).astype(int)
        assert ((cap > 8) & (cap < 247)).any(axis=2).sum() > 50
        monkeypatch.setattr(window, "IDLE_AFTER", 0.0)
        app._last_input = app._last_draw = -1e9               # idle: the still image, sharp
        frames(app, 2)
        assert app.drawn_divisor == 1 and greys() > 50
    finally:
        app.shutdown()
        wnd.destroy()
