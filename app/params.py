"""The parameter schema: one declaration per parameter.

From a single :class:`Param` come the uniform upload, validation of values from the command
line and from presets, the CLI syntax, the GUI widget and the test cases. Values are held in
"user space": colours as sRGB in [0, 1], enums as their choice name, textures as asset names.
:meth:`Param.uniform_value` converts to what the shader sees (linear colour, enum index).
"""

from __future__ import annotations

import math
import re
import struct
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from shaderplay.color import srgb_to_linear
from shaderplay.errors import ParamError

#: number of float components of each vector-like type
_COMPONENTS = {
    "float": 1,
    "int": 1,
    "bool": 1,
    "vec2": 2,
    "vec3": 3,
    "vec4": 4,
    "color": 3,
    "color4": 4,
    "enum": 1,
    "texture": 1,
}
#: the GLSL type moderngl reports for the uniform of each parameter type (see Schema.check_program)
GLSL_TYPES = {
    "float": ("float",),
    "int": ("int", "uint"),
    "bool": ("bool", "int"),
    "vec2": ("vec2",),
    "vec3": ("vec3",),
    "vec4": ("vec4",),
    "color": ("vec3",),
    "color4": ("vec4",),
    "enum": ("int", "uint"),
    "texture": ("sampler2D",),
}
_ID_RE = re.compile(r"^[a-z][a-z0-9_]*$")
_HEX_RE = re.compile(r"^#?([0-9a-fA-F]{6}|[0-9a-fA-F]{8})$")

Value = Any


