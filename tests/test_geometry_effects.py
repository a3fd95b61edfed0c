"""Geometry-shader effects against exact CPU geometry: silhouette edges (transform feedback vs
app.topology), hedgehog endpoints, shrunk triangles, and the GS output limits of every effect."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from shaderplay import topology as topo
from shaderplay.meshes import Mesh, get_mesh, vertex_normals
from shaderplay.registry import discover
from shaderplay.renderer import Frame
from shaderplay.scene import Camera, Scene
from shaderplay.shaders import GLSL_DIR, preprocess

from tests.conftest import ROOT, shared_model

SIZE = (64, 64)
#: candidate cameras (yaw, pitch, distance); the first "generic" one for a mesh is used
EYES = [(31.7, 23.3, 3.3), (-57.1, 12.9, 2.9), (141.3, -33.7, 3.7), (77.7, 51.1, 4.1),
        (-122.9, -8.3, 3.1)]


# --------------------------------------------------------------------------- helpers


def make_mesh(name: str, positions: np.ndarray, faces: np.ndarray) -> Mesh:
    """A Mesh from arrays (area-weighted vertex normals)."""
    p = np.ascontiguousarray(positions, np.float32)
    f = np.ascontiguousarray(faces, np.uint32)
    return Mesh(name, p, vertex_normals(p, f), f)


def perturbed_sphere() -> Mesh:
    """The built-in UV sphere (seams, poles) with a smooth radial bump field of the position."""
    m = get_mesh("sphere")
    p = m.positions.astype(np.float64)
    r = 1.0 + 0.08 * np.sin(5.0 * p[:, 0] + 1.0) * np.cos(4.0 * p[:, 1]) \
        + 0.05 * np.sin(7.0 * p[:, 2] + 2.0 * p[:, 0])
    return make_mesh("perturbed-sphere", p * r[:, None], m.faces)


def frame_for(session, effect: str, mesh: Mesh, values: dict | None = None,
              eye: tuple[float, float, float] = EYES[0], time: float = 0.0) -> Frame:
    """A Frame of ``effect`` on ``mesh`` as the renderer would build it (uniforms, buffers)."""
    rt = session.runtime(effect)
    vals = rt.schema.defaults()
    vals.update(values or {})
    r = session.renderer
    scene = Scene(camera=Camera(yaw=eye[0], pitch=eye[1], distance=eye[2]))
    return Frame(r, rt, vals, r.gpu_mesh(mesh), scene, SIZE, time, r.output_target(SIZE))


def eye_object(frame: Frame) -> np.ndarray:
    return (np.linalg.inv(frame.model) @ np.append(frame.eye_world, 1.0))[:3]


def margin(mesh: Mesh, eye: np.ndarray, tolerance: float = 0.0) -> float:
    """Smallest |e.n -+ tolerance| over non-degenerate faces: how far from a facing tie."""
    p = mesh.positions.astype(np.float64)
    n = topo.face_normals(p, mesh.faces)
    ok = np.linalg.norm(n, axis=1) > 0
    s = np.einsum("ij,ij->i", eye - p[mesh.faces[:, 0]], n)[ok]
    return float(min(np.abs(s - tolerance).min(), np.abs(s + tolerance).min()))


def generic_frame(session, mesh: Mesh, values: dict, tolerance: float = 0.0) -> Frame:
    """The first candidate camera for which no face is within 1e-5 of a facing tie.

    The GPU's float32 e.n is off by about 1e-6 here (|e| ~ 3, normals of small faces), so a
    camera with every face at least 1e-5 from a tie classifies every face as the CPU does.
    """
    for eye in EYES:
        fr = frame_for(session, "silhouette", mesh, values, eye)
        if margin(mesh, eye_object(fr), tolerance) > 1e-5:
            return fr
    pytest.fail(f"no generic camera for {mesh.name}")


def gpu_edges(frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    """Captured (welded, sorted) edge endpoints (K, 2) and kinds (K,) from the capture program."""
    # no crease noise floor (the effect's render sets one per mesh): said, not left unset
    data, n = frame.capture_mesh("capture", "adjacency", record_bytes=16,
                                 uniforms={"u_crease_floor": 0.0})
    rec = np.frombuffer(data, np.int32).reshape(-1, 4)[:n]
    weld = topo.weld_map(frame.mesh.mesh.positions)
    return np.sort(weld[rec[:, :2]], axis=1), rec[:, 2]


def edge_set(e: np.ndarray) -> set[tuple[int, int]]:
    return set(map(tuple, e.tolist()))


def check_once(edges: np.ndarray) -> set[tuple[int, int]]:
    """The set of edges, asserting that none was emitted twice."""
    s = edge_set(edges)
    assert len(s) == len(edges), f"{len(edges) - len(s)} edges emitted more than once"
    return s


SIL, CREASE, BOUNDARY = 1, 2, 3
PLAIN = {"creases": False, "boundaries": False, "tolerance": 0.0}


# --------------------------------------------------------------------------- silhouette


def _silhouette_case(session, mesh: Mesh, tolerance: float = 0.0) -> None:
    fr = generic_frame(session, mesh, {**PLAIN, "tolerance": tolerance}, tolerance)
    edges, kinds = gpu_edges(fr)
    assert (kinds == SIL).all()
    gpu = check_once(edges)
    cpu = topo.silhouette_edges(mesh.positions, mesh.faces, eye_object(fr), -tolerance)
    assert cpu, "the camera sees no silhouette"
    assert gpu ^ cpu == set(), f"{len(gpu - cpu)} extra, {len(cpu - gpu)} missing"


def test_silhouette_perturbed_sphere(session) -> None:
    _silhouette_case(session, perturbed_sphere())


def test_silhouette_torus(session) -> None:
    _silhouette_case(session, get_mesh("torus"))


def test_silhouette_tolerance_thickens(session) -> None:
    mesh = get_mesh("torus")
    _silhouette_case(session, mesh, tolerance=0.05)
    fr0 = generic_frame(session, mesh, PLAIN, 0.05)
    fr1 = frame_for(session, "silhouette", mesh, {**PLAIN, "tolerance": 0.05},
                    (fr0.scene.camera.yaw, fr0.scene.camera.pitch, fr0.scene.camera.distance))
    assert len(gpu_edges(fr1)[0]) > 1.5 * len(gpu_edges(fr0)[0])


@pytest.mark.parametrize("name", ["spot.obj", "cow.obj", "fandisk.obj"])
def test_silhouette_real_models(session, name: str) -> None:
    """Closed models with UV seams (spot, cow) and CAD creases (fandisk)."""
    _silhouette_case(session, session.mesh(str(shared_model(name))))


@pytest.mark.parametrize("name", ["teapot.obj", "stanford-bunny.obj"])
def test_silhouette_and_boundaries_of_open_models(session, name: str) -> None:
    mesh = session.mesh(str(shared_model(name)))
    fr = generic_frame(session, mesh, {**PLAIN, "boundaries": True})
    edges, kinds = gpu_edges(fr)
    check_once(edges)
    eye = eye_object(fr)
    assert edge_set(edges[kinds == SIL]) == topo.silhouette_edges(mesh.positions, mesh.faces, eye)
    assert edge_set(edges[kinds == BOUNDARY]) == \
        topo.as_edge_set(topo.boundary_edges(mesh.faces, mesh.positions))
    off = frame_for(session, "silhouette", mesh, PLAIN, (fr.scene.camera.yaw,
                    fr.scene.camera.pitch, fr.scene.camera.distance))
    assert (gpu_edges(off)[1] == SIL).all()


def test_creases_of_fandisk(session) -> None:
    mesh = session.mesh(str(shared_model("fandisk.obj")))
    angle = 35.0
    fr = generic_frame(session, mesh, {**PLAIN, "creases": True, "crease_angle": angle})
    edges, kinds = gpu_edges(fr)
    check_once(edges)
    sil = topo.silhouette_edges(mesh.positions, mesh.faces, eye_object(fr))
    creases = topo.as_edge_set(topo.crease_edges(mesh.positions, mesh.faces, angle))
    assert edge_set(edges[kinds == SIL]) == sil
    assert edge_set(edges[kinds == CREASE]) == creases - sil
    assert len(creases) > 100


def test_silhouette_renders_lines(session) -> None:
    """The line colour really reaches the image (lines not buried by the base pass)."""
    white = {"line_color": (1.0, 0.0, 1.0), "thickness": 3.0}
    img = session.render_array("silhouette", white, mesh="sphere", size=(128, 128))
    magenta = (img[..., 0] > 200) & (img[..., 1] < 60) & (img[..., 2] > 200)
    assert magenta.sum() > 200
    plain = session.render_array("silhouette", {**white, "thickness": 0.0}, mesh="sphere",
                                 size=(128, 128))
    assert ((plain[..., 0] > 200) & (plain[..., 1] < 60)).sum() == 0


def test_silhouette_composes_another_effect(session) -> None:
    brick = session.render_array("brick", mesh="sphere", size=(96, 96)).astype(int)
    comp = session.render_array("silhouette", {"base": "brick", "thickness": 0.0},
                                mesh="sphere", size=(96, 96)).astype(int)
    assert np.abs(brick - comp).max() <= 1


# --------------------------------------------------------------------------- hedgehog


def hedgehog_records(frame: Frame, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    mode = "points" if kind == "vertex" else "triangles"
    data, n = frame.capture_mesh(f"{kind}_capture", mode, record_bytes=28)
    raw = np.frombuffer(data, np.uint8).reshape(-1, 28)[:n]
    ab = raw[:, :24].copy().view(np.float32).reshape(n, 2, 3).astype(np.float64)
    prim = raw[:, 24:].copy().view(np.int32).ravel()
    return ab[:, 0], ab[:, 1], prim


@pytest.mark.parametrize("unit", ["object", "mesh_fraction"])
def test_hedgehog_vertex_lines(session, unit: str) -> None:
    mesh = perturbed_sphere()
    length = 0.13
    fr = frame_for(session, "hedgehog", mesh, {"length": length, "length_unit": unit})
    a, b, prim = hedgehog_records(fr, "vertex")
    assert len(a) == mesh.vertex_count
    np.testing.assert_array_equal(prim, np.arange(mesh.vertex_count))
    p = mesh.positions.astype(np.float64)
    n = mesh.normals / np.linalg.norm(mesh.normals, axis=1, keepdims=True)
    big_l = length * (mesh.radius() if unit == "mesh_fraction" else 1.0)
    np.testing.assert_allclose(a, p, atol=1e-6)
    np.testing.assert_allclose(b, p + big_l * n, atol=1e-5)


def test_hedgehog_face_lines(session) -> None:
    mesh = session.mesh(str(shared_model("spot.obj")))
    fr = frame_for(session, "hedgehog", mesh, {"length": 0.2})
    a, b, prim = hedgehog_records(fr, "face")
    assert len(a) == mesh.face_count
    np.testing.assert_array_equal(prim, np.arange(mesh.face_count))
    c = topo.face_centroids(mesh.positions, mesh.faces)
    n = topo.face_normals(mesh.positions, mesh.faces)
    np.testing.assert_allclose(a, c, atol=1e-6)
    np.testing.assert_allclose(b, c + 0.2 * n, atol=1e-5)


@pytest.mark.parametrize("every", [3, 50])
def test_hedgehog_every_nth(session, every: int) -> None:
    mesh = get_mesh("torus")
    fr = frame_for(session, "hedgehog", mesh, {"every": every})
    for kind, count in (("vertex", mesh.vertex_count), ("face", mesh.face_count)):
        _, _, prim = hedgehog_records(fr, kind)
        np.testing.assert_array_equal(prim, np.arange(0, count, every))


# --------------------------------------------------------------------------- shrink


def shrink_triangles(frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    data, n = frame.capture_mesh("capture", "triangles", record_bytes=16,
                                 max_records=3 * frame.mesh.mesh.face_count)
    raw = np.frombuffer(data, np.uint8).reshape(-1, 16)[: 3 * n]
    pos = raw[:, :12].copy().view(np.float32).reshape(n, 3, 3).astype(np.float64)
    prim = raw[::3, 12:].copy().view(np.int32).ravel()
    return pos, prim


@pytest.mark.parametrize("s", [0.05, 0.35, 0.8, 1.0])
def test_shrink_centroid_and_area(session, s: float) -> None:
    mesh = session.mesh("torus")
    tri, prim = shrink_triangles(frame_for(session, "shrink", mesh, {"shrink": s}))
    assert len(tri) == mesh.face_count
    np.testing.assert_array_equal(prim, np.arange(mesh.face_count))
    orig = mesh.positions.astype(np.float64)[mesh.faces]
    np.testing.assert_allclose(tri.mean(1), orig.mean(1), atol=1e-6)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    np.testing.assert_allclose(area, s * s * topo.face_areas(mesh.positions, mesh.faces),
                               rtol=1e-4, atol=1e-9)


def test_shrink_animation(session) -> None:
    mesh = session.mesh("torus")
    vals = {"animate": True, "shrink": 0.9, "min_shrink": 0.3, "speed": 0.5}
    orig = mesh.positions.astype(np.float64)[mesh.faces]
    areas = topo.face_areas(mesh.positions, mesh.faces)
    for t in (0.0, 0.4, 1.0):
        tri, _ = shrink_triangles(frame_for(session, "shrink", mesh, vals, time=t))
        s = 0.3 + 0.6 * (0.5 + 0.5 * math.cos(2 * math.pi * 0.5 * t))
        area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        np.testing.assert_allclose(tri.mean(1), orig.mean(1), atol=1e-6)
        np.testing.assert_allclose(area, s * s * areas, rtol=1e-4, atol=1e-9)


# --------------------------------------------------------------------------- static GS limits

#: GL 4.x guaranteed minima (MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS, ..._OUTPUT_COMPONENTS,
#: MAX_GEOMETRY_OUTPUT_VERTICES): what every driver must accept, llvmpipe allows more.
MAX_TOTAL, MAX_PER_VERTEX, MAX_VERTICES = 1024, 128, 256
_COMPONENTS = {"float": 1, "int": 1, "uint": 1, "bool": 1, "double": 2,
               **{f"{p}vec{n}": n for p in ("", "i", "u", "b") for n in (2, 3, 4)},
               **{f"dvec{n}": 2 * n for n in (2, 3, 4)},
               **{f"mat{n}": n * n for n in (2, 3, 4)}}
_BUILTIN_OUT = {"gl_Position": 4, "gl_PointSize": 1, "gl_Layer": 1, "gl_ViewportIndex": 1,
                "gl_PrimitiveID": 1}
_OUT_RE = re.compile(r"^\s*(?:layout\s*\([^)]*\)\s*)?(?:(?:flat|smooth|noperspective|invariant|"
                     r"centroid|sample)\s+)*out\s+(\w+)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?\s*;", re.M)
_MAXV_RE = re.compile(r"layout\s*\([^)]*max_vertices\s*=\s*(\d+)")


def strip_comments(text: str) -> str:
    return re.sub(r"//[^\n]*", "", re.sub(r"/\*.*?\*/", "", text, flags=re.S))


def active_text(text: str) -> str:
    """Drop lines in inactive #ifdef/#ifndef/#else branches (the defines are in the text)."""
    defined = set(re.findall(r"^\s*#\s*define\s+(\w+)", text, re.M))
    out, stack = [], []
    for line in text.splitlines():
        m = re.match(r"\s*#\s*(ifdef|ifndef|if|else|endif)\b\s*(\w*)", line)
        if m:
            kind, name = m.groups()
            if kind in ("ifdef", "ifndef"):
                stack.append((name in defined) == (kind == "ifdef"))
            elif kind == "if":
                stack.append(True)
            elif kind == "else":
                stack[-1] = not stack[-1]
            else:
                stack.pop()
            continue
        if all(stack):
            out.append(line)
    return "\n".join(out)


