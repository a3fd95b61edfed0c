"""The one rendering path shared by the window, ``shaderplay render`` and the tests.

* :class:`GpuMesh` — a mesh's vertex/index buffers, VAOs per program and draw mode.
* :class:`EffectRuntime` — one effect's compiled programs, textures and targets; rebuilds keep
  the last good program when the new code does not compile (hot reload relies on this).
* :class:`Frame` — what :meth:`Effect.render` draws with.
* :class:`Renderer` — owns the context-wide pieces (present pass, output target, meshes) and
  runs a frame: effect passes into a linear float target, then sRGB encoding into the caller's
  framebuffer.
"""

from __future__ import annotations

import functools
import math
import struct
from collections.abc import Callable, Hashable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, Union

from shaderplay import drawstate
from shaderplay.attributes import AttributeStore, MeshData, mesh_key
from shaderplay.effect import Effect, Target
from shaderplay.errors import EffectError
from shaderplay.lazynp import np
from shaderplay.logs import log
from shaderplay.meshes import Mesh
from shaderplay.params import Schema
from shaderplay.resources import ResourceCache, Sampler
from shaderplay.scene import (
    Camera,
    Light,
    Rows,
    Scene,
    column_major_f32,
    mat_inverse,
    mat_mul,
    model_rows,
    rows_of,
)
from shaderplay.shaders import (
    GLSL_DIR,
    ProgramBuild,
    ShaderError,
    build_program,
    format_defines,
    preprocess,
)
from shaderplay.targets import RenderTarget, make_target  # noqa: F401  (part of this API)

if TYPE_CHECKING:  # pragma: no cover
    import moderngl

#: anything a sampler can be bound to: textures from files/arrays, targets' attachments, cubes
TextureLike = Union["moderngl.Texture", "moderngl.TextureArray", "moderngl.Texture3D",
                    "moderngl.TextureCube"]


_MODES = {"triangles", "adjacency", "points", "lines"}
#: samples per pixel of the output target unless told otherwise (window, render, tests)
DEFAULT_MSAA = 4


class GpuMesh:
    """GPU buffers of one mesh: positions, normals, uvs (zeros without UVs), indices."""

    def __init__(self, ctx: Any, mesh: Mesh) -> None:
        self.ctx, self.mesh = ctx, mesh
        self.vbos = {  # the bytes as cached: a mesh read from the mesh cache needs no numpy
            "in_position": ctx.buffer(mesh.raw("positions")),
            "in_normal": ctx.buffer(mesh.raw("normals")),
            "in_uv": ctx.buffer(mesh.raw("uvs") if mesh.has_uvs else
                                bytes(8 * mesh.vertex_count)),
        }
        self.ibo = ctx.buffer(mesh.raw("faces"))
        self.ibo_adj = None
        self._vaos: dict[tuple[int, str], Any] = {}

    def vao(self, program: Any, mode: str, extra: AttributeStore | None = None) -> Any:
        """The VAO of ``program`` for ``mode`` with the mesh's and ``extra``'s attributes bound
        by name (an input the program doesn't declare is skipped). Unindexed — three vertices a
        face — when the program declares a per-face attribute."""
        names = extra.declared(program) if extra is not None else []
        unindexed = extra is not None and extra.needs_unindexed(names)
        if unindexed and mode != "triangles":
            raise EffectError(f"per-face attributes ({', '.join(names)}) can only be drawn with "
                              f"mode='triangles', not {mode!r}")
        # keyed by the Python objects, which the cache keeps alive: a GL name (glo) is reused
        # after a release, and a stale VAO would silently bind the wrong program
        key = (id(program), mode, id(extra) if names else 0,
               extra.version if names else 0)
        if key not in self._vaos:
            for k in [k for k in self._vaos if k[:3] == key[:3]]:  # an older attribute version
                self._vaos.pop(k)[1].release()
            if mode == "adjacency" and self.ibo_adj is None:
                self.ibo_adj = self.ctx.buffer(self.mesh.adjacency().astype(np.uint32).tobytes())
            fmt = {"in_position": "3f", "in_normal": "3f", "in_uv": "2f"}
            if unindexed:
                content = [(*extra.vbo(self.ctx, n, True), n)
                           for n in [*fmt, *names] if n in program]
                index = None
            else:
                content = [(self.vbos[n], fmt[n], n) for n in fmt if n in program]
                content += [(*extra.vbo(self.ctx, n, False), n) for n in names]
                index = {"triangles": self.ibo, "adjacency": self.ibo_adj}.get(mode)
            vao = self.ctx.vertex_array(program, content, index_buffer=index,
                                        index_element_size=4)
            self._vaos[key] = (program, vao)
        return self._vaos[key][1]

    def forget_store(self, store: AttributeStore) -> None:
        for key in [k for k in self._vaos if k[2] == id(store)]:
            self._vaos.pop(key)[1].release()

    def forget_program(self, program: Any) -> None:
        for key in [k for k in self._vaos if k[0] == id(program)]:
            self._vaos.pop(key)[1].release()

    def release(self) -> None:
        for _, v in self._vaos.values():
            v.release()
        self._vaos.clear()
        for b in [*self.vbos.values(), self.ibo, self.ibo_adj]:
            if b is not None:
                b.release()


@dataclass
class BuildResult:
    """Outcome of (re)building an effect's programs."""

    ok: bool
    errors: dict[str, ShaderError] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


class _Programs(dict):
    """An effect's linked programs by name. A declared program is compiled when a frame first
    asks for it (``dict.__missing__``), and a program whose files changed since it was built
    ("stale": the last good one is kept meanwhile) is rebuilt on its next use, so a reload
    compiles only what the next frame draws. Every lookup records the name as drawn."""

    def __init__(self, runtime: EffectRuntime) -> None:
        super().__init__()
        self._rt = runtime

    def __getitem__(self, name: str) -> Any:
        rt = self._rt
        rt._drawn.add(name)
        if name in rt._pending:
            rt._compile([name])
        return dict.__getitem__(self, name)

    def __missing__(self, name: str) -> Any:
        raise KeyError(name)


def _stages_key(spec: Any) -> tuple | None:
    """What a program's included files depend on: its stage files (None when its defines do not
    format: preprocessing it fails, so its list is its own)."""
    try:
        format_defines(dict(spec.defines))
    except (ValueError, TypeError):
        return None
    return tuple(sorted(spec.stages().items()))


