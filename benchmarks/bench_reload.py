"""Hot-reload latency of every shipped effect, beside the driver's floor for the same sources.

    python benchmarks/bench_reload.py [--edits 5] [--size 256x256] [--effects brick,noise]
                                      [--no-watch] [--program shells] [--msaa 0]

For each built-in effect (a temporary copy of its folder), the file edited is the effect's own
shader of a program its default frame draws (the fragment shader, else the geometry shader):
the first such program by name, or ``--program``'s (with one effect in --effects).
Every edit is a new constant in the code (the output scaled by 1 - k*1e-6), so every compile is
cold: the process has a private Mesa shader cache and no source repeats. The first reload of
each effect is not counted (one-time costs). Per edit:

* **ours**: file replaced -> the first frame with the new program rendered and finished, in a
  LiveEffect driven by a 60 Hz frame loop (update + render + glFinish per frame), as the window
  does; **longest frame** is the longest update+render+finish in that time (the freeze a user
  sees while the reload compiles on the GL thread).
* **frame**: a frame without a reload (update + render + finish), for scale: ours includes one.
* **floor**: the same preprocessed sources (again with a constant not compiled before), bare
  moderngl on the same context: ``ctx.program`` + one draw of the mesh (or the full-screen
  triangle) into a half-float target like the renderer's output (multisampled as it is) +
  glFinish. The driver's own cost; ours minus floor is
  what the host adds (median of the per-edit differences, measured back to back).
* **watch**: ``shaderplay watch`` in a subprocess, file replaced -> PNG replaced.

Wall clock, and the same spans in process CPU time (stable on a busy machine: the wall-clock
columns then mostly measure waiting for a core).
"""

from __future__ import annotations

import argparse
import os
import re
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

_K = iter(range(1, 10**9))


def pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def save_atomic(path: Path, text: str) -> float:
    tmp = path.parent / f".{path.name}.tmp"
    tmp.write_text(text)
    os.replace(tmp, path)
    return time.perf_counter()


# --- what to edit ----------------------------------------------------------------------------
_MARK = "/*sp-bench*/"


def _main_end(text: str) -> int:
    """Index of the closing brace of ``void main()``."""
    m = re.search(r"\bvoid\s+main\s*\(\s*(void)?\s*\)\s*\{", text)
    if m is None:
        raise ValueError("no main()")
    depth, i = 1, m.end()
    while depth:
        c = text[i]
        depth += c == "{"
        depth -= c == "}"
        i += 1
    return i - 1


def edited(text: str, suffix: str, k: int) -> str:
    """``text`` with one new constant in its code (a cold compile, an invisible change)."""
    factor = f"{1.0 - k * 1e-6:.7f}"
    if suffix == ".frag":
        out = re.search(r"\bout\s+vec4\s+(\w+)\s*;", text).group(1)
        end = _main_end(text)
        return text[:end] + f"    {out} *= {factor}; {_MARK}\n" + text[end:]
    if suffix == ".geom":
        return re.sub(r"(\bEmitVertex\s*\(\s*\)\s*;)",
                      rf"gl_Position.xy *= {factor}; {_MARK} \1", text)
    end = _main_end(text)
    return text[:end] + f"    gl_Position.xy *= {factor}; {_MARK}\n" + text[end:]


def pick_file(runtime, folder: Path, program: str | None = None) -> tuple[str, Path]:
    """(program, file): the effect's own shader of a program its default frame drew (of
    ``program`` if given)."""
    for stage in ("fragment", "geometry", "vertex"):
        for pname in sorted(runtime.drawn):
            if program is not None and pname != program:
                continue
            f = runtime.effect.programs[pname].stages().get(stage)
            if f and (folder / f).is_file():
                return pname, folder / f
    raise ValueError("no own shader file among the programs drawn")


