"""Typing into a text field while a slow animated effect plays: how long keys typed faster than
the frames take to arrive (imgui takes about one input a frame).

    python benchmarks/bench_typing.py [--effect fur] [--keys 10] [--runs 3] [--baseline DIR]

The real app on moderngl-window's headless EGL window at 1280x800 (the default layout of a first
start, and every panel open: a row each; the effect's default mesh, its clock playing), the Mesh
panel's path field clicked, then ``--keys``
characters queued at once through the window's own key handlers; measured: the wall time and
the frames until the field holds them all, beside the effect's own frame time. ``--baseline``
runs another checkout (the tree before a change) the same way, interleaved.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from trees import tree_env

HERE = Path(__file__).resolve().parent


def worker(effect: str, n_keys: int, layout: str) -> dict[str, float]:
    sys.path.insert(0, str(HERE.parent))  # tests.gui_input: the window's own event handlers
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    from tests.gui_input import center, click, frames, mods

    wnd = Window(size=(1280, 800), backend="egl", gl_version=(4, 1))
    app = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effect=effect, watch=False, backend="headless"))
    app.t = 0.0
    p = app.panels
    if layout == "all":  # every panel and section open (bench_app.py's "all")
        p.show_left = p.show_right = p.show_hud = p.show_help = True
        p.force_open = True
    frames(app, 3)
    p.force_open = None  # opened once, they stay open
    app.state.clock.playing = True
    frames(app, 2)
    t = time.perf_counter()
    frames(app, 2)
    frame_s = (time.perf_counter() - t) / 2
    click(app, *center(app.panels.rects["mesh.path"]))
    keys = app.gui.events.keys
    text = "abcdefghijklmnopqrstuvwxyz" * (n_keys // 26 + 1)
    text = text[:n_keys]
    t0 = time.perf_counter()
    for ch in text:
        key = getattr(keys, ch.upper())
        app.on_key_event(key, keys.ACTION_PRESS, mods())
        app.on_unicode_char_entered(ch)
        app.on_key_event(key, keys.ACTION_RELEASE, mods())
    n = 0
    while app.panels.mesh_path != text and n < 20 * n_keys:
        frames(app)
        n += 1
    done = time.perf_counter() - t0
    app.shutdown()
    wnd.destroy()
    return {"frame_ms": frame_s * 1e3, "keys_s": done, "frames": n}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--effect", default="fur")
    ap.add_argument("--keys", type=int, default=10)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--baseline", type=Path, metavar="DIR")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--layout", default="default", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(worker(args.effect, args.keys, args.layout)))
        return
    trees = {"this tree": HERE.parent}
    if args.baseline:
        trees["baseline"] = args.baseline
    layouts = {"default": "default layout", "all": "every panel open"}
    res: dict[tuple[str, str], list[dict[str, float]]] = {
        (t, lay): [] for lay in layouts for t in trees}
    for _ in range(args.runs):
        for lay in layouts:
            for name, root in trees.items():
                with tempfile.TemporaryDirectory() as config:
                    out = subprocess.run(
                        [sys.executable, __file__, "--worker", "--effect", args.effect,
                         "--keys", str(args.keys), "--layout", lay], capture_output=True,
                        text=True, check=True, cwd=root,
                        env={**os.environ, "XDG_CONFIG_HOME": config, **tree_env(root)})
                res[(name, lay)].append(json.loads(out.stdout.strip().splitlines()[-1]))
    print(f"{args.keys} keys queued at once into the mesh path field, {args.effect} playing, "
          f"1280x800, median of {args.runs}")
    print("| layout | tree | effect frame ms | keys in after s | frames |")
    print("|---|---|---|---|---|")
    for (name, lay), rs in res.items():
        med = {k: statistics.median(r[k] for r in rs) for k in rs[0]}
        print(f"| {layouts[lay]} | {name} | {med['frame_ms']:.0f} | {med['keys_s']:.2f} | "
              f"{med['frames']:.0f} |")


if __name__ == "__main__":
    main()
