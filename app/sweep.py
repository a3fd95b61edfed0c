"""Parameter sweeps: a grid of renders over one or two parameters, as one contact sheet.

``--param NAME=FROM:TO:N`` is an axis (N values from FROM to TO, evenly spaced, or spaced
logarithmically for a parameter declared ``log=True``; FROM or TO left empty means the soft
range's end; vectors and colours are interpolated per component). An enum, bool or texture
sweeps its choices: ``NAME=*`` (all of them) or ``NAME=a:b`` (those listed). Any other
``--param ID=VALUE`` fixes a value as in ``render``. Everything renders in one process through
one :class:`shaderplay.headless.Session`, so each program is compiled once.
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shaderplay.errors import ParamError, UserError
from shaderplay.params import Param, Schema

if TYPE_CHECKING:  # numpy is imported where a sweep runs: the CLI parser needs none of it
    import numpy as np

MAX_AXIS = 1000
MAX_CELLS = 10000
CHOICE_TYPES = ("enum", "bool", "texture")


@dataclass(frozen=True)
class Axis:
    """One swept parameter and the values it takes, in order."""

    param: Param
    values: tuple[Any, ...]
    spacing: str  # "linear" | "log" | "choices"

    @property
    def labels(self) -> list[str]:
        """Each value as the CLI text that parses back to it (what the sheet shows)."""
        return [self.param.format(v) for v in self.values]

    @property
    def short_labels(self) -> list[str]:
        """What the sheet prints: floats with the fewest significant digits (4 at least) that
        still tell the values apart (a log sweep's 4.641588833612779 reads 4.642); the exact
        text stays in the metadata and the kept images."""
        if not all(isinstance(v, float) for v in self.values):
            return self.labels
        for digits in range(4, 18):
            out = [f"{v:.{digits}g}" for v in self.values]
            if len(set(out)) == len(out):
                return out
        return self.labels

    @property
    def title(self) -> str:
        return self.param.id + (" (log)" if self.spacing == "log" else "")


def is_sweep_spec(item: str) -> bool:
    """Whether ``--param`` text is an axis (``NAME=FROM:TO:N``, ``NAME=*``) or a fixed value."""
    _, _, text = item.partition("=")
    return ":" in text or text.strip() == "*"


def parse_axis(p: Param, text: str) -> Axis:
    """The axis of ``--param p.id=TEXT``."""
    text = text.strip()
    where = f"--param {p.id}={text}"
    if p.type in CHOICE_TYPES:
        choices = [True, False] if p.type == "bool" else list(p.choices)
        if text == "*":
            return Axis(p, tuple(choices), "choices")
        return Axis(p, tuple(p.parse(t) for t in text.split(":") if t.strip()), "choices")
    if p.type not in ("float", "int") and not p.is_vector:
        raise ParamError(f"{where}: a {p.type} parameter cannot be swept.")
    if text == "*":
        text = "::"
    parts = text.split(":")
    if len(parts) == 2:
        parts.append("5")
    if len(parts) != 3:
        raise ParamError(f"{where} is not FROM:TO:N (for example {p.id}="
                         f"{_example(p)}).")
    lo_t, hi_t, n_t = parts
    try:
        n = int(n_t)
    except ValueError:
        raise ParamError(f"{where}: N {n_t!r} is not a whole number of steps.") from None
    if not 1 <= n <= MAX_AXIS:
        raise ParamError(f"{where}: N must be between 1 and {MAX_AXIS}.")
    lo = p.parse(lo_t) if lo_t.strip() else _soft_end(p, p.soft_min, where, "FROM")
    hi = p.parse(hi_t) if hi_t.strip() else _soft_end(p, p.soft_max, where, "TO")
    import numpy as np

    a = np.atleast_1d(np.asarray(lo, dtype=np.float64))
    b = np.atleast_1d(np.asarray(hi, dtype=np.float64))
    if p.log:
        if (a <= 0).any() or (b <= 0).any():
            raise ParamError(f"{where}: a log parameter sweeps positive values only.")
        t = np.linspace(0.0, 1.0, n)[:, None]
        grid = np.exp(np.log(a) + (np.log(b) - np.log(a)) * t)
        grid[0], grid[-1] = a, b  # the ends exactly as given
    else:
        grid = np.linspace(a, b, n)
    values: list[Any] = []
    for row in grid:
        if p.type == "int":
            v: Any = int(round(float(row[0])))
        elif p.is_vector:
            v = tuple(float(x) for x in row)
        else:
            v = float(row[0])
        v = p.validate(v)
        if v not in values:  # an int range narrower than N steps: each integer once
            values.append(v)
    return Axis(p, tuple(values), "log" if p.log else "linear")


def _soft_end(p: Param, end: float | None, where: str, which: str) -> Any:
    if end is None:
        raise ParamError(f"{where}: {p.id} has no range to take {which} from; give it "
                         f"(for example {p.id}={_example(p)}).")
    return p.validate(tuple([end] * p.components) if p.is_vector else
                      (int(end) if p.type == "int" else float(end)))


def _example(p: Param) -> str:
    lo = p.soft_min if p.soft_min is not None else 0
    hi = p.soft_max if p.soft_max is not None else 1
    return f"{lo:g}:{hi:g}:5"


def split_params(schema: Schema, items: list[str]) -> tuple[list[str], list[Axis]]:
    """``--param`` items into (fixed ID=VALUE items, axes); at most two axes, each once."""
    fixed, axes = [], []
    for item in items:
        pid, sep, text = item.partition("=")
        bare_choice = (not sep and pid.strip() in schema
                       and schema[pid.strip()].type in CHOICE_TYPES)
        if (sep and is_sweep_spec(item)) or bare_choice:
            p = schema[pid.strip()]
            if any(a.param.id == p.id for a in axes):
                raise ParamError(f"--param {p.id} is swept twice.")
            axes.append(parse_axis(p, text if sep else "*"))
        else:
            fixed.append(item)
    if not axes:
        raise UserError("sweep needs at least one swept parameter: --param NAME=FROM:TO:N "
                        "(or NAME=* for an enum or bool).")
    if len(axes) > 2:
        raise UserError(f"sweep takes one or two swept parameters, not {len(axes)} "
                        f"({', '.join(a.param.id for a in axes)}).")
    fixed_ids = {i.partition("=")[0].strip() for i in fixed}
    both = fixed_ids & {a.param.id for a in axes}
    if both:
        raise UserError(f"--param {', '.join(sorted(both))} is both fixed and swept.")
    return fixed, axes


@dataclass
class Grid:
    """The cells of a sweep: column index over the first axis, row index over the second."""

    axes: list[Axis]
    base: dict[str, Any]

    @property
    def cols(self) -> int:
        return len(self.axes[0].values)

    @property
    def rows(self) -> int:
        return len(self.axes[1].values) if len(self.axes) > 1 else 1

    def __len__(self) -> int:
        return self.cols * self.rows

    def cell(self, k: int) -> tuple[int, int]:
        """(row, col) of flat index ``k`` (row-major)."""
        return divmod(k, self.cols)

    def swept(self, k: int) -> dict[str, Any]:
        """The swept values of cell ``k``."""
        r, c = self.cell(k)
        out = {self.axes[0].param.id: self.axes[0].values[c]}
        if len(self.axes) > 1:
            out[self.axes[1].param.id] = self.axes[1].values[r]
        return out

    def values(self, k: int) -> dict[str, Any]:
        """Every parameter's value in cell ``k``."""
        return {**self.base, **self.swept(k)}


# --- the command --------------------------------------------------------------------------


def add_arguments(p: Any) -> None:
    """The options ``sweep`` adds to the scene and render options (see cli.py)."""
    p.description = ("Render a grid over one or two parameters as a contact sheet. "
                     "--param NAME=FROM:TO:N is an axis (log spacing for log parameters; "
                     "an empty FROM or TO is the slider's end); --param NAME=* (or "
                     "NAME=a:b) sweeps an enum's or bool's choices; any other --param "
                     "ID=VALUE fixes a value.")
    p.set_defaults(size="256x256")
    p.add_argument("--keep", type=Path, metavar="DIR",
                   help="also write every image, with full metadata, into DIR (reused by a "
                        "later run with the same values)")
    add_batch_arguments(p)


def add_batch_arguments(p: Any, parts_into: str = "--keep DIR") -> None:
    """--shard and --jobs (sweep: the parts go into --keep DIR; gallery: into --out DIR)."""
    p.add_argument("--shard", metavar="I/N",
                   help=f"render only the I-th of N disjoint parts (1 <= I <= N) into {parts_into}; "
                        "a run without --shard then assembles the sheet from them")
    p.add_argument("--jobs", "-j", type=int, metavar="N",
                   help="split the work over N local processes")


@dataclass
class SweepPlan:
    """A parsed ``sweep`` command: the grid, its jobs and where things go."""

    effect: str
    preset: str | None
    mesh: str
    camera: str
    size: tuple[int, int]
    time: float
    schema: Schema
    grid: Grid
    jobs: list[Any]
    keep: Path | None
    out: Path


def plan(args: Any, registry: Any) -> SweepPlan:
    """Everything checked and decided before any GL work."""
    from shaderplay.batch import Job, request_key, source_hash
    from shaderplay.headless import RenderRequest
    from shaderplay.options import output_path, parse_msaa, parse_size, resolve_values
    from shaderplay.paths import GLSL_DIR
    from shaderplay.pngmeta import render_metadata
    from shaderplay.scene import Camera, Scene

    size = parse_size(args.size)
    from shaderplay.headless import usable_msaa

    msaa = usable_msaa(parse_msaa(getattr(args, "msaa", 4)))  # recorded as drawn
    cls = registry.load(args.effect)
    schema = Schema(cls.params, owner=f"effect '{args.effect}'")
    fixed, axes = split_params(schema, list(args.param))
    base = resolve_values(registry, args.effect, fixed, args.preset)
    grid = Grid(axes, base)
    if len(grid) > MAX_CELLS:
        raise UserError(f"the sweep has {len(grid)} images; at most {MAX_CELLS} in one sweep.")
    out = output_path(args.out or Path(f"{args.effect}-sweep.png"), args.effect)
    keep = Path(args.keep) if args.keep else None
    if keep is not None:
        try:
            keep.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise UserError(f"--keep {keep}: cannot create the folder ({e.strerror or e}).") \
                from None
    mesh = args.mesh or cls.default_mesh
    camera = args.camera or ""
    if camera:
        Camera.parse(camera)  # checked now, not after the first render
    src = source_hash([registry.entry(args.effect).folder, GLSL_DIR])
    jobs = []
    for k in range(len(grid)):
        r, c = grid.cell(k)
        vals = grid.values(k)
        scene = Scene(camera=Camera.parse(camera)) if camera else None
        req = RenderRequest(args.effect, vals, args.mesh, scene, size, float(args.time), msaa)
        meta = render_metadata(args.effect, args.preset, mesh, float(args.time), schema, vals,
                               size, scene, msaa)
        meta["shaderplay:sweep-cell"] = f"row {r} col {c}"
        path = keep / f"{args.effect}-r{r:03d}-c{c:03d}.png" if keep else None
        jobs.append(Job(req, meta, path, request_key(req, schema, src, camera)))
    return SweepPlan(args.effect, args.preset, mesh, camera, size, float(args.time), schema,
                     grid, jobs, keep, out)


def child_argv(args: Any, keep: Path) -> list[str]:
    """The ``sweep`` command line of one local part (everything but --jobs/--shard/--out)."""
    argv = ["sweep", args.effect, "--size", args.size, "--time", repr(float(args.time)),
            "--keep", str(keep)]
    for item in args.param:
        argv += ["--param", item]
    for opt in ("preset", "mesh", "camera", "msaa"):
        if getattr(args, opt):
            argv += [f"--{opt}", getattr(args, opt)]
    for d in args.effects_dir:
        argv += ["--effects-dir", str(d)]
    return argv


def caption(sp: SweepPlan) -> list[str]:
    """The fixed values under the sheet: where it came from, then each parameter not swept."""
    swept = {a.param.id for a in sp.grid.axes}
    head = [f"effect {sp.effect}", f"preset {sp.preset or '(defaults)'}", f"mesh {sp.mesh}",
            f"{sp.size[0]}x{sp.size[1]}", f"time {sp.time:g}"]
    if sp.camera:
        head.append(f"camera {sp.camera}")
    fixed = [f"{p.id}={p.format(sp.grid.base[p.id])}" for p in sp.schema if p.id not in swept]
    return head + fixed


def make_sheet(sp: SweepPlan, images: dict[int, np.ndarray]) -> tuple[Any, Any]:
    """The contact sheet of a finished sweep (image, layout)."""
    from shaderplay.contact_sheet import grid_sheet

    g = sp.grid
    tiles = [[images.get(r * g.cols + c) for c in range(g.cols)] for r in range(g.rows)]
    row_axis = g.axes[1] if len(g.axes) > 1 else None
    return grid_sheet(tiles, g.axes[0].short_labels, row_axis.short_labels if row_axis else (),
                      g.axes[0].title, row_axis.title if row_axis else "",
                      title=f"{sp.effect} sweep", caption=caption(sp), tile_size=sp.size)


def sheet_metadata(sp: SweepPlan, layout: Any) -> dict[str, str]:
    import json

    from shaderplay.pngmeta import render_metadata
    from shaderplay.scene import Camera, Scene

    scene = Scene(camera=Camera.parse(sp.camera)) if sp.camera else None
    meta = render_metadata(sp.effect, sp.preset, sp.mesh, sp.time, sp.schema, sp.grid.base,
                           sp.size, scene, sp.jobs[0].request.msaa if sp.jobs else None)
    meta["shaderplay:sweep"] = json.dumps({
        "axes": [{"param": a.param.id, "spacing": a.spacing, "values": a.labels}
                 for a in sp.grid.axes],
        "layout": layout.to_json()})
    return meta


def run_sweep(args: Any) -> int:
    """``shaderplay sweep``."""
    from shaderplay.batch import Progress, run_jobs, run_local_shards, shard_range
    from shaderplay.headless import Session, save_png
    from shaderplay.options import parse_jobs, parse_shard
    from shaderplay.registry import discover

    shard = parse_shard(args.shard)
    njobs = parse_jobs(args.jobs)
    if shard and njobs > 1:
        raise UserError("--shard and --jobs do not combine: a part runs in one process.")
    if shard and not args.keep:
        raise UserError("--shard needs --keep DIR: each part writes its images there and a "
                        "run without --shard assembles the sheet from them.")
    reg = discover(args.effects_dir, want=args.effect)
    for prob in reg.problems:
        print(f"warning: {prob}", file=sys.stderr)
    tmp = None
    if njobs > 1 and not args.keep:
        tmp = tempfile.TemporaryDirectory(prefix="shaderplay-sweep-")
        args.keep = Path(tmp.name)
    try:
        sp = plan(args, reg)
        if njobs > 1:
            run_local_shards(child_argv(args, sp.keep), min(njobs, len(sp.jobs)), sp.jobs,
                             Progress(len(sp.jobs), "sweep "))
        idx = shard_range(len(sp.jobs), shard)
        session = Session(reg)
        images = run_jobs(session, sp.jobs, idx,
                          Progress(len(idx), "sweep ") if njobs == 1 else None)
        if shard:
            print(f"part {shard[0]}/{shard[1]}: {len(idx)} of {len(sp.jobs)} images in "
                  f"{sp.keep}")
            return 0
        sheet, layout = make_sheet(sp, images)
        save_png(sheet, sp.out, sheet_metadata(sp, layout))
    finally:
        if tmp is not None:
            tmp.cleanup()
    g = sp.grid
    print(f"wrote {sp.out} ({g.cols}x{g.rows} images of {sp.size[0]}x{sp.size[1]}"
          + (f"; singles in {args.keep}" if args.keep and tmp is None else "") + ")")
    return 0

