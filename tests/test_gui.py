"""GUI behaviour of the interactive app, driven like a user through the app's own event handlers.

The app (``app.window.ShaderplayApp``) runs in a moderngl-window *headless* window; every input
goes through ``on_mouse_*`` / ``on_key_event`` / ``on_unicode_char_entered`` exactly as a real
backend would call them (the Dear ImGui test engine deadlocks inside a moderngl-window loop).
Widgets are found through the item rectangles the panels record, keyed by parameter id.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shaderplay.presets import user_preset_dir
from shaderplay.window import AppOptions, ShaderplayApp

from tests.gui_input import center, click, escape_gui, frames, mods, tap, type_text  # noqa: F401

ROOT = Path(__file__).resolve().parents[1]
SIZE = (1000, 640)


# --- driving the app -----------------------------------------------------------------------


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
    a.shutdown()
    wnd.destroy()


@pytest.fixture
def fresh(app):
    """The app on brick with default values, camera and an idle GUI."""
    if app.state.effect_name != "brick":
        assert app.open_effect("brick")
    app.state.reset_all()
    app.state.preset = None
    app.state.bind(app.live)
    app.state.reset_camera()
    app.state.wireframe = False
    app.state.clock.time, app.state.clock.playing = 0.0, False
    app.on_mouse_position_event(5, SIZE[1] - 5, 0, 0)
    escape_gui(app)
    frames(app, 2)
    return app


def ctrl_click(app: ShaderplayApp, x: float, y: float) -> None:
    keys = app.gui.events.keys
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    frames(app)
    click(app, x, y)
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    frames(app)


def type_into(app: ShaderplayApp, pid: str, text: str, at: float = 0.5) -> None:
    """Ctrl+click the widget of ``pid`` (at a fraction of its width), select all, type, Enter."""
    keys = app.gui.events.keys
    for _ in range(40):  # scroll the panel until the slider is inside the window
        x1, y1, x2, y2 = app.panels.rects[pid]
        if 40 < y1 and y2 < app.wnd.size[1] - 40:
            break
        app.on_mouse_position_event(x1 + 3, min(max(y1, 100), app.wnd.size[1] - 100), 0, 0)
        app.on_mouse_scroll_event(0, -1 if y2 >= app.wnd.size[1] - 40 else 1)
        frames(app)
    ctrl_click(app, x1 + (x2 - x1) * at, (y1 + y2) / 2)
    assert app.gui.io.want_text_input, f"Ctrl+click on {pid} did not open text entry"
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, keys.A, None, mods(ctrl=True))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    type_text(app, text)
    tap(app, keys.ENTER)
    frames(app, 2)


def viewport_pixels(app: ShaderplayApp) -> np.ndarray:
    from shaderplay.captures import read_fbo

    return read_fbo(app.wnd.fbo, app.viewport_px).astype(np.int16)


# --- parameters ----------------------------------------------------------------------------


def test_every_parameter_gets_a_widget_with_a_stable_id(fresh):
    assert fresh.panels.drawn == [p.id for p in fresh.state.schema]
    assert all(fresh.panels.rects[p.id][2] > fresh.panels.rects[p.id][0]
               for p in fresh.state.schema)


def test_drag_on_slider_changes_parameter_and_pixels(fresh):
    app = fresh
    before = viewport_pixels(app)
    x1, y1, x2, y2 = app.panels.rects["specular"]
    cy = (y1 + y2) / 2
    left = app.wnd.mouse.left
    app.on_mouse_position_event(x1 + 3, cy, 0, 0)
    frames(app)
    app.on_mouse_press_event(x1 + 3, cy, left)
    frames(app)
    for i in range(1, 9):
        app.on_mouse_drag_event(x1 + 3 + (x2 - x1) * i / 8, cy, 0, 0)
        frames(app)
    app.on_mouse_release_event(x2 + 40, cy, left)
    frames(app, 2)
    assert app.state.values["specular"] == pytest.approx(1.0)
    assert app.state.is_changed("specular")
    after = viewport_pixels(app)
    assert np.abs(after - before).max() > 20, "the drag did not change the rendered image"
    # the drag started on a widget: the camera must not have moved
    default = app.live.effect.default_camera
    assert (app.state.scene.camera.yaw, app.state.scene.camera.pitch) == default[:2]


@pytest.mark.parametrize("frac", [0.25, 0.5, 0.75])
def test_log_slider_maps_position_logarithmically(fresh, frac):
    """Pressing a log slider at a fraction of its width gives lo * (hi/lo)^fraction (a linear
    mapping there gives lo + (hi - lo) * fraction: 10x off at the middle of [0.1, 40])."""
    app = fresh
    p = app.state.schema["edge_frequency"]
    assert p.log
    lo, hi = p.soft_min if p.soft_min is not None else p.min, p.soft_max
    app.panels.force_open = True  # the Noise section
    try:
        frames(app, 2)
        _drag_slider_to(app, "edge_frequency", frac)
    finally:
        app.panels.force_open = None
    got = app.state.values["edge_frequency"]
    t = math.log(got / lo) / math.log(hi / lo)  # the position the value sits at, log-mapped
    assert t == pytest.approx(frac, abs=0.06), (got, t)


def _drag_slider_to(app, pid: str, frac: float) -> None:
    for _ in range(40):  # scroll the panel until the slider is inside the window
        x1, y1, x2, y2 = app.panels.rects[pid]
        if 40 < y1 and y2 < app.wnd.size[1] - 40:
            break
        app.on_mouse_position_event(x1 + 3, min(max(y1, 100), app.wnd.size[1] - 100), 0, 0)
        app.on_mouse_scroll_event(0, -1 if y2 >= app.wnd.size[1] - 40 else 1)
        frames(app)
    cy = (y1 + y2) / 2
    left = app.wnd.mouse.left
    # imgui's grab: the value's position runs over the width less the grab's size
    x = x1 + (x2 - x1) * frac
    app.on_mouse_position_event(x1 + 3, cy, 0, 0)
    frames(app)
    app.on_mouse_press_event(x1 + 3, cy, left)
    frames(app)
    for i in range(1, 5):
        app.on_mouse_drag_event(x1 + 3 + (x - x1 - 3) * i / 4, cy, 0, 0)
        frames(app)
    app.on_mouse_release_event(x, cy, left)
    frames(app, 2)


def test_symlink_loops_and_non_utf8_names_among_user_presets(fresh):
    """They crashed the first frame (a loop) and imgui (an undecodable name): now they are left
    out of the preset list, every other preset stays, and frames keep coming."""
    import os

    d = user_preset_dir("brick")
    d.mkdir(parents=True, exist_ok=True)
    made = [d / "loop-a.json", d / "loop-b.json", d / "dangling.json"]
    os.symlink(d / "loop-b.json", made[0])
    os.symlink(d / "loop-a.json", made[1])
    os.symlink(d / "gone.json", made[2])
    raw = os.path.join(os.fsencode(d), b"caf\xe9-\xff.json")
    with open(raw, "w") as f:
        f.write('{"effect": "brick", "schema": 1, "values": {}}')
    good = d / "fine.json"
    good.write_text('{"effect": "brick", "schema": 1, "values": {"specular": 0.9}}')
    try:
        fresh.state._presets_cache = None
        names = [p.name for p in fresh.state.presets()]
        assert "fine" in names and not {"loop-a", "loop-b", "dangling"} & set(names)
        assert all(n.encode("utf-8") for n in names)
        frames(fresh, 3)  # the preset combo draws every listed name
        assert fresh.state.load_preset("fine") and fresh.state.values["specular"] == 0.9
    finally:
        for p in [*made, good]:
            p.unlink()
        os.unlink(raw)
        fresh.state._presets_cache = None


def test_ctrl_click_and_typing_sets_exact_value(fresh):
    type_into(fresh, "specular", "0.625")
    assert fresh.state.values["specular"] == 0.625


def test_typed_value_outside_hard_range_is_clamped(fresh):
    type_into(fresh, "specular", "5")  # soft range == hard range [0, 1]
    assert fresh.state.values["specular"] == 1.0
    type_into(fresh, "brick_pct", "3", at=0.2)  # vector drag, first component, hard max 1
    assert fresh.state.values["brick_pct"][0] == 1.0


def test_soft_range_slider_accepts_typed_values_up_to_the_hard_range(fresh):
    app = fresh
    assert app.open_effect("gloss")
    frames(app, 3)
    p = app.state.schema["specular_strength"]
    assert (p.soft_max, p.max) == (2.0, 4.0)
    type_into(app, "specular_strength", "3")
    assert app.state.values["specular_strength"] == 3.0  # beyond the slider, inside the range
    type_into(app, "specular_strength", "9")
    assert app.state.values["specular_strength"] == 4.0  # clamped to the hard range
    type_into(app, "shininess", "5000")  # log slider, hard max 2048
    assert app.state.values["shininess"] == 2048.0
    # the texture picker draws thumbnails of the gloss maps
    assert app._thumbs, "no texture thumbnail was registered"


def test_a_typed_slider_value_is_saved_as_typed(fresh):
    """imgui edits float32: a typed 0.765 arrived as 0.7649999856948853 and was saved so in the
    preset (a QA finding). The value is the same float32, written as the user typed it."""
    app = fresh
    type_into(app, "specular", "0.765")
    assert app.state.values["specular"] == 0.765
    type_into(app, "brick_pct", "0.81", at=0.15)  # a vector's first component
    assert app.state.values["brick_pct"][0] == 0.81
    app.state.save_preset("typed")
    text = (user_preset_dir("brick") / "typed.json").read_text()
    assert '"specular": 0.765' in text, text
    for number in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", text):
        assert len(number.lstrip("-").split("e")[0]) <= 11, f"{number} in {text}"


def test_reset_button_and_reset_all(fresh):
    app = fresh
    app.state.set_value("specular", 0.8)
    app.state.set_value("brick_color", (0.1, 0.2, 0.3))
    frames(app, 2)
    click(app, *center(app.panels.rects["reset.specular"]))
    assert app.state.values["specular"] == 0.3
    assert app.state.values["brick_color"] == (0.1, 0.2, 0.3)
    click(app, *center(app.panels.rects["reset_all"]))
    assert app.state.values == app.state.schema.defaults()


def test_keyboard_focus_on_a_widget_does_not_move_the_camera(fresh):
    app = fresh
    keys = app.gui.events.keys
    ctrl_click(app, *center(app.panels.rects["specular"]))
    assert app.gui.io.want_text_input
    yaw = app.state.scene.camera.yaw
    tap(app, keys.LEFT)
    tap(app, keys.SPACE, " ")
    assert app.state.scene.camera.yaw == yaw
    assert not app.state.clock.playing
    tap(app, keys.ESCAPE)
    click(app, *center(app.panels.viewport[:2] + (app.panels.viewport[0] + 50,
                                                  app.panels.viewport[1] + 50)))
    tap(app, keys.LEFT)
    assert app.state.scene.camera.yaw != yaw
    tap(app, keys.SPACE, " ")
    assert app.state.clock.playing


def test_viewport_drag_orbits_and_wheel_zooms(fresh):
    app = fresh
    cam = app.state.scene.camera
    vx, vy, vw, vh = app.panels.viewport
    x, y = vx + vw / 2, vy + vh / 2
    left = app.wnd.mouse.left
    app.on_mouse_position_event(x, y, 0, 0)
    frames(app)
    app.on_mouse_press_event(x, y, left)
    frames(app)
    app.on_mouse_drag_event(x + 50, y + 20, 50, 20)
    app.on_mouse_release_event(x + 50, y + 20, left)
    frames(app)
    assert (cam.yaw, cam.pitch) != app.live.effect.default_camera[:2]
    d = cam.distance
    app.on_mouse_scroll_event(0, 1)
    assert cam.distance < d
    # a drag over a panel does nothing to the camera
    yaw = cam.yaw
    px, py = 100, 300
    app.on_mouse_position_event(px, py, 0, 0)
    frames(app)
    app.on_mouse_press_event(px, py, left)
    frames(app)
    app.on_mouse_drag_event(px + 80, py, 80, 0)
    app.on_mouse_release_event(px + 80, py, left)
    frames(app)
    assert cam.yaw == yaw


# --- presets --------------------------------------------------------------------------------


def test_save_preset_load_back_and_render_identically_with_the_cli(fresh, tmp_path):
    app = fresh
    st = app.state
    wanted = {"brick_color": (0.2, 0.4, 0.9), "brick_size": (0.2, 0.1), "antialias": False,
              "lighting": "unlit", "specular": 0.55, "brick_pct": (0.8, 0.7)}
    for k, v in wanted.items():
        st.set_value(k, v)
    frames(app, 2)
    assert st.dirty
    # Save as... -> name -> Enter, through the GUI
    click(app, *center(app.panels.rects["preset.saveas"]))
    frames(app, 2)
    keys = app.gui.events.keys
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, keys.A, None, mods(ctrl=True))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    type_text(app, "blue-test")
    tap(app, keys.ENTER)
    frames(app, 2)
    path = user_preset_dir("brick") / "blue-test.json"
    assert path.is_file(), [m.text for m in st.messages]
    data = json.loads(path.read_text())
    assert data["effect"] == "brick" and data["schema"] == 1
    assert set(data["values"]) == set(wanted)  # only what differs from the defaults
    assert st.preset == "blue-test" and not st.dirty

    saved = dict(st.values)
    st.reset_all()
    st.set_value("specular", 0.1)
    assert st.dirty
    assert st.load_preset("blue-test")
    assert st.values == saved and not st.dirty

    # pixels: the app's render capture == `shaderplay render brick --preset blue-test`
    ours = tmp_path / "shaderplay.png"
    assert app.capture_render(ours, size=(192, 160)) == ours
    cli = tmp_path / "cli.png"
    res = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "brick", "--preset",
                          "blue-test", "--size", "192x160", "--out", str(cli)],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    a, b = np.asarray(Image.open(ours)), np.asarray(Image.open(cli))
    assert a.shape == b.shape == (160, 192, 3)
    assert np.array_equal(a, b)
    meta = Image.open(ours).text
    assert meta["shaderplay:effect"] == "brick" and meta["shaderplay:preset"] == "blue-test"
    assert json.loads(meta["shaderplay:params"])["specular"] == "0.55"


def test_rename_and_delete_user_preset(fresh):
    st = fresh.state
    st.set_value("specular", 0.9)
    assert st.save_preset("to-rename")
    assert st.rename_preset("to-rename", "renamed")
    names = {p.name: p for p in st.presets()}
    assert "renamed" in names and "to-rename" not in names and names["renamed"].user
    assert st.preset == "renamed"
    assert not st.rename_preset("default", "x")  # built-ins are read-only
    assert st.delete_preset("renamed")
    assert "renamed" not in {p.name for p in st.presets()}
    assert not st.delete_preset("aliased")


def test_corrupt_preset_shows_message_and_changes_nothing(fresh):
    app, st = fresh, fresh.state
    d = user_preset_dir("brick")
    d.mkdir(parents=True, exist_ok=True)
    (d / "broken.json").write_text('{"effect": "brick", "values": {"specular": 0.5,')
    (d / "badvals.json").write_text(json.dumps(
        {"effect": "brick", "schema": 1, "values": {"specular": 7, "nonsense": 1}}))
    st.set_value("specular", 0.42)
    before = dict(st.values)
    assert not st.load_preset("broken")
    assert st.values == before
    assert "not valid JSON" in st.preset_error
    assert not st.load_preset("badvals")
    assert st.values == before
    assert "specular" in st.preset_error and "nonsense" in st.preset_error
    frames(app, 2)  # the message is drawn, nothing raises
    assert st.last_message.level == "error"
    assert st.preset is None


# --- scene, time, captures ------------------------------------------------------------------


def test_bad_mesh_file_keeps_current_mesh(fresh, tmp_path):
    app = fresh
    bad = tmp_path / "broken.obj"
    bad.write_text("this is not a mesh\n")
    mesh = app.state.mesh
    app.panels.mesh_path = str(bad)
    click(app, *center(app.panels.rects["mesh.load"]))
    assert app.state.mesh is mesh
    assert app.state.mesh_error
    assert app.set_mesh("torus") and app.state.mesh.name == "torus"
    assert not app.set_mesh(str(tmp_path / "missing.obj"))
    assert app.state.mesh.name == "torus" and "does not exist" in app.state.mesh_error
    assert app.set_mesh("sphere")


def test_wireframe_overlay_draws_over_the_effect(fresh):
    app = fresh
    before = viewport_pixels(app)
    tap(app, app.gui.events.keys.W)
    assert app.state.wireframe
    frames(app, 2)
    after = viewport_pixels(app)
    changed = (np.abs(after - before).max(axis=2) > 40).mean()
    assert 0.01 < changed < 0.9
    tap(app, app.gui.events.keys.W)
    assert not app.state.wireframe


def test_time_play_pause_and_fixed_step(fresh):
    app = fresh
    assert app.open_effect("noise")  # animated (brick's time stands still)
    frames(app, 2)
    clock = app.state.clock
    tap(app, app.gui.events.keys.SPACE, " ")
    assert clock.playing
    t0 = clock.time
    frames(app, 6)
    assert clock.time == pytest.approx(t0 + 6 / 60)
    clock.speed = 2.0
    frames(app, 3)
    assert clock.time == pytest.approx(t0 + 12 / 60)
    tap(app, app.gui.events.keys.SPACE, " ")
    assert not clock.playing
    clock.speed = 1.0
    assert app.open_effect("brick")


def test_captures_render_window_and_sequence(fresh, tmp_path):
    app = fresh
    app.state.capture_dir = tmp_path
    tap(app, app.gui.events.keys.F12)
    renders = sorted(tmp_path.glob("brick-0*.png"))
    assert len(renders) == 1
    im = Image.open(renders[0])
    assert im.size == app.viewport_px[2:]
    assert im.text["shaderplay:capture"] == "render"
    assert set(json.loads(im.text["shaderplay:params"])) == set(app.state.schema.params)
    tap(app, app.gui.events.keys.F12, None, mods(shift=True))
    wins = sorted(tmp_path.glob("brick-window-*.png"))
    assert len(wins) == 1 and Image.open(wins[0]).size == SIZE
    # QA: it recorded the window's size, so `render --from` it drew the effect at 1280x800,
    # not the view the user saw: the view's size now (the window's beside it), as F12's
    win = Image.open(wins[0]).text
    vw, vh = app.viewport_px[2:]
    assert win["shaderplay:size"] == f"{vw}x{vh}" == im.text["shaderplay:size"]
    assert win["shaderplay:window_size"] == f"{SIZE[0]}x{SIZE[1]}"
    app.state.sequence_frames, app.state.sequence_fps = 4, 10.0
    app.state.clock.time = 1.0
    app.start_sequence()
    frames(app, 6)
    seq = sorted(next(tmp_path.glob("brick-seq*")).glob("*.png"))
    assert len(seq) == 4
    times = [float(Image.open(p).text["shaderplay:time"]) for p in seq]
    assert times == pytest.approx([1.0, 1.1, 1.2, 1.3])


def test_switching_effects_releases_the_old_runtime(fresh):
    import moderngl

    app = fresh
    old = app.live.runtime
    progs = list(old.programs.values())
    assert app.open_effect("gloss")
    frames(app, 2)
    assert all(isinstance(p.mglo, moderngl.InvalidObject) for p in progs)
    assert app.panels.drawn == [p.id for p in app.state.schema]
    assert app.open_effect("brick")
    assert not app.open_effect("no-such-effect")
    assert app.state.effect_name == "brick"
    assert "no-such-effect" in app.state.last_message.text


def test_hud_records_timings(fresh):
    app = fresh
    app.state.accurate_timing = True
    frames(app, 4)
    app.state.accurate_timing = False
    s = app.stats
    assert s.count > 4 and s.mean("gl", 3) > 0 and s.mean("gui", 3) > 0
    assert s.mean("overhead", 3) >= 0


def test_capture_rerenders_from_its_png(fresh, tmp_path):
    """An F12 capture after orbiting, panning, zooming and moving the light: `render --from`
    the PNG gives the same pixels (camera target, light, MSAA and time are in its metadata)."""
    st = fresh.state
    st.set_value("brick_color", (0.2, 0.5, 0.3))
    st.scene.camera.orbit(47.25, -13.5)
    st.scene.camera.pan(0.07, -0.03)
    st.scene.camera.zoom(1.13)
    st.scene.light.direction = (-0.3, 0.8, 0.2)
    st.clock.time = 2.25
    st.msaa = 2
    ours = tmp_path / "capture.png"
    assert fresh.capture_render(ours, size=(150, 110)) == ours
    res = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "--from", str(ours),
                          "--out", str(tmp_path / "again.png")],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    a, b = np.asarray(Image.open(ours)), np.asarray(Image.open(tmp_path / "again.png"))
    assert a.shape == (110, 150, 3) and np.array_equal(a, b)
    st.msaa = 4


def test_parameter_labels_fit_their_column(fresh):
    """Every effect's labels are shown in full: the label column is as wide as the longest."""
    from imgui_bundle import imgui

    app = fresh
    for name in ("brick", "silhouette", "warped-noise", "gloss"):
        assert app.open_effect(name)
        frames(app, 2)
        longest = max(imgui.calc_text_size(p.label).x for p in app.state.schema)
        assert app.panels.label_w >= longest
        assert app.panels.left_w >= app.panels.label_w + 200  # room for the widgets
    assert app.open_effect("brick")
    frames(app, 2)


