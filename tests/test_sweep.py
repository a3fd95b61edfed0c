"""`shaderplay sweep`: the grid's images are exactly what `render` draws for the same values,
the sheet's labels are those values, log parameters are spaced geometrically, and shards cover
the grid exactly once."""

from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shaderplay.batch import Progress, shard_range
from shaderplay.cli import main
from shaderplay.errors import UserError
from shaderplay.options import parse_shard
from shaderplay.params import Int, Schema
from shaderplay.registry import discover
from shaderplay.sweep import parse_axis, split_params

ROOT = Path(__file__).resolve().parents[1]
SIZE = "64x64"


def sp(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, cwd=cwd or ROOT, timeout=180,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


@pytest.fixture(scope="module")
def brick_schema():
    return Schema(discover().load("brick").params)


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """A 3 x 2 sweep of brick (a float axis, an enum axis) with its single images kept."""
    d = tmp_path_factory.mktemp("sweep")
    out, keep = d / "sheet.png", d / "keep"
    rc = main(["sweep", "brick", "--param", "specular=0:1:3", "--param", "lighting=*",
               "--param", "brick_color=#336699", "--size", SIZE, "--out", str(out),
               "--keep", str(keep)])
    assert rc == 0
    return out, keep


def sweep_meta(out: Path) -> dict:
    return json.loads(Image.open(out).text["shaderplay:sweep"])


# --- pixels --------------------------------------------------------------------------------


def test_sweep_images_equal_single_render_processes(swept, tmp_path):
    out, keep = swept
    single = tmp_path / "single.png"
    r = sp("render", "brick", "--param", "specular=0.5", "--param", "lighting=unlit",
           "--param", "brick_color=#336699", "--size", SIZE, "--out", str(single))
    assert r.returncode == 0, r.stderr
    # row 1 = the second lighting choice (unlit), column 1 = the middle specular value (0.5)
    assert np.array_equal(pixels(keep / "brick-r001-c001.png"), pixels(single))


def test_a_kept_image_renders_again_from_its_metadata_at_its_msaa(tmp_path):
    """``render --from`` a kept image of a ``--msaa 0`` sweep: the same pixels (the kept PNGs
    did not record their MSAA, so --from drew them at the default 4x: up to 91/255 off)."""
    keep = tmp_path / "keep"
    assert main(["sweep", "brick", "--param", "specular=0:1:2", "--size", "32x32", "--msaa", "0",
                 "--keep", str(keep), "--out", str(tmp_path / "sheet.png")]) == 0
    kept = keep / "brick-r000-c001.png"
    assert Image.open(kept).text["shaderplay:msaa"] == "0"
    assert Image.open(tmp_path / "sheet.png").text["shaderplay:msaa"] == "0"
    again = tmp_path / "again.png"
    r = sp("render", "--from", str(kept), "--out", str(again))
    assert r.returncode == 0, r.stderr
    assert np.array_equal(pixels(kept), pixels(again))


def test_render_from_a_sweep_sheet_is_refused(swept, capsys):
    """QA: `render --from` a sweep's sheet drew the sweep's base values, which no cell shows."""
    out, _ = swept
    assert main(["render", "--from", str(out), "--out", str(out.with_name("x.png"))]) == 2
    err = capsys.readouterr().err
    assert "sweep's contact sheet" in err and "--keep" in err and "Traceback" not in err
    assert not out.with_name("x.png").exists()


def test_every_kept_image_and_sheet_tile_equals_a_render_call(swept, tmp_path):
    out, keep = swept
    sheet = pixels(out)
    layout = sweep_meta(out)["layout"]
    for r, lighting in enumerate(("lit", "unlit")):
        for c, spec in enumerate(("0", "0.5", "1")):
            single = tmp_path / f"{r}{c}.png"
            assert main(["render", "brick", "--param", f"specular={spec}", "--param",
                         f"lighting={lighting}", "--param", "brick_color=#336699",
                         "--size", SIZE, "--out", str(single)]) == 0
            want = pixels(single)
            kept = keep / f"brick-r{r:03d}-c{c:03d}.png"
            assert np.array_equal(pixels(kept), want), (r, c)
            x, y, w, h = layout["cells"][r][c]
            assert np.array_equal(sheet[y:y + h, x:x + w], want), (r, c)
            meta = Image.open(kept).text
            params = json.loads(meta["shaderplay:params"])
            assert params["specular"] == spec and params["lighting"] == lighting
            assert params["brick_color"] == "0.2,0.4,0.6"
            assert meta["shaderplay:effect"] == "brick" and meta["shaderplay:size"] == SIZE


# --- labels --------------------------------------------------------------------------------


def test_labels_are_the_swept_values(swept):
    out, _ = swept
    m = sweep_meta(out)
    assert [a["param"] for a in m["axes"]] == ["specular", "lighting"]
    assert m["axes"][0]["values"] == ["0", "0.5", "1"]
    assert m["axes"][1]["values"] == ["lit", "unlit"]
    lay = m["layout"]
    assert [t for t, _ in lay["col_labels"]] == ["0", "0.5", "1"]
    assert [t for t, _ in lay["row_labels"]] == ["lit", "unlit"]
    sheet = pixels(out).astype(int)
    for (_, (x, y, w, h)), cell in zip(lay["col_labels"], lay["cells"][0], strict=True):
        assert x == cell[0] and y + h <= cell[1]  # above its own column
        patch = sheet[y:y + h, x:x + w]
        assert (patch.max(axis=2) > 150).sum() > 5  # text is drawn there
    for (_, (_x, y, _w, _h)), row in zip(lay["row_labels"], lay["cells"], strict=True):
        assert row[0][1] <= y <= row[0][1] + row[0][3]  # beside its own row
    caption = Image.open(out).text
    fixed = json.loads(caption["shaderplay:params"])
    assert fixed["brick_color"] == "0.2,0.4,0.6"


# --- axes ----------------------------------------------------------------------------------


def test_log_parameter_is_spaced_logarithmically(brick_schema):
    ax = parse_axis(brick_schema["color_noise_frequency"], "2:50:5")
    v = list(ax.values)
    assert ax.spacing == "log" and v[0] == 2.0 and v[-1] == 50.0
    ratios = [b / a for a, b in zip(v, v[1:], strict=False)]
    assert all(math.isclose(r, (50 / 2) ** 0.25, rel_tol=1e-12) for r in ratios)
    lin = parse_axis(brick_schema["specular"], "0:1:5")
    assert lin.spacing == "linear" and list(lin.values) == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_the_sheet_prints_short_labels_that_tell_the_values_apart(brick_schema):
    """QA: a log sweep's labels read 4.641588833612779; the sheet prints 4 significant digits
    (more only where needed to tell two values apart), the metadata keeps the exact text."""
    ax = parse_axis(brick_schema["color_noise_frequency"], "1:100:4")
    assert ax.short_labels == ["1", "4.642", "21.54", "100"]
    assert ax.labels[1] == brick_schema["color_noise_frequency"].format(ax.values[1])
    assert float(ax.labels[1]) == ax.values[1]
    close = parse_axis(brick_schema["specular"], "0.5:0.50001:3")
    assert close.short_labels == ["0.5", "0.500005", "0.50001"]
    assert parse_axis(brick_schema["specular"], "0:1:3").short_labels == ["0", "0.5", "1"]


def test_log_int_parameter_and_soft_range_defaults():
    every = Int("every", 1, min=1, max=1000, log=True)
    assert parse_axis(every, "1:64:7").values == (1, 2, 4, 8, 16, 32, 64)
    assert parse_axis(every, "1:3:5").values == (1, 2, 3)  # each integer once
    brick = Schema(discover().load("brick").params)
    ax = parse_axis(brick["edge_frequency"], "::3")  # the soft range 0.1 .. 40
    assert ax.values[0] == 0.1 and ax.values[-1] == 40.0
    assert math.isclose(ax.values[1], math.sqrt(0.1 * 40.0))


def test_choices_vectors_and_colours(brick_schema):
    fixed, axes = split_params(brick_schema, ["antialias", "lighting=unlit:lit",
                                              "specular=0.2"])
    assert fixed == ["specular=0.2"]
    assert axes[0].values == (True, False) and axes[0].labels == ["true", "false"]
    assert axes[1].values == ("unlit", "lit")
    vec = parse_axis(brick_schema["brick_size"], "0.1,0.1:0.3,0.2:3")
    assert vec.values == ((0.1, 0.1), (0.2, 0.15000000000000002), (0.3, 0.2))
    col = parse_axis(brick_schema["brick_color"], "#000000:#ffffff:3")
    assert col.values[1] == (0.5, 0.5, 0.5)


@pytest.mark.parametrize("params, message", [
    (["specular=0:1:3", "color_noise=0:1:2", "dirt_size=0.1:1:2"], "one or two swept"),
    (["specular=0:1:x"], "not a whole number"),
    (["specular=0:2:3"], "out of range"),
    (["specular=0:1:3", "specular=0.5"], "both fixed and swept"),
    (["specular=0.5"], "at least one swept"),
    (["nope=0:1:3"], "has no parameter 'nope'"),
])
def test_bad_sweeps_are_one_line_errors(params, message, tmp_path, capsys):
    argv = ["sweep", "brick", "--size", "16x16", "--out", str(tmp_path / "x.png")]
    for p in params:
        argv += ["--param", p]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "x.png").exists()


