"""warped-noise's contraction towards the polyline, measured against a numpy reference of the
map (effects/warped-noise/warped.glsl, contract()): the GPU map equals it, its Jacobian is
well-conditioned everywhere (determinant and singular values bounded, on the reference and on
finite differences of the GPU's displaced coordinates, near vertices and ends included), and the
rendered noise shows no starburst around the polyline's ends."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shaderplay.headless import make_current

from tests.glsl_harness import TEST_GLSL, eval_points, preprocess
from tests.golden import SCREENSHOTS

ROOT = SCREENSHOTS.parent
EFFECT = ROOT / "effects" / "warped-noise"
DEFAULT_POINTS = np.array([(-0.9, -0.6), (-0.3, 0.5), (0.35, -0.4), (0.9, 0.6)])


def sstep(x):
    return 0.5 * (1 + np.tanh(np.clip(x, -9, 9)))


def fillets(pts: np.ndarray, s: float, w: float, corner_radius: float = 0.0) -> list[dict]:
    """The circular fillet at each interior vertex (warped.glsl, make_fillet): radius rho
    (corner_radius, or 2 s w when 0, at most what keeps the tangent points t1, t2 within half of
    either segment), centre c, side of the centre, turn angle."""
    rho0 = corner_radius if corner_radius > 0 else 2 * s * max(w, 1e-4)
    out = []
    for j in range(1, len(pts) - 1):
        a, v, b = pts[j - 1], pts[j], pts[j + 1]
        la, lb = max(np.linalg.norm(v - a), 1e-6), max(np.linalg.norm(b - v), 1e-6)
        ta, tb = (v - a) / la, (b - v) / lb
        cr = ta[0] * tb[1] - ta[1] * tb[0]
        turn = abs(np.arctan2(cr, ta @ tb))
        tn = np.tan(min(turn, 3.1) / 2)
        rho = max(min(rho0, 0.5 * min(la, lb) / max(tn, 1e-6)), 1e-5)
        side = 1.0 if cr >= 0 else -1.0
        t1 = v - rho * tn * ta
        out.append(dict(rho=rho, tau=rho * tn, t1=t1, t2=v + rho * tn * tb, ta=ta, tb=tb, turn=turn,
                        side=side, c=t1 + side * rho * np.array([-ta[1], ta[0]])))
    return out


def contract_ref(xy: np.ndarray, pts: np.ndarray, s: float, w: float,
                 corner_radius: float = 0.0) -> np.ndarray:
    """The contraction map in float64: xy (..., 2) -> displaced (..., 2) (see warped.glsl)."""
    xy = np.asarray(xy, float)
    if s <= 0:
        return xy.copy()
    w = max(w, 1e-4)
    big_r, hj, he = 3 * (1 + s) * w, w * np.sqrt(1 + s), s * w

    def m(v):
        return s * w * np.tanh(np.clip(v / w, -9, 9)) * np.exp(-(v / big_r) ** 2)

    def shift(f, v):
        return sstep((f["side"] * v - 0.5 * f["rho"]) / (0.4 * f["rho"]))

    fs = fillets(pts, s, w, corner_radius)
    out = xy.copy()
    last = len(pts) - 2
    for i in range(len(pts) - 1):
        a, b = pts[i], pts[i + 1]
        length = max(np.linalg.norm(b - a), 1e-6)
        t = (b - a) / length
        n = np.array([-t[1], t[0]])
        u, v = (xy - a) @ t, (xy - a) @ n
        cone = (0.5 * v) ** 2
        u0 = -0.5 * he if i == 0 else fs[i - 1]["tau"] * (1 - shift(fs[i - 1], v))
        u1 = length + 0.5 * he if i == last else length - fs[i]["tau"] * (1 - shift(fs[i], v))
        h0 = np.sqrt((he if i == 0 else hj) ** 2 + cone)
        h1 = np.sqrt((he if i == last else hj) ** 2 + cone)
        win = sstep((u - u0) / h0) - sstep((u - u1) / h1)
        out += (win * m(v))[..., None] * n
    for f in fs:
        ta, tb = f["ta"], f["tb"]
        l1, v1 = (xy - f["t1"]) @ ta, (xy - f["t1"]) @ np.array([-ta[1], ta[0]])
        l2, v2 = (f["t2"] - xy) @ tb, (xy - f["t2"]) @ np.array([-tb[1], tb[0]])
        e1 = sstep((l1 - f["tau"] * shift(f, v1)) / np.sqrt(hj * hj + 0.25 * v1 * v1))
        e2 = sstep((l2 - f["tau"] * shift(f, v2)) / np.sqrt(hj * hj + 0.25 * v2 * v2))
        win = e1 * e2 - np.exp(-f["turn"] ** 2 / 0.0625) * (1 - e1) * (1 - e2)
        d = xy - f["c"]
        r = np.hypot(d[..., 0], d[..., 1])
        vi = f["rho"] - r
        mv, g = m(vi), 0.3 * f["rho"]
        mv = np.where(vi > 0, g * np.tanh(np.clip(mv / g, -9, 9)), mv)
        k = -np.expm1(-(r / (0.7 * f["rho"])) ** 4)
        out -= (win * mv * k / np.maximum(r, 1e-12))[..., None] * d
    return out


def jacobian(f, xy: np.ndarray, e: float) -> np.ndarray:
    """(..., 2, 2) central differences of f at xy, J[..., i, j] = d f_i / d x_j."""
    cols = [(f(xy + d) - f(xy - d)) / (2 * e) for d in (np.array([e, 0.0]), np.array([0.0, e]))]
    return np.stack(cols, -1)


def preset_values(name: str) -> dict:
    from shaderplay.registry import discover

    eff = discover(entry_points=False).load("warped-noise")
    vals = {p.id: p.default for p in eff.params}
    vals.update(json.loads((EFFECT / "presets" / f"{name}.json").read_text())["values"])
    return vals


def case(vals: dict) -> tuple[np.ndarray, float, float]:
    pts = np.array([vals[f"p{i}"] for i in range(4)], float)
    return pts, float(vals["curve_strength"]), float(vals["falloff"])


#: the presets that contract (domain-warp turns the curve off), and harder settings: the
#: strongest soft setting, a narrow and a wide falloff, a sharp hairpin and a near-collinear curve
CASES = {
    "default": case(preset_values("default")),
    "polyline": case(preset_values("polyline")),
    "mesh": case(preset_values("mesh")),
    "strong": (DEFAULT_POINTS, 10.0, 0.15),
    "narrow": (DEFAULT_POINTS, 5.0, 0.03),
    "wide": (DEFAULT_POINTS, 4.0, 0.6),
    "hairpin": (np.array([(-0.8, -0.1), (0.6, 0.0), (-0.7, 0.15), (0.8, 0.5)]), 5.0, 0.12),
    "straightish": (np.array([(-0.9, 0.0), (-0.3, 0.05), (0.3, 0.0), (0.9, 0.05)]), 5.0, 0.12),
}
#: lower bounds of the Jacobian's determinant and smallest singular value each case keeps (the
#: old nearest-point map folded on all of them: determinant down to -6 .. -30). The hard cases
#: are lower: at s = 10 the end taper shears more, and where three segments lie side by side
#: (the hairpin) their pushes' decay slopes (each >= -0.29) add up.
LOWER = {"strong": (0.3, 0.18), "hairpin": (0.12, 0.12)}
PRESET_LOWER = (0.45, 0.4)
#: upper bounds: determinant, and largest singular value / (1 + s) (stacked segments compress more:
#: the hairpin's 41 and 2.2 (1 + s) where its two small fillets' inner pushes meet the third segment)
UPPER = {"hairpin": (45.0, 2.3)}
PRESET_UPPER = (40.0, 1.7)


def grid(lo: float, hi: float, n: int) -> np.ndarray:
    x = np.linspace(lo, hi, n)
    return np.stack(np.meshgrid(x, x), -1)


def near_features(pts: np.ndarray, radii=(0.02, 0.05, 0.1, 0.2, 0.4), k: int = 96) -> np.ndarray:
    """Rings of points around every vertex and end of the polyline."""
    a = np.linspace(0, 2 * np.pi, k, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a)], -1)
    return np.concatenate([p + r * ring for p in pts for r in radii])


def jac_bounds(J: np.ndarray) -> tuple[float, float, float, float]:
    sv = np.linalg.svd(J, compute_uv=False)
    det = np.linalg.det(J)
    return float(det.min()), float(det.max()), float(sv[..., 1].min()), float(sv[..., 0].max())


@pytest.mark.parametrize("name", sorted(CASES))
def test_reference_jacobian_is_well_conditioned(name):
    pts, s, w = CASES[name]
    xy = np.concatenate([grid(-2.0, 2.0, 401).reshape(-1, 2), near_features(pts)])
    J = jacobian(lambda q: contract_ref(q, pts, s, w), xy, 1e-5)
    dmin, dmax, smin, smax = jac_bounds(J)
    det_min, sv_min = LOWER.get(name, PRESET_LOWER)
    det_max, sv_max_rel = UPPER.get(name, PRESET_UPPER)
    assert dmin > det_min and dmax < det_max
    assert smin > sv_min and smax < sv_max_rel * (1 + s)


def test_reference_is_the_intended_contraction():
    pts, s, w = CASES["polyline"]
    # across the middle of a segment: slope 1 + s at the curve, along it 1
    a, b = pts[0], pts[1]
    t = (b - a) / np.linalg.norm(b - a)
    n = np.array([-t[1], t[0]])
    # (at 0.3 of the first segment: its straight piece runs from the end taper to the fillet's
    # tangent point at 0.56, and the windows' sum is 0.82 there; 0.97 before the fillets)
    J = jacobian(lambda q: contract_ref(q, pts, s, w), (a + 0.3 * (b - a))[None], 1e-6)[0]
    assert n @ J @ n == pytest.approx(1 + s, rel=0.2)
    assert t @ J @ t == pytest.approx(1.0, abs=0.1)
    # far from the curve: the identity
    far = np.array([[9.0, 9.0], [-10.0, 4.0], [0.0, -11.0]])
    assert np.abs(contract_ref(far, pts, s, w) - far).max() < 1e-5
    # beyond a free end, along the line: the push dies out (it is s w = 0.6 beside the band)
    t3 = (pts[3] - pts[2]) / np.linalg.norm(pts[3] - pts[2])
    beyond = pts[3] + 2.0 * t3 + 0.1 * np.array([-t3[1], t3[0]])
    # (0.086 there: the outer wedge of the fillet at p1 reaches it, its push decayed by
    # exp(-(v / R)^2) at 2.9 from that arc; the last segment's own share is gone)
    assert np.linalg.norm(contract_ref(beyond[None], pts, s, w) - beyond) < 0.15 * s * w
    # and strength 0 is the identity
    xy = grid(-1, 1, 11).reshape(-1, 2)
    assert np.array_equal(contract_ref(xy, pts, 0.0, w), xy)


@pytest.fixture(scope="module")
def warp_program(session):
    ctx = session.renderer.ctx
    make_current(ctx)
    vert = preprocess(TEST_GLSL / "fullscreen.vert")
    frag = preprocess(TEST_GLSL / "eval_warp.frag", include_dirs=[EFFECT])
    prog = ctx.program(vertex_shader=vert, fragment_shader=frag)
    yield ctx, prog
    prog.release()


def gpu_contract(warp_program, xy: np.ndarray, pts: np.ndarray, s: float, w: float,
                 corner_radius: float = 0.0) -> np.ndarray:
    ctx, prog = warp_program
    make_current(ctx)
    uniforms = {"u_points": 0, "u_curve_strength": s, "u_falloff": w,
                "u_corner_radius": corner_radius,
                **{f"u_p{i}": tuple(map(float, pts[i])) for i in range(4)}}
    flat = np.asarray(xy, np.float32).reshape(-1, 2)
    return eval_points(ctx, prog, flat, "f4", uniforms)[:, :2].reshape(np.shape(xy))


@pytest.mark.parametrize("name", ["default", "polyline", "hairpin", "strong"])
def test_gpu_map_equals_reference(warp_program, name):
    pts, s, w = CASES[name]
    xy = np.concatenate([grid(-1.8, 1.8, 121).reshape(-1, 2), near_features(pts)])
    xy = xy.astype(np.float32).astype(float)        # the points the GPU sees
    got = gpu_contract(warp_program, xy, pts, s, w)
    ref = contract_ref(xy, pts, s, w)
    assert np.abs(got - ref).max() < 2e-5 * (1 + s)


@pytest.mark.parametrize("name", ["default", "polyline", "hairpin"])
def test_gpu_jacobian_is_well_conditioned(warp_program, name):
    """Finite differences of the GPU's displaced coordinates (float32: step 2e-3, where the
    reference's own central difference agrees with its exact Jacobian to < 1e-2)."""
    pts, s, w = CASES[name]
    xy = np.concatenate([grid(-1.8, 1.8, 91).reshape(-1, 2), near_features(pts)])
    e = 2e-3
    J = jacobian(lambda q: gpu_contract(warp_program, q, pts, s, w), xy, e)
    dmin, dmax, smin, smax = jac_bounds(J)
    det_min, sv_min = LOWER.get(name, PRESET_LOWER)
    det_max, sv_max_rel = UPPER.get(name, PRESET_UPPER)
    assert dmin > det_min and dmax < det_max
    assert smin > sv_min and smax < sv_max_rel * (1 + s)
    Jref = jacobian(lambda q: contract_ref(q, pts, s, w), xy, e)
    assert np.abs(J - Jref).max() < 0.05


