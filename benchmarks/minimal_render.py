"""Baseline for bench_startup: a bare moderngl EGL context draws one full-screen triangle and
saves a PNG. Nothing of shaderplay is imported."""

import sys
from pathlib import Path

import moderngl
from PIL import Image

HERE = Path(__file__).resolve().parent
ctx = moderngl.create_standalone_context(backend="egl")
prog = ctx.program(vertex_shader=(HERE / "glsl/minimal.vert").read_text(),
                   fragment_shader=(HERE / "glsl/minimal.frag").read_text())
fbo = ctx.simple_framebuffer((512, 512))
fbo.use()
ctx.vertex_array(prog, []).render(vertices=3)
Image.frombytes("RGB", (512, 512), fbo.read()).transpose(Image.FLIP_TOP_BOTTOM).save(sys.argv[1])
