"""Meshes: built-ins, real files normalised to unit size, bad files reported clearly."""

from __future__ import annotations

import numpy as np
import pytest
from shaderplay.errors import MeshError
from shaderplay.meshes import BUILTIN_MESHES, get_mesh, load_mesh

from tests.conftest import shared_model


@pytest.mark.parametrize("name", sorted(BUILTIN_MESHES))
def test_builtin_meshes_are_unit_sized_with_normals_and_uvs(name):
    m = get_mesh(name)
    extent = m.positions.max(0) - m.positions.min(0)
    assert extent.max() == pytest.approx(2.0, abs=1e-5)
    assert np.abs((m.positions.max(0) + m.positions.min(0)) / 2).max() < 1e-5
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-4)
    assert m.has_uvs and m.uvs.min() >= 0 and m.uvs.max() <= 1
    assert m.faces.max() < m.vertex_count


@pytest.mark.parametrize("name", sorted(BUILTIN_MESHES))
def test_builtin_winding_is_counter_clockwise_outwards(name):
    m = get_mesh(name)
    tri = m.positions[m.faces].astype(np.float64)
    fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    vn = m.normals[m.faces].mean(1)
    assert ((fn * vn).sum(1) > 0).mean() > 0.999


@pytest.mark.parametrize("model,uvs", [("spot.obj", True), ("stanford-bunny.obj", False),
                                       ("teapot.obj", False), ("suzanne.obj", None),
                                       ("fandisk.obj", None), ("cow.obj", None)])
def test_real_models_are_centred_and_unit_sized(model, uvs):
    m = load_mesh(shared_model(model))
    lo, hi = m.positions.min(0), m.positions.max(0)
    assert (hi - lo).max() == pytest.approx(2.0, abs=1e-4)
    assert np.abs((hi + lo) / 2).max() < 1e-4
    assert np.isfinite(m.normals).all()
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-3)
    if uvs is not None:
        assert m.has_uvs == uvs


def test_other_formats_and_scenes(tmp_path):
    import trimesh

    box = trimesh.creation.box((10.0, 20.0, 30.0))
    box.apply_translation((100, 0, 0))
    for ext in ("ply", "stl", "off", "glb"):
        p = tmp_path / f"box.{ext}"
        box.export(p)
        m = load_mesh(p)
        assert m.face_count == 12 and (m.positions.max(0) - m.positions.min(0)).max() == \
            pytest.approx(2.0)
    scene = trimesh.Scene([trimesh.creation.box(), trimesh.creation.icosphere()])
    p = tmp_path / "scene.glb"
    scene.export(p)
    assert load_mesh(p).face_count == 12 + 1280


@pytest.mark.parametrize("content,needle", [
    (None, "does not exist"), (b"", "is empty"),
    (b"v 0 0 0\nv 1 0 0\n", "has no faces"),
    (b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "1 vertex with NaN"),
    (b"v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n", "zero size"),
])
def test_bad_mesh_files(tmp_path, content, needle):
    p = tmp_path / "bad.obj"
    if content is not None:
        p.write_bytes(content)
    with pytest.raises(MeshError, match=needle) as e:
        load_mesh(p)
    assert "bad.obj" in str(e.value)  # every message names the file


def _obj(path, positions, faces) -> None:
    path.write_text("".join(f"v {float(x)!r} {float(y)!r} {float(z)!r}\n" for x, y, z in positions)
                    + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces))


@pytest.mark.parametrize("offset", [1e6, -3e7, 1e39])
def test_a_model_far_from_the_origin_keeps_its_detail(tmp_path, offset):
    """Centred and scaled in float64 before the cast to float32: a sphere at 1e6 (world or CAD
    coordinates) was quantised to 1/16 units first and drew as a lumpy ball; at 1e39 (finite in
    float64) the cast overflowed and the file was called "zero size"."""
    import warnings

    s = get_mesh("sphere")
    unit = s.positions.astype(np.float64) * 0.5  # radius 0.5 ...
    for name, shift in (("near", 0.0), ("far", offset)):
        scale = abs(offset) / 1e6 if abs(offset) > 1e30 else 1.0
        _obj(tmp_path / f"{name}.obj", unit * scale + shift, s.faces)
    near = load_mesh(tmp_path / "near.obj")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy overflow warning on the way
        far = load_mesh(tmp_path / "far.obj")
    np.testing.assert_allclose(far.positions, near.positions, atol=2e-6)
    np.testing.assert_allclose(far.normals, near.normals, atol=1e-5)


def test_a_ctrl_c_that_trimesh_swallows_still_stops_the_load(tmp_path, monkeypatch):
    """trimesh imports its optional dependencies under ``except BaseException``: a Ctrl+C
    pressed then was caught there, and the render went on to the end and exited 0. The press
    is counted (the CLI's SIGINT handler), so the load raises KeyboardInterrupt after all."""
    import trimesh
    from shaderplay import errors, meshcache

    monkeypatch.setenv(meshcache.LIMIT_ENV, "0")  # through trimesh, not the mesh cache
    real_load = trimesh.load

    def load_and_swallow_a_press(*a, **k):
        errors.INTERRUPTS[0] += 1  # what the handler does on SIGINT ...
        try:
            raise KeyboardInterrupt
        except BaseException:  # ... and what trimesh's optional imports do with it
            pass
        return real_load(*a, **k)

    monkeypatch.setattr(trimesh, "load", load_and_swallow_a_press)
    p = tmp_path / "t.obj"
    _obj(p, [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)])
    with pytest.raises(KeyboardInterrupt):
        load_mesh(p)
    monkeypatch.setattr(trimesh, "load", real_load)
    assert load_mesh(p).face_count == 1  # without a press: loads


def test_corrupt_binary_and_unknown_names(tmp_path):
    p = tmp_path / "bad.glb"
    p.write_bytes(b"glTF\x02\x00\x00\x00garbage" * 10)
    with pytest.raises(MeshError, match="bad.glb"):
        load_mesh(p)
    with pytest.raises(MeshError, match="unknown mesh 'blob': built-in meshes are sphere"):
        get_mesh("blob")
    with pytest.raises(MeshError, match="is a directory"):
        load_mesh(tmp_path)


def test_adjacency_is_cached_per_mesh():
    m = get_mesh("torus")
    a = m.adjacency()
    assert a.shape == (m.face_count, 6) and m.adjacency() is a


def test_spot_is_shipped_and_faces_the_default_camera():
    """`--mesh spot` works in any clone; its head (the top of the mesh: horns) is on the +z side,
    which the default camera (yaw 30) looks at."""
    from shaderplay.meshes import mesh_names
    from shaderplay.scene import Camera

    assert "spot" in mesh_names()
    m = get_mesh("spot")
    assert m.has_uvs and m.face_count == 5856
    p = m.positions
    head = p[p[:, 1] > np.percentile(p[:, 1], 97)]       # horns and ears
    tail = p[p[:, 2] < np.percentile(p[:, 2], 2)]
    assert head[:, 2].mean() > 0.2 and tail[:, 2].mean() < -0.8
    eye = Camera().eye()
    assert eye[2] > 0 and np.dot(eye / np.linalg.norm(eye), [0.0, 0.0, 1.0]) > 0.8
