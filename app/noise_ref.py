"""NumPy reference of the GLSL noise library in ``app/glsl/`` (hash, value, gradient, simplex, fBm).

Every function mirrors its GLSL namesake operation for operation: the integer hash is
bit-identical (uint32 wrap-around arithmetic), everything else is float32, so a GPU result and
this reference agree to ~1e-6. Points are arrays of shape ``(..., D)`` (``(...,)`` for 1D);
results have shape ``(...)`` (or ``(..., 1+D)`` for the ``*_grad`` functions).
"""

from __future__ import annotations

import numpy as np

F32 = np.float32
U32 = np.uint32

# --- constants shared with the GLSL files (keep in sync) ------------------------------------
#: value noise: Catmull-Rom weights sum to 1 but their absolute sum peaks at 1.25 (t = 0.5), so
#: the tensor product can overshoot by 1.25**D; the output is scaled by 1.25**-D, a hard bound.
VALUE_SCALE = {1: F32(0.8), 2: F32(0.64), 3: F32(0.512), 4: F32(0.4096)}
#: gradient noise with unit gradients peaks at sqrt(D)/2 (cell centre): scale by 2/sqrt(D).
GRADIENT_SCALE = {1: F32(2.0), 2: F32(1.41421356), 3: F32(1.15470054), 4: F32(1.0)}
#: simplex kernel radius squared (0.5 keeps every kernel inside its simplex: C^1 noise)
SIMPLEX_R2 = F32(0.5)
#: simplex scale = 1 / max over the simplex of sum_c (r2-|x_c|^2)^4 |x_c| (worst-case gradients)
SIMPLEX_SCALE = {2: F32(99.2), 3: F32(107.6), 4: F32(108.5)}
TWO_PI = F32(6.28318530718)
F2, G2 = F32(0.366025403784), F32(0.211324865405)
F3, G3 = F32(1.0 / 3.0), F32(1.0 / 6.0)
F4, G4 = F32(0.309016994375), F32(0.138196601125)
FBM_MAX_OCTAVES = 10
FBM_SHIFT = {
    2: np.array([19.19, 7.31], F32),
    3: np.array([19.19, 7.31, 13.73], F32),
    4: np.array([19.19, 7.31, 13.73, 3.17], F32),
}

NOISE_TYPES = {0: "value", 1: "gradient cubic", 2: "gradient quintic", 3: "simplex"}


# --- hash ----------------------------------------------------------------------------------
def _u(a: np.ndarray) -> np.ndarray:
    return np.asarray(a).astype(U32, copy=False)


def pcg3d(v: np.ndarray) -> np.ndarray:
    """pcg3d (Jarzynski & Olano 2020) on uint32 arrays of shape (..., 3)."""
    v = _u(v)
    x = v[..., 0] * U32(1664525) + U32(1013904223)
    y = v[..., 1] * U32(1664525) + U32(1013904223)
    z = v[..., 2] * U32(1664525) + U32(1013904223)
    x = x + y * z
    y = y + z * x
    z = z + x * y
    x ^= x >> U32(16)
    y ^= y >> U32(16)
    z ^= z >> U32(16)
    x = x + y * z
    y = y + z * x
    z = z + x * y
    return np.stack([x, y, z], axis=-1)


def pcg4d(v: np.ndarray) -> np.ndarray:
    """pcg4d (Jarzynski & Olano 2020) on uint32 arrays of shape (..., 4)."""
    v = _u(v)
    x, y, z, w = (v[..., k] * U32(1664525) + U32(1013904223) for k in range(4))
    x = x + y * w
    y = y + z * x
    z = z + x * y
    w = w + y * z
    x ^= x >> U32(16)
    y ^= y >> U32(16)
    z ^= z >> U32(16)
    w ^= w >> U32(16)
    x = x + y * w
    y = y + z * x
    z = z + x * y
    w = w + y * z
    return np.stack([x, y, z, w], axis=-1)


def hash_to_float(x: np.ndarray) -> np.ndarray:
    """uint32 -> float32 in [0, 1) from the top 24 bits (exact)."""
    return (_u(x) >> U32(8)).astype(F32) * F32(1.0 / 16777216.0)


