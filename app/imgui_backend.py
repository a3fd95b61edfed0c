"""Dear ImGui (imgui-bundle >= 1.92) integration for moderngl / moderngl-window.

moderngl-window 3.1.1 ships ``moderngl_window.integrations.imgui_bundle``, but it uses the
pre-1.92 font atlas API (``get_tex_data_as_rgba32``) and crashes with current imgui-bundle.
This module implements the 1.92 texture protocol (``ImGuiBackendFlags_RendererHasTextures``,
``ImTextureData`` create/update/destroy requests) on moderngl, and forwards every
moderngl-window input event (all keys, modifiers, text, mouse, wheel, focus) to imgui.

Three pieces:

* :class:`ModernglImguiRenderer` -- draws ``ImDrawData`` and services texture requests.
* :class:`ImguiEvents` -- translates moderngl-window events to ``ImGuiIO`` events and reports
  whether imgui wants that input.
* :class:`ImguiLayer` -- owns the imgui + implot contexts and ties both together.

See ``docs/imgui.md`` for how to wire it into a ``moderngl_window.WindowConfig``.
"""

from __future__ import annotations

import ctypes
import hashlib
import logging
import struct
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import moderngl
import numpy as np
from imgui_bundle import imgui, implot

log = logging.getLogger(__name__)

from shaderplay.paths import GLSL_DIR  # noqa: E402

_GL_FRAMEBUFFER_SRGB = 0x8DB9
#: one draw command: texture id, first index, index count, clip rect (x1, y1, x2, y2)
_Draw = tuple[int, int, int, float, float, float, float]
_FLT_MAX = 3.402823466e38


def _read_glsl(name: str) -> str:
    """Read a GLSL source file from ``app/glsl``."""
    return (GLSL_DIR / name).read_text(encoding="utf-8")


# --------------------------------------------------------------------------------------------
# Renderer
# --------------------------------------------------------------------------------------------


