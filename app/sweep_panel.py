"""The window's Sweep panel: one or two parameters over a range, as a grid of thumbnails.

Thumbnails render between frames, a few per frame within :attr:`SweepPanel.budget_ms` (at least
one), through the same :meth:`shaderplay.renderer.Renderer.render` as the viewport and
``shaderplay render`` — so a thumbnail equals a headless render of the same values, mesh,
camera and time at the same size. They go into one atlas texture (cell (row, col) at
``(col * t, (rows - 1 - row) * t)`` in GL pixels). Any change to what a thumbnail depends on
(the other values, camera, light, mesh, a reload) re-renders the grid; the old thumbnails stay
up until replaced. Hover shows the values, a click takes them, Ctrl+click opens one large, and
the sheet exports as a PNG (the CLI's contact sheet, labels and caption included).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
from imgui_bundle import imgui
from shaderplay.errors import ParamError, UserError
from shaderplay.headless import make_current
from shaderplay.theme import ACCENT, DIM, ERROR

NONE = "(none)"
SWEEPABLE = ("float", "int", "enum", "bool")
_WINDOW = int(imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_collapse
              | imgui.WindowFlags_.horizontal_scrollbar)
_GRID = int(imgui.TableFlags_.sizing_fixed_fit | imgui.TableFlags_.no_host_extend_x)
_PREVIEW = 512


class AxisPick:
    """What the user picked for one axis: a parameter, its range and the number of steps."""

    def __init__(self) -> None:
        self.pid = NONE
        self.lo = 0.0
        self.hi = 1.0
        self.n = 5

    def choose(self, p: Any) -> None:
        """Take parameter ``p`` with its soft range (or a range around its default)."""
        self.pid = p.id
        lo, hi = p.soft_min, p.soft_max
        if lo is None or hi is None:
            d = float(p.default) if p.type in ("float", "int") else 0.0
            lo = d - 1.0 if lo is None else lo
            hi = d + 1.0 if hi is None else hi
        self.lo, self.hi = float(lo), float(hi)

    def spec(self, p: Any) -> str:
        """The CLI axis text (``FROM:TO:N``, ``*`` for choices)."""
        if p.type in ("enum", "bool"):
            return "*"
        fmt = (lambda v: str(int(round(v)))) if p.type == "int" else (lambda v: f"{v:.9g}")
        return f"{fmt(self.lo)}:{fmt(self.hi)}:{int(self.n)}"


class SweepPanel:
    """The floating Sweep window (View > Sweep); ``host`` is the app."""

    def __init__(self, host: Any) -> None:
        self.host = host
        self.open = False
        self.picks = [AxisPick(), AxisPick()]
        self.thumb = 96
        self.budget_ms = 8.0
        self.error = ""
        #: item rectangles (x1, y1, x2, y2) of every cell, keyed "sweep.r.c", and of the buttons
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self.grid: Any = None
        self.done: set[int] = set()
        self.rendered = 0  # thumbnails rendered so far (tests, stats)
        self.last_export: Path | None = None
        self.preview: dict[str, Any] | None = None
        #: the cell under the mouse this frame and its tooltip (None when none)
        self.hovered: int | None = None
        self.hover_text = ""
        self._sig: Any = None
        self._effect: str | None = None
        self._atlas: tuple[Any, Any, Any] | None = None  # texture, fbo, imgui ref
        self._pass_time = 0.0

    # --- what is swept -------------------------------------------------------------------
    def sweepable(self) -> list[Any]:
        return [p for p in self.host.state.schema if p.type in SWEEPABLE]

    def set_axes(self, first: str, second: str = NONE, **ranges: Any) -> None:
        """Pick the swept parameters programmatically (tests, scripts): ``ranges`` may hold
        ``lo``/``hi``/``n`` (first axis) and ``lo2``/``hi2``/``n2``."""
        schema = self.host.state.schema
        for pick, pid, sfx in ((self.picks[0], first, ""), (self.picks[1], second, "2")):
            if pid == NONE:
                pick.pid = NONE
                continue
            pick.choose(schema[pid])
            pick.lo = float(ranges.get("lo" + sfx, pick.lo))
            pick.hi = float(ranges.get("hi" + sfx, pick.hi))
            pick.n = int(ranges.get("n" + sfx, pick.n))
        self._sig = None

    def _build_grid(self) -> Any:
        """The grid of the current picks (None, and :attr:`error` set, if they are invalid)."""
        from shaderplay.sweep import Grid, parse_axis

        schema = self.host.state.schema
        axes = []
        try:
            for pick in self.picks:
                if pick.pid != NONE and pick.pid in schema:
                    p = schema[pick.pid]
                    if any(a.param.id == p.id for a in axes):
                        raise ParamError(f"{p.id} is picked for both axes")
                    axes.append(parse_axis(p, pick.spec(p)))
        except (ParamError, UserError) as e:
            self.error = str(e)
            return None
        self.error = "" if axes else "pick a parameter to sweep"
        return Grid(axes, {}) if axes else None

    def signature(self) -> Any:
        """Everything a thumbnail depends on (a change re-renders the grid)."""
        h, st = self.host, self.host.state
        swept = {p.pid for p in self.picks}
        vals = tuple((k, v) for k, v in st.values.items() if k not in swept)
        cam, light, sc = st.scene.camera, st.scene.light, st.scene
        clock = st.clock
        return (st.effect_name, id(h.live.runtime), h.live.reload_count, vals, id(st.mesh),
                (cam.yaw, cam.pitch, cam.distance, tuple(cam.target), cam.fov),
                (tuple(light.direction), tuple(light.color), light.ambient),
                tuple(sc.background), sc.headlight,
                None if clock.playing else clock.time, self.thumb,
                tuple((p.pid, p.lo, p.hi, p.n) for p in self.picks))

    # --- rendering -----------------------------------------------------------------------
    def _ensure_atlas(self) -> None:
        g, t = self.grid, self.thumb
        size = (g.cols * t, g.rows * t)
        if self._atlas is not None and self._atlas[0].size == size:
            return
        self.release()
        ctx = self.host.ctx
        tex = ctx.texture(size, 4)
        fbo = ctx.framebuffer(color_attachments=[tex])
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 1.0)
        self._atlas = (tex, fbo, self.host.gui.register_texture(tex))

    def cell_viewport(self, k: int) -> tuple[int, int, int, int]:
        """Where cell ``k`` lies in the atlas (GL pixels, origin bottom-left)."""
        r, c = self.grid.cell(k)
        t = self.thumb
        return c * t, (self.grid.rows - 1 - r) * t, t, t

    def values_of(self, k: int) -> dict[str, Any]:
        """Every value of cell ``k``: the current values with the swept ones replaced."""
        return {**self.host.state.values, **self.grid.swept(k)}

    def render_time(self) -> float:
        st = self.host.state
        return self._pass_time if st.clock.playing else float(st.clock.time)

    def step(self, budget_ms: float | None = None) -> int:
        """Render thumbnails until the time budget is spent (at least one); returns how many."""
        if not self.open:
            return 0
        sig = self.signature()
        if sig != self._sig or self.grid is None:
            new = self._build_grid()
            if self.host.state.effect_name != self._effect:
                self.preview = None
                self._effect = self.host.state.effect_name
            self._sig, self.grid, self.done = sig, new, set()
            self._pass_time = float(self.host.state.clock.time)
        if self.grid is None or len(self.done) >= len(self.grid) or self.host.live.errors:
            return 0
        make_current(self.host.ctx)  # a headless Session in this process may have taken it
        self._ensure_atlas()
        budget = (self.budget_ms if budget_ms is None else budget_ms) / 1e3
        t0 = time.perf_counter()
        n = 0
        ctx = self.host.ctx
        prev = ctx.fbo
        try:
            for k in range(len(self.grid)):
                if k in self.done:
                    continue
                if n and time.perf_counter() - t0 > budget:
                    break
                if not self._render_cell(k):
                    break
                self.done.add(k)
                n += 1
        finally:
            if prev is not None:
                prev.use()
        self.rendered += n
        return n

    def _render_cell(self, k: int) -> bool:
        st, h = self.host.state, self.host
        try:
            h.renderer.render(h.live.runtime, self.values_of(k), st.mesh, st.scene,
                              (self.thumb, self.thumb), self.render_time(), self._atlas[1],
                              self.cell_viewport(k))
        except Exception as e:  # the effect's own bug: shown, the sweep stops
            self.error = f"a thumbnail did not render: {type(e).__name__}: {e}"
            self.grid = None
            return False
        return True

    def finish(self) -> None:
        """Render every remaining thumbnail now (export, tests)."""
        while self.open and self.grid is not None and len(self.done) < len(self.grid):
            if not self.step(budget_ms=1e9):
                break

    def cell_pixels(self, k: int) -> np.ndarray:
        """Thumbnail ``k`` as top-down (t, t, 3) uint8."""
        from shaderplay.captures import read_fbo

        make_current(self.host.ctx)
        return read_fbo(self._atlas[1], self.cell_viewport(k))

    def release(self) -> None:
        """Release the atlas (and the preview)."""
        make_current(self.host.ctx)
        if self._atlas is not None:
            tex, fbo, _ = self._atlas
            self.host.gui.unregister_texture(tex)
            fbo.release()
            tex.release()
            self._atlas = None
        self._drop_preview()

    # --- actions -------------------------------------------------------------------------
    def apply(self, k: int) -> None:
        """Take cell ``k``'s values into the effect."""
        st = self.host.state
        for pid, v in self.grid.swept(k).items():
            st.set_value(pid, v)
        st.info("took " + ", ".join(f"{pid}={st.schema[pid].format(v)}"
                                    for pid, v in self.grid.swept(k).items()))

    def open_large(self, k: int) -> None:
        """Render cell ``k`` at 512 x 512 into the preview window."""
        st, h = self.host.state, self.host
        self._drop_preview()
        ctx = h.ctx
        make_current(ctx)
        tex = ctx.texture((_PREVIEW, _PREVIEW), 4)
        fbo = ctx.framebuffer(color_attachments=[tex])
        prev = ctx.fbo
        try:
            h.renderer.render(h.live.runtime, self.values_of(k), st.mesh, st.scene,
                              (_PREVIEW, _PREVIEW), self.render_time(), fbo)
        except Exception as e:
            fbo.release()
            tex.release()
            st.error(f"the large render failed: {type(e).__name__}: {e}")
            return
        finally:
            if prev is not None:
                prev.use()
        self.preview = {"k": k, "swept": self.grid.swept(k), "tex": tex, "fbo": fbo,
                        "ref": h.gui.register_texture(tex), "open": True}

    def _drop_preview(self) -> None:
        if self.preview is not None:
            self.host.gui.unregister_texture(self.preview["tex"])
            self.preview["fbo"].release()
            self.preview["tex"].release()
            self.preview = None

    def export(self, path: Path | None = None) -> Path | None:
        """The sheet as a PNG (labels, caption and metadata as ``shaderplay sweep`` writes)."""
        import json

        from shaderplay.captures import next_path
        from shaderplay.contact_sheet import grid_sheet
        from shaderplay.headless import save_png

        self.finish()
        st, g = self.host.state, self.grid
        if g is None or len(self.done) < len(g):
            st.error("nothing to export: the sweep has not rendered")
            return None
        tiles = [[self.cell_pixels(r * g.cols + c) for c in range(g.cols)]
                 for r in range(g.rows)]
        two = len(g.axes) > 1
        swept = {a.param.id for a in g.axes}
        cam = st.scene.camera
        caption = [f"effect {st.effect_name}", f"preset {st.preset or '(defaults)'}",
                   f"mesh {st.mesh_name}", f"{self.thumb}x{self.thumb}",
                   f"time {self.render_time():g}",
                   f"camera {cam.yaw:g},{cam.pitch:g},{cam.distance:g}"]
        caption += [f"{p.id}={p.format(st.values[p.id])}" for p in st.schema
                    if p.id not in swept]
        sheet, layout = grid_sheet(tiles, g.axes[0].labels, g.axes[1].labels if two else (),
                                   g.axes[0].title, g.axes[1].title if two else "",
                                   title=f"{st.effect_name} sweep", caption=caption)
        meta = st.metadata()
        meta["shaderplay:sweep"] = json.dumps({
            "axes": [{"param": a.param.id, "spacing": a.spacing, "values": a.labels}
                     for a in g.axes], "layout": layout.to_json()})
        path = Path(path) if path else next_path(st.capture_dir, f"{st.effect_name}-sweep")
        try:
            save_png(sheet, path, meta)
        except UserError as e:
            st.error(str(e))
            return None
        st.info(f"saved {path}")
        self.last_export = path
        return path

    # --- GUI -----------------------------------------------------------------------------
    def draw(self, viewport: tuple[float, float, float, float]) -> None:
        """The panel (when open), after rendering this frame's share of thumbnails."""
        if not self.open:
            return
        self.step()
        x, y, w, hgt = viewport
        imgui.set_next_window_pos(imgui.ImVec2(x + 20, y + 40), imgui.Cond_.appearing)
        imgui.set_next_window_size(imgui.ImVec2(min(w - 40, 760), min(hgt - 60, 640)),
                                   imgui.Cond_.appearing)
        visible, self.open = imgui.begin("Sweep##sweep", self.open, _WINDOW)
        if visible:
            self._controls()
            self._grid()
        imgui.end()
        self._preview_window()

    def _axis_controls(self, i: int) -> None:
        pick = self.picks[i]
        params = self.sweepable()
        names = ([NONE] if i == 1 else []) + [p.id for p in params]
        if pick.pid not in names:
            if i == 0 and params:
                pick.choose(params[0])
            else:
                pick.pid = NONE
        imgui.push_id(f"sweep.axis{i}")
        imgui.set_next_item_width(170)
        if imgui.begin_combo("##param", pick.pid):
            for n in names:
                if imgui.selectable(n, n == pick.pid)[0] and n != pick.pid:
                    if n == NONE:
                        pick.pid = NONE
                    else:
                        pick.choose(self.host.state.schema[n])
            imgui.end_combo()
        self.rects[f"sweep.axis{i}"] = _rect()
        p = self.host.state.schema[pick.pid] if pick.pid != NONE else None
        if p is not None and p.type in ("float", "int"):
            imgui.same_line()
            imgui.set_next_item_width(140)
            _, (pick.lo, pick.hi) = imgui.input_float2("##range", [pick.lo, pick.hi], "%.4g")
            imgui.set_item_tooltip("from, to (default: the slider's range)"
                                   + ("; spaced logarithmically" if p.log else ""))
            imgui.same_line()
            imgui.set_next_item_width(80)
            _, pick.n = imgui.slider_int("##n", pick.n, 2, 12, "%d steps")
        elif p is not None:
            imgui.same_line()
            imgui.text_colored(DIM, f"all {len(p.choices) if p.type == 'enum' else 2} choices")
        imgui.pop_id()

    def _controls(self) -> None:
        imgui.text_colored(ACCENT, "across")
        imgui.same_line(70)
        self._axis_controls(0)
        imgui.text_colored(ACCENT, "down")
        imgui.same_line(70)
        self._axis_controls(1)
        imgui.set_next_item_width(150)
        _, self.thumb = imgui.slider_int("##thumb", self.thumb, 32, 256, "thumbnail %d px")
        imgui.same_line()
        if imgui.button("Export PNG##sweep.export"):
            self.export()
        self.rects["sweep.export"] = _rect()
        imgui.set_item_tooltip("Save the contact sheet (values on both axes, the fixed values "
                               "in a caption) into the capture folder")
        g = self.grid
        if g is not None:
            imgui.same_line()
            imgui.text_colored(DIM, f"{len(self.done)}/{len(g)} rendered")
        if self.error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ERROR, self.error)
            imgui.pop_text_wrap_pos()
        imgui.separator()

    def _grid(self) -> None:
        g = self.grid
        if g is None or self._atlas is None:
            return
        ref = self._atlas[2]
        aw, ah = g.cols * self.thumb, g.rows * self.thumb
        t = float(self.thumb)
        ctrl = imgui.get_io().key_ctrl
        two = len(g.axes) > 1
        self.hovered, self.hover_text = None, ""
        imgui.text_colored(ACCENT, g.axes[0].title + "  ->"
                           + (f"     {g.axes[1].title} (down)" if two else ""))
        if not imgui.begin_table("##sweep.grid", g.cols + (1 if two else 0), _GRID):
            return
        imgui.table_next_row()
        if two:
            imgui.table_next_column()
        for text in g.axes[0].labels:  # column labels
            imgui.table_next_column()
            imgui.text(_fit(text, t))
        imgui.push_style_var(imgui.StyleVar_.frame_padding, imgui.ImVec2(0, 0))
        for r in range(g.rows):
            imgui.table_next_row()
            if two:
                imgui.table_next_column()
                imgui.set_cursor_pos_y(imgui.get_cursor_pos_y() + t / 2
                                       - imgui.get_text_line_height() / 2)
                imgui.text(g.axes[1].labels[r])
            for c in range(g.cols):
                imgui.table_next_column()
                k = r * g.cols + c
                u0, u1 = c * t / aw, (c + 1) * t / aw
                v_top, v_bot = (g.rows - r) * t / ah, (g.rows - r - 1) * t / ah
                if imgui.image_button(f"##sweep.{r}.{c}", ref, imgui.ImVec2(t, t),
                                      imgui.ImVec2(u0, v_top), imgui.ImVec2(u1, v_bot)):
                    if ctrl:
                        self.open_large(k)
                    else:
                        self.apply(k)
                self.rects[f"sweep.{r}.{c}"] = _rect()
                if imgui.is_item_hovered():
                    vals = "\n".join(f"{pid} = {self.host.state.schema[pid].format(v)}"
                                     for pid, v in g.swept(k).items())
                    pending = "" if k in self.done else "\n(rendering...)"
                    self.hovered = k
                    self.hover_text = (f"{vals}{pending}\nclick: take these values   "
                                       "Ctrl+click: open large")
                    imgui.set_tooltip(self.hover_text)
        imgui.pop_style_var()
        imgui.end_table()

    def _preview_window(self) -> None:
        pv = self.preview
        if pv is None:
            return
        imgui.set_next_window_size(imgui.ImVec2(_PREVIEW + 20, _PREVIEW + 90),
                                   imgui.Cond_.appearing)
        visible, keep = imgui.begin("Sweep preview##sweep.preview", True, _WINDOW)
        if visible:
            st = self.host.state
            imgui.text(", ".join(f"{pid} = {st.schema[pid].format(v)}"
                                 for pid, v in pv["swept"].items()))
            imgui.same_line()
            if imgui.button("Take these values##sweep.preview.apply"):
                for pid, v in pv["swept"].items():
                    st.set_value(pid, v)
            self.rects["sweep.preview.apply"] = _rect()
            imgui.image(pv["ref"], imgui.ImVec2(_PREVIEW, _PREVIEW), imgui.ImVec2(0, 1),
                        imgui.ImVec2(1, 0))
            self.rects["sweep.preview.image"] = _rect()
        imgui.end()
        if not keep:
            self._drop_preview()


def _fit(text: str, width: float) -> str:
    if imgui.calc_text_size(text).x <= width:
        return text
    while len(text) > 1 and imgui.calc_text_size(text + "..").x > width:
        text = text[:-1]
    return text + ".."


def _rect() -> tuple[float, float, float, float]:
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    return (a.x, a.y, b.x, b.y)
