"""Bakes: per-mesh precomputations (ambient occlusion...) run once, cached on disk.

An effect declares ``bakes = [Bake("ao", method="bake_ao", params=("feeler",),
attribute="in_ao", version=1)]`` and writes ``bake_ao(self, job)`` as a *generator*: it does a
chunk of work, ``yield``s its progress in [0, 1], and finally ``return``s the result (an
ndarray, or a dict of ndarrays). ``frame.bake("ao")`` in ``render()`` gives the result:

* headless (``render``, ``watch``, tests): the bake runs to the end at once, with a progress
  bar and ETA on stderr when stderr is a terminal;
* in the window: ``None`` while it runs; each frame advances it by chunks for at most
  :attr:`Bakes.budget_s`, so the window stays responsive, and the GUI shows a progress bar
  with Cancel.

A result is keyed by a hash of the mesh (positions, normals, faces), the values of the listed
parameters, the effect's name and the bake's ``version``, and stored under
``$XDG_CACHE_HOME/shaderplay/bakes/`` (``~/.cache`` without it): the same key loads from disk
instead of running. A change of a listed parameter (or of the mesh) restarts the bake; any
other parameter change does not. A bake with ``attribute=`` is run by the host even when
``render()`` does not ask for it, and its per-vertex result is bound as that vertex attribute
in every program that declares it (ones until the result exists).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shaderplay.effect import Bake
from shaderplay.errors import EffectError
from shaderplay.lazynp import np

#: format of the cache files (bump when the file layout changes)
CACHE_FORMAT = 1


def cache_dir() -> Path:
    """Where baked results live: ``$XDG_CACHE_HOME/shaderplay/bakes`` (``~/.cache`` default)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shaderplay" / "bakes"


def mesh_hash(mesh: Any) -> str:
    """A hash of a mesh's positions, normals and faces (the mesh's own key, cached on it)."""
    from shaderplay.attributes import mesh_key

    return mesh_key(mesh)


def bake_key(effect: str, spec: Bake, mesh: Any, values: dict[str, Any]) -> str:
    """The cache key of one bake: mesh hash + listed parameter values + effect + version."""
    payload = {"format": CACHE_FORMAT, "effect": effect, "bake": spec.name,
               "version": spec.version, "mesh": mesh_hash(mesh),
               "params": {p: _jsonable(values[p]) for p in spec.params}}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:32]


def _jsonable(v: Any) -> Any:
    if isinstance(v, tuple | list):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def cache_path(effect: str, spec: Bake, key: str) -> Path:
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{effect}.{spec.name}")
    return cache_dir() / f"{safe}.{key}.npz"


def save_result(path: Path, result: Any) -> None:
    """Write a result atomically (temporary file + rename); an unwritable cache only warns."""
    arrays = ({f"d_{k}": np.asarray(v) for k, v in result.items()} if isinstance(result, dict)
              else {"result": np.asarray(result)})
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        with open(tmp, "wb") as f:
            np.savez(f, **arrays)
        os.replace(tmp, path)
    except OSError as e:
        from shaderplay import logs
        logs.get().warning("bake cache %s not written: %s", path,
                                                e.strerror or e)


def load_result(path: Path) -> Any:
    """A cached result, or None (missing or unreadable files are simply re-baked)."""
    try:
        with np.load(path) as z:
            if "result" in z.files:
                return np.array(z["result"])
            return {k[2:]: np.array(z[k]) for k in z.files}
    except (OSError, ValueError, KeyError, EOFError):
        return None


class BakeJob:
    """What a bake method gets: the mesh, the listed values, a scratch frame, cancellation."""

    def __init__(self, mesh: Any, values: dict[str, Any], frame: Any, key: str) -> None:
        self.mesh = mesh
        self.values = values
        #: a Frame drawing into a scratch output (the effect's programs and targets work)
        self.frame = frame
        self.key = key
        self.cancelled = False


@dataclass
class BakeState:
    """One bake of one effect on one mesh with one set of listed values."""

    spec: Bake
    key: str
    job: BakeJob | None = None
    gen: Any = None
    status: str = "running"  # running | done | cancelled | failed
    progress: float = 0.0
    result: Any = None
    error: BaseException | None = None
    from_cache: bool = False
    started: float = field(default_factory=time.perf_counter)
    elapsed: float = 0.0
    chunks: int = 0
    #: the last frame that advanced it (chunked mode advances once a frame)
    frame: Any = field(default=None, repr=False)

    @property
    def label(self) -> str:
        return self.spec.label or self.spec.name

    def eta(self) -> float | None:
        """Seconds left, extrapolated from the progress so far (None before any progress)."""
        if self.progress <= 0.0 or self.status != "running":
            return None
        return self.elapsed / self.progress * (1.0 - self.progress)


