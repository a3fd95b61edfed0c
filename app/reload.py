"""Hot reload: watch every file an effect was built from, rebuild on the GL thread, never blank.

* :class:`Watcher` — OS file events (watchdog) on the *directories* of the watched files,
  filtered by path (editors that rename or delete-and-recreate replace the inode), with a polling
  fallback comparing ``(st_mtime_ns, st_size, st_ino)``; a burst of events from one save is
  coalesced (quiet for ``settle`` seconds, never longer than ``max_wait``); thread-safe, drained
  by the GL thread with :meth:`Watcher.poll` (non-blocking) or :meth:`Watcher.wait` (blocking).
* :class:`LiveEffect` — owns an effect's :class:`~shaderplay.renderer.EffectRuntime`; :meth:`update`
  (once per frame, GL thread) rebuilds only the programs whose files changed, re-imports
  ``effect.py`` when it changed (swapped only if import + build + first render succeed), carries
  parameter values over, and guards ``Effect.render``. The last good program keeps running.

Per frame, on the GL thread::

    live.update()                      # drains the watcher, maybe rebuilds (returns ReloadEvent)
    live.render(fbo, mesh, scene, size, time, viewport)   # False: nothing presented this frame
    # GUI: live.errors, live.notes, live.values, live.schema; F5 -> live.reload_now();
    # the watch toggle -> live.enabled = False/True; live.listeners.append(callback)
"""

from __future__ import annotations

import gc
import hashlib
import logging
import os
import re
import threading
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shaderplay.errors import EffectError, ParamError
from shaderplay.glnames import gl_name_mark, leaked_gl_names, release_failed_program  # noqa: F401
from shaderplay.registry import call_plugin, interrupt_count, is_user_interrupt
from shaderplay.shaders import ShaderCompileError, ShaderError, display_path

log = logging.getLogger("shaderplay")

Signature = tuple[int, int, int] | None
#: event types that say nothing about the content
_IGNORED_EVENTS = {"opened", "closed_no_write"}
#: event types that end a save (the writer closed the file, or a rename put it in place)
_FINAL_EVENTS = {"closed", "moved"}
#: file kinds that count in ``loose`` mode (a missing include being created, say)
LOOSE_SUFFIXES = {".glsl", ".frag", ".vert", ".geom", ".comp", ".tesc", ".tese", ".py",
                  ".json", ".png", ".jpg", ".jpeg"}


def signature(path: Path) -> Signature:
    """(st_mtime_ns, st_size, st_ino) of a file, or None when it does not exist."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_size, st.st_ino)


def content_digest(path: str) -> bytes | None:
    """A hash of the file's bytes (None when missing): a change is reported only if it changed."""
    try:
        with open(path, "rb") as f:
            return hashlib.blake2b(f.read(), digest_size=16).digest()
    except OSError:
        return None


