"""Tests for app.topology: adjacency buffers, welding, boundary/crease/silhouette edges."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # plain `pytest` from a clone that is not pip-installed
    sys.path.insert(0, str(ROOT))

from shaderplay import topology as topo  # noqa: E402

MODELS = ROOT.parent / "shared" / "models"
needs_models = pytest.mark.skipif(
    not MODELS.is_dir(),
    reason=f"test models folder {MODELS} is absent (only the shared workspace has ../shared/models)",
)


# --------------------------------------------------------------------------- mesh generators


def icosphere(subdivisions: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Closed, consistently CCW-wound unit icosphere built with numpy only."""
    t = (1.0 + 5**0.5) / 2.0
    v = np.array(
        [
            [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0],
            [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
            [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
        ],
        dtype=np.float64,
    )  # fmt: skip
    f = np.array(
        [
            [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
            [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
            [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
            [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
        ],
        dtype=np.int64,
    )  # fmt: skip
    verts = list(v / np.linalg.norm(v, axis=1, keepdims=True))

    def mid(cache: dict[tuple[int, int], int], i: int, j: int) -> int:
        key = (min(i, j), max(i, j))
        if key not in cache:
            m = verts[i] + verts[j]
            verts.append(m / np.linalg.norm(m))
            cache[key] = len(verts) - 1
        return cache[key]

    for _ in range(subdivisions):
        cache: dict[tuple[int, int], int] = {}
        nf = []
        for a, b, c in f.tolist():
            ab, bc, ca = mid(cache, a, b), mid(cache, b, c), mid(cache, c, a)
            nf += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        f = np.array(nf, dtype=np.int64)
    return np.array(verts), f


def grid(nx: int, ny: int, seam: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Open nx-by-ny quad grid in z=0 (CCW seen from +z); with seam, the middle column is duplicated like a UV seam."""
    xs, ys = np.meshgrid(
        np.arange(nx + 1, dtype=float), np.arange(ny + 1, dtype=float), indexing="ij"
    )
    pos = np.stack([xs, ys, np.zeros_like(xs)], -1).reshape(-1, 3)
    idx = np.arange((nx + 1) * (ny + 1)).reshape(nx + 1, ny + 1)
    if seam:
        cut = nx // 2
        dup = np.arange(len(pos), len(pos) + ny + 1)
        pos = np.concatenate([pos, pos[idx[cut]]])  # same positions, new indices
        idx_right = idx.copy()
        idx_right[cut] = dup
    faces = []
    for i in range(nx):
        for j in range(ny):
            ix = idx_right if seam and i >= nx // 2 else idx
            a, b, c, d = ix[i, j], ix[i + 1, j], ix[i + 1, j + 1], ix[i, j + 1]
            faces += [[a, b, c], [a, c, d]]
    return pos, np.array(faces, dtype=np.int64)


def torus(nu: int, nv: int) -> tuple[np.ndarray, np.ndarray]:
    """Closed torus with OBJ-style seams: the first row/column of vertices is duplicated at the end."""
    u = np.arange(nu + 1) * (2 * np.pi / nu)
    v = np.arange(nv + 1) * (2 * np.pi / nv)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    p = np.stack([(2 + np.cos(vv)) * np.cos(uu), (2 + np.cos(vv)) * np.sin(uu), np.sin(vv)], -1)
    p[-1] = p[0]  # exact copies, as an OBJ exporter writes them
    p[:, -1] = p[:, 0]
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    a, b = i * (nv + 1) + j, (i + 1) * (nv + 1) + j
    c, d = b + 1, a + 1
    f = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return p.reshape(-1, 3), f


def cube(split: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Unit cube, 12 CCW triangles; split gives 24 vertices (4 per side) like an OBJ with per-face normals."""
    c = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    quads = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    if not split:
        f = [[q[0], q[1], q[2]] for q in quads] + [[q[0], q[2], q[3]] for q in quads]
        return c, np.array(f, dtype=np.int64)
    pos, f = [], []
    for q in quads:
        base = len(pos)
        pos += [c[k] for k in q]
        f += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    return np.array(pos), np.array(f, dtype=np.int64)


def load(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Load a real test model unprocessed (seams and duplicates kept): shipped, or shared."""
    from tests.conftest import shared_model

    trimesh = pytest.importorskip("trimesh")
    m = trimesh.load(shared_model(name), process=False, force="mesh")
    return np.asarray(m.vertices), np.asarray(m.faces)


# --------------------------------------------------------------------------- invariants


def check_adjacency(
    adj: np.ndarray, boundary: np.ndarray, faces: np.ndarray, positions: np.ndarray
) -> None:
    """Structural checks shared by every mesh: shape, corners, validity, boundary convention, symmetry."""
    m = len(faces)
    assert adj.shape == (m, 6) and adj.dtype == np.uint32
    assert boundary.shape == (m, 3) and boundary.dtype == bool
    np.testing.assert_array_equal(adj[:, [0, 2, 4]], faces)
    assert adj.max() < len(positions)
    opp = faces[:, [2, 0, 1]]
    a = adj[:, [1, 3, 5]].astype(np.int64)
    # Boundary convention: open edge -> own opposite vertex.
    np.testing.assert_array_equal(a[boundary], opp[boundary])

    weld = topo.weld_map(positions)
    wf = weld[faces]
    # Every paired edge: the neighbour face holds the same welded edge and lists us back.
    edge_to_faces: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for fi, tri in enumerate(wf.tolist()):
        for k in range(3):
            e = (min(tri[k], tri[(k + 1) % 3]), max(tri[k], tri[(k + 1) % 3]))
            edge_to_faces.setdefault(e, []).append((fi, k))
    for e, users in edge_to_faces.items():
        if len(users) == 2 and e[0] != e[1]:
            (f0, k0), (f1, k1) = users
            assert not boundary[f0, k0] and not boundary[f1, k1]
            assert weld[a[f0, k0]] == wf[f1, (k1 + 2) % 3]  # we see their opposite vertex
            assert weld[a[f1, k1]] == wf[f0, (k0 + 2) % 3]  # and they see ours (symmetry)
        if len(users) == 1:
            f0, k0 = users[0]
            assert boundary[f0, k0]


def test_icosphere_closed_and_symmetric() -> None:
    pos, faces = icosphere(3)
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert not res.boundary.any()
    assert res.boundary_edges == res.nonmanifold_edges == res.inconsistent_pairs == 0
    assert res.welded_vertices == len(pos)
    assert topo.adjacency_indices(faces, pos).shape == (len(faces), 6)


def test_trimesh_icosphere_matches_face_adjacency() -> None:
    trimesh = pytest.importorskip("trimesh")
    m = trimesh.creation.icosphere(subdivisions=3)
    res = topo.build_adjacency(m.faces, m.vertices)
    check_adjacency(res.indices, res.boundary, np.asarray(m.faces), np.asarray(m.vertices))
    ours = {tuple(sorted(p)) for p in topo.edge_list(m.faces, m.vertices)[1].tolist()}
    theirs = {tuple(sorted(p)) for p in m.face_adjacency.tolist()}
    assert ours == theirs


def test_works_without_positions_on_index_topology() -> None:
    pos, faces = icosphere(1)
    np.testing.assert_array_equal(topo.adjacency_indices(faces), topo.adjacency_indices(faces, pos))


def test_grid_boundary_flags() -> None:
    pos, faces = grid(4, 3)
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert res.boundary_edges == 2 * (4 + 3)
    assert int(res.boundary.sum()) == 14
    b = topo.boundary_edges(faces, pos)
    assert len(b) == 14
    # Every boundary edge lies on the grid's outline.
    for i, j in b.tolist():
        p, q = pos[i], pos[j]
        on_x = p[0] == q[0] and p[0] in (0, 4)
        on_y = p[1] == q[1] and p[1] in (0, 3)
        assert on_x or on_y
    bits = topo.boundary_bits(res.boundary)
    assert bits.dtype == np.uint8 and bits.shape == (len(faces),)
    np.testing.assert_array_equal(
        (bits[:, None] >> np.arange(3)) & 1, res.boundary.astype(np.uint8)
    )


def test_cube_missing_face_has_square_hole() -> None:
    pos, faces = cube()
    faces = faces[[i for i in range(12) if i not in (0, 6)]]  # drop both triangles of side 0
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert res.boundary_edges == 4
    assert topo.as_edge_set(topo.boundary_edges(faces, pos)) == {(0, 1), (1, 3), (2, 3), (0, 2)}


def test_uv_seam_is_welded() -> None:
    pos, faces = grid(4, 3, seam=True)
    assert len(pos) == 5 * 4 + 4  # one duplicated column
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert res.boundary_edges == 14  # the seam is not an open edge
    unwelded = topo.build_adjacency(faces)  # index topology only: the seam opens up
    assert unwelded.boundary_edges == 14 + 2 * 3
    # Adjacency crosses the seam and still points at real vertices of the other side.
    weld = topo.weld_map(pos)
    seam_dups = np.arange(20, 24)
    assert np.all(weld[seam_dups] == np.arange(8, 12))  # column 2 of the 5x4 vertex grid
    left = [fi for fi, f in enumerate(faces.tolist()) if max(pos[f][:, 0]) <= 2]
    crossing = res.indices[left][:, [1, 3, 5]][~res.boundary[left]]
    assert np.any(crossing >= 20) or np.any(pos[crossing][:, 0] > 2)


def test_torus_with_seams_is_closed() -> None:
    pos, faces = torus(24, 12)
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert res.boundary_edges == 0
    assert res.welded_vertices == 24 * 12


def test_weld_map_tolerance_and_negative_zero() -> None:
    pos = np.array([[0.0, 0, 0], [-0.0, 0, 0], [1, 1, 1], [1 + 1e-9, 1, 1], [2, 2, 2]])
    np.testing.assert_array_equal(topo.weld_map(pos), [0, 0, 2, 3, 4])
    np.testing.assert_array_equal(topo.weld_map(pos, tol=1e-6), [0, 0, 2, 2, 4])
    np.testing.assert_array_equal(topo.weld_map(pos.astype(np.float32)), [0, 0, 2, 2, 4])


def test_weld_hash_collision_falls_back_to_lexsort(monkeypatch: pytest.MonkeyPatch) -> None:
    pos, faces = torus(12, 6)
    expected = topo.weld_map(pos)
    monkeypatch.setattr(topo, "_mix64", lambda x: x.fill(0))  # every row collides
    np.testing.assert_array_equal(topo.weld_map(pos), expected)
    assert topo.build_adjacency(faces, pos).boundary_edges == 0


def test_nonmanifold_edge_is_paired_deterministically() -> None:
    # Three fins sharing edge (0, 1).
    pos = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]], dtype=float)
    faces = np.array([[0, 1, 2], [1, 0, 3], [1, 0, 4]])
    res = topo.build_adjacency(faces, pos)
    assert res.nonmanifold_edges == 1
    again = topo.build_adjacency(faces.copy(), pos.copy())
    np.testing.assert_array_equal(res.indices, again.indices)
    # Face 0 (forward) pairs with the first backward face (1); face 2 is left open on that edge.
    assert res.indices[0, 1] == 3 and res.indices[1, 1] == 2
    assert res.boundary[2, 0] and res.indices[2, 1] == 4
    check_adjacency(res.indices, res.boundary, faces, pos)


def test_inconsistent_winding_still_pairs() -> None:
    pos = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 1, 3]])  # both run 0->1
    res = topo.build_adjacency(faces, pos)
    assert res.inconsistent_pairs == 1 and not res.boundary[:, 0].any()
    assert res.indices[0, 1] == 3 and res.indices[1, 1] == 2


def test_degenerate_face_edges_are_open() -> None:
    pos = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 3, 1]])  # 0 and 3 weld: face 1 is a sliver
    res = topo.build_adjacency(faces, pos)
    assert res.degenerate_edges == 1
    assert res.boundary[1, 0]


def test_empty_mesh() -> None:
    res = topo.build_adjacency(np.zeros((0, 3), np.int64), np.zeros((0, 3)))
    assert res.indices.shape == (0, 6)
    assert topo.edge_list(np.zeros((0, 3), np.int64))[0].shape == (0, 2)
    assert topo.silhouette_edges(np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.ones(3)) == set()
    cached = topo.cached_adjacency(
        "empty", np.zeros((0, 3), np.uint32), np.zeros((0, 3), np.float32)
    )
    assert cached.indices.shape == (0, 6)


def test_float32_uint32_mesh_like_app_meshes() -> None:
    pos, faces = torus(20, 10)
    res = topo.build_adjacency(faces.astype(np.uint32), pos.astype(np.float32))
    assert res.boundary_edges == 0
    np.testing.assert_array_equal(res.indices, topo.adjacency_indices(faces, pos))


def test_cache_hits_and_is_read_only() -> None:
    topo.clear_adjacency_cache()
    pos, faces = icosphere(2)
    a = topo.cached_adjacency("ico", faces, pos)
    b = topo.cached_adjacency("ico", faces.copy(), pos.copy())
    assert a is b
    with pytest.raises(ValueError):
        a.indices[0, 0] = 1
    moved = pos.copy()
    moved[0] += 1.0  # positions change the welding, so they are part of the key
    assert topo.cached_adjacency("ico", faces, moved) is not a


def test_face_helpers() -> None:
    pos = np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0]], dtype=float)
    faces = np.array([[0, 1, 2]])
    np.testing.assert_allclose(topo.face_normals(pos, faces), [[0, 0, 1]])
    np.testing.assert_allclose(topo.face_areas(pos, faces), [2.0])
    np.testing.assert_allclose(topo.face_centroids(pos, faces), [[2 / 3, 2 / 3, 0]])


def test_edge_list_closed_mesh_counts() -> None:
    pos, faces = icosphere(2)
    edges, ef = topo.edge_list(faces, pos)
    assert len(edges) == len(faces) * 3 // 2
    assert np.all(edges[:, 0] < edges[:, 1]) and np.all(ef >= 0)
    assert np.all(np.diff(edges[:, 0]) >= 0)


# --------------------------------------------------------------------------- creases and silhouettes


@pytest.mark.parametrize("split", [False, True])
def test_cube_creases(split: bool) -> None:
    pos, faces = cube(split)
    assert len(topo.crease_edges(pos, faces, 30.0)) == 12
    assert len(topo.crease_edges(pos, faces, 95.0)) == 0
    assert len(topo.edge_list(faces, pos)[0]) == 18


def brute_silhouette(
    pos: np.ndarray, faces: np.ndarray, eye: np.ndarray, tolerance: float = 0.0
) -> set[tuple[int, int]]:
    """Per-edge Python reference of the front/back silhouette test (welded indices)."""
    weld = topo.weld_map(pos)
    users: dict[tuple[int, int], list[int]] = {}
    for fi, tri in enumerate(faces.tolist()):
        w = [int(weld[v]) for v in tri]
        for k in range(3):
            e = (min(w[k], w[(k + 1) % 3]), max(w[k], w[(k + 1) % 3]))
            users.setdefault(e, []).append(fi)
    out = set()
    for (i, _j), fs in users.items():
        signs = []
        for fi in fs:
            a, b, c = (pos[v] for v in faces[fi])
            n = np.cross(b - a, c - a)
            n = n / np.linalg.norm(n)
            signs.append(float(np.dot(eye - pos[i], n)))
        if any(s > tolerance for s in signs) and any(s < -tolerance for s in signs):
            out.add((i, _j))
    return out


@pytest.mark.parametrize("eye", [[3.0, 0.5, 0.2], [0.1, -4.0, 2.0], [0.0, 0.0, 1.5]])
def test_silhouette_matches_brute_force(eye: list[float]) -> None:
    pos, faces = torus(16, 8)
    e = np.array(eye)
    got = topo.silhouette_edges(pos, faces, e)
    assert got == brute_silhouette(pos, faces, e)
    assert got  # a torus always has a silhouette from these points
    assert topo.silhouette_edges(pos, faces, e, tolerance=0.05) == brute_silhouette(
        pos, faces, e, 0.05
    )


def test_silhouette_of_sphere_is_a_closed_loop() -> None:
    pos, faces = icosphere(3)
    sil = topo.silhouette_edges(pos, faces, np.array([0.0, 0.0, 5.0]))
    deg: dict[int, int] = {}
    for i, j in sil:
        deg[i] = deg.get(i, 0) + 1
        deg[j] = deg.get(j, 0) + 1
    assert sil and all(d % 2 == 0 for d in deg.values())


def test_silhouette_boundary_option() -> None:
    pos, faces = grid(2, 2)
    eye = np.array([1.0, 1.0, 5.0])  # everything front-facing
    assert topo.silhouette_edges(pos, faces, eye) == set()
    with_b = topo.silhouette_edges(pos, faces, eye, include_boundary=True)
    assert with_b == topo.as_edge_set(topo.boundary_edges(faces, pos))
    assert topo.silhouette_edges(pos, faces, -eye, include_boundary=True) == set()


def test_gs_view_of_boundary_is_flipped_face() -> None:
    """The neighbour a GS reconstructs as (v1, v0, a01) is the face reversed on open edges."""
    pos, faces = grid(1, 1)
    adj = topo.adjacency_indices(faces, pos).astype(np.int64)
    for row in adj:
        v = pos[row]
        n = np.cross(v[2] - v[0], v[4] - v[0])
        for c0, ca, c1 in ((0, 1, 2), (2, 3, 4), (4, 5, 0)):
            n_adj = np.cross(v[c0] - v[c1], v[ca] - v[c1])
            if row[ca] == row[(c1 + 2) % 6]:  # v_id test from the module docstring
                np.testing.assert_allclose(n_adj, -n)
            else:
                np.testing.assert_allclose(n_adj, n)  # flat grid: real neighbour is coplanar


# --------------------------------------------------------------------------- real models


def test_spot_seams_weld_closed() -> None:
    pos, faces = load("spot.obj")
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert len(np.unique(pos, axis=0)) < len(pos)  # the file really has seams
    assert topo.build_adjacency(faces).boundary_edges > 0  # which index topology sees as holes
    assert res.boundary_edges == 0 and res.nonmanifold_edges == 0


@needs_models
def test_teapot_open_boundaries() -> None:
    pos, faces = load("teapot.obj")
    res = topo.build_adjacency(faces, pos)
    check_adjacency(res.indices, res.boundary, faces, pos)
    assert res.boundary_edges > 0
    assert len(topo.boundary_edges(faces, pos)) == res.boundary_edges


@needs_models
def test_bunny_holes_and_cache() -> None:
    pos, faces = load("stanford-bunny.obj")
    assert len(faces) > 69_000
    topo.clear_adjacency_cache()
    res = topo.cached_adjacency("bunny", faces, pos)
    assert topo.cached_adjacency("bunny", faces, pos) is res
    assert 0 < res.boundary_edges < 1000
    check_adjacency(res.indices, res.boundary, faces, pos)


@needs_models
def test_fandisk_creases() -> None:
    pos, faces = load("fandisk.obj")
    res = topo.build_adjacency(faces, pos)
    assert res.boundary_edges == 0
    creases = topo.crease_edges(pos, faces, 30.0)
    assert 100 < len(creases) < len(faces) // 4  # sharp CAD features, not the whole mesh
    assert len(topo.crease_edges(pos, faces, 10.0)) >= len(creases)


@pytest.mark.parametrize(
    "name", ["spot.obj", "teapot.obj", "fandisk.obj", "cow.obj", "suzanne.obj"]
)
def test_models_silhouette_vs_brute_force(name: str) -> None:
    """The silhouette edges of a real mesh from one eye equal a brute-force pass over every
    edge's faces. Slow on purpose (2-5 s for fandisk): the brute force is plain Python over all of
    the mesh's edges."""
    pos, faces = load(name)
    centre = (pos.min(0) + pos.max(0)) / 2
    eye = centre + np.array([0.3, 0.4, 1.0]) * 3 * np.ptp(pos, axis=0).max()
    assert topo.silhouette_edges(pos, faces, eye) == brute_silhouette(pos, faces, eye)


# --------------------------------------------------------------------------- GL round trip (llvmpipe is enough)

GS_VERT = """
#version 330
in vec3 in_pos;
out vec3 v_pos;
flat out int v_id;
void main() { v_pos = in_pos; v_id = gl_VertexID; gl_Position = vec4(in_pos, 1.0); }
"""

GS_GEOM = """
#version 330
layout(triangles_adjacency) in;
layout(points, max_vertices = 3) out;
in vec3 v_pos[];
flat in int v_id[];
uniform vec3 eye;
uniform int mode;  // 0: silhouette edges of front faces, 1: per-edge boundary test
flat out ivec3 rec;
void main() {
    vec3 n = cross(v_pos[2] - v_pos[0], v_pos[4] - v_pos[0]);
    bool front = dot(eye - v_pos[0], n) > 0.0;
    for (int k = 0; k < 3; ++k) {
        int c0 = 2 * k, ca = 2 * k + 1, c1 = (2 * k + 2) % 6, opp = (2 * k + 4) % 6;
        bool open_edge = v_id[ca] == v_id[opp];  // the documented boundary test
        if (mode == 1) { rec = ivec3(gl_PrimitiveIDIn, k, open_edge ? 1 : 0); EmitVertex(); continue; }
        vec3 n_adj = cross(v_pos[c0] - v_pos[c1], v_pos[ca] - v_pos[c1]);  // neighbour (v1, v0, a)
        if (front && dot(eye - v_pos[c0], n_adj) < 0.0) { rec = ivec3(v_id[c0], v_id[c1], 0); EmitVertex(); }
    }
}
"""


def gl_context():
    """A headless GL 3.3+ context, or skip."""
    moderngl = pytest.importorskip("moderngl")
    for kw in ({"backend": "egl"}, {}):
        try:
            return moderngl, moderngl.create_standalone_context(require=330, **kw)
        except Exception:  # noqa: BLE001, PERF203 - any backend failure means "no GL here"
            continue
    pytest.skip("no headless OpenGL 3.3 context (EGL/osmesa) available")


def run_gs(pos: np.ndarray, faces: np.ndarray, eye: np.ndarray, mode: int) -> np.ndarray:
    """Feed the adjacency buffer through a real geometry shader and read back its records."""
    moderngl, ctx = gl_context()
    adj = topo.adjacency_indices(faces, pos)
    ctx.simple_framebuffer((4, 4)).use()  # surfaceless EGL has no default framebuffer
    prog = ctx.program(vertex_shader=GS_VERT, geometry_shader=GS_GEOM, varyings=["rec"])
    prog["eye"].value = tuple(float(x) for x in eye)
    prog["mode"].value = mode
    vbo = ctx.buffer(pos.astype("f4").tobytes())
    ibo = ctx.buffer(np.ascontiguousarray(adj).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f", "in_pos")], index_buffer=ibo, index_element_size=4)
    out = ctx.buffer(reserve=len(faces) * 3 * 12)
    query = ctx.query(primitives=True)
    with query:
        vao.transform(out, mode=moderngl.TRIANGLES_ADJACENCY, vertices=adj.size)
    recs = np.frombuffer(out.read(), dtype=np.int32).reshape(-1, 3)[: query.primitives]
    ctx.release()
    return recs


def open_torus() -> tuple[np.ndarray, np.ndarray]:
    """Torus with a band of faces removed, so it has boundaries, seams and silhouettes."""
    pos, faces = torus(32, 16)
    keep = np.ones(len(faces), bool)
    half = len(faces) // 2
    for base in (0, half):  # both triangles of quads in rows i = 3..5
        keep[base + 3 * 16 : base + 6 * 16] = False
    return pos, faces[keep]


def test_gs_boundary_test_matches_mask() -> None:
    pos, faces = open_torus()
    res = topo.build_adjacency(faces, pos)
    assert res.boundary_edges > 0
    recs = run_gs(pos, faces, np.zeros(3), mode=1)
    assert len(recs) == 3 * len(faces)
    got = np.zeros((len(faces), 3), bool)
    got[recs[:, 0], recs[:, 1]] = recs[:, 2] == 1
    np.testing.assert_array_equal(got, res.boundary)


@pytest.mark.parametrize("eye", [[6.0, 1.0, 2.0], [0.5, -5.0, 3.0]])
def test_gs_silhouette_matches_cpu_reference(eye: list[float]) -> None:
    pos, faces = open_torus()
    e = np.array(eye)
    recs = run_gs(pos, faces, e, mode=0)
    weld = topo.weld_map(pos)
    gpu = topo.as_edge_set(weld[recs[:, :2]])
    assert len(gpu) == len(recs)  # each silhouette edge emitted once (by its front face)
    strict = topo.silhouette_edges(pos, faces, e, 1e-4, include_boundary=True)
    loose = topo.silhouette_edges(pos, faces, e, -1e-4, include_boundary=True)
    assert strict <= gpu <= loose  # float32 GPU vs float64 CPU, up to near-tangent faces
    assert any(b in gpu for b in topo.as_edge_set(topo.boundary_edges(faces, pos)))
