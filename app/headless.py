"""Headless rendering: one EGL context per process, render-to-PNG, deterministic time.

The same :class:`shaderplay.renderer.Renderer` draws here and in the window; this module only adds the
context, an 8-bit sRGB framebuffer to present into, and PNG writing.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shaderplay.errors import UserError
from shaderplay.scene import Scene

_CTX: Any = None
_RENDERER: Any = None


def get_context() -> Any:
    """The process's standalone EGL context (OpenGL 4.1+ core), created once."""
    global _CTX
    if _CTX is None:
        import moderngl

        try:
            try:  # the libraries by name: glcontext's search runs ldconfig twice (~8 ms)
                _CTX = moderngl.create_standalone_context(backend="egl", require=410,
                                                          libgl="libGL.so.1",
                                                          libegl="libEGL.so.1")
            except Exception:  # other names here: glcontext finds them
                _CTX = moderngl.create_standalone_context(backend="egl", require=410)
        except Exception as e:
            raise UserError(f"could not create a headless OpenGL context through EGL ({e}). "
                            "shaderplay needs OpenGL 4.1 through EGL: on Linux install Mesa "
                            "(libegl1, libgl1-mesa-dri); 'shaderplay info' shows what works.") \
                from None
        _CTX.gc_mode = "auto"
    return _CTX


def make_current(ctx: Any) -> None:
    """Make ``ctx`` current on this thread: another context (a window's, in the same process)
    may have been made current since, and GL calls would silently go to it. glcontext's
    ``__exit__`` does not restore reliably when nested, so only ``__enter__`` is used."""
    ctx.__enter__()


def usable_msaa(msaa: int, ctx: Any = None) -> int:
    """``--msaa`` as the renderer can draw it: at most its ``max_samples`` (said once), so what a
    PNG records is what it shows (8x recorded and 4x drawn would render otherwise elsewhere)."""
    if msaa <= 1:
        return msaa
    most = max(1, int((ctx or get_renderer().ctx).max_samples))
    if msaa > most:
        from shaderplay.logs import log

        log.warning("MSAA %dx is not available on this renderer: using %dx", msaa, most)
        return most if most > 1 else 0
    return msaa


def get_renderer() -> Any:
    """The process's headless renderer, its context made current (callers draw with it; a
    window made in this process since may have taken the thread's current context)."""
    global _RENDERER
    if _RENDERER is None:
        from shaderplay.renderer import Renderer
        _RENDERER = Renderer(get_context())
    make_current(_RENDERER.ctx)
    return _RENDERER


@dataclass
class RenderRequest:
    """Everything that determines an image (so equal requests give identical pixels)."""

    effect: str
    values: dict[str, Any] = field(default_factory=dict)
    mesh: str | None = None
    scene: Scene | None = None  # None: the effect's default camera
    size: tuple[int, int] = (512, 512)
    time: float = 0.0
    msaa: int | None = None  # None: the renderer's default (4x)


