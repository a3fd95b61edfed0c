"""Noise with spatially varying frequency: domain warping and contraction towards a polyline."""

from __future__ import annotations

from shaderplay import Bool, Color, Effect, Enum, Float, Frame, Int, Program, Vec

NOISE_TYPES = ("value", "gradient-cubic", "gradient-quintic", "simplex")


def _point(i: int, xy: tuple[float, float]) -> Vec:
    return Vec(f"p{i}", xy, min=-2.0, max=2.0, step=0.01, label=f"Point {i}", group="Polyline",
               help=f"Control point {i} of the polyline (object x, y).")


class WarpedNoise(Effect):
    title = "Warped noise"
    description = "fBm with domain warping and contraction towards a user polyline."
    default_mesh = "sphere"
    animated = True
    params = [
        Enum("view", "plane", ("plane", "mesh"), group="View", extra={"host_only": True},
             help="plane: full-screen 2D slice (y in [-1, 1]); mesh: solid texture."),
        Enum("display", "color", ("color", "grey"), group="View",
             help="color: the colour ramp; grey: 0.5 + 0.5 n in linear light."),
        Bool("show_curve", True, group="View",
             help="Plane view: draw the rounded polyline and its control points."),
        Float("frequency", 3.0, min=0.05, max=64.0, soft_max=16.0, log=True, group="Noise",
              help="Lattice cells per object unit."),
        Int("octaves", 4, min=1, max=10, group="Noise", help="fBm octaves."),
        Enum("noise_type", "simplex", NOISE_TYPES, group="Noise", help="The fBm's noise.",
             extra={"host_only": True}),
        Float("warp_strength", 0.5, min=0.0, max=4.0, group="Domain warp",
              help="k: how far the fBm moves the domain (noise cells); 0 turns warping off."),
        Int("warp_iterations", 1, min=0, max=4, group="Domain warp",
            help="How many times noise feeds the domain of the next noise."),
        Float("curve_strength", 4.0, min=0.0, max=20.0, soft_max=10.0, group="Polyline",
              help="s: frequency across the curve rises by up to 1 + s near it; 0 turns it off."),
        Float("falloff", 0.15, min=0.01, max=2.0, soft_max=1.0, group="Polyline",
              help="w: distance (object units) over which the contraction fades."),
        Float("corner_radius", 0.0, min=0.0, max=2.0, soft_max=1.0, group="Polyline",
              help="Radius of the arcs that round the inner points (the contraction follows the "
                   "rounded curve: no fan on the outer side of a bend); 0: automatic, 2 s w; "
                   "at most what keeps each arc within half of its two segments."),
        _point(0, (-0.9, -0.6)),
        _point(1, (-0.3, 0.5)),
        _point(2, (0.35, -0.4)),
        _point(3, (0.9, 0.6)),
        Float("speed", 0.1, min=0.0, max=5.0, soft_max=1.0, group="Noise",
              help="Animation: noise cells per second along the third coordinate."),
        Color("color_low", (0.05, 0.1, 0.25), label="Low colour", group="Colours",
              help="Ramp at n = -1 (sRGB)."),
        Color("color_mid", (0.2, 0.55, 0.6), label="Middle colour", group="Colours",
              help="Ramp middle (sRGB)."),
        Color("color_high", (0.98, 0.92, 0.7), label="High colour", group="Colours",
              help="Ramp at n = 1 (sRGB)."),
    ]
    # one program per view and noise type (SP_NOISE_TYPE, built on first use): a uniform type
    # made llvmpipe compile and run all three noise functions in every fbm
    programs = {
        **{f"plane_{t}": Program("fullscreen.vert", "plane.frag", defines={"SP_NOISE_TYPE": i})
           for i, t in enumerate(NOISE_TYPES)},
        **{f"solid_{t}": Program("mesh.vert", "solid.frag", defines={"SP_NOISE_TYPE": i})
           for i, t in enumerate(NOISE_TYPES)},
    }

    def render(self, frame: Frame) -> None:
        """The 2D view is a full-screen pass, the mesh view a solid texture."""
        frame.clear()
        kind = frame.values["noise_type"]
        # the polyline's segments: the loops' bound is a uniform so that the compiler keeps one
        # copy of each loop body (warped.glsl); set here, not left to its initializer
        uniforms = {"u_segments": 3}
        if frame.values["view"] == "mesh":
            frame.draw_mesh(f"solid_{kind}", uniforms=uniforms)
        else:
            frame.draw_fullscreen(f"plane_{kind}", uniforms=uniforms)