@dataclass(frozen=True)
class Param:
    """One parameter of an effect, declared once.

    ``min``/``max`` are the hard range (checked on every value from a preset or the CLI, and the
    clamp for typed GUI input); ``soft_min``/``soft_max`` are the slider's drag range.
    """

    id: str
    type: str
    default: Value
    label: str = ""
    min: float | None = None
    max: float | None = None
    soft_min: float | None = None
    soft_max: float | None = None
    step: float | None = None
    log: bool = False
    group: str = "Parameters"
    help: str = ""
    choices: tuple[str, ...] = ()
    uniform: str = ""
    extra: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not _ID_RE.match(self.id):
            raise ValueError(f"parameter id {self.id!r} must be snake_case")
        if self.type not in _COMPONENTS:
            raise ValueError(f"parameter {self.id!r}: unknown type {self.type!r}")
        if self.type in ("enum", "texture") and not self.choices:
            raise ValueError(f"parameter {self.id!r}: {self.type} needs choices")
        if self.type in ("color", "color4"):
            object.__setattr__(self, "min", 0.0 if self.min is None else self.min)
            object.__setattr__(self, "max", 1.0 if self.max is None else self.max)
        if not self.label:
            object.__setattr__(self, "label", self.id.replace("_", " ").capitalize())
        if not self.uniform:
            object.__setattr__(
                self, "uniform", ("t_" if self.type == "texture" else "u_") + self.id
            )
        if self.soft_min is None:
            object.__setattr__(self, "soft_min", self.min)
        if self.soft_max is None:
            object.__setattr__(self, "soft_max", self.max)
        if self.log and not (self.min is not None and self.min > 0):
            raise ValueError(f"parameter {self.id!r}: a log slider needs min > 0")
        for lo, hi, what in ((self.min, self.max, "min"), (self.soft_min, self.soft_max,
                                                               "soft_min")):
            if lo is not None and hi is not None and not lo <= hi:  # NaN fails too
                other = "max" if what == "min" else "soft_max"
                raise ValueError(f"parameter {self.id!r}: {what} {_fmt(float(lo))} is above "
                                 f"{other} {_fmt(float(hi))}")
        # the default must itself be valid: a schema bug is a programming error
        object.__setattr__(self, "default", self.validate(self.default, _where="default"))

    @property
    def components(self) -> int:
        """How many numbers make up a value (3 for a colour)."""
        return _COMPONENTS[self.type]

    @property
    def is_vector(self) -> bool:
        return self.type in ("vec2", "vec3", "vec4", "color", "color4")

    def range_text(self) -> str:
        """The accepted values, for messages and help."""
        if self.type in ("enum", "texture"):
            return "one of " + ", ".join(self.choices)
        if self.type == "bool":
            return "true or false"
        lo = "-inf" if self.min is None else _fmt(self.min)
        hi = "inf" if self.max is None else _fmt(self.max)
        kind = (
            "an integer"
            if self.type == "int"
            else (f"{self.components} numbers" if self.is_vector else "a number")
        )
        return f"{kind} in [{lo}, {hi}]"

    # --- validation ---------------------------------------------------------------------
    def validate(self, value: Value, _where: str = "value") -> Value:
        """Return ``value`` normalised (tuple for vectors), or raise :class:`ParamError`."""

        def fail(why: str) -> ParamError:
            return ParamError(
                f"parameter '{self.id}': {_where} {value!r} {why}; expected {self.range_text()}."
            )

        t = self.type
        if t in ("enum", "texture"):
            if (
                isinstance(value, int)
                and not isinstance(value, bool)
                and t == "enum"
                and 0 <= value < len(self.choices)
            ):
                return self.choices[value]
            if not isinstance(value, str) or value not in self.choices:
                raise fail("is not a known choice")
            return value
        if t == "bool":
            if isinstance(value, bool):
                return value
            if isinstance(value, int | float) and value in (0, 1):
                return bool(value)
            raise fail("is not a boolean")
        if self.is_vector:
            if isinstance(value, str):
                raise fail("is not a list of numbers")
            try:
                items = list(value)
            except TypeError:
                raise fail("is not a list of numbers") from None
            if self.type == "color" and len(items) == 4:
                raise fail("has an alpha component but this colour is RGB")
            if self.type == "color4" and len(items) == 3:
                items.append(1.0)
            if len(items) != self.components:
                raise fail(f"has {len(items)} components")
            out = tuple(self._number(v, fail) for v in items)
            return out
        n = self._number(value, fail)
        if t == "int":
            if float(n) != int(n):
                raise fail("is not an integer")
            return int(n)
        return float(n)

    def _number(self, v: Any, fail) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise fail("is not a number")
        v = float(v)
        if not math.isfinite(v):
            raise fail("is not finite")
        if (self.min is not None and v < self.min) or (self.max is not None and v > self.max):
            raise fail("is out of range")
        return v

    def clamp(self, value: Value) -> Value:
        """Clamp a numeric value into the hard range (for typed GUI input)."""

        def c(x: float) -> float:
            if self.min is not None:
                x = max(self.min, x)
            if self.max is not None:
                x = min(self.max, x)
            return x

        if self.is_vector:
            return tuple(c(float(x)) for x in value)
        if self.type == "int":
            return int(round(c(float(value))))
        if self.type == "float":
            return c(float(value))
        return value

    def from_widget(self, value: Value) -> Value:
        """A GUI widget's value: clamped, and each float as the shortest decimal of the same
        float32 (imgui edits float32, so a slider's 0.765 would otherwise arrive as
        0.7649999856948853 and be saved so in presets; the shader sees the same float32)."""
        v = self.clamp(value)
        if isinstance(v, tuple):
            return tuple(float32_tidy(x) if isinstance(x, float) else x for x in v)
        return float32_tidy(v) if isinstance(v, float) else v

    # --- text (CLI) ---------------------------------------------------------------------
    def parse(self, text: str) -> Value:
        """Parse CLI text (``0.3,0.15``, ``#ff4d33``, ``true``, a choice name) and validate it."""
        s = text.strip()
        t = self.type
        if t in ("enum", "texture"):
            return self.validate(s)
        if t == "bool":
            low = s.lower()
            if low in ("1", "true", "yes", "on"):
                return True
            if low in ("0", "false", "no", "off"):
                return False
            raise ParamError(
                f"parameter '{self.id}': {text!r} is not a boolean; "
                "expected true/false, on/off, yes/no or 1/0."
            )
        if t in ("color", "color4") and _HEX_RE.match(s):
            h = s.lstrip("#")
            rgba = [int(h[i : i + 2], 16) / 255.0 for i in range(0, len(h), 2)]
            if t == "color" and len(rgba) == 4:
                raise ParamError(
                    f"parameter '{self.id}': {text!r} has an alpha component "
                    "but this colour is RGB; use #rrggbb."
                )
            return self.validate(rgba)
        parts = [p for p in re.split(r"[,\s]+", s) if p]
        try:
            nums = [float(p) for p in parts]
        except ValueError:
            raise ParamError(
                f"parameter '{self.id}': {text!r} is not "
                f"{'a colour (#rrggbb or r,g,b)' if t.startswith('color') else 'a number list' if self.is_vector else 'a number'}; "
                f"expected {self.range_text()}."
            ) from None
        if self.is_vector:
            return self.validate(nums)
        if len(nums) != 1:
            raise ParamError(
                f"parameter '{self.id}': {text!r} is not a single number; "
                f"expected {self.range_text()}."
            )
        v = nums[0]
        return self.validate(int(v) if t == "int" and v.is_integer() else v)

    def format(self, value: Value) -> str:
        """The CLI text that parses back to ``value``."""
        if isinstance(value, tuple):
            return ",".join(_fmt(v) for v in value)
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, float):
            return _fmt(value)
        return str(value)

    # --- shader side --------------------------------------------------------------------
    def uniform_value(self, value: Value) -> Any:
        """What the shader sees: colours linearised, enums as their index, bools as 0/1."""
        t = self.type
        if t in ("color", "color4"):
            rgb = tuple(srgb_to_linear(c) for c in value[:3])
            return rgb + tuple(value[3:])
        if t == "enum":
            return self.choices.index(value)
        if t == "bool":
            return int(value)
        return value

    def to_json(self) -> dict[str, Any]:
        """The declaration as JSON (for ``shaderplay list --json``)."""
        d = {
            "id": self.id,
            "type": self.type,
            "label": self.label,
            "default": list(self.default) if isinstance(self.default, tuple) else self.default,
            "min": self.min,
            "max": self.max,
            "soft_min": self.soft_min,
            "soft_max": self.soft_max,
            "step": self.step,
            "log": self.log,
            "group": self.group,
            "help": self.help,
            "uniform": self.uniform,
        }
        if self.choices:
            d["choices"] = list(self.choices)
        if self.extra.get("host_only"):
            d["host_only"] = True   # read by the effect's Python (or a bake), not a uniform
        return d


