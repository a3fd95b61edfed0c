"""The app's panels, generated from the parameter schema: nothing here is written per effect.

* :func:`param_widget` — one generic widget per :class:`~shaderplay.params.Param` type (sliders over
  the soft range with typed input clamped to the hard range, log sliders, sRGB colour pickers,
  checkboxes, combos, vector drags, texture pickers with thumbnails).
* :class:`Panels` — the effect browser, presets, parameters, errors (left); scene, time,
  captures and performance (right); menu bar and viewport overlay. Item rectangles of every
  parameter widget are recorded in :attr:`Panels.rects` (keyed by param id) for tests.

Widget ids are ``##<effect>.<param id>``: stable whatever the label says, so imgui keeps a
slider's state across label or layout changes and tests can find it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from imgui_bundle import imgui, implot
from shaderplay import render_scale, theme
from shaderplay.editor import EditorPanel, load_mono_font
from shaderplay.params import Param
from shaderplay.theme import ACCENT, DIM, ERROR, ICONS, OK, icon  # noqa: F401

_FLT_MAX = 3.402823466e38
# flag combinations computed once (or-ing Python enums costs microseconds per call)
_ALWAYS_CLAMP = int(imgui.SliderFlags_.always_clamp)
_LOG = int(imgui.SliderFlags_.logarithmic)
_COLOR = int(imgui.ColorEditFlags_.float | imgui.ColorEditFlags_.picker_hue_wheel)
_COLOR4 = _COLOR | int(imgui.ColorEditFlags_.alpha_preview_half)
_COLOR_FLOAT = int(imgui.ColorEditFlags_.float)
_COLOR_NO_INPUTS = int(imgui.ColorEditFlags_.no_inputs)
_ENTER = int(imgui.InputTextFlags_.enter_returns_true)
_PANEL = int(imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_collapse
             | imgui.WindowFlags_.no_title_bar | imgui.WindowFlags_.no_bring_to_front_on_focus
             | imgui.WindowFlags_.no_resize)
_OVERLAY = int(imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.no_inputs
               | imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_nav
               | imgui.WindowFlags_.no_focus_on_appearing | imgui.WindowFlags_.no_saved_settings)
_SPLIT = int(imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.no_background
             | imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_focus_on_appearing)
_STRIP = int(imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.no_inputs
             | imgui.WindowFlags_.no_nav | imgui.WindowFlags_.no_focus_on_appearing
             | imgui.WindowFlags_.no_saved_settings)
_TABLE = int(imgui.TableFlags_.sizing_stretch_prop | imgui.TableFlags_.pad_outer_x)
_COL_STRETCH = int(imgui.TableColumnFlags_.width_stretch)
_COL_FIXED = int(imgui.TableColumnFlags_.width_fixed)
_HOVER_DELAY = int(imgui.HoveredFlags_.delay_normal)
_FOR_TOOLTIP = int(imgui.HoveredFlags_.for_tooltip)
_DEFAULT_OPEN = int(imgui.TreeNodeFlags_.default_open)
_PLOT = int(implot.Flags_.no_menus | implot.Flags_.no_box_select | implot.Flags_.no_mouse_text)
_AXIS_NO_TICKS = int(implot.AxisFlags_.no_tick_labels)
_AXIS_AUTO_FIT = int(implot.AxisFlags_.auto_fit)
_LEGEND_HORIZONTAL = int(implot.LegendFlags_.horizontal)
_FMT_CACHE: dict[int, tuple[Any, int, float, str, str, int]] = {}
_DRAGS = {2: imgui.drag_float2, 3: imgui.drag_float3, 4: imgui.drag_float4}


def _clip(v: float, lo: float, hi: float) -> float:
    """min(max(v, lo), hi) for plain numbers."""
    return lo if v < lo else hi if v > hi else v


def setup_style(io: Any, font_size: float = 15.0) -> None:
    """Load Roboto + Font Awesome from imgui-bundle's assets and set a dark artist theme."""
    import imgui_bundle

    fonts = Path(imgui_bundle.__file__).resolve().parent / "assets" / "fonts"
    roboto = fonts / "Roboto" / "Roboto-Regular.ttf"
    awesome = fonts / "Font_Awesome_6_Free-Solid-900.otf"
    try:
        if roboto.is_file():
            io.fonts.add_font_from_file_ttf(str(roboto), font_size)
            if awesome.is_file():
                cfg = imgui.ImFontConfig()
                cfg.merge_mode = True
                cfg.glyph_min_advance_x = font_size * 1.1
                io.fonts.add_font_from_file_ttf(str(awesome), font_size * 0.85, cfg)
                theme.icons_loaded = True
    except Exception:  # pragma: no cover - a broken font file: keep imgui's default font
        theme.icons_loaded = False
    load_mono_font(io, font_size)

    imgui.style_colors_dark()
    s = imgui.get_style()
    s.window_rounding = 0.0
    # square frames and slider grabs (Dear ImGui's own default): a rounded frame is an
    # anti-aliased convex path with a fringe, ~1,500 of the GUI's ~8,000 vertices per frame with
    # every panel open; llvmpipe spends 0.4-0.6 ms a frame setting up those sliver triangles
    # (`python benchmarks/bench_app.py --only overhead`)
    s.frame_rounding = 0.0
    s.grab_rounding = 0.0
    s.popup_rounding = 4.0
    s.scrollbar_rounding = 4.0
    s.tab_rounding = 3.0
    s.window_border_size = 1.0
    s.frame_padding = imgui.ImVec2(6, 4)
    s.item_spacing = imgui.ImVec2(8, 5)
    s.item_inner_spacing = imgui.ImVec2(5, 4)
    s.window_padding = imgui.ImVec2(10, 8)
    s.indent_spacing = 14
    s.grab_min_size = 10
    s.scrollbar_size = 12
    c = s.set_color_
    bg = imgui.ImVec4(0.105, 0.11, 0.125, 1.0)
    c(imgui.Col_.window_bg, bg)
    c(imgui.Col_.child_bg, imgui.ImVec4(0.085, 0.09, 0.1, 1.0))
    c(imgui.Col_.popup_bg, imgui.ImVec4(0.12, 0.125, 0.14, 0.98))
    c(imgui.Col_.menu_bar_bg, imgui.ImVec4(0.085, 0.09, 0.1, 1.0))
    c(imgui.Col_.title_bg, imgui.ImVec4(0.085, 0.09, 0.1, 1.0))
    c(imgui.Col_.title_bg_active, imgui.ImVec4(0.085, 0.09, 0.1, 1.0))
    c(imgui.Col_.border, imgui.ImVec4(0.2, 0.21, 0.24, 1.0))
    c(imgui.Col_.frame_bg, imgui.ImVec4(0.17, 0.18, 0.205, 1.0))
    c(imgui.Col_.frame_bg_hovered, imgui.ImVec4(0.22, 0.23, 0.27, 1.0))
    c(imgui.Col_.frame_bg_active, imgui.ImVec4(0.25, 0.27, 0.32, 1.0))
    c(imgui.Col_.header, imgui.ImVec4(0.18, 0.19, 0.22, 1.0))
    c(imgui.Col_.header_hovered, imgui.ImVec4(0.24, 0.26, 0.3, 1.0))
    c(imgui.Col_.header_active, imgui.ImVec4(0.28, 0.3, 0.35, 1.0))
    c(imgui.Col_.button, imgui.ImVec4(0.2, 0.21, 0.245, 1.0))
    c(imgui.Col_.button_hovered, imgui.ImVec4(0.27, 0.29, 0.34, 1.0))
    c(imgui.Col_.button_active, imgui.ImVec4(0.32, 0.34, 0.4, 1.0))
    c(imgui.Col_.slider_grab, imgui.ImVec4(0.95, 0.58, 0.22, 0.9))
    c(imgui.Col_.slider_grab_active, imgui.ImVec4(1.0, 0.68, 0.3, 1.0))
    c(imgui.Col_.check_mark, imgui.ImVec4(1.0, 0.65, 0.28, 1.0))
    c(imgui.Col_.separator, imgui.ImVec4(0.2, 0.21, 0.24, 1.0))
    c(imgui.Col_.text, imgui.ImVec4(0.9, 0.91, 0.93, 1.0))
    c(imgui.Col_.text_disabled, imgui.ImVec4(0.5, 0.52, 0.56, 1.0))
    c(imgui.Col_.plot_lines, imgui.ImVec4(1.0, 0.62, 0.25, 1.0))


