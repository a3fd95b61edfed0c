"""Effect discovery and isolation of failures.

Three sources, one loader: the built-in ``effects/`` folder, Python entry points in the group
``shaderplay.effects`` (value: a module or ``module:Class``; the effect's folder is the module's),
and extra folders from ``--effects-dir`` / ``SHADERPLAY_EFFECTS_PATH``. Every source yields
:class:`PluginEntry` s (a name and a folder); loading imports the folder's ``effect.py`` by path.
Built-ins are an effects folder like any other. A duplicate name is refused with both locations
named; a plugin that fails to import is recorded with its reason and every other one works.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import os
import sys
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shaderplay.effect import Effect
from shaderplay.errors import (  # noqa: F401  (interrupt_count: re-exported)
    INTERRUPTS,
    EffectError,
    UserError,
    interrupt_count,
)
from shaderplay.paths import EFFECTS_DIR

BUILTIN_DIR = EFFECTS_DIR
ENTRY_POINT_GROUP = "shaderplay.effects"
ENV_PATH = "SHADERPLAY_EFFECTS_PATH"


@dataclass
class PluginEntry:
    """A discovered effect: its name, folder, where it came from; the class once loaded."""

    name: str
    folder: Path
    origin: str
    cls: type[Effect] | None = None
    error: str | None = None
    class_name: str | None = None

    def location(self) -> str:
        return f"{self.folder} ({self.origin})"


@dataclass
class Registry:
    """All discovered effects by name, plus the problems found while discovering/loading."""

    entries: dict[str, PluginEntry] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)
    #: choices made that the user should know of (an explicit folder replacing an installed copy)
    notes: list[str] = field(default_factory=list)

    def add(self, entry: PluginEntry) -> None:
        other = self.entries.get(entry.name)
        explicit = entry.origin.startswith(("--effects-dir", "$"))
        if other is not None and explicit and other.origin.startswith("entry point"):
            # the folder the user named beats an installed copy of the same plugin
            self.notes.append(f"effect '{entry.name}': using {entry.location()} instead of the "
                              f"installed {other.location()}.")
            self.entries[entry.name] = entry
            return
        if other is not None:
            self.problems.append(f"effect '{entry.name}' is defined twice: {other.location()} "
                                 f"and {entry.location()}; the second was refused.")
            return
        self.entries[entry.name] = entry

    def names(self) -> list[str]:
        return sorted(self.entries)

    def entry(self, name: str) -> PluginEntry:
        if name not in self.entries:
            known = ", ".join(self.names()) or "(none)"
            raise EffectError(f"unknown effect '{name}'; the known effects are: {known}.")
        return self.entries[name]

    def load(self, name: str, reload: bool = False) -> type[Effect]:
        """Import the effect's module (once, or again with ``reload``) and return its class."""
        e = self.entry(name)
        if e.cls is not None and not reload:
            return e.cls
        try:
            e.cls = load_effect_class(e.name, e.folder, e.class_name)
            e.error = None
        except EffectError as err:
            e.error = str(err)
            raise
        return e.cls

    def load_all(self) -> dict[str, type[Effect] | str]:
        """Every effect's class, or the reason it failed (never raises for a broken plugin)."""
        out: dict[str, type[Effect] | str] = {}
        for name in self.names():
            try:
                out[name] = self.load(name)
            except EffectError as err:
                out[name] = str(err)
        return out


def discover(extra_dirs: list[Path] | None = None, entry_points: bool = True,
             want: str | None = None) -> Registry:
    """Find every effect: built-ins, entry points, ``extra_dirs`` and ``$SHADERPLAY_EFFECTS_PATH``.

    ``want``: the one effect the caller needs. A built-in always wins a name clash, so when it
    is a built-in the entry-point scan (~50 ms: every installed distribution's metadata) is
    skipped — ``shaderplay render`` starts faster; ``list`` still scans everything.
    """
    reg = Registry()
    _scan_dir(reg, BUILTIN_DIR, "built-in")
    if entry_points and not (want is not None and want in reg.entries):
        from importlib import metadata

        for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
            _add_entry_point(reg, ep)
    env = [Path(p) for p in os.environ.get(ENV_PATH, "").split(os.pathsep) if p]
    for d in [*(extra_dirs or []), *env]:
        d = Path(d).expanduser()
        origin = f"--effects-dir {d}" if d in (extra_dirs or []) else f"${ENV_PATH}"
        if not d.is_dir():
            reg.problems.append(f"effects folder {d} ({origin}) "
                                + ("is a file, not a folder." if d.exists() else "does not exist."))
            continue
        if (d / "effect.py").is_file():  # a single effect's folder
            reg.add(PluginEntry(d.resolve().name, d.resolve(), origin))
        else:
            _scan_dir(reg, d, origin)
    return reg


def _scan_dir(reg: Registry, d: Path, origin: str) -> None:
    for sub in sorted(d.iterdir()) if d.is_dir() else []:
        if (sub / "effect.py").is_file() and not sub.name.startswith(("_", ".")):
            reg.add(PluginEntry(sub.name, sub.resolve(), origin))


