"""llvmpipe's compile cost per noise-library function and per shipped program (CPU ms).

    python benchmarks/bench_shader_jit.py [--repeat 3]

Link (``ctx.program``: GLSL front end + NIR) and the first draw (llvmpipe JIT-compiles the
fragment shader variant) are timed with the process's CPU clock, so other work on the machine
does not inflate them; every compile is cold (private Mesa cache, a unique define per compile).

* library rows: ``benchmarks/glsl/jit_probe.frag`` calls one function (PROBE) with uniform
  arguments into a 64x64 half-float target; ``none`` is the cost of any program including the
  library (parsing it), so each row's extra over ``none`` is the function's own cost.
* effect rows: each shipped effect's default frame (the programs it draws, built lazily) at
  256x256, split into link and first frame; then the second frame (steady state) for scale.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-mesa-")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
PROBE = Path(__file__).resolve().parent / "glsl" / "jit_probe.frag"

PROBES = ["none", "value_noise(vec2)", "value_noise(vec3)", "value_noise(vec4)",
          "gradient_noise(vec2)", "gradient_noise(vec3)", "gradient_noise(vec4)",
          "simplex_noise(vec2)", "simplex_noise(vec3)", "simplex_noise(vec4)",
          "noise_by_type(vec3, uniform)", "fbm(vec3, uniform type, uniform octaves)",
          "fbm(vec3, 2, 4) (constants)", "turbulence(vec3, uniform, uniform)",
          "fbm(vec4, uniform, uniform)"]
_NONCE = iter(range(10**9))


def probe(ctx, index: int) -> tuple[float, float]:
    from shaderplay.shaders import GLSL_DIR, preprocess

    vs = preprocess(GLSL_DIR / "fullscreen.vert").text
    fs = preprocess(PROBE, {"PROBE": index, "SP_NONCE": next(_NONCE)}).text
    fs = fs.replace("void main()", f"const int sp_nonce = {next(_NONCE)};\nvoid main()", 1)
    tex = ctx.texture((64, 64), 4, dtype="f2")
    fbo = ctx.framebuffer([tex])
    c0 = time.process_time()
    prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
    c1 = time.process_time()
    for u, v in (("u_type", 2), ("u_octaves", 6), ("u_res", (64.0, 64.0))):
        if u in prog:
            prog[u].value = v
    vao = ctx.vertex_array(prog, [])
    fbo.use()
    ctx.viewport = (0, 0, 64, 64)
    vao.render(vertices=3)
    ctx.finish()
    c2 = time.process_time()
    for o in (vao, prog, fbo, tex):
        o.release()
    return (c1 - c0) * 1e3, (c2 - c1) * 1e3


def effect_row(name: str) -> tuple[str, float, float, float, int]:
    from shaderplay.headless import Session

    s = Session()
    rt = s.runtime(name)
    t = time.process_time
    # link what the default frame draws: one render with timing hooks around the compiles
    linked = [0.0]
    compile_ = rt._compile

    def timed(names):
        c = t()
        try:
            return compile_(names)
        finally:
            linked[0] += (t() - c) * 1e3

    rt._compile = timed
    c0 = t()
    s.render_array(name, size=(256, 256))
    first = (t() - c0) * 1e3
    c1 = t()
    s.render_array(name, size=(256, 256))
    second = (t() - c1) * 1e3
    chars = sum(len(src.text) for b in rt.builds.values() for src in b.sources.values())
    return ", ".join(sorted(rt.drawn)), linked[0], first - linked[0], second, chars


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-effects", action="store_true")
    ap.add_argument("--no-library", action="store_true")
    ap.add_argument("--effects", default="", help="comma-separated (default: every built-in)")
    a = ap.parse_args()
    from shaderplay.headless import get_context
    from shaderplay.registry import discover

    ctx = get_context()
    print(f"renderer: {ctx.info['GL_RENDERER']}; CPU ms (process clock), medians of "
          f"{a.repeat} cold compiles\n")
    probe(ctx, 0)  # the process's first compile pays one-time costs
    print(f"{'library function (jit_probe.frag)':<42} {'link':>7} {'1st draw':>9} {'total':>7}")
    for i, label in enumerate([] if a.no_library else PROBES):
        runs = [probe(ctx, i) for _ in range(a.repeat)]
        link = statistics.median(r[0] for r in runs)
        draw = statistics.median(r[1] for r in runs)
        print(f"{label:<42} {link:7.1f} {draw:9.1f} {link + draw:7.1f}", flush=True)
    if a.no_effects:
        return 0
    reg = discover(entry_points=False)
    print(f"\n{'effect (default frame, 256x256)':<28} {'programs drawn':<18} {'link':>7} "
          f"{'1st frame':>9} {'2nd':>6} {'GLSL chars':>10}")
    for name in reg.names():
        if reg.entry(name).origin != "built-in" or (a.effects and name not in a.effects.split(",")):
            continue
        drawn, link, first, second, chars = effect_row(name)
        print(f"{name:<28} {drawn[:18]:<18} {link:7.0f} {first:9.0f} {second:6.0f} {chars:10d}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
