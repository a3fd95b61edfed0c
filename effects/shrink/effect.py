"""The lecture's shrinking triangles: a geometry shader scales every triangle about its centroid."""

from __future__ import annotations

from shaderplay import Bool, Color, Effect, Enum, Float, Program


class Shrink(Effect):
    title = "Shrinking triangles"
    description = "Each triangle shrunk towards its centroid (optionally animated): shows the tessellation."
    default_mesh = "plane"
    animated = True
    params = [
        Float("shrink", 0.7, min=0.05, max=1.0, step=0.01, group="Shrink",
              help="Scale s about the centroid: 1 = the mesh as is; areas scale by s^2."),
        Bool("animate", False, group="Shrink",
             help="Swing s between min shrink and shrink over time."),
        Float("min_shrink", 0.2, min=0.0, max=1.0, step=0.01, group="Shrink",
              help="The smallest s of the animation."),
        Float("speed", 0.5, min=0.0, max=10.0, soft_max=3.0, step=0.05, group="Shrink",
              help="Animation cycles per second."),
        Enum("color_mode", "per_face", ("per_face", "fixed", "normal"), group="Colour",
             help="per_face: a random colour per triangle around the colour below; fixed; "
                  "normal: the face normal as RGB."),
        Color("color", (0.8, 0.55, 0.3), group="Colour", help="Base colour (sRGB)."),
        Float("color_variation", 0.4, min=0.0, max=1.0, step=0.01, group="Colour",
              help="How far per-face colours stray from the base colour."),
        Bool("smooth", False, group="Colour",
             help="Light with the mesh's vertex normals instead of the face normal."),
    ]
    programs = {
        "main": Program("gs_mesh.vert", "shrink.frag", "shrink.geom"),
        "capture": Program("gs_mesh.vert", None, "shrink.geom", defines={"SP_CAPTURE": 1},
                           varyings=("cap_pos", "cap_prim")),
    }
