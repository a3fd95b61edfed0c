"""The fur effect's textures, made in numpy with the project's noise reference (noise_ref).

The lecture's "more tricks" slide asks for three: the strand *distribution* (a noise texture),
the hair *colour*, and the hair *angle and length* (a combing direction and a length map).
Here they are all 3D and live in object space, so the fur needs no UVs (the bunny has none):

* :func:`strand_texture` — tiled (``repeat``) 3D texture of strands, one per cell of
  ``CELL``³ texels at a random point: a cone-like profile ``R = 1 - d / R_MAX`` (d: distance
  to the strand's centre), plus that strand's id (density cull), relative length and tint. A surface cuts each cell's sphere in a
  disc; at shell height ``h`` (0 root .. 1 tip) the strand covers the points where
  ``R > 1 - t (1 - (h / length)^2)`` (t = thickness): its radius shrinks to zero at the tip.
* :func:`fin_texture` — the same strands laid side by side along a fin (u = along the edge).
* :func:`color_texture` / :func:`comb_texture` — smooth fields over the mesh's bounding box
  [-1, 1]^3 (``clamp``): a colour pattern, and a combing direction + length multiplier.

:func:`strand_coverage` is the CPU reference of the shell shader's alpha test (the tests
compare it with the GPU's coverage per shell).
"""

from __future__ import annotations

import numpy as np
from shaderplay import noise_ref as nr

#: texels per strand cell along each axis (the shader derives cells from this too)
CELL = 8
#: strand texture size per axis (CELL * cells per tile)
STRAND_SIZE = 64
#: radius of a strand's profile sphere (cell units)
R_MAX = 0.5
#: jitter of a fin strand inside its cell (cell units, +-) and its profile's half-width: fin
#: strands never overlap
JITTER = 0.06
FIN_R_MAX = 0.5 - JITTER
#: strand length range (relative to the fur length)
MIN_LENGTH = 0.6
#: fin texture: strands along the edge
FIN_STRANDS = 64
#: size of the smooth colour / comb fields per axis
FIELD_SIZE = 32


