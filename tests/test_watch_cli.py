"""``shaderplay watch`` from outside: edits to a temporary effect copy rewrite the PNG."""

from __future__ import annotations

import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def save_atomic(path: Path, text: str) -> None:
    tmp = path.parent / f".{path.name}.tmp"
    tmp.write_text(text)
    os.replace(tmp, path)


class Watch:
    """A running ``shaderplay watch`` with its stdout lines in a queue."""

    def __init__(self, fx: Path, out: Path, *extra: str) -> None:
        env = dict(os.environ)
        env.setdefault("MESA_SHADER_CACHE_DIR", str(fx.parent / "mesa-cache"))
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "shaderplay.cli", "watch", "brickcopy", "--effects-dir", str(fx.parent),
             "--out", str(out), "--size", "64x64", *extra],
            cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            # Ctrl+C as a terminal delivers it: a suite started in the background by a
            # non-interactive shell (`bash .ci/run &`) ignores SIGINT, and the child would
            # inherit the ignore (the ctrl-c test then waited forever)
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        self.lines: queue.Queue[str] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.put(line.rstrip("\n"))

    def line(self, timeout: float = 20.0) -> str:
        try:
            return self.lines.get(timeout=timeout)
        except queue.Empty:
            self.proc.kill()
            raise AssertionError("no output; stderr: " + self.proc.stderr.read()) from None

    def finish(self, timeout: float = 10.0) -> tuple[int, str]:
        rc = self.proc.wait(timeout)
        return rc, self.proc.stderr.read()


@pytest.fixture
def fx(tmp_path):
    d = tmp_path / "fx" / "brickcopy"
    shutil.copytree(ROOT / "tests" / "reload_fixture" / "brickcopy", d)
    return d


@pytest.mark.parametrize("mode", ["events", "polling"])
def test_watch_rewrites_png_and_reports(fx, tmp_path, mode):
    out = tmp_path / "out.png"
    w = Watch(fx, out, "--max-reloads", "3", *(["--poll"] if mode == "polling" else []))
    first = w.line()
    assert first.startswith(f"wrote {out}") and f"({mode})" in first
    ino0 = out.stat().st_ino
    frag = fx / "brick.frag"
    good = frag.read_text()

    save_atomic(frag, good.replace("vec4(color * v_light_intensity, 1.0)",
                                   "vec4(color * v_light_intensity * 0.5, 1.0)"))
    line = w.line()
    assert line.startswith("reloaded brickcopy in ") and line.endswith(" ms")
    ino1 = out.stat().st_ino
    assert ino1 != ino0  # atomically replaced

    save_atomic(frag, good.replace("vec3 color = mix(", "vec3 color = nope + mix("))
    line = w.line()
    n = next(i for i, ln in enumerate(frag.read_text().splitlines(), 1) if "nope" in ln)
    assert line.startswith("error: ") and f"brickcopy/brick.frag:{n}: " in line and "nope" in line
    assert out.stat().st_ino == ino1  # the last good image stays

    save_atomic(frag, good)
    assert w.line().startswith("reloaded brickcopy in ")
    rc, err = w.finish()
    assert rc == 0
    assert "Traceback" not in err
    assert "nope" in err  # the source line goes to stderr


def test_watch_ctrl_c_exits_cleanly(fx, tmp_path):
    out = tmp_path / "out.png"
    w = Watch(fx, out)
    assert w.line().startswith("wrote ")
    w.proc.send_signal(signal.SIGINT)
    rc, err = w.finish()
    assert rc == 0 and "Traceback" not in err


def test_watch_user_error_has_no_traceback(fx, tmp_path):
    w = Watch(fx, tmp_path / "out.jpg")
    rc, err = w.finish()
    assert rc == 2 and "must end in .png" in err and "Traceback" not in err


def test_a_render_that_raises_is_located_with_only_the_plugins_frames(fx, tmp_path):
    """QA: watch printed the host's whole traceback (reload.py, renderer.py) under the located
    line when render() raised. Now: the located line on stdout; on stderr the source line and
    the plugin's own frames, once (no WARNING repeating the line); the fix reloads."""
    out = tmp_path / "out.png"
    w = Watch(fx, out, "--max-reloads", "2")
    assert w.line().startswith(f"wrote {out}")
    py = fx / "effect.py"
    good = py.read_text()
    save_atomic(py, good + "\n    def render(self, frame):\n"
                           "        frame.clear()\n"
                           "        frame.target('gbufx')\n")
    line = w.line()
    n = len(good.splitlines()) + 4
    assert line.startswith("error: ") and f"effect.py:{n}: render raised KeyError" in line, line
    assert "declares no target 'gbufx'" in line
    save_atomic(py, good)
    assert w.line().startswith("reloaded brickcopy in ")
    rc, err = w.finish()
    assert rc == 0
    assert f'effect.py", line {n}, in render' in err and "frame.target('gbufx')" in err, err
    for host in ("renderer.py", "reload.py", "headless.py", "WARNING"):
        assert host not in err, err