def hash_to_snorm(x: np.ndarray) -> np.ndarray:
    """uint32 -> float32 in [-1, 1) from the top 24 bits (exact)."""
    return (_u(x) >> U32(8)).astype(F32) * F32(1.0 / 8388608.0) - F32(1.0)


def pcg3d_1d(x: np.ndarray) -> np.ndarray:
    """1D hash built on pcg3d: ``pcg3d(uvec3(x, 0, 0)).x``."""
    x = _u(x)
    z = np.zeros_like(x)
    return pcg3d(np.stack([x, z, z], axis=-1))[..., 0]


def pcg3d_2d(v: np.ndarray) -> np.ndarray:
    """2D hash built on pcg3d: ``pcg3d(uvec3(v, 0)).xy``."""
    v = _u(v)
    return pcg3d(np.concatenate([v, np.zeros_like(v[..., :1])], axis=-1))[..., :2]


def hash_lattice(c: np.ndarray, dim: int) -> np.ndarray:
    """Hash of integer lattice cells (int32 array (..., dim), or (...) for dim 1) -> uint32 (..., 3|4)."""
    u = np.asarray(c).astype(np.int32).view(U32)
    if dim == 1:
        z = np.zeros_like(u)
        return pcg3d(np.stack([u, z, z], axis=-1))
    if dim == 2:
        return pcg3d(np.concatenate([u, np.zeros_like(u[..., :1])], axis=-1))
    if dim == 3:
        return pcg3d(u)
    return pcg4d(u)


