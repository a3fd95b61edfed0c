"""Cube maps and layered targets with depth (plugin API item G).

* :func:`make_layered_target` — ``Target(cube=True)`` (a colour cube map + a depth cube map) and
  ``Target(layers=N, depth=True)`` (colour 2D arrays + a depth 2D array), each with one layered
  framebuffer (a geometry shader picks the face with ``gl_Layer``) and one framebuffer per face
  (:meth:`LayeredTarget.face`). moderngl 5.13 cannot attach a cube map and has no depth array,
  so the framebuffers (and the depth array) are made by :mod:`shaderplay.glraw`.
* :func:`cube_views` — the six 90° views of a point, in GL's face order +X -X +Y -Y +Z -Z, so a
  face rendered with view ``i`` lands where ``texture(samplerCube, dir)`` looks for it.
* :func:`environment` — environment cube maps: procedural (``sky``, ``studio``, ``checker``: the
  GLSL in ``app/glsl/environment.glsl``), one equirectangular image, or six face images; cached in
  the effect's runtime, so a reload or an effect switch releases them with its other textures.
* CPU helpers for references and tests: :func:`read_cube`, :func:`cube_direction`,
  :func:`sample_cube`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from shaderplay import glraw
from shaderplay.errors import UserError
from shaderplay.scene import gl_bytes, look_at, perspective
from shaderplay.targets import LayeredTarget, make_layered_target  # noqa: F401  (re-exported)

#: GL's cube face order (layer index = face index)
FACES = ("+x", "-x", "+y", "-y", "+z", "-z")
_FORWARD = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
_UP = [(0, -1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1), (0, -1, 0), (0, -1, 0)]
PROCEDURAL = ("sky", "studio", "checker")


# --- views ---------------------------------------------------------------------------------
def cube_views(center: Sequence[float] = (0.0, 0.0, 0.0), near: float = 0.05,
               far: float = 50.0) -> tuple[list[np.ndarray], np.ndarray]:
    """The six view matrices looking out of ``center`` (+X -X +Y -Y +Z -Z) and the 90° square
    projection that goes with them: face ``i`` drawn with ``proj @ views[i]`` is cube face i."""
    c = np.asarray(center, dtype=np.float64)
    views = [look_at(c, c + np.asarray(f, dtype=np.float64), up) for f, up in zip(_FORWARD, _UP,
                                                                                  strict=True)]
    return views, perspective(90.0, 1.0, near, far)


def cube_view_proj(center: Sequence[float] = (0.0, 0.0, 0.0), near: float = 0.05,
                   far: float = 50.0, model: np.ndarray | None = None) -> bytes:
    """``uniform mat4 u_cube_view_proj[6]`` for a layered pass (times ``model`` if given)."""
    views, proj = cube_views(center, near, far)
    m = np.eye(4) if model is None else model
    return b"".join(gl_bytes(proj @ v @ m) for v in views)


# --- environment maps ------------------------------------------------------------------------
def environment(runtime: Any, source: str | Sequence[str], size: int = 256) -> Any:
    """An environment cube map (``samplerCube``, linear half floats), cached in ``runtime``.

    ``source``: ``"sky"``, ``"studio"``, ``"checker"`` (procedural, rendered by host GLSL), a path
    to one equirectangular image (2:1; ``.npy`` float arrays are taken as linear, 8/16-bit images
    as sRGB), or six face paths in the order +X -X +Y -Y +Z -Z (each image upright as seen
    from inside the cube, i.e. GL's convention, so files load without flips). Paths are looked
    up in the effect's folder, then ``assets/`` (and ``assets/environments/``).
    """
    size = int(size)
    if size < 1 or size > 4096:
        raise UserError(f"environment cube-map size {size} is out of range [1, 4096].")
    key_src = source if isinstance(source, str) else tuple(source)
    key = f"\0cubemap:{key_src!r}:{size}"
    tex = runtime.textures.get(key)
    if tex is None:
        tex = runtime.textures[key] = _make_environment(runtime, source, size)
    return tex


def _make_environment(runtime: Any, source: str | Sequence[str], size: int) -> Any:
    ctx = runtime.ctx
    glraw.seamless_cube_maps()
    if isinstance(source, str) and source in PROCEDURAL:
        return _bake(ctx, {"ENV_KIND": PROCEDURAL.index(source)}, size)
    if isinstance(source, str):
        pixels = _read_linear(_resolve(source, runtime.folder))
        if pixels.shape[1] != 2 * pixels.shape[0]:
            raise UserError(f"environment image {source} is {pixels.shape[1]}x{pixels.shape[0]}:"
                            " an equirectangular image is twice as wide as it is high.")
        return _bake(ctx, {"ENV_EQUIRECT": 1}, size, pixels)
    paths = list(source)
    if len(paths) != 6:
        raise UserError(f"a cube map from images needs six faces (+X -X +Y -Y +Z -Z), "
                        f"got {len(paths)}.")
    faces = []
    for p in paths:
        img = _read_linear(_resolve(p, runtime.folder))
        if img.shape[0] != img.shape[1]:
            raise UserError(f"cube face {p} is {img.shape[1]}x{img.shape[0]}, not square.")
        faces.append(_resize(img, size))
    data = np.concatenate([np.dstack([f, np.ones(f.shape[:2], np.float32)]) for f in faces])
    tex = ctx.texture_cube((size, size), 4, data.astype(np.float16).tobytes(), dtype="f2")
    tex.repeat_x = tex.repeat_y = False
    return tex


def _bake(ctx: Any, defines: dict[str, Any], size: int, equirect: np.ndarray | None = None) -> Any:
    """Render environment.glsl into a new cube map, in one layered pass."""
    import moderngl
    from shaderplay.shaders import GLSL_DIR, build_program

    tex = ctx.texture_cube((size, size), 4, dtype="f2")
    tex.repeat_x = tex.repeat_y = False
    prog = build_program(ctx, {"vertex": GLSL_DIR / "fullscreen.vert",
                               "geometry": GLSL_DIR / "cube_layers.geom",
                               "fragment": GLSL_DIR / "cube_env.frag"}, defines).program
    fbo = glraw.framebuffer(ctx, [(tex.glo, None)], None, (size, size))
    vao = ctx.vertex_array(prog, [])
    src = None
    try:
        if equirect is not None:
            h, w = equirect.shape[:2]
            src = ctx.texture((w, h), 3, np.ascontiguousarray(equirect, np.float32).tobytes(),
                              dtype="f4")
            src.repeat_y = False  # wraps around in u only
            src.use(0)
            prog["t_equirect"].value = 0
        fbo.use()
        ctx.viewport = (0, 0, size, size)
        ctx.enable_only(0)
        vao.render(moderngl.TRIANGLES, vertices=3)
    finally:
        for o in (vao, fbo, prog, src):
            if o is not None:
                o.release()
    return tex


def _resolve(name: str, folder: Path) -> Path:
    from shaderplay.paths import ASSETS_DIR
    from shaderplay.textures import resolve_texture

    return resolve_texture(name, [folder, ASSETS_DIR / "environments"])


def _read_linear(path: Path) -> np.ndarray:
    """(H, W, 3) float32 linear light, row 0 = the image's top row."""
    from shaderplay.color import srgb_to_linear_np

    if path.suffix.lower() == ".npy":
        a = np.load(path).astype(np.float32)
        if a.ndim != 3 or a.shape[2] < 3:
            raise UserError(f"environment {path} is not an (H, W, 3) array.")
        return a[..., :3]
    from PIL import Image

    try:
        with Image.open(path) as im:
            if im.mode in ("I;16", "I;16B", "I"):
                a = np.asarray(im, dtype=np.float32) / 65535.0
                a = np.repeat(a[..., None], 3, axis=2)
            else:
                a = np.asarray(im.convert("RGB"), dtype=np.float32) / 255.0
    except (OSError, ValueError) as e:
        raise UserError(f"environment image {path} could not be read: {e}.") from None
    return srgb_to_linear_np(a).astype(np.float32)


def _resize(img: np.ndarray, size: int) -> np.ndarray:
    if img.shape[0] == size:
        return img.astype(np.float32)
    from PIL import Image

    chans = [np.asarray(Image.fromarray(img[..., c].astype(np.float32), "F")
                        .resize((size, size), Image.BILINEAR)) for c in range(3)]
    return np.dstack(chans).astype(np.float32)


# --- CPU side --------------------------------------------------------------------------------
def read_cube(tex: Any) -> np.ndarray:
    """A colour cube map's six faces as float32 (6, S, S, C): face, row t, column s."""
    w, h = tex.size
    dt = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}[tex.dtype]
    faces = [np.frombuffer(tex.read(i, alignment=1), dt).reshape(h, w, tex.components)
             for i in range(6)]
    a = np.stack(faces).astype(np.float32)
    return a / 255.0 if dt is np.uint8 else a


