"""Cube-map targets, layered depth and environment cube maps (plugin API item G), through the
``cubeshot`` fixture effect: exact answers, not goldens."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from shaderplay import glraw
from shaderplay.cubemaps import cube_direction, environment, read_cube, sample_cube
from shaderplay.effect import Target
from shaderplay.errors import UserError
from shaderplay.headless import Session
from shaderplay.registry import discover

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "effects"


@pytest.fixture(scope="module")
def fx(session):
    return Session(discover([FIXTURES], entry_points=False))


def render(fx, show, size=(96, 48)):
    return fx.render_array("cubeshot", {"show": show}, mesh="sphere", size=size, linear=True)


def face_directions(n):
    s = (np.arange(n) + 0.5) / n
    S, T = np.meshgrid(s, s)  # row = t, column = s
    d = np.stack([cube_direction(f, S, T) for f in range(6)])
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def panorama_directions(w, h):
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h) + 0.5) / h
    U, V = np.meshgrid(u, v)
    phi, theta = (U - 0.5) * 2 * np.pi, (1 - V) * np.pi
    d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], -1)
    return d[::-1]  # render_array's row 0 is the image's top


def test_one_layered_pass_equals_six_face_passes(fx):
    render(fx, 0)
    rt = fx.runtime("cubeshot")
    one, six = read_cube(rt.targets["one"].color), read_cube(rt.targets["six"].color)
    assert one.shape == (6, 64, 64, 4)
    assert np.abs(one - six).max() <= 1 / 255
    # the sphere around the origin: each texel holds its own direction (GL's face convention)
    assert np.abs(one[..., :3] - (face_directions(64) * 0.5 + 0.5)).max() < 1e-4
    assert np.all(render(fx, 2) == 0.0)  # the difference view, drawn


def test_sampler_cube_finds_each_direction(fx):
    pano = render(fx, 0)
    want = panorama_directions(96, 48) * 0.5 + 0.5
    assert np.abs(pano - want).max() < 0.02  # bilinear between texels of a smooth function
    assert np.abs(render(fx, 1) - want).max() < 0.02


def test_layered_depth_array_written_per_layer_and_sampled_raw(fx):
    img = render(fx, 3)
    assert np.allclose(img, 3 / 8, atol=1e-3)  # layer 2 at depth 3/8, no comparison
    depth = fx.runtime("cubeshot").targets["stack"].depth
    layers = np.frombuffer(depth.read(), np.float32).reshape(6, 32, 32)
    assert np.allclose(layers, (np.arange(6)[:, None, None] + 1) / 8, atol=1e-6)


def test_cube_target_needs_square_size():
    with pytest.raises(ValueError, match="square"):
        Target("env", cube=True, size=(64, 32))
    with pytest.raises(ValueError, match="square"):
        Target("env", cube=True)


def test_procedural_environments(fx):
    rt = fx.runtime("cubeshot")
    checker = read_cube(environment(rt, "checker", 32))
    mean = checker[..., :3].mean(axis=(1, 2))
    assert mean[0].argmax() == 0 and mean[1].argmax() == 1 and mean[4].argmax() == 2  # +X red..
    sky = read_cube(environment(rt, "sky", 32))
    assert sky[2, ..., 2].mean() > sky[3, ..., 2].mean()  # blue sky above, ground below
    assert environment(rt, "sky", 32) is environment(rt, "sky", 32)  # cached
    assert np.allclose(render(fx, 4).mean(), sky[..., :3].mean(), atol=0.2)


def test_equirectangular_and_six_face_images(fx, tmp_path):
    from PIL import Image

    rt = fx.runtime("cubeshot")
    # an equirectangular image whose pixels encode their own direction
    w, h = 256, 128
    u, v = (np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h
    U, V = np.meshgrid(u, v)
    phi, theta = (U - 0.5) * 2 * np.pi, V * np.pi
    d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], -1)
    np.save(tmp_path / "dirs.npy", (d * 0.5 + 0.5).astype(np.float32))
    cube = read_cube(environment(rt, str(tmp_path / "dirs.npy"), 32))
    err = np.abs(cube[..., :3] - (face_directions(32) * 0.5 + 0.5))
    assert np.median(err) < 0.01 and err.max() < 0.1  # the poles squeeze many pixels
    colours = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0), (0, 255, 255), (255, 0, 255)]
    paths = []
    for i, c in enumerate(colours):
        a = np.zeros((16, 16, 3), np.uint8)
        a[:] = c
        a[0, :] = 255  # the first row of the file: the top of the face, as seen from inside
        Image.fromarray(a).save(tmp_path / f"f{i}.png")
        paths.append(str(tmp_path / f"f{i}.png"))
    faces = read_cube(environment(rt, paths, 16))
    for i, c in enumerate(colours):
        assert np.allclose(faces[i, 8, 8, :3], np.array(c) / 255, atol=1e-3)
        assert np.allclose(faces[i, 0, 8, :3], 1.0, atol=1e-3)
    # +X's top row looks up (+Y): the direction lookup agrees
    assert np.allclose(sample_cube(faces, np.array([[1.0, 0.99, 0.0]]))[0, :3], 1.0, atol=1e-3)


def test_environment_input_errors(fx, tmp_path):
    from PIL import Image

    rt = fx.runtime("cubeshot")
    with pytest.raises(UserError, match="not found"):
        environment(rt, "no-such.png", 16)
    Image.fromarray(np.zeros((10, 10, 3), np.uint8)).save(tmp_path / "sq.png")
    with pytest.raises(UserError, match="twice as wide"):
        environment(rt, str(tmp_path / "sq.png"), 16)
    with pytest.raises(UserError, match="six faces"):
        environment(rt, [str(tmp_path / "sq.png")] * 5, 16)


def test_hundred_reloads_leave_gl_objects_unchanged(fx):
    """Cube-map and layered targets (raw GL framebuffers) are released on every reload. Slow
    on purpose (~3 s): 100 real rebuilds, so one leaked object per reload shows."""
    from shaderplay.meshes import get_mesh
    from shaderplay.reload import LiveEffect, Snapshot, live_gl_objects

    entry = fx.registry.entry("cubeshot")
    live = LiveEffect(fx.renderer, "cubeshot", entry.folder, watch=False,
                      values={"show": 4})
    snap = Snapshot(live, get_mesh("sphere"), size=(32, 16))
    try:
        for _ in range(3):  # first reloads: one-time objects (caches) settle
            assert live.reload_now().ok and snap.render() is not None

        def counts():  # moderngl's count first: its gc pass frees other tests' dropped objects
            objects = live_gl_objects()
            return objects, glraw.live_names()
        before = counts()
        for _ in range(100):
            assert live.reload_now().ok
            assert snap.render() is not None
        after = counts()
    finally:
        snap.release()
        live.close()
    assert after == before
