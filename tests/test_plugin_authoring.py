"""A plugin author's view of the API (issue 9): the worked example plugin in
docs/example-plugin loads through all three ways and draws the rim it promises; a render() that
raises is one located error in `render`, `watch` and the window; an installed shaderplay claims
no generic top-level import names."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "docs" / "example-plugin"


def run(*args: str, env: dict | None = None, cwd: Path = ROOT, timeout: float = 120):
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, cwd=cwd, env={**os.environ, **(env or {})},
                          timeout=timeout)


def entry_point_site(tmp: Path) -> Path:
    """A folder on PYTHONPATH holding the example package and its entry-point metadata, as
    `pip install ./docs/example-plugin` would leave them (without touching the real site)."""
    site = tmp / "site"
    shutil.copytree(EXAMPLE / "rimlight", site / "rimlight")
    info = site / "shaderplay_rimlight-0.1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: shaderplay-rimlight\n"
                                   "Version: 0.1.0\n")
    (info / "entry_points.txt").write_text("[shaderplay.effects]\nrimlight = rimlight\n")
    return site


def test_example_plugin_loads_three_ways_with_identical_pixels(tmp_path):
    outs = []
    ways = {
        "effects-dir": (["--effects-dir", str(EXAMPLE)], {}),
        "env": ([], {"SHADERPLAY_EFFECTS_PATH": str(EXAMPLE)}),
        "entry point": ([], {"PYTHONPATH": str(entry_point_site(tmp_path))}),
    }
    for way, (extra, env) in ways.items():
        out = tmp_path / f"{way.replace(' ', '-')}.png"
        r = run("render", "rimlight", *extra, "--size", "96x96", "--out", str(out), env=env)
        assert r.returncode == 0, (way, r.stderr)
        outs.append(np.asarray(Image.open(out).convert("RGB")))
        listed = run("list", *extra, env=env)
        assert "rimlight" in listed.stdout and "Two-pass rim" in listed.stdout, way
    assert all(np.array_equal(outs[0], o) for o in outs[1:])
    assert outs[0].std() > 10


def test_explicit_folder_wins_over_the_installed_copy_with_a_note(tmp_path):
    site = entry_point_site(tmp_path)
    r = run("list", "--effects-dir", str(EXAMPLE), env={"PYTHONPATH": str(site)})
    assert r.returncode == 0, r.stderr
    assert "note: effect 'rimlight': using" in r.stderr and "instead of the installed" in r.stderr
    assert "defined twice" not in r.stderr


def test_rim_term_matches_the_closed_form_on_a_sphere():
    """Linear output at the centre row of the sphere vs strength*(1-n.v)^power + base*n.v for
    the exact sphere (the tessellated mesh's normals agree to a few thousandths)."""
    from shaderplay.headless import Session
    from shaderplay.params import Schema
    from shaderplay.registry import discover
    from shaderplay.scene import Camera, Scene

    s = Session(discover([EXAMPLE], entry_points=False))
    cam = Camera(yaw=0, pitch=0, distance=3.0)
    vals = {"rim_power": 3.0, "rim_strength": 1.0}
    img = s.render_array("rimlight", vals, mesh="sphere", size=(128, 128),
                         scene=Scene(camera=cam), linear=True)
    schema = Schema(s.registry.load("rimlight").params)
    u = schema.uniforms({**schema.defaults(), **vals})
    base, rim = np.array(u["u_base_color"]), np.array(u["u_rim_color"])
    # exact sphere of radius r (the built-in sphere's) seen from distance 3 along +z
    r = s.mesh("sphere").radius()
    proj = cam.projection(1.0)
    errs = []
    for x in range(6, 122, 4):
        ndc_x = (x + 0.5) / 128 * 2 - 1
        d = np.array([ndc_x / proj[0, 0], 0.0, -1.0])   # view ray through the pixel centre
        d /= np.linalg.norm(d)
        eye = np.array([0.0, 0.0, 3.0])
        b = eye @ d
        disc = b * b - (eye @ eye - r * r)
        if disc < 0.05:       # misses, or grazes the tessellated silhouette
            continue
        p = eye + d * (-b - math.sqrt(disc))
        ndv = float(np.dot(p / r, -d))
        want = base * ndv + rim * (1.0 - ndv) ** 3.0
        errs.append(np.abs(img[64, x] - want).max())
    assert len(errs) > 15 and max(errs) < 0.03, errs


def _raiser(tmp_path: Path, body: str = 'raise ValueError("boom: no such pass")') -> Path:
    d = tmp_path / "fx" / "raiser"
    d.mkdir(parents=True)
    (d / "effect.py").write_text(
        "from shaderplay import Effect, Program\n\n\n"
        "class Raiser(Effect):\n"
        "    programs = {'main': Program('mesh.vert', 'flat.frag')}\n\n"
        "    def render(self, frame):\n"
        "        frame.clear()\n"
        f"        {body}\n")
    (d / "flat.frag").write_text("#version 410 core\nout vec4 f;\nvoid main() { f = vec4(1); }\n")
    return d


def test_render_that_raises_is_one_located_message_and_exit_2(tmp_path):
    d = _raiser(tmp_path)
    r = run("render", "raiser", "--effects-dir", str(d.parent), "--size", "32x32",
            "--out", str(tmp_path / "x.png"))
    assert r.returncode == 2
    assert "effect.py:9: render raised ValueError: boom: no such pass" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "x.png").exists()