def test_time_stands_still_for_an_effect_that_does_not_animate(fresh):
    app = fresh
    st = app.state
    st.clock.playing = True
    t0 = st.clock.time
    frames(app, 5)
    assert not app.effect_animated() and st.clock.time == t0
    assert app.open_effect("noise")
    frames(app, 5)
    assert app.effect_animated() and st.clock.time > t0
    assert app.open_effect("brick")
    st.clock.playing = False
    frames(app, 2)


def test_light_direction_fields_are_labelled_and_typed_into(fresh):
    """Three labelled drags (x, y, z): Ctrl+click types an exact value."""
    app = fresh
    keys = app.gui.events.keys
    assert {"light.0", "light.1", "light.2"} <= set(app.panels.rects)
    ctrl_click(app, *center(app.panels.rects["light.1"]))
    assert app.gui.io.want_text_input
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, keys.A, None, mods(ctrl=True))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    type_text(app, "-0.25")
    tap(app, keys.ENTER)
    frames(app, 2)
    assert app.state.scene.light.direction[1] == pytest.approx(-0.25)
    app.state.reset_light()


def test_save_as_dialog_esc_cancels_and_a_refused_name_keeps_the_field(fresh):
    """Second QA pass: after "must be 1-64 letters..." the name field lost the keyboard (the next
    keys went nowhere), and Esc did not cancel the dialogs (nor quit the app)."""
    app, st = fresh, fresh.state
    keys = app.gui.events.keys
    st.set_value("specular", 0.42)
    frames(app, 2)

    def open_dialog():
        click(app, *center(app.panels.rects["preset.saveas"]))
        frames(app, 2)
        app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
        tap(app, keys.A, None, mods(ctrl=True))
        app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))

    open_dialog()
    type_text(app, "-bad")  # must start with a letter or digit
    tap(app, keys.ENTER)  # refused: the dialog stays, the field keeps the keyboard
    frames(app, 2)
    assert "preset.name" in app.panels.rects and st.preset is None
    for _ in range(4):
        tap(app, keys.BACKSPACE)
    type_text(app, "good-name")
    tap(app, keys.ENTER)
    frames(app, 2)
    assert st.preset == "good-name", [m.text for m in st.messages]

    st.set_value("specular", 0.43)
    open_dialog()
    type_text(app, "never-saved")
    tap(app, keys.ESCAPE)
    frames(app, 3)
    assert (user_preset_dir("brick") / "never-saved.json").exists() is False
    app.gui.make_current()
    from imgui_bundle import imgui
    assert not imgui.is_popup_open("", imgui.PopupFlags_.any_popup)
    assert not app.wnd.is_closing and st.preset == "good-name" and st.dirty


