"""A bounded shader-mutation fuzz through ``shaderplay watch`` (the long soak is
``benchmarks/soak_watch.py``): random deletes, duplicates, swaps, truncations, garbage and
number edits of brick's GLSL files, saved atomically or in place. After every save exactly one
line, ``reloaded`` or a located ``error: FILE:LINE``, the last good PNG kept on an error, the
original image back after the files are restored; the watcher alive at the end."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("soak_watch", ROOT / "benchmarks" / "soak_watch.py")
soak = importlib.util.module_from_spec(_spec)
sys.modules["soak_watch"] = soak  # dataclasses look their module up
_spec.loader.exec_module(soak)


def test_watch_survives_random_shader_edits(tmp_path):
    """Slow on purpose (~7 s): 16 real saves through a real ``shaderplay watch`` process, each
    a compile (most of them cold: every mutation is new source) and a PNG."""
    stats = soak.fuzz_effect(ROOT / "tests" / "reload_fixture" / "brickcopy", tmp_path,
                             edits=16, seed=14, restore_every=8)
    assert stats["edits"] == 16 and stats["errors"] > 0
    assert "Program" in stats["gl"]  # the end-of-run report came
