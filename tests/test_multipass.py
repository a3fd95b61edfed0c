"""The plugin API carries multi-pass effects without hacks: G-buffers with several colour
attachments, a sampled depth texture, layered rendering into a texture array."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from shaderplay.headless import Session
from shaderplay.registry import discover
from shaderplay.scene import Camera, Scene

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "effects"


@pytest.fixture(scope="module")
def fx(session):
    return Session(discover([FIXTURES], entry_points=False))


def render(fx, show):
    scene = Scene(camera=Camera(yaw=0, pitch=0, distance=3.0))
    return fx.render_array("twopass", {"show": show}, mesh="sphere", scene=scene,
                           size=(64, 64), linear=True)


def test_gbuffer_normals_and_albedo_attachment(fx):
    img = render(fx, 0)
    # centre of the sphere faces the camera: normal (0,0,1) -> encoded (0.5, 0.5, 1.0)
    assert np.allclose(img[32, 32], (0.5, 0.5, 1.0), atol=0.03)
    assert np.allclose(img[1, 1], 0.0)                  # background: albedo alpha 0


def test_depth_texture_samples_raw_depth(fx):
    img = render(fx, 1)
    assert 0.0 < img[32, 32, 0] < img[1, 1, 0] == pytest.approx(1.0)  # compare_func off


@pytest.mark.parametrize("show,value", [(2, 0.25), (3, 0.75)])
def test_layered_target_written_by_geometry_shader(fx, show, value):
    img = render(fx, show)
    assert np.allclose(img[..., 0], value, atol=1e-3)


def test_targets_follow_the_output_size(fx):
    fx.render_array("twopass", {}, size=(40, 30))
    rt = fx.runtime("twopass")
    assert rt.targets["gbuf"].size == (40, 30) and rt.targets["stack"].size == (20, 15)
