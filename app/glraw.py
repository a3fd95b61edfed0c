"""The few raw OpenGL calls moderngl 5.13 cannot make, through ctypes on the current context.

moderngl makes cube textures (``ctx.texture_cube``, ``ctx.depth_texture_cube``) but cannot attach
one to a framebuffer, and it has no depth texture array. Both are one ``glFramebufferTexture``
away: this module creates those framebuffers (and the depth array texture) by name and hands
them back to moderngl with ``ctx.detect_framebuffer(name)``, so the rest of the host uses them
like any other framebuffer (``use``, ``clear``; ``release`` deletes the GL name).

The functions come from ``libGL.so.1`` (glvnd dispatches to whichever context is current: the
EGL context of ``shaderplay.headless`` or the window's GLX one). Only GL 4.5 core entry points.
"""

from __future__ import annotations

import ctypes
from typing import Any

GL_FRAMEBUFFER = 0x8D40
GL_COLOR_ATTACHMENT0 = 0x8CE0
GL_DEPTH_ATTACHMENT = 0x8D00
GL_FRAMEBUFFER_COMPLETE = 0x8CD5
GL_FRAMEBUFFER_BINDING = 0x8CA6
GL_TEXTURE_2D_ARRAY = 0x8C1A
GL_TEXTURE_BINDING_2D_ARRAY = 0x8C1D
GL_TEXTURE_CUBE_MAP_POSITIVE_X = 0x8515
GL_TEXTURE0 = 0x84C0
GL_DEPTH_COMPONENT24 = 0x81A6
GL_DEPTH_COMPONENT32F = 0x8CAC
GL_DEPTH_COMPONENT = 0x1902
GL_FLOAT = 0x1406
GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER = 0x2801, 0x2800
GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T = 0x2802, 0x2803
GL_TEXTURE_COMPARE_MODE = 0x884C
GL_NEAREST, GL_LINEAR, GL_CLAMP_TO_EDGE, GL_NONE = 0x2600, 0x2601, 0x812F, 0
GL_PACK_ALIGNMENT = 0x0D05
GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F

_STATUS = {0x8CD6: "INCOMPLETE_ATTACHMENT", 0x8CD7: "INCOMPLETE_MISSING_ATTACHMENT",
           0x8CDB: "INCOMPLETE_DRAW_BUFFER", 0x8CDC: "INCOMPLETE_READ_BUFFER",
           0x8CDD: "UNSUPPORTED", 0x8D56: "INCOMPLETE_MULTISAMPLE",
           0x8DA8: "INCOMPLETE_LAYER_TARGETS", 0x8219: "UNDEFINED"}

_LIB: Any = None
_u = ctypes.c_uint
_pu = ctypes.POINTER(ctypes.c_uint)
_SIGNATURES = {
    "glGenFramebuffers": (None, [ctypes.c_int, _pu]),
    "glDeleteFramebuffers": (None, [ctypes.c_int, _pu]),
    "glBindFramebuffer": (None, [_u, _u]),
    "glFramebufferTexture": (None, [_u, _u, _u, ctypes.c_int]),
    "glFramebufferTextureLayer": (None, [_u, _u, _u, ctypes.c_int, ctypes.c_int]),
    "glFramebufferTexture2D": (None, [_u, _u, _u, _u, ctypes.c_int]),
    "glCheckFramebufferStatus": (_u, [_u]),
    "glDrawBuffers": (None, [ctypes.c_int, _pu]),
    "glReadBuffer": (None, [_u]),
    "glGenTextures": (None, [ctypes.c_int, _pu]),
    "glDeleteTextures": (None, [ctypes.c_int, _pu]),
    "glBindTexture": (None, [_u, _u]),
    "glActiveTexture": (None, [_u]),
    "glTexImage3D": (None, [_u, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                            ctypes.c_int, ctypes.c_int, _u, _u, ctypes.c_void_p]),
    "glTexParameteri": (None, [_u, _u, ctypes.c_int]),
    "glGetTexImage": (None, [_u, ctypes.c_int, _u, _u, ctypes.c_void_p]),
    "glGetIntegerv": (None, [_u, ctypes.POINTER(ctypes.c_int)]),
    "glGetTexLevelParameteriv": (None, [_u, ctypes.c_int, _u, ctypes.POINTER(ctypes.c_int)]),
    "glPixelStorei": (None, [_u, ctypes.c_int]),
    "glIsTexture": (ctypes.c_ubyte, [_u]),
    "glIsFramebuffer": (ctypes.c_ubyte, [_u]),
    "glEnable": (None, [_u]),
}