def test_frame_time_peaks_keep_spikes_and_old_buckets():
    """The performance plot's points (FrameStats.peaks): each the slowest frame of its bucket;
    buckets aligned to the frame number, so a new frame leaves older points as they were."""
    from shaderplay.window import FrameStats

    s = FrameStats(n=10)
    for i in range(23):  # wrapped twice: frames 13..22 are in the ring
        s.push(frame=float(i), cpu=100.0 if i == 17 else 1.0)
    xs, ys = s.peaks(("frame", "cpu"), 1)
    assert xs.tolist() == list(range(13, 23)) and ys[0].tolist() == list(range(13, 23))
    xs, ys = s.peaks(("frame", "cpu"), 4)  # buckets 12-15 (partly gone), 16-19, 20-23 (so far)
    assert ys[0].tolist() == [15.0, 19.0, 22.0] and ys[1].tolist() == [1.0, 100.0, 1.0]
    assert xs.tolist() == [13.5, 17.5, 21.5]
    s.push(frame=23.0, cpu=1.0)
    xs2, ys2 = s.peaks(("frame", "cpu"), 4)
    assert ys2[1].tolist() == [1.0, 100.0, 1.0] and ys2[0].tolist() == [15.0, 19.0, 23.0]
    assert FrameStats().peaks(("frame",), 3)[1].shape == (1, 0)


