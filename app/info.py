"""`shaderplay info`: versions, the GL renderer, and which window backends and headless paths
work here (headless setups are where users of glslViewer and moderngl get stuck)."""

from __future__ import annotations

import importlib
import importlib.metadata as md
import os
import platform
import subprocess
import sys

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


def _probe(backend: str) -> str:
    """Try a context in a child process (a failing driver can abort the process)."""
    try:
        r = subprocess.run(
            [sys.executable, "-c", _PROBE, backend], capture_output=True, text=True, timeout=20
        )
    except subprocess.TimeoutExpired:
        return "no (timed out)"
    if r.returncode == 0:
        return "yes: " + r.stdout.strip()
    last = (r.stderr.strip().splitlines() or ["failed"])[-1]
    return f"no ({last[:120]})"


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
            ok = "installed" + ("" if b == "headless" or display else ", needs a display")
        except Exception as e:  # an import can fail in many ways (missing libGL, ...)
            ok = f"unavailable ({e})"
        print(f"  {b:<9} {ok}")
    return 0


def _has(pkg: str) -> bool:
    try:
        md.version(pkg)
        return True
    except md.PackageNotFoundError:
        return False