class GLRawError(RuntimeError):
    """A raw GL call could not be made or left an incomplete framebuffer."""


def gl() -> Any:
    """``libGL.so.1`` with the signatures above (loaded once)."""
    global _LIB
    if _LIB is None:
        for name in ("libGL.so.1", "libOpenGL.so.0", "libGL.so"):
            try:
                lib = ctypes.CDLL(name)
            except OSError:
                continue
            for fn, (res, args) in _SIGNATURES.items():
                f = getattr(lib, fn)
                f.restype, f.argtypes = res, args
            _LIB = lib
            break
        else:
            raise GLRawError("cube-map and layered-depth targets need libGL.so.1 (glvnd) for "
                             "raw GL calls; it was not found")
    return _LIB


def texture_samples(texture: Any, requested: int) -> int:
    """The samples per pixel a multisample texture really has: drivers may round the count up
    (llvmpipe makes every 2x a 4x). ``requested`` when GL cannot be asked."""
    try:
        lib = gl()
        binding = ctypes.c_int(0)
        lib.glGetIntegerv(0x9104, ctypes.byref(binding))  # GL_TEXTURE_BINDING_2D_MULTISAMPLE
        lib.glBindTexture(0x9100, texture.glo)  # GL_TEXTURE_2D_MULTISAMPLE
        n = ctypes.c_int(0)
        lib.glGetTexLevelParameteriv(0x9100, 0, 0x9106, ctypes.byref(n))  # GL_TEXTURE_SAMPLES
        lib.glBindTexture(0x9100, binding.value)
        return int(n.value) if n.value > 0 else requested
    except (GLRawError, OSError, AttributeError):
        return requested


def _current_fbo() -> int:
    v = ctypes.c_int(0)
    gl().glGetIntegerv(GL_FRAMEBUFFER_BINDING, ctypes.byref(v))
    return v.value


def framebuffer(ctx: Any, colors: list[tuple[int, int | None]], depth: tuple[int, int | None]
                | None, size: tuple[int, int]) -> Any:
    """A moderngl Framebuffer over raw attachments.

    ``colors``/``depth``: ``(texture name, face)`` with ``face`` None for the whole (layered)
    texture — a cube map or an array, every layer attachable by ``gl_Layer`` — or a layer index
    (a cube face or an array layer) for a single-layer framebuffer. Raises on an incomplete one.
    """
    g = gl()
    prev = _current_fbo()
    name = _u(0)
    g.glGenFramebuffers(1, ctypes.byref(name))
    g.glBindFramebuffer(GL_FRAMEBUFFER, name)
    try:
        attachments = [(GL_COLOR_ATTACHMENT0 + i, c) for i, c in enumerate(colors)]
        if depth is not None:
            attachments.append((GL_DEPTH_ATTACHMENT, depth))
        for point, (tex, layer) in attachments:
            if layer is None:
                g.glFramebufferTexture(GL_FRAMEBUFFER, point, tex, 0)
            else:
                g.glFramebufferTextureLayer(GL_FRAMEBUFFER, point, tex, 0, layer)
        n = max(1, len(colors))
        bufs = (_u * n)(*([GL_COLOR_ATTACHMENT0 + i for i in range(len(colors))] or [GL_NONE]))
        g.glDrawBuffers(n, bufs)
        g.glReadBuffer(GL_COLOR_ATTACHMENT0 if colors else GL_NONE)
        status = g.glCheckFramebufferStatus(GL_FRAMEBUFFER)
        if status != GL_FRAMEBUFFER_COMPLETE:
            raise GLRawError(f"framebuffer of {size[0]}x{size[1]} is incomplete: "
                             f"{_STATUS.get(status, hex(status))}")
    except Exception:
        g.glBindFramebuffer(GL_FRAMEBUFFER, prev)
        g.glDeleteFramebuffers(1, ctypes.byref(name))
        raise
    g.glBindFramebuffer(GL_FRAMEBUFFER, prev)
    fbo = ctx.detect_framebuffer(name.value)
    _ = ctx.error  # detect_framebuffer queries a missing attachment: clear its INVALID_OPERATION
    return fbo


