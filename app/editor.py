"""The built-in code editor: a tab per file of the running effect (ImGuiColorTextEdit).

* One tab per file the effect was built from (its own shaders first, then the files they
  include, then ``effect.py``), GLSL or Python highlighting, a monospace font, line numbers.
* Error markers at the lines :attr:`LiveEffect.errors <shaderplay.reload.LiveEffect.errors>` reports.
* Save (Ctrl+S or the button) writes the file atomically (a temporary file in the same folder,
  then a rename) and does nothing else: the effect's file watcher sees the rename and reloads,
  exactly as for an external editor — one mechanism.
* An external change to an open file replaces the tab's text unless the tab has unsaved edits;
  then a modal asks: keep mine (the next save overwrites the file) or load theirs.
"""

from __future__ import annotations

import os
import tempfile
import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from imgui_bundle import imgui
from imgui_bundle import imgui_color_text_edit as ed
from shaderplay.reload import signature
from shaderplay.shaders import GLSL_DIR, display_path

TextEditor = ed.TextEditor
_GLSL_DIR = GLSL_DIR.resolve()
CONFLICT_POPUP = "File changed on disk##editor.conflict"
#: how often (seconds) open files are checked for external changes (a stat per file)
CHECK_INTERVAL = 0.05
_MONO_FONT: Any = None
_MONO_SIZE = 15.0


def load_mono_font(io: Any, size: float = 15.0) -> None:
    """Add imgui-bundle's Inconsolata to the font atlas for the editor (silently skipped if absent)."""
    global _MONO_FONT, _MONO_SIZE
    import imgui_bundle

    path = Path(imgui_bundle.__file__).resolve().parent / "assets" / "fonts" / \
        "Inconsolata-Medium.ttf"
    if not path.is_file():
        return
    try:
        _MONO_FONT = io.fonts.add_font_from_file_ttf(str(path), size)
        _MONO_SIZE = size
    except Exception:  # pragma: no cover - a broken font file: the UI font is used instead
        _MONO_FONT = None


def _u32(r: float, g: float, b: float, a: float = 1.0) -> int:
    """An ImU32 colour (ABGR) from floats in [0, 1]."""
    return (int(a * 255) << 24) | (int(b * 255) << 16) | (int(g * 255) << 8) | int(r * 255)


_MARK_NUMBER = _u32(0.85, 0.2, 0.18, 0.75)
_MARK_TEXT = _u32(0.55, 0.08, 0.08, 0.55)
_HOVER_DELAY = int(imgui.HoveredFlags_.delay_normal)
_WINDOW = int(imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_collapse
              | imgui.WindowFlags_.no_title_bar | imgui.WindowFlags_.no_resize
              | imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_bring_to_front_on_focus)
_TAB_BAR = int(imgui.TabBarFlags_.fitting_policy_scroll)
_TAB_UNSAVED = int(imgui.TabItemFlags_.unsaved_document)
_TAB_SELECT = int(imgui.TabItemFlags_.set_selected)
_FOCUS_CHILDREN = int(imgui.FocusedFlags_.child_windows)


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to a hidden temporary file next to ``path``, then rename it over ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        try:
            os.chmod(tmp, os.stat(path).st_mode & 0o7777)
        except OSError:
            pass  # a new file: keep mkstemp's mode
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def read_text(path: Path) -> str | None:
    """A file's text (undecodable bytes replaced), or None when it cannot be read."""
    try:
        return Path(path).read_bytes().decode("utf-8", errors="replace")
    except OSError:
        return None


