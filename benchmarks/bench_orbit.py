"""The window's frames while the user orbits the camera, ``--render-scale auto`` (the viewport
drawn at 1/2..1/4 while frames are slow), 1280x800, the default layout, 4x MSAA chosen.

    python benchmarks/bench_orbit.py [--reps 2] [--frames 40] [--baseline DIR]
                                     [--effects fur,displacement,silhouette@bunny,...]

Each (effect, tree) runs in its own process (the trees interleaved, ``--reps`` times): the real
app on moderngl-window's headless EGL window, the camera turned 2 degrees before each frame as a
drag does, 15 frames to let auto settle (and compile), then ``--frames`` timed frames, wall clock
of the whole frame (effect, GUI, swap). Printed: the median frame and the render scale auto
settled on. ``effect@mesh``: a mesh of ../shared/models (bunny = stanford-bunny.obj).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from trees import tree_env

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT.parent / "shared" / "models"
DEFAULT = "fur,displacement,silhouette@bunny,hedgehog@bunny,marble,brick"
ALIASES = {"bunny": "stanford-bunny.obj"}


def worker(effect: str, mesh: str | None, frames: int) -> dict:
    import shaderplay
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    wnd = Window(size=(1280, 800), backend="egl", gl_version=(4, 1))
    opts = {"effect": effect, "watch": False, "backend": "headless", "render_scale": "auto"}
    if mesh:
        opts["mesh"] = mesh
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(**opts))
    cam = app.state.scene.camera
    t = 0.0

    def frame() -> float:
        nonlocal t
        cam.orbit(2.0, 0.0)
        app._last_input = time.perf_counter()  # a drag: the still image is not refined
        t += 1 / 60
        a = time.perf_counter()
        wnd.use()
        wnd.render(t, 1 / 60)
        wnd.swap_buffers()
        return time.perf_counter() - a

    for _ in range(15):
        frame()
    ds = [frame() for _ in range(frames)]
    res = {"tree": str(Path(shaderplay.__file__).resolve().parents[1]),
           "ms": statistics.median(ds) * 1e3, "divisor": app.drawn_divisor}
    app.shutdown()
    wnd.destroy()
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=2)
    ap.add_argument("--frames", type=int, default=40)
    ap.add_argument("--effects", default=DEFAULT)
    ap.add_argument("--baseline", type=Path, default=None, help="another checkout, interleaved")
    ap.add_argument("--worker", nargs=2, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        effect, mesh = a.worker
        print(json.dumps(worker(effect, mesh or None, a.frames)))
        return 0
    trees = {"this tree": ROOT}
    if a.baseline is not None:
        trees = {"baseline": a.baseline.resolve(), **trees}
    print(f"{os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}; 1280x800, render scale auto, "
          f"4x MSAA, camera orbiting; median ms per frame of {a.frames} (and auto's scale)\n")
    names = list(trees)
    print("| effect | " + " | ".join(names) + (" | new / baseline |" if len(names) > 1 else " |"))
    print("|---|" + "---|" * len(names) + ("---|" if len(names) > 1 else ""))
    for spec in a.effects.split(","):
        effect, _, mesh = spec.partition("@")
        if mesh:
            mesh = str(MODELS / ALIASES.get(mesh, mesh))
            if not Path(mesh).is_file():
                print(f"| {spec} | (no {mesh}) |")
                continue
        got: dict[str, list[dict]] = {n: [] for n in names}
        for _ in range(a.reps):
            for n, root in trees.items():
                with tempfile.TemporaryDirectory() as config:
                    env = {**os.environ, "XDG_CONFIG_HOME": config, **tree_env(root)}
                    out = subprocess.run([sys.executable, __file__, "--worker", effect, mesh,
                                          "--frames", str(a.frames)], cwd=root, env=env,
                                         capture_output=True, text=True, check=True)
                r = json.loads(out.stdout.strip().splitlines()[-1])
                assert Path(r["tree"]) == root.resolve(), f"measured {r['tree']}, not {root}"
                got[n].append(r)
        meds = [statistics.median(r["ms"] for r in got[n]) for n in names]
        cells = " | ".join(f"{m:.0f} (1/{got[n][-1]['divisor']})" for m, n in zip(meds, names, strict=True))
        ratio = f" {meds[-1] / meds[0]:.2f}x |" if len(names) > 1 else ""
        print(f"| {spec} | {cells} |{ratio}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