class EffectRuntime:
    """GL side of one effect instance: programs (last good kept), textures, targets.

    Programs are built lazily: :meth:`build` compiles now only the programs the last frame drew
    (what the next one will draw); every other declared program is compiled on its first use,
    and a stale one by :meth:`build_pending` once the new frame is on screen. Transform-feedback
    programs the effect never draws (the tests' ``capture`` programs) are never compiled for a
    user.
    """

    def __init__(self, renderer: Renderer, effect: Effect, folder: Path) -> None:
        self.renderer, self.ctx = renderer, renderer.ctx
        self.effect, self.folder = effect, Path(folder)
        self.schema = Schema(effect.params, owner=f"effect '{effect.name}'")
        #: declared programs whose current sources were not compiled yet
        self._pending: set[str] = set(effect.programs)
        #: programs looked up in the frame being drawn / the last frame that drew any
        self._drawn: set[str] = set()
        self._drawn_last: set[str] = set()
        #: the values of a frame that drew each program (set when a run of frames drawing it
        #: begins): what the reload helper renders to compile a stale variant ahead
        self.drawn_with: dict[str, dict[str, Any]] = {}
        #: +1 whenever a program (and so maybe its file list) changed: watchers re-read files
        self.build_count = 0
        self.programs: dict[str, Any] = _Programs(self)
        self.builds: dict[str, ProgramBuild] = {}
        self.errors: dict[str, ShaderError] = {}
        self.warnings: list[str] = []
        #: programs built since their last check for uniforms nothing sets: name -> None until
        #: a frame looks the program up, then what that frame set (see :meth:`check_unset`)
        self._unchecked: dict[str, _UniformWatch | None] = {}
        #: (program, uniform) -> the warning that nothing set it in the program's first frame
        #: (dropped when a later frame passes it)
        self.unset: dict[tuple[str, str], str] = {}
        self._logged: set[str] = set()
        self._sources: dict[str, list[Path]] = {}  # files of programs not built yet
        self.textures: dict[str, Any] = {}
        self.targets: dict[str, RenderTarget] = {}
        from shaderplay.bake import Bakes
        self.bakes = Bakes(self)
        #: textures and buffers the effect made from arrays (by key; released with the runtime)
        self.resources = ResourceCache(self.ctx, effect.name)
        #: the mesh the effect last drew and the vertex data it attached to it
        self._mesh: Mesh | None = None
        self._store: AttributeStore | None = None
        #: other effects this one drew with Frame.draw_effect (their files are watched too)
        self.composed: set[str] = set()

    def note_missing_uniform(self, program: str, uname: str) -> None:
        """render() passed ``uname`` to ``program``, which has no such active uniform: fine when
        another program of the effect uses it (one dict for several draws); said once when no
        program has it -- misspelt, or unused in the GLSL (the compiler drops those)."""
        key = f"uniform {uname}"
        if key in self._logged or self._pending:  # not every program built yet: ask later
            return
        if any(b.program.get(uname, None) is not None for b in self.builds.values()):
            self._logged.add(key)
            return
        import moderngl

        self._logged.add(key)
        names = sorted(m for b in self.builds.values() for m in b.program
                       if isinstance(b.program.get(m, None), moderngl.Uniform))
        log.warning("effect '%s': render() sets uniform '%s' (program '%s'), which no "
                    "program of the effect has (misspelt, or unused in its GLSL)%s",
                    self.effect.name, uname, program,
                    f"; their uniforms: {', '.join(dict.fromkeys(names))}" if names else "")

    def watch_uniforms(self, name: str, prog: Any, passed: Sequence[Any]) -> None:
        """Frame.program looked up ``name`` (built, not checked yet) and offers ``passed`` (the
        names it sets: standard, parameter, texture, block and the plugin's uniforms)."""
        watch = self._unchecked[name]
        if watch is None or watch.prog is not prog:
            watch = self._unchecked[name] = _UniformWatch(prog)
        for src in passed:
            if isinstance(src, Mapping):
                for n, v in src.items():
                    if isinstance(n, str):
                        watch.passed[n] = _components(v)
            else:
                watch.passed.update((n, None) for n in src if isinstance(n, str))

    def set_after_all(self, name: str, uniforms: Mapping[str, Any]) -> None:
        """A frame after the check passed ``uniforms`` to program ``name``, which has a warning:
        a uniform it names after all (a mode's, a bake's, a temporal one) is no longer listed."""
        for u in uniforms:
            self.unset.pop((name, u), None)

    def check_unset(self) -> list[str]:
        """After a frame: for each program it drew for the first time since it was built, warn
        (once) about a value uniform that nothing set -- no parameter, standard uniform or
        render() uniform has its name and the plugin did not write it itself -- so every frame
        reads its initial value (0, or the GLSL initializer): a uniform added to the GLSL and
        forgotten in effect.py, or a misspelt standard name. Samplers are left out (a texture
        used at unit 0 needs no write). Returns the new warnings."""
        new: list[str] = []
        for pname, watch in list(self._unchecked.items()):
            if watch is None:
                continue
            del self._unchecked[pname]
            if dict.get(self.programs, pname) is not watch.prog:
                continue
            for uname, (gl_type, before) in watch.initial.items():
                if uname in watch.passed:
                    continue
                try:
                    now = watch.prog[uname].value
                except Exception:  # not readable through moderngl: say nothing
                    continue
                if now != before:  # the plugin wrote it itself (prog[name].value = ...)
                    continue
                import difflib

                want = _type_components(_GL_TYPE_NAMES.get(gl_type, ""))
                known = sorted(n for n, c in watch.passed.items() if c == want)  # same size
                close = difflib.get_close_matches(uname, known, n=1, cutoff=0.75)
                hint = f"; did you mean '{close[0]}'?" if close else (
                    f"; a parameter '{uname[2:]}' in effect.py would set it"
                    if uname.startswith("u_") and len(uname) > 2 else "")
                msg = (f"effect '{self.effect.name}': uniform '{uname}' "
                       f"({_GL_TYPE_NAMES.get(gl_type, 'value')}) of program '{pname}' was set "
                       f"by nothing in its first frame (no parameter, standard uniform or "
                       f"render() uniform has that name, and it still holds its initial value "
                       f"{_fmt_value(now)}){hint}")
                self.unset[(pname, uname)] = msg
                if msg not in self._logged:
                    self._logged.add(msg)
                    log.warning(msg)
                    new.append(msg)
        return new

    @property
    def problems(self) -> list[str]:
        """The warnings about the effect's uniforms: declared parameters with no uniform (or
        another type), then uniforms that nothing sets."""
        return list(dict.fromkeys([*self.warnings, *self.unset.values()]))

    def composed_runtimes(self) -> list[EffectRuntime]:
        """The runtimes of the effects this one composed (see :meth:`Frame.draw_effect`)."""
        have = self.renderer._composed
        return [have[n] for n in sorted(self.composed) if n in have]

    # --- programs --------------------------------------------------------------------------
    def shader_path(self, name: str) -> Path:
        p = self.folder / name
        # a deleted effect file stays the effect's (not a same-named app/glsl file)
        return p if p.exists() or not (GLSL_DIR / name).exists() else GLSL_DIR / name

    def begin_frame(self) -> None:
        """A frame starts (Renderer.render): the programs it looks up are what it draws."""
        if self._drawn:
            self._drawn_last = self._drawn
            self._drawn = set()

    @property
    def drawn(self) -> set[str]:
        """The programs the most recent frame drew (empty before the first frame)."""
        return set(self._drawn or self._drawn_last)

    @property
    def pending(self) -> set[str]:
        """Declared programs not compiled with their current sources yet."""
        return set(self._pending)

    def build(self, only: set[Path] | None = None,
              eager: set[str] | None = None) -> BuildResult:
        """Mark every program (or those using a file in ``only``) for rebuilding and compile the
        ones the next frame draws now: ``eager``, else those the last frame drew; before any
        frame, on a change, all but transform-feedback programs (nothing on the first build). The rest
        compile on first use or in :meth:`build_pending`; the last good programs are kept."""
        marked: list[str] = []
        for pname in self.effect.programs:
            # a program in error is retried on any change: its new file set is unknown
            if only is not None and pname in self.builds and pname not in self.errors and \
                    not (set(self.builds[pname].files) & only):
                continue
            marked.append(pname)
        self._pending.update(marked)
        for pname in marked:  # a changed file may change what an unbuilt program includes
            hit = self._sources.get(pname)
            if only is None or hit is None or set(hit) & only:
                self._sources.pop(pname, None)
        if eager is None:
            if self._drawn or self._drawn_last:
                eager = self.drawn
            elif only is not None:  # no frame yet: whatever a frame could draw
                eager = {p for p in marked if not self.effect.programs[p].varyings}
            else:
                eager = set()
        now = [p for p in marked if p in eager]
        errors = self._compile(now)
        return BuildResult(not errors, errors, self.warnings)

    def _source_files(self, pname: str) -> list[Path]:
        hit = self._sources.get(pname)
        if hit is not None:
            return hit
        spec = self.effect.programs[pname]
        # which files a stage includes does not depend on the defines (every #include is
        # resolved, whatever #if is around it): a compile-time variant shares the list of one
        # read already (displacement's variants were each preprocessed again on every reload,
        # ~3 ms apiece, before its new frame)
        key = _stages_key(spec)
        if key is not None:
            for other, files in self._sources.items():
                if _stages_key(self.effect.programs[other]) == key:
                    self._sources[pname] = files
                    return files
        files: list[Path] = []
        for stage in spec.stages().values():
            try:
                pre = preprocess(self.shader_path(stage), dict(spec.defines), [self.folder])
            except (ShaderError, ValueError):
                continue
            files.extend(f for f in pre.files if f not in files)
        self._sources[pname] = files
        return files

    def stale(self) -> list[str]:
        """Programs built before whose files changed since (rebuilt by :meth:`build_pending`)."""
        return [p for p in self.effect.programs if p in self._pending and
                (p in self.programs or p in self.errors)]

    def build_pending(self, limit: int | None = None) -> int:
        """Rebuild stale programs (built before, files changed since), at most ``limit``; call
        after the new frame is on screen. Programs never used stay lazy. Returns how many."""
        stale = self.stale()
        self._compile(stale[:limit])
        return len(stale[:limit])

    def build_all(self) -> BuildResult:
        """Compile every declared program now (``shaderplay`` tools that check all variants)."""
        self._compile([p for p in self.effect.programs if p in self._pending])
        return BuildResult(not self.errors, dict(self.errors), self.warnings)

    def _compile(self, names: list[str]) -> dict[str, ShaderError]:
        errors: dict[str, ShaderError] = {}
        for pname in names:
            spec = self.effect.programs.get(pname)
            self._pending.discard(pname)
            if spec is None:
                continue
            stages = {s: self.shader_path(f) for s, f in spec.stages().items()}
            try:
                b = build_program(self.ctx, stages, dict(spec.defines), [self.folder],
                                  spec.varyings)
            except ShaderError as e:
                errors[pname] = e
                self.errors[pname] = e  # an error stays until its program builds again
                continue
            self.errors.pop(pname, None)
            old = dict.get(self.programs, pname)
            dict.__setitem__(self.programs, pname, b.program)
            self.builds[pname] = b
            self.build_count += 1
            self._unchecked[pname] = None  # checked after the next frame that draws it
            for key in [k for k in self.unset if k[0] == pname]:
                del self.unset[key]
            if old is not None:
                self.renderer.forget_program(old)
                old.release()
        if names:
            self.warnings = self.check_schema()
            for w in self.warnings:
                if w not in self._logged:
                    self._logged.add(w)
                    log.warning(w)
        return errors

    def check_schema(self) -> list[str]:
        """Warn about declared parameters with no active uniform or a different type (a
        missing uniform only once every program is built: it may live in one not built yet)."""
        active: dict[str, str] = {}
        for prog in self.programs.values():
            for name in prog:
                member = prog[name]
                gl_type = getattr(member, "gl_type", None)
                if gl_type is not None:
                    active[name] = _GL_TYPE_NAMES.get(gl_type, str(gl_type))
        if not self.programs:
            return []
        baked = {p for b in getattr(self.effect, "bakes", []) for p in b.params}
        if any(p not in self.programs for p in self.effect.programs):
            baked |= {p.id for p in self.schema if p.uniform not in active}
        return self.schema.check_program(active, skip=baked)

    @property
    def files(self) -> list[Path]:
        """Every file the programs were built from (includes, transitively), or would be built
        from (a program not compiled yet is preprocessed: includes are resolved, no GL)."""
        out: list[Path] = []
        for b in self.builds.values():
            out.extend(f for f in b.files if f not in out)
        for pname in self.effect.programs:
            if pname not in self.builds:
                out.extend(f for f in self._source_files(pname) if f not in out)
        for spec in self.effect.programs.values():
            for f in spec.stages().values():
                p = self.shader_path(f).resolve()
                if p not in out:
                    out.append(p)
        return out

    # --- textures ----------------------------------------------------------------------------
    def texture(self, name: str) -> Any:
        """A data texture from the effect folder or assets/, loaded once (linear, upright)."""
        if name not in self.textures:
            from shaderplay.textures import load_texture
            self.textures[name] = load_texture(self.ctx, name, [self.folder])
        return self.textures[name]

    def target(self, name: str, out_size: tuple[int, int]) -> RenderTarget:
        spec = next((t for t in self.effect.targets if t.name == name), None)
        if spec is None:
            known = ", ".join(t.name for t in self.effect.targets) or "(none)"
            raise KeyError(f"effect {self.effect.name!r} declares no target {name!r}: {known}")
        size = spec.size or (max(1, round(out_size[0] * spec.scale)),
                             max(1, round(out_size[1] * spec.scale)))
        rt = self.targets.get(name)
        if rt is None or rt.size != size:
            if rt is not None:
                rt.release()
            rt = self.targets[name] = make_target(self.ctx, spec, size)
        return rt

    # --- the current mesh ------------------------------------------------------------------
    def bind_mesh(self, mesh: Mesh) -> AttributeStore:
        """The effect's vertex data for ``mesh``; on a new mesh the old one's data and per-mesh
        resources are released and ``Effect.on_mesh`` runs."""
        if self._mesh is not mesh or self._store is None:
            self.release_mesh()
            self._mesh, self._store = mesh, AttributeStore(mesh)
            self.effect.on_mesh(MeshData(mesh, self._store))
        return self._store

    def release_mesh(self) -> None:
        """Forget the current mesh's attributes and per-mesh resources (mesh change, reload)."""
        if self._store is not None:
            self.renderer.forget_store(self._store)
            self._store.release()
            self.resources.release_mesh(mesh_key(self._mesh))
        self._mesh = self._store = None

    def release(self) -> None:
        self.bakes.release()
        for p in self.programs.values():
            self.renderer.forget_program(p)
            p.release()
        self.programs.clear()
        self._pending = set(self.effect.programs)
        for t in self.textures.values():
            t.release()
        self.textures.clear()
        for rt in self.targets.values():
            rt.release()
        self.targets.clear()
        self.release_mesh()
        self.resources.release()


