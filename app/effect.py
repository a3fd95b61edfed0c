"""The effect plugin API: what an effect declares, and the frame it renders into.

An effect is a folder ``effects/<name>/`` with ``effect.py`` (one :class:`Effect` subclass), its
GLSL files and ``presets/*.json``. The class declares parameters, programs (shader files by stage)
and intermediate render targets; :meth:`Effect.render` draws passes through a :class:`Frame`.
The host owns every GL object: effects never create or release them, so hot reload and the
window work the same for every effect.

Colour contract: effects write *linear* colour into the frame's output (a float target); the host
encodes to sRGB once, in its present pass, the same for the window and for PNGs.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

from shaderplay.params import Param

if TYPE_CHECKING:  # pragma: no cover
    from shaderplay.attributes import MeshData
    from shaderplay.renderer import Frame


@dataclass(frozen=True)
class Program:
    """Shader files of one program, relative to the effect's folder (or ``app/glsl/``)."""

    vertex: str | None = None
    fragment: str | None = None
    geometry: str | None = None
    defines: Mapping[str, Any] = field(default_factory=dict)
    #: transform-feedback outputs (for tests that capture geometry-shader output)
    varyings: tuple[str, ...] = ()
    #: a compute shader (alone: ``Program(compute="bake.comp")``), run with ``frame.dispatch``
    compute: str | None = None

    def __post_init__(self) -> None:
        if self.compute and (self.vertex or self.fragment or self.geometry):
            raise ValueError("a Program is either a compute shader or vertex/geometry/fragment "
                             "stages, not both")
        if not self.compute and not self.vertex:
            raise ValueError("a Program needs a vertex shader (or compute=...)")

    def stages(self) -> dict[str, str]:
        return {s: f for s, f in (("vertex", self.vertex), ("geometry", self.geometry),
                                  ("fragment", self.fragment), ("compute", self.compute)) if f}


#: the colour formats a Target may have (moderngl's dtypes of a renderable texture)
TARGET_DTYPES = ("f1", "f2", "f4", "u1", "u2", "u4", "i1", "i2", "i4")


@dataclass(frozen=True)
class Target:
    """An intermediate render target (G-buffer, depth map, layered shells...).

    ``components``/``dtype`` describe the colour attachments (``count`` of them, 0 for a
    depth-only target); ``layers`` > 0 makes each attachment a 2D texture array for layered
    rendering (``gl_Layer`` in a geometry shader); ``scale`` is relative to the output size
    unless ``size`` fixes it. Depth is a depth *texture* with comparison off, so it can be sampled.
    ``cube=True`` makes a cube map (square ``size``): ``color`` is a ``samplerCube``, ``depth`` a
    depth cube map; a geometry shader draws all six faces in one pass (``gl_Layer``), or
    ``rt.face(i)`` one. Layered targets with depth get a depth 2D array (``sampler2DArray``).
    """

    name: str
    components: int = 4
    dtype: str = "f2"
    count: int = 1
    depth: bool = True
    layers: int = 0
    scale: float = 1.0
    size: tuple[int, int] | None = None
    filter: str = "linear"
    cube: bool = False

    def __post_init__(self) -> None:
        # checked where the plugin declares it (the class body's line, `list` says BROKEN),
        # not when a frame first asks for the target with moderngl's bare "invalid dtype"
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"a Target needs a name (a non-empty string), not {self.name!r}")
        t = f"Target {self.name!r}"

        def whole(v: Any) -> bool:
            return isinstance(v, int) and not isinstance(v, bool)

        if not whole(self.components) or not 1 <= self.components <= 4:
            raise ValueError(f"{t}: components must be 1, 2, 3 or 4, not {self.components!r}")
        if self.dtype not in TARGET_DTYPES:
            raise ValueError(f"{t}: dtype must be f1 (8-bit), f2 (half float), f4 (float) or "
                             f"an integer one (u1, u2, u4, i1, i2, i4), not {self.dtype!r}")
        if not whole(self.count) or not 0 <= self.count <= 8:
            raise ValueError(f"{t}: count (colour attachments) must be 0..8, not {self.count!r}")
        if not whole(self.layers) or not 0 <= self.layers <= 2048:
            raise ValueError(f"{t}: layers must be 0 (a plain 2D target) ..2048, "
                             f"not {self.layers!r}")
        if not isinstance(self.depth, bool) or not isinstance(self.cube, bool):
            raise ValueError(f"{t}: depth and cube are True or False")
        if self.count == 0 and not self.depth:
            raise ValueError(f"{t}: count=0 and depth=False leave nothing to render into")
        if isinstance(self.scale, bool) or not isinstance(self.scale, int | float) \
                or not 0 < self.scale <= 16:
            raise ValueError(f"{t}: scale (of the output size) must be in (0, 16], "
                             f"not {self.scale!r}")
        if self.size is not None and (
                not isinstance(self.size, tuple | list) or len(self.size) != 2
                or not all(whole(v) and 1 <= v <= 16384 for v in self.size)):
            raise ValueError(f"{t}: size must be None (scale x the output) or (width, height) "
                             f"in pixels, 1..16384, not {self.size!r}")
        if self.filter not in ("linear", "nearest"):
            raise ValueError(f"{t}: filter must be 'linear' or 'nearest', not {self.filter!r}")
        if self.cube and (self.size is None or self.size[0] != self.size[1]):
            raise ValueError(f"cube-map Target {self.name!r} needs a square size=(S, S), "
                             f"not {self.size}")
        if self.cube and self.layers:
            raise ValueError(f"Target {self.name!r}: cube=True has six layers; drop layers=")