def cube_direction(face: int | np.ndarray, s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The (unnormalised) direction of face texel coordinates (s, t) in [0,1] (GL convention)."""
    sc, tc = 2 * np.asarray(s, np.float64) - 1, 2 * np.asarray(t, np.float64) - 1
    one = np.ones_like(sc)
    table = [(one, -tc, -sc), (-one, -tc, sc), (sc, one, tc), (sc, -one, -tc), (sc, -tc, one),
             (-sc, -tc, -one)]
    face = np.broadcast_to(np.asarray(face), sc.shape)
    out = np.zeros((*sc.shape, 3))
    for i, comps in enumerate(table):
        m = face == i
        out[m] = np.stack([np.broadcast_to(c, sc.shape)[m] for c in comps], axis=-1)
    return out


def sample_cube(faces: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Bilinear lookup of directions (N, 3) in cube faces (6, S, S, C), as the GPU does
    (within a face; edges clamp), for CPU references."""
    d = np.asarray(dirs, np.float64)
    a = np.abs(d)
    axis = np.argmax(a, axis=1)
    pos = d[np.arange(len(d)), axis] > 0
    face = 2 * axis + (~pos)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    ma = a[np.arange(len(d)), axis]
    sc = np.select([face == 0, face == 1, face == 2, face == 3, face == 4], [-z, z, x, x, x], -x)
    tc = np.select([face == 0, face == 1, face == 2, face == 3, face == 4], [-y, -y, z, -z, -y],
                   -y)
    n = faces.shape[1]
    s = ((sc / ma + 1) / 2) * n - 0.5
    t = ((tc / ma + 1) / 2) * n - 0.5
    s0, t0 = np.floor(s).astype(int), np.floor(t).astype(int)
    fs, ft = (s - s0)[:, None], (t - t0)[:, None]

    def tex(ti: np.ndarray, si: np.ndarray) -> np.ndarray:
        return faces[face, np.clip(ti, 0, n - 1), np.clip(si, 0, n - 1)]

    return ((tex(t0, s0) * (1 - fs) + tex(t0, s0 + 1) * fs) * (1 - ft) +
            (tex(t0 + 1, s0) * (1 - fs) + tex(t0 + 1, s0 + 1) * fs) * ft)
