"""Cold start of `shaderplay render brick` as a whole process, against a minimal moderngl
script in the same run (target: at most 2x the baseline's wall time).

    python benchmarks/bench_startup.py [--runs 7]

Each run uses a fresh, empty Mesa shader cache (MESA_SHADER_CACHE_DIR), so compiles are cold.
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

HERE = Path(__file__).resolve().parent


def timed(cmd: list[str], cache: str | None = None) -> float:
    """Wall time of one process; a fresh empty shader cache unless ``cache`` is given."""
    with tempfile.TemporaryDirectory() as fresh:
        env = {**os.environ, "MESA_SHADER_CACHE_DIR": cache or fresh}
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    out = Path(tempfile.mkdtemp()) / "x.png"
    cases = {
        "baseline: bare moderngl triangle -> PNG": [sys.executable, str(HERE / "minimal_render.py"), str(out)],
        "shaderplay render brick (512x512)": [sys.executable, "-m", "shaderplay.cli", "render", "brick",
                                              "--out", str(out)],
        "shaderplay render gloss (512x512)": [sys.executable, "-m", "shaderplay.cli", "render", "gloss",
                                              "--out", str(out)],
    }
    for cmd in cases.values():  # warm the OS file cache, not the shader cache
        timed(cmd)
    warm_dir = tempfile.mkdtemp()
    for mode in ("cold shader cache", "warm shader cache"):
        cache = warm_dir if mode.startswith("warm") else None
        if cache:
            for cmd in cases.values():
                timed(cmd, cache)
        results = {name: [] for name in cases}
        for _ in range(args.runs):  # interleaved, so load changes hit every case alike
            for name, cmd in cases.items():
                results[name].append(timed(cmd, cache))
        base = statistics.median(next(iter(results.values())))
        print(f"\n{mode}")
        print(f"{'case':<44} {'median s':>9} {'min s':>7} {'x baseline':>11}")
        for name, ts in results.items():
            med = statistics.median(ts)
            print(f"{name:<44} {med:9.3f} {min(ts):7.3f} {med / base:11.2f}")


if __name__ == "__main__":
    main()
