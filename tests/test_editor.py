"""Errors in the window and the built-in editor, driven through the app's own event handlers.

The app runs headless on a temporary copy of the frozen brick fixture (``--effects-dir``), with
file watching on: every change below is a real file on disk and goes through the same watcher
as an external editor. Nothing here touches the real effects' files.
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from shaderplay.shaders import display_path
from shaderplay.window import AppOptions, ShaderplayApp

from tests.gui_input import click, escape_gui, frames, mods, tap

FIXTURE = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"
SIZE = (1100, 720)
DARKER = ("vec4(color * v_light_intensity, 1.0)", "vec4(color * v_light_intensity * 0.5, 1.0)")
BAD = ("vec3 color = mix(", "vec3 color = undefined_thing + mix(")


def save_atomic(path: Path, text: str) -> None:
    """Write a temporary file, then rename it over the target (what vim and sed -i do)."""
    tmp = path.parent / f".{path.name}.ext.tmp"
    tmp.write_text(text)
    os.replace(tmp, path)


def line_of(path: Path, needle: str) -> int:
    return next(i for i, ln in enumerate(path.read_text().splitlines(), 1) if needle in ln)


def wait_until(app: ShaderplayApp, cond, timeout: float = 5.0, what: str = "") -> None:
    """Render frames until ``cond()`` holds."""
    deadline = time.perf_counter() + timeout
    while time.perf_counter() < deadline:
        frames(app)
        if cond():
            return
        time.sleep(0.003)
    raise AssertionError(f"timed out waiting for {what or cond}")


def settle(app: ShaderplayApp, seconds: float = 0.35) -> None:
    deadline = time.perf_counter() + seconds
    while time.perf_counter() < deadline:
        frames(app)
        time.sleep(0.005)


def click_into_text(app, path: Path, x: float = 120) -> Any:
    """Select ``path``'s tab and click into its text (``x`` from its left edge, on line 3's
    height): the text has the keyboard. Returns the tab."""
    ed = app.panels.editor
    tab = ed.select(path)
    frames(app, 2)
    x1, y1, x2, y2 = ed.rects["text"]
    click(app, x1 + x, y1 + 30)
    return tab


def pixels(app: ShaderplayApp) -> np.ndarray:
    """The middle of the viewport as shown (below the error strip, above the message toast)."""
    from shaderplay.captures import read_fbo

    px = read_fbo(app.wnd.fbo, app.viewport_px).astype(np.int16)
    h, w = px.shape[:2]
    return px[int(h * 0.4):int(h * 0.75), int(w * 0.2):int(w * 0.8)]


def ctrl_s(app: ShaderplayApp) -> None:
    keys = app.gui.events.keys
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, keys.S, None, mods(ctrl=True))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))


@pytest.fixture(scope="module")
def env(tmp_path_factory):
    from moderngl_window.context.headless import Window

    root = tmp_path_factory.mktemp("fx")
    fx = root / "brickcopy"
    shutil.copytree(FIXTURE, fx)
    try:
        wnd = Window(size=SIZE, backend="egl", gl_version=(4, 1))
    except Exception as exc:  # pragma: no cover - no EGL at all
        pytest.skip(f"no headless EGL context: {exc}")
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brickcopy", effects_dirs=[root], watch=True, fixed_dt=1 / 60,
        backend="headless"))
    app.t = 0.0
    frames(app, 2)
    yield app, fx
    app.shutdown()
    wnd.destroy()


@pytest.fixture
def fresh(env):
    """The app with the fixture's original files, no errors, the editor open, time paused."""
    app, fx = env
    changed = False
    for f in FIXTURE.iterdir():
        if f.is_file() and (fx / f.name).read_bytes() != f.read_bytes():
            save_atomic(fx / f.name, f.read_text())
            changed = True
    if changed:
        wait_until(app, lambda: not app.live.errors and app.live.watcher.poll() == set(),
                   what="the restored fixture to reload")
    ed = app.panels.editor
    for t in ed.tabs:
        if t.theirs is not None:
            ed.resolve(t, keep_mine=False)
        if t.dirty:
            t.load(t.disk_text)
    app.state.clock.time, app.state.clock.playing = 0.0, False
    app.panels.show_editor = True
    app.panels.show_hud = False
    escape_gui(app)
    settle(app, 0.1)
    assert not app.live.errors
    return app, fx


