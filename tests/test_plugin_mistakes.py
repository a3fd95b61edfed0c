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