class ProgressBar:
    """``label [#####-----]  45%  ETA 3 s`` on a terminal's stderr, redrawn at most 10x/s."""

    def __init__(self, label: str, stream: Any = None, width: int = 30) -> None:
        self.label, self.stream, self.width = label, stream or sys.stderr, width
        self._last = 0.0
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())

    def update(self, st: BakeState, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last < 0.1:
            return
        self._last = now
        n = int(round(self.width * st.progress))
        eta = st.eta()
        tail = f"ETA {_seconds(eta)}" if eta is not None else "ETA --"
        self.stream.write(f"\r{self.label} [{'#' * n}{'-' * (self.width - n)}] "
                          f"{100 * st.progress:3.0f}%  {tail}   ")
        self.stream.flush()

    def done(self, st: BakeState) -> None:
        if self.enabled:
            n = self.width
            self.stream.write(f"\r{self.label} [{'#' * n}] 100%  {st.elapsed:.1f} s"
                              + " " * 8 + "\n")
            self.stream.flush()


def _seconds(s: float) -> str:
    return f"{s:.0f} s" if s < 90 else f"{s / 60:.1f} min"


class Bakes:
    """The bakes of one effect runtime: states by name, the scratch output, attribute binding."""

    #: seconds of bake work per frame in the window (chunked mode); at least one chunk a frame
    budget_s = 0.012
    SCRATCH_SIZE = (256, 256)

    def __init__(self, runtime: Any) -> None:
        self.runtime = runtime
        self.states: dict[str, BakeState] = {}
        self._scratch: Any = None

    # --- declarations ----------------------------------------------------------------------
    @property
    def specs(self) -> list[Bake]:
        return list(getattr(self.runtime.effect, "bakes", []) or [])

    def spec(self, name: str) -> Bake:
        for s in self.specs:
            if s.name == name:
                return s
        known = ", ".join(s.name for s in self.specs) or "(none)"
        raise EffectError(f"effect {self.runtime.effect.name!r} declares no bake {name!r}: "
                          f"its bakes are {known}")

    # --- running ---------------------------------------------------------------------------
    def get(self, frame: Any, name: str) -> Any:
        """The result of bake ``name`` for this frame's mesh and values, or None while running
        (chunked mode) or after Cancel. Starts, restarts, advances or loads it as needed."""
        spec = self.spec(name)
        mesh = frame.mesh.mesh
        missing = [p for p in spec.params if p not in frame.values]
        if missing:
            raise EffectError(f"bake {name!r} of effect {self.runtime.effect.name!r} lists "
                              f"parameter(s) {', '.join(missing)} the effect does not declare")
        key = bake_key(self.runtime.effect.name, spec, mesh, frame.values)
        st = self.states.get(name)
        if st is None or st.key != key:
            if st is not None:
                self._stop(st)
            st = self.states[name] = self._start(frame, spec, key)
        if st.status == "running":
            if getattr(self.runtime.renderer, "bake_mode", "block") == "block":
                self._run_blocking(st)
            elif st.frame is not frame:  # once a frame, however often the effect asks
                st.frame = frame
                self._advance(st, self.budget_s)
        if st.status == "failed":
            raise st.error
        if spec.attribute:
            self._bind(frame, st)
        return st.result if st.status == "done" else None

    def bind_attributes(self, frame: Any) -> None:
        """Run (or advance) every bake that feeds a vertex attribute and bind its result."""
        for spec in self.specs:
            if spec.attribute:
                self.get(frame, spec.name)

    def _start(self, frame: Any, spec: Bake, key: str) -> BakeState:
        path = cache_path(self.runtime.effect.name, spec, key)
        cached = load_result(path) if path.is_file() else None
        if cached is not None:
            return BakeState(spec, key, status="done", progress=1.0, result=cached,
                             from_cache=True)
        method = getattr(self.runtime.effect, spec.method, None)
        if method is None:
            raise EffectError(f"bake {spec.name!r} of effect {self.runtime.effect.name!r}: the "
                              f"effect has no method {spec.method!r}")
        job = BakeJob(frame.mesh.mesh, {p: frame.values[p] for p in spec.params},
                      self._job_frame(frame), key)
        gen = method(job)
        st = BakeState(spec, key, job=job)
        if not hasattr(gen, "send"):  # a plain function: its return value is the result
            self._finish(st, gen)
        else:
            st.gen = gen
        return st

    def _job_frame(self, frame: Any) -> Any:
        from shaderplay.effect import Target
        from shaderplay.targets import make_target

        if self._scratch is None:
            self._scratch = make_target(frame.ctx, Target("__bake__", components=4, dtype="f4"),
                                        self.SCRATCH_SIZE)
        # a Frame like the one drawing, onto the scratch output (type(frame): no import of the
        # renderer, which sits above this module)
        return type(frame)(frame.renderer, self.runtime, dict(frame.values), frame.mesh,
                           frame.scene, self.SCRATCH_SIZE, 0.0, self._scratch)

    def _step(self, st: BakeState) -> None:
        """One chunk of a running bake."""
        t0 = time.perf_counter()
        try:
            p = next(st.gen)
        except StopIteration as stop:
            st.elapsed += time.perf_counter() - t0
            self._finish(st, stop.value)
            return
        except Exception as e:  # the effect's bug: shown like a render error
            st.status, st.error, st.gen = "failed", e, None
            return
        st.elapsed += time.perf_counter() - t0
        st.chunks += 1
        try:
            st.progress = min(1.0, max(st.progress, float(p)))
        except (TypeError, ValueError):
            pass

    def _advance(self, st: BakeState, budget: float) -> None:
        t_end = time.perf_counter() + budget
        while st.status == "running":
            self._step(st)
            if time.perf_counter() >= t_end:
                break

    def _run_blocking(self, st: BakeState) -> None:
        bar = ProgressBar(f"baking {self.runtime.effect.name}/{st.label}")
        bar.update(st, force=True)
        while st.status == "running":
            self._step(st)
            bar.update(st)
        if st.status == "done":
            bar.done(st)
        elif bar.enabled:
            sys.stderr.write("\n")

    def _finish(self, st: BakeState, result: Any) -> None:
        if result is None:
            st.status = "failed"
            st.error = EffectError(f"bake {st.spec.name!r} of effect "
                                   f"{self.runtime.effect.name!r} returned no result")
            return
        if isinstance(result, dict):
            result = {k: np.asarray(v) for k, v in result.items()}
        else:
            result = np.asarray(result)
        st.status, st.result, st.progress, st.gen = "done", result, 1.0, None
        save_result(cache_path(self.runtime.effect.name, st.spec, st.key), result)

    # --- control (the GUI) -----------------------------------------------------------------
    def running(self) -> list[BakeState]:
        return [s for s in self.states.values() if s.status == "running"]

    def cancel(self, name: str | None = None) -> None:
        """Stop a running bake (all without a name); it stays cancelled until :meth:`restart`
        or until its mesh or listed parameters change."""
        for n, st in list(self.states.items()):
            if (name is None or n == name) and st.status == "running":
                self._stop(st)
                st.status = "cancelled"

    def restart(self, name: str) -> None:
        """Forget a cancelled/failed bake so the next frame starts it again."""
        st = self.states.pop(name, None)
        if st is not None:
            self._stop(st)

    def _stop(self, st: BakeState) -> None:
        if st.job is not None:
            st.job.cancelled = True
        if st.gen is not None:
            try:
                st.gen.close()  # GeneratorExit inside the method: its finally blocks run
            except Exception:  # pragma: no cover - an effect's cleanup failing
                pass
            st.gen = None

    # --- attributes ------------------------------------------------------------------------
    def _bind(self, frame: Any, st: BakeState) -> None:
        store = frame._attrs  # the runtime's vertex data for this mesh
        n = store.mesh.vertex_count
        name = st.spec.attribute
        data = st.result if st.status == "done" else None
        if isinstance(data, dict):
            data = data.get(name, next(iter(data.values()), None))
        if data is not None and len(data) != n:
            raise EffectError(f"bake {st.spec.name!r}: a result of {len(data)} rows cannot be "
                              f"attribute {name!r} of a mesh with {n} vertices")
        source = data if data is not None else "placeholder"
        if name in store.arrays and store.sources.get(name) is source:
            return
        if data is None:
            data = np.ones(n, np.float32)
        store.set(name, np.asarray(data, np.float32), source=source)

    def release(self) -> None:
        for st in self.states.values():
            self._stop(st)
        self.states.clear()
        if self._scratch is not None:
            self._scratch.release()
            self._scratch = None