def test_the_performance_plot_draws_a_point_per_two_pixels_and_its_spike(fresh, monkeypatch):
    """A full ring of 300 frames in a ~300 px plot: at most one point per 2 px, and the one
    slow frame among them still at its height."""
    import shaderplay.gui as gui_mod
    from imgui_bundle import imgui

    app = fresh
    for i in range(app.stats.n):
        app.stats.push(frame=200.0 if i == 150 else 16.0, cpu=5.0)
    drawn: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    widths: list[float] = []
    real = gui_mod.implot.plot_line

    def plot_line(label, xs, ys, *a, **k):
        drawn[label] = (np.array(xs), np.array(ys))
        widths.append(imgui.get_content_region_avail().x)
        return real(label, xs, ys, *a, **k)

    monkeypatch.setattr(gui_mod.implot, "plot_line", plot_line)
    real_section = gui_mod.Panels._section

    def only(open_label):  # every section closed but one (the window is 640 px tall)
        def section(self, label, default_open=True):
            imgui.set_next_item_open(label == open_label if open_label else default_open)
            return imgui.collapsing_header(label, 0)
        return section

    app.panels.show_right = True
    try:
        monkeypatch.setattr(gui_mod.Panels, "_section", only("Performance"))
        frames(app, 2)
    finally:
        monkeypatch.setattr(gui_mod.Panels, "_section", only(None))  # as a first start shows
        frames(app, 1)
        monkeypatch.setattr(gui_mod.Panels, "_section", real_section)
    assert set(drawn) >= {"frame", "cpu"}
    xs, ys = drawn["frame"]
    assert 10 < len(xs) <= app.panels.right_w / 2 + 2 and np.all(np.diff(xs) > 0)
    assert ys.max() == 200.0 and np.median(ys) == 16.0


