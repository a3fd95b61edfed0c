"""Generate the gloss maps in assets/textures/gloss/ (run: python assets/make_textures.py).

All maps are 8-bit greyscale *data* (the specular coefficient r_s in [0, 1], linear, not sRGB),
deterministic (fixed seeds), 256x256 and tileable so they repeat cleanly over UV seams.
"""

from pathlib import Path

import numpy as np
from PIL import Image

OUT = Path(__file__).resolve().parent / "textures" / "gloss"
N = 256


def tileable_noise(seed: int, cells: int) -> np.ndarray:
    """Smooth periodic noise in [0, 1]: random lattice, cubic-smoothed bilinear interpolation."""
    rng = np.random.default_rng(seed)
    lat = rng.random((cells, cells))
    x = np.arange(N) * cells / N
    i = np.floor(x).astype(int)
    f = x - i
    f = f * f * (3 - 2 * f)
    i0, i1 = i % cells, (i + 1) % cells
    a = lat[np.ix_(i0, i0)] * (1 - f)[None, :] + lat[np.ix_(i0, i1)] * f[None, :]
    b = lat[np.ix_(i1, i0)] * (1 - f)[None, :] + lat[np.ix_(i1, i1)] * f[None, :]
    return a * (1 - f)[:, None] + b * f[:, None]


def maps() -> dict[str, np.ndarray]:
    y, x = np.mgrid[0:N, 0:N] / N
    out = {}
    out["stripes"] = (np.sin(2 * np.pi * 8 * x) > 0).astype(float) * 0.9 + 0.05
    out["checker"] = ((np.floor(x * 8) + np.floor(y * 8)) % 2) * 0.95 + 0.05
    splotch = sum(tileable_noise(s, c) / k for s, c, k in ((1, 4, 1), (2, 8, 2), (3, 16, 4)))
    splotch = (splotch - splotch.min()) / np.ptp(splotch)
    out["splotches"] = np.clip((splotch - 0.35) * 3.0, 0, 1)
    rng = np.random.default_rng(7)
    scratches = np.full((N, N), 0.85)
    for _ in range(60):  # dull scratches on a glossy surface
        y0, x0, ang = rng.random() * N, rng.random() * N, rng.random() * np.pi
        t = np.linspace(-40, 40, 400)
        xs = ((x0 + t * np.cos(ang)) % N).astype(int)
        ys = ((y0 + t * np.sin(ang)) % N).astype(int)
        scratches[ys, xs] = 0.1
    out["scratches"] = scratches
    for name, v in (("constant-white", 1.0), ("constant-grey", 128 / 255), ("constant-black", 0.0)):
        out[name] = np.full((N, N), v)
    return out


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, a in maps().items():
        Image.fromarray((np.clip(a, 0, 1) * 255 + 0.5).astype(np.uint8), "L").save(OUT / f"{name}.png")
        print(OUT / f"{name}.png")


if __name__ == "__main__":
    main()
