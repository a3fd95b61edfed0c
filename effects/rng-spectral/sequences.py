"""NumPy reference of sequences.glsl (bit-identical for RANDU, the rand() LCG and PCG)."""

from __future__ import annotations

import numpy as np
from shaderplay.noise_ref import pcg3d

MASK31 = np.uint64(0x7FFFFFFF)


def randu(n: int, seed: int = 0) -> np.ndarray:
    """x_0..x_{n-1} of RANDU, x_{k+1} = 65539 x_k mod 2^31, x_0 = 2 seed + 1 (uint32)."""
    out = np.empty(n, np.uint64)
    x = (2 * seed + 1) & 0x7FFFFFFF
    for k in range(n):
        out[k] = x
        x = (65539 * x) & 0x7FFFFFFF
    return out.astype(np.uint32)


def lcg(n: int, seed: int = 0) -> np.ndarray:
    """x_0..x_{n-1} of x_{k+1} = (1103515245 x_k + 12345) mod 2^31, x_0 = seed (uint32)."""
    out = np.empty(n, np.uint64)
    x = seed & 0x7FFFFFFF
    for k in range(n):
        out[k] = x
        x = (1103515245 * x + 12345) & 0x7FFFFFFF
    return out.astype(np.uint32)


def pcg(n: int, seed: int = 0) -> np.ndarray:
    """x_k = pcg3d(k, seed, 0).x for k < n (uint32)."""
    k = np.arange(n, dtype=np.uint32)
    v = np.stack([k, np.full(n, seed, np.uint32), np.zeros(n, np.uint32)], axis=-1)
    return pcg3d(v)[:, 0]


def sequence(generator: str, n: int, seed: int = 0) -> np.ndarray:
    """Raw states of one of the integer generators by name."""
    return {"randu": randu, "lcg": lcg, "pcg": pcg}[generator](n, seed)
