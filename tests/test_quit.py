"""Esc and Ctrl+Q quit at once when nothing is unsaved, and ask first when a preset's values or
an editor tab are unsaved: quit without saving, save the files and quit, or stay (Esc again).
Driven through the app's own key and mouse events."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest
from shaderplay.window import AppOptions, ShaderplayApp

from tests.gui_input import center, click, frames, mods, run_on_display, tap

FIXTURE = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"
SIZE = (1100, 720)


@pytest.fixture
def app(tmp_path):
    from moderngl_window.context.headless import Window

    shutil.copytree(FIXTURE, tmp_path / "brickcopy")
    try:
        wnd = Window(size=SIZE, backend="egl", gl_version=(4, 1))
    except Exception as exc:  # pragma: no cover - no EGL at all
        pytest.skip(f"no headless EGL context: {exc}")
    a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brickcopy", effects_dirs=[tmp_path], watch=False, fixed_dt=1 / 60,
        backend="headless"))
    a.t = 0.0
    frames(a, 2)
    yield a
    a.shutdown()
    wnd.destroy()


def press(app, key, modifiers=None) -> None:
    """Key down, then one frame (the one at whose end the window closes if it quits)."""
    app.on_key_event(key, app.gui.events.keys.ACTION_PRESS, modifiers or mods())
    frames(app)


def press_button(app, rect: str) -> None:
    """Click a widget (a button of the question, a combo), a frame after each event."""
    x, y = center(app.panels.rects[rect])
    app.on_mouse_position_event(x, y, 0, 0)
    frames(app)
    app.on_mouse_press_event(x, y, app.wnd.mouse.left)
    frames(app)
    app.on_mouse_release_event(x, y, app.wnd.mouse.left)
    frames(app)


def type_into_brick_frag(app) -> Any:
    """Open the code editor on brick.frag, click into its text and type "/": an unsaved tab."""
    keys = app.gui.events.keys
    tap(app, keys.F4)
    frames(app, 2)
    ed = app.panels.editor
    tab = ed.select("brick.frag")
    frames(app, 2)
    x1, y1, x2, y2 = ed.rects["text"]
    click(app, x1 + 120, y1 + 30)
    tap(app, keys.SLASH, "/")
    return tab


def test_esc_quits_at_once_when_nothing_is_unsaved(app):
    assert not app.unsaved()
    press(app, app.gui.events.keys.ESCAPE)
    assert app.wnd.is_closing


def test_esc_asks_about_unsaved_preset_values(app):
    keys = app.gui.events.keys
    app.state.set_value("specular", 0.9)
    tap(app, keys.ESCAPE)
    assert not app.wnd.is_closing
    assert any("preset" in r for r in app.panels.quit_prompt)
    assert "quit.discard" in app.panels.rects and "quit.save" not in app.panels.rects
    tap(app, keys.ESCAPE)                       # Esc again: stay
    frames(app, 2)
    assert not app.panels.quit_prompt and not app.wnd.is_closing
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, keys.Q, None, mods(ctrl=True))     # Ctrl+Q asks too
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    assert app.panels.quit_prompt and not app.wnd.is_closing
    frames(app)
    click(app, *center(app.panels.rects["quit.cancel"]))
    assert not app.panels.quit_prompt and not app.wnd.is_closing
    frames(app)
    tap(app, keys.ESCAPE)
    assert app.panels.quit_prompt, "Esc after Cancel did not ask again"
    press_button(app, "quit.discard")
    assert app.wnd.is_closing


def test_esc_asks_about_unsaved_editor_tabs_and_can_save_them(app, tmp_path):
    keys = app.gui.events.keys
    tab = type_into_brick_frag(app)
    tap(app, keys.SLASH, "/")
    assert tab.dirty
    tap(app, keys.ESCAPE)                       # Esc in the editor is the editor's
    assert not app.panels.quit_prompt and not app.wnd.is_closing
    vx, vy, vw, vh = app.panels.viewport
    click(app, vx + vw / 2, vy + vh / 3)
    frames(app)
    tap(app, keys.ESCAPE)
    assert [r for r in app.panels.quit_prompt if "brick.frag" in r]
    assert not app.wnd.is_closing
    frames(app)
    press_button(app, "quit.save")
    assert app.wnd.is_closing
    assert (tmp_path / "brickcopy" / "brick.frag").read_text() == tab.text()
    assert "//" in tab.text()


CLOSE_SCRIPT = r"""
import glfw
from shaderplay.window import AppOptions, ShaderplayApp, create_window
opts = AppOptions(effect="brick", backend="glfw", watch=False, fixed_dt=1 / 60)
wnd = create_window(opts)
app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=opts)
wnd.config = app
app.ask_before_window_close()
def frame():
    wnd.use(); wnd.render(0.0, 1 / 60); wnd.swap_buffers()
