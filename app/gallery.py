"""``shaderplay gallery``: every effect x built-in preset (x the meshes given), rendered in one
process, as PNGs with metadata, one contact sheet per effect, an overview sheet (the README's)
and a static ``index.html`` listing each effect's parameters and, under every image, the
``shaderplay render`` command that reproduces it pixel for pixel.

Layout of ``--out DIR``::

    DIR/index.html
    DIR/gallery.png                 one tile per effect (its default preset, first mesh)
    DIR/<effect>.png                the effect's sheet: presets across, meshes down
    DIR/<effect>/<preset>.png       one per preset (``<preset>--<mesh>.png`` with --mesh)
"""

from __future__ import annotations

import html
import re
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shaderplay.errors import UserError
from shaderplay.params import Schema

DEFAULTS = "(defaults)"


@dataclass
class Item:
    """One gallery image: effect, preset (or DEFAULTS) and mesh, as a batch job."""

    effect: str
    preset: str
    mesh: str
    job: Any


@dataclass
class EffectEntry:
    name: str
    cls: Any
    schema: Schema
    presets: list[str]
    meshes: list[str]
    external: bool


def add_arguments(p: Any) -> None:
    """The options of ``gallery`` (see cli.py)."""
    from shaderplay.sweep import add_batch_arguments

    p.add_argument("--out", "-o", type=Path, required=True, metavar="DIR",
                   help="folder to write the gallery into (created)")
    p.add_argument("--mesh", action="append", default=[], metavar="MESH",
                   help="render every preset on this mesh instead of the effect's own "
                        "(repeatable: one row per mesh; default: each effect's own mesh)")
    p.add_argument("--effect", action="append", default=[], metavar="NAME",
                   help="only this effect (repeatable; default: every effect)")
    p.add_argument("--size", default="256x256", help="image size WxH (default 256x256)")
    p.add_argument("--columns", type=int, default=5,
                   help="tiles per row of the overview sheet gallery.png (default 5)")
    p.add_argument("--overview", type=Path, metavar="PNG",
                   help="also write the overview sheet here (the README's docs/gallery.png)")
    p.add_argument("--effects-dir", action="append", default=[], type=Path, metavar="DIR",
                   help="extra folder of effect plugins (repeatable)")
    add_batch_arguments(p, parts_into="--out DIR")


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def collect(args: Any, registry: Any) -> list[EffectEntry]:
    """The effects, their built-in presets and meshes (broken effects are skipped, named)."""
    from shaderplay.presets import builtin_preset_dir

    names = list(args.effect) or registry.names()
    out = []
    for name in names:
        entry = registry.entry(name)  # an unknown name raises a clear error
        try:
            cls = registry.load(name)
        except UserError as e:
            print(f"warning: gallery skips '{name}': {str(e).splitlines()[0]}", file=sys.stderr)
            continue
        d = builtin_preset_dir(entry.folder)
        presets = sorted(p.stem for p in d.glob("*.json")) if d.is_dir() else []
        if "default" in presets:  # the default first
            presets.remove("default")
            presets.insert(0, "default")
        else:  # the look `shaderplay run` opens with, then the presets
            presets.insert(0, DEFAULTS)
        out.append(EffectEntry(name, cls, Schema(cls.params, owner=f"effect '{name}'"),
                               presets, list(args.mesh) or [cls.default_mesh],
                               entry.origin != "builtin"))
    return out


def render_command(e: EffectEntry, preset: str, mesh: str, size: tuple[int, int],
                   out: str, effects_dirs: list[Path]) -> str:
    """The ``shaderplay render`` command line that draws the same image."""
    argv = ["shaderplay", "render", e.name]
    if preset != DEFAULTS:
        argv += ["--preset", preset]
    argv += ["--mesh", mesh, "--size", f"{size[0]}x{size[1]}", "--out", out]
    if e.external:  # absolute: the page's commands work from any folder, not only this one
        for d in effects_dirs:
            argv += ["--effects-dir", str(Path(d).resolve())]
    return shlex.join(argv)


