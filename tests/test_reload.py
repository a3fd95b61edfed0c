"""Hot reload, headless: real files in a temporary copy of the brick effect, real file events."""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MESA_SHADER_CACHE_DIR", tempfile.mkdtemp(prefix="shaderplay-mesa-"))

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from shaderplay.headless import get_renderer  # noqa: E402
from shaderplay.meshes import get_mesh  # noqa: E402
from shaderplay.reload import (  # noqa: E402
    LiveEffect,
    Snapshot,
    Watcher,
    leaked_gl_names,
    live_gl_objects,
    rss_bytes,
)

ROOT = Path(__file__).resolve().parents[1]
# a frozen copy of the plain brick effect (with its brick.glsl next to it), so these tests
# do not depend on how the real effect evolves
BRICK = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"
DARKER = ("vec4(color * v_light_intensity, 1.0)", "vec4(color * v_light_intensity * 0.5, 1.0)")
BAD = ("vec3 color = mix(", "vec3 color = undefined_thing + mix(")


# --- helpers -------------------------------------------------------------------------------
def save_atomic(path: Path, text: str | bytes) -> None:
    """Write a temporary file, then rename over the target (vim, VS Code 'atomic', sed -i)."""
    tmp = path.parent / f".{path.name}.tmp"
    tmp.write_bytes(text.encode() if isinstance(text, str) else text)
    os.replace(tmp, path)


def save_in_place(path: Path, text: str) -> None:
    """Truncate and rewrite the same inode (nano, VS Code default)."""
    with open(path, "w") as f:
        f.write(text)


def save_delete_recreate(path: Path, text: str) -> None:
    """Delete, then create a new file (some editors and tools)."""
    path.unlink()
    path.write_text(text)


def wait_reload(live: LiveEffect, timeout: float = 5.0):
    """The next ReloadEvent, driving update() like a frame loop."""
    deadline = time.perf_counter() + timeout
    while time.perf_counter() < deadline:
        ev = live.update()
        if ev is not None:
            return ev
        time.sleep(0.002)
    raise AssertionError(f"no reload within {timeout:.1f} s")


def no_reload(live: LiveEffect, seconds: float = 0.35) -> None:
    deadline = time.perf_counter() + seconds
    while time.perf_counter() < deadline:
        ev = live.update()
        assert ev is None, f"unexpected extra reload of {ev.changed}"
        time.sleep(0.005)


@pytest.fixture
def fx(tmp_path):
    """A temporary copy of the brick effect (named brickcopy), with a local include."""
    d = tmp_path / "fx" / "brickcopy"
    shutil.copytree(BRICK, d)  # brick.glsl is local: includes resolve next to the includer
    return d


@pytest.fixture
def live(fx):
    le = LiveEffect(get_renderer(), "brickcopy", fx)
    yield le
    le.close()


@pytest.fixture
def snap(live):
    s = Snapshot(live, get_mesh("sphere"), size=(96, 96))
    yield s
    s.release()


def line_of(path: Path, needle: str) -> int:
    return next(i for i, ln in enumerate(path.read_text().splitlines(), 1) if needle in ln)


# --- shader edits --------------------------------------------------------------------------
def test_good_edit_changes_pixels(fx, live, snap):
    before = snap.render()
    frag = fx / "brick.frag"
    save_atomic(frag, frag.read_text().replace(*DARKER))
    ev = wait_reload(live)
    assert ev.ok and ev.programs == ["main"] and frag.resolve() in ev.changed
    after = snap.render()
    assert after.mean() < before.mean() * 0.8
    assert live.reload_count == 1 and live.last_reload_ms > 0