def _add_entry_point(reg: Registry, ep: Any) -> None:
    module, _, attr = ep.value.partition(":")
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError) as e:
        spec, why = None, str(e)
    else:
        why = "module not found"
    if spec is None or not spec.origin:
        reg.problems.append(f"entry point '{ep.name}' ({ep.value}) of group {ENTRY_POINT_GROUP}: "
                            f"{why}.")
        return
    folder = Path(spec.origin).resolve().parent
    reg.add(PluginEntry(ep.name, folder, f"entry point {ep.value}", class_name=attr or None))


PLUGIN_PACKAGE = "shaderplay_plugins"


class _FreshSourceLoader(importlib.machinery.SourceFileLoader):
    """A plugin module's code, always compiled from its source file, never from a cached .pyc:
    Python takes a .pyc as current when the source's size and mtime in whole seconds match, so
    an edit within the same second that keeps the file's size (``(1, 0, 0)`` -> ``(0, 0, 1)``)
    would silently reload the old code."""

    def get_code(self, fullname: str) -> Any:
        path = self.get_filename(fullname)
        data = self.get_data(path)
        # the source this process runs, for shaderplay.texcache's keys (the file may change on
        # disk afterwards; a key must describe the code that made the array)
        LOADED_SOURCES[str(Path(path).resolve())] = hashlib.sha256(data).hexdigest()
        return self.source_to_code(data, path)


#: resolved path -> sha256 of the source each plugin module was last compiled from
LOADED_SOURCES: dict[str, str] = {}


def _fresh_imports(folder: Path) -> None:
    """Modules imported from ``folder`` (a plugin's helpers) load through _FreshSourceLoader:
    the path finder asks ``sys.path_importer_cache`` first (a new finder: a fresh listing)."""
    from importlib.machinery import (
        EXTENSION_SUFFIXES,
        SOURCE_SUFFIXES,
        ExtensionFileLoader,
        FileFinder,
    )

    sys.path_importer_cache[str(folder)] = FileFinder(
        str(folder), (_FreshSourceLoader, SOURCE_SUFFIXES),
        (ExtensionFileLoader, EXTENSION_SUFFIXES))


def _plugin_package(name: str, folder: Path) -> str:
    """Make ``folder`` an importable package ``shaderplay_plugins.<name>`` (fresh: its modules
    are dropped first), so ``effect.py`` can ``from .helpers import f``."""
    import types

    if PLUGIN_PACKAGE not in sys.modules:
        root = types.ModuleType(PLUGIN_PACKAGE, "Effect plugin folders, one package each.")
        root.__path__ = []
        sys.modules[PLUGIN_PACKAGE] = root
    pkg_name = f"{PLUGIN_PACKAGE}.{name.replace('-', '_').replace('.', '_')}"
    for m in [m for m in sys.modules if m == pkg_name or m.startswith(pkg_name + ".")]:
        del sys.modules[m]
    pkg = types.ModuleType(pkg_name, f"The effect plugin folder {folder}.")
    pkg.__path__ = [str(folder)]
    pkg.__package__ = pkg_name
    pkg.__file__ = None
    sys.modules[pkg_name] = pkg
    _fresh_imports(folder)
    return pkg_name


def load_effect_class(name: str, folder: Path, class_name: str | None = None) -> type[Effect]:
    """Import ``folder/effect.py`` (fresh each call, with the folder as its package) and return
    its Effect subclass."""
    path = folder / "effect.py"
    pkg_name = _plugin_package(name, folder)
    mod_name = pkg_name + ".effect"
    try:
        spec = importlib.util.spec_from_file_location(
            mod_name, path, loader=_FreshSourceLoader(mod_name, str(path)))
        module = importlib.util.module_from_spec(spec)
        sys.modules[mod_name] = module
        spec.loader.exec_module(module)
    except BaseException as err:  # noqa: BLE001 - a plugin's bug, even SystemExit or
        # KeyboardInterrupt raised by its code, must not take the host down
        sys.modules.pop(mod_name, None)
        raise EffectError(f"effect '{name}' failed to import from "
                          f"{plugin_location(err, folder) or path}: "
                          + plugin_traceback(err, folder)) from None
    try:
        candidates = [v for k, v in vars(module).items()
                      if isinstance(v, type) and issubclass(v, Effect) and v is not Effect
                      and v.__module__ == mod_name and (class_name is None or k == class_name)]
    except BaseException as err:  # noqa: BLE001 - a metaclass whose checks raise
        raise EffectError(f"effect '{name}': {path}: its classes cannot be inspected: "
                          + plugin_traceback(err, folder)) from None
    if len(candidates) != 1:
        found = ", ".join(c.__name__ for c in candidates) or "none"
        raise EffectError(f"effect '{name}': {path} must define exactly one Effect subclass "
                          f"(found {found}).")
    cls = candidates[0]
    try:
        cls.name = name
        cls.folder = folder
        _check_class(cls, path)
    except EffectError:
        raise
    except BaseException as err:  # noqa: BLE001 - malformed declarations of any kind
        raise EffectError(f"effect '{name}' ({plugin_location(err, folder) or path}): its "
                          "declarations are malformed: "
                          + plugin_traceback(err, folder)) from None
    return cls


