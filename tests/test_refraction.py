"""The refraction effect against exact answers: the sphere's closed-form exit directions, an
identity refraction at IOR 1, total internal reflection exactly beyond the critical angle (a
cube), the dynamic cube map's one-pass vs six-pass faces, and a CPU ray-traced reference."""

from __future__ import annotations

import numpy as np
import pytest
from shaderplay.color import linear_to_srgb_np
from shaderplay.cubemaps import read_cube
from shaderplay.scene import Camera, Scene

from tests.conftest import shared_model

SIZE = (192, 192)


def scene(yaw=0.0, pitch=0.0, distance=3.6, model=None):
    s = Scene(camera=Camera(yaw=yaw, pitch=pitch, distance=distance))
    if model is not None:
        s.model = model
    return s


def render(session, values, mesh="sphere", sc=None, size=SIZE, msaa=0):
    """Linear pixels; single-sampled by default: each pixel is its centre ray, as the exact
    answers are computed."""
    base = {"background": True, "environment": "sky"}
    base.update(values)
    return session.render_array("refraction", base, mesh=mesh, scene=sc or scene(), size=size,
                                linear=True, msaa=msaa)


def camera_rays(sc, size):
    from shaderplay._effects.refraction.reference import camera_rays as rays

    cam = sc.camera
    eye, d = rays(cam.view(), cam.projection(size[0] / size[1]), size)
    w, h = size
    return eye.reshape(h, w, 3)[::-1], d.reshape(h, w, 3)[::-1]  # row 0 = top, as rendered


def refract(i, n, eta):
    c = np.sum(n * i, -1, keepdims=True)
    k = 1 - eta ** 2 * (1 - c ** 2)
    t = eta * i - (eta * c + np.sqrt(np.maximum(k, 0))) * n
    return t, k[..., 0] < 0


def angle_deg(a, b):
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    return np.degrees(np.arccos(np.clip(np.sum(a * b, -1), -1, 1)))


# --- the sphere in closed form ------------------------------------------------------------
def sphere_exits(sc, size, ior):
    """Exact exit directions of the unit sphere, and the pixels well inside its silhouette."""
    eye, d = camera_rays(sc, size)
    b = np.sum(eye * d, -1)
    disc = b ** 2 - (np.sum(eye * eye, -1) - 1)
    hit = disc > 0
    t = -b - np.sqrt(np.maximum(disc, 0))
    p1 = eye + d * t[..., None]
    t1, _ = refract(d, p1, 1 / ior)
    p2 = p1 + t1 * (-2 * np.sum(p1 * t1, -1))[..., None]
    t2, _ = refract(t1, -p2, ior)
    # the tessellated silhouette and the rim's grazing pixels are not "visible pixels"
    inner = hit & (disc > 0.0 + 0.04 * np.max(disc))
    return t2, inner


def exit_error(session, iterations, mode="both", ior=1.5):
    sc = scene()
    got = render(session, {"view": "exit_direction", "iterations": iterations,
                           "exit_search": mode, "ior": ior}, sc=sc)
    want, inner = sphere_exits(sc, SIZE, ior)
    return float(angle_deg(got[inner], want[inner]).mean())


def test_sphere_exit_direction_error_falls_with_iterations(session):
    errors = {n: exit_error(session, n) for n in (1, 2, 3, 5, 8)}
    search_only = {n: exit_error(session, n, "search") for n in (5, 8)}
    approx = exit_error(session, 0, "approximation")
    print(f"\nsphere, mean exit-direction error (deg): both {errors}; search only {search_only}; "
          f"distance approximation alone {approx:.3f}")
    assert errors[5] <= 0.5 and errors[8] <= 0.1
    assert search_only[5] <= 0.5 and search_only[8] <= 0.1
    seq = [errors[n] for n in (1, 2, 3, 5, 8)]
    assert all(a >= b for a, b in zip(seq, seq[1:], strict=False)), seq


# --- identity at IOR 1 ----------------------------------------------------------------------
@pytest.mark.parametrize("env", ["sky", "studio"])
def test_ior_one_reproduces_the_environment(session, env):
    far = np.eye(4)
    far[:3, 3] = (0.0, 0.0, 1e4)  # the object out of view: the environment alone
    values = {"ior": 1.0, "density": 0.0, "fresnel": False, "environment": env}
    with_object = render(session, values, sc=scene(yaw=20, pitch=10))
    alone = render(session, values, sc=scene(yaw=20, pitch=10, model=far))
    a8 = np.round(linear_to_srgb_np(with_object) * 255)
    b8 = np.round(linear_to_srgb_np(alone) * 255)
    assert np.abs(a8 - b8).max() <= 1
    # and the object was really drawn (IOR 1.5 distorts the same pixels)
    bent = np.round(linear_to_srgb_np(render(session, {**values, "ior": 1.5},
                                             sc=scene(yaw=20, pitch=10))) * 255)
    assert (np.abs(bent - b8).max(-1) > 8).mean() > 0.1