def test_bad_edit_keeps_pixels_and_locates(fx, live, snap):
    before = snap.render()
    frag = fx / "brick.frag"
    good = frag.read_text()
    save_atomic(frag, good.replace(*BAD))
    ev = wait_reload(live)
    assert not ev.ok
    (err,) = ev.errors
    assert err.file.endswith("brickcopy/brick.frag")
    assert err.line == line_of(frag, "undefined_thing")
    assert "undefined_thing" in err.message and "undefined_thing" in err.source_line
    assert f"brick.frag:{err.line}: " in err.headline()
    assert np.array_equal(snap.render(), before)  # the last good program keeps running
    save_atomic(frag, good.replace(*DARKER))
    ev = wait_reload(live)
    assert ev.ok and live.errors == []
    assert snap.render().mean() < before.mean() * 0.8


def test_error_inside_include_located(fx, live, snap):
    before = snap.render()
    inc = fx / "brick.glsl"
    assert inc.resolve() in live.watcher.paths
    save_atomic(inc, inc.read_text().replace("return floor(x) * p", "return flor(x) * p"))
    ev = wait_reload(live)
    (err,) = ev.errors
    assert err.file.endswith("brickcopy/brick.glsl")
    assert err.line == line_of(inc, "flor(x)")
    assert "flor" in err.source_line
    assert np.array_equal(snap.render(), before)


@pytest.mark.parametrize("case", ["missing_include", "cycle", "deleted", "empty", "binary",
                                  "huge", "type_error", "truncated"])