def test_a_key_right_after_a_click_into_a_text_field_only_types(fresh):
    """QA (a real window on a 1 fps effect): clicking the mesh path field and typing "w" at once
    typed it *and* toggled the wireframe -- the key came before imgui had seen the click. Keys
    after a click on the panels now wait for imgui's answer; after a click elsewhere on the
    panels (no text field) they still act, a frame or two later."""
    app = fresh
    keys = app.gui.events.keys
    app.panels.mesh_path = ""  # (an earlier test's path)
    frames(app)
    x, y = center(app.panels.rects["mesh.path"])
    app.on_mouse_position_event(x, y, 0, 0)
    frames(app)
    wire = app.state.wireframe
    app.on_mouse_press_event(x, y, app.wnd.mouse.left)   # no frame between the click and "w"
    app.on_mouse_release_event(x, y, app.wnd.mouse.left)
    app.on_key_event(keys.W, keys.ACTION_PRESS, mods())
    app.on_unicode_char_entered("w")
    app.on_key_event(keys.W, keys.ACTION_RELEASE, mods())
    frames(app, 4)
    assert app.state.wireframe == wire, "the 'w' typed into the field toggled the wireframe"
    assert app.panels.mesh_path == "w"
    escape_gui(app)
    app.panels.mesh_path = ""
    frames(app, 2)
    # a click on a panel's empty space, then W at once: the shortcut still works
    x1, y1, x2, y2 = app.panels.rects["reset_all"]
    ex, ey = x2 + 40, (y1 + y2) / 2
    app.on_mouse_position_event(ex, ey, 0, 0)
    frames(app)
    app.on_mouse_press_event(ex, ey, app.wnd.mouse.left)
    app.on_mouse_release_event(ex, ey, app.wnd.mouse.left)
    app.on_key_event(keys.W, keys.ACTION_PRESS, mods())
    app.on_key_event(keys.W, keys.ACTION_RELEASE, mods())
    frames(app, 4)
    assert app.state.wireframe != wire, "W after a click on the panel did nothing"
    app.state.wireframe = wire


