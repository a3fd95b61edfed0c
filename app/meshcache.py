"""A disk cache of loaded mesh files, so a process that draws a mesh file does not import trimesh.

``import trimesh`` costs over a second on the project's 2-core machines (scipy.spatial alone,
~0.6 s, parses hundreds of docstrings at import), more than a whole ``shaderplay render`` of a
built-in mesh. Each ``shaderplay render --mesh FILE``, each gallery or sweep job, the window's
start on a mesh file and every process of the reload helper paid it again for the same file.
After the first load, the finished mesh (normalised positions, normals, faces, UVs: what
:func:`shaderplay.meshes.load_mesh` returns) is kept in ``$XDG_CACHE_HOME/shaderplay/meshes``
(``~/.cache`` by default) and read back with numpy alone.

An entry is keyed by the file's bytes (not its name or time stamp; the mesh is parsed from
those very bytes, so a file saved again meanwhile cannot be filed under the old key), by the
source of ``meshes.py`` (the loader) and by the installed trimesh, numpy and Pillow (their
distributions' names and versions, and the size and time of trimesh's files that parse).
Only a file that is the whole mesh is cached: OBJ, PLY, STL, OFF, but not an OBJ that names a
material library (``mtllib``: its texture images can reorder the UVs when trimesh merges
materials) nor a PLY that names a texture file; glTF and GLB may keep buffers and images in
other files, so those always load through trimesh. Nor is a file larger than the cache, or one
that fails to load (its message comes from trimesh each time).

Entries are written atomically (a unique temporary file + rename), an unreadable or inconsistent
entry is loaded again from the file, an unwritable cache logs once. The folder is kept under
``SHADERPLAY_MESH_CACHE_MB`` (default 256; 0 turns the cache off), least recently used out.
"""

from __future__ import annotations

import hashlib
import logging
import os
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

_loader_digest: str | None = None
_warned_unwritable = False


def cache_dir() -> Path:
    """``$XDG_CACHE_HOME/shaderplay/meshes`` (``~/.cache`` when XDG_CACHE_HOME is unset)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shaderplay" / "meshes"


def limit_bytes() -> int:
    return diskcache.limit_bytes(LIMIT_ENV, DEFAULT_LIMIT_MB)


def _loader() -> str:
    """The loader's source and the libraries it uses, without importing them (once)."""
    global _loader_digest
    if _loader_digest is None:
        h = hashlib.blake2b(digest_size=16)
        h.update(f"format {FORMAT}\n".encode())
        h.update((Path(__file__).resolve().parent / "meshes.py").read_bytes())
        h.update(diskcache.library("trimesh", "trimesh", ("__init__.py", "exchange/*.py",
                                                          "util.py", "base.py",
                                                          "visual/*.py")).encode())
        h.update(diskcache.library("numpy", "numpy").encode())
        h.update(diskcache.library("PIL", "pillow").encode())
        _loader_digest = h.hexdigest()
    return _loader_digest


def cacheable(path: Path, size: int) -> bool:
    """Whether a file of this name and size may be cached at all (before reading it)."""
    limit = limit_bytes()
    return limit > 0 and size <= limit and path.suffix.lower() in CACHED_SUFFIXES


def key_for(path: Path, data: bytes) -> str | None:
    """The entry's key for the mesh file ``path`` holding ``data``; None: not cached (the
    cache is off, the format is not cached, or the file names other files it depends on)."""
    suffix = path.suffix.lower()
    if not cacheable(path, len(data)):
        return None
    if (suffix == ".obj" and b"mtllib" in data) or (suffix == ".ply" and b"TextureFile" in data):
        return None
    h = hashlib.blake2b(digest_size=20)
    h.update(_loader().encode())
    h.update(suffix.encode())
    h.update(len(data).to_bytes(8, "little"))
    h.update(data)
    return h.hexdigest()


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
