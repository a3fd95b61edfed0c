"""The window's render scale: the effect drawn at 1/N of the viewport's pixels (N = 1..4) and
each of its pixels shown as an N x N block, as Shadertoy's and KodeLife's resolution settings do
for heavy shaders. ``auto`` picks N from the frame time, to keep the window responsive on a
slow GPU or a software renderer (llvmpipe: a 1280x800 frame of a noisy effect takes 40-450 ms).

The controller (:class:`AutoScale`) sees the wall time of each frame that drew the effect
(start to start: the effect, the GUI and the swap) and

* coarsens (N + 1) after ``SLOW_FRAMES`` frames in a row over ``SLOW_S``;
* refines (N - 1) after ``FAST_FRAMES`` frames in a row whose time, scaled by the pixels the
  finer step would draw ((N / (N - 1))^2), stays under ``FAST_S``.

The gap between the two keeps it from oscillating. A still image is drawn again at full size
once the window has been idle a moment (the window does that, :meth:`ShaderplayApp._draw_effect`).
Captures, ``shaderplay render`` and the benchmarks always render at full size.
"""

from __future__ import annotations

import math

from shaderplay.errors import UserError

#: the divisors a user can pick (1 = every pixel)
DIVISORS = (1, 2, 3, 4)
AUTO = "auto"
#: coarsen when this many frames in a row take longer than SLOW_S
SLOW_S = 0.040
SLOW_FRAMES = 3
#: refine when this many frames in a row would take under FAST_S at the finer step
FAST_S = 0.030
FAST_FRAMES = 20


def parse_render_scale(value: object) -> int | str:
    """``--render-scale``: ``auto``, or the share of the viewport's pixels per axis: ``1``,
    ``1/2``, ``1/3``, ``1/4`` (``2``, ``3``, ``4`` and ``0.5`` mean the same)."""
    text = str(value).strip().lower()
    if text == AUTO:
        return AUTO
    n: float | None = None
    try:
        if "/" in text:
            num, den = text.split("/", 1)
            n = float(den) / float(num)
        else:
            f = float(text)
            n = f if f >= 1 else 1.0 / f
    except (ValueError, ZeroDivisionError):
        n = None
    if n is None or not math.isfinite(n) or abs(n - round(n)) > 1e-6 or round(n) not in DIVISORS:
        raise UserError(f"--render-scale {value!r} must be auto, 1, 1/2, 1/3 or 1/4 (the share "
                        "of the viewport's pixels the effect is drawn at, per axis).")
    return int(round(n))


def label(divisor: int) -> str:
    return "full" if divisor <= 1 else f"1/{divisor}"


def scaled_size(size: tuple[int, int], divisor: int) -> tuple[int, int]:
    """The render size for a viewport of ``size`` at 1/divisor (rounded up: the blocks cover it)."""
    d = max(1, int(divisor))
    return max(1, -(-int(size[0]) // d)), max(1, -(-int(size[1]) // d))


class AutoScale:
    """The divisor ``auto`` uses now; :meth:`update` with each effect frame's wall time."""

    def __init__(self) -> None:
        self.divisor = 1
        self._slow = 0
        self._fast = 0

    def reset(self) -> None:
        self.divisor, self._slow, self._fast = 1, 0, 0

    def update(self, frame_s: float) -> int:
        """Account one frame that drew the effect at the current divisor; the divisor to use."""
        d = self.divisor
        if frame_s > SLOW_S:
            self._slow += 1
            self._fast = 0
            if self._slow >= SLOW_FRAMES and d < DIVISORS[-1]:
                self.divisor, self._slow = d + 1, 0
        elif d > 1 and frame_s * (d / (d - 1)) ** 2 < FAST_S:
            self._fast += 1
            self._slow = 0
            if self._fast >= FAST_FRAMES:
                self.divisor, self._fast = d - 1, 0
        else:
            self._slow = self._fast = 0
        return self.divisor
