"""The interactive app's state, kept apart from the GUI so tests (and scripts) can drive it.

Nothing here touches OpenGL or imgui: the window (``app/window.py``) owns the GL objects and the
GUI (``app/gui.py``) only reads and changes an :class:`AppState`. Every user mistake (a bad
preset, an unreadable mesh file, a name that is not a valid file name) becomes a
:class:`Message` instead of an exception.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from shaderplay.errors import MeshError, ParamError, PresetError, UserError
from shaderplay.scene import Camera, Light, Scene


class EffectLike(Protocol):
    """What the state needs from the running effect (a ``LiveEffect`` or a test stub)."""

    name: str
    folder: Path
    values: dict[str, Any]

    @property
    def schema(self) -> Any: ...  # noqa: D102


@dataclass
class Clock:
    """The effect's time uniform: play/pause, speed, scrub, reset."""

    time: float = 0.0
    playing: bool = True
    speed: float = 1.0

    def advance(self, dt: float) -> float:
        """Move time on by ``dt`` real seconds (times the speed) when playing; returns the time."""
        if self.playing:
            self.time = max(0.0, self.time + dt * self.speed)
        return self.time

    def toggle(self) -> None:
        """Play/pause."""
        self.playing = not self.playing

    def reset(self) -> None:
        """Back to t = 0."""
        self.time = 0.0


@dataclass
class Message:
    """A line for the status bar / message area."""

    text: str
    level: str = "info"  # "info" | "error"
    at: float = field(default_factory=_time.monotonic)


@dataclass
class PresetInfo:
    """One preset the effect has: name, file, and whether the user may edit it."""

    name: str
    path: Path
    user: bool


