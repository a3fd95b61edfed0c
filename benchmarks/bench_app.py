"""Interactive app speed: time to the first presented frame, and the app's per-frame overhead.

    python benchmarks/bench_app.py [--runs 5] [--frames 200] [--reps 3] [--baseline DIR]
                                   [--only startup|overhead|idle] [--idle-seconds 10]

``--baseline DIR``: another checkout of shaderplay (``git worktree add /tmp/base HEAD~3``, or
``git archive REV | tar -x -C DIR``), measured interleaved with this one, run for run, so a
change of machine load hits both alike; the tables then give ``new / baseline`` ratios.

1. *Startup*: ``shaderplay run brick`` in a real glfw window under a private Xvfb, from spawning
   the process to the wall-clock time of its first ``swap_buffers`` (the app writes it when
   ``SHADERPLAY_FIRST_FRAME`` is set); median of ``--runs``. Every run gets a fresh, empty Mesa
   shader cache (llvmpipe JIT-compiles each program on its first draw). Two bytecode states:
   *.pyc cached* (a private ``PYTHONPYCACHEPREFIX`` filled by one unmeasured run: an installed
   app after its first start) and *no .pyc* (``PYTHONDONTWRITEBYTECODE``, every module compiled
   from source, as in CI). The floor is ``benchmarks/minimal_window.py``: the same imports
   (moderngl-window, imgui-bundle), a glfw window, one cleared frame.
2. *Overhead*: the app in a headless 1280x800 window, every panel of issue 3 open (effect,
   presets, parameters, scene, time, capture, performance, HUD, help), every section open.
   Overhead = the whole ``on_render`` minus the CPU time of the effect's ``Renderer.render``
   (and minus the ``ctx.finish()`` waits): our Python frame, building the GUI, and submitting
   its draw calls. Accurate timing is on, so the GL is idle when the GUI starts and the GUI's
   time is not a stall on the effect's rasterisation. The GUI's draw-call submission is listed
   apart: on llvmpipe, vertex processing and binning run synchronously inside each draw call
   (software-GPU work a hardware GPU does not charge to the CPU). A second row opens the code
   editor (F4) as well, and a third the default layout of a first start (an empty config folder). The
   frame-time ring starts full (300 frames), so the performance plot draws what it does after
   5 s of use. Each tree runs in its own process, ``--reps`` times, interleaved.
3. *Idle*: ``shaderplay run brick`` in a real glfw window (1280x800, the default layout) under a
   private Xvfb, left alone: the CPU time the whole process (every thread, llvmpipe's included)
   uses over ``--idle-seconds``, starting 3 s after its first frame, as a share of one core;
   ``--reps`` processes per tree, interleaved. What a window left open beside the editor costs.

Prints Markdown tables.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from trees import tree_env

ROOT = Path(__file__).resolve().parents[1]
FLOOR = ROOT / "benchmarks" / "minimal_window.py"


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


def first_frame(cmd: list[str], cwd: Path, display: str, pyc: str | None) -> float | None:
    """Seconds from spawning ``cmd`` to its first presented frame; cold Mesa shader cache.

    ``pyc``: a PYTHONPYCACHEPREFIX folder to read/write bytecode in; None: no .pyc at all.
    """
    with tempfile.TemporaryDirectory() as d:
        stamp = Path(d) / "first-frame"
        env = {**os.environ, "DISPLAY": display, "SHADERPLAY_FIRST_FRAME": str(stamp),
               "XDG_CONFIG_HOME": d, "MESA_SHADER_CACHE_DIR": d,  # cold shader cache
               **(tree_env(cwd) if (cwd / "app").is_dir() else {})}
        env.pop("WAYLAND_DISPLAY", None)
        if pyc is None:
            env["PYTHONDONTWRITEBYTECODE"] = "1"
            env.pop("PYTHONPYCACHEPREFIX", None)
        else:
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            env["PYTHONPYCACHEPREFIX"] = pyc
        t0 = time.time()
        proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        deadline = t0 + 60
        text = ""
        while time.time() < deadline and proc.poll() is None:
            if stamp.is_file():
                text = stamp.read_text().strip()
                if text:
                    break
            time.sleep(0.002)
        if not text and stamp.is_file():
            text = stamp.read_text().strip()
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
        return float(text.split()[-1]) - t0 if text else None


def bench_startup(trees: dict[str, Path], runs: int) -> dict[str, dict[str, list[float]]]:
    """{bytecode state: {case: seconds per run}} for the floor and ``run brick`` of each tree."""
    if shutil.which("Xvfb") is None:
        return {}
    cases: dict[str, tuple[list[str], Path]] = {
        "floor (minimal_window.py)": ([sys.executable, str(FLOOR)], ROOT)}
    for name, root in trees.items():
        cases[name] = ([sys.executable, "-m", "shaderplay.cli", "run", "brick"], root)
    xvfb, display = _start_xvfb()
    out: dict[str, dict[str, list[float]]] = {}
    pyc = tempfile.mkdtemp(prefix="shaderplay-pyc-")
    try:
        for cmd, cwd in cases.values():  # fill the bytecode prefix and the OS file cache
            first_frame(cmd, cwd, display, pyc)
        for state, prefix in ((".pyc cached", pyc), ("no .pyc", None)):
            res: dict[str, list[float]] = {name: [] for name in cases}
            for _ in range(runs):  # interleaved
                for name, (cmd, cwd) in cases.items():
                    t = first_frame(cmd, cwd, display, prefix)
                    if t is not None:
                        res[name].append(t)
            out[state] = res
    finally:
        xvfb.terminate()
        xvfb.wait(5)
        shutil.rmtree(pyc, ignore_errors=True)
    return out


# --- overhead (one process per tree and repetition) -----------------------------------------


def overhead_worker(root: Path, frames: int, layout: str) -> dict[str, float]:
    """Median per-frame timings (ms) of the app in ``root``, headless; ``layout``: "all" (every
    panel and section open), "editor" (all + the code editor) or "default" (the layout a first
    start shows, from an empty config folder)."""
    import shaderplay
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    assert Path(shaderplay.__file__).resolve().parent == (root / "app").resolve(), \
        f"measuring {shaderplay.__file__}, not {root}"

    wnd = Window(size=(1280, 800), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="brick", watch=False, fixed_dt=1 / 60, backend="headless"))
    renderer = app.gui.renderer
    sub: list[float] = []
    vao = renderer._vao

    class TimedVao:
        def __getattr__(self, k: str) -> Any:
            return getattr(vao, k)

        def render(self, *a: Any, **k: Any) -> None:
            t = time.perf_counter()
            vao.render(*a, **k)
            sub.append(time.perf_counter() - t)

    renderer._vao = TimedVao()
    indices: list[int] = []
    draw_gui = renderer.render

    def counted_render(draw_data: Any, *a: Any, **k: Any) -> None:
        indices.append(draw_data.total_idx_count)  # what llvmpipe processes on the CPU
        return draw_gui(draw_data, *a, **k)

    renderer.render = counted_render
    # the host's setup of each frame of the effect (camera matrices, standard uniforms): inside
    # the effect's CPU time in the app's stats, timed here on its own
    import shaderplay.renderer as rmod
    setups: list[float] = []
    frame_init = rmod.Frame.__init__

    def timed_init(self: Any, *a: Any, **k: Any) -> None:
        t = time.perf_counter()
        frame_init(self, *a, **k)
        setups.append(time.perf_counter() - t)

    rmod.Frame.__init__ = timed_init
    p = app.panels
    if layout != "default":
        p.show_left = p.show_right = p.show_hud = p.show_help = True
        p.show_editor = layout == "editor"
    app.state.accurate_timing = True
    for _ in range(app.stats.n):  # the performance plot as after 5 s of use: a full ring
        app.stats.push(**{key: 16.0 for key in app.stats.KEYS})

    def run(n: int, force: bool = False) -> None:
        for i in range(n):
            if layout != "default":
                p.force_open = True if force else None  # opened once, they stay open
            wnd.use()
            wnd.render(i / 60, 1 / 60)
            wnd.swap_buffers()

    run(30, force=True)
    sub.clear()
    indices.clear()
    setups.clear()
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
    res["gui_indices"] = statistics.median(indices) if indices else 0.0
    res["frame_setup"] = statistics.median(setups) * 1e3 if setups else 0.0
    app.shutdown()
    wnd.destroy()
    return res


def bench_overhead(trees: dict[str, Path], frames: int, reps: int,
                   layout: str) -> dict[str, dict[str, float]]:
    """{tree: median over ``reps`` processes of each timing}, trees interleaved."""
    runs: dict[str, list[dict[str, float]]] = {name: [] for name in trees}
    for _ in range(reps):
        for name, root in trees.items():
            cmd = [sys.executable, __file__, "--overhead-worker", str(root),
                   "--frames", str(frames), "--layout", layout]
            with tempfile.TemporaryDirectory() as config:  # no saved layout of the user's
                res = subprocess.run(cmd, cwd=root, capture_output=True, text=True, check=True,
                                     env={**os.environ, "XDG_CONFIG_HOME": config,
                                          **tree_env(root)})
            runs[name].append(json.loads(res.stdout.strip().splitlines()[-1]))
    return {name: {k: statistics.median(r[k] for r in rs) for k in rs[0]}
            for name, rs in runs.items()}


# --- report -------------------------------------------------------------------------------


def idle_cpu(root: Path, display: str, seconds: float) -> float | None:
    """Share of one core (%) that ``shaderplay run brick`` in ``root`` uses while left alone."""
    with tempfile.TemporaryDirectory() as d:
        stamp = Path(d) / "first-frame"
        env = {**os.environ, "DISPLAY": display, "SHADERPLAY_FIRST_FRAME": str(stamp),
               "XDG_CONFIG_HOME": d, **tree_env(root)}
        env.pop("WAYLAND_DISPLAY", None)
        proc = subprocess.Popen([sys.executable, "-m", "shaderplay.cli", "run", "brick"],
                                cwd=root, env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        try:
            deadline = time.time() + 60
            while time.time() < deadline and proc.poll() is None and not (
                    stamp.is_file() and stamp.read_text().strip()):
                time.sleep(0.05)
            if proc.poll() is not None or time.time() >= deadline:
                return None
            time.sleep(3.0)
            tick = os.sysconf("SC_CLK_TCK")

            def cpu() -> float:
                fields = Path(f"/proc/{proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
                return (int(fields[11]) + int(fields[12])) / tick  # utime + stime

            c0, t0 = cpu(), time.perf_counter()
            time.sleep(seconds)
            return 100.0 * (cpu() - c0) / (time.perf_counter() - t0)
        finally:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()


def bench_idle(trees: dict[str, Path], reps: int, seconds: float) -> dict[str, list[float]]:
    """{tree: idle CPU % per process}, trees interleaved."""
    if shutil.which("Xvfb") is None or not Path("/proc/self/stat").is_file():
        return {}
    xvfb, display = _start_xvfb()
    out: dict[str, list[float]] = {name: [] for name in trees}
    try:
        for _ in range(reps):
            for name, root in trees.items():
                v = idle_cpu(root, display, seconds)
                if v is not None:
                    out[name].append(v)
    finally:
        xvfb.terminate()
        xvfb.wait(5)
    return out


def _print_idle(idle: dict[str, list[float]], seconds: float) -> None:
    print(f"\n### Idle: `shaderplay run brick` left alone, real glfw window under Xvfb, the "
          f"default layout; CPU of the whole process over {seconds:.0f} s (% of one core)\n")
    if not idle:
        print("(Xvfb or /proc is missing)")
        return
    print("| tree | median % | min % | max % | x baseline |")
    print("|---|---|---|---|---|")
    base = idle.get("baseline")
    base_med = statistics.median(base) if base else None
    for name, vals in idle.items():
        if not vals:
            print(f"| {name} | (no frame) | | | |")
            continue
        med = statistics.median(vals)
        print(f"| {name} | {med:.1f} | {min(vals):.1f} | {max(vals):.1f} | "
              f"{_ratio(med, base_med) if name != 'baseline' else ''} |")


def _ratio(new: float, base: float | None) -> str:
    return f"{new / base:.2f}x" if base else ""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="startup runs per case")
    ap.add_argument("--frames", type=int, default=200, help="measured frames per process")
    ap.add_argument("--reps", type=int, default=3, help="overhead processes per tree")
    ap.add_argument("--baseline", type=Path, help="another shaderplay checkout to compare with")
    ap.add_argument("--only", choices=("startup", "overhead", "idle"),
                    help="measure one of the three")
    ap.add_argument("--idle-seconds", type=float, default=10.0,
                    help="how long each idle window is measured")
    ap.add_argument("--overhead-worker", type=Path, help=argparse.SUPPRESS)
    ap.add_argument("--layout", default="all", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.overhead_worker is not None:
        print(json.dumps(overhead_worker(args.overhead_worker, args.frames, args.layout)))
        return 0
    trees = {"this tree": ROOT}
    if args.baseline is not None:
        trees = {"baseline": args.baseline.resolve(), "this tree": ROOT}
    load0 = os.getloadavg()[0]
    starts = bench_startup(trees, args.runs) if args.only in (None, "startup") else {}
    idle = bench_idle(trees, args.reps, args.idle_seconds) if args.only in (None, "idle") else {}
    ov = ov_ed = ov_def = {}
    if args.only in (None, "overhead"):
        ov = bench_overhead(trees, args.frames, args.reps, layout="all")
        ov_ed = bench_overhead(trees, args.frames, args.reps, layout="editor")
        ov_def = bench_overhead(trees, args.frames, args.reps, layout="default")
    load1 = os.getloadavg()[0]
    print(f"\nmachine: {os.cpu_count()} CPUs, {sys.platform}, Python {sys.version.split()[0]}; "
          f"load average {load0:.2f} before, {load1:.2f} after"
          + (f"; baseline = {args.baseline}" if args.baseline else ""))

    if args.only in (None, "startup"):
        _print_startup(starts)
    if args.only in (None, "idle"):
        _print_idle(idle, args.idle_seconds)
    if args.only in (None, "overhead"):
        _print_overhead(list(trees), ov, ov_ed, ov_def)
    return 0


def _print_startup(starts: dict[str, dict[str, list[float]]]) -> None:
    print("\n### Start -> first presented frame (`shaderplay run brick`, Xvfb, glfw, cold Mesa "
          "shader cache; target < 1.5 s)\n")
    if not starts:
        print("(Xvfb is not installed)")
    else:
        print("| bytecode | case | median s | min s | max s | x floor | x baseline |")
        print("|---|---|---|---|---|---|---|")
        for state, res in starts.items():
            floor = statistics.median(res["floor (minimal_window.py)"] or [0.0]) or None
            base = res.get("baseline")
            base_med = statistics.median(base) if base else None
            for name, ts in res.items():
                if not ts:
                    print(f"| {state} | {name} | (no frame) | | | | |")
                    continue
                med = statistics.median(ts)
                is_tree = name != "floor (minimal_window.py)"
                print(f"| {state} | {name} | {med:.3f} | {min(ts):.3f} | {max(ts):.3f} | "
                      f"{_ratio(med, floor) if is_tree else '1.00x'} | "
                      f"{_ratio(med, base_med) if is_tree and name != 'baseline' else ''} |")



def _print_overhead(names: list[str], ov: dict[str, dict[str, float]],
                    ov_ed: dict[str, dict[str, float]],
                    ov_def: dict[str, dict[str, float]]) -> None:
    print("\n### Per-frame overhead, 1280x800 headless, every section open, accurate timing "
          "(ms, median; target < 2 ms)\n")
    head = " | ".join(names)
    print(f"| measurement | {head} |" + (" new / baseline |" if len(names) > 1 else ""))
    print("|---|" + "---|" * len(names) + ("---|" if len(names) > 1 else ""))
    rows = [
        ("**overhead, every panel open (Python + GUI)**", ov, "overhead"),
        ("- Python (our frame + building the GUI)", ov, "overhead_python"),
        ("- GUI draw-call submission (llvmpipe vertex/binning)", ov, "gui_draw_calls"),
        ("- GUI indices drawn a frame (count)", ov, "gui_indices"),
        ("GUI (new_frame + panels + imgui render)", ov, "gui"),
        ("**overhead, code editor (F4) open as well**", ov_ed, "overhead"),
        ("- Python", ov_ed, "overhead_python"),
        ("- GUI draw-call submission", ov_ed, "gui_draw_calls"),
        ("- GUI indices drawn a frame (count)", ov_ed, "gui_indices"),
        ("**overhead, default layout (a first start)**", ov_def, "overhead"),
        ("- Python", ov_def, "overhead_python"),
        ("- GUI draw-call submission", ov_def, "gui_draw_calls"),
        ("- GUI indices drawn a frame (count)", ov_def, "gui_indices"),
        ("effect CPU (Renderer.render submission), not overhead", ov, "effect"),
        ("- of it the host's frame setup (Frame: camera matrices, standard uniforms)", ov,
         "frame_setup"),
        ("effect GL time (ctx.finish), not overhead", ov, "gl"),
    ]
    for label, table, key in rows:
        vals = [table[n][key] for n in names]
        cells = " | ".join(f"{v:.0f}" if key == "gui_indices" else f"{v:.3f}" if key == "frame_setup"
                          else f"{v:.2f}" for v in vals)
        ratio = f" {_ratio(vals[-1], vals[0])} |" if len(names) > 1 else ""
        print(f"| {label} | {cells} |{ratio}")


if __name__ == "__main__":
    sys.exit(main())
