"""Many renders in one process: one GL context, each effect's programs compiled once.

What ``sweep`` and ``gallery`` share: a list of :class:`Job` (a render request, the PNG it may
be kept as and its metadata), shards (``--shard I/N``: the I-th of N contiguous, disjoint
slices of the list), reuse of images an earlier run or another shard already wrote (a PNG is
reused only when its ``shaderplay:key`` — a hash of everything that determines its pixels,
the effect's source files included — matches), local worker processes (``--jobs N``) and a
progress bar on a terminal.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np
from shaderplay.errors import UserError
from shaderplay.headless import RenderRequest

KEY = "shaderplay:key"


@dataclass
class Job:
    """One image to render: the request, its metadata and where it is kept (if anywhere)."""

    request: RenderRequest
    meta: dict[str, str] = field(default_factory=dict)
    path: Path | None = None
    key: str = ""


def shard_range(total: int, shard: tuple[int, int] | None) -> range:
    """The indices of the I-th of N contiguous, disjoint parts of ``range(total)``."""
    if shard is None:
        return range(total)
    i, n = shard
    return range((i - 1) * total // n, i * total // n)


def source_hash(folders: Iterable[Path]) -> str:
    """A hash of the files under ``folders`` (an effect's folder and the shared GLSL):
    an edited shader never reuses an old image."""
    h = hashlib.sha1()
    for folder in folders:
        folder = Path(folder)
        if not folder.is_dir():
            continue
        for p in sorted(folder.rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc":
                h.update(str(p.relative_to(folder)).encode())
                h.update(p.read_bytes())
    return h.hexdigest()


def request_key(req: RenderRequest, schema: Any, source: str, camera: str = "") -> str:
    """A hash of everything that determines a request's pixels."""
    values = {p.id: p.format(req.values.get(p.id, p.default)) for p in schema}
    blob = json.dumps([req.effect, values, req.mesh, camera, list(req.size), repr(req.time),
                       source, req.msaa], sort_keys=True)
    return hashlib.sha1(blob.encode()).hexdigest()


def kept_key(path: Path) -> str | None:
    """The request key a kept PNG was made from (None: no such file, or not ours)."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            return im.text.get(KEY)
    except (OSError, ValueError):
        return None


def read_kept(path: Path, key: str) -> np.ndarray | None:
    """The pixels of a kept PNG if it exists and was made from the same request."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            if im.text.get(KEY) != key:
                return None
            return np.asarray(im.convert("RGB"))
    except (OSError, ValueError):
        return None


class Progress:
    """``[#####.....] 37/100  12.3 s left`` on a terminal (stderr), nothing otherwise."""

    def __init__(self, total: int, label: str = "", stream: TextIO | None = None,
                 enabled: bool | None = None) -> None:
        self.total, self.label = total, label
        self.stream = stream or sys.stderr
        self.enabled = (self.stream.isatty() if enabled is None else enabled) and total > 0
        self.start = time.perf_counter()
        self.done = 0
        self._last = 0.0

    def text(self, done: int, now: float | None = None) -> str:
        """The bar for ``done`` of ``total``."""
        now = time.perf_counter() if now is None else now
        frac = done / self.total if self.total else 1.0
        bar = "#" * int(round(24 * frac))
        elapsed = now - self.start
        eta = f"{elapsed / done * (self.total - done):5.1f} s left" if done else "   ... "
        if done >= self.total:
            eta = f"{elapsed:5.1f} s"
        return f"{self.label}[{bar:<24}] {done}/{self.total}  {eta}"

    def update(self, done: int) -> None:
        self.done = done
        now = time.perf_counter()
        if self.enabled and (now - self._last > 0.1 or done >= self.total):
            self._last = now
            self.stream.write("\r" + self.text(done, now) + "\x1b[K")
            self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


def run_jobs(session: Any, jobs: Sequence[Job], indices: Iterable[int],
             progress: Progress | None = None, keep: bool = True,
             on_image: Callable[[int, np.ndarray], None] | None = None) -> dict[int, np.ndarray]:
    """Render ``jobs[i]`` for each index (a kept PNG with the same key is read instead);
    with ``keep``, each job that has a path is written there with its metadata."""
    from shaderplay.headless import save_png

    out: dict[int, np.ndarray] = {}
    indices = list(indices)
    for n, i in enumerate(indices):
        job = jobs[i]
        a = read_kept(job.path, job.key) if job.path is not None else None
        if a is None:
            r = job.request
            a = session.render_array(r.effect, r.values, r.mesh, r.scene, r.size, r.time,
                                     msaa=r.msaa)
            if keep and job.path is not None:
                save_png(a, job.path, {**job.meta, KEY: job.key})
        out[i] = a
        if on_image is not None:
            on_image(i, a)
        if progress is not None:
            progress.update(n + 1)
    if progress is not None:
        progress.close()
    return out


def _written_since(path: Path, t: float) -> bool:
    try:
        return path.stat().st_mtime >= t
    except OSError:
        return False


def run_local_shards(argv: Sequence[str], n: int, jobs: Sequence[Job],
                     progress: Progress | None = None) -> None:
    """Run ``shaderplay ARGV --shard i/n`` for i = 1..n as local processes and wait; the
    progress bar counts the kept images as they appear. A failing part is reported."""
    env = dict(os.environ)
    start = time.time() - 1.0  # file times are coarser than the clock on some file systems
    # already there and still valid: the parts skip these, so count them as done now
    seen = {k for k, job in enumerate(jobs)
            if job.path is not None and kept_key(job.path) == job.key} if progress else set()
    procs = []
    for i in range(1, n + 1):
        cmd = [sys.executable, "-m", "shaderplay.cli", *argv, "--shard", f"{i}/{n}"]
        procs.append(subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.PIPE, text=True))
    errors: list[str] = []
    try:
        while True:
            running = [p for p in procs if p.poll() is None]
            if progress is not None:
                for k, job in enumerate(jobs):
                    if k not in seen and job.path is not None and _written_since(job.path,
                                                                                 start):
                        seen.add(k)
                progress.update(len(seen))
            if not running:
                break
            time.sleep(0.1)
    except KeyboardInterrupt:
        for p in procs:
            p.terminate()
        raise
    for i, p in enumerate(procs, 1):
        err = p.stderr.read() if p.stderr else ""
        if p.returncode != 0:
            errors.append(f"part {i}/{n} exited {p.returncode}: "
                          + (err.strip().splitlines() or ["(no message)"])[-1])
    if progress is not None:
        progress.close()
    if errors:
        raise UserError("; ".join(errors))