def _cell_values(cells: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Two independent triples of uniform floats in [0, 1) per integer cell (..., D)."""
    c = np.asarray(cells, np.int32)
    pad = np.zeros(c.shape[:-1] + (3 - c.shape[-1],), np.int32)
    c3 = np.concatenate([c, pad], axis=-1) if pad.size else c
    a = nr.hash_to_float(nr.hash_lattice(c3 + np.int32(seed * 7919), 3))
    b = nr.hash_to_float(nr.hash_lattice(c3 + np.int32(seed * 7919 + 104729), 3))
    return a, b


def _to_u8(x: np.ndarray) -> np.ndarray:
    return np.clip(np.rint(np.asarray(x, np.float64) * 255.0), 0, 255).astype(np.uint8)


def _strand_ids(b: np.ndarray) -> np.ndarray:
    """Strand id in 0..254 (as k/255, so that density 1.0 keeps every strand: id < 1)."""
    return np.minimum(np.floor(b[..., 0] * 255.0), 254.0) / 255.0


def strand_texture(size: int = STRAND_SIZE, seed: int = 0) -> np.ndarray:
    """(size, size, size, 4) uint8: R profile, G id, B length, A tint. Tiles seamlessly.

    One strand per cell at a uniformly random point of the cell (a jittered grid: no lattice
    planes, so a surface through the volume sees no bands); each texel keeps the highest
    profile of the strands of its own and the 26 neighbouring cells, and that strand's id,
    length and tint (the first of equal ones, in the order of ``np.ndindex(3, 3, 3)``).

    The texels are grouped by their home cell ((n, CELL) per axis), so each neighbour offset
    is one broadcast over the whole volume -- 0.08 s, where gathering each texel's neighbour
    took 0.74 s in every process that drew fur (the same bytes)."""
    n = size // CELL
    c = np.arange(n)
    cz, cy, cx = np.meshgrid(c, c, c, indexing="ij")
    cells = np.stack([cx, cy, cz], axis=-1)                 # (n, n, n, 3) x, y, z
    a, b = _cell_values(cells, seed)
    centre = cells + a                                      # strand centres, cell units
    axis = ((np.arange(size) + 0.5) / CELL).reshape(n, CELL)  # texel centres in cell units
    # texel coordinates, indexed [home z, sub z, home y, sub y, home x, sub x]
    px = axis[None, None, None, None, :, :]
    py = axis[None, None, :, :, None, None]
    pz = axis[:, :, None, None, None, None]
    blocked = (n, CELL, n, CELL, n, CELL)
    best = np.zeros(blocked)
    owner = np.zeros(blocked, np.int64)                     # the strand's cell, z * n^2 + y * n + x
    flat = np.arange(n ** 3).reshape(n, n, n)
    home = np.arange(n)
    for off in np.ndindex(3, 3, 3):
        ci = [home + (o - 1) for o in off]                  # neighbour cell per axis x, y, z
        wrapped = [i % n for i in ci]                       # periodic: the tile repeats
        sel = np.ix_(wrapped[2], wrapped[1], wrapped[0])
        cen = centre[sel]                                   # per home cell (z, y, x)
        dx = px - (cen[..., 0] + (ci[0] - wrapped[0])[None, None, :])[:, None, :, None, :, None]
        dy = py - (cen[..., 1] + (ci[1] - wrapped[1])[None, :, None])[:, None, :, None, :, None]
        dz = pz - (cen[..., 2] + (ci[2] - wrapped[2])[:, None, None])[:, None, :, None, :, None]
        prof = 1.0 - np.sqrt(dx * dx + dy * dy + dz * dz) / R_MAX
        better = prof > best
        best = np.where(better, prof, best)
        owner = np.where(better, flat[sel][:, None, :, None, :, None], owner)
    best = best.reshape(size, size, size)
    bb = b.reshape(-1, 3)[owner.reshape(size, size, size)]
    out = np.empty((size, size, size, 4), np.uint8)
    out[..., 0] = _to_u8(best)
    out[..., 1] = _to_u8(_strand_ids(bb))
    out[..., 2] = _to_u8(MIN_LENGTH + (1.0 - MIN_LENGTH) * bb[..., 1])
    out[..., 3] = _to_u8(bb[..., 2])
    return out


def fin_texture(strands: int = FIN_STRANDS, seed: int = 1) -> np.ndarray:
    """(1, strands * CELL, 4) uint8, like :func:`strand_texture` in 1D (u along the edge)."""
    w = strands * CELL
    u = (np.arange(w) + 0.5) / CELL
    ci = np.floor(u).astype(np.int64)
    a, b = _cell_values(np.stack([np.arange(strands), np.zeros(strands, np.int64)], -1), seed)
    centre = np.arange(strands) + 0.5 + (a[:, 0] - 0.5) * (2.0 * JITTER)
    profile = np.maximum(0.0, 1.0 - np.abs(u - centre[ci]) / FIN_R_MAX)
    out = np.empty((1, w, 4), np.uint8)
    out[0, :, 0] = _to_u8(profile)
    out[0, :, 1] = _to_u8(_strand_ids(b[ci]))
    out[0, :, 2] = _to_u8(MIN_LENGTH + (1.0 - MIN_LENGTH) * b[ci, 1])
    out[0, :, 3] = _to_u8(b[ci, 2])
    return out


def _field_points(size: int) -> np.ndarray:
    """Object-space points (size, size, size, 3) at the texel centres of a [-1, 1]^3 field."""
    axis = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    z, y, x = np.meshgrid(axis, axis, axis, indexing="ij")
    return np.stack([x, y, z], axis=-1).astype(np.float32)


def color_texture(size: int = FIELD_SIZE) -> np.ndarray:
    """(size,)*3 + (4,) uint8 colour pattern (linear): soft darker patches and streaks.

    The shader mixes it in by ``color_variation`` (0: the root/tip colours alone)."""
    p = _field_points(size)
    patches = nr.fbm(p * np.float32(1.7), 3, 3, octaves=4)
    streaks = nr.fbm(p * np.float32([0.9, 4.0, 0.9]) + np.float32(5.3), 3, 3, octaves=3)
    t = np.clip(0.5 + 0.9 * patches + 0.35 * streaks, 0.0, 1.0)
    dark = np.array([0.38, 0.3, 0.24])
    light = np.array([1.0, 0.97, 0.93])
    rgb = dark + (light - dark) * t[..., None]
    out = np.empty(p.shape[:-1] + (4,), np.uint8)
    out[..., :3] = _to_u8(rgb)
    out[..., 3] = _to_u8(t)
    return out


def comb_texture(size: int = FIELD_SIZE) -> np.ndarray:
    """(size,)*3 + (4,) float16: RGB a combing direction (object space, unit), A a length
    multiplier in [0, 1]. The hair is combed down and back with a noisy swirl; the shader
    projects the direction onto the surface's tangent plane."""
    p = _field_points(size)
    swirl = np.stack([nr.fbm(p * np.float32(1.3) + np.float32(k * 11.7), 3, 3, octaves=3)
                      for k in range(3)], axis=-1)
    d = np.array([0.0, -0.8, -0.6], np.float32) + 1.4 * swirl
    d /= np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-6)
    length = np.clip(0.65 + 0.9 * nr.fbm(p * np.float32(2.1) + np.float32(3.1), 3, 3,
                                         octaves=3), 0.0, 1.0)
    out = np.empty(p.shape[:-1] + (4,), np.float16)
    out[..., :3] = d
    out[..., 3] = length
    return out


