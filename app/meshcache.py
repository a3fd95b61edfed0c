"""A disk cache of loaded mesh files, so a process that draws a mesh file does not import trimesh.

``import trimesh`` costs over a second on the project's 2-core machines (scipy.spatial alone,
~0.6 s, parses hundreds of docstrings at import), more than a whole ``shaderplay render`` of a
built-in mesh. Each ``shaderplay render --mesh FILE``, each gallery or sweep job, the window's
start on a mesh file and every process of the reload helper paid it again for the same file.
After the first load, the finished mesh (normalised positions, normals, faces, UVs: what
:func:`shaderplay.meshes.load_mesh` returns) is kept in ``$XDG_CACHE_HOME/shaderplay/meshes``
(``~/.cache`` by default) and read back with numpy alone.

An entry is keyed by the file's bytes (not its name or time stamp), for an OBJ also the bytes of
the material libraries its ``mtllib`` lines name, by the source of ``meshes.py`` (the loader)
and by the installed trimesh (its ``__init__.py``'s size and time). Only formats that are one
file are cached (OBJ, PLY, STL, OFF); a glTF's buffers and a GLB's external images are other
files, so those always load through trimesh. A file that fails to load is not cached: its
message comes from trimesh each time.

Entries are written atomically (a unique temporary file + rename), an unreadable or inconsistent
entry is loaded again from the file, an unwritable cache logs once. The folder is kept under
``SHADERPLAY_MESH_CACHE_MB`` (default 256; 0 turns the cache off), least recently used out.
"""

from __future__ import annotations

import hashlib
import importlib.util
import logging
import os
import re
from pathlib import Path

import numpy as np
from shaderplay import diskcache

log = logging.getLogger("shaderplay")

#: layout of the entries (bump when the key or the arrays change)
FORMAT = 1
DEFAULT_LIMIT_MB = 256
LIMIT_ENV = "SHADERPLAY_MESH_CACHE_MB"
#: formats that are a single file (what the key can describe)
CACHED_SUFFIXES = (".obj", ".ply", ".stl", ".off")

_MTLLIB_RE = re.compile(rb"^[ \t]*mtllib[ \t]+(.+?)[ \t]*$", re.MULTILINE)
_loader_digest: str | None = None
_warned_unwritable = False


def cache_dir() -> Path:
    """``$XDG_CACHE_HOME/shaderplay/meshes`` (``~/.cache`` when XDG_CACHE_HOME is unset)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shaderplay" / "meshes"


def limit_bytes() -> int:
    return diskcache.limit_bytes(LIMIT_ENV, DEFAULT_LIMIT_MB)


def _loader() -> str:
    """The loader's source and the installed trimesh, without importing trimesh (once)."""
    global _loader_digest
    if _loader_digest is None:
        h = hashlib.blake2b(digest_size=16)
        h.update(f"format {FORMAT}\n".encode())
        h.update((Path(__file__).resolve().parent / "meshes.py").read_bytes())
        spec = importlib.util.find_spec("trimesh")
        if spec is not None and spec.origin:
            st = os.stat(spec.origin)
            h.update(f"trimesh {spec.origin} {st.st_size} {st.st_mtime_ns}".encode())
        _loader_digest = h.hexdigest()
    return _loader_digest


def key_for(path: Path, data: bytes) -> str | None:
    """The entry's key for the mesh file ``path`` holding ``data``; None: not cached."""
    if limit_bytes() == 0 or path.suffix.lower() not in CACHED_SUFFIXES:
        return None
    try:
        h = hashlib.blake2b(digest_size=20)
        h.update(_loader().encode())
        h.update(path.suffix.lower().encode())
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
        if path.suffix.lower() == ".obj":
            for m in _MTLLIB_RE.finditer(data):
                rest = m.group(1).decode("utf-8", "replace")
                # one name with spaces, or several names: each reading counts
                for name in dict.fromkeys([rest, *rest.split()]):
                    try:
                        h.update(b"mtllib " + (path.parent / name).read_bytes())
                    except OSError:
                        h.update(b"mtllib missing")
        return h.hexdigest()
    except (OSError, ValueError):
        return None


def _entry(key: str) -> Path:
    return cache_dir() / f"{key}.npz"


def load(key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None] | None:
    """(positions, normals, faces, uvs or None) of the entry, or None (missing, unreadable or
    inconsistent: loaded again from the file)."""
    path = _entry(key)
    try:
        with np.load(path, allow_pickle=False) as z:
            p, n, f = z["positions"], z["normals"], z["faces"]
            uv = z["uvs"] if "uvs" in z.files else None
    except (OSError, ValueError, KeyError, EOFError):
        return None
    except Exception:  # a truncated zip raises zipfile.BadZipFile and others
        return None
    ok = (p.dtype == np.float32 and p.ndim == 2 and p.shape[1] == 3 and len(p) > 0
          and n.dtype == np.float32 and n.shape == p.shape
          and f.dtype == np.uint32 and f.ndim == 2 and f.shape[1] == 3 and len(f) > 0
          and int(f.max()) < len(p)
          and (uv is None or (uv.dtype == np.float32 and uv.shape == (len(p), 2))))
    if not ok:
        return None
    diskcache.touch(path)
    return p, n, f, uv


def save(key: str, positions: np.ndarray, normals: np.ndarray, faces: np.ndarray,
         uvs: np.ndarray | None) -> None:
    """Write the entry atomically; an unwritable cache logs once and is otherwise ignored."""
    global _warned_unwritable
    arrays = {"positions": positions, "normals": normals, "faces": faces}
    if uvs is not None:
        arrays["uvs"] = uvs
    limit = limit_bytes()
    if sum(a.nbytes for a in arrays.values()) > limit:
        return
    path = _entry(key)
    err = diskcache.write_atomic(path, lambda fh: np.savez(fh, **arrays))
    if err is not None:
        if not _warned_unwritable:
            _warned_unwritable = True
            log.warning("mesh cache %s not written: %s", path.parent, err.strerror or err)
        return
    diskcache.prune(cache_dir(), ".npz", limit)