def radial_coherence(img: np.ndarray, centre, r0: float, r1: float, pts: np.ndarray) -> float:
    """(sum g_t^2 - sum g_r^2) / sum |g|^2 of the image gradient in the annulus r0 <= r < r1 around
    centre (object units of the plane view), without the pixels close to the polyline (d < 0.6 r):
    about +1 where features run radially (a starburst: gradients tangential), about 0 for isotropic
    noise, negative for rings."""
    h, w = img.shape
    gy, gx = np.gradient(img)
    gy = -gy                                         # rows run top-down, object y up
    x = ((np.arange(w) + 0.5) / w * 2 - 1) * (w / h)
    y = (h - 1 - np.arange(h) + 0.5) / h * 2 - 1
    xy = np.stack(np.meshgrid(x, y), -1)
    d = xy - np.asarray(centre, float)
    r = np.hypot(d[..., 0], d[..., 1])
    seg = np.min([np.linalg.norm(xy - (pts[i] + np.clip(((xy - pts[i]) @ (pts[i + 1] - pts[i]))
                                                          / np.sum((pts[i + 1] - pts[i]) ** 2), 0, 1)[..., None]
                                          * (pts[i + 1] - pts[i])), axis=-1) for i in range(3)], axis=0)
    m = (r >= r0) & (r < r1) & (seg >= 0.6 * r)
    ur = d[m] / r[m][:, None]
    g = np.stack([gx, gy], -1)[m]
    gr = (g * ur).sum(-1)
    gt = g[:, 1] * ur[:, 0] - g[:, 0] * ur[:, 1]
    return float(((gt ** 2).sum() - (gr ** 2).sum()) / ((gt ** 2).sum() + (gr ** 2).sum()))


