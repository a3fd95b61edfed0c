"""Geometry-shader effects on the 70k-triangle Stanford bunny at 1280x720: ms per frame next to
plain Phong of the same mesh in the same run, plus adjacency build times (bunny, 1M triangles).

Run from the repo root: ``python benchmarks/bench_geometry.py [--frames N]``. Frame time is wall
clock of render + ``ctx.finish()`` (median; GPU timer queries under-report on llvmpipe).
Skips the bunny rows when ../shared/models is absent.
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

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "benchmarks"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

from bench_adjacency import best_of, torus  # noqa: E402
from interleaved import effect_runner, interleaved, phong_runner  # noqa: E402
from shaderplay import topology as topo  # noqa: E402

MODELS = ROOT.parent / "shared" / "models"
SIZE = (1280, 720)

#: (label, effect, parameter values)
CASES = [
    ("silhouette", "silhouette", {}),
    ("silhouette +creases +bnd", "silhouette", {"creases": True, "boundaries": True}),
    ("silhouette on toon", "silhouette", {"base": "toon"}),
    ("silhouette outline=image", "silhouette", {"outline": "image"}),
    ("silhouette outline=both", "silhouette", {"outline": "both"}),
    ("hedgehog vertex", "hedgehog", {"normals": "vertex"}),
    ("hedgehog vertex+face", "hedgehog", {"normals": "both"}),
    ("hedgehog face, every 8", "hedgehog", {"normals": "face", "every": 8}),
    ("shrink", "shrink", {}),
]


def frame_rows(frames: int) -> None:
    """Print ms/frame of each effect and of plain Phong on the bunny."""
    bunny = MODELS / "stanford-bunny.obj"
    if not bunny.is_file():
        print(f"(frame times skipped: {bunny} absent)")
        return
    from shaderplay.headless import Session
    from shaderplay.meshes import load_mesh
    from shaderplay.scene import Scene

    session = Session()
    ctx = session.renderer.ctx
    mesh = load_mesh(bunny)
    scene = Scene()

    phong = phong_runner(session, mesh, scene, SIZE)

    def effect(name: str, values: dict) -> Callable[[], None]:
        return effect_runner(session, name, values, mesh, scene, SIZE)

    print(f"{ctx.info['GL_RENDERER']}; bunny {mesh.face_count:,} triangles, "
          f"{mesh.vertex_count:,} vertices, {SIZE[0]}x{SIZE[1]}, median of {frames} frames, "
          "each effect frame interleaved with a Phong frame (ratio = median of the pairs)")
    header = f"{'pass':<26} {'ms/frame':>9} {'phong ms':>9} {'x phong':>8}"
    print(header)
    print("-" * len(header))
    for label, name, values in CASES:
        eff, ref, ratio = interleaved(effect(name, values), phong, frames, warmup=3)
        print(f"{label:<26} {eff:9.2f} {ref:9.2f} {ratio:8.2f}")


def adjacency_rows() -> None:
    """Adjacency build time: cold (weld + match + buffer) and a cached hit."""
    meshes = []
    bunny = MODELS / "stanford-bunny.obj"
    if bunny.is_file():
        from shaderplay.meshes import load_mesh
        m = load_mesh(bunny)
        meshes.append(("stanford-bunny", m.positions, m.faces))
    pos, faces = torus(1000, 500)
    meshes.append(("torus 1M (seams)", pos.astype("f4"), faces.astype("u4")))
    header = f"{'adjacency':<18} {'tris':>9} {'cold':>9} {'cached':>9}"
    print(header)
    print("-" * len(header))
    for name, p, f in meshes:
        repeat = 3 if len(f) > 200_000 else 7
        cold = best_of(lambda p=p, f=f: topo.build_adjacency(f, p), repeat)
        topo.clear_adjacency_cache()
        topo.cached_adjacency(name, f, p)
        cached = best_of(lambda p=p, f=f, name=name: topo.cached_adjacency(name, f, p), repeat)
        print(f"{name:<18} {len(f):>9,} {cold * 1e3:7.1f}ms {cached * 1e3:7.1f}ms")
    print("cold: build_adjacency (best of runs); cached: cached_adjacency hit (hashes the arrays).")


def main() -> None:
    """Print both tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=15)
    args = ap.parse_args()
    frame_rows(args.frames)
    print()
    adjacency_rows()


if __name__ == "__main__":
    main()
