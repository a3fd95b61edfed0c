"""GL object names, for cleaning up after moderngl 5.13, which leaks the program and its
compiled shaders when ``ctx.program()`` fails (one of each per failed reload). Kept out of
app/reload.py so the render path does not import the file watcher."""

from __future__ import annotations

from typing import Any

# moderngl 5.13 leaks the program object and the already-compiled shaders when ctx.program()
# fails (a compile or link error): one program + one shader per failed reload. GL names of
# programs and shaders come from one sequence (monotonic in Mesa), so the objects made by the
# failed call are exactly the live names between two watermarks taken around it, on this thread.
_GL_LIB: Any = None


def _gl() -> Any:
    global _GL_LIB
    if _GL_LIB is None:
        import ctypes

        _GL_LIB = False
        for name in ("libGL.so.1", "libOpenGL.so.0", "libGL.so"):
            try:
                lib = ctypes.CDLL(name)
            except OSError:
                continue
            u, p = ctypes.c_uint, ctypes.POINTER(ctypes.c_uint)
            for fn, res, args in (("glCreateShader", u, [u]), ("glDeleteShader", None, [u]),
                                  ("glDeleteProgram", None, [u]),
                                  ("glIsShader", ctypes.c_ubyte, [u]),
                                  ("glIsProgram", ctypes.c_ubyte, [u]),
                                  ("glGetAttachedShaders", None, [u, ctypes.c_int,
                                                                  ctypes.POINTER(ctypes.c_int), p])):
                f = getattr(lib, fn)
                f.restype, f.argtypes = res, args
            _GL_LIB = lib
            break
    return _GL_LIB or None


def gl_name_mark() -> int | None:
    """The next program/shader name of the current context (None if it can't be known)."""
    gl = _gl()
    if gl is None:
        return None
    try:
        n = gl.glCreateShader(0x8B31)  # GL_VERTEX_SHADER
    except Exception:
        return None
    if not n:
        return None
    gl.glDeleteShader(n)
    return int(n)


def release_failed_program(mark: int | None) -> int:
    """Delete the programs/shaders a failed ``ctx.program`` left behind since ``mark``."""
    import ctypes

    end = gl_name_mark()
    gl = _gl()
    if mark is None or end is None or gl is None or not (mark < end <= mark + 64):
        return 0
    deleted = 0
    for n in range(mark + 1, end):
        if gl.glIsProgram(n):
            shaders = (ctypes.c_uint * 8)()
            count = ctypes.c_int(0)
            gl.glGetAttachedShaders(n, 8, ctypes.byref(count), shaders)
            gl.glDeleteProgram(n)
            for s in shaders[:count.value]:
                gl.glDeleteShader(s)
            deleted += 1
        elif gl.glIsShader(n):
            gl.glDeleteShader(n)
            deleted += 1
    return deleted


def leaked_gl_names(first: int = 1, last: int | None = None) -> int:
    """Count live program/shader names in [first, last) (tests: nothing left behind)."""
    gl = _gl()
    end = last if last is not None else (gl_name_mark() or first)
    if gl is None:
        return 0
    return sum(1 for n in range(first, end) if gl.glIsProgram(n) or gl.glIsShader(n))