@dataclass
class EditorTab:
    """One open file: its editor widget and what was last read from or written to disk."""

    path: Path
    editor: Any
    disk_text: str = ""
    disk_sig: Any = None
    missing: bool = False
    #: the file's new text on disk while this tab has unsaved edits (the conflict prompt)
    theirs: str | None = None
    markers: tuple[Any, ...] = ()
    _undo_seen: int = -1
    _dirty: bool = False
    #: the undo group of each of the widget's undo records (record i: undo index i -> i + 1)
    #: and the index they were noted up to, so Ctrl+Z undoes a word, not a character
    _groups: list[int] = field(default_factory=list)
    _noted: int = 0
    _last_typed: tuple[str, float] | None = None
    errors: list[Any] = field(default_factory=list)
    _display: tuple[str, str] | None = None

    @cached_property
    def label(self) -> str:
        """What the tab shows: the file name (shared library files say so)."""
        try:
            self.path.relative_to(_GLSL_DIR)
            return f"glsl/{self.path.name}"
        except ValueError:
            return self.path.name

    @cached_property
    def tab_id(self) -> str:
        """The tab's imgui label: its name, then a stable id (the path)."""
        return f"{self.label}###tab.{self.path}"

    @cached_property
    def rect_key(self) -> str:
        """Key of the tab's rectangle in :attr:`EditorPanel.rects`."""
        return f"tab.{self.path.name}"

    def display(self) -> str:
        """The file as ``display_path`` shows it (made again only if the working dir changed)."""
        cwd = os.getcwd()
        if self._display is None or self._display[0] != cwd:
            self._display = (cwd, display_path(self.path))
        return self._display[1]

    def tooltip(self) -> str:
        """The tab's tooltip: the path, and whether other effects share the file."""
        return self.display() + ("\nshared: every effect that includes it reloads"
                                 if self.label.startswith("glsl/") else "")

    @property
    def dirty(self) -> bool:
        """Whether the text differs from the file (checked again only after an edit)."""
        idx = self.editor.get_undo_index()
        if idx != self._undo_seen:
            self._undo_seen = idx
            self._dirty = self.editor.get_text() != self.disk_text
        return self._dirty

    def text(self) -> str:
        """The editor's current text."""
        return self.editor.get_text()

    # --- undo by words -----------------------------------------------------------------------
    def note_records(self, events: list[tuple[str, float]]) -> None:
        """After the widget drew a frame: group the undo records it added, matching them in
        order with ``events`` (consumed from the front; imgui hands the widget about one input
        a frame when frames are slow, so the rest waits for the next frame): ``(char, time)``
        typed, ``("\0edit", t)`` a key that makes a record of its own (Enter, Backspace,
        Delete, Tab, a paste or cut), ``("\0move", t)`` one that only moves the cursor (an
        arrow, a click). Typed characters form one group per word: a word character after a
        space or symbol starts the next, as do a cursor move and a pause over 1 s between the
        keys (their own times, not the frames'); anything else is a group of its own."""
        idx = self.editor.get_undo_index()
        if idx <= self._noted:  # nothing new (or the widget undid by itself): moves still count
            self._noted = idx
            while events and events[0][0] == "\0move":
                events.pop(0)
                self._last_typed = None
            return
        del self._groups[self._noted:]
        nxt = (self._groups[-1] + 1) if self._groups else 0
        last = self._last_typed if self._groups else None
        for _ in range(idx - self._noted):
            while events and events[0][0] == "\0move":
                events.pop(0)
                last = None
            ch, t = events.pop(0) if events else ("\0edit", 0.0)
            if ch == "\0edit":  # (or a record no input explains: a replace, a paste)
                self._groups.append(nxt)
                nxt += 1
                last = None
                continue
            word = ch.isalnum() or ch == "_"
            if last is None or t - last[1] > 1.0 or (word and not last[0]):
                self._groups.append(nxt)
                nxt += 1
            else:
                self._groups.append(self._groups[-1])
            last = ("w" if word else "", t)
        self._last_typed = last
        self._noted = idx

    def undo(self) -> None:
        """Ctrl+Z: undo the last group of edits (a word typed, a paste, an Enter)."""
        ed, idx = self.editor, self.editor.get_undo_index()
        group = self._groups[idx - 1] if 0 < idx <= len(self._groups) else None
        while ed.can_undo():
            ed.undo()
            idx -= 1
            if group is None or idx <= 0 or idx > len(self._groups) \
                    or self._groups[idx - 1] != group:
                break
        self._noted, self._last_typed = ed.get_undo_index(), None

    def redo(self) -> None:
        """Ctrl+Y / Ctrl+Shift+Z: redo the next group."""
        ed, idx = self.editor, self.editor.get_undo_index()
        group = self._groups[idx] if idx < len(self._groups) else None
        while ed.can_redo():
            ed.redo()
            idx += 1
            if group is None or idx >= len(self._groups) or self._groups[idx] != group:
                break
        self._noted, self._last_typed = ed.get_undo_index(), None

    def edit(self, text: str) -> None:
        """Replace the whole text as one undoable edit (like select-all + paste)."""
        self.editor.select_all()
        self.editor.replace_text_in_current_cursor(text)

    def load(self, text: str) -> None:
        """Replace the editor's text with the file's (cursor kept where it was, if possible)."""
        pos = self.editor.get_main_cursor_position()
        self.editor.set_text(text)
        self.disk_text = text
        line = min(pos.line, max(self.editor.get_line_count() - 1, 0))
        self.editor.set_cursor(TextEditor.DocPos(line, 0))
        self._undo_seen = -1
        self.markers = ()
        self._groups, self._noted, self._last_typed = [], self.editor.get_undo_index(), None