class ModernglImguiRenderer:
    """Render Dear ImGui draw data with moderngl, implementing the 1.92 texture protocol."""

    def __init__(self, ctx: moderngl.Context) -> None:
        """Create GL objects and advertise texture + vertex-offset support to the current imgui context."""
        if imgui.get_current_context() is None:
            raise RuntimeError("No current imgui context: call imgui.create_context() first")
        self.ctx = ctx
        self._prog = ctx.program(
            vertex_shader=_read_glsl("imgui.vert"),
            fragment_shader=_read_glsl("imgui.frag"),
        )
        self._prog["u_texture"].value = 0
        self._u_proj = self._prog["u_proj"]
        self._vbo_capacity = imgui.VERTEX_SIZE * 8192
        self._ibo_capacity = 4 * 16384
        self._vbo = ctx.buffer(reserve=self._vbo_capacity, dynamic=True)
        self._ibo = ctx.buffer(reserve=self._ibo_capacity, dynamic=True)
        # CPU staging for one write per buffer per frame (grown with the GL buffers)
        self._vtx_stage = np.empty(self._vbo_capacity, np.uint8)
        self._idx_stage = np.empty(self._ibo_capacity // 4, np.uint32)
        self._proj_key: tuple[float, float, float, float] | None = None
        # ImDrawVert = {ImVec2 pos; ImVec2 uv; ImU32 col} -> "2f 2f 4f1" (col normalised RGBA8).
        # Indices are always uploaded as uint32 (vtx_offset / list base folded in on the CPU).
        self._vao = ctx.vertex_array(
            self._prog,
            [(self._vbo, "2f 2f 4f1", "in_pos", "in_uv", "in_color")],
            index_buffer=self._ibo,
            index_element_size=4,
        )
        # GL name -> texture, for atlas textures created on imgui's request
        self._atlas_textures: dict[int, moderngl.Texture] = {}
        # GL name -> texture, for textures the host registered for imgui.image()
        self._user_textures: dict[int, moderngl.Texture] = {}
        self._warned_ids: set[int] = set()
        self._released = False
        #: bumped whenever a texture the draw data can name changes (created, updated,
        #: destroyed, registered, forgotten): part of :meth:`signature`
        self.texture_serial = 0

        io = imgui.get_io()
        io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
        io.backend_flags |= imgui.BackendFlags_.renderer_has_vtx_offset
        max_size = int(ctx.info.get("GL_MAX_TEXTURE_SIZE", 4096))
        pio = imgui.get_platform_io()
        pio.renderer_texture_max_width = max_size
        pio.renderer_texture_max_height = max_size

    # ---- user textures ---------------------------------------------------------------------

    def register_texture(self, texture: moderngl.Texture) -> imgui.ImTextureRef:
        """Make a moderngl texture drawable with ``imgui.image(ref, size)``; returns its ImTextureRef.

        moderngl textures are bottom-up: pass ``uv0=(0, 1), uv1=(1, 0)`` to show them upright.
        """
        self._user_textures[texture.glo] = texture
        self.texture_serial += 1
        return imgui.ImTextureRef(texture.glo)

    def unregister_texture(self, texture: moderngl.Texture) -> None:
        """Forget a texture registered with :meth:`register_texture` (does not release it)."""
        self._user_textures.pop(texture.glo, None)
        self.texture_serial += 1

    @property
    def atlas_texture_count(self) -> int:
        """Number of live GL textures created for imgui (font atlas and friends)."""
        return len(self._atlas_textures)

    # ---- texture protocol ------------------------------------------------------------------

    def update_textures(self, textures: Iterable[imgui.ImTextureData] | None = None) -> None:
        """Service pending ImTextureData create/update/destroy requests."""
        if textures is None:
            textures = imgui.get_platform_io().textures
        for tex in textures:
            if tex.status != imgui.ImTextureStatus.ok:
                self._update_texture(tex)

    def _update_texture(self, tex: imgui.ImTextureData) -> None:
        """Port of ImGui_ImplOpenGL3_UpdateTexture to moderngl."""
        self.texture_serial += 1
        status = tex.status
        if status == imgui.ImTextureStatus.want_create:
            self._create_texture(tex)
        elif status == imgui.ImTextureStatus.want_updates:
            gl_tex = self._atlas_textures.get(int(tex.tex_id))
            if gl_tex is None:  # lost or never created: (re)create from the full pixel data
                self._create_texture(tex)
                return
            self._upload_updates(tex, gl_tex)
            tex.status = imgui.ImTextureStatus.ok
        elif status == imgui.ImTextureStatus.want_destroy and tex.unused_frames > 0:
            self._destroy_texture(tex)

    def _create_texture(self, tex: imgui.ImTextureData) -> None:
        """Create a GL texture for ``tex`` and upload all its pixels."""
        old = self._atlas_textures.pop(int(tex.tex_id), None)
        if old is not None:
            old.release()
        alpha8 = tex.format == imgui.ImTextureFormat.alpha8
        components = 1 if alpha8 else 4
        pixels = np.ascontiguousarray(tex.get_pixels_array())
        gl_tex = self.ctx.texture((tex.width, tex.height), components, data=pixels, alignment=1)
        gl_tex.filter = (moderngl.LINEAR, moderngl.LINEAR)  # imgui needs bilinear (baked lines)
        gl_tex.repeat_x = False
        gl_tex.repeat_y = False
        if alpha8:
            gl_tex.swizzle = "111R"  # Alpha8 -> (1, 1, 1, a)
        self._atlas_textures[gl_tex.glo] = gl_tex
        tex.set_tex_id(gl_tex.glo)
        tex.status = imgui.ImTextureStatus.ok

    @staticmethod
    def _upload_updates(tex: imgui.ImTextureData, gl_tex: moderngl.Texture) -> None:
        """Upload the queued update rectangles of ``tex`` (or its update_rect as a fallback)."""
        bpp = tex.bytes_per_pixel
        full = np.asarray(tex.get_pixels_array()).reshape(tex.height, tex.width, bpp)
        rects = [(r.x, r.y, r.w, r.h) for r in tex.updates]
        if not rects:
            u = tex.update_rect
            rects = [(u.x, u.y, u.w, u.h)]
        for x, y, w, h in rects:
            if w <= 0 or h <= 0:
                continue
            block = np.ascontiguousarray(full[y : y + h, x : x + w])
            gl_tex.write(block, viewport=(x, y, w, h), alignment=1)

    def _destroy_texture(self, tex: imgui.ImTextureData) -> None:
        """Release the GL texture of ``tex`` and mark it destroyed."""
        gl_tex = self._atlas_textures.pop(int(tex.tex_id), None)
        if gl_tex is not None:
            gl_tex.release()
        tex.set_tex_id(0)
        tex.status = imgui.ImTextureStatus.destroyed

    # ---- drawing ---------------------------------------------------------------------------

    def _ensure_capacity(self, vtx_bytes: int, idx_bytes: int) -> None:
        """Grow (orphan) the streaming buffers so this frame's geometry fits."""
        if vtx_bytes > self._vbo_capacity:
            while self._vbo_capacity < vtx_bytes:
                self._vbo_capacity *= 2
        if idx_bytes > self._ibo_capacity:
            while self._ibo_capacity < idx_bytes:
                self._ibo_capacity *= 2
        # orphan every frame: fresh storage, no stall on last frame's draws, VAO stays valid
        self._vbo.orphan(self._vbo_capacity)
        self._ibo.orphan(self._ibo_capacity)

    def _upload(self, draw_data: imgui.ImDrawData) -> list[_Draw]:
        """Copy every draw list into one staging array each (vertices, uint32 indices), write
        each to its orphaned GL buffer once; returns ``(tex, first, count, clip rect)`` draws.

        Indices are rebased on the CPU (list base + ``vtx_offset``): moderngl has no base-vertex
        draw. The staging arrays grow with the buffers and are reused every frame.
        """
        vtx_size = imgui.VERTEX_SIZE
        n_vtx, n_idx = draw_data.total_vtx_count, draw_data.total_idx_count
        self._ensure_capacity(n_vtx * vtx_size, n_idx * 4)
        if self._vtx_stage.nbytes < self._vbo_capacity:
            self._vtx_stage = np.empty(self._vbo_capacity, np.uint8)
        if self._idx_stage.nbytes < self._ibo_capacity:
            self._idx_stage = np.empty(self._ibo_capacity // 4, np.uint32)
        vaddr = self._vtx_stage.ctypes.data
        iaddr = self._idx_stage.ctypes.data
        istage = self._idx_stage
        idx32 = imgui.INDEX_SIZE == 4
        memmove = ctypes.memmove
        draws: list[_Draw] = []
        vtx_base = idx_base = 0
        for dl in draw_data.cmd_lists:
            nv, ni = dl.vtx_buffer.size(), dl.idx_buffer.size()
            if nv == 0 or ni == 0:
                continue
            memmove(vaddr + vtx_base * vtx_size, dl.vtx_buffer.data_address(), nv * vtx_size)
            seg = istage[idx_base : idx_base + ni]
            if idx32:
                memmove(iaddr + idx_base * 4, dl.idx_buffer.data_address(), ni * 4)
            else:  # 16-bit ImDrawIdx: widen (never mutate imgui's memory)
                seg[:] = np.frombuffer(
                    (ctypes.c_ubyte * (ni * 2)).from_address(dl.idx_buffer.data_address()),
                    dtype=np.uint16,
                )
            if vtx_base:
                seg += np.uint32(vtx_base)
            for cmd in dl.cmd_buffer:
                count = cmd.elem_count
                if count == 0:
                    continue
                off = cmd.idx_offset
                if cmd.vtx_offset:
                    seg[off : off + count] += np.uint32(cmd.vtx_offset)
                c = cmd.clip_rect
                draws.append((int(cmd.get_tex_id()), idx_base + off, count, c.x, c.y, c.z, c.w))
            vtx_base += nv
            idx_base += ni
        if idx_base:
            self._vbo.write(self._vtx_stage[: vtx_base * vtx_size])
            self._ibo.write(istage[:idx_base])
        return draws

    def signature(self, draw_data: imgui.ImDrawData) -> bytes | None:
        """A digest of everything ``draw_data`` puts on screen: vertices, indices, every
        command's texture, clip rectangle and range, the display rectangle and the textures'
        serial. Two frames with the same signature draw the same pixels (over the same
        background). None when a texture has requests pending (the frame must be drawn)."""
        textures = draw_data.textures
        if textures is not None:
            for tex in textures:
                if tex.status != imgui.ImTextureStatus.ok:
                    return None
        h = hashlib.blake2b(digest_size=16)
        d, sz, sc = draw_data.display_pos, draw_data.display_size, draw_data.framebuffer_scale
        h.update(struct.pack("<6dq", d.x, d.y, sz.x, sz.y, sc.x, sc.y, self.texture_serial))
        vtx_size, idx_size = imgui.VERTEX_SIZE, imgui.INDEX_SIZE
        pack = struct.Struct("<qIIIffff").pack
        for dl in draw_data.cmd_lists:
            nv, ni = dl.vtx_buffer.size(), dl.idx_buffer.size()
            h.update(struct.pack("<II", nv, ni))
            if nv:
                h.update((ctypes.c_ubyte * (nv * vtx_size)).from_address(
                    dl.vtx_buffer.data_address()))
            if ni:
                h.update((ctypes.c_ubyte * (ni * idx_size)).from_address(
                    dl.idx_buffer.data_address()))
            for cmd in dl.cmd_buffer:
                c = cmd.clip_rect
                h.update(pack(int(cmd.get_tex_id()), cmd.elem_count, cmd.idx_offset,
                              cmd.vtx_offset, c.x, c.y, c.z, c.w))
        return h.digest()

    def render(
        self, draw_data: imgui.ImDrawData, framebuffer: moderngl.Framebuffer | None = None
    ) -> None:
        """Service texture requests, then draw ``draw_data`` into ``framebuffer`` (default: the bound one)."""
        if self._released:
            raise RuntimeError("ModernglImguiRenderer used after shutdown()")
        textures = draw_data.textures
        self.update_textures(textures if textures is not None else None)

        disp_x, disp_y = draw_data.display_pos.x, draw_data.display_pos.y
        disp_w, disp_h = draw_data.display_size.x, draw_data.display_size.y
        scale_x, scale_y = draw_data.framebuffer_scale.x, draw_data.framebuffer_scale.y
        fb_w, fb_h = int(disp_w * scale_x), int(disp_h * scale_y)
        if fb_w <= 0 or fb_h <= 0 or draw_data.total_idx_count == 0:
            return

        ctx = self.ctx
        fbo = framebuffer if framebuffer is not None else ctx.fbo
        if fbo is None:
            raise RuntimeError("no framebuffer bound (standalone context): pass one to render()")

        draws = self._upload(draw_data)

        # Orthographic projection: display_pos .. display_pos + display_size, y down.
        key = (disp_x, disp_y, disp_w, disp_h)
        if key != self._proj_key:  # the uniform keeps its value between frames
            self._proj_key = key
            left, right, top, bottom = disp_x, disp_x + disp_w, disp_y, disp_y + disp_h
            self._u_proj.write(
                np.array(
                    [
                        [2.0 / (right - left), 0.0, 0.0, 0.0],
                        [0.0, 2.0 / (top - bottom), 0.0, 0.0],
                        [0.0, 0.0, -1.0, 0.0],
                        [(right + left) / (left - right), (top + bottom) / (bottom - top), 0.0,
                         1.0],
                    ],
                    dtype="f4",
                ).tobytes()
            )

        prev_fbo = ctx.fbo
        fbo.use()
        prev_viewport = fbo.viewport
        prev_scissor = fbo.scissor
        prev_wireframe = ctx.wireframe
        scope = ctx.scope(fbo, enable_only=moderngl.BLEND)
        try:
            with scope:
                ctx.wireframe = False
                ctx.disable_direct(_GL_FRAMEBUFFER_SRGB)  # colours are already display-encoded
                ctx.blend_equation = moderngl.FUNC_ADD
                # Dear ImGui's reference blending; alpha channel composited "over" as well.
                ctx.blend_func = (
                    moderngl.SRC_ALPHA,
                    moderngl.ONE_MINUS_SRC_ALPHA,
                    moderngl.ONE,
                    moderngl.ONE_MINUS_SRC_ALPHA,
                )
                fbo.viewport = (0, 0, fb_w, fb_h)
                bound = -1
                for tex_id, first, count, x1, y1, x2, y2 in draws:
                    # Clip rect in framebuffer pixels, y flipped for GL.
                    cx1 = max((x1 - disp_x) * scale_x, 0.0)
                    cy1 = max((y1 - disp_y) * scale_y, 0.0)
                    cx2 = min((x2 - disp_x) * scale_x, float(fb_w))
                    cy2 = min((y2 - disp_y) * scale_y, float(fb_h))
                    if cx2 <= cx1 or cy2 <= cy1:
                        continue
                    if tex_id != bound:
                        tex = self._atlas_textures.get(tex_id) or self._user_textures.get(tex_id)
                        if tex is None:
                            if tex_id not in self._warned_ids:
                                self._warned_ids.add(tex_id)
                                log.warning("imgui draw references unknown texture id %d", tex_id)
                            continue
                        tex.use(0)
                        bound = tex_id
                    fbo.scissor = (
                        int(cx1),
                        int(fb_h - cy2),
                        int(cx2 - cx1),
                        int(cy2 - cy1),
                    )
                    self._vao.render(moderngl.TRIANGLES, vertices=count, first=first)
        finally:
            fbo.scissor = prev_scissor
            fbo.viewport = prev_viewport
            ctx.wireframe = prev_wireframe
            ctx.blend_func = moderngl.DEFAULT_BLENDING
            scope.release()
            if prev_fbo is not None:
                prev_fbo.use()

    # ---- teardown --------------------------------------------------------------------------

    def shutdown(self) -> None:
        """Release every GL object this renderer created and hand textures back to imgui."""
        if self._released:
            return
        self._released = True
        if imgui.get_current_context() is not None:
            for tex in imgui.get_platform_io().textures:
                if int(tex.tex_id) in self._atlas_textures and tex.ref_count == 1:
                    self._destroy_texture(tex)
            io = imgui.get_io()
            io.backend_flags &= ~imgui.BackendFlags_.renderer_has_textures
            io.backend_flags &= ~imgui.BackendFlags_.renderer_has_vtx_offset
        for gl_tex in self._atlas_textures.values():
            gl_tex.release()
        self._atlas_textures.clear()
        self._user_textures.clear()
        for obj in (self._vao, self._vbo, self._ibo, self._prog):
            obj.release()


# --------------------------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------------------------

# moderngl-window key constant names (BaseKeys, plus extras some backends can provide) -> imgui
_KEY_NAMES: dict[str, imgui.Key] = {
    "ESCAPE": imgui.Key.escape,
    "SPACE": imgui.Key.space,
    "ENTER": imgui.Key.enter,
    "PAGE_UP": imgui.Key.page_up,
    "PAGE_DOWN": imgui.Key.page_down,
    "LEFT": imgui.Key.left_arrow,
    "RIGHT": imgui.Key.right_arrow,
    "UP": imgui.Key.up_arrow,
    "DOWN": imgui.Key.down_arrow,
    "LEFT_SHIFT": imgui.Key.left_shift,
    "RIGHT_SHIFT": imgui.Key.right_shift,
    "LEFT_CTRL": imgui.Key.left_ctrl,
    "RIGHT_CTRL": imgui.Key.right_ctrl,
    "LEFT_ALT": imgui.Key.left_alt,
    "RIGHT_ALT": imgui.Key.right_alt,
    "LEFT_SUPER": imgui.Key.left_super,
    "RIGHT_SUPER": imgui.Key.right_super,
    "TAB": imgui.Key.tab,
    "COMMA": imgui.Key.comma,
    "MINUS": imgui.Key.minus,
    "PERIOD": imgui.Key.period,
    "SLASH": imgui.Key.slash,
    "SEMICOLON": imgui.Key.semicolon,
    "EQUAL": imgui.Key.equal,
    "LEFT_BRACKET": imgui.Key.left_bracket,
    "RIGHT_BRACKET": imgui.Key.right_bracket,
    "BACKSLASH": imgui.Key.backslash,
    "APOSTROPHE": imgui.Key.apostrophe,
    "GRAVE_ACCENT": imgui.Key.grave_accent,
    "BACKSPACE": imgui.Key.backspace,
    "INSERT": imgui.Key.insert,
    "DELETE": imgui.Key.delete,
    "HOME": imgui.Key.home,
    "END": imgui.Key.end,
    "CAPS_LOCK": imgui.Key.caps_lock,
    "SCROLL_LOCK": imgui.Key.scroll_lock,
    "NUM_LOCK": imgui.Key.num_lock,
    "PRINT_SCREEN": imgui.Key.print_screen,
    "PAUSE": imgui.Key.pause,
    "MENU": imgui.Key.menu,
    "NUMPAD_ENTER": imgui.Key.keypad_enter,
    "NUMPAD_DECIMAL": imgui.Key.keypad_decimal,
    "NUMPAD_DIVIDE": imgui.Key.keypad_divide,
    "NUMPAD_MULTIPLY": imgui.Key.keypad_multiply,
    "NUMPAD_SUBTRACT": imgui.Key.keypad_subtract,
    "NUMPAD_ADD": imgui.Key.keypad_add,
    "NUMPAD_EQUAL": imgui.Key.keypad_equal,
}
_KEY_NAMES.update({f"F{i}": getattr(imgui.Key, f"f{i}") for i in range(1, 25)})
_KEY_NAMES.update({f"NUMBER_{i}": getattr(imgui.Key, f"_{i}") for i in range(10)})
_KEY_NAMES.update({f"NUMPAD_{i}": getattr(imgui.Key, f"keypad{i}") for i in range(10)})
_KEY_NAMES.update(
    {chr(c): getattr(imgui.Key, chr(c).lower()) for c in range(ord("A"), ord("Z") + 1)}
)

_CTRL_KEYS = (imgui.Key.left_ctrl, imgui.Key.right_ctrl)
_SHIFT_KEYS = (imgui.Key.left_shift, imgui.Key.right_shift)
_ALT_KEYS = (imgui.Key.left_alt, imgui.Key.right_alt)
_SUPER_KEYS = (imgui.Key.left_super, imgui.Key.right_super)
_MODIFIER_KEYS = {*_CTRL_KEYS, *_SHIFT_KEYS, *_ALT_KEYS, *_SUPER_KEYS}

# Extra key codes moderngl-window's Keys classes lack (they stop at LEFT_CTRL, F12, ...).
_GLFW_EXTRA = {
    "RIGHT_CTRL": "KEY_RIGHT_CONTROL",
    "LEFT_ALT": "KEY_LEFT_ALT",
    "RIGHT_ALT": "KEY_RIGHT_ALT",
    "LEFT_SUPER": "KEY_LEFT_SUPER",
    "RIGHT_SUPER": "KEY_RIGHT_SUPER",
    "APOSTROPHE": "KEY_APOSTROPHE",
    "GRAVE_ACCENT": "KEY_GRAVE_ACCENT",
    "SCROLL_LOCK": "KEY_SCROLL_LOCK",
    "NUM_LOCK": "KEY_NUM_LOCK",
    "PRINT_SCREEN": "KEY_PRINT_SCREEN",
    "PAUSE": "KEY_PAUSE",
    "MENU": "KEY_MENU",
    "NUMPAD_ENTER": "KEY_KP_ENTER",
    "NUMPAD_DECIMAL": "KEY_KP_DECIMAL",
    "NUMPAD_DIVIDE": "KEY_KP_DIVIDE",
    "NUMPAD_MULTIPLY": "KEY_KP_MULTIPLY",
    "NUMPAD_SUBTRACT": "KEY_KP_SUBTRACT",
    "NUMPAD_ADD": "KEY_KP_ADD",
    "NUMPAD_EQUAL": "KEY_KP_EQUAL",
    **{f"F{i}": f"KEY_F{i}" for i in range(13, 25)},
}
_PYGLET_EXTRA = {
    "RIGHT_CTRL": "RCTRL",
    "LEFT_ALT": "LALT",
    "RIGHT_ALT": "RALT",
    "LEFT_SUPER": "LWINDOWS",
    "RIGHT_SUPER": "RWINDOWS",
    "APOSTROPHE": "APOSTROPHE",
    "GRAVE_ACCENT": "GRAVE",
    "SCROLL_LOCK": "SCROLLLOCK",
    "NUM_LOCK": "NUMLOCK",
    "PRINT_SCREEN": "PRINT",
    "PAUSE": "PAUSE",
    "MENU": "MENU",
    "NUMPAD_ENTER": "NUM_ENTER",
    "NUMPAD_DECIMAL": "NUM_DECIMAL",
    "NUMPAD_DIVIDE": "NUM_DIVIDE",
    "NUMPAD_MULTIPLY": "NUM_MULTIPLY",
    "NUMPAD_SUBTRACT": "NUM_SUBTRACT",
    "NUMPAD_ADD": "NUM_ADD",
    "NUMPAD_EQUAL": "NUM_EQUAL",
    **{f"F{i}": f"F{i}" for i in range(13, 25)},
}


def _backend_extra_codes(keys: Any) -> dict[str, Any]:
    """Native codes for keys BaseKeys lacks, for the backends where we know them."""
    module = getattr(keys, "__module__", "") or ""
    try:
        if ".glfw" in module:
            import glfw

            return {n: getattr(glfw, g) for n, g in _GLFW_EXTRA.items() if hasattr(glfw, g)}
        if ".pyglet" in module:
            from pyglet.window import key as pkey

            extra = {n: getattr(pkey, p) for n, p in _PYGLET_EXTRA.items() if hasattr(pkey, p)}
            import sys

            if sys.platform == "darwin":
                extra["LEFT_SUPER"], extra["RIGHT_SUPER"] = pkey.LCOMMAND, pkey.RCOMMAND
            return extra
    except ImportError:  # pragma: no cover - backend module missing
        pass
    return {}


class SyntheticKeys:
    """Key namespace for backends without key codes (headless): each constant is its own name."""

    ACTION_PRESS = "ACTION_PRESS"
    ACTION_RELEASE = "ACTION_RELEASE"


for _name in _KEY_NAMES:
    setattr(SyntheticKeys, _name, _name)
del _name


def _has_real_keys(keys: Any) -> bool:
    """True if a moderngl-window Keys namespace defines actual key codes."""
    return keys is not None and getattr(keys, "A", "undefined") != "undefined"


class ImguiEvents:
    """Forward moderngl-window events to imgui; each handler returns whether imgui wants the input."""

    def __init__(
        self,
        keys: Any = None,
        mouse: Any = None,
        context: imgui.internal.Context | None = None,
    ) -> None:
        """Build the key map from ``keys`` (``wnd.keys``; headless/None -> :class:`SyntheticKeys`)."""
        if not _has_real_keys(keys):
            keys = SyntheticKeys
        self.keys = keys
        self.context = context
        self._action_release = getattr(keys, "ACTION_RELEASE", "ACTION_RELEASE")
        self.key_map: dict[Any, imgui.Key] = {}
        codes = {n: getattr(keys, n, "undefined") for n in _KEY_NAMES}
        codes.update(
            {n: c for n, c in _backend_extra_codes(keys).items() if codes[n] == "undefined"}
        )
        for name, code in codes.items():
            if code != "undefined" and code is not None:
                self.key_map.setdefault(code, _KEY_NAMES[name])
        left = getattr(mouse, "left", 1)
        right = getattr(mouse, "right", 2)
        middle = getattr(mouse, "middle", 3)
        self.mouse_map: dict[Any, int] = {left: 0, right: 1, middle: 2}
        self._held: set[imgui.Key] = set()

    def _io(self) -> imgui.IO:
        """Return the IO of our context (made current)."""
        if self.context is not None:
            imgui.set_current_context(self.context)
        return imgui.get_io()

    # ---- keyboard --------------------------------------------------------------------------

    def key_event(self, key: Any, action: Any, modifiers: Any = None) -> bool:
        """Forward a key press/repeat/release (and Ctrl/Shift/Alt/Super modifiers); True if imgui wants the keyboard."""
        io = self._io()
        down = action != self._action_release
        imgui_key = self.key_map.get(key)
        if imgui_key in _MODIFIER_KEYS:
            if down:
                self._held.add(imgui_key)
            else:
                self._held.discard(imgui_key)
        elif modifiers is not None:
            # For ordinary keys the backend's modifier snapshot is authoritative (fixes state
            # lost while unfocused); for modifier keys it lags one event on X11, so track them.
            for flag, pair in (("ctrl", _CTRL_KEYS), ("shift", _SHIFT_KEYS), ("alt", _ALT_KEYS)):
                if not getattr(modifiers, flag, False):
                    self._held.difference_update(pair)
                elif not self._held.intersection(pair):
                    self._held.add(pair[0])
        held = self._held
        io.add_key_event(imgui.Key.mod_ctrl, bool(held.intersection(_CTRL_KEYS)))
        io.add_key_event(imgui.Key.mod_shift, bool(held.intersection(_SHIFT_KEYS)))
        io.add_key_event(imgui.Key.mod_alt, bool(held.intersection(_ALT_KEYS)))
        io.add_key_event(imgui.Key.mod_super, bool(held.intersection(_SUPER_KEYS)))
        if imgui_key is not None:
            io.add_key_event(imgui_key, down)
        return bool(io.want_capture_keyboard)

    def unicode_char_entered(self, char: str) -> bool:
        """Forward typed text; True if imgui wants text input."""
        io = self._io()
        for ch in char:
            code = ord(ch)
            if 0 < code < 0x110000:
                io.add_input_character(code)
        return bool(io.want_text_input or io.want_capture_keyboard)

    # ---- mouse -----------------------------------------------------------------------------

    def mouse_position_event(self, x: float, y: float, dx: float = 0, dy: float = 0) -> bool:
        """Forward cursor position (window coordinates); True if imgui wants the mouse."""
        io = self._io()
        io.add_mouse_pos_event(float(x), float(y))
        return bool(io.want_capture_mouse)

    def mouse_drag_event(self, x: float, y: float, dx: float = 0, dy: float = 0) -> bool:
        """Forward cursor motion while a button is held; True if imgui wants the mouse."""
        return self.mouse_position_event(x, y, dx, dy)

    def mouse_press_event(self, x: float, y: float, button: Any) -> bool:
        """Forward a button press at (x, y); True if imgui wants the mouse."""
        return self._mouse_button(x, y, button, True)

    def mouse_release_event(self, x: float, y: float, button: Any) -> bool:
        """Forward a button release at (x, y); True if imgui wants the mouse."""
        return self._mouse_button(x, y, button, False)

    def _mouse_button(self, x: float, y: float, button: Any, down: bool) -> bool:
        """Queue position then button state."""
        io = self._io()
        io.add_mouse_pos_event(float(x), float(y))
        index = self.mouse_map.get(button)
        if index is not None:
            io.add_mouse_button_event(index, down)
        return bool(io.want_capture_mouse)

    def mouse_scroll_event(self, x_offset: float, y_offset: float) -> bool:
        """Forward wheel motion on both axes; True if imgui wants the mouse."""
        io = self._io()
        io.add_mouse_wheel_event(float(x_offset), float(y_offset))
        return bool(io.want_capture_mouse)

    def mouse_leave_event(self) -> bool:
        """Tell imgui the cursor left the window."""
        io = self._io()
        io.add_mouse_pos_event(-_FLT_MAX, -_FLT_MAX)
        return False

    # ---- window ----------------------------------------------------------------------------

    def focus_event(self, focused: bool) -> None:
        """Forward window focus changes (imgui releases held keys on focus loss)."""
        io = self._io()
        if not focused:
            self._held.clear()
        io.add_focus_event(bool(focused))

    def resize(
        self,
        width: int,
        height: int,
        buffer_width: int | None = None,
        buffer_height: int | None = None,
    ) -> None:
        """Set display size (window units) and framebuffer scale (buffer / window)."""
        io = self._io()
        io.display_size = imgui.ImVec2(float(width), float(height))
        if buffer_width is not None and buffer_height is not None and width > 0 and height > 0:
            io.display_framebuffer_scale = imgui.ImVec2(
                buffer_width / width, buffer_height / height
            )

    # ---- queries ---------------------------------------------------------------------------

    @property
    def want_capture_mouse(self) -> bool:
        """Whether imgui uses the mouse (cursor over a window, dragging a widget...)."""
        return bool(self._io().want_capture_mouse)

    @property
    def want_capture_keyboard(self) -> bool:
        """Whether imgui uses the keyboard (a widget is focused)."""
        return bool(self._io().want_capture_keyboard)

    @property
    def want_text_input(self) -> bool:
        """Whether a text field is active."""
        return bool(self._io().want_text_input)


# --------------------------------------------------------------------------------------------
# Facade
# --------------------------------------------------------------------------------------------


class ImguiLayer:
    """Owns the imgui + implot contexts, the renderer and the event forwarder."""

    def __init__(
        self,
        ctx: moderngl.Context,
        keys: Any = None,
        mouse: Any = None,
        ini_filename: str | Path | None = None,
    ) -> None:
        """Create contexts; ``ini_filename=None`` disables imgui.ini persistence."""
        self.context = imgui.create_context()
        imgui.set_current_context(self.context)
        self.implot_context = implot.create_context()
        implot.set_current_context(self.implot_context)
        io = imgui.get_io()
        io.set_ini_filename(str(ini_filename) if ini_filename is not None else None)
        io.delta_time = 1.0 / 60.0
        self.renderer = ModernglImguiRenderer(ctx)
        self.events = ImguiEvents(keys, mouse, context=self.context)
        self._in_frame = False
        self._destroyed = False

    @classmethod
    def from_window(cls, wnd: Any, ini_filename: str | Path | None = None) -> ImguiLayer:
        """Create a layer for a moderngl-window window (uses ``wnd.ctx``, ``wnd.keys``, ``wnd.mouse``)."""
        layer = cls(wnd.ctx, keys=wnd.keys, mouse=wnd.mouse, ini_filename=ini_filename)
        layer.events.resize(*wnd.size, *wnd.buffer_size)
        layer._hook_focus_and_leave(wnd)
        return layer

    def _hook_focus_and_leave(self, wnd: Any) -> None:
        """Chain focus / cursor-leave callbacks that moderngl-window does not forward (glfw only)."""
        native = getattr(wnd, "_window", None)
        if getattr(wnd, "name", "") != "glfw" or native is None:
            return
        import glfw

        events = self.events
        mglw_focus = wnd.glfw_window_focus

        def on_focus(window: Any, focused: int) -> None:
            mglw_focus(window, focused)
            if not self._destroyed:
                events.focus_event(bool(focused))

        def on_enter(window: Any, entered: int) -> None:
            if not entered and not self._destroyed:
                events.mouse_leave_event()

        self._glfw_callbacks = (on_focus, on_enter)  # keep the closures alive
        glfw.set_window_focus_callback(native, on_focus)
        glfw.set_cursor_enter_callback(native, on_enter)

    @property
    def io(self) -> imgui.IO:
        """The ImGuiIO of this layer's context."""
        self.make_current()
        return imgui.get_io()

    def make_current(self) -> None:
        """Make this layer's imgui and implot contexts current."""
        imgui.set_current_context(self.context)
        implot.set_current_context(self.implot_context)

    def register_texture(self, texture: moderngl.Texture) -> imgui.ImTextureRef:
        """Shortcut for :meth:`ModernglImguiRenderer.register_texture`."""
        return self.renderer.register_texture(texture)

    def unregister_texture(self, texture: moderngl.Texture) -> None:
        """Shortcut for :meth:`ModernglImguiRenderer.unregister_texture`."""
        self.renderer.unregister_texture(texture)

    def new_frame(
        self,
        window_size: tuple[int, int],
        framebuffer_size: tuple[int, int] | None = None,
        dt: float = 1.0 / 60.0,
    ) -> None:
        """Set display size / HiDPI scale / delta time and start an imgui frame."""
        self.make_current()
        io = imgui.get_io()
        w, h = window_size
        fb_w, fb_h = framebuffer_size if framebuffer_size is not None else window_size
        io.display_size = imgui.ImVec2(float(w), float(h))
        if w > 0 and h > 0:
            io.display_framebuffer_scale = imgui.ImVec2(fb_w / w, fb_h / h)
        io.delta_time = dt if dt > 0.0 else 1e-4
        imgui.new_frame()
        self._in_frame = True

    def end_frame_and_render(self, framebuffer: moderngl.Framebuffer | None = None) -> None:
        """Finish the imgui frame and draw it into ``framebuffer`` (default: the bound one)."""
        self.end_frame(sign=False)
        self.draw(framebuffer)

    def end_frame(self, sign: bool = True) -> bytes | None:
        """Finish the imgui frame without drawing it; returns its :meth:`signature` (None:
        it must be drawn, or ``sign`` is false). :meth:`draw` then draws it, until the next
        :meth:`new_frame`."""
        self.make_current()
        imgui.render()
        self._in_frame = False
        return self.renderer.signature(imgui.get_draw_data()) if sign else None

    def draw(self, framebuffer: moderngl.Framebuffer | None = None) -> None:
        """Draw the frame finished by :meth:`end_frame` into ``framebuffer``."""
        self.make_current()
        self.renderer.render(imgui.get_draw_data(), framebuffer)

    @property
    def want_capture_mouse(self) -> bool:
        """Whether imgui uses the mouse this frame."""
        return self.events.want_capture_mouse

    @property
    def want_capture_keyboard(self) -> bool:
        """Whether imgui uses the keyboard this frame."""
        return self.events.want_capture_keyboard

    def shutdown(self) -> None:
        """Release GL objects and destroy the implot and imgui contexts."""
        if self._destroyed:
            return
        self._destroyed = True
        self.make_current()
        if self._in_frame:
            imgui.end_frame()
            self._in_frame = False
        self.renderer.shutdown()
        implot.destroy_context(self.implot_context)
        imgui.destroy_context(self.context)
