"""A one-PNG ``shaderplay render`` imports no numpy once its mesh is in the mesh cache and its
image textures in the texture cache (their texels and mip levels as the GPU takes them; numpy's
import alone is about a third of such a process: ``benchmarks/bench_startup.py`` measures
both), nor logging while nothing is logged.
What a user relies on: those renders draw the very pixels (and write the very metadata) of a
process that makes the mesh with numpy, a warning still reads ``WARNING: ...``, and the
plain-float matrices the renderer now uses are numpy's."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image
from shaderplay.errors import UserError
from shaderplay.meshcache import LIMIT_ENV
from shaderplay.renderer import scene_matrices
from shaderplay.scene import Camera, Light, Scene, mat_inverse, mat_mul
from shaderplay.texcache import LIMIT_ENV as TEXTURE_LIMIT_ENV

#: runs the CLI and says on its last line whether numpy was imported
_PROBE = ("import sys; from shaderplay.cli import main; rc = main(sys.argv[1:]); "
          "print('numpy imported' if 'numpy' in sys.modules else 'no numpy', "
          "'logging' in sys.modules); sys.exit(rc)")


def _render(tmp_path, out: str, *args: str, cache_mb: str | None = None) -> tuple[str, Image.Image]:
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "xdg")}
    for name in (LIMIT_ENV, TEXTURE_LIMIT_ENV):  # the mesh cache and the texture cache
        env.pop(name, None)
        if cache_mb is not None:
            env[name] = cache_mb
    r = subprocess.run([sys.executable, "-c", _PROBE, "render", *args, "--size", "64x48",
                        "--out", str(tmp_path / out)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip().splitlines()[-1], Image.open(tmp_path / out)


@pytest.mark.parametrize("args", [("brick",), ("brick", "--mesh", "torus"),
                                  ("brick", "--mesh", "cube"), ("brick", "--mesh", "spot"),
                                  ("wood", "--param", "ring_count=9"), ("gloss",)],
                         ids=["brick-sphere", "torus", "cube-backed-off", "spot-file", "wood",
                              "gloss-image-texture"])
def test_a_render_from_the_mesh_cache_imports_no_numpy_and_draws_the_same(tmp_path, args):
    """Slow on purpose: three render processes each (about 1 s apiece on 2 cores; a mesh file's
    first and uncached loads import trimesh, 1.3 s), as a user runs them; and with the
    logging module left unimported too when nothing is logged."""
    made, first = _render(tmp_path, "first.png", *args)  # makes the mesh (and mips): numpy
    again, second = _render(tmp_path, "again.png", *args)
    off, uncached = _render(tmp_path, "off.png", *args, cache_mb="0")
    assert again == "no numpy False"  # nor logging: nothing was logged
    assert made.startswith("numpy imported") and off.startswith("numpy imported")
    a, b, c = (np.asarray(im) for im in (first, second, uncached))
    assert np.array_equal(a, b) and np.array_equal(a, c) and a.std() > 0
    assert first.text == second.text == uncached.text  # camera, scene, values: the same


def _cli(tmp_path, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, env={**os.environ, **(env or {})})


def test_a_warning_of_a_render_is_still_one_formatted_line(tmp_path):
    """An unwritable mesh cache: a mesh file's render says so, once, as ``WARNING: ...``; a
    built-in mesh's (made again in no time) says nothing."""
    blocker = tmp_path / "xdg"
    blocker.write_text("a file where the cache folder would go")
    env = {"XDG_CACHE_HOME": str(blocker)}
    out = str(tmp_path / "b.png")
    r = _cli(tmp_path, "render", "brick", "--mesh", "spot", "--size", "16x16", "--msaa", "0",
             "--out", out, env=env)
    assert r.returncode == 0 and (tmp_path / "b.png").is_file()
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("WARNING: mesh cache ") and \
        "not written" in lines[0], r.stderr
    r = _cli(tmp_path, "render", "brick", "--size", "16x16", "--msaa", "0", "--out", out,
             env=env)
    assert r.returncode == 0 and r.stderr == ""


_LOGGING_PLUGIN = """import logging

from shaderplay import Effect, Program


class Logs(Effect):
    programs = {"main": Program("fullscreen.vert", "solid.frag")}

    def render(self, frame):
        logging.getLogger("logs_plugin").warning("the plugin's warning")
        logging.getLogger("logs_plugin").info("the plugin's note")
        frame.clear()
"""


def test_a_plugin_logging_on_its_own_is_configured_as_before(tmp_path):
    """A plugin that logs through logging itself (not shaderplay's logger): its warning reads
    ``WARNING: ...``, and with ``-v`` its INFO lines show too."""
    (tmp_path / "fx" / "logs").mkdir(parents=True)
    (tmp_path / "fx" / "logs" / "effect.py").write_text(_LOGGING_PLUGIN)
    (tmp_path / "fx" / "logs" / "solid.frag").write_text(
        "#version 330\nout vec4 f_color;\nvoid main() { f_color = vec4(1.0); }\n")
    args = ("render", "logs", "--effects-dir", str(tmp_path / "fx"), "--size", "8x8",
            "--out", str(tmp_path / "l.png"))
    r = _cli(tmp_path, *args)
    assert r.returncode == 0 and r.stderr.splitlines() == ["WARNING: the plugin's warning"]
    r = _cli(tmp_path, "-v", *args)
    assert r.returncode == 0 and r.stderr.splitlines() == ["WARNING: the plugin's warning",
                                                           "INFO: the plugin's note"]