# --- shards and local processes ------------------------------------------------------------


@pytest.mark.parametrize("total", [1, 7, 12, 100])
@pytest.mark.parametrize("n", [1, 2, 3, 8, 13])
def test_shards_cover_the_grid_exactly_once(total, n):
    seen = [k for i in range(1, n + 1) for k in shard_range(total, (i, n))]
    assert sorted(seen) == list(range(total))


@pytest.mark.parametrize("text", ["0/3", "4/3", "x", "1/0", "2"])
def test_bad_shard_text(text):
    with pytest.raises(UserError, match="--shard"):
        parse_shard(text)


def test_shard_parts_then_assembly(tmp_path):
    keep = tmp_path / "keep"
    base = ["sweep", "brick", "--param", "specular=0:1:5", "--param", "antialias",
            "--size", "32x32", "--keep", str(keep)]
    parts = []
    for i in (1, 2, 3):
        before = set(keep.glob("*.png")) if keep.exists() else set()
        assert main([*base, "--shard", f"{i}/3"]) == 0
        parts.append(set(keep.glob("*.png")) - before)
    assert [len(p) for p in parts] == [3, 3, 4]
    assert set().union(*parts) == set(keep.glob("*.png")) and len(set().union(*parts)) == 10
    assert not (tmp_path / "brick-sweep.png").exists()  # a part writes no sheet
    stamps = {p: p.stat().st_mtime_ns for p in keep.glob("*.png")}
    out = tmp_path / "sheet.png"
    assert main([*base, "--out", str(out)]) == 0
    assert {p: p.stat().st_mtime_ns for p in keep.glob("*.png")} == stamps  # reused, not redrawn
    direct = tmp_path / "direct.png"
    assert main([*base[:-2], "--out", str(direct)]) == 0  # no --keep: everything rendered now
    assert np.array_equal(pixels(out), pixels(direct))


