"""Floor for bench_app's startup: the same libraries, one cleared frame, nothing of shaderplay.

    SHADERPLAY_FIRST_FRAME=/tmp/stamp python benchmarks/minimal_window.py

Imports moderngl-window and imgui-bundle (what any such app pays), opens a glfw window, clears
it, presents once and writes the wall-clock time of that swap to ``$SHADERPLAY_FIRST_FRAME``.
"""

from __future__ import annotations

import os
import time

import moderngl_window as mglw
from imgui_bundle import imgui, implot  # noqa: F401  (the import cost is the point)


def main() -> None:
    """Open, clear, swap once, stamp."""
    wnd = mglw.get_local_window_cls("glfw")(title="floor", gl_version=(4, 1), size=(1280, 800),
                                              resizable=True, vsync=False, samples=0)
    wnd.ctx.clear(0.1, 0.1, 0.12, 1.0)
    wnd.swap_buffers()
    with open(os.environ["SHADERPLAY_FIRST_FRAME"], "a", encoding="utf-8") as f:
        f.write(f"floor first-frame {time.time():.6f}\n")
    wnd.destroy()


if __name__ == "__main__":
    main()
