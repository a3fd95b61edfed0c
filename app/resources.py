"""GPU resources an effect makes from Python data, owned by the host.

An effect asks for a texture or buffer by *key* and description (Godot's RIDs, bgfx handles);
the host creates it once, re-uploads it only when the effect's ``version`` changes, and releases
it on reload, effect switch and (for ``per_mesh`` resources) mesh change. Effects never create
or release GL objects themselves, so nothing leaks however often a plugin is reloaded.

Array conventions: row 0 of an array is texel row 0 (v = 0), GL order, nothing flipped.
``uint8`` → normalised 8-bit, ``uint16`` → normalised 16-bit (all 65,536 levels),
``float16`` → half float, ``float32`` → float.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass
from typing import Any

from shaderplay.errors import EffectError
from shaderplay.lazynp import np

KINDS = ("2d", "2d_array", "3d", "cube")
#: by ``dtype.str`` (native little-endian; a byte-swapped array is refused, as before)
_DTYPES = {"|u1": "f1", "<u2": "nu2", "<f2": "f2", "<f4": "f4"}
_WRAPS = ("repeat", "clamp", "mirror")

#: an array, or a function making it (called only when the resource is not cached)
ArrayData = "np.ndarray | Callable[[], np.ndarray]"


@dataclass(frozen=True)
class Sampler:
    """How a texture is sampled: wrap (one mode, or one per axis), filter, mipmaps, anisotropy.

    ``anisotropy`` > 1 is honoured where the driver has it; on llvmpipe it multiplies a
    frame's cost several times, so the default is off.
    """

    wrap: str | tuple[str, ...] = "repeat"
    filter: str = "linear"
    mipmaps: bool = False
    anisotropy: float = 1.0

    def __post_init__(self) -> None:
        for w in (self.wrap,) if isinstance(self.wrap, str) else self.wrap:
            if w not in _WRAPS:
                raise ValueError(f"Sampler wrap {w!r}: use one of {', '.join(_WRAPS)}")
        if self.filter not in ("linear", "nearest"):
            raise ValueError(f"Sampler filter {self.filter!r}: use 'linear' or 'nearest'")
        if not self.anisotropy >= 1.0:
            raise ValueError(f"Sampler anisotropy {self.anisotropy!r} must be >= 1")

    def apply(self, tex: Any, axes: int = 2, mipmaps_built: bool = False) -> None:
        """Set wrap, filter and anisotropy on ``tex``; with ``mipmaps``, build its mip levels
        on the GPU unless ``mipmaps_built`` (upload_texture builds them from the array)."""
        import moderngl

        wraps = (self.wrap,) * 3 if isinstance(self.wrap, str) else tuple(self.wrap) * 3
        # moderngl has repeat on/off per axis; mirrored repeat needs the GL enum on the object
        for attr, w in zip(("repeat_x", "repeat_y", "repeat_z")[:axes], wraps, strict=False):
            if hasattr(tex, attr):
                setattr(tex, attr, w != "clamp")
        if any(w == "mirror" for w in wraps[:axes]):
            _mirror(tex, [w == "mirror" for w in wraps[:axes]])
        lin = self.filter == "linear"
        if self.mipmaps:
            if not mipmaps_built:
                tex.build_mipmaps()
            tex.filter = ((moderngl.LINEAR_MIPMAP_LINEAR if lin else moderngl.NEAREST_MIPMAP_NEAREST),
                          moderngl.LINEAR if lin else moderngl.NEAREST)
        else:
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR) if lin else \
                (moderngl.NEAREST, moderngl.NEAREST)
        if self.anisotropy > 1.0 and hasattr(tex, "anisotropy"):
            tex.anisotropy = self.anisotropy


_GL_TARGETS = {"Texture": 0x0DE1, "TextureArray": 0x8C1A, "Texture3D": 0x806F,
               "TextureCube": 0x8513}


def _mirror(tex: Any, axes: list[bool]) -> None:
    """GL_MIRRORED_REPEAT on the chosen axes (moderngl only knows repeat and clamp)."""
    from shaderplay import glraw

    target = _GL_TARGETS[type(tex).__name__]
    tex.use(0)
    for pname, on in zip((0x2802, 0x2803, 0x8072), axes, strict=False):  # WRAP_S, _T, _R
        if on:
            glraw.gl().glTexParameteri(target, pname, 0x8370)


def _array(data: ArrayData, what: str) -> np.ndarray:
    arr = data() if callable(data) else data
    if not isinstance(arr, np.ndarray):
        raise EffectError(f"{what}: expected a numpy array, got {type(arr).__name__}")
    return arr


def upload_texture(ctx: Any, data: np.ndarray, kind: str, sampler: Sampler,
                   what: str = "texture", levels: list[np.ndarray] | None = None) -> Any:
    """A texture of ``kind`` from an array (see the module docstring for shapes and dtypes);
    ``levels``: its :func:`mip_chain`, when the caller made it already."""
    if kind not in KINDS:
        raise EffectError(f"{what}: kind {kind!r} is not one of {', '.join(KINDS)}")
    dt = _DTYPES.get(data.dtype.str)
    if dt is None:
        raise EffectError(f"{what}: dtype {data.dtype} is not supported; use uint8, uint16 "
                          "(both normalised to [0, 1]), float16 or float32")
    spatial = 2 if kind == "2d" else 3
    if data.ndim == spatial:
        data = data[..., None]
    if data.ndim != spatial + 1 or not 1 <= data.shape[-1] <= 4:
        shape = {"2d": "(H, W) or (H, W, C)", "2d_array": "(L, H, W) or (L, H, W, C)",
                 "3d": "(D, H, W) or (D, H, W, C)", "cube": "(6, S, S) or (6, S, S, C)"}[kind]
        raise EffectError(f"{what}: a {kind} texture takes an array of shape {shape} with "
                          f"C = 1..4 channels; got {data.shape}")
    comps = int(data.shape[-1])
    raw = np.ascontiguousarray(data).tobytes()
    if kind == "2d":
        h, w = data.shape[:2]
        tex = ctx.texture((w, h), comps, raw, dtype=dt)
    elif kind == "2d_array":
        n, h, w = data.shape[:3]
        tex = ctx.texture_array((w, h, n), comps, raw, dtype=dt)
    elif kind == "3d":
        d, h, w = data.shape[:3]
        tex = ctx.texture3d((w, h, d), comps, raw, dtype=dt)
    else:
        n, h, w = data.shape[:3]
        if n != 6 or h != w:
            raise EffectError(f"{what}: a cube map takes 6 square faces (+X -X +Y -Y +Z -Z); "
                              f"got {n} faces of {w}x{h}")
        tex = ctx.texture_cube((w, h), comps, raw, dtype=dt)
    built = sampler.mipmaps and _upload_mip_chain(tex, data, kind, levels)
    sampler.apply(tex, axes=3 if kind == "3d" else 2, mipmaps_built=built)
    return tex


def _halve(a: np.ndarray, axis: int) -> np.ndarray:
    """``a`` at half size along ``axis`` (size n -> max(1, n // 2), as GL's mip levels): a box
    filter, also for odd sizes (each output texel covers 2 + 1/m input texels, the edge texels
    weighted by their share), so every level keeps the mean of the level above."""
    n = a.shape[axis]
    if n == 1:
        return a
    m = n // 2
    take = lambda s: np.take(a, np.arange(s, s + 2 * m, 2), axis=axis)  # noqa: E731
    if n % 2 == 0:
        return 0.5 * (take(0) + take(1))
    shape = [1] * a.ndim
    shape[axis] = m
    j = np.arange(m, dtype=np.float32).reshape(shape)
    return ((m - j) * take(0) + m * take(1) + (j + 1) * take(2)) / np.float32(2 * m + 1)


def mip_chain(data: np.ndarray, kind: str) -> list[np.ndarray]:
    """Mip levels 1.. of a texture's array (its spatial axes halved until all are 1), in its own
    dtype; normalised integers rounded to nearest."""
    axes = {"2d": (0, 1), "2d_array": (1, 2), "3d": (0, 1, 2), "cube": (1, 2)}[kind]
    level = data.astype(np.float32)
    out = []
    while any(level.shape[ax] > 1 for ax in axes):
        for ax in axes:
            level = _halve(level, ax)
        if data.dtype.kind == "u":
            top = np.iinfo(data.dtype).max
            out.append(np.ascontiguousarray(np.clip(np.floor(level + 0.5), 0, top)
                                            .astype(data.dtype)))
        else:
            out.append(np.ascontiguousarray(level.astype(data.dtype)))
    return out


def _upload_mip_chain(tex: Any, data: np.ndarray, kind: str,
                      levels: list[np.ndarray] | None = None) -> bool:
    """The texture's mip levels from the array, on the CPU (True), else False: the GPU builds
    them (no raw GL here). A 1024^2 map's levels take ~3 ms; the GPU's first build in a process
    costs ~90 ms of llvmpipe JIT (its blitter's shader is not disk-cached)."""
    from shaderplay.glraw import GLRawError, upload_mip_levels

    try:
        upload_mip_levels(tex, mip_chain(data, kind) if levels is None else levels)
    except (GLRawError, OSError, AttributeError):
        return False
    return True


@dataclass
class _Entry:
    version: Hashable
    obj: Any
    mesh_key: str | None


class ResourceCache:
    """One effect's textures and buffers made from arrays, by key (and mesh for per-mesh ones)."""

    def __init__(self, ctx: Any, owner: str) -> None:
        self.ctx, self.owner = ctx, owner
        self._items: dict[tuple[str, str, str | None], _Entry] = {}

    def _get(self, kind: str, key: str, version: Hashable, mesh_key: str | None,
             make: Callable[[], Any]) -> Any:
        k = (kind, key, mesh_key)
        e = self._items.get(k)
        if e is not None and e.version == version:
            return e.obj
        obj = make()
        if e is not None:
            e.obj.release()
        self._items[k] = _Entry(version, obj, mesh_key)
        return obj

    def texture(self, key: str, data: ArrayData, kind: str, sampler: Sampler,
                version: Hashable, mesh_key: str | None, cache: bool = False) -> Any:
        what = f"effect '{self.owner}': texture_from_array({key!r})"

        def array() -> np.ndarray:
            if cache and callable(data):  # kept on disk between processes (shaderplay.texcache)
                from shaderplay import texcache

                return texcache.cached_array(self.owner, key, kind, version, mesh_key, data,
                                             lambda: _array(data, what))
            return _array(data, what)

        return self._get(f"tex:{kind}:{sampler!r}", key, version, mesh_key,
                         lambda: upload_texture(self.ctx, array(), kind, sampler, what))

    def buffer(self, key: str, data: ArrayData, version: Hashable, mesh_key: str | None) -> Any:
        what = f"effect '{self.owner}': buffer({key!r})"

        def make() -> Any:
            arr = np.ascontiguousarray(_array(data, what))
            return self.ctx.buffer(arr.tobytes() if arr.nbytes else b"\0" * 4)
        return self._get("buf", key, version, mesh_key, make)

    def release_mesh(self, mesh_key: str) -> None:
        """Drop the resources tied to one mesh (its data changed or it was unloaded)."""
        for k in [k for k, e in self._items.items() if e.mesh_key == mesh_key]:
            self._items.pop(k).obj.release()

    def release(self) -> None:
        for e in self._items.values():
            e.obj.release()
        self._items.clear()

    def __len__(self) -> int:
        return len(self._items)