_GL_TYPE_NAMES = {0x1406: "float", 0x8B50: "vec2", 0x8B51: "vec3", 0x8B52: "vec4",
                  0x1404: "int", 0x8B53: "ivec2", 0x8B54: "ivec3", 0x8B55: "ivec4",
                  0x1405: "uint", 0x8B56: "bool", 0x8B5E: "sampler2D", 0x8DC1: "sampler2DArray",
                  0x8B5C: "mat4", 0x8B5B: "mat3", 0x8B5A: "mat2", 0x8B60: "samplerCube"}
#: GL types of the uniforms that hold values (not samplers, images or atomic counters): those a
#: frame must set, or they read their initial value -- their GLSL names where not above
_VALUE_TYPES = {**{t: n for t, n in _GL_TYPE_NAMES.items() if "sampler" not in n},
                0x8B57: "bvec2", 0x8B58: "bvec3", 0x8B59: "bvec4", 0x8DC6: "uvec2",
                0x8DC7: "uvec3", 0x8DC8: "uvec4", 0x8B65: "mat2x3", 0x8B66: "mat2x4",
                0x8B67: "mat3x2", 0x8B68: "mat3x4", 0x8B69: "mat4x2", 0x8B6A: "mat4x3",
                0x140A: "double", 0x8FFC: "dvec2", 0x8FFD: "dvec3", 0x8FFE: "dvec4",
                0x8F46: "dmat2", 0x8F47: "dmat3", 0x8F48: "dmat4", 0x8F49: "dmat2x3",
                0x8F4A: "dmat2x4", 0x8F4B: "dmat3x2", 0x8F4C: "dmat3x4", 0x8F4D: "dmat4x2",
                0x8F4E: "dmat4x3"}
_GL_TYPE_NAMES = {**_VALUE_TYPES, **_GL_TYPE_NAMES}


