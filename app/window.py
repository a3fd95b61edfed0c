"""The interactive window: a moderngl-window ``WindowConfig`` with panels, camera and captures.

``run_app(args)`` (``shaderplay run``) opens it with the glfw backend by default; ``--window``
picks any moderngl-window backend, ``headless`` included. The effect is drawn by the very same
:meth:`shaderplay.renderer.Renderer.render` as ``shaderplay render`` — through the hot-reload
``LiveEffect`` (``app/reload.py``), which is the one object owning the running
``EffectRuntime`` — into the window's framebuffer, inside the viewport the panels leave free.

Input goes to imgui first (``app/imgui_backend.py``); the camera and the app's shortcuts only get
what imgui does not want, so typing into a field or dragging a slider never moves the camera.
"""

from __future__ import annotations

import functools
import os
import re
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import moderngl
import moderngl_window as mglw
import numpy as np
from shaderplay.app_state import AppState
from shaderplay.captures import Capturer, SequenceJob, start_sequence
from shaderplay.errors import EffectError, UserError
from shaderplay.options import check_name_length
from shaderplay.render_scale import AUTO, AutoScale, scaled_size
from shaderplay.renderer import Renderer
from shaderplay.scene import gl_bytes
from shaderplay.shaders import GLSL_DIR, build_program

#: set to a file path (or "-" for stderr) to record the wall-clock time of the first presented
#: frame, for benchmarks/bench_app.py
FIRST_FRAME_ENV = "SHADERPLAY_FIRST_FRAME"
_DISPLAY_BACKENDS_WITHOUT_X = {"headless"}
#: backends on which an idle frame may be skipped (no swap): their events are read without
#: swap_buffers (see ShaderplayApp.pump_events); moderngl-window's others (pygame2, sdl2, pyqt5,
#: tk) read them only in swap_buffers, so they draw every frame as before
_SKIPPING_BACKENDS = {"glfw", "pyglet", "headless"}
_PANEL_BG = (0.105, 0.11, 0.125)


@dataclass
class AppOptions:
    """What ``shaderplay run`` was asked for (validated before any window opens)."""

    effect: str
    values: dict[str, Any] = field(default_factory=dict)
    preset: str | None = None
    mesh: str | None = None
    effects_dirs: list[Path] = field(default_factory=list)
    frames: int = 0
    screenshot: Path | None = None
    size: tuple[int, int] = (1280, 800)
    #: samples per pixel of the render (0/1: off); the Scene panel changes it live
    msaa: int = 4
    #: the viewport's render scale, 1..4 (1/N of its pixels per axis) or "auto"; live too
    render_scale: int | str = 1
    backend: str = "glfw"
    watch: bool = True
    #: compile a changed effect in a helper process first, so the window never freezes on a
    #: reload (see shaderplay.prewarm); ``shaderplay run`` turns it on unless --sync-reload
    reload_helper: bool = False
    #: fixed time step (seconds) instead of the real frame time (scripted runs, tests)
    fixed_dt: float | None = None
    #: keep the layout (window size/position, panels, imgui.ini) in the XDG config folder
    persist: bool = False
    #: where to put the window (the saved position), if anywhere
    position: tuple[int, int] | None = None
    #: the registry ``resolve_options`` already discovered (reused instead of a second scan)
    registry: Any = field(default=None, repr=False, compare=False)


#: while a reload's helper process compiles, an animated effect is drawn this often at most
WARMING_PERIOD = 1 / 12
WARMING_HOLD = 0.15
#: ... and the whole window (GUI) this often
WARMING_FRAME_PERIOD = 1 / 20
#: an idle window (a still image, no input for IDLE_AFTER seconds) draws this often
IDLE_FRAME_PERIOD = 1 / 10
IDLE_AFTER = 0.5
#: while typed keys wait in imgui's queue (it takes about one input a frame) and a frame of the
#: effect costs over this, an animated effect is presented again instead of drawn, at most
#: TYPING_HOLD_MAX seconds after its last draw ended: the keys arrive at the GUI's rate
TYPING_HOLD = 0.04
TYPING_HOLD_MAX = 1.0


# --- the GUI stack (imgui-bundle, ~0.15 s of imports) loads while the window opens -----------
_gui_preload: threading.Thread | None = None
_gui_preload_error: BaseException | None = None


def _import_gui() -> None:
    """Import the imgui stack and the panels (run on the preload thread)."""
    global _gui_preload_error
    try:
        import shaderplay.gui  # noqa: F401  (imgui_bundle, implot, the text editor)
        import shaderplay.imgui_backend  # noqa: F401
    except BaseException as e:  # re-raised by the main thread's own import
        _gui_preload_error = e


def preload_gui() -> None:
    """Start importing the GUI stack on a thread (glfw's window creation releases the GIL)."""
    global _gui_preload
    if _gui_preload is None and "shaderplay.gui" not in sys.modules:
        _gui_preload = threading.Thread(target=_import_gui, name="shaderplay-gui-import",
                                        daemon=True)
        _gui_preload.start()


def _join_gui_preload() -> None:
    """Wait for :func:`preload_gui` (the main thread then imports normally: errors surface)."""
    global _gui_preload
    if _gui_preload is not None:
        _gui_preload.join()
        _gui_preload = None


