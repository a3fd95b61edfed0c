"""``shaderplay watch``: re-render a PNG (atomically replaced) every time an effect's files change.

stdout gets exactly one line per reload — ``reloaded brick in 23 ms`` or
``error: effects/brick/brick.frag:42: <message>`` — so a test loop can follow it; the offending
source line and Python tracebacks go to stderr. A failed reload keeps the last good image.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from pathlib import Path
from typing import Any

from shaderplay.errors import UserError, interrupt_count

#: set (to anything) to get RSS and live GL object counts on stderr when watch ends
STATS_ENV = "SHADERPLAY_WATCH_STATS"


def _say(text: str, err: bool = False) -> None:
    stream = sys.stderr if err else sys.stdout
    print(text, file=stream, flush=True)


def run_watch(args: Any) -> int:
    """Watch ``args.effect`` and rewrite ``args.out`` after every change; 0 on Ctrl+C."""
    pressed = interrupt_count()  # Ctrl+C presses so far (see the loop)
    from shaderplay.headless import get_renderer
    from shaderplay.meshes import get_mesh
    from shaderplay.options import output_path, parse_msaa, parse_size, resolve_values
    from shaderplay.presets import find_preset, read_preset
    from shaderplay.registry import discover
    from shaderplay.reload import LiveEffect
    from shaderplay.scene import Camera, Scene

    size = parse_size(args.size)
    from shaderplay.headless import usable_msaa

    msaa = usable_msaa(parse_msaa(getattr(args, "msaa", 4)))  # recorded as drawn
    reg = discover(args.effects_dir)
    for prob in reg.problems:
        _say(f"warning: {prob}", err=True)
    for note in reg.notes:
        _say(f"note: {note}", err=True)
    values = resolve_values(reg, args.effect, args.param, args.preset)
    entry = reg.entry(args.effect)
    out = output_path(args.out, args.effect)
    preset_path = find_preset(args.effect, entry.folder, args.preset) if args.preset else None

    renderer = get_renderer()
    renderer.msaa = msaa
    live = LiveEffect(renderer, args.effect, entry.folder, values, entry.class_name,
                      poll=args.poll, cls=reg.load(args.effect))
    live.log_render_errors = False  # _report says them (stdout), with the details on stderr
    if preset_path is not None:  # a user preset or one given by path lies outside the folder
        preset_path = preset_path.resolve()
        live.extra_files.append(preset_path)
        live.watcher.set_paths(live.watch_files())
    if args.mesh and not live.effect.draws_mesh:
        _say(f"warning: effect '{args.effect}' draws no mesh: --mesh {args.mesh} is ignored.",
             err=True)
        args.mesh = None
    mesh = get_mesh(args.mesh or live.effect.default_mesh)
    scene = Scene(camera=Camera.parse(args.camera) if args.camera else Camera.of(live.effect, mesh))
    writer = _Writer(live, mesh, scene, size, args, out)
    stop = _install_sigterm()
    reloads = 0
    try:
        if writer.write():
            _say(f"wrote {out} ({size[0]}x{size[1]}); watching {len(live.watcher.paths)} files "
                 f"of {args.effect} ({live.watcher.mode})")
        else:
            _report(args.effect, live.errors, prefix="error: ")
            _say(f"watching {len(live.watcher.paths)} files of {args.effect} "
                 f"({live.watcher.mode}); {out} is written once the effect builds")
        while not stop:
            if interrupt_count() != pressed:  # a Ctrl+C that a library's `except BaseException`
                break                         # swallowed (an import in progress): still the end
            ev = live.wait(timeout=0.5)
            if ev is None:
                continue
            preset_error = None
            if preset_path is not None and preset_path in ev.changed:
                try:  # the preset's values, then --param on top, as at the start
                    fresh = {**live.schema.defaults(),
                             **read_preset(preset_path, args.effect, live.schema,
                                           live.folder),
                             **live.schema.parse_assignments(args.param)}
                    live.values.update(fresh)
                except UserError as e:
                    preset_error = e
            reloads += 1
            if preset_error is not None:  # the last good image stays; the next save renders
                _say(f"error: {preset_error}")
                if args.max_reloads and reloads >= args.max_reloads:
                    break
                continue
            # live.errors after the write: a new effect.py whose render() raises was swapped
            # back out (the old one drew the image), which is an error, not a reload
            ok = not ev.errors and writer.write() and not live.errors
            if ok:
                started = ev.detected_at or writer.t_start
                ms = (time.perf_counter() - started) * 1e3
                _say(f"reloaded {args.effect} in {ms:.0f} ms")
                # what the reload changed (a parameter added, removed, a value carried over);
                # warnings about uniforms were logged already, once each (not said twice)
                for note in live.notes:
                    _say(f"  note: {note}", err=True)
            else:
                _report(args.effect, live.errors, prefix="error: ")
            if args.max_reloads and reloads >= args.max_reloads:
                break
    except KeyboardInterrupt:
        pass
    finally:
        if os.environ.get(STATS_ENV):  # the soak test's end-of-run report (stderr)
            from shaderplay.reload import live_gl_objects, rss_bytes

            _say(f"stats: rss_mb={rss_bytes() / 2**20:.1f} reloads={reloads} "
                 f"gl={json.dumps(live_gl_objects(), sort_keys=True)}", err=True)
        writer.release()
        live.close()
    return 0


def _report(effect: str, errors: list[Any], prefix: str) -> None:
    """One stdout line (the first error, located); source lines and tracebacks on stderr."""
    if not errors:
        _say(f"{prefix}{effect}: the effect did not render")
        return
    more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
    _say(f"{prefix}{errors[0].headline()}{more}")
    for i, e in enumerate(errors):
        text = str(e)
        detail = text.split("\n", 1)[1] if i == 0 and "\n" in text else (text if i else "")
        if detail:
            _say(detail, err=True)


class _Writer:
    """Renders the live effect and replaces the PNG atomically (with render metadata)."""

    def __init__(self, live: Any, mesh: Any, scene: Any, size: tuple[int, int], args: Any,
                 out: Path) -> None:
        from shaderplay.reload import Snapshot

        self.live, self.args, self.out = live, args, out
        self.snap = Snapshot(live, mesh, scene, size)
        self.t_start = time.perf_counter()

    def write(self) -> bool:
        """Render and save; False when the effect could not render (PNG left as it was)."""
        from shaderplay.headless import save_png

        self.t_start = time.perf_counter()
        a = self.snap.render(self.args.time)
        if a is None:
            return False
        from shaderplay.pngmeta import render_metadata

        meta = render_metadata(self.args.effect, self.args.preset,
                               self.args.mesh or self.live.effect.default_mesh, self.args.time,
                               self.live.schema, self.live.values, self.snap.size,
                               self.snap.scene, self.live.renderer.msaa)
        save_png(a, self.out, meta)
        return True

    def release(self) -> None:
        self.snap.release()


def _install_sigterm() -> list[bool]:
    """SIGTERM ends the loop like Ctrl+C (the returned list becomes truthy)."""
    flag: list[bool] = []

    def handler(signum: int, frame: Any) -> None:
        flag.append(True)
        raise KeyboardInterrupt

    try:
        signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread (tests calling run_watch from a thread)
        pass
    return flag
