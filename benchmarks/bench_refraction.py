"""Refraction on the Stanford bunny at 1280x720 against plain Phong of the same mesh in the same
run (target: <= 3x with a static environment), and the dynamic cube map (256^2 a face) drawn in
one layered pass against six single-face passes.

Run from the repo root: ``python benchmarks/bench_refraction.py [--frames N]``. Times are wall
clock of the work + ``ctx.finish()`` (median; GPU timer queries under-report on llvmpipe); each
effect frame is interleaved with a Phong frame and the ratio is the median of the pairs.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks")]
# a private shader cache (no compile state from earlier runs), before any GL context exists
os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-cache-")

from interleaved import effect_runner, interleaved, phong_runner  # noqa: E402

MODELS = ROOT.parent / "shared" / "models"
SIZE = (1280, 720)

#: (label, parameter values)
CASES = [
    ("static sky, 5 iterations", {}),
    ("static sky, 8 iterations", {"iterations": 8}),
    ("static, approximation only", {"exit_search": "approximation"}),
    ("static, search only", {"exit_search": "search"}),
    ("static, dispersion", {"dispersion": True}),
    ("static, absorption", {"density": 1.0}),
    ("dynamic, one layered pass", {"environment": "dynamic", "cube_passes": "one"}),
    ("dynamic, six face passes", {"environment": "dynamic", "cube_passes": "six"}),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=15)
    args = ap.parse_args()
    from shaderplay.headless import Session
    from shaderplay.renderer import Frame
    from shaderplay.scene import Camera, Scene

    path = MODELS / "stanford-bunny.obj"
    if not path.is_file():
        print(f"(skipped: {path} absent)")
        return
    session = Session()
    mesh, rt = session.mesh(str(path)), session.runtime("refraction")
    renderer = session.renderer
    ctx = renderer.ctx
    scene = Scene(camera=Camera.of(rt.effect, mesh))
    phong = phong_runner(session, mesh, scene, SIZE)

    print(f"{ctx.info['GL_RENDERER']}; bunny {mesh.face_count:,} triangles, {SIZE[0]}x{SIZE[1]}, "
          f"median of {args.frames} frames interleaved with plain Phong")
    header = f"{'refraction':<30} {'ms/frame':>9} {'phong ms':>9} {'x phong':>8}"
    print(header)
    print("-" * len(header))
    for label, values in CASES:
        ms, ref, ratio = interleaved(effect_runner(session, "refraction", values, mesh, scene, SIZE), phong,
                                      args.frames)
        print(f"{label:<30} {ms:9.2f} {ref:9.2f} {ratio:8.2f}")
    print("target: static environment <= 3.00x phong")

    # the dynamic cube map alone: one layered pass vs six face passes, 256^2 a face
    values = {**rt.schema.defaults(), "environment": "dynamic"}
    fr = Frame(renderer, rt, values, renderer.gpu_mesh(mesh), scene, SIZE, 0.0,
               renderer.output_target(SIZE))
    sky = fr.cubemap("sky", size=values["env_size"])
    uniforms = {"u_floor": 1, "u_floor_y": -1.02, "u_orbit": 0.4}

    def cube(mode: str):
        def run() -> None:
            fr.values = {**values, "cube_passes": mode}
            rt.effect.dynamic_cube(fr, sky, uniforms)
            ctx.finish()
        return run

    one, six, ratio = interleaved(cube("one"), cube("six"), args.frames * 2)
    size = rt.effect.targets[1].size
    print()
    print(f"dynamic cube map {size[0]}x{size[1]} a face (floor + 4 bunnies of "
          f"{mesh.face_count:,} triangles)")
    print(f"{'one layered pass':<30} {one:9.2f} ms")
    print(f"{'six face passes':<30} {six:9.2f} ms")
    print(f"{'one / six':<30} {ratio:9.2f}")


if __name__ == "__main__":
    main()
