"""JSON presets: only the values that differ from the defaults, validated on load, written
atomically (temporary file + rename) so a crash never leaves half a preset.

Format (schema version 1)::

    {"effect": "brick", "schema": 1, "values": {"brick_color": [0.6, 0.2, 0.1]}}

Built-in presets live in ``effects/<name>/presets/``; a user's in
``$XDG_CONFIG_HOME/shaderplay/presets/<effect>/`` (``~/.config/...`` by default). A user preset
of the same name shadows the built-in one.
"""

from __future__ import annotations

import json
import os
import re
import tempfile
import time
from pathlib import Path
from typing import Any

from shaderplay.errors import ParamError, PresetError
from shaderplay.logs import log
from shaderplay.params import Schema

SCHEMA_VERSION = 1
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9 _.-]{0,63}$")


def user_preset_dir(effect: str) -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "shaderplay" / "presets" / effect


def builtin_preset_dir(folder: Path) -> Path:
    return Path(folder) / "presets"


def list_presets(effect: str, folder: Path) -> dict[str, Path]:
    """Preset name -> file, built-ins first, user presets shadowing them."""
    out: dict[str, Path] = {}
    for d in (builtin_preset_dir(folder), user_preset_dir(effect)):
        try:
            found = sorted(d.glob("*.json")) if d.is_dir() else []
        except OSError:
            continue
        for p in found:
            if not _usable_name(p.stem) or not p.is_file():
                # a name that is not UTF-8 (imgui cannot show it), a symlink loop, a dangling
                # link, a folder: not a preset anyone can load
                log.warning("ignoring %r in %s: not a readable preset file with a UTF-8 name",
                            p.name, d)
                continue
            out[p.stem] = p
    return out


def _usable_name(name: str) -> bool:
    try:
        name.encode("utf-8")
    except UnicodeEncodeError:  # undecodable bytes of the file name (surrogate escapes)
        return False
    return True


def find_preset(effect: str, folder: Path, name: str) -> Path:
    """A preset by name, or a path to a preset file."""
    presets = list_presets(effect, folder)
    if name in presets:
        found, builtin = presets[name], builtin_preset_dir(folder) / f"{name}.json"
        if found != builtin and builtin.is_file():  # the same name on another machine draws
            log.warning("preset '%s' is the user's %s, in place of the effect's built-in one "
                        "(%s); rename it to use the built-in", name, found, builtin)
        return found
    try:
        p = Path(name).expanduser()
        if p.suffix == ".json" and p.is_file():
            return p
    except (OSError, RuntimeError) as e:  # a name too long, a symlink loop
        short = name if len(name) <= 100 else f"{name[:60]}... ({len(name)} characters)"
        raise PresetError(f"preset file {short} cannot be read: "
                          f"{getattr(e, 'strerror', None) or e}.") from None
    known = ", ".join(presets) or "(none)"
    raise PresetError(f"effect '{effect}' has no preset '{name}'; its presets are: {known}.")


def read_preset(path: Path, effect: str, schema: Schema,
                folder: Path | None = None) -> dict[str, Any]:
    """Parse and validate a preset file: every unknown key and bad value is named. ``folder``:
    the effect's folder, whose own presets/ are its presets whatever effect they name."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise PresetError(f"preset file {path} does not exist.") from None
    except (OSError, UnicodeDecodeError) as e:
        raise PresetError(f"preset file {path} cannot be read: {e}.") from None
    data = parse_preset_json(text, path)
    if not isinstance(data, dict) or not isinstance(data.get("values", {}), dict):
        raise PresetError(f"preset file {path} must be a JSON object with a \"values\" object.")
    if data.get("effect") not in (None, effect) and not _shipped_with(path, folder):
        raise PresetError(f"preset file {path} is for effect '{data.get('effect')}', "
                          f"not '{effect}'.")
    version = data.get("schema", SCHEMA_VERSION)
    if type(version) is not int or version != SCHEMA_VERSION:  # true == 1 is not a version
        raise PresetError(f"preset file {path} has schema version {version!r}; this shaderplay "
                          f"reads version {SCHEMA_VERSION}.")
    values = data.get("values", {})
    problems = []
    out = {}
    for key, v in values.items():
        if key not in schema:
            problems.append(f"unknown parameter '{key}'")
            continue
        try:
            out[key] = schema[key].validate(v)
        except ParamError as e:
            problems.append(str(e))
    if problems:
        raise PresetError(f"preset file {path} has invalid values: " +
                          "; ".join(p.rstrip(".") for p in problems) +
                          f". The parameters of '{effect}' are: {', '.join(schema.params)}.")
    return out


def _shipped_with(path: Path, folder: Path | None) -> bool:
    """The preset lies in the ``presets/`` folder of the effect's own folder: a copied effect
    (``cp -r effects/brick fx/brick2``) keeps its presets, which still say ``"effect":
    "brick"``; their values are checked against the copy's parameters all the same."""
    if folder is None:
        return False
    try:
        return Path(path).resolve().parent == Path(folder).resolve() / "presets"
    except (OSError, RuntimeError):
        return False


#: deepest nesting of arrays/objects a preset may have (a real one has 3: {values: {id: [..]}})
MAX_NESTING = 32
#: longest integer literal (Python refuses to convert more than 4,300 digits, by design)
MAX_INT_DIGITS = 40
_NEST_RE = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')
_DIGITS_RE = re.compile(rf"\d{{{MAX_INT_DIGITS + 1}}}")
_LONG_INT_RE = re.compile(rf'"(?:[^"\\]|\\.)*"|(?<![.\deE+-])-?\d{{{MAX_INT_DIGITS + 1},}}(?![.\deE])')