def test_keys_typed_on_a_slow_animated_effect_arrive_at_the_guis_rate(fresh):
    """QA: on fur at ~1 fps a typed mesh path arrived one character a frame (a minute for 38
    characters): imgui takes about one input a frame. While typed keys wait in its queue and a
    frame of the effect is slow, the effect is presented again instead of drawn (at least once
    a second), so the keys arrive in GUI-only frames; then it draws again."""
    app = fresh
    keys = app.gui.events.keys
    assert app.open_effect("noise")
    app.state.clock.playing = True
    app.panels.mesh_path = ""
    frames(app, 3)
    click(app, *center(app.panels.rects["mesh.path"]))
    assert app.gui.events.want_text_input
    app._draw_cost, app.effect_redrawn = 0.5, False  # as if a frame of it took half a second
    text = "abcdefghij"
    for ch in text:  # typed faster than the frames
        key = getattr(keys, ch.upper())
        app.on_key_event(key, keys.ACTION_PRESS, mods())
        app.on_unicode_char_entered(ch)
        app.on_key_event(key, keys.ACTION_RELEASE, mods())
    drawn = []
    for _ in range(40):
        frames(app)
        drawn.append(app.effect_redrawn)
        if app.panels.mesh_path == text:
            break
    assert app.panels.mesh_path == text
    assert not any(drawn[:-1]), f"the effect was drawn while keys waited: {drawn}"
    frames(app, 3)
    assert app.effect_redrawn  # no backlog: the animated effect draws again
    escape_gui(app)
    app.panels.mesh_path = ""
    app.state.clock.playing = False
    assert app.open_effect("brick")


