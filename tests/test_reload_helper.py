"""The window's reload helper (shaderplay.prewarm): a saved shader compiles in a helper process
first while the last good version keeps drawing; then the window swaps the new program in.

Driven through the real app on the headless window backend, with real file saves and the real
helper process; what is asserted is what the user sees: the viewport's pixels before, during and
after, and the status messages. (How long frames take is a benchmark's business:
``python benchmarks/bench_reload.py`` prints the longest frame with and without the helper.)
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from tests.gui_input import frames, headless_app

FIXTURE = Path(__file__).resolve().parent / "reload_fixture" / "brickcopy"
SIZE = (640, 480)
MAGENTA = np.array([255, 0, 255])


def _make_app(tmp_path, helper=True, effect="brickcopy", values=None):
    """The app on ``effect`` from ``tmp_path`` (which gets a copy of the brick fixture too)."""
    shutil.copytree(FIXTURE, tmp_path / "brickcopy")
    a, wnd = headless_app(tmp_path, SIZE, effect=effect, watch=True, reload_helper=helper,
                          msaa=0, values=values or {})
    frames(a, 2)
    return a, wnd


@pytest.fixture
def app(tmp_path):
    a, wnd = _make_app(tmp_path)
    yield a
    a.shutdown()
    wnd.destroy()


def frag(tmp_path) -> Path:
    return tmp_path / "brickcopy" / "brick.frag"


def save(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def with_colour(text: str, rgb: str) -> str:
    """The fixture's fragment shader, ending in one flat colour."""
    end = text.rindex("}")
    return text[:end] + f"    f_color = vec4({rgb}, 1.0);\n" + text[end:]


