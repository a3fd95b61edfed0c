"""Generate the gloss maps in assets/textures/gloss/ (run: python assets/make_textures.py).

All maps are 8-bit greyscale *data* (the specular coefficient r_s in [0, 1], linear, not sRGB),
deterministic (fixed seeds) and tileable so they repeat cleanly over UV seams. The test maps
(stripes, checker, constants) are 256x256 with hard edges on purpose; the two look maps are made
to hold up at 1024x1024 output: splotches at 1024x1024 with antialiased patch edges, scratches
at 2048x2048 with antialiased strokes of sub-pixel to 2-pixel half-widths that fade at their ends
(the renderer samples them through mipmaps, so small renders do not sparkle).
"""

from pathlib import Path

import numpy as np
from PIL import Image

OUT = Path(__file__).resolve().parent / "textures" / "gloss"
N = 256


def tileable_noise(seed: int, cells: int, n: int = N) -> np.ndarray:
    """Smooth periodic noise in [0, 1]: random lattice, cubic-smoothed bilinear interpolation."""
    rng = np.random.default_rng(seed)
    lat = rng.random((cells, cells))
    x = np.arange(n) * cells / n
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
    out["splotches"] = splotches(1024)
    out["scratches"] = scratches(2048)
    for name, v in (("constant-white", 1.0), ("constant-grey", 128 / 255), ("constant-black", 0.0)):
        out[name] = np.full((N, N), v)
    return out


def smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def splotches(n: int) -> np.ndarray:
    """Glossy metal with matte worn patches and spots: thresholded multi-octave noise whose
    edges are antialiased over ~1.5 pixels (crisp at 1024^2 output, not a smudge)."""
    field = sum(tileable_noise(s, c, n) / k for s, c, k in
                ((1, 6, 1.0), (2, 12, 1.8), (3, 24, 3.2), (4, 48, 5.5)))
    field = (field - field.min()) / np.ptp(field)
    # the threshold's slope: about 1.5 pixels across an edge
    gy, gx = np.gradient(field)
    grad = np.median(np.hypot(gx, gy)) + 1e-9
    matte = smoothstep(0.56 - 0.75 * grad, 0.56 + 0.75 * grad, field)
    spots = sum(tileable_noise(s, c, n) / k for s, c, k in ((11, 40, 1.0), (12, 80, 1.6)))
    spots = (spots - spots.min()) / np.ptp(spots)
    gy, gx = np.gradient(spots)
    g2 = np.median(np.hypot(gx, gy)) + 1e-9
    matte = np.maximum(matte, 0.7 * smoothstep(0.8 - 0.75 * g2, 0.8 + 0.75 * g2, spots))
    return 0.92 - 0.7 * matte


def scratches(n: int, count: int = 240, seed: int = 7) -> np.ndarray:
    """Dull scratches on a glossy surface: straight strokes with an antialiased profile
    (coverage of a pixel by a stroke of half-width w at distance d is clip(w + 0.5 - d, 0, 1)),
    depth fading towards both ends, drawn on the torus (tileable)."""
    rng = np.random.default_rng(seed)
    base = 0.85 + 0.04 * (tileable_noise(3, 8, n) - 0.5)
    dull = np.zeros((n, n))
    # a few dominant directions (a polished part is wiped along them), plus random ones
    dirs = rng.random(3) * np.pi
    for k in range(count):
        ang = dirs[k % 3] + rng.normal(0, 0.12) if k % 4 else rng.random() * np.pi
        length = n * (0.05 + 0.30 * rng.random() ** 1.5)
        half_w = 0.7 + 2.6 * rng.random() ** 2          # pixels (of 2048)
        depth = 0.45 + 0.45 * rng.random()
        cx, cy = rng.random() * n, rng.random() * n
        d = np.array([np.cos(ang), np.sin(ang)])
        a = np.array([cx, cy]) - d * length / 2
        pad = half_w + 2
        x0, x1 = int(np.floor(min(a[0], a[0] + d[0] * length) - pad)), \
            int(np.ceil(max(a[0], a[0] + d[0] * length) + pad))
        y0, y1 = int(np.floor(min(a[1], a[1] + d[1] * length) - pad)), \
            int(np.ceil(max(a[1], a[1] + d[1] * length) + pad))
        ys, xs = np.mgrid[y0:y1 + 1, x0:x1 + 1]
        px, py = xs + 0.5 - a[0], ys + 0.5 - a[1]
        t = np.clip((px * d[0] + py * d[1]) / length, 0.0, 1.0)
        dist = np.hypot(px - t * length * d[0], py - t * length * d[1])
        cover = np.clip(half_w + 0.5 - dist, 0.0, 1.0)
        fade = np.sin(np.pi * t) ** 0.6
        v = cover * depth * fade
        iy, ix = ys % n, xs % n
        np.maximum.at(dull, (iy, ix), v)
    return np.clip(base - dull, 0.0, 1.0)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, a in maps().items():
        Image.fromarray((np.clip(a, 0, 1) * 255 + 0.5).astype(np.uint8), "L").save(OUT / f"{name}.png")
        print(OUT / f"{name}.png")


if __name__ == "__main__":
    main()
