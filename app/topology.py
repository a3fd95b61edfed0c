"""Mesh topology for geometry-shader effects: adjacency index buffers, edges, silhouettes.

Pure numpy, no GL.  Everything is vectorised (sort-based edge matching), so a
1M-triangle mesh builds in a fraction of a second.

Topology is computed on *positions*, not on vertex indices: OBJ loaders split a
vertex wherever its UV or normal differs (UV seams, hard-normal creases), which
would otherwise turn every seam into a fake open boundary and break silhouettes.
Vertices are welded by exact (or quantised) position for matching edges, while
every index buffer this module emits still references the real, unwelded
vertices, so the existing vertex buffer (with its UVs and normals) is used as is.

``GL_TRIANGLES_ADJACENCY`` layout produced by :func:`adjacency_indices`, per face::

    [v0, a01, v1, a12, v2, a20]        # gl_in[0..5] in the geometry shader

``aXY`` is the vertex of the neighbouring triangle opposite edge (vX, vY).
With consistent (CCW) winding the neighbour across (v0, v1) is the triangle
``(v1, v0, a01)``, so its normal is ``cross(v0 - v1, a01 - v1)``.

Boundary convention (open edge, no neighbour): ``aXY`` is the face's *own*
opposite vertex, i.e. ``a01 = v2``, ``a12 = v0``, ``a20 = v1``.  Consequences a
geometry-shader author must know:

* The fake neighbour ``(v1, v0, v2)`` is the face itself with reversed winding:
  coplanar, opposite normal.  A GS that tests "this face front-facing and the
  neighbour back-facing" therefore reports every boundary edge of a
  front-facing face as a silhouette edge (usually what you want for outlines
  of open meshes such as the teapot).
* Reliable boundary test: pass the vertex index from the vertex shader
  (``flat out int v_id; v_id = gl_VertexID;`` -- in an indexed draw
  ``gl_VertexID`` is the index value) and test integers in the GS::

      bool open01 = v_id[1] == v_id[4];
      bool open12 = v_id[3] == v_id[0];
      bool open20 = v_id[5] == v_id[2];

  This is exact, needs no float comparison, and a genuine neighbour cannot
  produce it unless a duplicate back-to-back face reuses the very same vertex
  indices (a zero-thickness fold, where treating the edge as open is right).
  Comparing positions (``gl_in[1].gl_Position == gl_in[4].gl_Position``) also
  works, since the same index runs through the same vertex shader, but can
  false-positive when a neighbour's opposite vertex has the same position.
* Authoritative alternative: :func:`boundary_bits` packs the ``(M, 3)``
  boundary mask into one byte per face (bit k = edge k) for an integer texture
  fetched with ``gl_PrimitiveIDIn``.

Non-manifold edges (3+ faces on one welded edge) are paired deterministically:
oppositely oriented half-edges first (in face order), then the remaining ones
pairwise; an odd one out is treated as boundary.  Pairing is always symmetric.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Adjacency",
    "adjacency_indices",
    "as_edge_set",
    "boundary_bits",
    "boundary_edges",
    "build_adjacency",
    "cached_adjacency",
    "clear_adjacency_cache",
    "crease_edges",
    "edge_list",
    "face_areas",
    "face_centroids",
    "face_normals",
    "silhouette_edges",
    "weld_map",
]

# Column order of the adjacency buffer: triangle corners and edge slots.
_CORNER_COLS = (0, 2, 4)
_ADJ_COLS = (1, 3, 5)


# --------------------------------------------------------------------------- helpers


def _as_faces(faces: np.ndarray) -> np.ndarray:
    """Validate faces and return them as a C-contiguous (M, 3) int64 array."""
    f = np.asarray(faces)
    if f.ndim != 2 or f.shape[1] != 3:
        raise ValueError(f"faces must have shape (M, 3), got {f.shape}")
    if f.size and not np.issubdtype(f.dtype, np.integer):
        raise TypeError(f"faces must be integers, got {f.dtype}")
    return np.ascontiguousarray(f, dtype=np.int64)


def _as_positions(positions: np.ndarray) -> np.ndarray:
    """Validate positions and return them as an (N, 3) float array (dtype kept if float)."""
    p = np.asarray(positions)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {p.shape}")
    if p.dtype not in (np.float32, np.float64):
        p = p.astype(np.float64)
    return np.ascontiguousarray(p)


def face_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Unit face normals (M, 3) float64 from CCW winding; zero for degenerate faces."""
    p = _as_positions(positions).astype(np.float64, copy=False)
    f = _as_faces(faces)
    n = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