def centre(app) -> np.ndarray:
    x, y, w, h = app.viewport_px
    px = app.wnd.fbo.read(viewport=(x + w // 2, y + h // 2, 1, 1), components=3)
    return np.frombuffer(px, dtype=np.uint8)[:3].astype(int)


def run_until(app, cond, timeout=60.0, what="") -> int:
    deadline, n = time.monotonic() + timeout, 0
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        frames(app)
        n += 1
        time.sleep(0.005)
    return n


def test_old_version_draws_while_the_helper_compiles_then_the_new_one(app, tmp_path):
    before = centre(app)
    assert not np.array_equal(before, MAGENTA)
    save(frag(tmp_path), with_colour(frag(tmp_path).read_text(), "1.0, 0.0, 1.0"))
    run_until(app, lambda: app.live.warming, what="the helper to start")
    frames(app)
    assert np.array_equal(centre(app), before), "while compiling, the last good version draws"
    assert "compiling brick.frag in the background" in app.state.messages[-1].text
    run_until(app, lambda: not app.live.warming, what="the helper to finish")
    frames(app)
    assert np.array_equal(centre(app), MAGENTA)
    assert app.live.last_warm[0] == "warmed", app.live.last_warm
    assert app.prewarmer.jobs_started == 1
    assert any(m.text.startswith("reloaded brick.frag") for m in app.state.messages)


def rendered(app, tmp_path, name) -> np.ndarray:
    """The effect's frame without the GUI (F12), as the user would save it."""
    from PIL import Image

    path = app.capture_render(tmp_path / f"{name}.png", size=(96, 96))
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_a_compile_error_is_reported_and_the_old_version_keeps_drawing(app, tmp_path):
    before = rendered(app, tmp_path, "before")
    good = frag(tmp_path).read_text()
    save(frag(tmp_path), good.replace("f_color", "f_colour", 1))  # an undeclared name
    run_until(app, lambda: app.live.warming, what="the helper to start")
    run_until(app, lambda: not app.live.warming, what="the helper to finish")
    frames(app)
    assert app.live.last_warm[0] == "failed"
    errs = app.live.errors
    assert errs and errs[0].file is not None and Path(errs[0].file).name == "brick.frag"
    assert np.array_equal(rendered(app, tmp_path, "during"), before)  # the error is an overlay
    # fixed again: the next save goes through the helper and shows
    save(frag(tmp_path), with_colour(good, "1.0, 0.0, 1.0"))
    run_until(app, lambda: not app.live.errors and np.array_equal(centre(app), MAGENTA),
              what="the fixed shader to show")


def test_a_newer_save_while_compiling_replaces_the_stale_job(app, tmp_path):
    good = frag(tmp_path).read_text()
    save(frag(tmp_path), with_colour(good, "0.0, 1.0, 0.0"))
    run_until(app, lambda: app.live.warming, what="the helper to start")
    first = app.live._warming[2]
    save(frag(tmp_path), with_colour(good, "1.0, 0.0, 1.0"))
    run_until(app, lambda: first.outcome is not None, what="the first job to end")
    run_until(app, lambda: not app.live.warming and np.array_equal(centre(app), MAGENTA),
              what="the newest save to show")
    assert first.outcome == "cancelled" or app.prewarmer.jobs_started == 1


def test_without_a_helper_the_reload_is_synchronous(tmp_path, monkeypatch):
    monkeypatch.setenv("MESA_SHADER_CACHE_DISABLE", "true")  # nothing a helper could warm
    a, wnd = _make_app(tmp_path)
    try:
        assert a.prewarmer is None
        save(frag(tmp_path), with_colour(frag(tmp_path).read_text(), "1.0, 0.0, 1.0"))
        run_until(a, lambda: np.array_equal(centre(a), MAGENTA), what="the reload")
        assert not a.live.warming
    finally:
        a.shutdown()
        wnd.destroy()


def test_a_helper_that_cannot_start_falls_back_to_a_synchronous_reload(app, tmp_path):
    app.prewarmer.broken = "no helper in this test"
    save(frag(tmp_path), with_colour(frag(tmp_path).read_text(), "1.0, 0.0, 1.0"))
    run_until(app, lambda: np.array_equal(centre(app), MAGENTA), what="the reload")
    assert app.prewarmer.jobs_started == 0


def test_the_cli_turns_the_helper_on_and_sync_reload_off(tmp_path):
    from shaderplay.cli import build_parser
    from shaderplay.window import resolve_options

    on = resolve_options(build_parser().parse_args(["run", "brick"]))
    off = resolve_options(build_parser().parse_args(["run", "brick", "--sync-reload"]))
    assert on.reload_helper and not off.reload_helper


def test_a_composed_effect_reloads_through_the_helper(tmp_path):
    """silhouette drawn over brick (Frame.draw_effect): the helper finds brick in its registry,
    so the job warms (it does not fail and leave the compile to the window). Slow on purpose
    (3-6 s): a real helper process starts and compiles two effects' programs cold."""
    root = Path(__file__).resolve().parents[1]
    shutil.copytree(root / "effects" / "silhouette", tmp_path / "silcopy")
    a, wnd = _make_app(tmp_path, effect="silcopy", values={"base": "brick"})
    try:
        lines = tmp_path / "silcopy" / "silhouette.geom"
        save(lines, lines.read_text() + "\n// edited\n")
        run_until(a, lambda: a.live.warming, what="the helper to start")
        run_until(a, lambda: not a.live.warming, what="the helper to finish")
        assert a.live.last_warm[0] == "warmed", a.live.last_warm
        assert not a.live.errors
    finally:
        a.shutdown()
        wnd.destroy()


def test_the_spare_is_kept_while_time_runs_and_replaced_for_another_mesh():
    from shaderplay.prewarm import Prewarmer

    pw = Prewarmer()
    try:
        pw.ensure_spare({"mesh": "sphere", "msaa": 4, "time": 0.0, "effects_dirs": []})
        first = pw._spare
        pw.ensure_spare({"mesh": "sphere", "msaa": 4, "time": 2.5, "effects_dirs": []})
        assert pw._spare is first  # time is the job's business, not the spare's
        pw.ensure_spare({"mesh": "torus", "msaa": 4, "time": 2.5, "effects_dirs": []})
        assert pw._spare is not first and first.poll() is not None
    finally:
        pw.close()


def test_a_plugin_can_opt_out_of_the_helper(app, tmp_path):
    type(app.live.effect).reload_helper = False
    try:
        save(frag(tmp_path), with_colour(frag(tmp_path).read_text(), "1.0, 0.0, 1.0"))
        run_until(app, lambda: np.array_equal(centre(app), MAGENTA), what="the reload")
        assert app.prewarmer.jobs_started == 0
    finally:
        type(app.live.effect).reload_helper = True


OVERLAY = '''
from shaderplay import Effect, Program


class Overlay(Effect):
    title = "Overlay"
    description = "brickcopy's look as a base pass (Frame.draw_effect)"
    params = []
    programs = {"unused": Program("fullscreen.vert", "unused.frag")}  # never drawn

    def render(self, frame):
        frame.draw_effect("brickcopy")
'''


@pytest.mark.parametrize("helper", [True, False])
def test_a_composed_base_effects_shader_reloads_too(tmp_path, helper):
    """Viewing an effect drawn over another (silhouette over brick), a save of the base effect's
    shader shows, through the helper or on the window's thread; a broken one is reported."""
    (tmp_path / "overlay").mkdir()
    (tmp_path / "overlay" / "effect.py").write_text(OVERLAY)
    (tmp_path / "overlay" / "unused.frag").write_text(
        "#version 410 core\nout vec4 f_color;\nvoid main() { f_color = vec4(0.0); }\n")
    a, wnd = _make_app(tmp_path, helper=helper, effect="overlay")
    try:
        frames(a)
        assert frag(tmp_path).resolve() in a.live.watcher.paths
        good = frag(tmp_path).read_text()
        save(frag(tmp_path), with_colour(good, "1.0, 0.0, 1.0"))
        run_until(a, lambda: np.array_equal(centre(a), MAGENTA), what="the base's new shader")
        save(frag(tmp_path), good.replace("f_color", "f_colour", 1))
        run_until(a, lambda: bool(a.live.errors), what="the base's compile error")
        assert Path(a.live.errors[0].file).name == "brick.frag"
        assert np.array_equal(centre(a), MAGENTA)  # the last good version keeps drawing
    finally:
        a.shutdown()
        wnd.destroy()


def test_with_auto_scale_the_helper_renders_the_samples_the_window_will_draw(app, monkeypatch):
    """Render scale auto draws its coarse frames without MSAA: other shader variants on
    llvmpipe, which the helper then compiles too (else the first coarse frame after the swap
    compiled them on the window's thread). Coarse and still: no MSAA and the sharp 4x; coarse
    and animated: no MSAA only; every pixel: as before, the window's samples."""
    from shaderplay import prewarm
    from shaderplay import render_scale as rs

    assert "msaa_passes" not in app._warm_context()
    app.state.msaa = 4
    app.state.render_scale = rs.AUTO
    assert "msaa_passes" not in app._warm_context()  # auto, at full size
    app.auto_scale.divisor = 2
    assert app._warm_context()["msaa_passes"] == [0, 4]
    monkeypatch.setattr(type(app.live.effect), "animated", True, raising=False)
    assert app._warm_context()["msaa_passes"] == [0]

    seen: list[int] = []
    helper = prewarm._Helper.__new__(prewarm._Helper)  # the job's logic, not a process
    helper.renderer = type("R", (), {"msaa": 4})()
    monkeypatch.setattr(prewarm._Helper, "render",
                        lambda self, *a: seen.append(self.renderer.msaa))
    job = {"name": "x", "folder": ".", "values": {}}
    helper.job(job)
    helper.job({**job, "msaa_passes": [0, 4]})
    assert seen == [4, 0, 4] and helper.renderer.msaa == 4


def test_a_stale_variant_is_compiled_by_the_helper_before_the_window_builds_it(tmp_path):
    """Two variants of one shader (a define), both drawn before a save: the one on screen goes
    through the helper as usual; then the helper renders the values that drew the other one,
    and only once it has exited does the window rebuild that one (a disk-cache hit, not a frame
    spent compiling). Switching to it afterwards shows the saved edit. Slow on purpose: two
    saves, each through real helper processes (a main job, a variants job, a new spare)."""
    shutil.copytree(FIXTURE, tmp_path / "twovariants")
    eff = tmp_path / "twovariants" / "effect.py"
    text = eff.read_text().replace("class Brick(", "class TwoVariants(")
    text = text.replace('''    programs = {"main": Program("brick.vert", "brick.frag")}''', '''    programs = {"main": Program("brick.vert", "brick.frag", defines={"VARIANT": 0}),
                "alt": Program("brick.vert", "brick.frag", defines={"VARIANT": 1})}

    def render(self, frame) -> None:
        frame.clear()
        frame.draw_mesh("alt" if frame.values["alt"] else "main")''')
    text = text.replace('''        Bool("antialias", True,''', '''        Bool("alt", False),
        Bool("antialias", True,''')
    eff.write_text(text)
    shutil.rmtree(tmp_path / "twovariants" / "presets", ignore_errors=True)
    a, wnd = headless_app(tmp_path, SIZE, effect="twovariants", watch=True, reload_helper=True,
                          msaa=0)
    try:
        jobs = []
        submit = a.prewarmer.submit

        def recorded(job):
            jobs.append(job)
            return submit(job)

        a.prewarmer.submit = recorded
        frames(a, 2)
        a.state.values["alt"] = True
        frames(a, 2)
        a.state.values["alt"] = False
        frames(a, 2)
        rt = a.live.runtime
        assert {"main", "alt"} <= set(rt.programs) and rt.drawn_with["alt"]["alt"] is True
        src = tmp_path / "twovariants" / "brick.frag"
        save(src, with_colour(src.read_text(), "1.0, 0.0, 1.0"))
        run_until(a, lambda: np.array_equal(centre(a), MAGENTA), what="the edit to show")
        assert len(jobs) == 1 and not jobs[0].get("passes")  # the variant on screen first
        run_until(a, lambda: a.live._variants_job is not None or "alt" not in rt.pending,
                  what="the stale variant's job")
        assert len(jobs) == 2 and [p["alt"] for p in jobs[1]["passes"]] == [True]
        while a.live._variants_job is not None and not a.live._variants_job.done():
            assert "alt" in rt.pending  # not built on the window's thread meanwhile
            frames(a)
            time.sleep(0.005)
        run_until(a, lambda: "alt" not in rt.pending, what="the window to rebuild it")
        assert a.live._variants_job is None
        a.state.values["alt"] = True
        frames(a, 2)
        assert np.array_equal(centre(a), MAGENTA)
        # a save, and the user draws the stale variant while the helper compiles it: the
        # window builds it itself; the helper's job is still waited for, then a spare starts
        a.state.values["alt"] = False
        frames(a, 2)
        save(src, with_colour(src.read_text(), "0.0, 1.0, 0.0"))
        run_until(a, lambda: a.live._variants_job is not None, what="the stale variant's job")
        a.state.values["alt"] = True
        frames(a, 2)
        assert "alt" not in rt.pending
        run_until(a, lambda: a.live._variants_job is None, what="the job to be waited for")
        run_until(a, lambda: a.prewarmer._spare is not None, what="the next save's spare")
    finally:
        a.shutdown()
        wnd.destroy()
