"""Contact sheets: a grid of equally sized images with their values written beside them.

Text is drawn with Pillow's built-in font (no font file to ship or find). Every sheet comes with
its :class:`SheetLayout` — where each cell and each label went — which the sweep writes into
the PNG's metadata, so a reader (or a test) can find the tile of a value without guessing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

BACKGROUND = (10, 10, 12)
TEXT = (225, 226, 230)
DIM = (150, 152, 160)
ACCENT = (242, 150, 60)
GAP = 4
MARGIN = 12
FONT_SIZE = 12

_FONTS: dict[int, Any] = {}


def font(size: int = FONT_SIZE) -> Any:
    """Pillow's built-in font (a scalable one when Pillow has FreeType, else its bitmap font)."""
    if size not in _FONTS:
        from PIL import ImageFont

        try:
            _FONTS[size] = ImageFont.load_default(size=size)
        except (TypeError, OSError, ImportError):  # Pillow without FreeType
            _FONTS[size] = ImageFont.load_default()
    return _FONTS[size]


def text_size(text: str, size: int = FONT_SIZE) -> tuple[int, int]:
    """Width and height of ``text`` in pixels."""
    x0, y0, x1, y1 = font(size).getbbox(text or " ")
    return int(x1 - min(x0, 0)), int(y1 - min(y0, 0))


def fit_text(text: str, width: int, size: int = FONT_SIZE) -> str:
    """``text`` shortened with an ellipsis until it fits ``width`` pixels."""
    if text_size(text, size)[0] <= width:
        return text
    while len(text) > 1 and text_size(text + "...", size)[0] > width:
        text = text[:-1]
    return text + "..."


def wrap_items(items: Sequence[str], width: int, sep: str = "   ", size: int = FONT_SIZE
               ) -> list[str]:
    """Join ``items`` into lines of at most ``width`` pixels (an item is never split)."""
    lines: list[str] = []
    cur = ""
    for it in items:
        trial = it if not cur else cur + sep + it
        if cur and text_size(trial, size)[0] > width:
            lines.append(cur)
            cur = it
        else:
            cur = trial
    if cur:
        lines.append(cur)
    return lines


