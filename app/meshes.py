"""Meshes: built-in shapes made here, any file trimesh reads (kept in the mesh cache after its
first load: shaderplay.meshcache), normalised to unit size.

Every mesh is centred on its bounding box and scaled so the longest side of that box is 2
(it fits in [-1, 1]^3), gets vertex normals when it has none, and keeps its UVs if it has them.
Positions stay in object space: procedural textures (brick, noise) are functions of them.
"""

from __future__ import annotations

import math
from array import array
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

from shaderplay import meshcache
from shaderplay.errors import MeshError, interrupt_count, reraise_swallowed_interrupt
from shaderplay.lazynp import np
from shaderplay.paths import ASSETS_DIR

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".glb", ".gltf")


class _Packed(NamedTuple):
    """An array as raw little-endian bytes (from the mesh cache): ``dtype`` and columns."""

    data: bytes
    dtype: str
    width: int


class _MeshArray:
    """A :class:`Mesh` array: a numpy array, or :class:`_Packed` bytes made into one the first
    time it is read (a render that only uploads the bytes never imports numpy)."""

    def __init__(self, optional: bool = False) -> None:
        self.optional = optional

    def __set_name__(self, owner: type, name: str) -> None:
        self.slot = "_" + name

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            if self.optional:
                return None  # the dataclass field's default
            raise AttributeError(self.slot[1:])  # a required field: no default
        v = obj.__dict__[self.slot]
        if type(v) is _Packed:
            v = obj.__dict__[self.slot] = \
                np.frombuffer(v.data, v.dtype).reshape(-1, v.width).copy()
        return v

    def __set__(self, obj: Any, value: Any) -> None:
        obj.__dict__[self.slot] = value


#: each array's dtype and columns as uploaded and cached
_LAYOUT = {"positions": ("<f4", 3), "normals": ("<f4", 3), "faces": ("<u4", 3),
           "uvs": ("<f4", 2)}


