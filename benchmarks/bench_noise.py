"""Time full-screen 3D fBm of each noise function on a headless context (wall clock per frame).

    python benchmarks/bench_noise.py [--size 1024] [--octaves 6] [--frames 5] [--function FILE ...]

Each row renders OCTAVES octaves of ``float noise3(vec3)`` at SIZE x SIZE, times render +
ctx.finish() (GPU timer queries under-report on llvmpipe) and reports the median of FRAMES
frames after warm-up. ``--function FILE`` adds any GLSL file that defines ``float noise3(vec3)``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GLSL = Path(__file__).resolve().parent / "glsl"
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

BUILTINS = [
    ("simplex (ours)", GLSL / "noise3_simplex.glsl"),
    ("webgl-noise snoise", GLSL / "webgl_noise_snoise3.glsl"),
    ("gradient quintic", GLSL / "noise3_gradient_quintic.glsl"),
    ("gradient cubic", GLSL / "noise3_gradient_cubic.glsl"),
    ("value (Catmull-Rom)", GLSL / "noise3_value.glsl"),
]


class Target:
    """A compiled variant and its own render target."""

    def __init__(self, ctx, prog, size: int) -> None:
        self.ctx, self.prog = ctx, prog
        self.tex = ctx.texture((size, size), 4)
        self.fbo = ctx.framebuffer([self.tex])
        self.vao = ctx.vertex_array(prog, [])
        if "u_res" in prog:
            prog["u_res"].value = (size, size)
        self.ms: list[float] = []

    def frame(self) -> float:
        """Render once; wall-clock ms of render + finish."""
        import moderngl

        self.fbo.use()
        t0 = time.perf_counter()
        self.vao.render(moderngl.TRIANGLES, vertices=3)
        self.ctx.finish()
        return (time.perf_counter() - t0) * 1e3

    def image_std(self) -> float:
        """Std of the red channel of the last frame (0 would mean a broken shader)."""
        import numpy as np

        return float(np.frombuffer(self.fbo.read(components=1), np.uint8).std())

    def release(self) -> None:
        for obj in (self.vao, self.fbo, self.tex, self.prog):
            obj.release()


def build(ctx, frag: Path, noise_file: Path | None, defines: dict, tmp: Path):
    """Compile the full-screen vertex shader with ``frag``, noise3 taken from ``noise_file``."""
    from glsl_harness import preprocess

    dirs = []
    if noise_file is not None:
        (tmp / "noise3_impl.glsl").write_text(f'#include "{noise_file.resolve()}"\n')
        dirs = [tmp]
    vert = preprocess(ROOT / "tests" / "glsl" / "fullscreen.vert")
    try:
        from shaderplay.shaders import preprocess as host_preprocess
        text = host_preprocess(frag, defines, dirs).text
    except ImportError:
        from glsl_harness import _fallback_preprocess
        text = _fallback_preprocess(frag, dirs)
        head, _, rest = text.partition("\n")
        text = head + "\n" + "".join(f"#define {k} {v}\n" for k, v in defines.items()) + rest
    return ctx.program(vertex_shader=vert, fragment_shader=text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--octaves", type=int, default=6)
    ap.add_argument("--frames", type=int, default=7)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--function", action="append", type=Path, default=[], metavar="FILE",
                    help="GLSL file defining float noise3(vec3); repeatable")
    ap.add_argument("--only", action="store_true", help="time only the --function files")
    ap.add_argument("--no-lib-fbm", action="store_true", help="skip the library fbm() rows")
    args = ap.parse_args(argv)

    os.environ.setdefault("MESA_SHADER_CACHE_DIR", tempfile.mkdtemp(prefix="sp-bench-cache-"))
    import moderngl

    ctx = moderngl.create_standalone_context(backend="egl")
    ctx.gc_mode = "auto"
    rows = [] if args.only else [(n, p) for n, p in BUILTINS if p.is_file()]
    rows += [(f.name, f) for f in args.function]
    defines = {"OCTAVES": args.octaves}
    print(f"{ctx.info['GL_RENDERER']} | {args.size}x{args.size}, {args.octaves}-octave 3D fBm, "
          f"median of {args.frames} round-robin frames after {args.warmup} warm-up")
    print(f"{'noise3':<38}{'median ms':>10}{'min ms':>10}{'vs ours':>9}{'img std':>9}")
    ref = None
    with tempfile.TemporaryDirectory() as tmpd:
        tmp = Path(tmpd)
        jobs = [(name, GLSL / "bench_fbm.frag", path, defines) for name, path in rows]
        if not (args.only or args.no_lib_fbm):
            for t, label in ((3, "simplex"), (2, "gradient quintic"), (0, "value")):
                jobs.append((f"fbm.glsl fbm(p, {t}) [{label}]", GLSL / "bench_lib_fbm.frag", None,
                             {**defines, "NOISE_TYPE": t}))
        targets = [(name, Target(ctx, build(ctx, frag, path, defs, tmp), args.size))
                   for name, frag, path, defs in jobs]
    # round-robin, so load changes on the machine hit every variant alike
    for k in range(args.warmup + args.frames):
        for _, t in targets:
            dt = t.frame()
            if k >= args.warmup:
                t.ms.append(dt)
    for name, t in targets:
        med = statistics.median(t.ms)
        ref = med if ref is None else ref
        print(f"{name:<38}{med:>10.1f}{min(t.ms):>10.1f}{med / ref:>8.2f}x{t.image_std():>9.1f}")
        t.release()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
