"""A plugin author's mistakes in render() (QA): each is one message naming what was wrong and
the line of effect.py that made it, never a traceback, and a uniform no program has is said
once instead of silently ignored."""

from __future__ import annotations

import logging

import pytest
from shaderplay.cli import main

TINT = ("#version 410 core\nuniform vec3 u_tint;\nout vec4 f;\n"
        "void main() { f = vec4(u_tint, 1.0); }\n")


def plugin(tmp_path, call: str):
    d = tmp_path / "fx" / "tinted"
    d.mkdir(parents=True)
    (d / "effect.py").write_text(
        "from shaderplay import Effect, Program\n\n\nclass Tinted(Effect):\n"
        "    programs = {'main': Program('fullscreen.vert', 'tint.frag')}\n\n"
        "    def render(self, frame):\n"
        f"        {call}\n")
    (d / "tint.frag").write_text(TINT)
    return d.parent


def render(fx, tmp_path) -> int:
    return main(["render", "tinted", "--effects-dir", str(fx), "--size", "8x8", "--out",
                 str(tmp_path / "t.png")])


@pytest.mark.parametrize("call, words", [
    ("frame.draw_fullscreen('mian')", ["effect.py:8", "has no program 'mian'", "programs: main"]),
    ("frame.draw_fullscreen('main', uniforms={'u_tint': 'red'})",
     ["effect.py:8", "uniform 'u_tint' of program 'main'", "'red' does not fit it"]),
])
def test_a_refused_call_names_its_line(tmp_path, capsys, call, words):
    assert render(plugin(tmp_path, call), tmp_path) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    for w in words:
        assert w in err, err


def test_a_uniform_no_program_has_is_said_once(tmp_path, caplog):
    fx = plugin(tmp_path, "frame.draw_fullscreen('main', uniforms={'u_tnit': (1.0, 0.0, 0.0), "
                          "'u_tint': (0.0, 1.0, 0.0)})")
    with caplog.at_level(logging.WARNING, logger="shaderplay"):
        assert render(fx, tmp_path) == 0
    said = [r.getMessage() for r in caplog.records if "u_tnit" in r.getMessage()]
    assert len(said) == 1 and "no program of the effect has" in said[0]
    assert "their uniforms: u_tint" in said[0]
    assert not [r for r in caplog.records if "'u_tint'" in r.getMessage()]


# --- the reverse: a uniform the GLSL declares that nothing sets ------------------------------

def shader_plugin(tmp_path, frag: str, call: str = "frame.draw_fullscreen('main')",
                  params: str = "[]"):
    """A plugin drawing ``frag`` over the screen (``call`` in render, ``params`` declared)."""
    fx = plugin(tmp_path, call)
    d = fx / "tinted"
    (d / "tint.frag").write_text(frag)
    text = (d / "effect.py").read_text()
    (d / "effect.py").write_text(
        text.replace("from shaderplay import Effect, Program",
                     "from shaderplay import Effect, Program, Color, Float")
            .replace("    programs =", f"    params = {params}\n    programs =", 1))
    return fx


def rendered_unset_said(fx, tmp_path, caplog) -> list[str]:
    """Render the plugin (exit 0) and return its warnings of a uniform nothing sets."""
    with caplog.at_level(logging.WARNING, logger="shaderplay"):
        assert render(fx, tmp_path) == 0
    return [r.getMessage() for r in caplog.records if "was set by nothing" in r.getMessage()]


def test_a_declared_uniform_nothing_sets_is_said_once_with_what_it_reads(tmp_path, caplog,
                                                                          capsys):
    """An artist adds ``uniform vec3 u_tint`` to the GLSL and forgets the parameter: the render
    draws black and says so, once, on one line (the shader reads (0, 0, 0) every frame)."""
    fx = shader_plugin(tmp_path, TINT)
    said = rendered_unset_said(fx, tmp_path, caplog)
    assert len(said) == 1, said
    for w in ("'tinted'", "uniform 'u_tint' (vec3)", "program 'main'", "initial value (0, 0, 0)",
              "a parameter 'tint' in effect.py would set it"):
        assert w in said[0], said[0]
    from PIL import Image
    assert Image.open(tmp_path / "t.png").convert("RGB").getextrema() == ((0, 0),) * 3