# ---------------------------------------------------------------------------------------------
class Watcher:
    """Changed files among ``paths``: OS events on their folders, or polling; bursts coalesced."""

    def __init__(self, paths: Iterable[Path] = (), poll: bool = False,
                 poll_interval: float = 0.02, settle: float = 0.008,
                 settle_final: float = 0.002, max_wait: float = 0.03,
                 missing_grace: float = 0.15, safety_interval: float = 0.5) -> None:
        self.poll_interval, self.settle, self.settle_final = poll_interval, settle, settle_final
        self.max_wait, self.missing_grace = max_wait, missing_grace
        self.safety_interval = safety_interval
        #: any file (of LOOSE_SUFFIXES) created/changed in a watched folder counts too
        self.loose = False
        #: stat the watched files in poll() too (see poll)
        self.frame_check = True
        self._lock = threading.Lock()
        self._cond = threading.Condition(self._lock)
        self._paths: set[str] = set()
        self._dirs: set[str] = set()
        self._known: dict[str, Signature] = {}   # signature when last reported
        self._polled: dict[str, Signature] = {}  # signature at the last poll
        self._digests: dict[str, bytes | None] = {}  # content when last reported
        self._pending: dict[str, dict[str, Any]] = {}
        self._closed = False
        self._wake = threading.Event()  # the poll thread's sleep (not woken by file events)
        #: called on the watcher's thread when a change arrives (e.g. glfw.post_empty_event,
        #: so a window that sleeps in wait_events wakes up and calls update() at once)
        self.on_change: Callable[[], None] | None = None
        self._observer: Any = None
        self._watches: dict[str, Any] = {}
        self.mode = "polling" if poll else "events"
        #: perf_counter of the first event of the batch last returned (latency accounting)
        self.batch_started: float | None = None
        self.events_seen = 0
        if not poll:
            try:
                from watchdog.observers import Observer
                self._observer = Observer()
                self._observer.daemon = True
                self._observer.start()
            except Exception as e:  # no inotify (limits, exotic fs): poll instead
                log.warning("file events unavailable (%s); polling every %.0f ms",
                            e, poll_interval * 1e3)
                self._observer, self.mode = None, "polling"
        self._thread = threading.Thread(target=self._poll_loop, name="shaderplay-watch-poll",
                                        daemon=True)
        self.set_paths(paths)
        self._thread.start()

    # --- configuration -----------------------------------------------------------------------
    @property
    def paths(self) -> set[Path]:
        """The files being watched."""
        with self._lock:
            return {Path(p) for p in self._paths}

    def set_paths(self, paths: Iterable[Path]) -> None:
        """Watch exactly these files (their folders get OS watches); keeps pending changes."""
        new = {os.path.normpath(os.path.abspath(p)) for p in paths}
        with self._lock:
            for p in new - self._paths:
                sig = signature(Path(p))
                self._known[p] = sig
                self._polled[p] = sig
                self._digests[p] = content_digest(p)
            for p in self._paths - new:
                self._known.pop(p, None)
                self._polled.pop(p, None)
                self._digests.pop(p, None)
            self._paths = new
            dirs = {os.path.dirname(p) for p in new}
        if self._observer is not None:
            self._schedule(dirs)

    def _schedule(self, dirs: set[str]) -> None:
        handler = _Handler(self)
        for d in dirs - set(self._watches):
            if not os.path.isdir(d):
                continue  # the safety poll notices files there; rescheduled on set_paths
            try:
                self._watches[d] = self._observer.schedule(handler, d, recursive=False)
            except Exception as e:
                log.warning("cannot watch %s (%s); polling it", d, e)
        for d in set(self._watches) - dirs:
            try:
                self._observer.unschedule(self._watches.pop(d))
            except Exception:  # already gone with its folder
                pass
        self._dirs = dirs

    # --- producers (observer and poll threads) -------------------------------------------------
    def _event(self, path: str, kind: str) -> None:
        now = time.perf_counter()
        with self._cond:
            if path not in self._paths:
                if not (self.loose and os.path.dirname(path) in self._dirs
                        and os.path.splitext(path)[1].lower() in LOOSE_SUFFIXES
                        and not os.path.basename(path).startswith(".")):
                    return
            self.events_seen += 1
            entry = self._pending.setdefault(path, {"first": now, "kinds": set()})
            entry["last"] = now
            entry["kinds"].add(kind)
            self._cond.notify_all()
        cb = self.on_change
        if cb is not None:
            try:
                cb()
            except Exception:
                log.exception("watcher on_change callback failed")

    def _poll_loop(self) -> None:
        while True:
            interval = self.poll_interval if self.mode == "polling" else self.safety_interval
            self._wake.wait(interval)
            with self._cond:
                if self._closed:
                    return
                paths = list(self._paths)
            for p in paths:
                sig = signature(Path(p))
                with self._lock:
                    if p not in self._polled or self._polled[p] == sig:
                        continue
                    self._polled[p] = sig
                self._event(p, "polled")

    # --- consumer (GL thread) -------------------------------------------------------------
    def poll(self) -> set[Path]:
        """Changed files whose burst of events has settled (non-blocking; empty set if none).

        Also stats every watched file on the caller's (GL) thread: moderngl holds the GIL
        through draw calls and glFinish, so the observer thread can be starved for a whole
        frame; a few stat calls (~5 us each) see a save within the frame it lands in.
        """
        now = time.perf_counter()
        if self.frame_check:
            self._frame_check(now)
        with self._lock:
            return self._take(now)

    def _frame_check(self, now: float) -> None:
        with self._lock:
            paths = [(p, self._polled.get(p)) for p in self._paths]
        for p, old in paths:
            sig = signature(Path(p))
            if sig == old:
                continue
            with self._lock:
                if self._polled.get(p) != old:
                    continue  # the poll thread saw it first
                self._polled[p] = sig
            replaced = old is not None and sig is not None and old[2] != sig[2]
            self._event(p, "moved" if replaced else "deleted" if sig is None else "polled")
            if replaced:  # an atomic rename: the new file is complete, no need to settle
                with self._lock:
                    e = self._pending.get(p)
                    if e is not None:
                        e["last"] = now - self.settle_final
                        e["first"] = min(e["first"], e["last"])

    def wait(self, timeout: float | None = None) -> set[Path]:
        """Block until a settled batch of changes is there (or ``timeout`` seconds pass)."""
        deadline = None if timeout is None else time.perf_counter() + timeout
        with self._cond:
            while not self._closed:
                now = time.perf_counter()
                out = self._take(now)
                if out:
                    return out
                nxt = self._next_due(now)
                if deadline is not None:
                    if now >= deadline:
                        return set()
                    nxt = min(nxt, deadline - now) if nxt is not None else deadline - now
                self._cond.wait(nxt)
        return set()

    def _next_due(self, now: float) -> float | None:
        if not self._pending:
            return None
        return max(0.0005, min(self._due(e) for e in self._pending.values()) - now)

    def _due(self, e: dict[str, Any]) -> float:
        settle = self.settle_final if e["kinds"] & _FINAL_EVENTS else self.settle
        return min(e["last"] + settle, e["first"] + self.max_wait)

    def _take(self, now: float) -> set[Path]:
        if not self._pending:
            return set()
        # one batch: wait for the whole burst (several files of one save/checkout) to settle
        if any(now < self._due(e) for e in self._pending.values()):
            return set()
        out: set[Path] = set()
        first = None
        for p, e in list(self._pending.items()):
            sig = signature(Path(p))
            if sig is None and self._known.get(p) is not None \
                    and now < e["first"] + self.missing_grace:
                continue  # deleted: give a delete-and-recreate save a moment to come back
            del self._pending[p]
            digest = content_digest(p)
            if p in self._paths and p in self._digests and digest == self._digests[p]:
                continue  # touched, or a late event of a save already reported: same bytes
            self._digests[p] = digest
            self._known[p] = sig
            self._polled[p] = sig
            out.add(Path(p))
            first = e["first"] if first is None else min(first, e["first"])
        if out:
            self.batch_started = first
        return out

    def close(self) -> None:
        """Stop the observer and the poll thread."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        self._wake.set()
        if self._observer is not None:
            try:
                self._observer.stop()
                self._observer.join(timeout=2)
            except Exception:
                pass
            self._observer = None

    def __enter__(self) -> Watcher:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class _Handler:
    """watchdog handler: forwards file events (both ends of a move) to the watcher."""

    def __init__(self, watcher: Watcher) -> None:
        self.watcher = watcher

    def dispatch(self, event: Any) -> None:
        kind = event.event_type
        if kind in _IGNORED_EVENTS or event.is_directory:
            return
        for p in (event.src_path, getattr(event, "dest_path", "")):
            if p:
                p = os.fsdecode(p)
                # the source of a rename is gone: that's a deletion of the old name
                k = "deleted" if (kind == "moved" and p == event.src_path) else kind
                self.watcher._event(os.path.normpath(p), k)


# ---------------------------------------------------------------------------------------------
@dataclass
class ReloadError:
    """A located problem: shader compile/preprocess, Python import or render, or a file."""

    kind: str                  # "shader" | "python" | "render" | "texture" | "preset"
    message: str
    file: str | None = None
    line: int | None = None
    source_line: str = ""
    program: str | None = None
    traceback: str = ""

    def location(self) -> str:
        """``file:line`` (or just the file, or the program name)."""
        if self.file:
            return f"{self.file}:{self.line}" if self.line else self.file
        return f"<{self.program or self.kind}>"

    def headline(self) -> str:
        """One line: ``effects/brick/brick.frag:42: message``."""
        return f"{self.location()}: {self.message}"

    def __str__(self) -> str:
        text = self.headline()
        if self.source_line:
            text += f"\n    {self.line} | {self.source_line.rstrip()}"
        if self.traceback:
            text += "\n" + self.traceback.rstrip()
        return text


_LOC_RE = re.compile(r"^(?P<file>[^\s:][^:\n]*?):(?P<line>\d+): (?P<msg>.*)", re.S)
_SHADER_FILE_RE = re.compile(r"^shader file (?P<file>\S+) ")
_FRAME_RE = re.compile(r'File "(?P<file>[^"]+)", line (?P<line>\d+)')


def shader_error(program: str, err: ShaderError) -> ReloadError:
    """A :class:`ReloadError` from a compile error or a preprocessing error (include, file)."""
    if isinstance(err, ShaderCompileError):
        msg = err.message
        more = len(err.errors) - 1
        if more > 0:
            msg += f" (and {more} more)"
        return ReloadError("shader", msg, err.file, err.line, err.source_line, program)
    text = str(err)
    m = _LOC_RE.match(text)
    if m:
        line = int(m.group("line"))
        return ReloadError("shader", m.group("msg").strip(), m.group("file"), line,
                           _read_line(m.group("file"), line), program)
    m = _SHADER_FILE_RE.match(text)
    if m:  # "shader file X is empty." -> "X: the file is empty."
        return ReloadError("shader", "the file " + text[m.end():], m.group("file"), None, "",
                           program)
    return ReloadError("shader", text, None, None, "", program)


def python_error(err: BaseException, folder: Path, kind: str = "python",
                 message: str | None = None) -> ReloadError:
    """A :class:`ReloadError` located at the deepest traceback frame inside the effect's folder;
    its traceback keeps only the plugin's own frames (the host's are no help to its author and
    read like a crash of the app: ``shaderplay -v`` logs the whole one)."""
    tb = "".join(traceback.format_exception(err))
    if isinstance(err, EffectError):  # load_effect_class put the plugin's frames in the message
        tb = str(err)
    else:
        log.debug("the whole traceback:\n%s", tb.rstrip())
    out = _located_python(tb, folder, kind, message or _first_line(err))
    if not isinstance(err, EffectError):
        out.traceback = plugin_traceback(err, folder)
    if out.file is None and kind == "python":  # e.g. "must define exactly one Effect subclass"
        out.file = display_path(Path(folder) / "effect.py")
    return out


def plugin_traceback(err: BaseException, folder: Path) -> str:
    """``err``'s traceback with only the frames of files inside ``folder`` (the plugin's
    effect.py and helpers), then the exception; empty when none of its frames is the plugin's
    (the located message says it all)."""
    root = os.path.join(str(Path(folder).resolve()), "")
    frames = [f for f in traceback.extract_tb(err.__traceback__)
              if os.path.abspath(f.filename).startswith(root)]
    if not frames:  # (a SyntaxError's own lines point at the plugin's file)
        return "".join(traceback.format_exception_only(type(err), err)) \
            if isinstance(err, SyntaxError) else ""
    return ("Traceback (the plugin's frames; shaderplay -v: all):\n"
            + "".join(traceback.format_list(frames))
            + "".join(traceback.format_exception_only(type(err), err)))


def _located_python(tb: str, folder: Path, kind: str, message: str) -> ReloadError:
    file = line = None
    root = str(Path(folder).resolve())
    for m in _FRAME_RE.finditer(tb):
        if os.path.abspath(m.group("file")).startswith(root):
            file, line = display_path(Path(m.group("file"))), int(m.group("line"))
    return ReloadError(kind, message, file, line, _read_line(file, line) if file else "",
                       traceback=tb)


def _first_line(err: BaseException) -> str:
    if isinstance(err, EffectError):
        text = str(err).splitlines()[0]
        # "effect 'x' failed to import from /p/effect.py: ValueError: boom" -> the reason
        m = re.search(r"\.py(?::\d+)?: ", text)
        return text[m.end():] if m else text
    return f"{type(err).__name__}: {err}"


def _read_line(file: str | None, line: int | None) -> str:
    if not file or not line:
        return ""
    try:
        with open(file, encoding="utf-8", errors="replace") as f:
            for i, text in enumerate(f, 1):
                if i == line:
                    return text.rstrip("\n")
    except OSError:
        pass
    return ""


@dataclass
class ReloadEvent:
    """What one reload did: the files, success, errors/notes after it, and how long it took."""

    changed: set[Path]
    ok: bool
    errors: list[ReloadError]
    notes: list[str]
    build_ms: float
    reload_count: int
    plugin: bool = False
    #: perf_counter of the first file event of the batch (None for reload_now)
    detected_at: float | None = None
    programs: list[str] = field(default_factory=list)


# ---------------------------------------------------------------------------------------------
class LiveEffect:
    """One effect under hot reload: its runtime, values, errors; call from the GL thread only."""

    #: log a render() that raises as a warning (the window's terminal); ``watch`` says it itself
    log_render_errors = True

    def __init__(self, renderer: Any, name: str, folder: Path,
                 values: dict[str, Any] | None = None, class_name: str | None = None,
                 watch: bool = True, poll: bool = False, cls: type | None = None,
                 watcher_options: dict[str, Any] | None = None,
                 start_broken: bool = False) -> None:
        """``start_broken``: when effect.py cannot be loaded, run a placeholder that draws the
        background (no parameters) with the error shown and effect.py watched, so fixing the
        file opens the effect (the window; without it the EffectError is raised)."""
        from shaderplay.params import Schema
        from shaderplay.registry import load_effect_class
        from shaderplay.renderer import EffectRuntime

        self.renderer, self.name = renderer, name
        self.folder = Path(folder).resolve()
        self.class_name = class_name
        self.effect_py = self.folder / "effect.py"
        self.listeners: list[Callable[[ReloadEvent], None]] = []
        self.notes: list[str] = []
        self.warnings: list[str] = []
        self.reload_count = 0
        self.last_reload_ms = 0.0
        self.last_event: ReloadEvent | None = None
        self._enabled = True
        self._deferred: set[Path] = set()
        self._plugin_error: ReloadError | None = None
        #: id(compile error) -> (error, located ReloadError), see errors
        self._located: dict[int, tuple[Any, ReloadError]] = {}
        self._render_error: ReloadError | None = None
        #: a frame of this effect has rendered: a good version exists to keep running
        self.ever_rendered = False
        self._fallback: tuple[Any, dict[str, Any]] | None = None
        self._texture_files: dict[Path, list[str]] = {}
        #: more files to watch (``watch --preset`` adds the preset it reads)
        self.extra_files: list[Path] = []
        #: the window sets these: a :class:`shaderplay.prewarm.Prewarmer` compiles changed
        #: shaders in a helper process first, so the GL thread's build is a cache hit, and
        #: ``warm_context()`` gives the mesh, MSAA and time the window draws with
        self.prewarm: Any = None
        self.warm_context: Callable[[], dict[str, Any]] | None = None
        #: (files changed, first detection, the helper's job) while the helper compiles
        self._warming: tuple[set[Path], float | None, Any] | None = None
        self.last_warm: tuple[str, float] | None = None  # (outcome, ms) of the last helper
        self._spare_due = False
        #: the helper's job compiling the stale variants after a reload (see _build_stale)
        self._variants_job: Any = None
        self._variants_asked = False

        #: effect.py has never loaded: a placeholder runs (see start_broken)
        self.placeholder = False
        broken: ReloadError | None = None
        if cls is None:
            try:
                cls = load_effect_class(name, self.folder, class_name)  # EffectError: no effect
            except EffectError as e:
                if not start_broken:
                    raise
                broken, cls, self.placeholder = python_error(e, self.folder), _placeholder(name), True
        # the plugin's __init__/on_load raising anything is an EffectError (located)
        self.runtime = EffectRuntime(renderer, call_plugin(name, self.folder, "__init__", cls),
                                     self.folder)
        self.runtime.build()
        self._seen_builds = self._builds_seen_now()
        try:
            self._on_load(self.runtime)
        except BaseException:
            self.runtime.release()
            raise
        self.values: dict[str, Any] = self.runtime.schema.defaults()
        if values:
            self.values.update(Schema(cls.params).validate(values))
        self.warnings = list(self.runtime.warnings)
        if broken is not None:
            self._plugin_error = broken
        self.watcher: Watcher | None = None
        if watch:
            self.watcher = Watcher(self.watch_files(), poll=poll, **(watcher_options or {}))
            self.watcher.loose = bool(self.runtime.errors)

    # --- state the GUI reads -------------------------------------------------------------------
    @property
    def effect(self) -> Any:
        """The running effect instance."""
        return self.runtime.effect

    @property
    def schema(self) -> Any:
        """The running effect's parameter schema (changes when effect.py is reloaded)."""
        return self.runtime.schema

    @property
    def errors(self) -> list[ReloadError]:
        """Every current problem, located; empty when the latest code is what runs.

        Called every frame by the GUI: each compile error is located once (that may read a
        source line from disk), and the same error in several variants of a program (brick's
        plain and noisy builds of one file) is listed once.
        """
        live = {id(e): (p, e) for p, e in self.runtime.errors.items()}
        for crt in self.runtime.composed_runtimes():  # a composed base pass that broke
            live.update({id(e): (f"{crt.effect.name}/{p}", e) for p, e in crt.errors.items()})
        cache = {k: v for k, v in self._located.items()
                 if k in live and v[0] is live[k][1]}
        out, seen = [], set()
        for key, (p, e) in live.items():
            if key not in cache:
                cache[key] = (e, shader_error(p, e))
            r = cache[key][1]
            if (r.file, r.line, r.message) not in seen:
                seen.add((r.file, r.line, r.message))
                out.append(r)
        self._located = cache
        if self._plugin_error is not None:
            out.insert(0, self._plugin_error)
        if self._render_error is not None:
            out.append(self._render_error)
        return out

    @property
    def enabled(self) -> bool:
        """Watching on/off; changes seen while off are applied when it is turned back on."""
        return self._enabled

    @enabled.setter
    def enabled(self, value: bool) -> None:
        self._enabled = bool(value)
        if not self._enabled:
            # update() is not called while off: a helper job left running would keep the
            # window "compiling" (20 Hz, and flat out once the job ends); its files wait
            self._deferred |= self._cancel_warming()
            self._cancel_variants()

    def _python_files(self) -> list[Path]:
        """effect.py and the plugin's other modules beside it (a plugin folder is a package)."""
        try:
            extra = sorted(p for p in self.folder.glob("*.py") if p.name != "effect.py")
        except OSError:
            extra = []
        return [self.effect_py, *extra]

    def watch_files(self) -> list[Path]:
        """Every file the effect depends on: shaders + includes, effect.py, presets, textures."""
        files = [Path(p).resolve() for p in self.runtime.files]
        for crt in self.runtime.composed_runtimes():  # a base pass's shaders (silhouette/brick)
            files.extend(Path(p).resolve() for p in crt.files)
        files.extend(self._python_files())
        presets = self.folder / "presets"
        if presets.is_dir():
            for p in sorted(presets.glob("*.json")):
                try:
                    files.append(p.resolve())
                except (OSError, RuntimeError):  # a symlink loop among the presets
                    continue
        self._texture_files = {}
        from shaderplay.textures import resolve_texture
        for p in self.runtime.schema:
            if p.type != "texture":
                continue
            for choice in p.choices:
                try:
                    path = resolve_texture(choice, [self.folder]).resolve()
                except Exception:
                    continue
                self._texture_files.setdefault(path, []).append(choice)
                files.append(path)
        files.extend(self.extra_files)
        return list(dict.fromkeys(files))

    # --- per frame -------------------------------------------------------------------------------
    def update(self) -> ReloadEvent | None:
        """Drain the watcher and rebuild what changed (call once per frame on the GL thread)."""
        if self.watcher is None:
            return None
        changed = self.watcher.poll()
        detected = self.watcher.batch_started if changed else None
        if self.prewarm is not None:
            ev = self._warm_then_apply(changed, detected)
        else:
            ev = self._apply(changed, detected)
        if ev is None and self._warming is None and \
                (self.runtime.pending or self._variants_job is not None):
            self._build_stale()  # (a job is waited for even if the user drew its variants)
        self._track_files()
        return ev

    def _build_stale(self) -> None:
        """The new frame is on screen: the other variants built before (stale now) are rebuilt,
        one a frame (a variant never built stays lazy). With the helper, it first renders the
        values that last drew each of them, so the window's builds are disk-cache hits instead
        of frames spent compiling cold (a visited noise type, brick's noisy variant: a first
        frame each, as ``benchmarks/bench_shader_jit.py`` prints)."""
        if self.prewarm is not None and not self._variants_asked:
            self._variants_asked = True
            stale = [p for p in self.runtime.stale() if p in self.runtime.drawn_with]
            if stale and getattr(self.effect, "reload_helper", True):
                from shaderplay.presets import plain_values

                passes, seen = [], set()
                for p in stale:
                    v = plain_values(self.runtime.schema, self.runtime.drawn_with[p])
                    key = repr(sorted(v.items()))
                    if key not in seen:
                        seen.add(key)
                        passes.append(v)
                self._variants_job = self.prewarm.submit({**self._warm_job(), "passes": passes})
                if self._variants_job is not None:
                    return
        if self._variants_job is not None:
            if not self._variants_job.done():
                return  # the helper is compiling them
            self._variants_job = None
            self._spare_due = True  # the next save's helper starts now, not beside this job
        self.runtime.build_pending(limit=1)

    def _cancel_variants(self) -> None:
        """A new version: its stale variants are asked for afresh after its frame."""
        if self._variants_job is not None:
            self._variants_job.cancel()
        self._variants_job, self._variants_asked = None, False

    def _builds_seen_now(self) -> tuple[int, int]:
        return self.runtime.build_count, len(self.runtime.composed)

    def _track_files(self) -> None:
        """A program built on first use (or an effect composed for the first time) may include
        files nobody watched yet."""
        seen = self._builds_seen_now()
        if seen != self._seen_builds:
            self._seen_builds = seen
            if self.watcher is not None:
                self.watcher.set_paths(self.watch_files())

    def wait(self, timeout: float | None = None) -> ReloadEvent | None:
        """Block until files change (or ``timeout``), then reload (for ``shaderplay watch``)."""
        if self.watcher is None:
            return None
        if self.runtime.pending:  # the last frame is written: build the stale variants now
            self.runtime.build_pending()
        self._track_files()
        changed = self.watcher.wait(timeout)
        return self._apply(changed, self.watcher.batch_started if changed else None)

    def _apply(self, changed: set[Path], detected: float | None) -> ReloadEvent | None:
        if not self._enabled:
            self._deferred |= changed
            return None
        changed = changed | self._deferred
        self._deferred = set()
        if not changed:
            return None
        return self.reload(changed, detected)

    @property
    def warming(self) -> bool:
        """A helper process is compiling the changed files; the last good version still draws."""
        return self._warming is not None

    def warm_done(self) -> bool:
        """The helper has finished (the next :meth:`update` builds the new version)."""
        return self._warming is not None and self._warming[2].done()

    @property
    def warming_files(self) -> set[Path]:
        """The changed files the helper is compiling (empty when none)."""
        return set(self._warming[0]) if self._warming is not None else set()

    def _needs_compile(self, changed: set[Path]) -> bool:
        return (any(p in changed for p in self._python_files())
                or bool(changed & set(self.runtime.files))
                or any(changed & set(c.files) for c in self.runtime.composed_runtimes()))

    def _warm_then_apply(self, changed: set[Path], detected: float | None
                         ) -> ReloadEvent | None:
        """Like :meth:`_apply`, but a change that compiles goes to the helper first."""
        if not self._enabled:
            self._deferred |= changed
            return None
        if self._warming is not None:
            files, first, job = self._warming
            if changed:  # newer files: the helper's version is stale, start again
                self._cancel_warming()
                return self._start_warm(files | changed, first, detected)
            if not job.done():
                return None
            self._warming = None
            self.last_warm = (job.outcome, job.elapsed_ms)
            self._spare_due = True  # after the new frame is on screen: see below
            return self.reload(files, first)
        if self._spare_due and self.ever_rendered:
            # the next save's helper starts while the user types (not during the frame that
            # shows the new program: its imports would compete with that frame)
            self._spare_due = False
            self.prewarm.ensure_spare(self._warm_context_only())
        changed = changed | self._deferred
        self._deferred = set()
        if not changed:
            return None
        return self._start_warm(changed, detected, detected)

    def _start_warm(self, changed: set[Path], first: float | None,
                    detected: float | None) -> ReloadEvent | None:
        self._cancel_variants()  # the last version's variants: the new save comes first
        first = first if first is not None else detected
        job = None
        if self._needs_compile(changed) and self.ever_rendered and \
                getattr(self.effect, "reload_helper", True):
            job = self.prewarm.submit(self._warm_job())
        if job is None:  # nothing to compile, or no helper: build on this thread as before
            return self.reload(changed, first)
        self._warming = (set(changed), first, job)
        return None

    def _cancel_warming(self) -> set[Path]:
        """Stop the helper's job, if any; returns the files it was compiling."""
        if self._warming is None:
            return set()
        files, _first, job = self._warming
        job.cancel()
        self._warming = None
        return files

    def _warm_context_only(self) -> dict[str, Any]:
        try:
            return dict(self.warm_context()) if self.warm_context is not None else {}
        except Exception:  # the helper is an optimisation: never break a reload for it
            log.exception("reload helper context failed")
            return {}

    def _warm_job(self) -> dict[str, Any]:
        from shaderplay.presets import plain_values

        return {"name": self.name, "folder": str(self.folder), "class_name": self.class_name,
                "values": plain_values(self.runtime.schema, self.values),
                **self._warm_context_only()}

    def reload_now(self) -> ReloadEvent:
        """Reload everything now (F5): re-import effect.py and rebuild every program."""
        self._cancel_warming()  # F5 wins over a helper still compiling
        return self.reload(None)

    def reload(self, changed: set[Path] | None, detected: float | None = None) -> ReloadEvent:
        """Rebuild the programs using ``changed`` files (all, and effect.py, for None)."""
        t0 = time.perf_counter()
        self._cancel_variants()
        notes: list[str] = []
        from shaderplay.shaders import forget_paths

        forget_paths()  # a changed symlink or a new include file: resolve paths afresh
        # whatever made the last render raise (a corrupt texture, say) may be fixed now: the
        # next render says (a stale render error would block that render forever)
        self._render_error = None
        # effect.py or one of the helper modules it imports from its folder (`from .x import`)
        plugin = changed is None or any(p in changed for p in self._python_files())
        programs: list[str] = []
        if plugin:
            programs = self._reload_plugin(notes)
        else:
            self._reload_textures(changed)
            shader_files = set(self.runtime.files)
            if (changed & shader_files) or self.runtime.errors:
                before = dict(self.runtime.programs)
                self.runtime.build(only=changed)
                programs = [p for p, prog in self.runtime.programs.items()
                            if before.get(p) is not prog]
                self.warnings = list(self.runtime.warnings)
            for crt in self.runtime.composed_runtimes():  # the base pass's own shaders
                if (changed & set(crt.files)) or crt.errors:
                    before = dict(crt.programs)
                    crt.build(only=changed)
                    programs += [f"{crt.effect.name}/{p}" for p, prog in crt.programs.items()
                                 if before.get(p) is not prog]
        ms = (time.perf_counter() - t0) * 1e3
        self.reload_count += 1
        self.last_reload_ms = ms
        self.notes = notes
        if self.watcher is not None:
            self.watcher.set_paths(self.watch_files())
            self._seen_builds = self._builds_seen_now()
            self.watcher.loose = bool(self.runtime.errors or self._plugin_error)
        errors = self.errors
        ev = ReloadEvent(set(changed or ()), not errors, errors, notes + self.warnings, ms,
                         self.reload_count, plugin, detected, programs)
        self.last_event = ev
        for fn in list(self.listeners):
            try:
                fn(ev)
            except Exception:  # a GUI callback's bug must not break reloading
                log.exception("reload listener failed")
        return ev

    def _reload_textures(self, changed: set[Path]) -> None:
        for path in changed:
            for name in self._texture_files.get(path, ()):
                tex = self.runtime.textures.pop(name, None)
                if tex is not None:
                    tex.release()

    def _on_load(self, rt: Any) -> None:
        if not rt.errors:
            call_plugin(self.name, self.folder, "on_load", rt.effect.on_load)

    def _reload_plugin(self, notes: list[str]) -> list[str]:
        from shaderplay.registry import load_effect_class
        from shaderplay.renderer import EffectRuntime

        try:
            cls = load_effect_class(self.name, self.folder, self.class_name)
        except Exception as e:
            self._plugin_error = python_error(e, self.folder)
            return []
        new = None
        before = interrupt_count()
        try:
            new = EffectRuntime(self.renderer, cls(), self.folder)
            # the programs the old effect drew: a new effect.py with broken shaders is refused
            new.build(eager=self.runtime.drawn or set(self.runtime.programs))
            if new.errors:  # keep the old effect; show the new code's shader errors
                self._plugin_error = shader_error(*next(iter(new.errors.items())))
                self._plugin_error.message += " (effect.py not swapped in)"
                new.release()
                return []
            new.effect.on_load()
        except BaseException as e:  # noqa: BLE001 - SystemExit from a plugin too
            if new is not None:
                new.release()
            if is_user_interrupt(e, before):
                raise
            self._plugin_error = python_error(e, self.folder)
            return []
        self._plugin_error = None
        self._render_error = None
        was_placeholder, self.placeholder = self.placeholder, False
        old_values = dict(self.values)
        self.values.clear()
        # the first effect.py that loads (the window started on a broken one): its parameters
        # are not "new" to the user, who never saw the placeholder's none
        said: list[str] = []
        self.values.update(carry_values(self.runtime.schema, new.schema, old_values, said))
        if not was_placeholder:
            notes.extend(said)
        self._release_fallback()
        # the old runtime stays until the new effect has rendered once (revert if it raises)
        self._fallback = (self.runtime, old_values)
        self.runtime = new
        self.warnings = list(new.warnings)
        return list(new.programs)

    def _release_fallback(self) -> None:
        if self._fallback is not None:
            self._fallback[0].release()
            self._fallback = None

    def render(self, dest_fbo: Any, mesh: Any, scene: Any, size: tuple[int, int],
               time_s: float = 0.0, viewport: tuple[int, int, int, int] | None = None,
               divisor: int = 1) -> bool:
        """Draw a frame through the renderer; False (and an error) if the effect's render raised.
        ``divisor``: ``size`` is 1/divisor of ``viewport`` (the window's render scale)."""
        before = interrupt_count()
        try:
            self.renderer.render(self.runtime, self.values, mesh, scene, size, time_s, dest_fbo,
                                 viewport, divisor)
        except BaseException as e:  # noqa: BLE001 - a plugin's SystemExit too
            if is_user_interrupt(e, before):
                raise
            if isinstance(e, ShaderError) and self.runtime.errors:
                return False  # a program that never built: already in errors
            err = python_error(e, self.folder, "render",
                               f"render raised {type(e).__name__}: {e}")
            if self._fallback is not None:  # the new effect.py fails: back to the old one
                new = self.runtime
                self.runtime, old_values = self._fallback
                self._fallback = None
                new.release()
                self.values.clear()
                self.values.update(old_values)
                err.message += " (effect.py not swapped in)"
                self._plugin_error = err
                return self.render(dest_fbo, mesh, scene, size, time_s, viewport, divisor)
            if self._render_error is None or self._render_error.traceback != err.traceback:
                self._render_error = err
                if self.log_render_errors:  # (watch reports them itself, on stdout)
                    log.warning("effect '%s': %s", self.name, err.headline())
            return False
        if self._fallback is not None:
            self._release_fallback()
        self._render_error = None
        self.ever_rendered = True
        self._track_files()
        return True

    def close(self) -> None:
        """Stop watching and release every GL object this effect holds."""
        self._cancel_warming()
        self._cancel_variants()
        if self.watcher is not None:
            self.watcher.close()
            self.watcher = None
        self._release_fallback()
        self.runtime.release()