def test_bad_inputs_keep_last_good(fx, live, snap, case):
    before = snap.render()
    frag, inc = fx / "brick.frag", fx / "brick.glsl"
    good = frag.read_text()
    target, expect_file, expect_line = frag, "brick.frag", None
    if case == "missing_include":
        save_atomic(frag, good.replace('#include "brick.glsl"', '#include "nope.glsl"'))
        expect_line = line_of(frag, "nope.glsl")
    elif case == "cycle":
        target = inc
        save_atomic(inc, '#include "brick.frag"\n' + inc.read_text())
        expect_file, expect_line = "brick.glsl", 1
    elif case == "deleted":
        frag.unlink()
    elif case == "empty":
        save_atomic(frag, "")
    elif case == "binary":
        save_atomic(frag, b"\x7fELF\x00\x01\x02" + bytes(range(256)) * 8)
    elif case == "huge":
        save_atomic(frag, good + "// padding padding padding\n" * (10 * 1024 * 1024 // 27))
    elif case == "type_error":
        save_atomic(frag, good.replace("vec3 color = mix(", "vec2 color = mix("))
        expect_line = line_of(frag, "vec2 color")
    elif case == "truncated":
        save_in_place(frag, good[: len(good) // 2])
    ev = wait_reload(live, timeout=5)
    assert not ev.ok, case
    err = ev.errors[0]
    assert err.file and err.file.endswith(expect_file), (case, str(err))
    if expect_line:
        assert err.line == expect_line, (case, str(err))
    assert np.array_equal(snap.render(), before), case
    # the next good save clears the error
    if case == "cycle":
        save_atomic(inc, (BRICK / "brick.glsl").read_text())
    else:
        (save_in_place if case == "truncated" else save_atomic)(frag, good.replace(*DARKER))
    ev = wait_reload(live)
    assert ev.ok, (case, [str(e) for e in ev.errors])
    assert live.errors == []
    if target is frag:
        assert snap.render().mean() < before.mean() * 0.8


def test_missing_include_created_later_recovers(fx, live, snap):
    frag = fx / "brick.frag"
    save_atomic(frag, frag.read_text().replace('#include "brick.glsl"', '#include "later.glsl"'))
    assert not wait_reload(live).ok
    # creating the missing file (not yet a watched path) is enough
    (fx / "later.glsl").write_text((fx / "brick.glsl").read_text())
    ev = wait_reload(live)
    assert ev.ok, [str(e) for e in ev.errors]


def test_uniform_removed_while_declared_is_reported(fx, live, snap):
    frag = fx / "brick.frag"
    text = frag.read_text().replace("uniform vec3 u_brick_color;", "")
    save_atomic(frag, text.replace("u_mortar_color, u_brick_color,",
                                   "u_mortar_color, vec3(0.2, 0.9, 0.2),"))
    ev = wait_reload(live)
    assert ev.ok  # it compiles and runs; the schema mismatch is a warning
    assert any("brick_color" in n and "no active uniform" in n for n in ev.notes)
    assert snap.render() is not None


def test_shared_include_reloads_every_effect(tmp_path):
    shared = tmp_path / "fx" / "shared"
    shared.mkdir(parents=True)
    shutil.copy(BRICK / "brick.glsl", shared / "common.glsl")
    lives = []
    for name in ("brick_a", "brick_b"):
        d = tmp_path / "fx" / name
        shutil.copytree(BRICK, d)
        f = d / "brick.frag"
        f.write_text(f.read_text().replace('#include "brick.glsl"', '#include "../shared/common.glsl"'))
        lives.append(LiveEffect(get_renderer(), name, d))
    try:
        c = shared / "common.glsl"
        save_atomic(c, c.read_text() + "\n// edited\n")
        for le in lives:
            ev = wait_reload(le)
            assert c.resolve() in ev.changed and ev.programs == ["main"]
    finally:
        for le in lives:
            le.close()


# --- parameters and plugin code --------------------------------------------------------------
def test_params_survive_shader_reload(fx, live, snap):
    live.values["brick_color"] = (0.1, 0.2, 0.9)
    live.values["specular"] = 0.9
    frag = fx / "brick.frag"
    save_atomic(frag, frag.read_text().replace(*DARKER))
    assert wait_reload(live).ok
    assert live.values["brick_color"] == (0.1, 0.2, 0.9) and live.values["specular"] == 0.9


def test_effect_py_reload_carries_values(fx, live, snap):
    values = live.values  # the GUI may hold on to this dict
    live.values["specular"] = 0.9
    live.values["brick_pct"] = (0.5, 0.5)
    py = fx / "effect.py"
    src = py.read_text()
    src = src.replace('Bool("antialias", True, group="Pattern",',
                      'Float("grain", 0.25, min=0, max=1),\n        Bool("antialias", True, group="Pattern",')
    src = src.replace('Float("specular", 0.3, min=0.0, max=1.0,', 'Float("specular", 0.3, min=0.0, max=0.5,')
    src = src.replace('Enum("lighting", "lit", ("lit", "unlit"), group="Lighting",\n'
                      '             help="lit: diffuse + specular per vertex; unlit: the bare pattern."),\n', '')
    assert 'Enum("lighting"' not in src
    save_atomic(py, src)
    ev = wait_reload(live)
    assert ev.ok and ev.plugin, [str(e) for e in ev.errors]
    assert live.values is values
    assert live.values["brick_pct"] == (0.5, 0.5)          # kept
    assert live.values["grain"] == 0.25                    # new -> default
    assert live.values["specular"] == 0.5                  # clamped into the new range
    assert "lighting" not in live.values                   # dropped
    notes = " | ".join(ev.notes)
    assert "new parameter 'grain'" in notes and "'lighting' was removed" in notes
    assert "clamped" in notes
    assert snap.render() is not None


def test_a_new_default_in_effect_py_is_not_an_unsaved_change(fx, live):
    """QA: effect.py saved with another default moved the untouched value to it, but the window
    called that unsaved ('defaults *' in the title, quit and switching asked, Reset All did not
    clear it): the dirty flag's baseline is carried over the new schema like the values."""
    from shaderplay.app_state import AppState

    st = AppState()
    st.bind(live)
    st.set_value("brick_pct", (0.5, 0.5))
    assert st.dirty
    st.reset_all()
    assert not st.dirty
    py = fx / "effect.py"
    src = py.read_text()
    assert 'Float("specular", 0.3,' in src
    save_atomic(py, src.replace('Float("specular", 0.3,', 'Float("specular", 0.6,'))
    ev = wait_reload(live)
    assert ev.ok and live.values["specular"] == 0.6
    assert not st.dirty
    st.set_value("specular", 0.7)
    assert st.dirty
    st.reset_all()
    assert not st.dirty and live.values["specular"] == 0.6


@pytest.mark.parametrize("bug", ["syntax", "import_raises", "render_raises", "no_class"])
def test_effect_py_errors_keep_old_effect(fx, live, snap, bug):
    before = snap.render()
    py = fx / "effect.py"
    good = py.read_text()
    if bug == "syntax":
        bad = good.replace("class Brick(Effect):", "class Brick(Effect)")
        line = line_of(py, "class Brick(Effect):")
    elif bug == "import_raises":
        bad = good.replace("class Brick(Effect):", "1 / 0\n\n\nclass Brick(Effect):")
        line = line_of(py, "class Brick(Effect):")
    elif bug == "render_raises":
        bad = good + "\n    def render(self, frame):\n        raise RuntimeError('boom')\n"
        line = len(good.splitlines()) + 3
    else:
        bad = good.replace("class Brick(Effect):", "class Brick:")
        line = None
    save_atomic(py, bad)
    ev = wait_reload(live)
    pixels = snap.render()  # render_raises: the first frame finds out, reverts
    assert np.array_equal(pixels, before), bug
    err = live.errors[0]
    assert err.kind in ("python", "render")
    assert err.file and err.file.endswith("effect.py"), str(err)
    if line:
        assert err.line == line, str(err)
    if bug != "render_raises":
        assert not ev.ok
    assert "effect.py" in str(err)
    save_atomic(py, good.replace('default_mesh = "sphere"', 'default_mesh = "sphere"  # fixed'))
    ev = wait_reload(live)
    assert ev.ok and live.errors == [], [str(e) for e in live.errors]
    assert np.array_equal(snap.render(), before)


# --- watching ----------------------------------------------------------------------------------
@pytest.mark.parametrize("style", [save_atomic, save_in_place, save_delete_recreate],
                         ids=["atomic-rename", "in-place", "delete-recreate"])
def test_save_styles_trigger_exactly_one_reload(fx, live, snap, style):
    frag = fx / "brick.frag"
    style(frag, frag.read_text().replace(*DARKER))
    ev = wait_reload(live)
    assert ev.ok and ev.changed == {frag.resolve()}
    no_reload(live)
    # and it keeps following the file (new inode after rename/recreate)
    style(frag, frag.read_text().replace("* 0.5, 1.0)", "* 0.25, 1.0)"))
    assert wait_reload(live).ok
    no_reload(live, 0.2)
    assert live.reload_count == 2


@pytest.mark.parametrize("poll", [False, True], ids=["events", "polling"])
def test_two_saves_within_a_second_both_seen(tmp_path, poll):
    f = tmp_path / "a.frag"
    f.write_text("one")
    with Watcher([f], poll=poll) as w:
        assert w.mode == ("polling" if poll else "events")
        time.sleep(0.05)
        f.write_text("two")
        assert w.wait(2.0) == {f.resolve()}
        time.sleep(0.05)
        f.write_text("six")  # same size, same second
        assert w.wait(2.0) == {f.resolve()}
        assert w.wait(0.2) == set()


def test_watcher_follows_file_that_disappears_and_returns(tmp_path):
    f = tmp_path / "a.glsl"
    f.write_text("x")
    with Watcher([f]) as w:
        f.unlink()
        assert w.wait(2.0) == {f.resolve()}  # reported after the grace period
        f.write_text("back")
        assert w.wait(2.0) == {f.resolve()}


def test_burst_is_coalesced(tmp_path):
    files = [tmp_path / f"f{i}.glsl" for i in range(3)]
    for p in files:
        p.write_text("0")
    # generous settle/max_wait: a loaded 2-core CI machine may pause the writing loop
    with Watcher(files, settle=0.1, settle_final=0.1, max_wait=2.0) as w:
        for i in range(5):
            for p in files:
                p.write_text(str(i))
        assert w.wait(2.0) == {p.resolve() for p in files}
        assert w.wait(0.2) == set()


def test_enabled_toggle_and_reload_now(fx, live, snap):
    before = snap.render()
    live.enabled = False
    frag = fx / "brick.frag"
    save_atomic(frag, frag.read_text().replace(*DARKER))
    time.sleep(0.2)
    no_reload(live, 0.1)
    assert np.array_equal(snap.render(), before)
    ev = live.reload_now()  # F5 works while watching is off
    assert ev.ok and ev.plugin and snap.render().mean() < before.mean() * 0.8
    live.enabled = True
    live.update()  # the deferred change is reapplied harmlessly
    seen = []
    live.listeners.append(seen.append)
    save_atomic(frag, frag.read_text().replace("* 0.5, 1.0)", "* 0.25, 1.0)"))
    wait_reload(live)
    assert seen and seen[-1].ok


# --- leaks -----------------------------------------------------------------------------------
def test_hundreds_of_reloads_do_not_leak(fx, live, snap):
    """Slow on purpose (about 6 s alone): 300 real rebuilds (half of them failing compiles)
    and renders. GL objects and GL names are counted exactly; RSS, which moves by well under
    1 MB over a thousand reloads, may grow by 20 KB per reload at most (the bound the
    thousand-reload version of this test had), so a leak of 20 KB or more per reload fails."""
    frag = fx / "brick.frag"
    good = frag.read_text()
    variants = [good.replace(*DARKER), good.replace(*BAD)]
    changed = {frag.resolve()}
    rss0 = objects0 = names0 = None
    t0 = time.perf_counter()
    reloads, warm = 300, 50
    for i in range(reloads):
        save_atomic(frag, variants[i % 2])
        live.reload(changed)  # the real file, the real rebuild; no need to wait for events
        assert bool(live.errors) == bool(i % 2)
        assert snap.render() is not None
        if i == warm - 1:
            rss0, objects0 = rss_bytes(), live_gl_objects()
            names0 = leaked_gl_names()
    elapsed = time.perf_counter() - t0
    rss1, objects1, names1 = rss_bytes(), live_gl_objects(), leaked_gl_names()
    print(f"{reloads} reloads in {elapsed:.1f} s; RSS +{(rss1 - rss0) / 1e6:.1f} MB after the "
          f"first {warm}; "
          f"GL objects {objects1}; live GL program+shader names {names0} -> {names1}")
    assert objects1 == objects0
    assert rss1 - rss0 < 20e3 * (reloads - warm), f"RSS grew {(rss1 - rss0) / 1e6:.1f} MB"
    # no program or shader object left behind by the failed compiles (moderngl leaks them)
    assert names1 == names0


def test_one_error_in_a_file_shared_by_two_programs_is_listed_once(tmp_path):
    """The real brick builds brick.frag twice (plain and noisy variants): one mistake, one error."""
    d = tmp_path / "fx" / "brick2"
    shutil.copytree(Path(__file__).resolve().parents[1] / "effects" / "brick", d)
    le = LiveEffect(get_renderer(), "brick2", d)
    try:
        frag = d / "brick.frag"
        save_atomic(frag, frag.read_text().replace("f_color = vec4(", "f_color = vec3(", 1))
        ev = wait_reload(le)
        assert not ev.ok
        assert len(le.runtime.errors) == 2  # both variants failed...
        errors = le.errors
        assert len(errors) == 1              # ...and the user sees it once, located
        assert errors[0].file.endswith("brick.frag") and errors[0].line == line_of(frag, "vec3(")
        assert le.errors[0] is errors[0]     # located once, not every frame
    finally:
        le.close()
