"""Displacement mapping against exact answers: the depth each pixel writes vs a CPU ray march of
the analytic sine field on the plane (and its error shrinking with refinement), the outline of
a displaced sphere vs its analytic radius, height 0 vs plain Phong, missed rays writing nothing,
and the 16-bit height map arriving with more than 256 levels."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shaderplay.renderer import Frame
from shaderplay.scene import Camera, Scene

from tests.conftest import shared_model

SIZE = (128, 128)
#: the plane seen about 45 degrees off its normal, every pixel's ray inside the slab
PLANE_CAM = (30.0, 35.0, 3.0)
SINE = {"height_field": "sine", "tiling": (2.0, 2.0), "height_scale": 0.15, "steps": 32}


# --------------------------------------------------------------------------- CPU reference


def pixel_rays(cam: Camera, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Eye (3,) and unit ray directions (H, W, 3) through the pixel centres, GL row order
    (row 0 at the bottom), world = object space (the scene's model matrix is the identity)."""
    w, h = size
    inv = np.linalg.inv(cam.projection(w / h) @ cam.view())
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = (np.arange(h) + 0.5) / h * 2 - 1
    nx, ny = np.meshgrid(x, y)
    far = np.stack([nx, ny, np.ones_like(nx), np.ones_like(nx)], -1) @ inv.T
    far = far[..., :3] / far[..., 3:]
    eye = cam.eye()
    d = far - eye
    return eye, d / np.linalg.norm(d, axis=-1, keepdims=True)


def sine_height(x: np.ndarray, y: np.ndarray, k: tuple[float, float]) -> np.ndarray:
    """heightfields.glsl's sine field on the plane's UVs u = (x + 1) / 2, v = (y + 1) / 2."""
    u, v = (x + 1) / 2, (y + 1) / 2
    return 0.5 + 0.5 * np.sin(2 * np.pi * k[0] * u) * np.sin(2 * np.pi * k[1] * v)