@dataclass
class Mesh:
    """Indexed triangles: float32 positions/normals (N,3), uvs (N,2) or None, uint32 faces (M,3)."""

    name: str
    positions: np.ndarray = _MeshArray()
    normals: np.ndarray = _MeshArray()
    faces: np.ndarray = _MeshArray()
    uvs: np.ndarray | None = _MeshArray(optional=True)
    source: str = "built-in"
    _cache: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_entry(cls, name: str, e: meshcache.Entry, source: str = "built-in") -> Mesh:
        """A mesh of a mesh-cache entry, its arrays kept as bytes until read."""
        uvs = _Packed(e.uvs, "<f4", 2) if e.uvs is not None else None
        positions = _Packed(e.positions, "<f4", 3)
        return cls(name, positions, _Packed(e.normals, "<f4", 3), _Packed(e.indices, "<u4", 3),
                   uvs, source, {"radius": e.radius, "bounds": e.bounds, "_of": positions})

    @property
    def packed(self) -> bool:
        """Whether the positions are still the mesh cache's bytes (nothing has read or replaced
        them): the radius and bounds that came with the entry are theirs."""
        return type(self.__dict__["_positions"]) is _Packed

    def raw(self, name: str) -> bytes | None:
        """The bytes of array ``name`` as the GPU takes them (float32; faces uint32), without
        numpy for a mesh read from the cache; None for the UVs of a mesh without them."""
        v = self.__dict__["_" + name]
        if v is None or type(v) is _Packed:
            return None if v is None else v.data
        return np.ascontiguousarray(v, _LAYOUT[name][0]).tobytes()

    def _rows(self, name: str) -> int:
        v = self.__dict__["_" + name]
        return len(v.data) // (4 * v.width) if type(v) is _Packed else len(v)

    @property
    def has_uvs(self) -> bool:
        return self.__dict__["_uvs"] is not None

    @property
    def vertex_count(self) -> int:
        return self._rows("positions")

    @property
    def face_count(self) -> int:
        return self._rows("faces")

    def radius(self) -> float:
        """Bounding-sphere radius around the origin (for framing the camera); computed once for
        the positions array (again when it is replaced)."""
        return self._derived("radius", lambda: _radius(self.positions))

    def _derived(self, key: str, make: Any) -> Any:
        self._forget_if_moved()
        v = self._cache.get(key)
        if v is None:
            v = make()
            self._forget_if_moved()  # reading the positions may turn the bytes into an array
            self._cache[key] = v
        return v

    def _forget_if_moved(self) -> None:
        """Drop the radius and bounds made of positions other than the current ones."""
        c, src = self._cache, self.__dict__["_positions"]
        if c.get("_of") is not src:
            c.pop("radius", None)
            c.pop("bounds", None)
            c["_of"] = src

    def position_triples(self) -> Any:
        """The positions as (x, y, z) tuples of floats (without numpy for a mesh read from the
        cache)."""
        v = self.__dict__["_positions"]
        if type(v) is not _Packed:
            return map(tuple, np.asarray(v, np.float64).tolist())
        a = array("f", v.data)
        return zip(a[0::3], a[1::3], a[2::3], strict=True)

    def bounds(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """The bounding box's low and high corners; computed once for the positions array."""
        def make() -> tuple[tuple[float, ...], tuple[float, ...]]:
            p = self.positions
            return (tuple(float(x) for x in p.min(0)), tuple(float(x) for x in p.max(0)))

        return self._derived("bounds", make)

    def adjacency(self) -> np.ndarray:
        """GL_TRIANGLES_ADJACENCY indices (M, 6), built once per mesh and cached."""
        if "adjacency" not in self._cache:
            from shaderplay.topology import adjacency_indices
            self._cache["adjacency"] = adjacency_indices(self.faces, self.positions)
        return self._cache["adjacency"]


def _radius(positions: np.ndarray) -> float:
    return float(np.sqrt((positions.astype(np.float64) ** 2).sum(1).max()))


def _finish(name: str, positions, faces, normals=None, uvs=None, source="built-in",
            normalise=True) -> Mesh:
    f = np.ascontiguousarray(faces, dtype=np.uint32)
    if normalise:  # centred and scaled in float64 first: a model far from the origin (world or
        # CAD coordinates: float32 steps are 1/16 near 1e6) keeps its detail
        p = np.ascontiguousarray(normalise_positions(np.asarray(positions, dtype=np.float64)))
    else:
        p = np.ascontiguousarray(positions, dtype=np.float32)
    n = (np.ascontiguousarray(normals, dtype=np.float32) if normals is not None
         else vertex_normals(p, f))
    uv = np.ascontiguousarray(uvs, dtype=np.float32) if uvs is not None else None
    return Mesh(name, p, n, f, uv, source)


def normalise_positions(p: np.ndarray) -> np.ndarray:
    """Centre the bounding box on the origin and scale its longest side to 2."""
    lo, hi = p.min(0).astype(np.float64), p.max(0).astype(np.float64)
    extent = float((hi - lo).max())
    if not math.isfinite(extent) or extent <= 0:
        raise MeshError("mesh has zero size (all vertices at one point).")
    return ((p - (lo + hi) / 2) * (2.0 / extent)).astype(np.float32)


def vertex_normals(p: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals."""
    tri = p[f].astype(np.float64)
    fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n = np.zeros((len(p), 3))
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.where(length > 1e-20, n / np.maximum(length, 1e-30), [0.0, 0.0, 1.0])
    return n.astype(np.float32)


# --- built-in shapes ---------------------------------------------------------------------

def _grid_faces(rows: int, cols: int) -> np.ndarray:
    """Two CCW triangles per cell of a (rows+1) x (cols+1) vertex grid."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (r * (cols + 1) + c).ravel()
    b, d = a + 1, a + cols + 1
    return np.stack([np.stack([a, b, d + 1], 1), np.stack([a, d + 1, d], 1)], 1).reshape(-1, 3)


def sphere(rows: int = 48, cols: int = 96) -> Mesh:
    """UV sphere (radius 1) with a seam at u = 0/1 and UVs (u around, v up)."""
    v, u = np.meshgrid(np.linspace(0, 1, rows + 1), np.linspace(0, 1, cols + 1), indexing="ij")
    theta, phi = u * 2 * np.pi, v * np.pi
    p = np.stack([np.sin(phi) * np.cos(theta), -np.cos(phi), -np.sin(phi) * np.sin(theta)], -1)
    # seam copies and poles bit-identical, so topology welds them (closed for silhouettes)
    p[:, -1] = p[:, 0]
    p[0], p[-1] = (0.0, -1.0, 0.0), (0.0, 1.0, 0.0)
    p = p.reshape(-1, 3)
    uv = np.stack([u, v], -1).reshape(-1, 2)
    f = _grid_faces(rows, cols)
    f = f[~_degenerate(p, f)]
    return _finish("sphere", p, f, normals=p, uvs=uv, normalise=False)


def torus(rows: int = 48, cols: int = 96, minor: float = 0.4) -> Mesh:
    """Torus around the y axis (major radius 1, minor radius ``minor``), normalised."""
    v, u = np.meshgrid(np.linspace(0, 1, rows + 1), np.linspace(0, 1, cols + 1), indexing="ij")
    theta, phi = u * 2 * np.pi, v * 2 * np.pi
    n = np.stack([np.cos(phi) * np.cos(theta), np.sin(phi), -np.cos(phi) * np.sin(theta)], -1)
    centre = np.stack([np.cos(theta), np.zeros_like(theta), -np.sin(theta)], -1)
    p = centre + minor * n
    for a in (p, n):  # seam copies bit-identical, so topology welds them
        a[:, -1] = a[:, 0]
        a[-1] = a[0]
    f = _grid_faces(rows, cols)
    return _finish("torus", p.reshape(-1, 3), f, normals=n.reshape(-1, 3),
                   uvs=np.stack([u, v], -1).reshape(-1, 2))


def cube(divisions: int = 8) -> Mesh:
    """Cube [-1,1]^3 with flat normals and per-face UVs; each face a subdivided grid."""
    ps, ns, uvs, fs = [], [], [], []
    axes = [(0, 1, 2), (0, 2, 1), (1, 2, 0)]
    k = divisions
    g = np.linspace(-1, 1, k + 1)
    a, b = np.meshgrid(g, g, indexing="ij")
    uv = np.stack([(b.ravel() + 1) / 2, (a.ravel() + 1) / 2], 1)
    for (i, j, n_ax) in axes:
        for sign in (1.0, -1.0):
            p = np.zeros(((k + 1) ** 2, 3))
            p[:, i], p[:, j], p[:, n_ax] = b.ravel(), a.ravel(), sign
            nrm = np.zeros_like(p)
            nrm[:, n_ax] = sign
            f = _grid_faces(k, k)
            tri = p[f]
            fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
            if (fn[:, n_ax] * sign < 0).any():
                f = f[:, ::-1]
            fs.append(f + sum(len(q) for q in ps))
            ps.append(p)
            ns.append(nrm)
            uvs.append(uv)
    return _finish("cube", np.concatenate(ps), np.concatenate(fs), normals=np.concatenate(ns),
                   uvs=np.concatenate(uvs), normalise=False)


def plane(divisions: int = 16) -> Mesh:
    """Square [-1,1]^2 in the z = 0 plane facing +z, UVs over [0,1]^2."""
    g = np.linspace(-1, 1, divisions + 1)
    y, x = np.meshgrid(g, g, indexing="ij")
    p = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], 1)
    n = np.tile([0.0, 0.0, 1.0], (len(p), 1))
    uv = np.stack([(x.ravel() + 1) / 2, (y.ravel() + 1) / 2], 1)
    f = _grid_faces(divisions, divisions)[:, [0, 2, 1]]
    f = np.where(np.cross(*(p[f][:, 1:] - p[f][:, :1]).transpose(1, 0, 2))[:, 2:3] < 0,
                 f[:, [0, 2, 1]], f)
    return _finish("plane", p, f, normals=n, uvs=uv, normalise=False)