def gs_budget(text: str) -> tuple[int, int]:
    """(max_vertices, output components per vertex) of a preprocessed geometry shader."""
    t = active_text(strip_comments(text))
    maxv = [int(v) for v in _MAXV_RE.findall(t)]
    assert len(maxv) == 1, f"expected one max_vertices layout, found {maxv}"
    per_vertex = 0
    for typ, _name, arr in _OUT_RE.findall(t):
        assert typ in _COMPONENTS, f"unknown output type {typ}"
        per_vertex += _COMPONENTS[typ] * (int(arr) if arr else 1)
    assert not re.search(r"^\s*out\s+\w+\s*\{", t, re.M), "output blocks not handled"
    per_vertex += sum(c for b, c in _BUILTIN_OUT.items() if re.search(rf"\b{b}\s*=", t))
    return maxv[0], per_vertex


def all_geometry_shaders() -> list[tuple[str, str]]:
    """(label, preprocessed text) of every program's geometry stage in every discovered effect."""
    reg = discover(entry_points=False)
    out = []
    for name, cls in reg.load_all().items():
        if isinstance(cls, str):
            continue
        folder = reg.entry(name).folder
        for pname, spec in cls.programs.items():
            if spec.geometry:
                path = folder / spec.geometry
                path = path if path.exists() else GLSL_DIR / spec.geometry
                out.append((f"{name}.{pname}", preprocess(path, dict(spec.defines),
                                                          [folder]).text))
    for path in sorted([*GLSL_DIR.glob("*.geom"), *(ROOT / "benchmarks").rglob("*.geom")]):
        out.append((path.name, preprocess(path).text))
    return out


