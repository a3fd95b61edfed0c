"""A disk cache for the arrays effects generate: ``texture_from_array(key, fn, cache=True)``.

An effect that builds a texture with numpy (fur's strand volume and its colour and comb fields:
~0.3 s of CPU) pays for it in every process that draws it: each ``shaderplay render``, each
gallery job, the window's start and every job of the reload helper (which loads the effect to
compile its shaders). With ``cache=True`` the array is kept in
``$XDG_CACHE_HOME/shaderplay/textures`` (``~/.cache`` by default) and read back in ~1 ms.

What makes an entry the same array, so a stale one is never used:

* the effect's name, the texture's key, ``repr(version)``, and the mesh's content hash for a
  ``per_mesh`` texture;
* the source of every ``.py`` file in the folder of the module that defines the generator
  (the plugin's folder and its helper modules): an edit anywhere there makes a new entry;
* the source of shaderplay itself (generators call its noise reference, say) and numpy's
  version.

The generator must depend on nothing else: not on files it reads (a texture from a file in the
plugin folder is watched and rebuilt by the host; don't cache it), not on random state without
a fixed seed. A generator without Python code of its own (a ``functools.partial``, a builtin) is
never cached. Entries are written atomically (temporary file + rename); an unreadable entry is
generated again, an unwritable cache only logs once. The folder is kept under
``SHADERPLAY_TEXTURE_CACHE_MB`` (default 256; 0 turns the cache off) by dropping the least
recently used entries.
"""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Callable, Hashable
from pathlib import Path
from typing import Any

import numpy as np

log = logging.getLogger("shaderplay")

#: format of the entries (bump when the key or the file layout changes)
FORMAT = 1
#: the folder's size limit in MiB unless SHADERPLAY_TEXTURE_CACHE_MB says otherwise
DEFAULT_LIMIT_MB = 256
LIMIT_ENV = "SHADERPLAY_TEXTURE_CACHE_MB"

_host_digest: str | None = None
_warned_unwritable = False


def cache_dir() -> Path:
    """``$XDG_CACHE_HOME/shaderplay/textures`` (``~/.cache`` when XDG_CACHE_HOME is unset)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shaderplay" / "textures"


def _digest_files(h: Any, folder: Path) -> None:
    for p in sorted(folder.rglob("*.py")):
        if "__pycache__" in p.parts:
            continue
        h.update(str(p.relative_to(folder)).encode() + b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")


def host_digest() -> str:
    """A hash of shaderplay's own sources and numpy's version (once per process)."""
    global _host_digest
    if _host_digest is None:
        h = hashlib.sha256(f"format {FORMAT} numpy {np.__version__}".encode())
        _digest_files(h, Path(__file__).resolve().parent)
        _host_digest = h.hexdigest()
    return _host_digest


def code_folder(fn: Callable[[], Any]) -> Path | None:
    """The folder of the file that defines ``fn`` (None: no Python code of its own)."""
    code = getattr(fn, "__code__", None)
    if code is None:  # a bound method: its function's code
        code = getattr(getattr(fn, "__func__", None), "__code__", None)
    if code is None or not code.co_filename or code.co_filename.startswith("<"):
        return None
    path = Path(code.co_filename)
    return path.parent if path.is_file() else None


def entry_key(owner: str, key: str, kind: str, version: Hashable, mesh_key: str | None,
              fn: Callable[[], Any]) -> str | None:
    """The cache key of one generated array, or None when ``fn`` can't be keyed."""
    folder = code_folder(fn)
    if folder is None:
        return None
    h = hashlib.sha256(host_digest().encode())
    h.update(repr((owner, key, kind, repr(version), mesh_key)).encode())
    try:
        _digest_files(h, folder)
    except OSError:
        return None
    return h.hexdigest()[:40]


def path_for(owner: str, key: str, digest: str) -> Path:
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in f"{owner}.{key}")
    return cache_dir() / f"{safe}.{digest}.npy"


def load(path: Path) -> np.ndarray | None:
    """The cached array, or None (missing, unreadable or not an array: made again)."""
    try:
        arr = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError):
        return None
    if not isinstance(arr, np.ndarray):
        return None
    try:
        os.utime(path)  # least recently used goes first when the folder is full
    except OSError:
        pass
    return arr


def save(path: Path, arr: np.ndarray) -> None:
    """Write atomically; an unwritable cache logs once and is otherwise ignored."""
    global _warned_unwritable
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(tmp, "wb") as f:
            np.save(f, np.ascontiguousarray(arr), allow_pickle=False)
        os.replace(tmp, path)
    except OSError as e:
        try:
            tmp.unlink(missing_ok=True)
        except OSError:
            pass
        if not _warned_unwritable:
            _warned_unwritable = True
            log.warning("texture cache %s not written: %s", path.parent, e.strerror or e)
        return
    prune()


def limit_bytes() -> int:
    try:
        mb = float(os.environ.get(LIMIT_ENV, DEFAULT_LIMIT_MB))
    except ValueError:
        mb = DEFAULT_LIMIT_MB
    return int(max(mb, 0.0) * 2**20)


def prune(limit: int | None = None) -> None:
    """Drop the least recently used entries until the folder is within ``limit`` bytes."""
    limit = limit_bytes() if limit is None else limit
    try:
        entries = [(e.stat().st_mtime, e.stat().st_size, Path(e.path))
                   for e in os.scandir(cache_dir()) if e.name.endswith(".npy")]
    except OSError:
        return
    total = sum(size for _, size, _ in entries)
    for _, size, path in sorted(entries):
        if total <= limit:
            break
        try:
            path.unlink()
            total -= size
        except OSError:
            pass


def cached_array(owner: str, key: str, kind: str, version: Hashable, mesh_key: str | None,
                 fn: Callable[[], Any], make: Callable[[], np.ndarray]) -> np.ndarray:
    """``make()`` (which calls and checks ``fn``), through the disk cache when ``fn`` can be
    keyed."""
    if limit_bytes() == 0:  # SHADERPLAY_TEXTURE_CACHE_MB=0: off
        return make()
    digest = entry_key(owner, key, kind, version, mesh_key, fn)
    if digest is None:
        return make()
    path = path_for(owner, key, digest)
    arr = load(path)
    if arr is not None:
        return arr
    arr = make()
    save(path, arr)
    return arr
