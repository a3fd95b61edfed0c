"""`shaderplay info`: versions, the GL renderer, and which window backends and headless paths
work here (headless setups are where users of glslViewer and moderngl get stuck)."""

from __future__ import annotations

import functools
import importlib
import importlib.metadata as md
import os
import platform
import subprocess
import sys
from pathlib import Path

PACKAGES = (
    "moderngl",
    "moderngl-window",
    "imgui-bundle",
    "numpy",
    "trimesh",
    "scipy",
    "pillow",
    "glfw",
    "watchdog",
)
BACKENDS = ("glfw", "pyglet", "headless")

_PROBE = """
import moderngl, sys
ctx = moderngl.create_standalone_context(backend=sys.argv[1]) if sys.argv[1] else \\
    moderngl.create_standalone_context()
print(ctx.info["GL_RENDERER"], "|", ctx.info["GL_VERSION"])
"""


_WINDOW_PROBE = {
    "glfw": """
import glfw, sys
if not glfw.init():
    sys.exit("glfw.init() failed")
glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 4); glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 1)
glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
w = glfw.create_window(64, 64, "probe", None, None)
if not w:
    sys.exit("could not create an OpenGL 4.1 core window")
glfw.make_context_current(w)
import moderngl
ctx = moderngl.create_context()
print(ctx.info["GL_RENDERER"], "|", ctx.info["GL_VERSION"])
""",
    "pyglet": """
import pyglet
cfg = pyglet.gl.Config(major_version=4, minor_version=1, forward_compatible=True, double_buffer=True)
w = pyglet.window.Window(64, 64, visible=False, config=cfg)
import moderngl
ctx = moderngl.create_context()
print(ctx.info["GL_RENDERER"], "|", ctx.info["GL_VERSION"])
""",
}


def _run_probe(code: str, *args: str) -> str:
    try:
        r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                           timeout=20)
    except subprocess.TimeoutExpired:
        return "no (timed out)"
    if r.returncode == 0:
        return "yes: " + r.stdout.strip().splitlines()[-1]
    last = (r.stderr.strip().splitlines() or ["failed"])[-1]
    return f"no ({last[:120]})"


@functools.cache
def _probe(backend: str) -> str:
    """Try a standalone context in a child process (a failing driver can abort the process)."""
    return _run_probe(_PROBE, backend)


def print_info() -> int:
    print(f"shaderplay {md.version('shaderplay') if _has('shaderplay') else '(not installed)'}")
    print(f"python     {platform.python_version()} on {platform.platform()}")
    for pkg in PACKAGES:
        print(f"{pkg:<16} {md.version(pkg) if _has(pkg) else 'MISSING'}")
    print()
    print("headless rendering (shaderplay render / tests):")
    print(f"  EGL standalone context:  {_probe('egl')}")
    print(f"  default (GLX/WGL/CGL):   {_probe('')}")
    print()
    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    print(
        f"display: {display or 'none (use shaderplay render, or shaderplay run --window headless)'}"
    )
    print("window backends (shaderplay run --window NAME):")
    for b in BACKENDS:
        mod = {"glfw": "glfw", "pyglet": "pyglet", "headless": "moderngl"}[b]
        try:
            importlib.import_module(mod)
        except Exception as e:  # an import can fail in many ways (missing libGL, ...)
            print(f"  {b:<9} unavailable ({e})")
            continue
        if b == "headless":
            ok = "works (EGL)" if _probe("egl").startswith("yes") else "no EGL context"
        elif not display:
            ok = "installed; no display to open a window on"
        else:
            ok = _run_probe(_WINDOW_PROBE[b])
        print(f"  {b:<9} {ok}")
    print()
    print_caches()
    return 0


def _folder_usage(folder: Path) -> tuple[int, int]:
    """(entries, bytes) of a cache folder's files (0, 0 when it does not exist)."""
    n = size = 0
    try:
        for e in os.scandir(folder):
            if e.is_file(follow_symlinks=False) and not e.name.startswith("."):
                n += 1
                size += e.stat().st_size
    except OSError:
        pass
    return n, size


def print_caches() -> None:
    """Where shaderplay's disk caches are, how full, and how to empty or turn off each one."""
    from shaderplay import bake, meshcache, texcache

    print("caches (delete a folder to empty it; set its variable to 0 to turn it off):")
    for name, folder, env, limit in (
            ("meshes", meshcache.cache_dir(), meshcache.LIMIT_ENV, meshcache.limit_bytes()),
            ("textures", texcache.cache_dir(), texcache.LIMIT_ENV, texcache.limit_bytes()),
            ("bakes", bake.cache_dir(), None, None)):
        n, size = _folder_usage(folder)
        cap = "" if limit is None else \
            f" of {limit / 2**20:.0f} MB ({env})" if limit else f" (off: {env}=0)"
        used = f"{size / 2**20:.1f} MB" if size >= 2**20 else f"{size / 1024:.0f} KB"
        print(f"  {name:<9} {folder}: {n} entr{'y' if n == 1 else 'ies'}, {used}{cap}")
    off = any(os.environ.get(v, "").strip().lower() in ("1", "true", "yes", "on")
              for v in ("MESA_SHADER_CACHE_DISABLE", "MESA_GLSL_CACHE_DISABLE"))
    mesa = os.environ.get("MESA_SHADER_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache"), "mesa_shader_cache")
    print(f"  {'shaders':<9} {mesa} (Mesa's: compiled programs; "
          f"{'off: MESA_SHADER_CACHE_DISABLE' if off else 'MESA_SHADER_CACHE_DIR moves it'})")


def _has(pkg: str) -> bool:
    try:
        md.version(pkg)
        return True
    except md.PackageNotFoundError:
        return False
