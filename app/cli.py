"""`shaderplay` subcommands. Imports stay lazy: `render` never loads the GUI stack, and trimesh
is imported only when a mesh file is read."""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time as _time
from pathlib import Path

from shaderplay.errors import UserError
from shaderplay.options import DEFAULT_EFFECT, output_path, parse_size, resolve_values  # noqa: F401


def _add_scene_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--param", "-p", action="append", default=[], metavar="ID=VALUE",
                   help="set a parameter, e.g. brick_size=0.3,0.15 or brick_color=#ff4d33")
    p.add_argument("--preset", help="a preset name of the effect, or a path to a preset .json")
    p.add_argument("--mesh", help="built-in mesh (sphere, torus, cube, plane) or a mesh file")
    p.add_argument("--effects-dir", action="append", default=[], type=Path, metavar="DIR",
                   help="extra folder of effect plugins (repeatable)")


def _add_render_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--size", default="512x512", help="image size WxH (default 512x512)")
    p.add_argument("--camera", help="orbit camera YAW,PITCH,DIST in degrees/units (default 30,20,3.2)")
    p.add_argument("--time", type=float, default=0.0, help="time uniform in seconds (default 0)")
    p.add_argument("--out", "-o", type=Path, help="output PNG (default EFFECT.png)")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="shaderplay", description=(
        "An interactive shader playground. With no command, opens the window on the default "
        "effect."))
    ap.add_argument("--verbose", "-v", action="store_true", help="log warnings and details")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("list", help="list the effects")
    p.add_argument("--json", action="store_true", help="effects with their full parameter schemas")
    p.add_argument("--effects-dir", action="append", default=[], type=Path, metavar="DIR")

    sub.add_parser("info", help="versions, GL renderer, and which window/headless paths work")

    p = sub.add_parser("render", help="render an effect headless to a PNG")
    p.add_argument("effect")
    _add_scene_args(p)
    _add_render_args(p)

    p = sub.add_parser("run", help="open the interactive window")
    p.add_argument("effect", nargs="?", default=None)
    _add_scene_args(p)
    p.add_argument("--window", default=None,
                   help="moderngl-window backend: glfw (default), pyglet, headless, ...")
    p.add_argument("--size", default="1280x800", help="window size WxH")
    p.add_argument("--frames", type=int, default=0, help="render N frames, then exit")
    p.add_argument("--screenshot", type=Path, help="with --frames: save the window to this PNG")

    p = sub.add_parser("watch", help="re-render a PNG every time the effect's files change")
    p.add_argument("effect")
    _add_scene_args(p)
    _add_render_args(p)
    p.add_argument("--poll", action="store_true", help="poll files instead of OS events")
    p.add_argument("--max-reloads", type=int, default=0, help=argparse.SUPPRESS)

    _add_sweep_parsers(sub)
    return ap


def _add_sweep_parsers(sub) -> None:
    """``sweep`` and ``gallery`` (their logic lives in sweep.py and gallery.py)."""
    from shaderplay.sweep import add_arguments

    p = sub.add_parser("sweep", help="render a grid over one or two parameters as a contact "
                                     "sheet (--param NAME=FROM:TO:N, NAME=* for choices)")
    p.add_argument("effect")
    _add_scene_args(p)
    _add_render_args(p)
    add_arguments(p)

    from shaderplay.gallery import add_arguments as add_gallery_arguments

    p = sub.add_parser("gallery", help="every effect x preset as PNGs, a contact sheet per "
                                       "effect and an index.html")
    add_gallery_arguments(p)


def cmd_list(args) -> int:
    from shaderplay.params import Schema
    from shaderplay.registry import discover

    reg = discover(args.effects_dir)
    loaded = reg.load_all()
    if args.json:
        out = []
        for name, cls in loaded.items():
            e = reg.entry(name)
            if isinstance(cls, str):
                out.append({"name": name, "folder": str(e.folder), "origin": e.origin,
                            "error": cls})
                continue
            out.append({"name": name, "title": cls.title, "description": cls.description,
                        "folder": str(e.folder), "origin": e.origin,
                        "params": Schema(cls.params).to_json()})
        print(json.dumps({"effects": out, "problems": reg.problems}, indent=2))
        return 0
    width = max((len(n) for n in loaded), default=10)
    for name, cls in loaded.items():
        desc = cls.description if not isinstance(cls, str) else "BROKEN: " + cls.splitlines()[0]
        print(f"{name:<{width}}  {desc}")
    for prob in reg.problems:
        print(f"warning: {prob}", file=sys.stderr)
    for note in reg.notes:
        print(f"note: {note}", file=sys.stderr)
    return 0


def cmd_render(args) -> int:
    from shaderplay.headless import RenderRequest, Session, save_png
    from shaderplay.registry import discover
    from shaderplay.scene import Camera, Scene

    size = parse_size(args.size)
    scene = Scene(camera=Camera.parse(args.camera)) if args.camera else None
    reg = discover(args.effects_dir, want=args.effect)
    for prob in reg.problems:
        print(f"warning: {prob}", file=sys.stderr)
    for note in reg.notes:
        print(f"note: {note}", file=sys.stderr)
    values = resolve_values(reg, args.effect, args.param, args.preset)
    out = output_path(args.out, args.effect)
    session = Session(reg)
    img = session.render_image(RenderRequest(args.effect, values, args.mesh, scene, size,
                                             args.time))
    schema = session.runtime(args.effect).schema
    meta = {"shaderplay:effect": args.effect, "shaderplay:preset": args.preset or "",
            "shaderplay:mesh": args.mesh or session.runtime(args.effect).effect.default_mesh,
            "shaderplay:time": repr(args.time),
            "shaderplay:params": json.dumps({p.id: p.format(values[p.id]) for p in schema})}
    save_png(img, out, meta)
    print(f"wrote {out} ({size[0]}x{size[1]})")
    return 0


def cmd_info(args) -> int:
    from shaderplay.info import print_info
    return print_info()


def cmd_run(args) -> int:
    from shaderplay.window import run_app
    return run_app(args)


def cmd_watch(args) -> int:
    from shaderplay.watch import run_watch
    return run_watch(args)


def cmd_sweep(args) -> int:
    from shaderplay.sweep import run_sweep
    return run_sweep(args)


def cmd_gallery(args) -> int:
    from shaderplay.gallery import run_gallery
    return run_gallery(args)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s: %(message)s")
    if args.command is None:
        args = build_parser().parse_args(["run", *(argv or sys.argv[1:])])
    handler = {"list": cmd_list, "render": cmd_render, "info": cmd_info, "run": cmd_run,
               "watch": cmd_watch, "sweep": cmd_sweep,
               "gallery": cmd_gallery}[args.command]
    t0 = _time.perf_counter()
    try:
        return handler(args)
    except UserError as e:
        print(f"shaderplay {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    finally:
        logging.getLogger("shaderplay").debug("%s took %.3f s", args.command,
                                              _time.perf_counter() - t0)


if __name__ == "__main__":
    sys.exit(main())
