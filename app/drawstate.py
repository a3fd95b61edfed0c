"""Per-draw pipeline state: given with one draw call, applied for it, restored after it.

Named the way artists know it (three.js materials): ``cull="back"``, ``blend="additive"``,
``depth_write=False``. The plain default does the obvious thing — opaque, depth-tested,
depth-written, no culling — and nothing one draw sets is seen by the next draw, the next frame
or the next effect (bgfx's per-submit state). Effects never touch the context's global state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

CULL = ("none", "back", "front")
DEPTH_FUNCS = {"<": "<", "<=": "<=", ">": ">", ">=": ">=", "==": "==", "!=": "!=",
               "always": "1", "never": "0"}
BLEND_MODES = ("off", "alpha", "premultiplied", "additive")

Blend = str | tuple[int, ...]


@dataclass(frozen=True)
class DrawState:
    """Everything a draw may change; every field's default is the state every draw starts from.

    * ``cull``: ``"none"`` (two-sided), ``"back"``, ``"front"`` (draw back faces only).
    * ``depth_test`` / ``depth_func``: ``< <= > >= == != always never``.
    * ``depth_write``: off for transparent layers (shells, particles).
    * ``blend``: ``off``, ``alpha`` (src·a + dst·(1−a)), ``premultiplied`` (src + dst·(1−a)),
      ``additive`` (src + dst), or moderngl factors ``(src, dst)`` / ``(src, dst, src_a, dst_a)``.
    * ``color_mask``: RGBA write flags (all attachments).
    * ``polygon_offset``: ``(factor, units)`` for decals and outlines over a surface.
    """

    cull: str = "none"
    depth_test: bool = True
    depth_func: str = "<"
    depth_write: bool = True
    blend: Blend = "off"
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)
    polygon_offset: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if self.cull not in CULL:
            raise ValueError(f"cull={self.cull!r}: use one of {', '.join(CULL)}")
        if self.depth_func not in DEPTH_FUNCS:
            raise ValueError(f"depth_func={self.depth_func!r}: use one of "
                             f"{', '.join(DEPTH_FUNCS)}")
        if isinstance(self.blend, str):
            if self.blend not in BLEND_MODES:
                raise ValueError(f"blend={self.blend!r}: use one of {', '.join(BLEND_MODES)} "
                                 "or a tuple of moderngl blend factors")
        elif len(self.blend) not in (2, 4) or not all(isinstance(f, int) for f in self.blend):
            raise ValueError(f"blend={self.blend!r}: a custom blend is (src, dst) or "
                             "(src, dst, src_alpha, dst_alpha) moderngl factors")
        if len(self.color_mask) != 4:
            raise ValueError(f"color_mask={self.color_mask!r}: four booleans (r, g, b, a)")
        if len(self.polygon_offset) != 2:
            raise ValueError(f"polygon_offset={self.polygon_offset!r}: (factor, units)")


DEFAULT = DrawState()


def make_state(*, cull: str | bool = "none", depth_test: bool = True, depth_func: str = "<",
               depth_write: bool = True, blend: Blend | bool = "off",
               color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True),
               polygon_offset: tuple[float, float] = (0.0, 0.0)) -> DrawState:
    """A :class:`DrawState` from draw-call keywords (``cull=True`` means back, ``blend=True``
    means alpha, as in the first version of the API)."""
    if isinstance(cull, bool):
        cull = "back" if cull else "none"
    if isinstance(blend, bool):
        blend = "alpha" if blend else "off"
    return DrawState(cull, bool(depth_test), depth_func, bool(depth_write), blend,
                     tuple(bool(c) for c in color_mask),
                     (float(polygon_offset[0]), float(polygon_offset[1])))


def apply(ctx: Any, fbo: Any, state: DrawState) -> None:
    """Set ``state`` on the context and on the framebuffer ``fbo``, and bind ``fbo``.

    moderngl keeps the depth and colour masks per framebuffer and sends them to GL only when it
    is bound (``use()``), so the masks are set first and the framebuffer bound after them.
    """
    import moderngl

    flags = moderngl.PROGRAM_POINT_SIZE
    if state.depth_test:
        flags |= moderngl.DEPTH_TEST
    if state.cull != "none":
        flags |= moderngl.CULL_FACE
    if state.blend != "off":
        flags |= moderngl.BLEND
    ctx.enable_only(flags)
    if state.cull != "none":
        ctx.cull_face = state.cull
    ctx.depth_func = DEPTH_FUNCS[state.depth_func]
    if state.blend != "off":
        ctx.blend_equation = moderngl.FUNC_ADD
        if state.blend == "alpha":
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        elif state.blend == "premultiplied":
            ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
        elif state.blend == "additive":
            ctx.blend_func = moderngl.ONE, moderngl.ONE
        else:
            ctx.blend_func = tuple(state.blend)
    fbo.depth_mask = state.depth_write
    # a framebuffer made with raw GL (cube maps, layered depth) reports no attachments
    n = len(fbo.color_attachments or ())
    if n == 1:
        fbo.color_mask = state.color_mask
    elif n > 1:
        fbo.color_mask = (state.color_mask,) * n
    if n:
        fbo.use()  # moderngl 5.13 applies a bound framebuffer's new colour mask only on use()
    ctx.polygon_offset = state.polygon_offset
    vp = ctx.viewport
    fbo.use()
    ctx.viewport = vp  # use() resets the viewport to the whole framebuffer


def restore(ctx: Any, fbo: Any) -> None:
    """Back to :data:`DEFAULT` (after every draw, and before every frame)."""
    apply(ctx, fbo, DEFAULT)
