"""Presets against hostile files and interrupted saves.

* pathological JSON (a 5,000-digit integer, nesting 100,000 deep, NaN/Infinity) is one message
  naming the file; random JSON documents and random text never raise anything but PresetError;
* the kill test: a save is killed with SIGKILL at *every* C-call boundary inside
  ``write_preset`` in turn (a forked child with a profile hook): afterwards the preset is always
  the complete old or the complete new file, and the next save leaves no temporary behind.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shaderplay.errors import PresetError
from shaderplay.params import Bool, Color, Enum, Float, Int, Schema, Vec
from shaderplay.presets import read_preset, remove_stale_temporaries, write_preset

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = Schema([
    Color("brick_color", (1.0, 0.3, 0.2)),
    Vec("brick_size", (0.3, 0.15), min=0.01, max=1.0),
    Float("shininess", 16.0, min=1.0, max=512.0, log=True),
    Int("octaves", 4, min=1, max=10),
    Bool("antialias", True),
    Enum("kind", "value", ("value", "gradient", "simplex")),
], owner="effect 'test'")
SETTINGS = settings(max_examples=100, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.mark.parametrize("text,needle", [
    ('{"values": {"octaves": ' + "9" * 5000 + "}}", "holds a number of 5000 digits"),
    ('{"values": {"octaves": -' + "9" * 5000 + "}}", "holds a number of 5001 digits"),
    ("[" * 100_000 + "]" * 100_000, "nests arrays/objects more than 32 levels deep"),
    ('{"values": {"brick_size": ' + "[" * 5000 + "]" * 5000 + "}}", "more than 32 levels"),
    ('{"values": {"shininess": NaN}}', "NaN is not a JSON number"),
    ('{"values": {"shininess": -Infinity}}', "-Infinity is not a JSON number"),
    ('{"values": {"shininess": 1e999}}', "is not finite"),
    ('{"values": {"shininess": 1' + "0" * 400 + '.0}}', "parameter 'shininess'"),
])
def test_pathological_presets_are_one_message(tmp_path, text, needle):
    p = tmp_path / "evil.json"
    p.write_text(text)
    with pytest.raises(PresetError) as e:
        read_preset(p, "test", SCHEMA)
    assert str(p) in str(e.value) and needle in str(e.value)


def test_digits_inside_strings_and_long_fractions_are_fine(tmp_path):
    p = tmp_path / "ok.json"
    p.write_text('{"comment": "' + "7" * 100 + '", "values": {"shininess": 2.' + "5" * 80 + "}}")
    assert read_preset(p, "test", SCHEMA) == {"shininess": pytest.approx(2.5555555)}


def test_pathological_preset_through_the_cli(tmp_path):
    p = tmp_path / "evil.json"
    p.write_text('{"values": {"mortar_color": ' + "[" * 100_000 + "]" * 100_000 + "}}")
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", "render", "brick", "--size",
                        "16x16", "--preset", str(p), "--out", str(tmp_path / "o.png")],
                       capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.count("\n") == 1 and "more than 32 levels deep" in r.stderr
    assert not (tmp_path / "o.png").exists()


JSON = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() |
                    st.text(max_size=8),
                    lambda kids: st.lists(kids, max_size=4) |
                    st.dictionaries(st.text(max_size=8), kids, max_size=4), max_leaves=20)
KEYS = st.sampled_from([*SCHEMA.params, "nope", "values", ""])


@SETTINGS
@given(st.one_of(
    JSON,
    st.fixed_dictionaries({"values": st.dictionaries(KEYS, JSON, max_size=6)},
                          optional={"effect": st.sampled_from(["test", "other", 3]),
                                    "schema": st.sampled_from([1, 2, "1", None])})))
def test_any_json_document_is_a_preset_or_one_preset_error(tmp_path, doc):
    p = tmp_path / "p.json"
    p.write_text(json.dumps(doc, allow_nan=True))
    try:
        values = read_preset(p, "test", SCHEMA)
    except PresetError as e:
        assert str(p) in str(e) and "\n" not in str(e)
        return
    assert set(values) <= set(SCHEMA.params)
    for k, v in values.items():
        assert SCHEMA[k].validate(v) == v


@SETTINGS
@given(st.text(max_size=200) | st.binary(max_size=200).map(lambda b: b.decode("latin-1")))
def test_any_text_is_a_preset_or_one_preset_error(tmp_path, text):
    p = tmp_path / "p.json"
    p.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        read_preset(p, "test", SCHEMA)
    except PresetError as e:
        assert str(p) in str(e)


VALUES = st.fixed_dictionaries({}, optional={
    "brick_color": st.tuples(*[st.floats(0, 1)] * 3),
    "brick_size": st.tuples(*[st.floats(0.01, 1)] * 2),
    "shininess": st.floats(1, 512),
    "octaves": st.integers(1, 10),
    "antialias": st.booleans(),
    "kind": st.sampled_from(["value", "gradient", "simplex"]),
})


@SETTINGS
@given(VALUES)
def test_write_then_read_gives_the_same_values(tmp_path, vals):
    p = write_preset(tmp_path / "rt.json", "test", SCHEMA, {**SCHEMA.defaults(), **vals})
    back = {**SCHEMA.defaults(), **read_preset(p, "test", SCHEMA)}
    assert back == {**SCHEMA.defaults(), **vals}
    assert [f.name for f in tmp_path.iterdir() if f.name.endswith(".tmp")] == []


# --- the kill test -----------------------------------------------------------------------------
def _save_killed_at(path: Path, values: dict, k: int) -> bool:
    """Fork; the child saves and SIGKILLs itself at its k-th C-call return inside the save.
    True when the child got that far (False: the save has fewer than k C calls)."""
    pid = os.fork()
    if pid == 0:  # child: never returns to pytest
        calls = [0]

        def prof(frame, event, arg):
            if event == "c_return":
                calls[0] += 1
                if calls[0] == k:
                    os.kill(os.getpid(), signal.SIGKILL)

        try:
            sys.setprofile(prof)
            write_preset(path, "test", SCHEMA, values)
            sys.setprofile(None)
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    return os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_save_killed_anywhere_leaves_old_or_new_and_no_temporary(tmp_path):
    """A save SIGKILLed after each of its C calls in turn leaves the old preset or the new one,
    never a torn file, and the next save clears the temporary. Slow on purpose (2-6 s): one
    forked test process per C call of the save, hundreds of them."""
    path = tmp_path / "mine.json"
    old = {**SCHEMA.defaults(), "octaves": 3, "kind": "gradient"}
    new = {**SCHEMA.defaults(), "octaves": 7, "brick_color": (0.1, 0.2, 0.3)}
    write_preset(path, "test", SCHEMA, old)
    old_text = path.read_text()
    new_text = json.dumps({"effect": "test", "schema": 1,
                           "values": {"brick_color": [0.1, 0.2, 0.3], "octaves": 7}}, indent=2)
    seen_old = seen_new = left = 0
    k = 0
    while True:
        k += 1
        assert k < 2000, "the save never finished"
        if not _save_killed_at(path, new, k):
            break  # the save completed before its k-th call: every point was tried
        text = path.read_text()
        assert text in (old_text, new_text + "\n"), f"killed at C call {k}: torn preset {text!r}"
        seen_old += text == old_text
        seen_new += text != old_text
        left += any(f.name.endswith(".tmp") for f in tmp_path.iterdir())
        # the next save (by a live process) removes what the killed one left
        write_preset(path, "test", SCHEMA, old)
        assert sorted(f.name for f in tmp_path.iterdir()) == ["mine.json"], f"after kill {k}"
    assert k > 10 and seen_old and left, (k, seen_old, seen_new, left)


def test_stale_temporaries_of_dead_writers_go_live_ones_stay(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = tmp_path / f".mine.{dead}.abc123.tmp"
    live = tmp_path / f".mine.{os.getpid()}.def456.tmp"
    other = tmp_path / ".notes.tmp"
    for p in (stale, live, other):
        p.write_text("{")
    old = tmp_path / f".mine.{os.getpid()}.old999.tmp"
    old.write_text("{")
    os.utime(old, (1, 1))  # older than an hour: stale even though the pid is alive
    assert sorted(remove_stale_temporaries(tmp_path)) == sorted([stale, old])
    assert live.exists() and other.exists()


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, timeout=120)


def test_a_copied_effect_keeps_its_presets_and_others_are_still_refused(tmp_path):
    """``cp -r effects/brick fx/brick2``: the copy's shipped presets say "effect": "brick" and
    every one of them failed ("is for effect 'brick', not 'brick2'"). A preset in the effect's
    own presets/ folder is its own; one from anywhere else must still name the effect."""
    import shutil

    root = Path(__file__).resolve().parents[1]
    shutil.copytree(root / "effects" / "brick", tmp_path / "fx" / "brick2")
    out = tmp_path / "a.png"
    r = _cli("render", "brick2", "--effects-dir", str(tmp_path / "fx"), "--preset", "fine-grey",
             "--size", "16x16", "--out", str(out))
    assert r.returncode == 0, r.stderr
    ref = _cli("render", "brick", "--preset", "fine-grey", "--size", "16x16",
               "--out", str(tmp_path / "b.png"))
    assert ref.returncode == 0, ref.stderr
    from PIL import Image
    assert Image.open(out).tobytes() == Image.open(tmp_path / "b.png").tobytes()
    elsewhere = tmp_path / "mine.json"
    shutil.copy(root / "effects" / "brick" / "presets" / "fine-grey.json", elsewhere)
    r = _cli("render", "brick2", "--effects-dir", str(tmp_path / "fx"), "--preset",
             str(elsewhere), "--size", "16x16", "--out", str(out))
    assert r.returncode == 2 and "is for effect 'brick', not 'brick2'" in r.stderr
    # the rule is the effect's own folder, not a folder of the same name elsewhere
    other = tmp_path / "old-checkout" / "brick"
    (other / "presets").mkdir(parents=True)
    (other / "effect.py").write_text("")
    (other / "presets" / "x.json").write_text('{"effect": "noise", "values": {}}')
    r = _cli("render", "brick", "--preset", str(other / "presets" / "x.json"), "--size", "16x16",
             "--out", str(out))
    assert r.returncode == 2 and "is for effect 'noise', not 'brick'" in r.stderr, r.stderr


def test_schema_true_and_an_empty_preset_name_are_refused(tmp_path):
    p = tmp_path / "p.json"
    p.write_text(json.dumps({"effect": "brick", "schema": True, "values": {}}))
    r = _cli("render", "brick", "--preset", str(p), "--size", "8x8", "--out",
             str(tmp_path / "o.png"))
    assert r.returncode == 2 and "schema version True" in r.stderr, r.stderr
    r = _cli("render", "brick", "--preset", "", "--size", "8x8", "--out", str(tmp_path / "o.png"))
    assert r.returncode == 2 and "--preset" in r.stderr and "is empty" in r.stderr, r.stderr
    assert not (tmp_path / "o.png").exists()


def test_a_user_preset_shadowing_a_built_in_one_is_said(tmp_path, monkeypatch, caplog):
    """QA: a user preset of a built-in preset's name silently replaced it, so the same
    `render --preset` drew other values on another machine: it still wins, with a warning
    naming both files; the built-in alone says nothing."""
    import logging

    from shaderplay.cli import main

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    out = tmp_path / "x.png"
    builtin = sorted((Path(__file__).parents[1] / "effects" / "brick" / "presets").glob("*.json"))[0]
    with caplog.at_level(logging.WARNING, logger="shaderplay"):
        assert main(["render", "brick", "--preset", builtin.stem, "--size", "8x8",
                     "--out", str(out)]) == 0
    assert not [r for r in caplog.records if "in place of" in r.getMessage()]
    user = tmp_path / "config" / "shaderplay" / "presets" / "brick" / builtin.name
    user.parent.mkdir(parents=True)
    user.write_text(json.dumps({"schema": 1, "effect": "brick", "values": {"specular": 0.9}}))
    with caplog.at_level(logging.WARNING, logger="shaderplay"):
        assert main(["render", "brick", "--preset", builtin.stem, "--size", "8x8",
                     "--out", str(out)]) == 0
    said = [r.getMessage() for r in caplog.records if "in place of" in r.getMessage()]
    assert len(said) == 1 and f"preset '{builtin.stem}' is the user's {user}" in said[0] \
        and str(builtin) in said[0], said
