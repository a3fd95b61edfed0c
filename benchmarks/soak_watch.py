"""Shader-mutation soak through ``shaderplay watch``: random edits of an effect's GLSL files.

    python benchmarks/soak_watch.py [--effects brick,gloss,...] [--edits 200] [--seed 1]

For each effect (a temporary copy of its folder, run as a plugin) a ``watch`` subprocess follows
the files while this script saves mutated versions of them -- a line deleted, duplicated or
swapped with another, the file truncated, garbage bytes inserted, a number changed -- saved
atomically (temporary + rename) or in place, at random. After every save the watcher must print
exactly one line: ``reloaded ...``, or ``error: FILE:LINE: ...`` naming the edited file (or one
it includes) with the PNG left as it was. Every 10 edits (and at the end) the originals are put
back: the next line must be ``reloaded`` and the PNG the original image. At the end the
watcher's resident memory and live GL objects (``SHADERPLAY_WATCH_STATS``) are reported, as is
its RSS after the first 20 edits (the baseline: it should stay flat after that).

The bounded run in the test suite is ``tests/test_shader_fuzz.py`` (one effect, a few edits).
"""

from __future__ import annotations

import argparse
import os
import queue
import random
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GLSL_SUFFIXES = {".frag", ".vert", ".geom", ".glsl", ".comp"}


def mutate(text: str, rng: random.Random) -> tuple[str, str]:
    """One random, realistic bad (or harmless) edit of a shader: (new text, what was done)."""
    lines = text.split("\n")
    kind = rng.choice(["delete", "duplicate", "swap", "truncate", "garbage", "number"])
    i = rng.randrange(len(lines))
    if kind == "delete" and len(lines) > 1:
        del lines[i]
    elif kind == "duplicate":
        lines.insert(i, lines[i])
    elif kind == "swap" and len(lines) > 1:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    elif kind == "truncate":
        cut = rng.randrange(1, max(2, len(text)))
        return text[:cut], f"truncate at {cut}"
    elif kind == "garbage":
        junk = rng.choice(["@@", "}", "{", "float float;", "#if", "/*", "vec3(", ";;;", "\\"])
        col = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:col] + junk + lines[i][col:]
    else:
        nums = list(re.finditer(r"\d+\.\d+", text))
        if not nums:
            return text + "\n", "append newline"
        m = rng.choice(nums)
        return text[:m.start()] + f"{float(m.group()) * 1.5:.3f}" + text[m.end():], "number"
    return "\n".join(lines), f"{kind} line {i + 1}"


def save(path: Path, text: str, atomic: bool) -> None:
    if atomic:
        tmp = path.parent / f".{path.name}.fuzz.tmp"
        tmp.write_text(text)
        os.replace(tmp, path)
    else:
        with open(path, "w") as f:  # in place: truncate, then write (editors that do this)
            f.write(text)


@dataclass
class Watcher:
    """``shaderplay watch`` of one effect copy, its stdout lines in a queue."""

    effect: str
    folder: Path
    out: Path
    proc: subprocess.Popen = field(init=False)
    lines: queue.Queue = field(init=False, default_factory=queue.Queue)

    def __post_init__(self) -> None:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "SHADERPLAY_WATCH_STATS": "1"}
        env.setdefault("MESA_SHADER_CACHE_DIR", str(self.folder.parent / "mesa-cache"))
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "shaderplay.cli", "watch", self.effect, "--effects-dir",
             str(self.folder.parent), "--out", str(self.out), "--size", "64x64", "--msaa", "0"],
            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.put(line.rstrip("\n"))

    def line(self, timeout: float = 60.0) -> str:
        try:
            return self.lines.get(timeout=timeout)
        except queue.Empty:
            raise AssertionError(f"watch printed nothing for {timeout:.0f} s "
                                 f"(alive: {self.proc.poll() is None})") from None

    def quiet(self, seconds: float = 0.3) -> list[str]:
        """Lines printed within ``seconds`` more (a save must print exactly one)."""
        out = []
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                out.append(self.lines.get(timeout=max(0.0, end - time.monotonic())))
            except queue.Empty:
                break
        return out

    def rss_mb(self) -> float:
        with open(f"/proc/{self.proc.pid}/status") as f:
            for ln in f:
                if ln.startswith("VmRSS:"):
                    return int(ln.split()[1]) / 1024
        return float("nan")

    def stop(self) -> str:
        self.proc.terminate()
        self.proc.wait(60)
        return self.proc.stderr.read()