# --- generic parameter widgets ---------------------------------------------------------------


def _fmt_info(p: Param) -> tuple[int, float, str, str, int]:
    """(decimals, drag speed, "%.Nf", slider format, slider flags), once per declaration."""
    hit = _FMT_CACHE.get(id(p))
    if hit is None or hit[0] is not p:
        dec = _decimals_of(p)
        fixed = f"%.{dec}f"
        hit = _FMT_CACHE[id(p)] = (p, dec, _speed_of(p), fixed, "%.4g" if p.log else fixed,
                                   _slider_flags(p))
    return hit[1:]


def _decimals(p: Param) -> int:
    """Decimals to show for a float parameter."""
    return _fmt_info(p)[0]


def _speed(p: Param) -> float:
    """Drag speed of a parameter."""
    return _fmt_info(p)[1]


def _decimals_of(p: Param) -> int:
    """Decimals to show for a float parameter (from its step, else from its range)."""
    if p.step:
        return max(0, min(6, -math.floor(math.log10(p.step) + 1e-9)))
    lo, hi = p.soft_min, p.soft_max
    if lo is not None and hi is not None and hi > lo:
        return max(2, min(5, 3 - math.floor(math.log10(hi - lo))))
    return 3


def _speed_of(p: Param) -> float:
    """Drag speed: the step, or 1/400 of the soft range."""
    if p.step:
        return float(p.step)
    lo, hi = p.soft_min, p.soft_max
    if lo is not None and hi is not None and hi > lo:
        return (hi - lo) / 400.0
    return 0.01


def _slider_flags(p: Param) -> int:
    """Log where declared; always_clamp only when the slider's range *is* the hard range.

    imgui clamps typed (Ctrl+click) values to the slider's range. When the soft range is
    narrower than the hard range we let the typed value through and clamp it ourselves to the
    hard range with :meth:`Param.clamp`.
    """
    flags = _LOG if p.log else 0
    if (p.soft_min, p.soft_max) == (p.min, p.max):
        flags |= _ALWAYS_CLAMP
    return flags


def param_widget(p: Param, value: Any, wid: str,
                 thumbnail: Callable[[str], Any] | None = None) -> tuple[bool, Any]:
    """Draw the widget of one parameter; returns (changed, new value clamped to the hard range)."""
    t = p.type
    if t == "float":
        _, speed, fixed, slider_fmt, flags = _fmt_info(p)
        if p.soft_min is None or p.soft_max is None:
            ch, v = imgui.drag_float(wid, float(value), speed,
                                     p.min if p.min is not None else -_FLT_MAX,
                                     p.max if p.max is not None else _FLT_MAX, fixed)
        else:
            ch, v = imgui.slider_float(wid, float(value), float(p.soft_min), float(p.soft_max),
                                       slider_fmt, flags)
        return ch, p.from_widget(v) if ch else value
    if t == "int":
        if p.soft_min is None or p.soft_max is None:
            ch, v = imgui.drag_int(wid, int(value), max(_speed(p), 0.05),
                                   int(p.min) if p.min is not None else -(2**31),
                                   int(p.max) if p.max is not None else 2**31 - 1)
        else:
            ch, v = imgui.slider_int(wid, int(value), int(p.soft_min), int(p.soft_max), "%d",
                                     _fmt_info(p)[4])
        return ch, p.from_widget(v) if ch else value
    if t == "bool":
        return imgui.checkbox(wid, bool(value))
    if t == "enum":
        idx = p.choices.index(value)
        ch, idx = imgui.combo(wid, idx, list(p.choices))
        return ch, p.choices[idx]
    if t in ("color", "color4"):
        # values are sRGB in [0, 1]: exactly what the picker shows and edits
        if t == "color":
            ch, v = imgui.color_edit3(wid, list(value), _COLOR)
            return ch, p.from_widget(tuple(v)) if ch else value
        ch, v4 = imgui.color_edit4(wid, imgui.ImVec4(*value), _COLOR4)
        return ch, p.from_widget((v4.x, v4.y, v4.z, v4.w)) if ch else value
    if p.is_vector:
        _, speed, fixed, _, _ = _fmt_info(p)
        lo = p.min if p.min is not None else -_FLT_MAX
        hi = p.max if p.max is not None else _FLT_MAX
        ch, v = _DRAGS[p.components](wid, list(value), speed, lo, hi, fixed, _ALWAYS_CLAMP)
        return ch, p.from_widget(tuple(v)) if ch else value
    if t == "texture":
        return _texture_picker(p, value, wid, thumbnail)
    imgui.text_disabled(f"({t})")  # pragma: no cover - every type is handled above
    return False, value


