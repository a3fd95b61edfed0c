"""Evaluate the GLSL noise library at arbitrary points on a headless GL context (tests, benchmarks).

Points are uploaded to a float texture; a full-screen triangle runs one fragment per point and
the result is read back from a float (or uint) render target.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
GLSL_LIB = ROOT / "app" / "glsl"
TEST_GLSL = Path(__file__).resolve().parent / "glsl"
WIDTH = 128

#: u_func codes of tests/glsl/eval_noise.frag: (family, dim) -> code
FUNCS = {("value", d): d for d in (1, 2, 3, 4)}
FUNCS |= {("gradient", d): 10 + d for d in (1, 2, 3, 4)}
FUNCS |= {("simplex", d): 20 + d for d in (2, 3, 4)}
FUNCS |= {("simplex_grad", d): 30 + d for d in (2, 3)}
FUNCS |= {("fbm", d): 40 + d for d in (2, 3, 4)}
FUNCS |= {("turbulence", d): 50 + d for d in (2, 3, 4)}
FUNCS |= {("noise_by_type", d): 60 + d for d in (2, 3, 4)}
#: u_func codes of tests/glsl/eval_hash.frag
HASH_FUNCS = {"pcg3d": 1, "pcg4d": 2, "pcg3d_1d": 3, "pcg3d_2d": 4, "hash_to_float": 5,
              "hash_to_snorm": 6, "hash_lattice3": 7, "hash_lattice4": 8}

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def _fallback_preprocess(path: Path, include_dirs: list[Path]) -> str:
    """Tiny include resolver (relative to the including file, then app/glsl), include-once."""
    done: set[Path] = set()

    def emit(p: Path) -> list[str]:
        done.add(p)
        out = []
        for line in p.read_text().splitlines():
            m = _INCLUDE.match(line)
            if not m:
                out.append(line)
                continue
            for base in (p.parent, *include_dirs, GLSL_LIB):
                cand = (base / m.group(1)).resolve()
                if cand.is_file():
                    break
            else:
                raise FileNotFoundError(f"{p}: #include {m.group(1)!r} not found")
            if cand not in done:
                out.extend(emit(cand))
        return out

    return "\n".join(emit(Path(path).resolve())) + "\n"


def preprocess(path: Path, defines: dict | None = None, include_dirs: list[Path] | None = None) -> str:
    """Full GLSL text of ``path`` via app.shaders.preprocess (the host's), else the fallback."""
    try:
        from shaderplay.shaders import preprocess as host_preprocess
    except ImportError:
        if defines:
            raise
        return _fallback_preprocess(path, include_dirs or [])
    return host_preprocess(Path(path), defines, include_dirs).text


def create_context():
    """Standalone EGL context (llvmpipe here), with a private Mesa shader cache dir."""
    import tempfile

    import moderngl

    os.environ.setdefault("MESA_SHADER_CACHE_DIR", tempfile.mkdtemp(prefix="sp-mesa-cache-"))
    ctx = moderngl.create_standalone_context(backend="egl")
    ctx.gc_mode = "auto"
    return ctx


def eval_points(ctx, prog, data: np.ndarray, dtype: str = "f4",
                uniforms: dict | None = None) -> np.ndarray:
    """(N, 4) results of ``prog`` (a points-texture evaluation shader: u_points at unit 0, one
    fragment per point) at the rows of ``data`` (N, <= 4); float32 for "f4", uint32 for "u4"."""
    import moderngl

    n = data.shape[0]
    h = max(1, -(-n // WIDTH))
    buf = np.zeros((h * WIDTH, 4), data.dtype)
    buf[:n, : data.shape[1]] = data
    src = ctx.texture((WIDTH, h), 4, buf.tobytes(), dtype=dtype)
    src.filter = (moderngl.NEAREST, moderngl.NEAREST)
    dst = ctx.texture((WIDTH, h), 4, dtype=dtype)
    fbo = ctx.framebuffer([dst])
    vao = ctx.vertex_array(prog, [])
    try:
        for name, value in (uniforms or {}).items():
            if name in prog:
                prog[name].value = value
        src.use(0)
        fbo.use()
        fbo.viewport = (0, 0, WIDTH, h)
        fbo.clear()
        vao.render(moderngl.TRIANGLES, vertices=3)
        raw = fbo.read(components=4, dtype=dtype)
    finally:
        for obj in (vao, fbo, dst, src):
            obj.release()
    out_dtype = np.float32 if dtype == "f4" else np.uint32
    return np.frombuffer(raw, out_dtype).reshape(-1, 4)[:n].copy()


class NoiseHarness:
    """Compiles the two evaluation shaders once and evaluates library functions at points."""

    def __init__(self, ctx) -> None:
        self.ctx = ctx
        vert = preprocess(TEST_GLSL / "fullscreen.vert")
        self.prog = ctx.program(vertex_shader=vert,
                                fragment_shader=preprocess(TEST_GLSL / "eval_noise.frag"))
        self.hash_prog = ctx.program(vertex_shader=vert,
                                     fragment_shader=preprocess(TEST_GLSL / "eval_hash.frag"))

    def _run(self, prog, data: np.ndarray, dtype: str, uniforms: dict) -> np.ndarray:
        return eval_points(self.ctx, prog, data, dtype, uniforms)

    def eval(self, family: str, dim: int, points: np.ndarray, *, type_: int = 0,
             octaves: int = 6, gain: float = 0.5, lacunarity: float = 2.0) -> np.ndarray:
        """(N, 4) float32 results of ``family`` (see FUNCS) at points (N, dim) or (N,)."""
        pts = np.asarray(points, np.float32).reshape(len(points), -1)
        uniforms = {"u_points": 0, "u_func": FUNCS[(family, dim)], "u_type": type_,
                    "u_octaves": octaves, "u_gain": gain, "u_lacunarity": lacunarity}
        return self._run(self.prog, pts, "f4", uniforms)

    def hash(self, func: str, words: np.ndarray) -> np.ndarray:
        """(N, 4) uint32 results of a hash.glsl function (see HASH_FUNCS) on uint32 words (N, k)."""
        w = np.asarray(words, np.uint32).reshape(len(words), -1)
        return self._run(self.hash_prog, w, "u4", {"u_words": 0, "u_func": HASH_FUNCS[func]})

    def image(self, family: str, dim: int, width: int, height: int, scale: float,
              offset: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0), **kw) -> np.ndarray:
        """A width x height image of noise on the plane z = offset[2], cell size 1/scale pixels."""
        y, x = np.mgrid[0:height, 0:width].astype(np.float32)
        pts = np.zeros((height * width, max(dim, 2)), np.float32)
        pts[:, 0] = x.ravel() * np.float32(scale) + np.float32(offset[0])
        pts[:, 1] = y.ravel() * np.float32(scale) + np.float32(offset[1])
        for k in range(2, dim):
            pts[:, k] = np.float32(offset[k])
        return self.eval(family, dim, pts[:, :dim], **kw)[:, 0].reshape(height, width)
