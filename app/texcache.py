"""A disk cache for the arrays effects generate: ``texture_from_array(key, fn, cache=True)``.

An effect that builds a texture with numpy (fur's strand volume and its colour and comb fields:
~0.3 s of CPU) pays for it in every process that draws it: each ``shaderplay render``, each
gallery job, the window's start and every job of the reload helper (which loads the effect to
compile its shaders). With ``cache=True`` the array is kept in
``$XDG_CACHE_HOME/shaderplay/textures`` (``~/.cache`` by default) and read back in ~1 ms.

What makes an entry the same array:

* the effect's name, the texture's key, ``version``, and the mesh's content hash (positions,
  normals, faces, UVs) for a ``per_mesh`` texture;
* the generator's default arguments and the values its closure captured (``lambda: f(n)``);
* the source of every ``.py`` file in the folder of the module that defines the generator
  (the plugin's folder and its packages): an edit anywhere there makes a new entry. For a
  module this process imported, the source it was compiled from (shaderplay.registry records
  it), not the file as it is now, so an array made by code older than the file is never filed
  under the new source;
* the source of shaderplay itself (generators call its noise reference, say) and numpy's
  version.

Not cached at all, so never stale: a generator without Python code of its own (a
``functools.partial``, a builtin, a bound method: its object's state is not in the key); one
whose defaults, captured values or ``version`` are not plain values (None, bool, int, float,
str, bytes, and tuples, lists and dicts of them: an array's repr is abridged, an object's names
its address); a folder of over 200 ``.py`` files (a site-packages, not a plugin); and any
process in which shaderplay's own sources changed after it imported them. The generator must
depend on nothing else: not on files it reads (a texture from a file in the plugin folder is
watched and rebuilt by the host; don't cache it), not on random state without a fixed seed.

Entries are written atomically (a unique temporary file + rename); an unreadable entry is
generated again, an unwritable cache only logs once. The folder is kept under
``SHADERPLAY_TEXTURE_CACHE_MB`` (default 256; 0 turns the cache off) by dropping the least
recently used entries; an array larger than that is not written.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Hashable
from pathlib import Path
from typing import Any

from shaderplay import diskcache
from shaderplay.lazynp import np
from shaderplay.logs import log

#: format of the entries (bump when the key or the file layout changes)
FORMAT = 1
#: the folder's size limit in MiB unless SHADERPLAY_TEXTURE_CACHE_MB says otherwise
DEFAULT_LIMIT_MB = 256
LIMIT_ENV = "SHADERPLAY_TEXTURE_CACHE_MB"

#: a folder with more Python files than this is not a plugin's (site-packages): not cached
MAX_FILES = 200

_host_digest: str | None = None
_warned_unwritable = False


class _Unkeyable(Exception):
    """The generator's output depends on something the key cannot describe."""


