"""Golden-image comparison: fixed size/time/camera, a tolerance that survives a Mesa update,
and on failure actual | expected | amplified diff written side by side under test-output/."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
SCREENSHOTS = ROOT / "screenshots"
OUTPUT = ROOT / "test-output"
RENDERER_FILE = SCREENSHOTS / "RENDERER.json"
GOLDEN_SIZE = (256, 256)
#: per-channel tolerance on uint8 and the share of pixels allowed beyond it
ATOL = 2
MAX_BAD_FRACTION = 0.002
RMS_LIMIT = 1.5
#: a systematic shift: where more than SHIFT_MIN_FRACTION of a channel's pixels differ, their
#: mean signed difference must stay within SHIFT_LIMIT levels. A one-level shift of the image
#: (or of the object only) passes ATOL and RMS; rounding noise is as often +1 as -1.
SHIFT_MIN_FRACTION = 0.02
SHIFT_LIMIT = 0.5


@dataclass
class Comparison:
    ok: bool
    bad_fraction: float
    rms: float
    max_diff: int
    mean_shift: float = 0.0

    def describe(self) -> str:
        return (f"{self.bad_fraction * 100:.3f}% of pixels differ by more than {ATOL}/255 "
                f"(limit {MAX_BAD_FRACTION * 100:.2f}%), RMS {self.rms:.2f} (limit {RMS_LIMIT}), "
                f"systematic shift {self.mean_shift:+.2f} levels (limit {SHIFT_LIMIT}), "
                f"max difference {self.max_diff}")


def compare(actual: np.ndarray, expected: np.ndarray) -> Comparison:
    if actual.shape != expected.shape:
        return Comparison(False, 1.0, float("inf"), 255)
    signed = actual.astype(np.int16) - expected.astype(np.int16)
    d = np.abs(signed)
    bad = float((d.max(axis=2) > ATOL).mean())
    rms = float(np.sqrt((d.astype(np.float64) ** 2).mean()))
    shift = 0.0
    for c in range(signed.shape[-1]):
        ch = signed[..., c]
        differ = ch != 0
        if differ.mean() > SHIFT_MIN_FRACTION:
            bias = float(ch[differ].mean())
            shift = bias if abs(bias) > abs(shift) else shift
    ok = bad <= MAX_BAD_FRACTION and rms <= RMS_LIMIT and abs(shift) <= SHIFT_LIMIT
    return Comparison(ok, bad, rms, int(d.max()), shift)


def write_failure(name: str, actual: np.ndarray, expected: np.ndarray) -> Path:
    """actual | expected | diff x16, in one PNG next to the separate images."""
    OUTPUT.mkdir(exist_ok=True)
    safe = name.replace("/", "__")
    d = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    diff = np.clip(d * 16, 0, 255).astype(np.uint8)
    Image.fromarray(actual).save(OUTPUT / f"{safe}.actual.png")
    Image.fromarray(expected).save(OUTPUT / f"{safe}.expected.png")
    Image.fromarray(diff).save(OUTPUT / f"{safe}.diff.png")
    side = np.concatenate([actual, expected, diff], axis=1)
    path = OUTPUT / f"{safe}.side-by-side.png"
    Image.fromarray(side).save(path)
    return path


def golden_renderer() -> dict:
    if RENDERER_FILE.is_file():
        return json.loads(RENDERER_FILE.read_text())
    return {}


def current_renderer(ctx) -> dict:
    return {"renderer": ctx.info["GL_RENDERER"], "version": ctx.info["GL_VERSION"]}


def same_renderer(ctx) -> tuple[bool, str]:
    """Goldens compare pixels only on the renderer they were made with (llvmpipe)."""
    g, c = golden_renderer(), current_renderer(ctx)
    if not g:
        return False, "screenshots/RENDERER.json is missing"
    g_kind = g["renderer"].split(" (")[0]
    c_kind = c["renderer"].split(" (")[0]
    if g_kind != c_kind:
        return False, (f"goldens were made with {g['renderer']} / {g['version']}; this machine "
                       f"renders with {c['renderer']} / {c['version']}, so pixel comparison is "
                       "skipped (images are still rendered and checked for sanity)")
    return True, ""


def sanity_problems(img: np.ndarray, linear: np.ndarray | None = None) -> list[str]:
    """What makes an image obviously broken: NaN, all black, a single colour."""
    out = []
    if linear is not None and not np.isfinite(linear).all():
        out.append(f"{int((~np.isfinite(linear)).sum())} NaN/inf values in the linear output")
    if img.max() == 0:
        out.append("image is all black")
    flat = img.reshape(-1, img.shape[-1])
    if (flat == flat[0]).all():
        out.append(f"image is one colour {tuple(flat[0])}")
    return out
