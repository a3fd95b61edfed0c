"""The lecture's two-pass silhouette: a base shading pass, then a geometry shader on
GL_TRIANGLES_ADJACENCY that draws the edges between front- and back-facing triangles."""

from __future__ import annotations

from shaderplay import Bool, Color, Effect, Enum, Float, Int, Program, Target

#: base passes drawn by this effect's own surface shader (index = u_surface_mode)
SURFACES = ("phong", "toon", "flat", "normals", "fill")
#: base passes that compose another effect's look (Frame.draw_effect)
COMPOSED = ("brick", "gloss")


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
        Float("depth_offset", 0.01, min=0.0, max=0.2, soft_max=0.05, step=0.001, group="Lines",
              help="Moves lines this far towards the eye (object units) so the surface does "
                   "not bury them; the screen position is unchanged."),
        Bool("creases", False, group="Creases and boundaries",
             help="Also draw edges whose faces meet at more than the crease angle."),
        Float("crease_angle", 40.0, min=0.0, max=180.0, step=1.0, group="Creases and boundaries",
              help="Dihedral threshold in degrees: the angle between the two face normals."),
        Color("crease_color", (0.05, 0.12, 0.35), label="Crease colour",
              group="Creases and boundaries", help="Colour of crease edges (sRGB)."),
        Bool("boundaries", True, group="Creases and boundaries",
             help="Also draw open edges of meshes with holes (teapot, bunny), front or back."),
        Color("boundary_color", (0.55, 0.05, 0.05), label="Boundary colour",
              group="Creases and boundaries", help="Colour of boundary edges (sRGB)."),
    ]
    programs = {
        "base": Program("mesh.vert", "surface.frag"),
        "lines": Program("gs_mesh.vert", "lines.frag", "silhouette.geom",
                         defines={"SP_LINES_DEPTH_TEXTURE": 1}),
        # the same detection code, emitting edge records for transform feedback (tests)
        "capture": Program("gs_mesh.vert", None, "silhouette.geom", defines={"SP_CAPTURE": 1},
                           varyings=("cap_edge",)),
    }

    #: a copy of the base pass (its depth: the lines' occlusion test)
    targets = [Target("base", components=4, dtype="f2", filter="nearest")]

    def render(self, frame) -> None:
        """Pass 1: the base shading (own or composed); pass 2: the edges, blended on top."""
        base = frame.values["base"]
        if base in COMPOSED:
            frame.draw_effect(base)
        else:
            frame.clear()
            frame.draw_mesh("base", uniforms={"u_surface_mode": SURFACES.index(base)})
        base_copy = frame.target("base")
        frame.copy(base_copy)
        frame.draw_mesh("lines", mode="adjacency", blend=True, depth_test=False,
                        textures={"t_depth": base_copy.depth})
