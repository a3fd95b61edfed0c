"""The lecture's gloss texture: Phong lighting with a specular coefficient r_s(u,v) from a map."""

from shaderplay import Bool, Color, Effect, Enum, Float, Program, Texture, Vec

MAPS = tuple(f"gloss/{n}.png" for n in (
    "splotches", "stripes", "checker", "scratches", "constant-white", "constant-grey",
    "constant-black"))


class Gloss(Effect):
    title = "Gloss map"
    description = "Phong lighting whose specular coefficient r_s(u,v) is read from a texture."
    default_mesh = "sphere"
    needs_uvs = True
    params = [
        Texture("gloss_map", "gloss/splotches.png", MAPS, group="Gloss",
                help="Greyscale map of r_s (linear data, not sRGB); white = fully glossy."),
        Float("specular_strength", 1.2, min=0.0, max=4.0, soft_max=2.0, group="Gloss",
              help="Scales r_s(u,v)."),
        Float("shininess", 12.0, min=1.0, max=2048.0, soft_max=512.0, log=True, group="Gloss",
              help="Phong exponent p: larger is a tighter highlight."),
        Float("tiling", 2.0, min=0.01, max=64.0, soft_max=16.0, log=True, group="Gloss",
              help="How many times the map repeats over the UV square (or per 2 units)."),
        Enum("mapping", "auto", ("auto", "uv", "triplanar"), group="Gloss", extra={"host_only": True},
             help="auto: mesh UVs if the mesh has them, otherwise a triplanar projection of "
                  "the object-space position (meshes without UVs, e.g. the teapot)."),
        Bool("show_map", False, group="Gloss", help="Show r_s itself instead of the shading."),
        Color("diffuse_color", (0.25, 0.35, 0.6), label="Diffuse colour", group="Surface",
              help="r_d (sRGB)."),
        Vec("light_dir", (0.5, 0.7, 0.6), min=-1.0, max=1.0, group="Light",
            uniform="u_gloss_light_dir", help="Direction towards the light, world space."),
    ]
    programs = {"main": Program("mesh.vert", "gloss.frag", defines={"GLOSS_TRIPLANAR": 0}),
                "triplanar": Program("mesh.vert", "gloss.frag", defines={"GLOSS_TRIPLANAR": 1})}

    def render(self, frame) -> None:
        """UV lookup, or the triplanar projection on request or on a mesh without UVs."""
        mapping = frame.values["mapping"]
        triplanar = mapping == "triplanar" or (mapping == "auto" and not frame.mesh.mesh.has_uvs)
        frame.clear()
        frame.draw_mesh("triplanar" if triplanar else "main")
