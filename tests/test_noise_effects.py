"""The noise effects, measured: explorer and warped-noise slices equal app/noise_ref.py, marble is
periodic, wood's rings follow the ring count, bump mapping at amplitude 0 is plain Phong and
tilts normals by the analytic gradient otherwise, noisy brick at 0 is the plain brick, RANDU's
triples lie on 15 planes (numpy and a transform-feedback readback of the GPU sequences)."""

from __future__ import annotations

import importlib.util
import math

import numpy as np
import pytest
from shaderplay import noise_ref as R
from shaderplay.color import linear_to_srgb_np, srgb_to_linear_np
from shaderplay.scene import Camera, Scene

from tests.golden import SCREENSHOTS

ROOT = SCREENSHOTS.parent
_spec = importlib.util.spec_from_file_location("rng_sequences",
                                               ROOT / "effects" / "rng-spectral" / "sequences.py")
SEQ = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(SEQ)

F32 = np.float32
FOV = 40.0
DIST = 0.9 / math.tan(math.radians(FOV / 2))   # the plane z = 0 head-on, 1.8 x 1.8 units in view


def flat_scene() -> Scene:
    return Scene(camera=Camera(yaw=0.0, pitch=0.0, distance=DIST, fov=FOV))


def slice_points(w: int, h: int) -> np.ndarray:
    """(H, W, 2) float32 object x/y of each pixel centre, rows top-down (the slice mapping)."""
    col = np.arange(w, dtype=F32) + F32(0.5)
    row = (h - 1 - np.arange(h, dtype=F32)) + F32(0.5)   # gl_FragCoord.y of image row r
    x = (col / F32(w) * F32(2) - F32(1)) * F32(w / h)
    y = row / F32(h) * F32(2) - F32(1)
    return np.stack(np.broadcast_arrays(x[None, :], y[:, None]), -1).astype(F32)


def plane_points(w: int, h: int) -> np.ndarray:
    """(H, W, 2) object x/y where each pixel centre's ray meets the plane z = 0 (flat_scene)."""
    s = DIST * math.tan(math.radians(FOV / 2))
    col = (np.arange(w) + 0.5) / w * 2 - 1
    row = 1 - (np.arange(h) + 0.5) / h * 2
    return np.stack(np.broadcast_arrays(col[None, :] * s * w / h, row[:, None] * s), -1)


# --- noise explorer ------------------------------------------------------------------------
TYPES = ("value", "gradient-cubic", "gradient-quintic", "simplex")
SHIFT = np.array([19.19, 7.31, 13.73, 3.17], F32)


def explorer_ref(q: np.ndarray, type_: int, dim: int, freq: float, octaves: int, gain: float,
                 lac: float, t: float) -> np.ndarray:
    """explorer.glsl's fBm at view points q (..., 2) with z = 0, in float32."""
    f, t = F32(freq), F32(t)
    x, y = q[..., 0], q[..., 1]
    zero = np.zeros_like(x)
    cols = {1: [x * f + t], 2: [x * f + t, y * f], 3: [x * f, y * f, zero + t],
            4: [x * f, y * f, zero, zero + t]}[dim]
    p = np.stack(cols, -1).astype(F32)
    if dim >= 2:
        return R.fbm(p, dim, type_, octaves, gain, lac)
    p = p[..., 0]
    total, amp, norm = np.zeros_like(p), F32(1), F32(0)
    for _ in range(octaves):
        if type_ == 0:
            n = R.value_noise(p, 1)
        elif type_ == 3:
            n = R.simplex_noise(np.stack([p, np.zeros_like(p)], -1), 2)
        else:
            n = R.gradient_noise(p, 1, type_ - 1)
        total, norm, amp = total + amp * n, norm + amp, amp * F32(gain)
        p = (p * F32(lac) + SHIFT[0]).astype(F32)
    return total / norm


@pytest.mark.parametrize("type_,dim,octaves", [(0, 2, 3), (1, 3, 1), (2, 2, 4), (3, 2, 5),
                                                (3, 3, 2), (2, 4, 2), (0, 1, 3), (3, 1, 2)])
