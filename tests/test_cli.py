"""The `shaderplay` command as a user runs it: exit codes, messages, files."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def sp(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, cwd=cwd or ROOT, timeout=120,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def test_list_prints_names_and_descriptions():
    r = sp("list")
    assert r.returncode == 0
    assert any(line.startswith("brick") and "brick" in line.lower() for line in r.stdout.splitlines())


def test_list_json_has_full_schemas():
    r = sp("list", "--json")
    data = json.loads(r.stdout)
    brick = next(e for e in data["effects"] if e["name"] == "brick")
    p = next(p for p in brick["params"] if p["id"] == "brick_pct")
    assert p["default"] == [0.9, 0.85] and p["min"] == 0.0 and p["type"] == "vec2"


def test_render_writes_png_with_metadata(tmp_path):
    out = tmp_path / "brick.png"
    r = sp("render", "brick", "--out", str(out), "--size", "96x64", "--param",
           "brick_color=#336699", "--camera", "10,5,3", "--time", "1.5")
    assert r.returncode == 0, r.stderr
    im = Image.open(out)
    assert im.size == (96, 64)
    assert im.text["shaderplay:effect"] == "brick"
    assert json.loads(im.text["shaderplay:params"])["brick_color"] == "0.2,0.4,0.6"


def test_render_default_output_name(tmp_path):
    r = sp("render", "gloss", "--size", "32x32", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "gloss.png").is_file()


def test_render_is_deterministic(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for out in (a, b):
        assert sp("render", "brick", "--out", str(out), "--size", "128x128").returncode == 0
    assert np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))


def test_preset_then_param_override(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert sp("render", "brick", "--preset", "fine-grey", "--out", str(a), "--size", "64x64").returncode == 0
    assert sp("render", "brick", "--preset", "fine-grey", "--param", "brick_size=0.3,0.15",
              "--out", str(b), "--size", "64x64").returncode == 0
    assert not np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))


@pytest.mark.parametrize("args,needle", [
    (["render", "nope"], "unknown effect 'nope'; the known effects are"),
    (["render", "brick", "--param", "foo=1"], "has no parameter 'foo'; its parameters are"),
    (["render", "brick", "--param", "brick_size=abc"], "'brick_size': 'abc' is not a number list"),
    (["render", "brick", "--param", "brick_pct=2,0.5"], "out of range; expected 2 numbers in [0, 1]"),
    (["render", "brick", "--param", "specular=nan"], "is not finite"),
    (["render", "brick", "--param", "specular=inf"], "is not finite"),
    (["render", "brick", "--mesh", "/nonexistent/x.obj"], "does not exist"),
    (["render", "brick", "--mesh", "blob"], "unknown mesh 'blob'"),
    (["render", "brick", "--preset", "nope"], "has no preset 'nope'; its presets are"),
    (["render", "brick", "--out", "/nonexistent/x.png"], "folder /nonexistent does not exist"),
    (["render", "brick", "--out", "x.jpg"], "must end in .png"),
    (["render", "brick", "--size", "big"], "is not WxH"),
    (["render", "brick", "--camera", "1,2"], "is not YAW,PITCH,DIST"),
    (["render", "brick", "--time", "nan"], "'nan' is not a finite number of seconds"),
    (["render", "brick", "--time", "inf"], "'inf' is not a finite number of seconds"),
    (["render", "brick", "--time", "1e39"], "'1e39' is not a finite number"),  # not as a float
    (["sweep", "brick", "--time", "nan", "-p", "specular=0:1:2"], "not a finite number"),
    (["watch", "brick", "--time=-inf"], "'-inf' is not a finite number"),
])
def test_bad_input_gets_one_message_and_exit_2(args, needle):
    r = sp(*args)
    assert r.returncode == 2
    assert needle in r.stderr
    assert "Traceback" not in r.stderr


def test_a_camera_past_the_old_far_plane_still_sees_the_mesh(tmp_path):
    """The far plane follows the camera back: at distance 150 (allowed up to 1000) the unit
    sphere covers the disc of its analytic image radius, not nothing (a fixed far plane at
    100 clipped every distance over ~99 to an empty frame)."""
    import math

    out = tmp_path / "far.png"
    r = sp("render", "brick", "--camera", "30,20,150", "--size", "512x512", "--msaa", "0",
           "--out", str(out))
    assert r.returncode == 0, r.stderr
    a = np.asarray(Image.open(out).convert("RGB")).astype(int)
    covered = int((np.abs(a - a[0, 0]).sum(2) > 0).sum())
    radius = math.tan(math.asin(1 / 150)) / math.tan(math.radians(20)) * 256  # 4.7 px
    assert abs(covered - math.pi * radius**2) < 0.3 * math.pi * radius**2, covered


def test_a_png_with_broken_camera_or_time_metadata_is_one_message(tmp_path):
    """--from a PNG whose scene says fov 0 / near 0 / far 0, or whose time is nan: exit 2 naming
    the PNG and the value (before: "render raised ZeroDivisionError", or an empty frame)."""
    from PIL.PngImagePlugin import PngInfo

    good = tmp_path / "good.png"
    assert sp("render", "brick", "--size", "16x16", "--out", str(good)).returncode == 0
    text = Image.open(good).text
    scene = json.loads(text["shaderplay:scene"])
    scene["camera"].update(fov=0, near=0, far=0)
    far_off = json.loads(text["shaderplay:scene"])
    far_off["camera"]["distance"] = 1e39
    for key, value, needle in (("shaderplay:scene", json.dumps(scene), "camera fov 0"),
                               ("shaderplay:scene", json.dumps(far_off), "distance 1e+39"),
                               ("shaderplay:time", "nan", "its time 'nan' is not a finite")):
        bad = tmp_path / "bad.png"
        info = PngInfo()
        for k, v in {**text, key: value}.items():
            info.add_text(k, v)
        Image.open(good).save(bad, pnginfo=info)
        r = sp("render", "--from", str(bad), "--out", str(tmp_path / "o.png"))
        assert r.returncode == 2 and needle in r.stderr and "bad.png" in r.stderr, r.stderr
        assert "Traceback" not in r.stderr and "ZeroDivision" not in r.stderr


def test_bad_files(tmp_path):
    empty = tmp_path / "empty.obj"
    empty.write_text("")
    bad_preset = tmp_path / "p.json"
    bad_preset.write_text("{bad")
    range_preset = tmp_path / "r.json"
    range_preset.write_text('{"effect": "brick", "values": {"brick_pct": [3, 3], "zap": 1}}')
    unwritable = tmp_path / "ro"
    unwritable.mkdir()
    unwritable.chmod(0o500)
    cases = [(["--mesh", str(empty)], "is empty"),
             (["--preset", str(bad_preset)], "is not valid JSON"),
             (["--preset", str(range_preset)], "unknown parameter 'zap'"),
             (["--preset", str(range_preset)], "'brick_pct'")]
    if os.geteuid() != 0:  # root can write anywhere
        cases.append((["--out", str(unwritable / "x.png")], "cannot write"))
    for extra, needle in cases:
        r = sp("render", "brick", "--size", "16x16", "--out", str(tmp_path / "o.png"), *extra)
        assert r.returncode == 2 and needle in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_shader_error_is_file_line_and_exit_2(tmp_path):
    import shutil

    d = tmp_path / "fx" / "mybrick"
    shutil.copytree(ROOT / "effects" / "brick", d)
    frag = d / "brick.frag"
    frag.write_text(frag.read_text().replace("f_color = vec4(color * v_light_intensity, 1.0);",
                                             "f_color = vec3(color);"))
    r = sp("render", "mybrick", "--effects-dir", str(tmp_path / "fx"), "--out",
           str(tmp_path / "x.png"))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    line = next(i for i, t in enumerate(frag.read_text().splitlines(), 1) if "vec3(color)" in t)
    assert f"brick.frag:{line}: error:" in r.stderr and "f_color = vec3(color);" in r.stderr


def test_info_reports_gl_and_backends():
    r = sp("info")
    assert r.returncode == 0
    assert "EGL standalone context:  yes" in r.stdout and "headless" in r.stdout


def test_info_says_where_the_caches_are_and_how_full(tmp_path):
    """A user who wants to empty or turn off a cache finds it in ``shaderplay info``."""
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "xdg")}
    env.pop("SHADERPLAY_MESH_CACHE_MB", None)
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "brick", "--size",
                        "16x16", "--msaa", "0", "--out", str(tmp_path / "b.png")],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "info"], capture_output=True,
                       text=True, env={**env, "SHADERPLAY_TEXTURE_CACHE_MB": "0"})
    assert r.returncode == 0, r.stderr
    lines = {ln.split()[0]: ln for ln in r.stdout.splitlines()[r.stdout.splitlines().index(
        "caches (delete a folder to empty it; set its variable to 0 to turn it off):") + 1:]}
    meshes = tmp_path / "xdg" / "shaderplay" / "meshes"
    assert f"{meshes}: 1 entry," in lines["meshes"]  # brick's sphere
    assert "of 256 MB (SHADERPLAY_MESH_CACHE_MB)" in lines["meshes"]
    assert "(off: SHADERPLAY_TEXTURE_CACHE_MB=0)" in lines["textures"]
    assert "bakes" in lines and "shaders" in lines


def test_render_path_does_not_import_the_gui_stack():
    code = ("import sys; from shaderplay.cli import main; main(['render','brick','--size','16x16',"
            "'--out','/tmp/_sp_lazy.png']); bad=[m for m in ('imgui_bundle','moderngl_window',"
            "'trimesh','glfw') if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr


def test_render_says_when_the_values_draw_no_mesh(tmp_path):
    """noise's slice view is full screen: ``--mesh`` changes nothing and the user is told; its
    mesh view draws the mesh (no note), as does brick."""
    out = str(tmp_path / "n.png")
    r = sp("render", "noise", "--mesh", "torus", "--size", "32x32", "--out", out)
    assert r.returncode == 0 and "noise draws no mesh with these values" in r.stderr
    assert "--mesh torus made no difference" in r.stderr
    for args in (("noise", "--param", "view=mesh"), ("brick",)):
        r = sp("render", *args, "--mesh", "torus", "--size", "32x32", "--out", out)
        assert r.returncode == 0 and "no mesh" not in r.stderr, r.stderr
    r = sp("render", "noise", "--size", "32x32", "--out", out)  # no --mesh given: nothing to say
    assert r.returncode == 0 and "no mesh" not in r.stderr


def test_a_frame_counts_the_mesh_used_through_a_composed_effect(tmp_path):
    """Frame.mesh_used: False for full-screen draws only, True once the frame (or an effect it
    composes with draw_effect) draws the mesh or reads it."""
    from shaderplay.headless import Session
    from shaderplay.registry import discover

    d = tmp_path / "fx"
    for name, body in (("over-brick", 'frame.draw_effect("brick")'),
                       ("over-slice", 'frame.draw_effect("noise", {"view": "slice"})'),
                       ("reads-mesh", 'if len(frame.mesh_data.positions):\n'
                                      '            frame.draw_fullscreen("bg")')):
        (d / name).mkdir(parents=True)
        (d / name / "bg.frag").write_text("#version 410 core\nout vec4 f;\n"
                                          "void main() { f = vec4(0.5, 0.2, 0.1, 1.0); }\n")
        (d / name / "effect.py").write_text(
            "from shaderplay import Effect, Program\n\n\n"
            f"class E(Effect):\n    name = {name!r}\n"
            '    programs = {"bg": Program("fullscreen.vert", "bg.frag")}\n\n'
            f"    def render(self, frame):\n        {body}\n")
    session = Session(discover([d]))
    for effect, used in (("over-brick", True), ("over-slice", False), ("reads-mesh", True),
                         ("brick", True), ("noise", False)):
        a = session.render_array(effect, size=(16, 16))
        assert session.mesh_used is used, effect
        assert a.std() > 0 or effect == "reads-mesh" and a.mean() > 0


def test_help_lists_sweep_and_gallery_and_their_own_help_is_whole():
    top = sp("--help")
    assert top.returncode == 0 and "sweep" in top.stdout and "gallery" in top.stdout
    assert "contact sheet" in top.stdout
    for cmd, option in (("sweep", "--keep"), ("gallery", "--overview")):
        r = sp(cmd, "--help")
        assert r.returncode == 0 and option in r.stdout, r.stdout
    r = sp("-v", "sweep", "brick", "--param", "mortar=0:0.1:2", "--size", "16x16", "--out",
           "/nonexistent-dir/x.png")
    assert r.returncode == 2 and "Traceback" not in r.stderr
