"""The window's Sweep panel, driven like a user through the app's own event handlers: its
thumbnails equal headless renders at the same size, they render a few per frame, a click takes
a thumbnail's values, Ctrl+click opens it large, and the sheet exports as a PNG."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from PIL import Image
from shaderplay.window import AppOptions, ShaderplayApp

from tests.gui_input import center, click, frames, mods

SIZE = (1200, 800)


@pytest.fixture(scope="module")
def app():
    from moderngl_window.context.headless import Window

    try:
        wnd = Window(size=SIZE, backend="egl", gl_version=(4, 1))
    except Exception as exc:  # pragma: no cover - no EGL at all
        pytest.skip(f"no headless EGL context: {exc}")
    a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brick", watch=False, fixed_dt=1 / 60, backend="headless"))
    a.t = 0.0
    frames(a, 2)
    yield a
    a.panels.sweep.release()
    a.shutdown()
    wnd.destroy()


@pytest.fixture
def panel(app, tmp_path):
    """The Sweep panel open on brick's defaults: specular (3 steps) across, lighting down."""
    app.state.reset_all()
    app.state.reset_camera()
    app.state.clock.time, app.state.clock.playing = 0.0, False
    app.state.capture_dir = tmp_path
    sw = app.panels.sweep
    sw.open, sw.thumb, sw.budget_ms = True, 48, 8.0
    sw.set_axes("specular", "lighting", lo=0.0, hi=1.0, n=3)
    app.on_mouse_position_event(5, SIZE[1] - 5, 0, 0)
    # two frames: a window imgui shows for the first time is measured in its first frame and
    # laid out in its second, and the tests click the rectangles the last frame recorded
    # (with one, a test run on its own hovered the cell left of the one it aimed at)
    frames(app, 2)
    return sw


def headless(app, session, values, size):
    """What ``shaderplay render`` draws for these values in the app's scene (the headless
    Session has its own context: the window's is made current again afterwards)."""
    from shaderplay.headless import make_current

    try:
        return session.render_array("brick", values, "sphere", app.state.scene, size, 0.0)
    finally:
        make_current(app.ctx)


def test_thumbnails_equal_headless_renders_at_the_same_size(app, panel, session):
    panel.finish()
    assert len(panel.done) == len(panel.grid) == 6
    for k in range(6):
        want = headless(app, session, panel.values_of(k), (48, 48))
        assert np.array_equal(panel.cell_pixels(k), want), k
    # the swept values are the grid's: specular across, lighting down
    assert panel.grid.swept(5) == {"specular": 1.0, "lighting": "unlit"}


def test_thumbnails_render_a_few_per_frame_and_the_viewport_keeps_drawing(app, panel):
    panel.budget_ms = 0.0  # at least one per frame, never more on a zero budget
    app.state.set_value("brick_variation", 0.5)  # a change: the grid starts over
    counts = []
    for _ in range(4):
        before = app.frame_index
        frames(app)
        assert app.frame_index == before + 1 and app.effect_ok
        counts.append(len(panel.done))
    assert counts == [1, 2, 3, 4]


def test_a_changed_value_re_renders_the_grid(app, panel, session):
    panel.finish()
    app.state.set_value("brick_color", (0.1, 0.5, 0.9))
    frames(app)
    panel.finish()
    want = headless(app, session, {**app.state.values, "specular": 0.5, "lighting": "lit"},
                    (48, 48))
    assert np.array_equal(panel.cell_pixels(1), want)


def test_hover_shows_the_values_and_changes_nothing(app, panel):
    panel.finish()
    before = dict(app.state.values)
    app.on_mouse_position_event(*center(panel.rects["sweep.1.1"]), 0, 0)
    frames(app, 2)
    assert panel.hovered == 4
    assert panel.hover_text.startswith("specular = 0.5\nlighting = unlit\n")
    assert app.state.values == before


def test_click_takes_the_thumbnails_values(app, panel):
    panel.finish()
    frames(app)
    assert app.state.values["specular"] == pytest.approx(0.3)
    click(app, *center(panel.rects["sweep.1.2"]))
    assert app.state.values["specular"] == 1.0
    assert app.state.values["lighting"] == "unlit"
    assert app.state.is_changed("specular") and app.state.is_changed("lighting")
    click(app, *center(panel.rects["sweep.0.0"]))
    assert app.state.values["specular"] == 0.0 and app.state.values["lighting"] == "lit"


def test_ctrl_click_opens_one_large_without_taking_its_values(app, panel, session):
    panel.finish()
    frames(app)
    keys = app.gui.events.keys
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    frames(app)
    click(app, *center(panel.rects["sweep.0.1"]))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    frames(app)
    assert panel.preview is not None and panel.preview["swept"] == {"specular": 0.5,
                                                                     "lighting": "lit"}
    assert app.state.values["specular"] == pytest.approx(0.3)  # not taken
    from shaderplay.captures import read_fbo

    want = headless(app, session, panel.values_of(1), (512, 512))
    assert np.array_equal(read_fbo(panel.preview["fbo"]), want)
    click(app, *center(panel.rects["sweep.preview.apply"]))
    assert app.state.values["specular"] == 0.5


def test_export_writes_the_labelled_sheet(app, panel):
    path = panel.export()
    assert path is not None and path.parent == app.state.capture_dir
    im = Image.open(path)
    meta = json.loads(im.text["shaderplay:sweep"])
    assert [a["values"] for a in meta["axes"]] == [["0", "0.5", "1"], ["lit", "unlit"]]
    x, y, w, h = meta["layout"]["cells"][1][2]
    assert (w, h) == (48, 48)
    tile = np.asarray(im.convert("RGB"))[y:y + h, x:x + w]
    assert np.array_equal(tile, panel.cell_pixels(5))
    assert im.text["shaderplay:effect"] == "brick"


def test_a_log_parameter_defaults_to_its_soft_range_spaced_logarithmically(app, panel):
    panel.set_axes("color_noise_frequency", n=4)
    frames(app)
    v = panel.grid.axes[0].values
    p = app.state.schema["color_noise_frequency"]
    assert (v[0], v[-1]) == (p.soft_min, p.soft_max)
    assert all(math.isclose(b / a, (p.soft_max / p.soft_min) ** (1 / 3), rel_tol=1e-9)
               for a, b in zip(v, v[1:], strict=False))
    assert panel.grid.rows == 1 and len(panel.grid) == 4


def test_a_closed_panel_draws_and_renders_nothing(app, panel):
    panel.finish()
    panel.open = False
    rendered = panel.rendered
    app.state.set_value("dirt_density", 0.2)  # would re-render the grid if it were open
    assert not any(k.startswith("sweep.") for k in _drawn(app, panel))
    assert panel.rendered == rendered
    panel.open = True
    assert "sweep.0.0" in _drawn(app, panel)
    assert panel.rendered > rendered


def _drawn(app, panel) -> set[str]:
    panel.rects.clear()
    frames(app)
    return set(panel.rects)
