"""Interactive app speed: time to the first presented frame, and the app's per-frame overhead.

    python benchmarks/bench_app.py [--runs 5] [--frames 200]

1. *Startup*: ``shaderplay run brick`` in a real glfw window under a private Xvfb; the app writes
   the wall-clock time of its first ``swap_buffers`` when ``SHADERPLAY_FIRST_FRAME`` is set;
   the time from spawning the process to that line is reported (median of ``--runs``), each
   run with a fresh, empty Mesa shader cache.
2. *Overhead*: the app in a headless window at 1280x800 with every panel and section open.
   "Overhead" is the Python + GUI time of a frame on top of the effect's draw calls: the whole
   ``on_render`` minus the CPU time of the effect's ``Renderer.render`` (and minus the
   ``ctx.finish()`` waits). It is measured with accurate timing on, so the GL is idle when the
   GUI starts and the GUI's time is not a stall on the effect's rasterisation. The GUI's own
   draw-call submission is listed apart: on llvmpipe, vertex processing and binning run
   synchronously inside each draw call, so it is software-GPU work that a hardware GPU does not
   charge to the CPU.

Prints a Markdown table.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _start_xvfb() -> tuple[subprocess.Popen, str]:
    for n in range(300, 400):
        if not Path(f"/tmp/.X{n}-lock").exists() and not Path(f"/tmp/.X11-unix/X{n}").exists():
            break
    proc = subprocess.Popen(["Xvfb", f":{n}", "-screen", "0", "1400x900x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(200):
        if Path(f"/tmp/.X11-unix/X{n}").exists():
            break
        time.sleep(0.05)
    return proc, f":{n}"


def bench_startup(runs: int) -> list[float]:
    """Seconds from spawning `shaderplay run brick` to its first presented frame (Xvfb)."""
    if shutil.which("Xvfb") is None:
        return []
    xvfb, display = _start_xvfb()
    out: list[float] = []
    try:
        for _ in range(runs):
            with tempfile.TemporaryDirectory() as d:
                stamp = Path(d) / "first-frame"
                env = {**os.environ, "DISPLAY": display, "SHADERPLAY_FIRST_FRAME": str(stamp),
                       "XDG_CONFIG_HOME": d, "MESA_SHADER_CACHE_DIR": d}  # cold cache
                env.pop("WAYLAND_DISPLAY", None)
                t0 = time.time()
                proc = subprocess.Popen([sys.executable, "-m", "app.cli", "run", "brick"],
                                        cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.PIPE)
                deadline = t0 + 60
                while time.time() < deadline and proc.poll() is None:
                    if stamp.is_file() and stamp.read_text().strip():
                        break
                    time.sleep(0.005)
                text = stamp.read_text() if stamp.is_file() else ""
                proc.terminate()
                try:
                    proc.wait(10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                if text:
                    out.append(float(text.split()[-1]) - t0)
    finally:
        xvfb.terminate()
        xvfb.wait(5)
    return out


def bench_overhead(frames: int, size: tuple[int, int] = (1280, 800)) -> dict[str, float]:
    """Median per-frame timings (ms) with every panel open, headless window."""
    from moderngl_window.context.headless import Window

    from app.window import AppOptions, ShaderplayApp

    wnd = Window(size=size, backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brick", watch=False, fixed_dt=1 / 60, backend="headless"))
    renderer = app.gui.renderer
    sub: list[float] = []
    vao = renderer._vao

    class TimedVao:
        def __getattr__(self, k):
            return getattr(vao, k)

        def render(self, *a, **k):
            t = time.perf_counter()
            vao.render(*a, **k)
            sub.append(time.perf_counter() - t)

    renderer._vao = TimedVao()
    app.panels.show_left = app.panels.show_right = app.panels.show_hud = True
    app.panels.show_help = True
    app.state.accurate_timing = True

    def run(n: int) -> None:
        for i in range(n):
            app.panels.force_open = True
            wnd.use()
            wnd.render(i / 60, 1 / 60)
            wnd.swap_buffers()

    run(30)
    sub.clear()
    per_frame: list[float] = []
    for _ in range(frames):
        n0 = len(sub)
        run(1)
        per_frame.append(sum(sub[n0:]) * 1e3)
    s = app.stats
    k = min(frames, s.n)
    res = {key: s.median(key, k) for key in s.KEYS}
    res["gui_draw_calls"] = statistics.median(per_frame)
    res["overhead_python"] = res["overhead"] - res["gui_draw_calls"]
    app.shutdown()
    wnd.destroy()
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--frames", type=int, default=200)
    args = ap.parse_args()
    starts = bench_startup(args.runs)
    ov = bench_overhead(args.frames)
    print(f"\nmachine: {os.cpu_count()} CPUs, {sys.platform}, Python {sys.version.split()[0]}\n")
    print("| measurement | value | target |")
    print("|---|---|---|")
    if starts:
        print(f"| `shaderplay run brick` start -> first presented frame (Xvfb, glfw), median of "
              f"{len(starts)} | {statistics.median(starts):.2f} s (min {min(starts):.2f}, "
              f"max {max(starts):.2f}) | < 1.5 s |")
    else:
        print("| start -> first frame | (Xvfb not installed) | < 1.5 s |")
    print(f"| per-frame overhead, every panel open, 1280x800 (Python + GUI) | "
          f"{ov['overhead']:.2f} ms | < 2 ms |")
    print(f"| - of which Python (our frame + building the GUI) | {ov['overhead_python']:.2f} ms | |")
    print(f"| - of which GUI draw-call submission (llvmpipe vertex/binning) | "
          f"{ov['gui_draw_calls']:.2f} ms | |")
    print(f"| GUI (new_frame + panels + imgui render) | {ov['gui']:.2f} ms | |")
    print(f"| effect CPU (Renderer.render submission) | {ov['effect']:.2f} ms | |")
    print(f"| effect GL time (ctx.finish) | {ov['gl']:.2f} ms | |")
    print(f"| effect GPU timer query | {ov['query']:.2f} ms | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
