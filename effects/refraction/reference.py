"""CPU reference for the refraction effect: rays traced through the mesh itself (trimesh; embree
when ``embreex`` is installed) with exact two-interface refraction, shaded with the same model as
``refract.frag`` (Schlick Fresnel at the entry, Beer-Lambert absorption, the same TIR choices),
against the same environment cube map (read back and sampled bilinearly).

Also the per-vertex thickness along the inverted normal (Wyman's d_N), baked by the effect.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

EPS = 1e-4


def intersector(positions: np.ndarray, faces: np.ndarray) -> Any:
    import trimesh

    tm = trimesh.Trimesh(np.asarray(positions, np.float64), np.asarray(faces, np.int64),
                         process=False)
    return tm, tm.ray


def first_hits(tm: Any, ray: Any, normals: np.ndarray, origins: np.ndarray,
               dirs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Nearest hit of each ray: (hit mask, distance, point, interpolated unit normal)."""
    import trimesh

    n = len(origins)
    tri, idx, loc = ray.intersects_id(origins, dirs, multiple_hits=False, return_locations=True)
    hit = np.zeros(n, bool)
    dist = np.full(n, np.inf)
    point = np.zeros((n, 3))
    normal = np.zeros((n, 3))
    if len(idx):
        d = np.einsum("ij,ij->i", loc - origins[idx], dirs[idx])
        # embree may report one hit a ray; keep the nearest if several come back
        order = np.lexsort((d, idx))
        idx, tri, loc, d = idx[order], tri[order], loc[order], d[order]
        first = np.unique(idx, return_index=True)[1]
        idx, tri, loc, d = idx[first], tri[first], loc[first], d[first]
        corners = tm.vertices[tm.faces[tri]]
        bary = trimesh.triangles.points_to_barycentric(corners, loc)
        nv = np.einsum("ij,ijk->ik", bary, normals[tm.faces[tri]])
        nv /= np.maximum(np.linalg.norm(nv, axis=1, keepdims=True), 1e-12)
        hit[idx], dist[idx], point[idx], normal[idx] = True, d, loc, nv
    return hit, dist, point, normal


def refract(i: np.ndarray, n: np.ndarray, eta: float) -> tuple[np.ndarray, np.ndarray]:
    """GLSL's refract for rows; also the total-internal-reflection mask (where it returns 0)."""
    c = np.einsum("ij,ij->i", n, i)
    k = 1.0 - eta ** 2 * (1.0 - c ** 2)
    tir = k < 0
    t = eta * i - (eta * c + np.sqrt(np.maximum(k, 0)))[:, None] * n
    t[tir] = 0.0
    return t, tir


