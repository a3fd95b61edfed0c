"""Cold start of `shaderplay render brick` as a whole process, against a minimal moderngl
script in the same run (target: at most 2x the baseline's wall time).

    python benchmarks/bench_startup.py [--runs 7] [--baseline DIR]

Cold: each run uses a fresh, empty Mesa shader cache (MESA_SHADER_CACHE_DIR), so compiles are
cold; warm: a shader cache filled by earlier runs (the normal case after the first start).
Python bytecode is cached in both (a private PYTHONPYCACHEPREFIX filled by unmeasured runs, as
for an installed app after its first start; PYTHONDONTWRITEBYTECODE in the environment would
otherwise make every run compile shaderplay's sources, ~0.2 s), and so is shaderplay's own
disk cache (a private XDG_CACHE_HOME, filled the same way: the mesh cache and the texture cache).
The rows with ``--mesh spot`` draw the shipped mesh file, once read back from the mesh cache and
once with the cache off (``SHADERPLAY_MESH_CACHE_MB=0``: trimesh loads the file, as before the
cache). Then where the time of one warm ``render brick`` goes: ``-X importtime`` per top-level
import, and the rest; and what importing numpy or logging alone costs a process (a render of a
cached mesh imports neither).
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

from trees import tree_env

HERE = Path(__file__).resolve().parent


PYC = tempfile.mkdtemp(prefix="shaderplay-bench-pyc-")
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
ENV["PYTHONPYCACHEPREFIX"] = PYC
ENV["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="shaderplay-bench-xdg-")


def split_env(cmd: list[str]) -> tuple[dict[str, str], list[str]]:
    """The leading ``NAME=VALUE`` items of ``cmd`` as an environment, and the command after them."""
    extra = {}
    while cmd and "=" in cmd[0] and not cmd[0].startswith(("/", "-")):
        name, value = cmd[0].split("=", 1)
        extra[name], cmd = value, cmd[1:]
    return extra, cmd


def timed(cmd: list[str], cache: str | None = None) -> float:
    """Wall time of one process; a fresh empty shader cache unless ``cache`` is given. A leading
    ``NAME=VALUE`` item of ``cmd`` is set in its environment."""
    extra, cmd = split_env(cmd)
    with tempfile.TemporaryDirectory() as fresh:
        env = {**ENV, "MESA_SHADER_CACHE_DIR": cache or fresh, **extra}
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--baseline", type=Path, metavar="DIR",
                    help="another checkout (the tree before a change): its render brick and "
                         "render gloss run too, interleaved with this tree's")
    args = ap.parse_args()
    out = Path(tempfile.mkdtemp()) / "x.png"
    here = f"PYTHONPATH={tree_env(HERE.parent)['PYTHONPATH']}"  # this tree, installed or not
    render = [sys.executable, "-m", "shaderplay.cli", "render"]
    cases = {
        "baseline: bare moderngl triangle -> PNG": [sys.executable, str(HERE / "minimal_render.py"), str(out)],
        "shaderplay render brick (512x512)": [here, *render, "brick", "--out", str(out)],
        "shaderplay render gloss (512x512)": [here, *render, "gloss", "--out", str(out)],
        "render brick --mesh spot (mesh cache)": [here, *render, "brick", "--mesh", "spot",
                                                  "--out", str(out)],
        "render brick --mesh spot (mesh cache off)": [
            "SHADERPLAY_MESH_CACHE_MB=0", here, *render, "brick", "--mesh", "spot",
            "--out", str(out)],
    }
    if args.baseline:
        before = f"PYTHONPATH={tree_env(args.baseline)['PYTHONPATH']}"
        cases["--baseline tree: render brick"] = [before, *render, "brick", "--out", str(out)]
        cases["--baseline tree: render gloss"] = [before, *render, "gloss", "--out", str(out)]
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
    breakdown(cases["shaderplay render brick (512x512)"], warm_dir)
    imports_alone(args.runs)


def imports_alone(runs: int) -> None:
    """What a few imports cost a process by themselves (best of ``runs`` each, beyond an
    empty ``python -c pass``): what a render of a cached mesh no longer pays."""
    cases = {"(nothing)": "pass", "numpy": "import numpy", "logging": "import logging"}
    best = {name: min(timed([sys.executable, "-c", code]) for _ in range(runs))
            for name, code in cases.items()}
    print("\nan import alone (best of the runs, beyond `python -c pass`):")
    for name in list(cases)[1:]:
        print(f"  import {name:<38} {best[name] - best['(nothing)']:7.3f} s")


def breakdown(cmd: list[str], cache: str) -> None:
    """-X importtime of one warm run: the top-level imports' cumulative times, and the rest."""
    extra, cmd = split_env(cmd)
    env = {**ENV, "MESA_SHADER_CACHE_DIR": cache, **extra}
    t0 = time.perf_counter()
    r = subprocess.run([cmd[0], "-X", "importtime", *cmd[1:]], env=env, capture_output=True,
                       text=True, check=True)
    wall = time.perf_counter() - t0
    top: dict[str, float] = {}
    for line in r.stderr.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cum, name = line.split("|")
        if not cum.strip().isdigit() or name.startswith("  ") or not name.strip():
            continue  # nested: counted in its top-level import
        top[name.strip()] = int(cum) / 1e6
    total = sum(top.values())
    print(f"\nwhere one warm `render brick` goes (-X importtime, one run, {wall:.3f} s in all):")
    for name, t in sorted(top.items(), key=lambda kv: -kv[1])[:8]:
        print(f"  import {name:<38} {t:7.3f} s")
    print(f"  {'all imports':<45} {total:7.3f} s")
    print(f"  {'the rest (interpreter, context, compile, render, PNG)':<45} {wall - total:7.3f} s")


if __name__ == "__main__":
    main()
