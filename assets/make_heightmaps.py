"""Generate the 16-bit height maps in assets/textures/displacement/ (run:
python assets/make_heightmaps.py).

Height maps are 16-bit greyscale *data* (h in [0, 1], linear), deterministic and tileable.
Smooth slopes need more than 8 bits: an 8-bit map of a gentle dune terraces into visible steps
once a displacement effect scales it up, so these keep all 65,536 levels.
"""

from pathlib import Path

import numpy as np
from make_textures import N, tileable_noise  # the gloss maps' tileable noise (same folder)
from PIL import Image

OUT = Path(__file__).resolve().parent / "textures" / "displacement"


def rings() -> np.ndarray:
    """Concentric ripples round the tile's centre on gentle tileable hills, in [0, 1]."""
    y, x = (np.mgrid[0:N, 0:N] + 0.5) / N
    # rings round the centre, faded out (a constant 0.5) before the tile edges: tileable
    r = np.hypot(x - 0.5, y - 0.5)
    ripples = 0.5 + 0.5 * np.cos(2 * np.pi * 5 * r) * np.clip(1 - r / 0.5, 0, 1)
    hills = sum(tileable_noise(s, c) / k for s, c, k in ((11, 2, 1), (12, 4, 2), (13, 8, 4)))
    hills = (hills - hills.min()) / np.ptp(hills)
    h = 0.75 * ripples + 0.25 * hills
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
