"""Shells-and-fins fur on spot at 1280x720 against plain Phong of the same mesh, same run: the
cost per shell (a least-squares line through 1..64 shells: slope, intercept, R^2), 16 shells +
fins as a ratio, and the fins alone against the silhouette effect alone.

Run from the repo root: ``python benchmarks/bench_fur.py [--frames N]``. A frame is render +
``ctx.finish()`` by wall clock (GPU timer queries under-report on llvmpipe); each case's frames
alternate with Phong frames and the ratio is the median of the pairs.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

# a private shader cache: compile state from earlier runs must not leak into the numbers
os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-cache-")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from interleaved import effect_runner, interleaved, phong_runner  # noqa: E402

MODEL = Path(__file__).resolve().parents[2] / "shared" / "models" / "spot.obj"
SIZE = (1280, 720)
SHELLS = (1, 2, 4, 8, 16, 32, 64)


def fit_line(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares y = slope x + intercept and its R^2."""
    slope, intercept = np.polyfit(x, y, 1)
    resid = y - (slope * x + intercept)
    r2 = 1.0 - float(resid @ resid) / float(((y - y.mean()) ** 2).sum())
    return float(slope), float(intercept), r2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=9)
    args = ap.parse_args()
    if not MODEL.is_file():
        sys.exit(f"bench_fur: {MODEL} is absent (the shared models live next to the repository)")
    from shaderplay.headless import Session
    from shaderplay.meshes import load_mesh
    from shaderplay.scene import Camera, Scene

    session = Session()
    ctx = session.renderer.ctx
    mesh = load_mesh(MODEL)
    scene = Scene(camera=Camera.of(session.runtime("fur").effect, mesh))

    phong = phong_runner(session, mesh, scene, SIZE)

    def effect(name: str, **values) -> Callable[[], None]:
        return effect_runner(session, name, values, mesh, scene, SIZE)

    print(f"{ctx.info['GL_RENDERER']}; spot {mesh.face_count:,} triangles, {SIZE[0]}x{SIZE[1]}, "
          f"median of {args.frames} frames, each interleaved with a Phong frame")
    header = f"{'case':<28} {'ms/frame':>9} {'phong ms':>9} {'x phong':>8}"
    print(header)
    print("-" * len(header))

    def row(label: str, fn: Callable[[], None]) -> tuple[float, float]:
        ms, ref, ratio = interleaved(fn, phong, args.frames)
        print(f"{label:<28} {ms:9.2f} {ref:9.2f} {ratio:8.2f}")
        return ms, ratio

    costs = np.array([row(f"shells {n:>2} (no fins)", effect("fur", shells=n, fins=False))
                      for n in SHELLS])
    row("shells 16 + fins", effect("fur", shells=16))
    fins = row("fins alone (show=fins)", effect("fur", show="fins"))
    sil = row("silhouette alone", effect("silhouette"))
    n = np.array(SHELLS, float)
    slope, intercept, r2 = fit_line(n, costs[:, 0])
    print(f"\ncost vs shells: {slope:.3f} ms per shell + {intercept:.2f} ms, R^2 = {r2:.4f}")
    slope, intercept, r2 = fit_line(n, costs[:, 1])
    print(f"in Phong frames: {slope:.3f} per shell + {intercept:.2f}, R^2 = {r2:.4f}")
    print(f"fins alone / silhouette alone = {fins[0] / sil[0]:.2f} (ms), "
          f"{fins[1] / sil[1]:.2f} (x phong)")


if __name__ == "__main__":
    main()
