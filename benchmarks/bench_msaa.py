"""What 4x MSAA of the output target costs on this GL renderer: ms per frame of effects with
and without it, interleaved in the same run (ratio = median of the pairs), at 1280x720.

Run from the repo root: ``python benchmarks/bench_msaa.py [--frames N] [--size WxH]``. A frame is
the effect's passes + resolve + present into an 8-bit framebuffer + ``ctx.finish()``, wall
clock (GPU timer queries under-report on llvmpipe). The two renderers share one context, the
effects' programs and the meshes; only their output targets differ.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

# a private shader cache: compile state from earlier runs must not leak into the numbers
os.environ["MESA_SHADER_CACHE_DIR"] = tempfile.mkdtemp(prefix="shaderplay-bench-cache-")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

MODELS = ROOT.parent / "shared" / "models"

#: (label, effect, mesh or None for the effect's default, parameter values)
CASES = [
    ("brick (sphere)", "brick", None, {}),
    ("brick noisy (sphere)", "brick", None, {"noisy": True}),
    ("gloss (sphere)", "gloss", None, {}),
    ("marble (sphere)", "marble", None, {}),
    ("noise (full screen)", "noise", None, {}),
    ("silhouette (torus)", "silhouette", None, {}),
    ("silhouette (bunny)", "silhouette", "stanford-bunny.obj", {}),
    ("hedgehog (sphere)", "hedgehog", None, {}),
    ("hedgehog (bunny)", "hedgehog", "stanford-bunny.obj", {}),
    ("shrink (plane)", "shrink", None, {}),
    # many small triangles: llvmpipe's multisampled triangle setup is their frame's cost
    ("fur (sphere, 16 shells)", "fur", None, {}),
    ("displacement (default)", "displacement", None, {}),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--samples", type=int, default=4)
    args = ap.parse_args()
    from shaderplay.headless import Session
    from shaderplay.meshes import get_mesh
    from shaderplay.options import parse_size
    from shaderplay.renderer import Renderer
    from shaderplay.scene import Camera, Scene

    size = parse_size(args.size)
    session = Session()
    ctx = session.renderer.ctx
    aa = session.renderer
    aa.msaa = args.samples
    plain = Renderer(ctx, msaa=0)
    plain.registry = session.registry
    dest = session._dest(size)
    print(f"{ctx.info['GL_RENDERER']}, {size[0]}x{size[1]}, {aa.samples()}x MSAA vs none, "
          f"median of {args.frames} interleaved frames")
    header = f"{'effect (mesh)':<24} {'no AA ms':>9} {'MSAA ms':>9} {'ratio':>7} {'+ms':>7}"
    print(header)
    print("-" * len(header))
    for label, name, mesh_file, values in CASES:
        if mesh_file is not None and not (MODELS / mesh_file).is_file():
            print(f"{label:<24} (skipped: {MODELS / mesh_file} absent)")
            continue
        rt = session.runtime(name)
        vals = {**rt.schema.defaults(), **values}
        mesh = get_mesh(str(MODELS / mesh_file) if mesh_file else rt.effect.default_mesh)
        scene = Scene(camera=Camera.of(rt.effect, mesh))

        def frame(r: Renderer, rt=rt, vals=vals, mesh=mesh, scene=scene) -> float:
            t0 = time.perf_counter()
            r.render(rt, vals, mesh, scene, size, 0.0, dest)
            ctx.finish()
            return time.perf_counter() - t0

        for _ in range(3):
            frame(plain)
            frame(aa)
        off, on = [], []
        for _ in range(args.frames):
            off.append(frame(plain))
            on.append(frame(aa))
        ratio = statistics.median(b / a for a, b in zip(off, on, strict=True))
        m_off, m_on = statistics.median(off) * 1e3, statistics.median(on) * 1e3
        print(f"{label:<24} {m_off:9.2f} {m_on:9.2f} {ratio:7.2f} {m_on - m_off:7.2f}")
    print("+ms: the median MSAA frame minus the median plain one (resolve included).")


if __name__ == "__main__":
    main()
