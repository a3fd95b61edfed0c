"""Generate assets/environments/courtyard.png (run: python assets/make_environment.py).

An equirectangular (2:1) 8-bit sRGB environment for the refraction effect, painted from numbers
(no photograph, no licence to track): a sky with soft clouds and a low sun, a ring of coloured
buildings with windows on the horizon, and a paved courtyard floor. Convention (as
``shaderplay.cubemaps``): u = 0.5 looks along -Z and grows towards +X; the top row is the zenith.
Deterministic (fixed seed).
"""

from pathlib import Path

import numpy as np
from PIL import Image

OUT = Path(__file__).resolve().parent / "environments" / "courtyard.png"
W, H = 1024, 512


def smooth_noise(rng: np.random.Generator, shape: tuple[int, int], cells: tuple[int, int]
                 ) -> np.ndarray:
    """Periodic-in-u value noise in [0, 1], bilinear with a smoothstep, size ``shape``."""
    lat = rng.random((cells[0] + 1, cells[1]))
    v = np.linspace(0, cells[0], shape[0], endpoint=False)
    u = np.linspace(0, cells[1], shape[1], endpoint=False)
    i, j = np.floor(v).astype(int), np.floor(u).astype(int)
    fv, fu = v - i, u - j
    fv, fu = fv * fv * (3 - 2 * fv), fu * fu * (3 - 2 * fu)
    j1 = (j + 1) % cells[1]
    a = lat[i][:, j] * (1 - fu) + lat[i][:, j1] * fu
    b = lat[i + 1][:, j] * (1 - fu) + lat[i + 1][:, j1] * fu
    return a * (1 - fv)[:, None] + b * fv[:, None]


def paint() -> np.ndarray:
    rng = np.random.default_rng(11)
    u = (np.arange(W) + 0.5) / W
    v = (np.arange(H) + 0.5) / H
    U, V = np.meshgrid(u, v)
    phi, theta = (U - 0.5) * 2 * np.pi, V * np.pi
    d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], -1)
    h = d[..., 1]
    # sky: gradient, clouds, sun
    zen, hor = np.array([0.18, 0.36, 0.72]), np.array([0.78, 0.84, 0.92])
    sky = hor + (zen - hor) * np.clip(h, 0, 1)[..., None] ** 0.5
    clouds = sum(smooth_noise(rng, (H, W), (4 * k, 16 * k)) / k for k in (1, 2, 4))
    clouds = np.clip((clouds / 1.75 - 0.45) * 2.5, 0, 1) * np.clip(h * 4, 0, 1)
    sky = sky * (1 - 0.7 * clouds[..., None]) + 0.95 * clouds[..., None]
    sun = np.array([0.5, 0.35, -0.79])
    sun /= np.linalg.norm(sun)
    s = np.clip(d @ sun, 0, 1)
    sky = sky + np.array([1.0, 0.9, 0.7]) * (0.5 * s ** 80 + (s > 0.9993))[..., None]
    img = sky
    # buildings: blocks of random height and colour around the horizon, with windows
    blocks = 24
    k = np.floor(U * blocks).astype(int)
    heights = rng.uniform(0.08, 0.35, blocks)
    colours = rng.choice(np.array([[0.80, 0.45, 0.30], [0.85, 0.75, 0.55], [0.55, 0.60, 0.65],
                                   [0.70, 0.35, 0.35], [0.90, 0.85, 0.80], [0.45, 0.55, 0.40]]),
                         blocks)
    elev = np.pi / 2 - theta
    inside = (elev > 0) & (elev < heights[k])
    fu = (U * blocks) % 1
    win = ((np.floor(fu * 6) % 2 == 1) & (np.floor(elev / 0.03) % 2 == 1) &
           (fu > 0.08) & (fu < 0.92))
    bld = colours[k] * (0.55 + 0.45 * np.clip(d @ sun, 0, 1)[..., None])
    bld = np.where(win[..., None], np.array([0.12, 0.14, 0.2]), bld)
    edge = (fu < 0.03) | (fu > 0.97)
    bld = np.where(edge[..., None], bld * 0.6, bld)
    img = np.where(inside[..., None], bld, img)
    # courtyard floor: stone paving seen from 1.6 units above, fading to the buildings' feet
    down = h < 0
    t = 1.6 / np.maximum(-h, 1e-3)
    px, pz = d[..., 0] * t, d[..., 2] * t
    tile = (np.floor(px / 0.8) + np.floor(pz / 0.8)) % 2
    grout = (np.abs((px / 0.8) % 1 - 0.5) > 0.47) | (np.abs((pz / 0.8) % 1 - 0.5) > 0.47)
    stone = np.where(tile[..., None] > 0, np.array([0.62, 0.56, 0.48]), np.array([0.45, 0.40, 0.36]))
    stone = np.where(grout[..., None], np.array([0.25, 0.23, 0.2]), stone)
    far = np.clip((t - 8) / 20, 0, 1)[..., None]
    stone = stone * (1 - far) + np.array([0.5, 0.47, 0.42]) * far
    img = np.where(down[..., None], stone, img)
    return np.clip(img, 0, 1)


def main() -> None:
    OUT.parent.mkdir(parents=True, exist_ok=True)
    a = paint()
    enc = np.where(a <= 0.0031308, a * 12.92, 1.055 * a ** (1 / 2.4) - 0.055)  # the file is sRGB
    Image.fromarray((enc * 255 + 0.5).astype(np.uint8), "RGB").save(OUT, optimize=True)
    print(f"wrote {OUT} ({W}x{H})")


if __name__ == "__main__":
    main()