class AppState:
    """Current effect values, preset (and its dirty flag), mesh, scene, time and options."""

    def __init__(self, live: EffectLike | None = None) -> None:
        self.live: EffectLike | None = live
        self.preset: str | None = None
        self._preset_values: dict[str, Any] = {}
        #: the schema _preset_values were taken under (effect.py reloaded: carried over)
        self._baseline_schema: Any = None
        self.preset_error: str = ""
        self.mesh_name: str = "sphere"
        #: mesh files loaded in this session, the latest first (offered again in the mesh combo)
        self.recent_meshes: list[str] = []
        #: this session's own loads: path -> wall-clock time of its latest load (saved with the
        #: layout, so two windows closed in turn keep every file in the order it was loaded)
        self.mesh_loads: dict[str, float] = {}
        self.mesh: Any = None
        self.mesh_error: str = ""
        self.mesh_path_text: str = ""
        self.scene = Scene()
        self.wireframe = False
        self.wire_color: tuple[float, float, float] = (0.95, 0.95, 0.95)
        #: multisampling of the render, samples per pixel (0/1: off; ``--msaa``)
        self.msaa = 4
        #: the viewport's render scale: 1..4 (drawn at 1/N of its pixels per axis) or "auto"
        #: (``--render-scale``, shaderplay.render_scale)
        self.render_scale: int | str = 1
        self.clock = Clock()
        self.accurate_timing = False
        self.capture_dir = Path.cwd()
        self.sequence_frames = 60
        self.sequence_fps = 30.0
        self.messages: list[Message] = []
        self._presets_cache: tuple[str, float, list[PresetInfo]] | None = None
        if live is not None:
            self.bind(live)

    # --- effect ------------------------------------------------------------------------------
    def bind(self, live: EffectLike, preset: str | None = None) -> None:
        """Attach a (new) running effect; the baseline for the dirty flag becomes its values."""
        self.live = live
        self.preset = preset
        self.preset_error = ""
        self._preset_values = dict(live.values)
        self._baseline_schema = live.schema
        self.reset_camera()

    @property
    def schema(self) -> Any:
        """The running effect's parameter schema."""
        return self.live.schema

    @property
    def values(self) -> dict[str, Any]:
        """The running effect's current values (the dict the renderer reads)."""
        return self.live.values

    @property
    def effect_name(self) -> str:
        """Name of the running effect."""
        return self.live.name

    # --- values ------------------------------------------------------------------------------
    def set_value(self, pid: str, value: Any) -> Any:
        """Set a parameter from the GUI: numbers clamped into the hard range, then validated."""
        p = self.schema[pid]
        try:
            v = p.validate(p.clamp(value))
        except (ParamError, TypeError, ValueError) as e:
            self.error(str(e))
            return self.values[pid]
        self.values[pid] = v
        return v

    def is_changed(self, pid: str) -> bool:
        """The value differs from the parameter's default."""
        return self.values.get(pid) != self.schema[pid].default

    def reset(self, pid: str) -> None:
        """Reset one parameter to its default."""
        self.values[pid] = self.schema[pid].default

    def reset_all(self) -> None:
        """Reset every parameter of the effect to its default."""
        self.values.update(self.schema.defaults())

    def _baseline(self) -> dict[str, Any]:
        """The values the dirty flag compares with. After effect.py was reloaded with another
        schema they are carried over the way the running values are (a value equal to its old
        default follows a changed default), so a new default alone changes nothing unsaved."""
        schema = self.schema
        if self._baseline_schema is not schema:
            if self._baseline_schema is not None and self._preset_values:
                from shaderplay.reload import carry_values

                self._preset_values = carry_values(self._baseline_schema, schema,
                                                   self._preset_values, [])
            self._baseline_schema = schema
        return self._preset_values

    @property
    def dirty(self) -> bool:
        """The values differ from the loaded preset (or from the defaults when none is)."""
        base = self.schema.defaults()
        base.update({k: v for k, v in self._baseline().items() if k in base})
        return any(self.values.get(k) != v for k, v in base.items())

    # --- presets -----------------------------------------------------------------------------
    def presets(self, max_age: float = 1.0) -> list[PresetInfo]:
        """Built-in and user presets of the running effect (a user preset shadows a built-in).

        The folders are scanned again after ``max_age`` seconds or after any change made here.
        """
        from shaderplay.presets import is_user_preset, list_presets

        name = self.effect_name
        now = _time.monotonic()
        cached = self._presets_cache
        if cached is None or cached[0] != name or now - cached[1] > max_age:
            items = [PresetInfo(n, p, is_user_preset(name, p))
                     for n, p in list_presets(name, self.live.folder).items()]
            cached = self._presets_cache = (name, now, items)
        return cached[2]

    def load_preset(self, name: str) -> bool:
        """Load a preset by name (or path); on any problem show it and change nothing."""
        from shaderplay.presets import find_preset, read_preset

        try:
            path = find_preset(self.effect_name, self.live.folder, name)
            loaded = read_preset(path, self.effect_name, self.schema, self.live.folder)
        except PresetError as e:
            self.preset_error = str(e)
            self.error(str(e))
            return False
        values = self.schema.defaults()
        values.update(loaded)
        self.values.update(values)
        self.preset = Path(name).stem if name.endswith(".json") else name
        self._preset_values = dict(values)
        self._baseline_schema = self.schema
        self.preset_error = ""
        self.info(f"loaded preset '{self.preset}'")
        return True

    def save_preset(self, name: str) -> bool:
        """Save the current values as a user preset (atomic write)."""
        from shaderplay.presets import save_user_preset

        name = name.strip()
        try:
            path = save_user_preset(self.effect_name, name, self.schema, self.values)
        except (PresetError, OSError) as e:
            self.error(str(e) if isinstance(e, PresetError) else f"cannot save preset: {e}")
            return False
        self.preset = name
        self._preset_values = dict(self.values)
        self._baseline_schema = self.schema
        self.preset_error = ""
        self._presets_cache = None
        self.info(f"saved preset '{name}' to {path}")
        return True

    def rename_preset(self, old: str, new: str) -> bool:
        """Rename a user preset."""
        from shaderplay.presets import rename_preset

        new = new.strip()
        try:
            rename_preset(self.effect_name, old, new)
        except PresetError as e:
            self.error(str(e))
            return False
        if self.preset == old:
            self.preset = new
        self._presets_cache = None
        self.info(f"renamed preset '{old}' to '{new}'")
        return True

    def delete_preset(self, name: str) -> bool:
        """Delete a user preset (the values stay as they are, now unsaved)."""
        from shaderplay.presets import delete_preset

        try:
            delete_preset(self.effect_name, name)
        except PresetError as e:
            self.error(str(e))
            return False
        if self.preset == name:
            self.preset = None
            self._preset_values = {}  # unsaved from now on: compared with the defaults
        self._presets_cache = None
        self.info(f"deleted preset '{name}'")
        return True

    # --- mesh --------------------------------------------------------------------------------
    def set_mesh(self, name_or_path: str) -> bool:
        """Load a built-in, asset or file mesh; a bad one keeps the current mesh and says why."""
        from shaderplay.meshes import get_mesh, mesh_names

        text = str(name_or_path).strip()
        if not text:
            self.mesh_error = "type a mesh name or a path to a mesh file."
            return False
        try:
            mesh = get_mesh(text)
        except (MeshError, UserError) as e:
            self.mesh_error = str(e)
            self.error(str(e))
            return False
        except Exception as e:  # trimesh may raise anything for exotic input
            self.mesh_error = f"mesh {text} could not be loaded: {type(e).__name__}: {e}"
            self.error(self.mesh_error)
            return False
        self.mesh, self.mesh_name, self.mesh_error = mesh, text, ""
        if mesh.source != "built-in" and text not in mesh_names():  # a file given by path:
            # offered again in the mesh combo without retyping it
            path = str(Path(mesh.source).expanduser().resolve())
            from shaderplay.layout import RECENT_MESHES

            self.recent_meshes = [path, *[r for r in self.recent_meshes
                                          if r != path]][:RECENT_MESHES]
            self.mesh_loads[path] = _time.time()
        return True

    # --- camera / light ----------------------------------------------------------------------
    def frame_mesh(self) -> None:
        """Fit the mesh in view."""
        r = self.mesh.radius() if self.mesh is not None else 1.0
        self.scene.camera.frame(r)

    def reset_camera(self) -> None:
        """The effect's default orbit camera (the one ``shaderplay render`` uses)."""
        effect = getattr(self.live, "effect", None)
        self.scene.camera = Camera.of(effect, self.mesh) if effect is not None else Camera()

    def reset_light(self) -> None:
        """The default light."""
        self.scene.light = Light()

    # --- messages ----------------------------------------------------------------------------
    def info(self, text: str) -> None:
        """Show an informational message."""
        self.messages.append(Message(text, "info"))
        del self.messages[:-50]

    def error(self, text: str) -> None:
        """Show an error message (a user's mistake, never a traceback)."""
        self.messages.append(Message(text, "error"))
        del self.messages[:-50]

    @property
    def last_message(self) -> Message | None:
        """The newest message, if any."""
        return self.messages[-1] if self.messages else None

    def metadata(self, size: tuple[int, int] | None = None) -> dict[str, str]:
        """PNG text metadata describing what is shown (the keys of ``shaderplay render``:
        ``shaderplay render --from`` the PNG renders it again)."""
        from shaderplay.pngmeta import render_metadata

        meta = render_metadata(self.effect_name, self.preset, self.mesh_name,
                               float(self.clock.time), self.schema, self.values, size or (0, 0),
                               self.scene, self.msaa)
        if size is None:
            del meta["shaderplay:size"]
        meta["shaderplay:dirty"] = "true" if self.dirty else "false"
        return meta