_F32 = struct.Struct("<f")


def float32_tidy(x: float) -> float:
    """The shortest decimal that is the same float32 as ``x`` (``x`` itself when it is not a
    float32, or not finite): 0.7649999856948853 -> 0.765, 0.1 -> 0.1, 1e-45 -> 1e-45."""
    if not math.isfinite(x):
        return x
    try:
        (f,) = _F32.unpack(_F32.pack(x))
    except OverflowError:
        return x
    if f != x:
        return x
    for digits in range(1, 10):  # 9 significant digits always give a float32 back
        y = float(f"{x:.{digits}g}")
        try:
            if _F32.unpack(_F32.pack(y))[0] == x:
                return y
        except OverflowError:  # rounded up past the largest float32 (x near 3.4028e38)
            continue
    return x  # pragma: no cover - unreachable


def _fmt(x: float) -> str:
    """Six significant digits when they give ``x`` back, else the shortest exact text (format()
    promises text that parses back to the value: PNG metadata and presets rely on it)."""
    s = f"{x:.6g}"
    return s if float(s) == x else repr(float(x))


# --- constructors: the one-line declarations effects use -------------------------------------


def Float(
    id: str, default: float, min: float | None = None, max: float | None = None, **kw: Any
) -> Param:
    """A float slider."""
    return Param(id, "float", default, min=min, max=max, **kw)


def Int(id: str, default: int, min: int | None = None, max: int | None = None, **kw: Any) -> Param:
    """An integer slider."""
    return Param(id, "int", default, min=min, max=max, **kw)


def Bool(id: str, default: bool, **kw: Any) -> Param:
    """A checkbox."""
    return Param(id, "bool", default, **kw)


def Color(id: str, default: Sequence[float], alpha: bool = False, **kw: Any) -> Param:
    """An sRGB colour picker (linearised before it reaches the shader)."""
    return Param(id, "color4" if alpha else "color", tuple(default), **kw)


def Vec(
    id: str, default: Sequence[float], min: float | None = None, max: float | None = None, **kw: Any
) -> Param:
    """A 2-4 component vector drag."""
    return Param(id, f"vec{len(default)}", tuple(default), min=min, max=max, **kw)


