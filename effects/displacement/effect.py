"""Displacement mapping with prisms: a geometry shader extrudes each triangle into a prism and
the fragment shader ray-casts the height field inside it, so the silhouette really changes."""

from __future__ import annotations

from shaderplay import Bool, Color, Effect, Enum, Float, Int, Program, Sampler, Texture, Vec

from .prisms import face_table

#: height fields in the order of heightfields.glsl's HEIGHT_FIELD
FIELDS = ("sine", "bricks", "noise", "pyramids", "image", "shell")
MAPS = ("displacement/rings-16bit.png",)


#: the views that are not lit, each a compile-time variant of its own (displacement.frag's
#: DISPLAY_VIEW; shaded and wireframe share the lit one)
VIEWS = {"heat": 2, "depth": 3}


def _programs() -> dict[str, Program]:
    """One ray-casting program per height field and self-shadow setting, and per field for each
    unlit view (compile-time variants: llvmpipe evaluates both sides of a branch on a uniform, at
    every step of the march; the lit program carries no heat or depth view, ~20 ms less to
    compile on every reload). Programs are built when first drawn."""
    out = {}
    for i, name in enumerate(FIELDS):
        for shadow in (0, 1):
            out[name + ("_shadow" if shadow else "")] = Program(
                "displacement.vert", "displacement.frag", "prism.geom",
                defines={"HEIGHT_FIELD": i, "SELF_SHADOW": shadow, "DISPLAY_VIEW": 0})
        for view, k in VIEWS.items():
            out[f"{name}_{view}"] = Program(
                "displacement.vert", "displacement.frag", "prism.geom",
                defines={"HEIGHT_FIELD": i, "SELF_SHADOW": 0, "DISPLAY_VIEW": k})
    out["lines"] = Program("displacement.vert", "prism_lines.frag", "prism_lines.geom")
    out["plain"] = Program("mesh.vert", "plain.frag")
    return out


class Displacement(Effect):
    title = "Displacement mapping"
    description = ("Prisms extruded per triangle, the height field ray-cast inside them: "
                   "real silhouettes and intersections.")
    default_mesh = "sphere"
    #: maps by UV; without UVs each face is box-projected (prism.glsl) and the host says so
    needs_uvs = True
    params = [
        Enum("height_field", "bricks", FIELDS, group="Height field", extra={"host_only": True},
             help="sine: 0.5 + 0.5 sin(2 pi k u) sin(2 pi k v); bricks: the brick effect's "
                  "rows, bevelled; noise: simplex fBm of the object-space position; pyramids: "
                  "a checker of pyramids and pits; image: the height map below; shell: 1 "
                  "everywhere (the prisms' tops)."),
        Texture("height_map", MAPS[0], MAPS, group="Height field",
                help="Greyscale height map (linear data; 16-bit PNGs keep their precision), "
                     "used by the image field."),
        Float("height_scale", 0.08, min=0.0, max=1.0, soft_max=0.4, step=0.005,
              group="Height field",
              help="H: the height of h = 1 along the vertex normals, object units (0: the "
                   "plain mesh)."),
        Vec("tiling", (8.0, 4.0), min=0.1, max=64.0, soft_max=24.0, step=0.5,
            group="Height field",
            help="k: pattern repeats per UV unit in u and v (bricks: 2 k.v rows; noise: "
                 "k.u / 2 cells per object unit). Meshes without UVs get a per-face box "
                 "projection of the position, 1 UV unit = 2 object units."),
        Vec("brick_pct", (0.92, 0.84), min=0.05, max=1.0, step=0.005, label="Brick percent",
            group="Height field", help="Bricks: the share of each cell that is brick (x, y)."),
        Float("bevel", 0.06, min=0.0, max=0.5, step=0.005, group="Height field",
              help="Bricks: width of the bevelled edge, in brick widths."),
        Int("noise_octaves", 4, min=1, max=8, group="Height field", help="Noise: fBm octaves."),
        Int("steps", 16, min=1, max=256, soft_max=64, group="Ray cast",
            help="Linear search steps through a prism (more: fewer skipped thin features)."),
        Int("refine", 4, min=0, max=16, group="Ray cast",
            help="Binary refinement steps after the linear search (each halves the error)."),
        Bool("self_shadow", False, group="Ray cast", extra={"host_only": True},
             help="March from each hit towards the light (steps / 2 samples): bumps shadow "
                  "each other."),
        Enum("display", "shaded", ("shaded", "wireframe", "heat", "depth"), group="View",
             extra={"host_only": True},
             help="shaded; wireframe: shaded with the prisms' edges; heat: linear steps used "
                  "per pixel / steps (blue few, red all); depth: distance from the eye, grey."),
        Color("low_color", (0.55, 0.52, 0.48), label="Low colour", group="Surface",
              help="Albedo at h = 0 (sRGB), mixed with the high colour by height."),
        Color("high_color", (0.72, 0.28, 0.18), label="High colour", group="Surface",
              help="Albedo at h = 1 (sRGB)."),
        Float("specular", 0.3, min=0.0, max=2.0, group="Surface", help="Specular strength."),
        Float("shininess", 32.0, min=1.0, max=1024.0, log=True, group="Surface",
              help="Phong exponent."),
        Color("line_color", (1.0, 0.85, 0.2), group="View", help="Wireframe view: edge colour."),
    ]
    programs = _programs()
    #: how far past its walls a prism's ray is searched, in barycentric units per unit of
    #: H |dn| / |e| (the normals' turn over the triangle): covers the first-order fit's drift
    WALL_MARGIN = 0.5

    def render(self, frame) -> None:
        frame.clear()
        self.draw(frame)

    def draw(self, frame) -> None:
        """The displaced mesh (and the prism edges) over what the frame's output holds."""
        v = frame.values
        view = v["display"]
        name = v["height_field"] + (f"_{view}" if view in VIEWS
                                    else "_shadow" if v["self_shadow"] else "")
        # the walls face out: culling back faces skips the far half of every prism
        faces = frame.texture_from_array("prism_faces", lambda: face_table(frame.mesh_data),
                                         sampler=Sampler(filter="nearest", wrap="clamp"),
                                         per_mesh=True)
        frame.draw_mesh(name, cull="back", uniforms={"u_wall_margin": self.WALL_MARGIN},
                        textures={"t_faces": faces})
        if v["display"] == "wireframe":
            frame.draw_mesh("lines", blend="alpha", depth_write=False)
