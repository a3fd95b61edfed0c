"""`shaderplay` subcommands. Imports stay lazy: `render` never loads the GUI stack, and trimesh
is imported only when a mesh file is read."""

from __future__ import annotations

import argparse
import errno
import json
import os
import sys
from pathlib import Path

from shaderplay import logs
from shaderplay.errors import UserError
from shaderplay.options import (  # noqa: F401
    DEFAULT_EFFECT,
    output_path,
    parse_msaa,
    parse_size,
    parse_time,
    resolve_values,
)


def _preset_arg(text: str) -> str:
    if not text.strip():
        raise argparse.ArgumentTypeError("is empty: give a preset name of the effect or a path "
                                         "to a preset .json")
    return text


def _add_scene_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--param", "-p", action="append", default=[], metavar="ID=VALUE",
                   help="set a parameter, e.g. brick_size=0.3,0.15 or brick_color=#ff4d33")
    p.add_argument("--preset", type=_preset_arg,
                   help="a preset name of the effect, or a path to a preset .json")
    p.add_argument("--mesh", help="built-in mesh (sphere, torus, cube, plane, spot) or a mesh file")
    p.add_argument("--effects-dir", action="append", default=[], type=Path, metavar="DIR",
                   help="extra folder of effect plugins (repeatable)")
    p.add_argument("--msaa", default="4", metavar="N",
                   help="multisampling of the render: N samples per pixel (0 or 1: off; "
                        "default 4)")


def _add_render_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--size", default="512x512", help="image size WxH (default 512x512)")
    p.add_argument("--camera", help="orbit camera YAW,PITCH,DIST in degrees/units (default: the "
                   "effect's, usually 30,20,3.2, backed off until the whole mesh is in view)")
    p.add_argument("--time", type=parse_time, default=0.0,
                   help="time uniform in seconds (default 0)")
    p.add_argument("--out", "-o", type=Path, help="output PNG (default EFFECT.png)")


class _Parser(argparse.ArgumentParser):
    """argparse, except that help and usage that cannot be written are an error: argparse
    itself swallows the OSError (``shaderplay --help > /dev/full`` exited 0 with nothing out)."""

    def _print_message(self, message: str, file=None) -> None:
        if message:
            (file or sys.stderr).write(message)


def build_parser(command: str = "") -> argparse.ArgumentParser:
    """The whole command line; ``command``: the one being run, when known, so only its own
    argument table is built (the others as their names and help: a ``render`` builds a quarter
    of the arguments, ~5 ms of argparse, and does not import sweep and gallery)."""
    ap = _Parser(prog="shaderplay", description=(
        "An interactive shader playground. With no command, opens the window on the default "
        "effect."))
    ap.add_argument("--verbose", "-v", action="store_true", help="log warnings and details")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    for name, (help_text, add) in _SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text)
        if not command or command == name:
            add(p)
    return ap


def _add_list(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="effects with their full parameter schemas")
    p.add_argument("--effects-dir", action="append", default=[], type=Path, metavar="DIR")


def _add_info(p: argparse.ArgumentParser) -> None:
    pass


def _add_render(p: argparse.ArgumentParser) -> None:
    p.add_argument("effect", nargs="?", default=None,
                   help="the effect (optional with --from)")
    _add_scene_args(p)
    _add_render_args(p)
    p.add_argument("--from", dest="from_png", type=Path, metavar="PNG",
                   help="render again what a shaderplay PNG shows (effect, values, mesh, camera, "
                        "light, time, size and MSAA from its metadata); options given override")
    # unset (None) unless given, so --from can tell what to take from the PNG
    p.set_defaults(size=None, time=None, msaa=None)


def _add_run(p: argparse.ArgumentParser) -> None:
    p.add_argument("effect", nargs="?", default=None)
    _add_scene_args(p)
    p.add_argument("--window", default=None,
                   help="moderngl-window backend: glfw (default), pyglet, headless, ...")
    p.add_argument("--size", default=None,
                   help="window size WxH (default: as the window was left, else 1280x800)")
    p.add_argument("--frames", type=int, default=0, help="render N frames, then exit")
    p.add_argument("--screenshot", type=Path, help="with --frames: save the window to this PNG")
    p.add_argument("--render-scale", default="1", metavar="S",
                   help="draw the effect at a share of the viewport's pixels per axis: 1 "
                        "(default), 1/2, 1/3, 1/4, or auto (coarser and without MSAA while "
                        "frames take over 40 ms, finer again when they are fast, sharp when the "
                        "image is still)")
    p.add_argument("--sync-reload", action="store_true",
                   help="compile a saved shader on the window's thread (it freezes meanwhile) "
                        "instead of in a helper process first")


