"""Property tests of the preprocessor against the driver itself: random comments (with
``#include`` text, form feeds, vertical tabs, U+2028/U+2029/NEL in them), includes with
trailing comments, block comments spanning lines, backslash-continued ``//`` comments and every
line ending the driver knows (``\\n``, ``\\r\\n``, ``\\r``, ``\\n\\r``), mixed. One line of one
file holds an undeclared identifier; Mesa's compile error, mapped back by the preprocessor, must
name that file and that line -- where the line is counted by an independent reference model of
the driver's line breaks, so a disagreement between the preprocessor and the driver fails."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shaderplay.shaders import ShaderCompileError, ShaderError, build_program, preprocess

SETTINGS = settings(max_examples=40, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])

BREAKS = st.sampled_from(["\n", "\r\n", "\r", "\n\r"])
# what a comment may hold: text that looks like directives/comments, and characters that are
# line breaks for Python but not for GLSL
COMMENT_TEXT = st.lists(st.sampled_from([
    "x", " ", "\t", "#include \"missing.glsl\"", "#include <nope>", "# include \"x\"", "//",
    "/*", "*", "/", "\"", "\f", "\v", "\u2028", "\u2029", "\x85", "\x1c", "é", "€", "#version 1",
    "\\ ", "#line 1 2",
]), max_size=6).map("".join)
VERT = "#version 410 core\nin vec3 in_position;\nvoid main() { gl_Position = vec4(in_position, 1.0); }\n"


def driver_line_breaks(text: str) -> int:
    """Reference model, written apart from the preprocessor: \\r\\n and \\n\\r are one break."""
    n, i = 0, 0
    while i < len(text):
        c = text[i]
        if c in "\r\n":
            n += 1
            i += 2 if text[i + 1:i + 2] in ("\r", "\n") and text[i + 1] != c else 1
        else:
            i += 1
    return n


@st.composite
def piece(draw, uid: list[int], includes: list[str]):
    """One chunk of source, as a list of lines (joined later with random breaks)."""
    uid[0] += 1
    g = f"float g{uid[0]} = 1.0;"
    kinds = ["code", "blank", "line_comment", "trailing", "block1", "blockN", "continued"]
    if includes:
        kinds.append("include")
    kind = draw(st.sampled_from(kinds))
    c = draw(COMMENT_TEXT).replace("*/", "* /").rstrip("\\")
    if kind == "code":
        return [g]
    if kind == "blank":
        return [draw(st.sampled_from(["", "  ", "\t", "\f", " \v "]))]
    if kind == "line_comment":
        return ["// " + c]
    if kind == "trailing":
        return [g + " // " + c]
    if kind == "block1":
        return ["/* " + c + " */ " + g]
    if kind == "blockN":
        return ["/* " + c, draw(COMMENT_TEXT).replace("*/", "* /"), c + " */ " + g]
    if kind == "continued":  # the next line is still the comment
        return ["// " + c + " \\", "float not_code = ;"]
    name = includes.pop(0)
    tail = draw(st.sampled_from(["", " // " + c, " /* " + c + " */", "\t/* a */ // b"]))
    return [f'#include "{name}"' + tail]


def assemble(draw, lines: list[str]) -> str:
    return "".join(ln + draw(BREAKS) for ln in lines)


@st.composite
def shader_set(draw):
    """(files: name -> text, error file name, error line)."""
    uid = [0]
    n_inc = draw(st.integers(0, 3))
    inc_names = [f"inc{i}.glsl" for i in range(n_inc)]
    err_file = draw(st.sampled_from(["main.frag", *inc_names]))
    files: dict[str, list[list[str]]] = {}   # name -> pieces (each a list of lines)
    included: set[str] = set()
    for k, name in enumerate(inc_names):    # include k may include k+1 (nesting)
        pending = [inc_names[k + 1]] if k + 1 < n_inc and draw(st.booleans()) else []
        included.update(pending)
        pieces = [draw(piece(uid, pending)) for _ in range(draw(st.integers(0, 5)))]
        pieces += [[f'#include "{p}"'] for p in pending]
        pieces.insert(draw(st.integers(0, len(pieces))), [f"float in_{k} = 1.0;"])  # not empty
        files[name] = pieces
    pending = [n for n in inc_names if n not in included]
    # comments before #version (they are dropped with it)
    lead = [draw(piece(uid, [])) for _ in range(draw(st.integers(0, 3)))]
    main = [pc for pc in lead if not any("float" in ln for ln in pc)]
    main.append(["#version 410 core" + draw(st.sampled_from(["", " // v", " /* v */"]))])
    first = len(main)
    while pending or (len(main) < 30 and draw(st.integers(0, 3))):
        main.append(draw(piece(uid, pending)))
    main += [["out vec4 frag;", "void main() { frag = vec4(1.0); }"]]
    files["main.frag"] = main
    pieces = files[err_file]
    at = draw(st.integers(first if err_file == "main.frag" else 0, len(pieces)))
    pieces.insert(at, ["float err_here = undefined_identifier_xyz;"])
    texts = {name: assemble(draw, [ln for pc in pcs for ln in pc]) for name, pcs in files.items()}
    text = texts[err_file]
    return texts, err_file, driver_line_breaks(text[:text.index("float err_here")]) + 1


@pytest.fixture(scope="module")
def ctx():
    from shaderplay.headless import get_context
    return get_context()


@SETTINGS
@given(shader_set())
def test_error_lines_match_the_driver(ctx, tmp_path_factory, case):
    """Slow on purpose (~6 s): 40 generated include trees, each compiled by the driver (the
    line the driver reports is the truth the preprocessor's mapping is checked against)."""
    texts, err_file, err_line = case
    d = tmp_path_factory.mktemp("pp")
    for name, text in texts.items():
        (d / name).write_bytes(text.encode("utf-8"))
    (d / "v.vert").write_text(VERT)
    with pytest.raises(ShaderCompileError) as e:
        build_program(ctx, {"vertex": d / "v.vert", "fragment": d / "main.frag"})
    err = e.value
    assert "undefined_identifier_xyz" in err.message, str(err)
    assert (Path(err.file).name, err.line) == (err_file, err_line), str(err)
    assert "undefined_identifier_xyz" in err.source_line


@SETTINGS
@given(shader_set())
def test_without_the_error_every_shader_compiles(ctx, tmp_path_factory, case):
    """Slow on purpose (~6 s): the same 40 generated trees without their error, each compiled
    and linked by the driver."""
    texts, err_file, _ = case
    texts = dict(texts)
    texts[err_file] = texts[err_file].replace("float err_here = undefined_identifier_xyz;", "")
    d = tmp_path_factory.mktemp("pp")
    for name, text in texts.items():
        (d / name).write_bytes(text.encode("utf-8"))
    (d / "v.vert").write_text(VERT)
    build = build_program(ctx, {"vertex": d / "v.vert", "fragment": d / "main.frag"})
    try:
        assert {p.name for p in build.files} == {*texts, "v.vert"}
    finally:
        build.program.release()


# --- the cases of issue 14, one by one --------------------------------------------------------
def _write(d: Path, name: str, text: str) -> Path:
    p = d / name
    p.write_text(text, newline="")
    return p


def _build(ctx, d: Path, frag: str):
    _write(d, "v.vert", VERT)
    return build_program(ctx, {"vertex": d / "v.vert", "fragment": _write(d, "f.frag", frag)})


@pytest.mark.parametrize("frag", [
    '#version 410 core\n// #include "nope.glsl"\nout vec4 f;\nvoid main() { f = vec4(1); }\n',
    '#version 410 core\n/*\n#include "nope.glsl"\n*/\nout vec4 f;\nvoid main() { f = vec4(1); }\n',
    '#version 410 core\n#include "lib.glsl" // the helpers\nout vec4 f;\nvoid main() { f = vec4(one()); }\n',
    '#version 410 core\n#include "lib.glsl" /* the helpers\n  continue here */\nout vec4 f;\n'
    'void main() { f = vec4(one()); }\n',
    '/* licence\n   #version 100 */\n#version 410 core\nout vec4 f;\nvoid main() { f = vec4(1); }\n',
    '#version 410 core\n// form\ffeed \u2028 line sep\nout vec4 f;\nvoid main() { f = vec4(1); }\n',
])
def test_include_and_comment_cases_compile(ctx, tmp_path, frag):
    _write(tmp_path, "lib.glsl", "float one() { return 1.0; }\n")
    _build(ctx, tmp_path, frag).program.release()


def test_form_feed_in_comment_does_not_shift_lines(ctx, tmp_path):
    with pytest.raises(ShaderCompileError) as e:
        _build(ctx, tmp_path, "#version 410 core\n// a\fb\u2028c\nout vec4 f;\n"
               "void main() { f = vec4(nope); }\n")
    assert e.value.line == 4 and "nope" in e.value.source_line


def test_deep_include_chain_is_a_located_error(tmp_path):
    n = 1100
    for i in range(n):
        _write(tmp_path, f"i{i}.glsl", f'#include "i{i + 1}.glsl"\n' if i + 1 < n else "float x;\n")
    main = _write(tmp_path, "f.frag", '#version 410 core\n#include "i0.glsl"\n')
    with pytest.raises(ShaderError, match=r"i\d+\.glsl:1: #include \"i\d+\.glsl\" nests includes "
                                          r"deeper than 64 files"):
        preprocess(main)


def test_include_name_the_os_refuses_is_a_located_error(tmp_path):
    main = _write(tmp_path, "f.frag", '#version 410 core\n\n#include "' + "n" * 300 + '.glsl"\n')
    with pytest.raises(ShaderError, match=r"f\.frag:3: #include \"n+\.\.\.\" cannot be opened: "
                                          r"File name too long"):
        preprocess(main)


@pytest.mark.parametrize("line,needle", [
    ('float a; #include "lib.glsl"', "#include must be the first thing on its line"),
    ('#include "lib.glsl" float a;', "malformed #include"),
    ("#include lib.glsl", "malformed #include"),
])
def test_misplaced_include_is_located(tmp_path, line, needle):
    _write(tmp_path, "lib.glsl", "float one() { return 1.0; }\n")
    main = _write(tmp_path, "f.frag", f"#version 410 core\n{line}\n")
    with pytest.raises(ShaderError, match=rf"f\.frag:2: {needle}"):
        preprocess(main)


def test_include_symlink_loop_is_a_located_error(tmp_path):
    (tmp_path / "loop.glsl").symlink_to(tmp_path / "loop.glsl")
    main = _write(tmp_path, "f.frag", '#version 410 core\n#include "loop.glsl"\n')
    with pytest.raises(ShaderError, match=r"f\.frag:2: #include \"loop\.glsl\""):
        preprocess(main)