def test_keys_typed_after_a_frame_over_a_second_wait_for_no_draw(fresh):
    """The hold measured a second from the *start* of the last draw: with frames over 1 s (fur
    on a loaded machine: bench_typing.py printed 11-12 s for 10 keys) every frame drew again.
    A second from its end now."""
    import time as _t

    app = fresh
    keys = app.gui.events.keys
    assert app.open_effect("noise")
    app.state.clock.playing = True
    app.panels.mesh_path = ""
    frames(app, 3)
    click(app, *center(app.panels.rects["mesh.path"]))
    for ch in "abcdef":
        key = getattr(keys, ch.upper())
        app.on_key_event(key, keys.ACTION_PRESS, mods())
        app.on_unicode_char_entered(ch)
        app.on_key_event(key, keys.ACTION_RELEASE, mods())
    # as if the last draw took 1.5 s and ended 0.1 s ago
    app._draw_cost, app._last_draw = 1.5, _t.perf_counter() - 1.6
    app.effect_redrawn = False
    frames(app)
    assert not app.effect_redrawn, "a frame over a second drew again while keys waited"
    frames(app, 8)
    assert app.panels.mesh_path == "abcdef"
    escape_gui(app)
    app.panels.mesh_path = ""
    app.state.clock.playing = False
    assert app.open_effect("brick")