@dataclass
class SheetLayout:
    """Where things are on a sheet, in pixels (x, y, w, h; origin top-left)."""

    size: tuple[int, int]
    cells: list[list[tuple[int, int, int, int]]]  # [row][col]
    col_labels: list[tuple[str, tuple[int, int, int, int]]] = field(default_factory=list)
    row_labels: list[tuple[str, tuple[int, int, int, int]]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {"size": list(self.size), "cells": [[list(c) for c in r] for r in self.cells],
                "col_labels": [[t, list(r)] for t, r in self.col_labels],
                "row_labels": [[t, list(r)] for t, r in self.row_labels]}


def _as_array(tile: Any, tw: int, th: int) -> np.ndarray:
    if tile is None:
        return np.zeros((th, tw, 3), np.uint8)
    a = np.asarray(tile)
    if a.ndim == 2:
        a = np.repeat(a[:, :, None], 3, axis=2)
    a = a[:, :, :3]
    if a.shape[:2] != (th, tw):
        from PIL import Image

        a = np.asarray(Image.fromarray(a.astype(np.uint8)).resize((tw, th), Image.LANCZOS))
    return a.astype(np.uint8)


def grid_sheet(tiles: Sequence[Sequence[Any]], col_labels: Sequence[str],
               row_labels: Sequence[str] = (), col_title: str = "", row_title: str = "",
               title: str = "", caption: Sequence[str] = (),
               tile_size: tuple[int, int] | None = None) -> tuple[Any, SheetLayout]:
    """A sheet of ``tiles[row][col]`` (uint8 (H, W, 3) arrays or images; None: left black),
    ``col_labels`` above the columns, ``row_labels`` left of the rows, the axis titles above
    them, ``title`` on top and ``caption`` lines (already wrapped or not) underneath."""
    from PIL import Image, ImageDraw

    rows, cols = len(tiles), max((len(r) for r in tiles), default=0)
    if tile_size is None:
        first = next((np.asarray(t) for r in tiles for t in r if t is not None), None)
        tile_size = (first.shape[1], first.shape[0]) if first is not None else (64, 64)
    tw, th = tile_size
    lh = text_size("Hg")[1] + 4  # one text line
    row_w = max([text_size(t)[0] for t in row_labels] + [0])
    title_w = lh if row_title else 0  # the row axis title runs upwards beside the labels
    label_x = MARGIN + title_w
    left = label_x + (row_w + 8 if row_labels else 0)
    grid_w = cols * tw + (cols - 1) * GAP
    width = max(left + grid_w + MARGIN, 360)
    top = MARGIN
    title_y = top
    if title:
        top += lh + 4
    col_title_y = top
    if col_title:
        top += lh
    col_label_y = top
    if col_labels:
        top += lh + 2
    grid_h = rows * th + (rows - 1) * GAP
    cap_lines = wrap_items(list(caption), max(width - 2 * MARGIN, 200))
    height = top + grid_h + MARGIN + (len(cap_lines) * lh + 6 if cap_lines else 0)
    sheet = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    f = font()
    if title:
        draw.text((MARGIN, title_y), title, fill=TEXT, font=f)
    if col_title:
        t = col_title + "  ->"
        draw.text((left + max(0, (grid_w - text_size(t)[0]) // 2), col_title_y), t,
                  fill=ACCENT, font=f)
    if row_title:
        t = "<-  " + row_title
        tw_, _ = text_size(t)
        strip = Image.new("RGB", (tw_ + 4, lh), BACKGROUND)
        ImageDraw.Draw(strip).text((2, 1), t, fill=ACCENT, font=f)
        strip = strip.rotate(90, expand=True)
        sheet.paste(strip, (MARGIN, top + max(0, (grid_h - strip.size[1]) // 2)))
    layout = SheetLayout((width, height), [])
    for c, text in enumerate(col_labels[:cols]):
        x = left + c * (tw + GAP)
        t = fit_text(text, tw)
        tx = x + (tw - text_size(t)[0]) // 2
        draw.text((tx, col_label_y), t, fill=TEXT, font=f)
        layout.col_labels.append((text, (x, col_label_y, tw, lh)))
    for r in range(rows):
        y = top + r * (th + GAP)
        row = []
        for c in range(cols):
            x = left + c * (tw + GAP)
            tile = tiles[r][c] if c < len(tiles[r]) else None
            sheet.paste(Image.fromarray(_as_array(tile, tw, th), "RGB"), (x, y))
            row.append((x, y, tw, th))
        layout.cells.append(row)
        if r < len(row_labels):
            ty = y + (th - lh) // 2
            t = row_labels[r]
            draw.text((left - 8 - text_size(t)[0], ty), t, fill=TEXT, font=f)
            layout.row_labels.append((t, (label_x, ty, row_w, lh)))
    cy = top + grid_h + MARGIN
    for line in cap_lines:
        draw.text((MARGIN, cy), line, fill=DIM, font=f)
        cy += lh
    return sheet, layout


def tile_sheet(tiles: Sequence[Any], labels: Sequence[str], columns: int,
               tile_size: tuple[int, int] = (256, 256)) -> Any:
    """Tiles in reading order, ``columns`` wide, each with its label underneath (the
    README's overview of the effects)."""
    from PIL import Image, ImageDraw

    tw, th = tile_size
    lh = text_size("Hg", 14)[1] + 10
    rows = max(1, (len(tiles) + columns - 1) // columns)
    sheet = Image.new("RGB", (columns * tw, rows * (th + lh)), (20, 20, 24))
    draw = ImageDraw.Draw(sheet)
    for i, (tile, label) in enumerate(zip(tiles, labels, strict=True)):
        x, y = (i % columns) * tw, (i // columns) * (th + lh)
        sheet.paste(Image.fromarray(_as_array(tile, tw, th), "RGB"), (x, y))
        draw.text((x + 8, y + th + 4), fit_text(label, tw - 16, 14), fill=(220, 220, 220),
                  font=font(14))
    return sheet