def _texture_picker(p: Param, value: str, wid: str,
                    thumbnail: Callable[[str], Any] | None) -> tuple[bool, str]:
    """A combo whose entries show each texture's thumbnail."""
    h = imgui.get_frame_height()
    ref = thumbnail(value) if thumbnail else None
    if ref is not None:
        imgui.image(ref, imgui.ImVec2(h, h), imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
        imgui.same_line()
    imgui.set_next_item_width(-_FLT_MIN_WIDTH)
    changed, out = False, value
    if imgui.begin_combo(wid, Path(value).stem):
        size = imgui.ImVec2(2.2 * h, 2.2 * h)
        for choice in p.choices:
            imgui.push_id(choice)
            r = thumbnail(choice) if thumbnail else None
            if r is not None:
                imgui.image(r, size, imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
                imgui.same_line()
            sel, _ = imgui.selectable(Path(choice).stem, choice == value, 0,
                                      imgui.ImVec2(0, size.y))
            if sel and choice != value:
                changed, out = True, choice
            imgui.pop_id()
        imgui.end_combo()
    return changed, out


_FLT_MIN_WIDTH = 1.17549435e-38  # -FLT_MIN item width: right-align to the column's edge


def _tooltip(p: Param) -> str:
    """Help text, the accepted range and the default of a parameter."""
    lines = [p.label] + ([p.help] if p.help else [])  # the label in full, if the column cuts it
    lines.append(f"range: {p.range_text()}")
    if p.soft_min is not None and (p.soft_min, p.soft_max) != (p.min, p.max):
        lines.append(f"slider: {p.format(p.soft_min)} .. {p.format(p.soft_max)} "
                     "(Ctrl+click to type beyond it)")
    elif p.type in ("float", "int"):
        lines.append("Ctrl+click to type a value")
    lines.append(f"default: {p.format(p.default)}    uniform: {p.uniform}")
    return "\n".join(lines)


# --- panels ---------------------------------------------------------------------------------


class Panels:
    """Every panel of the app; reads and changes ``host.state`` and calls the host's actions."""

    MENU_FALLBACK = 22.0
    LEFT_W = 370.0

    def __init__(self, host: Any) -> None:
        self.host = host
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self.show_left = True
        self.show_right = True
        self.show_hud = True
        self.show_help = False
        self.left_w = self.LEFT_W
        self.right_w = 330.0
        #: the left panel's width was dragged (it no longer widens to fit long labels)
        self.left_sized_by_user = False
        self.label_w = 120.0
        self.menu_h = self.MENU_FALLBACK
        self.preset_name = ""
        self.rename_to = ""
        self._refocus_name = False
        self.mesh_path = ""
        self.custom_size = [1920, 1080]
        self.capture_size_mode = 0  # 0 viewport, 1 custom
        self.viewport: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)
        self._left = self._right = 0.0
        #: widget ids seen this frame (for tests: every param got a widget)
        self.drawn: list[str] = []
        #: set the open state of every collapsing section (tests / benchmarks: "all open")
        self.force_open: bool | None = None
        self.dirty = False
        self.summary: dict[str, float] = {}
        #: the built-in code editor (F4), docked under the viewport
        self.editor = EditorPanel(host)
        self.show_editor = False
        self.editor_frac = 0.5
        self.editor_rect: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        from shaderplay.sweep_panel import SweepPanel

        #: the Sweep window (View > Sweep): thumbnails over one or two parameters
        self.sweep = SweepPanel(host)
        #: what quitting would lose, while the "Quit?" question is open (empty: closed)
        self.quit_prompt: list[str] = []
        #: ("preset" | "effect", name) chosen while the values were unsaved: asked first
        self.switch_prompt: tuple[str, str] | None = None
        #: what the viewport's error strip says (tests read it)
        self.overlay_lines: list[str] = []
        self._groups: tuple[Any, dict[str, list[Param]]] | None = None
        self._row_cache: dict[tuple[str, str], tuple[Param, str, str, str]] = {}

    # --- frame ---------------------------------------------------------------------------
    def layout(self, dw: float, dh: float) -> tuple[float, float, float, float]:
        """Where the panels go for a display of dw x dh; returns the free viewport (x, y, w, h)."""
        top = self.menu_h
        left = self.left_w if self.show_left else 0.0
        right = self.right_w if self.show_right else 0.0
        if left + right > dw - 160:  # a small window: the panels give way to the viewport
            scale = max(0.0, dw - 160) / max(left + right, 1.0)
            left, right = left * scale, right * scale
        self._left, self._right = (left if left > 40 else 0.0), (right if right > 40 else 0.0)
        cw = max(1.0, dw - self._left - self._right)
        eh = 0.0
        if self.show_editor:
            eh = float(_clip(round((dh - top) * self.editor_frac), 120, max(120, dh - top - 80)))
        # the editor spans the viewport's column and the scene panel's (which gets shorter)
        self.editor_rect = (self._left, dh - eh, dw - self._left, eh)
        self.viewport = (self._left, top, cw, max(1.0, dh - top - eh))
        return self.viewport

    def draw(self) -> tuple[float, float, float, float]:
        """Draw every panel; returns the viewport rectangle (x, y, w, h) in window units."""
        self.drawn = []
        self.dirty = self.host.state.dirty
        self.summary = self.host.stats.summary()
        io = imgui.get_io()
        dw, dh = io.display_size.x, io.display_size.y
        self._menu_bar()
        self.layout(dw, dh)
        top = self.menu_h
        if self._left:
            self._left_panel(0.0, top, self._left, dh - top)
        if self._right:
            self._right_panel(dw - self._right, top, self._right,
                              dh - top - self.editor_rect[3])
        if self.show_editor:
            self.editor.draw(*self.editor_rect)
            self._editor_splitter()
        else:  # a closed editor has no keyboard: the shortcuts work again (W, Space, ...)
            self.editor.focused = False
        self.sweep.draw(self.viewport)
        self._quit_popup()
        self._switch_popup()
        self._overlay()
        if self.show_help:
            self._help_window()
        self.force_open = None
        return self.viewport

    def _editor_splitter(self) -> None:
        """A thin strip on the editor's top edge that moves the split with the viewport."""
        x, y, w, _ = self.editor_rect
        imgui.set_next_window_pos(imgui.ImVec2(x, y - 3))
        imgui.set_next_window_size(imgui.ImVec2(w, 6))
        imgui.push_style_var(imgui.StyleVar_.window_padding, imgui.ImVec2(0, 0))
        imgui.push_style_var(imgui.StyleVar_.window_min_size, imgui.ImVec2(1, 1))
        if imgui.begin("##editor.split", None, _SPLIT):
            imgui.invisible_button("##split.editor", imgui.ImVec2(w, 6))
            if imgui.is_item_hovered() or imgui.is_item_active():
                imgui.set_mouse_cursor(imgui.MouseCursor_.resize_ns)
            if imgui.is_item_active():
                total = max(imgui.get_io().display_size.y - self.menu_h, 1.0)
                dy = imgui.get_io().mouse_delta.y
                self.editor_frac = float(_clip(self.editor_frac - dy / total, 0.15, 0.85))
        imgui.end()
        imgui.pop_style_var(2)

    def _section(self, label: str, default_open: bool = True) -> bool:
        """A collapsing section (honours :attr:`force_open`)."""
        if self.force_open is not None:
            imgui.set_next_item_open(self.force_open)
        return imgui.collapsing_header(label, _DEFAULT_OPEN if default_open else 0)

    # --- menu --------------------------------------------------------------------------------
    def _menu_bar(self) -> None:
        h = self.host
        if not imgui.begin_main_menu_bar():
            return
        if imgui.begin_menu("File"):
            if imgui.menu_item(f"{icon('image')}  Capture render", "F12", False)[0]:
                h.capture_render()
            if imgui.menu_item(f"{icon('window')}  Capture window (with GUI)", "Shift+F12",
                               False)[0]:
                h.request_window_capture()
            if imgui.menu_item(f"{icon('film')}  Image sequence", "", False)[0]:
                h.start_sequence()
            imgui.separator()
            if imgui.menu_item("Quit", "Esc, Ctrl+Q", False)[0]:
                h.request_quit()
            imgui.end_menu()
        if imgui.begin_menu("View"):
            self.show_left = imgui.menu_item("Effect panel", "F1", self.show_left)[1]
            self.show_right = imgui.menu_item("Scene panel", "F2", self.show_right)[1]
            self.show_hud = imgui.menu_item("HUD", "F3", self.show_hud)[1]
            self.show_editor = imgui.menu_item("Code editor", "F4", self.show_editor)[1]
            self.sweep.open = imgui.menu_item("Sweep", "", self.sweep.open)[1]
            st = h.state
            st.wireframe = imgui.menu_item("Wireframe", "W", st.wireframe)[1]
            imgui.separator()
            if imgui.menu_item("Frame mesh", "F", False)[0]:
                st.frame_mesh()
            if imgui.menu_item("Reset camera", "Home", False)[0]:
                st.reset_camera()
            imgui.end_menu()
        if imgui.begin_menu("Help"):
            self.show_help = imgui.menu_item("Keys and mouse", "", self.show_help)[1]
            imgui.end_menu()
        # centre: effect and preset
        st = h.state
        title = f"{h.effect_title()}"
        preset = st.preset or "defaults"
        text = f"{title}  -  {preset}{' *' if self.dirty else ''}"
        w = imgui.calc_text_size(text).x
        imgui.set_cursor_pos_x(max(imgui.get_cursor_pos_x() + 20,
                                   (imgui.get_io().display_size.x - w) / 2))
        imgui.text(title)
        imgui.same_line(0, 0)
        imgui.text_colored(DIM, f"  -  {preset}")
        if self.dirty:
            imgui.same_line(0, 0)
            imgui.text_colored(ACCENT, " *")
            imgui.set_item_tooltip("changed since the preset was loaded or saved")
        self.menu_h = imgui.get_window_size().y
        imgui.end_main_menu_bar()

    # --- left: effect, presets, parameters ---------------------------------------------------
    def _panel_window(self, name: str, x: float, y: float, w: float, hgt: float,
                      resize_right: bool) -> bool:
        imgui.set_next_window_pos(imgui.ImVec2(x, y))
        imgui.set_next_window_size(imgui.ImVec2(w, hgt))
        return imgui.begin(name, None, _PANEL)[0]

    def _splitter(self, which: str, x: float, y: float, hgt: float) -> None:
        """A thin draggable strip on a panel's inner edge that resizes it."""
        imgui.set_cursor_screen_pos(imgui.ImVec2(x - 3, y))
        imgui.invisible_button(f"##split.{which}", imgui.ImVec2(6, hgt))
        if imgui.is_item_hovered() or imgui.is_item_active():
            imgui.set_mouse_cursor(imgui.MouseCursor_.resize_ew)
        if imgui.is_item_active():
            dx = imgui.get_io().mouse_delta.x
            if which == "left":
                self.left_w = float(_clip(self.left_w + dx, 260, 700))
                self.left_sized_by_user = True
            else:
                self.right_w = float(_clip(self.right_w - dx, 260, 700))

    def _left_panel(self, x: float, y: float, w: float, hgt: float) -> None:
        if self._panel_window("Effect##panel", x, y, w, hgt, True):
            self._effect_section()
            self._reload_section()
            self._bake_section()
            self._presets_section()
            self._params_section()
            self._splitter("left", x + w, y, hgt)
        imgui.end()

    def _effect_section(self) -> None:
        h, st = self.host, self.host.state
        imgui.separator_text("Effect")
        imgui.set_next_item_width(-_FLT_MIN_WIDTH)
        # the first frame does not wait for every other plugin to be found and imported
        ready = h.frame_index > 0
        entries = h.effect_entries() if ready else []
        current = st.effect_name
        if imgui.begin_combo("##effect", f"{h.effect_title()}  ({current})",
                             int(imgui.ComboFlags_.height_large)):
            if imgui.is_window_appearing():  # the list opens: a plugin added or fixed since?
                h.refresh_effects()
                entries = h.effect_entries()
            for e in entries:
                imgui.push_id(e["name"])
                if e["error"]:
                    # selectable: it opens showing its error, and fixing effect.py loads it
                    imgui.push_style_color(imgui.Col_.text, ERROR)
                    sel, _ = imgui.selectable(f"{icon('warn', '!')}  {e['name']}  (failed to "
                                              "load)", e["name"] == current)
                    imgui.pop_style_color()
                    if sel and e["name"] != current:
                        self.switch_to("broken-effect", e["name"])
                    if imgui.begin_item_tooltip():
                        imgui.push_text_wrap_pos(520)
                        imgui.text_unformatted(e["error"])
                        imgui.pop_text_wrap_pos()
                        imgui.end_tooltip()
                else:
                    sel, _ = imgui.selectable(f"{e['title']}##{e['name']}", e["name"] == current)
                    imgui.same_line()
                    imgui.text_disabled(e["name"])
                    if e["description"]:
                        imgui.set_item_tooltip(e["description"])
                    if sel and e["name"] != current:
                        self.switch_to("effect", e["name"])
                imgui.pop_id()
            imgui.end_combo()
        desc = h.effect_description()
        if desc:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(DIM, desc)
            imgui.pop_text_wrap_pos()
        broken = [e for e in entries if e["error"]]
        problems = h.registry_problems() if ready else []
        if broken or problems:
            imgui.push_style_color(imgui.Col_.text, ERROR)
            opened = imgui.tree_node_ex(f"{icon('warn', '!')} {len(broken) + len(problems)} "
                                        "plugin problem(s)##plugins")
            imgui.pop_style_color()
            if opened:
                imgui.push_text_wrap_pos(0.0)
                for e in broken:
                    imgui.text_colored(ERROR, e["name"])
                    imgui.text_unformatted(e["error"])
                for p in problems:
                    imgui.text_unformatted(p)
                imgui.pop_text_wrap_pos()
                imgui.tree_pop()

    def _reload_section(self) -> None:
        h = self.host
        if imgui.button(f"{icon('reload')} Reload##reload"):
            h.reload_now()
        imgui.set_item_tooltip("Rebuild the shaders and re-import effect.py now (F5)")
        imgui.same_line()
        ch, watching = imgui.checkbox("Watch files", h.watching)
        if ch:
            h.set_watching(watching)
        imgui.set_item_tooltip("Rebuild automatically when a shader, include or effect.py "
                               "changes on disk")
        info = h.reload_info()
        if info:
            imgui.same_line()
            imgui.text_disabled(info)
        if imgui.button(f"{icon('pen')} Code editor (F4)##editor.toggle"):
            self.show_editor = not self.show_editor
        self.rects["editor.toggle"] = _rect()
        imgui.set_item_tooltip("Edit the effect's shaders, includes and effect.py in the app; "
                               "Ctrl+S saves and the watcher reloads")
        errors = h.effect_errors()
        if errors:
            self._errors_box(errors)
        notes = list(getattr(h.live, "notes", ()) or ())
        problems = getattr(h, "effect_warnings", lambda: [])()
        if notes or problems:
            imgui.push_text_wrap_pos(0.0)
            for n in notes:
                imgui.text_colored(ACCENT, f"{icon('dot', '-')} {n}")
            for i, w in enumerate(problems):  # a parameter with no uniform, a uniform unset
                imgui.text_colored(ACCENT, f"{icon('warn', '!')} {w}")
                self.rects[f"reload.warning.{i}"] = _rect()
            imgui.pop_text_wrap_pos()

    def _bake_section(self) -> None:
        """A progress bar with ETA and Cancel for each running bake; Restart after Cancel."""
        states = getattr(self.host, "bake_states", lambda: [])()
        for st in states:
            name = st.spec.name
            if st.status == "running":
                eta = st.eta()
                text = f"{st.label} {100 * st.progress:.0f}%" + \
                    (f"  ETA {eta:.0f} s" if eta is not None else "")
                imgui.progress_bar(st.progress, imgui.ImVec2(-90, 0), text)
                self.rects[f"bake.progress.{name}"] = _rect()
                imgui.same_line()
                if imgui.button(f"Cancel##bake.cancel.{name}", imgui.ImVec2(-_FLT_MIN_WIDTH, 0)):
                    self.host.cancel_bake(name)
                self.rects[f"bake.cancel.{name}"] = _rect()
                imgui.set_item_tooltip("Stop this bake (the effect shows its fallback)")
            elif st.status == "cancelled":
                imgui.text_disabled(f"{st.label}: bake cancelled")
                imgui.same_line()
                if imgui.button(f"Restart##bake.restart.{name}"):
                    self.host.restart_bake(name)
                self.rects[f"bake.restart.{name}"] = _rect()
            else:
                self.rects.pop(f"bake.progress.{name}", None)
                self.rects.pop(f"bake.cancel.{name}", None)

    def _errors_box(self, errors: list[Any]) -> None:
        """The located errors: file:line, message, the source line, a traceback on demand."""
        imgui.push_style_color(imgui.Col_.child_bg, imgui.ImVec4(0.22, 0.08, 0.08, 1.0))
        n_lines = sum(3 + (1 if e.traceback else 0) for e in errors)
        height = min(300.0, imgui.get_text_line_height_with_spacing() * (n_lines + 1) + 14)
        imgui.begin_child("##errors", imgui.ImVec2(0, height), int(imgui.ChildFlags_.borders))
        imgui.text_colored(ERROR, f"{icon('warn', '!')}  {len(errors)} error(s) - "
                                  + self._keeps_running())
        for i, e in enumerate(errors):
            imgui.push_id(i)
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ACCENT, e.location())
            if e.file and imgui.is_item_hovered():
                imgui.set_tooltip("click: show it in the code editor")
            if e.file and imgui.is_item_clicked():
                self.show_editor = True
                self.editor.reveal(e.file, e.line)
            imgui.text_unformatted(e.message)
            imgui.pop_text_wrap_pos()
            if e.source_line:
                _mono_text(f"{e.line:>5} | {e.source_line.rstrip()}", DIM)
            if e.traceback and imgui.tree_node("Python traceback##tb"):
                _mono_text(e.traceback.rstrip(), None)
                imgui.tree_pop()
            imgui.pop_id()
        imgui.end_child()
        imgui.pop_style_color()

    def _presets_section(self) -> None:
        st = self.host.state
        if not self._section("Presets"):
            return
        presets = st.presets()
        names = [p.name for p in presets]
        label = (st.preset or "(defaults)") + ("  *" if self.dirty else "")
        imgui.set_next_item_width(-_FLT_MIN_WIDTH)
        if imgui.begin_combo("##preset", label):
            for p in presets:
                sel, _ = imgui.selectable(f"{p.name}##{p.name}", p.name == st.preset)
                imgui.same_line()
                imgui.text_disabled("user" if p.user else "built-in")
                if imgui.is_item_hovered():
                    imgui.set_tooltip(str(p.path))
                if sel:
                    self.switch_to("preset", p.name)
            imgui.end_combo()
        self.rects["preset.combo"] = _rect()
        current = next((p for p in presets if p.name == st.preset), None)
        can_edit = current is not None and current.user
        if imgui.button(f"{icon('save')} Save##preset.save"):
            if can_edit:
                st.save_preset(current.name)
            else:
                self.preset_name = _suggest_name(st.preset, names)
                imgui.open_popup("Save preset as")
        self.rects["preset.save"] = _rect()
        imgui.set_item_tooltip("Overwrite the current user preset (built-ins: save a copy)")
        imgui.same_line()
        if imgui.button("Save as...##preset.saveas"):
            self.preset_name = _suggest_name(st.preset, names)
            imgui.open_popup("Save preset as")
        self.rects["preset.saveas"] = _rect()
        imgui.same_line()
        imgui.begin_disabled(not can_edit)
        if imgui.button(f"{icon('pen')}##preset.rename"):
            self.rename_to = st.preset or ""
            imgui.open_popup("Rename preset")
        imgui.set_item_tooltip("Rename this user preset")
        imgui.same_line()
        if imgui.button(f"{icon('trash', 'Del')}##preset.delete"):
            imgui.open_popup("Delete preset?")
        imgui.set_item_tooltip("Delete this user preset")
        imgui.end_disabled()
        imgui.same_line()
        if imgui.button(f"{icon('reset')} All##reset_all"):
            st.reset_all()
        self.rects["reset_all"] = _rect()
        imgui.set_item_tooltip("Reset every parameter of the effect to its default")
        if st.preset_error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ERROR, st.preset_error)
            imgui.pop_text_wrap_pos()
            if imgui.small_button("dismiss##preset_error"):
                st.preset_error = ""
        self._preset_popups(st, current)

    def _preset_popups(self, st: Any, current: Any) -> None:
        flags = int(imgui.WindowFlags_.always_auto_resize)
        esc = imgui.is_key_pressed(imgui.Key.escape, False)  # Esc cancels each dialog
        if imgui.begin_popup_modal("Save preset as", None, flags)[0]:
            imgui.text("Name of the new preset:")
            if imgui.is_window_appearing() or self._refocus_name:
                self._refocus_name = False  # after a refused name: type on at once
                imgui.set_keyboard_focus_here()
            imgui.set_next_item_width(280)
            enter, self.preset_name = imgui.input_text(
                "##preset.name", self.preset_name,
                _ENTER)
            self.rects["preset.name"] = _rect()
            exists = any(p.name == self.preset_name.strip() and p.user for p in st.presets())
            if exists:
                imgui.text_colored(ACCENT, "a user preset of that name will be overwritten")
            ok = imgui.button("Save##preset.ok", imgui.ImVec2(120, 0))
            self.rects["preset.ok"] = _rect()
            imgui.same_line()
            if imgui.button("Cancel", imgui.ImVec2(120, 0)) or esc:
                imgui.close_current_popup()
            elif ok or enter:
                if st.save_preset(self.preset_name):
                    imgui.close_current_popup()
                else:
                    self._refocus_name = True
            imgui.end_popup()
        if imgui.begin_popup_modal("Rename preset", None, flags)[0]:
            if imgui.is_window_appearing():
                imgui.set_keyboard_focus_here()
            imgui.set_next_item_width(280)
            enter, self.rename_to = imgui.input_text(
                "##preset.rename_to", self.rename_to,
                _ENTER)
            ok = imgui.button("Rename", imgui.ImVec2(120, 0))
            imgui.same_line()
            if imgui.button("Cancel", imgui.ImVec2(120, 0)) or esc:
                imgui.close_current_popup()
                ok = enter = False
            if (ok or enter) and current is not None and st.rename_preset(current.name,
                                                                          self.rename_to):
                imgui.close_current_popup()
            imgui.end_popup()
        if imgui.begin_popup_modal("Delete preset?", None, flags)[0]:
            imgui.text(f"Delete the user preset '{st.preset}'? This cannot be undone.")
            if imgui.button("Delete", imgui.ImVec2(120, 0)):
                if current is not None:
                    st.delete_preset(current.name)
                imgui.close_current_popup()
            imgui.same_line()
            if imgui.button("Cancel", imgui.ImVec2(120, 0)) or esc:
                imgui.close_current_popup()
            imgui.end_popup()

    def _params_section(self) -> None:
        st, h = self.host.state, self.host
        schema = st.schema
        eff = st.effect_name
        if len(schema) == 0:
            imgui.text_disabled("this effect has no parameters")
            return
        if self._groups is None or self._groups[0] is not schema:
            self._groups = (schema, schema.groups())
            # the label column fits the longest label (in full), and the panel widens to keep
            # room for the widgets (unless its width was dragged)
            self.label_w = max(imgui.calc_text_size(p.label).x for p in schema) + 8.0
            if not self.left_sized_by_user:
                self.left_w = float(_clip(max(self.LEFT_W, self.label_w + 250.0), 260, 700))
        values = st.values
        thumbnail = h.thumbnail
        reset_size = imgui.ImVec2(imgui.get_frame_height(), 0)
        label_w = min(self.label_w, imgui.get_content_region_avail().x * 0.55)
        for group, params in self._groups[1].items():
            if not self._section(f"{group}##group.{group}"):
                continue
            if not imgui.begin_table(f"##params.{group}", 3, _TABLE):
                continue
            imgui.table_setup_column("label", _COL_FIXED, label_w)
            imgui.table_setup_column("widget", _COL_STRETCH, 1.0)
            imgui.table_setup_column("reset", _COL_FIXED, reset_size.x)
            for p in params:
                self._param_row(p, eff, st, values, thumbnail, reset_size)
            imgui.end_table()

    def _row_ids(self, p: Param, eff: str) -> tuple[str, str, str]:
        """(widget id, reset button label, reset rect key) of a parameter, made once."""
        hit = self._row_cache.get((eff, p.id))
        if hit is None or hit[0] is not p:
            hit = self._row_cache[(eff, p.id)] = (
                p, f"##{eff}.{p.id}", f"{icon('reset', 'R')}##reset.{p.id}", f"reset.{p.id}")
        return hit[1:]

    def _param_row(self, p: Param, eff: str, st: Any, values: dict[str, Any],
                   thumbnail: Callable[[str], Any], reset_size: Any) -> None:
        wid, reset_label, reset_key = self._row_ids(p, eff)
        value = values[p.id]
        imgui.table_next_row()
        imgui.table_next_column()
        changed_default = value != p.default  # st.is_changed, without the schema lookup
        imgui.align_text_to_frame_padding()
        if changed_default:
            imgui.text_colored(ACCENT, p.label)
        else:
            imgui.text_unformatted(p.label)
        if imgui.is_item_hovered():
            imgui.set_tooltip(_tooltip(p))
        imgui.table_next_column()
        imgui.set_next_item_width(-_FLT_MIN_WIDTH)
        ch, v = param_widget(p, value, wid, thumbnail)
        self.rects[p.id] = _rect()
        self.drawn.append(p.id)
        if imgui.is_item_hovered(_HOVER_DELAY) and p.help:
            imgui.set_tooltip(_tooltip(p))
        if ch:
            st.set_value(p.id, v)
        imgui.table_next_column()
        imgui.begin_disabled(not changed_default)
        if imgui.button(reset_label, reset_size):
            st.reset(p.id)
        self.rects[reset_key] = _rect()
        imgui.end_disabled()
        if changed_default and imgui.is_item_hovered(_FOR_TOOLTIP):  # = set_item_tooltip
            imgui.set_tooltip(f"Reset to {p.format(p.default)}")

    # --- right: scene, time, capture, performance ----------------------------------------------
    def _right_panel(self, x: float, y: float, w: float, hgt: float) -> None:
        if self._panel_window("Scene##panel", x, y, w, hgt, False):
            self._mesh_section()
            self._camera_section()
            self._light_section()
            self._time_section()
            self._capture_section()
            self._perf_section()
            self._splitter("right", x, y, hgt)
        imgui.end()

    def _mesh_section(self) -> None:
        st, h = self.host.state, self.host
        if not self._section("Mesh"):
            return
        if not getattr(h.live.effect, "draws_mesh", True):
            imgui.text_disabled("this effect draws no mesh")
        names = h.mesh_names()
        imgui.set_next_item_width(-_FLT_MIN_WIDTH)
        shown = st.mesh_name if st.mesh_name in names else Path(st.mesh_name).name
        if imgui.begin_combo("##mesh", shown, int(imgui.ComboFlags_.height_large)):
            for n in names:
                if imgui.selectable(n, n == st.mesh_name)[0] and n != st.mesh_name:
                    h.set_mesh(n)
            recent = [r for r in getattr(st, "recent_meshes", ()) if r not in names]
            if recent:
                imgui.separator_text("files loaded")
            current = getattr(getattr(st, "mesh", None), "source", "")
            for i, r in enumerate(recent):
                now = current and str(Path(current).expanduser().resolve()) == r
                if imgui.selectable(f"{Path(r).name}##recent{i}", bool(now))[0] and not now:
                    h.set_mesh(r)
                self.rects[f"mesh.recent.{i}"] = _rect()
                imgui.set_item_tooltip(r)
            imgui.end_combo()
        self.rects["mesh.combo"] = _rect()
        avail = imgui.get_content_region_avail().x
        imgui.set_next_item_width(avail - 60)
        enter, self.mesh_path = imgui.input_text_with_hint(
            "##mesh.path", "path to .obj .ply .stl .glb ...", self.mesh_path,
            _ENTER)
        self.rects["mesh.path"] = _rect()
        imgui.same_line()
        if (imgui.button("Load##mesh.load", imgui.ImVec2(-_FLT_MIN_WIDTH, 0)) or enter) \
                and self.mesh_path.strip():
            h.set_mesh(self.mesh_path.strip())
        self.rects["mesh.load"] = _rect()
        if st.mesh_error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ERROR, st.mesh_error)
            imgui.pop_text_wrap_pos()
        m = st.mesh
        if m is not None:
            imgui.text_disabled(f"{m.vertex_count:,} vertices  {m.face_count:,} triangles  "
                                f"{'UVs' if m.has_uvs else 'no UVs'}")
        ch, st.wireframe = imgui.checkbox("Wireframe overlay (W)", st.wireframe)
        if st.wireframe:
            imgui.same_line()
            _, c = imgui.color_edit3("##wire.color", list(st.wire_color),
                                     _COLOR_NO_INPUTS)
            st.wire_color = tuple(c)
        most = max(1, int(getattr(getattr(self.host, "ctx", None), "max_samples", 8)))
        choices = [n for n in (1, 2, 4, 8) if n <= most]  # only what the renderer can draw
        cur = max(1, st.msaa)
        imgui.set_next_item_width(imgui.calc_text_size("8x MSAA").x
                                  + imgui.get_frame_height() + 4 * imgui.get_style().frame_padding.x)
        if imgui.begin_combo("Anti-aliasing##msaa", "off" if cur <= 1 else f"{cur}x MSAA"):
            for n in choices:
                if imgui.selectable("off" if n == 1 else f"{n}x MSAA", n == cur)[0]:
                    st.msaa = n
            imgui.end_combo()
        if imgui.is_item_hovered():
            imgui.set_tooltip("Multisampling of the render (--msaa N): smooth mesh and line "
                              f"edges. This renderer draws at most {most}x.")
        self.rects["msaa.combo"] = _rect()
        self._render_scale_combo()

    def _render_scale_combo(self) -> None:
        st = self.host.state
        cur = st.render_scale
        shown = (f"auto ({render_scale.label(self.host.render_divisor())})"
                 if cur == render_scale.AUTO else render_scale.label(cur))
        imgui.set_next_item_width(imgui.calc_text_size("auto (1/4)").x
                                  + imgui.get_frame_height() + 4 * imgui.get_style().frame_padding.x)
        if imgui.begin_combo("Render scale##render_scale", shown):
            for choice in (*render_scale.DIVISORS, render_scale.AUTO):
                text = "auto" if choice == render_scale.AUTO else render_scale.label(choice)
                if imgui.selectable(text, choice == cur)[0]:
                    st.render_scale = choice
                    self.host.auto_scale.reset()
            imgui.end_combo()
        if imgui.is_item_hovered():
            imgui.set_tooltip("Draw the effect at a share of the viewport's pixels per axis, each "
                              "shown as a block (--render-scale): for heavy shaders on a slow "
                              "GPU. auto: coarser while frames take over 40 ms (a coarse "
                              "frame without MSAA), finer again when they are under 30 ms, and "
                              "sharp once the image is still. "
                              "Render captures (F12) and shaderplay render always draw every "
                              "pixel; a window capture saves what the window shows.")
        self.rects["render_scale.combo"] = _rect()

    def _camera_section(self) -> None:
        st = self.host.state
        if not self._section("Camera"):
            return
        cam = st.scene.camera
        v = _drag_row("camera", [cam.yaw, cam.pitch, cam.distance],
                      ("yaw %.1f", "pitch %.1f", "dist %.2f"), (0.25, 0.25, 0.01), (
                          "yaw: degrees around the up axis (0: looking from +z, the front)",
                          "pitch: degrees above the horizon", "distance to the target"),
                      self.rects)
        cam.yaw, cam.pitch = v[0] % 360.0, float(_clip(v[1], -89, 89))
        cam.distance = float(_clip(v[2], 0.2, 100))
        imgui.set_next_item_width(-_FLT_MIN_WIDTH)
        _, cam.fov = imgui.drag_float("##fov", cam.fov, 0.25, 10, 100, "field of view %.0f deg")
        cam.fov = float(_clip(cam.fov, 10, 100))
        if imgui.button(f"{icon('frame')} Frame (F)"):
            st.frame_mesh()
        imgui.same_line()
        if imgui.button(f"{icon('reset')} Reset (Home)"):
            st.reset_camera()
        imgui.same_line()
        imgui.text_disabled("(?)")
        imgui.set_item_tooltip("In the 3D view: drag to orbit, right/middle drag to pan, wheel "
                               "to zoom; arrows orbit, Page Up/Down zoom.")

    def _light_section(self) -> None:
        st = self.host.state
        if not self._section("Light & background"):
            return
        light = st.scene.light
        imgui.align_text_to_frame_padding()
        imgui.text("Light from")
        imgui.same_line()
        tip = "{} of the direction towards the light (world space; drag, Ctrl+click to type)"
        d = _drag_row("light", list(light.direction), ("x %.2f", "y %.2f", "z %.2f"),
                      (0.01,) * 3, tuple(tip.format(a) for a in "xyz"), self.rects,
                      (-1.0, 1.0))
        if math.hypot(*d) > 1e-6:  # np.linalg.norm costs ~20x more for three floats
            light.direction = tuple(d)
        imgui.push_item_width(-_FLT_MIN_WIDTH)
        _, light.ambient = imgui.slider_float("##ambient", light.ambient, 0.0, 1.0,
                                              "ambient %.2f")
        imgui.pop_item_width()
        _, c = imgui.color_edit3("Light colour", list(light.color),
                                 _COLOR_FLOAT | _COLOR_NO_INPUTS)
        light.color = tuple(c)
        imgui.same_line(0, imgui.get_style().item_spacing.x * 3)
        _, bg = imgui.color_edit3("Background", list(st.scene.background),
                                  _COLOR_FLOAT | _COLOR_NO_INPUTS)
        st.scene.background = tuple(bg)
        _, st.scene.headlight = imgui.checkbox("Headlight", st.scene.headlight)
        imgui.set_item_tooltip("The light follows the camera (from the eye's direction).")
        imgui.same_line()
        if imgui.button(f"{icon('reset')} Reset light"):
            st.reset_light()

    def _time_section(self) -> None:
        clock = self.host.state.clock
        if not self._section("Time"):
            return
        animated = self.host.effect_animated()
        imgui.begin_disabled(not animated)
        if imgui.button(f"{icon('pause', '||') if clock.playing else icon('play', '>')}"
                        f"##play", imgui.ImVec2(imgui.get_frame_height() * 1.6, 0)):
            clock.toggle()
        imgui.set_item_tooltip("Play / pause (Space)")
        imgui.same_line()
        if imgui.button(f"{icon('rewind', '|<')}##rewind",
                        imgui.ImVec2(imgui.get_frame_height() * 1.6, 0)):
            clock.reset()
        imgui.set_item_tooltip("Back to t = 0")
        imgui.same_line()
        imgui.set_next_item_width(-_FLT_MIN_WIDTH)
        top = max(10.0, math.ceil(clock.time / 10.0) * 10.0)
        ch, t = imgui.slider_float("##time", clock.time, 0.0, top, "t = %.3f s")
        if ch:
            clock.time = max(0.0, t)
        imgui.set_item_tooltip("Scrub (Ctrl+click to type an exact time)")
        imgui.end_disabled()
        if animated:
            imgui.set_next_item_width(-_FLT_MIN_WIDTH)
            _, clock.speed = imgui.slider_float("##speed", clock.speed, 0.0, 4.0,
                                                "speed %.2fx")
        else:
            imgui.text_disabled("this effect does not animate: time stands still")

    def _capture_section(self) -> None:
        st, h = self.host.state, self.host
        if not self._section("Capture", default_open=False):
            return
        if imgui.button(f"{icon('image')} Render (F12)"):
            h.capture_render()
        imgui.set_item_tooltip("Save the effect's frame without GUI as PNG, with the effect, "
                               "preset and every parameter value in its metadata")
        imgui.same_line()
        if imgui.button(f"{icon('window')} Window"):
            h.request_window_capture()
        imgui.set_item_tooltip("Save the whole window, GUI included (Shift+F12)")
        _, self.capture_size_mode = imgui.combo("Size", self.capture_size_mode,
                                                ["viewport", "custom"])
        if self.capture_size_mode == 1:
            _, self.custom_size = imgui.input_int2("WxH", self.custom_size)
            self.custom_size = [int(_clip(v, 16, 8192)) for v in self.custom_size]
        imgui.set_next_item_width(120)
        _, st.sequence_frames = imgui.input_int("frames", st.sequence_frames)
        st.sequence_frames = int(_clip(st.sequence_frames, 1, 100000))
        imgui.set_next_item_width(120)
        _, st.sequence_fps = imgui.input_float("fps", st.sequence_fps, 1.0, 10.0, "%.2f")
        st.sequence_fps = float(_clip(st.sequence_fps, 0.1, 1000.0))
        job = h.sequence
        if job is not None and not job.finished:
            imgui.progress_bar(job.done / job.frames, imgui.ImVec2(-_FLT_MIN_WIDTH, 0),
                               f"{job.done}/{job.frames}")
        elif imgui.button(f"{icon('film')} Image sequence"):
            h.start_sequence()
        imgui.set_item_tooltip("N frames from the current time at a fixed time step "
                               "(1/fps), written as PNGs")
        imgui.text_disabled(f"folder: {st.capture_dir}")

    def _perf_section(self) -> None:
        h, st = self.host, self.host.state
        if not self._section("Performance"):
            return
        s, m = h.stats, self.summary
        imgui.text(f"{m['fps']:6.1f} fps   {m['frame']:6.2f} ms/frame")
        imgui.text_colored(DIM, f"CPU (Python) {m['cpu']:5.2f} ms   GUI {m['gui']:5.2f} ms")
        gl = m["gl"]
        q = m["query"]
        imgui.text_colored(DIM, (f"GL {gl:5.2f} ms (finish)" if st.accurate_timing else
                                 "GL  - (turn on accurate timing)")
                           + (f"   GPU query {q:5.2f} ms" if q > 0 else ""))
        if not getattr(h, "effect_redrawn", True):
            imgui.text_colored(DIM, "still image: shown again, not drawn")
            imgui.text_colored(DIM, "idle: presents only when a pixel changes")
        _, st.accurate_timing = imgui.checkbox("Accurate timing (ctx.finish)",
                                               st.accurate_timing)
        imgui.set_item_tooltip(
            "Waits for the GL to finish after the effect and after the GUI each frame, so the GL "
            "time is real wall time (and the frame rate drops a little). Draws the effect every "
            "frame, also when its image does not change.\nGPU timer queries "
            "under-report 10-70x on software renderers such as llvmpipe: trust the finish time.")
        # the plot takes what is left of the panel (60..130 px): not cut off at the bottom
        plot_h = float(_clip(imgui.get_content_region_avail().y
                             - 2 * imgui.get_style().item_spacing.y, 60, 130))
        # a point per 2 pixels at most, each the slowest frame of its bucket: 300 frames drawn
        # one point each were ~5,800 of the default layout's ~13,000 GUI indices (llvmpipe
        # pays for every vertex on the CPU), and a spike still shows at its full height
        width = max(imgui.get_content_region_avail().x, 1.0)
        n = min(s.count, s.n)
        keys = ("frame", "cpu", "gl") if st.accurate_timing else ("frame", "cpu")
        xs, ys = s.peaks(keys, max(1, math.ceil(2.0 * n / width)))
        if implot.begin_plot("##frametimes", imgui.ImVec2(-1, plot_h), _PLOT):
            first = s.count - n
            implot.setup_axes("", "ms", _AXIS_NO_TICKS, _AXIS_AUTO_FIT)
            implot.setup_axis_limits(implot.ImAxis_.x1, float(first) if n else 0.0,
                                     float(first + n - 1) if n > 1 else 1.0,
                                     implot.Cond_.always)
            implot.setup_legend(implot.Location_.north_west, _LEGEND_HORIZONTAL)
            if n:
                for key, row in zip(keys, ys, strict=True):
                    implot.plot_line(key, xs, row)
            implot.end_plot()
        imgui.set_item_tooltip("Milliseconds per frame over the last frames; where frames share "
                               "a point, it is the slowest of them.")

    # --- overlay -------------------------------------------------------------------------------
    def _overlay(self) -> None:
        st, h = self.host.state, self.host
        x, y, w, hgt = self.viewport
        flags = _OVERLAY
        strip = self._error_strip(x, y, w)
        if self.show_hud:
            imgui.set_next_window_pos(imgui.ImVec2(x + 10, y + 10 + strip))
            imgui.set_next_window_bg_alpha(0.55)
            if imgui.begin("##hud", None, flags):
                m = self.summary
                still = not getattr(h, "effect_redrawn", True)
                # idle: nothing is presented; the numbers are the last frames that drew
                imgui.text(f"{m['fps']:5.1f} fps  {m['frame']:5.2f} ms"
                           + ("  still" if still else "")
                           + (", idle" if getattr(h, "idle_frame", False) else ""))
                imgui.text_colored(DIM, f"t = {st.clock.time:7.3f} s"
                                        f"{'' if st.clock.playing else '  (paused)'}")
                vw, vh = h.viewport_px[2], h.viewport_px[3]
                d = getattr(h, "drawn_divisor", 1)
                scale = (f"  drawn at {render_scale.label(d)}: "
                         f"{'x'.join(map(str, render_scale.scaled_size((vw, vh), d)))}"
                         # (auto's coarse frames have no multisampling: see render_scale)
                         + (", no MSAA" if st.render_scale == render_scale.AUTO and st.msaa > 1
                            else "") if d > 1 else "")
                # a mesh file by its name, not its whole path (a long path widened the HUD
                # over the side panel)
                imgui.text_colored(DIM, f"{Path(st.mesh_name).name}  {vw}x{vh}{scale}")
                live = getattr(h, "live", None)  # an effect's own HUD lines (timings...)
                for line in getattr(getattr(live, "effect", None), "hud_lines", None) or ():
                    imgui.text_colored(DIM, str(line))
                wp, ws = imgui.get_window_pos(), imgui.get_window_size()
                self.rects["hud"] = (wp.x, wp.y, wp.x + ws.x, wp.y + ws.y)
            imgui.end()
        msg = st.last_message
        if self.quit_prompt or self.switch_prompt is not None:
            msg = None  # a toast drew over the question's first line (QA): it waits
        if msg is not None and time.monotonic() - msg.at < (8.0 if msg.level == "error" else 4.0):
            imgui.set_next_window_pos(imgui.ImVec2(x + 10, y + hgt - 10), 0,
                                      imgui.ImVec2(0.0, 1.0))
            imgui.set_next_window_bg_alpha(0.75)
            imgui.set_next_window_size_constraints(imgui.ImVec2(0, 0),
                                                   imgui.ImVec2(max(w - 20, 50), 400))
            if imgui.begin("##toast", None, flags):
                imgui.push_text_wrap_pos(max(w - 40, 50))
                imgui.text_colored(ERROR if msg.level == "error" else OK, msg.text)
                imgui.pop_text_wrap_pos()
            imgui.end()

    def _keeps_running(self) -> str:
        """What the viewport shows while there are errors."""
        live = getattr(self.host, "live", None)
        if live is not None and getattr(live, "placeholder", False):
            return "its effect.py has not loaded yet: fix it and save"
        if live is not None and not getattr(live, "ever_rendered", True):
            return "no good version of this effect exists yet: fix it and save"
        return "the last good version keeps running"

    def _error_strip(self, x: float, y: float, w: float) -> float:
        """A red strip across the top of the viewport naming the first error; returns its height."""
        errors = self.host.effect_errors()
        self.overlay_lines = []
        if not errors:
            return 0.0
        e = errors[0]
        lines = [e.headline()]
        if e.source_line:
            lines.append(f"{e.line:>5} | {e.source_line.strip()}")
        more = len(errors) - 1
        tail = self._keeps_running()
        if more:
            tail = f"(+{more} more)  " + tail
        self.overlay_lines = lines
        self.overlay_tail = tail
        imgui.set_next_window_pos(imgui.ImVec2(x, y))
        imgui.set_next_window_size(imgui.ImVec2(w, 0))
        imgui.push_style_color(imgui.Col_.window_bg, imgui.ImVec4(0.55, 0.07, 0.07, 0.88))
        imgui.push_style_color(imgui.Col_.border, imgui.ImVec4(1.0, 0.35, 0.3, 1.0))
        hgt = 0.0
        if imgui.begin("##errorstrip", None, _STRIP):
            imgui.push_text_wrap_pos(max(w - 16, 50))
            imgui.text_colored(imgui.ImVec4(1, 1, 1, 1), f"{icon('warn', '!')}  {lines[0]}")
            imgui.pop_text_wrap_pos()
            if len(lines) > 1:
                _mono_text(lines[1], imgui.ImVec4(1.0, 0.85, 0.8, 1.0))
            if e.traceback and not e.source_line:
                tb = e.traceback.rstrip().splitlines()
                _mono_text("\n".join(tb[-3:]), imgui.ImVec4(1.0, 0.85, 0.8, 1.0))
            imgui.text_colored(imgui.ImVec4(1.0, 0.75, 0.7, 1.0), tail)
            hgt = imgui.get_window_height()
        imgui.end()
        imgui.pop_style_color(2)
        return hgt

    def switch_to(self, kind: str, name: str) -> None:
        """Load a preset or open another effect; with unsaved values, ask first (they were
        thrown away without a word: there is no undo)."""
        if self.host.state.dirty:
            self.switch_prompt = (kind, name)
        else:
            self._do_switch(kind, name)

    def _do_switch(self, kind: str, name: str) -> None:
        if kind == "preset":
            self.host.state.load_preset(name)
        else:  # a broken plugin chosen as such opens showing its error (see open_effect)
            self.host.open_effect(name, start_broken=kind == "broken-effect")

    def _switch_popup(self) -> None:
        """Asked when a preset or another effect is chosen while the values are unsaved."""
        title = "Unsaved changes"
        is_open = imgui.is_popup_open(title)
        if self.switch_prompt is None and not is_open:
            return
        if self.switch_prompt is not None and not is_open:
            imgui.open_popup(title)
        io = imgui.get_io()
        imgui.set_next_window_pos(imgui.ImVec2(io.display_size.x / 2, io.display_size.y / 2),
                                  imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        if imgui.begin_popup_modal(title, None, imgui.WindowFlags_.always_auto_resize)[0]:
            if self.switch_prompt is None:  # cancelled with Esc (handled by the window)
                imgui.close_current_popup()
                imgui.end_popup()
                return
            kind, name = self.switch_prompt
            st = self.host.state
            what = f"preset '{name}'" if kind == "preset" else f"the effect '{name}'"
            imgui.text(f"The values of preset '{st.preset}' were changed and not saved."
                       if st.preset else "The values were changed from the defaults and not "
                       "saved.")
            imgui.text(f"Switching to {what} loses them.")
            imgui.spacing()
            if imgui.button("Discard and switch"):
                self.switch_prompt = None
                imgui.close_current_popup()
                self._do_switch(kind, name)
            self.rects["switch.discard"] = _rect()
            imgui.same_line()
            # Enter keeps the values (as Esc): a default that throws work away is one key away
            if _default_button("Cancel (Esc)"):
                self.switch_prompt = None
                imgui.close_current_popup()
            self.rects["switch.cancel"] = _rect()
            imgui.end_popup()

    def _quit_popup(self) -> None:
        """Asked on Esc / Ctrl+Q when something is unsaved: quit anyway, save and quit, cancel."""
        name = "Quit shaderplay?"
        is_open = imgui.is_popup_open(name)
        if not self.quit_prompt and not is_open:
            return
        if self.quit_prompt and not is_open:
            imgui.open_popup(name)
        io = imgui.get_io()
        imgui.set_next_window_pos(imgui.ImVec2(io.display_size.x / 2, io.display_size.y / 2),
                                  imgui.Cond_.appearing, imgui.ImVec2(0.5, 0.5))
        if imgui.begin_popup_modal(name, None, imgui.WindowFlags_.always_auto_resize)[0]:
            if not self.quit_prompt:  # cancelled with Esc (handled by the window)
                imgui.close_current_popup()
                imgui.end_popup()
                return
            imgui.text("Quitting now loses:")
            for r in self.quit_prompt:
                imgui.bullet_text(r)
            imgui.spacing()
            tabs = [t for t in self.editor.tabs if t.dirty]
            # Enter: save the files and quit when files are unsaved, else stay (as Esc) --
            # never the button that loses work
            if imgui.button("Quit without saving"):
                self.quit_prompt = []
                imgui.close_current_popup()
                self.host.quit()
            self.rects["quit.discard"] = _rect()
            if tabs:
                imgui.same_line()
                if _default_button("Save files and quit"):
                    for t in tabs:
                        self.editor.save(t)
                    self.quit_prompt = []
                    imgui.close_current_popup()
                    self.host.request_quit()  # quits, or asks again about what is left
                self.rects["quit.save"] = _rect()
                imgui.set_item_tooltip("Save every changed editor tab, then quit (asks again "
                                       "if preset changes are still unsaved).")
            imgui.same_line()
            if _default_button("Cancel (Esc)", default=not tabs):
                self.quit_prompt = []
                imgui.close_current_popup()
            self.rects["quit.cancel"] = _rect()
            imgui.end_popup()

    def _help_window(self) -> None:
        imgui.set_next_window_size(imgui.ImVec2(420, 0), imgui.Cond_.appearing)
        opened, self.show_help = imgui.begin("Keys and mouse", self.show_help)
        if opened:
            for k, what in [
                ("Left drag", "orbit the camera"), ("Right / middle drag", "pan"),
                ("Wheel", "zoom"), ("F", "frame the mesh"), ("Home", "reset the camera"),
                ("Space", "play / pause time"), ("W", "wireframe overlay"),
                ("F5", "reload shaders and effect.py"), ("F12", "capture the render (no GUI)"),
                ("Shift+F12", "capture the window"), ("F1 / F2 / F3", "effect / scene panel, HUD"),
                ("F4", "code editor"), ("Ctrl+S", "save the file in the editor"),
                ("Ctrl+Z / Ctrl+Y", "undo / redo in the editor, a word at a time"),
                ("Ctrl+click a slider", "type an exact value"),
                ("Esc, Ctrl+Q", "quit (asks when a preset or a file is unsaved)"),
                ("Esc in the editor", "close its find bar, then leave the text"),
                ("Enter in a question", "the button marked (Enter)"),
            ]:
                imgui.text_colored(ACCENT, f"{k:<22}")
                imgui.same_line(170)
                imgui.text(what)
        imgui.end()


def _drag_row(name: str, values: list[float], formats: tuple[str, ...],
              speeds: tuple[float, ...], tips: tuple[str, ...], rects: dict,
              bounds: tuple[float, float] = (0.0, 0.0)) -> list[float]:
    """Labelled drags side by side in the rest of the line (a drag has no grab covering the
    value, and each value says what it is); their rectangles go to ``rects[name.i]``."""
    spacing = imgui.get_style().item_inner_spacing.x
    n = len(values)
    each = max(30.0, (imgui.get_content_region_avail().x - (n - 1) * spacing) / n)
    out = list(values)
    for i in range(n):
        if i:
            imgui.same_line(0, spacing)
        imgui.set_next_item_width(each)
        _, out[i] = imgui.drag_float(f"##{name}.{i}", out[i], speeds[i], bounds[0], bounds[1],
                                     formats[i])
        rects[f"{name}.{i}"] = _rect()
        imgui.set_item_tooltip(tips[i])
    return out


def _mono_text(text: str, color: Any) -> None:
    """Text in the editor's monospace font (source lines, tracebacks)."""
    from shaderplay import editor

    if editor._MONO_FONT is not None:
        imgui.push_font(editor._MONO_FONT, editor._MONO_SIZE)
    if color is None:
        imgui.text_unformatted(text)
    else:
        imgui.text_colored(color, text)
    if editor._MONO_FONT is not None:
        imgui.pop_font()


def _default_button(label: str, default: bool = True) -> bool:
    """A question's button; the ``default`` one is drawn in the accent colour, says "(Enter)"
    and is pressed by Enter (or the keypad's) too, as in a desktop dialog -- always a button
    that keeps the user's work (save and go on, or stay)."""
    if not default:
        return bool(imgui.button(label))
    imgui.push_style_color(imgui.Col_.button, imgui.ImVec4(0.78, 0.45, 0.14, 1.0))
    imgui.push_style_color(imgui.Col_.button_hovered, imgui.ImVec4(0.9, 0.55, 0.2, 1.0))
    shown = label.replace(" (Esc)", " (Esc, Enter)") if "(Esc)" in label else f"{label} (Enter)"
    pressed = imgui.button(f"{shown}##{label}")
    imgui.pop_style_color(2)
    # only the question in front: one Enter must not answer two stacked questions
    return bool(pressed or (imgui.is_window_focused() and (
        imgui.is_key_pressed(imgui.Key.enter, False)
        or imgui.is_key_pressed(imgui.Key.keypad_enter, False))))


def _rect() -> tuple[float, float, float, float]:
    """The last item's rectangle (x1, y1, x2, y2) in window units."""
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    return (a.x, a.y, b.x, b.y)


def _suggest_name(current: str | None, names: list[str]) -> str:
    """A free preset name based on the current one."""
    base = (current or "my-preset").rstrip("0123456789-") or "my-preset"
    for i in range(1, 1000):
        cand = f"{base}-{i}"
        if cand not in names:
            return cand
    return base
