"""Plugin discovery: built-ins, --effects-dir, $SHADERPLAY_EFFECTS_PATH, entry points; duplicates
refused with both locations; a broken plugin reported while the others keep working."""

from __future__ import annotations

import shutil
from importlib import metadata
from pathlib import Path

import pytest
from shaderplay.errors import EffectError
from shaderplay.registry import BUILTIN_DIR, ENTRY_POINT_GROUP, discover


def copy_brick(dest: Path, name: str) -> Path:
    d = dest / name
    shutil.copytree(BUILTIN_DIR / "brick", d)
    return d


def test_builtins_are_found(tmp_path):
    reg = discover(entry_points=False)
    assert {"brick", "gloss"} <= set(reg.names())
    assert reg.entry("brick").origin == "built-in"


def test_effects_dir_and_env_path(tmp_path, monkeypatch):
    copy_brick(tmp_path / "a", "brick_a")
    copy_brick(tmp_path / "b", "brick_b")
    monkeypatch.setenv("SHADERPLAY_EFFECTS_PATH", str(tmp_path / "b"))
    reg = discover([tmp_path / "a"], entry_points=False)
    assert {"brick_a", "brick_b"} <= set(reg.names())
    assert reg.load("brick_a").name == "brick_a"
    assert "$SHADERPLAY_EFFECTS_PATH" in reg.entry("brick_b").origin


def test_duplicate_is_refused_with_both_locations(tmp_path):
    d = copy_brick(tmp_path, "brick")
    reg = discover([tmp_path], entry_points=False)
    assert reg.entry("brick").origin == "built-in"
    assert any(str(BUILTIN_DIR / "brick") in p and str(d) in p and "refused" in p
               for p in reg.problems)


def test_broken_plugin_is_isolated(tmp_path):
    d = copy_brick(tmp_path, "broken")
    (d / "effect.py").write_text((d / "effect.py").read_text() + "\nraise RuntimeError('boom')\n")
    reg = discover([tmp_path], entry_points=False)
    loaded = reg.load_all()
    assert isinstance(loaded["broken"], str) and "RuntimeError: boom" in loaded["broken"]
    assert not isinstance(loaded["brick"], str)
    with pytest.raises(EffectError, match="effect 'broken' failed to import"):
        reg.load("broken")


def test_missing_shader_file_is_reported_before_gl(tmp_path):
    d = copy_brick(tmp_path, "noshader")
    (d / "brick.frag").unlink()
    reg = discover([tmp_path], entry_points=False)
    with pytest.raises(EffectError, match="fragment shader 'brick.frag' does not exist"):
        reg.load("noshader")


def test_unknown_effect_lists_known_ones():
    with pytest.raises(EffectError, match="unknown effect 'nope'; the known effects are: .*brick"):
        discover(entry_points=False).entry("nope")


def test_missing_effects_dir_is_a_problem_not_a_crash(tmp_path):
    reg = discover([tmp_path / "nowhere"], entry_points=False)
    assert any("does not exist" in p for p in reg.problems) and "brick" in reg.names()


def test_entry_points_load_through_the_same_path(tmp_path, monkeypatch):
    pkg = tmp_path / "thirdparty_fx"
    shutil.copytree(BUILTIN_DIR / "brick", pkg)
    (pkg / "__init__.py").write_text("")
    monkeypatch.syspath_prepend(str(tmp_path))
    ep = metadata.EntryPoint("tp.brick", "thirdparty_fx.effect", ENTRY_POINT_GROUP)
    real = metadata.entry_points
    monkeypatch.setattr(metadata, "entry_points",
                        lambda **kw: [ep] if kw.get("group") == ENTRY_POINT_GROUP else real(**kw))
    reg = discover()
    assert reg.entry("tp.brick").origin.startswith("entry point")
    assert reg.load("tp.brick").programs["main"].fragment == "brick.frag"


def test_broken_plugin_renders_nothing_but_others_render(session, tmp_path):
    from shaderplay.headless import Session

    d = copy_brick(tmp_path, "badglsl")
    (d / "brick.frag").write_text("#version 410 core\nout vec4 f;\nvoid main() { f = 1; }\n")
    s = Session(discover([tmp_path], entry_points=False))
    from shaderplay.shaders import ShaderError
    # programs compile when a frame first draws them: the error comes with the first render
    with pytest.raises(ShaderError, match=r"brick\.frag:3:"):
        s.render_array("badglsl", size=(32, 32))
    assert s.render_array("brick", size=(32, 32)).max() > 0


def test_an_effects_dir_that_is_a_file_says_so(tmp_path):
    f = tmp_path / "notes.txt"
    f.write_text("not a folder")
    reg = discover([f], entry_points=False)
    assert any("notes.txt" in p and "is a file, not a folder" in p for p in reg.problems)
    assert "brick" in reg.names()