def face_centroids(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Face centroids (M, 3) float64."""
    p = _as_positions(positions).astype(np.float64, copy=False)
    f = _as_faces(faces)
    return (p[f[:, 0]] + p[f[:, 1]] + p[f[:, 2]]) / 3.0


def face_areas(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Face areas (M,) float64."""
    p = _as_positions(positions).astype(np.float64, copy=False)
    f = _as_faces(faces)
    n = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    return 0.5 * np.linalg.norm(n, axis=1)


# --------------------------------------------------------------------------- welding


def _mix64(x: np.ndarray) -> None:
    """SplitMix64 finaliser, in place on a uint64 array (wrapping arithmetic)."""
    x ^= x >> np.uint64(30)
    x *= np.uint64(0xBF58476D1CE4E5B9)
    x ^= x >> np.uint64(27)
    x *= np.uint64(0x94D049BB133111EB)
    x ^= x >> np.uint64(31)


def _weld(positions: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (compact welded id per vertex (N,), canonical original index per welded id (U,))."""
    p = _as_positions(positions)
    n = len(p)
    if n == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    if tol > 0:
        # Quantise to a grid of cell size tol (points closer than tol but on
        # opposite sides of a cell boundary stay apart: documented limitation).
        keys = np.floor(p.astype(np.float64) / tol + 0.5).astype(np.int64)
    else:
        # Exact match on the float bit patterns; "+ 0.0" maps -0.0 to +0.0.
        q = p + p.dtype.type(0.0)
        keys = q.view(np.int32 if q.dtype == np.float32 else np.int64)
    k0, k1, k2 = (np.ascontiguousarray(keys[:, i]).astype(np.int64, copy=False) for i in range(3))
    # Group equal rows by sorting a 64-bit hash (one fast sort instead of a
    # 3-pass lexsort).  Rows with equal hashes are then compared exactly; any
    # collision between different rows falls back to the lexsort.
    h = np.full(n, 0x243F6A8885A308D3, dtype=np.uint64)
    for k in (k0, k1, k2):
        h ^= k.view(np.uint64)
        _mix64(h)
    order = np.argsort(h)
    hs = h[order]
    same = hs[1:] == hs[:-1]
    cand = np.flatnonzero(same)
    if cand.size:
        i, j = order[cand], order[cand + 1]
        if not np.all((k0[i] == k0[j]) & (k1[i] == k1[j]) & (k2[i] == k2[j])):
            order = np.lexsort((k2, k1, k0))
            i, j = order[:-1], order[1:]
            same = (k0[i] == k0[j]) & (k1[i] == k1[j]) & (k2[i] == k2[j])
    new_group = np.empty(n, dtype=bool)
    new_group[0] = True
    np.logical_not(same, out=new_group[1:])
    starts = np.flatnonzero(new_group)
    compact = np.empty(n, dtype=np.int64)
    compact[order] = np.cumsum(new_group) - 1
    # Canonical vertex of a group: its smallest original index.
    return compact, np.minimum.reduceat(order, starts)


def weld_map(positions: np.ndarray, tol: float = 0.0) -> np.ndarray:
    """Map each vertex to the smallest vertex index sharing its position (exact if tol == 0, else quantised to tol)."""
    compact, canon = _weld(positions, tol)
    return canon[compact]


# --------------------------------------------------------------------------- half-edge matching


@dataclass(frozen=True)
class _HalfEdges:
    """Sorted half-edge table shared by all the edge queries (internal)."""

    order: np.ndarray  # (H,) half-edge ids h = 3*face + k, sorted by undirected welded edge
    starts: np.ndarray  # (E,) first sorted position of each group
    sizes: np.ndarray  # (E,) half-edges per group
    lo: np.ndarray  # (E,) smaller canonical vertex index of the edge
    hi: np.ndarray  # (E,) larger canonical vertex index of the edge
    partner: np.ndarray  # (H,) partner half-edge id (by h, not sorted position), -1 if open
    degenerate: np.ndarray  # (H,) bool: both ends weld to the same vertex
    same_orientation_pairs: int  # pairs whose faces disagree on winding
    welded_used: int  # distinct welded positions referenced by faces


def _pair_nonmanifold(
    g_starts: np.ndarray, g_sizes: np.ndarray, bw: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pair half-edges of 3+-face edge groups: (sorted positions, their partners, starts of same-orientation pairs).

    Inside a group forward half-edges sort before backward ones, each in face
    order.  Forward rank r pairs with backward rank r (consistent winding); the
    excess of the majority orientation pairs consecutively; an odd one stays open.
    """
    total = int(g_sizes.sum())
    offs = np.cumsum(g_sizes) - g_sizes  # group offsets in the compacted subset
    local = np.arange(total, dtype=np.int64) - np.repeat(offs, g_sizes)
    g_start = np.repeat(g_starts, g_sizes)
    pos = g_start + local
    is_bw = bw[pos].astype(bool)
    n_fwd = np.add.reduceat((~is_bw).astype(np.int64), offs)
    g_fwd = np.repeat(n_fwd, g_sizes)
    g_bwd = np.repeat(g_sizes - n_fwd, g_sizes)
    rank = np.where(is_bw, local - g_fwd, local)  # rank within its orientation
    n_same = np.where(is_bw, g_bwd, g_fwd)
    n_other = np.where(is_bw, g_fwd, g_bwd)
    cross = rank < n_other
    cross_dst = np.where(is_bw, g_start + rank, g_start + g_fwd + rank)
    j = rank - n_other
    excess = n_same - n_other
    even = (~cross) & (j % 2 == 0) & (j + 1 < excess)
    odd = (~cross) & (j % 2 == 1)
    src = np.concatenate([pos[cross], pos[even], pos[odd]])
    dst = np.concatenate([cross_dst[cross], pos[even] + 1, pos[odd] - 1])
    return src, dst, pos[even]


def _half_edges(faces: np.ndarray, positions: np.ndarray | None, tol: float) -> _HalfEdges:
    """Sort and pair the 3M half-edges of a mesh by welded undirected edge."""
    f = _as_faces(faces)
    m = len(f)
    nh = 3 * m
    if positions is None:
        nverts = int(f.max()) + 1 if m else 0
        compact = canon = np.arange(nverts, dtype=np.int64)
    else:
        compact, canon = _weld(positions, tol)
    if m and (f.min() < 0 or f.max() >= len(compact)):
        raise IndexError("face index out of range of positions")
    nw = max(len(canon), 1)
    if nw > 2**31:
        raise ValueError("more than 2**31 distinct vertices")

    # Half-edge h = 3*face + k runs from corner k to corner k+1.
    cf = compact[f]
    a = cf.ravel()
    b = np.roll(cf, -1, axis=1).ravel()
    lo_c = np.minimum(a, b)
    lo_c *= nw
    lo_c += np.maximum(a, b)
    sortkey = lo_c  # undirected key lo * nw + hi ...
    sortkey <<= 1
    sortkey |= a > b  # ... with the orientation bit (1 = backward)

    # Deterministic order: by (edge, orientation, half-edge id).  If the key and
    # the half-edge id fit together in 63 bits, one fast unstable value sort
    # does it; otherwise fall back to a stable argsort.
    hbits = max(int(nh - 1).bit_length(), 1)
    kbits = max(int(2 * nw * nw).bit_length(), 1)
    if kbits + hbits <= 63:
        sortkey <<= hbits
        sortkey |= np.arange(nh, dtype=np.int64)
        sortkey.sort()
        order = sortkey & ((1 << hbits) - 1)
        sk = sortkey >> hbits
    else:
        order = np.argsort(sortkey, kind="stable")
        sk = sortkey[order]
    bw = sk & 1
    ek = sk >> 1  # undirected edge key

    if nh == 0:
        z = np.zeros(0, dtype=np.int64)
        return _HalfEdges(z, z, z, z, z, z, np.zeros(0, bool), 0, 0)

    new_edge = np.empty(nh, dtype=bool)
    new_edge[0] = True
    np.not_equal(ek[1:], ek[:-1], out=new_edge[1:])
    starts = np.flatnonzero(new_edge)
    sizes = np.diff(starts, append=nh)
    degenerate = a == b

    partner = np.full(nh, -1, dtype=np.int64)
    # Fast path, nearly every edge: two half-edges pair with each other
    # (whatever their orientation); a single half-edge stays open.
    s2 = starts[sizes == 2]
    h0, h1 = order[s2], order[s2 + 1]
    partner[h0] = h1
    partner[h1] = h0
    same_orient = int(np.count_nonzero((bw[s2] == bw[s2 + 1]) & ~degenerate[h0]))
    big = np.flatnonzero(sizes >= 3)
    if big.size:
        src, dst, ev = _pair_nonmanifold(starts[big], sizes[big], bw)
        partner[order[src]] = order[dst]
        same_orient += int(np.count_nonzero(~degenerate[order[ev]]))
    partner[degenerate] = -1  # a degenerate edge's partner is itself degenerate

    # Canonical (original-index) endpoints of each undirected edge.
    ca = canon[ek[starts] // nw]
    cb = canon[ek[starts] % nw]
    return _HalfEdges(
        order=order,
        starts=starts,
        sizes=sizes,
        lo=np.minimum(ca, cb),
        hi=np.maximum(ca, cb),
        partner=partner,
        degenerate=degenerate,
        same_orientation_pairs=same_orient,
        welded_used=len(starts) and int(np.count_nonzero(np.bincount(a, minlength=nw))),
    )


# --------------------------------------------------------------------------- adjacency


@dataclass(frozen=True)
class Adjacency:
    """GL_TRIANGLES_ADJACENCY buffer plus diagnostics (arrays are read-only)."""

    indices: np.ndarray  # (M, 6) uint32: [v0, a01, v1, a12, v2, a20]
    boundary: np.ndarray  # (M, 3) bool: edge k = (v_k, v_{k+1}) has no neighbour (or is degenerate)
    boundary_edges: int  # open half-edges (excluding degenerate ones)
    nonmanifold_edges: int  # welded edges shared by 3+ faces
    inconsistent_pairs: int  # neighbour pairs whose winding disagrees
    degenerate_edges: int  # half-edges whose endpoints weld together
    welded_vertices: int  # distinct positions used by topology


def build_adjacency(
    faces: np.ndarray, positions: np.ndarray | None = None, *, tol: float = 0.0
) -> Adjacency:
    """Build the adjacency buffer, boundary mask and diagnostics (welds by position when given)."""
    f = _as_faces(faces)
    if len(f) and f.max() > np.iinfo(np.uint32).max:
        raise ValueError("vertex indices exceed uint32")
    he = _half_edges(f, positions, tol)
    m = len(f)
    # Vertex opposite half-edge h = 3*face + k is corner k+2 of that face.
    opposite = f[:, [2, 0, 1]].ravel()
    open_ = he.partner < 0
    adj = np.where(open_, opposite, opposite[np.maximum(he.partner, 0)])
    out = np.empty((m, 6), dtype=np.uint32)
    out[:, _CORNER_COLS] = f
    out[:, _ADJ_COLS] = adj.reshape(m, 3)
    boundary = open_.reshape(m, 3)
    out.setflags(write=False)
    boundary.setflags(write=False)
    return Adjacency(
        indices=out,
        boundary=boundary,
        boundary_edges=int(np.count_nonzero(open_ & ~he.degenerate)),
        nonmanifold_edges=int(np.count_nonzero(he.sizes >= 3)),
        inconsistent_pairs=he.same_orientation_pairs,
        degenerate_edges=int(np.count_nonzero(he.degenerate)),
        welded_vertices=he.welded_used,
    )


def adjacency_indices(
    faces: np.ndarray, positions: np.ndarray | None = None, *, tol: float = 0.0
) -> np.ndarray:
    """GL_TRIANGLES_ADJACENCY index buffer (M, 6) uint32; see the module docstring for the boundary convention."""
    return build_adjacency(faces, positions, tol=tol).indices


def boundary_bits(boundary: np.ndarray) -> np.ndarray:
    """Pack an (M, 3) boundary mask into (M,) uint8, bit k set when edge k is open (for a gl_PrimitiveIDIn lookup)."""
    b = np.asarray(boundary, dtype=bool)
    return (b[:, 0] | (b[:, 1] << 1) | (b[:, 2] << 2)).astype(np.uint8)


# --------------------------------------------------------------------------- cache

_CACHE_SIZE = 8
_cache: OrderedDict[tuple, Adjacency] = OrderedDict()
_cache_lock = threading.Lock()


def _digest(arr: np.ndarray) -> bytes:
    """Content hash of an array including shape and dtype."""
    a = np.ascontiguousarray(arr)
    h = hashlib.sha256()  # hardware-accelerated on most CPUs: ~1.3 GB/s
    h.update(str((a.shape, a.dtype.str)).encode())
    h.update(a.reshape(-1).view(np.uint8))  # raw bytes, no copy; fine when empty
    return h.digest()


def cached_adjacency(
    mesh_key: object, faces: np.ndarray, positions: np.ndarray | None = None, *, tol: float = 0.0
) -> Adjacency:
    """build_adjacency with a small LRU keyed by (mesh_key, tol, hash of faces bytes, hash of positions bytes)."""
    key = (mesh_key, float(tol), _digest(faces), None if positions is None else _digest(positions))
    with _cache_lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit
    result = build_adjacency(faces, positions, tol=tol)
    with _cache_lock:
        _cache[key] = result
        _cache.move_to_end(key)
        while len(_cache) > _CACHE_SIZE:
            _cache.popitem(last=False)
    return result


def clear_adjacency_cache() -> None:
    """Empty the adjacency LRU."""
    with _cache_lock:
        _cache.clear()


# --------------------------------------------------------------------------- edges


def as_edge_set(edges: np.ndarray) -> set[tuple[int, int]]:
    """Convert an (E, 2) edge array to a set of sorted int tuples."""
    e = np.sort(np.asarray(edges, dtype=np.int64).reshape(-1, 2), axis=1)
    return set(map(tuple, e.tolist()))


def _edge_table(he: _HalfEdges) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(edges, edge_faces, face count per edge) for non-degenerate edges, sorted by canonical (lo, hi)."""
    if len(he.starts) == 0:
        z = np.zeros((0, 2), np.int64)
        return z, z, np.zeros(0, np.int64)
    first = he.order[he.starts]
    keep = ~he.degenerate[first]
    # First face of the group and the face of its partner (deterministic; for
    # non-manifold edges these are the two faces the adjacency buffer pairs).
    p = he.partner[first]
    f0 = first // 3
    f1 = np.where(p >= 0, p // 3, -1)
    edges = np.stack([he.lo, he.hi], axis=1)[keep]
    edge_faces = np.stack([f0, f1], axis=1)[keep]
    sizes = he.sizes[keep]
    # Groups are ordered by compact welded id; re-sort by canonical index.
    o = np.lexsort((edges[:, 1], edges[:, 0]))
    return edges[o], edge_faces[o], sizes[o]


def edge_list(
    faces: np.ndarray, positions: np.ndarray | None = None, *, tol: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Unique welded undirected edges (E, 2) int64 (lo < hi, lexicographic) and two adjacent faces each (E, 2), -1 if none."""
    edges, edge_faces, _ = _edge_table(_half_edges(faces, positions, tol))
    return edges, edge_faces


def boundary_edges(
    faces: np.ndarray, positions: np.ndarray | None = None, *, tol: float = 0.0
) -> np.ndarray:
    """Welded edges used by exactly one face, (K, 2) int64 sorted pairs."""
    edges, _, sizes = _edge_table(_half_edges(faces, positions, tol))
    return edges[sizes == 1]


def crease_edges(
    positions: np.ndarray, faces: np.ndarray, angle_deg: float, *, tol: float = 0.0
) -> np.ndarray:
    """Welded edges whose two faces' normals differ by more than angle_deg, (K, 2) int64; non-manifold edges always count."""
    edges, ef, sizes = _edge_table(_half_edges(faces, positions, tol))
    n = face_normals(positions, faces)
    both = ef[:, 1] >= 0
    cosang = np.einsum("ij,ij->i", n[ef[:, 0]], n[np.maximum(ef[:, 1], 0)])
    sharp = (both & (cosang < np.cos(np.radians(angle_deg)))) | (sizes >= 3)
    return edges[sharp]


def silhouette_edges(
    positions: np.ndarray,
    faces: np.ndarray,
    eye_obj: np.ndarray,
    tolerance: float = 0.0,
    *,
    include_boundary: bool = False,
    tol: float = 0.0,
) -> set[tuple[int, int]]:
    """Exact CPU silhouette: welded edges with one adjacent face front-facing (e.n > tolerance) and one back-facing (e.n < -tolerance).

    ``e`` is the vector from the edge to the object-space eye point and ``n`` the
    unit face normal, so ``tolerance`` is a distance in object units.  Every
    face on the edge counts (non-manifold edges qualify when any two disagree).
    ``include_boundary`` also reports open edges of front-facing faces, which is
    what a GS using this module's boundary convention draws.  ``tol`` is the
    weld tolerance.
    """
    p = _as_positions(positions).astype(np.float64, copy=False)
    f = _as_faces(faces)
    he = _half_edges(f, p, tol)
    if len(he.starts) == 0:
        return set()
    eye = np.asarray(eye_obj, dtype=np.float64).reshape(3)
    n = face_normals(p, f)
    h = he.order
    face = h // 3
    group = np.repeat(np.arange(len(he.starts)), he.sizes)
    anchor = p[he.lo[group]]  # a point on the edge, shared by all its faces
    s = np.einsum("ij,ij->i", eye - anchor, n[face])
    front = np.logical_or.reduceat(s > tolerance, he.starts)
    back = np.logical_or.reduceat(s < -tolerance, he.starts)
    valid = ~he.degenerate[h[he.starts]]
    sil = front & back & valid
    if include_boundary:
        sil |= (he.sizes == 1) & front & valid
    return set(zip(he.lo[sil].tolist(), he.hi[sil].tolist(), strict=True))