class _UniformWatch:
    """A program's value uniforms as linked (name -> (GL type, value)) and the names the frames
    offered it since (see :meth:`EffectRuntime.check_unset`)."""

    __slots__ = ("prog", "initial", "passed")

    def __init__(self, prog: Any) -> None:
        #: name -> the number of components of the value offered (None: a texture, a block)
        self.passed: dict[str, int | None] = {}
        self.prog = prog
        self.initial: dict[str, tuple[int, Any]] = {}
        for name in prog:
            member = prog[name]
            gl_type = getattr(member, "gl_type", None)
            if gl_type in _VALUE_TYPES and not name.startswith("gl_"):
                try:
                    self.initial[name] = (gl_type, member.value)
                except Exception:  # pragma: no cover - a type moderngl cannot read back
                    pass


def _components(v: Any) -> int | None:
    """How many numbers a uniform value offered to a program holds (None: not numbers)."""
    if isinstance(v, (bool, int, float)):
        return 1
    if isinstance(v, (bytes, bytearray)):  # written as it is: the host's float32 matrices
        return len(v) // 4
    size = getattr(v, "size", None)  # a numpy array
    if isinstance(size, int):
        return size
    if isinstance(v, (tuple, list)) and all(isinstance(x, (bool, int, float)) for x in v):
        return len(v)
    return None


def _type_components(name: str) -> int | None:
    """The numbers a GLSL value type holds: float 1, vec3 3, mat4 16, mat2x3 6."""
    import re

    m = re.fullmatch(r"[dibu]?(?:vec(\d)|mat(\d)(?:x(\d))?)", name)
    if m is None:
        return 1 if name in ("float", "int", "uint", "bool", "double") else None
    if m.group(1):
        return int(m.group(1))
    return int(m.group(2)) * int(m.group(3) or m.group(2))


def _fmt_value(v: Any) -> str:
    """A uniform's value as the warning shows it: 0.0, (0.0, 0.0, 0.0), [0, 0]."""
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, (tuple, list)):
        inner = ", ".join(_fmt_value(x) for x in v)
        return f"({inner})" if isinstance(v, tuple) else f"[{inner}]"
    return str(v)


class SceneMatrices(NamedTuple):
    """A scene's matrices at a viewport size (plain float rows), and the standard uniforms made
    of them."""

    view: Rows
    proj: Rows
    eye: tuple[float, float, float]
    near: float
    far: float
    uniforms: dict[str, Any]


def scene_matrices(scene: Scene, size: tuple[int, int]) -> SceneMatrices:
    """The camera's view and projection at ``size``, and every standard uniform that follows from
    them, the model matrix and the light (inverses, products, the light in object space).

    In plain floats (float64, as numpy's): no numpy import for a process that renders one PNG,
    and 4x4 products in Python are quicker than numpy's calls on such small arrays."""
    cam, aspect = scene.camera, size[0] / size[1]
    if type(cam) is Camera:
        v, p, eye = cam.view_rows(), cam.projection_rows(aspect), cam.eye_tuple()
    else:  # a subclass may compute its matrices its own way (numpy arrays)
        v, p = rows_of(cam.view()), rows_of(cam.projection(aspect))
        eye = tuple(float(x) for x in cam.eye())
    near, far = float(cam.near), float(cam.far_plane())
    m = model_rows(scene)
    mv = mat_mul(v, m)
    inv_m, normal_m = _model_inverses(m)
    inv_v, inv_p = mat_inverse(v), mat_inverse(p)
    eye_obj = tuple(r[0] * eye[0] + r[1] * eye[1] + r[2] * eye[2] + r[3] for r in inv_m[:3])
    if scene.headlight:
        light = (inv_v[0][2], inv_v[1][2], inv_v[2][2])  # the view's +z (towards the eye)
    elif type(scene.light) is Light:
        light = scene.light.dir_tuple()
    else:
        light = tuple(float(x) for x in scene.light.dir_normalised())
    lo = tuple(r[0] * light[0] + r[1] * light[1] + r[2] * light[2] for r in inv_m[:3])
    n = max(math.sqrt(lo[0] * lo[0] + lo[1] * lo[1] + lo[2] * lo[2]), 1e-12)
    light_obj = (lo[0] / n, lo[1] / n, lo[2] / n)
    mats = {"u_model": m, "u_view": v, "u_proj": p, "u_model_view": mv,
            "u_mvp": mat_mul(p, mv), "u_inv_view": inv_v, "u_inv_proj": inv_p,
            "u_view_proj": mat_mul(p, v), "u_inv_view_proj": mat_mul(inv_v, inv_p)}
    # column-major float32, as GLSL reads a mat4 (gl_bytes)
    uniforms: dict[str, Any] = {name: column_major_f32(x) for name, x in mats.items()}
    uniforms["u_normal_matrix"] = column_major_f32(normal_m)  # a mat3
    uniforms.update({
        "u_near": near, "u_far": far,
        "u_eye_world": eye, "u_eye_obj": eye_obj,
        "u_light_dir": light, "u_light_dir_obj": light_obj,
        "u_light_color": tuple(float(c) for c in scene.light.color),
        "u_ambient": float(scene.light.ambient),
    })
    return SceneMatrices(v, p, eye, near, far, uniforms)


@functools.lru_cache(maxsize=8)
def _model_inverses(model: Rows) -> tuple[Rows, Rows]:
    """The model matrix's inverse and its normal matrix (the inverse transpose of the upper
    3x3): it hardly ever changes."""
    inv3 = mat_inverse(tuple(r[:3] for r in model[:3]))
    return mat_inverse(model), tuple(zip(*inv3, strict=True))


def _scene_key(scene: Scene, size: tuple[int, int]) -> tuple | None:
    """What :func:`scene_matrices` depends on, or None for a scene it cannot tell (a camera,
    light or scene subclass may compute its matrices from anything)."""
    cam, light = scene.camera, scene.light
    if type(scene) is not Scene or type(cam) is not Camera or type(light) is not Light:
        return None
    return (cam.yaw, cam.pitch, cam.distance, tuple(cam.target), cam.fov, cam.near, cam.far,
            tuple(light.direction), tuple(light.color), light.ambient, bool(scene.headlight),
            model_rows(scene), tuple(size))


class _FrameArray:
    """A matrix or vector of a :class:`Frame` as a numpy array of its own, made on first read
    (from the renderer's plain floats); an effect may change or replace it."""

    def __init__(self, make: Callable[[Frame], Any]) -> None:
        self.make = make

    def __set_name__(self, owner: type, name: str) -> None:
        self.slot = "_" + name

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return self
        d = obj.__dict__
        v = d.get(self.slot)
        if v is None:
            v = d[self.slot] = self.make(obj)
        return v

    def __set__(self, obj: Any, value: Any) -> None:
        obj.__dict__[self.slot] = value