def test_kept_image_of_other_values_is_not_reused(tmp_path):
    keep = tmp_path / "keep"
    argv = ["sweep", "brick", "--param", "specular=0:1:2", "--size", "16x16", "--keep",
            str(keep), "--out", str(tmp_path / "a.png")]
    assert main(argv) == 0
    first = pixels(keep / "brick-r000-c000.png")
    assert main([*argv, "--param", "brick_color=#00ff00"]) == 0
    assert not np.array_equal(pixels(keep / "brick-r000-c000.png"), first)


def test_jobs_runs_local_processes_with_the_same_result(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    argv = ["sweep", "brick", "--param", "specular=0:1:2", "--param", "lighting=*",
            "--size", "32x32"]
    r = sp(*argv, "--jobs", "2", "--out", str(a))
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""  # not a terminal: no progress bar
    assert main([*argv, "--out", str(b)]) == 0
    assert np.array_equal(pixels(a), pixels(b))


def test_progress_bar_only_on_a_terminal():
    quiet = io.StringIO()
    p = Progress(10, stream=quiet)
    p.update(5)
    p.close()
    assert quiet.getvalue() == ""
    loud = io.StringIO()
    p = Progress(10, "sweep ", stream=loud, enabled=True)
    p.start -= 2.0  # two seconds for 4 of 10: 3 s left
    p.update(4)
    text = loud.getvalue()
    assert "[" + "#" * 10 + " " * 14 + "] 4/10" in text and "3.0 s left" in text
