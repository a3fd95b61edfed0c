"""The gloss effect, measured: a constant map equals plain Phong, output linear in r_s."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from shaderplay.color import linear_to_srgb_np, srgb_to_linear_np
from shaderplay.scene import Camera, Scene

FOV = 40.0
DIST = 0.9 / math.tan(math.radians(FOV / 2))
SIZE = (128, 128)


def scene() -> Scene:
    return Scene(camera=Camera(yaw=0.0, pitch=0.0, distance=DIST, fov=FOV))


def phong_reference(values: dict) -> np.ndarray:
    """CPU Phong over the head-on plane: the same formula as gloss.frag, in float64."""
    w, h = SIZE
    x = ((np.arange(w) + 0.5) / w * 2 - 1) * 0.9
    y = (1 - (np.arange(h) + 0.5) / h * 2) * 0.9
    X, Y = np.meshgrid(x, y)
    pos = np.stack([X, Y, np.zeros_like(X)], -1)
    n = np.array([0.0, 0.0, 1.0])
    light = np.array(values["light_dir"], dtype=float)
    light /= np.linalg.norm(light)
    v = np.array([0.0, 0.0, DIST]) - pos
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    r = 2 * (n @ light) * n - light
    spec = np.clip((v * r).sum(-1), 0, None) ** values["shininess"]
    diffuse = srgb_to_linear_np(values["diffuse_color"]) * (0.15 + 0.85 * max(n @ light, 0))
    lin = diffuse[None, None, :] + values["specular_strength"] * spec[..., None]
    return lin


BASE = {"light_dir": (0.3, 0.2, 0.9), "shininess": 20.0, "specular_strength": 0.8,
        "diffuse_color": (0.25, 0.35, 0.6), "mapping": "uv"}


def test_constant_map_equals_plain_phong(session):
    values = dict(BASE, gloss_map="gloss/constant-white.png")
    img = session.render_array("gloss", values, mesh="plane", scene=scene(), size=SIZE)
    expected = np.round(linear_to_srgb_np(phong_reference(values)) * 255)
    assert np.abs(img.astype(float) - expected).max() <= 1.0


def test_output_is_linear_in_the_specular_coefficient(session):
    def render(name: str) -> np.ndarray:
        return session.render_array("gloss", dict(BASE, gloss_map=f"gloss/constant-{name}.png"),
                                    mesh="plane", scene=scene(), size=SIZE, linear=True)

    black, grey, white = render("black"), render("grey"), render("white")
    spec = white - black
    assert spec.max() > 0.5                      # the highlight is really there
    predicted = black + (128 / 255) * spec
    assert np.abs(grey - predicted).max() < 2e-3  # half-float output target


def test_gloss_map_modulates_highlight(session):
    a = session.render_array("gloss", dict(BASE, gloss_map="gloss/stripes.png", tiling=1.0),
                             mesh="plane", scene=scene(), size=SIZE, linear=True)
    b = session.render_array("gloss", dict(BASE, gloss_map="gloss/constant-white.png"),
                             mesh="plane", scene=scene(), size=SIZE, linear=True)
    # the stripes map is 0.05 or 0.95: half the highlight is almost gone
    ratio = a[..., 0].sum() / b[..., 0].sum()
    assert 0.4 < ratio < 0.8


def test_texture_is_the_right_way_up(session, tmp_path):
    """uv (0,0) samples the picture's bottom-left: the checker (which a vertical flip inverts)
    lands on the plane exactly as the image shows it."""
    from PIL import Image
    from shaderplay.textures import ASSETS_DIR, read_image

    probe = tmp_path / "top-white.png"
    Image.fromarray(np.r_[np.full((8, 16), 255), np.zeros((8, 16))].astype(np.uint8)).save(probe)
    a = read_image(probe)
    assert a[0, :, 0].max() == 0 and a[-1, :, 0].min() == 1.0   # bottom row first

    pic = np.asarray(Image.open(ASSETS_DIR / "textures/gloss/checker.png").convert("L")) > 128
    img = session.render_array("gloss", dict(BASE, gloss_map="gloss/checker.png", show_map=True,
                                             tiling=1.0), mesh="plane", size=SIZE, scene=scene())
    w, h = SIZE
    c, r = np.meshgrid(np.arange(w), np.arange(h))
    u = (((c + 0.5) / w * 2 - 1) * 0.9 + 1) / 2
    v = ((1 - (r + 0.5) / h * 2) * 0.9 + 1) / 2
    pr, pc = ((1 - v) * 256).astype(int), (u * 256).astype(int)
    away = (np.abs((u * 8) % 1 - 0.5) < 0.35) & (np.abs((v * 8) % 1 - 0.5) < 0.35)
    assert ((img[..., 0] > 128) == pic[pr, pc])[away].all()


def test_mesh_without_uvs_is_reported_and_still_rendered(tmp_path):
    teapot = tmp_path / "tri.obj"
    teapot.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n")
    out = tmp_path / "g.png"
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "gloss", "--mesh", str(teapot),
                        "--out", str(out), "--size", "64x64"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "has no UVs" in r.stderr and "triplanar" in r.stderr or "fallback" in r.stderr
    assert out.is_file()


@pytest.mark.parametrize("mapping", ["uv", "triplanar"])
def test_mappings_render(session, mapping):
    img = session.render_array("gloss", {"mapping": mapping}, size=(64, 64))
    assert img.std() > 5


def test_look_maps_hold_up_at_1024_and_match_their_generator():
    """scratches/splotches: large enough for 1024^2 output, antialiased (many grey levels, no
    one-pixel hard steps), tileable, and exactly what assets/make_textures.py makes."""
    import importlib.util

    from PIL import Image
    from shaderplay.textures import ASSETS_DIR

    spec = importlib.util.spec_from_file_location("make_textures", ASSETS_DIR / "make_textures.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    made = gen.maps()
    for name, least in (("scratches", 2048), ("splotches", 1024)):
        a = np.asarray(Image.open(ASSETS_DIR / f"textures/gloss/{name}.png"))
        assert a.shape == (least, least), (name, a.shape)
        assert np.array_equal(a, (np.clip(made[name], 0, 1) * 255 + 0.5).astype(np.uint8))
        assert len(np.unique(a)) > 40, f"{name}: too few grey levels to be antialiased"
        f = a.astype(float) / 255
        inner = np.abs(np.diff(f, axis=1)).mean()
        seam = np.abs(f[:, 0] - f[:, -1]).mean()
        assert seam < 3 * inner + 1e-3, f"{name} does not tile"
        # antialiased: along edges (a neighbour differs by > 0.2) many pixels are partly
        # covered, between the levels either side (a hard-edged map has none there)
        step = np.zeros_like(f, dtype=bool)
        step[:, :-1] |= np.abs(np.diff(f, axis=1)) > 0.2
        step[:, 1:] |= np.abs(np.diff(f, axis=1)) > 0.2
        lo, hi = np.percentile(f, 0.5), np.percentile(f, 99.5)
        between = step & (f > lo + 0.05) & (f < hi - 0.05)
        assert step.any() and between.sum() > 0.3 * step.sum(), (name, between.sum(), step.sum())


@pytest.mark.parametrize("face,yaw,pitch", [("+z", 0.0, 0.0), ("+x", 90.0, 0.0),
                                            ("-x", -90.0, 0.0), ("+y", 0.0, 89.9)])
def test_triplanar_projects_each_face_along_its_own_axis(session, face, yaw, pitch):
    """The stripes map varies along u only. Seen head-on, every cube face must show it as
    projected along that face's axis (x: p.zy, y: p.xz, z: p.xy): stripes across the screen's
    x, none along y. A wrong axis or weight turns them, or flattens them to one value."""
    img = session.render_array("gloss", {"mapping": "triplanar", "show_map": True, "tiling": 1.0,
                                         "gloss_map": "gloss/stripes.png"}, mesh="cube",
                               scene=Scene(camera=Camera(yaw=yaw, pitch=pitch, distance=2.2,
                                                         fov=40.0)),
                               size=(96, 96), linear=True)[24:72, 24:72, 0]
    across, along = img.std(axis=1).mean(), img.std(axis=0).mean()
    assert across > 0.3 and along < 0.02, (face, across, along)
