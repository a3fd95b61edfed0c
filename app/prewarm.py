"""Reload without freezing the window: a helper process compiles the edited effect first.

moderngl holds the GIL while the driver compiles and JIT-compiles a program (on llvmpipe a heavy
effect's first draw takes 0.1-2 s), so compiling on the window's GL thread, or on a second context
in a thread, freezes the window for that long. Instead, when a shader or effect.py changes, the
window keeps drawing the last good program and hands the new sources to a helper *process*: it
loads the effect from the same folder, renders one small frame with the same values, mesh and
MSAA (so the same shader variants get compiled), and exits. Its compiles land in the driver's
shader disk cache (Mesa's, keyed by the sources and the state; NVIDIA's and others work the same
way), so the window's own build and first draw of the new program, done after the helper has
exited, are cache hits: measured on llvmpipe, 280 ms of compile and first draw become 6 ms.

Best effort by design: the helper's result is never used, only its side effect on the cache. If
it fails, crashes or takes longer than ``timeout`` seconds, the window reloads as before (and
shows the compile error, if that is what the helper met). With the disk cache disabled
(``MESA_SHADER_CACHE_DISABLE``) the helper could not help, so it is not used.

The process protocol: the helper starts (imports, GL context) ahead of time as a *spare*; the
job is one JSON line on its stdin; the helper exits when done (exiting flushes Mesa's cache-write
queue, so exit is the signal). ``python -m shaderplay.prewarm`` is the helper.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from shaderplay.meshes import get_mesh

#: a helper that takes longer than this is given up on (the window then compiles itself)
DEFAULT_TIMEOUT_S = 20.0
#: the helper renders this small a frame: shader variants do not depend on the size
WARM_SIZE = (64, 64)
#: what a spare helper is started with (a job with other values gets a fresh spare)
SPAWN_KEYS = ("mesh", "msaa", "effects_dirs")


def cache_disabled() -> bool:
    """Mesa's shader disk cache is switched off in this environment (nothing to pre-warm)."""
    return any(os.environ.get(var, "").strip().lower() in ("1", "true", "yes", "on")
               for var in ("MESA_SHADER_CACHE_DISABLE", "MESA_GLSL_CACHE_DISABLE"))


class Job:
    """One helper process compiling one version of an effect's files."""

    def __init__(self, proc: subprocess.Popen, started: float, timeout: float) -> None:
        self.proc, self.started, self.timeout = proc, started, timeout
        self.outcome: str | None = None  # "warmed", "failed", "timeout", "cancelled"

    def done(self) -> bool:
        """The helper has exited (or was given up on): the window may build now."""
        if self.outcome is not None:
            return True
        rc = self.proc.poll()
        if rc is not None:
            self.outcome = "warmed" if rc == 0 else "failed"
            return True
        if time.perf_counter() - self.started > self.timeout:
            _stop(self.proc)
            self.outcome = "timeout"
            return True
        return False

    def cancel(self) -> None:
        """Newer files came in: this version is stale."""
        if self.outcome is None:
            _stop(self.proc)
            self.outcome = "cancelled"

    @property
    def elapsed_ms(self) -> float:
        return (time.perf_counter() - self.started) * 1e3


def _lower_priority() -> None:
    try:
        os.nice(10)
    except (OSError, AttributeError):  # AttributeError: no os.nice (Windows)
        pass


def _stop(proc: subprocess.Popen) -> None:
    """Kill a helper (a stale job, a spare made for another mesh) and reap it."""
    try:
        proc.kill()
        proc.wait(timeout=5)
    except (OSError, subprocess.TimeoutExpired):
        pass
    _close_pipes(proc)


def _close_pipes(proc: subprocess.Popen) -> None:
    for f in (proc.stdin, proc.stdout):
        try:
            if f is not None:
                f.close()
        except OSError:
            pass