def plan(args: Any, registry: Any, size: tuple[int, int]) -> tuple[list[EffectEntry],
                                                                   list[Item]]:
    """Every image of the gallery as a job, checked before any GL work."""
    from shaderplay.batch import Job, request_key, source_hash
    from shaderplay.headless import RenderRequest
    from shaderplay.options import resolve_values
    from shaderplay.paths import GLSL_DIR
    from shaderplay.pngmeta import render_metadata

    effects = []
    items = []
    for e in collect(args, registry):
        resolved = {}
        for preset in e.presets:  # a broken preset is skipped, named; the others are drawn
            try:
                resolved[preset] = resolve_values(registry, e.name, [], None if preset == DEFAULTS
                                                  else preset)
            except UserError as err:
                print(f"warning: gallery skips preset '{preset}' of '{e.name}': "
                      f"{str(err).splitlines()[0]}", file=sys.stderr)
        if not resolved:
            print(f"warning: gallery skips '{e.name}': none of its presets can be read",
                  file=sys.stderr)
            continue
        e.presets = list(resolved)
        effects.append(e)
        src = source_hash([registry.entry(e.name).folder, GLSL_DIR])
        for mesh in e.meshes:
            for preset in e.presets:
                values = dict(resolved[preset])
                req = RenderRequest(e.name, values, mesh, None, size, 0.0, 4)
                meta = render_metadata(e.name, "" if preset == DEFAULTS else preset, mesh,
                                       0.0, e.schema, values, size, msaa=req.msaa)
                stem = _safe(preset if preset != DEFAULTS else "defaults")
                if len(e.meshes) > 1 or args.mesh:
                    stem += "--" + _safe(Path(mesh).stem)
                path = Path(args.out) / _safe(e.name) / f"{stem}.png"
                job = Job(req, meta, path, request_key(req, e.schema, src))
                items.append(Item(e.name, preset, mesh, job))
    return effects, items


def child_argv(args: Any) -> list[str]:
    """The ``gallery`` command line of one local part."""
    argv = ["gallery", "--out", str(args.out), "--size", args.size]
    for m in args.mesh:
        argv += ["--mesh", m]
    for e in args.effect:
        argv += ["--effect", e]
    for d in args.effects_dir:
        argv += ["--effects-dir", str(d)]
    return argv


def run_gallery(args: Any) -> int:
    """``shaderplay gallery``."""
    from shaderplay.batch import Progress, run_jobs, run_local_shards, shard_range
    from shaderplay.headless import Session, save_png
    from shaderplay.options import parse_jobs, parse_shard, parse_size
    from shaderplay.registry import discover

    size = parse_size(args.size)
    shard = parse_shard(args.shard)
    njobs = parse_jobs(args.jobs)
    if shard and njobs > 1:
        raise UserError("--shard and --jobs do not combine: a part runs in one process.")
    if args.columns < 1:
        raise UserError(f"--columns {args.columns} must be at least 1.")
    if args.overview is not None and Path(args.overview).suffix.lower() != ".png":
        raise UserError(f"--overview {args.overview} must end in .png.")
    reg = discover(args.effects_dir)
    for prob in reg.problems:
        print(f"warning: {prob}", file=sys.stderr)
    out = Path(args.out)
    effects, items = plan(args, reg, size)
    jobs = [it.job for it in items]
    try:
        for d in {j.path.parent for j in jobs}:
            d.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UserError(f"--out {out}: cannot create the folder ({e.strerror or e}).") from None
    if njobs > 1:
        run_local_shards(child_argv(args), min(njobs, len(jobs)), jobs,
                         Progress(len(jobs), "gallery "))
    idx = shard_range(len(jobs), shard)
    images = run_jobs(Session(reg), jobs, idx,
                      Progress(len(idx), "gallery ") if njobs == 1 else None)
    if shard:
        print(f"part {shard[0]}/{shard[1]}: {len(idx)} of {len(jobs)} images in {out}")
        return 0
    write_sheets(out, effects, items, images, size, args)
    print(f"wrote {out}/index.html: {len(effects)} effects, {len(items)} images")
    if args.overview is not None:
        save_png(overview(effects, items, images, size, args.columns), args.overview)
        print(f"wrote {args.overview}")
    return 0


def overview(effects: list[EffectEntry], items: list[Item], images: dict[int, Any],
             size: tuple[int, int], columns: int) -> Any:
    """One tile per effect: its first preset on its first mesh."""
    from shaderplay.contact_sheet import tile_sheet

    first = {}
    for i, it in enumerate(items):
        first.setdefault(it.effect, i)
    tiles = [images[first[e.name]] for e in effects if e.name in first]
    labels = [e.name for e in effects if e.name in first]
    return tile_sheet(tiles, labels, min(columns, max(len(tiles), 1)), size)


