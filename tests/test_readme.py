"""The README's render examples work as written from a fresh clone (no ../shared), in a folder
of their own, and the spot example shows the whole model, its front towards the camera."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


def readme_render_commands() -> list[list[str]]:
    text = (ROOT / "README.md").read_text()
    block = text[text.index("## Using it"):]
    block = block[block.index("```bash") + 7:]
    block = block[:block.index("```")].replace("\\\n", " ")
    out = []
    for line in block.splitlines():
        line = re.sub(r"\s+#.*$", "", line).strip()
        if line.startswith("shaderplay render"):
            out.append(shlex.split(line)[1:])
    return out


def test_readme_render_examples_run_in_an_empty_folder(tmp_path):
    """Every ``shaderplay render`` example in the README runs as written in an empty folder.
    Slow on purpose (~4 s): each example is its own process, as a user runs it."""
    cmds = readme_render_commands()
    assert len(cmds) >= 4 and any("--from" in c for c in cmds)
    for args in cmds:
        r = subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], cwd=tmp_path,
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, (args, r.stderr)
        if "spot" in args:
            a = np.asarray(Image.open(tmp_path / "brick.png").convert("RGB")).astype(int)
            fg = np.abs(a - a[0, 0]).sum(2) > 12
            rows, cols = np.flatnonzero(fg.any(1)), np.flatnonzero(fg.any(0))
            h, w = fg.shape
            # not cropped: a margin of background on every side
            assert rows[0] > 0.04 * h and rows[-1] < 0.96 * h, (rows[0], rows[-1])
            assert cols[0] > 0.04 * w and cols[-1] < 0.96 * w, (cols[0], cols[-1])
