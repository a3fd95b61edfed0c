"""Benchmark app.topology adjacency builds against trimesh's face_adjacency.

Run from the repo root: ``python benchmarks/bench_adjacency.py``.  Rows: the
Stanford bunny (when ../shared/models is present) and a generated ~1M-triangle
torus with OBJ-style seams (duplicated vertex rows/columns, welded by position).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from shaderplay import topology as topo  # noqa: E402

MODELS = ROOT.parent / "shared" / "models"


def torus(nu: int, nv: int) -> tuple[np.ndarray, np.ndarray]:
    """Closed torus of 2*nu*nv triangles, first vertex row/column duplicated at the end like a UV seam."""
    u = np.arange(nu + 1) * (2 * np.pi / nu)
    v = np.arange(nv + 1) * (2 * np.pi / nv)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    p = np.stack([(2 + np.cos(vv)) * np.cos(uu), (2 + np.cos(vv)) * np.sin(uu), np.sin(vv)], -1)
    p[-1] = p[0]
    p[:, -1] = p[:, 0]
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a, b = i * (nv + 1) + j, (i + 1) * (nv + 1) + j
    c, d = b + 1, a + 1
    f = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return p.reshape(-1, 3), f


def best_of(fn: Callable[[], object], repeat: int) -> float:
    """Best wall time of fn over repeat runs, in seconds."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def trimesh_face_adjacency(faces: np.ndarray, positions: np.ndarray) -> None:
    """Fresh (uncached) trimesh face_adjacency on the same, unprocessed mesh."""
    import trimesh

    trimesh.Trimesh(vertices=positions, faces=faces, process=False).face_adjacency  # noqa: B018


def main() -> None:
    """Print the benchmark table."""
    meshes: list[tuple[str, np.ndarray, np.ndarray]] = []
    bunny = MODELS / "stanford-bunny.obj"
    if bunny.is_file():
        import trimesh

        m = trimesh.load(bunny, process=False, force="mesh")
        meshes.append(("stanford-bunny", np.asarray(m.vertices), np.asarray(m.faces)))
    else:
        print(f"(bunny skipped: {MODELS} absent)")
    pos, faces = torus(1000, 500)
    meshes.append(("torus 1M (seams)", pos, faces))

    header = f"{'mesh':<18} {'tris':>9} {'weld':>8} {'cold':>8} {'cached':>8} {'trimesh':>8} {'ratio':>6} {'open':>5}"
    print(header)
    print("-" * len(header))
    for name, p, f in meshes:
        repeat = 3 if len(f) > 200_000 else 7
        weld = best_of(lambda p=p: topo.weld_map(p), repeat)
        cold = best_of(lambda p=p, f=f: topo.build_adjacency(f, p), repeat)
        topo.clear_adjacency_cache()
        res = topo.cached_adjacency(name, f, p)
        cached = best_of(lambda p=p, f=f, name=name: topo.cached_adjacency(name, f, p), repeat)
        try:
            ref = best_of(lambda p=p, f=f: trimesh_face_adjacency(f, p), repeat)
            ref_s, ratio_s = f"{ref * 1e3:6.1f}ms", f"{ref / cold:5.2f}x"
        except ImportError:
            ref_s, ratio_s = "n/a", "n/a"
        print(
            f"{name:<18} {len(f):>9,} {weld * 1e3:6.1f}ms {cold * 1e3:6.1f}ms {cached * 1e3:6.1f}ms "
            f"{ref_s:>8} {ratio_s:>6} {res.boundary_edges:>5}"
        )
    print(
        "weld: weld_map alone; cold: build_adjacency (weld + match + buffer); cached: cached_adjacency"
    )
    print("hit (hashes faces and positions); trimesh: fresh Trimesh(process=False).face_adjacency,")
    print("which matches by vertex index only (no welding); ratio = trimesh / cold.")


if __name__ == "__main__":
    main()