def write_sheets(out: Path, effects: list[EffectEntry], items: list[Item],
                 images: dict[int, Any], size: tuple[int, int], args: Any) -> None:
    """The per-effect sheets, the overview and index.html."""
    from shaderplay.contact_sheet import grid_sheet
    from shaderplay.headless import save_png

    for e in effects:
        mine = [(i, it) for i, it in enumerate(items) if it.effect == e.name]
        tiles = [[images[i] for i, it in mine if it.mesh == m] for m in e.meshes]
        meshes = [Path(m).stem for m in e.meshes]
        sheet, _ = grid_sheet(tiles, e.presets, meshes if len(e.meshes) > 1 else (),
                              "preset", "mesh" if len(e.meshes) > 1 else "",
                              title=f"{e.name}: {e.cls.title or e.name}",
                              caption=[e.cls.description] if e.cls.description else (),
                              tile_size=size)
        save_png(sheet, out / f"{_safe(e.name)}.png",
                 {"shaderplay:effect": e.name, "shaderplay:sheet": "gallery"})
    save_png(overview(effects, items, images, size, args.columns), out / "gallery.png")
    (out / "index.html").write_text(index_html(out, effects, items, size, args),
                                    encoding="utf-8")


def _param_rows(schema: Schema) -> str:
    rows = []
    for p in schema:
        rng = p.range_text()
        if p.soft_min is not None and (p.soft_min, p.soft_max) != (p.min, p.max):
            rng += f" (slider {p.format(p.soft_min)} .. {p.format(p.soft_max)})"
        if p.log:
            rng += ", log"
        rows.append(f"<tr><td><code>{html.escape(p.id)}</code></td><td>{p.type}</td>"
                    f"<td><code>{html.escape(p.format(p.default))}</code></td>"
                    f"<td>{html.escape(rng)}</td><td>{html.escape(p.help)}</td></tr>")
    return "\n".join(rows)


def index_html(out: Path, effects: list[EffectEntry], items: list[Item],
               size: tuple[int, int], args: Any) -> str:
    """The static page: per effect its sheet, parameter table and every image with its
    changed values and the command that reproduces it."""
    parts = [_HEAD, f"<h1>shaderplay gallery</h1><p>{len(effects)} effects, {len(items)} "
             f"images of {size[0]}x{size[1]}. <img class=overview src=\"gallery.png\" "
             "alt=\"overview\"></p>", "<ul class=toc>"]
    parts += [f"<li><a href=\"#{_safe(e.name)}\">{html.escape(e.name)}</a></li>"
              for e in effects]
    parts.append("</ul>")
    for e in effects:
        parts.append(f"<section id=\"{_safe(e.name)}\"><h2>{html.escape(e.name)}: "
                     f"{html.escape(e.cls.title or e.name)}</h2>"
                     f"<p>{html.escape(e.cls.description)}</p>"
                     f"<a href=\"{_safe(e.name)}.png\">contact sheet</a>"
                     "<table class=params><tr><th>parameter</th><th>type</th><th>default</th>"
                     f"<th>range</th><th>help</th></tr>{_param_rows(e.schema)}</table>"
                     "<div class=grid>")
        for it in items:
            if it.effect != e.name:
                continue
            rel = it.job.path.relative_to(out).as_posix()
            changed = e.schema.diff_from_defaults(it.job.request.values)
            vals = ", ".join(f"{k}={e.schema[k].format(v)}" for k, v in changed.items()) \
                or "all defaults"
            cmd = render_command(e, it.preset, it.mesh, size, Path(rel).name, args.effects_dir)
            parts.append(f"<figure><a href=\"{html.escape(rel)}\"><img src=\"{html.escape(rel)}\""
                         f" width={size[0]} height={size[1]} alt=\"{html.escape(rel)}\"></a>"
                         f"<figcaption><b>{html.escape(it.preset)}</b> on "
                         f"{html.escape(Path(it.mesh).stem)}<br><small>{html.escape(vals)}</small>"
                         f"<pre>{html.escape(cmd)}</pre></figcaption></figure>")
        parts.append("</div></section>")
    parts.append("</body></html>\n")
    return "\n".join(parts)


_HEAD = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>shaderplay gallery</title>
<style>
body { font-family: system-ui, sans-serif; background: #141418; color: #e2e2e6; margin: 2em; }
a { color: #f2963c; } code, pre { font-family: ui-monospace, monospace; font-size: 12px; }
pre { white-space: pre-wrap; word-break: break-all; background: #0a0a0c; padding: 4px; }
.overview { display: block; max-width: 100%; margin-top: 1em; }
.toc li { display: inline; margin-right: 1em; }
table.params { border-collapse: collapse; margin: 1em 0; font-size: 13px; }
table.params td, table.params th { border: 1px solid #333; padding: 2px 6px; text-align: left; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; }
figure { margin: 0; max-width: 300px; } figcaption { font-size: 13px; }
</style></head><body>"""
