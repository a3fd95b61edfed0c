"""What the on-disk caches (``texcache``: generated textures and decoded image files,
``meshcache``: loaded mesh files) share: a size limit from the environment, atomic writes,
least-recently-used pruning, an installed library's identity for their keys."""

from __future__ import annotations

import hashlib
import importlib.util
import os
import struct
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import BinaryIO

#: bytes of an entry's digest (blake2b of its header and body; see pack_entry)
DIGEST_SIZE = 16


def limit_bytes(env: str, default_mb: float) -> int:
    """The limit ``$env`` sets in MiB (``default_mb`` when unset or not a number; 0: off)."""
    try:
        mb = float(os.environ.get(env, default_mb))
    except ValueError:
        mb = default_mb
    return int(max(mb, 0.0) * 2**20)


def write_atomic(path: Path, write: Callable[[BinaryIO], None]) -> OSError | None:
    """``write(file)`` into a unique temporary file beside ``path``, then rename it over
    ``path``; a reader never sees half an entry. Returns the OSError that stopped it, if any."""
    tmp: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, path)
        tmp = None
        return None
    except OSError as e:
        return e
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def digest(head: bytes | memoryview, body: bytes | memoryview) -> bytes:
    """The digest an entry keeps of its header and body."""
    h = hashlib.blake2b(head, digest_size=DIGEST_SIZE)
    h.update(body)
    return h.digest()


def pack_entry(head: bytes, body: bytes) -> bytes:
    """A raw entry (the mesh cache's, an uploaded texture's): the header, the digest of header
    and body, the body."""
    return head + digest(head, body) + body


def read_entry(path: Path, magic: bytes, head: struct.Struct
               ) -> tuple[tuple, memoryview] | None:
    """(header fields, body) of the entry :func:`pack_entry` wrote to ``path``, or None:
    missing or unreadable, another kind of file (not ``magic``), truncated, or altered (its
    digest)."""
    try:
        data = Path(path).read_bytes()
    except OSError:
        return None
    n = head.size
    if len(data) < n + DIGEST_SIZE or not data.startswith(magic):
        return None
    view = memoryview(data)
    body = view[n + DIGEST_SIZE:]
    if digest(view[:n], body) != view[n:n + DIGEST_SIZE]:
        return None
    return head.unpack_from(data), body


def split(body: memoryview, sizes: Sequence[int]) -> list[bytes] | None:
    """``body`` cut into parts of ``sizes`` bytes; None when they do not add up to it."""
    if len(body) != sum(sizes):
        return None
    parts, at = [], 0
    for size in sizes:
        parts.append(bytes(body[at:at + size]))
        at += size
    return parts


def touch(path: Path) -> None:
    """Mark an entry as just used (least recently used goes first when the folder is full)."""
    try:
        os.utime(path)
    except OSError:
        pass


def prune(folder: Path, suffix: str | tuple[str, ...], limit: int) -> None:
    """Drop the least recently used ``*suffix`` entries of ``folder`` until they are within
    ``limit`` bytes, and temporary files an interrupted write left over an hour ago."""
    try:
        scan = list(os.scandir(folder))
    except OSError:
        return
    entries = []
    for e in scan:
        try:
            st = e.stat()
        except OSError:  # gone meanwhile (another process pruned it)
            continue
        if e.name.endswith(".tmp"):
            if st.st_mtime < time.time() - 3600:
                try:
                    os.unlink(e.path)
                except OSError:
                    pass
        elif e.name.endswith(suffix):
            entries.append((st.st_mtime, st.st_size, e.path))
    total = sum(size for _, size, _ in entries)
    for _, size, path in sorted(entries):
        if total <= limit:
            break
        try:
            os.unlink(path)
        except OSError:
            pass  # already gone (another process pruning): it no longer counts either
        total -= size


def library(name: str, dist: str, files: tuple[str, ...] = ("__init__.py",)) -> str:
    """An installed package's identity without importing it: its distribution's dist-info
    folder names (name and version) and the size and time of ``files`` in the package."""
    spec = importlib.util.find_spec(name)
    if spec is None or not spec.origin:
        return f"{name} missing"
    pkg = Path(spec.origin).parent
    try:
        infos = sorted(e.name for e in os.scandir(pkg.parent)
                       if e.name.lower().startswith(dist.lower() + "-")
                       and e.name.endswith((".dist-info", ".egg-info")))
    except OSError:
        infos = []
    stats = []
    for f in files:
        for q in sorted(pkg.glob(f)):
            try:
                st = q.stat()
                stats.append(f"{q.name} {st.st_size} {st.st_mtime_ns}")
            except OSError:
                stats.append(f"{q.name} missing")
    return f"{name} {pkg} {infos} {stats}"
