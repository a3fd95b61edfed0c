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
    img = render_preset(session, name, preset)
    assert not sanity_problems(img), sanity_problems(img)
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


@pytest.mark.parametrize("name,pid,value", SWEEP,
                         ids=[f"{n}.{pid}={v}" for n, pid, v in SWEEP])
def test_parameter_extremes_render_sane_images(session, name, pid, value):
    linear = session.render_array(name, {pid: value}, size=(64, 64), linear=True)
    img = session.render_array(name, {pid: value}, size=(64, 64))
    problems = sanity_problems(img, linear)
    assert not problems, f"{name} with {pid}={value}: " + "; ".join(problems)
