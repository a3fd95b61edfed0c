"""A disk cache of loaded mesh files, so a process that draws a mesh file does not import trimesh.

``import trimesh`` costs over a second on the project's 2-core machines (scipy.spatial alone,
~0.6 s, parses hundreds of docstrings at import), more than a whole ``shaderplay render`` of a
built-in mesh. Each ``shaderplay render --mesh FILE``, each gallery or sweep job, the window's
start on a mesh file and every process of the reload helper paid it again for the same file.
After the first load, the finished mesh (normalised positions, normals, faces, UVs: what
:func:`shaderplay.meshes.load_mesh` returns) is kept in ``$XDG_CACHE_HOME/shaderplay/meshes``
(``~/.cache`` by default) and read back without importing numpy either (the arrays as raw bytes, made into numpy arrays
only when something reads them). Built-in meshes are kept too (``builtin_key``): made once
with numpy, then read back.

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
``SHADERPLAY_MESH_CACHE_MB`` (default 256; 0 turns the cache off, for built-in meshes too), least recently used out.
"""

from __future__ import annotations

import hashlib
import os
import struct
from pathlib import Path
from typing import NamedTuple

from shaderplay import diskcache
from shaderplay.lazynp import np
from shaderplay.logs import log

#: layout of the entries (bump when the key or the arrays change)
FORMAT = 2
SUFFIX = ".mesh"
#: an entry (diskcache.pack_entry): a header (magic, vertex count, face count, flags (1: UVs),
#: bounding radius, bounding box: low corner, high corner), the digest, the arrays (positions,
#: normals, faces, UVs)
_MAGIC = b"SPMESH2\0"
_HEAD = struct.Struct("<8sIIId6d")
#: FORMAT 1's entries (numpy .npz files): pruned with the new ones, never read
_OLD_SUFFIX = ".npz"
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


def builtin_key(name: str) -> str | None:
    """The entry's key for the built-in mesh ``name`` (made by numpy in meshes.py: keyed by
    that source and numpy's version); None when the cache is off."""
    if limit_bytes() <= 0:
        return None
    global _builtin_digest
    if _builtin_digest is None:
        h = hashlib.blake2b(digest_size=16)
        h.update(f"format {FORMAT}\n".encode())
        h.update((Path(__file__).resolve().parent / "meshes.py").read_bytes())
        h.update(diskcache.library("numpy", "numpy").encode())
        _builtin_digest = h.hexdigest()
    return hashlib.blake2b(f"built-in {name} {_builtin_digest}".encode(),
                           digest_size=20).hexdigest()


_builtin_digest: str | None = None


def _entry(key: str) -> Path:
    return cache_dir() / f"{key}{SUFFIX}"


class Entry(NamedTuple):
    """A cached mesh as stored: little-endian float32 positions and normals (3 a vertex),
    uint32 faces (3 a face), float32 UVs (2 a vertex) or None, and the bounding radius."""

    vertices: int
    faces: int
    positions: bytes
    normals: bytes
    indices: bytes
    uvs: bytes | None
    radius: float
    bounds: tuple[tuple[float, float, float], tuple[float, float, float]]


def load(key: str) -> Entry | None:
    """The entry, or None (missing, unreadable or inconsistent: loaded again from the file).
    Read without numpy: the bytes go to the GPU as they are."""
    path = _entry(key)
    got = diskcache.read_entry(path, _MAGIC, _HEAD)
    if got is None:
        return None  # missing, truncated, overwritten or written by something else
    (_, n, m, flags, radius, *box), body = got
    has_uvs = bool(flags & 1)
    parts = diskcache.split(body, (12 * n, 12 * n, 12 * m, 8 * n if has_uvs else 0)) \
        if n > 0 and m > 0 else None
    if parts is None:
        return None
    diskcache.touch(path)
    return Entry(n, m, parts[0], parts[1], parts[2], parts[3] if has_uvs else None, radius,
                 (tuple(box[:3]), tuple(box[3:])))


def save(key: str, positions: np.ndarray, normals: np.ndarray, faces: np.ndarray,
         uvs: np.ndarray | None, radius: float,
         bounds: tuple[tuple[float, float, float], tuple[float, float, float]],
         quiet: bool = False) -> None:
    """Write the entry atomically; an unwritable cache logs once (``quiet``: not at all, for a
    built-in mesh, made again in no time) and is otherwise ignored.
    The arrays must fit together (as :func:`shaderplay.meshes.Mesh` holds them): faces index
    the vertices, normals and UVs have a row a vertex."""
    global _warned_unwritable
    n, m = len(positions), len(faces)
    if not (n > 0 and m > 0 and normals.shape == (n, 3) and faces.shape == (m, 3)
            and int(faces.max()) < n and (uvs is None or uvs.shape == (n, 2))):
        return
    arrays = [np.ascontiguousarray(positions, "<f4"), np.ascontiguousarray(normals, "<f4"),
              np.ascontiguousarray(faces, "<u4")]
    if uvs is not None:
        arrays.append(np.ascontiguousarray(uvs, "<f4"))
    body = b"".join(a.tobytes() for a in arrays)
    limit = limit_bytes()
    if len(body) > limit:
        return
    head = _HEAD.pack(_MAGIC, n, m, 1 if uvs is not None else 0, float(radius),
                      *map(float, (*bounds[0], *bounds[1])))
    path = _entry(key)
    entry = diskcache.pack_entry(head, body)
    err = diskcache.write_atomic(path, lambda fh: fh.write(entry))
    if err is not None:
        if not _warned_unwritable and not quiet:
            _warned_unwritable = True
            log.warning("mesh cache %s not written: %s", path.parent, err.strerror or err)
        return
    diskcache.prune(cache_dir(), (SUFFIX, _OLD_SUFFIX), limit)
