"""The brick effect, measured: brick share = BrickPct.x * BrickPct.y, period (BrickSize.x,
2*BrickSize.y) with odd rows shifted by half a brick, and colours fixed to object space."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shaderplay.color import srgb_to_linear_np
from shaderplay.scene import Camera, Scene

FOV = 40.0
# the plane z=0 seen head-on; the view is exactly 1.8 x 1.8 object units (6 x 6 brick periods)
DIST = 0.9 / math.tan(math.radians(FOV / 2))
SIZE = (360, 360)            # 200 pixels per object unit
PX = SIZE[0] / 1.8
BRICK = np.array([1.0, 0.3, 0.2])
MORTAR = np.array([0.85, 0.86, 0.84])


def flat_scene(model=None) -> Scene:
    s = Scene(camera=Camera(yaw=0.0, pitch=0.0, distance=DIST, fov=FOV))
    if model is not None:
        s.model = model
    return s


def brick_share(linear: np.ndarray) -> np.ndarray:
    """Per pixel: 0 = mortar colour, 1 = brick colour (projection onto the colour segment)."""
    b, m = srgb_to_linear_np(BRICK), srgb_to_linear_np(MORTAR)
    return ((linear - m) @ (b - m)) / ((b - m) @ (b - m))


@pytest.mark.parametrize("antialias", [True, False])
def test_brick_fraction_equals_pct_product(session, antialias):
    lin = session.render_array("brick", {"lighting": "unlit", "antialias": antialias},
                               mesh="plane", scene=flat_scene(), size=SIZE, linear=True)
    share = brick_share(lin)
    frac = float(share.mean()) if antialias else float((share > 0.5).mean())
    assert frac == pytest.approx(0.90 * 0.85, rel=0.01), frac


def test_brick_fraction_follows_parameter(session):
    lin = session.render_array("brick", {"lighting": "unlit", "brick_pct": (0.5, 0.6)},
                               mesh="plane", scene=flat_scene(), size=SIZE, linear=True)
    assert float(brick_share(lin).mean()) == pytest.approx(0.30, rel=0.01)


def test_pattern_period_and_half_brick_row_shift(session):
    img = session.render_array("brick", {"lighting": "unlit"}, mesh="plane",
                               scene=flat_scene(), size=SIZE).astype(np.int16)
    px, py = round(0.30 * PX), round(0.15 * PX)          # one brick: 60 x 30 pixels

    def diff(dx: int, dy: int) -> float:
        a = img[: SIZE[1] - 2 * py, : SIZE[0] - px]
        b = img[dy: dy + SIZE[1] - 2 * py, dx: dx + SIZE[0] - px]
        return float(np.abs(a - b).mean())

    assert diff(px, 0) < 0.5                  # period BrickSize.x
    assert diff(0, 2 * py) < 0.5              # period 2 * BrickSize.y
    assert diff(px // 2, py) < 0.5            # the next row is shifted by half a brick
    assert diff(0, py) > 5                    # ... so one row up without the shift differs
    assert diff(px // 2, 0) > 5


def test_colour_stays_on_the_object_under_model_transforms(session):
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    model = np.array([[0.7 * c, -0.7 * s, 0, 0.15], [0.7 * s, 0.7 * c, 0, -0.1],
                      [0, 0, 0.7, 0.2], [0, 0, 0, 1.0]])
    scene = flat_scene(model)
    lin = session.render_array("brick", {"lighting": "unlit"}, mesh="plane", scene=scene,
                               size=SIZE, linear=True)
    share = brick_share(lin)
    rng = np.random.default_rng(3)
    pts = rng.uniform(-0.9, 0.9, (400, 2))
    pos = pts / np.array([0.30, 0.15])
    pos[:, 0] += np.where((pos[:, 1] * 0.5) % 1.0 > 0.5, 0.5, 0.0)
    f = pos % 1.0
    # keep points at least 0.04 cells from any edge so pixel rounding cannot flip them
    margin = np.minimum.reduce([f[:, 0], f[:, 1], np.abs(f[:, 0] - 0.9), np.abs(f[:, 1] - 0.85),
                                1 - f[:, 0], 1 - f[:, 1]])
    pts, f = pts[margin > 0.05], f[margin > 0.05]
    expected = ((f[:, 0] < 0.9) & (f[:, 1] < 0.85)).astype(float)
    cam = scene.camera
    mvp = cam.projection(1.0) @ cam.view() @ model
    clip = (mvp @ np.c_[pts, np.zeros(len(pts)), np.ones(len(pts))].T).T
    ndc = clip[:, :2] / clip[:, 3:4]
    col = ((ndc[:, 0] + 1) / 2 * SIZE[0]).astype(int)
    row = ((1 - ndc[:, 1]) / 2 * SIZE[1]).astype(int)
    inside = (col >= 2) & (col < SIZE[0] - 2) & (row >= 2) & (row < SIZE[1] - 2)
    got, expected = share[row[inside], col[inside]], expected[inside]
    assert inside.sum() > 150
    assert np.abs(got - expected).max() < 0.02


def test_lit_brick_is_darker_away_from_the_light(session):
    img = session.render_array("brick", {}, mesh="sphere", size=(128, 128)).astype(float)
    assert img[40:60, 40:60].mean() > img[90:110, 90:110].mean()