# --- scenes with an exact ambient-occlusion answer (y up) ---------------------------------------

def _quad_grid(origin, du, dv, nu: int, nv: int, normal) -> tuple[np.ndarray, ...]:
    """A grid of (nu+1) x (nv+1) vertices origin + i/nu du + j/nv dv, wound towards ``normal``."""
    i, j = np.meshgrid(np.linspace(0, 1, nu + 1), np.linspace(0, 1, nv + 1), indexing="ij")
    p = (np.asarray(origin, float) + i.ravel()[:, None] * np.asarray(du, float)
         + j.ravel()[:, None] * np.asarray(dv, float))
    f = _grid_faces(nu, nv)
    fn = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
    if (fn @ np.asarray(normal, float)).mean() < 0:
        f = f[:, ::-1]
    uv = np.stack([i.ravel(), j.ravel()], 1)
    return p, f, np.tile(np.asarray(normal, float), (len(p), 1)), uv


def _scene(name: str, parts, probe) -> tuple[Mesh, int]:
    """Concatenate (p, f, n, uv) parts, normalise like every mesh; the vertex at ``probe``."""
    ps, fs, ns, uvs, k = [], [], [], [], 0
    for p, f, n, uv in parts:
        ps.append(p), fs.append(f + k), ns.append(n), uvs.append(uv)
        k += len(p)
    p = np.concatenate(ps)
    idx = int(np.argmin(np.linalg.norm(p - np.asarray(probe, float), axis=1)))
    return _finish(name, p, np.concatenate(fs), normals=np.concatenate(ns),
                   uvs=np.concatenate(uvs)), idx


