"""Tests for properties no other test pinned (issue 14, "tests that let real bugs through"):
each was shown to fail on a small realistic bug that the suite let through before."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shaderplay.color import linear_to_srgb_np, srgb_to_linear_np
from shaderplay.headless import Session
from shaderplay.registry import discover

from tests.golden import SCREENSHOTS, compare

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "effects"


@pytest.fixture(scope="module")
def fx(session):
    return Session(discover([FIXTURES], entry_points=False))


# --- the sRGB encoding of the present pass ---------------------------------------------------
def test_present_pass_encodes_exactly_the_srgb_curve(fx):
    """A flat linear colour reaches the PNG as round(255 * srgb(linear)) for a ramp of values
    (the colour parameter is decoded to linear on the CPU, encoded again on the GPU)."""
    for s in np.linspace(0.0, 1.0, 18):
        img = fx.render_array("flatfill", {"fill": (s, s * 0.5, 1.0 - s)}, mesh="plane",
                              size=(8, 8), msaa=0)
        centre = img[4, 4].astype(int)
        lin = srgb_to_linear_np(np.array([s, s * 0.5, 1.0 - s]))
        want = np.round(linear_to_srgb_np(lin) * 255).astype(int)
        assert np.abs(centre - want).max() <= 1, (s, centre, want)


# --- goldens: a systematic one-level shift ---------------------------------------------------
def _golden(name: str = "brick/default.png") -> np.ndarray:
    with Image.open(SCREENSHOTS / name) as im:
        return np.asarray(im.convert("RGB")).copy()


def test_golden_comparison_catches_a_one_level_shift():
    g = _golden()
    up = np.clip(g.astype(int) + 1, 0, 255).astype(np.uint8)
    assert compare(g, g).ok
    assert not compare(up, g).ok and "systematic shift +1.00" in compare(up, g).describe()
    obj = g.max(axis=2) > 30  # only the object (the background stays): a shader constant
    shifted = g.copy()
    shifted[obj] = np.clip(g[obj].astype(int) - 1, 0, 255)
    assert not compare(shifted, g).ok


def test_golden_comparison_tolerates_rounding_noise():
    g = _golden()
    rng = np.random.default_rng(3)
    noise = rng.choice([-1, 0, 0, 1], size=g.shape)  # half the pixels off by one, either way
    assert compare(np.clip(g.astype(int) + noise, 0, 255).astype(np.uint8), g).ok


# --- presets that claim creases draw them ------------------------------------------------------
def _builtin_presets_with(key: str):
    import json

    from shaderplay.registry import BUILTIN_DIR

    for f in sorted(BUILTIN_DIR.glob("*/presets/*.json")):
        values = json.loads(f.read_text()).get("values", {})
        if values.get(key):
            yield f.parent.parent.name, f.stem, values


CREASE_PRESETS = list(_builtin_presets_with("creases"))


def test_there_is_a_crease_preset():
    assert CREASE_PRESETS


@pytest.mark.parametrize("effect,preset,values", CREASE_PRESETS,
                         ids=[f"{e}/{p}" for e, p, _ in CREASE_PRESETS])
def test_a_preset_with_creases_on_shows_creases_on_a_creased_mesh(session, effect, preset,
                                                                  values):
    """On a mesh with real creases (the built-in cube's 90-degree edges) it must differ from the
    same preset without creases. (It once checked the golden scene, whose torus facets meet at
    7.5 degrees: a 20-degree preset drew none, so hidden-line went to 6 degrees; the silhouette
    effect now ignores bends at the level of the mesh's own median, tessellation or scan noise,
    so the torus shows none at any preset angle.)"""
    on = session.render_array(effect, values, mesh="cube", size=(128, 128)).astype(int)
    off = session.render_array(effect, {**values, "creases": False}, mesh="cube",
                               size=(128, 128)).astype(int)
    assert (np.abs(on - off).max(axis=2) > 16).mean() > 0.01
