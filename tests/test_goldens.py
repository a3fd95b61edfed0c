"""Golden screenshots: one per preset of every effect, plus a sanity sweep of every parameter.

Regenerate on purpose only: ``pytest tests/test_goldens.py --regen-goldens`` (then look at
every image that changed before committing it).
"""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from PIL import Image
from shaderplay.params import Param
from shaderplay.presets import builtin_preset_dir, read_preset
from shaderplay.registry import discover

from tests.golden import (
    GOLDEN_SIZE,
    RENDERER_FILE,
    SCREENSHOTS,
    compare,
    current_renderer,
    same_renderer,
    sanity_problems,
    write_failure,
)

REGISTRY = discover(entry_points=False)


def list_presets(name: str, folder) -> dict:
    """The effect's built-in presets (user presets, e.g. written by GUI tests, don't count)."""
    return {p.stem: p for p in sorted(builtin_preset_dir(folder).glob("*.json"))}


EFFECTS = {n: c for n, c in REGISTRY.load_all().items() if not isinstance(c, str)}
CASES = [(name, preset) for name in sorted(EFFECTS)
         for preset in list_presets(name, REGISTRY.entry(name).folder)]


def test_every_builtin_effect_loads():
    broken = {n: c for n, c in REGISTRY.load_all().items() if isinstance(c, str)}
    assert not broken, broken
    assert not REGISTRY.problems, REGISTRY.problems


def test_every_effect_has_presets_and_goldens():
    """Meta-test: a registered effect without a golden image fails here."""
    missing = []
    for name in EFFECTS:
        presets = list_presets(name, REGISTRY.entry(name).folder)
        if not presets:
            missing.append(f"{name}: no presets")
        for preset in presets:
            if not (SCREENSHOTS / name / f"{preset}.png").is_file():
                missing.append(f"screenshots/{name}/{preset}.png")
    assert not missing, "missing golden images (run pytest --regen-goldens and look at them): " \
        + ", ".join(missing)


def test_no_orphan_goldens():
    known = {(n, p) for n, p in CASES}
    orphans = [str(p.relative_to(SCREENSHOTS)) for p in SCREENSHOTS.glob("*/*.png")
               if (p.parent.name, p.stem) not in known]
    assert not orphans, f"golden images with no effect/preset: {orphans}"


def render_preset(session, name: str, preset: str) -> np.ndarray:
    folder = REGISTRY.entry(name).folder
    rt = session.runtime(name)
    values = read_preset(list_presets(name, folder)[preset], name, rt.schema)
    return session.render_array(name, values, size=GOLDEN_SIZE, time=0.0)