def parse_preset_json(text: str, path: Path | str) -> Any:
    """``json.loads`` with the limits a preset needs, each failure one message naming the file:
    nesting deeper than :data:`MAX_NESTING` (json would hit the recursion limit), integers of
    more than :data:`MAX_INT_DIGITS` digits (Python's int conversion refuses thousands of
    digits with a ValueError), and NaN/Infinity (not JSON)."""
    if text.count("[") + text.count("{") > MAX_NESTING:  # cheap test first: real presets pass
        depth = deepest = 0
        for m in _NEST_RE.finditer(text):
            c = m.group(0)
            if c in "[{":
                depth += 1
                deepest = max(deepest, depth)
                if deepest > MAX_NESTING:
                    raise PresetError(f"preset file {path} nests arrays/objects more than "
                                      f"{MAX_NESTING} levels deep.")
            elif c in "]}":
                depth -= 1
    if _DIGITS_RE.search(text):  # cheap test first (digits inside strings are fine)
        for m in _LONG_INT_RE.finditer(text):
            if m.group(0)[0] != '"':
                raise PresetError(f"preset file {path} holds a number of {len(m.group(0))} "
                                  f"digits; numbers of more than {MAX_INT_DIGITS} digits are "
                                  "refused.")

    def no_constant(name: str) -> Any:
        raise ValueError(f"{name} is not a JSON number")

    try:
        return json.loads(text, parse_constant=no_constant)
    except json.JSONDecodeError as e:
        raise PresetError(f"preset file {path} is not valid JSON: {e.msg} at line {e.lineno}, "
                          f"column {e.colno}.") from None
    except (ValueError, RecursionError) as e:  # the limits above should leave none of these
        raise PresetError(f"preset file {path} is not a valid preset: {e}.") from None


def plain_values(schema: Schema, values: dict[str, Any]) -> dict[str, Any]:
    """The values that differ from the defaults, as JSON types (vectors and colours as lists)."""
    diff = schema.diff_from_defaults(values)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in diff.items()}


def preset_json(effect: str, schema: Schema, values: dict[str, Any]) -> str:
    return json.dumps({"effect": effect, "schema": SCHEMA_VERSION,
                       "values": plain_values(schema, values)},
                      indent=2, sort_keys=False) + "\n"


def write_preset(path: Path, effect: str, schema: Schema, values: dict[str, Any]) -> Path:
    """Write atomically: a temporary file in the same folder, fsync, then rename.

    The temporary is named ``.<stem>.<pid>.<random>.tmp``; a process killed mid-save leaves
    one behind, and every later save into the folder removes those of processes that no longer
    run (and any older than an hour), so leftovers never pile up."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = preset_json(effect, schema, values)
    remove_stale_temporaries(path.parent)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.{os.getpid()}.", suffix=TMP_SUFFIX,
                               dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)
    return path


TMP_SUFFIX = ".tmp"
#: a temporary this old is stale even if its process id is in use again
STALE_AFTER_S = 3600
_TMP_RE = re.compile(r"^\..*\.(\d+)\.[A-Za-z0-9_]+\.tmp$")


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Delete the save temporaries in ``folder`` whose writer is gone; returns them."""
    removed = []
    try:
        names = os.listdir(folder)
    except OSError:
        return removed
    now = time.time()
    for name in names:
        m = _TMP_RE.match(name)
        if not m:
            continue
        p = Path(folder) / name
        try:
            old = now - p.stat().st_mtime > STALE_AFTER_S
            if old or not _pid_alive(int(m.group(1))):
                p.unlink()
                removed.append(p)
        except OSError:
            continue
    return removed


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True
    return True


def _fsync_dir(folder: Path) -> None:
    """Make the rename itself durable (best effort: not every platform opens folders)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def check_name(name: str) -> str:
    """A preset name that is safe as a file name."""
    if not _NAME_RE.match(name or ""):
        raise PresetError(f"preset name {name!r} must be 1-64 letters, digits, spaces, '.', "
                          "'_' or '-', starting with a letter or digit.")
    return name


def is_user_preset(effect: str, path: Path) -> bool:
    """True if ``path`` lives in the user's preset folder of ``effect`` (editable)."""
    try:
        return Path(path).resolve().parent == user_preset_dir(effect).resolve()
    except (OSError, RuntimeError):  # a symlink loop (RuntimeError before Python 3.13)
        return False


def save_user_preset(effect: str, name: str, schema: Schema, values: dict[str, Any]) -> Path:
    """Write ``name`` into the user's preset folder (atomic); returns the file."""
    check_name(name)
    return write_preset(user_preset_dir(effect) / f"{name}.json", effect, schema, values)


def rename_preset(effect: str, old: str, new: str) -> Path:
    """Rename a user preset (atomic rename); built-in presets cannot be renamed."""
    check_name(new)
    src = user_preset_dir(effect) / f"{old}.json"
    dst = user_preset_dir(effect) / f"{new}.json"
    if not src.is_file():
        raise PresetError(f"'{old}' is not a user preset of '{effect}' (built-in presets are "
                          "read-only: save a copy under a new name instead).")
    if dst.exists() and dst != src:
        raise PresetError(f"a user preset named '{new}' already exists.")
    try:
        os.replace(src, dst)
    except OSError as e:
        raise PresetError(f"cannot rename preset '{old}': {e.strerror or e}.") from None
    return dst


def delete_preset(effect: str, name: str) -> None:
    """Delete a user preset; built-in presets cannot be deleted."""
    p = user_preset_dir(effect) / f"{name}.json"
    if not p.is_file():
        raise PresetError(f"'{name}' is not a user preset of '{effect}' (built-in presets are "
                          "read-only).")
    try:
        p.unlink()
    except OSError as e:
        raise PresetError(f"cannot delete preset '{name}': {e.strerror or e}.") from None