def _add_watch(p: argparse.ArgumentParser) -> None:
    p.add_argument("effect")
    _add_scene_args(p)
    _add_render_args(p)
    p.add_argument("--poll", action="store_true", help="poll files instead of OS events")
    p.add_argument("--max-reloads", type=int, default=0, help=argparse.SUPPRESS)


_SWEEP_HELP = ("render a grid over one or two parameters as a contact sheet (--param "
               "NAME=FROM:TO:N, NAME=* for choices)")
_GALLERY_HELP = "every effect x preset as PNGs, a contact sheet per effect and an index.html"


def _add_sweep(p: argparse.ArgumentParser) -> None:
    from shaderplay.sweep import add_arguments  # its logic lives in sweep.py

    p.add_argument("effect")
    _add_scene_args(p)
    _add_render_args(p)
    add_arguments(p)


def _add_gallery(p: argparse.ArgumentParser) -> None:
    from shaderplay.gallery import add_arguments

    add_arguments(p)


#: each command's help and the function that adds its arguments, in the order help lists them
_SUBCOMMANDS = {
    "list": ("list the effects", _add_list),
    "info": ("versions, GL renderer, and which window/headless paths work", _add_info),
    "render": ("render an effect headless to a PNG", _add_render),
    "run": ("open the interactive window", _add_run),
    "watch": ("re-render a PNG every time the effect's files change", _add_watch),
    "sweep": (_SWEEP_HELP, _add_sweep),
    "gallery": (_GALLERY_HELP, _add_gallery),
}


def _declarations(cls) -> dict:
    """What ``list --json`` reports of an effect besides its parameters: the programs' stages,
    the render targets (cube maps, layers, formats) and the cached bakes."""
    return {
        "programs": {n: p.stages() for n, p in cls.programs.items()},
        "targets": [{"name": t.name, "components": t.components, "dtype": t.dtype,
                     "count": t.count, "depth": t.depth, "layers": t.layers,
                     "cube": getattr(t, "cube", False),
                     "size": list(t.size) if t.size else None, "scale": t.scale}
                    for t in cls.targets],
        "bakes": [{"name": b.name, "params": list(b.params), "attribute": b.attribute,
                   "version": b.version} for b in getattr(cls, "bakes", [])],
        "animated": bool(cls.animated), "default_mesh": cls.default_mesh,
    }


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
                        "params": Schema(cls.params).to_json(), **_declarations(cls)})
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
    from shaderplay.pngmeta import read_text, render_metadata, request_from_png
    from shaderplay.registry import discover
    from shaderplay.scene import Camera, Scene

    source = read_text(args.from_png) if args.from_png else None
    effect = args.effect or (source or {}).get("effect")
    if effect is None:
        raise UserError("name an effect (shaderplay list shows them) or give --from PNG.")
    if source is not None and effect != source["effect"]:
        raise UserError(f"--from {args.from_png} shows effect '{source['effect']}', not "
                        f"'{effect}': leave the effect out.")
    if source is not None and args.preset:
        raise UserError("--from takes every value from the PNG: use --param to change some, "
                        "not --preset.")
    reg = discover(args.effects_dir, want=effect)
    for prob in reg.problems:
        print(f"warning: {prob}", file=sys.stderr)
    for note in reg.notes:
        print(f"note: {note}", file=sys.stderr)
    entry = reg.entries.get(effect)
    if entry is None or entry.origin != "built-in":
        logs.get()  # a plugin may log through logging itself: configured before it runs
    if source is not None:
        base, _ = request_from_png(args.from_png, reg, source)
        values = dict(base.values)
        from shaderplay.params import Schema
        values.update(Schema(reg.load(effect).params).parse_assignments(args.param))
    else:
        base = RenderRequest(effect, size=(512, 512), msaa=4)
        values = resolve_values(reg, effect, args.param, args.preset)
    size = parse_size(args.size) if args.size else base.size
    msaa = parse_msaa(args.msaa) if args.msaa is not None else \
        (base.msaa if base.msaa is not None else 4)
    from shaderplay.headless import usable_msaa

    msaa = usable_msaa(msaa)  # what the PNG records is what it shows
    time_s = float(args.time) if args.time is not None else base.time
    mesh = args.mesh or base.mesh
    scene = base.scene
    if args.camera:
        cam = Camera.parse(args.camera)
        if scene is None:
            scene = Scene(camera=cam)
        else:  # the PNG's light, background, target and field of view stay
            scene.camera.yaw, scene.camera.pitch, scene.camera.distance = \
                cam.yaw, cam.pitch, cam.distance
    default_out = args.from_png.with_name(args.from_png.stem + "-again.png") \
        if args.from_png else None
    out = output_path(args.out or default_out, effect)
    session = Session(reg)
    rt = session.runtime(effect)
    mesh = session.mesh_for(rt.effect, mesh)
    scene = scene or Scene(camera=Camera.of(rt.effect, session.mesh(mesh)))
    img = session.render_request(RenderRequest(effect, values, mesh, scene, size, time_s, msaa),
                                 pixels=True)
    meta = render_metadata(effect, args.preset if source is None else source.get("preset"),
                           mesh, time_s, rt.schema, values, size, scene, msaa)
    save_png(img, out, meta)
    print(f"wrote {out} ({size[0]}x{size[1]})")
    if args.mesh and not session.mesh_used and getattr(rt.effect, "draws_mesh", True):
        print(f"note: {effect} draws no mesh with these values (a full-screen view): --mesh "
              f"{args.mesh} made no difference.", file=sys.stderr)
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