# --- the error display --------------------------------------------------------------------


def test_bad_edit_shows_located_error_keeps_pixels_good_save_clears(fresh):
    app, fx = fresh
    before = pixels(app)
    frag = fx / "brick.frag"
    good = frag.read_text()
    save_atomic(frag, good.replace(*BAD))
    wait_until(app, lambda: app.live.errors, what="the compile error")
    line = line_of(frag, "undefined_thing")
    head = f"{display_path(frag)}:{line}: "
    (err,) = app.effect_errors()
    assert err.headline().startswith(head) and "undefined_thing" in err.message
    frames(app, 2)
    # the viewport's red strip: file:line: message, then the source line
    strip = app.panels.overlay_lines
    assert strip[0].startswith(head) and "undefined_thing" in strip[1] and f"{line} |" in strip[1]
    # the editor's tab of that file carries a marker at the line
    tab = app.panels.editor.tab(frag)
    assert tab.errors and tab.markers == ((line, err.message),)
    # the last good shader keeps running: same pixels
    assert np.array_equal(pixels(app), before)
    # the next good save clears the error and the new shader is on screen
    save_atomic(frag, good.replace(*DARKER))
    wait_until(app, lambda: not app.live.errors, what="the fix")
    frames(app, 2)
    assert app.panels.overlay_lines == [] and tab.markers == ()
    assert pixels(app).mean() < before.mean() * 0.8


def test_error_inside_an_include_points_at_the_include(fresh):
    app, fx = fresh
    inc = fx / "brick.glsl"
    save_atomic(inc, inc.read_text().replace("return floor(x) * p", "return flor(x) * p"))
    wait_until(app, lambda: app.live.errors, what="the include's error")
    frames(app, 2)
    line = line_of(inc, "flor(x)")
    assert app.panels.overlay_lines[0].startswith(f"{display_path(inc)}:{line}: ")
    assert "flor(x)" in app.panels.overlay_lines[1]
    assert app.panels.editor.tab(inc).markers[0][0] == line
    assert app.panels.editor.tab(fx / "brick.frag").markers == ()


def test_effect_py_error_shows_traceback_and_notes_after_the_fix(fresh):
    app, fx = fresh
    py = fx / "effect.py"
    good = py.read_text()
    save_atomic(py, good + "\nraise RuntimeError('plugin broke')\n")
    wait_until(app, lambda: app.live.errors, what="the plugin error")
    frames(app, 2)
    (err,) = app.effect_errors()
    assert err.kind == "python" and "plugin broke" in err.message
    assert err.file == display_path(py) and err.line == len(good.splitlines()) + 2
    assert f'line {err.line}, in <module>' in err.traceback
    assert "raise RuntimeError('plugin broke')" in err.traceback
    assert app.panels.overlay_lines[0].startswith(f"{display_path(py)}:{err.line}: ")
    assert app.panels.editor.tab(py).markers[0][0] == err.line
    # fixed, with a new parameter: recovers, and the note says so
    fixed = good.replace("    params = [", "    params = [\n        Float('extra', 0.25),", 1)
    save_atomic(py, fixed)
    wait_until(app, lambda: not app.live.errors, what="the fixed plugin")
    assert any("new parameter 'extra'" in n for n in app.live.notes)
    assert "new parameter 'extra'" in app.state.last_message.text
    assert "extra" in app.state.values


def test_f5_reloads_and_watch_toggle_stops_watching(fresh):
    app, fx = fresh
    n = app.live.reload_count
    tap(app, app.gui.events.keys.F5)
    assert app.live.reload_count == n + 1
    app.set_watching(False)
    try:
        frag = fx / "brick.frag"
        save_atomic(frag, frag.read_text().replace(*BAD))
        settle(app)
        assert app.live.reload_count == n + 1 and not app.live.errors
    finally:
        app.set_watching(True)
    wait_until(app, lambda: app.live.errors, what="the deferred change")


# --- the built-in editor ------------------------------------------------------------------


