"""ssao: both methods against exact answers (no occluders: A = 1; distance invariance) and
against the ray-traced truth (MAE, bias, correlation), plus the analytic probes' errors."""

from __future__ import annotations

import numpy as np
import pytest
from shaderplay.meshes import ao_probe
from shaderplay.scene import Camera, Scene

SIZE = (96, 96)


def ao_image(session, mesh, camera, **values):
    """Render ssao and read its blurred AO target back (row 0 at the top)."""
    session.render_array("ssao", {"view": "ao", **values}, mesh=mesh,
                         scene=Scene(camera=camera), size=SIZE)
    rt = session.runtime("ssao")
    tgt = rt.targets["ao"]
    a = np.frombuffer(tgt.color.read(), np.float32).reshape(tgt.size[1], tgt.size[0])
    pos = rt.targets["gbuf"].colors[0]
    cov = np.frombuffer(pos.read(), np.float32).reshape(tgt.size[1], tgt.size[0], 4)[..., 3]
    return a[::-1], cov[::-1] > 0.5


def pixel_of(camera, point, size=SIZE):
    """Pixel (x, y from the top) where an object-space point lands (identity model)."""
    p = camera.projection(size[0] / size[1]) @ camera.view() @ np.append(point, 1.0)
    ndc = p[:3] / p[3]
    return (int((ndc[0] * 0.5 + 0.5) * size[0]), int((0.5 - ndc[1] * 0.5) * size[1]))


@pytest.mark.parametrize("method", ["1", "2"])
def test_no_occluders_in_range_gives_one(session, method):
    m, _, _, _ = ao_probe("plane")
    session.meshes["ssao-plane"] = m
    cam = Camera(yaw=0.0, pitch=0.0, distance=2.2)
    cam_tilted = Camera(yaw=25.0, pitch=20.0, distance=2.6)
    for c in (cam, cam_tilted):
        a, cov = ao_image(session, "ssao-plane", c, method=method, radius=0.2)
        h, w = a.shape
        centre = a[h // 4: 3 * h // 4, w // 4: 3 * w // 4][cov[h // 4: 3 * h // 4,
                                                               w // 4: 3 * w // 4]]
        assert centre.size > 100
        assert np.all(np.abs(centre - 1.0) <= 0.01), (method, float(centre.min()))


@pytest.mark.parametrize("method", ["1", "2"])
def test_distance_invariant_settings_do_not_change_with_camera_distance(session, method):
    """R in mesh units; method 2 sizes its disks by the area a sample stands for."""
    m, i, _, _ = ao_probe("box-corner")
    session.meshes["ssao-corner"] = m
    point = m.positions[i] + np.array([0.12, 0.0, 0.12])
    vals = []
    for dist in (2.6, 3.6):
        cam = Camera(yaw=45.0, pitch=35.0, distance=dist, target=(-0.6, -0.7, -0.6))
        a, _ = ao_image(session, "ssao-corner", cam, method=method, radius=0.3, samples=32)
        x, y = pixel_of(cam, point)
        vals.append(float(a[y - 1: y + 2, x - 1: x + 2].mean()))
    assert vals[0] < 0.95  # the corner does occlude there
    assert abs(vals[0] - vals[1]) <= 0.05, vals


def test_truth_and_both_methods_measured(session, capfd):
    fx = session.runtime("ssao").effect
    session.render_array("ssao", {"view": "error", "truth_rays": 256, "truth_scale": 0.25},
                         mesh="box-corner", size=(128, 128))
    st = type(fx).stats
    assert set(st) == {"method 1", "method 2"}
    for s in st.values():
        assert s["pixels"] > 200
        assert 0.0 <= s["mae"] <= 0.1 and abs(s["bias"]) <= s["mae"] + 1e-9
        assert s["corr"] > 0.5
    err = capfd.readouterr().err
    assert "ssao vs ray-traced truth" in err and "method 2: MAE" in err


def test_truth_is_one_on_the_open_plane(session):
    m, _, _, _ = ao_probe("plane")
    session.meshes["truth-plane"] = m
    session.render_array("ssao", {"view": "truth", "radius": 0.3, "truth_rays": 64},
                         mesh="truth-plane", scene=Scene(camera=Camera(yaw=0, pitch=30,
                                                                       distance=2.5)),
                         size=(64, 64))
    fx = session.runtime("ssao").effect
    a, cov = fx._truth[1], fx._truth[2]
    assert cov.sum() > 50 and np.all(a[cov] == 1.0)


def test_analytic_probes_ssao_error_reported(session):
    """SSAO at the analytic scenes' probes (the numbers go to docs/notes via bench_ao)."""
    out = {}
    for name in ("wall-foot", "box-corner"):
        m, i, exact, feeler = ao_probe(name)
        session.meshes[f"ssao-{name}"] = m
        p = m.positions[i]
        cam = Camera(yaw=60.0, pitch=40.0, distance=2.0, target=tuple(p))
        for method in ("1", "2"):
            a, _ = ao_image(session, f"ssao-{name}", cam, method=method, radius=0.5,
                            samples=32)
            x, y = pixel_of(cam, p + m.normals[i] * 0.0 + np.array([0.01, 0.0, 0.01]))
            out[(name, method)] = float(a[y, x]) - exact
    # SSAO only sees what the camera sees; it detects the walls (A well below 1)
    assert all(abs(e) < 0.5 for e in out.values()), out