def test_explorer_slice_equals_reference(session, type_, dim, octaves):
    """Grey = 0.5 + 0.5 n in the linear output (half float), n = app.noise_ref at each pixel."""
    w, h = 64, 48
    vals = {"noise_type": TYPES[type_], "dimension": dim, "octaves": octaves, "frequency": 3.7,
            "persistence": 0.6, "lacunarity": 2.1, "time_offset": 0.37}
    lin = session.render_array("noise", vals, size=(w, h), linear=True)
    ref = explorer_ref(slice_points(w, h), type_, dim, 3.7, octaves, 0.6, 2.1, 0.37)
    assert np.allclose(lin[..., 0], lin[..., 2])
    err = np.abs(lin[..., 0] - (0.5 + 0.5 * ref))
    assert err.max() < 2e-3, err.max()
    assert ref.std() > 0.05   # a real image, not a constant


def test_explorer_builds_one_program_per_dimension_and_type_when_drawn():
    """Each (view, dimension, noise type) is its own program, compiled when first drawn: a
    frame compiles one noise function, not all three (llvmpipe JIT-compiles every branch of a
    uniform type switch: compile and first draw -27%, each later frame -40% at 256x256)."""
    from shaderplay.headless import Session
    from shaderplay.registry import discover

    fresh = Session(discover(entry_points=False))
    fresh.render_array("noise", {}, size=(32, 32))
    rt = fresh.runtime("noise")
    assert set(rt.programs) == {"view2_gradient-quintic"}
    fresh.render_array("noise", {"noise_type": "value", "dimension": 3}, size=(32, 32))
    fresh.render_array("noise", {"view": "mesh", "noise_type": "simplex"}, size=(32, 32))
    assert set(rt.programs) == {"view2_gradient-quintic", "view3_value", "solid2_simplex"}
    assert len(rt.effect.programs) == 3 * 4 * len(TYPES)
    # the dimension and the type are fixed at compile time (SP_NOISE_TYPE: fbm.glsl)
    assert dict(rt.effect.programs["view3_value"].defines) == {"EXPLORER_DIM": 3,
                                                                "SP_NOISE_TYPE": 0}


def test_explorer_solo_octave_is_that_octave(session):
    w, h = 48, 48
    vals = {"noise_type": "simplex", "octaves": 3, "solo_octave": 2, "frequency": 2.0}
    lin = session.render_array("noise", vals, size=(w, h), linear=True)
    q = slice_points(w, h)
    p = np.stack([q[..., 0] * F32(2), q[..., 1] * F32(2)], -1).astype(F32) * F32(2) + SHIFT[:2]
    assert np.abs(lin[..., 0] - (0.5 + 0.5 * R.simplex_noise(p, 2))).max() < 2e-3


def test_explorer_time_animates_and_graph_draws(session):
    a = session.render_array("noise", {"dimension": 3}, size=(48, 48), time=0.0)
    b = session.render_array("noise", {"dimension": 3}, size=(48, 48), time=2.0)
    assert np.abs(a.astype(int) - b).mean() > 5
    g1 = session.render_array("noise", {"view": "graph", "octaves": 4}, size=(128, 64))
    g2 = session.render_array("noise", {"view": "graph", "octaves": 4, "show_octaves": True},
                              size=(128, 64))
    # the white fBm curve crosses every column; the octave curves add coloured pixels
    bright = (g1.min(axis=2) > 150)
    assert bright.any(axis=0).mean() > 0.95
    colourful = (g2.max(axis=2).astype(int) - g2.min(axis=2)) > 60
    assert colourful.sum() > 100 and ((g1.max(axis=2).astype(int) - g1.min(axis=2)) > 60).sum() == 0


# --- marble and wood -------------------------------------------------------------------------
SIZE = (360, 360)          # 200 pixels per object unit in flat_scene


def _shift_diff(img: np.ndarray, dx: int) -> float:
    a = img[:, : SIZE[0] - dx].astype(float)
    b = img[:, dx:].astype(float)
    return float(np.abs(a - b).mean())


def test_marble_without_turbulence_is_periodic(session):
    vals = {"turbulence": 0.0, "stripe_frequency": 2.0, "lighting": "unlit"}
    img = session.render_array("marble", vals, mesh="plane", scene=flat_scene(), size=SIZE)
    assert _shift_diff(img, 100) < 0.5        # period 1 / f = 0.5 units = 100 px
    assert _shift_diff(img, 50) > 5           # half a period is not
    rows = img.astype(float)
    assert np.abs(rows - rows[:1]).mean() < 0.5   # constant along y (stripes across x)
    vals["turbulence"] = 6.0
    img = session.render_array("marble", vals, mesh="plane", scene=flat_scene(), size=SIZE)
    assert _shift_diff(img, 100) > 3          # turbulence breaks the period


