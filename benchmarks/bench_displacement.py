"""Displacement mapping at 1280x720 on the plane and on spot: ms per frame next to plain Phong of
the same mesh (the effect's own `plain` program: the undisplaced mesh, same lighting) measured in
the same run, the cost against the linear step count, and each height field at default quality.

Run from the repo root: ``python benchmarks/bench_displacement.py [--frames N] [--msaa N]``.
Frame time is wall clock of render + present + ``ctx.finish()`` (median over rounds that
interleave all cases, so a change in machine load hits every row alike; GPU timer queries
under-report on llvmpipe). Target: <= 6x plain Phong at the default quality (16 steps, 4
refinements, bricks). Skips spot when ../shared/models is absent.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

# a private shader cache: compile state from earlier runs must not leak into the numbers
os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-cache-")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

SIZE = (1280, 720)
SPOT = ROOT.parent / "shared" / "models" / "spot.obj"
STEPS = (4, 8, 16, 32, 64)
FIELDS = ("sine", "bricks", "noise", "pyramids", "image")
TARGET = 6.0


def cases(mesh: str) -> list[tuple[str, dict | None]]:
    """(label, values; None = plain Phong) of one mesh."""
    out: list[tuple[str, dict | None]] = [("plain Phong", None)]
    out += [(f"bricks, {n} steps{' (default)' if n == 16 else ''}", {"steps": n}) for n in STEPS]
    out += [(f"{f}, 16 steps", {"height_field": f}) for f in FIELDS if f != "bricks"]
    out += [("bricks, 16 steps, self-shadow", {"self_shadow": True})]
    return out


def runner(session, mesh, scene, values: dict | None) -> Callable[[], None]:
    """One frame of the displacement effect with ``values`` (None: the plain Phong baseline),
    presented and finished."""
    from shaderplay.renderer import Frame

    renderer, ctx = session.renderer, session.renderer.ctx
    rt = session.runtime("displacement")
    dest = session._dest(SIZE)
    vals = {**rt.schema.defaults(), **(values or {})}
    if values is None:
        def plain() -> None:
            out = renderer.output_target(SIZE)
            fr = Frame(renderer, rt, vals, renderer.gpu_mesh(mesh), scene, SIZE, 0.0, out)
            fr.clear()
            fr.draw_mesh("plain")
            renderer.present_to(dest, (0, 0, *SIZE))
            ctx.finish()
        return plain

    def disp() -> None:
        renderer.render(rt, vals, mesh, scene, SIZE, 0.0, dest)
        ctx.finish()
    return disp


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=7, help="measured rounds (default 7)")
    ap.add_argument("--msaa", type=int, default=None, help="output samples (default: the "
                    "renderer's, 4x; 0 off)")
    ap.add_argument("--quick", action="store_true",
                    help="only plain Phong and the default quality")
    args = ap.parse_args()

    from shaderplay.headless import Session
    from shaderplay.scene import Camera, Scene

    session = Session()
    renderer, ctx = session.renderer, session.renderer.ctx
    if args.msaa is not None:
        renderer.msaa = args.msaa
    rt = session.runtime("displacement")
    meshes = ["plane"] + ([str(SPOT)] if SPOT.is_file() else [])
    if not SPOT.is_file():
        print(f"(spot skipped: {SPOT} absent)")
    print(f"displacement at {SIZE[0]}x{SIZE[1]}, MSAA {renderer.samples()}x, "
          f"{ctx.info['GL_RENDERER']}")
    for name in meshes:
        mesh = session.mesh(name)
        scene = Scene(camera=Camera.of(rt.effect, mesh))

        rows = [(label, runner(session, mesh, scene, v)) for label, v in cases(name)
                if not args.quick or v is None or "default" in label]
        for _, run in rows:          # warm-up: JIT-compile every variant once
            run()
            run()
        times: dict[str, list[float]] = {label: [] for label, _ in rows}
        for _ in range(args.frames):
            for label, run in rows:
                t0 = time.perf_counter()
                run()
                times[label].append(time.perf_counter() - t0)
        base = statistics.median(times["plain Phong"])
        label_w = max(len(label) for label, _ in rows)
        print(f"\n{Path(name).stem} ({mesh.face_count} triangles)")
        print(f"  {'case':<{label_w}}  {'ms/frame':>9}  {'x Phong':>8}")
        for label, _ in rows:
            ms = statistics.median(times[label])
            flag = "  <= target" if "default" in label and ms / base <= TARGET else (
                "  > target" if "default" in label else "")
            print(f"  {label:<{label_w}}  {1000 * ms:9.1f}  {ms / base:8.2f}{flag}")
    print(f"\ntarget: default quality <= {TARGET:g}x plain Phong")


if __name__ == "__main__":
    main()
