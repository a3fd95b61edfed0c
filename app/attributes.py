"""Extra vertex data an effect attaches to the current mesh (a baked AO value, a random seed per
vertex, a per-face id), bound by name in every program that declares the input.

:class:`MeshData` is what an effect sees of the mesh (``Effect.on_mesh(mesh)``,
``frame.mesh_data``, ``job.mesh`` of a bake). Per-vertex arrays ride along with the mesh's own
buffers; a per-face array is expanded to its face's three corners, and a program that declares
one draws from an unindexed copy of the mesh (three vertices a face), since one index cannot
address two values at a shared vertex.
"""

from __future__ import annotations

import hashlib
from typing import Any

from shaderplay.errors import EffectError
from shaderplay.lazynp import np
from shaderplay.meshes import Mesh

_BUILTIN = ("in_position", "in_normal", "in_uv")


def mesh_key(mesh: Mesh) -> str:
    """A content hash of the mesh's positions, normals, faces and UVs, cached on the mesh: the
    same mesh gives the same key every run (per-mesh resources, bake and texture cache keys)."""
    k = mesh._cache.get("key")
    if k is None:
        h = hashlib.sha256()
        uvs = () if mesh.uvs is None else (mesh.uvs,)
        for a in (mesh.positions, mesh.normals, mesh.faces, *uvs):
            a = np.ascontiguousarray(a)
            h.update(str((a.dtype.str, a.shape)).encode())
            h.update(a.tobytes())
        k = mesh._cache["key"] = h.hexdigest()[:32]
    return k


class AttributeStore:
    """One effect's extra attributes on one mesh, and their GPU buffers (made on first draw)."""

    def __init__(self, mesh: Mesh) -> None:
        self.mesh = mesh
        self.arrays: dict[str, tuple[str, np.ndarray]] = {}
        #: what each attribute was made from (a bake result, say), to skip re-uploads
        self.sources: dict[str, Any] = {}
        self.version = 0
        self._vbos: dict[tuple[str, bool], Any] = {}

    def set(self, name: str, array: Any, per: str = "vertex", source: Any = None) -> None:
        if not isinstance(name, str) or not name.isidentifier():
            raise EffectError(f"set_attribute: {name!r} is not a GLSL identifier")
        if name in _BUILTIN:
            raise EffectError(f"set_attribute: {name!r} is the mesh's own attribute; pick "
                              "another name (e.g. in_ao, in_seed)")
        if per not in ("vertex", "face"):
            raise EffectError(f"set_attribute({name!r}): per={per!r} is not 'vertex' or 'face'")
        a = np.asarray(array, dtype=np.float32)
        n = self.mesh.vertex_count if per == "vertex" else self.mesh.face_count
        if a.ndim == 1:
            a = a[:, None]
        if a.ndim != 2 or a.shape[0] != n or not 1 <= a.shape[1] <= 4:
            raise EffectError(f"set_attribute({name!r}, per={per!r}): expected shape ({n},) or "
                              f"({n}, 1..4) for this mesh ({self.mesh.vertex_count} vertices, "
                              f"{self.mesh.face_count} faces); got {np.shape(array)}")
        self.arrays[name] = (per, np.ascontiguousarray(a))
        self.sources[name] = source
        self._drop_vbos()
        self.version += 1

    def declared(self, program: Any) -> list[str]:
        return [n for n in self.arrays if n in program]

    def needs_unindexed(self, names: list[str]) -> bool:
        return any(self.arrays[n][0] == "face" for n in names)

    def vbo(self, ctx: Any, name: str, unindexed: bool) -> tuple[Any, str]:
        """The buffer of an attribute (own or extra) for indexed or unindexed drawing."""
        key = (name, unindexed)
        if key not in self._vbos:
            m = self.mesh
            if name in _BUILTIN:
                a = {"in_position": m.positions, "in_normal": m.normals,
                     "in_uv": m.uvs if m.uvs is not None else
                     np.zeros((m.vertex_count, 2), np.float32)}[name]
                per = "vertex"
            else:
                per, a = self.arrays[name]
            if unindexed:
                a = np.repeat(a, 3, axis=0) if per == "face" else a[m.faces.reshape(-1)]
            self._vbos[key] = ctx.buffer(np.ascontiguousarray(a, dtype=np.float32).tobytes())
        comps = {"in_position": 3, "in_normal": 3, "in_uv": 2}.get(name)
        if comps is None:
            comps = self.arrays[name][1].shape[1]
        return self._vbos[key], f"{comps}f"

    def _drop_vbos(self) -> None:
        for b in self._vbos.values():
            b.release()
        self._vbos.clear()

    def release(self) -> None:
        self._drop_vbos()
        self.arrays.clear()
        self.sources.clear()


class MeshData:
    """The current mesh as an effect sees it (CPU side), and where it attaches vertex data."""

    def __init__(self, mesh: Mesh, store: AttributeStore) -> None:
        self._mesh, self._store = mesh, store

    @property
    def name(self) -> str:
        return self._mesh.name

    @property
    def positions(self) -> np.ndarray:
        """(V, 3) float32 object-space positions (normalised into [-1, 1]³)."""
        return self._mesh.positions

    @property
    def normals(self) -> np.ndarray:
        """(V, 3) float32 unit vertex normals."""
        return self._mesh.normals

    @property
    def uvs(self) -> np.ndarray | None:
        """(V, 2) float32 texture coordinates, or None for a mesh without."""
        return self._mesh.uvs

    @property
    def faces(self) -> np.ndarray:
        """(F, 3) uint32 vertex indices, counter-clockwise seen from outside."""
        return self._mesh.faces

    @property
    def vertex_count(self) -> int:
        return self._mesh.vertex_count

    @property
    def face_count(self) -> int:
        return self._mesh.face_count

    @property
    def has_uvs(self) -> bool:
        return self._mesh.has_uvs

    @property
    def radius(self) -> float:
        return self._mesh.radius()

    @property
    def key(self) -> str:
        """A content hash of positions, normals and faces (the same mesh gives the same key
        every run)."""
        return mesh_key(self._mesh)

    def adjacency(self) -> np.ndarray:
        """(F, 6) GL_TRIANGLES_ADJACENCY indices (built once per mesh)."""
        return self._mesh.adjacency()

    def set_attribute(self, name: str, array: Any, per: str = "vertex") -> None:
        """Attach ``array`` ((V,) / (V, 1..4) per vertex, (F,) / (F, 1..4) per face) as the
        vertex input ``name`` of every program of this effect that declares it."""
        self._store.set(name, array, per)

    def attribute(self, name: str) -> np.ndarray | None:
        """An attached attribute's array, or None."""
        e = self._store.arrays.get(name)
        return None if e is None else e[1]