def test_budget_parser_counts_outputs() -> None:
    src = ("#version 410\n#define A 1\nlayout(points) in;\nlayout(triangle_strip, max_vertices"
           " = 7) out;\n#ifdef A\nflat out ivec4 x;\n#else\nout mat4 y;\n#endif\n"
           "noperspective out vec2 z[2]; // out vec4 w;\nvoid main() { gl_Position = vec4(0); }\n")
    assert gs_budget(src) == (7, 4 + 4 + 4)


def test_geometry_shaders_fit_the_guaranteed_output_limits() -> None:
    shaders = all_geometry_shaders()
    assert {"silhouette.lines", "hedgehog.face_lines", "shrink.main"} <= {n for n, _ in shaders}
    over = []
    for label, text in shaders:
        maxv, comps = gs_budget(text)
        if maxv * comps > MAX_TOTAL or comps > MAX_PER_VERTEX or maxv > MAX_VERTICES:
            over.append(f"{label}: max_vertices {maxv} x {comps} components = {maxv * comps}")
    assert not over, "geometry shaders beyond the GL minimum limits: " + "; ".join(over)


def test_hedgehog_every_auto_keeps_dense_meshes_readable(session) -> None:
    """every = 0 (the default) draws about AUTO_LINES lines of each kind: every line on the
    built-ins, every n-th on a dense mesh (the same pixels as choosing that n by hand)."""
    import importlib.util

    from shaderplay.meshes import sphere

    spec = importlib.util.spec_from_file_location("hedgehog_fx",
                                                  ROOT / "effects" / "hedgehog" / "effect.py")
    fx = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fx)
    assert fx.auto_every(0, 4753) == 2 and fx.auto_every(0, 1200) == 1
    assert fx.auto_every(0, 34834) == 12 and fx.auto_every(5, 34834) == 5
    dense = sphere(160, 320)
    session.meshes["dense-sphere"] = dense
    n = fx.auto_every(0, dense.vertex_count)
    assert n > 10
    auto = session.render_array("hedgehog", {}, mesh="dense-sphere", size=(128, 128))
    manual = session.render_array("hedgehog", {"every": n}, mesh="dense-sphere", size=(128, 128))
    every1 = session.render_array("hedgehog", {"every": 1}, mesh="dense-sphere", size=(128, 128))
    assert np.array_equal(auto, manual) and not np.array_equal(auto, every1)


