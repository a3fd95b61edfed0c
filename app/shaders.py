"""GLSL preprocessing (#include, #line, defines) and compile errors mapped back to file:line.

``#include "name"`` is resolved relative to the including file, then in ``app/glsl/`` (and any
extra include dirs); each file's text is compiled once (see below); a cycle, a missing file, nesting deeper than
:data:`MAX_INCLUDE_DEPTH` or a name the OS refuses is reported at file:line with the chain of
includes. Each file gets a ``#line`` directive so the driver's line numbers map back.

The text is read the way the driver reads it: lines end at ``\n``, ``\r\n``, ``\n\r`` or
``\r`` only (a form feed, a vertical tab or U+2028 is not a line break), and comments --
``//`` to the end of the line, continued by a trailing backslash, and ``/* */`` -- are blanked
(every character but the line breaks becomes a space) *before* directives are looked for, so an
``#include`` mentioned in a comment is neither resolved nor passed on, and a comment after a
directive is allowed. What reaches the driver is that blanked text: line and column numbers are
unchanged, and no ``#include`` is left for moderngl's own resolver to trip over.

Include-once without evaluating ``#if``: an included file is wrapped in an include guard of its
own (``#ifndef SHADERPLAY_ONCE_<n>``), so the driver's preprocessor keeps the first copy that is
*active* and skips the rest. A file already included outside every ``#if`` is not inlined again;
one included only inside ``#if``/``#ifdef`` blocks so far is inlined again where it is next
included (an inactive block's copy must not be the only one).

Mesa reports the source-string number of ``#line N S`` only for syntax errors (semantic errors
say ``0:``), so we also encode the file in the line number itself: line ``S*LINE_BASE + n``.
Decoding that is driver-independent; the reported source number is used only as a fallback.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shaderplay.errors import UserError
from shaderplay.paths import GLSL_DIR  # noqa: E402

LINE_BASE = 100_000
MAX_FILE_BYTES = 2 * 1024 * 1024
#: nesting depth of #include (the longest chain of files, each including the next)
MAX_INCLUDE_DEPTH = 64
DEFAULT_VERSION = "#version 410 core"
STAGES = ("vertex", "geometry", "fragment")

#: the driver's line breaks (Mesa's glcpp: ``\r\n``, ``\n\r``, ``\r``, ``\n``)
LINE_BREAK_RE = re.compile(r"\r\n|\n\r|\r|\n")
# a comment, or a quoted name (kept: `#include "a//b"`); a // comment continues past a
# backslash-newline, an unterminated /* runs to the end of the file
_COMMENT_RE = re.compile(r'"[^"\r\n]*"|//(?:\\(?:\r\n|\n\r|\r|\n)|[^\r\n])*|/\*.*?(?:\*/|\Z)',
                         re.S)
_NOT_BREAK_RE = re.compile(r"[^\r\n]")
_HSPACE = r"[ \t\f\v]"
_INCLUDE_RE = re.compile(rf'^{_HSPACE}*#{_HSPACE}*include{_HSPACE}*(?:"([^"]*)"|<([^>]*)>)'
                         rf'{_HSPACE}*$')
_INCLUDE_START_RE = re.compile(rf"^{_HSPACE}*#{_HSPACE}*include\b")
_ANY_INCLUDE_RE = re.compile(r"#\s*include\b")
_VERSION_RE = re.compile(rf"^{_HSPACE}*#{_HSPACE}*version\b")
#: the conditional directives that open (if, ifdef, ifndef) or close (endif) a block
_COND_RE = re.compile(rf"^{_HSPACE}*#{_HSPACE}*(if|ifdef|ifndef|endif)\b")
#: the include guard's macro around an included file (``n``: its number in ``files``)
ONCE_MACRO = "SHADERPLAY_ONCE_{}"
#: the preprocessed text's limit (a file included inside many #if blocks is inlined once per block)
MAX_OUTPUT_LINES = 500_000
_DEFINE_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# driver log formats -> (source, line, message)
_LOG_FORMATS = [
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\): (?P<msg>.*)$"),          # Mesa
    re.compile(r"^(?P<src>\d+)\((?P<line>\d+)\) : (?P<msg>.*)$"),                       # NVIDIA
    re.compile(r"^(?P<kind>ERROR|WARNING): (?P<src>\d+):(?P<line>\d+): (?P<msg>.*)$"),  # AMD/Intel
]


def split_lines(text: str) -> list[str]:
    """The lines of a GLSL source as the driver counts them (a final line break ends no line)."""
    lines = LINE_BREAK_RE.split(text)
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _blank(m: re.Match) -> str:
    tok = m.group(0)
    if tok[0] == '"':
        return tok
    if "\n" not in tok and "\r" not in tok:
        return " " * len(tok)
    return _NOT_BREAK_RE.sub(" ", tok)


def strip_comments(text: str) -> str:
    """``text`` with every comment's characters, line breaks excepted, replaced by spaces."""
    if "/" not in text:
        return text
    return _COMMENT_RE.sub(_blank, text)


