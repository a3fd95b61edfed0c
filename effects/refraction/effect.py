"""Two-sided refraction (Wyman 2005, the lecture's "light refraction"): one entry and one exit
point per pixel, the exit found by bracket-and-bisect against a depth map of the back faces,
the exit normal from their normal map, the twice-refracted ray looked up in an environment cube
map and mixed with the reflection by Schlick's Fresnel term; Beer-Lambert absorption by the path
length, optional dispersion (three IORs). The environment can be the *dynamic* scene around the
object (a floor and orbiting objects), rendered into a cube map every frame in one layered pass
(a geometry shader writes gl_Layer) or, to compare, six single-face passes.

Passes: (1) back faces (front faces culled) -> normals + view depth; (2) the backdrop (and, for
the dynamic environment, its objects); (3) front faces with the refraction shader.
"""

import time

from shaderplay import Bool, Color, Effect, Enum, Float, Int, Program, Sampler, Target
from shaderplay.cubemaps import cube_view_proj
from shaderplay.effect import Bake
from shaderplay.scene import gl_bytes

from . import reference

ENVIRONMENTS = ("sky", "studio", "checker", "courtyard", "dynamic")
SOURCES = {"sky": "sky", "studio": "studio", "checker": "checker",
           "courtyard": "courtyard.png", "dynamic": "sky"}
VIEWS = ("final", "exit_points", "exit_normals", "path_length", "error", "exit_direction")
FLOOR_Y = -1.02
DYNAMIC_SIZE = 256