def test_watch_reports_a_raising_render_located_and_recovers(tmp_path):
    d = _raiser(tmp_path)
    out = tmp_path / "w.png"
    env = {**os.environ, "MESA_SHADER_CACHE_DIR": str(tmp_path / "cache")}
    proc = subprocess.Popen([sys.executable, "-m", "shaderplay.cli", "watch", "raiser",
                             "--effects-dir", str(d.parent), "--out", str(out), "--size",
                             "32x32", "--max-reloads", "2"], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = proc.stdout.readline()
        assert "effect.py:9: render raised ValueError" in first and "reloaded" not in first
        assert not out.exists()
        good = (d / "effect.py").read_text().replace('raise ValueError("boom: no such pass")',
                                                     'frame.draw_mesh("main")')
        tmp = d / ".effect.py.tmp"
        tmp.write_text(good)
        os.replace(tmp, d / "effect.py")
        lines = [proc.stdout.readline()]
        while "watching" in lines[-1] and len(lines) < 4:   # the "watching N files" line
            lines.append(proc.stdout.readline())
        assert lines[-1].startswith("reloaded raiser"), lines
        assert out.exists()
        img = out.read_bytes()
        time.sleep(0.05)
        bad = good.replace('frame.draw_mesh("main")', "1 / 0")
        tmp.write_text(bad)
        os.replace(tmp, d / "effect.py")
        line = proc.stdout.readline()
        assert "effect.py:9: render raised ZeroDivisionError" in line, line
        assert "reloaded" not in line and out.read_bytes() == img   # the last image stays
        assert proc.wait(30) == 0
    finally:
        proc.kill()


def test_window_says_no_good_version_exists(tmp_path):
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    from tests.gui_input import frames

    d = _raiser(tmp_path)
    wnd = Window(size=(900, 600), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="raiser", effects_dirs=[d.parent], watch=False, fixed_dt=1 / 60,
        backend="headless"))
    app.t = 0.0
    try:
        frames(app, 3)
        assert app.live.errors and "effect.py:9" in app.live.errors[0].headline()
        assert "no good version" in app.panels.overlay_tail
    finally:
        app.shutdown()
        wnd.destroy()


