"""Hot-reload latency: file replaced -> first frame rendered with the new program.

    python benchmarks/bench_reload.py [--edits 60] [--size 512x512]

The first 5 reloads of each case are not counted (a process's first reloads pay one-time
costs). Edits a temporary copy of the plain brick effect (tests/reload_fixture) (atomic rename, like vim/VS Code), each edit a new
constant so every reload is a real, cold compile (private Mesa shader cache). In-process: a
LiveEffect driven by a simulated 60 Hz frame loop (update + render + glFinish per frame) and by
a tight loop (update every 1 ms: the mechanism's own floor). External: ``shaderplay watch`` in a
subprocess, file replaced -> PNG replaced (its inode changes).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-mesa-")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
LINE = "vec4(color * v_light_intensity, 1.0)"
#: reloads done before measuring: a process's first reloads are ~3x slower (first JITs,
#: first-time code paths), which would otherwise land on whichever case runs first
WARMUP = 5


_EDITS = iter(range(10**9))


def edit_text(good: str, i: int) -> str:
    """A source no earlier edit of this run produced: every compile misses Mesa's disk cache
    (reusing the constants of an earlier case would make later cases look ~3x faster)."""
    k = next(_EDITS)
    return good.replace(LINE, f"vec4(color * v_light_intensity * {0.5 + k * 1e-5:.6f}, 1.0)")


def save_atomic(path: Path, text: str) -> float:
    tmp = path.parent / f".{path.name}.tmp"
    tmp.write_text(text)
    os.replace(tmp, path)
    return time.perf_counter()


def copy_effect(base: Path, name: str) -> Path:
    d = base / "fx" / name
    shutil.copytree(ROOT / "tests" / "reload_fixture" / "brickcopy", d)
    return d


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def in_process(base: Path, edits: int, size: tuple[int, int], poll: bool, fps: float | None,
               name: str) -> dict:
    from shaderplay.headless import get_renderer
    from shaderplay.meshes import get_mesh
    from shaderplay.reload import LiveEffect
    from shaderplay.scene import Scene

    d = copy_effect(base, name)
    renderer = get_renderer()
    ctx = renderer.ctx
    live = LiveEffect(renderer, name, d, poll=poll)
    rb = ctx.renderbuffer(size, 4)
    fbo = ctx.framebuffer(color_attachments=[rb])
    mesh, scene = get_mesh("sphere"), Scene()
    frag = d / "brick.frag"
    good = frag.read_text()
    period = 1.0 / fps if fps else 0.001
    lat, detect, build, frame = [], [], [], []
    for _ in range(3):  # warm the mesh and the render path
        live.render(fbo, mesh, scene, size)
    ctx.finish()
    for i in range(-WARMUP, edits):  # the first reloads of a process pay one-time costs
        t_replace = save_atomic(frag, edit_text(good, i + WARMUP))
        next_frame = time.perf_counter()
        while True:
            ev = live.update()
            t_built = time.perf_counter()
            live.render(fbo, mesh, scene, size)
            ctx.finish()
            t_done = time.perf_counter()
            if ev is not None:
                assert ev.ok, [str(e) for e in ev.errors]
                break
            next_frame += period
            time.sleep(max(0.0, next_frame - time.perf_counter()))
        time.sleep(0.03)
        if i < 0:
            continue
        lat.append((t_done - t_replace) * 1e3)
        detect.append(((t_built - ev.build_ms / 1e3) - t_replace) * 1e3)
        build.append(ev.build_ms)
        frame.append((t_done - t_built) * 1e3)
    live.close()
    fbo.release()
    rb.release()
    return {"lat": lat, "detect": detect, "build": build, "frame": frame}


def external(base: Path, edits: int, size: tuple[int, int], poll: bool, name: str) -> dict:
    d = copy_effect(base, name)
    out = base / f"{name}.png"
    cmd = [sys.executable, "-m", "shaderplay.cli", "watch", name, "--effects-dir", str(d.parent),
           "--out", str(out), "--size", f"{size[0]}x{size[1]}"] + (["--poll"] if poll else [])
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True)
    lines: list[str] = []
    cv = threading.Condition()

    def reader() -> None:
        for ln in proc.stdout:
            with cv:
                lines.append(ln.strip())
                cv.notify_all()

    threading.Thread(target=reader, daemon=True).start()

    def wait_lines(n: int) -> None:
        with cv:
            if not cv.wait_for(lambda: len(lines) >= n, timeout=30):
                raise RuntimeError(f"shaderplay watch gave no output: {lines}")

    wait_lines(1)
    frag = d / "brick.frag"
    good = frag.read_text()
    lat, reported = [], []
    for i in range(edits + WARMUP):
        ino = out.stat().st_ino
        t_replace = save_atomic(frag, edit_text(good, i))
        while True:
            try:
                if os.stat(out).st_ino != ino:
                    break
            except FileNotFoundError:
                pass
            time.sleep(0.0005)
        t_png = time.perf_counter()
        wait_lines(i + 2)
        msg = lines[i + 1]
        if not msg.startswith("reloaded"):
            raise RuntimeError(msg)
        time.sleep(0.03)
        if i < WARMUP:
            continue
        lat.append((t_png - t_replace) * 1e3)
        reported.append(float(msg.split(" in ")[1].split()[0]))
    proc.terminate()
    proc.wait(10)
    return {"lat": lat, "reported": reported}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--edits", type=int, default=60)
    ap.add_argument("--size", default="512x512")
    a = ap.parse_args()
    size = tuple(int(x) for x in a.size.split("x"))
    base = Path(tempfile.mkdtemp(prefix="shaderplay-bench-"))
    rows = []
    from shaderplay.headless import get_context
    print(f"renderer: {get_context().info['GL_RENDERER']}; {os.cpu_count()} CPUs; "
          f"{a.edits} edits of brick.frag at {size[0]}x{size[1]}, cold shader cache\n")
    for label, poll, fps in (("in-process, 60 Hz frame loop, events", False, 60.0),
                             ("in-process, tight loop, events", False, None),
                             ("in-process, 60 Hz frame loop, polling", True, 60.0)):
        r = in_process(base, a.edits, size, poll, fps, f"b{len(rows)}")
        rows.append((label, r["lat"],
                     f"detect+coalesce {statistics.median(r['detect']):.1f}, build "
                     f"{statistics.median(r['build']):.1f}, first frame "
                     f"{statistics.median(r['frame']):.1f} (medians)"))
    for label, poll in (("shaderplay watch: file -> PNG, events", False),
                        ("shaderplay watch: file -> PNG, polling", True)):
        r = external(base, a.edits, size, poll, f"b{len(rows)}")
        rows.append((label, r["lat"], f"its own report: median {statistics.median(r['reported']):.0f}"))
    print(f"{'path':<42} {'n':>3} {'median':>8} {'p95':>8} {'max':>8}   (ms)")
    for label, lat, note in rows:
        print(f"{label:<42} {len(lat):>3} {statistics.median(lat):8.1f} {pct(lat, 0.95):8.1f} "
              f"{max(lat):8.1f}   {note}")
    shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
