"""100 images at 256² as one `shaderplay sweep` (one process, one GL context, programs compiled
once) against 100 `shaderplay render` processes with the same values (target: >= 10x).

    python benchmarks/bench_sweep.py [--grid brick|brick-noisy] [--renders 20] [--runs 3]

The render baseline runs ``--renders`` of the 100 processes (default 20, spread over the grid)
and scales their time to 100; the table says so. Both sides get the same shader cache: a fresh
one per run, warmed by one render first, so neither side pays a cold compile the other skips
(the warm case is a user's normal one); ``--cold`` gives each side an empty cache instead.
The sweep also runs with ``--keep DIR`` (writing the 100 single PNGs, as the renders do) and
with ``--jobs 2``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: name -> (effect, first axis, second axis). "brick" stays on the plain program; 90 of the
#: 100 "brick-noisy" images turn on the fBm colour noise (the expensive variant): per-image
#: GPU time then dominates both sides and the ratio shrinks.
GRID = {"brick": ("brick", "specular=0:1:10", "brick_size=0.1,0.05:0.5,0.25:10"),
        "brick-noisy": ("brick", "specular=0:1:10", "color_noise=0:1:10")}


def run(cmd: list[str], cache: str) -> float:
    env = {**os.environ, "MESA_SHADER_CACHE_DIR": cache}
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def axis_values(spec: str) -> list[str]:
    _, rng = spec.split("=")
    lo, hi, n = rng.split(":")
    lo = [float(v) for v in lo.split(",")]
    hi = [float(v) for v in hi.split(",")]
    n = int(n)
    return [",".join(f"{a + (b - a) * i / (n - 1):.6g}" for a, b in zip(lo, hi, strict=True))
            for i in range(n)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grid", default="brick", choices=sorted(GRID))
    ap.add_argument("--renders", type=int, default=20, help="render processes measured (of 100)")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--cold", action="store_true", help="an empty shader cache for each side")
    args = ap.parse_args()
    effect, a1, a2 = GRID[args.grid]
    tmp = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    sp = [sys.executable, "-m", "shaderplay.cli"]
    sweep = [*sp, "sweep", effect, "--param", a1, "--param", a2, "--size", "256x256",
             "--out", str(tmp / "sheet.png")]
    cells = [(x, y) for y in axis_values(a2) for x in axis_values(a1)]
    step = max(1, len(cells) // args.renders)
    picked = cells[::step][:args.renders]
    n1, n2 = a1.split("=")[0], a2.split("=")[0]

    def renders(cache: str) -> float:
        t = 0.0
        for i, (x, y) in enumerate(picked):
            t += run([*sp, "render", effect, "--param", f"{n1}={x}", "--param", f"{n2}={y}",
                      "--size", "256x256", "--out", str(tmp / f"r{i}.png")], cache)
        return t * len(cells) / len(picked)

    cases = {
        f"{len(cells)} x `shaderplay render` processes ({len(picked)} measured, x{len(cells) / len(picked):g})": renders,
        f"one `shaderplay sweep`, {len(cells)} images (sheet only)": lambda c: run(sweep, c),
        "  ... with --keep DIR (the 100 PNGs too)": lambda c: run([*sweep, "--keep", str(tmp / "k")], c),
        "  ... with --keep DIR --jobs 2": lambda c: run([*sweep, "--keep", str(tmp / "kj"), "--jobs", "2"], c),
    }
    results: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(args.runs):  # interleaved: load changes hit every case alike
        for name, fn in cases.items():
            with tempfile.TemporaryDirectory() as cache:
                if not args.cold:
                    run([*sp, "render", effect, "--size", "16x16", "--out",
                         str(tmp / "warm.png")], cache)
                for d in ("k", "kj"):  # nothing to reuse from the last run
                    for p in (tmp / d).glob("*.png") if (tmp / d).is_dir() else ():
                        p.unlink()
                results[name].append(fn(cache))
    base = statistics.median(next(iter(results.values())))
    print(f"{args.grid}: {effect} {a1} x {a2}, 256x256, {'cold' if args.cold else 'warm'} shader cache, "
          f"median of {args.runs} runs, load average {os.getloadavg()[0]:.1f}")
    print(f"{'case':<72} {'median s':>9} {'ms/image':>9} {'speed-up':>9}")
    for name, ts in results.items():
        med = statistics.median(ts)
        print(f"{name:<72} {med:9.2f} {med / len(cells) * 1e3:9.1f} {base / med:8.1f}x")


if __name__ == "__main__":
    main()