@pytest.mark.parametrize("rings,grain", [(4.0, 0.0), (7.0, 0.0), (7.0, 0.25)])
def test_wood_ring_count_along_a_radius(session, rings, grain):
    vals = {"axis": "z", "center": (0.0, 0.0), "ring_count": rings, "grain_amount": grain,
            "fiber": 0.0, "lighting": "unlit"}
    lin = session.render_array("wood", vals, mesh="plane", scene=flat_scene(), size=SIZE,
                               linear=True)
    lum = lin.mean(axis=2)
    radius = lum[180, 180:350]                 # 0 .. 0.85 object units to the right
    dark = radius < 0.5 * (lum.min() + lum.max())
    crossings = int(np.count_nonzero(dark[1:] != dark[:-1]))
    assert abs(crossings / 2 - rings * 0.85) <= 1.0, (crossings, rings)


# --- bumpy -------------------------------------------------------------------------------------
def _phong_plane(w: int, h: int, base: tuple, spec: float, shin: float) -> np.ndarray:
    scene = flat_scene()
    xy = plane_points(w, h)
    pos = np.concatenate([xy, np.zeros(xy.shape[:2] + (1,))], -1)
    v = scene.camera.eye() - pos
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    light = scene.light.dir_normalised()
    n = np.array([0.0, 0.0, 1.0])
    ndl = float(n @ light)
    r = 2 * ndl * n - light
    s = np.maximum(v @ r, 0.0) ** shin if ndl > 0 else np.zeros(xy.shape[:2])
    amb = scene.light.ambient
    col = srgb_to_linear_np(np.array(base)) * (amb + (1 - amb) * max(ndl, 0.0))
    return col + spec * s[..., None]


def test_bumpy_amplitude_zero_is_plain_phong(session):
    w, h = 96, 96
    img = session.render_array("bumpy", {"amplitude": 0.0}, mesh="plane", scene=flat_scene(),
                               size=(w, h))
    ref = _phong_plane(w, h, (0.75, 0.42, 0.28), 0.5, 40.0)
    ref8 = np.round(np.clip(linear_to_srgb_np(np.clip(ref, 0, 1)), 0, 1) * 255)
    assert np.abs(img.astype(int) - ref8).max() <= 1


