"""User-facing errors: each carries a one-paragraph message and never needs a traceback."""

from __future__ import annotations


class UserError(Exception):
    """A mistake in what the user gave us (a path, a name, a value): shown as one message."""


class ParamError(UserError):
    """A parameter value that is of the wrong type, out of range, or not a known parameter."""


class MeshError(UserError):
    """A mesh file that is missing, unreadable, empty or degenerate."""


class PresetError(UserError):
    """A preset that does not exist, is not valid JSON, or holds invalid values."""


class EffectError(UserError):
    """An effect that is unknown, or a plugin that failed to import or build."""
