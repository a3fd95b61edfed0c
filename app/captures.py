"""Captures from the interactive app: the render alone, the whole window, image sequences.

A *render* capture draws the effect's frame again, without GUI, through the same
:meth:`shaderplay.renderer.Renderer.render` as the window and ``shaderplay render`` (into an 8-bit
offscreen framebuffer), so a capture equals what ``shaderplay render`` writes for the same
values, mesh, camera and time. A *window* capture reads the window's framebuffer with the GUI.
Every PNG carries the effect, preset, mesh, time, camera and all parameter values as text
metadata and is written atomically by :func:`shaderplay.headless.save_png`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from shaderplay.headless import save_png


def read_fbo(fbo: Any, viewport: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """A framebuffer (or a region of it, GL coordinates) as a top-down (H, W, 3) uint8 array."""
    if viewport is None:
        viewport = (0, 0, *fbo.size)
    x, y, w, h = viewport
    raw = fbo.read(viewport=(x, y, w, h), components=3, alignment=1)
    return np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 3)[::-1].copy()


def next_path(folder: Path, stem: str, suffix: str = ".png") -> Path:
    """``folder/stem-0001.png``, the first number not taken yet."""
    folder = Path(folder)
    taken = [int(m.group(1)) for p in folder.glob(f"{stem}-*{suffix}")
             if (m := re.fullmatch(re.escape(stem) + r"-(\d+)" + re.escape(suffix), p.name))]
    return folder / f"{stem}-{max(taken, default=0) + 1:04d}{suffix}"


class Capturer:
    """Offscreen 8-bit targets for render captures (one per size, released on ``release``)."""

    def __init__(self, ctx: Any) -> None:
        self.ctx = ctx
        self._fbos: dict[tuple[int, int], tuple[Any, Any]] = {}

    def fbo(self, size: tuple[int, int]) -> Any:
        """An RGBA8 framebuffer of ``size`` (kept for reuse)."""
        size = (int(size[0]), int(size[1]))
        if size not in self._fbos:
            rb = self.ctx.renderbuffer(size, 4)
            self._fbos[size] = (rb, self.ctx.framebuffer(color_attachments=[rb]))
        return self._fbos[size][1]

    def render_array(self, live: Any, mesh: Any, scene: Any, size: tuple[int, int],
                     time_s: float) -> np.ndarray | None:
        """The effect's frame alone (no GUI, no overlay) as (H, W, 3) uint8; None if it failed."""
        fbo = self.fbo(size)
        prev = self.ctx.fbo
        try:
            ok = live.render(fbo, mesh, scene, tuple(size), time_s)
        finally:
            if prev is not None:
                prev.use()
        return read_fbo(fbo) if ok else None

    def save_render(self, state: Any, live: Any, size: tuple[int, int],
                    path: Path | None = None) -> Path | None:
        """Save the render (no GUI) with metadata; None (and a message) if it failed."""
        a = self.render_array(live, state.mesh, state.scene, size, state.clock.time)
        if a is None:
            state.error("capture failed: the effect did not render (see the errors panel).")
            return None
        path = Path(path) if path else next_path(state.capture_dir, state.effect_name)
        return _save(state, a, path, {"shaderplay:capture": "render"})

    def save_window(self, state: Any, fbo: Any, path: Path | None = None,
                    view_size: tuple[int, int] | None = None) -> Path | None:
        """Save the whole window, GUI included, with metadata: its size is the 3D view's
        (``view_size``), so ``render --from`` it draws what the view showed, not the effect
        at the window's size."""
        a = read_fbo(fbo)
        path = Path(path) if path else next_path(state.capture_dir, state.effect_name + "-window")
        extra = {"shaderplay:capture": "window"}
        if view_size is not None:
            extra["shaderplay:window_size"] = f"{a.shape[1]}x{a.shape[0]}"
        return _save(state, a, path, extra, view_size)

    def release(self) -> None:
        """Release the offscreen targets."""
        for rb, fbo in self._fbos.values():
            fbo.release()
            rb.release()
        self._fbos.clear()


def _save(state: Any, a: np.ndarray, path: Path, extra: dict[str, str],
          size: tuple[int, int] | None = None) -> Path | None:
    from shaderplay.errors import UserError

    meta = state.metadata(tuple(size) if size is not None else (a.shape[1], a.shape[0]))
    meta.update(extra)
    try:
        save_png(a, path, meta)
    except UserError as e:
        state.error(str(e))
        return None
    state.info(f"saved {path}")
    return path


@dataclass
class SequenceJob:
    """An image sequence of ``frames`` renders at a fixed time step, one written per app frame."""

    folder: Path
    stem: str
    frames: int
    fps: float
    start: float
    size: tuple[int, int]
    done: int = 0
    paths: list[Path] = field(default_factory=list)
    failed: bool = False

    @property
    def finished(self) -> bool:
        """All frames written (or it failed)."""
        return self.failed or self.done >= self.frames

    def time_of(self, i: int) -> float:
        """The time uniform of frame ``i``."""
        return self.start + i / self.fps

    def step(self, capturer: Capturer, state: Any, live: Any) -> None:
        """Render and write the next frame."""
        if self.finished:
            return
        t = self.time_of(self.done)
        a = capturer.render_array(live, state.mesh, state.scene, self.size, t)
        if a is None:
            self.failed = True
            state.error("sequence stopped: the effect did not render.")
            return
        from shaderplay.errors import UserError

        meta = state.metadata((a.shape[1], a.shape[0]))
        meta.update({"shaderplay:time": repr(t), "shaderplay:capture": "sequence",
                     "shaderplay:frame": str(self.done)})
        path = self.folder / f"{self.stem}-{self.done:04d}.png"
        try:
            save_png(a, path, meta)
        except UserError as e:
            self.failed = True
            state.error(str(e))
            return
        self.paths.append(path)
        self.done += 1
        if self.finished:
            state.info(f"wrote {self.frames} frames to {self.folder}/{self.stem}-*.png")


def start_sequence(state: Any, size: tuple[int, int], frames: int | None = None,
                   fps: float | None = None, folder: Path | None = None) -> SequenceJob:
    """A sequence from the current time, into ``folder/<effect>-seqNN/``."""
    base = Path(folder) if folder else Path(state.capture_dir)
    n = 1
    while (base / f"{state.effect_name}-seq{n:02d}").exists():
        n += 1
    out = base / f"{state.effect_name}-seq{n:02d}"
    out.mkdir(parents=True, exist_ok=True)
    return SequenceJob(out, state.effect_name, int(frames or state.sequence_frames),
                       float(fps or state.sequence_fps), float(state.clock.time), tuple(size))
