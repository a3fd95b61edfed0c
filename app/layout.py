"""The window's layout kept between runs: window size and position, panel widths, the code
editor's height, which panels are shown, the mesh files loaded lately (the mesh combo's "files
loaded"), and imgui's own ``imgui.ini`` (floating windows such as Sweep and Help) — all in ``$XDG_CONFIG_HOME/shaderplay/`` (``~/.config/shaderplay/``), never in
the working directory. A missing or unreadable file is the default layout, silently.
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
from pathlib import Path
from typing import Any

log = logging.getLogger("shaderplay")

#: Panels attributes kept (name -> type)
PANEL_KEYS = {"left_w": float, "right_w": float, "editor_frac": float, "show_left": bool,
              "show_right": bool, "show_hud": bool, "show_editor": bool,
              "left_sized_by_user": bool}


def config_dir() -> Path:
    """``$XDG_CONFIG_HOME/shaderplay`` (``~/.config/shaderplay`` when unset)."""
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "shaderplay"


def layout_file() -> Path:
    return config_dir() / "window.json"


def imgui_ini() -> Path:
    return config_dir() / "imgui.ini"


def load() -> dict[str, Any]:
    """The saved layout ({} when there is none or it cannot be read)."""
    try:
        data = json.loads(layout_file().read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def saved_size(data: dict[str, Any]) -> tuple[int, int] | None:
    size = data.get("size")
    if isinstance(size, list) and len(size) == 2 and all(isinstance(v, int) for v in size) \
            and all(200 <= v <= 16384 for v in size):
        return size[0], size[1]
    return None


def saved_position(data: dict[str, Any]) -> tuple[int, int] | None:
    pos = data.get("position")
    if isinstance(pos, list) and len(pos) == 2 and all(isinstance(v, int) for v in pos) \
            and all(-16384 <= v <= 16384 for v in pos):
        return pos[0], pos[1]
    return None


#: how many mesh files the mesh combo offers again
RECENT_MESHES = 8


def saved_recent_meshes(data: dict[str, Any]) -> list[str]:
    """The mesh files of earlier runs that still exist, latest first (others are dropped)."""
    v = data.get("recent_meshes")
    if not isinstance(v, list):
        return []
    out: list[str] = []
    for p in v:
        if isinstance(p, str) and p and p not in out and len(out) < RECENT_MESHES:
            try:
                if Path(p).is_file():
                    out.append(p)
            except (OSError, ValueError):  # an unreadable folder, a NUL in the text
                continue
    return out


def merge_recent(now: list[str], saved: list[str]) -> list[str]:
    """This run's files first, then the saved ones not among them."""
    return [*now, *[p for p in saved if p not in now]][:RECENT_MESHES]


def saved_load_times(data: dict[str, Any]) -> dict[str, float]:
    """When each saved mesh file was last loaded (``recent_mesh_times``; wrong entries and
    files of layouts written before it have none)."""
    v = data.get("recent_mesh_times")
    if not isinstance(v, dict):
        return {}
    now, out = time.time(), {}
    for p, t in v.items():
        if not isinstance(p, str) or not isinstance(t, int | float) or isinstance(t, bool):
            continue
        try:
            t = float(t)
        except (OverflowError, ValueError):  # an integer of 400 digits
            continue
        if math.isfinite(t):
            out[p] = min(t, now)  # a clock ahead (a synced home folder) pins nothing first
    return out


def merge_loads(loads: dict[str, float], data: dict[str, Any]) -> tuple[list[str], dict[str, float]]:
    """The saved files and this run's loads (path -> time), latest load first: a file another
    window loaded after this one's loads comes before them. Saved files without a time keep
    their order after those with one. Returns the list and the times of its files."""
    saved = saved_recent_meshes(data)
    times = {p: t for p, t in saved_load_times(data).items() if p in saved}
    for p, t in loads.items():
        times[p] = max(t, times.get(p, t))
    order = list(dict.fromkeys([*loads, *saved]))
    rank = {p: i for i, p in enumerate(saved)}
    order.sort(key=lambda p: (-times[p] if p in times else math.inf, rank.get(p, -1)))
    kept = order[:RECENT_MESHES]
    return kept, {p: times[p] for p in kept if p in times}


def apply_panels(panels: Any, data: dict[str, Any]) -> None:
    """Set the saved panel sizes and visibility (wrong types are ignored)."""
    for key, kind in PANEL_KEYS.items():
        v = (data.get("panels") or {}).get(key) if isinstance(data.get("panels"), dict) else None
        if isinstance(v, bool) if kind is bool else (isinstance(v, int | float)
                                                     and not isinstance(v, bool)):
            setattr(panels, key, kind(v))
    panels.left_w = min(max(panels.left_w, 260.0), 700.0)
    panels.right_w = min(max(panels.right_w, 260.0), 700.0)
    panels.editor_frac = min(max(panels.editor_frac, 0.15), 0.85)


def save(panels: Any, wnd: Any, window_geometry: bool,
         mesh_loads: dict[str, float] | None = None) -> None:
    """Write the layout atomically (a failure is logged, never raised: quitting goes on).
    ``mesh_loads``: this run's loaded files and when (merged with the saved ones by time, so a
    second window closed later keeps the first one's files too, in the order they were loaded)."""
    data = load()
    data["panels"] = {k: getattr(panels, k) for k in PANEL_KEYS}
    if mesh_loads is not None:
        data["recent_meshes"], data["recent_mesh_times"] = merge_loads(dict(mesh_loads), data)
    if window_geometry:
        try:
            data["size"] = [int(v) for v in wnd.size]
            pos = getattr(wnd, "position", None)
            if pos is not None:
                data["position"] = [int(v) for v in pos]
        except Exception as e:  # a backend without these: keep the rest
            log.info("window geometry not saved: %s", e)
    path = layout_file()
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        log.warning("could not save the window layout to %s: %s", path, e.strerror or e)
