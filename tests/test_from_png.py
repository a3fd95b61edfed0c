"""A PNG alone reproduces its render: ``shaderplay render --from PNG`` reads the effect, values,
mesh, camera, light, time, size and MSAA from its metadata and renders the same pixels."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def sp(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=120)


def pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


def test_from_png_renders_the_same_pixels(tmp_path):
    """Three render processes of brick (a Float, a Vec and an Enum set; silhouette here took
    6-7 s on a slow 2-core machine, its geometry shader JIT-compiled in each process)."""
    first = tmp_path / "first.png"
    r = sp("render", "brick", "--mesh", "spot", "--param", "specular=0.7", "--param",
           "brick_size=0.2,0.1", "--param", "lighting=unlit", "--camera", "40,10,4",
           "--size", "120x90", "--time", "0.5", "--msaa", "0", "--out", str(first))
    assert r.returncode == 0, r.stderr
    meta = Image.open(first).text
    assert meta["shaderplay:camera"] == "40.0,10.0,4.0"
    assert json.loads(meta["shaderplay:scene"])["camera"]["fov"] == 40.0
    assert meta["shaderplay:size"] == "120x90" and meta["shaderplay:msaa"] == "0"
    # from another folder, with no option but --from
    r = sp("render", "--from", str(first), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    again = tmp_path / "first-again.png"
    assert np.array_equal(pixels(first), pixels(again))
    assert Image.open(again).text == meta
    # an option given wins over the PNG's value
    r = sp("render", "--from", str(first), "--param", "brick_size=0.5,0.25", "--out",
           str(tmp_path / "big.png"))
    assert r.returncode == 0, r.stderr
    assert not np.array_equal(pixels(first), pixels(tmp_path / "big.png"))
    params = json.loads(Image.open(tmp_path / "big.png").text["shaderplay:params"])
    assert (params["brick_size"], params["lighting"], params["specular"]) == (
        "0.5,0.25", "unlit", "0.7")


def test_from_png_keeps_a_mesh_file_from_elsewhere(tmp_path):
    """A mesh given as a relative path is stored absolute, so --from works from anywhere."""
    import shutil

    shutil.copy(ROOT / "assets" / "meshes" / "spot.obj", tmp_path / "cow.obj")
    first = tmp_path / "a.png"
    r = sp("render", "brick", "--mesh", "cow.obj", "--size", "64x64", "--out", str(first),
           cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert Image.open(first).text["shaderplay:mesh"] == str((tmp_path / "cow.obj").resolve())
    r = sp("render", "--from", str(first), "--out", str(tmp_path / "b.png"))
    assert r.returncode == 0, r.stderr
    assert np.array_equal(pixels(first), pixels(tmp_path / "b.png"))


def test_from_png_errors_are_one_line(tmp_path):
    plain = tmp_path / "plain.png"
    Image.new("RGB", (8, 8)).save(plain)
    jpeg = tmp_path / "x.jpg"
    Image.new("RGB", (8, 8)).save(jpeg)
    made = tmp_path / "made.png"
    assert sp("render", "brick", "--size", "16x16", "--out", str(made)).returncode == 0
    from PIL.PngImagePlugin import PngInfo

    plugin = tmp_path / "plugin.png"  # a plugin's image, its folder not given (QA)
    info = PngInfo()
    for k, v in Image.open(made).text.items():
        info.add_text(k, "stripes" if k == "shaderplay:effect" else v)
    Image.open(made).save(plugin, pnginfo=info)
    cases = [
        (["--from", str(plugin)], "effect 'stripes', which is not found here: if it is a "
                                  "plugin, give its folder with --effects-dir"),
        (["--from", str(tmp_path / "none.png")], "no such file"),
        (["--from", str(plain)], "has no shaderplay metadata"),
        (["--from", str(jpeg)], "not a PNG"),
        (["gloss", "--from", str(made)], "shows effect 'brick', not 'gloss'"),
        (["--from", str(made), "--preset", "noisy"], "not --preset"),
        ([], "name an effect"),
    ]
    for args, words in cases:
        r = sp("render", *args)
        assert r.returncode == 2, (args, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and words in lines[0], (args, r.stderr)


def test_a_parameter_the_effect_no_longer_has_is_named_not_silently_dropped(tmp_path):
    """An image of an older version of the effect: its other values are drawn, and the one it
    cannot use is said (it used to vanish without a word)."""
    from PIL.PngImagePlugin import PngInfo

    first = tmp_path / "a.png"
    assert sp("render", "brick", "--size", "16x16", "--out", str(first)).returncode == 0
    text = Image.open(first).text
    params = json.loads(text["shaderplay:params"])
    params["retired_knob"] = "1"
    info = PngInfo()
    for k, v in {**text, "shaderplay:params": json.dumps(params)}.items():
        info.add_text(k, v)
    old = tmp_path / "old.png"
    Image.open(first).save(old, pnginfo=info)
    r = sp("render", "--from", str(old), "--out", str(tmp_path / "b.png"))
    assert r.returncode == 0, r.stderr
    assert "'retired_knob' is not a parameter of 'brick' now (ignored)" in r.stderr
    assert np.array_equal(pixels(first), pixels(tmp_path / "b.png"))
