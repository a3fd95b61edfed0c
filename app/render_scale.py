"""The window's render scale: the effect drawn at 1/N of the viewport's pixels (N = 1..4) and
each of its pixels shown as an N x N block, as Shadertoy's and KodeLife's resolution settings do
for heavy shaders. ``auto`` picks N from the frame time, to keep the window responsive on a
slow GPU or a software renderer (llvmpipe: a 1280x800 frame of a noisy effect takes 40-450 ms).

The controller (:class:`AutoScale`) sees the work of each frame that drew the effect and did
nothing else (start to start without the wait for the next frame: the effect, the GUI and the
swap; not a frame that reloaded, compiled, captured or rendered a thumbnail) and

* coarsens (N + 1) after ``SLOW_FRAMES`` frames in a row over ``SLOW_S``;
* tries the finer step (N - 1) after ``FAST_FRAMES`` frames in a row under ``FAST_S``, unless
  the finer step would clearly be too slow (the GUI's part as it is, the rest scaled by the
  pixels, (N / (N - 1))^2, over ``HOPELESS_S``). A try that turns out too slow at once doubles
  the wait before the next one (up to ``MAX_WAIT_FRAMES``), so an effect on the edge stutters
  rarely instead of oscillating; a step that holds resets it.

Measured, not predicted: most of a small frame's time on llvmpipe (the swap, the GUI's
rasterisation) does not shrink with the effect's pixels, so a prediction alone would never
step back. A new effect or mesh starts again at full size. With ``auto``, a coarse frame is
drawn without multisampling (on llvmpipe MSAA's cost is per triangle, not per pixel: a mesh-heavy
effect would not get faster at 1/N otherwise) and a still image is
drawn again at full size once the window has been idle a moment (the window does that, :meth:`ShaderplayApp._draw_effect`). Render captures (F12),
``shaderplay render``, ``watch`` and sweeps always draw every pixel; a window capture
(Shift+F12, ``run --screenshot``) saves what the window shows.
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
#: try the finer step after this many frames in a row under FAST_S (doubled, up to
#: MAX_WAIT_FRAMES, each time the finer step proves too slow at once; reset once it holds)
FAST_S = 0.030
FAST_FRAMES = 20
MAX_WAIT_FRAMES = 16 * FAST_FRAMES
#: ... unless the finer step would clearly be too slow: the GUI's part as it is, the rest
#: scaled by the pixels ((N / (N - 1))^2), over HOPELESS_S
HOPELESS_S = 2 * SLOW_S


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
    """The divisor ``auto`` uses now; :meth:`update` with each effect frame's work."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.divisor, self._slow, self._fast = 1, 0, 0
        self._wait = FAST_FRAMES
        self._since_refine: int | None = None  # frames since the last step finer

    def update(self, frame_s: float, fixed_s: float = 0.0) -> int:
        """Account one frame that drew the effect at the current divisor: its work ``frame_s``
        (not the wait for the next frame), of which ``fixed_s`` (the GUI) does not scale with
        the pixels; returns the divisor to use."""
        d = self.divisor
        fixed_s = min(max(fixed_s, 0.0), frame_s)
        if self._since_refine is not None:
            self._since_refine += 1
            if self._since_refine >= FAST_FRAMES:  # the finer step holds
                self._since_refine, self._wait = None, FAST_FRAMES
        if frame_s > SLOW_S:
            self._slow += 1
            self._fast = 0
            if self._slow >= SLOW_FRAMES and d < DIVISORS[-1]:
                self.divisor, self._slow = d + 1, 0
                if self._since_refine is not None:  # that step was too slow: try it later
                    self._wait = min(2 * self._wait, MAX_WAIT_FRAMES)
                    self._since_refine = None
            return self.divisor
        self._slow = 0
        finer = fixed_s + (frame_s - fixed_s) * (d / (d - 1)) ** 2 if d > 1 else 0.0
        if d > 1 and frame_s < FAST_S and finer < HOPELESS_S:
            self._fast += 1
            if self._fast >= self._wait:
                self.divisor, self._fast, self._since_refine = d - 1, 0, 0
        else:
            self._fast = 0
        return self.divisor
