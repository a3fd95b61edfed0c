"""Generate the 16-bit height maps in assets/textures/displacement/ (run:
python assets/make_heightmaps.py).

Height maps are 16-bit greyscale *data* (h in [0, 1], linear), deterministic and tileable.
Smooth slopes need more than 8 bits: an 8-bit map of a gentle dune terraces into visible steps
once a displacement effect scales it up, so these keep all 65,536 levels.
"""

from pathlib import Path

import numpy as np
from PIL import Image

OUT = Path(__file__).resolve().parent / "textures" / "displacement"
N = 256


def periodic_noise(seed: int, cells: int) -> np.ndarray:
    """Smooth tileable noise in [0, 1]: a random lattice, quintic-smoothed bilinear blend."""
    rng = np.random.default_rng(seed)
    lat = rng.random((cells, cells))
    x = np.arange(N) * cells / N
    i = np.floor(x).astype(int)
    f = x - i
    f = f * f * f * (f * (f * 6 - 15) + 10)
    i0, i1 = i % cells, (i + 1) % cells
    a = lat[np.ix_(i0, i0)] * (1 - f)[None, :] + lat[np.ix_(i0, i1)] * f[None, :]
    b = lat[np.ix_(i1, i0)] * (1 - f)[None, :] + lat[np.ix_(i1, i1)] * f[None, :]
    return a * (1 - f)[:, None] + b * f[:, None]


def rings() -> np.ndarray:
    """Concentric ripples round the tile's centre on gentle tileable hills, in [0, 1]."""
    y, x = (np.mgrid[0:N, 0:N] + 0.5) / N
    # distance to the nearest tile centre (periodic), rings fading out before the tile edge
    r = np.hypot(x - 0.5, y - 0.5)
    ripples = 0.5 + 0.5 * np.cos(2 * np.pi * 6 * r) * np.clip(1 - r / 0.5, 0, 1) ** 2
    hills = sum(periodic_noise(s, c) / k for s, c, k in ((11, 2, 1), (12, 4, 2), (13, 8, 4)))
    hills = (hills - hills.min()) / np.ptp(hills)
    h = 0.65 * ripples + 0.35 * hills
    return (h - h.min()) / np.ptp(h)


def maps() -> dict[str, np.ndarray]:
    return {"rings-16bit": rings()}


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, a in maps().items():
        q = np.round(np.clip(a, 0, 1) * 65535).astype(np.uint16)
        Image.fromarray(q).save(OUT / f"{name}.png")
        print(OUT / f"{name}.png", f"{len(np.unique(q))} levels")


if __name__ == "__main__":
    main()