def test_no_starburst_at_the_ends(session):
    """The old nearest-point push made each free end a lens: noise streaked radially around it
    (coherence 0.46 at p0, 0.35 at p3 over these rings; 0.40 on average). Now the band tapers
    along the line; the mean over both ends and three ring sizes stays near that of isotropic
    noise (rings away from the curve: -0.35 .. +0.15 on this image)."""
    vals = {**preset_values("polyline"), "show_curve": False, "view": "plane"}
    img = session.render_array("warped-noise", vals, size=(800, 800), linear=True, msaa=0)[..., 0]
    pts = np.array([vals[f"p{i}"] for i in range(4)], float)
    ends = [radial_coherence(img, pts[k], r, 2 * r, pts) for k in (0, 3) for r in (0.1, 0.2, 0.3)]
    assert np.mean(ends) < 0.25
    assert max(ends) < 0.5


# --- the rounded corners: no fan on the outer side of a convex vertex ----------------------------
def outer_arc(pts: np.ndarray, j: int, d: float, k: int = 64) -> np.ndarray:
    """Points at distance d from interior vertex j, over the outer wedge between its two
    segments' outward normals (where the sharp corner fanned the noise out)."""
    ta = (pts[j] - pts[j - 1]) / np.linalg.norm(pts[j] - pts[j - 1])
    tb = (pts[j + 1] - pts[j]) / np.linalg.norm(pts[j + 1] - pts[j])
    side = 1.0 if ta[0] * tb[1] - ta[1] * tb[0] >= 0 else -1.0
    a0 = np.arctan2(-side * ta[0], side * ta[1])          # -side * left normal of a
    a1 = np.arctan2(-side * tb[0], side * tb[1])
    ang = a0 + np.linspace(0, 1, k) * ((a1 - a0 + np.pi) % (2 * np.pi) - np.pi)
    return pts[j] + d * np.stack([np.cos(ang), np.sin(ang)], -1)