# --- the driver's floor ----------------------------------------------------------------------
class Floor:
    """Bare moderngl: compile the given sources, draw once, finish (same context, own objects)."""

    def __init__(self, ctx, gpu_mesh, size: tuple[int, int], samples: int = 1) -> None:
        self.ctx, self.gm, self.size = ctx, gpu_mesh, size
        # the same kind of target the effect draws into (the renderer's output: MSAA or not)
        if samples > 1:
            self.tex = ctx.renderbuffer(size, 4, samples=samples, dtype="f2")
            self.depth = ctx.depth_renderbuffer(size, samples=samples)
        else:
            self.tex = ctx.texture(size, 4, dtype="f2")
            self.depth = ctx.depth_texture(size)
        self.fbo = ctx.framebuffer([self.tex], self.depth)
        mesh = gpu_mesh.mesh
        self.adj = ctx.buffer(mesh.adjacency().astype("u4").tobytes())

    def run(self, sources: dict[str, str]) -> tuple[float, float]:
        """(wall ms, process CPU ms) of compile + first draw + finish."""
        import moderngl

        ctx = self.ctx
        t0, c0 = time.perf_counter(), time.process_time()
        prog = ctx.program(**{f"{s}_shader": t for s, t in sources.items()})
        gs = sources.get("geometry", "")
        fmt = {"in_position": "3f", "in_normal": "3f", "in_uv": "2f"}
        content = [(self.gm.vbos[n], fmt[n], n) for n in fmt if n in prog]
        if content:
            if re.search(r"layout\s*\(\s*triangles_adjacency", gs):
                vao = ctx.vertex_array(prog, content, index_buffer=self.adj, index_element_size=4)
                mode = moderngl.TRIANGLES_ADJACENCY
            elif re.search(r"layout\s*\(\s*points\s*\)\s*in", gs):
                vao, mode = ctx.vertex_array(prog, content), moderngl.POINTS
            else:
                vao = ctx.vertex_array(prog, content, index_buffer=self.gm.ibo,
                                       index_element_size=4)
                mode = moderngl.TRIANGLES
            count = -1
        else:
            vao = ctx.vertex_array(prog, [])
            mode, count = ((moderngl.TRIANGLES, 3) if "gl_VertexID" in sources["vertex"]
                           and "fullscreen" in sources["vertex"] else (moderngl.POINTS, 4096))
        self.fbo.use()
        ctx.viewport = (0, 0, *self.size)
        ctx.enable_only(moderngl.DEPTH_TEST | moderngl.PROGRAM_POINT_SIZE)
        vao.render(mode, vertices=count)
        ctx.finish()
        ms, cpu = (time.perf_counter() - t0) * 1e3, (time.process_time() - c0) * 1e3
        vao.release()
        prog.release()
        return ms, cpu

    def release(self) -> None:
        for o in (self.fbo, self.tex, self.depth, self.adj):
            o.release()