def test_editor_tabs_cover_the_effects_files(fresh):
    app, fx = fresh
    ed = app.panels.editor
    labels = [t.label for t in ed.tabs]
    assert labels[:3] == ["brick.vert", "brick.frag", "brick.glsl"]
    assert labels[-1] == "effect.py" and "glsl/lighting.glsl" in labels
    assert {t.path for t in ed.tabs} == set(app.live.watch_files()) - {
        p for p in app.live.watch_files() if p.suffix == ".json"}
    tab = ed.tab(fx / "brick.frag")
    assert tab.text() == (fx / "brick.frag").read_text() and not tab.dirty
    assert tab.editor.get_language_name().lower() == "glsl"
    assert ed.tab(fx / "effect.py").editor.get_language_name().lower() == "python"


def test_ctrl_s_saves_atomically_and_the_watcher_reloads_once(fresh):
    app, fx = fresh
    ed = app.panels.editor
    frag = fx / "brick.frag"
    ed.select(frag)
    frames(app, 2)
    before = pixels(app)
    tab = ed.current_tab
    assert tab.path == frag.resolve()
    ino = os.stat(frag).st_ino
    tab.edit(tab.text().replace(*DARKER))
    frames(app)
    assert tab.dirty and DARKER[1] not in frag.read_text()
    n, saves = app.live.reload_count, ed.saves
    ctrl_s(app)
    assert ed.saves == saves + 1
    assert frag.read_text() == tab.text() and not tab.dirty
    assert os.stat(frag).st_ino != ino, "not written through a rename"
    assert not list(fx.glob(".*.tmp")), "the temporary file was left behind"
    wait_until(app, lambda: app.live.reload_count > n, what="the watcher's reload")
    ev = app.live.last_event
    assert ev.ok and ev.changed == {frag.resolve()}
    settle(app)
    assert app.live.reload_count == n + 1, "the save reloaded more than once"
    assert pixels(app).mean() < before.mean() * 0.8


def test_typing_in_the_editor_goes_to_the_editor_not_the_shortcuts(fresh):
    app, fx = fresh
    ed = app.panels.editor
    click_into_text(app, fx / "brick.frag")
    assert ed.focused and app.gui.io.want_capture_keyboard
    tab = ed.current_tab
    keys = app.gui.events.keys
    cam = app.state.scene.camera
    yaw, wire = cam.yaw, app.state.wireframe
    tap(app, keys.SPACE, " ")
    tap(app, keys.W, "w")
    tap(app, keys.F, "f")
    assert not app.state.clock.playing, "Space toggled play while typing in the editor"
    assert app.state.wireframe == wire and cam.yaw == yaw
    assert tab.dirty
    line = tab.editor.get_line_text(tab.editor.get_main_cursor_position().line)
    assert " wf" in line
    # the file on disk is untouched until Ctrl+S
    assert (fx / "brick.frag").read_text() == (FIXTURE / "brick.frag").read_text()


def test_external_change_updates_an_unmodified_tab(fresh):
    app, fx = fresh
    tab = app.panels.editor.tab(fx / "brick.frag")
    new = (fx / "brick.frag").read_text() + "// edited elsewhere\n"
    save_atomic(fx / "brick.frag", new)
    wait_until(app, lambda: tab.text() == new, what="the tab to follow the file")
    assert not tab.dirty and tab.theirs is None


def test_external_change_to_a_dirty_tab_asks_and_keeps_the_edits(fresh):
    app, fx = fresh
    ed = app.panels.editor
    frag = fx / "brick.frag"
    tab = ed.tab(frag)
    mine = tab.text() + "// mine\n"
    tab.edit(mine)
    theirs = frag.read_text() + "// theirs\n"
    save_atomic(frag, theirs)
    wait_until(app, lambda: tab.theirs is not None, what="the conflict")
    frames(app, 2)
    assert tab.text() == mine and tab.dirty, "the external change clobbered the edits"
    assert "keep" in ed.rects and "theirs" in ed.rects, "the conflict prompt is not shown"
    # "Keep mine": the text stays, still unsaved; the file stays theirs
    click(app, *_center(ed.rects["keep"]))
    assert tab.theirs is None and tab.text() == mine and tab.dirty
    assert frag.read_text() == theirs
    # another external change: this time "Load theirs"
    theirs2 = theirs + "// theirs again\n"
    save_atomic(frag, theirs2)
    wait_until(app, lambda: tab.theirs is not None, what="the second conflict")
    frames(app, 2)
    click(app, *_center(ed.rects["theirs"]))
    assert tab.text() == theirs2 and not tab.dirty