def anisotropy(J: np.ndarray) -> np.ndarray:
    sv = np.linalg.svd(J, compute_uv=False)
    return sv[..., 0] / sv[..., 1]


#: at 3 w and 4 w from the vertex (past the band, where beside a straight stretch the map is
#: nearly a translation): the largest singular-value ratio over the outer wedges of both
#: vertices. Measured on the reference (polyline / default): beside a straight line 1.04-1.15;
#: rounded (automatic radius, 0.35 here: the half-segment clamp) 2.12-2.23; sharp (radius 0.01)
#: 2.59-2.83; the map before the fillets (8c25457) 2.02-2.71. The fillet cannot bring it near the
#: straight value here: the push beside the band (about s w = 0.6) turns around a centre at most
#: rho / cos(turn / 2) + d ~ 1 away (stretch ~ 1 + s w / r).
FAN_BOUND, FAN_SHARP_MIN, STRAIGHT_MAX = 2.4, 2.55, 1.2
#: radial coherence round the inner vertices (test_no_starburst_at_the_vertices)
MEAN_VERTEX_COHERENCE = 0.3
LINE = np.array([(-3.0, 0.0), (-1.0, 0.0), (1.0, 0.0), (3.0, 0.0)])


@pytest.mark.parametrize("name", ["default", "polyline"])
def test_reference_rounded_corner_has_no_fan(name):
    pts, s, w = CASES[name]
    for d in (3 * w, 4 * w):
        beside = np.array([[0.0, d], [0.0, -d]])
        straight = anisotropy(jacobian(lambda q: contract_ref(q, LINE, s, w), beside, 1e-5)).max()
        ring = np.concatenate([outer_arc(pts, j, d) for j in (1, 2)])
        rounded = anisotropy(jacobian(lambda q: contract_ref(q, pts, s, w), ring, 1e-5)).max()
        sharp = anisotropy(jacobian(lambda q: contract_ref(q, pts, s, w, 0.01), ring, 1e-5)).max()
        assert straight < STRAIGHT_MAX
        assert rounded < FAN_BOUND < FAN_SHARP_MIN < sharp


