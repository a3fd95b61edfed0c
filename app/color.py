"""sRGB <-> linear conversions (IEC 61966-2-1), shared by the CPU side and the tests.

Colour parameters are sRGB (what a colour picker shows); lighting happens in linear light;
the final image is encoded to sRGB exactly once, by the host's present pass (app/glsl/present.frag;
present_ms.frag for a multisampled output, resolving it in the same pass).
"""

from __future__ import annotations

from shaderplay.lazynp import np


def srgb_to_linear(c: float) -> float:
    """Decode one sRGB component in [0, 1] to linear light."""
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def srgb_to_linear_np(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    return np.where(a <= 0.04045, a / 12.92, ((a + 0.055) / 1.055) ** 2.4)


def linear_to_srgb_np(a: np.ndarray) -> np.ndarray:
    a = np.clip(np.asarray(a, dtype=np.float64), 0.0, 1.0)
    return np.where(a <= 0.0031308, a * 12.92, 1.055 * a ** (1 / 2.4) - 0.055)