# --- plugin code runs guarded ------------------------------------------------------------------
# the Ctrl+C count is shaderplay.errors.INTERRUPTS: a KeyboardInterrupt raised while the count
# did not move was raised by code


def install_interrupt_counter() -> None:
    """Count real Ctrl+C presses (main thread only; the default handler's behaviour is kept)."""
    import signal

    def on_sigint(signum: int, frame: Any) -> None:
        INTERRUPTS[0] += 1
        raise KeyboardInterrupt

    try:
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            signal.signal(signal.SIGINT, on_sigint)
    except ValueError:  # not the main thread
        pass


def is_user_interrupt(err: BaseException, interrupts_before: int) -> bool:
    """The user's own Ctrl+C (pressed since ``interrupts_before = interrupt_count()``)."""
    return isinstance(err, KeyboardInterrupt) and INTERRUPTS[0] != interrupts_before


def is_plugin_fault(err: BaseException, interrupts_before: int) -> bool:
    """True for anything a plugin's code raised -- SystemExit and KeyboardInterrupt included --
    but not for the user's own Ctrl+C, nor for the host's located errors passing through."""
    return not isinstance(err, UserError) and not is_user_interrupt(err, interrupts_before)


def call_plugin(name: str, folder: Path, what: str, fn: Callable[..., Any], *args: Any) -> Any:
    """Run a plugin's ``fn`` (``__init__``, ``on_load``, ...); whatever it raises becomes one
    :class:`EffectError` located at its innermost frame in the plugin's folder."""
    before = INTERRUPTS[0]
    try:
        return fn(*args)
    except BaseException as err:  # noqa: BLE001 - see is_plugin_fault
        if not is_plugin_fault(err, before):
            raise
        where = plugin_location(err, folder) or str(folder / "effect.py")
        raise EffectError(f"effect '{name}': {what} raised at {where}: "
                          + plugin_traceback(err, folder)) from None


def plugin_location(err: BaseException, folder: Path) -> str | None:
    """``file:line`` of the innermost traceback frame inside the plugin's folder."""
    if isinstance(err, SyntaxError) and err.filename and err.lineno:
        return f"{err.filename}:{err.lineno}"
    try:
        root = folder.resolve()
        frames = [f for f in traceback.extract_tb(err.__traceback__)
                  if Path(f.filename).resolve().is_relative_to(root)]
    except (OSError, RuntimeError, ValueError):
        return None
    return f"{frames[-1].filename}:{frames[-1].lineno}" if frames else None


def plugin_traceback(err: BaseException, folder: Path) -> str:
    """The exception and the traceback frames that lie inside the plugin's folder."""
    frames = [f for f in traceback.extract_tb(err.__traceback__)
              if Path(f.filename).resolve().is_relative_to(folder.resolve())]
    if isinstance(err, SyntaxError) and err.filename:
        where = f"\n  File \"{err.filename}\", line {err.lineno}\n    {(err.text or '').rstrip()}"
        return f"SyntaxError: {err.msg}{where}"
    text = "".join(traceback.format_list(frames)).rstrip()
    return f"{type(err).__name__}: {err}" + (f"\n{text}" if text else "")


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_class(cls: type[Effect], path: Path) -> None:
    """Validate the declarations before any GL work (npe2-style manifest check)."""
    from shaderplay.effect import Program
    from shaderplay.params import Param, Schema

    problems = []
    programs, params = cls.programs, cls.params
    if not isinstance(programs, Mapping) or not all(
            isinstance(k, str) and isinstance(v, Program) for k, v in programs.items()):
        raise EffectError(f"effect '{cls.name}' ({path}): programs must be a dict of name -> "
                          f"Program(...), not {_shown(programs)}.")
    if not isinstance(params, list | tuple) or not all(isinstance(p, Param) for p in params):
        raise EffectError(f"effect '{cls.name}' ({path}): params must be a list of parameters "
                          f"(Float(...), Color(...), ...), not {_shown(params)}.")
    if not programs:
        problems.append("declares no programs")
    for pname, prog in programs.items():
        for stage, f in prog.stages().items():
            if not (path.parent / f).is_file() and not (Path(__file__).parent / "glsl" / f).is_file():
                problems.append(f"program '{pname}' {stage} shader '{f}' does not exist")
    try:
        Schema(cls.params, owner=f"effect '{cls.name}'")
    except (ValueError, TypeError) as e:
        problems.append(str(e))
    if problems:
        raise EffectError(f"effect '{cls.name}' ({path}): " + "; ".join(problems) + ".")
