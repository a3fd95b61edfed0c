"""Hedgehog plots: a geometry shader turns each vertex and/or face centre into a line along its
normal (for spotting bad normals on real scans)."""

from __future__ import annotations

from shaderplay import Bool, Color, Effect, Enum, Float, Int, Program

SURFACES = ("phong", "toon", "flat", "normals", "fill")
#: every = 0 (auto) draws about this many lines of each kind: readable on any mesh density
AUTO_LINES = 3000


def auto_every(every: int, count: int) -> int:
    """The n of 'every n-th' for ``count`` vertices or faces: ``every``, or for 0 about
    AUTO_LINES lines."""
    return int(every) if every > 0 else max(1, round(count / AUTO_LINES))


def _programs() -> dict[str, Program]:
    """Vertex and face line programs, and their transform-feedback capture variants."""
    out = {"surface": Program("mesh.vert", "surface.frag")}
    for kind, defines in (("vertex", {}), ("face", {"SP_FACES": 1})):
        out[f"{kind}_lines"] = Program("gs_mesh.vert", "lines.frag", "hedgehog.geom",
                                       defines=defines)
        out[f"{kind}_capture"] = Program("gs_mesh.vert", None, "hedgehog.geom",
                                         defines={**defines, "SP_CAPTURE": 1},
                                         varyings=("cap_a", "cap_b", "cap_prim"))
    return out


class Hedgehog(Effect):
    title = "Hedgehog normals"
    description = "A line along the normal from every vertex and/or face centre."
    default_mesh = "sphere"
    default_camera = (30.0, 20.0, 4.4)
    params = [
        Enum("normals", "vertex", ("vertex", "face", "both"), group="Lines", extra={"host_only": True},
             help="Which normals: per vertex (the mesh's normals), per face (from the winding), "
                  "or both."),
        Float("length", 0.12, min=0.0, max=4.0, soft_max=1.0, step=0.005, group="Lines",
              help="Line length, in object units or as a fraction of the mesh size."),
        Enum("length_unit", "object", ("object", "mesh_fraction"), group="Lines",
             help="object: length in object units; mesh_fraction: times the mesh's bounding "
                  "radius (u_mesh_radius)."),
        Float("thickness", 1.25, min=0.0, max=16.0, soft_max=6.0, step=0.25, group="Lines",
              help="Line width in pixels."),
        Int("every", 0, min=0, max=1000, soft_max=64, group="Lines",
            help="Draw every n-th vertex / face only; 0: auto, about "
                 f"{AUTO_LINES:,} lines of each kind whatever the mesh's density (1 on the "
                 "built-ins, ~12 on a 35k-vertex scan such as the bunny)."),
        Enum("color_mode", "direction", ("direction", "fixed", "agreement"), group="Colour",
             help="direction: the normal as RGB; fixed: the colours below; agreement: face "
                  "lines red where the vertex normals point against the winding (orange: more "
                  "than 60 degrees off), vertex lines in their fixed colour."),
        Color("vertex_color", (0.95, 0.8, 0.2), label="Vertex line colour", group="Colour",
              help="Fixed colour of vertex normals (sRGB)."),
        Color("face_color", (0.2, 0.75, 0.95), label="Face line colour", group="Colour",
              help="Fixed colour of face normals (sRGB)."),
        Bool("show_surface", True, group="Surface", extra={"host_only": True},
             help="Draw the shaded mesh under the lines."),
        Enum("surface", "phong", SURFACES, group="Surface", extra={"host_only": True},
             help="Shading of the mesh under the lines."),
        Color("surface_color", (0.45, 0.47, 0.52), label="Surface colour", group="Surface",
              help="Colour of the surface (sRGB)."),
        Int("toon_bands", 3, min=1, max=8, group="Surface", help="Bands of the toon shading."),
    ]
    programs = _programs()

    def render(self, frame) -> None:
        """Surface (optional), then vertex and/or face lines with the depth test on."""
        v = frame.values
        frame.clear()
        if v["show_surface"]:
            frame.draw_mesh("surface", uniforms={"u_surface_mode": SURFACES.index(v["surface"])})
        m = frame.mesh.mesh
        if v["normals"] in ("vertex", "both"):
            frame.draw_mesh("vertex_lines", mode="points", blend=True,
                            uniforms={"u_every": auto_every(v["every"], m.vertex_count)})
        if v["normals"] in ("face", "both"):
            frame.draw_mesh("face_lines", mode="triangles", blend=True,
                            uniforms={"u_every": auto_every(v["every"], m.face_count)})
