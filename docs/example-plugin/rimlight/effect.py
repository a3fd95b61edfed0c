"""Rim light in two passes: the mesh's view-space normals into a G-buffer, then a full-screen
pass that lights it and adds a rim where the surface turns away from the viewer."""

from shaderplay import Color, Effect, Float, Program, Target

from .rim import rim_expected  # noqa: F401  (a plugin folder is a package: helpers import)


class RimLight(Effect):
    title = "Rim light"
    description = "Two-pass rim lighting (the plugin guide's worked example)."
    params = [
        Color("base_color", (0.20, 0.35, 0.80), help="surface colour (sRGB)"),
        Color("rim_color", (1.0, 0.85, 0.55), help="colour of the rim (sRGB)"),
        Float("rim_power", 3.0, min=0.5, max=16.0, log=True, help="how thin the rim is"),
        Float("rim_strength", 1.0, min=0.0, max=4.0, help="how bright the rim is"),
    ]
    programs = {
        "normals": Program("mesh.vert", "normals.frag"),     # mesh.vert: the host's app/glsl
        "resolve": Program("fullscreen.vert", "resolve.frag"),
    }
    targets = [Target("gbuf", components=4, dtype="f2")]     # view normal + coverage, depth

    def render(self, frame):
        g = frame.target("gbuf")
        frame.clear(g, color=(0, 0, 0, 0))
        frame.draw_mesh("normals", target=g, cull="back")
        frame.clear()
        frame.draw_fullscreen("resolve", textures={"t_gbuf": g.color, "t_depth": g.depth})
