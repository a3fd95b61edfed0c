"""Names and streams the OS refuses: every one is one located message on stderr and exit 2 --
never a traceback, never exit 0 with nothing done, never a crash at interpreter exit."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LONG = "n" * 300


def sp(*args: str, stdout=subprocess.PIPE, env: dict | None = None, cwd: Path | None = None):
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], stdout=stdout,
                          stderr=subprocess.PIPE, text=True, timeout=120, cwd=cwd or ROOT,
                          env={**os.environ, "PYTHONPATH": str(ROOT), **(env or {})})


def assert_one_message(r, *needles: str) -> None:
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("shaderplay "), r.stderr
    for n in needles:
        assert n in lines[0], lines[0]


@pytest.mark.parametrize("args,needles", [
    (["--out", f"{LONG}.png"], ["--out: the file name nnnn", "(304 characters)"]),
    (["--preset", f"{LONG}.json"], ["File name too long", "(305 characters)"]),
    (["--preset", f"{LONG}"], ["has no preset"]),
    (["--mesh", f"{LONG}.obj"], ["File name too long", "(304 characters)"]),
    (["--mesh", f"{LONG}"], ["File name too long", "(300 characters)"]),
])
def test_over_long_names_in_render(tmp_path, args, needles):
    r = sp("render", "brick", "--size", "16x16", *args, cwd=tmp_path)
    assert_one_message(r, *needles)


def test_over_long_screenshot_name(tmp_path):
    r = sp("run", "brick", "--window", "headless", "--frames", "1", "--screenshot",
           str(tmp_path / f"{LONG}.png"))
    assert_one_message(r, "--screenshot: the file name", "255 bytes")


def test_stdout_full_after_the_image_is_written(tmp_path):
    out = tmp_path / "b.png"
    with open("/dev/full", "w") as full:
        r = sp("render", "brick", "--size", "16x16", "--out", str(out), stdout=full)
    assert_one_message(r, "cannot write to standard output: No space left on device")
    assert out.is_file()


@pytest.mark.parametrize("args,where", [(["--help"], "shaderplay"),
                                        (["render", "--help"], "shaderplay render")])
def test_help_into_a_full_stdout_is_an_error(args, where):
    """argparse swallows the write error of its help text; ours reports it (exit 2)."""
    with open("/dev/full", "w") as full:
        r = sp(*args, stdout=full)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.strip() == (f"{where}: error: cannot write to standard output: "
                                "No space left on device."), r.stderr


def test_stdout_closed():
    r = subprocess.run([sys.executable, "-c", "import os, sys; os.close(1); "
                        "from shaderplay.cli import main; sys.exit(main(['list']))"],
                       stderr=subprocess.PIPE, text=True, timeout=120, cwd=ROOT,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert_one_message(r, "cannot write to standard output")


def test_stdout_a_pipe_closed_early():
    p = subprocess.Popen([sys.executable, "-m", "shaderplay.cli", "list", "--json"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT,
                         env={**os.environ, "PYTHONPATH": str(ROOT)})
    p.stdout.read(1)
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait(timeout=60) == 2 and "Traceback" not in err
    assert "cannot write to standard output: Broken pipe" in err


def test_no_display_exits_2_every_time():
    """The window fails to open while the GUI stack imports on a thread; the exit must wait
    for that import (a thread inside an extension import at shutdown crashed it: 139/134).
    Slow on purpose (~4 s): six processes, since the crash came only in some runs."""
    codes = []
    for _ in range(6):
        r = sp("run", "brick", env={"DISPLAY": ":250", "WAYLAND_DISPLAY": ""})
        codes.append(r.returncode)
        assert "Traceback" not in r.stderr
    assert codes == [2] * 6, codes
    assert "Failed to open display :250" in r.stderr
    r = sp("run", "brick", env={"DISPLAY": "", "WAYLAND_DISPLAY": ""})
    assert_one_message(r, "no display")