class Prewarmer:
    """Keeps one spare helper process ready and hands it jobs (see the module docstring)."""

    def __init__(self, timeout: float = DEFAULT_TIMEOUT_S) -> None:
        self.timeout = timeout
        self._spare: subprocess.Popen | None = None
        self._spare_context: dict[str, Any] = {}
        self.jobs_started = 0
        self.broken = ""  # why no helper can be started here (then reloads are synchronous)

    @staticmethod
    def available() -> bool:
        """A helper can help here: the disk cache is on and ``sys.executable -m`` runs Python
        (not a frozen app, which would start itself again)."""
        return not cache_disabled() and not getattr(sys, "frozen", False)

    def _spawn(self, context: dict[str, Any]) -> subprocess.Popen | None:
        if self.broken:
            return None
        args = [sys.executable, "-m", "shaderplay.prewarm"]
        if context.get("mesh"):
            args += ["--mesh", str(context["mesh"])]
        args += ["--msaa", str(int(context.get("msaa", 4)))]
        for d in context.get("effects_dirs") or ():
            args += ["--effects-dir", str(d)]
        # the helper draws 64x64 pixels: no rasteriser threads of its own (llvmpipe); once it
        # is ready it lowers its own priority (see main), so the job yields to the window
        env = dict(os.environ)
        env.setdefault("LP_NUM_THREADS", "0")
        try:
            return subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                                    stderr=subprocess.DEVNULL, env=env, close_fds=True)
        except OSError as e:
            self.broken = f"the reload helper could not start: {e}"
            return None

    def ensure_spare(self, context: dict[str, Any] | None = None) -> None:
        """Start the spare helper now: while idle it imports, makes its GL context, loads the
        window's mesh and draws one frame of a built-in effect (the process-wide first-frame
        costs), so a job pays only for the edited effect. ``context``: mesh and msaa."""
        context = {k: v for k, v in (context or {}).items() if k in SPAWN_KEYS}
        if self._spare is not None and self._spare.poll() is not None:
            _close_pipes(self._spare)
            self._spare = None  # it died while idle
        if self._spare is not None and self._spare_context != context:
            self._discard_spare()  # made for another mesh or MSAA
        if self._spare is None:
            self._spare = self._spawn(context)
            self._spare_context = dict(context)

    def submit(self, job: dict[str, Any]) -> Job | None:
        """Hand ``job`` to the spare helper; None when no helper can run (build synchronously)."""
        if self._spare is None:
            self.ensure_spare(job)
        proc, self._spare = self._spare, None
        if proc is None:
            return None
        try:
            proc.stdin.write((json.dumps(job) + "\n").encode())
            proc.stdin.close()
        except (OSError, ValueError):  # it died after ensure_spare looked
            _close_pipes(proc)
            return None
        self.jobs_started += 1
        return Job(proc, time.perf_counter(), self.timeout)

    def _discard_spare(self) -> None:
        if self._spare is not None:
            _stop(self._spare)
            self._spare = None

    def close(self) -> None:
        self._discard_spare()


