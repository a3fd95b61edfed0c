"""The app's colours and icon glyphs, shared by the panels and the code editor."""

from __future__ import annotations

from imgui_bundle import imgui

ACCENT = imgui.ImVec4(1.0, 0.62, 0.25, 1.0)
ERROR = imgui.ImVec4(1.0, 0.42, 0.38, 1.0)
DIM = imgui.ImVec4(0.62, 0.64, 0.68, 1.0)
OK = imgui.ImVec4(0.45, 0.85, 0.5, 1.0)

# Font Awesome 6 (solid) code points, merged into the UI font when it is available.
ICONS = {
    "reset": "\uf2ea", "play": "\uf04b", "pause": "\uf04c", "camera": "\uf030",
    "save": "\uf0c7", "trash": "\uf2ed", "pen": "\uf304", "reload": "\uf021",
    "frame": "\uf065", "rewind": "\uf049", "image": "\uf03e", "window": "\uf2d0",
    "film": "\uf008", "warn": "\uf071", "copy": "\uf0c5", "dot": "\uf111",
}
#: set by :func:`shaderplay.gui.setup_style` once the icon font is merged
icons_loaded = False


def icon(name: str, fallback: str = "") -> str:
    """An icon glyph (with a text fallback when the icon font is missing)."""
    return ICONS[name] if icons_loaded else fallback