def Enum(id: str, default: str, choices: Iterable[str], **kw: Any) -> Param:
    """A combo box; the shader receives the index of the choice."""
    return Param(id, "enum", default, choices=tuple(choices), **kw)


def Texture(id: str, default: str, choices: Iterable[str], **kw: Any) -> Param:
    """A texture picker over the effect's or the project's assets."""
    return Param(id, "texture", default, choices=tuple(choices), **kw)


class Schema:
    """The ordered parameters of one effect."""

    def __init__(self, params: Iterable[Param], owner: str = "effect") -> None:
        self.params: dict[str, Param] = {}
        self.owner = owner
        for p in params:
            if p.id in self.params:
                raise ValueError(f"{owner}: parameter {p.id!r} declared twice")
            self.params[p.id] = p

    def __iter__(self):
        return iter(self.params.values())

    def __len__(self) -> int:
        return len(self.params)

    def __contains__(self, pid: str) -> bool:
        return pid in self.params

    def __getitem__(self, pid: str) -> Param:
        try:
            return self.params[pid]
        except KeyError:
            raise ParamError(self.unknown_message(pid)) from None

    def unknown_message(self, pid: str) -> str:
        known = ", ".join(self.params) or "(none)"
        # repr for a name a user cannot see (a newline or tab in a --param): one line, named
        name = f"'{pid}'" if pid.isprintable() else repr(pid)
        return f"{self.owner} has no parameter {name}; its parameters are: {known}."

    def defaults(self) -> dict[str, Value]:
        return {p.id: p.default for p in self}

    def groups(self) -> dict[str, list[Param]]:
        out: dict[str, list[Param]] = {}
        for p in self:
            out.setdefault(p.group, []).append(p)
        return out

    def validate(self, values: Mapping[str, Any], where: str = "") -> dict[str, Value]:
        """Validate a partial mapping (a preset); unknown ids and bad values raise, by name."""
        out = {}
        for pid, v in values.items():
            try:
                out[pid] = self[pid].validate(v)
            except ParamError as e:
                raise ParamError(f"{where}{e}") from None
        return out

    def parse_assignments(self, items: Iterable[str]) -> dict[str, Value]:
        """Parse CLI ``ID=VALUE`` items."""
        out = {}
        for item in items:
            pid, sep, text = item.partition("=")
            if not sep:
                raise ParamError(
                    f"--param {item!r} is not of the form ID=VALUE (for example {self._example()})."
                )
            out[pid.strip()] = self[pid.strip()].parse(text)
        return out

    def _example(self) -> str:
        for p in self:
            return f"{p.id}={p.format(p.default)}"
        return "id=value"

    def diff_from_defaults(self, values: Mapping[str, Value]) -> dict[str, Value]:
        """Only the values that differ from the defaults (what a preset stores)."""
        return {
            pid: v
            for pid, v in values.items()
            if pid in self.params and v != self.params[pid].default
        }

    def uniforms(self, values: Mapping[str, Value]) -> dict[str, Any]:
        """uniform name -> value ready for upload (textures excluded: the host binds them)."""
        return {p.uniform: p.uniform_value(values[p.id]) for p in self if p.type != "texture"}

    def check_program(self, active: Mapping[str, str], skip: Iterable[str] = ()) -> list[str]:
        """Warnings for declared parameters with no active uniform or a different GLSL type.

        ``active`` maps each active uniform's name to its GLSL type name; parameters in
        ``skip`` (read by the host, e.g. a bake's listed parameters) need no uniform.
        """
        warnings = []
        skip = set(skip)
        for p in self:
            if p.extra.get("host_only") or (p.id in skip and p.uniform not in active):
                continue
            if p.uniform not in active:
                warnings.append(
                    f"{self.owner}: parameter '{p.id}' has no active uniform "
                    f"'{p.uniform}' in the linked program (unused or misspelt?)"
                )
            elif active[p.uniform] not in GLSL_TYPES[p.type]:
                warnings.append(
                    f"{self.owner}: parameter '{p.id}' is {p.type} but uniform "
                    f"'{p.uniform}' is {active[p.uniform]}"
                )
        return warnings

    def to_json(self) -> list[dict[str, Any]]:
        return [p.to_json() for p in self]