class FrameStats:
    """Ring buffers of per-frame timings in milliseconds (the HUD and the benchmark read them)."""

    KEYS = ("frame", "cpu", "effect", "gui", "overhead", "gl", "query")

    def __init__(self, n: int = 300) -> None:
        self.n = n
        #: one row per key (a frame is one column: one numpy write per push)
        self.table = np.zeros((len(self.KEYS), n), np.float64)
        self.data = {k: self.table[i] for i, k in enumerate(self.KEYS)}
        self.count = 0

    def push(self, **ms: float) -> None:
        """Record one frame."""
        self.table[:, self.count % self.n] = [ms.get(k, 0.0) for k in self.KEYS]
        self.count += 1

    def _recent(self, key: str, k: int) -> np.ndarray:
        m = min(self.count, self.n, k)
        if m == 0:
            return np.zeros(0)
        idx = (np.arange(self.count - m, self.count)) % self.n
        return self.data[key][idx]

    def _window(self, k: int) -> np.ndarray:
        """The columns of the last ``k`` frames (a view unless they wrap around the ring)."""
        m = min(self.count, self.n, k)
        a = (self.count - m) % self.n
        if a + m <= self.n:
            return self.table[:, a : a + m]
        return np.concatenate((self.table[:, a:], self.table[:, : a + m - self.n]), axis=1)

    def mean(self, key: str, k: int = 60) -> float:
        """Mean of the last ``k`` frames."""
        a = self._recent(key, k)
        return float(a.mean()) if len(a) else 0.0

    def median(self, key: str, k: int = 300) -> float:
        """Median of the last ``k`` frames."""
        a = self._recent(key, k)
        return float(np.median(a)) if len(a) else 0.0

    def summary(self, k: int = 60) -> dict[str, float]:
        """Means of the last ``k`` frames of every key, plus ``fps`` (one pass, for the HUD)."""
        m = min(self.count, self.n, k)
        if m == 0:
            return {key: 0.0 for key in (*self.KEYS, "fps")}
        sums = np.add.reduce(self._window(k), axis=1).tolist()  # (ndarray.mean's wrapper: 3x)
        out = {key: v / m for key, v in zip(self.KEYS, sums, strict=True)}
        out["fps"] = 1000.0 / out["frame"] if out["frame"] > 0 else 0.0
        return out

    def fps(self) -> float:
        """Frames per second over the last second or so."""
        f = self.mean("frame", 60)
        return 1000.0 / f if f > 0 else 0.0

    def peaks(self, keys: tuple[str, ...], k: int) -> tuple[np.ndarray, np.ndarray]:
        """The frames in the buffer in buckets of ``k``, the slowest frame of each: (x, values)
        with x the bucket's middle frame number (clipped to the frames there are) and values
        ``(len(keys), buckets)``. Buckets start at multiples of ``k`` of the frame number, so
        a new frame never moves an old bucket's boundaries: the plot scrolls without
        shimmering, and a spike keeps its height however many frames share its point."""
        m = min(self.count, self.n)
        first = self.count - m
        rows = [self.KEYS.index(key) for key in keys]
        win = self._window(m)
        if k <= 1 or m == 0:
            return np.arange(first, self.count, dtype=np.float64), win[rows]
        lo, hi = first - first % k, -(-self.count // k) * k
        buckets = (hi - lo) // k
        padded = np.full((len(rows), hi - lo), -np.inf)
        padded[:, first - lo : first - lo + m] = win[rows]
        # one ufunc call, not ndarray.max's Python wrapper (~65 us a frame in all here)
        out = np.maximum.reduce(padded.reshape(len(rows), buckets, k), axis=2)
        xs = np.arange(buckets, dtype=np.float64) * k + (lo + (k - 1) / 2.0)
        xs[0], xs[-1] = max(xs[0], first), min(xs[-1], self.count - 1)
        return xs, out


class WireOverlay:
    """The host's wireframe pass: the mesh again, flat colour, over the effect's depth."""

    def __init__(self, ctx: Any) -> None:
        self.ctx = ctx
        self.prog = build_program(ctx, {"vertex": GLSL_DIR / "wire.vert",
                                        "fragment": GLSL_DIR / "wire.frag"}).program

    def draw(self, renderer: Renderer, mesh: Any, scene: Any, size: tuple[int, int],
             color: tuple[float, float, float]) -> None:
        """Draw edges into the renderer's linear output target (depth-tested against it)."""
        from shaderplay.color import srgb_to_linear

        out = renderer.output_target(size)
        mvp = scene.camera.projection(size[0] / size[1]) @ scene.camera.view() @ scene.model
        self.prog["u_mvp"].write(gl_bytes(mvp))
        self.prog["u_depth_bias"].value = 2e-4
        self.prog["u_color"].value = (*(srgb_to_linear(c) for c in color), 1.0)
        out.fbo.use()
        ctx = self.ctx
        ctx.viewport = (0, 0, *out.size)
        ctx.enable_only(moderngl.DEPTH_TEST)
        ctx.depth_func = "<="
        ctx.wireframe = True
        try:
            renderer.gpu_mesh(mesh).vao(self.prog, "triangles").render(moderngl.TRIANGLES)
        finally:
            ctx.wireframe = False
            ctx.depth_func = "<"
            ctx.enable_only(0)

    def release(self) -> None:
        """Release the program."""
        self.prog.release()


class ShaderplayApp(mglw.WindowConfig):
    """The app: effect, panels, camera, captures; event handlers feed imgui first."""

    gl_version = (4, 1)
    title = "shaderplay"
    resizable = True
    vsync = True
    samples = 0

    def __init__(self, ctx: Any = None, wnd: Any = None, timer: Any = None,
                 options: AppOptions | None = None, **kwargs: Any) -> None:
        super().__init__(ctx=ctx, wnd=wnd, timer=timer, **kwargs)
        from shaderplay.registry import discover

        self.opts = options or AppOptions(effect="brick")
        self.renderer = Renderer(ctx)
        self.renderer.bake_mode = "chunked"  # bakes advance between frames (shaderplay.bake)
        # only what the first frame needs: the entry-point scan waits for the effect browser
        self.registry = self.opts.registry or discover(self.opts.effects_dirs,
                                                       want=self.opts.effect)
        self.renderer.registry = self.registry  # where composed effects come from
        self._registry_full = False
        self.state = AppState()
        from shaderplay.headless import usable_msaa

        self.state.msaa = usable_msaa(self.opts.msaa, self.ctx)  # captures record what they show
        self.state.render_scale = self.opts.render_scale
        self.auto_scale = AutoScale()
        #: the divisor of the image the viewport shows, and whether its frame's work counts for
        #: the auto render scale (not a frame that reloaded, compiled, captured, rendered
        #: something else or refined a still image)
        self.drawn_divisor = 1
        self._cost_counts = False
        self._pace_wait = 0.0
        self._gui_s = 0.0
        self._sig_after: tuple[int, int, int, int] | None = None
        self.live: Any = None
        self.watching = bool(self.opts.watch)
        self.capturer = Capturer(ctx)
        self.sequence: SequenceJob | None = None
        self.stats = FrameStats()
        self._wire: WireOverlay | None = None
        #: (the key of the image the effect last drew, the renderer's serial after it)
        self._still: tuple[Any, int] = (None, -1)
        self._last_draw = 0.0
        self._last_input = time.perf_counter()
        self._esc_closes_popups = False  # set by Esc with a popup open, done next frame
        self._wake = threading.Event()
        self._draw_cost = 0.0
        self._frame_t0 = 0.0
        self.effect_redrawn = True
        #: what the screen shows after an idle frame (see :meth:`_look`), and whether this
        #: frame drew nothing because the screen shows it already (the loop does not swap)
        self._shown: tuple | None = None
        self.frame_skipped = False
        self.idle_frame = False
        self._thumbs: dict[int, tuple[Any, Any]] = {}
        self._entries: list[dict[str, Any]] | None = None
        self._mesh_names: tuple[float, list[str]] | None = None
        self._cam_buttons: set[Any] = set()
        #: frames to render before imgui's answer to a click on the panels shows in its flags
        #: (it takes the keyboard for a text field a frame after the press), and the viewport
        #: keys pressed meanwhile, replayed then if imgui did not take the keyboard
        self._gui_click_frames = 0
        self._deferred_keys: list[Any] = []
        self._window_capture: Path | None | bool = None
        self._query: Any = None
        self.frame_index = 0
        #: quit() was called: the window closes at the end of the frame
        self.quit_pending = False
        self.effect_ok = False
        self.viewport_px = (0, 0, 1, 1)
        self.last_frame_pixels: np.ndarray | None = None
        self.open_effect(self.opts.effect, self.opts.values, self.opts.preset, initial=True)
        mesh = self.opts.mesh
        if mesh and not self.live.effect.draws_mesh:
            self.state.info(f"effect '{self.live.name}' draws no mesh: --mesh {mesh} is ignored.")
            mesh = None
        self.state.set_mesh(mesh or self.live.effect.default_mesh)
        _join_gui_preload()
        from shaderplay.gui import Panels, setup_style
        from shaderplay.imgui_backend import ImguiLayer

        # Esc is ours (quit, asking first when something is unsaved), not the window's
        if hasattr(wnd, "exit_key"):
            wnd.exit_key = None
        from shaderplay import layout

        ini = None
        if self.opts.persist:
            ini = layout.imgui_ini()
            try:
                ini.parent.mkdir(parents=True, exist_ok=True)
            except OSError:
                ini = None
        self.gui = ImguiLayer.from_window(wnd, ini_filename=ini)
        setup_style(self.gui.io)
        self.panels = Panels(self)
        if self.opts.persist:
            saved = layout.load()
            layout.apply_panels(self.panels, saved)
            self.state.recent_meshes = layout.merge_recent(self.state.recent_meshes,
                                                           layout.saved_recent_meshes(saved))

    # --- effect (the seam: self.live is the one object owning the EffectRuntime) -------------
    def open_effect(self, name: str, values: dict[str, Any] | None = None,
                    preset: str | None = None, initial: bool = False,
                    start_broken: bool = False) -> bool:
        """Switch to effect ``name`` (the old runtime's GL objects are released).

        A plugin whose effect.py does not load is refused (the running effect and its values
        stay), unless it is the first effect (``shaderplay run BROKEN``) or ``start_broken`` (the
        user chose it from the list's "failed to load" entries): then it opens as a
        placeholder showing the error, and fixing and saving effect.py loads it."""
        from shaderplay.reload import LiveEffect

        try:
            if name not in self.registry.entries:
                self.full_registry()
            entry = self.registry.entry(name)
            # start_broken: a plugin whose effect.py does not load opens as a placeholder
            # showing the error, its files watched: fixing and saving opens it (no restart)
            live = LiveEffect(self.renderer, name, entry.folder, values=values,
                              class_name=entry.class_name, watch=self.watching,
                              start_broken=initial or start_broken)
            live.prewarm = self.prewarmer
            live.warm_context = self._warm_context
            if live.watcher is not None:
                live.watcher.on_change = self.wake
        except (EffectError, UserError) as e:
            if initial:
                raise
            self.state.error(str(e))
            return False
        old, self.live = self.live, live
        if old is not None:
            self._forget_thumbnails()
            old.close()
        self.state.bind(live, preset)
        if hasattr(self, "auto_scale"):
            self.auto_scale.reset()  # another effect: its cost is unknown
        if old is not None:
            self.state.info(f"opened effect '{name}'")
        return True

    def _frame_signature(self) -> tuple[int, int, int, int]:
        """(runtime, its builds, reloads, renders into the output) now, to tell a frame that
        only drew the effect from one that also reloaded, compiled or rendered something else."""
        live = self.live
        return (id(live.runtime), live.runtime.build_count, live.reload_count,
                self.renderer.render_serial)

    @property
    def prewarmer(self) -> Any:
        """The reload helper (shaderplay.prewarm), or None: reloads build on this thread."""
        if not getattr(self, "_prewarm_checked", False):
            self._prewarm_checked = True
            self._prewarmer = None
            if self.opts.reload_helper:
                from shaderplay.prewarm import Prewarmer

                if Prewarmer.available():
                    self._prewarmer = Prewarmer()
        return self._prewarmer

    def _warm_context(self) -> dict[str, Any]:
        """What the reload helper renders with: this window's mesh, MSAA and time. With render
        scale auto drawing coarse frames (no MSAA) the helper renders without MSAA, and also
        with it for a still effect (its image is drawn sharp once the window is idle)."""
        st = self.state
        ctx: dict[str, Any] = {"mesh": st.mesh_name, "msaa": st.msaa, "time": st.clock.time,
                               "effects_dirs": [str(d) for d in self.opts.effects_dirs]}
        if st.render_scale == AUTO and st.msaa > 1 and self.render_divisor() > 1:
            ctx["msaa_passes"] = [0] if self.effect_animated() else [0, st.msaa]
        return ctx

    def reload_now(self) -> None:
        """F5: rebuild every program and re-import effect.py (and look for plugins again)."""
        self.refresh_effects()
        ev = self.live.reload_now()
        self._forget_thumbnails()
        if ev.ok:
            self.state.info(f"reloaded '{self.live.name}' in {ev.build_ms:.0f} ms")
        else:
            self.state.error(f"reload of '{self.live.name}' failed: {ev.errors[0].headline()}")

    def set_watching(self, on: bool) -> None:
        """Turn file watching on or off."""
        self.watching = bool(on)
        if on and self.live.watcher is None:
            from shaderplay.reload import Watcher

            self.live.watcher = Watcher(self.live.watch_files())
            self.live.watcher.on_change = self.wake
        self.live.enabled = self.watching

    def reload_info(self) -> str:
        """'reloaded N x, M ms' for the GUI."""
        n = self.live.reload_count
        return f"{n} reload{'s' if n != 1 else ''}, last {self.live.last_reload_ms:.0f} ms" \
            if n else ""

    def effect_errors(self) -> list[Any]:
        """Located errors of the running effect (file:line + source line)."""
        return list(self.live.errors)

    def effect_warnings(self) -> list[str]:
        """The running effect's warnings about its uniforms (a parameter no program has, a
        uniform nothing sets), as the Reload section lists them until a reload fixes them."""
        rt = getattr(self.live, "runtime", None)
        if rt is None:
            return []
        lead = f"effect '{rt.effect.name}': "  # the panel is the effect's: no need to say which
        said = [*rt.problems, *(w for crt in rt.composed_runtimes() for w in crt.problems)]
        return [w[len(lead):] if w.startswith(lead) else w for w in dict.fromkeys(said)]

    def full_registry(self) -> Any:
        """The registry with every source scanned (entry points too; done once, on demand)."""
        if not self._registry_full:
            from shaderplay.registry import discover

            self._effects_fp = self._effects_fingerprint()
            self.registry = self.renderer.registry = discover(self.opts.effects_dirs)
            self._registry_full = True
            self._entries = None
        return self.registry

    def _effect_class_changed(self) -> None:
        """effect.py of the running effect reloaded: the effect list shows its new title (and
        no longer its load error, when it had never loaded before)."""
        entry = self.registry.entries.get(self.live.name)
        if entry is not None and not self.live.placeholder:
            entry.cls, entry.error = type(self.live.effect), None
        self._entries = None

    def refresh_effects(self) -> None:
        """Find plugins again if an effects folder or a plugin's effect.py changed since the
        last look (the effect list opening, F5): a plugin added while the window runs shows
        up, and one fixed since shows as loadable."""
        if self._registry_full and self._effects_fingerprint() != self._effects_fp:
            self._registry_full = False  # full_registry() scans again
            self._entries = None

    def _effects_fingerprint(self) -> tuple:
        """Modification times of the extra effects folders and of their plugins' effect.py."""
        from shaderplay.registry import ENV_PATH

        dirs = [Path(d).expanduser() for d in self.opts.effects_dirs]
        dirs += [Path(p) for p in os.environ.get(ENV_PATH, "").split(os.pathsep) if p]
        out = []
        for d in dirs:
            try:
                out.append((str(d), d.stat().st_mtime_ns))
                subs = [d] if (d / "effect.py").is_file() else sorted(d.iterdir())
                for sub in subs:
                    f = sub / "effect.py"
                    if f.is_file():
                        st = f.stat()
                        out.append((str(f), st.st_mtime_ns, st.st_size))
            except OSError:
                out.append((str(d), None))
        return tuple(out)

    def effect_entries(self) -> list[dict[str, Any]]:
        """Every discovered effect with its title and description, or its load error."""
        if self._entries is None:
            out = []
            for name, cls in self.full_registry().load_all().items():
                if isinstance(cls, str):
                    out.append({"name": name, "title": name, "description": "", "error": cls})
                else:
                    out.append({"name": name, "title": cls.title or name,
                                "description": cls.description, "error": ""})
            self._entries = out
        return self._entries

    def registry_problems(self) -> list[str]:
        """Discovery problems (duplicates, missing folders, bad entry points)."""
        return list(self.full_registry().problems)

    def effect_title(self) -> str:
        """Title of the running effect."""
        return self.live.effect.title or self.live.name

    def effect_description(self) -> str:
        """Description of the running effect."""
        return self.live.effect.description

    def bake_states(self) -> list[Any]:
        """The running effect's bakes (running, done, cancelled), for the GUI's progress bars."""
        rt = getattr(self.live, "runtime", None)
        return list(rt.bakes.states.values()) if rt is not None else []

    def cancel_bake(self, name: str) -> None:
        self.live.runtime.bakes.cancel(name)

    def restart_bake(self, name: str) -> None:
        self.live.runtime.bakes.restart(name)

    def effect_animated(self) -> bool:
        """Whether the running effect uses time."""
        return bool(self.live.effect.animated)

    def thumbnail(self, name: str) -> Any:
        """An imgui texture ref for texture asset ``name`` of the effect (None if unreadable)."""
        try:
            tex = self.live.runtime.texture(name)
        except (UserError, OSError):
            return None
        hit = self._thumbs.get(tex.glo)
        if hit is None or hit[0] is not tex:
            hit = self._thumbs[tex.glo] = (tex, self.gui.register_texture(tex))
        return hit[1]

    def _forget_thumbnails(self) -> None:
        for tex, _ in self._thumbs.values():
            self.gui.unregister_texture(tex)
        self._thumbs.clear()

    @property
    def wire(self) -> WireOverlay:
        """The wireframe pass (its program is built the first time the overlay is shown)."""
        if self._wire is None:
            self._wire = WireOverlay(self.ctx)
        return self._wire

    # --- scene -------------------------------------------------------------------------------
    def mesh_names(self) -> list[str]:
        """Built-in and asset meshes (the assets folder is scanned at most once a second)."""
        from shaderplay.meshes import mesh_names

        now = time.monotonic()
        if self._mesh_names is None or now - self._mesh_names[0] > 1.0:
            self._mesh_names = (now, mesh_names())
        return self._mesh_names[1]

    def set_mesh(self, name_or_path: str) -> bool:
        """Load a mesh; a bad file keeps the current one (the state shows why)."""
        old = self.state.mesh
        if not self.state.set_mesh(name_or_path):
            return False
        if old is not None and old is not self.state.mesh:
            self.renderer.drop_mesh(old)
        self.auto_scale.reset()  # a new mesh: its cost is unknown
        return True

    # --- captures ------------------------------------------------------------------------------
    def capture_size(self) -> tuple[int, int]:
        """Size of a render capture: the viewport's, or the custom size."""
        if self.panels.capture_size_mode == 1:
            return tuple(self.panels.custom_size)
        return self.viewport_px[2], self.viewport_px[3]

    def capture_render(self, path: Path | None = None,
                       size: tuple[int, int] | None = None) -> Path | None:
        """F12: the effect's frame without GUI, as PNG with metadata."""
        return self.capturer.save_render(self.state, self.live, size or self.capture_size(),
                                         path)

    def request_window_capture(self, path: Path | None = None) -> None:
        """Shift+F12: save the window, GUI included, at the end of this frame."""
        self._window_capture = path if path is not None else True

    def start_sequence(self) -> None:
        """Start writing an image sequence (one frame per app frame)."""
        try:
            self.sequence = start_sequence(self.state, self.capture_size())
        except OSError as e:
            self.state.error(f"cannot create the sequence folder: {e.strerror or e}.")
            return
        self.state.info(f"writing {self.sequence.frames} frames to {self.sequence.folder}")

    def quit(self) -> None:
        """Close the window without asking, at the end of this frame (closing releases the
        imgui context, which must not happen inside a frame: File > Quit is clicked in one)."""
        self.quit_pending = True

    def unsaved(self) -> list[str]:
        """What quitting now would throw away: preset changes, editor tabs not saved."""
        out = []
        st = self.state
        if st.dirty:
            out.append(f"changed values not saved in a preset ('{st.preset or 'defaults'}' *)")
        out += [f"{t.path.name}: edits not saved (code editor)"
                for t in self.panels.editor.tabs if t.dirty]
        return out

    def on_window_close_request(self) -> None:
        """The window manager's close button: like Esc (asks when something is unsaved)."""
        if self.opts.backend == "glfw" and hasattr(self.wnd, "_window"):
            import glfw

            glfw.set_window_should_close(self.wnd._window, False)
        self.request_quit()

    def ask_before_window_close(self) -> None:
        """Route the window manager's close button through :meth:`request_quit`.

        glfw: its close callback, with the window's should-close flag cleared again.
        pyglet: an ``on_close`` handler pushed on top of the window's stack that returns
        EVENT_HANDLED, so neither moderngl-window's handler (which would tear the app down) nor
        pyglet's default (which sets ``has_exit`` and closes) runs; quitting then goes through
        :meth:`quit` like Esc. The headless window has no close button."""
        native = getattr(self.wnd, "_window", None)
        if native is None:
            return
        if self.opts.backend == "glfw":
            import glfw

            glfw.set_window_close_callback(native, lambda _w: self.on_window_close_request())
            # an idle window presents nothing new: when the system asks for its contents again
            # (uncovered, restored, resized by the window manager), the next frame draws
            glfw.set_window_refresh_callback(native, lambda _w: self.show_again())
        elif self.opts.backend == "pyglet":
            import pyglet

            def on_close():
                self.on_window_close_request()
                return pyglet.event.EVENT_HANDLED

            native.push_handlers(on_close=on_close, on_expose=self.show_again)

    def request_quit(self) -> None:
        """Esc, Ctrl+Q, File > Quit: quit, or ask first when something is unsaved."""
        reasons = self.unsaved()
        if reasons:
            self.panels.quit_prompt = reasons
        else:
            self.quit()

    # --- frame ---------------------------------------------------------------------------------
    def _viewport_pixels(self) -> tuple[int, int, int, int]:
        """The panels' free rectangle in framebuffer pixels, GL convention (origin bottom-left)."""
        x, y, w, h = self.panels.layout(*self.wnd.size)
        ww, wh = self.wnd.size
        bw, bh = self.wnd.buffer_size
        sx, sy = bw / max(ww, 1), bh / max(wh, 1)
        px, pw = int(round(x * sx)), max(1, int(round(w * sx)))
        ph = max(1, int(round(h * sy)))
        py = max(0, bh - int(round(y * sy)) - ph)
        return px, py, pw, ph

    def render_divisor(self) -> int:
        """The viewport's render scale now: 1/N of its pixels per axis (see render_scale)."""
        rs = self.state.render_scale
        return self.auto_scale.divisor if rs == AUTO else max(1, int(rs))

    def _draw_effect(self, fbo: Any, vp: tuple[int, int, int, int]) -> bool:
        """The effect through the shared Renderer (via LiveEffect), then the wireframe overlay."""
        st = self.state
        self.renderer.msaa = st.msaa
        key = self._still_key(vp)
        now = time.perf_counter()
        unchanged = self.renderer.render_serial == self._still[1]  # nothing else drew since
        divisor = self.render_divisor()
        refine = False
        if key is not None:  # a still effect: again while nothing it depends on changed
            reuse = unchanged and key == self._still[0]
            # auto: a change shows at once at the coarser scale; the still image then ends up
            # sharp, once nothing has changed or been touched for a moment
            if reuse and self.drawn_divisor > 1 and st.render_scale == AUTO and \
                    now - max(self._last_input, self._last_draw) > IDLE_AFTER:
                reuse, refine, divisor = False, True, 1
        else:
            # while a reload's helper compiles, an animated effect is drawn at most ~12 times a
            # second and at most half the time (the GUI keeps its rate), and one whose frame
            # takes over WARMING_HOLD waits for the new shader: the helper gets the cores
            reuse = (unchanged and self.live.warming and self._still[0] is None
                     and (self._draw_cost > WARMING_HOLD or
                          now - self._last_draw < max(WARMING_PERIOD, 2 * self._draw_cost)))
            # typing into a field or the editor on a slow effect (fur at ~1 fps took a minute
            # for a mesh path): GUI-only frames until the queued keys are in
            reuse = reuse or (unchanged and self._still[0] is None
                              and self._draw_cost > TYPING_HOLD
                              # a second since the last draw *ended* (it began at
                              # _last_draw): a frame over 1 s drew again at once before
                              and now - self._last_draw < TYPING_HOLD_MAX + self._draw_cost
                              and self._typing_backlog())
        if reuse:
            # nothing changed: the same image again
            self.renderer.present_again(fbo, vp, self.drawn_divisor)
            self.effect_redrawn = False
            return True
        self.effect_redrawn = True
        self._cost_counts = not refine and not self.live.warming and \
            divisor == self.render_divisor()
        self._last_draw = now
        size = scaled_size((vp[2], vp[3]), divisor)
        # auto: a coarse frame is drawn without multisampling, the sharp one with the chosen
        # samples. On llvmpipe multisampling costs per triangle, not per pixel (bench_msaa.py:
        # fur's frame doubles), so a coarse frame of a mesh-heavy effect (fur's shells,
        # displacement's prisms) stayed as slow; its edges are N x N blocks anyway
        coarse = st.render_scale == AUTO and divisor > 1
        self.renderer.msaa = 0 if coarse else st.msaa
        try:
            ok = self.live.render(fbo, st.mesh, st.scene, size, st.clock.time, vp, divisor)
            if ok and st.wireframe:
                self.wire.draw(self.renderer, st.mesh, st.scene, size, st.wire_color)
                self.renderer.present_to(fbo, vp, divisor)
        finally:
            self.renderer.msaa = st.msaa  # captures and thumbnails draw with the chosen samples
        if not ok:
            fbo.use()
        self.drawn_divisor = divisor
        self._still = (key if ok else None, self.renderer.render_serial)
        return ok

    def _build_gui(self, dt: float) -> None:
        """This frame's imgui frame: new_frame and every panel (finished by the caller)."""
        self.gui.new_frame(self.wnd.size, self.wnd.buffer_size, dt if dt > 0 else 1 / 60)
        if self._esc_closes_popups:  # Esc with a combo's list or a menu open: close it
            from imgui_bundle import imgui

            self._esc_closes_popups = False
            imgui.internal.close_popups_except_modals()
        self.panels.draw()

    def _look(self, gui_sig: bytes | None, vp: tuple[int, int, int, int]) -> tuple | None:
        """What an idle frame puts on screen, as a key: the GUI's draw-data signature, the
        viewport, the window's size, the still image's key (see :meth:`_still_key`) and the
        renderer's serial (a sweep's thumbnails are drawn by it). None: it cannot be known (a
        texture update is pending, the effect animates, a sharper image is due)."""
        if gui_sig is None:
            return None
        key = self._still_key(vp)
        if key is None or key != self._still[0]:
            return None
        if self.drawn_divisor > 1 and self.state.render_scale == AUTO:
            return None  # the still image is refined to full size when idle: draw
        return (gui_sig, vp, tuple(self.wnd.buffer_size), key, self.renderer.render_serial)

    def pump_events(self) -> None:
        """Read the window's pending events (what swap_buffers does besides swapping), after a
        skipped frame: pace() waits on events too, but may return without reading them."""
        native = getattr(self.wnd, "_window", None)
        if native is None:
            return
        if self.opts.backend == "glfw":
            import glfw

            glfw.poll_events()
        elif self.opts.backend == "pyglet":
            native.dispatch_events()

    def show_again(self) -> None:
        """The window's contents were lost (exposed, restored): draw the next frame."""
        self._shown = None
        self.wake()

    def frame_period(self) -> float:
        """The shortest time between frames the main loop keeps: 60 Hz; 20 Hz while a reload's
        helper process compiles (a 1280x800 frame of GUI alone keeps a core of llvmpipe busy
        at 60 Hz; the GUI stays usable at 20 and the new shader shows sooner); 10 Hz when idle:
        a still image presented again, no input for half a second, no text being typed (any
        input or a file change wakes the loop at once, see :meth:`pace`)."""
        if self.live.warming:
            return WARMING_FRAME_PERIOD
        if (not self.effect_redrawn and self._still[0] is not None
                and time.perf_counter() - self._last_input > IDLE_AFTER
                and not self.gui.events.want_text_input and not self.panels.quit_prompt):
            return IDLE_FRAME_PERIOD
        return 1.0 / 60

    def pace(self, t_prev: float) -> float:
        """Wait until the next frame is due after the one that started at ``t_prev`` (see
        :meth:`frame_period`). Input, a watched file changing and a reload's helper finishing
        end the wait at once. Returns the time now."""
        live = self.live
        period = self.frame_period()
        t_call = time.perf_counter()
        try:
            return self._pace(t_prev, live, period)
        finally:  # the auto render scale counts a frame's work, not this wait
            self._pace_wait = time.perf_counter() - t_call

    def _pace(self, t_prev: float, live: Any, period: float) -> float:
        # input ends a slowed-down wait (idle, or while the helper compiles) at once; at the
        # normal 60 Hz it waits its turn (a stream of mouse events must not spin the loop)
        slowed = period > 1.0 / 60 + 1e-9
        while True:
            now = time.perf_counter()
            left = t_prev + period - now
            if left <= 0 or (live.warming and live.warm_done()) or \
                    (slowed and self._last_input > t_prev):
                return now
            if self._wake.is_set():
                self._wake.clear()
                return now
            self._wait_events(min(left, 0.004) if live.warming else left)

    def _wait_events(self, timeout: float) -> None:
        """Sleep up to ``timeout``; glfw: until an input event (its callbacks run here) or
        :meth:`wake` posts an empty event."""
        if self.opts.backend == "glfw" and getattr(self.wnd, "_window", None) is not None:
            import glfw

            glfw.wait_events_timeout(max(timeout, 0.0))
        elif self.opts.backend == "pyglet" and getattr(self.wnd, "_window", None) is not None:
            # pyglet cannot be woken from another thread: its events are dispatched here in
            # short slices (else input is only seen at the next swap, up to an idle period late)
            native, t0 = self.wnd._window, time.perf_counter()
            while True:
                native.dispatch_events()
                left = t0 + timeout - time.perf_counter()
                if left <= 0 or self._last_input > t0 or self._wake.is_set():
                    return
                self._wake.wait(min(left, 0.005))
        else:
            self._wake.wait(timeout)

    def wake(self) -> None:
        """From any thread: end the main loop's wait now (a watched file changed)."""
        self._wake.set()
        if self.opts.backend == "glfw":
            try:
                import glfw

                glfw.post_empty_event()
            except Exception:  # noqa: BLE001 - no glfw: the event above is enough
                pass

    def _still_key(self, vp: tuple[int, int, int, int]) -> tuple | None:
        """Everything the effect's image depends on, for an effect that does not animate; None:
        draw it this frame (it animates, a bake is running, accurate timing is on, or the
        effect asks for every frame with ``redraw_every_frame = True``).

        A still image is drawn once and presented again while this key stays the same: an idle
        window costs the GUI only, and a reload's helper process gets the cores."""
        st, live = self.state, self.live
        eff = live.effect
        if st.accurate_timing or eff.animated or getattr(eff, "redraw_every_frame", False):
            return None
        rt = live.runtime
        bakes = tuple((n, b.status, b.progress) for n, b in rt.bakes.states.items())
        if any(b[1] == "running" for b in bakes):
            return None
        sc = st.scene
        c, li = sc.camera, sc.light
        return (id(rt), rt.build_count, live.reload_count, len(live.errors),
                tuple((id(crt), crt.build_count) for crt in rt.composed_runtimes()),
                tuple(sorted((k, repr(v)) for k, v in live.values.items())),
                id(st.mesh), vp, st.msaa, self.render_divisor(), st.clock.time, st.wireframe,
                tuple(st.wire_color),
                (c.yaw, c.pitch, c.distance, tuple(c.target), c.fov, c.near, c.far),
                (tuple(li.direction), tuple(li.color), li.ambient),
                sc.model.tobytes(), tuple(sc.background), sc.headlight, bakes,
                tuple(sorted(rt.textures)))

    def on_render(self, time_s: float, frame_time: float) -> None:
        """One frame: reload check, effect into the viewport, overlay, GUI, captures, timing."""
        try:
            self._render_frame(time_s, frame_time)
        finally:
            if self._gui_click_frames:
                self._gui_click_frames -= 1
                if not self._gui_click_frames:
                    self._replay_keys()

    def _keyboard_is_the_guis(self, popup: bool | None = None) -> bool:
        """A text field or the code editor has the keyboard, or a popup is open (``popup``:
        already asked this frame): keys are imgui's, not the viewport's shortcuts."""
        return bool(self.gui.events.want_text_input or self.panels.editor.focused
                    or (self._popup_open() if popup is None else popup))

    def _typing_backlog(self) -> bool:
        """Whether keys typed into a text field or the editor still wait in imgui's queue."""
        from imgui_bundle import imgui

        ev = self.gui.events
        if not (ev.want_text_input or self.panels.editor.focused):
            return False
        try:
            self.gui.make_current()
            return imgui.get_current_context().input_events_queue.size() > 1
        except Exception:  # no imgui context (shutting down), an imgui without the field
            return False

    def _replay_keys(self) -> None:
        """The viewport keys held back after a click on the panels, now that imgui has seen
        it: done unless it took the keyboard (a text field, the editor)."""
        keys, self._deferred_keys = self._deferred_keys, []
        if not keys:
            return
        if self.gui.events.want_capture_keyboard or self._keyboard_is_the_guis():
            return
        for key in keys:
            self._viewport_key(key)

    def _render_frame(self, time_s: float, frame_time: float) -> None:
        t0 = time.perf_counter()
        # what this frame does besides drawing the effect once (a reload, a capture, a
        # thumbnail) is told by this signature changing: such a frame's time says nothing
        # about the render scale
        frame_sig = self._frame_signature()
        if self.effect_redrawn and self._frame_t0:  # the last frame drew the effect: its cost,
            self._draw_cost = t0 - self._frame_t0   # start to start (swap and waits included)
            # (not if anything happened between the frames: a key's capture or reload)
            if self.state.render_scale == AUTO and self._cost_counts and \
                    frame_sig == self._sig_after:
                # the frame's work, without the pacing wait; the GUI's part does not scale
                busy = max(self._draw_cost - self._pace_wait, 0.0)
                self.auto_scale.update(busy, fixed_s=min(self._gui_s, busy))
        self._pace_wait = 0.0
        self._frame_t0 = t0
        st, ctx = self.state, self.ctx
        dt = self.opts.fixed_dt if self.opts.fixed_dt is not None else frame_time
        if self.frame_index > 0 and self.effect_animated():  # time stands still otherwise
            st.clock.advance(dt)
        ev = None
        if self.watching:
            was_warming = self.live.warming
            ev = self.live.update()
            if self.live.warming and not was_warming:
                names = ", ".join(sorted(p.name for p in self.live.warming_files))
                st.info(f"compiling {names} in the background (the last good version draws)")
            if ev is not None:
                self._forget_thumbnails()
                if ev.ok:
                    notes = "; ".join(self.live.notes)
                    warm = self.live.last_warm if was_warming else None
                    bg = (f" (compiled in the background in {warm[1]:.0f} ms)"
                          if warm and warm[0] == "warmed" else "")
                    st.info(f"reloaded {', '.join(sorted(p.name for p in ev.changed))} "
                            f"in {ev.build_ms:.0f} ms{bg}" + (f" - {notes}" if notes else ""))
                    if ev.plugin:
                        self._effect_class_changed()
                elif ev.errors:  # (replaces "compiling ... in the background", if shown)
                    st.error(f"reload of {', '.join(sorted(p.name for p in ev.changed))} "
                             f"failed: {ev.errors[0].headline()}")
        if self.sequence is not None:
            self.sequence.step(self.capturer, st, self.live)
            if self.sequence.finished:
                self.sequence = None
        fbo = self.wnd.fbo
        vp = self.viewport_px = self._viewport_pixels()
        accurate = st.accurate_timing
        # an idle frame (see frame_period) builds the GUI first: when it and the still image
        # are what the screen shows already, nothing is drawn or presented (an idle window
        # drew and presented a whole 1280x800 frame ten times a second: most of a core on
        # llvmpipe, for pixels that did not change)
        # (not with --frames N: unpaced, nothing to save; not on a backend whose events only
        # its swap_buffers reads: see pump_events)
        idle = (ev is None and not self.live.warming and not accurate and self.sequence is None
                and self._window_capture is None and not self.quit_pending
                and not self.opts.frames and self.opts.backend in _SKIPPING_BACKENDS
                and self.frame_period() == IDLE_FRAME_PERIOD)
        self.idle_frame = idle
        self.frame_skipped = False
        look = None  # what an idle frame shows (see _look)
        if idle:
            t_gui = time.perf_counter()
            self._build_gui(dt)
            gui_sig = self.gui.end_frame()
            t_gui_cpu = time.perf_counter()
            look = self._look(gui_sig, vp)
            if look is not None and look == self._shown:
                self.frame_skipped = True
                self._gui_s = t_gui_cpu - t_gui
                self.frame_index += 1
                return
        fbo.use()
        fbo.scissor = None
        fbo.viewport = (0, 0, *self.wnd.buffer_size)
        fbo.clear(*_PANEL_BG, 1.0)
        t_eff = time.perf_counter()
        query = None
        if accurate:
            query = self._query = self._query or ctx.query(time=True)
            with query:
                self.effect_ok = self._draw_effect(fbo, vp)
        else:
            self.effect_ok = self._draw_effect(fbo, vp)
        t_eff_cpu = time.perf_counter()
        gl_ms = query_ms = 0.0
        if accurate:
            ctx.finish()
            query_ms = query.elapsed / 1e6
        t_eff_done = time.perf_counter()
        gl_ms = (t_eff_done - t_eff) * 1e3
        fbo.viewport = (0, 0, *self.wnd.buffer_size)
        if idle:
            self.gui.draw(fbo)
        else:
            t_gui = time.perf_counter()
            self._build_gui(dt)
            self.gui.end_frame_and_render(fbo)
            t_gui_cpu = time.perf_counter()
        if accurate:
            ctx.finish()
        t_end = time.perf_counter()
        if self._window_capture is not None:
            path = self._window_capture if isinstance(self._window_capture, Path) else None
            self._window_capture = None
            self.capturer.save_window(st, fbo, path, view_size=tuple(self.viewport_px[2:]))
            self._cost_counts = False
        self._gui_s = t_gui_cpu - t_gui
        end_sig = self._frame_signature()
        if end_sig[:3] != frame_sig[:3] or end_sig[3] - frame_sig[3] > 1 or \
                self.sequence is not None:
            self._cost_counts = False
        self._sig_after = end_sig
        cpu = (t_end - t0) - (t_eff_done - t_eff_cpu) - (t_end - t_gui_cpu)
        effect_cpu = t_eff_cpu - t_eff
        # an idle frame that drew the still image again is not counted: the HUD keeps the
        # timings of the last frames that did something (and so stays the same, which lets
        # the next idle frame be skipped)
        still_again = idle and not self.effect_redrawn
        if not still_again:
            self.stats.push(frame=(frame_time if self.opts.fixed_dt is None else
                                   (t_end - t0)) * 1e3,
                            cpu=cpu * 1e3, effect=effect_cpu * 1e3,
                            gui=(t_gui_cpu - t_gui) * 1e3, overhead=(cpu - effect_cpu) * 1e3,
                            gl=gl_ms, query=query_ms)
        # the still image was presented again (nothing drew since the look was taken)
        self._shown = look if still_again and self.effect_ok else None
        self.frame_index += 1
        if self.quit_pending:
            self.wnd.close()

    # --- events: imgui first; the camera and shortcuts get what imgui does not want ----------
    def on_resize(self, width: int, height: int) -> None:
        """Window resized (HiDPI aware: window units and framebuffer pixels)."""
        self._last_input = time.perf_counter()
        self.gui.events.resize(*self.wnd.size, *self.wnd.buffer_size)

    def _popup_open(self) -> bool:
        """A combo's list, a menu or a popup is open: keyboard navigation is off, so imgui does
        not claim the keyboard for it, and Esc meant for the popup quit the app."""
        from imgui_bundle import imgui

        try:
            self.gui.make_current()
            return bool(imgui.is_popup_open("", imgui.PopupFlags_.any_popup))
        except Exception:  # no imgui context (shutting down)
            return False

    def on_key_event(self, key: Any, action: Any, modifiers: Any) -> None:
        """Keys: to imgui; F-keys always work; letters/space/arrows only when imgui lets go.

        While a text field or the code editor has the keyboard, imgui's want_capture_keyboard
        / want_text_input are set (the editor sets them every frame it is focused), so Space
        types a space instead of toggling play.
        """
        self._last_input = time.perf_counter()
        k = self.gui.events.keys
        ed = self.panels.editor
        if ed.focused and action == k.ACTION_PRESS:
            ctrl = bool(getattr(modifiers, "ctrl", False))
            if ctrl and key in (k.Z, k.Y):  # a word at a time, not the widget's one character
                ed.undo(redo=key == k.Y or bool(getattr(modifiers, "shift", False)))
                return
            if ctrl and key in (k.V, k.X) or key in self._edit_keys:
                ed.other_input(edits=True)  # a record of its own (an undo group)
            elif ctrl or key in self._move_keys:
                ed.other_input()  # ends the word being typed
        wants = self.gui.events.key_event(key, action, modifiers)
        popup = self._popup_open()
        wants = wants or self._keyboard_is_the_guis(popup)
        if action != k.ACTION_PRESS:
            return
        shift = bool(getattr(modifiers, "shift", False))
        ctrl = bool(getattr(modifiers, "ctrl", False))
        if ctrl and key == k.S and self.panels.show_editor:
            self.panels.editor.save()
        elif key == k.F4:
            self.panels.show_editor = not self.panels.show_editor
        elif key == k.F5:
            self.reload_now()
        elif key == k.F12:
            if shift:
                self.request_window_capture()
            else:
                self.capture_render()
        elif key == k.F1:
            self.panels.show_left = not self.panels.show_left
        elif key == k.F2:
            self.panels.show_right = not self.panels.show_right
        elif key == k.F3:
            self.panels.show_hud = not self.panels.show_hud
        elif ctrl and key == k.Q:
            self.request_quit()
        elif key == k.ESCAPE and self.panels.quit_prompt:
            self.panels.quit_prompt = []  # Esc again: cancel
            return
        elif key == k.ESCAPE and self.panels.switch_prompt is not None:
            self.panels.switch_prompt = None  # keep the unsaved values
            return
        elif key == k.ESCAPE and popup:
            self._esc_closes_popups = True  # in the next frame (imgui's calls need one)
            return
        elif key == k.ESCAPE and self.panels.editor.focused:
            ed = self.panels.editor
            if not ed.esc_is_the_widgets():  # (its find bar, several cursors) else the
                ed.blur = True               # keyboard goes back to the viewport: Esc again
            return                           # quits (or asks)
        if wants or ctrl:
            return  # Esc in a text field, a popup or the editor is theirs (cancel, close)
        if self._gui_click_frames:  # a click on the panels imgui has not answered yet (slow
            self._deferred_keys.append(key)  # frames): it may have focused a text field, so
            return                           # its "w" must not also toggle the wireframe
        self._viewport_key(key)

    def _viewport_key(self, key: Any) -> None:
        """The viewport's shortcuts (imgui does not want the keyboard)."""
        k, st = self.gui.events.keys, self.state
        cam = st.scene.camera
        if key == k.ESCAPE:
            self.request_quit()
        elif key == k.SPACE:
            st.clock.toggle()
        elif key == k.F:
            st.frame_mesh()
        elif key == k.HOME:
            st.reset_camera()
        elif key == k.W:
            st.wireframe = not st.wireframe
        elif key == k.LEFT:
            cam.orbit(-5.0, 0.0)
        elif key == k.RIGHT:
            cam.orbit(5.0, 0.0)
        elif key == k.UP:
            cam.orbit(0.0, 5.0)
        elif key == k.DOWN:
            cam.orbit(0.0, -5.0)
        elif key == k.PAGE_UP:
            cam.zoom(0.9)
        elif key == k.PAGE_DOWN:
            cam.zoom(1 / 0.9)

    @functools.cached_property
    def _edit_keys(self) -> frozenset:
        """Keys that make an undo record of the editor's of their own (not a typed character)."""
        k = self.gui.events.keys
        return frozenset(getattr(k, n) for n in ("ENTER", "BACKSPACE", "DELETE", "TAB",
                                                  "NUMPAD_ENTER") if hasattr(k, n))

    @functools.cached_property
    def _move_keys(self) -> frozenset:
        """Keys that only move the editor's cursor."""
        k = self.gui.events.keys
        return frozenset(getattr(k, n) for n in (
            "LEFT", "RIGHT", "UP", "DOWN", "HOME", "END", "PAGE_UP", "PAGE_DOWN", "INSERT")
            if hasattr(k, n))

    def on_unicode_char_entered(self, char: str) -> None:
        """Typed text goes to imgui only."""
        self._last_input = time.perf_counter()
        if self.panels.editor.focused:
            self.panels.editor.typed(char)
        self.gui.events.unicode_char_entered(char)

    def _in_viewport(self, x: float, y: float) -> bool:
        vx, vy, vw, vh = self.panels.viewport
        return vx <= x < vx + vw and vy <= y < vy + vh

    def on_mouse_position_event(self, x: int, y: int, dx: int, dy: int) -> None:
        """Cursor motion."""
        self._last_input = time.perf_counter()
        self.gui.events.mouse_position_event(x, y, dx, dy)

    def on_mouse_press_event(self, x: int, y: int, button: int) -> None:
        """A press starts a camera drag only over the viewport and when imgui does not want it."""
        self._last_input = time.perf_counter()
        if self.panels.show_editor:
            self.panels.editor.other_input()  # a click may move the cursor: a new undo group
        wants = self.gui.events.mouse_press_event(x, y, button)
        if not wants and self._in_viewport(x, y):
            self._cam_buttons.add(button)
        elif wants:  # keys until imgui has seen it wait (see on_key_event)
            self._gui_click_frames = 3  # the press, the release (a frame each), the flags

    def on_mouse_release_event(self, x: int, y: int, button: int) -> None:
        """Ends a camera drag (imgui always sees the release)."""
        self._last_input = time.perf_counter()
        self.gui.events.mouse_release_event(x, y, button)
        self._cam_buttons.discard(button)

    def on_mouse_drag_event(self, x: int, y: int, dx: int, dy: int) -> None:
        """Left drag orbits, right/middle drag pans (only drags that started on the viewport)."""
        self._last_input = time.perf_counter()
        self.gui.events.mouse_drag_event(x, y, dx, dy)
        if not self._cam_buttons:
            return
        cam = self.state.scene.camera
        h = max(self.panels.viewport[3], 1.0)
        if self.wnd.mouse.left in self._cam_buttons:
            cam.orbit(-dx * 0.4, dy * 0.4)
        else:
            cam.pan(dx * 2.0 / h, dy * 2.0 / h)

    def on_mouse_scroll_event(self, x_offset: float, y_offset: float) -> None:
        """Wheel zooms over the viewport."""
        self._last_input = time.perf_counter()
        wants = self.gui.events.mouse_scroll_event(x_offset, y_offset)
        if not wants:
            self.state.scene.camera.zoom(0.9 ** float(y_offset))

    def on_files_dropped_event(self, x: int, y: int, paths: list[str]) -> None:
        """Drop a mesh file on the window to load it."""
        self._last_input = time.perf_counter()
        if paths:
            self.set_mesh(str(paths[0]))

    def on_close(self) -> None:
        """Release everything (called by the window on close)."""
        self.shutdown()

    def shutdown(self) -> None:
        """Release GL objects, imgui contexts and file watchers (idempotent)."""
        if getattr(self, "_shut", False):
            return
        self._shut = True
        self._forget_thumbnails()
        if self.live is not None:
            self.live.close()
        if getattr(self, "_prewarmer", None) is not None:
            self._prewarmer.close()
        self.capturer.release()
        if self._wire is not None:
            self._wire.release()
        self._query = None
        if self.opts.persist:
            from shaderplay import layout

            layout.save(self.panels, self.wnd, window_geometry=self.opts.backend != "headless",
                        mesh_loads=self.state.mesh_loads)
        self.gui.shutdown()  # writes imgui.ini (when persisting)


# --- entry point -------------------------------------------------------------------------------


def has_display() -> bool:
    """Whether a window can be opened here (always true off Linux)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def resolve_options(args: Any) -> AppOptions:
    """Validate ``shaderplay run`` arguments (effect, preset, params, mesh, size) up front."""
    from shaderplay.meshes import get_mesh
    from shaderplay.options import DEFAULT_EFFECT, parse_msaa, parse_size, resolve_values
    from shaderplay.registry import discover
    from shaderplay.render_scale import parse_render_scale

    effect = args.effect or DEFAULT_EFFECT
    dirs = list(getattr(args, "effects_dir", []) or [])
    reg = discover(dirs, want=effect)  # a built-in: no entry-point scan before the window
    params, preset = list(getattr(args, "param", []) or []), getattr(args, "preset", None)
    try:
        values = resolve_values(reg, effect, params, preset)
    except EffectError as e:
        # a plugin whose effect.py does not import: the window opens it showing the error and
        # loads it once the file is fixed (values given for it cannot be checked: refused)
        if params or preset or effect not in reg.entries:
            raise
        values = {}
        import logging

        logging.getLogger("shaderplay").warning(
            "%s (the window shows the error until effect.py is fixed and saved)", e)
    mesh = getattr(args, "mesh", None)
    if mesh:
        get_mesh(mesh)  # MeshError now, not later in the window
    backend = (getattr(args, "window", None) or os.environ.get("MODERNGL_WINDOW") or "glfw")
    known = sorted(mglw.find_window_classes())
    if backend not in known:
        raise UserError(f"--window {backend!r} is not a moderngl-window backend; choose one of: "
                        f"{', '.join(known)}.")
    frames = int(getattr(args, "frames", 0) or 0)
    if frames < 0:
        raise UserError("--frames must be 0 (run until closed) or a positive number.")
    shot = getattr(args, "screenshot", None)
    if shot is not None:
        shot = Path(shot)
        if shot.suffix.lower() != ".png":
            raise UserError(f"--screenshot {shot} must end in .png.")
        if not (shot.parent if str(shot.parent) else Path(".")).is_dir():
            raise UserError(f"cannot write {shot}: folder {shot.parent} does not exist.")
        check_name_length(shot, "--screenshot")
        frames = frames or 5
    if backend == "headless" and frames == 0:
        frames = 1
    from shaderplay import layout

    persist = backend != "headless"
    saved = layout.load() if persist else {}
    size_text = getattr(args, "size", None)
    size = parse_size(size_text) if size_text else (layout.saved_size(saved) or (1280, 800))
    return AppOptions(effect=effect, values=values, preset=getattr(args, "preset", None),
                      mesh=mesh, effects_dirs=dirs, frames=frames, screenshot=shot,
                      size=size, persist=persist, position=layout.saved_position(saved),
                      msaa=parse_msaa(getattr(args, "msaa", 4)),
                      render_scale=parse_render_scale(getattr(args, "render_scale", 1)),
                      backend=backend, watch=frames == 0,
                      reload_helper=not getattr(args, "sync_reload", False),
                      fixed_dt=1 / 60 if frames else None, registry=reg)


def create_window(opts: AppOptions, preload: bool = False) -> Any:
    """Open a moderngl-window window of the requested backend (UserError when it can't).

    ``preload``: import the GUI stack on a thread meanwhile (window creation waits on the
    display server and the driver with the GIL released).
    """
    try:
        cls = mglw.get_local_window_cls(opts.backend)
    except Exception:
        known = ", ".join(sorted(mglw.find_window_classes()))
        raise UserError(f"--window {opts.backend!r} is not a moderngl-window backend; "
                        f"choose one of: {known}.") from None
    if preload:
        preload_gui()
    kwargs: dict[str, Any] = dict(title="shaderplay", gl_version=ShaderplayApp.gl_version,
                                  size=opts.size, resizable=True,
                                  vsync=opts.frames == 0, samples=0)
    if opts.backend == "headless":
        kwargs["backend"] = "egl"
    import warnings

    with warnings.catch_warnings(record=True) as said:  # glfw warns the reason, then raises
        warnings.simplefilter("always")
        try:
            wnd = cls(**kwargs)
        except Exception as e:
            # a thread still importing extension modules while the interpreter shuts down
            # crashes it (exit 139/134 instead of 2): let the preload finish first
            _join_gui_preload()
            why = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            reasons = [_warning_text(w.message) for w in said]
            if any(reasons):
                why = f"{why} ({next(r for r in reasons if r)})"
            raise UserError(f"could not open a {opts.backend} window with OpenGL "
                            f"{'.'.join(map(str, ShaderplayApp.gl_version))}: {why}. "
                            "'shaderplay info' shows what works here.") from None
    for w in said:  # warnings of a window that did open are shown as usual
        warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    if opts.position is not None and opts.backend == "glfw":
        try:
            wnd.position = opts.position
        except Exception:  # a window manager may refuse: it stays where it opened
            pass
    mglw.activate_context(window=wnd)
    return wnd


def _warning_text(message: Any) -> str:
    """glfw's warning ``(65550) b'X11: Failed to open display :77'`` as the plain reason."""
    text = str(message).strip()
    m = re.match(r"^\(\d+\) b(['\"])(.*)\1$", text)
    return m.group(2) if m else text


def _record_first_frame() -> None:
    target = os.environ.get(FIRST_FRAME_ENV)
    if not target:
        return
    line = f"shaderplay first-frame {time.time():.6f}\n"
    if target == "-":
        sys.stderr.write(line)
        sys.stderr.flush()
    else:
        with open(target, "a", encoding="utf-8") as f:
            f.write(line)


def run_app(args: Any) -> int:
    """``shaderplay run``: open the window (or render N frames and exit); returns the exit code."""
    opts = resolve_options(args)
    if opts.backend not in _DISPLAY_BACKENDS_WITHOUT_X and not has_display():
        print("shaderplay run: error: no display (DISPLAY and WAYLAND_DISPLAY are unset); use "
              f"'shaderplay render {opts.effect}' for an image, or 'shaderplay run "
              f"{opts.effect} --window headless --frames N --screenshot out.png'.",
              file=sys.stderr)
        return 2
    wnd = create_window(opts, preload=True)
    app = None
    try:
        app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=opts)
        wnd.config = app
        app.ask_before_window_close()
        wnd.swap_buffers()
        wnd.set_default_viewport()
        return run_loop(app, opts)
    finally:
        if app is not None:
            app.shutdown()
        wnd.destroy()


def run_loop(app: ShaderplayApp, opts: AppOptions) -> int:
    """The main loop: N frames (with a screenshot of the last one) or until the window closes."""
    wnd = app.wnd
    t_prev = time.perf_counter()
    t_start = t_prev
    n = 0
    # at most ~60 frames a second when the driver does not wait for the display (Xvfb, a
    # compositor without vsync): a still image is presented again in a few ms, and spinning
    # faster would only burn the cores a reload's helper process needs
    while not wnd.is_closing:
        now = time.perf_counter() if opts.frames else app.pace(t_prev)
        dt, t_prev = now - t_prev, now
        last = opts.frames and n == opts.frames - 1
        if last and opts.screenshot is not None:
            app.request_window_capture(opts.screenshot)
        wnd.use()
        wnd.render(now - t_start, dt)
        if wnd.is_closing:
            break
        if not app.frame_skipped:  # else the screen shows this frame already
            wnd.swap_buffers()
        else:
            app.pump_events()
        if n == 0:
            _record_first_frame()
        n += 1
        if opts.frames and n >= opts.frames:
            break
    if opts.screenshot is not None:
        if not opts.screenshot.is_file():
            print(f"shaderplay run: error: the screenshot {opts.screenshot} was not written.",
                  file=sys.stderr)
            return 1
        print(f"wrote {opts.screenshot}")
    return 0