def _center(r) -> tuple[float, float]:
    return ((r[0] + r[2]) / 2, (r[1] + r[3]) / 2)


def test_keys_reach_the_viewport_after_the_editor_closes(fresh):
    """F4 (close) with the text focused, then W and Space work, through the real key path;
    F4 twice (open, close) likewise; with the editor open, a click in the 3D view gives the
    keyboard back to the shortcuts too."""
    app, fx = fresh
    ed, st, keys = app.panels.editor, app.state, app.gui.events.keys

    def focus_editor() -> None:
        x1, y1, x2, y2 = ed.rects["text"]
        click(app, x1 + 120, y1 + 30)
        assert ed.focused and app.gui.io.want_capture_keyboard

    def shortcuts_work() -> None:
        wire, playing = st.wireframe, st.clock.playing
        tap(app, keys.W, "w")
        tap(app, keys.SPACE, " ")
        assert st.wireframe != wire, "W did nothing"
        assert st.clock.playing != playing, "Space did nothing"
        tap(app, keys.W, "w")
        tap(app, keys.SPACE, " ")

    focus_editor()
    tap(app, keys.F4)
    assert not app.panels.show_editor
    shortcuts_work()
    tap(app, keys.F4)                      # F4 twice: open (the editor takes the keyboard) ...
    assert app.panels.show_editor
    tap(app, keys.F4)                      # ... and close
    assert not app.panels.show_editor
    shortcuts_work()
    tap(app, keys.F4)
    focus_editor()
    vx, vy, vw, vh = app.panels.viewport
    click(app, vx + vw / 2, vy + vh / 3)   # into the 3D view
    frames(app)
    assert not ed.focused
    shortcuts_work()
    assert not any(t.dirty for t in ed.tabs), "a shortcut key was typed into the editor"


def test_esc_in_the_editor_closes_its_find_bar_then_gives_the_keyboard_back(fresh):
    """Esc with the text focused did nothing (QA): now the first Esc closes the find bar when
    Ctrl+F opened it (the editor's own), the next gives the keyboard back to the viewport's
    shortcuts with the editor still open, and only then does Esc ask about quitting."""
    app, fx = fresh
    ed, st, keys = app.panels.editor, app.state, app.gui.events.keys
    click_into_text(app, fx / "brick.frag")
    tap(app, keys.SLASH, "/")  # an unsaved edit: quitting asks
    assert ed.focused and ed.current_tab.dirty
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, keys.F, None, mods(ctrl=True))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    frames(app, 2)
    tap(app, keys.ESCAPE)                   # closes the find bar: still typing in the editor
    frames(app, 2)
    assert ed.focused and app.panels.show_editor and not app.panels.quit_prompt
    tap(app, keys.ESCAPE)                   # leaves the text
    frames(app, 2)
    assert not ed.focused and app.panels.show_editor and not app.panels.quit_prompt
    assert not app.gui.io.want_capture_keyboard
    wire = st.wireframe
    tap(app, keys.W, "w")
    assert st.wireframe != wire, "W did not reach the viewport after Esc"
    tap(app, keys.ESCAPE)                   # now Esc is the app's: it asks (a tab is unsaved)
    assert any("brick.frag" in r for r in app.panels.quit_prompt)
    assert not app.wnd.is_closing
    tap(app, keys.ESCAPE)
    frames(app, 2)
    assert not app.panels.quit_prompt and not app.wnd.is_closing


def _ctrl(app, key, shift: bool = False) -> None:
    keys = app.gui.events.keys
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    tap(app, key, None, mods(ctrl=True, shift=shift))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    frames(app)