def png_bytes(p: Path) -> bytes:
    import numpy as np
    from PIL import Image

    with Image.open(p) as im:
        return np.asarray(im.convert("RGB")).tobytes()


def fuzz_effect(effect_dir: Path, work: Path, edits: int, seed: int, restore_every: int = 10,
                log=print) -> dict:
    """Copy ``effect_dir``, watch it and fuzz its GLSL files; raises AssertionError on a fault."""
    name = effect_dir.name + "-fuzz"
    folder = work / "fx" / name
    shutil.copytree(effect_dir, folder)
    files = sorted(p for p in folder.rglob("*") if p.suffix in GLSL_SUFFIXES)
    originals = {p: p.read_text() for p in files}
    out = work / f"{name}.png"
    rng = random.Random(seed)
    w = Watcher(name, folder, out)
    stats = {"effect": effect_dir.name, "edits": 0, "errors": 0, "reloads": 0}
    try:
        first = w.line()
        assert first.startswith(f"wrote {out}"), first
        good = last = png_bytes(out)
        rss20 = None
        for k in range(1, edits + 1):
            path = rng.choice(files)
            text, what = mutate(path.read_text(), rng)
            if text == path.read_text():
                text += "\n// fuzz\n"
            save(path, text, atomic=rng.random() < 0.5)
            line = w.line()
            extra = w.quiet(0.25)
            assert not extra, f"edit {k} ({what}): more than one line: {[line, *extra]}"
            stats["edits"] += 1
            if line.startswith("reloaded "):
                stats["reloads"] += 1
                last = png_bytes(out)
            else:
                assert line.startswith("error: "), f"edit {k} ({what}): {line!r}"
                assert re.search(r"\.(frag|vert|geom|glsl|comp|py)(:\d+)?[: ]", line), \
                    f"edit {k} ({what}) of {path.name}: not located: {line!r}"
                assert png_bytes(out) == last, f"edit {k} ({what}): the PNG changed on an error"
                stats["errors"] += 1
            if k % restore_every == 0 or k == edits:
                for p, t in originals.items():
                    if p.read_text() != t:
                        save(p, t, atomic=True)
                        ln = w.line()
                        # restoring one of several edited files may still leave another broken
                        assert ln.startswith(("reloaded ", "error: ")), ln
                        w.quiet(0.25)
                w.quiet(0.3)
                assert png_bytes(out) == good, f"after edit {k}: restored files, other image"
                last = good
            if k == 20:
                rss20 = w.rss_mb()
        stats["rss_mb_after_20"] = rss20
        stats["rss_mb_end"] = w.rss_mb()
        assert w.proc.poll() is None, "the watcher died"
    finally:
        err = w.stop()
    m = re.search(r"stats: rss_mb=([\d.]+) reloads=(\d+) gl=(\{.*\})", err)
    stats["gl"] = m.group(3) if m else "(no stats)"
    return stats


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--effects", default="", help="comma-separated (default: every built-in)")
    ap.add_argument("--edits", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    from shaderplay.registry import BUILTIN_DIR

    names = [n for n in args.effects.split(",") if n] or sorted(
        p.name for p in BUILTIN_DIR.iterdir() if (p / "effect.py").is_file())
    print(f"{'effect':<14} {'edits':>5} {'errors':>6} {'reloads':>7} {'RSS@20':>8} "
          f"{'RSS end':>8}  live GL objects at the end")
    with tempfile.TemporaryDirectory(prefix="shaderplay-soak-") as tmp:
        os.environ.setdefault("MESA_SHADER_CACHE_DIR", str(Path(tmp) / "mesa-cache"))
        for i, n in enumerate(names):
            s = fuzz_effect(BUILTIN_DIR / n, Path(tmp) / n, args.edits, args.seed + i)
            print(f"{n:<14} {s['edits']:>5} {s['errors']:>6} {s['reloads']:>7} "
                  f"{s['rss_mb_after_20'] or float('nan'):>8.1f} {s['rss_mb_end']:>8.1f}  "
                  f"{s['gl']}", flush=True)


if __name__ == "__main__":
    main()
