"""`shaderplay gallery`: every effect x preset as PNGs, a sheet per effect and an index.html
whose commands reproduce each image pixel for pixel."""

from __future__ import annotations

import html
import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shaderplay.cli import main

ROOT = Path(__file__).resolve().parents[1]
EFFECTS = ("brick", "shrink")


def presets(effect: str) -> list[str]:
    return sorted(p.stem for p in (ROOT / "effects" / effect / "presets").glob("*.json"))


@pytest.fixture(scope="module")
def gallery(tmp_path_factory):
    out = tmp_path_factory.mktemp("gallery") / "g"
    argv = ["gallery", "--out", str(out), "--size", "48x48"]
    for e in EFFECTS:
        argv += ["--effect", e]
    assert main(argv) == 0
    return out


def commands(index: str) -> dict[str, str]:
    """image path -> the command printed under it."""
    figs = re.findall(r'<figure><a href="([^"]+)">.*?<pre>(.*?)</pre>', index, re.S)
    return {html.unescape(src): html.unescape(cmd) for src, cmd in figs}


def test_every_effect_and_preset_has_an_image_with_metadata(gallery):
    for e in EFFECTS:
        for p in presets(e):
            im = Image.open(gallery / e / f"{p}.png")
            assert im.size == (48, 48)
            assert im.text["shaderplay:effect"] == e and im.text["shaderplay:preset"] == p
            params = json.loads(im.text["shaderplay:params"])
            assert ("brick_color" in params) == (e == "brick")
        sheet = Image.open(gallery / f"{e}.png")
        assert sheet.size[0] >= len(presets(e)) * 48
    assert Image.open(gallery / "gallery.png").size[0] == 2 * 48  # one tile per effect


def test_index_lists_parameters_and_reproducing_commands(gallery, tmp_path):
    index = (gallery / "index.html").read_text()
    for pid in ("brick_color", "color_noise_frequency", "shrink"):
        assert f"<code>{pid}</code>" in index
    cmds = commands(index)
    assert sorted(cmds) == sorted(f"{e}/{p}.png" for e in EFFECTS for p in presets(e))
    for rel in ("brick/old-wall.png", "shrink/confetti.png"):
        argv = shlex.split(cmds[rel])
        assert argv[:2] == ["shaderplay", "render"]
        out = tmp_path / Path(rel).name
        i = argv.index("--out")
        argv[i + 1] = str(out)
        assert main(argv[1:]) == 0
        assert np.array_equal(np.asarray(Image.open(out).convert("RGB")),
                              np.asarray(Image.open(gallery / rel).convert("RGB")))


def test_gallery_shards_cover_every_image_once(tmp_path):
    out = tmp_path / "g"
    argv = ["gallery", "--out", str(out), "--size", "16x16", "--effect", "brick",
            "--mesh", "sphere", "--mesh", "cube"]
    parts = []
    for i in (1, 2, 3):
        before = set(out.rglob("*.png")) if out.exists() else set()
        assert main([*argv, "--shard", f"{i}/3"]) == 0
        parts.append(set(out.rglob("*.png")) - before)
    n = 2 * len(presets("brick"))
    assert sum(len(p) for p in parts) == n and len(set().union(*parts)) == n
    assert not (out / "index.html").exists()
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*.png")}
    assert main(argv) == 0
    assert (out / "index.html").is_file() and (out / "brick.png").is_file()
    assert all(p.stat().st_mtime_ns == t for p, t in stamps.items())  # reused


def test_unknown_effect_is_one_line_error(tmp_path, capsys):
    assert main(["gallery", "--out", str(tmp_path / "g"), "--effect", "nope"]) == 2
    err = capsys.readouterr().err
    assert "nope" in err and len(err.strip().splitlines()) == 1