def test_ctrl_z_undoes_a_word_at_a_time_and_ctrl_y_redoes_it(fresh):
    """Ctrl+Z undid one character per press (QA): typed text is undone a word at a time
    (the word and the space or symbols after it), an Enter or a click is a step of its own,
    and Ctrl+Y / Ctrl+Shift+Z redo the same steps; the file goes back to clean."""
    from tests.gui_input import type_text

    app, fx = fresh
    keys = app.gui.events.keys
    tab = click_into_text(app, fx / "brick.frag", x=600)  # the end of line 3 (#include ...)
    row = tab.editor.get_main_cursor_position().line
    start, lines = tab.editor.get_line_text(row), tab.editor.get_line_count()

    def line() -> str:
        return tab.editor.get_line_text(row)

    type_text(app, " abc def")
    tap(app, keys.ENTER)
    type_text(app, "x1")
    assert line() == start + " abc def" and tab.dirty
    _ctrl(app, keys.Z)                      # "x1" on the new line
    assert tab.editor.get_line_text(row + 1).strip() == ""
    _ctrl(app, keys.Z)                      # the Enter
    assert tab.editor.get_line_count() == lines and line() == start + " abc def"
    _ctrl(app, keys.Z)
    assert line() == start + " abc "
    _ctrl(app, keys.Z)
    assert line() == start + " "
    _ctrl(app, keys.Z)
    assert line() == start and not tab.dirty
    _ctrl(app, keys.Y)
    assert line() == start + " "
    _ctrl(app, keys.Z, shift=True)          # Ctrl+Shift+Z redoes too
    assert line() == start + " abc "


def test_esc_with_several_cursors_is_the_editors(fresh):
    """Esc with several cursors makes them one (the widget's own), and does not leave the text;
    the next Esc does."""
    app, fx = fresh
    ed, keys = app.panels.editor, app.gui.events.keys
    tab = click_into_text(app, fx / "brick.frag")
    tab.editor.select_all_occurrences_of("vec3")
    frames(app, 2)
    assert tab.editor.get_number_of_cursors() > 1 and ed.focused
    tap(app, keys.ESCAPE)
    frames(app, 2)
    assert tab.editor.get_number_of_cursors() == 1 and ed.focused
    tap(app, keys.ESCAPE)
    frames(app, 2)
    assert not ed.focused and not app.panels.quit_prompt


def test_esc_after_the_find_bar_was_closed_by_its_button_leaves_the_text(fresh):
    """The find bar closed another way (its own close button, here the widget's call): the next
    Esc leaves the text at once (the bar's state is read from the widget's window, not guessed
    from Ctrl+F)."""
    app, fx = fresh
    ed, keys = app.panels.editor, app.gui.events.keys
    tab = click_into_text(app, fx / "brick.frag")
    _ctrl(app, keys.F)
    frames(app, 2)
    assert ed.find_bar_open()
    tab.editor.close_find_replace_window()
    frames(app, 2)
    assert not ed.find_bar_open()
    x1, y1, x2, y2 = ed.rects["text"]
    click(app, x1 + 120, y1 + 60)
    assert ed.focused
    tap(app, keys.ESCAPE)
    frames(app, 2)
    assert not ed.focused and not app.panels.quit_prompt


def test_fast_typing_on_slow_frames_still_undoes_a_word_at_a_time(fresh):
    """QA: typing faster than the frames (imgui hands the widget about one key a frame, so the
    rest waits) undid one character per Ctrl+Z: the records are matched with the keys in
    order, and a pause is measured between the keys, not the frames."""
    app, fx = fresh
    ed, keys = app.panels.editor, app.gui.events.keys
    tab = click_into_text(app, fx / "brick.frag", x=600)  # the keyboard; then line 3's end
    from shaderplay.editor import TextEditor

    row = 2
    start = tab.editor.get_line_text(row)
    tab.editor.set_cursor(TextEditor.DocPos(row, len(start)))
    frames(app, 2)
    assert ed.focused
    names = {" ": "SPACE"}
    for ch in " alpha beta gamma":              # all before the next frame
        key = getattr(keys, names.get(ch, ch.upper()))
        app.on_key_event(key, keys.ACTION_PRESS, mods())
        app.on_unicode_char_entered(ch)
        app.on_key_event(key, keys.ACTION_RELEASE, mods())
    frames(app, 25)
    assert tab.editor.get_line_text(row) == start + " alpha beta gamma"
    _ctrl(app, keys.Z)
    assert tab.editor.get_line_text(row) == start + " alpha beta "
    _ctrl(app, keys.Z)
    assert tab.editor.get_line_text(row) == start + " alpha "
    _ctrl(app, keys.Y)
    assert tab.editor.get_line_text(row) == start + " alpha beta "
