"""What a new process pays for each shipped effect's first frame beyond its second one: the
work that runs once per process (`shaderplay render`, the window's first frame after a start or
an effect switch, every reload-helper job) -- program cache loads, textures made from data,
bakes read back, and whatever the driver JIT-compiles without its disk cache (Mesa's blitter:
glGenerateMipmap, glBlitFramebuffer).

    python benchmarks/bench_first_frame.py [--size 512x512] [--runs 3] [--effects fur,gloss]
                                           [--baseline-python VENV/bin/python]

Each effect: one unmeasured process fills a private, shared Mesa shader cache and shaderplay's
own caches (XDG_CACHE_HOME: bakes, generated textures), so compiles are cache hits (the normal
case after the first start); then ``--runs`` fresh processes each render the default frame twice (4x MSAA, glFinish); the table gives the medians of the first frame, the
second, and their difference. Wall clock, and the process CPU time of the same spans. With
``--baseline-python`` (the interpreter of a venv holding another checkout, installed editable),
that checkout's ``extra`` is measured in the same run, interleaved, with its own shader cache.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

WORKER = r"""
import json, sys, time
from shaderplay.headless import Session
name, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
s = Session()
ctx = s.renderer.ctx
out = {}
for k in ("first", "second"):
    t, c = time.perf_counter(), time.process_time()
    s.render_array(name, {}, size=(w, h))
    ctx.finish()
    out[k] = (time.perf_counter() - t) * 1e3
    out[k + "_cpu"] = (time.process_time() - c) * 1e3
print(json.dumps(out))
"""


def _summary(runs: list[dict]) -> dict[str, float]:
    out = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
    out["extra"] = statistics.median(r["first"] - r["second"] for r in runs)
    out["extra_cpu"] = statistics.median(r["first_cpu"] - r["second_cpu"] for r in runs)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="512x512")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--effects", default="")
    ap.add_argument("--baseline-python", help="another checkout's interpreter, for comparison")
    args = ap.parse_args()
    w, h = (int(x) for x in args.size.lower().split("x"))
    sys.path.insert(0, str(ROOT))
    from shaderplay.registry import discover

    names = args.effects.split(",") if args.effects else sorted(discover().names())
    pythons = {"this tree": sys.executable}
    if args.baseline_python:
        pythons["baseline"] = args.baseline_python
    envs = {k: {**os.environ, "MESA_SHADER_CACHE_DIR": tempfile.mkdtemp(prefix="sp-first-mesa-"),
                "XDG_CACHE_HOME": tempfile.mkdtemp(prefix="sp-first-xdg-")} for k in pythons}
    load0 = os.getloadavg()[0]
    rows = []
    for name in names:
        runs: dict[str, list[dict]] = {k: [] for k in pythons}
        for k, py in pythons.items():  # fills that tree's caches
            subprocess.run([py, "-c", WORKER, name, str(w), str(h)], env=envs[k], check=True,
                           capture_output=True)
        for _ in range(args.runs):  # interleaved
            for k, py in pythons.items():
                r = subprocess.run([py, "-c", WORKER, name, str(w), str(h)], env=envs[k],
                                   check=True, capture_output=True, text=True)
                runs[k].append(json.loads(r.stdout.strip().splitlines()[-1]))
        rows.append((name, {k: _summary(v) for k, v in runs.items()}))
    print(f"\n{os.cpu_count()} CPUs; load {load0:.1f} -> {os.getloadavg()[0]:.1f}; {w}x{h}, "
          f"4x MSAA, warm shader cache, medians of {args.runs} processes, ms")
    head = f"{'effect':<14} {'1st':>7} {'2nd':>7} {'extra':>7}   {'CPU: 1st':>9} {'2nd':>7} {'extra':>7}"
    if args.baseline_python:
        head += f"   {'baseline extra':>14} {'CPU':>6}"
    print(head)
    for name, s in rows:
        m = s["this tree"]
        line = (f"{name:<14} {m['first']:7.0f} {m['second']:7.0f} {m['extra']:7.0f}   "
                f"{m['first_cpu']:9.0f} {m['second_cpu']:7.0f} {m['extra_cpu']:7.0f}")
        if args.baseline_python:
            b = s["baseline"]
            line += f"   {b['extra']:14.0f} {b['extra_cpu']:6.0f}"
        print(line)
    for k in pythons:
        print(f"median extra over effects, {k}: "
              f"{statistics.median(s[k]['extra'] for _, s in rows):.0f} ms "
              f"(CPU {statistics.median(s[k]['extra_cpu'] for _, s in rows):.0f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