def reflect(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    return i - 2.0 * np.einsum("ij,ij->i", n, i)[:, None] * n


@dataclass
class Traced:
    """Per-ray results of :func:`trace` (rows of rays that hit the object: ``hit``)."""

    hit: np.ndarray
    p1: np.ndarray
    n1: np.ndarray
    t1: np.ndarray
    p2: np.ndarray
    n2: np.ndarray
    t2: np.ndarray
    length: np.ndarray
    tir: np.ndarray


def trace(mesh: Any, origins: np.ndarray, dirs: np.ndarray, ior: float) -> Traced:
    """Exact two-interface refraction through ``mesh`` (positions, normals, faces)."""
    tm, ray = _intersector(mesh)
    normals = np.asarray(mesh.normals, np.float64)
    origins = np.asarray(origins, np.float64)
    dirs = np.asarray(dirs, np.float64)
    dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    hit, _, p1, n1 = first_hits(tm, ray, normals, origins, dirs)
    flip = np.einsum("ij,ij->i", n1, dirs) > 0
    n1[flip] *= -1
    t1, _ = refract(dirs, n1, 1.0 / ior)
    t1[~hit] = dirs[~hit]
    hit2, d2, p2, n2 = first_hits(tm, ray, normals, p1 + EPS * t1, t1)
    hit2 &= hit
    length = np.where(hit2, d2 + EPS, 0.0)
    p2[~hit2] = p1[~hit2]
    inward = np.einsum("ij,ij->i", n2, t1) < 0
    n2[inward] *= -1
    n2[~hit2] = t1[~hit2]
    t2, tir = refract(t1, -n2, ior)
    tir &= hit2
    t2[~hit2] = t1[~hit2]
    return Traced(hit, p1, n1, t1, p2, n2, t2, length, tir)


_CACHE: dict[int, tuple[Any, Any, Any]] = {}


def _intersector(mesh: Any) -> tuple[Any, Any]:
    entry = _CACHE.get(id(mesh))
    if entry is None or entry[0] is not mesh:
        if len(_CACHE) > 8:
            _CACHE.clear()
        entry = _CACHE[id(mesh)] = (mesh, *intersector(mesh.positions, mesh.faces))
    return entry[1], entry[2]


def camera_rays(view: np.ndarray, proj: np.ndarray, size: tuple[int, int]
                ) -> tuple[np.ndarray, np.ndarray]:
    """Eye and unit directions through every pixel centre, GL row order (row 0 = bottom)."""
    w, h = size
    inv = np.linalg.inv(proj @ view)
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = (np.arange(h) + 0.5) / h * 2 - 1
    X, Y = np.meshgrid(x, y)
    ndc = np.stack([X.ravel(), Y.ravel()], 1)

    def unproject(z: float) -> np.ndarray:
        p = np.concatenate([ndc, np.full((len(ndc), 1), z), np.ones((len(ndc), 1))], 1) @ inv.T
        return p[:, :3] / p[:, 3:]

    near, far = unproject(-1.0), unproject(1.0)
    d = far - near
    eye = np.linalg.inv(view)[:3, 3]
    return np.broadcast_to(eye, near.shape).copy(), d / np.linalg.norm(d, axis=1, keepdims=True)


def schlick(cos: np.ndarray, ior: float) -> np.ndarray:
    r0 = ((1.0 - ior) / (1.0 + ior)) ** 2
    return r0 + (1.0 - r0) * (1.0 - np.clip(cos, 0.0, 1.0)) ** 5


def shade(mesh: Any, eye: np.ndarray, dirs: np.ndarray, env_faces: np.ndarray,
          values: dict[str, Any], ior: float | None = None) -> np.ndarray:
    """Linear RGB of each ray: the effect's shading model with exact exit points."""
    from shaderplay.color import srgb_to_linear_np
    from shaderplay.cubemaps import sample_cube

    ior = float(values["ior"] if ior is None else ior)
    tr = trace(mesh, eye, dirs, ior)
    env = lambda d: sample_cube(env_faces, d)[:, :3]  # noqa: E731
    r1 = reflect(dirs, tr.n1)
    f = schlick(-np.einsum("ij,ij->i", dirs, tr.n1), ior) if values.get("fresnel", True) \
        else np.zeros(len(dirs))
    t2 = tr.t2.copy()
    if values.get("tir", "reflect") == "reflect":
        t2[tr.tir] = reflect(tr.t1[tr.tir], -tr.n2[tr.tir])
    else:
        f = np.where(tr.tir, 1.0, f)
        t2[tr.tir] = r1[tr.tir]
    absorb = srgb_to_linear_np(np.asarray(values.get("absorb_color", (1, 1, 1)), np.float64))
    trans = np.maximum(absorb, 1e-6)[None, :] ** (float(values.get("density", 0.0)) *
                                                   tr.length[:, None])
    col = (1 - f)[:, None] * env(t2) * trans + f[:, None] * env(r1)
    return np.where(tr.hit[:, None], col, env(dirs))


def render(mesh: Any, view: np.ndarray, proj: np.ndarray, size: tuple[int, int],
           env_faces: np.ndarray, values: dict[str, Any]) -> np.ndarray:
    """(H, W, 3) linear image, row 0 = top (as ``Session.render_array``); dispersion traces
    three rays a pixel."""
    eye, dirs = camera_rays(view, proj, size)
    if values.get("dispersion", False):
        s = float(values.get("dispersion_spread", 0.0))
        ior = float(values["ior"])
        chans = [shade(mesh, eye, dirs, env_faces, values, ior + k * s)[:, c]
                 for c, k in enumerate((-1, 0, 1))]
        col = np.stack(chans, 1)
    else:
        col = shade(mesh, eye, dirs, env_faces, values)
    w, h = size
    return col.reshape(h, w, 3)[::-1].astype(np.float32)


def exit_directions(mesh: Any, view: np.ndarray, proj: np.ndarray, size: tuple[int, int],
                    ior: float) -> np.ndarray:
    """(H, W, 4) GL row order: the exact exit direction (xyz) and 1 where the ray enters the
    object and leaves it by refraction (0 elsewhere: misses and TIR), for the error view."""
    eye, dirs = camera_rays(view, proj, size)
    tr = trace(mesh, eye, dirs, ior)
    ok = tr.hit & ~tr.tir & (tr.length > 0)
    w, h = size
    return np.concatenate([tr.t2, ok[:, None].astype(np.float64)], 1) \
        .reshape(h, w, 4).astype(np.float32)


def thickness_along_normals(positions: np.ndarray, normals: np.ndarray,
                            faces: np.ndarray) -> np.ndarray:
    """Wyman's d_N per vertex: distance from the vertex along -normal to the far side (0: none)."""
    tm, ray = intersector(positions, faces)
    n = np.asarray(normals, np.float64)
    n = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    origins = np.asarray(positions, np.float64) - EPS * n
    hit, d, _, _ = first_hits(tm, ray, n, origins, -n)
    return np.where(hit, d + EPS, 0.0).astype(np.float32)