class Refraction(Effect):
    title = "Refraction"
    description = ("Two-sided refraction through the mesh (Wyman): exit point by bisection "
                   "against back-face depth, Fresnel, absorption, dispersion, dynamic cube map.")
    default_mesh = "sphere"
    default_camera = (0.0, 10.0, 3.6)
    animated = True
    params = [
        Float("ior", 1.5, min=1.0, max=3.0, soft_max=2.6, step=0.01, label="Index of refraction",
              group="Material", help="glass 1.5, water 1.33, diamond 2.42 (see the presets)."),
        Bool("fresnel", True, group="Material",
             help="Mix in the reflected ray by Schlick's approximation of the Fresnel term."),
        Color("absorb_color", (0.55, 0.85, 0.8), label="Absorption colour", group="Material",
              help="Beer-Lambert: the colour left after one object unit at density 1."),
        Float("density", 0.0, min=0.0, max=20.0, soft_max=4.0, group="Material",
              help="Absorption density (0: clear)."),
        Bool("dispersion", False, group="Material", extra={"host_only": True},
             help="Chromatic dispersion: red, green and blue refract with three IORs "
                  "(a compile-time variant: three searches a pixel)."),
        Float("dispersion_spread", 0.03, min=0.0, max=0.2, step=0.005, group="Material",
              help="Red uses ior - spread, blue ior + spread."),
        Enum("exit_search", "both", ("both", "search", "approximation"), group="Exit point",
             help="both: Wyman's distance approximation brackets the binary search; search: "
                  "bisect from [0, 2r]; approximation: Wyman's d~ alone."),
        Int("iterations", 5, min=0, max=16, group="Exit point",
            help="Bisection steps against the back-face depth map (the last bracket is closed "
                 "with one secant step)."),
        Enum("tir", "reflect", ("reflect", "fallback"), label="Total internal reflection",
             group="Exit point",
             help="At the exit beyond the critical angle: reflect inside (use the internally "
                  "reflected direction), or fall back to the outer reflection ray."),
        Enum("environment", "sky", ENVIRONMENTS, group="Environment", extra={"host_only": True},
             help="Procedural sky / studio / checkered room, an equirectangular image "
                  "(assets/environments/courtyard.png), or the dynamic scene (floor and "
                  "orbiting objects) rendered into a cube map every frame."),
        Int("env_size", 256, min=16, max=1024, group="Environment", extra={"host_only": True},
            help="Face size of the static environment cube maps."),
        Enum("cube_passes", "one", ("one", "six"), group="Environment", extra={"host_only": True},
             help="Dynamic environment: one layered pass (geometry shader, gl_Layer) or six "
                  "single-face passes. The time of each is shown in the HUD."),
        Float("orbit", 0.4, min=-3.0, max=3.0, group="Environment",
              help="Dynamic environment: orbit speed of the objects (radians/s)."),
        Bool("background", True, group="Environment", extra={"host_only": True},
             help="Draw the environment behind the object."),
        Enum("view", "final", VIEWS, uniform="u_show", group="Views",
             help="final image, exit points, exit normals, path length, angular error against "
                  "the exact (ray-traced) exit direction, raw exit direction."),
        Float("error_scale", 10.0, min=0.1, max=90.0, log=True, group="Views",
              help="Error view: degrees shown as full heat (white)."),
    ]
    programs = {
        "back": Program("refract.vert", "back.frag"),
        "refract": Program("refract.vert", "refract.frag"),
        "refract_dispersion": Program("refract.vert", "refract.frag", defines={"DISPERSION": 1}),
        "refract_views": Program("refract.vert", "refract.frag", defines={"VIEWS": 1}),
        "backdrop": Program("fullscreen.vert", "backdrop.frag"),
        "backdrop_cube": Program("fullscreen.vert", "backdrop.frag", geometry="cube_layers.geom",
                                 defines={"CUBE_LAYERED": 1}),
        "backdrop_face": Program("fullscreen.vert", "backdrop.frag", defines={"CUBE_FACE": 1}),
        "objects": Program("objects.vert", "objects.frag"),
        "objects_cube": Program("objects.vert", "objects.frag", geometry="objects_cube.geom",
                                defines={"CUBE_LAYERED": 1}),
    }
    targets = [Target("back", components=4, dtype="f4", depth=True),
               Target("dynamic", cube=True, size=(DYNAMIC_SIZE, DYNAMIC_SIZE), dtype="f2")]
    bakes = [Bake("thickness", method="bake_thickness", attribute="in_thickness", version=1,
                  label="thickness along normals")]

    def __init__(self) -> None:
        #: last measured time of the dynamic cube map (ms), per way of drawing it
        self.cube_ms: dict[str, float] = {}
        self.hud_lines: list[str] = []

    def bake_thickness(self, job):
        """Wyman's d_N: the distance through the mesh along each vertex's inverted normal."""
        m = job.mesh
        yield 0.0
        return reference.thickness_along_normals(m.positions, m.normals, m.faces)

    # ------------------------------------------------------------------------------------
    def render(self, frame) -> None:
        v = frame.values
        env_name = v["environment"]
        env = frame.cubemap(SOURCES[env_name], size=v["env_size"])
        dynamic = env_name == "dynamic"
        scene_uniforms = {"u_floor": int(dynamic), "u_floor_y": FLOOR_Y, "u_orbit": v["orbit"]}
        looked_up = self.dynamic_cube(frame, env, scene_uniforms) if dynamic else env

        back = frame.target("back")
        frame.clear(back, color=(0.0, 0.0, 0.0, 0.0))
        frame.draw_mesh("back", target=back, cull="front")

        frame.clear()
        if v["background"]:
            frame.draw_fullscreen("backdrop", uniforms={
                **scene_uniforms, "u_origin": tuple(float(x) for x in frame.eye_world)},
                textures={"t_env": env})
            if dynamic:
                frame.draw_mesh("objects", instances=4, uniforms=scene_uniforms)
        textures = {"t_back": back.color, "t_env": looked_up}
        if v["view"] == "error":
            textures["t_reference"] = self.exact_exits(frame)
        program = "refract_views" if v["view"] != "final" else \
            "refract_dispersion" if v["dispersion"] else "refract"
        frame.draw_mesh(program, cull="back", textures=textures)

    def dynamic_cube(self, frame, sky, scene_uniforms):
        """The scene around the object's centre in a cube map: one layered pass or six."""
        rt = frame.target("dynamic")
        mode = frame.values["cube_passes"]
        frame.ctx.finish()
        t0 = time.perf_counter()
        if mode == "one":
            frame.clear(rt, color=(0.0, 0.0, 0.0, 1.0))
            frame.draw_fullscreen("backdrop_cube", target=rt, textures={"t_env": sky},
                                  uniforms={**scene_uniforms, "u_origin": (0.0, 0.0, 0.0)})
            frame.draw_mesh("objects_cube", target=rt, instances=4, uniforms={
                **scene_uniforms, "u_cube_view_proj": cube_view_proj((0.0, 0.0, 0.0))})
        else:
            views, proj = frame.cube_views((0.0, 0.0, 0.0))
            for i in range(6):
                face = rt.face(i)
                frame.clear(face, color=(0.0, 0.0, 0.0, 1.0))
                frame.draw_fullscreen("backdrop_face", target=face, textures={"t_env": sky},
                                      uniforms={**scene_uniforms, "u_face": i,
                                                "u_origin": (0.0, 0.0, 0.0)})
                frame.draw_mesh("objects", target=face, instances=4, uniforms={
                    **scene_uniforms, "u_view_proj": gl_bytes(proj @ views[i])})
        frame.ctx.finish()
        ms = (time.perf_counter() - t0) * 1e3
        old = self.cube_ms.get(mode)
        self.cube_ms[mode] = ms if old is None else 0.8 * old + 0.2 * ms
        self.hud_lines = [f"cube map {DYNAMIC_SIZE}^2: " + "  ".join(
            f"{'one pass' if k == 'one' else 'six passes'} {t:.2f} ms"
            for k, t in sorted(self.cube_ms.items()))]
        return rt.color

    def exact_exits(self, frame):
        """Exact exit directions (CPU ray tracing) for the error view, per camera and IOR."""
        m = frame.mesh.mesh
        size = frame.size
        key = hash((frame.view.tobytes(), frame.proj.tobytes(), frame.model.tobytes(), size,
                    float(frame.values["ior"])))

        def exits():
            d = reference.exit_directions(m, frame.view @ frame.model, frame.proj, size,
                                          frame.values["ior"])
            d[..., :3] = d[..., :3] @ frame.model[:3, :3].T
            return d
        return frame.texture_from_array("exact-exits", exits, version=key, per_mesh=True,
                                        sampler=Sampler(wrap="clamp", filter="nearest"))