frame()
app.state.set_value("specular", 0.9)
app.on_window_close_request()          # what glfw's close callback calls
frame()
print("asked", bool(app.panels.quit_prompt), "closing", bool(wnd.is_closing),
      "should_close", bool(glfw.window_should_close(wnd._window)))
app.panels.quit_prompt = []
app.state.set_value("specular", app.state.schema["specular"].default)
app.on_window_close_request()
frame()
print("closed", bool(wnd.is_closing))
"""


def test_window_close_button_asks_too(xvfb):
    r = run_on_display(CLOSE_SCRIPT, xvfb)
    assert r.returncode == 0, r.stderr
    assert "asked True closing False should_close False" in r.stdout, r.stdout + r.stderr
    assert "closed True" in r.stdout, r.stdout + r.stderr


PYGLET_CLOSE_SCRIPT = r"""
import ctypes
from pyglet.libs.x11 import xlib
from shaderplay.window import AppOptions, ShaderplayApp, create_window
opts = AppOptions(effect="brick", backend="pyglet", watch=False, fixed_dt=1 / 60)
wnd = create_window(opts)
app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=opts)
wnd.config = app
app.ask_before_window_close()
native = wnd._window

def close_button():
    # What a window manager sends for the title bar's close button: WM_PROTOCOLS/WM_DELETE_WINDOW.
    d = native._x_display
    ev = xlib.XEvent()
    ev.xclient.type = xlib.ClientMessage
    ev.xclient.window = native._window
    ev.xclient.message_type = xlib.XInternAtom(d, b"WM_PROTOCOLS", 0)
    ev.xclient.format = 32
    ev.xclient.data.l[0] = xlib.XInternAtom(d, b"WM_DELETE_WINDOW", 0)
    ev.xclient.data.l[1] = xlib.CurrentTime
    xlib.XSendEvent(d, native._window, 0, xlib.NoEventMask, ctypes.byref(ev))
    xlib.XSync(d, 0)
    native.dispatch_events()

def frame():  # as run_loop: no swap once the frame closed the window
    wnd.use(); wnd.render(0.0, 1 / 60)
    if not wnd.is_closing:
        wnd.swap_buffers()

frame()
app.state.set_value("specular", 0.9)
close_button()
frame()
print("asked", bool(app.panels.quit_prompt), "closing", bool(wnd.is_closing),
      "has_exit", bool(native.has_exit))
app.panels.quit_prompt = []
app.state.set_value("specular", app.state.schema["specular"].default)
close_button()
frame()
print("closed", bool(wnd.is_closing))
"""


def test_pyglet_close_button_asks_too(xvfb):
    """The same with the pyglet backend, through a real WM_DELETE_WINDOW client message: the
    window stays open and asks while a value is unsaved, and closes once nothing is."""
    r = run_on_display(PYGLET_CLOSE_SCRIPT, xvfb)
    assert r.returncode == 0, r.stderr
    assert "asked True closing False has_exit False" in r.stdout, r.stdout + r.stderr
    assert "closed True" in r.stdout, r.stdout + r.stderr


def test_esc_with_a_combo_open_closes_nothing_but_the_popup(app):
    """Esc while the Presets combo's list is open: the app stays (it quit 1.5-3 s later, found
    by the QA pass; an open combo or menu does not claim the keyboard)."""
    press_button(app, "preset.combo")
    frames(app)
    from imgui_bundle import imgui

    app.gui.make_current()
    assert imgui.is_popup_open("", imgui.PopupFlags_.any_popup), "the combo did not open"
    press(app, app.gui.events.keys.ESCAPE)
    frames(app, 3)
    assert not app.wnd.is_closing and not app.panels.quit_prompt
    app.gui.make_current()
    assert not imgui.is_popup_open("", imgui.PopupFlags_.any_popup), "Esc left the list open"
    press(app, app.gui.events.keys.ESCAPE)  # with the popup gone, Esc quits as before
    assert app.wnd.is_closing


def test_deleting_the_current_preset_leaves_its_values_unsaved(app):
    """The values stay, so a quit asks (it quit at once: the deleted preset still counted as
    the saved state; found by the second QA pass)."""
    st = app.state
    st.set_value("specular", 0.75)
    assert st.save_preset("qa-delete-me") and not st.dirty
    assert st.delete_preset("qa-delete-me")
    assert st.preset is None and st.values["specular"] == 0.75 and st.dirty
    app.on_key_event(app.gui.events.keys.Q, app.gui.events.keys.ACTION_PRESS, mods(ctrl=True))
    frames(app)
    assert not app.wnd.is_closing and any("preset" in r for r in app.panels.quit_prompt)


def test_choosing_a_preset_or_effect_with_unsaved_values_asks_first(app):
    """The values were thrown away without a word (found by the second QA pass; no undo):
    now a question, Esc or Cancel keeps them, Discard switches."""
    st, keys = app.state, app.gui.events.keys
    st.set_value("specular", 0.2)
    assert st.save_preset("qa-target")
    st.set_value("specular", 0.9)  # unsaved
    for kind, name in (("preset", "qa-target"), ("effect", "brick")):
        app.panels.switch_to(kind, name)
        frames(app, 2)
        assert "switch.discard" in app.panels.rects and app.panels.switch_prompt
        press(app, keys.ESCAPE)  # Esc: stay, values kept
        frames(app, 2)
        assert app.panels.switch_prompt is None and not app.wnd.is_closing
        assert st.values["specular"] == 0.9 and st.effect_name == "brickcopy"
    app.panels.switch_to("preset", "qa-target")
    frames(app, 2)
    press_button(app, "switch.discard")
    assert st.preset == "qa-target" and st.values["specular"] == pytest.approx(0.2)
    assert not st.dirty
    app.panels.switch_to("preset", "qa-target")  # nothing unsaved: no question
    frames(app)
    assert app.panels.switch_prompt is None


def test_the_hud_names_a_mesh_file_without_its_path(app, tmp_path):
    """A long path widened the HUD over the side panel (second QA pass): the file's name."""
    deep = tmp_path / ("a-long-folder-name-" * 4) / "deeper" / "still-deeper"
    deep.mkdir(parents=True)
    mesh = deep / "tetra.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    assert app.state.set_mesh(str(mesh))
    frames(app, 3)
    x1, _, x2, _ = app.panels.rects["hud"]
    vx, _, vw, _ = app.panels.viewport
    assert x2 <= vx + vw and x2 - x1 < 300, app.panels.rects["hud"]