# --- the helper process ----------------------------------------------------------------------
class _Helper:
    """The helper process's side: one renderer, the window's mesh, a warm-up frame."""

    def __init__(self, mesh: str | None, msaa: int,
                 effects_dirs: list[str] | None = None) -> None:
        from shaderplay.headless import get_renderer
        from shaderplay.registry import discover

        self.renderer = get_renderer()
        # where composed effects (Frame.draw_effect: silhouette over brick) come from
        self.renderer.registry = discover([Path(d) for d in effects_dirs or ()])
        self.renderer.msaa = msaa
        self.renderer.bake_mode = "chunked"  # one small step of a bake at most
        self.mesh_spec = mesh
        self.mesh = get_mesh(mesh) if mesh else None
        ctx = self.renderer.ctx
        self.fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(WARM_SIZE, 4)])

    def _mesh_for(self, spec: str | None, effect: Any) -> Any:
        """The window's mesh (loaded while a spare), another one the job names, or the effect's
        default when neither loads."""
        if spec is None or spec == self.mesh_spec:
            if self.mesh is not None:
                return self.mesh
        else:
            try:
                return get_mesh(spec)
            except Exception:  # noqa: BLE001 - a mesh the window could load and we cannot
                pass
        return get_mesh(effect.default_mesh)

    def warm_up(self) -> None:
        """One frame of the built-in brick (targets, present and resolve passes, first-draw
        costs), ahead of the job."""
        from shaderplay.paths import EFFECTS_DIR

        self.render("brick", Path(EFFECTS_DIR) / "brick", None, {}, 0.0)

    def render(self, name: str, folder: Path, class_name: str | None, values: dict[str, Any],
               time_s: float, mesh: str | None = None) -> None:
        from shaderplay.registry import load_effect_class
        from shaderplay.renderer import EffectRuntime
        from shaderplay.scene import Camera, Scene

        cls = load_effect_class(name, folder, class_name)
        rt = EffectRuntime(self.renderer, cls(), folder)
        try:
            rt.build()
            rt.effect.on_load()
            vals = rt.schema.defaults()
            for k, v in values.items():
                if k in rt.schema:
                    try:
                        vals.update(rt.schema.validate({k: v}))
                    except Exception:  # a value the new schema refuses: its default
                        pass
            m = self._mesh_for(mesh, rt.effect)
            scene = Scene(camera=Camera.of(rt.effect, m))
            self.renderer.render(rt, vals, m, scene, WARM_SIZE, time_s, self.fbo)
            rt.build_pending()  # the variants the window builds in the frames after
            self.renderer.ctx.finish()
        finally:
            rt.release()

    def job(self, job: dict[str, Any]) -> None:
        """Render the job's values once (or each of its ``passes``: the values that drew each
        stale variant of the window) per sample count of ``msaa_passes``."""
        name, folder, cls = job["name"], Path(job["folder"]), job.get("class_name")
        time_s, mesh = float(job.get("time", 0.0)), job.get("mesh")
        passes = job.get("passes") or [job.get("values") or {}]
        # the samples per pixel the window will draw with (render scale auto: a coarse frame
        # has none): each its own shader variants on llvmpipe; default, the helper's own
        msaa = self.renderer.msaa
        try:
            for samples in job.get("msaa_passes") or (msaa,):
                self.renderer.msaa = int(samples)
                for values in passes:
                    self.render(name, folder, cls, values, time_s, mesh)
        finally:
            self.renderer.msaa = msaa


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m shaderplay.prewarm",
                                 description="shaderplay's reload helper (started by the window)")
    ap.add_argument("--mesh", default=None)
    ap.add_argument("--msaa", type=int, default=4)
    ap.add_argument("--effects-dir", action="append", default=[])
    a = ap.parse_args(argv)
    # everything that does not depend on the edit first, while a spare waits for its job
    try:
        helper = _Helper(a.mesh, a.msaa, a.effects_dir)
    except BaseException:  # noqa: BLE001 - no GL here, a bad mesh: the window builds itself
        return 1
    try:
        helper.warm_up()
    except BaseException:  # noqa: BLE001
        pass
    # ready: from now on the window's frames come first (its GUI, its apply frame); getting
    # ready ran at normal priority so that a spare is ready when the next save comes
    _lower_priority()
    line = sys.stdin.readline()
    if not line.strip():
        return 0  # closed without a job
    try:
        helper.job(json.loads(line))
    except BaseException:  # noqa: BLE001 - the window reports the user's error itself
        return 1
    return 0


def _exit_now(rc: int) -> None:
    """Exit without Python's teardown (tens of ms of module cleanup the window waits for),
    after the GL context is gone: destroying it makes Mesa finish its queued shader-cache
    writes, which are the whole point of the job."""
    try:
        from shaderplay.headless import get_context

        get_context().release()
    except BaseException:  # noqa: BLE001 - then the normal exit below flushes the cache
        sys.exit(rc)
    sys.stdout.flush()
    os._exit(rc)


if __name__ == "__main__":
    _exit_now(main())
