"""Ambient occlusion: the GPU bake against Embree rays, and SSAO against plain Phong.

    python benchmarks/bench_ao.py bake [--meshes spot stanford-bunny fandisk] [--directions 128]
    python benchmarks/bench_ao.py ssao [--size 1280x720] [--frames 5]
    python benchmarks/bench_ao.py window [--mesh stanford-bunny]
    python benchmarks/bench_ao.py analytic

``bake``: per mesh, the 1,024-ray Embree reference (cached under $XDG_CACHE_HOME/shaderplay/
ao-ref), the GPU bake (``ao-bake``, depth peeling) with its MAE/bias against it, Embree at
16..256 rays with theirs, the Embree ray count of equal error (interpolated) and the time
ratio; rays/s of both (GPU: vertices x directions / seconds).
``ssao``: frame time (render + ctx.finish) of plain Phong and of SSAO methods 1 and 2 (16
samples + blur) on the bunny, ratios in the same run; cost against sample count.
``window``: frame times of the window (headless backend) while the bunny bakes, and total.
Timings are wall clock on whatever renders (llvmpipe here: 2 shared cores).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODELS = ROOT.parent / "shared" / "models"
os.environ.setdefault("MESA_SHADER_CACHE_DIR", tempfile.mkdtemp(prefix="bench-ao-mesa-"))

import numpy as np  # noqa: E402


def mesh_path(name: str) -> str:
    p = MODELS / f"{name}.obj"
    return str(p) if p.is_file() else name


REF_DIR = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "shaderplay" / "ao-ref"


def reference(mesh, name: str, feeler: float, rays: int = 1024) -> tuple[np.ndarray, float]:
    """(A per vertex, seconds) of the Embree reference, cached on disk."""
    from shaderplay.ao_ref import mesh_ao
    from shaderplay.bake import mesh_hash

    path = REF_DIR / f"{Path(name).name}.{mesh_hash(mesh)}.{feeler:g}.{rays}.npz"
    if path.is_file():
        with np.load(path) as z:
            return z["a"], float(z["seconds"])
    t = time.perf_counter()
    a = mesh_ao(mesh, rays, feeler, seed=12345)
    sec = time.perf_counter() - t
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, a=a, seconds=sec)
    return a, sec


def bench_bake(args) -> None:
    from shaderplay.ao_ref import mesh_ao
    from shaderplay.headless import Session

    s = Session()
    print(f"feeler {args.feeler} (mesh units), GPU: {args.directions} directions, "
          f"{args.layers} layers, {args.gpu_method}; reference: Embree 1024 rays/vertex")
    print(f"{'mesh':16} {'verts':>6} | {'ref s':>6} | {'GPU s':>6} {'MAE':>6} {'bias':>7} "
          f"{'Mray/s':>7} | embree rays: MAE (s) ... | {'eq rays':>7} {'eq s':>6} "
          f"{'GPU/emb':>7}")
    for name in args.meshes:
        m = s.mesh(mesh_path(name))
        ref, ref_s = reference(m, name, args.feeler)
        vals = {"feeler": args.feeler, "directions": args.directions, "layers": args.layers,
                "view": "ao", "gpu_method": args.gpu_method}
        rt = s.runtime("ao-bake")
        rt.bakes.states.pop("ao", None)
        os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="bench-ao-cache-")  # no hits
        t = time.perf_counter()
        s.render_array("ao-bake", vals, mesh=mesh_path(name), size=(64, 64))
        gpu_s = time.perf_counter() - t
        gpu = rt.bakes.states["ao"].result
        mae, bias = float(np.abs(gpu - ref).mean()), float((gpu - ref).mean())
        rows = []
        for rays in (8, 16, 32, 64, 128, 256):
            t = time.perf_counter()
            a = mesh_ao(m, rays, args.feeler, seed=7)
            rows.append((rays, float(np.abs(a - ref).mean()), time.perf_counter() - t))
        eq = _equal_error(rows, mae)
        cells = " ".join(f"{r}:{e:.3f}({t:.1f})" for r, e, t in rows)
        eq_txt = (f"{eq[0]:7.0f} {eq[1]:6.2f} {gpu_s / eq[1]:7.2f}" if eq else
                  f"{'<8':>7} {'-':>6} {'-':>7}")
        print(f"{name:16} {m.vertex_count:6d} | {ref_s:6.1f} | {gpu_s:6.1f} {mae:6.3f} "
              f"{bias:+7.3f} {m.vertex_count * args.directions / gpu_s / 1e6:7.3f} | {cells} | "
              f"{eq_txt}")
        emb_rate = m.vertex_count * rows[-1][0] / rows[-1][2] / 1e6
        print(f"{'':16} embree at 256 rays: {emb_rate:.2f} Mrays/s")


def _equal_error(rows, target):
    """(rays, seconds) where Embree's MAE falls to ``target`` (log-log interpolation)."""
    for (r0, e0, t0), (r1, e1, t1) in zip(rows, rows[1:], strict=False):
        if e0 >= target >= e1 and e0 > e1:
            f = (math.log(e0) - math.log(target)) / (math.log(e0) - math.log(e1))
            return r0 * (r1 / r0) ** f, t0 + (t1 - t0) * f
    if rows and rows[0][1] <= target:
        return None
    return rows[-1][0], rows[-1][2]


