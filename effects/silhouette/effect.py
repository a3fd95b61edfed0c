"""The lecture's two-pass silhouette: a base shading pass, then a geometry shader on
GL_TRIANGLES_ADJACENCY that draws the edges between front- and back-facing triangles."""

from __future__ import annotations

import numpy as np
from shaderplay import Bool, Color, Effect, Enum, Float, Int, Program, Target
from shaderplay import topology as topo
from shaderplay.attributes import mesh_key
from shaderplay.color import srgb_to_linear

#: base passes drawn by this effect's own surface shader (index = u_surface_mode)
SURFACES = ("phong", "toon", "flat", "normals", "fill")
#: base passes that compose another effect's look (Frame.draw_effect)
COMPOSED = ("brick", "gloss")
#: contour: "faces" = the lecture's mesh edges between a front- and a back-facing face;
#: "smooth" = the zero set of the interpolated vertex-normal facing (silhouette.geom)
CONTOURS = ("faces", "smooth")
#: outline: "mesh" = the geometry shader's lines only (the lecture's effect); "image" = the
#: contours as a screen-space outline from the base pass's depth discontinuities (creases and
#: boundaries still from the geometry shader); "both" = mesh lines plus the image-space outline
OUTLINES = ("mesh", "image", "both")

_FLOORS: dict[str, float] = {}


def median_dihedral(positions: np.ndarray, faces: np.ndarray) -> float:
    """Median angle in degrees between the normals of the two faces on each interior edge: the
    mesh's typical bend from one face to the next (scan noise on a dense scan, tessellation on a
    smooth surface, ~0 on a CAD mesh's flat and gently curved patches)."""
    _, ef = topo.edge_list(faces, positions)
    ef = ef[ef[:, 1] >= 0]
    if len(ef) == 0:
        return 0.0
    n = topo.face_normals(np.asarray(positions, np.float64), faces)
    ok = (np.linalg.norm(n[ef[:, 0]], axis=1) > 0) & (np.linalg.norm(n[ef[:, 1]], axis=1) > 0)
    if not ok.any():
        return 0.0
    c = np.einsum("ij,ij->i", n[ef[ok, 0]], n[ef[ok, 1]])
    return float(np.degrees(np.arccos(np.clip(np.median(c), -1.0, 1.0))))


def crease_floor(mesh, factor: float) -> float:
    """The lowest crease angle (degrees) that is not the mesh's own noise: ``factor`` times its
    median dihedral angle (cached per mesh content). Bunny (70k-face scan): median 4.1, so 62
    degrees at the default 15; fandisk (CAD): median 0.01, its creases (40-90) all stay."""
    if factor <= 0:
        return 0.0
    key = mesh_key(mesh)
    if key not in _FLOORS:
        _FLOORS[key] = median_dihedral(mesh.positions, mesh.faces)
    return factor * _FLOORS[key]


