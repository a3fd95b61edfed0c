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


def contract_ref(xy: np.ndarray, pts: np.ndarray, s: float, w: float) -> np.ndarray:
    """The contraction map in float64: xy (..., 2) -> displaced (..., 2) (see warped.glsl)."""
    xy = np.asarray(xy, float)
    if s <= 0:
        return xy.copy()
    w = max(w, 1e-4)
    big_r, hj, he = 3 * (1 + s) * w, w * np.sqrt(1 + s), s * w
    out = xy.copy()
    last = len(pts) - 2
    for i in range(len(pts) - 1):
        a, b = pts[i], pts[i + 1]
        length = max(np.linalg.norm(b - a), 1e-6)
        t = (b - a) / length
        n = np.array([-t[1], t[0]])
        u, v = (xy - a) @ t, (xy - a) @ n
        cone = (0.5 * v) ** 2
        u0 = -0.5 * he if i == 0 else 0.0
        u1 = length + (0.5 * he if i == last else 0.0)
        h0 = np.sqrt((he if i == 0 else hj) ** 2 + cone)
        h1 = np.sqrt((he if i == last else hj) ** 2 + cone)
        win = 0.5 * (np.tanh(np.clip((u - u0) / h0, -9, 9)) - np.tanh(np.clip((u - u1) / h1, -9, 9)))
        m = s * w * np.tanh(np.clip(v / w, -9, 9)) * np.exp(-(v / big_r) ** 2)
        out += (win * m)[..., None] * n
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
#: upper bounds: determinant, and largest singular value / (1 + s) (stacked segments compress more)
DET_MAX, SV_MAX_REL = 40.0, 1.7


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
    assert dmin > det_min and dmax < DET_MAX
    assert smin > sv_min and smax < SV_MAX_REL * (1 + s)


def test_reference_is_the_intended_contraction():
    pts, s, w = CASES["polyline"]
    # across the middle of a segment: slope 1 + s at the curve, along it 1
    a, b = pts[0], pts[1]
    t = (b - a) / np.linalg.norm(b - a)
    n = np.array([-t[1], t[0]])
    J = jacobian(lambda q: contract_ref(q, pts, s, w), ((a + b) / 2)[None], 1e-6)[0]
    assert n @ J @ n == pytest.approx(1 + s, rel=0.1)   # the window is 0.97 there
    assert t @ J @ t == pytest.approx(1.0, abs=0.1)
    # far from the curve: the identity
    far = np.array([[9.0, 9.0], [-10.0, 4.0], [0.0, -11.0]])
    assert np.abs(contract_ref(far, pts, s, w) - far).max() < 1e-5
    # beyond a free end, along the line: the push dies out (it is s w = 0.6 beside the band)
    t3 = (pts[3] - pts[2]) / np.linalg.norm(pts[3] - pts[2])
    beyond = pts[3] + 2.0 * t3 + 0.1 * np.array([-t3[1], t3[0]])
    assert np.linalg.norm(contract_ref(beyond[None], pts, s, w) - beyond) < 0.05 * s * w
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


def gpu_contract(warp_program, xy: np.ndarray, pts: np.ndarray, s: float, w: float) -> np.ndarray:
    ctx, prog = warp_program
    make_current(ctx)
    uniforms = {"u_points": 0, "u_curve_strength": s, "u_falloff": w,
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
    assert dmin > det_min and dmax < DET_MAX
    assert smin > sv_min and smax < SV_MAX_REL * (1 + s)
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