# --------------------------------------------------------------------------- CPU reference


def sample_trilinear(tex: np.ndarray, uvw: np.ndarray) -> np.ndarray:
    """GL ``texture()`` of a normalised uint8 3D texture (L, H, W, C) with repeat and linear
    filtering at points uvw (..., 3) = (u, v, w) (texel centres at (i + 0.5) / size)."""
    t = tex.astype(np.float64) / 255.0
    size = np.array([tex.shape[2], tex.shape[1], tex.shape[0]], np.float64)
    x = np.asarray(uvw, np.float64) * size - 0.5
    i0 = np.floor(x).astype(np.int64)
    f = x - i0
    out = 0.0
    for dz in (0, 1):
        for dy in (0, 1):
            for dx in (0, 1):
                ix = (i0[..., 0] + dx) % tex.shape[2]
                iy = (i0[..., 1] + dy) % tex.shape[1]
                iz = (i0[..., 2] + dz) % tex.shape[0]
                wgt = (np.where(dx, f[..., 0], 1 - f[..., 0]) * np.where(dy, f[..., 1], 1 - f[..., 1])
                       * np.where(dz, f[..., 2], 1 - f[..., 2]))
                out = out + wgt[..., None] * t[iz, iy, ix]
    return out


def fetch_cell(tex: np.ndarray, uvw: np.ndarray) -> np.ndarray:
    """``texelFetch`` of the texel containing each point (repeat), normalised floats."""
    size = np.array([tex.shape[2], tex.shape[1], tex.shape[0]])
    i = np.floor(np.asarray(uvw, np.float64) * size).astype(np.int64) % size
    return tex[i[..., 2], i[..., 1], i[..., 0]].astype(np.float64) / 255.0


def strand_coverage(tex: np.ndarray, uvw: np.ndarray, h: float, thickness: float,
                    density: float) -> np.ndarray:
    """Boolean (...): does a strand cover these texture points at shell height h?

    The shader's test (fur_shade.glsl, fur_coverage > 0.5): the strand survives
    the density cut (id < density), is longer than h, and its profile exceeds the thinning
    threshold ``1 - t (1 - (h / length)^2)``."""
    profile = sample_trilinear(tex[..., :1], uvw)[..., 0]
    cell = fetch_cell(tex, uvw)
    ident, length = cell[..., 1], cell[..., 2]
    thr = 1.0 - thickness * (1.0 - (h / length) ** 2)
    return (ident < density) & (h < length) & (profile > thr)