def test_a_misspelt_standard_uniform_names_the_one_it_meant(tmp_path, caplog):
    frag = ("#version 410 core\nuniform float u_tiem;\nout vec4 f;\n"
            "void main() { f = vec4(fract(u_tiem), 0.0, 0.0, 1.0); }\n")
    said = rendered_unset_said(shader_plugin(tmp_path, frag), tmp_path, caplog)
    assert len(said) == 1 and "uniform 'u_tiem' (float)" in said[0], said
    assert "did you mean 'u_time'?" in said[0] and "initial value 0)" in said[0], said[0]


def test_an_initialised_uniform_reads_its_initializer(tmp_path, caplog):
    frag = ("#version 410 core\nuniform float u_gain = 0.5;\nout vec4 f;\n"
            "void main() { f = vec4(vec3(u_gain), 1.0); }\n")
    said = rendered_unset_said(shader_plugin(tmp_path, frag), tmp_path, caplog)
    assert len(said) == 1 and "initial value 0.5)" in said[0], said
    from PIL import Image
    assert Image.open(tmp_path / "t.png").convert("RGB").getpixel((4, 4)) == (188, 188, 188)


@pytest.mark.parametrize("call, params", [
    ("frame.draw_fullscreen('main', uniforms={'u_tint': (0.0, 1.0, 0.0)})", "[]"),
    ("frame.draw_fullscreen('main')", "[Color('tint', (0.0, 1.0, 0.0))]"),
    # the plugin writes the uniform itself, through moderngl
    ("frame.program('main')['u_tint'].value = (0.0, 1.0, 0.0); frame.draw_fullscreen('main')",
     "[]"),
], ids=["render-uniforms", "parameter", "written-directly"])
def test_a_uniform_something_sets_is_not_warned(tmp_path, caplog, call, params):
    fx = shader_plugin(tmp_path, TINT, call, params)
    assert not rendered_unset_said(fx, tmp_path, caplog)
    from PIL import Image
    assert Image.open(tmp_path / "t.png").convert("RGB").getpixel((4, 4)) == (0, 255, 0)


def test_a_sampler_nothing_binds_is_not_warned(tmp_path, caplog):
    """A texture used at unit 0 needs no write to its sampler: samplers are left out."""
    frag = ("#version 410 core\nuniform sampler2D t_any;\nout vec4 f;\n"
            "void main() { f = vec4(texture(t_any, vec2(0.5)).rgb * 0.0, 1.0); }\n")
    assert not rendered_unset_said(shader_plugin(tmp_path, frag), tmp_path, caplog)



def test_the_window_lists_an_unset_uniform_until_a_save_fixes_it(tmp_path):
    """In the window the warning stays in the Effect panel's reload section (not only on the
    terminal) and goes with the save that sets the uniform."""
    from tests.gui_input import frames, headless_app

    fx = shader_plugin(tmp_path, TINT)
    app, wnd = headless_app(fx, (900, 600), effect="tinted", watch=True)
    try:
        frames(app, 3)
        shown = app.effect_warnings()
        assert len(shown) == 1 and "uniform 'u_tint' (vec3)" in shown[0], shown
        x1, y1, x2, y2 = app.panels.rects["reload.warning.0"]
        assert x2 > x1 and y2 > y1 and x2 <= app.panels.left_w + 1
        frag = fx / "tinted" / "tint.frag"
        frag.write_text(TINT.replace("uniform vec3 u_tint;\n", "const vec3 u_tint = vec3(1.0);\n"))
        app.reload_now()
        frames(app, 3)
        assert app.effect_warnings() == []
    finally:
        app.shutdown()
        wnd.destroy()


def test_a_uniform_set_only_from_a_later_frame_is_no_longer_listed(tmp_path):
    """A mode's uniform (or a bake's, or a temporal one) unset in the first frame is warned, and
    leaves the list once a later frame passes it; a key that is not a name is not a crash."""
    from shaderplay.headless import Session
    from shaderplay.registry import discover

    fx = shader_plugin(tmp_path, TINT, "frame.draw_fullscreen('main', uniforms=("
                       "{'u_tint': (0.0, 1.0, 0.0), 7: 1.0} if frame.time > 0 else {7: 1.0}))")
    s = Session(registry=discover([fx], entry_points=False))
    s.render_array("tinted", size=(8, 8), time=0.0)
    rt = s.runtime("tinted")
    assert list(rt.unset) == [("main", "u_tint")]
    img = s.render_array("tinted", size=(8, 8), time=1.0)
    assert rt.unset == {} and tuple(img[4, 4]) == (0, 255, 0)


