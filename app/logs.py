"""The ``shaderplay`` logger, with :mod:`logging` imported only when a message is logged.

``import logging`` (threading, traceback, string templates) costs a one-PNG ``render`` that
logs nothing 0.009-0.016 s (``benchmarks/bench_startup.py`` prints it). Modules on that path bind ``log`` to
:data:`log`, which imports logging, applies the command line's configuration
(:func:`configure`) and rebinds every module's ``log`` to the real logger the first time a
method of it is called. Code that calls :func:`get` gets the real logger at once.
"""

from __future__ import annotations

import sys
from typing import Any

#: logging.basicConfig's arguments, until applied
_pending: dict[str, Any] | None = None


def configure(verbose: bool) -> None:
    """The command line's logging: INFO with ``--verbose``, else WARNING, as ``LEVEL: message``.
    Applied now when logging is imported already, else before the first message."""
    global _pending
    _pending = {"level": 20 if verbose else 30, "format": "%(levelname)s: %(message)s"}
    if "logging" in sys.modules:
        get()


def get() -> Any:
    """The real ``shaderplay`` logger (logging imported and configured)."""
    global _pending
    import logging

    if _pending is not None:
        config, _pending = _pending, None
        logging.basicConfig(**config)
    return logging.getLogger("shaderplay")


class _LazyLogger:
    """Stands in for the ``shaderplay`` logger until one of its attributes is read."""

    __slots__ = ()

    def __getattr__(self, name: str) -> Any:
        from shaderplay.lazynp import rebind

        real = get()
        rebind("log", self, real)
        return getattr(real, name)

    def __repr__(self) -> str:
        return "<the shaderplay logger, logging imported on first use>"


log: Any = _LazyLogger()