class Frame:
    """What :meth:`Effect.render` draws with: the effect's programs and targets, the mesh, the
    standard uniforms, host-owned resources made from arrays, and per-draw state.

    Every draw takes its state as keywords (see :class:`~shaderplay.drawstate.DrawState`) and
    restores the default afterwards, so nothing one draw sets leaks into the next.
    """

    #: the scene's matrices (numpy float64 arrays of the frame's own: an effect may change
    #: them; the renderer's stay as computed) and the eye in world space
    model = _FrameArray(lambda f: f.scene.model)
    view = _FrameArray(lambda f: np.array(f._matrices.view))
    proj = _FrameArray(lambda f: np.array(f._matrices.proj))
    eye_world = _FrameArray(lambda f: np.array(f._matrices.eye))

    def __init__(self, renderer: Renderer, runtime: EffectRuntime, values: dict[str, Any],
                 mesh: GpuMesh, scene: Scene, size: tuple[int, int], time: float,
                 output: RenderTarget) -> None:
        self.renderer, self.runtime = renderer, runtime
        #: the raw moderngl context: for reading, never for creating objects (they would leak)
        self.ctx = renderer.ctx
        self.values, self._mesh, self.scene = values, mesh, scene
        self.size, self.time, self.output = size, time, output
        self.effect = runtime.effect
        self._attrs = runtime.bind_mesh(mesh.mesh)
        self._mesh_data = MeshData(mesh.mesh, self._attrs)
        #: whether this frame used the mesh (drew or captured it, read :attr:`mesh` or
        #: :attr:`mesh_data`, composed an effect that did): ``render --mesh`` says when a
        #: full-screen effect's values draw no mesh at all
        self.mesh_used = False
        m = self._matrices = renderer.scene_matrices(scene, size)
        self.near, self.far = m.near, m.far
        self._scene_uniforms = m.uniforms
        self._std = self._standard_uniforms()
        self._param_uniforms = runtime.schema.uniforms(values)

    @property
    def mesh(self) -> GpuMesh:
        """The scene's mesh on the GPU (``.mesh``: its CPU data; ``.vao(...)``)."""
        self.mesh_used = True
        return self._mesh

    @property
    def mesh_data(self) -> MeshData:
        """The current mesh as the effect sees it (positions, faces, attached vertex data...)."""
        self.mesh_used = True
        return self._mesh_data

    def _standard_uniforms(self) -> dict[str, Any]:
        """The standard uniforms (docs/plugins.md): the scene's matrices, light and eye (computed
        once per camera, light, model and size: :meth:`Renderer.scene_matrices`), then what
        changes every frame (time) or with the mesh."""
        w, h = self.size
        return {
            **self._scene_uniforms,
            "u_viewport": (float(w), float(h)), "u_pixel_size": (1.0 / w, 1.0 / h),
            "u_time": float(self.time), "u_resolution": (float(w), float(h)),
            "u_has_uvs": int(self._mesh.mesh.has_uvs),
            "u_mesh_radius": float(self._mesh.mesh.radius()),
        }

    # --- resources -----------------------------------------------------------------------
    def program(self, name: str, uniforms: Mapping[str, Any] | None = None,
                textures: Mapping[str, TextureLike] | None = None,
                buffers: Mapping[str, moderngl.Buffer] | None = None
                ) -> moderngl.Program | moderngl.ComputeShader:
        """The effect's program ``name`` with standard, parameter and given uniforms set, the
        parameter textures and ``textures`` bound to units, ``buffers`` bound to their blocks."""
        rt = self.runtime
        try:
            prog = rt.programs[name]
        except KeyError:
            err = rt.errors.get(name)
            if err:
                raise ShaderError(str(err)) from None
            raise EffectError(f"effect {self.effect.name!r} has no program {name!r} (its "
                              f"programs: {', '.join(sorted(self.effect.programs)) or 'none'})"
                              ) from None
        if name not in rt._drawn_last or name not in rt.drawn_with:  # values that draw it
            rt.drawn_with[name] = dict(self.values)
        if name in rt._unchecked:  # its first frame since it was built: what sets what
            rt.watch_uniforms(name, prog, (self._std, self._param_uniforms, uniforms or (),
                                           textures or (), buffers or ()))
        elif rt.unset and uniforms:  # warned: a later frame may set it after all
            rt.set_after_all(name, uniforms)
        # prog.get, not `name in prog`: moderngl's Program has no __contains__, so `in` walks
        # every member for each of the ~30 names a draw offers (~500 steps a frame)
        member = prog.get
        unit = 0
        for p in self.runtime.schema:
            if p.type == "texture":
                m = member(p.uniform, None)
                if m is not None:
                    self.runtime.texture(self.values[p.id]).use(unit)
                    m.value = unit
                    unit += 1
        for uname, tex in (textures or {}).items():
            m = member(uname, None)
            if m is not None:
                tex.use(unit)
                m.value = unit
                unit += 1
        for binding, (bname, buf) in enumerate((buffers or {}).items()):
            block = member(bname, None)
            if block is None:
                continue
            if type(block).__name__ == "StorageBlock":
                buf.bind_to_storage_buffer(binding)
            else:
                buf.bind_to_uniform_block(binding)
            block.binding = binding
        for src in (self._std, self._param_uniforms):
            for uname, value in src.items():
                m = member(uname, None)
                if m is not None:
                    _set_uniform(m, value)
        for uname, value in (uniforms or {}).items():  # the plugin's own: its mistakes named
            m = member(uname, None)
            if m is None:
                self.runtime.note_missing_uniform(name, uname)
                continue
            try:
                _set_uniform(m, value)
            except (TypeError, ValueError, OverflowError, struct.error) as e:
                raise EffectError(f"uniform {uname!r} of program {name!r}: {value!r} does "
                                  f"not fit it ({e})") from None
        return prog

    def target(self, name: str) -> RenderTarget:
        """One of the effect's declared :class:`Target` s, sized for this frame."""
        return self.runtime.target(name, self.size)

    def texture(self, name: str) -> moderngl.Texture:
        """A texture file of the effect's folder or ``assets/`` (8-bit, 16-bit or float,
        loaded at its full precision as linear data, upright), loaded once."""
        return self.runtime.texture(name)

    def bake(self, name: str) -> np.ndarray | dict[str, np.ndarray] | None:
        """The result of the effect's :class:`~shaderplay.effect.Bake` ``name`` for this mesh
        and the bake's listed values (see :mod:`shaderplay.bake`): headless it is computed (or
        loaded from the cache) before this returns; in the window it is None until done."""
        return self.runtime.bakes.get(self, name)

    def cubemap(self, source: str | Sequence[str], size: int = 256) -> moderngl.TextureCube:
        """An environment cube map: "sky" | "studio" | "checker" | an equirectangular image |
        six face images (+X -X +Y -Y +Z -Z); cached, released with the effect (app/cubemaps.py)."""
        from shaderplay.cubemaps import environment
        return environment(self.runtime, source, size)

    def cube_views(self, center: Sequence[float] = (0.0, 0.0, 0.0), near: float = 0.05,
                   far: float = 50.0) -> tuple[list[np.ndarray], np.ndarray]:
        """Six view matrices out of ``center`` (+X -X +Y -Y +Z -Z) and their 90° projection."""
        from shaderplay.cubemaps import cube_views
        return cube_views(center, near, far)

    def texture_from_array(self, key: str, data: np.ndarray | Callable[[], np.ndarray], *,
                           kind: str = "2d", sampler: Sampler | None = None,
                           version: Hashable = None, per_mesh: bool = False,
                           cache: bool = False) -> TextureLike:
        """A host-owned texture made from ``data`` (an array, or a callable returning one, called
        only when the texture is (re)built). ``kind``: ``2d`` (H, W[, C]), ``2d_array`` and ``3d``
        (L, H, W[, C]), ``cube`` (6, S, S[, C], faces +X -X +Y -Y +Z -Z). uint8 and uint16 are
        normalised, float16/float32 kept. Built once per ``key``; rebuilt when ``version``
        changes; ``per_mesh`` ties it to the current mesh (released when the mesh changes).
        ``cache``: a callable's array is also kept on disk for the next process, keyed by the
        plugin's Python sources, ``key``, ``version`` and the mesh (see shaderplay.texcache: the
        callable must depend on nothing else)."""
        mk = self.mesh_data.key if per_mesh else None
        return self.runtime.resources.texture(key, data, kind, sampler or Sampler(), version, mk,
                                              cache=cache)

    def buffer(self, key: str, data: np.ndarray | Callable[[], np.ndarray], *,
               version: Hashable = None, per_mesh: bool = False) -> moderngl.Buffer:
        """A host-owned GPU buffer with ``data``'s bytes (uniform or storage block contents;
        the std140/std430 layout is the caller's), bound by block name with ``buffers=``."""
        mk = self.mesh_data.key if per_mesh else None
        return self.runtime.resources.buffer(key, data, version, mk)

    def set_attribute(self, name: str, array: np.ndarray, per: str = "vertex") -> None:
        """Attach a per-vertex (or per-face) array to the current mesh as input ``name``."""
        self.mesh_data.set_attribute(name, array, per)

    def read(self, target: RenderTarget | None = None, attachment: int = 0,
             dtype: str = "f4") -> np.ndarray:
        """A target's colour attachment as an (H, W, C) array, row 0 at the bottom."""
        rt = self.renderer.readable(target or self.output)  # a multisampled output: resolved
        tex = rt.colors[attachment]
        comps = tex.components
        raw = tex.read() if dtype == tex.dtype else rt.fbo.read(
            components=comps, attachment=attachment, dtype=dtype)
        np_dtype = {"f4": np.float32, "f2": np.float16, "f1": np.uint8}[dtype]
        w, h = rt.size
        return np.frombuffer(raw, np_dtype).reshape(h, w, comps).copy()

    # --- drawing -------------------------------------------------------------------------
    @property
    def draw_count(self) -> int:
        """Draw calls (and dispatches) issued since this frame began."""
        return self.renderer.draw_count

    def use(self, target: RenderTarget | None = None) -> RenderTarget:
        rt = target or self.output
        rt.fbo.use()
        self.ctx.viewport = (0, 0, *rt.size)
        return rt

    def clear(self, target: RenderTarget | None = None, color: tuple | None = None,
              depth: float = 1.0) -> None:
        """Clear a target (default: the output, to the scene background in linear light)."""
        rt = self.use(target)
        drawstate.restore(self.ctx, rt.fbo)  # masks on: a clear always clears everything
        if color is None:
            color = (*self.renderer.background_linear(self.scene), 1.0)
        rt.fbo.clear(*(tuple(color) + (1.0,) * (4 - len(color))), depth=depth)

    def _begin(self, target: RenderTarget | None, state: dict[str, Any],
               depth_default: bool = True) -> RenderTarget:
        st = drawstate.make_state(**{"depth_test": depth_default, **state})
        rt = self.use(target)
        drawstate.apply(self.ctx, rt.fbo, st)
        self.renderer.draw_count += 1
        return rt

    def _end(self, rt: RenderTarget) -> None:
        drawstate.restore(self.ctx, rt.fbo)

    def draw_mesh(self, program: str, target: RenderTarget | None = None, mode: str = "triangles",
                  uniforms: Mapping[str, Any] | None = None,
                  textures: Mapping[str, TextureLike] | None = None,
                  buffers: Mapping[str, moderngl.Buffer] | None = None, instances: int = 1,
                  stride: int = 1, **state: Any) -> None:
        """Draw the scene's mesh with one of the effect's programs.

        ``mode``: ``triangles``; ``adjacency`` (GL_TRIANGLES_ADJACENCY, six indices a face, for
        geometry shaders); ``points`` (one point per vertex). ``instances`` > 1 draws the mesh
        that many times in one call (``gl_InstanceID``). ``state``: ``cull``, ``depth_test``,
        ``depth_func``, ``depth_write``, ``blend``, ``color_mask``, ``polygon_offset`` — for this
        draw only.
        """
        import moderngl

        if mode not in _MODES:
            raise ValueError(f"draw mode {mode!r} is not one of {sorted(_MODES)}")
        prog = self.program(program, uniforms, textures, buffers)
        rt = self._begin(target, state)
        vao = self.mesh.vao(prog, mode, self._attrs)
        gl_mode = {"triangles": moderngl.TRIANGLES, "adjacency": moderngl.TRIANGLES_ADJACENCY,
                   "points": moderngl.POINTS, "lines": moderngl.LINES}[mode]
        try:
            vao.render(gl_mode, instances=instances)
        finally:
            self._end(rt)

    def capture_mesh(self, program: str, mode: str = "adjacency", record_bytes: int = 16,
                     max_records: int | None = None,
                     uniforms: Mapping[str, Any] | None = None) -> tuple[bytes, int]:
        """Run the mesh through a program with transform-feedback ``varyings`` (no rasterising).

        Returns the captured bytes (``record_bytes`` per output vertex) and the number of
        primitives the geometry/vertex stage emitted. ``max_records`` defaults to 4 per input
        primitive (a points-out GS emitting up to 4 records each).
        """
        import moderngl

        if mode not in _MODES:
            raise ValueError(f"draw mode {mode!r} is not one of {sorted(_MODES)}")
        prog = self.program(program, uniforms)
        self.use()
        vao = self.mesh.vao(prog, mode, self._attrs)
        m = self.mesh.mesh
        count = {"triangles": 3 * m.face_count, "adjacency": 6 * m.face_count,
                 "points": m.vertex_count, "lines": m.vertex_count}[mode]
        prims = {"triangles": m.face_count, "adjacency": m.face_count}.get(mode, m.vertex_count)
        records = max_records if max_records is not None else 4 * prims
        gl_mode = {"triangles": moderngl.TRIANGLES, "adjacency": moderngl.TRIANGLES_ADJACENCY,
                   "points": moderngl.POINTS, "lines": moderngl.LINES}[mode]
        buf = self.ctx.buffer(reserve=max(1, records * record_bytes))
        query = self.ctx.query(primitives=True)
        try:
            with query:
                vao.transform(buf, mode=gl_mode, vertices=count)
            data = buf.read()
        finally:
            buf.release()
        return data, int(query.primitives)

    def copy(self, dst: RenderTarget, src: RenderTarget | None = None) -> None:
        """Copy colour and depth of ``src`` (default: the output) into ``dst`` (same sizes);
        a multisampled output is resolved (colour: the mean of the samples; depth: sample 0)."""
        dst, src = dst or self.output, src or self.output
        if tuple(dst.size) != tuple(src.size):  # GL would crop (or refuse, multisampled)
            def which(t: RenderTarget) -> str:
                return "the output" if t is self.output else \
                    f"target {getattr(getattr(t, 'spec', None), 'name', '?')!r}"
            raise EffectError(
                f"copy: {which(dst)} is {dst.size[0]}x{dst.size[1]} but {which(src)} is "
                f"{src.size[0]}x{src.size[1]}: copy needs the same size (to scale, draw the "
                f"source as a texture with draw_fullscreen)")
        if not self.renderer.copy_resolving(dst, src):
            self.ctx.copy_framebuffer(dst.fbo, src.fbo)

    def draw_effect(self, name: str, values: Mapping[str, Any] | None = None) -> None:
        """Render another effect's look into this frame's output (a base pass to draw over).

        ``values`` override that effect's defaults; its programs are built once per renderer.
        """
        if name == self.effect.name:
            raise ValueError(f"effect {name!r} cannot compose itself")
        rt = self.renderer.effect_runtime(name)
        self.runtime.composed.add(name)
        vals = rt.schema.defaults()
        vals.update(values or {})
        sub = Frame(self.renderer, rt, vals, self._mesh, self.scene, self.size, self.time,
                    self.output)
        try:
            rt.effect.render(sub)
            if rt._unchecked:
                rt.check_unset()
        finally:
            self.mesh_used = self.mesh_used or sub.mesh_used
        drawstate.restore(self.ctx, self.use().fbo)

    def draw_fullscreen(self, program: str, target: RenderTarget | None = None,
                        uniforms: Mapping[str, Any] | None = None,
                        textures: Mapping[str, TextureLike] | None = None,
                        buffers: Mapping[str, moderngl.Buffer] | None = None, **state: Any) -> None:
        """One full-screen triangle (the vertex shader makes it from gl_VertexID); no depth
        test unless ``depth_test=True``."""
        prog = self.program(program, uniforms, textures, buffers)
        rt = self._begin(target, state, depth_default=False)
        try:
            self.renderer.empty_vao(prog).render(vertices=3)
        finally:
            self._end(rt)

    def draw_points(self, program: str, count: int, target: RenderTarget | None = None,
                    uniforms: Mapping[str, Any] | None = None,
                    textures: Mapping[str, TextureLike] | None = None,
                    buffers: Mapping[str, moderngl.Buffer] | None = None, **state: Any) -> None:
        """``count`` attribute-less points (positions computed from gl_VertexID)."""
        import moderngl

        prog = self.program(program, uniforms, textures, buffers)
        rt = self._begin(target, state)
        try:
            self.renderer.empty_vao(prog).render(moderngl.POINTS, vertices=count)
        finally:
            self._end(rt)

    def draw_vertices(self, program: str, count: int, mode: str = "triangles",
                      target: RenderTarget | None = None,
                      uniforms: Mapping[str, Any] | None = None,
                      textures: Mapping[str, TextureLike] | None = None,
                      buffers: Mapping[str, moderngl.Buffer] | None = None, instances: int = 1,
                      **state: Any) -> None:
        """``count`` attribute-less vertices as ``mode`` primitives (``triangles``, ``lines``,
        ``points``): the vertex shader makes them from gl_VertexID (and gl_InstanceID)."""
        import moderngl

        gl_mode = {"triangles": moderngl.TRIANGLES, "lines": moderngl.LINES,
                   "points": moderngl.POINTS}.get(mode)
        if gl_mode is None:
            raise ValueError(f"draw_vertices mode {mode!r} is not triangles, lines or points")
        prog = self.program(program, uniforms, textures, buffers)
        rt = self._begin(target, state)
        try:
            self.renderer.empty_vao(prog).render(gl_mode, vertices=count, instances=instances)
        finally:
            self._end(rt)

    def dispatch(self, program: str, groups: tuple[int, int, int] | int,
                 uniforms: Mapping[str, Any] | None = None,
                 textures: Mapping[str, TextureLike] | None = None,
                 buffers: Mapping[str, moderngl.Buffer] | None = None) -> None:
        """Run a compute program (``Program(compute=...)``) over ``groups`` work groups, then
        make its writes visible to everything after it (a full memory barrier)."""
        prog = self.program(program, uniforms, textures, buffers)
        if not hasattr(prog, "run"):
            raise ShaderError(f"effect {self.effect.name!r}: program {program!r} is not a "
                              "compute shader (declare it as Program(compute=...))")
        g = (groups, 1, 1) if isinstance(groups, int) else tuple(groups) + (1,) * (3 - len(groups))
        self.renderer.draw_count += 1
        prog.run(*g)
        self.ctx.memory_barrier()


