"""The preprocessor and compile errors located at the real file:line (also in includes)."""

from __future__ import annotations

from pathlib import Path

import pytest
from shaderplay.shaders import (
    LINE_BASE,
    ShaderCompileError,
    ShaderError,
    build_program,
    format_defines,
    parse_error,
    preprocess,
)

VERT = """#version 410 core
in vec3 in_position;
void main() { gl_Position = vec4(in_position, 1.0); }
"""


def write(d: Path, name: str, text: str) -> Path:
    p = d / name
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text)
    return p


def test_includes_resolve_once_and_keep_version_first(tmp_path):
    write(tmp_path, "a.glsl", "#ifndef A\n#define A\nfloat a() { return 1.0; }\n#endif\n")
    write(tmp_path, "b.glsl", '#include "a.glsl"\nfloat b() { return a(); }\n')
    main = write(tmp_path, "m.frag", '#version 410 core\n#include "a.glsl"\n#include "b.glsl"\n'
                 "out vec4 f;\nvoid main() { f = vec4(b()); }\n")
    pp = preprocess(main, {"FOO": 0, "BAR": False, "BAZ": 1.5})
    lines = pp.text.splitlines()
    assert lines[0] == "#version 410 core"
    assert "#define FOO 0" in lines and "#define BAR 0" in lines and "#define BAZ 1.5" in lines
    assert pp.text.count("float a()") == 1
    assert [p.name for p in pp.files] == ["m.frag", "a.glsl", "b.glsl"]


FULLSCREEN_VERT = """#version 410 core
void main() { gl_Position = vec4(vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0, 0.0, 1.0); }
"""


def _draw_value(frag: Path, defines: dict | None = None) -> int:
    """The red byte a full-screen draw of ``frag`` writes (after the real preprocessor)."""
    ctx = _ctx()
    v = frag.parent / "fullscreen.vert"
    v.write_text(FULLSCREEN_VERT)
    build = build_program(ctx, {"vertex": v, "fragment": frag}, defines)
    fbo = ctx.simple_framebuffer((4, 4))
    try:
        fbo.use()
        fbo.clear()
        vao = ctx.vertex_array(build.program, [])
        vao.render(vertices=3)
        value = fbo.read(components=1)[5]
        vao.release()
        return value
    finally:
        build.program.release()
        fbo.release()


LIB = "float lib_value() { return 0.25; }\n"  # no include guard of its own


@pytest.mark.parametrize("before", [
    "#if 0\n#include \"lib.glsl\"\n#endif\n",             # an inactive copy first
    "#ifdef NEVER_DEFINED\n#include \"lib.glsl\"\n#endif\n",
    "#if 1\n#include \"lib.glsl\"\n#endif\n",             # an active one: no redefinition
    "#ifdef USE_LIB\n#include \"lib.glsl\"\n#else\n#endif\n",  # active through a define
])
def test_an_include_inside_an_if_block_neither_hides_nor_doubles_a_later_one(tmp_path, before):
    """Before: the copy inside the (inactive) block counted as "included", so the later
    unconditional #include was dropped and lib_value() was undefined."""
    write(tmp_path, "lib.glsl", LIB)
    main = write(tmp_path, "m.frag", "#version 410 core\n" + before + '#include "lib.glsl"\n'
                 "out vec4 f;\nvoid main() { f = vec4(lib_value()); }\n")
    assert _draw_value(main, {"USE_LIB": 1}) == 64  # 0.25 of 255


def test_a_library_included_inside_an_inactive_block_of_another_still_arrives(tmp_path):
    write(tmp_path, "lib.glsl", LIB)
    write(tmp_path, "b.glsl", '#ifdef NEVER_DEFINED\n#include "lib.glsl"\n#endif\n'
          "float b_value() { return 0.5; }\n")
    main = write(tmp_path, "m.frag", '#version 410 core\n#include "b.glsl"\n#include "lib.glsl"\n'
                 "out vec4 f;\nvoid main() { f = vec4(lib_value() + b_value()); }\n")
    assert _draw_value(main) == 191  # 0.75 of 255
    pp = preprocess(main)
    assert [p.name for p in pp.files] == ["m.frag", "b.glsl", "lib.glsl"]  # each listed once
    # unconditional includes are still inlined once
    twice = write(tmp_path, "t.frag", '#version 410 core\n#include "lib.glsl"\n'
                  '#include "lib.glsl"\nout vec4 f;\nvoid main() { f = vec4(lib_value()); }\n')
    assert preprocess(twice).text.count("float lib_value()") == 1
    assert _draw_value(twice) == 64


