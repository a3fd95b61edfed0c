"""Render targets: the GL objects of one :class:`~shaderplay.effect.Target` at one size.

Plain targets (colour attachments + a sampled depth texture) are made with moderngl; cube maps
and layered targets with depth, which moderngl 5.13 cannot attach, through raw GL framebuffers
(:mod:`shaderplay.glraw`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from shaderplay import glraw
from shaderplay.effect import Target


@dataclass
class RenderTarget:
    """GL objects of one :class:`Target` at one size."""

    spec: Target
    size: tuple[int, int]
    colors: list[Any]
    depth: Any
    fbo: Any

    @property
    def color(self) -> Any:
        return self.colors[0] if self.colors else None

    def release(self) -> None:
        self.fbo.release()
        for t in [*self.colors, self.depth]:
            if t is not None:
                t.release()


def make_target(ctx: Any, spec: Target, size: tuple[int, int]) -> RenderTarget:
    """Allocate a target's textures and framebuffer."""
    if spec.cube or (spec.layers and spec.depth):  # raw-GL framebuffers (app/cubemaps.py)
        return make_layered_target(ctx, spec, size)
    w, h = size
    colors = []
    for _ in range(spec.count):
        if spec.layers:
            tex = ctx.texture_array((w, h, spec.layers), spec.components, dtype=spec.dtype)
        else:
            tex = ctx.texture((w, h), spec.components, dtype=spec.dtype)
        if spec.filter == "nearest":
            import moderngl
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        tex.repeat_x = tex.repeat_y = False
        colors.append(tex)
    depth = None
    if spec.depth:
        depth = ctx.depth_texture((w, h))
        depth.compare_func = ""  # sample raw depth, not a comparison
        depth.repeat_x = depth.repeat_y = False
    fbo = ctx.framebuffer(color_attachments=colors, depth_attachment=depth)
    return RenderTarget(spec, (w, h), colors, depth, fbo)


@dataclass
class LayeredTarget(RenderTarget):
    """A cube-map or layered-with-depth target: ``fbo`` draws every layer (``gl_Layer``),
    :meth:`face` draws one. ``color`` is a ``TextureCube`` (``samplerCube``) or a
    ``TextureArray``; ``depth`` a depth cube map or a :class:`glraw.DepthArray`, sampled raw."""

    layers: int = 6
    _faces: dict[int, RenderTarget] = field(default_factory=dict)

    def face(self, i: int) -> RenderTarget:
        """A target drawing into face/layer ``i`` alone (owned by this one: don't release it)."""
        if not 0 <= i < self.layers:
            raise IndexError(f"target {self.spec.name!r} has layers 0..{self.layers - 1}, not {i}")
        if i not in self._faces:
            ctx = self.fbo.ctx
            fbo = glraw.framebuffer(ctx, [(c.glo, i) for c in self.colors],
                                    (self.depth.glo, i) if self.depth is not None else None,
                                    self.size)
            self._faces[i] = _FaceTarget(self.spec, self.size, self.colors, self.depth, fbo)
        return self._faces[i]

    def release(self) -> None:
        for f in self._faces.values():
            f.fbo.release()
        self._faces.clear()
        super().release()


class _FaceTarget(RenderTarget):
    def release(self) -> None:  # the textures belong to the LayeredTarget
        self.fbo.release()


def make_layered_target(ctx: Any, spec: Any, size: tuple[int, int]) -> LayeredTarget:
    """Allocate a cube-map target (``spec.cube``) or a layered target with depth."""
    import moderngl

    w, h = size
    if spec.cube:
        if w != h:
            raise ValueError(f"cube-map target {spec.name!r} needs square faces, not {w}x{h}")
        glraw.seamless_cube_maps()
        layers = 6
        colors = [ctx.texture_cube((w, h), spec.components, dtype=spec.dtype)
                  for _ in range(spec.count)]
        depth = None
        if spec.depth:
            depth = ctx.depth_texture_cube((w, h))
            depth.compare_func = ""  # sample raw depth
            depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
    else:
        layers = spec.layers
        colors = [ctx.texture_array((w, h, layers), spec.components, dtype=spec.dtype)
                  for _ in range(spec.count)]
        depth = glraw.DepthArray((w, h), layers) if spec.depth else None
    for tex in colors:
        if spec.filter == "nearest":
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        tex.repeat_x = tex.repeat_y = False
    try:
        fbo = glraw.framebuffer(ctx, [(c.glo, None) for c in colors],
                                (depth.glo, None) if depth is not None else None, (w, h))
    except Exception:
        for t in [*colors, depth]:
            if t is not None:
                t.release()
        raise
    return LayeredTarget(spec, (w, h), colors, depth, fbo, layers=layers)