def _frame_ms(s, effect, vals, mesh, size, frames) -> float:
    from shaderplay.scene import Camera, Scene

    ctx = s.renderer.ctx
    scene = Scene(camera=Camera(yaw=30.0, pitch=15.0, distance=3.0))
    for _ in range(2):
        s.render_array(effect, vals, mesh=mesh, scene=scene, size=size)
    ts = []
    for _ in range(frames):
        ctx.finish()
        t = time.perf_counter()
        rt = s.runtime(effect)
        v = rt.schema.defaults()
        v.update(vals)
        s.renderer.render(rt, v, s.mesh(mesh), scene, size, 0.0, s._dest(size))
        ctx.finish()
        ts.append((time.perf_counter() - t) * 1e3)
    return statistics.median(ts)


def bench_ssao(args) -> None:
    from shaderplay.headless import Session

    s = Session()
    w, h = (int(x) for x in args.size.split("x"))
    mesh = mesh_path("stanford-bunny")
    base = _frame_ms(s, "ssao", {"view": "phong"}, mesh, (w, h), args.frames)
    print(f"bunny {w}x{h}, median of {args.frames} frames (render + finish)")
    print(f"{'case':34} {'ms':>8} {'x Phong':>8}")
    print(f"{'plain Phong (ssao view=phong)':34} {base:8.1f} {1.0:8.2f}")
    for method in ("1", "2"):
        ms = _frame_ms(s, "ssao", {"method": method, "samples": 16, "blur": 2}, mesh, (w, h),
                       args.frames)
        print(f"{f'SSAO method {method}, 16 samples + blur':34} {ms:8.1f} {ms / base:8.2f}")
    print("\ncost against sample count (no blur)")
    print(f"{'samples':>8} {'method 1 ms':>12} {'method 2 ms':>12}")
    for n in (4, 8, 16, 32, 64):
        m1 = _frame_ms(s, "ssao", {"method": "1", "samples": n, "blur": 0}, mesh, (w, h),
                       args.frames)
        m2 = _frame_ms(s, "ssao", {"method": "2", "samples": n, "blur": 0}, mesh, (w, h),
                       args.frames)
        print(f"{n:8d} {m1:12.1f} {m2:12.1f}")