class Silhouette(Effect):
    title = "Silhouette edges"
    description = ("Two passes: base shading, then a triangles_adjacency geometry shader that "
                   "draws silhouette, crease and boundary edges as screen-space quads.")
    default_mesh = "torus"
    needs_adjacency = True
    params = [
        Enum("base", "phong", SURFACES + COMPOSED, group="Base pass", extra={"host_only": True},
             help="Pass 1: phong/toon/flat/normals/fill are simple shadings; brick and gloss "
                  "draw those effects' default look underneath the lines."),
        Color("surface_color", (0.62, 0.66, 0.72), label="Surface colour", group="Base pass",
              help="Colour of the phong, toon, flat and fill base shadings (sRGB)."),
        Int("toon_bands", 3, min=1, max=8, group="Base pass",
            help="Number of diffuse bands of the toon base shading."),
        Color("line_color", (0.02, 0.02, 0.03), label="Line colour", group="Lines",
              help="Colour of silhouette edges (sRGB)."),
        Float("thickness", 2.5, min=0.0, max=32.0, soft_max=12.0, step=0.25, group="Lines",
              help="Line width in pixels (quads; the core profile has no wide lines)."),
        Float("tolerance", 0.0, min=0.0, max=1.0, soft_max=0.3, step=0.005, group="Lines",
              help="Thickens the silhouette: an edge counts when one face is within this "
                   "distance (object units) of facing the eye and the other of facing away."),
        Enum("contour", "faces", CONTOURS, group="Lines",
             help="faces: the mesh edges between a front- and a back-facing face (the "
                  "lecture's test; exact, but on a noisy scan it zigzags and breaks into bits); "
                  "smooth: the curve where the interpolated vertex normals turn away from the "
                  "eye, one segment per face, joined across edges (continuous on dense scans). "
                  "Sharp edges keep their mesh-edge silhouettes in both."),
        Float("depth_offset", 0.01, min=0.0, max=0.2, soft_max=0.05, step=0.001, group="Lines",
              help="Moves lines this far towards the eye (object units) so the surface does "
                   "not bury them; the screen position is unchanged."),
        Enum("outline", "mesh", OUTLINES, group="Lines", extra={"host_only": True},
             help="mesh: the geometry shader's edges only (the lecture's effect); image: the "
                  "contours drawn as a screen-space outline where the base pass's depth jumps, "
                  "as NPR tools draw dense scans: continuous where a noisy scan's contour edges "
                  "lie behind the folds in front of them and break into dashes (the bunny's "
                  "legs and ears; the toon and hidden-line presets); creases and boundaries "
                  "still come from the mesh; both: the mesh edges plus the image-space outline "
                  "(fills the gaps, but keeps the scan's stray contour dashes)."),
        Float("outline_depth", 0.01, min=0.001, max=1.0, soft_max=0.2, step=0.001,
              group="Lines",
              help="Image-space outline: the smallest depth jump that counts, relative to the "
                   "depth (0.01 = 1% of the distance to the eye; independent of the scene's "
                   "scale). Lower finds shallower folds; a steep but continuous surface never "
                   "counts."),
        Bool("creases", False, group="Creases and boundaries",
             help="Also draw edges whose faces meet at more than the crease angle."),
        Float("crease_angle", 40.0, min=0.0, max=180.0, step=1.0, group="Creases and boundaries",
              help="Dihedral threshold in degrees: the angle between the two face normals."),
        Float("crease_noise", 15.0, min=0.0, max=40.0, step=0.5, group="Creases and boundaries",
              extra={"host_only": True},
              help="Ignore the mesh's own noise: an edge is a crease only when it is also sharper "
                   "than this many times the mesh's median dihedral angle (a dense scan's faces "
                   "all bend a little: bunny ~62 degrees at 15; a CAD mesh's flat faces do not: "
                   "fandisk keeps the crease angle). 0: the crease angle alone."),
        Color("crease_color", (0.05, 0.12, 0.35), label="Crease colour",
              group="Creases and boundaries", help="Colour of crease edges (sRGB)."),
        Bool("boundaries", True, group="Creases and boundaries",
             help="Also draw open edges of meshes with holes (teapot, bunny), front or back."),
        Color("boundary_color", (0.55, 0.05, 0.05), label="Boundary colour",
              group="Creases and boundaries", help="Colour of boundary edges (sRGB)."),
        Bool("paper", False, group="Background", extra={"host_only": True},
             help="Clear to the paper colour instead of the scene background (own base "
                  "shadings; a composed brick/gloss base keeps its own background)."),
        Color("paper_color", (0.96, 0.95, 0.92), label="Paper colour", group="Background",
              extra={"host_only": True}, help="The paper colour (sRGB), with paper on."),
    ]
    programs = {
        "base": Program("mesh.vert", "surface.frag"),
        "lines": Program("gs_mesh.vert", "lines.frag", "silhouette.geom",
                         defines={"SP_LINES_DEPTH_TEXTURE": 1}),
        # the same detection code, emitting edge records for transform feedback (tests)
        "capture": Program("gs_mesh.vert", None, "silhouette.geom", defines={"SP_CAPTURE": 1},
                           varyings=("cap_edge",)),
        "outline_edges": Program("fullscreen.vert", "outline_edges.frag"),
        "outline": Program("fullscreen.vert", "outline.frag"),
    }

    #: a copy of the base pass (its depth: the lines' occlusion test)
    targets = [Target("base", components=4, dtype="f2", filter="nearest"),
               # the image-space outline's discontinuous pixel edges (outline_edges.frag)
               Target("edges", components=2, dtype="f1", depth=False, filter="nearest")]

    def render(self, frame) -> None:
        """Pass 1: the base shading (own or composed); pass 2: the edges, blended on top;
        with outline image/both, passes 3-4: the image-space outline from pass 1's depth."""
        v = frame.values
        base = v["base"]
        if base in COMPOSED:
            frame.draw_effect(base)
        else:
            if v["paper"]:
                frame.clear(color=(*(srgb_to_linear(c) for c in v["paper_color"]), 1.0))
            else:
                frame.clear()
            frame.draw_mesh("base", uniforms={"u_surface_mode": SURFACES.index(base)})
        base_copy = frame.target("base")
        frame.copy(base_copy)
        floor = crease_floor(frame.mesh.mesh, v["crease_noise"])
        frame.draw_mesh("lines", mode="adjacency", blend=True, depth_test=False,
                        textures={"t_depth": base_copy.depth},
                        uniforms={"u_crease_floor": floor,
                                  "u_mesh_contours": int(v["outline"] != "image")})
        if v["outline"] != "mesh":
            edges = frame.target("edges")
            frame.draw_fullscreen("outline_edges", target=edges,
                                  textures={"t_depth": base_copy.depth})
            frame.draw_fullscreen("outline", blend=True, textures={"t_edges": edges.color})