EXIT_OK, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 2, 130


def main(argv: list[str] | None = None) -> int:
    """Run a command; every failure the user can cause ends in one message and exit 2.

    The one guard for the whole program: a :class:`UserError` is the located message; an
    ``OSError`` (a name the OS refuses, a full disk, stdout closed or full) is named with its
    file. What is left buffered for stdout is flushed here, inside the guard, so a full or
    closed stdout is reported too instead of a traceback at interpreter exit."""
    given = sys.argv[1:] if argv is None else list(argv)
    words = [a for a in given if not a.startswith("-")]
    command = words[0] if words and words[0] in _COMMANDS else "" if given else "run"
    if sys.stdout is None:  # started with stdout closed: printing would silently do nothing
        sys.stdout = _ClosedStdout()
    try:
        args = build_parser(command).parse_args(argv)
        logs.configure(args.verbose)
        if args.command != "render":  # a render imports logging only when something logs
            logs.get()
        if args.command is None:
            args = build_parser().parse_args(["run", *(argv or sys.argv[1:])])
        command = args.command
        from shaderplay.registry import install_interrupt_counter

        install_interrupt_counter()  # a plugin raising KeyboardInterrupt is not the user's Ctrl+C
        code = _dispatch(args)
        sys.stdout.flush()
        return code
    except UserError as e:
        return _fail(command, str(e))
    except KeyboardInterrupt:
        return EXIT_INTERRUPTED
    except OSError as e:  # BrokenPipeError included
        return _fail(command, os_error_message(e))
    except SystemExit:  # argparse's --help and usage errors: their output must get out too
        try:
            sys.stdout.flush()
        except OSError as e:
            return _fail(command, os_error_message(e))
        raise


_COMMANDS = tuple(_SUBCOMMANDS)


def _dispatch(args) -> int:
    handler = {"list": cmd_list, "render": cmd_render, "info": cmd_info, "run": cmd_run,
               "watch": cmd_watch, "sweep": cmd_sweep,
               "gallery": cmd_gallery}[args.command]
    return handler(args)


class _ClosedStdout:
    """Stands in for a closed stdout: writing fails as writing to a closed descriptor does."""

    def write(self, text: str) -> int:
        raise OSError(errno.EBADF, "it is closed")

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False


_STDOUT_ERRNOS = {errno.EPIPE, errno.ENOSPC, errno.EBADF, errno.EIO, errno.EDQUOT}


def os_error_message(e: OSError) -> str:
    """``NAME: reason.`` with an over-long name shortened, or what stdout's failure was."""
    reason = e.strerror or str(e) or type(e).__name__
    if e.filename is None and e.errno in _STDOUT_ERRNOS:  # print() has no file name
        return f"cannot write to standard output: {reason}."
    if e.filename is None:
        return f"{reason}."
    name = str(e.filename)
    if len(name) > 100:
        name = f"{name[:60]}... ({len(name)} characters)"
    return f"{name}: {reason}."


def _fail(command: str, message: str) -> int:
    """The message on stderr; stdout pointed at /dev/null so exit's flush cannot fail again."""
    try:
        where = f"shaderplay {command}" if command else "shaderplay"
        print(f"{where}: error: {message}", file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass
    _discard_stdout()
    return EXIT_BAD_INPUT


def _discard_stdout() -> None:
    try:
        sys.stdout.flush()
        return
    except (OSError, ValueError):
        pass
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