class ShaderError(UserError):
    """A shader source that cannot be read or preprocessed (missing include, cycle, binary)."""


@dataclass
class ShaderCompileError(ShaderError):
    """A compile or link error, located in the real file and line."""

    stage: str
    file: str | None
    line: int | None
    message: str
    source_line: str = ""
    log: str = ""
    errors: list[tuple[str | None, int | None, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        super().__init__(self.__str__())

    def location(self) -> str:
        if self.file is None:
            return f"<{self.stage}>"
        return f"{self.file}:{self.line}" if self.line else self.file

    def __str__(self) -> str:
        text = f"{self.location()}: {self.message}"
        if self.source_line:
            text += f"\n    {self.line} | {self.source_line.rstrip()}"
        more = len(self.errors) - 1
        if more > 0:
            text += f"\n    (and {more} more error{'s' if more > 1 else ''} in the {self.stage} shader)"
        return text


def display_path(path: Path) -> str:
    """A path as the user would type it: relative to the working directory when inside it."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except (ValueError, OSError, RuntimeError):  # outside the cwd; a name the OS refuses, a loop
        return str(path)


def _os_reason(e: BaseException) -> str:
    return (getattr(e, "strerror", None) or str(e) or type(e).__name__).rstrip(".")


@dataclass
class Preprocessed:
    """The full GLSL text of one stage, and the files it was made of (index = source number)."""

    text: str
    files: list[Path]

    def locate(self, src: int, line: int) -> tuple[Path | None, int]:
        """Map a driver-reported (source, line) back to (file, line in that file)."""
        if line >= LINE_BASE:
            src, line = divmod(line, LINE_BASE)
        if 0 <= src < len(self.files):
            return self.files[src], line
        return None, line


def read_source(path: Path) -> str:
    """Read a shader file as text, with a clear message for missing, huge or binary files."""
    try:
        size = path.stat().st_size
        data = path.read_bytes() if size <= MAX_FILE_BYTES else b""
    except FileNotFoundError:
        raise ShaderError(f"shader file {display_path(path)} does not exist.") from None
    except (OSError, ValueError) as e:
        raise ShaderError(f"shader file {display_path(path)} cannot be read: "
                          f"{_os_reason(e)}.") from None
    if size > MAX_FILE_BYTES:
        raise ShaderError(f"shader file {display_path(path)} is {size / 1e6:.1f} MB; shader "
                          f"files over {MAX_FILE_BYTES // (1024 * 1024)} MB are refused.")
    if b"\x00" in data:
        raise ShaderError(f"shader file {display_path(path)} is binary, not GLSL text.")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ShaderError(f"shader file {display_path(path)} is not UTF-8 text "
                          f"(byte {e.start}).") from None
    if not text.strip():
        raise ShaderError(f"shader file {display_path(path)} is empty.")
    return text


def format_defines(defines: dict[str, Any] | None) -> list[str]:
    """``#define`` lines; 0 and False are real values (emitted as 0)."""
    lines = []
    for name, value in (defines or {}).items():
        if not _DEFINE_NAME_RE.match(name):
            raise ValueError(f"invalid GLSL define name {name!r}")
        if value is None:
            lines.append(f"#define {name}")
        elif isinstance(value, bool):
            lines.append(f"#define {name} {int(value)}")
        elif isinstance(value, float):
            lines.append(f"#define {name} {value!r}")
        else:
            lines.append(f"#define {name} {value}")
    return lines


#: (path, mtime_ns, size, inode) -> a file's comment-blanked lines; every use stats the file,
#: so an edit is always seen (an effect's variants include the same noise library 14 times)
#: file -> (stat signature, blanked lines, their #if shape: :func:`_cond_shape`)
_LINES_CACHE: dict[Path, tuple[tuple[int, int, int], list[str], tuple[bool, frozenset[int]]]] = {}
#: realpath results, cleared by :func:`forget_paths` on every reload (a symlink edited)
_REAL_CACHE: dict[str, Path] = {}


def forget_paths() -> None:
    """Drop the cached path resolutions (call when files changed: reloads do)."""
    _REAL_CACHE.clear()


def _real(p: Path | str) -> Path:
    key = str(p)
    hit = _REAL_CACHE.get(key)
    if hit is None:
        hit = _REAL_CACHE[key] = Path(key).resolve()
        if len(_REAL_CACHE) > 4096:
            _REAL_CACHE.clear()
    return hit


def _blanked_lines(p: Path) -> tuple[list[str], tuple[bool, frozenset[int]]]:
    """``split_lines(strip_comments(read_source(p)))`` and its :func:`_cond_shape`, cached
    while the file is unchanged."""
    try:
        st = p.stat()
        sig = (st.st_mtime_ns, st.st_size, st.st_ino)
    except OSError:
        sig = None
    hit = _LINES_CACHE.get(p)
    if sig is not None and hit is not None and hit[0] == sig:
        return hit[1], hit[2]
    lines = split_lines(strip_comments(read_source(p)))
    shape = _cond_shape(lines)
    if sig is not None:
        if len(_LINES_CACHE) > 512:
            _LINES_CACHE.clear()
        _LINES_CACHE[p] = (sig, lines, shape)
    return lines, shape


def preprocess(path: Path, defines: dict[str, Any] | None = None,
               include_dirs: list[Path] | None = None) -> Preprocessed:
    """Resolve includes and defines of one stage's main file."""
    try:
        path = _real(path)
        dirs = [_real(d) for d in (include_dirs or [])] + [GLSL_DIR]
    except (OSError, RuntimeError, ValueError) as e:
        raise ShaderError(f"shader file {path} cannot be read: {_os_reason(e)}.") from None
    files: list[Path] = []
    index: dict[Path, int] = {}
    out: list[str] = []
    # [file, its blanked lines, next line index, chain of includers, guarded, the line indices of
    # its own classic include guard]: an explicit stack, so the nesting depth is ours to bound
    # (not Python's recursion limit)
    stack: list[list[Any]] = []
    cond = 0  # how many #if blocks the current line is inside (every open file's counted)
    unconditional: set[Path] = set()  # included outside every #if: compiled, never inlined again
    guarded_copies: set[Path] = set()  # has a copy inside an #if block (wrapped in its guard)

    def open_file(p: Path, chain: list[Path], first: bool, guarded: bool = False,
                  source: tuple[list[str], Any] | None = None) -> None:
        if p not in index:
            index[p] = len(files)
            files.append(p)
        if guarded:
            guard = ONCE_MACRO.format(index[p])
            out.append(f"#ifndef {guard}")
            out.append(f"#define {guard}")
        lines, shape = source or _blanked_lines(p)
        start = 0
        if first:
            version = DEFAULT_VERSION
            for i, ln in enumerate(lines):
                if _VERSION_RE.match(ln):
                    version, start = ln.strip(" \t\f\v"), i + 1
                    break
                if ln.strip(" \t\f\v"):
                    break
            out.append(version)
            out.extend(format_defines(defines))
        out.append(f"#line {index[p] * LINE_BASE + start + 1} {index[p]}")
        stack.append([p, lines, start, chain, guarded, shape[1]])

    open_file(path, [], first=True)
    while stack:
        frame = stack[-1]
        p, lines, i, chain, guarded, own_guard = frame
        if i >= len(lines):
            stack.pop()
            if guarded:
                out.append("#endif")  # the include guard
            if stack:  # back in the including file, at the line after the #include
                q, j = stack[-1][0], stack[-1][2]
                out.append(f"#line {index[q] * LINE_BASE + j + 1} {index[q]}")
            continue
        ln, n = lines[i], i + 1
        frame[2] = i + 1
        if "#" not in ln:  # most lines: no directive at all
            out.append(ln)
            continue
        if not _INCLUDE_START_RE.match(ln):
            c = _COND_RE.match(ln)
            if c:
                if i not in own_guard:  # a classic #ifndef X / #endif around the whole file
                    cond = cond - 1 if c.group(1) == "endif" else cond + 1
            elif _VERSION_RE.match(ln):
                raise ShaderError(f"{display_path(p)}:{n}: #version must be the first line of "
                                  "the main shader file, not inside an included file.")
            if "include" in ln and _ANY_INCLUDE_RE.search(ln):
                raise ShaderError(f"{display_path(p)}:{n}: #include must be the first thing on "
                                  "its line.")
            out.append(ln)
            continue
        m = _INCLUDE_RE.match(ln)
        name = (m.group(1) if m.group(1) is not None else m.group(2)) if m else ""
        if not name:
            raise ShaderError(f"{display_path(p)}:{n}: malformed #include: expected "
                              '#include "file" and nothing after it but a comment.')
        target = _resolve_include(name, p, n, dirs, chain)
        if target in chain or target == p:
            cycle = " -> ".join(display_path(c) for c in [*chain, p, target])
            raise ShaderError(f"{display_path(p)}:{n}: include cycle: {cycle}.")
        if target in unconditional:  # compiled already, whatever the #if blocks around
            continue
        source = _blanked_lines(target)
        if not source[1][0]:
            # opens or closes a block its includer finishes (begin/end pairs): no guard fits
            # around it, so the plain rule: its first copy, wherever that is
            if target in index:
                continue
            guard_it = False
        else:  # a copy inside an #if block may be inactive: the next copy is inlined too, and
            # every copy is wrapped in the file's guard so that only the first active one counts
            guard_it = cond > 0 or target in guarded_copies
        if cond <= 0:
            unconditional.add(target)
        elif guard_it:
            guarded_copies.add(target)
        if len(chain) + 1 >= MAX_INCLUDE_DEPTH:
            raise ShaderError(f"{display_path(p)}:{n}: #include \"{name}\" nests includes "
                              f"deeper than {MAX_INCLUDE_DEPTH} files (the chain starts at "
                              f"{display_path(path)}).")
        if len(out) > MAX_OUTPUT_LINES:
            raise ShaderError(f"{display_path(p)}:{n}: the includes expand to over "
                              f"{MAX_OUTPUT_LINES:,} lines (files included inside many #if "
                              "blocks are inlined once per block).")
        open_file(target, [*chain, p], first=False, guarded=guard_it, source=source)
    return Preprocessed("\n".join(out) + "\n", files)


_GUARD_OPEN_RE = re.compile(r"^\s*#\s*ifndef\s+([A-Za-z_]\w*)\s*$")
_GUARD_DEFINE_RE = re.compile(r"^\s*#\s*define\s+([A-Za-z_]\w*)\b")


def _cond_shape(lines: list[str]) -> tuple[bool, frozenset[int]]:
    """Whether the file's #if/#endif blocks balance, and the line indices of its classic include
    guard (the first directive ``#ifndef X``, then ``#define X``, the last directive the
    ``#endif`` closing it): inside that guard a nested #include still counts as unconditional,
    or every path through a tree of guarded libraries would be inlined again."""
    directives = [(i, ln) for i, ln in enumerate(lines) if "#" in ln and ln.lstrip().startswith("#")]
    balanced, opener = True, {}
    stack_open: list[int] = []
    for i, ln in directives:
        c = _COND_RE.match(ln)
        if not c:
            continue
        if c.group(1) == "endif":
            if not stack_open:
                balanced = False
                break
            opener[i] = stack_open.pop()
        else:
            stack_open.append(i)
    balanced = balanced and not stack_open
    own: frozenset[int] = frozenset()
    if balanced and len(directives) >= 3:
        (i0, l0), (_, l1), (il, _) = directives[0], directives[1], directives[-1]
        g, d = _GUARD_OPEN_RE.match(l0), _GUARD_DEFINE_RE.match(l1)
        if g and d and g.group(1) == d.group(1) and opener.get(il) == i0:
            own = frozenset((i0, il))
    return balanced, own


def _resolve_include(name: str, including: Path, line: int, dirs: list[Path],
                     chain: list[Path]) -> Path:
    bases = list(dict.fromkeys([including.parent, *dirs]))
    for base in bases:
        try:
            cand = _real(base / name)
            if cand.is_file():
                return cand
        except (OSError, RuntimeError, ValueError) as e:  # name too long, symlink loop, NUL
            where = f"{display_path(including)}:{line}"  # only for the message: two resolves
            raise ShaderError(f"{where}: #include \"{name[:80]}{'...' if len(name) > 80 else ''}"
                              f"\" cannot be opened: {_os_reason(e)}.") from None
    where = f"{display_path(including)}:{line}"
    via = "".join(f" (included from {display_path(c)})" for c in reversed(chain))
    searched = ", ".join(display_path(d) for d in bases)
    raise ShaderError(f"{where}: #include \"{name}\" not found{via}; searched {searched}.")


@dataclass
class ProgramBuild:
    """A linked program and every file it was made from (what hot reload watches)."""

    program: Any
    files: list[Path]
    sources: dict[str, Preprocessed]


def build_program(ctx: Any, stages: dict[str, Path], defines: dict[str, Any] | None = None,
                  include_dirs: list[Path] | None = None,
                  varyings: tuple[str, ...] = ()) -> ProgramBuild:
    """Preprocess, compile and link; raise :class:`ShaderCompileError` located at file:line."""
    import moderngl

    sources = {s: preprocess(p, defines, include_dirs) for s, p in stages.items() if p}
    kwargs = {f"{s}_shader": src.text for s, src in sources.items()}
    if varyings:
        kwargs["varyings"] = varyings
    from shaderplay.glnames import gl_name_mark, release_failed_program

    # moderngl 5.13 leaks the program and shaders of a failed link; they are found by GL-name
    # watermarks, which is only safe where names are never reused: Mesa's allocator.
    mark = gl_name_mark() if _names_monotonic(ctx) else None
    try:
        if "compute" in sources:
            prog = ctx.compute_shader(sources["compute"].text)
        else:
            prog = ctx.program(**kwargs)
    except moderngl.Error as e:
        release_failed_program(mark)
        raise parse_error(str(e), sources) from None
    except KeyError as e:  # moderngl's own #include resolver: preprocess() leaves none to find
        release_failed_program(mark)
        files = " + ".join(display_path(s.files[0]) for s in sources.values() if s.files)
        raise ShaderCompileError("link", files or None, None,
                                 f"unresolved include {e.args[0] if e.args else ''}") from None
    files: list[Path] = []
    for src in sources.values():
        files.extend(f for f in src.files if f not in files)
    return ProgramBuild(prog, files, sources)


_MONOTONIC: dict[int, bool] = {}


def _names_monotonic(ctx: Any) -> bool:
    if id(ctx) not in _MONOTONIC:
        _MONOTONIC[id(ctx)] = "Mesa" in str(ctx.info.get("GL_VERSION", ""))
    return _MONOTONIC[id(ctx)]


def parse_error(text: str, sources: dict[str, Preprocessed]) -> ShaderCompileError:
    """Turn moderngl's compile/link message into a located error."""
    stage = "link"
    first: ShaderCompileError | None = None
    errors: list[tuple[str | None, int | None, str]] = []
    for raw in text.splitlines():
        ln = raw.strip()
        header = re.match(r"^(vertex|fragment|geometry|tess_control|tess_evaluation|compute)_shader$", ln)
        if header:
            stage = header.group(1)
            continue
        for fmt in _LOG_FORMATS:
            m = fmt.match(ln)
            if m:
                src = sources.get(stage)
                file, line = (src.locate(int(m.group("src")), int(m.group("line")))
                              if src else (None, int(m.group("line"))))
                msg = m.group("msg")
                if "kind" in m.groupdict():
                    msg = f"{m.group('kind').lower()}: {msg}"
                errors.append((display_path(file) if file else None, line, msg))
                if first is None and "warning" not in msg[:12].lower():
                    first = ShaderCompileError(stage, display_path(file) if file else None, line,
                                               msg, _source_line(file, line), text)
                break
    if first is None:
        body = [ln.strip() for ln in text.splitlines()
                if ln.strip() and not set(ln.strip()) <= {"="}
                and not ln.startswith("GLSL") and ln.strip() != "Program"]
        msg = body[-1] if body else text.strip()
        files = [display_path(p) for s in sources.values() for p in s.files[:1]]
        return ShaderCompileError("link", " + ".join(files) or None, None,
                                  f"link error: {msg}", "", text, [(None, None, msg)])
    first.errors = errors
    return first


def _source_line(file: Path | None, line: int | None) -> str:
    if file is None or not line:
        return ""
    try:
        lines = split_lines(file.read_bytes().decode("utf-8", errors="replace"))
    except (OSError, ValueError):
        return ""
    return lines[line - 1] if 0 < line <= len(lines) else ""
