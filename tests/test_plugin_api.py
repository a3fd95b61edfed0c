"""The plugin API's resources, per-draw state and vertex data (issue 9), through the apiprobe
fixture effect: each capability draws something compared with an exact answer."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from shaderplay.headless import Session
from shaderplay.registry import discover
from shaderplay.scene import Camera, Scene

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "effects"
_spec = importlib.util.spec_from_file_location("apiprobe_data", FIXTURES / "apiprobe" / "data.py")
data = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(data)


@pytest.fixture(scope="module")
def fx(session):
    return Session(discover([FIXTURES], entry_points=False))


def probe(fx, **values):
    fx.render_array("apiprobe", values, size=(32, 32), linear=True)
    rt = fx.runtime("apiprobe")
    raw = rt.targets["probe"].color.read()
    return np.frombuffer(raw, np.float32).reshape(data.SIZE, data.SIZE, 4)


# --- textures from arrays ----------------------------------------------------------------
@pytest.mark.parametrize("kind", ["2d", "2d_array", "3d", "cube"])
@pytest.mark.parametrize("dtype", ["u8", "u16", "f16", "f32"])
def test_array_textures_hold_exactly_what_was_given(fx, kind, dtype):
    ch = 4 if dtype in ("u8", "f32") else (1 if kind == "2d" else 2)
    arr = data.probe_data(kind, dtype, ch)
    layers = {"2d": [0], "2d_array": [0, 2], "3d": [1], "cube": range(6)}[kind]
    for layer in layers:
        got = probe(fx, case="arrays", kind=kind, dtype=dtype, channels=ch, layer=layer)
        want = data.normalised(arr if kind == "2d" else arr[layer])
        assert np.abs(got[..., :ch] - want).max() < 1e-6, (kind, dtype, layer)
        # missing channels read as GL's (0, 0, 1): an R texture is (r, 0, 0, 1)
        assert np.all(got[..., ch:3] == 0) and np.all(got[..., 3] == 1.0) if ch < 4 else True


def test_sixteen_bit_arrays_keep_all_65536_levels(fx):
    arr = data.probe_data("2d", "u16", 1)
    got = probe(fx, case="arrays", kind="2d", dtype="u16", channels=1)[..., 0]
    levels = np.round(got * 65535).astype(np.int64)
    assert (levels == arr[..., 0]).all()
    assert levels.flat[2] == 1                     # one level above black survives
    assert len(np.unique(levels)) > 60             # 64 texels, not 17 grey levels


def test_unsupported_dtype_is_a_clear_error(fx):
    from shaderplay.errors import EffectError
    from shaderplay.resources import Sampler, upload_texture

    with pytest.raises(EffectError, match="dtype int64 is not supported"):
        upload_texture(fx.renderer.ctx, np.zeros((2, 2), np.int64), "2d", Sampler())
    with pytest.raises(EffectError, match="6 square faces"):
        upload_texture(fx.renderer.ctx, np.zeros((5, 4, 4), np.uint8), "cube", Sampler())


def _wrap(i: np.ndarray, n: int, mode: str) -> np.ndarray:
    if mode == "repeat":
        return i % n
    if mode == "clamp":
        return np.clip(i, 0, n - 1)
    period = i % (2 * n)
    return np.where(period < n, period, 2 * n - 1 - period)


@pytest.mark.parametrize("wrap", ["repeat", "clamp", "mirror"])
def test_sampler_wrap_modes(fx, wrap):
    got = probe(fx, case="sampling", wrap=wrap, filter="nearest")[..., 0]
    ramp = data.ramp_checker()
    px = (np.arange(data.SIZE) + 0.5) / data.SIZE * 3.0 - 1.0  # uv of each probe texel
    idx = _wrap(np.floor(px * 4).astype(int), 4, wrap)
    want = ramp[idx[:, None], idx[None, :]]
    assert np.array_equal(got, want), f"{wrap}:\n{got}\n{want}"


def test_linear_filter_blends_and_nearest_does_not(fx):
    near = probe(fx, case="sampling", wrap="clamp", filter="nearest")[..., 0]
    lin = probe(fx, case="sampling", wrap="clamp", filter="linear")[..., 0]
    assert set(np.unique(near)) <= set(range(16))
    assert not set(np.unique(lin)) <= set(range(16))


def test_mipmaps_average_to_the_mean(fx):
    got = probe(fx, case="mipmaps")[..., 0]
    assert np.allclose(got, 0.5, atol=1e-3)


def test_uniform_and_storage_blocks_from_buffers(fx):
    got = probe(fx, case="blocks")
    assert np.allclose(got[..., :3], (0.25, 0.5, 0.75)) and np.allclose(got[..., 3], 55.0)


def test_compute_program_writes_a_buffer(fx):
    got = probe(fx, case="compute")[..., 0]
    assert np.array_equal(got.reshape(-1), np.arange(64, dtype=np.float32) ** 2)


# --- per-draw state ---------------------------------------------------------------------------
def state_image(fx, state):
    img = fx.render_array("apiprobe", {"case": "state", "state": state}, size=(30, 10),
                          linear=True, msaa=0)
    # three columns: A only (left third), A and B (middle), B only (right third)
    return [tuple(np.round(img[5, x], 2)) for x in (3, 15, 26)]


RED, GREEN, BLUE = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


@pytest.mark.parametrize("state,expected", [
    # depth test <: B (z .5) is behind A (z 0) in the middle; C (z .75) is behind both.
    # additive and colormask: B in front of A (z -.5)
    ("default", [RED, RED, GREEN]),
    ("back", [RED, RED, BLUE]),            # B is clockwise: culled; C shows through
    ("front", [BLUE, GREEN, GREEN]),       # A culled, B drawn; C (plain) only left
    ("nodepthwrite", [BLUE, BLUE, BLUE]),  # A and B wrote no depth: plain C covers them
    ("greater", [BLUE, BLUE, BLUE]),       # nothing passes > 1.0 (the cleared depth)
    ("additive", [(1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)]),
    ("colormask", [(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), GREEN]),
])
def test_per_draw_state(fx, state, expected):
    got = state_image(fx, state)
    for g, e in zip(got, expected, strict=True):
        assert np.allclose(g, e, atol=0.01), (state, got, expected)


def test_blend_modes_follow_their_equations(fx):
    # A (1,0,0,.5) over the black clear, then B (0,1,0,.5) over A in the middle
    alpha = state_image(fx, "alpha")
    assert np.allclose(alpha[0], (0.5, 0.0, 0.0), atol=0.01)
    assert np.allclose(alpha[1], (0.25, 0.5, 0.0), atol=0.01)
    pre = state_image(fx, "premultiplied")
    assert np.allclose(pre[0], (1.0, 0.0, 0.0), atol=0.01)
    assert np.allclose(pre[1], (0.5, 1.0, 0.0), atol=0.01)


def test_state_never_leaks_into_the_next_frame_or_effect(fx):
    """Depth write off and front culling, then the next frame and another effect render exactly
    as they do from a fresh start."""
    plain = fx.render_array("twopass", {}, size=(48, 48), linear=True).copy()
    default = state_image(fx, "default")
    for state in ("nodepthwrite", "front", "colormask", "greater", "additive"):
        state_image(fx, state)
        assert state_image(fx, "default") == default
        again = fx.render_array("twopass", {}, size=(48, 48), linear=True)
        assert np.array_equal(again, plain), state


def test_bad_state_is_a_located_error(fx, tmp_path):
    import shutil

    from shaderplay.errors import EffectError

    d = tmp_path / "badstate"
    shutil.copytree(FIXTURES / "apiprobe", d)
    p = d / "effect.py"
    p.write_text(p.read_text().replace('"front": {"cull": "front"}', '"front": {"cull": "up"}'))
    s = Session(discover([tmp_path], entry_points=False))
    with pytest.raises(EffectError) as e:
        s.render_array("badstate", {"case": "state", "state": "front"}, size=(8, 8))
    msg = str(e.value)
    assert "effect.py:" in msg and "cull='up'" in msg and "Traceback" not in msg


# --- extra vertex data -------------------------------------------------------------------
def test_per_vertex_and_per_face_attributes(fx):
    img = fx.render_array("apiprobe", {"case": "attrs"}, mesh="plane", size=(64, 64),
                          linear=True, msaa=0)   # single-sample: no edge blends of face ids
    mesh = fx.mesh("plane")
    inside = img[..., 2] > 0.5
    seed, face = img[..., 0][inside], img[..., 1][inside]
    assert 0.0 <= seed.min() and seed.max() <= 1.0 and seed.std() > 0.1   # interpolated seeds
    # a per-face value is constant over its face: only whole face ids appear
    ids = np.round(face).astype(int)
    assert np.allclose(face, ids, atol=0.02) and ids.min() >= 0
    assert len(np.unique(ids)) > 1 and ids.max() < mesh.face_count


def test_on_mesh_runs_when_the_mesh_changes(fx):
    cls = fx.registry.load("apiprobe")
    fx.render_array("apiprobe", {"case": "attrs"}, mesh="plane", size=(8, 8))
    cls.meshes_seen.clear()
    for m in ("plane", "sphere", "sphere", "plane"):
        fx.render_array("apiprobe", {"case": "attrs"}, mesh=m, size=(8, 8))
    assert cls.meshes_seen == ["sphere", "plane"]


def test_attributes_a_program_does_not_declare_are_skipped(fx):
    # the "state" programs declare none of in_seed/in_face: they draw as usual
    assert state_image(fx, "default") == [RED, RED, GREEN]


def test_wrong_attribute_shape_is_a_clear_error(fx):
    from shaderplay.attributes import AttributeStore
    from shaderplay.errors import EffectError

    store = AttributeStore(fx.mesh("plane"))
    with pytest.raises(EffectError, match=r"expected shape \("):
        store.set("in_ao", np.zeros(3))
    with pytest.raises(EffectError, match="mesh's own attribute"):
        store.set("in_normal", np.zeros(fx.mesh("plane").vertex_count))


# --- screen-space uniforms ------------------------------------------------------------------
def test_depth_reconstruction_matches_the_true_view_position(fx):
    cam = Scene(camera=Camera(yaw=20, pitch=35, distance=3))
    fx.render_array("apiprobe", {"case": "screen"}, mesh="sphere", scene=cam, size=(64, 64),
                    msaa=0)
    raw = fx.renderer.output_target((64, 64)).color.read()
    out = np.frombuffer(raw, np.float16).reshape(64, 64, 4).astype(np.float32)
    rt = fx.runtime("apiprobe")
    truth = np.frombuffer(rt.targets["view"].color.read(), np.float32).reshape(64, 64, 4)
    hit = truth[..., 3] > 0.5
    assert hit.sum() > 500
    err = np.abs(out[..., :3] - truth[..., :3])[hit]
    assert err.max() < 0.02 * 3          # half-float output of points ~3 units away
    assert np.allclose(out[..., 3][hit], -truth[..., 2][hit], rtol=0.01)   # linear depth


def test_standard_screen_uniforms_of_a_frame(fx):
    from shaderplay.renderer import Frame

    fx.render_array("apiprobe", {"case": "arrays"}, size=(40, 20))
    rt = fx.runtime("apiprobe")
    mesh = fx.renderer.gpu_mesh(fx.mesh("plane"))
    scene = Scene(camera=Camera(near=0.1, far=20.0))
    f = Frame(fx.renderer, rt, rt.schema.defaults(), mesh, scene, (40, 20), 0.0,
              fx.renderer.output_target((40, 20)))
    std = f._standard_uniforms()
    assert std["u_near"] == 0.1 and std["u_far"] == 20.0
    assert std["u_viewport"] == (40.0, 20.0) and std["u_pixel_size"] == (1 / 40, 1 / 20)
    inv = np.frombuffer(std["u_inv_proj"], np.float32).reshape(4, 4).T
    assert np.allclose(inv @ f.proj, np.eye(4), atol=1e-5)
    ivp = np.frombuffer(std["u_inv_view_proj"], np.float32).reshape(4, 4).T
    assert np.allclose(ivp @ (f.proj @ f.view), np.eye(4), atol=1e-4)


# --- ownership: nothing leaks -------------------------------------------------------------
def test_gl_objects_unchanged_after_100_reloads_mesh_changes_and_switches(fx, tmp_path):
    """Every resource kind (array textures of each kind, buffers, attributes, compute, targets)
    is released on reload, mesh change and effect switch. Slow on purpose (~4 s): 100 real
    rebuilds, so one leaked object per reload adds up to something the count sees."""
    from shaderplay.reload import LiveEffect, Snapshot, live_gl_objects

    cases = [dict(case="arrays", kind=k, dtype="u16", channels=2)
             for k in ("2d", "2d_array", "3d", "cube")]
    cases += [dict(case=c) for c in ("sampling", "mipmaps", "blocks", "compute", "attrs",
                                     "screen")]
    reg = discover([FIXTURES], entry_points=False)
    live = LiveEffect(fx.renderer, "apiprobe", reg.entry("apiprobe").folder, {},
                      watch=False, cls=reg.load("apiprobe"))
    snap = Snapshot(live, fx.mesh("plane"), size=(16, 16))

    def cycle(i):
        live.reload_now() if hasattr(live, "reload_now") else live.rebuild(full=True)
        for c in cases:
            live.values.update(c)
            snap.mesh = fx.mesh("sphere" if i % 2 else "plane")
            assert snap.render() is not None, live.errors

    try:
        for i in range(5):
            cycle(i)
        before = live_gl_objects()
        for i in range(100):
            cycle(i)
        after = live_gl_objects()
    finally:
        snap.release()
        live.close()
    assert after == before


# --- the scene's matrices: computed once per camera, light, model and size -----------------
def _reference_look_at(eye, target, up=(0.0, 1.0, 0.0)):
    """The textbook construction with numpy (what scene.look_at computed before it was
    written in floats)."""
    f = np.asarray(target, float) - eye
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    if np.linalg.norm(s) < 1e-9:
        s = np.cross(f, (0.0, 0.0, -1.0))
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def test_look_at_is_the_textbook_view_matrix():
    from shaderplay.scene import look_at

    rng = np.random.default_rng(7)
    for i in range(500):
        eye = rng.normal(size=3) * [0.1, 1.0, 10.0][i % 3]
        target = eye + [0.0, 2.0 * (-1) ** i, 0.0] if i % 7 == 0 else rng.normal(size=3)
        up = (0.0, 1.0, 0.0) if i % 2 else tuple(rng.normal(size=3))
        v = look_at(eye, target, up)
        assert np.allclose(v, _reference_look_at(eye, target, up), rtol=0, atol=1e-12)
        r = v[:3, :3]
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)            # a rotation
        assert np.allclose((v @ np.append(eye, 1.0))[:3], 0, atol=1e-9)  # the eye at the origin
        d = (v @ np.append(target, 1.0))[:3]
        assert d[2] < 0 and np.allclose(d[:2], 0, atol=1e-9)          # the target straight ahead


def test_scene_matrices_are_kept_per_camera_and_a_frame_owns_its_copies(fx):
    from shaderplay.renderer import Frame, scene_matrices
    from shaderplay.scene import Light

    fx.render_array("apiprobe", {"case": "arrays"}, size=(40, 20))
    rt = fx.runtime("apiprobe")
    r = fx.renderer
    mesh = r.gpu_mesh(fx.mesh("plane"))
    out = r.output_target((40, 20))
    scene = Scene(camera=Camera(yaw=10.0, pitch=5.0, distance=4.0))

    def frame(sc, size=(40, 20), time=0.0):
        return Frame(r, rt, rt.schema.defaults(), mesh, sc, size, time, out)

    a = frame(scene)
    assert r.scene_matrices(scene, (40, 20)) is r.scene_matrices(scene, (40, 20))
    fresh = scene_matrices(scene, (40, 20))  # uncached: the same numbers
    assert np.array_equal(a.view, fresh.view) and np.array_equal(a.proj, fresh.proj)
    assert a._std["u_mvp"] == fresh.uniforms["u_mvp"]
    # an effect that changes its frame's matrix in place changes nothing for the next frame
    a.view[:] = 0.0
    assert np.array_equal(frame(scene).view, fresh.view)
    # time changes only u_time
    b = frame(scene, time=2.5)
    assert b._std["u_time"] == 2.5 and b._std["u_view"] == a._std["u_view"]
    # every input of the matrices is part of the key
    changes = [lambda s: setattr(s.camera, "yaw", 11.0),
               lambda s: setattr(s.camera, "pitch", 6.0),
               lambda s: setattr(s.camera, "distance", 4.5),
               lambda s: setattr(s.camera, "target", (0.1, 0.0, 0.0)),
               lambda s: setattr(s.camera, "fov", 50.0),
               lambda s: setattr(s.camera, "near", 0.2),
               lambda s: setattr(s.camera, "far", 7.0),
               lambda s: setattr(s.light, "direction", (0.0, 1.0, 0.0)),
               lambda s: setattr(s.light, "color", (1.0, 0.5, 0.5)),
               lambda s: setattr(s.light, "ambient", 0.3),
               lambda s: setattr(s, "headlight", True),
               lambda s: s.model.__setitem__((0, 0), 2.0)]
    for change in changes:
        sc = Scene(camera=Camera(yaw=10.0, pitch=5.0, distance=4.0), light=Light())
        sc.model = np.eye(4)
        change(sc)
        got, want = frame(sc)._std, scene_matrices(sc, (40, 20)).uniforms
        assert {k: got[k] for k in want} == want
        assert got != frame(scene)._std
    assert frame(scene, size=(20, 40))._std["u_proj"] != a._std["u_proj"]
    assert len(r._scene_matrices) <= r.SCENE_MATRICES_KEPT


def test_a_camera_subclass_computes_its_own_view_every_frame(fx):
    from shaderplay.renderer import Frame

    class Shaky(Camera):
        calls = 0

        def view(self):
            Shaky.calls += 1
            return super().view() @ np.diag([1.0, 1.0, 1.0, 1.0 + Shaky.calls])

    fx.render_array("apiprobe", {"case": "arrays"}, size=(40, 20))
    rt = fx.runtime("apiprobe")
    mesh = fx.renderer.gpu_mesh(fx.mesh("plane"))
    out = fx.renderer.output_target((40, 20))
    scene = Scene(camera=Shaky())
    views = [Frame(fx.renderer, rt, rt.schema.defaults(), mesh, scene, (40, 20), 0.0, out).view
             for _ in range(2)]
    assert views[0][3, 3] != views[1][3, 3]