class Session:
    """Effects loaded into the headless renderer, kept for repeated renders (tests, watch)."""

    def __init__(self, registry: Any = None) -> None:
        from shaderplay.registry import discover

        self.registry = registry or discover()
        self._renderer = get_renderer()
        self._renderer.registry = self.registry  # where composed effects come from
        self.runtimes: dict[str, Any] = {}
        self.meshes: dict[str, Any] = {}
        self._dests: dict[tuple[int, int], Any] = {}  # 8-bit sRGB framebuffers by size
        self._ignored_meshes: set[tuple[str, str]] = set()  # said once: "draws no mesh"

    @property
    def renderer(self) -> Any:
        """The headless renderer, its context made current: whatever the caller builds or draws
        with it lands in this context (a window test's destroyed context stays current on the
        thread otherwise, and programs and meshes made there drew nothing later)."""
        make_current(self._renderer.ctx)
        return self._renderer

    def runtime(self, name: str) -> Any:
        """The effect's GL runtime, built on first use; compile errors raise."""
        from shaderplay.renderer import EffectRuntime

        make_current(self._renderer.ctx)  # callers go on to draw with it
        if name not in self.runtimes:
            return self._build_runtime(name, EffectRuntime)
        return self.runtimes[name]

    def _build_runtime(self, name: str, runtime_cls: Any) -> Any:
        if name not in self.runtimes:
            from shaderplay.renderer import load_runtime

            self.runtimes[name] = load_runtime(self._renderer, self.registry, name, runtime_cls)
        return self.runtimes[name]

    def mesh_for(self, effect: Any, mesh: str | None) -> str:
        """The mesh an effect renders with: ``mesh``, or its default; an effect that draws no
        mesh ignores ``mesh`` (saying so once per effect and mesh)."""
        if mesh and mesh != effect.default_mesh and not getattr(effect, "draws_mesh", True):
            if (effect.name, mesh) not in self._ignored_meshes:
                self._ignored_meshes.add((effect.name, mesh))
                from shaderplay import logs
                logs.get().warning(
                    "effect '%s' draws no mesh: --mesh %s is ignored.", effect.name, mesh)
            return effect.default_mesh
        return mesh or effect.default_mesh

    def mesh(self, name: str) -> Any:
        from shaderplay.meshes import get_mesh

        if name not in self.meshes:
            self.meshes[name] = get_mesh(name)
        return self.meshes[name]

    def render_array(self, effect: str, values: dict[str, Any] | None = None,
                     mesh: str | None = None, scene: Scene | None = None,
                     size: tuple[int, int] = (512, 512), time: float = 0.0,
                     linear: bool = False, msaa: int | None = None) -> Any:
        """Render and read back: uint8 (H, W, 3) sRGB, or float32 linear with ``linear``.

        ``msaa``: samples per pixel of the output (0/1 off; None: the default, 4x)."""
        self._use(msaa)
        srgb, lin = self._render_array(effect, values, mesh, scene, size, time,
                                       srgb=not linear, linear=linear)
        return lin if linear else srgb

    def render_both(self, effect: str, values: dict[str, Any] | None = None,
                    mesh: str | None = None, scene: Scene | None = None,
                    size: tuple[int, int] = (512, 512), time: float = 0.0,
                    msaa: int | None = None) -> tuple[Any, Any]:
        """One frame read back both ways: (sRGB uint8, linear float32), as ``render_array``
        returns them without and with ``linear`` -- half the rendering of two calls."""
        self._use(msaa)
        return self._render_array(effect, values, mesh, scene, size, time, srgb=True,
                                  linear=True)

    def _use(self, msaa: int | None) -> None:
        """This session's context current, its output at ``msaa`` (None: the default, 4x)."""
        from shaderplay.renderer import DEFAULT_MSAA

        make_current(self._renderer.ctx)
        self._renderer.msaa = DEFAULT_MSAA if msaa is None else msaa

    def _render_array(self, effect: str, values: dict[str, Any] | None, mesh: str | None,
                      scene: Scene | None, size: tuple[int, int], time: float,
                      srgb: bool, linear: bool, pixels: bool = False) -> tuple[Any, Any]:
        """(sRGB uint8 or None, linear float32 or None) of one frame; with ``pixels``, the
        sRGB image as :class:`shaderplay.png.Pixels` (no numpy import)."""
        rt = self.runtime(effect)
        vals = rt.schema.defaults()
        vals.update(values or {})
        m = self.mesh(self.mesh_for(rt.effect, mesh))
        _check_uvs(rt, m)
        dest = self._dest(size)
        from shaderplay.scene import Camera

        scene = scene or Scene(camera=Camera.of(rt.effect, m))
        from shaderplay.registry import interrupt_count, is_plugin_fault

        before = interrupt_count()
        try:
            frame = self._renderer.render(rt, vals, m, scene, size, time, dest)
            #: whether the last render used its mesh (a full-screen view draws none)
            self.mesh_used = frame.mesh_used
        except BaseException as e:  # noqa: BLE001 - the plugin's render() raised (SystemExit
            # too): one located message, no traceback
            if not is_plugin_fault(e, before):
                from shaderplay.errors import EffectError
                from shaderplay.registry import plugin_location

                where = plugin_location(e, rt.folder) if isinstance(e, EffectError) else None
                if where:  # the host's API refused a call of render(): say which line made it
                    raise EffectError(f"{where}: {e}") from None
                raise
            from shaderplay.errors import EffectError
            from shaderplay.reload import python_error

            err = python_error(e, rt.folder, "render", f"render raised {type(e).__name__}: {e}")
            text = err.headline()
            if err.source_line:
                text += f"\n    {err.line} | {err.source_line.strip()}"
            raise EffectError(text) from None
        lin = out = None
        if linear:
            import numpy as np

            data = self._renderer.output_texture().read()
            a = np.frombuffer(data, dtype=np.float16).reshape(size[1], size[0], 4)
            lin = a[::-1, :, :3].astype(np.float32)
        if srgb:
            raw = dest.read(components=3, alignment=1)
            if pixels:
                from shaderplay.png import Pixels

                out = Pixels.bottom_up(size[0], size[1], 3, raw)
            else:
                import numpy as np

                out = np.frombuffer(raw, dtype=np.uint8).reshape(size[1], size[0], 3)[::-1]
        return out, lin

    def _dest(self, size: tuple[int, int]) -> Any:
        fbo = self._dests.get(size)
        if fbo is None:
            ctx = self._renderer.ctx
            fbo = self._dests[size] = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4)])
        return fbo

    def render_request(self, req: RenderRequest, pixels: bool = False) -> Any:
        """The sRGB pixels of one request (``render_array``'s); with ``pixels``, as
        :class:`shaderplay.png.Pixels` (what ``save_png`` writes without numpy)."""
        if not pixels:
            return self.render_array(req.effect, req.values, req.mesh, req.scene, req.size,
                                     req.time, msaa=req.msaa)
        self._use(req.msaa)
        return self._render_array(req.effect, req.values, req.mesh, req.scene, req.size,
                                  req.time, srgb=True, linear=False, pixels=True)[0]

    def render_image(self, req: RenderRequest) -> Any:
        """The request's render as a Pillow image."""
        from PIL import Image

        return Image.fromarray(self.render_request(req), "RGB")


def _check_uvs(rt: Any, mesh: Any) -> None:
    if rt.effect.needs_uvs and not mesh.has_uvs:
        from shaderplay import logs
        logs.get().warning(
            "effect '%s' maps textures by UV but mesh '%s' has no UVs: it uses its documented "
            "fallback projection instead.", rt.effect.name, mesh.name)


def save_png(image: Any, path: Path, text: dict[str, str] | None = None) -> None:
    """Write a PNG atomically (temporary file + rename), with text metadata. ``image``: a uint8
    ``(height, width[, channels])`` array, row 0 at the top, :class:`shaderplay.png.Pixels`, or a
    Pillow image."""
    from shaderplay.png import encode, pixels_of

    path = Path(path)
    if path.suffix.lower() != ".png":
        raise UserError(f"output {path} must end in .png.")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise UserError(f"cannot write {path}: folder {parent} does not exist.")
    data = encode(pixels_of(image), text)  # speed over size: zlib level 1
    tmp = parent / f".{path.name}.{os.getpid()}.tmp"
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise UserError(f"cannot write {path}: {e.strerror or e}.") from None
