"""What the window's Sweep panel costs a frame: the app (brick, 1280x800, every panel of the
default layout) with the panel closed, open while its thumbnails render (8 ms budget a
frame) and open with every thumbnail done, in one run.

    python benchmarks/bench_sweep_panel.py [--frames 60] [--thumb 96] [--grid 5x2]

Runs in a headless EGL window (no display needed); each frame ends with ctx.finish(), so the
times are wall time including llvmpipe's rasterisation.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MESA_SHADER_CACHE_DIR", tempfile.mkdtemp(prefix="bench-panel-"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--thumb", type=int, default=96)
    ap.add_argument("--grid", default="5x2", help="steps of specular x (2: lighting lit/unlit)")
    args = ap.parse_args()
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    wnd = Window(size=(1280, 800), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brick", watch=False, fixed_dt=1 / 60, backend="headless"))
    app.state.clock.playing = False
    t = [0.0]

    def frame() -> float:
        t0 = time.perf_counter()
        t[0] += 1 / 60
        wnd.use()
        wnd.render(t[0], 1 / 60)
        wnd.ctx.finish()
        wnd.swap_buffers()
        return (time.perf_counter() - t0) * 1e3

    for _ in range(10):
        frame()
    sw = app.panels.sweep
    cols, rows = (int(x) for x in args.grid.split("x"))
    results: dict[str, list[float]] = {"panel closed": [], "open, thumbnails rendering": [],
                                       "open, all thumbnails done": []}
    per_frame: list[int] = []
    for _ in range(3):  # interleaved rounds, so load changes hit every case alike
        sw.open = False
        results["panel closed"] += [frame() for _ in range(args.frames)]
        sw.open, sw.thumb = True, args.thumb
        sw.set_axes("specular", "lighting" if rows == 2 else "(none)", lo=0.0, hi=1.0,
                    n=cols)  # a new pass: every thumbnail renders again
        frame()  # the pass starts (first thumbnail)
        while sw.grid is not None and len(sw.done) < len(sw.grid):
            before = len(sw.done)
            results["open, thumbnails rendering"].append(frame())
            per_frame.append(len(sw.done) - before)
        results["open, all thumbnails done"] += [frame() for _ in range(args.frames)]
    print(f"brick, 1280x800 window, {cols}x{rows} thumbnails of {args.thumb}px, "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'case':<30} {'frames':>7} {'median ms':>10} {'p95 ms':>8}")
    for name, ts in results.items():
        ts = sorted(ts)
        p95 = ts[min(len(ts) - 1, int(0.95 * len(ts)))]
        print(f"{name:<30} {len(ts):7d} {statistics.median(ts):10.1f} {p95:8.1f}")
    print(f"thumbnails per frame while rendering: median {statistics.median(per_frame):g}, "
          f"max {max(per_frame)}")
    sw.release()
    app.shutdown()


if __name__ == "__main__":
    main()