def test_collinear_vertices_add_up_to_one_segment():
    """A straight vertex's fillet has no length and its window cancels the straight pieces'
    overlap: four collinear points are exactly one segment."""
    x = np.linspace(-2, 2, 81)
    xy = np.stack(np.meshgrid(x, x), -1).reshape(-1, 2)
    two = np.array([(-0.9, 0.1), (-0.6, 0.1), (0.3, 0.1), (0.9, 0.1)])
    one = np.array([(-0.9, 0.1), (-0.3, 0.1), (0.0, 0.1), (0.9, 0.1)])
    assert np.abs(contract_ref(xy, two, 5.0, 0.12) - contract_ref(xy, one, 5.0, 0.12)).max() < 1e-12


@pytest.mark.parametrize("name", ["default", "polyline"])
def test_gpu_rounded_corner_has_no_fan(warp_program, name):
    """The same on finite differences of the GPU's map (float32, step 2e-3), at the same points,
    radius 0.01 standing in for the sharp corner; and the GPU map equals the reference there."""
    pts, s, w = CASES[name]
    ring = np.concatenate([outer_arc(pts, j, d) for j in (1, 2) for d in (3 * w, 4 * w)])
    e = 2e-3
    got = {}
    for cr in (0.0, 0.01):
        J = jacobian(lambda q, cr=cr: gpu_contract(warp_program, q, pts, s, w, cr), ring, e)
        Jref = jacobian(lambda q, cr=cr: contract_ref(q, pts, s, w, cr), ring, e)
        assert np.abs(J - Jref).max() < 0.05
        got[cr] = anisotropy(J).max()
    assert got[0.0] < FAN_BOUND < FAN_SHARP_MIN < got[0.01]


def test_sharp_corner_stays_well_conditioned():
    """A small corner_radius is the old sharp corner's look, still without a fold."""
    pts, s, w = CASES["polyline"]
    xy = np.concatenate([grid(-2.0, 2.0, 201).reshape(-1, 2), near_features(pts)])
    dmin, dmax, smin, smax = jac_bounds(jacobian(lambda q: contract_ref(q, pts, s, w, 0.01), xy, 1e-5))
    assert dmin > 0.45 and dmax < 40 and smin > 0.4


def test_no_starburst_at_the_vertices(session):
    """Radial coherence (radial_coherence above) in rings of radius 0.1-0.6 round the two inner
    vertices: with the fillets (automatic radius) mean 0.20, max 0.36, a little above isotropic
    noise (rings away from the curve: -0.35 .. +0.15 on this image); radius 0.01 (the sharp
    corner's fan) mean 0.48, max 0.64. Slow on purpose: two 800x800 frames of warped-noise (the
    heaviest shader shipped), the resolution the thin rings need (2.5-5.5 s on 2 cores)."""
    vals = {**preset_values("polyline"), "show_curve": False, "view": "plane"}
    pts = np.array([vals[f"p{i}"] for i in range(4)], float)

    def coherence(cr):
        img = session.render_array("warped-noise", {**vals, "corner_radius": cr}, size=(800, 800),
                                   linear=True, msaa=0)[..., 0]
        return [radial_coherence(img, pts[k], r, 2 * r, pts) for k in (1, 2) for r in (0.1, 0.2, 0.3)]

    rounded, sharp = coherence(0.0), coherence(0.01)
    print("vertex coherence rounded", np.round(rounded, 3), "sharp", np.round(sharp, 3))
    assert np.mean(rounded) < MEAN_VERTEX_COHERENCE < np.mean(sharp)
    assert max(rounded) < 0.45 < max(sharp)