def _split(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    p = np.asarray(p, F32)
    i = np.floor(p)
    return p, i, p - i


# --- value noise ---------------------------------------------------------------------------
def catmull_rom_weights(t: np.ndarray) -> np.ndarray:
    """Catmull-Rom weights of the 4 lattice values around t in [0,1) -> (..., 4)."""
    t = np.asarray(t, F32)
    t2 = t * t
    t3 = t2 * t
    h = F32(0.5)
    return np.stack(
        [
            h * (-t3 + F32(2) * t2 - t),
            h * (F32(3) * t3 - F32(5) * t2 + F32(2)),
            h * (F32(-3) * t3 + F32(4) * t2 + t),
            h * (t3 - t2),
        ],
        axis=-1,
    )


def value_noise(p: np.ndarray, dim: int) -> np.ndarray:
    """Value noise, Catmull-Rom interpolation of 4 hashed lattice values per axis, in [-1, 1]."""
    p, i, f = _split(p)
    if dim == 1:
        i, f = i[..., None], f[..., None]
    c = i.astype(np.int32)
    w = [catmull_rom_weights(f[..., a]) for a in range(dim)]

    def lat(off: tuple[int, ...]) -> np.ndarray:
        cc = c + np.array(off, np.int32)
        return hash_to_snorm(hash_lattice(cc if dim > 1 else cc[..., 0], dim)[..., 0])

    def rec(axis: int, off: tuple[int, ...]) -> np.ndarray:
        # innermost axis 0 (x): dot(wx, v) in the order x0..x3; then y, z, w outward
        if axis < 0:
            return lat(off)
        acc = None
        for k in range(4):
            o = list(off)
            o[axis] = k - 1
            term = w[axis][..., k] * rec(axis - 1, tuple(o))
            acc = term if acc is None else acc + term
        return acc

    return (rec(dim - 1, (0,) * dim) * VALUE_SCALE[dim]).astype(F32)


# --- gradient noise ------------------------------------------------------------------------
def fade(t: np.ndarray, blend: int) -> np.ndarray:
    """blend 0: cubic 3t^2-2t^3 (C1); blend 1: quintic 6t^5-15t^4+10t^3 (C2)."""
    t = np.asarray(t, F32)
    if blend == 0:
        return t * t * (F32(3) - F32(2) * t)
    return t * t * t * (t * (t * F32(6) - F32(15)) + F32(10))


def mix(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    """GLSL mix."""
    return a * (F32(1) - t) + b * t


def grad1(h: np.ndarray) -> np.ndarray:
    """Scalar gradient in [-1, 1) from one hash word."""
    return hash_to_snorm(h[..., 0])


def grad2(h: np.ndarray) -> np.ndarray:
    """Unit 2D gradient at a uniformly random angle from one hash word."""
    a = hash_to_float(h[..., 0]) * TWO_PI
    return np.stack([np.cos(a), np.sin(a)], axis=-1).astype(F32)


def _normalize(v: np.ndarray) -> np.ndarray:
    d = np.maximum(np.sum(v * v, axis=-1, dtype=F32), F32(1e-30))
    return (v * (F32(1) / np.sqrt(d))[..., None]).astype(F32)


def grad3(h: np.ndarray) -> np.ndarray:
    """Unit 3D gradient: normalised hashed point of the cube [-1,1)^3."""
    return _normalize(hash_to_snorm(h[..., :3]))


def grad4(h: np.ndarray) -> np.ndarray:
    """Unit 4D gradient: normalised hashed point of the cube [-1,1)^4."""
    return _normalize(hash_to_snorm(h[..., :4]))


_GRADS = {1: grad1, 2: grad2, 3: grad3, 4: grad4}


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    acc = a[..., 0] * b[..., 0]
    for k in range(1, a.shape[-1]):
        acc = acc + a[..., k] * b[..., k]
    return acc


def gradient_noise(p: np.ndarray, dim: int, blend: int = 1) -> np.ndarray:
    """Perlin-style gradient noise, unit hashed gradients, 0 at lattice points, in [-1, 1]."""
    p, i, f = _split(p)
    if dim == 1:
        c = i.astype(np.int32)
        g0 = grad1(hash_lattice(c, 1))
        g1 = grad1(hash_lattice(c + 1, 1))
        u = fade(f, blend)
        return (mix(g0 * f, g1 * (f - F32(1)), u) * GRADIENT_SCALE[1]).astype(F32)
    c = i.astype(np.int32)
    u = fade(f, blend)
    vals = []
    for k in range(1 << dim):
        o = np.array([(k >> a) & 1 for a in range(dim)], np.int32)
        g = _GRADS[dim](hash_lattice(c + o, dim))
        vals.append(_dot(g, f - o.astype(F32)))
    for a in range(dim):  # reduce along x, then y, ...
        vals = [mix(vals[2 * j], vals[2 * j + 1], u[..., a]) for j in range(len(vals) // 2)]
    return (vals[0] * GRADIENT_SCALE[dim]).astype(F32)


# --- simplex noise -------------------------------------------------------------------------
def _simplex_corners(
    p: np.ndarray, dim: int
) -> tuple[np.ndarray, list[np.ndarray], list[np.ndarray]]:
    """Skewed cell (float), corner offsets (int lattice) and corner-relative positions."""
    p = np.asarray(p, F32)
    F, G = {2: (F2, G2), 3: (F3, G3), 4: (F4, G4)}[dim]
    s = np.floor(p + (_dot(p, np.ones(dim, F32)) * F)[..., None])
    x0 = p - s + (_dot(s, np.ones(dim, F32)) * G)[..., None]
    if dim == 2:
        i1 = np.where(
            (x0[..., 0] > x0[..., 1])[..., None], np.array([1, 0], F32), np.array([0, 1], F32)
        ).astype(F32)
        offs = [np.zeros_like(x0), i1, np.ones_like(x0)]
    elif dim == 3:
        g = (x0 >= x0[..., [1, 2, 0]]).astype(F32)  # (x>=y, y>=z, z>x): the strict z>x
        g[..., 2] = x0[..., 2] > x0[..., 0]  # breaks the x=y=z tie (else i1 = 0, degenerate)
        lz = (F32(1) - g)[..., [2, 0, 1]]  # l.zxy
        offs = [np.zeros_like(x0), np.minimum(g, lz), np.maximum(g, lz), np.ones_like(x0)]
    else:
        # rank[k] = number of components that x0[k] beats (ties go to the lower index)
        x, y, z, w = (x0[..., k] for k in range(4))
        gxy, gxz, gxw = (x >= y), (x >= z), (x >= w)
        gyz, gyw, gzw = (y >= z), (y >= w), (z >= w)
        rank = np.stack(
            [
                gxy.astype(F32) + gxz + gxw,
                (~gxy).astype(F32) + gyz + gyw,
                (~gxz).astype(F32) + (~gyz) + gzw,
                (~gxw).astype(F32) + (~gyw) + (~gzw),
            ],
            axis=-1,
        ).astype(F32)
        offs = [np.zeros_like(x0)]
        for k in (3, 2, 1):
            offs.append(np.clip(rank - F32(k - 1), F32(0), F32(1)))
        offs.append(np.ones_like(x0))
    xs = [x0 - o + F32(k) * G for k, o in enumerate(offs)]
    xs[0] = x0
    return s, offs, xs


def _simplex(p: np.ndarray, dim: int, with_grad: bool) -> np.ndarray:
    s, offs, xs = _simplex_corners(p, dim)
    c = s.astype(np.int32)
    n = None
    grad = None
    for o, x in zip(offs, xs, strict=True):
        g = _GRADS[dim](hash_lattice(c + o.astype(np.int32), dim))
        m = np.maximum(SIMPLEX_R2 - _dot(x, x), F32(0))
        m2 = m * m
        m4 = m2 * m2
        gx = _dot(g, x)
        term = m4 * gx
        n = term if n is None else n + term
        if with_grad:
            gt = m4[..., None] * g - (F32(8) * m2 * m * gx)[..., None] * x
            grad = gt if grad is None else grad + gt
    k = SIMPLEX_SCALE[dim]
    if not with_grad:
        return (n * k).astype(F32)
    return np.concatenate([(n * k)[..., None], grad * k], axis=-1).astype(F32)


def simplex_noise(p: np.ndarray, dim: int) -> np.ndarray:
    """Simplex noise 2D-4D with hashed unit gradients, in [-1, 1]."""
    return _simplex(p, dim, False)


def simplex_noise_grad(p: np.ndarray, dim: int) -> np.ndarray:
    """Simplex noise 2D/3D and its analytic gradient: (..., 1+dim) = (value, d/dx, d/dy[, d/dz])."""
    return _simplex(p, dim, True)


# --- fBm -----------------------------------------------------------------------------------
def noise_by_type(p: np.ndarray, dim: int, type_: int) -> np.ndarray:
    """0 value, 1 gradient cubic, 2 gradient quintic, 3 simplex."""
    if type_ == 0:
        return value_noise(p, dim)
    if type_ in (1, 2):
        return gradient_noise(p, dim, type_ - 1)
    return simplex_noise(p, dim)


def _octaves(
    p: np.ndarray, dim: int, type_: int, octaves: int, gain: float, lacunarity: float, turb: bool
) -> np.ndarray:
    p = np.asarray(p, F32)
    total = np.zeros(p.shape[:-1], F32)
    amp, norm = F32(1), F32(0)
    for _ in range(min(int(octaves), FBM_MAX_OCTAVES)):
        n = noise_by_type(p, dim, type_)
        total = total + amp * (np.abs(n) if turb else n)
        norm = norm + amp
        amp = amp * F32(gain)
        p = p * F32(lacunarity) + FBM_SHIFT[dim]
    return (total / norm).astype(F32) if norm > 0 else total


def fbm(
    p: np.ndarray,
    dim: int,
    type_: int,
    octaves: int = 6,
    gain: float = 0.5,
    lacunarity: float = 2.0,
) -> np.ndarray:
    """Fractal Brownian motion: sum gain^k noise(lacunarity^k p + shift_k) / sum gain^k."""
    return _octaves(p, dim, type_, octaves, gain, lacunarity, False)


def turbulence(
    p: np.ndarray,
    dim: int,
    type_: int,
    octaves: int = 6,
    gain: float = 0.5,
    lacunarity: float = 2.0,
) -> np.ndarray:
    """Like fbm but summing |noise|; in [0, 1]."""
    return _octaves(p, dim, type_, octaves, gain, lacunarity, True)
