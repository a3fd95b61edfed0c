"""Tests for app.imgui_backend: what a user sees and what their input does.

Most tests drive a moderngl-window ``WindowConfig`` on the headless (EGL) backend and call its
``on_*`` event handlers directly, exactly like a real backend would (the Dear ImGui test engine
deadlocks inside a moderngl-window loop). One test runs a real glfw window under Xvfb in a child
process and drives it with xdotool.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import moderngl
import moderngl_window as mglw
import numpy as np
import pytest
from imgui_bundle import imgui, implot

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from shaderplay.imgui_backend import ImguiLayer, SyntheticKeys  # noqa: E402

from tests.gui_input import center, click, frames, mods, tap, type_text  # noqa: E402

CLEAR = (0.1, 0.2, 0.3)
CLEAR_U8 = np.array([round(c * 255) for c in CLEAR], dtype=np.int16)
SCREENSHOT = Path("/tmp/imgui_check.png")


class GuiApp(mglw.WindowConfig):
    """Minimal host wired the way docs/imgui.md tells the real host to do it."""

    gl_version = (3, 3)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.gui = ImguiLayer.from_window(self.wnd)
        self.build: Callable[[GuiApp], None] = lambda app: None
        self.rects: dict[str, tuple[float, float, float, float]] = {}
        self.passed_to_host: list[str] = []  # input the GUI did not want (camera would get it)
        self.capture_next = False
        self.captured: np.ndarray | None = None

    # -- frame ------------------------------------------------------------------------------
    def on_render(self, time: float, frame_time: float) -> None:
        self.wnd.use()
        self.ctx.clear(*CLEAR, 1.0)
        # ... the scene and the sRGB present pass would go here ...
        self.gui.new_frame(self.wnd.size, self.wnd.buffer_size, frame_time)
        self.build(self)
        self.gui.end_frame_and_render(self.wnd.fbo)
        if self.capture_next:
            self.captured = read_rgb(self.wnd.fbo)
            self.capture_next = False

    # -- events: GUI first, host only if the GUI does not want it ----------------------------
    def on_resize(self, width: int, height: int) -> None:
        self.gui.events.resize(*self.wnd.size, *self.wnd.buffer_size)

    def on_key_event(self, key, action, modifiers) -> None:
        if not self.gui.events.key_event(key, action, modifiers):
            self.passed_to_host.append("key")

    def on_unicode_char_entered(self, char: str) -> None:
        if not self.gui.events.unicode_char_entered(char):
            self.passed_to_host.append("char")

    def on_mouse_position_event(self, x, y, dx, dy) -> None:
        if not self.gui.events.mouse_position_event(x, y, dx, dy):
            self.passed_to_host.append("move")

    def on_mouse_drag_event(self, x, y, dx, dy) -> None:
        if not self.gui.events.mouse_drag_event(x, y, dx, dy):
            self.passed_to_host.append("drag")

    def on_mouse_press_event(self, x, y, button) -> None:
        if not self.gui.events.mouse_press_event(x, y, button):
            self.passed_to_host.append("press")

    def on_mouse_release_event(self, x, y, button) -> None:
        if not self.gui.events.mouse_release_event(x, y, button):
            self.passed_to_host.append("release")

    def on_mouse_scroll_event(self, x_offset, y_offset) -> None:
        if not self.gui.events.mouse_scroll_event(x_offset, y_offset):
            self.passed_to_host.append("scroll")

    def on_close(self) -> None:
        self.gui.shutdown()


def read_rgb(fbo: moderngl.Framebuffer) -> np.ndarray:
    """Read a framebuffer as a top-down HxWx3 uint8 array."""
    w, h = fbo.size
    data = np.frombuffer(fbo.read(components=3, alignment=1), dtype=np.uint8)
    return data.reshape(h, w, 3)[::-1].copy()


# -- the GUI under test ---------------------------------------------------------------------


class State:
    def __init__(self) -> None:
        self.value = 10.0
        self.text = ""
        self.clicks = 0


def controls(state: State) -> Callable[[GuiApp], None]:
    """A window with text, a button, a slider and a text field at a fixed place."""

    def build(app: GuiApp) -> None:
        imgui.set_next_window_pos((20, 20))
        imgui.set_next_window_size((320, 180))
        imgui.begin("Controls")
        imgui.text("Hello shaderplay")
        app.rects["text"] = rect()
        if imgui.button("Press me"):
            state.clicks += 1
        app.rects["button"] = rect()
        imgui.set_next_item_width(220)
        _, state.value = imgui.slider_float("##value", state.value, 0.0, 100.0, "%.3f")
        app.rects["slider"] = rect()
        imgui.set_next_item_width(220)
        _, state.text = imgui.input_text("##text", state.text)
        app.rects["input"] = rect()
        imgui.end()

    return build


def rect() -> tuple[float, float, float, float]:
    a, b = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    return (a.x, a.y, b.x, b.y)


# -- fixtures -------------------------------------------------------------------------------


@pytest.fixture
def app():
    from moderngl_window.context.headless import Window

    try:
        wnd = Window(size=(480, 320), backend="egl", gl_version=(3, 3))
    except Exception as exc:  # pragma: no cover - no EGL driver at all
        pytest.skip(f"no headless EGL context: {exc}")
    a = GuiApp(ctx=wnd.ctx, wnd=wnd)
    a.t = 0.0
    yield a
    a.on_close()
    wnd.destroy()


# -- tests ----------------------------------------------------------------------------------


def test_headless_window_uses_synthetic_keys(app):
    # moderngl-window's headless Keys are all "undefined"; we must not collapse them onto one key
    assert app.gui.events.keys is SyntheticKeys
    assert len(app.gui.events.key_map) >= 100
    assert app.gui.events.key_map[SyntheticKeys.A] == imgui.Key.a
    assert app.gui.events.key_map[SyntheticKeys.RIGHT_SUPER] == imgui.Key.right_super


def test_glfw_key_map_covers_everything():
    from moderngl_window.context.glfw.keys import Keys
    from shaderplay.imgui_backend import ImguiEvents

    ctx = imgui.create_context()
    try:
        km = ImguiEvents(Keys, context=ctx).key_map
    finally:
        imgui.destroy_context(ctx)
    import glfw

    expected = {
        glfw.KEY_A: imgui.Key.a,
        glfw.KEY_Z: imgui.Key.z,
        glfw.KEY_0: imgui.Key._0,
        glfw.KEY_9: imgui.Key._9,
        glfw.KEY_F1: imgui.Key.f1,
        glfw.KEY_F12: imgui.Key.f12,
        glfw.KEY_ENTER: imgui.Key.enter,
        glfw.KEY_KP_ENTER: imgui.Key.keypad_enter,
        glfw.KEY_ESCAPE: imgui.Key.escape,
        glfw.KEY_TAB: imgui.Key.tab,
        glfw.KEY_BACKSPACE: imgui.Key.backspace,
        glfw.KEY_DELETE: imgui.Key.delete,
        glfw.KEY_HOME: imgui.Key.home,
        glfw.KEY_END: imgui.Key.end,
        glfw.KEY_PAGE_UP: imgui.Key.page_up,
        glfw.KEY_PAGE_DOWN: imgui.Key.page_down,
        glfw.KEY_SPACE: imgui.Key.space,
        glfw.KEY_LEFT: imgui.Key.left_arrow,
        glfw.KEY_DOWN: imgui.Key.down_arrow,
        glfw.KEY_LEFT_CONTROL: imgui.Key.left_ctrl,
        glfw.KEY_RIGHT_CONTROL: imgui.Key.right_ctrl,
        glfw.KEY_LEFT_SHIFT: imgui.Key.left_shift,
        glfw.KEY_RIGHT_ALT: imgui.Key.right_alt,
        glfw.KEY_LEFT_SUPER: imgui.Key.left_super,
    }
    for code, key in expected.items():
        assert km.get(code) == key, (code, key)


def test_window_renders_with_text(app):
    state = State()
    app.build = controls(state)
    frames(app, 3)
    app.capture_next = True
    frames(app)
    img = app.captured
    from PIL import Image

    Image.fromarray(img).save(SCREENSHOT)

    h, w, _ = img.shape
    diff = np.abs(img.astype(np.int16) - CLEAR_U8).sum(axis=2)
    # outside the imgui window: untouched clear colour
    assert diff[h - 40 :, :].max() <= 3
    assert diff[:, 360:].max() <= 3
    # inside: almost everything differs from the clear colour (window background)
    assert (diff[30:190, 30:330] > 10).mean() > 0.95
    # text pixels exist where "Hello shaderplay" is drawn: bright glyph pixels and dark gaps
    x1, y1, x2, y2 = (int(v) for v in app.rects["text"])
    text = img[y1:y2, x1:x2].astype(np.int16).sum(axis=2)
    assert (text > 600).sum() > 60, "no bright glyph pixels: font atlas not uploaded?"
    assert (text < 150).sum() > 60
    # the font atlas is one live GL texture created through the texture protocol
    assert app.gui.renderer.atlas_texture_count == 1


def test_hidpi_framebuffer_scale(app):
    # window of 240x160 points on a 480x320 pixel framebuffer: everything doubles
    state = State()

    def build(a: GuiApp) -> None:
        imgui.set_next_window_pos((10, 10))
        imgui.set_next_window_size((100, 60))
        imgui.begin("hi")
        imgui.text("dpi")
        imgui.end()

    app.build = build

    def render_scaled(capture: bool) -> None:
        app.wnd.use()
        app.ctx.clear(*CLEAR, 1.0)
        app.gui.new_frame((240, 160), (480, 320), 1 / 60)
        app.build(app)
        app.gui.end_frame_and_render(app.wnd.fbo)

    for _ in range(3):
        render_scaled(False)
    img = read_rgb(app.wnd.fbo)
    diff = np.abs(img.astype(np.int16) - CLEAR_U8).sum(axis=2)
    assert (diff[24:136, 24:216] > 10).mean() > 0.95  # window covers 20..220 x 20..140 px
    assert diff[150:, :].max() <= 3 and diff[:, 230:].max() <= 3
    assert diff[:18, :].max() <= 3 and diff[:, :18].max() <= 3
    del state


def test_mouse_drag_changes_slider(app):
    state = State()
    app.build = controls(state)
    frames(app, 2)
    x1, y1, x2, y2 = app.rects["slider"]
    cy = (y1 + y2) / 2
    left = app.wnd.mouse.left
    app.on_mouse_position_event(x1 + 5, cy, 0, 0)
    frames(app)
    app.on_mouse_press_event(x1 + 5, cy, left)
    frames(app)
    assert state.value < 5.0  # clicking near the left end jumps there
    for i in range(1, 11):
        x = x1 + 5 + (x2 - x1) * i / 10
        app.on_mouse_drag_event(x, cy, 0, 0)
        frames(app)
    app.on_mouse_release_event(x2 + 50, cy, left)
    frames(app)
    assert state.value == pytest.approx(100.0)
    assert "press" not in app.passed_to_host and "drag" not in app.passed_to_host


def test_ctrl_click_slider_then_type_exact_value(app):
    state = State()
    app.build = controls(state)
    frames(app, 2)
    keys = app.gui.events.keys
    cx, cy = center(app.rects["slider"])
    # X11 reports the modifier state *before* the event: the Ctrl press itself has ctrl=False
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    frames(app)
    click(app, cx, cy)
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    frames(app)
    assert app.gui.io.want_text_input, "Ctrl+click did not turn the slider into a text field"
    type_text(app, "42.5")
    tap(app, keys.ENTER)
    frames(app, 2)
    assert state.value == 42.5
    assert not app.gui.io.want_text_input


def test_input_text_typing_backspace_and_ctrl_a(app):
    state = State()
    app.build = controls(state)
    frames(app, 2)
    keys = app.gui.events.keys
    click(app, *center(app.rects["input"]))
    assert app.gui.io.want_text_input
    type_text(app, "helloo")
    assert state.text == "helloo"
    tap(app, keys.BACKSPACE)
    assert state.text == "hello"
    # Ctrl+A (letter + modifier) selects all, typing replaces the selection
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_PRESS, mods())
    frames(app)
    tap(app, keys.A, None, mods(ctrl=True))
    app.on_key_event(keys.LEFT_CTRL, keys.ACTION_RELEASE, mods(ctrl=True))
    frames(app)
    type_text(app, "x1")
    assert state.text == "x1"
    # while the field is active the host must not see keys or text
    assert "key" not in app.passed_to_host and "char" not in app.passed_to_host
    # Escape / click outside ends editing; keys then go to the host again
    click(app, 450, 300)
    assert not app.gui.io.want_text_input
    tap(app, keys.W, "w")
    assert "key" in app.passed_to_host


def test_button_click(app):
    state = State()
    app.build = controls(state)
    frames(app, 2)
    click(app, *center(app.rects["button"]))
    assert state.clicks == 1
    click(app, 450, 300)
    assert state.clicks == 1


def test_want_capture_mouse_over_window_only(app):
    state = State()
    app.build = controls(state)
    frames(app, 2)
    app.on_mouse_position_event(100, 100, 0, 0)
    frames(app)
    assert app.gui.want_capture_mouse
    assert app.gui.events.mouse_position_event(101, 100, 1, 0) is True
    app.on_mouse_position_event(450, 300, 0, 0)
    frames(app)
    assert not app.gui.want_capture_mouse
    assert app.gui.events.mouse_position_event(451, 300, 1, 0) is False
    app.on_mouse_scroll_event(0.0, 1.0)  # over empty space: the camera gets the wheel
    assert "scroll" in app.passed_to_host


def test_mouse_wheel_scrolls_window(app):
    def build(a: GuiApp) -> None:
        imgui.set_next_window_pos((20, 20))
        imgui.set_next_window_size((200, 120))
        imgui.begin("list")
        for i in range(50):
            imgui.text(f"line {i}")
        a.scroll = imgui.get_scroll_y()
        imgui.end()

    app.build = build
    frames(app, 2)
    app.on_mouse_position_event(100, 80, 0, 0)
    frames(app)
    app.on_mouse_scroll_event(0.0, -3.0)
    frames(app, 3)
    assert app.scroll > 10


def test_user_texture_image(app):
    tex = app.ctx.texture((4, 4), 4, data=bytes([255, 0, 0, 255]) * 16)
    ref = app.gui.register_texture(tex)

    def build(a: GuiApp) -> None:
        imgui.set_next_window_pos((20, 20))
        imgui.set_next_window_size((200, 150))
        imgui.begin("thumb")
        imgui.image(ref, (64, 64), (0, 1), (1, 0))
        a.rects["image"] = rect()
        imgui.end()

    app.build = build
    frames(app, 3)
    img = read_rgb(app.wnd.fbo)
    x1, y1, x2, y2 = (int(v) for v in app.rects["image"])
    patch = img[y1 + 2 : y2 - 2, x1 + 2 : x2 - 2].astype(np.int16)
    assert patch.size and (patch[..., 0] > 240).all() and (patch[..., 1:] < 15).all()
    app.gui.unregister_texture(tex)
    tex.release()


def test_implot_frame_time_graph_and_big_meshes(app):
    # implot context exists; a frame-time graph plus a >65k-vertex draw list render correctly
    dts = (16.0 + 4.0 * np.sin(np.linspace(0, 12, 240))).astype(np.float32)

    def build(a: GuiApp) -> None:
        imgui.set_next_window_pos((10, 10))
        imgui.set_next_window_size((460, 300))
        imgui.begin("Frame time")
        if implot.begin_plot("##dt", (440, 200)):
            implot.plot_line("ms", dts)
            implot.end_plot()
        a.rects["plot"] = rect()
        dl = imgui.get_window_draw_list()
        for i in range(3000):  # ~3000 * 24 vertices, more than 16-bit indices can address
            x = 20 + (i % 100) * 4.3
            y = 250 + (i // 100) * 1.5
            dl.add_circle_filled((x, y), 1.5, 0xFF00FF00, 12)
        imgui.end()

    app.build = build
    vp = app.wnd.fbo.viewport
    frames(app, 3)
    assert app.wnd.fbo.viewport == vp and app.wnd.fbo.scissor == (0, 0, *app.wnd.fbo.size)
    img = read_rgb(app.wnd.fbo)
    from PIL import Image

    Image.fromarray(img).save(SCREENSHOT.with_name("imgui_check_implot.png"))
    x1, y1, x2, y2 = (int(v) for v in app.rects["plot"])
    plot = img[y1:y2, x1:x2].astype(np.int16)
    assert len(np.unique(plot.reshape(-1, 3), axis=0)) > 20  # frame, grid, labels, line
    green = (img[..., 1] > 200) & (img[..., 0] < 60) & (img[..., 2] < 60)
    assert green[245:300, 15:450].sum() > 2000
    assert imgui.get_draw_data().total_vtx_count > 65536


def test_texture_destroy_requests_release_gl_textures(app):
    r = app.gui.renderer
    created: list[moderngl.Texture] = []
    orig = r._create_texture

    def spy(tex):
        orig(tex)
        created.append(r._atlas_textures[int(tex.tex_id)])

    r._create_texture = spy
    sizes = [10 + 1.5 * i for i in range(120)]

    def build(a: GuiApp) -> None:
        imgui.begin("fonts")
        imgui.push_font(None, sizes[a.i % len(sizes)])
        imgui.text(f"Dynamic font size {a.i}")
        imgui.pop_font()
        imgui.end()

    app.build = build
    peak = 0
    for i in range(300):
        app.i = i
        frames(app)
        peak = max(peak, r.atlas_texture_count)
    assert len(created) > 3, "atlas never grew: test does not exercise WantDestroy"
    live = [t for t in created if not isinstance(t.mglo, moderngl.InvalidObject)]
    assert peak <= 3
    assert len(live) == r.atlas_texture_count <= 2
    # every texture imgui still knows about is backed by exactly our live GL textures
    known = {int(t.tex_id) for t in imgui.get_platform_io().textures if int(t.tex_id)}
    assert known == set(r._atlas_textures)
    app.gui.shutdown()
    assert all(isinstance(t.mglo, moderngl.InvalidObject) for t in created)


def test_shutdown_releases_everything():
    ctx = moderngl.create_context(standalone=True, backend="egl")
    fbo = ctx.framebuffer(color_attachments=[ctx.texture((64, 64), 4)])
    layer = ImguiLayer(ctx)
    layer.new_frame((64, 64))
    imgui.text("x")
    layer.end_frame_and_render(fbo)
    r = layer.renderer
    objs = [r._vao, r._vbo, r._ibo, r._prog, *r._atlas_textures.values()]
    assert implot.get_current_context() is not None
    layer.shutdown()
    assert all(isinstance(o.mglo, moderngl.InvalidObject) for o in objs)
    assert imgui.get_current_context() is None
    ctx.release()


# -- real glfw window under Xvfb, driven by xdotool ------------------------------------------


def test_glfw_window_under_xvfb(xvfb, tmp_path):
    env = {**os.environ, "DISPLAY": xvfb}
    env.pop("WAYLAND_DISPLAY", None)
    out = tmp_path / "glfw.png"
    res = subprocess.run(
        [sys.executable, __file__, "glfw-child", str(out)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    result = json.loads(res.stdout.strip().splitlines()[-1])
    assert result["text_pixels"] > 60 and result["dark_pixels"] > 60
    assert result["outside_untouched"]
    assert result["atlas_textures"] == 1
    if result.get("xdotool"):
        # real X input through glfw -> moderngl-window -> ImguiEvents
        assert result["clicks"] == 1
        assert result["text"] == "hello"
        assert result["value"] == 42.5
        assert result["captured_over"] and not result["captured_after_leave"]


def _glfw_child(png: str) -> None:
    """Run GuiApp in a real glfw window; optionally drive it with xdotool; print JSON."""
    from moderngl_window.context.glfw import Window
    from PIL import Image

    wnd = Window(title="imgui-xvfb-test", size=(480, 320), vsync=False, resizable=False)
    app = GuiApp(ctx=wnd.ctx, wnd=wnd)
    state = State()
    app.build = controls(state)
    t = [0.0]

    def run(n: int) -> None:
        for _ in range(n):
            t[0] += 1 / 60
            wnd.render(t[0], 1 / 60)
            wnd.swap_buffers()  # also polls events
            time.sleep(0.005)

    run(5)
    app.capture_next = True
    run(1)
    img = app.captured
    Image.fromarray(img).save(png)
    x1, y1, x2, y2 = (int(v) for v in app.rects["text"])
    text = img[y1:y2, x1:x2].astype(np.int16).sum(axis=2)
    diff = np.abs(img.astype(np.int16) - CLEAR_U8).sum(axis=2)
    result = {
        "text_pixels": int((text > 600).sum()),
        "dark_pixels": int((text < 150).sum()),
        "outside_untouched": bool(diff[:, 360:].max() <= 3),
        "atlas_textures": app.gui.renderer.atlas_texture_count,
        "keys_module": app.gui.events.keys.__module__,
    }

    if shutil.which("xdotool"):
        wid = subprocess.run(
            ["xdotool", "search", "--name", "imgui-xvfb-test"], capture_output=True, text=True
        ).stdout.split()
        if wid:
            w = wid[0]

            def xdo(*args: str) -> None:
                subprocess.run(["xdotool", *args], check=True, timeout=10)
                run(4)

            xdo("windowfocus", w)
            bx, by = center(app.rects["button"])
            xdo("mousemove", "--window", w, str(int(bx)), str(int(by)))
            xdo("click", "1")
            ix, iy = center(app.rects["input"])
            xdo("mousemove", "--window", w, str(int(ix)), str(int(iy)))
            xdo("click", "1")
            for ch in "hello":
                xdo("type", "--delay", "20", ch)
            xdo("key", "Return")  # (Escape would revert the edit)
            sx, sy = center(app.rects["slider"])
            xdo("mousemove", "--window", w, str(int(sx)), str(int(sy)))
            xdo("keydown", "ctrl")
            xdo("click", "1")
            xdo("keyup", "ctrl")
            for ch in "42.5":
                xdo("type", "--delay", "20", ch)
            xdo("key", "Return")
            run(4)
            xdo("mousemove", "--window", w, "100", "100")
            over = app.gui.want_capture_mouse
            xdo("mousemove", "700", "550")  # leave the window: imgui must let go of the mouse
            result.update(captured_over=over, captured_after_leave=app.gui.want_capture_mouse)
            result.update(
                xdotool=True, clicks=state.clicks, text=state.text, value=float(state.value)
            )
    app.on_close()
    wnd.destroy()
    print(json.dumps(result))


def test_pyglet_key_map_under_xvfb(xvfb):
    env = {**os.environ, "DISPLAY": xvfb}
    res = subprocess.run(
        [sys.executable, __file__, "pyglet-keys"],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0, res.stdout + res.stderr
    assert json.loads(res.stdout.strip().splitlines()[-1]) == {"missing": []}


def _pyglet_keys_child() -> None:
    """Print which pyglet key codes do not map to the expected imgui keys (pyglet needs X)."""
    from moderngl_window.context.pyglet.keys import Keys
    from pyglet.window import key
    from shaderplay.imgui_backend import ImguiEvents

    ctx = imgui.create_context()
    km = ImguiEvents(Keys, context=ctx).key_map
    expected = {
        "A": imgui.Key.a,
        "_7": imgui.Key._7,
        "F5": imgui.Key.f5,
        "ENTER": imgui.Key.enter,
        "NUM_ENTER": imgui.Key.keypad_enter,
        "LCTRL": imgui.Key.left_ctrl,
        "RCTRL": imgui.Key.right_ctrl,
        "LALT": imgui.Key.left_alt,
        "RSHIFT": imgui.Key.right_shift,
        "BACKSPACE": imgui.Key.backspace,
        "DELETE": imgui.Key.delete,
        "PAGEUP": imgui.Key.page_up,
        "HOME": imgui.Key.home,
    }
    missing = [n for n, k in expected.items() if km.get(getattr(key, n)) != k]
    imgui.destroy_context(ctx)
    print(json.dumps({"missing": missing}))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "glfw-child":
        _glfw_child(sys.argv[2])
    elif len(sys.argv) == 2 and sys.argv[1] == "pyglet-keys":
        _pyglet_keys_child()