#: the probe gap (wall-foot, box-corner): the probe vertex sits this far from each wall, so its
#: rays start off the wall; relative to the walls' size 4 it leaves a horizon band of 1% open
_GAP = 0.04


def sphere_floor() -> Mesh:
    """A floor (y = 0, 4 x 4) under a sphere of radius 0.5 centred 1 above its middle vertex:
    there A = 1 - (R/d)^2 = 0.75 (see :func:`ao_probe`)."""
    return _sphere_floor()[0]


def _sphere_floor() -> tuple[Mesh, int]:
    floor = _quad_grid((-2, 0, 2), (4, 0, 0), (0, 0, -4), 32, 32, (0, 1, 0))
    s = sphere(32, 64)
    ball = (s.positions.astype(float) * 0.5 + (0, 1.0, 0), s.faces, s.normals.astype(float),
            s.uvs.astype(float))
    return _scene("sphere-floor", [floor, ball], (0, 0, 0))


def wall_foot() -> Mesh:
    """A floor (x in [gap, 4], z in [-4, 4]) meeting a wall (x = 0, 4 high, 8 wide): at the
    floor's vertex nearest the wall's foot A = 0.5 (see :func:`ao_probe`)."""
    return _wall_foot()[0]


def _wall_foot() -> tuple[Mesh, int]:
    floor = _quad_grid((_GAP, 0, 4), (4 - _GAP, 0, 0), (0, 0, -8), 25, 32, (0, 1, 0))
    wall = _quad_grid((0, 0, -4), (0, 4, 0), (0, 0, 8), 16, 32, (1, 0, 0))
    return _scene("wall-foot", [floor, wall], (_GAP, 0, 0))


def box_corner() -> Mesh:
    """The inside corner of a cube: a floor and two walls (4 x 4 each) meeting at the origin;
    at the floor's vertex nearest the corner A = 0.25 (see :func:`ao_probe`)."""
    return _box_corner()[0]