def march_plane(eye: np.ndarray, d: np.ndarray, big_h: float, k: tuple[float, float],
                samples: int = 800) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The first hit of each ray with the solid {|x|, |y| <= 1, 0 <= z <= H h(x, y)}:
    (distance along the ray or nan, the slab segment's length, the hit mask). Dense samples
    find the first bracket, 50 bisections pin it down (to ~1e-15)."""
    lo = np.array([-1.0, -1.0, 0.0])
    hi = np.array([1.0, 1.0, big_h])
    with np.errstate(divide="ignore", invalid="ignore"):
        t0, t1 = (lo - eye) / d, (hi - eye) / d
    s_in = np.nanmax(np.minimum(t0, t1), -1)
    s_out = np.nanmin(np.maximum(t0, t1), -1)
    inside = s_out > np.maximum(s_in, 0)
    s_in, s_out = np.maximum(s_in, 0), np.where(inside, s_out, 0)

    def f(s):
        p = eye + s[..., None] * d
        return p[..., 2] - big_h * sine_height(p[..., 0], p[..., 1], k)

    s = s_in[..., None] + (s_out - s_in)[..., None] * np.linspace(0, 1, samples)
    below = f(np.moveaxis(s, -1, 0)).transpose(1, 2, 0) <= 0
    hit = inside & below.any(-1)
    first = below.argmax(-1)
    b = np.take_along_axis(s, first[..., None], -1)[..., 0]
    a = np.take_along_axis(s, np.maximum(first - 1, 0)[..., None], -1)[..., 0]
    a = np.where(first == 0, b, a)
    for _ in range(50):
        m = 0.5 * (a + b)
        under = f(m) <= 0
        a, b = np.where(under, a, m), np.where(under, m, b)
    return np.where(hit, b, np.nan), s_out - s_in, hit


# --------------------------------------------------------------------------- GPU side


def render(session, values: dict, mesh: str, cam: tuple[float, float, float],
           size: tuple[int, int] = SIZE) -> tuple[np.ndarray, np.ndarray]:
    """(sRGB uint8 image (H, W, 3) with row 0 at the bottom, depth buffer (H, W)); no MSAA,
    so every pixel's depth is the one its centre's ray wrote."""
    img = session.render_array("displacement", values, mesh=mesh,
                               scene=Scene(camera=Camera(*cam)), size=size, msaa=0)
    depth = np.frombuffer(session.renderer.output_target(size).depth.read(), np.float32)
    return img[::-1], depth.reshape(size[1], size[0]).copy()


def depth_to_distance(depth: np.ndarray, cam: Camera, size: tuple[int, int]) -> np.ndarray:
    """Distance from the eye of the point each depth-buffer value stands for."""
    w, h = size
    inv = np.linalg.inv(cam.projection(w / h) @ cam.view())
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = (np.arange(h) + 0.5) / h * 2 - 1
    nx, ny = np.meshgrid(x, y)
    p = np.stack([nx, ny, 2 * depth.astype(np.float64) - 1, np.ones_like(nx)], -1) @ inv.T
    return np.linalg.norm(p[..., :3] / p[..., 3:] - cam.eye(), axis=-1)


def depth_errors(session, refine: int) -> tuple[np.ndarray, np.ndarray, int, int]:
    """|GPU distance - exact distance| on pixels both hit, the search step there (the ray's
    way through the height range H, over the step count), and the numbers of pixels whose
    hit/miss the GPU got wrong and that both hit."""
    cam = Camera(*PLANE_CAM)
    _, depth = render(session, {**SINE, "refine": refine}, "plane", PLANE_CAM)
    eye, d = pixel_rays(cam, SIZE)
    exact, slab, hit = march_plane(eye, d, SINE["height_scale"], SINE["tiling"])
    gpu_hit = depth < 1.0
    both = hit & gpu_hit
    err = np.abs(depth_to_distance(depth, cam, SIZE) - exact)[both]
    step = SINE["height_scale"] / np.abs(d[..., 2]) / SINE["steps"]
    return err, step[both], int((hit != gpu_hit).sum()), int(both.sum())


def test_sine_plane_depth_matches_cpu_ray_march(session) -> None:
    """Each pixel's written depth is the exact first hit to within the search step."""
    err, step, wrong, n = depth_errors(session, refine=0)
    assert n > 0.6 * SIZE[0] * SIZE[1], "the plane should fill most of the image"
    assert wrong <= 0.002 * n, f"{wrong} pixels hit where the exact march misses or vice versa"
    # refine 0 returns the middle of the bracketing step: within half a step (+ depth quantum)
    assert (err <= 0.5 * step + 2e-5).all(), f"worst {(err / step).max():.2f} steps"
    assert err.max() > 0.05 * step.max(), "a linear search alone can't be this exact"


def test_depth_error_shrinks_with_refinement(session) -> None:
    """Slow on purpose (5-8 s on a 2-core machine): three compile-time variants of the ray
    march (refine 0, 2, 5), each JIT-compiled, and the CPU's exact march of every pixel for
    each; the point is how the error falls from one to the next."""
    worst, mean = [], []
    for refine in (0, 2, 5):
        err, step, _, _ = depth_errors(session, refine)
        assert (err <= step / 2 ** (refine + 1) + 2e-5).all(), \
            f"refine {refine}: worst {(err / step).max():.4f} steps"
        worst.append(err.max())
        mean.append(err.mean())
    assert worst[0] > worst[1] > worst[2] and mean[0] > 2 * mean[1] > 4 * mean[2], (worst, mean)


def outline_radius(depth: np.ndarray) -> float:
    """Radius in pixels of the disc of covered (depth-written) pixels, from its area."""
    return math.sqrt((depth < 1.0).sum() / math.pi)


def analytic_radius(radius: float, distance: float, size: int, fov: float = 40.0) -> float:
    """Image radius in pixels of a sphere seen from ``distance`` (perspective)."""
    half = math.asin(radius / distance)
    return math.tan(half) / math.tan(math.radians(fov) / 2) * size / 2


@pytest.mark.parametrize("big_h", [0.0, 0.25, 0.5])
def test_sphere_outline_grows_by_the_height(session, big_h: float) -> None:
    """The shell field (h = 1) on the unit sphere: the outline is the sphere of radius 1 + H."""
    cam = (0.0, 0.0, 6.0)
    _, depth = render(session, {"height_field": "shell", "height_scale": big_h}, "sphere", cam,
                      (256, 256))
    expected = analytic_radius(1.0 + big_h, 6.0, 256)
    assert abs(outline_radius(depth) - expected) < 0.6, (outline_radius(depth), expected)


def test_sphere_outline_of_a_bumpy_field_lies_between(session) -> None:
    """Sine bumps of height H: the outline leaves the base sphere and never passes 1 + H."""
    cam, big_h = (0.0, 0.0, 6.0), 0.4
    img, depth = render(session, {"height_field": "sine", "height_scale": big_h,
                                  "tiling": (12.0, 6.0)}, "sphere", cam, (256, 256))
    ys, xs = np.nonzero(depth < 1.0)
    r = np.hypot(xs + 0.5 - 128, ys + 0.5 - 128)
    assert r.max() <= analytic_radius(1.0 + big_h, 6.0, 256) + 0.75
    assert r.max() > analytic_radius(1.0 + 0.7 * big_h, 6.0, 256)
    assert outline_radius(depth) > analytic_radius(1.0 + 0.15 * big_h, 6.0, 256)


@pytest.mark.parametrize("mesh", ["plane", "sphere", "torus"])
def test_height_zero_is_plain_phong(session, mesh: str) -> None:
    """H = 0 reproduces the undisplaced mesh, Phong lit (the bump-mapping effect at amplitude
    0 is plain Phong), within 1/255."""
    colour = (0.6, 0.45, 0.3)
    cam = (30.0, 35.0, 3.2)
    disp, _ = render(session, {"height_scale": 0.0, "low_color": colour, "high_color": colour,
                               "specular": 0.5, "shininess": 40.0}, mesh, cam)
    plain = session.render_array("bumpy", {"amplitude": 0.0, "base_color": colour,
                                           "specular": 0.5, "shininess": 40.0},
                                 mesh=mesh, scene=Scene(camera=Camera(*cam)), size=SIZE,
                                 msaa=0)[::-1]
    diff = np.abs(disp.astype(int) - plain.astype(int))
    assert diff.max() <= 1, f"{(diff > 1).sum()} pixels differ by up to {diff.max()}"


def test_a_missed_ray_writes_nothing(session, monkeypatch) -> None:
    """Rays that pass through prisms without hitting the height field leave the colour and
    depth of what is behind (a backdrop drawn first) exactly as they were."""
    cam = Camera(40.0, 12.0, 3.0)            # grazing: many rays cross prisms and miss
    rt = session.runtime("displacement")
    r = session.renderer
    monkeypatch.setattr(r, "msaa", 0)        # single-sample output: texels are pixels
    mesh = session.mesh("plane")
    vals = {**rt.schema.defaults(), **SINE, "height_scale": 0.3}
    scene = Scene(camera=cam)
    out = r.output_target(SIZE)
    frame = Frame(r, rt, vals, r.gpu_mesh(mesh), scene, SIZE, 0.0, out)
    back = np.diag([4.0, 4.0, 1.0, 1.0])
    back[:3, 3] = (0.0, 0.0, -0.6)           # the plane, 4x bigger and 0.6 behind: a backdrop
    mvp = (frame.proj @ frame.view @ back).astype(np.float32).T.tobytes()

    def read() -> tuple[np.ndarray, np.ndarray]:
        colour = np.frombuffer(out.color.read(), np.float16).reshape(SIZE[1], SIZE[0], 4)
        depth = np.frombuffer(out.depth.read(), np.float32).reshape(SIZE[1], SIZE[0])
        return colour.astype(np.float32), depth.copy()

    frame.clear()
    frame.draw_mesh("plain", uniforms={"u_mvp": mvp})
    back_colour, back_depth = read()
    rt.effect.draw(frame)
    colour, depth = read()
    eye, d = pixel_rays(cam, SIZE)
    _, _, hit = march_plane(eye, d, 0.3, SINE["tiling"])
    # the prisms' screen footprint: where the top or the walls of the slab are crossed
    _, slab, _ = march_plane(eye, d, 0.3, SINE["tiling"], samples=2)
    missed = (slab > 0) & ~hit
    missed &= ~np.roll(hit, 1, 0) & ~np.roll(hit, -1, 0) & ~np.roll(hit, 1, 1) & \
        ~np.roll(hit, -1, 1)                 # away from the hit/miss edge (sub-pixel)
    assert missed.sum() > 300, "the camera should see rays miss inside the prisms"
    assert (back_depth[missed] < 1.0).mean() > 0.5, "the backdrop should be behind them"
    np.testing.assert_array_equal(depth[missed], back_depth[missed])
    np.testing.assert_array_equal(colour[missed], back_colour[missed])


def bilinear_repeat(a: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """GL_LINEAR + GL_REPEAT lookup of a (H, W) array (row 0 = v 0) at texture coords u, v."""
    h, w = a.shape
    x, y = u * w - 0.5, v * h - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - x0, y - y0
    def at(i, j):
        return a[j % h, i % w]
    return (at(x0, y0) * (1 - fx) * (1 - fy) + at(x0 + 1, y0) * fx * (1 - fy)
            + at(x0, y0 + 1) * (1 - fx) * fy + at(x0 + 1, y0 + 1) * fx * fy)


def test_height_map_arrives_with_16_bits(session) -> None:
    """The 16-bit height map, seen straight down on the plane: the displaced height in every
    pixel is the map's 16-bit value there (within 1/4000), which an 8-bit copy misses by up to
    1/510. So the shader gets more than 256 levels."""
    from shaderplay.textures import read_data, resolve_texture

    big_h, cam = 0.25, (0.0, 0.0, 3.0)
    vals = {"height_field": "image", "tiling": (1.0, 1.0), "height_scale": big_h,
            "steps": 32, "refine": 12}
    _, depth = render(session, vals, "plane", cam)
    camera = Camera(*cam)
    eye, d = pixel_rays(camera, SIZE)
    hit = depth < 1.0
    p = eye + depth_to_distance(depth, camera, SIZE)[..., None] * d
    p = p[hit & (np.abs(p[..., 0]) < 0.98) & (np.abs(p[..., 1]) < 0.98)]
    h_gpu = p[:, 2] / big_h
    raw = read_data(resolve_texture("displacement/rings-16bit.png", []))[..., 0]
    assert raw.dtype == np.uint16 and len(np.unique(raw)) > 256
    u, v = (p[:, 0] + 1) / 2, (p[:, 1] + 1) / 2
    ref16 = bilinear_repeat(raw / 65535.0, u, v)
    ref8 = bilinear_repeat(np.round(raw / 257.0) / 255.0, u, v)
    assert len(h_gpu) > 0.8 * SIZE[0] * SIZE[1]
    err16, err8 = np.abs(h_gpu - ref16), np.abs(h_gpu - ref8)
    assert err16.max() < 1 / 4000, err16.max()
    assert err8.max() > 1 / 1000, "the test could not tell 8 from 16 bits"
    assert len(np.unique(np.round(h_gpu * 65535))) > 256


def test_fallback_projection_on_a_mesh_without_uvs(session) -> None:
    """The plane's own UVs are (x + 1) / 2, (y + 1) / 2, which is also what the box projection
    gives it: without UVs it renders the same image."""
    from shaderplay.meshes import Mesh

    plane = session.mesh("plane")
    session.meshes["plane-without-uvs"] = Mesh("plane-without-uvs", plane.positions,
                                               plane.normals, plane.faces, None)
    for field in ("sine", "bricks"):
        vals = {**SINE, "height_field": field}
        with_uvs, d1 = render(session, vals, "plane", PLANE_CAM)
        without, d2 = render(session, vals, "plane-without-uvs", PLANE_CAM)
        assert np.abs(with_uvs.astype(int) - without.astype(int)).max() <= 1
        np.testing.assert_allclose(d1, d2, atol=1e-6)


def test_spot_silhouette_grows(session) -> None:
    """On a real mesh with UVs (spot) the shell field makes the outline bigger: the displaced
    silhouette covers more pixels than the undisplaced one, and all of it."""
    spot = str(shared_model("spot.obj"))
    cam = (30.0, 20.0, 3.4)
    _, flat = render(session, {"height_field": "shell", "height_scale": 0.0}, spot, cam)
    _, grown = render(session, {"height_field": "shell", "height_scale": 0.05}, spot, cam)
    assert (grown < 1).sum() > 1.1 * (flat < 1).sum()
    assert ((flat < 1) & ~(grown < 1)).sum() <= 2


def test_self_shadow_matches_a_cpu_shadow_march(session) -> None:
    """Self-shadowing on the sine plane under a low light: the pixels the shader darkens are
    those whose hit point a CPU march towards the light finds under the height field. Slow on
    purpose (3-5 s): two renders of 64-step prisms and a 400-step CPU march for every pixel."""
    from shaderplay.scene import Light

    big_h, k = 0.2, (3.0, 3.0)
    light = np.array([1.0, 0.3, 0.45])
    light /= np.linalg.norm(light)
    cam = Camera(*PLANE_CAM)
    vals = {**SINE, "height_scale": big_h, "tiling": k, "steps": 64, "specular": 0.0}
    scene = Scene(camera=cam, light=Light(direction=tuple(light)))
    lin = {}
    for shadow in (False, True):
        lin[shadow] = session.render_array("displacement", {**vals, "self_shadow": shadow},
                                           mesh="plane", scene=scene, size=SIZE, msaa=0,
                                           linear=True)[::-1]
    eye, d = pixel_rays(cam, SIZE)
    exact, _, hit = march_plane(eye, d, big_h, k)
    p = eye + np.nan_to_num(exact)[..., None] * d
    # the CPU's normal of the height field, to keep to pixels the light clearly reaches
    u, v = (p[..., 0] + 1) / 2, (p[..., 1] + 1) / 2
    w = 2 * np.pi * np.asarray(k)
    dhx = 0.5 * big_h * w[0] * np.cos(w[0] * u) * np.sin(w[1] * v) / 2
    dhy = 0.5 * big_h * w[1] * np.sin(w[0] * u) * np.cos(w[1] * v) / 2
    n = np.stack([-dhx, -dhy, np.ones_like(dhx)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    lit_side = hit & (n @ light > 0.3) & (p[..., 2] < big_h * 0.98)
    # march from each hit towards the light until above the slab (bias as the shader's 1%)
    s_max = (big_h - p[..., 2]) / light[2]
    s = np.linspace(0, 1, 401)[1:] * s_max[..., None]
    q = p[..., None, :] + s[..., None] * light
    blocked = (q[..., 2] < big_h * (sine_height(q[..., 0], q[..., 1], k) - 0.01)).any(-1)
    gpu_dark = lin[True].mean(-1) < lin[False].mean(-1) - 0.02
    both = lit_side
    assert blocked[both].mean() > 0.1, "the light should cast shadows here"
    agree = (blocked == gpu_dark)[both].mean()
    assert agree > 0.97, f"shadowed/lit agree on {agree:.1%} of the lit-side pixels"
