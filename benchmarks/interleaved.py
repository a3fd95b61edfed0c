"""Frame timing shared by the benchmarks: a case's frames alternate with a baseline's, so both
see the same machine load, and the ratio is the median of the per-pair ratios."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any


def interleaved(fn: Callable[[], None], ref: Callable[[], None], frames: int,
                warmup: int = 2) -> tuple[float, float, float]:
    """(median ms of fn, median ms of ref, median of fn/ref over the pairs) after ``warmup``
    untimed pairs. Both callables must finish their GPU work (``ctx.finish()``)."""
    for _ in range(warmup):
        fn()
        ref()
    a, b = [], []
    for _ in range(frames):
        t0 = time.perf_counter()
        ref()
        t1 = time.perf_counter()
        fn()
        b.append(t1 - t0)
        a.append(time.perf_counter() - t1)
    return (statistics.median(a) * 1e3, statistics.median(b) * 1e3,
            statistics.median(x / y for x, y in zip(a, b, strict=True)))


def phong_runner(session: Any, mesh: Any, scene: Any,
                 size: tuple[int, int]) -> Callable[[], None]:
    """One frame of plain Phong of ``mesh`` (the silhouette effect's base pass alone),
    presented and finished: the baseline of the effect benchmarks."""
    from shaderplay.renderer import Frame

    renderer = session.renderer
    dest = session._dest(size)

    def run() -> None:
        rt = session.runtime("silhouette")
        fr = Frame(renderer, rt, rt.schema.defaults(), renderer.gpu_mesh(mesh), scene, size,
                   0.0, renderer.output_target(size))
        fr.clear()
        fr.draw_mesh("base", uniforms={"u_surface_mode": 0})
        renderer.present_to(dest, (0, 0, *size))
        renderer.ctx.finish()
    return run


def effect_runner(session: Any, name: str, values: dict, mesh: Any, scene: Any,
                  size: tuple[int, int]) -> Callable[[], None]:
    """One frame of effect ``name`` with ``values`` over its defaults, presented and finished."""
    rt = session.runtime(name)
    vals = {**rt.schema.defaults(), **values}
    dest = session._dest(size)

    def run() -> None:
        session.renderer.render(rt, vals, mesh, scene, size, 0.0, dest)
        session.renderer.ctx.finish()
    return run
