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


# --- the user's Ctrl+C -------------------------------------------------------------------------
#: how many times the user pressed Ctrl+C (counted by the handler that
#: shaderplay.registry.install_interrupt_counter puts in place): a KeyboardInterrupt raised while
#: the count did not move was raised by code, and a press the count saw but no exception reached
#: us was swallowed by a library
INTERRUPTS = [0]


def interrupt_count() -> int:
    return INTERRUPTS[0]


def reraise_swallowed_interrupt(before: int) -> None:
    """Raise KeyboardInterrupt if Ctrl+C was pressed since ``before = interrupt_count()``: for
    third-party code that catches BaseException (trimesh imports its optional dependencies that
    way, so a Ctrl+C during ``import trimesh`` vanished and the render went on to the end)."""
    if INTERRUPTS[0] != before:
        raise KeyboardInterrupt