class EditorPanel:
    """The editor panel of the app: tabs of the running effect's files, save, conflicts."""

    def __init__(self, host: Any) -> None:
        self.host = host
        self.tabs: list[EditorTab] = []
        self.current = 0
        self._select: int | None = None
        self._live: Any = None
        self._files: tuple[Path, ...] = ()
        self._files_key: tuple[Any, Any, int] | None = None
        self._files_now: tuple[Path, ...] = ()
        self._checked = 0.0
        self._conflict_open = False
        #: messages of the last save (for tests and the status line)
        self.saves = 0
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        #: whether the editor's text area had keyboard focus in the last frame
        self.focused = False
        #: Esc in the text (find bar closed): give the keyboard back in the next frame
        self.blur = False
        #: what reached the focused text and the widget has not turned into undo records yet,
        #: in order: typed characters and other keys, each with its time (the undo groups)
        self._events: list[tuple[str, float]] = []

    # --- files ---------------------------------------------------------------------------------
    def files(self) -> list[Path]:
        """The running effect's files: own shaders, then includes, then effect.py."""
        live = self.host.live
        folder = Path(live.folder).resolve()
        shaders = [Path(p).resolve() for p in live.runtime.files]
        own = [p for p in shaders if p.parent == folder]
        other = [p for p in shaders if p.parent != folder]
        out = list(dict.fromkeys(own + other))
        out.append(Path(live.effect_py).resolve())
        return out

    def tab(self, path: Path | str) -> EditorTab | None:
        """The open tab of ``path`` (or of a file name), or None."""
        p = Path(path)
        for t in self.tabs:
            if t.path == p or (not p.is_absolute() and t.path.name == str(p)) or \
                    (p.is_absolute() and t.path == p.resolve()):
                return t
        return None

    def select(self, path: Path | str) -> EditorTab | None:
        """Make the tab of ``path`` the current one (shown on the next frame)."""
        t = self.tab(path)
        if t is not None:
            self.current = self._select = self.tabs.index(t)
        return t

    def reveal(self, file: str | Path, line: int | None = None) -> EditorTab | None:
        """Show ``file`` (a reported error's location) with the cursor on ``line``."""
        t = self.select(Path(file).resolve())
        if t is not None and line:
            ln = max(0, min(int(line) - 1, t.editor.get_line_count() - 1))
            t.editor.set_cursor(TextEditor.DocPos(ln, 0))
            t.editor.scroll_to_line(ln, TextEditor.Scroll.align_middle)
        return t

    @property
    def current_tab(self) -> EditorTab | None:
        """The tab shown now."""
        return self.tabs[self.current] if 0 <= self.current < len(self.tabs) else None

    def _new_tab(self, path: Path) -> EditorTab:
        e = TextEditor()
        e.set_language(TextEditor.Language.python() if path.suffix == ".py"
                       else TextEditor.Language.glsl())
        e.set_palette(TextEditor.get_dark_palette())
        e.set_tab_size(4)
        e.set_insert_spaces_on_tabs(True)
        e.set_show_whitespaces_enabled(False)
        e.set_show_line_numbers_enabled(True)
        e.set_show_matching_brackets(True)
        e.set_auto_indent_enabled(True)
        t = EditorTab(path, e)
        text = read_text(path)
        t.missing = text is None
        t.load(text or "")
        t.disk_sig = signature(path)
        return t

    def _current_files(self) -> tuple[Path, ...]:
        """:meth:`files`, computed again only when the effect, its runtime or a reload changed."""
        live = self.host.live
        if live is None:
            return ()
        k = self._files_key
        if k is None or k[0] is not live or k[1] is not live.runtime or \
                k[2] != live.reload_count:
            self._files_key = (live, live.runtime, live.reload_count)
            self._files_now = tuple(self.files())
        return self._files_now

    def sync(self) -> None:
        """Follow the running effect (its file list) and external changes of open files."""
        live = self.host.live
        files = self._current_files()
        if live is not self._live or files != self._files:
            old = {t.path: t for t in self.tabs}
            keep_current = self.current_tab.path if self.current_tab else None
            if live is not self._live:  # another effect: unsaved edits of the old one stay
                old = {p: t for p, t in old.items() if t.dirty or p in files}
            self.tabs = [old.pop(p) if p in old else self._new_tab(p) for p in files]
            # a dirty tab whose file left the list stays open (its edits are not thrown away)
            self.tabs += [t for t in old.values() if t.dirty]
            self._live, self._files = live, files
            paths = [t.path for t in self.tabs]
            self.current = paths.index(keep_current) if keep_current in paths else 0
            self._select = self.current
        now = time.monotonic()
        if now - self._checked >= CHECK_INTERVAL:
            self._checked = now
            self.check_disk()
        self._update_markers()

    def check_disk(self) -> None:
        """Reload tabs whose file changed on disk; a dirty tab gets the conflict prompt."""
        for t in self.tabs:
            sig = signature(t.path)
            if sig == t.disk_sig:
                continue
            t.disk_sig = sig
            text = read_text(t.path)
            if text is None:
                t.missing = True  # deleted (maybe being recreated): keep the text
                continue
            t.missing = False
            if text == t.disk_text:
                continue  # touched, or our own save
            if t.dirty:
                if t.text() == text:
                    t.disk_text, t._undo_seen = text, -1
                else:
                    t.theirs = text
            else:
                t.load(text)

    def _update_markers(self) -> None:
        errors = list(self.host.live.errors) if self.host.live is not None else []
        by_file: dict[Path, list[Any]] = {}
        for e in errors:
            if e.file:
                by_file.setdefault(Path(e.file).resolve(), []).append(e)
        for t in self.tabs:
            errs = by_file.get(t.path, [])
            t.errors = errs
            key = tuple((e.line, e.message) for e in errs)
            if key == t.markers:
                continue
            t.markers = key
            lines = [int(e.line) for e in errs if e.line]
            if lines and t is self.current_tab and not t.dirty:
                # a new error in the file on show (just saved): bring its line into view
                t.editor.scroll_to_line(lines[0] - 1, TextEditor.Scroll.align_middle)
            t.editor.clear_markers()
            for e in errs:
                if e.line:
                    tip = f"{e.location()}: {e.message}"
                    t.editor.add_marker(int(e.line) - 1, _MARK_NUMBER, _MARK_TEXT, tip, tip)

    def conflicts(self) -> list[EditorTab]:
        """Tabs waiting for the user's answer to an external change."""
        return [t for t in self.tabs if t.theirs is not None]

    def resolve(self, tab: EditorTab, keep_mine: bool) -> None:
        """Answer the conflict prompt: keep the edits (disk is 'theirs' now) or load theirs."""
        theirs, tab.theirs = tab.theirs, None
        if theirs is None:
            return
        if keep_mine:
            tab.disk_text, tab._undo_seen = theirs, -1
        else:
            tab.load(theirs)

    # --- save ----------------------------------------------------------------------------------
    def save(self, tab: EditorTab | None = None) -> bool:
        """Write the tab's text atomically; the effect's watcher then reloads it."""
        tab = tab or self.current_tab
        if tab is None:
            return False
        st = self.host.state
        text = tab.text()
        try:
            write_atomic(tab.path, text)
        except OSError as e:
            st.error(f"cannot save {display_path(tab.path)}: {e.strerror or e}.")
            return False
        tab.disk_text, tab.theirs, tab.missing = text, None, False
        tab.disk_sig = signature(tab.path)
        tab._undo_seen = -1
        self.saves += 1
        if not self.host.watching:
            st.info(f"saved {tab.path.name} (watching is off: F5 reloads)")
        return True

    # --- input (from the window's events, while the text has the keyboard) ----------------------
    def typed(self, char: str) -> None:
        """A character typed into the text."""
        self._events.append((char, time.perf_counter()))

    def esc_is_the_widgets(self) -> bool:
        """Whether Esc has a job in the text itself: its find/replace bar closes, several
        cursors go back to one."""
        t = self.current_tab
        if t is None:
            return False
        try:
            if t.editor.get_number_of_cursors() > 1:
                return True
        except Exception:  # pragma: no cover - an older widget without the call
            pass
        return self.find_bar_open()

    def find_bar_open(self) -> bool:
        """Whether the widget's find/replace bar was on screen in the last frame (the widget
        has no call for it: its child window "find-replace" is looked up; Ctrl+F, Ctrl+H or
        its own close button change it)."""
        try:
            for w in imgui.get_current_context().windows:
                if w.was_active and "/find-replace_" in w.name and "##code." in w.name:
                    return True
        except Exception:  # pragma: no cover - no context (shutting down), another imgui
            pass
        return False

    def other_input(self, edits: bool = False) -> None:
        """A key that edits (``edits``: Enter, Backspace, Delete, Tab, a paste or cut) or
        only moves the cursor (an arrow, a click) other than by typing."""
        self._events.append(("\0edit" if edits else "\0move", time.perf_counter()))

    def undo(self, redo: bool = False) -> None:
        """Ctrl+Z (Ctrl+Y, Ctrl+Shift+Z: ``redo``) in the current tab, a word at a time."""
        t = self.current_tab
        if t is not None:
            t.redo() if redo else t.undo()

    # --- drawing -------------------------------------------------------------------------------
    def draw(self, x: float, y: float, w: float, h: float) -> None:
        """The editor window at (x, y, w, h): toolbar, tabs, the text, the conflict prompt."""
        self.sync()
        self.rects.pop("keep", None)
        self.rects.pop("theirs", None)
        imgui.set_next_window_pos(imgui.ImVec2(x, y))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        flags = _WINDOW
        imgui.push_style_var(imgui.StyleVar_.window_padding, imgui.ImVec2(6, 4))
        self.focused = False
        if self.blur:
            self.blur = False
            imgui.set_window_focus(None)  # no window has the keyboard: the viewport's keys
        if imgui.begin("Editor##editor", None, flags)[0]:
            self._toolbar()
            self._tab_bar()
            self._conflict_prompt()
        imgui.end()
        imgui.pop_style_var()

    def _toolbar(self) -> None:
        from shaderplay.theme import ACCENT, DIM, ERROR, icon

        t = self.current_tab
        imgui.begin_disabled(t is None or not t.dirty)
        if imgui.small_button(f"{icon('save', '')} Save##editor.save"):
            self.save()
        imgui.end_disabled()
        self.rects["save"] = _rect()
        imgui.set_item_tooltip("Write the file (Ctrl+S); the file watcher reloads it")
        if t is None:
            return
        imgui.same_line()
        imgui.begin_disabled(not t.dirty)
        if imgui.small_button("Revert##editor.revert"):
            t.load(t.disk_text)
        imgui.end_disabled()
        imgui.set_item_tooltip("Throw away the unsaved edits of this file")
        pos = t.editor.get_main_cursor_position()
        cursor = f"Ln {pos.line + 1}, Col {pos.index + 1}"
        right = imgui.get_window_width() - imgui.calc_text_size(cursor).x - 12
        shown = t.display() + (" (deleted on disk)" if t.missing else "") \
            + (" - unsaved" if t.dirty else "")
        imgui.same_line()
        if imgui.get_cursor_pos_x() + imgui.calc_text_size(shown).x + 20 < right:
            imgui.text_colored(ERROR if t.missing else DIM, shown)
            imgui.same_line()
        imgui.set_cursor_pos_x(max(imgui.get_cursor_pos_x() + 10, right))
        imgui.text_colored(ACCENT if t.dirty else DIM, cursor)

    def _tab_bar(self) -> None:
        from shaderplay.theme import ERROR, icon

        if not imgui.begin_tab_bar("##editor.tabs", _TAB_BAR):
            return
        for i, t in enumerate(self.tabs):
            flags = 0
            if t.dirty:
                flags |= _TAB_UNSAVED
            if self._select == i:
                flags |= _TAB_SELECT
            if t.errors:
                imgui.push_style_color(imgui.Col_.text, ERROR)
                opened = imgui.begin_tab_item(f"{icon('warn', '!')} {t.tab_id}", None, flags)[0]
                imgui.pop_style_color()
            else:
                opened = imgui.begin_tab_item(t.tab_id, None, flags)[0]
            self.rects[t.rect_key] = _rect()
            if imgui.is_item_hovered(_HOVER_DELAY):
                imgui.set_tooltip(t.tooltip())
            if opened:
                if self._select is None:
                    self.current = i
                self._editor_area(t)
                imgui.end_tab_item()
        self._select = None
        imgui.end_tab_bar()

    def _editor_area(self, t: EditorTab) -> None:
        from shaderplay.theme import ERROR

        if t.errors:
            e = t.errors[0]
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ERROR, e.headline())
            imgui.pop_text_wrap_pos()
        if _MONO_FONT is not None:
            imgui.push_font(_MONO_FONT, _MONO_SIZE)
        a = imgui.get_cursor_screen_pos()
        t.editor.render(f"##code.{t.path}", imgui.ImVec2(0, 0))
        self.focused = imgui.is_item_focused() or imgui.is_window_focused(
            _FOCUS_CHILDREN)
        t.note_records(self._events)
        if not self.focused or len(self._events) > 256:  # input that went elsewhere: drop it
            self._events.clear()
        b = imgui.get_item_rect_max()
        self.rects["text"] = (a.x, a.y, b.x, b.y)
        if _MONO_FONT is not None:
            imgui.pop_font()

    def _conflict_prompt(self) -> None:
        pending = self.conflicts()
        if pending and not imgui.is_popup_open(CONFLICT_POPUP):
            imgui.open_popup(CONFLICT_POPUP)
        flags = int(imgui.WindowFlags_.always_auto_resize)
        if not imgui.begin_popup_modal(CONFLICT_POPUP, None, flags)[0]:
            return
        if not pending:
            imgui.close_current_popup()
            imgui.end_popup()
            return
        t = pending[0]
        imgui.text(f"{display_path(t.path)} changed on disk, and you have unsaved edits in it.")
        imgui.text_disabled("Keep mine: your text stays (saving overwrites the file).  "
                            "Load theirs: your edits are lost.")
        if imgui.button("Keep mine##editor.keep", imgui.ImVec2(140, 0)):
            self.resolve(t, keep_mine=True)
        self.rects["keep"] = _rect()
        imgui.same_line()
        if imgui.button("Load theirs##editor.theirs", imgui.ImVec2(140, 0)):
            self.resolve(t, keep_mine=False)
        self.rects["theirs"] = _rect()
        if not self.conflicts():
            imgui.close_current_popup()
        imgui.end_popup()


def _rect() -> tuple[float, float, float, float]:
    """The last item's rectangle (x1, y1, x2, y2) in window units."""
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    return (a.x, a.y, b.x, b.y)