def test_an_error_in_a_library_included_in_a_block_points_at_the_library(tmp_path):
    write(tmp_path, "lib.glsl", "float lib_value() {\n    return undefined_thing;\n}\n")
    main = write(tmp_path, "m.frag", '#version 410 core\n#if 1\n#include "lib.glsl"\n#endif\n'
                 "out vec4 f;\nvoid main() { f = vec4(lib_value()); }\n")
    with pytest.raises(ShaderCompileError) as e:
        _draw_value(main)
    assert Path(e.value.file).name == "lib.glsl" and e.value.line == 2


def test_begin_and_end_files_still_pair_up(tmp_path):
    """A file that opens a block its includer's next include closes (begin/end pairs) is not
    wrapped in a guard (the guard's #endif would close the user's #ifdef early)."""
    write(tmp_path, "begin.glsl", "#ifdef FEATURE\n")
    write(tmp_path, "util.glsl", "float feature_only() { return 0.5; }\n")
    write(tmp_path, "end.glsl", "#endif\n")
    # without FEATURE, util.glsl must be left out: main defines the same function then
    main = write(tmp_path, "m.frag", '#version 410 core\n#include "begin.glsl"\n'
                 '#include "util.glsl"\n#include "end.glsl"\n'
                 "#ifndef FEATURE\nfloat feature_only() { return 0.25; }\n#endif\n"
                 "out vec4 f;\nvoid main() { f = vec4(feature_only()); }\n")
    assert _draw_value(main, {"FEATURE": 1}) == 128
    assert _draw_value(main) == 64


def test_a_tree_of_guarded_libraries_is_inlined_once_each(tmp_path, monkeypatch):
    """Classic #ifndef X / #define X / #endif libraries, 16 levels deep, two includes each: a
    file inside its own guard counts as unconditional, so each library appears once (counting
    every #include inside an #if as conditional made 2^16 copies). The work is bounded by
    counting the files the preprocessor opens (stopped early past the bound), not by a clock."""
    import shaderplay.shaders as shaders_mod

    opened: list[Path] = []
    real_lines = shaders_mod._blanked_lines

    def counted(p, *a, **k):
        opened.append(p)
        if len(opened) > 4 * 2 * 16 + 1:
            raise AssertionError(f"{len(opened)} files opened for 33 libraries: copies again")
        return real_lines(p, *a, **k)

    monkeypatch.setattr(shaders_mod, "_blanked_lines", counted)
    depth = 16
    for k in range(depth):
        inc = "" if k == depth - 1 else f'#include "l{k + 1}a.glsl"\n#include "l{k + 1}b.glsl"\n'
        for side in "ab":
            g = f"L{k}{side.upper()}_GLSL"
            write(tmp_path, f"l{k}{side}.glsl",
                  f"#ifndef {g}\n#define {g}\n{inc}float f{k}{side}() {{ return 1.0; }}\n#endif\n")
    main = write(tmp_path, "m.frag", '#version 410 core\n#include "l0a.glsl"\n'
                 "out vec4 f;\nvoid main() { f = vec4(f0a() * 0.25); }\n")
    pp = preprocess(main)
    assert pp.text.count("float f5a()") == 1 and len(pp.text.splitlines()) < 2000
    assert _draw_value(main) == 64


def test_an_unterminated_if_in_a_library_points_at_the_library(tmp_path):
    write(tmp_path, "noend.glsl", "float g() { return 1.0; }\n#ifdef X\nfloat h() { return 2.0; }\n")
    main = write(tmp_path, "m.frag", '#version 410 core\n#include "noend.glsl"\nout vec4 f;\n'
                 "void main() { f = vec4(g()); }\n")
    with pytest.raises(ShaderCompileError) as e:
        _draw_value(main)
    # not wrapped in a guard (it does not balance), so the open block is its own, located
    assert (Path(e.value.file).name, e.value.line) == ("noend.glsl", 2)
    assert "Unterminated #if" in e.value.message


def test_shared_library_is_on_the_include_path(tmp_path):
    main = write(tmp_path, "m.frag", '#include "color.glsl"\nout vec4 f;\n'
                 "void main() { f = vec4(linear_to_srgb(vec3(0.5)), 1.0); }\n")
    pp = preprocess(main)
    assert pp.text.startswith("#version 410 core")
    assert pp.files[1].name == "color.glsl"


def test_missing_include_names_file_line_and_chain(tmp_path):
    write(tmp_path, "b.glsl", '\n#include "gone.glsl"\n')
    main = write(tmp_path, "m.frag", '#version 410 core\n#include "b.glsl"\n')
    with pytest.raises(ShaderError) as e:
        preprocess(main)
    msg = str(e.value)
    assert 'b.glsl:2: #include "gone.glsl" not found (included from' in msg and "m.frag" in msg


def test_include_cycle_is_reported_with_the_chain(tmp_path):
    write(tmp_path, "a.glsl", '#include "b.glsl"\n')
    write(tmp_path, "b.glsl", '#include "a.glsl"\n')
    main = write(tmp_path, "m.frag", '#include "a.glsl"\n')
    with pytest.raises(ShaderError, match=r"include cycle: .*a\.glsl -> .*b\.glsl -> .*a\.glsl"):
        preprocess(main)