def test_a_composed_effects_unset_uniform_is_listed_in_the_window_too(tmp_path):
    from tests.gui_input import frames, headless_app

    fx = shader_plugin(tmp_path, TINT)
    outer = fx / "outer"
    outer.mkdir()
    (outer / "effect.py").write_text(
        "from shaderplay import Effect, Program\n\n\nclass Outer(Effect):\n"
        "    programs = {'unused': Program('fullscreen.vert', 'present.frag')}\n\n"
        "    def render(self, frame):\n        frame.draw_effect('tinted')\n")
    app, wnd = headless_app(fx, (900, 600), effect="outer", watch=False)
    try:
        frames(app, 3)
        shown = app.effect_warnings()
        assert len(shown) == 1 and "effect 'tinted': uniform 'u_tint'" in shown[0], shown
    finally:
        app.shutdown()
        wnd.destroy()


@pytest.mark.parametrize("decl, meant", [
    ("mat4 u_mvpp", "u_mvp"),       # the host's matrices (written as bytes) are suggested
    ("vec2 u_resolutoin", "u_resolution"),
    ("int u_mode", None),           # not u_model: a mat4 is not what an int was meant to be
])
def test_the_suggestion_is_a_name_of_the_same_size(tmp_path, caplog, decl, meant):
    name = decl.split()[1]
    frag = (f"#version 410 core\nuniform {decl};\nout vec4 f;\n"
            f"void main() {{ f = vec4(float({name}{'[0][0]' if 'mat' in decl else ''}"
            f"{'.x' if 'vec' in decl else ''}), 0.0, 0.0, 1.0); }}\n")
    said = rendered_unset_said(shader_plugin(tmp_path, frag), tmp_path, caplog)
    assert len(said) == 1, said
    if meant:
        assert f"did you mean '{meant}'?" in said[0], said[0]
    else:
        assert "did you mean" not in said[0] and "a parameter 'mode'" in said[0], said[0]


def target_plugin(tmp_path, target: str, call: str = "frame.clear()"):
    d = tmp_path / "fx" / "targeted"
    d.mkdir(parents=True)
    (d / "effect.py").write_text(
        "from shaderplay import Effect, Program, Target\n\n\nclass Targeted(Effect):\n"
        "    programs = {'main': Program('fullscreen.vert', 'tint.frag')}\n"
        f"    targets = [{target}]\n\n"
        "    def render(self, frame):\n"
        f"        {call}\n")
    (d / "tint.frag").write_text(TINT)
    return d.parent


@pytest.mark.parametrize("target, words", [
    ("Target('gbuf', dtype='f8')", ["Target 'gbuf': dtype must be f1", "not 'f8'"]),
    ("Target('gbuf', components=5)", ["Target 'gbuf': components must be 1, 2, 3 or 4, not 5"]),
    ("Target('gbuf', scale=0)", ["Target 'gbuf': scale", "not 0"]),
    ("Target('gbuf', size=(0, 64))", ["Target 'gbuf': size must be", "not (0, 64)"]),
    ("Target('gbuf', filter='cubic')", ["filter must be 'linear' or 'nearest'"]),
    ("Target('gbuf', count=0, depth=False)", ["leave nothing to render into"]),
])
def test_a_bad_target_is_refused_where_it_is_declared(tmp_path, capsys, target, words):
    """QA: Target('gbuf', dtype='f8') passed `list` and failed in render() with moderngl's bare
    'invalid dtype' at the frame.target line. Now the class is BROKEN at its declaration, the
    message names the target and what it may be."""
    fx = target_plugin(tmp_path, target, "frame.target('gbuf'); frame.clear()")
    assert main(["render", "targeted", "--effects-dir", str(fx), "--size", "8x8", "--out",
                 str(tmp_path / "t.png")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "effect.py:6" in err, err
    for w in words:
        assert w in err, err
    assert main(["list", "--effects-dir", str(fx)]) == 0
    out = capsys.readouterr()
    assert "BROKEN" in out.out + out.err and words[0] in out.out + out.err


def test_a_copy_between_sizes_is_refused_with_both_sizes(tmp_path, capsys):
    """QA: frame.copy into a half-size target was accepted (GL cropped it); the docs say
    same-sized targets."""
    fx = target_plugin(tmp_path, "Target('half', scale=0.5)",
                       "frame.clear(); frame.copy(frame.target('half'))")
    assert main(["render", "targeted", "--effects-dir", str(fx), "--size", "40x30", "--out",
                 str(tmp_path / "t.png")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 2, err
    assert "copy: target 'half' is 20x15 but the output is 40x30" in err, err
