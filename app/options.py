"""What a render request is made of, parsed and checked before any GL work: the options that
``render``, ``watch`` and the window share (below all three, so none imports another)."""

from __future__ import annotations

from pathlib import Path

from shaderplay.errors import UserError

DEFAULT_EFFECT = "brick"


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise UserError(f"--size {text!r} is not WxH (for example 512x512).") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise UserError(f"--size {text!r}: width and height must be between 1 and 8192.")
    return w, h


def parse_msaa(value: object) -> int:
    """``--msaa N``: samples per pixel of the output target, 0 or 1 (off), 2, 4, 8 or 16."""
    try:
        n = int(str(value))
    except ValueError:
        n = -1
    if n not in (0, 1, 2, 4, 8, 16):
        raise UserError(f"--msaa {value!r} must be 0 or 1 (off), 2, 4, 8 or 16 samples per "
                        "pixel.")
    return n


def output_path(out: Path | None, effect: str) -> Path:
    """``--out`` (default EFFECT.png), checked before any rendering is done."""
    out = Path(out or f"{effect}.png")
    if out.suffix.lower() != ".png":
        raise UserError(f"--out {out} must end in .png.")
    check_name_length(out, "--out")
    if not (out.parent if str(out.parent) else Path(".")).is_dir():
        raise UserError(f"cannot write {out}: folder {out.parent} does not exist.")
    return out


#: the longest file name (one path component) Linux, macOS and Windows file systems take
NAME_MAX = 255


def check_name_length(path: Path, what: str) -> None:
    """Refuse a path with a component the file system would refuse (before any work is done)."""
    for part in Path(path).parts:
        if len(part.encode("utf-8", "surrogateescape")) > NAME_MAX:
            short = part if len(part) <= 60 else f"{part[:40]}... ({len(part)} characters)"
            raise UserError(f"{what}: the file name {short} is longer than the {NAME_MAX} bytes "
                            "a file system allows.")


def resolve_values(registry, effect: str, params: list[str], preset: str | None) -> dict:
    """Preset values, then --param on top; everything validated against the schema."""
    from shaderplay.params import Schema

    cls = registry.load(effect)
    schema = Schema(cls.params, owner=f"effect '{effect}'")
    values = schema.defaults()
    if preset:
        from shaderplay.presets import find_preset, read_preset

        folder = registry.entry(effect).folder
        values.update(read_preset(find_preset(effect, folder, preset), effect, schema, folder))
    values.update(schema.parse_assignments(params))
    return values


def parse_shard(text: str | None) -> tuple[int, int] | None:
    """``--shard I/N`` (1 <= I <= N) as (I, N); None when not given."""
    if text is None:
        return None
    try:
        i, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise UserError(f"--shard {text!r} is not I/N (for example 2/4: the second of four "
                        "parts).") from None
    if not 1 <= i <= n:
        raise UserError(f"--shard {text!r}: I must be between 1 and N ({n}).")
    return i, n


def parse_jobs(n: int | None) -> int:
    """``--jobs N`` (local processes), at least 1."""
    if n is None:
        return 1
    if n < 1 or n > 256:
        raise UserError(f"--jobs {n}: the number of processes must be between 1 and 256.")
    return n


def parse_time(text: str) -> float:
    """``--time SECONDS``: a finite number (argparse type; NaN or infinity drew empty or
    broken frames with exit 0)."""
    import argparse
    import math

    try:
        t = float(text)
    except ValueError:
        t = math.nan
    if not math.isfinite(t) or abs(t) > 3.4e38:  # the shader's float: 1e39 is infinity there
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number of seconds")
    return t