@dataclass(frozen=True)
class Bake:
    """A per-mesh precomputation (ambient occlusion, curvature...) run once and cached on disk.

    ``method`` names a generator method of the effect, ``method(job)``: it yields progress in
    [0, 1] between chunks of work and returns the result (an ndarray or a dict of arrays).
    The result is keyed by a hash of the mesh, the values of the ``params`` listed here, the
    effect's name and ``version`` (bump it when the algorithm changes): a change of a listed
    parameter restarts the bake, any other parameter does not. With ``attribute``, a
    per-vertex result is bound as that vertex attribute (``in float in_ao;``) in every program
    that declares it (ones while the bake runs). See :mod:`shaderplay.bake`.
    """

    name: str
    method: str
    params: tuple[str, ...] = ()
    attribute: str | None = None
    version: int = 1
    label: str = ""


class Effect:
    """Base class of every effect plugin (built-in or third-party, loaded the same way)."""

    #: id; set by the registry from the folder / entry-point name
    name: ClassVar[str] = ""
    title: ClassVar[str] = ""
    description: ClassVar[str] = ""
    params: ClassVar[list[Param]] = []
    programs: ClassVar[dict[str, Program]] = {}
    targets: ClassVar[list[Target]] = []
    #: cached per-mesh precomputations (:class:`Bake`), read in render() with ``frame.bake(name)``
    bakes: ClassVar[list[Bake]] = []
    #: the effect samples mesh UVs; on a mesh without UVs the host says so
    needs_uvs: ClassVar[bool] = False
    #: uses GL_TRIANGLES_ADJACENCY indices (built once per mesh on request)
    needs_adjacency: ClassVar[bool] = False
    #: the mesh and camera shown when the effect is opened without --mesh/--camera
    default_mesh: ClassVar[str] = "sphere"
    #: False for an effect that never draws the scene's mesh (a 2D plot): --mesh is ignored,
    #: with one message, and the default camera is not backed off for a mesh
    draws_mesh: ClassVar[bool] = True
    #: orbit camera (yaw, pitch, distance) used when none is given (--camera, the GUI's reset)
    default_camera: ClassVar[tuple[float, float, float]] = (30.0, 20.0, 3.2)
    #: the effect changes with time (fur, animated noise): the window keeps redrawing
    animated: ClassVar[bool] = False
    #: the image changes between frames without time, parameters, camera, mesh or files
    #: changing (state the effect keeps itself: accumulation, a counter): the window then draws
    #: it every frame; otherwise a still image is drawn once and presented again while nothing
    #: it depends on changes
    redraw_every_frame: ClassVar[bool] = False
    #: on a save, the window's reload helper imports this plugin and renders one small frame of
    #: it in a separate process first (see shaderplay.prewarm); False: reload on the window's
    #: thread instead (a plugin whose __init__/on_load/render must not run twice, e.g. one that
    #: talks to a device or writes files)
    reload_helper: ClassVar[bool] = True
    #: short status lines an effect may set in render() (timings...); the window's HUD shows them
    hud_lines: ClassVar[tuple[str, ...]] = ()

    def render(self, frame: Frame) -> None:
        """Draw one frame. The default: clear, then the mesh with program ``main``."""
        frame.clear()
        frame.draw_mesh("main")

    def on_load(self) -> None:
        """Called once after the programs are built (cache CPU-side data here)."""

    def on_mesh(self, mesh: MeshData) -> None:
        """Called when the effect meets a mesh (the first frame, and every mesh change), before
        it draws on it: attach per-vertex data here with ``mesh.set_attribute(name, array)``."""