def _box_corner() -> tuple[Mesh, int]:
    floor = _quad_grid((_GAP, 0, _GAP), (4 - _GAP, 0, 0), (0, 0, 4 - _GAP), 25, 25, (0, 1, 0))
    wx = _quad_grid((0, 0, 0), (0, 4, 0), (0, 0, 4), 16, 16, (1, 0, 0))
    wz = _quad_grid((0, 0, 0), (4, 0, 0), (0, 4, 0), 16, 16, (0, 0, 1))
    return _scene("box-corner", [floor, wx, wz], (_GAP, 0, _GAP))


def ao_probe(name: str) -> tuple[Mesh, int, float, float]:
    """(mesh, probe vertex, exact ambient occlusion there, feeler length in mesh units) of the
    analytic AO scenes: ``plane`` (A = 1), ``sphere-floor`` (1 - (R/d)^2 = 0.75),
    ``wall-foot`` (0.5) and ``box-corner`` (0.25). The feeler is as long as the walls (the
    answer assumes infinite walls); the probes' gap to the walls opens a horizon band of
    ~0.6% of the cosine-weighted hemisphere per wall (within the tests' 0.02)."""
    if name == "plane":
        m = plane()
        return m, int(np.argmin(np.linalg.norm(m.positions, axis=1))), 1.0, 100.0
    build, exact = {"sphere-floor": (_sphere_floor, 0.75), "wall-foot": (_wall_foot, 0.5),
                    "box-corner": (_box_corner, 0.25)}[name]
    m, idx = build()
    scale = 2.0 / 8.0 if name == "wall-foot" else 2.0 / 4.0  # what normalising did
    return m, idx, exact, 4.0 * scale * (1.0 if name != "sphere-floor" else 25.0)


def _degenerate(p: np.ndarray, f: np.ndarray) -> np.ndarray:
    tri = p[f]
    return np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1) < 1e-12


BUILTIN_MESHES = {"sphere": sphere, "torus": torus, "cube": cube, "plane": plane,
                  "sphere-floor": sphere_floor, "wall-foot": wall_foot, "box-corner": box_corner}
DEFAULT_MESH = "sphere"


def asset_meshes() -> dict[str, Path]:
    """Mesh files shipped in assets/meshes (name -> path)."""
    d = ASSETS_DIR / "meshes"
    return {p.stem: p for p in sorted(d.glob("*")) if p.suffix.lower() in MESH_SUFFIXES} \
        if d.is_dir() else {}


def mesh_names() -> list[str]:
    return [*BUILTIN_MESHES, *asset_meshes()]


def builtin_mesh(name: str) -> Mesh:
    """A built-in mesh, read back from the mesh cache after its first making (no numpy import
    for a process that only draws it)."""
    key = meshcache.builtin_key(name)
    hit = meshcache.load(key) if key is not None else None
    if hit is not None:
        return Mesh.from_entry(name, hit)
    mesh = BUILTIN_MESHES[name]()
    if key is not None:
        meshcache.save(key, mesh.positions, mesh.normals, mesh.faces, mesh.uvs, mesh.radius(),
                       mesh.bounds(), quiet=True)
    return mesh


def get_mesh(name_or_path: str | Path) -> Mesh:
    """A built-in by name, an asset mesh by name, or any file trimesh reads."""
    s = str(name_or_path)
    if s in BUILTIN_MESHES:
        return builtin_mesh(s)
    assets = asset_meshes()
    if s in assets:
        return load_mesh(assets[s])
    p = Path(s).expanduser()
    if p.suffix == "" and not p.exists():
        raise MeshError(f"unknown mesh '{s}': built-in meshes are {', '.join(mesh_names())}; "
                        "or give a path to a mesh file (" + ", ".join(MESH_SUFFIXES) + ").")
    return load_mesh(p)


