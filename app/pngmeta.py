"""A render's PNG text metadata, written by every path that saves a render (``render``,
``watch``, the window's captures, ``sweep``/``gallery``) and read back by
``shaderplay render --from PNG``, so a PNG alone reproduces its render.

Keys (``shaderplay:`` + ): ``effect``, ``preset`` (informational: ``params`` holds every value),
``mesh`` (a built-in or asset name, or an absolute file path), ``time``, ``params`` (JSON of
formatted values, as ``--param`` takes them), ``size``, ``msaa``, ``camera`` (``YAW,PITCH,DIST``
as ``--camera`` takes it) and ``scene`` (JSON: the full camera — target, field of view —,
light and background, exactly).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from shaderplay.errors import UserError
from shaderplay.scene import Camera, Light, Scene

PREFIX = "shaderplay:"


def mesh_reference(mesh: str) -> str:
    """A mesh as metadata names it: built-in/asset names as they are, files absolute."""
    from shaderplay.meshes import mesh_names

    if mesh in mesh_names():
        return mesh
    p = Path(mesh).expanduser()
    return str(p.resolve()) if p.exists() else mesh


def camera_text(camera: Camera) -> str:
    """``YAW,PITCH,DIST`` with every digit (``--camera`` reads it back exactly)."""
    return ",".join(repr(float(x)) for x in (camera.yaw, camera.pitch, camera.distance))


def scene_json(scene: Scene) -> str:
    """Everything of a :class:`Scene` that shows in a render (the model matrix is identity)."""
    c, lt = scene.camera, scene.light
    return json.dumps({
        "camera": {"yaw": float(c.yaw), "pitch": float(c.pitch), "distance": float(c.distance),
                   "target": [float(x) for x in c.target], "fov": float(c.fov),
                   "near": float(c.near), "far": float(c.far)},
        "light": {"direction": [float(x) for x in lt.direction],
                  "color": [float(x) for x in lt.color], "ambient": float(lt.ambient)},
        "background": [float(x) for x in scene.background],
        "headlight": bool(scene.headlight)})


def scene_from_json(text: str) -> Scene:
    """The :class:`Scene` of :func:`scene_json` (ValueError/KeyError/TypeError when malformed)."""
    d = json.loads(text)
    c, lt = d["camera"], d["light"]
    cam = Camera(yaw=float(c["yaw"]), pitch=float(c["pitch"]), distance=float(c["distance"]),
                 target=tuple(float(x) for x in c["target"]), fov=float(c["fov"]),
                 near=float(c["near"]), far=float(c["far"]))
    light = Light(direction=tuple(float(x) for x in lt["direction"]),
                  color=tuple(float(x) for x in lt["color"]), ambient=float(lt["ambient"]))
    numbers = [cam.yaw, cam.pitch, cam.distance, *cam.target, cam.fov, cam.near, cam.far,
               *light.direction, *light.color, light.ambient]
    if not all(math.isfinite(x) for x in numbers):
        raise ValueError("a camera or light value is not a finite number")
    if not (0 < cam.fov < 180 and 0 < cam.near < cam.far and 0 < cam.distance <= 1000
            and -90 <= cam.pitch <= 90 and max(abs(x) for x in numbers) <= 3.4e38):
        raise ValueError(f"camera fov {cam.fov:g} (0..180 degrees), near {cam.near:g} and far "
                         f"{cam.far:g} (0 < near < far), distance {cam.distance:g} (0..1000), "
                         f"pitch {cam.pitch:g} (-90..90)")
    return Scene(camera=cam, light=light, background=tuple(float(x) for x in d["background"]),
                 headlight=bool(d["headlight"]))


def render_metadata(effect: str, preset: str | None, mesh: str, time_s: float, schema: Any,
                    values: dict[str, Any], size: tuple[int, int], scene: Scene | None = None,
                    msaa: int | None = None) -> dict[str, str]:
    """The text chunks of one render."""
    meta = {PREFIX + "effect": effect, PREFIX + "preset": preset or "",
            PREFIX + "mesh": mesh_reference(mesh), PREFIX + "time": repr(float(time_s)),
            PREFIX + "params": json.dumps({p.id: p.format(values[p.id]) for p in schema}),
            PREFIX + "size": f"{size[0]}x{size[1]}"}
    if msaa is not None:
        meta[PREFIX + "msaa"] = str(int(msaa))
    if scene is not None:
        meta[PREFIX + "camera"] = camera_text(scene.camera)
        meta[PREFIX + "scene"] = scene_json(scene)
    return meta


def read_text(path: Path) -> dict[str, str]:
    """The ``shaderplay:`` text chunks of a PNG (UserError when it is not a readable PNG)."""
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    if not path.is_file():
        raise UserError(f"--from {path}: no such file.")
    try:
        with Image.open(path) as im:
            if im.format != "PNG":
                raise UserError(f"--from {path} is a {im.format} image, not a PNG.")
            im.load()
            text = dict(getattr(im, "text", {}) or {})
            size = im.size
    except (OSError, UnidentifiedImageError, SyntaxError) as e:
        raise UserError(f"--from {path} cannot be read as a PNG ({e}).") from None
    out = {k[len(PREFIX):]: v for k, v in text.items() if k.startswith(PREFIX)}
    if "effect" not in out:
        raise UserError(f"--from {path} has no shaderplay metadata (it was not written by "
                        "shaderplay render, watch, a capture or a sweep).")
    if "sweep" in out and "sweep-cell" not in out:
        raise UserError(f"--from {path} is a sweep's contact sheet: its cells have different "
                        "values. Run the sweep with --keep DIR to have every cell as a PNG "
                        "that --from renders again.")
    if out.get("sheet") or "params" not in out:
        raise UserError(f"--from {path} is a contact sheet of effect '{out['effect']}' (the "
                        "gallery's), not one render: use one of its images, "
                        f"DIR/{out['effect']}/PRESET.png, or the command under it in the "
                        "gallery's index.html.")
    out.setdefault("size", f"{size[0]}x{size[1]}")
    return out


def request_from_png(path: Path, registry: Any,
                     meta: dict[str, str] | None = None) -> tuple[Any, dict[str, str]]:
    """A :class:`RenderRequest` that reproduces the PNG's render, and the raw metadata."""
    from shaderplay.headless import RenderRequest
    from shaderplay.options import parse_msaa, parse_size
    from shaderplay.params import Schema

    meta = meta if meta is not None else read_text(path)
    effect = meta["effect"]
    if effect not in registry.entries:  # a plugin's image: its folder is not given here
        raise UserError(f"--from {path} shows effect '{effect}', which is not found here: if it "
                        "is a plugin, give its folder with --effects-dir DIR (or "
                        "$SHADERPLAY_EFFECTS_PATH); `shaderplay list` shows the known effects.")
    cls = registry.load(effect)
    schema = Schema(cls.params, owner=f"effect '{effect}'")
    try:
        params = json.loads(meta.get("params", "{}"))
        if not isinstance(params, dict):
            raise ValueError("not an object")
    except ValueError as e:
        raise UserError(f"--from {path}: its parameters are not readable ({e}).") from None
    values = schema.defaults()
    values.update(schema.parse_assignments([f"{k}={v}" for k, v in params.items()
                                            if k in schema]))
    gone = [k for k in params if k not in schema]
    if gone:  # an image of an older version of the effect: said, not silently dropped
        from shaderplay import logs

        logs.get().warning(
            "--from %s: %s %s not a parameter of '%s' now (ignored)", path,
            ", ".join(repr(k) for k in gone), "is" if len(gone) == 1 else "are", effect)
    scene = None
    if "scene" in meta:
        try:
            scene = scene_from_json(meta["scene"])
        except (ValueError, KeyError, TypeError) as e:
            raise UserError(f"--from {path}: its scene is not readable ({e}).") from None
    elif meta.get("camera"):
        scene = Scene(camera=Camera.parse(meta["camera"]))
    try:
        time_s = float(meta.get("time", "0"))
    except ValueError:
        time_s = math.nan
    if not math.isfinite(time_s) or abs(time_s) > 3.4e38:
        raise UserError(f"--from {path}: its time {meta['time']!r} is not a finite number.")
    req = RenderRequest(effect, values, meta.get("mesh") or None, scene,
                        parse_size(meta["size"]), time_s,
                        parse_msaa(meta["msaa"]) if "msaa" in meta else None)
    return req, meta