def _placeholder(name: str) -> type:
    """What runs while a plugin's effect.py has never loaded: the background, no parameters."""
    from shaderplay.effect import Effect

    class NotLoaded(Effect):
        title = name
        description = "effect.py failed to load: fix it and save (the error is shown above)"
        reload_helper = False

        def render(self, frame: Any) -> None:
            frame.clear()

    NotLoaded.name = name
    return NotLoaded


def carry_values(old_schema: Any, new_schema: Any, values: dict[str, Any],
                 notes: list[str]) -> dict[str, Any]:
    """Values for ``new_schema`` from ``values`` of ``old_schema``; ``notes`` says what changed.

    Kept: ids still present whose value is valid (clamped into a changed range). Untouched
    values (equal to the old default) follow a changed default. New ids get their default.
    """
    out = new_schema.defaults()
    for p in new_schema:
        if p.id not in values:
            if p.id not in old_schema:
                notes.append(f"new parameter '{p.id}' (default {p.format(p.default)})")
            continue
        v = values[p.id]
        old = old_schema.params.get(p.id)
        if old is not None and old.type == p.type and v == old.default:
            continue  # untouched: follow the (maybe new) default
        try:
            if old is not None and old.type != p.type:
                raise ParamError("type changed")
            try:
                out[p.id] = p.validate(v)
            except ParamError:
                out[p.id] = p.validate(p.clamp(v))
                notes.append(f"parameter '{p.id}': {old.format(v) if old else v} is outside "
                             f"the new range; clamped to {p.format(out[p.id])}")
        except (ParamError, TypeError, ValueError):
            notes.append(f"parameter '{p.id}' changed type; reset to its default "
                         f"{p.format(p.default)}")
    for pid in values:
        if pid not in new_schema:
            old = old_schema.params.get(pid)
            shown = old.format(values[pid]) if old is not None else repr(values[pid])
            notes.append(f"parameter '{pid}' was removed; its value {shown} was dropped")
    return out