def _set_uniform(member: Any, value: Any) -> None:
    if isinstance(value, bytes):
        member.write(value)
    else:
        member.value = value


def load_runtime(renderer: Renderer, registry: Any, name: str,
                 runtime_cls: type[EffectRuntime] | None = None) -> EffectRuntime:
    """Effect ``name`` of ``registry`` instantiated and built (its ``__init__`` and ``on_load``
    guarded as plugin code); a build error or a raising plugin releases it and raises."""
    from shaderplay.registry import call_plugin

    cls = registry.load(name)
    folder = registry.entry(name).folder
    rt = (runtime_cls or EffectRuntime)(renderer, call_plugin(name, folder, "__init__", cls),
                                        folder)
    result = rt.build()
    if not result.ok:
        rt.release()
        raise next(iter(result.errors.values()))
    try:
        call_plugin(name, folder, "on_load", rt.effect.on_load)
    except BaseException:
        rt.release()
        raise
    return rt


class Renderer:
    """Context-wide rendering: meshes on the GPU, the linear output target, the present pass."""

    OUTPUT = Target("__output__", components=4, dtype="f2", depth=True)
    #: the single-sample copy of a multisampled output, which the present pass reads
    RESOLVED = Target("__resolved__", components=4, dtype="f2", depth=False)

    def __init__(self, ctx: Any, msaa: int = DEFAULT_MSAA) -> None:
        self.ctx = ctx
        #: samples per pixel of the output target (0 or 1: off); clamped to what GL offers
        self.msaa = msaa
        self._meshes: dict[int, GpuMesh] = {}
        self._empty: dict[int, Any] = {}
        self._output: RenderTarget | None = None
        #: kept output targets by (size, samples): (output, its resolved copy or None)
        self._outputs: dict[tuple, tuple[RenderTarget, RenderTarget | None]] = {}
        self._warned_samples = False
        #: where composed effects (:meth:`Frame.draw_effect`) come from; discovered when unset
        self.registry: Any = None
        self._composed: dict[str, EffectRuntime] = {}
        #: "block": a bake runs to the end when asked for (headless); "chunked": a little
        #: each frame (the window sets this), see shaderplay.bake
        self.bake_mode = "block"
        #: draw calls issued in the current frame (reset by :meth:`render`)
        self.draw_count = 0
        self.render_serial = 0
        #: the host's own passes, each built when first needed: copy_ms (a multisampled output
        #: copied or read as one sample), present (single-sample output -> sRGB), present_ms
        #: (the samples' mean -> sRGB in one pass, every multisampled frame)
        self._programs: dict[str, Any] = {}
        #: (texture name, samples asked for) -> the samples per pixel it really has
        self._true_samples: dict[tuple[int, int], int] = {}
        #: scene_matrices of the last few (scene, size) keys: a frame whose camera, light and
        #: model did not change (tuning a slider, an animated effect) computes none of them
        self._scene_matrices: dict[tuple, SceneMatrices] = {}

    #: scenes whose matrices are kept (the window's view, thumbnails, captures at other sizes)
    SCENE_MATRICES_KEPT = 16

    def scene_matrices(self, scene: Scene, size: tuple[int, int]) -> SceneMatrices:
        """:func:`scene_matrices`, kept for the last :attr:`SCENE_MATRICES_KEPT` scenes (by
        value: the camera's, light's and model's numbers and the size; treat the result as
        read-only): a frame whose camera, light and model did not change computes none of them."""
        key = _scene_key(scene, size)
        if key is None:
            return scene_matrices(scene, size)
        kept = self._scene_matrices
        m = kept.get(key)
        if m is None:
            m = kept[key] = scene_matrices(scene, size)
            while len(kept) > self.SCENE_MATRICES_KEPT:
                del kept[next(iter(kept))]
        return m

    def forget_program(self, program: Any) -> None:
        for gm in self._meshes.values():
            gm.forget_program(program)
        entry = self._empty.pop(id(program), None)
        if entry is not None:
            entry[1].release()

    def forget_store(self, store: AttributeStore) -> None:
        for gm in self._meshes.values():
            gm.forget_store(store)

    def effect_runtime(self, name: str) -> EffectRuntime:
        """Another effect's runtime for composing (built once; a build error raises)."""
        rt = self._composed.get(name)
        if rt is None:
            if self.registry is None:
                raise EffectError(f"cannot compose effect {name!r}: this renderer was given no "
                                  "effect registry to load it from")
            rt = self._composed[name] = load_runtime(self, self.registry, name)
        return rt

    def gpu_mesh(self, mesh: Mesh) -> GpuMesh:
        key = id(mesh)
        gm = self._meshes.get(key)
        if gm is None or gm.mesh is not mesh:
            gm = self._meshes[key] = GpuMesh(self.ctx, mesh)
        return gm

    def drop_mesh(self, mesh: Mesh) -> None:
        gm = self._meshes.pop(id(mesh), None)
        if gm is not None:
            gm.release()

    def empty_vao(self, program: Any) -> Any:
        if id(program) not in self._empty:
            self._empty[id(program)] = (program, self.ctx.vertex_array(program, []))
        return self._empty[id(program)][1]

    @staticmethod
    def background_linear(scene: Scene) -> tuple[float, float, float]:
        from shaderplay.color import srgb_to_linear
        return tuple(srgb_to_linear(c) for c in scene.background)

    #: output targets kept by size: the window draws its viewport and, in the same frame, the
    #: sweep panel's thumbnails; each size change would otherwise reallocate the target
    KEEP_OUTPUTS = 3

    def samples(self) -> int:
        """The output's samples per pixel: :attr:`msaa`, at most ``ctx.max_samples`` (1: off)."""
        want = max(1, int(self.msaa or 1))
        most = max(1, int(self.ctx.max_samples))
        if want > most and not self._warned_samples:
            self._warned_samples = True
            log.warning("MSAA %dx is not available on this renderer: using %dx", want, most)
        return min(want, most)

    def output_target(self, size: tuple[int, int]) -> RenderTarget:
        """The linear float target effects draw into; multisampled (renderbuffers, not
        textures: copy it into a target to sample it) when :meth:`samples` > 1."""
        key = (tuple(size), self.samples())
        kept = self._outputs.pop(key, None) or self._make_output(*key)
        self._outputs[key] = kept  # most recently used last
        while len(self._outputs) > self.KEEP_OUTPUTS:
            old = self._outputs.pop(next(iter(self._outputs)))
            for rt in old:
                if rt is not None:
                    rt.release()
        self._output = kept[0]
        return self._output

    def _make_output(self, size: tuple[int, int], samples: int) -> tuple:
        if samples <= 1:
            return make_target(self.ctx, self.OUTPUT, size), None
        # multisample textures (not renderbuffers): copy_ms.frag and present_ms.frag read
        # their samples
        color = self.ctx.texture(size, 4, samples=samples, dtype="f2")
        depth = self.ctx.depth_texture(size, samples=samples)
        fbo = self.ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
        return (RenderTarget(self.OUTPUT, size, [color], depth, fbo),
                make_target(self.ctx, self.RESOLVED, size))

    def readable(self, rt: RenderTarget) -> RenderTarget:
        """``rt``, or for the multisampled output its resolved single-sample copy (updated)."""
        resolved = next((r for o, r in self._outputs.values() if o is rt), None)
        if resolved is None:
            return rt
        if not self.copy_resolving(resolved, rt):  # (always taken: the same size, 1 colour)
            self.ctx.copy_framebuffer(resolved.fbo, rt.fbo)
        return resolved

    def copy_resolving(self, dst: RenderTarget, src: RenderTarget) -> bool:
        """Copy a multisampled ``src`` (the output) into a single-sample ``dst`` of its size
        with the host's own pass (glsl/copy_ms.frag) instead of glBlitFramebuffer; False (and
        nothing done) for any other pair: the caller blits. The state is put back as the blit
        leaves it: a plugin reading the output mid-frame (Frame.read) and then drawing with its
        own moderngl calls draws into what was bound."""
        import moderngl

        color, depth = src.color, src.depth
        if (color is None or getattr(color, "samples", 0) <= 1 or len(src.colors) != 1
                or len(dst.colors) != 1 or getattr(dst.color, "samples", 0) > 1
                or tuple(dst.size) != tuple(src.size)
                or (dst.depth is not None and getattr(depth, "samples", 0) <= 1)):
            return False
        prog = self.host_program("copy_ms")
        prev, prev_viewport = self.ctx.fbo, self.ctx.viewport
        # GL writes depth only with the depth test on: it always passes here
        drawstate.apply(self.ctx, dst.fbo, drawstate.make_state(
            depth_test=dst.depth is not None, depth_func="always", depth_write=True))
        self.ctx.viewport = (0, 0, *dst.size)
        color.use(0)
        prog["t_samples"].value = 0
        prog["u_samples"].value = self._samples_of(color)
        if dst.depth is not None:
            depth.use(1)
            prog["t_depth"].value = 1
        self.empty_vao(prog).render(moderngl.TRIANGLES, vertices=3)
        try:
            drawstate.restore(self.ctx, prev)
            self.ctx.viewport = prev_viewport
        except AttributeError:  # released since it was bound: nothing to go back to
            pass
        return True

    def host_program(self, name: str) -> Any:
        """The host's pass ``name`` (glsl/NAME.frag over the full-screen triangle), built once."""
        prog = self._programs.get(name)
        if prog is None:
            prog = self._programs[name] = build_program(
                self.ctx, {"vertex": GLSL_DIR / "fullscreen.vert",
                           "fragment": GLSL_DIR / f"{name}.frag"}).program
        return prog

    @property
    def present(self) -> Any:
        """The present pass of a single-sample output (glsl/present.frag)."""
        return self.host_program("present")

    def _samples_of(self, texture: Any) -> int:
        """The samples per pixel a multisample texture really has (llvmpipe turns 2x into 4x)."""
        key = (texture.glo, texture.samples)
        n = self._true_samples.get(key)
        if n is None:
            from shaderplay.glraw import texture_samples

            n = self._true_samples[key] = texture_samples(texture, texture.samples)
        return n

    def output_texture(self) -> Any:
        """The output as a single-sample float texture (multisampled output resolved first)."""
        return self.readable(self._output).color

    def render(self, runtime: EffectRuntime, values: dict[str, Any], mesh: Mesh, scene: Scene,
               size: tuple[int, int], time: float, dest_fbo: Any,
               dest_viewport: tuple[int, int, int, int] | None = None,
               divisor: int = 1) -> Frame:
        """Run the effect into the linear output, then encode to sRGB into ``dest_fbo``
        (``divisor``: the output is 1/divisor of the viewport's size, see :meth:`present_to`)."""
        out = self.output_target(size)
        self.draw_count = 0
        #: counts renders into the output: a window re-presenting its last image checks that
        #: nothing else (a capture, a thumbnail) rendered into the output since
        self.render_serial += 1
        # every frame starts from the default state, whatever the last one (or a plugin) left
        drawstate.restore(self.ctx, out.fbo)
        runtime.begin_frame()
        frame = Frame(self, runtime, values, self.gpu_mesh(mesh), scene, tuple(size), time, out)
        runtime.bakes.bind_attributes(frame)
        runtime.effect.render(frame)
        if runtime._unchecked:
            runtime.check_unset()
        self.present_to(dest_fbo, dest_viewport or (0, 0, *size), divisor)
        return frame

    def present_to(self, fbo: Any, viewport: tuple[int, int, int, int],
                   divisor: int = 1) -> None:
        """Linear float output -> sRGB-encoded 8-bit destination (once, the same everywhere).

        A multisampled output is resolved and encoded in one pass (glsl/present_ms.frag); its
        single-sample copy is made only when something reads it (:meth:`output_texture`).
        ``divisor`` > 1: the output was rendered at 1/divisor of the viewport (the window's
        render scale) and each of its pixels fills a divisor x divisor block, exactly."""
        image = self._output.color
        self._presented = (image, self.render_serial)
        self._present_image(image, fbo, viewport, divisor)

    def present_again(self, fbo: Any, viewport: tuple[int, int, int, int],
                      divisor: int = 1) -> None:
        """The last presented output again, without resolving it again (the window's frames
        while nothing changed); a render since then presents afresh."""
        last = getattr(self, "_presented", None)
        if last is None or last[1] != self.render_serial:
            self.present_to(fbo, viewport, divisor)
            return
        self._present_image(last[0], fbo, viewport, divisor)

    def _present_image(self, image: Any, fbo: Any, viewport: tuple[int, int, int, int],
                       divisor: int = 1) -> None:
        import moderngl

        fbo.use()
        self.ctx.viewport = viewport
        self.ctx.enable_only(0)
        image.use(0)
        if image.samples > 1:
            prog = self.host_program("present_ms")
            prog["t_samples"].value = 0
            prog["u_samples"].value = self._samples_of(image)
        else:
            prog = self.present
            prog["t_image"].value = 0
        prog["u_origin"].value = (int(viewport[0]), int(viewport[1]))
        prog["u_divisor"].value = max(1, int(divisor))
        self.empty_vao(prog).render(moderngl.TRIANGLES, vertices=3)