# --- in process ------------------------------------------------------------------------------
def in_process(name: str, src_folder: Path, base: Path, edits: int, size: tuple[int, int],
               fps: float = 60.0, program: str | None = None, msaa: int | None = None) -> dict:
    from shaderplay.headless import get_renderer
    from shaderplay.meshes import get_mesh
    from shaderplay.reload import LiveEffect
    from shaderplay.scene import Camera, Scene

    d = base / "inproc" / name
    shutil.copytree(src_folder, d)
    renderer = get_renderer()
    if msaa is not None:
        renderer.msaa = msaa
    ctx = renderer.ctx
    live = LiveEffect(renderer, name, d)
    rb = ctx.renderbuffer(size, 4)
    fbo = ctx.framebuffer(color_attachments=[rb])
    mesh = get_mesh(live.effect.default_mesh)
    scene = Scene(camera=Camera.of(live.effect, mesh))
    for _ in range(3):
        live.render(fbo, mesh, scene, size)
        live.update()
    ctx.finish()
    pname, path = pick_file(live.runtime, d, program)
    floor = Floor(ctx, renderer.gpu_mesh(mesh), size, renderer.samples())
    good = path.read_text()
    period = 1.0 / fps
    lat, longest, floors, builds, steady, cpu, floor_cpu = [], [], [], [], [], [], []
    steady_cpu: list[float] = []
    for i in range(edits + 1):
        for _ in range(3):  # a frame without a reload, for scale
            t_f, c_f = time.perf_counter(), time.process_time()
            live.update()
            live.render(fbo, mesh, scene, size)
            ctx.finish()
            steady.append((time.perf_counter() - t_f) * 1e3)
            steady_cpu.append((time.process_time() - c_f) * 1e3)
            time.sleep(period)
        k = next(_K)
        c_replace = time.process_time()
        t_replace = save_atomic(path, edited(good, path.suffix, k))
        next_frame, worst = time.perf_counter(), 0.0
        while True:
            t_f = time.perf_counter()
            ev = live.update()
            live.render(fbo, mesh, scene, size)
            ctx.finish()
            t_done, c_done = time.perf_counter(), time.process_time()
            worst = max(worst, t_done - t_f)
            if ev is not None:
                if not ev.ok:
                    raise RuntimeError(f"{name}: {[str(e) for e in ev.errors]}")
                break
            next_frame += period
            time.sleep(max(0.0, next_frame - time.perf_counter()))
        for _ in range(3):  # the frames after: stale variants build here (one a frame)
            t_f = time.perf_counter()
            live.update()
            live.render(fbo, mesh, scene, size)
            ctx.finish()
            worst = max(worst, time.perf_counter() - t_f)
            time.sleep(period)
        sources = {s: p.text for s, p in live.runtime.builds[pname].sources.items()}
        k2 = next(_K)
        old = f"{1.0 - k * 1e-6:.7f}"
        sources = {s: t.replace(old, f"{1.0 - k2 * 1e-6:.7f}") for s, t in sources.items()}
        f_ms, f_cpu = floor.run(sources)
        if i == 0:
            continue
        cpu.append((c_done - c_replace) * 1e3)
        floor_cpu.append(f_cpu)
        lat.append((t_done - t_replace) * 1e3)
        longest.append(worst * 1e3)
        floors.append(f_ms)
        builds.append(ev.build_ms)
    floor.release()
    live.close()
    fbo.release()
    rb.release()
    return {"file": f"{path.parent.name}/{path.name}", "program": pname, "lat": lat,
            "floor": floors, "longest": longest, "build": builds, "steady": steady[3:], "cpu": cpu, "floor_cpu": floor_cpu,
            "steady_cpu": steady_cpu[3:]}


