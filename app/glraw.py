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
from typing import Any, NamedTuple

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
    "glTexImage2D": (None, [_u, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                            ctypes.c_int, _u, _u, ctypes.c_void_p]),
    "glTexParameteri": (None, [_u, _u, ctypes.c_int]),
    "glGetTexImage": (None, [_u, ctypes.c_int, _u, _u, ctypes.c_void_p]),
    "glGetIntegerv": (None, [_u, ctypes.POINTER(ctypes.c_int)]),
    "glGetTexLevelParameteriv": (None, [_u, ctypes.c_int, _u, ctypes.POINTER(ctypes.c_int)]),
    "glPixelStorei": (None, [_u, ctypes.c_int]),
    "glIsTexture": (ctypes.c_ubyte, [_u]),
    "glIsFramebuffer": (ctypes.c_ubyte, [_u]),
    "glEnable": (None, [_u]),
    "glBindBuffer": (None, [_u, _u]),
    "glGetTexParameteriv": (None, [_u, _u, ctypes.POINTER(ctypes.c_int)]),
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


_GL_TEXTURE_3D, _GL_TEXTURE_2D, _GL_TEXTURE_CUBE_MAP = 0x806F, 0x0DE1, 0x8513
#: moderngl texture class -> (target, binding query)
_TEX_TARGETS = {"Texture": (_GL_TEXTURE_2D, 0x8069), "TextureArray": (GL_TEXTURE_2D_ARRAY, 0x8C1D),
                "Texture3D": (_GL_TEXTURE_3D, 0x806A), "TextureCube": (_GL_TEXTURE_CUBE_MAP, 0x8514)}
_FORMATS = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}      # RED, RG, RGB, RGBA
_TYPES = {"uint8": 0x1401, "uint16": 0x1403, "float16": 0x140B, "float32": 0x1406}


class Level2D(NamedTuple):
    """A 2D mip level as bytes (``dtype``: uint8, uint16 or float32), for
    :func:`upload_mip_levels` without numpy."""

    width: int
    height: int
    components: int
    dtype: str
    data: bytes


def upload_mip_levels(texture: Any, levels: list[Any]) -> None:
    """Define mip levels 1.. of a moderngl texture from arrays (level i of the chain at index
    i - 1), in the texture's own internal format, and make them all of its levels.

    ``levels``: numpy arrays shaped like the texture's data at each level ((H, W, C);
    (L, H, W, C) for an array or a 3D texture; (6, S, S, C) for a cube map). What
    ``build_mipmaps`` does, without Mesa's blitter: llvmpipe JIT-compiles the blitter's shader
    in every process (~90 ms the first time per texture kind), its disk cache does not keep it.
    """
    g = gl()
    target, binding_query = _TEX_TARGETS[type(texture).__name__]
    ints = {q: ctypes.c_int(0) for q in (0x84E0, 0x0CF5, 0x88EF)}
    for q, v in ints.items():  # ACTIVE_TEXTURE, UNPACK_ALIGNMENT, PIXEL_UNPACK_BUFFER_BINDING
        g.glGetIntegerv(q, ctypes.byref(v))
    g.glActiveTexture(GL_TEXTURE0)
    unit0 = ctypes.c_int(0)
    g.glGetIntegerv(binding_query, ctypes.byref(unit0))
    g.glBindTexture(target, texture.glo)
    if ints[0x88EF].value:
        g.glBindBuffer(0x88EC, 0)  # GL_PIXEL_UNPACK_BUFFER: read from client memory
    g.glPixelStorei(0x0CF5, 1)
    try:
        face0 = GL_TEXTURE_CUBE_MAP_POSITIVE_X if target == _GL_TEXTURE_CUBE_MAP else target
        ifmt = ctypes.c_int(0)
        g.glGetTexLevelParameteriv(face0, 0, 0x1003, ctypes.byref(ifmt))  # INTERNAL_FORMAT
        for level, a in enumerate(levels, start=1):
            if isinstance(a, Level2D):
                g.glTexImage2D(target, level, ifmt.value, a.width, a.height, 0,
                               _FORMATS[a.components], _TYPES[a.dtype], a.data)
                continue
            fmt, typ = _FORMATS[a.shape[-1]], _TYPES[a.dtype.name]
            if target == _GL_TEXTURE_2D:
                h, w = a.shape[:2]
                g.glTexImage2D(target, level, ifmt.value, w, h, 0, fmt, typ, a.ctypes.data)
            elif target == _GL_TEXTURE_CUBE_MAP:
                s = a.shape[1]
                for face in range(6):
                    g.glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, level, ifmt.value, s, s,
                                   0, fmt, typ, a[face].ctypes.data)
            else:
                d, h, w = a.shape[:3]
                g.glTexImage3D(target, level, ifmt.value, w, h, d, 0, fmt, typ, a.ctypes.data)
        g.glTexParameteri(target, 0x813C, 0)            # TEXTURE_BASE_LEVEL
        g.glTexParameteri(target, 0x813D, len(levels))  # TEXTURE_MAX_LEVEL
    finally:
        g.glPixelStorei(0x0CF5, ints[0x0CF5].value)
        if ints[0x88EF].value:
            g.glBindBuffer(0x88EC, ints[0x88EF].value)
        g.glBindTexture(target, unit0.value)
        g.glActiveTexture(ints[0x84E0].value)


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