def test_jobs_gives_the_same_gallery(tmp_path):
    import os
    import subprocess
    import sys

    a, b = tmp_path / "a", tmp_path / "b"
    argv = ["gallery", "--size", "16x16", "--effect", "brick", "--effect", "wood"]
    r = subprocess.run([sys.executable, "-m", "shaderplay.cli", *argv, "--out", str(a),
                        "--jobs", "2"], capture_output=True, text=True, timeout=300,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert r.returncode == 0, r.stderr
    assert main([*argv, "--out", str(b)]) == 0
    assert (a / "index.html").read_text() == (b / "index.html").read_text()
    for p in sorted(b.rglob("*.png")):
        q = a / p.relative_to(b)
        assert np.array_equal(np.asarray(Image.open(q)), np.asarray(Image.open(p))), p


def test_a_broken_preset_is_skipped_and_named_and_the_rest_is_drawn(tmp_path, capsys):
    """One bad preset file among an effect's presets cost the whole gallery (exit 2, nothing
    written): now it is named on stderr and every other image is made."""
    import shutil

    root = Path(__file__).resolve().parents[1]
    fx = tmp_path / "fx"
    shutil.copytree(root / "effects" / "brick", fx / "brick2")
    presets = sorted(p.stem for p in (fx / "brick2" / "presets").glob("*.json"))
    (fx / "brick2" / "presets" / "zz-broken.json").write_text('{"values": {"nope": 1}}')
    out = tmp_path / "g"
    assert main(["gallery", "--effect", "brick2", "--effects-dir", str(fx), "--size", "16x16",
                 "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "gallery skips preset 'zz-broken' of 'brick2'" in err and "nope" in err
    made = sorted(p.stem for p in (out / "brick2").glob("*.png"))
    assert made == sorted(presets) and "zz-broken" not in (out / "index.html").read_text()


def test_render_from_a_sheet_is_refused_and_points_to_the_single_images(gallery, capsys):
    """QA: `render --from DIR/brick.png` (the effect's sheet) exited 0 and drew brick's defaults
    on the sphere at the sheet's size, which is no tile of it. A sheet is refused, naming the
    images that --from does render again."""
    for sheet in (gallery / "brick.png", gallery / "gallery.png"):
        assert main(["render", "--from", str(sheet), "--out", str(gallery / "x.png")]) == 2
        err = capsys.readouterr().err
        assert str(sheet) in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "brick/PRESET.png" in main_err(gallery / "brick.png", capsys)
    assert not (gallery / "x.png").exists()


def main_err(png: Path, capsys) -> str:
    main(["render", "--from", str(png), "--out", str(png.with_name("y.png"))])
    return capsys.readouterr().err


def test_a_plugin_without_a_default_preset_gets_its_defaults_first(tmp_path):
    """The example plugin ships only thin-gold.json: its gallery starts with the look `run`
    opens with (the code's defaults), then the preset; the command under it has no --preset."""
    out = tmp_path / "g"
    assert main(["gallery", "--out", str(out), "--size", "32x32", "--effects-dir",
                 str(ROOT / "docs" / "example-plugin"), "--effect", "rimlight"]) == 0
    assert sorted(p.name for p in (out / "rimlight").glob("*.png")) == ["defaults.png",
                                                                        "thin-gold.png"]
    im = Image.open(out / "rimlight" / "defaults.png")
    assert im.text["shaderplay:preset"] == ""
    assert json.loads(im.text["shaderplay:params"])["rim_power"] == "3"
    cmds = commands((out / "index.html").read_text())
    assert "--preset" not in cmds["rimlight/defaults.png"]
    assert "--preset thin-gold" in cmds["rimlight/thin-gold.png"]


def test_the_pages_commands_name_a_relative_effects_dir_absolutely(tmp_path, monkeypatch):
    """QA: the command under each image kept `--effects-dir fx` as typed, so it worked only
    from the folder the gallery was made in."""
    import shlex
    import shutil

    root = Path(__file__).resolve().parents[1]
    shutil.copytree(root / "effects" / "brick", tmp_path / "fx" / "brick2")
    monkeypatch.chdir(tmp_path)
    assert main(["gallery", "--effect", "brick2", "--effects-dir", "fx", "--size", "16x16",
                 "--out", "g"]) == 0
    page = (tmp_path / "g" / "index.html").read_text()
    assert shlex.quote(str((tmp_path / "fx").resolve())) in page
    assert "--effects-dir fx " not in page