def bench_window(args) -> None:
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="bench-ao-cache-")
    wnd = Window(size=(1000, 640), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect="ao-bake", mesh=mesh_path(args.mesh), watch=False, fixed_dt=1 / 60,
        backend="headless", values={"directions": args.directions}))
    ts = []
    t_all = time.perf_counter()
    t_prev = t_all
    for i in range(100000):
        wnd.use()
        app.on_render(i / 60, 1 / 60)
        wnd.ctx.finish()
        now = time.perf_counter()
        ts.append((now - t_prev) * 1e3)
        t_prev = now
        st = app.live.runtime.bakes.states.get("ao")
        if st is not None and st.status == "done":
            break
    total = time.perf_counter() - t_all
    idle = []
    for i in range(20):
        wnd.use()
        t = time.perf_counter()
        app.on_render(i / 60, 1 / 60)
        wnd.ctx.finish()
        idle.append((time.perf_counter() - t) * 1e3)
    print(f"window bake of {args.mesh} ({args.directions} directions): {len(ts)} frames, "
          f"{total:.1f} s; frame ms while baking: median {statistics.median(ts):.0f}, "
          f"p95 {np.percentile(ts, 95):.0f}, max {max(ts):.0f}; after: median "
          f"{statistics.median(idle):.0f}")
    app.shutdown()
    wnd.destroy()


def bench_analytic(args) -> None:
    """A at the analytic scenes' probes: exact, Embree (4,096 rays), GPU bake, SSAO 1 and 2."""
    from shaderplay.ao_ref import ambient_occlusion
    from shaderplay.headless import Session
    from shaderplay.meshes import ao_probe
    from shaderplay.scene import Camera, Scene

    s = Session()
    print(f"{'scene':13} {'exact':>6} {'embree':>7} {'GPU bake':>9} {'SSAO 1':>7} {'SSAO 2':>7}")
    for name in ("plane", "sphere-floor", "wall-foot", "box-corner"):
        m, i, exact, feeler = ao_probe(name)
        s.meshes[name] = m
        ref = ambient_occlusion(m.positions[i:i + 1], m.normals[i:i + 1], m.positions, m.faces,
                                rays=4096, feeler=feeler)[0]
        s.render_array("ao-bake", {"view": "ao", "feeler": feeler, "directions": 512},
                       mesh=name, size=(32, 32))
        gpu = s.runtime("ao-bake").bakes.states["ao"].result[i]
        p = m.positions[i].astype(np.float64)
        cam = Camera(yaw=60.0, pitch=40.0, distance=2.0, target=tuple(p))
        out = []
        for method in ("1", "2"):
            size = (128, 128)
            s.render_array("ssao", {"view": "ao", "method": method, "radius": min(feeler, 0.5),
                                    "samples": 32}, mesh=name, scene=Scene(camera=cam),
                           size=size)
            tgt = s.runtime("ssao").targets["ao"]
            a = np.frombuffer(tgt.color.read(), np.float32).reshape(size[1], size[0])
            q = cam.projection(1.0) @ cam.view() @ np.append(p + [0.01, 0.0, 0.01], 1.0)
            x = int((q[0] / q[3] * 0.5 + 0.5) * size[0])
            y = int((q[1] / q[3] * 0.5 + 0.5) * size[1])
            out.append(float(a[y, x]))
        print(f"{name:13} {exact:6.3f} {ref:7.3f} {gpu:9.3f} {out[0]:7.3f} {out[1]:7.3f}")
    print("(SSAO with R = min(feeler, 0.5): it sees only what the camera sees within R)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("bake")
    b.add_argument("--meshes", nargs="+", default=["spot", "stanford-bunny", "fandisk"])
    b.add_argument("--feeler", type=float, default=0.5)
    b.add_argument("--directions", type=int, default=256)
    b.add_argument("--layers", type=int, default=4)
    b.add_argument("--gpu-method", default="kbuffer", choices=("kbuffer", "peel"))
    q = sub.add_parser("ssao")
    q.add_argument("--size", default="1280x720")
    q.add_argument("--frames", type=int, default=5)
    w = sub.add_parser("window")
    w.add_argument("--mesh", default="stanford-bunny")
    w.add_argument("--directions", type=int, default=128)
    sub.add_parser("analytic")
    args = ap.parse_args()
    {"bake": bench_bake, "ssao": bench_ssao, "window": bench_window,
     "analytic": bench_analytic}[args.cmd](args)


if __name__ == "__main__":
    main()