@pytest.mark.parametrize("content,needle", [
    (b"", "is empty"), (b"   \n\n", "is empty"), (b"\x00\x01\x02binary", "is binary"),
    (b"\xff\xfe\xfa bad utf8", "not UTF-8"),
])
def test_unreadable_sources(tmp_path, content, needle):
    p = tmp_path / "x.frag"
    p.write_bytes(content)
    with pytest.raises(ShaderError, match=needle):
        preprocess(p)


def test_huge_and_missing_files(tmp_path):
    p = tmp_path / "big.frag"
    p.write_bytes(b"// x\n" * (3 * 1024 * 1024 // 5))
    with pytest.raises(ShaderError, match="MB; shader files over 2 MB are refused"):
        preprocess(p)
    with pytest.raises(ShaderError, match="does not exist"):
        preprocess(tmp_path / "nope.frag")


def test_defines_zero_and_false_are_values():
    assert format_defines({"A": 0, "B": False, "C": None}) == ["#define A 0", "#define B 0",
                                                               "#define C"]


def _ctx():
    from shaderplay.headless import get_context
    return get_context()


def test_semantic_error_in_main_file_is_located(tmp_path):
    v = write(tmp_path, "v.vert", VERT)
    f = write(tmp_path, "f.frag", "#version 410 core\nout vec4 f;\n\nvoid main() {\n"
              "    f = vec3(1.0);\n}\n")
    with pytest.raises(ShaderCompileError) as e:
        build_program(_ctx(), {"vertex": v, "fragment": f})
    err = e.value
    assert (err.stage, Path(err.file).name, err.line) == ("fragment", "f.frag", 5)
    assert "vec3" in err.message and err.source_line.strip() == "f = vec3(1.0);"
    assert str(err).startswith(f"{err.file}:5: ")


@pytest.mark.parametrize("bad,line", [("    return x * 2.0\n}\n", 5),   # syntax: next token
                                      ("    return undefined_thing;\n}\n", 4)])
def test_error_inside_included_file_points_at_that_file(tmp_path, bad, line):
    write(tmp_path, "lib.glsl", "// helper\n\nfloat twice(float x) {\n" + bad)
    v = write(tmp_path, "v.vert", VERT)
    f = write(tmp_path, "f.frag", '#version 410 core\n#include "lib.glsl"\nout vec4 f;\n'
              "void main() { f = vec4(twice(1.0)); }\n")
    with pytest.raises(ShaderCompileError) as e:
        build_program(_ctx(), {"vertex": v, "fragment": f})
    assert Path(e.value.file).name == "lib.glsl" and e.value.line == line


def test_line_after_include_maps_back_to_main_file(tmp_path):
    write(tmp_path, "lib.glsl", "// a\n// b\nfloat one() { return 1.0; }\n")
    v = write(tmp_path, "v.vert", VERT)
    f = write(tmp_path, "f.frag", '#version 410 core\n#include "lib.glsl"\nout vec4 f;\n'
              "void main() {\n  f = one();\n}\n")
    with pytest.raises(ShaderCompileError) as e:
        build_program(_ctx(), {"vertex": v, "fragment": f})
    assert Path(e.value.file).name == "f.frag" and e.value.line == 5


def test_link_error_is_reported_without_traceback_noise(tmp_path):
    v = write(tmp_path, "v.vert", VERT)
    f = write(tmp_path, "f.frag", "#version 410 core\nout vec4 f;\nvoid g();\n"
              "void main() { g(); f = vec4(1); }\n")
    with pytest.raises(ShaderCompileError) as e:
        build_program(_ctx(), {"vertex": v, "fragment": f})
    assert e.value.stage == "link" and "g" in e.value.message


@pytest.mark.parametrize("log,src,line", [
    ("fragment_shader\n===\n1:12(5): error: oops", 1, 12),                       # Mesa
    (f"fragment_shader\n===\n0({LINE_BASE + 7}) : error C1008: undefined variable", 1, 7),  # NVIDIA
    (f"fragment_shader\n===\nERROR: 0:{LINE_BASE + 3}: 'x' : undeclared identifier", 1, 3),  # AMD

])
def test_driver_log_formats(tmp_path, log, src, line):
    a = write(tmp_path, "a.frag", "x\n" * 20)
    b = write(tmp_path, "b.glsl", "y\n" * 20)
    from shaderplay.shaders import Preprocessed
    err = parse_error("GLSL Compiler failed\n\n" + log, {"fragment": Preprocessed("", [a, b])})
    assert Path(err.file).name == "b.glsl" and err.line == line and err.source_line == "y"