def _numpy_scene_matrices(scene: Scene, size) -> dict[str, np.ndarray]:
    """The standard matrices the way the renderer computed them with numpy before."""
    cam = scene.camera
    m = np.asarray(scene.model, np.float64)
    v, p = cam.view(), cam.projection(size[0] / size[1])
    inv_v, inv_p = np.linalg.inv(v), np.linalg.inv(p)
    normal = np.linalg.inv(m[:3, :3]).T
    inv_m = np.linalg.inv(m)
    eye = cam.eye()
    light = inv_v[:3, 2] if scene.headlight else scene.light.dir_normalised()
    lo = inv_m[:3, :3] @ light
    return {"u_model": m, "u_view": v, "u_proj": p, "u_model_view": v @ m, "u_mvp": p @ v @ m,
            "u_inv_view": inv_v, "u_inv_proj": inv_p, "u_view_proj": p @ v,
            "u_inv_view_proj": inv_v @ inv_p, "u_normal_matrix": normal,
            "u_eye_obj": inv_m[:3, :3] @ eye + inv_m[:3, 3], "u_eye_world": eye,
            "u_light_dir": light, "u_light_dir_obj": lo / np.linalg.norm(lo)}


def test_the_plain_float_matrices_are_numpys():
    rng = np.random.default_rng(3)
    for i in range(200):
        cam = Camera(yaw=float(rng.uniform(0, 360)), pitch=float(rng.uniform(-89, 89)),
                     distance=float(rng.uniform(0.3, 50)), target=tuple(rng.normal(size=3)),
                     fov=float(rng.uniform(10, 120)), near=float(rng.uniform(0.01, 0.5)))
        scene = Scene(camera=cam, light=Light(direction=tuple(rng.normal(size=3))),
                      headlight=bool(i % 5 == 0))
        if i % 2:  # a rotation, scale and translation
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            scene.model = np.eye(4)
            scene.model[:3, :3] = q * rng.uniform(0.2, 5, size=3)
            scene.model[:3, 3] = rng.normal(size=3)
        size = (int(rng.integers(1, 2000)), int(rng.integers(1, 2000)))
        got = scene_matrices(scene, size).uniforms
        for name, want in _numpy_scene_matrices(scene, size).items():
            if want.ndim == 2:  # column-major float32, as uploaded
                g = np.frombuffer(got[name], np.float32).reshape(want.shape).T
                assert np.allclose(g, want.astype(np.float32), rtol=1e-5,
                                   atol=1e-6 * np.abs(want).max()), (i, name)
            else:
                assert np.allclose(got[name], want, rtol=1e-9, atol=1e-9), (i, name)


def test_mat_inverse_and_mul_are_numpys_and_a_singular_model_is_named():
    rng = np.random.default_rng(5)
    for n in (3, 4):
        for _ in range(100):
            a = rng.normal(size=(n, n)) * rng.uniform(0.01, 100)
            got = np.array(mat_inverse(tuple(map(tuple, a.tolist()))))
            assert np.allclose(got, np.linalg.inv(a), rtol=1e-9, atol=1e-9 * np.abs(got).max())
    a, b = rng.normal(size=(4, 4)), rng.normal(size=(4, 4))
    assert np.allclose(mat_mul(a.tolist(), b.tolist()), a @ b, rtol=1e-12, atol=1e-12)
    scene = Scene()
    scene.model = np.diag([1.0, 0.0, 1.0, 1.0])  # flattens the mesh
    with pytest.raises(UserError, match="singular"):
        scene_matrices(scene, (8, 8))


def test_a_camera_subclass_keeps_its_own_eye_and_fit():
    """A Camera subclass with its own eye gets the view of that eye; one whose target is off
    the origin is fitted over every point (the shortcuts assume a plain Camera)."""
    from dataclasses import dataclass

    from shaderplay.meshes import get_mesh

    class Fixed(Camera):
        def eye(self):
            return np.array([0.0, 0.0, 5.0])

    v = Fixed(yaw=90.0).view()
    assert np.allclose(v @ [0.0, 0.0, 5.0, 1.0], [0, 0, 0, 1])  # its eye at the origin

    @dataclass
    class Raised(Camera):
        target: tuple = (0.0, 1.5, 0.0)

    class Fx:
        default_camera = (30.0, 20.0, 3.2)

    m = get_mesh("sphere")
    got = Raised.of(Fx(), m).distance
    assert got == pytest.approx(max(3.2, Raised().fit_distance(m.positions))) and got > 3.2


def test_the_context_falls_back_to_glcontexts_own_library_search(monkeypatch):
    """The EGL context is made with the GL libraries named (no ldconfig runs); where those
    names do not load, glcontext's own search is used."""
    import moderngl
    from shaderplay import headless

    calls = []

    class Ctx:
        gc_mode = None

    def fake(**kwargs):
        calls.append(sorted(kwargs))
        if "libgl" in kwargs:
            raise OSError("libGL.so.1: cannot open shared object file")
        return Ctx()

    monkeypatch.setattr(headless, "_CTX", None)
    monkeypatch.setattr(moderngl, "create_standalone_context", fake)
    ctx = headless.get_context()
    assert isinstance(ctx, Ctx) and ctx.gc_mode == "auto"
    assert calls == [["backend", "libegl", "libgl", "require"], ["backend", "require"]]