def seamless_cube_maps() -> None:
    """Filter across cube faces (GL core leaves it off; a global switch, harmless to repeat)."""
    gl().glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS)


class DepthArray:
    """A depth ``GL_TEXTURE_2D_ARRAY`` (moderngl has none), sampled raw (no comparison).

    Quacks like a moderngl texture where the host needs one: ``use(unit)``, ``glo``, ``size``,
    ``layers``, ``read()`` (float32 depth, layer after layer), ``release()``.
    """

    def __init__(self, size: tuple[int, int], layers: int, dtype: str = "f4") -> None:
        g = gl()
        self.size, self.layers = tuple(size), int(layers)
        fmt = GL_DEPTH_COMPONENT32F if dtype == "f4" else GL_DEPTH_COMPONENT24
        name = _u(0)
        g.glGenTextures(1, ctypes.byref(name))
        self.glo = name.value
        with _bound_array(self.glo):
            g.glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, fmt, size[0], size[1], layers, 0,
                           GL_DEPTH_COMPONENT, GL_FLOAT, None)
            for p, v in ((GL_TEXTURE_MIN_FILTER, GL_NEAREST), (GL_TEXTURE_MAG_FILTER, GL_NEAREST),
                         (GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE),
                         (GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE), (GL_TEXTURE_COMPARE_MODE, GL_NONE)):
                g.glTexParameteri(GL_TEXTURE_2D_ARRAY, p, v)

    def use(self, location: int = 0) -> None:
        g = gl()
        g.glActiveTexture(GL_TEXTURE0 + location)
        g.glBindTexture(GL_TEXTURE_2D_ARRAY, self.glo)

    def read(self) -> bytes:
        import numpy as np

        w, h = self.size
        out = np.empty((self.layers, h, w), np.float32)
        with _bound_array(self.glo):
            gl().glPixelStorei(GL_PACK_ALIGNMENT, 4)
            gl().glGetTexImage(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                               out.ctypes.data)
        return out.tobytes()

    def release(self) -> None:
        if self.glo:
            gl().glDeleteTextures(1, ctypes.byref(_u(self.glo)))
            self.glo = 0


class _bound_array:
    """Bind a 2D-array texture on unit 0 for a moment, restoring the previous binding."""

    def __init__(self, glo: int) -> None:
        self.glo = glo

    def __enter__(self) -> None:
        v = ctypes.c_int(0)
        gl().glActiveTexture(GL_TEXTURE0)
        gl().glGetIntegerv(GL_TEXTURE_BINDING_2D_ARRAY, ctypes.byref(v))
        self.prev = v.value
        gl().glBindTexture(GL_TEXTURE_2D_ARRAY, self.glo)

    def __exit__(self, *exc: object) -> None:
        gl().glBindTexture(GL_TEXTURE_2D_ARRAY, self.prev)


def _next_name(gen: Any, delete: Any) -> int:
    name = _u(0)
    gen(1, ctypes.byref(name))
    delete(1, ctypes.byref(name))
    return name.value


def live_names(last: int | None = None) -> dict[str, int]:
    """Live texture and framebuffer names of the current context, probed up to the next free
    name (Mesa hands out increasing names) or ``last`` (leak tests: moderngl's own object count
    does not see the objects made here)."""
    g = gl()
    tex_end = last or _next_name(g.glGenTextures, g.glDeleteTextures) + 64
    fbo_end = last or _next_name(g.glGenFramebuffers, g.glDeleteFramebuffers) + 64
    return {"textures": sum(1 for n in range(1, tex_end) if g.glIsTexture(n)),
            "framebuffers": sum(1 for n in range(1, fbo_end) if g.glIsFramebuffer(n))}
