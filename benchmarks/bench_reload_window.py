"""Hot reload in the window, as the user meets it: the frames while a saved shader compiles.

    python benchmarks/bench_reload_window.py [--edits 4] [--effects brick,noise] [--think 1.5]

The real app (ShaderplayApp on the headless window backend, 1280x800, the default layout) with
file watching on, driven by a 60 Hz frame loop like ``shaderplay run``'s. For each built-in
effect (a copy of its folder, as ``bench-NAME``), its own shader of a program the default frame
draws is saved ``--edits`` times, each a new constant (a cold compile), with ``--think`` seconds
of frames between saves (a user typing). Two modes in the same run, interleaved per effect:

* **helper**: ``shaderplay run``'s default: the saved version compiles in a helper process
  first (shaderplay.prewarm) while the last good version keeps drawing;
* **sync**: ``shaderplay run --sync-reload``: the window's thread compiles (it freezes).

``--render-scale auto`` (or 1/2 ...) runs both modes with the window's render scale (default 1:
every pixel).

``--visit NAME=VALUE`` (e.g. ``noise_type=value``): before the edits, the effects that have that
parameter draw a few frames with it (another program variant, built then) and go back to their
default: every save then leaves that variant stale, and the frames are measured until the window
has rebuilt it too; then **switch** = the longest of 3 frames after picking that value again
(its first draw since the save). A third mode runs then, **helper, stale cold**: the helper as
before this change, the stale variant compiled on the window's thread the frame after the new
one shows.

Per edit: **latency** = file replaced -> the end of the first frame showing the new program;
**longest** = the longest frame from the save to 3 frames after the new program shows (what a
user sees as a freeze); **idle** = the median frame while nothing changes (a still effect is
presented again, an animated one drawn every frame). Medians over edits, wall-clock ms.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-mesa-")
os.environ.setdefault("XDG_CONFIG_HOME", tempfile.mkdtemp(prefix="shaderplay-bench-config-"))

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_reload as br  # noqa: E402  (pick_file, edited, save_atomic)


def run_effect(name: str, src: Path, base: Path, helper: bool, edits: int, think: float,
               render_scale: int | str = 1, visit: tuple[str, str] | None = None,
               stale_cold: bool = False) -> dict:
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    fx = base / ("helper" if helper else "sync")
    fname = f"bench-{name}"
    shutil.rmtree(fx / fname, ignore_errors=True)
    shutil.copytree(src, fx / fname)
    wnd = Window(size=(1280, 800), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect=fname, effects_dirs=[fx], watch=True, backend="headless", reload_helper=helper,
        render_scale=render_scale))
    t_start = time.perf_counter()
    last = [time.perf_counter()]

    def frame() -> float:  # paced as shaderplay.window.run_loop paces the frames
        t0 = app.pace(last[0])
        last[0] = t0
        wnd.use()
        wnd.render(t0 - t_start, 1 / 60)
        wnd.swap_buffers()
        return (time.perf_counter() - t0) * 1e3

    for _ in range(10):
        frame()
    if stale_cold:  # the tree before: a stale variant built on this thread right away
        live = app.live
        live._build_stale = lambda: live.runtime.build_pending(limit=1)
    visited = None
    if visit is not None and visit[0] in app.live.runtime.schema:
        visited = app.live.runtime.schema.parse_assignments([f"{visit[0]}={visit[1]}"])
        default = {visit[0]: app.state.values[visit[0]]}

        def switch(values: dict) -> float:
            app.state.values.update(values)
            return max(frame() for _ in range(3))

        switch(visited)
        switch(default)
    pname, path = br.pick_file(app.live.runtime, fx / fname)
    good = path.read_text()
    lat, longest, idle, switches = [], [], [], []
    try:
        for i in range(edits + 1):
            t_end = time.perf_counter() + think
            while time.perf_counter() < t_end:
                idle.append(frame())
            before = app.live.last_event
            t_save = br.save_atomic(path, br.edited(good, path.suffix, next(br._K)))
            worst, deadline = 0.0, time.perf_counter() + 30
            while app.live.last_event is before and time.perf_counter() < deadline:
                worst = max(worst, frame())
            t_shown = time.perf_counter()
            ev = app.live.last_event
            if ev is before or not ev.ok:
                raise RuntimeError(f"{name}: no reload ({ev and [str(e) for e in ev.errors]})")
            for _ in range(3):
                worst = max(worst, frame())
            deadline = time.perf_counter() + 20
            while app.live.runtime.stale() and time.perf_counter() < deadline:
                worst = max(worst, frame())  # a visited variant: until it is rebuilt too
            if visited is not None:  # then the user picks the visited variant, and back
                sw = switch(visited)
                switch(default)
                if i:
                    switches.append(sw)
            if i:  # the first edit pays one-time costs (the first helper's start)
                lat.append((t_shown - t_save) * 1e3)
                longest.append(worst)
        # one frame of the effect itself (drawn every frame for a moment): the floor of the frame
        # that shows the new program, whatever compiles it
        cls = type(app.live.effect)
        cls.redraw_every_frame = True
        draw = statistics.median(frame() for _ in range(8))
        cls.redraw_every_frame = False
    finally:
        path.write_text(good)
        app.shutdown()
        wnd.destroy()
    return {"lat": lat, "longest": longest, "idle": statistics.median(idle), "draw": draw,
            "switch": statistics.median(switches) if switches else None}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--edits", type=int, default=4)
    ap.add_argument("--think", type=float, default=1.5)
    ap.add_argument("--effects", default="", help="comma-separated (default: every built-in)")
    ap.add_argument("--render-scale", default="1", help="the window's render scale (default 1)")
    ap.add_argument("--visit", default=None, metavar="NAME=VALUE",
                    help="draw another variant first (see above); adds the 'stale cold' mode")
    a = ap.parse_args()
    visit = tuple(a.visit.split("=", 1)) if a.visit else None
    from shaderplay.render_scale import parse_render_scale

    scale = parse_render_scale(a.render_scale)
    from shaderplay.headless import get_context
    from shaderplay.registry import discover

    reg = discover(entry_points=False)
    names = [n for n in reg.names() if reg.entry(n).origin == "built-in"] if not a.effects \
        else a.effects.split(",")
    base = Path(tempfile.mkdtemp(prefix="shaderplay-bench-window-"))
    print(f"renderer: {get_context().info['GL_RENDERER']}; {os.cpu_count()} CPUs; load "
          f"{os.getloadavg()[0]:.1f}; window 1280x800, default layout, render scale "
          f"{a.render_scale}; {a.edits} cold edits per "
          f"effect and mode, {a.think:.1f} s between saves; medians in ms\n")
    head = (f"{'effect':<13} {'anim':>4} {'draw':>5}   {'helper: latency':>15} {'longest':>8} "
            f"{'-draw':>6} {'idle':>5}   {'sync: latency':>13} {'longest':>8} {'-draw':>6}")
    print(head)
    print("-" * len(head))
    rows = []
    for name in names:
        folder = reg.entry(name).folder
        try:
            h = run_effect(name, folder, base, True, a.edits, a.think, scale, visit)
            s = run_effect(name, folder, base, False, a.edits, a.think, scale, visit)
            c = run_effect(name, folder, base, True, a.edits, a.think, scale, visit,
                           stale_cold=True) if visit else None
        except Exception as e:  # one effect's problem must not hide the others' rows
            print(f"{name:<13} failed: {e}")
            continue
        anim = "yes" if reg.load(name).animated else ""
        med = statistics.median
        d = h["draw"]
        print(f"{name:<13} {anim:>4} {d:5.0f}   {med(h['lat']):15.0f} {med(h['longest']):8.0f} "
              f"{med(h['longest']) - d:6.0f} {h['idle']:5.1f}   {med(s['lat']):13.0f} "
              f"{med(s['longest']):8.0f} {med(s['longest']) - d:6.0f}"
              + (f"   switch to the visited variant: {h['switch']:.0f} (helper) "
                 f"{s['switch']:.0f} (sync); stale cold: latency {med(c['lat']):.0f} longest "
                 f"{med(c['longest']):.0f} switch {c['switch']:.0f}"
                 if c and h["switch"] is not None else ""), flush=True)
        rows.append((h, s))
    if rows:
        med = statistics.median
        hl = [med(h["longest"]) for h, _ in rows]
        sl = [med(s["longest"]) for _, s in rows]
        hx = [med(h["longest"]) - h["draw"] for h, _ in rows]
        sx = [med(s["longest"]) - h["draw"] for h, s in rows]
        print(f"\nover effects: longest frame while reloading, median {med(hl):.0f} with the "
              f"helper ({sum(x <= 50 for x in hl)} of {len(hl)} effects at <= 50 ms) vs "
              f"{med(sl):.0f} on the window's thread; beyond one frame of the effect itself "
              f"(-draw) {med(hx):.0f} vs {med(sx):.0f}; latency median "
              f"{med(med(h['lat']) for h, _ in rows):.0f} vs {med(med(s['lat']) for _, s in rows):.0f}")
        print("draw: one frame of the effect at this size (the floor of the frame that shows the "
              "new program); idle: a frame while nothing changes (a still effect is presented "
              "again); -draw: longest - draw, the freeze the reload adds")
    shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