@pytest.mark.parametrize("mirror", [1.0, -1.0])  # mirrored: the other face owns the edge
def test_silhouette_tie_rule_an_edge_on_face_is_neither_front_nor_back(session, mirror) -> None:
    """The tie rule, pinned (issue 14: the other tests keep every face away from a tie): a face
    seen exactly edge-on (e.n == 0 in float32 too: it lies in y = 0, the eye at pitch 0) is
    neither front- nor back-facing, so its edges with a back- or front-facing neighbour are not
    silhouettes -- on the GPU and in the CPU reference alike. Off the tie, they are."""
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 1], [0.5, -1, 0.5], [0.5, 1, 0.5]], np.float64)
    v[:, 0] *= mirror
    faces = np.array([[0, 1, 2], [1, 0, 3], [2, 1, 4]])  # B (in y = 0), A below, C above
    mesh = make_mesh("tie", v, faces)
    for yaw in np.arange(0.0, 360.0, 15.0):
        fr = frame_for(session, "silhouette", mesh, PLAIN, (yaw, 0.0, 3.0))
        eye = eye_object(fr)
        n = topo.face_normals(v, faces)
        s = np.einsum("ij,ij->i", eye - v[faces[:, 0]], n)
        if eye[1] == 0.0 and s[1] < -0.05 and abs(s[2]) > 0.05:
            break
    else:
        pytest.fail("no camera with face B exactly edge-on and face A back-facing")
    assert s[0] == 0.0  # B exactly on the tie
    edges, _ = gpu_edges(fr)
    assert edge_set(edges) == set() == topo.silhouette_edges(mesh.positions, mesh.faces, eye)
    # a hair above the tie, B faces the eye or away from it: the same edges become silhouettes
    off = frame_for(session, "silhouette", mesh, PLAIN, (yaw, -0.5 * mirror, 3.0))  # B: front
    eye_off = eye_object(off)
    cpu_off = topo.silhouette_edges(mesh.positions, mesh.faces, eye_off)
    assert cpu_off and edge_set(gpu_edges(off)[0]) == cpu_off