# ---------------------------------------------------------------------------------------------
def live_gl_objects() -> dict[str, int]:
    """Live (not released) moderngl objects by type, found through the garbage collector."""
    import moderngl

    kinds = (moderngl.Program, moderngl.ComputeShader, moderngl.Buffer, moderngl.VertexArray,
             moderngl.Texture, moderngl.TextureArray, moderngl.Texture3D, moderngl.TextureCube,
             moderngl.Framebuffer, moderngl.Renderbuffer, moderngl.Sampler, moderngl.Query)
    gc.collect()  # dropped objects in reference cycles are released by their __del__
    out: dict[str, int] = {}
    for obj in gc.get_objects():
        mglo = getattr(obj, "mglo", None) if isinstance(obj, kinds) else None
        if mglo is not None and not isinstance(mglo, moderngl.InvalidObject):
            out[type(obj).__name__] = out.get(type(obj).__name__, 0) + 1
    return out


def rss_bytes() -> int:
    """Resident set size of this process, from /proc/self/statm."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


class Snapshot:
    """Headless readback for a LiveEffect: render into an 8-bit sRGB framebuffer, get pixels."""

    def __init__(self, live: LiveEffect, mesh: Any, scene: Any = None,
                 size: tuple[int, int] = (256, 256)) -> None:
        from shaderplay.scene import Scene

        self.live, self.mesh, self.scene, self.size = live, mesh, scene or Scene(), tuple(size)
        ctx = live.renderer.ctx
        self._rb = ctx.renderbuffer(self.size, 4)
        self.fbo = ctx.framebuffer(color_attachments=[self._rb])

    def render(self, time_s: float = 0.0) -> Any:
        """uint8 (H, W, 3) pixels of one frame, or None when the effect's render raised."""
        import numpy as np

        if not self.live.render(self.fbo, self.mesh, self.scene, self.size, time_s):
            return None
        w, h = self.size
        raw = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()

    def release(self) -> None:
        """Release the framebuffer."""
        self.fbo.release()
        self._rb.release()