def load_mesh(path: Path) -> Mesh:
    """Load any mesh file trimesh reads; a scene is merged into one mesh."""
    path = Path(path)
    if not path.exists():
        raise MeshError(f"mesh file {path} does not exist.")
    if path.is_dir():
        raise MeshError(f"mesh path {path} is a directory, not a mesh file.")
    data = None
    try:
        size = path.stat().st_size
        if meshcache.cacheable(path, size):
            data = path.read_bytes()
        else:
            with open(path, "rb"):
                pass
    except OSError as e:
        raise MeshError(f"mesh file {path} cannot be read: {e.strerror}.") from None
    if size == 0 or data == b"":
        raise MeshError(f"mesh file {path} is empty.")
    # loaded before (these very bytes): no trimesh import, ~1 s on a 2-core machine
    key = meshcache.key_for(path, data) if data is not None else None
    hit = meshcache.load(key) if key is not None else None
    if hit is not None:
        return Mesh.from_entry(path.stem, hit, source=str(path))
    # parsed from the bytes the key was made of (a save meanwhile cannot be filed under it)
    mesh = _load_with_trimesh(path, data if key is not None else None)
    if key is not None:
        meshcache.save(key, mesh.positions, mesh.normals, mesh.faces, mesh.uvs, mesh.radius(),
                       mesh.bounds())
    return mesh


def _load_with_trimesh(path: Path, data: bytes | None = None) -> Mesh:
    before = interrupt_count()
    from shaderplay import logs

    logs.get()  # configured before trimesh logs anything
    import trimesh  # lazy: only when a file is loaded (and not found in the mesh cache)

    try:
        if data is not None:  # a file that is the whole mesh (meshcache.key_for)
            import io

            loaded = trimesh.load(io.BytesIO(data), file_type=path.suffix.lower().lstrip("."),
                                  process=False, force=None)
        else:
            loaded = trimesh.load(str(path), process=False, force=None)
    except Exception as e:  # trimesh raises many types for corrupt files
        reraise_swallowed_interrupt(before)
        raise MeshError(f"mesh file {path} could not be read as a mesh: {e}".rstrip(".") + ".") \
            from None
    # trimesh imports its optional dependencies under `except BaseException`: a Ctrl+C there
    # is caught and forgotten (the render went on to the end and exited 0)
    reraise_swallowed_interrupt(before)
    if isinstance(loaded, trimesh.Scene):
        geoms = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)] \
            if hasattr(loaded, "dump") else []
        if not geoms:
            raise MeshError(f"mesh file {path} holds no triangle meshes.")
        loaded = trimesh.util.concatenate(geoms) if len(geoms) > 1 else geoms[0]
    if not isinstance(loaded, trimesh.Trimesh):
        raise MeshError(f"mesh file {path} has no faces (it holds a {type(loaded).__name__}: "
                        "points or lines cannot be shaded).")
    v = np.asarray(loaded.vertices, dtype=np.float64)
    f = np.asarray(loaded.faces, dtype=np.int64)
    if len(f) == 0 or len(v) == 0:
        raise MeshError(f"mesh file {path} has no faces.")
    if not np.isfinite(v).all():
        bad = int((~np.isfinite(v)).any(1).sum())
        raise MeshError(f"mesh file {path} has {bad} vert{'ex' if bad == 1 else 'ices'} with NaN "
                        "or infinite coordinates.")
    if f.min() < 0 or f.max() >= len(v):
        raise MeshError(f"mesh file {path} has faces referring to vertices that do not exist.")
    uvs = None
    visual = getattr(loaded, "visual", None)
    if visual is not None and getattr(visual, "kind", None) == "texture":
        uv = getattr(visual, "uv", None)
        if uv is not None and len(uv) == len(v):
            uvs = np.asarray(uv, dtype=np.float32)
    normals = None
    if "vertex_normals" in loaded._cache.cache or getattr(loaded, "_vertex_normals", None) is not None:
        vn = np.asarray(loaded.vertex_normals, dtype=np.float64)
        if vn.shape == v.shape and np.isfinite(vn).all() and (np.abs(vn).sum(1) > 0).all():
            normals = vn / np.linalg.norm(vn, axis=1, keepdims=True)
    try:
        return _finish(path.stem, v, f, normals=normals, uvs=uvs, source=str(path))
    except MeshError as e:  # zero size: say which file
        raise MeshError(f"mesh file {path}: {e}") from None