def test_a_mesh_file_loaded_once_is_offered_again_in_the_mesh_combo(app, tmp_path):
    """Going back to a loaded file meant retyping its path (second QA pass): files loaded in
    the session are listed under the built-ins, the latest first."""
    files = []
    for i in (1, 2):
        f = tmp_path / f"tetra{i}.obj"
        f.write_text(f"v 0 0 0\nv {i} 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
        assert app.set_mesh(str(f))
        files.append(str(f.resolve()))
    assert app.set_mesh("sphere") and app.state.recent_meshes == files[::-1]
    frames(app, 2)
    press_button(app, "mesh.combo")
    frames(app)
    click(app, *center(app.panels.rects["mesh.recent.1"]))  # the older one: tetra1
    frames(app, 2)
    assert app.state.mesh.source.endswith("tetra1.obj") and app.state.mesh.face_count == 4
    assert app.state.recent_meshes == files  # now the latest


def test_loaded_mesh_files_are_offered_again_in_the_next_run(tmp_path, monkeypatch):
    """The mesh combo's 'files loaded' is kept in $XDG_CONFIG_HOME/shaderplay/window.json with
    the layout: the next run offers them again (latest first); a file deleted since is dropped,
    and a broken entry in the file is ignored."""
    from moderngl_window.context.headless import Window

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    shutil.copytree(FIXTURE, tmp_path / "brickcopy")

    def run():
        wnd = Window(size=SIZE, backend="egl", gl_version=(4, 1))
        a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
            effect="brickcopy", effects_dirs=[tmp_path], watch=False, fixed_dt=1 / 60,
            backend="headless", persist=True))
        a.t = 0.0
        frames(a, 2)
        return a, wnd

    files = []
    for i in (1, 2, 3):
        f = tmp_path / f"tetra{i}.obj"
        f.write_text(f"v 0 0 0\nv {i} 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
        files.append(str(f.resolve()))
    a, wnd = run()
    for f in files:
        assert a.set_mesh(f)
    a.shutdown()
    wnd.destroy()
    saved = tmp_path / "config" / "shaderplay" / "window.json"
    assert json.loads(saved.read_text())["recent_meshes"] == files[::-1]

    Path(files[1]).unlink()  # gone since
    data = json.loads(saved.read_text())
    data["recent_meshes"].append(42)  # edited by hand
    saved.write_text(json.dumps(data))
    a, wnd = run()
    try:
        assert a.state.recent_meshes == [files[2], files[0]]
        press_button(a, "mesh.combo")
        frames(a)
        click(a, *center(a.panels.rects["mesh.recent.1"]))  # tetra1, from the first run
        frames(a, 2)
        assert a.state.mesh.source.endswith("tetra1.obj") and a.state.mesh.face_count == 4
    finally:
        a.shutdown()
        wnd.destroy()
    assert json.loads(saved.read_text())["recent_meshes"] == [files[0], files[2]]


def test_enter_answers_the_questions_with_their_marked_button(app, tmp_path):
    """Enter did nothing in the questions (QA): it now presses the button marked "(Enter)",
    always one that keeps the work: save the files and quit when editor tabs are unsaved, else
    stay (as Esc) -- in the unsaved-values question too. Keypad Enter the same."""
    st, keys = app.state, app.gui.events.keys
    st.set_value("specular", 0.2)
    assert st.save_preset("enter-target")
    st.set_value("specular", 0.9)
    app.panels.switch_to("preset", "enter-target")
    frames(app, 2)
    assert app.panels.switch_prompt
    tap(app, keys.ENTER)
    frames(app)
    assert app.panels.switch_prompt is None and st.values["specular"] == 0.9  # kept
    assert st.dirty and not app.wnd.is_closing
    tap(app, keys.ESCAPE)                       # only preset values at stake: Enter stays
    assert app.panels.quit_prompt
    frames(app)
    tap(app, keys.NUMPAD_ENTER)
    frames(app)
    assert not app.panels.quit_prompt and not app.wnd.is_closing and st.dirty
    app.panels.switch_to("preset", "enter-target")
    frames(app, 2)
    press_button(app, "switch.discard")         # the values go only by the button
    assert st.preset == "enter-target" and not st.dirty
    # files unsaved: Enter saves them and quits (nothing else is left to lose)
    tab = type_into_brick_frag(app)
    tap(app, keys.ESCAPE)                       # leaves the text
    frames(app)
    tap(app, keys.ESCAPE)                       # asks
    assert any("brick.frag" in r for r in app.panels.quit_prompt)
    frames(app)
    press(app, keys.ENTER)
    assert app.wnd.is_closing
    assert (tmp_path / "brickcopy" / "brick.frag").read_text() == tab.text()
    assert "/" in tab.text() and not tab.dirty


def test_two_windows_closed_in_turn_keep_every_mesh_file_in_load_order(tmp_path, monkeypatch):
    """Two windows open at once, each loading files; whichever closes last, the next run offers
    every file latest load first (before, the last window's files went first and the other's
    after the older ones)."""
    import time

    from moderngl_window.context.headless import Window

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    shutil.copytree(FIXTURE, tmp_path / "brickcopy")
    files = []
    for i in (1, 2, 3, 4):
        f = tmp_path / f"tetra{i}.obj"
        f.write_text(f"v 0 0 0\nv {i} 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
        files.append(str(f.resolve()))

    def run():
        wnd = Window(size=(640, 480), backend="egl", gl_version=(4, 1))
        a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
            effect="brickcopy", effects_dirs=[tmp_path], watch=False, fixed_dt=1 / 60,
            backend="headless", persist=True))
        a.t = 0.0
        return a, wnd

    def close(a, wnd):
        wnd.use()
        a.shutdown()
        wnd.destroy()

    for first_to_close in ("a", "b"):
        (tmp_path / "config").exists() and shutil.rmtree(tmp_path / "config")
        a, wa = run()
        b, wb = run()
        for app, wnd, f in ((a, wa, files[0]), (b, wb, files[1]), (a, wa, files[2]),
                            (b, wb, files[3])):
            wnd.use()
            assert app.set_mesh(f)
            time.sleep(0.01)
        order = [(a, wa), (b, wb)] if first_to_close == "a" else [(b, wb), (a, wa)]
        for app, wnd in order:
            close(app, wnd)
        c, wc = run()
        try:
            assert c.state.recent_meshes == files[::-1], first_to_close
        finally:
            close(c, wc)


def test_a_window_json_with_wild_load_times_still_saves(tmp_path, monkeypatch):
    """Hand-edited or synced window.json: a 400-digit time, one far in the future, a string:
    the layout is still written and no file is pinned first for ever."""
    import time

    from shaderplay import layout

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    files = []
    for i in range(3):
        f = tmp_path / f"m{i}.obj"
        f.write_text("v 0 0 0\n")
        files.append(str(f))
    data = {"recent_meshes": files[:2],
            "recent_mesh_times": {files[0]: 10 ** 400, files[1]: 1e300, "x": "soon"}}
    path = tmp_path / "config" / "shaderplay" / "window.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(data))

    class Panels:
        left_w = right_w = 300.0
        editor_frac = 0.4
        show_left = show_right = show_hud = show_editor = left_sized_by_user = True

    later = time.time() + 1.0  # a load of this run, after "now": it comes first
    layout.save(Panels(), None, window_geometry=False, mesh_loads={files[2]: later})
    saved = json.loads(path.read_text())
    assert saved["recent_meshes"] == [files[2], files[1], files[0]]