# --- shaderplay watch ------------------------------------------------------------------------
def external(name: str, src_folder: Path, base: Path, rel_file: str, edits: int,
             size: tuple[int, int], msaa: int | None = None) -> list[float]:
    fx = base / f"watch-{name}"
    d = fx / f"bench-{name}"
    shutil.copytree(src_folder, d)
    out = base / f"{name}.png"
    cmd = [sys.executable, "-m", "shaderplay.cli", "watch", f"bench-{name}", "--effects-dir",
           str(fx), "--out", str(out), "--size", f"{size[0]}x{size[1]}"]
    if msaa is not None:
        cmd += ["--msaa", str(msaa)]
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
            if not cv.wait_for(lambda: len(lines) >= n, timeout=60):
                raise RuntimeError(f"shaderplay watch {name} gave no output: {lines}")

    wait_lines(1)
    path = d / Path(rel_file).name
    good = path.read_text()
    lat = []
    try:
        for i in range(edits + 1):
            ino = out.stat().st_ino
            time.sleep(0.6)  # let watch finish the stale variants of the last reload
            t_replace = save_atomic(path, edited(good, path.suffix, next(_K)))
            while True:
                try:
                    if os.stat(out).st_ino != ino:
                        break
                except FileNotFoundError:
                    pass
                time.sleep(0.0005)
            t_png = time.perf_counter()
            wait_lines(i + 2)
            if not lines[i + 1].startswith("reloaded"):
                raise RuntimeError(lines[i + 1])
            if i:
                lat.append((t_png - t_replace) * 1e3)
    finally:
        proc.terminate()
        proc.wait(10)
    return lat


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--edits", type=int, default=5)
    ap.add_argument("--size", default="256x256")
    ap.add_argument("--effects", default="", help="comma-separated (default: every built-in)")
    ap.add_argument("--no-watch", action="store_true", help="skip the shaderplay watch column")
    ap.add_argument("--program", default=None,
                    help="edit this drawn program's own shader (default: the first by name)")
    ap.add_argument("--msaa", type=int, default=None,
                    help="samples per pixel of the output (default: the renderer's, 4; 0: off)")
    a = ap.parse_args()
    size = tuple(int(x) for x in a.size.split("x"))
    from shaderplay.headless import get_context
    from shaderplay.registry import discover

    reg = discover(entry_points=False)
    names = [n for n in reg.names() if reg.entry(n).origin == "built-in"] if not a.effects \
        else a.effects.split(",")
    base = Path(tempfile.mkdtemp(prefix="shaderplay-bench-"))
    print(f"renderer: {get_context().info['GL_RENDERER']}; {os.cpu_count()} CPUs; load "
          f"{os.getloadavg()[0]:.1f}; {a.edits} edits per effect at {size[0]}x{size[1]}"
          f"{'' if a.msaa is None else f', --msaa {a.msaa}'}, "
          "every compile cold; medians in ms\n")
    head = (f"{'effect':<13} {'file edited':<30} {'ours':>6} {'floor':>6} {'o-f':>5} {'host':>5} "
            f"{'frame':>6} {'longest':>8} {'watch':>6} {'w p95':>6}   {'CPU: ours':>9} "
            f"{'floor':>6} {'o-f':>5} {'frame':>6}")
    print(head)
    print("-" * len(head))
    rows = []
    for name in names:
        folder = reg.entry(name).folder
        try:
            r = in_process(name, folder, base, a.edits, size, program=a.program, msaa=a.msaa)
        except Exception as e:  # one effect's problem must not hide the others' rows
            print(f"{name:<13} failed: {e}")
            continue
        w = [] if a.no_watch else external(name, folder, base, r["file"], a.edits, size,
                                           a.msaa)
        host = statistics.median(x - f for x, f in zip(r["lat"], r["floor"], strict=True))
        # what the host adds beyond the driver's floor and the one frame the latency includes
        # (the frame's other passes, present, MSAA resolve): ours - floor - frame
        r["host_only"] = host - statistics.median(r["steady"])
        cpu_host = statistics.median(x - f for x, f in zip(r["cpu"], r["floor_cpu"], strict=True))
        wm = f"{statistics.median(w):6.0f} {pct(w, 0.95):6.0f}" if w else f"{'-':>6} {'-':>6}"
        print(f"{name:<13} {r['file']:<30} {statistics.median(r['lat']):6.0f} "
              f"{statistics.median(r['floor']):6.0f} {host:5.0f} {r['host_only']:5.0f} "
              f"{statistics.median(r['steady']):6.0f} {statistics.median(r['longest']):8.0f} "
              f"{wm}   {statistics.median(r['cpu']):9.0f} {statistics.median(r['floor_cpu']):6.0f} "
              f"{cpu_host:5.0f} {statistics.median(r['steady_cpu']):6.0f}", flush=True)
        rows.append((name, r, w))
    if rows:
        allw = [statistics.median(w) for _, _, w in rows if w]
        print(f"\nmedian over effects: ours {statistics.median(statistics.median(r['lat']) for _, r, _ in rows):.0f}, "
              f"floor {statistics.median(statistics.median(r['floor']) for _, r, _ in rows):.0f}"
              + (f", watch {statistics.median(allw):.0f}; slowest watch {max(allw):.0f}" if allw else "")
              + f"; host (beyond floor and one frame) {statistics.median(r['host_only'] for _, r, _ in rows):.0f}")
    print("ours: file replaced -> first new frame finished (60 Hz loop); floor: bare compile + "
          "first draw of the same sources; o-f: median of ours - floor per edit (what the host "
          "adds, the rest of the frame included); host: o-f - frame (what the host adds beyond "
          "one frame of the effect); frame: a frame without a reload; longest: "
          "the longest frame while reloading; watch: file replaced -> PNG replaced; CPU: the same "
          "spans in process CPU time (llvmpipe's threads included), which a busy machine does not "
          "inflate")
    shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
