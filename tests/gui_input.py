"""Driving a moderngl-window app like a user, through its own event handlers (the Dear ImGui
test engine deadlocks inside a moderngl-window loop). Shared by the GUI, editor and imgui tests;
``app`` is any WindowConfig with ``t``, ``wnd`` and an ``ImguiLayer`` at ``app.gui``."""

from __future__ import annotations

from typing import Any

from moderngl_window.context.base import KeyModifiers


def frames(app: Any, n: int = 1) -> None:
    """Render n frames (each also lets imgui process the queued input)."""
    for _ in range(n):
        app.t += 1 / 60
        app.wnd.use()
        app.wnd.render(app.t, 1 / 60)
        app.wnd.swap_buffers()


def mods(ctrl: bool = False, shift: bool = False, alt: bool = False) -> KeyModifiers:
    m = KeyModifiers()
    m.ctrl, m.shift, m.alt = ctrl, shift, alt
    return m


def tap(app: Any, key: Any, char: str | None = None, modifiers: KeyModifiers | None = None) -> None:
    """Press and release a key like a real backend does (key down, char, key up)."""
    keys = app.gui.events.keys
    m = modifiers or mods()
    app.on_key_event(key, keys.ACTION_PRESS, m)
    if char:
        app.on_unicode_char_entered(char)
    frames(app)
    app.on_key_event(key, keys.ACTION_RELEASE, m)
    frames(app)


def type_text(app: Any, text: str) -> None:
    keys = app.gui.events.keys
    names = {".": "PERIOD", "-": "MINUS", " ": "SPACE", ",": "COMMA", "_": "MINUS",
             "(": "NUMBER_9", ")": "NUMBER_0", ";": "SEMICOLON", "=": "EQUAL"}
    for ch in text:
        name = names.get(ch) or (f"NUMBER_{ch}" if ch.isdigit() else ch.upper())
        tap(app, getattr(keys, name), ch)


def center(r: tuple[float, float, float, float]) -> tuple[float, float]:
    return ((r[0] + r[2]) / 2, (r[1] + r[3]) / 2)


def click(app: Any, x: float, y: float, button: Any = None) -> None:
    b = app.wnd.mouse.left if button is None else button
    app.on_mouse_position_event(x, y, 0, 0)
    frames(app)
    app.on_mouse_press_event(x, y, b)
    frames(app)
    app.on_mouse_release_event(x, y, b)
    frames(app)


def escape_gui(app: Any) -> None:
    """Esc for imgui (cancel a text field, close a popup) — only while imgui has the keyboard,
    because Esc with nothing to cancel quits the app."""
    if app.gui.io.want_capture_keyboard or app.gui.io.want_text_input:
        tap(app, app.gui.events.keys.ESCAPE)


def headless_app(effects_dir: Any, size: tuple[int, int], **options: Any) -> tuple[Any, Any]:
    """(app, window): the real app on moderngl-window's headless EGL window, effects from
    ``effects_dir``, at time 0 with a fixed frame step (skips where there is no EGL at all)."""
    import pytest
    from moderngl_window.context.headless import Window
    from shaderplay.window import AppOptions, ShaderplayApp

    try:
        wnd = Window(size=size, backend="egl", gl_version=(4, 1))
    except Exception as exc:  # pragma: no cover - no EGL at all
        pytest.skip(f"no headless EGL context: {exc}")
    a = ShaderplayApp(ctx=wnd.ctx, wnd=wnd, options=AppOptions(
        effects_dirs=[effects_dir], fixed_dt=1 / 60, backend="headless", **options))
    a.t = 0.0
    return a, wnd


def run_on_display(script: str, display: str) -> Any:
    """``script`` in a new Python process on X display ``display`` (the Xvfb fixture's), run
    from the repository root; the CompletedProcess, output as text."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    env = {**os.environ, "DISPLAY": display}
    env.pop("WAYLAND_DISPLAY", None)
    return subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                          timeout=120, cwd=Path(__file__).resolve().parents[1])