def test_an_installed_wheel_claims_no_generic_top_level_names(tmp_path):
    """Build the wheel as pip would and list its top-level entries: only `shaderplay` (with the
    built-in effects, assets and GLSL inside) and its metadata. Slow on purpose (~4 s): a
    real build by pip in a clean copy of the checkout."""
    src = tmp_path / "src"   # a clean copy: the build writes no egg-info into the checkout
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        ".git", "test-output", "*.egg-info", "build", "__pycache__", ".ruff_cache"))
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                        str(tmp_path), str(src)], capture_output=True, text=True, timeout=600)
    if r.returncode != 0 and ("Could not find a version" in r.stderr
                              or "NewConnectionError" in r.stderr):
        pytest.skip(f"no package index to fetch the build backend from: {r.stderr[-200:]}")
    assert r.returncode == 0, r.stderr
    import zipfile

    wheel = next(tmp_path.glob("shaderplay-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"shaderplay", next(t for t in tops if t.endswith(".dist-info"))}, tops
    assert "shaderplay/_effects/brick/effect.py" in names
    assert "shaderplay/_effects/brick/brick.frag" in names
    assert "shaderplay/glsl/depth.glsl" in names
    assert any(n.startswith("shaderplay/_assets/") for n in names)
    assert not any("__pycache__" in n for n in names)


def test_editing_a_helper_module_reloads_the_plugin(tmp_path, session):
    """A plugin's own helper module (imported with `from .tint import TINT`) is watched like
    effect.py: saving it re-imports the plugin and the next frame shows the change."""
    from shaderplay.registry import discover
    from shaderplay.reload import LiveEffect, Snapshot

    d = tmp_path / "fx" / "tinted"
    d.mkdir(parents=True)
    (d / "tint.py").write_text("TINT = (1.0, 0.0, 0.0)\n")
    (d / "effect.py").write_text(
        "from shaderplay import Effect, Program\n\nfrom .tint import TINT\n\n\n"
        "class Tinted(Effect):\n"
        "    programs = {'main': Program('fullscreen.vert', 'tint.frag')}\n\n"
        "    def render(self, frame):\n"
        "        frame.draw_fullscreen('main', uniforms={'u_tint': TINT})\n")
    (d / "tint.frag").write_text("#version 410 core\nuniform vec3 u_tint;\nout vec4 f;\n"
                                 "void main() { f = vec4(u_tint, 1.0); }\n")
    reg = discover([d.parent], entry_points=False)
    live = LiveEffect(session.renderer, "tinted", reg.entry("tinted").folder, {}, poll=True,
                      cls=reg.load("tinted"))
    snap = Snapshot(live, session.mesh("sphere"), size=(8, 8))
    try:
        assert tuple(snap.render()[4, 4]) == (255, 0, 0)
        assert (d / "tint.py").resolve() in [p.resolve() for p in live.watcher.paths]
        time.sleep(0.05)
        tmp = d / ".tint.py.tmp"
        tmp.write_text("TINT = (0.0, 0.0, 1.0)\n")
        os.replace(tmp, d / "tint.py")
        deadline = time.perf_counter() + 10
        ev = None
        while ev is None and time.perf_counter() < deadline:
            ev = live.wait(timeout=0.2)
        assert ev is not None and not ev.errors
        assert tuple(snap.render()[4, 4]) == (0, 0, 255)
    finally:
        snap.release()
        live.close()


def test_a_same_size_edit_within_the_same_second_is_not_hidden_by_a_cached_pyc(tmp_path):
    """Python takes a .pyc as current when the source's size and whole-second mtime match: an
    edit that keeps both (a colour (1, 0, 0) -> (0, 0, 1), saved within the second) must still
    reload the new code, of effect.py and of a helper module alike."""
    import sys

    from shaderplay.registry import load_effect_class

    d = tmp_path / "fx" / "samesize"
    d.mkdir(parents=True)
    helper, eff = d / "tint.py", d / "effect.py"
    body = ("from shaderplay import Effect, Program\n\nfrom .tint import TINT\n\n\n"
            "class Samesize(Effect):\n    programs = {{'main': Program('fullscreen.vert', "
            "'present.frag')}}\n    LOCAL = {local}\n    TINT = TINT\n\n"
            "    def render(self, frame):\n        pass\n")
    helper.write_text("TINT = (1.0, 0.0, 0.0)\n")
    eff.write_text(body.format(local="(1, 0, 0)"))
    old = sys.dont_write_bytecode
    sys.dont_write_bytecode = False  # as for a user without PYTHONDONTWRITEBYTECODE
    try:
        cls = load_effect_class("samesize", d)
        assert cls.TINT == (1.0, 0.0, 0.0) and cls.LOCAL == (1, 0, 0)
        stat = {p: p.stat() for p in (helper, eff)}
        helper.write_text("TINT = (0.0, 0.0, 1.0)\n")
        eff.write_text(body.format(local="(0, 0, 1)"))
        for p, st in stat.items():  # the same size, and the same mtime: one second at most
            assert p.stat().st_size == st.st_size
            os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
        cls = load_effect_class("samesize", d)
        assert cls.TINT == (0.0, 0.0, 1.0) and cls.LOCAL == (0, 0, 1)
    finally:
        sys.dont_write_bytecode = old