@pytest.mark.parametrize("name,preset", CASES, ids=[f"{n}/{p}" for n, p in CASES])
def test_golden(session, regen, name, preset):
    before = set(session.runtime(name).unset)  # other tests' frames (a capture) said theirs
    img = render_preset(session, name, preset)
    assert not sanity_problems(img), sanity_problems(img)
    # every uniform the programs it drew declare is set by something (no "was set by nothing")
    assert not set(session.runtime(name).unset) - before, session.runtime(name).unset
    path = SCREENSHOTS / name / f"{preset}.png"
    if regen:
        path.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(img).save(path)
        # atomically: parallel workers (pytest-xdist) regenerate at the same time
        tmp = RENDERER_FILE.with_name(f".{RENDERER_FILE.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(current_renderer(session.renderer.ctx), indent=2) + "\n")
        os.replace(tmp, RENDERER_FILE)
        return
    ok, why = same_renderer(session.renderer.ctx)
    if not ok:
        pytest.skip(why)
    assert path.is_file(), f"{path} missing: run pytest --regen-goldens and look at it"
    expected = np.asarray(Image.open(path).convert("RGB"))
    result = compare(img, expected)
    if not result.ok:
        side = write_failure(f"{name}/{preset}", img, expected)
        pytest.fail(f"{name}/{preset} differs from its golden image: {result.describe()}. "
                    f"actual | expected | diff x16: {side}")


def sweep_values(p: Param) -> list:
    """min, default and max of a parameter (every choice of an enum/texture, both bools)."""
    if p.type in ("enum", "texture"):
        return list(p.choices)
    if p.type == "bool":
        return [False, True]
    out = [p.default]
    for bound in (p.min if p.soft_min is None else p.soft_min,
                  p.max if p.soft_max is None else p.soft_max):
        if bound is None:
            continue
        v = tuple([bound] * p.components) if p.is_vector else bound
        out.append(int(v) if p.type == "int" else v)
    return out


SWEEP = [(name, p.id, v) for name in sorted(EFFECTS) for p in EFFECTS[name].params
         for v in sweep_values(p)]


#: (effect, parameter) -> why its sweep values may draw the default image (effect's default
#: mesh, camera, time 0, 64x64), and which values; every other value that is not the default
#: must change the image. Measured on llvmpipe 2026-12-15 (issue 14); a parameter that should
#: change the default scene and stops doing so fails, a new parameter must earn its entry.
_OFF = "acts only when a feature that is off by default is on"
_ANIM = "animation only: the sweep renders at time 0"
_HIDDEN = "colour of lines that the default scene does not draw"
SAME_AS_DEFAULT: dict[tuple[str, str], tuple[str, tuple]] = {
    ("ao-bake", "layers"): ("more peeling layers than the default mesh has depth", (6,)),
    ("ao-bake", "bias"): ("the bias range's top end, no visible change at 64x64", (8.0,)),
    ("ao-bake", "reference_rays"): ("the CPU reference is only shown in its own view", (16, 4096)),
    ("ao-bake", "gpu_method"): ("the same K nearest layers by another route: identical A",
                                ("peel",)),
    ("ao-bake", "base_effect"): ("the default view shows AO alone", ("gloss", "marble", "wood")),
    ("brick", "color_noise_frequency"): (_OFF + " (colour noise 0)", (0.1, 60.0)),
    ("brick", "dirt_size"): (_OFF + " (dirt density 0)", (0.005, 0.6)),
    ("brick", "edge_frequency"): (_OFF + " (edge amplitude 0)", (0.1, 40.0)),
    ("warped-noise", "corner_radius"): ("the default points' bends clamp the radius to 0.35 "
                                        "(half-segment tangents), as 0 (automatic) does", (1.0,)),
    ("displacement", "noise_octaves"): ("not visible at 64x64 in the default scene", (1, 8)),
    ("displacement", "steps"): ("the default already converges", (64,)),
    ("displacement", "refine"): ("the default already converges", (16,)),
    ("displacement", "line_color"): (_HIDDEN, ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("fur", "wind_frequency"): (_ANIM, (0.0, 3.0)),
    ("gloss", "mapping"): ("'auto' is 'uv' on a mesh with UVs (the sphere)", ("uv",)),
    ("hedgehog", "length_unit"): ("equal to the default unit on the default mesh",
                                  ("mesh_fraction",)),
    ("hedgehog", "vertex_color"): (_HIDDEN, ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("hedgehog", "face_color"): (_HIDDEN, ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("hedgehog", "surface"): ("flat and the default shading agree on the default mesh",
                              ("flat",)),
    ("hedgehog", "toon_bands"): (_OFF + " (toon surface)", (1, 8)),
    ("noise", "persistence"): (_OFF + " (fBm display)", (0.0, 1.0)),
    ("noise", "lacunarity"): (_OFF + " (fBm display)", (1.0, 4.0)),
    ("noise", "solo_octave"): (_OFF + " (octave view)", (10,)),
    ("noise", "show_octaves"): (_OFF + " (octave graph)", (True,)),
    ("noise", "line_width"): (_OFF + " (octave graph)", (0.5, 8.0)),
    ("noise", "speed"): (_ANIM, (0.0, 2.0)),
    ("refraction", "absorb_color"): (_OFF + " (density 0)", ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("refraction", "dispersion_spread"): (_OFF + " (dispersion off)", (0.0, 0.2)),
    ("refraction", "exit_search"): ("the default already converges (secant-closed bisection)",
                                    ("search",)),
    ("refraction", "iterations"): ("the default already converges", (16,)),
    ("refraction", "env_size"): ("the smooth sky looks the same at 1024^2 at 64x64", (1024,)),
    ("refraction", "cube_passes"): (_OFF + " (static environment); equal by test otherwise",
                                    ("six",)),
    ("refraction", "orbit"): (_OFF + " (static environment, time 0)", (-3.0, 3.0)),
    ("refraction", "error_scale"): (_OFF + " (error view)", (0.1, 90.0)),
    ("shrink", "animate"): (_ANIM, (True,)),
    ("shrink", "min_shrink"): (_ANIM, (0.0, 1.0)),
    ("shrink", "speed"): (_ANIM, (0.0, 3.0)),
    ("shrink", "smooth"): ("no visible change at 64x64 on the default mesh", (True,)),
    ("silhouette", "toon_bands"): (_OFF + " (toon base shading)", (1, 8)),
    ("silhouette", "depth_offset"): ("no visible change at 64x64 on the default mesh",
                                     (0.0, 0.05)),
    ("silhouette", "creases"): ("the default mesh is smooth: no edge is a crease", (True,)),
    ("silhouette", "crease_angle"): (_OFF + " (creases)", (0.0, 180.0)),
    ("silhouette", "crease_noise"): (_OFF + " (creases)", (0.0, 40.0)),
    ("silhouette", "crease_color"): (_HIDDEN, ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("silhouette", "boundaries"): ("the default mesh is closed: no boundary edges", (False,)),
    ("silhouette", "boundary_color"): (_HIDDEN, ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("silhouette", "outline_depth"): (_OFF + " (outline image/both)", (0.001, 0.2)),
    ("silhouette", "paper_color"): (_OFF + " (paper)", ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))),
    ("ssao", "orientation"): ("the reference ('truth') view only", ("normal",)),
    ("ssao", "shape"): ("the reference ('truth') view only", ("sphere",)),
    ("ssao", "coverage"): ("the reference ('truth') view only", ("spherical-cap",)),
    ("ssao", "disk_radius_mode"): ("the reference ('truth') view only", ("fixed",)),
    ("ssao", "disk_radius"): ("the reference ('truth') view only", (0.0, 2.0)),
    ("ssao", "truth_rays"): ("the reference ('truth') view only", (16, 4096)),
    ("ssao", "truth_scale"): ("the reference ('truth') view only", (0.05, 1.0)),
    ("warped-noise", "speed"): (_ANIM, (0.0, 1.0)),
}
_DEFAULT_RENDERS: dict[tuple[str, int | None], np.ndarray] = {}


def _changed_share(session, name: str, img: np.ndarray, msaa: int | None) -> float:
    """Share of pixels of ``img`` more than 2 levels from the default render (same MSAA)."""
    if (name, msaa) not in _DEFAULT_RENDERS:
        _DEFAULT_RENDERS[name, msaa] = session.render_array(name, {}, size=(64, 64),
                                                            msaa=msaa).astype(np.int16)
    diff = np.abs(img.astype(np.int16) - _DEFAULT_RENDERS[name, msaa]).max(axis=2)
    return float((diff > 2).mean())


@pytest.mark.parametrize("name,pid,value", SWEEP,
                         ids=[f"{n}.{pid}={v}" for n, pid, v in SWEEP])
def test_parameter_extremes_render_sane_images(session, name, pid, value):
    """Every parameter at its ends draws a sane image that differs from the default one.

    Without MSAA (``msaa=0``): NaNs, black frames, clipping or a parameter that does nothing do
    not depend on anti-aliasing, which at 64x64 on llvmpipe doubles each new variant's JIT and
    triples the draw (this test is the suite's biggest: one new variant per value). The goldens
    and tests/test_msaa.py check the default 4x output. A change visible only in the edge
    samples is looked for again with MSAA before the test calls the parameter inert."""
    before = set(session.runtime(name).unset)
    img, linear = session.render_both(name, {pid: value}, size=(64, 64), msaa=0)
    problems = sanity_problems(img, linear)
    assert not problems, f"{name} with {pid}={value}: " + "; ".join(problems)
    assert not set(session.runtime(name).unset) - before, session.runtime(name).unset
    param = EFFECTS[name].params[[p.id for p in EFFECTS[name].params].index(pid)]
    if value == param.default or value in SAME_AS_DEFAULT.get((name, pid), ("", ()))[1]:
        return
    changed = _changed_share(session, name, img, msaa=0)
    if changed < 0.002:  # e.g. refraction's tir: reached only by some edge samples at 64x64
        changed = _changed_share(session, name, session.render_array(name, {pid: value},
                                                                     size=(64, 64)), msaa=None)
    assert changed >= 0.002, (f"{name} with {pid}={value} draws the default image "
                              f"({changed:.2%} of pixels changed): the parameter does nothing "
                              "here (or say why in SAME_AS_DEFAULT)")
