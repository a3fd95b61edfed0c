"""The lecture's marble: sin(f x + A turbulence(p)) through a colour ramp, Phong lit."""

from __future__ import annotations

from shaderplay import Color, Effect, Enum, Float, Int, Program

NOISE_TYPES = ("value", "gradient-cubic", "gradient-quintic", "simplex")


class Marble(Effect):
    title = "Marble"
    description = "sin(2 pi f x + A turbulence(p)) through a three-colour ramp, a lit solid texture."
    default_mesh = "sphere"
    params = [
        Float("stripe_frequency", 1.5, min=0.0, max=50.0, soft_max=10.0, group="Marble",
              help="f: stripes per object unit along the axis."),
        Float("turbulence", 6.0, min=0.0, max=40.0, soft_max=20.0, group="Marble",
              help="A: how far turbulence shifts the stripes' phase (radians)."),
        Enum("axis", "x", ("x", "y", "z"), group="Marble",
             help="Object axis across the stripes."),
        Float("vein_sharpness", 3.0, min=0.25, max=32.0, soft_max=12.0, log=True, group="Marble",
              help="Exponent on the ramp coordinate: larger gives thinner veins."),
        Float("noise_frequency", 2.0, min=0.05, max=64.0, soft_max=16.0, log=True, group="Noise",
              help="Turbulence lattice cells per object unit."),
        Int("octaves", 5, min=1, max=10, group="Noise", help="Turbulence octaves."),
        Enum("noise_type", "gradient-quintic", NOISE_TYPES, group="Noise", extra={"host_only": True},
             help="Noise summed by the turbulence."),
        Color("color_base", (0.93, 0.91, 0.86), label="Base colour", group="Colours",
              help="Ramp start: the stone between veins (sRGB)."),
        Color("color_mid", (0.62, 0.60, 0.58), label="Middle colour", group="Colours",
              help="Ramp middle (sRGB)."),
        Color("color_vein", (0.14, 0.15, 0.18), label="Vein colour", group="Colours",
              help="Ramp end: the veins (sRGB)."),
        Enum("lighting", "lit", ("lit", "unlit"), group="Lighting",
             help="lit: Phong; unlit: the bare ramp colour (for measuring)."),
        Float("specular", 0.35, min=0.0, max=2.0, group="Lighting", help="Specular strength."),
        Float("shininess", 48.0, min=1.0, max=1024.0, log=True, group="Lighting",
              help="Phong exponent."),
    ]
    # one program per noise type (SP_NOISE_TYPE, built on first use): a uniform type made
    # llvmpipe compile and run all three noise functions
    programs = {f"main_{t}": Program("mesh.vert", "marble.frag", defines={"SP_NOISE_TYPE": i})
                for i, t in enumerate(NOISE_TYPES)}

    def render(self, frame) -> None:
        """Clear, then the mesh with the program of the chosen noise type."""
        frame.clear()
        frame.draw_mesh(f"main_{frame.values['noise_type']}")