def cache_dir() -> Path:
    """``$XDG_CACHE_HOME/shaderplay/textures`` (``~/.cache`` when XDG_CACHE_HOME is unset)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shaderplay" / "textures"


def _py_files(folder: Path) -> list[Path]:
    """The folder's regular ``.py`` files and those of its packages (subfolders with an
    ``__init__.py``); no hidden files (an editor's ``.#name.py`` lock link), no ``__pycache__``."""
    out: list[Path] = []
    stack = [folder]
    while stack:
        d = stack.pop()
        for e in sorted(os.scandir(d), key=lambda e: e.name):
            if e.name.startswith(".") or e.name == "__pycache__":
                continue
            if e.is_dir(follow_symlinks=False):
                if os.path.isfile(os.path.join(e.path, "__init__.py")):
                    stack.append(Path(e.path))
            elif e.name.endswith(".py") and e.is_file():
                out.append(Path(e.path))
        if len(out) > MAX_FILES:
            raise _Unkeyable(f"{folder} holds over {MAX_FILES} Python files")
    return sorted(out)


def _digest_files(h: Any, folder: Path, loaded: dict[str, str] | None = None,
                  files: list[Path] | None = None) -> None:
    """Each file's path and source into ``h``: for a module this process compiled, the digest of
    the source it ran (``loaded``), else the file's bytes now. ``files``: the folder's, if
    listed already."""
    for p in _py_files(folder) if files is None else files:
        h.update(str(p.relative_to(folder)).encode() + b"\0")
        digest = (loaded or {}).get(str(p.resolve()))
        h.update(digest.encode() if digest is not None else p.read_bytes())
        h.update(b"\0")


def host_digest() -> str | None:
    """A hash of shaderplay's own sources and numpy's version (once per process); None when a
    source changed after this process imported shaderplay (the code running is not the code on
    disk)."""
    global _host_digest
    if _host_digest is None:
        import shaderplay

        root = Path(__file__).resolve().parent
        h = hashlib.sha256(f"format {FORMAT} numpy {np.__version__}".encode())
        try:
            files = _py_files(root)
            if any(p.stat().st_mtime > shaderplay.IMPORTED_AT for p in files):
                _host_digest = ""
                return None
            _digest_files(h, root, files=files)
        except (OSError, _Unkeyable):
            _host_digest = ""
            return None
        _host_digest = h.hexdigest()
    return _host_digest or None


def _plain(v: Any) -> bool:
    if v is None or isinstance(v, bool | int | float | str | bytes):
        return True
    if isinstance(v, tuple | list):
        return all(_plain(x) for x in v)
    if isinstance(v, dict):
        return all(_plain(k) and _plain(x) for k, x in v.items())
    return False


def _captured(fn: Callable[[], Any]) -> str:
    """The generator's defaults and captured values (plain values only, else _Unkeyable)."""
    if getattr(fn, "__self__", None) is not None:
        raise _Unkeyable("a bound method: its object's state is not in the key")
    cells = []
    for c in getattr(fn, "__closure__", None) or ():
        try:
            cells.append(c.cell_contents)
        except ValueError:  # an empty cell
            cells.append(None)
    state = (getattr(fn, "__defaults__", None), getattr(fn, "__kwdefaults__", None),
             tuple(cells))
    if not _plain(state):
        raise _Unkeyable("its defaults or captured values are not plain values")
    return repr(state)


def code_folder(fn: Callable[[], Any]) -> Path | None:
    """The folder of the file that defines ``fn`` (None: no Python code of its own)."""
    code = getattr(fn, "__code__", None)
    if code is None or not code.co_filename or code.co_filename.startswith("<"):
        return None
    path = Path(code.co_filename)
    return path.parent if path.is_file() else None


def entry_key(owner: str, key: str, kind: str, version: Hashable, mesh_key: str | None,
              fn: Callable[[], Any]) -> str | None:
    """The cache key of one generated array, or None when ``fn`` can't be keyed."""
    folder = code_folder(fn)
    host = host_digest()
    if folder is None or host is None or not _plain(version):
        return None
    from shaderplay.registry import LOADED_SOURCES

    h = hashlib.sha256(host.encode())
    try:
        h.update(repr((owner, key, kind, repr(version), mesh_key, _captured(fn))).encode())
        _digest_files(h, folder, LOADED_SOURCES)
    except (OSError, _Unkeyable):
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
    diskcache.touch(path)
    return arr


def save(path: Path, arr: np.ndarray) -> None:
    """Write atomically; an unwritable cache logs once and is otherwise ignored."""
    global _warned_unwritable
    arr = np.ascontiguousarray(arr)
    limit = limit_bytes()
    if arr.dtype.kind not in "biuf" or arr.nbytes > limit:
        return  # not a texture's data (upload reports it), or more than the whole cache
    err = diskcache.write_atomic(path, lambda f: np.save(f, arr, allow_pickle=False))
    if err is not None:
        if not _warned_unwritable:
            _warned_unwritable = True
            log.warning("texture cache %s not written: %s", path.parent, err.strerror or err)
        return
    prune(limit)


def limit_bytes() -> int:
    return diskcache.limit_bytes(LIMIT_ENV, DEFAULT_LIMIT_MB)


def prune(limit: int | None = None) -> None:
    """Drop the least recently used entries until the folder is within ``limit`` bytes (and
    temporary files an interrupted write left over an hour ago)."""
    diskcache.prune(cache_dir(), (".npy", ".mips"), limit_bytes() if limit is None else limit)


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
