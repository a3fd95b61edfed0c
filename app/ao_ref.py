"""CPU reference for ambient occlusion: rays against the mesh with Embree (embreex).

A(x) = (1/pi) * integral over the hemisphere of V(x, w) (n . w) dw, with V = 0 when a ray from
x towards w hits the mesh within the feeler length. Estimated with cosine-weighted rays (so
A = the unoccluded fraction), stratified: one fixed set of ``rays`` directions (a Hammersley
point set mapped to the cosine-weighted hemisphere) rotated randomly about each normal.
The bake effect (GPU) and the SSAO ground truth are measured against this.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: ray origins move this far along the normal (mesh units: meshes are 2 across) off the surface
ORIGIN_OFFSET = 1e-4


def scene_of(positions: np.ndarray, faces: np.ndarray) -> Any:
    """An Embree scene of the triangles (raises a one-line error when embreex is missing)."""
    try:
        from embreex import mesh_construction, rtcore_scene
    except ImportError as e:  # pragma: no cover - pyproject installs it
        raise RuntimeError("the ambient-occlusion reference needs embreex "
                           "(pip install embreex)") from e
    scene = rtcore_scene.EmbreeScene()
    tri = np.ascontiguousarray(np.asarray(positions, np.float32)[np.asarray(faces)])
    mesh_construction.TriangleMesh(scene, tri)
    return scene


def hemisphere_set(rays: int) -> np.ndarray:
    """``rays`` cosine-weighted directions about +z (Hammersley: stratified, deterministic)."""
    i = np.arange(rays, dtype=np.float64)
    u = (i + 0.5) / rays
    v = _radical_inverse(np.arange(rays))
    r, phi = np.sqrt(u), 2 * math.pi * v
    return np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(np.maximum(0.0, 1 - u))], 1)


def _radical_inverse(i: np.ndarray) -> np.ndarray:
    i = i.astype(np.uint64)
    out = np.zeros(len(i))
    f = 0.5
    while (i > 0).any():
        out += f * (i & np.uint64(1))
        i = i >> np.uint64(1)
        f *= 0.5
    return out


def frames(normals: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(N, 3, 3) orthonormal frames [t, b, n] per normal, randomly rotated about n."""
    n = np.asarray(normals, np.float64)
    n = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)
    a = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t = np.cross(a, n)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    b = np.cross(n, t)
    ang = rng.random(len(n))[:, None] * 2 * math.pi
    t, b = t * np.cos(ang) + b * np.sin(ang), b * np.cos(ang) - t * np.sin(ang)
    return np.stack([t, b, n], 1)


def ambient_occlusion(points: np.ndarray, normals: np.ndarray, positions: np.ndarray,
                      faces: np.ndarray, rays: int = 1024, feeler: float = math.inf,
                      seed: int = 0, scene: Any = None, batch: int = 1 << 21,
                      progress: Any = None) -> np.ndarray:
    """A per point (float32): the unoccluded fraction of ``rays`` cosine-weighted rays of
    length ``feeler`` from each point (offset along its normal), against the triangles."""
    scene = scene or scene_of(positions, faces)
    pts = np.asarray(points, np.float64)
    nrm = np.asarray(normals, np.float64)
    rng = np.random.default_rng(seed)
    local = hemisphere_set(rays)                       # (R, 3)
    fr = frames(nrm, rng)                               # (N, 3, 3)
    out = np.empty(len(pts), np.float32)
    per = max(1, batch // rays)
    far = np.float32(min(feeler, 1e30))
    for s in range(0, len(pts), per):
        e = min(len(pts), s + per)
        d = np.einsum("rk,nkj->nrj", local, fr[s:e]).reshape(-1, 3)
        o = np.repeat(pts[s:e] + nrm[s:e] * ORIGIN_OFFSET, rays, axis=0)
        dist = scene.run(o.astype(np.float32), d.astype(np.float32),
                         dists=np.full(len(o), far, np.float32), query="DISTANCE")
        hit = np.asarray(dist) < far * np.float32(0.999999)
        out[s:e] = 1.0 - hit.reshape(e - s, rays).mean(1)
        if progress is not None:
            progress(e / len(pts))
    return out


def mesh_ao(mesh: Any, rays: int = 1024, feeler: float = math.inf, seed: int = 0,
            progress: Any = None) -> np.ndarray:
    """Per-vertex A of a :class:`shaderplay.meshes.Mesh` (self-occlusion only)."""
    return ambient_occlusion(mesh.positions, mesh.normals, mesh.positions, mesh.faces, rays,
                             feeler, seed, progress=progress)