# --- total internal reflection on a cube --------------------------------------------------
def cube_exits(sc, size, ior):
    """Rays through the cube [-1,1]^3: entry on the face towards the camera, exit face, TIR."""
    eye, d = camera_rays(sc, size)
    inv = 1 / np.where(np.abs(d) < 1e-12, 1e-12, d)
    t_lo, t_hi = (-1 - eye) * inv, (1 - eye) * inv
    t_near = np.minimum(t_lo, t_hi).max(-1)
    t_far = np.maximum(t_lo, t_hi).min(-1)
    hit = t_far > t_near
    axis1 = np.minimum(t_lo, t_hi).argmax(-1)
    p1 = eye + d * t_near[..., None]
    n1 = np.zeros_like(d)
    np.put_along_axis(n1, axis1[..., None], np.sign(np.take_along_axis(p1, axis1[..., None], -1)),
                      -1)
    t1, _ = refract(d, n1, 1 / ior)
    inv1 = 1 / np.where(np.abs(t1) < 1e-12, 1e-12, t1)
    t_exit = np.maximum((-1 - p1) * inv1, (1 - p1) * inv1)
    axis2 = t_exit.argmin(-1)
    p2 = p1 + t1 * t_exit.min(-1)[..., None]
    n2 = np.zeros_like(d)
    np.put_along_axis(n2, axis2[..., None], np.sign(np.take_along_axis(t1, axis2[..., None], -1)),
                      -1)
    cos_in = np.sum(t1 * n2, -1)
    margin = ior ** 2 * (1 - cos_in ** 2) - 1  # > 0: beyond the critical angle
    # distance of the exit point from the exit face's edges
    other = np.sort(np.abs(p2), -1)[..., 1]
    return hit, t1, n2, margin, other, d, n1


@pytest.mark.parametrize("ior", [1.12, 1.3])
def test_total_internal_reflection_exactly_beyond_the_critical_angle(session, ior):
    sc = scene(yaw=35, pitch=0, distance=4.5)
    got = render(session, {"view": "exit_direction", "ior": ior, "iterations": 8,
                           "tir": "reflect"}, mesh="cube", sc=sc)
    hit, t1, n2, margin, edge, d, n1 = cube_exits(sc, SIZE, ior)
    refr, _ = refract(t1, -n2, ior)
    refl = t1 - 2 * np.sum(t1 * n2, -1, keepdims=True) * n2
    front_face = np.abs(np.sum(d * n1, -1)) > 0.2
    clear = hit & front_face & (edge < 0.9) & (np.abs(margin) > 0.02)
    tir = clear & (margin > 0)
    ok = clear & ~tir
    assert tir.sum() > 200 and ok.sum() > 200  # both sides of the critical angle are in view
    err_tir = angle_deg(got[tir], refl[tir])
    err_ok = angle_deg(got[ok], refr[ok])
    # classified right: the rendered direction is the reflected one exactly where it must be
    assert (err_tir < 2.0).mean() > 0.99, np.percentile(err_tir, [50, 99])
    assert (err_ok < 2.0).mean() > 0.99, np.percentile(err_ok, [50, 99])


# --- dynamic environment ------------------------------------------------------------------
def test_dynamic_cube_one_layered_pass_equals_six_face_passes(session):
    faces = {}
    for mode in ("one", "six"):
        render(session, {"environment": "dynamic", "cube_passes": mode}, size=(64, 64))
        faces[mode] = read_cube(session.runtime("refraction").targets["dynamic"].color)
    diff = np.abs(faces["one"] - faces["six"])
    print(f"\ndynamic cube: max |one - six| per face {diff.max(axis=(1, 2, 3))}")
    assert diff.max(axis=(1, 2, 3)).max() <= 1 / 255
    assert faces["one"][..., :3].std() > 0.05  # a scene, not a clear colour
    effect = session.runtime("refraction").effect
    assert set(effect.cube_ms) == {"one", "six"} and "one pass" in effect.hud_lines[0]


# --- CPU reference ------------------------------------------------------------------------
def psnr(a, b):
    a8 = np.round(linear_to_srgb_np(a) * 255)
    b8 = np.round(linear_to_srgb_np(b) * 255)
    mse = np.mean((a8 - b8) ** 2)
    return float(10 * np.log10(255 ** 2 / max(mse, 1e-12)))


@pytest.mark.parametrize("mesh,floor", [("sphere", 50.0), ("spot.obj", 24.0),
                                        ("stanford-bunny.obj", 23.0)])
def test_cpu_reference_psnr(session, mesh, floor):
    from shaderplay._effects.refraction.reference import render as reference_render

    name = mesh if mesh == "sphere" else str(shared_model(mesh))
    sc = scene(yaw=20, pitch=10, distance=3.6)
    m = session.mesh(name)
    sc.camera.distance = max(sc.camera.distance, sc.camera.fit_distance(m.positions))
    values = dict(session.runtime("refraction").schema.defaults())
    values.update({"environment": "studio", "iterations": 8, "density": 0.6})
    got = render(session, values, mesh=name, sc=sc)
    env = read_cube(_env(session, "studio", values["env_size"]))
    want = reference_render(m, sc.camera.view(), sc.camera.projection(1.0), SIZE, env, values)
    value = psnr(got, want)
    print(f"\nCPU reference PSNR on {mesh}: {value:.1f} dB")
    assert value >= floor


def _env(session, name, size):
    from shaderplay.cubemaps import environment
    return environment(session.runtime("refraction"), name, size)