def test_bumpy_normals_follow_the_analytic_gradient(session):
    w, h, amp, freq = 80, 80, 0.05, 3.0
    vals = {"amplitude": amp, "frequency": freq, "octaves": 1, "display": "normals"}
    lin = session.render_array("bumpy", vals, mesh="plane", scene=flat_scene(), size=(w, h),
                               linear=True)
    xy = plane_points(w, h)
    p = np.concatenate([xy, np.zeros(xy.shape[:2] + (1,))], -1).astype(F32) * F32(freq)
    g = R.simplex_noise_grad(p, 3)[..., 1:] * freq
    n = np.stack([-amp * g[..., 0], -amp * g[..., 1], np.ones(xy.shape[:2])], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    assert np.abs(lin - (0.5 + 0.5 * n)).max() < 4e-3
    assert np.abs(n[..., 2] - 1).max() > 0.02       # the normals really tilt
    flat = session.render_array("bumpy", {**vals, "amplitude": 0.0}, mesh="plane",
                                scene=flat_scene(), size=(w, h), linear=True)
    assert np.abs(flat - np.array([0.5, 0.5, 1.0])).max() < 2e-3


# --- brick, noisy ------------------------------------------------------------------------------
NOISY = {"color_noise": 0.35, "brick_variation": 0.35, "dirt_density": 0.1,
         "edge_amplitude": 0.06}


def test_noisy_brick_at_zero_equals_plain_brick(session, monkeypatch):
    """The noisy *program* with every noise step at 0 draws what the plain program draws.

    Rendering with zero steps is not enough: the effect then picks the plain program itself, so
    the comparison would hold trivially. Here render() is made to draw the noisy variant, and
    it must match the plain one to within rounding (the two compile differently)."""
    zero = {k: 0.0 for k in NOISY} | {"dirt_size": 0.5, "color_noise_frequency": 3.0,
                                      "edge_frequency": 20.0}
    plain = session.render_array("brick", zero, size=(128, 128), linear=True)
    cls = type(session.runtime("brick").effect)
    drawn = []

    def noisy_render(self, frame):
        frame.clear()
        frame.draw_mesh("noisy")
        drawn.append("noisy")

    monkeypatch.setattr(cls, "render", noisy_render)
    forced = session.render_array("brick", zero, size=(128, 128), linear=True)
    assert drawn == ["noisy"]
    assert np.abs(forced - plain).max() < 2e-3
    monkeypatch.undo()
    noisy = session.render_array("brick", NOISY, size=(128, 128), linear=True)
    assert np.abs(noisy - plain).max() > 0.1  # and the noisy program is not plain at all


@pytest.mark.parametrize("pid", sorted(NOISY))
def test_each_noisy_brick_step_changes_the_wall(session, pid):
    plain = session.render_array("brick", {}, size=(128, 128)).astype(int)
    one = session.render_array("brick", {pid: NOISY[pid]}, size=(128, 128)).astype(int)
    assert (np.abs(plain - one).max(axis=2) > 8).mean() > 0.01


@pytest.mark.parametrize("density", [0.05, 0.2, 0.5])
def test_dirt_density_is_the_spotted_share(session, density):
    kw = {"mesh": "plane", "scene": flat_scene(), "size": (240, 240), "linear": True}
    plain = session.render_array("brick", {"lighting": "unlit"}, **kw).mean(axis=2)
    dirty = session.render_array("brick", {"lighting": "unlit", "dirt_density": density,
                                           "dirt_size": 0.08}, **kw).mean(axis=2)
    share = float((dirty < 0.5 * plain).mean())
    assert share == pytest.approx(density, abs=0.03 + 0.25 * density)


# --- warped noise ------------------------------------------------------------------------------
def test_warped_noise_without_warp_is_plain_fbm(session):
    w, h = 64, 48
    vals = {"warp_strength": 0.0, "curve_strength": 0.0, "display": "grey",
            "show_curve": False, "frequency": 2.5, "octaves": 3}
    lin = session.render_array("warped-noise", vals, size=(w, h), linear=True)
    q = slice_points(w, h)
    p = np.concatenate([q, np.zeros(q.shape[:2] + (1,), F32)], -1) * F32(2.5)
    ref = R.fbm(p.astype(F32), 3, 3, 3)
    assert np.abs(lin[..., 0] - (0.5 + 0.5 * ref)).max() < 2e-3


def _segment_distance(xy: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((xy - a) @ ab) / (ab @ ab), 0, 1)
    return np.linalg.norm(xy - (a + t[..., None] * ab), axis=-1)


def test_polyline_raises_the_frequency_near_it(session):
    w = h = 160
    base = {"warp_strength": 0.0, "display": "grey", "show_curve": False, "frequency": 3.0,
            "octaves": 2, "falloff": 0.15}

    def roughness(strength: float) -> tuple[float, float]:
        g = session.render_array("warped-noise", {**base, "curve_strength": strength},
                                 size=(w, h), linear=True)[..., 0]
        grad = np.hypot(np.diff(g, axis=0)[:, :-1], np.diff(g, axis=1)[:-1])
        xy = slice_points(w, h)[:-1, :-1].astype(float)
        pts = [np.array(p) for p in ((-0.9, -0.6), (-0.3, 0.5), (0.35, -0.4), (0.9, 0.6))]
        d = np.min([_segment_distance(xy, pts[i], pts[i + 1]) for i in range(3)], axis=0)
        # "far": d > 0.5, 4575 pixels (d > 0.8 had 54, under one noise cell: a sample of one)
        return float(grad[d < 0.05].mean()), float(grad[d > 0.5].mean())

    near0, far0 = roughness(0.0)
    near, far = roughness(5.0)
    assert near > 2.5 * near0            # up to 1 + s = 6 times the frequency at the curve
    assert far == pytest.approx(far0, rel=0.35)


# --- RNG spectral test -------------------------------------------------------------------------
def test_randu_triples_lie_on_15_planes():
    x = SEQ.randu(20000, seed=0).astype(np.int64)
    k = 9 * x[:-2] - 6 * x[1:-1] + x[2:]
    assert np.all(k % 2**31 == 0)                 # 9u_k - 6u_k+1 + u_k+2 is an integer ...
    assert len(np.unique(k // 2**31)) == 15       # ... taking exactly 15 values
    # the other integer generators do not
    y = SEQ.lcg(20000, seed=1).astype(np.int64)
    assert len(np.unique((9 * y[:-2] - 6 * y[1:-1] + y[2:]) % 2**31)) > 1000


def _capture(session, generator: int, seed: int, count: int, first: int = 0) -> np.ndarray:
    import moderngl

    rt = session.runtime("rng-spectral")
    prog = rt.programs["capture"]
    prog["u_generator"].value = generator
    prog["u_seed"].value = seed
    ctx = session.renderer.ctx
    # a standalone context has no default framebuffer: with none bound, Mesa skips the draw
    # (zeros), and only an earlier test's render in the same worker process had left one bound
    session.renderer.output_target((8, 8)).fbo.use()
    vao = ctx.vertex_array(prog, [])
    buf = ctx.buffer(reserve=count * 12)
    try:
        vao.transform(buf, mode=moderngl.POINTS, vertices=count, first=first)
        return np.frombuffer(buf.read(), dtype=np.uint32).reshape(count, 3)
    finally:
        buf.release()
        vao.release()


@pytest.mark.parametrize("name,index", [("randu", 0), ("lcg", 1), ("pcg", 3)])
@pytest.mark.parametrize("seed", [0, 7])
def test_gpu_sequences_equal_numpy(session, name, index, seed):
    n = 4000
    got = _capture(session, index, seed, n)
    ref = SEQ.sequence(name, n + 2, seed)
    expected = np.stack([ref[:-2], ref[1:-1], ref[2:]], -1)
    assert np.array_equal(got, expected)


def test_gpu_jump_far_into_the_sequence(session):
    first = 123_456_789
    got = _capture(session, 0, 3, 8, first)[:, 0]
    x0 = 2 * 3 + 1
    assert [int(v) for v in got] == [pow(65539, first + i, 2**31) * x0 % 2**31 for i in range(8)]
    got = _capture(session, 1, 3, 4, first)[:, 0]
    a, c, x = 1103515245, 12345, 3
    # affine jump in Python ints: x_n = a^n x_0 + c (a^n - 1) / (a - 1), exactly mod 2^31
    m = 2**31 * (a - 1)
    an = pow(a, first, m)
    xs = [(an * x + c * (an - 1) // (a - 1)) % 2**31]
    for _ in range(3):
        xs.append((a * xs[-1] + c) % 2**31)
    assert [int(v) for v in got] == xs


def test_randu_planes_are_edge_on_in_the_default_view(session):
    """The default preset shows the 15 planes as 15 separate vertical lines of points."""
    img = session.render_array("rng-spectral", {}, size=(512, 512))
    points = (img[..., 0] > 120) & (img[..., 2] < 120)      # the point colour, not the frame
    cols = points.sum(axis=0) > 3
    runs = int(np.count_nonzero(cols[1:] & ~cols[:-1]) + cols[0])
    assert runs == 15, runs
    assert cols.sum() <= 15 * 3                             # each plane a line 2-3 pixels wide
    pcg = session.render_array("rng-spectral", {"generator": "pcg"}, size=(512, 512))
    pcols = ((pcg[..., 0] > 120) & (pcg[..., 2] < 120)).sum(axis=0) > 3
    lo, hi = np.flatnonzero(pcols)[[0, -1]]
    # one solid block: columns with points from the cube's left corner to its right one (the
    # corners are sparse: a few antialiased columns there may fall under the threshold)
    assert pcols[lo:hi + 1].mean() > 0.97 and hi - lo > 200


# --- determinism -------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["noise", "marble", "wood", "bumpy", "warped-noise",
                                  "rng-spectral"])
def test_two_renders_byte_identical(session, name):
    a = session.render_array(name, {}, size=(64, 64), time=1.5)
    b = session.render_array(name, {}, size=(64, 64), time=1.5)
    assert np.array_equal(a, b)


def test_rng_spectral_ignores_mesh_and_fills_the_frame(tmp_path):
    """An effect that draws no mesh says so once for --mesh and renders exactly as without it;
    the cube's corners fill the frame (within the 2D square's 92% margin)."""
    import subprocess
    import sys

    from PIL import Image

    root = ROOT
    outs = []
    for extra in ([], ["--mesh", "spot"]):
        out = tmp_path / f"r{len(outs)}.png"
        r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "rng-spectral",
                            "--size", "200x160", "--out", str(out), *extra], cwd=root,
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        outs.append((np.asarray(Image.open(out).convert("RGB")), r.stderr))
    (plain, quiet), (meshed, said) = outs
    assert np.array_equal(plain, meshed)
    assert quiet.strip() == ""
    assert said.count("draws no mesh") == 1 and "--mesh spot is ignored" in said
    fg = np.abs(plain.astype(int) - plain[0, 0]).sum(2) > 30
    rows = np.flatnonzero(fg.any(1))
    assert rows[-1] - rows[0] > 0.85 * 160 and rows[0] >= 0.03 * 160
