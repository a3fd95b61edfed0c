"""The lecture's wood: rings g = rings*r + a*noise(p), grain = g - int(g), light/dark wood, lit."""

from __future__ import annotations

from shaderplay import Color, Effect, Enum, Float, Int, Program, Vec

NOISE_TYPES = ("value", "gradient-cubic", "gradient-quintic", "simplex")


class Wood(Effect):
    title = "Wood"
    description = "Perlin's wood rings: grain = g - int(g), g = rings*r + a*noise(p), Phong lit."
    default_mesh = "sphere"
    params = [
        Float("ring_count", 8.0, min=0.0, max=100.0, soft_max=30.0, group="Rings",
              help="Rings per object unit of distance from the trunk axis."),
        Enum("axis", "y", ("x", "y", "z"), group="Rings", help="The trunk axis (object space)."),
        Vec("center", (-1.6, 0.3), min=-2.0, max=2.0, group="Rings",
            help="Where the trunk axis crosses the plane of the other two coordinates."),
        Float("ring_sharpness", 2.5, min=0.2, max=16.0, soft_max=8.0, log=True, group="Rings",
              help="Early-to-late wood profile exponent: larger gives thinner dark rings."),
        Float("grain_amount", 0.6, min=0.0, max=8.0, soft_max=3.0, group="Grain",
              help="a: noise distortion of the rings, in rings."),
        Float("grain_frequency", 2.0, min=0.05, max=64.0, soft_max=16.0, log=True,
              group="Grain", help="Distortion noise lattice cells per object unit."),
        Int("octaves", 3, min=1, max=10, group="Grain", help="Distortion fBm octaves."),
        Enum("noise_type", "gradient-quintic", NOISE_TYPES, group="Grain", extra={"host_only": True},
             help="Noise of the distortion."),
        Float("fiber", 0.15, min=0.0, max=1.0, group="Grain",
              help="Darkening by fine fibres running along the axis."),
        Color("light_wood", (0.86, 0.64, 0.40), label="Light wood", group="Colours",
              help="Early wood (sRGB)."),
        Color("dark_wood", (0.45, 0.24, 0.10), label="Dark wood", group="Colours",
              help="Late wood, the ring lines (sRGB)."),
        Enum("lighting", "lit", ("lit", "unlit"), group="Lighting",
             help="lit: Phong; unlit: the bare wood colour (for measuring)."),
        Float("specular", 0.2, min=0.0, max=2.0, group="Lighting", help="Specular strength."),
        Float("shininess", 24.0, min=1.0, max=1024.0, log=True, group="Lighting",
              help="Phong exponent."),
    ]
    # one program per noise type (SP_NOISE_TYPE, built on first use): a uniform type made
    # llvmpipe compile and run all three noise functions
    programs = {f"main_{t}": Program("mesh.vert", "wood.frag", defines={"SP_NOISE_TYPE": i})
                for i, t in enumerate(NOISE_TYPES)}

    def render(self, frame) -> None:
        """Clear, then the mesh with the program of the chosen noise type."""
        frame.clear()
        frame.draw_mesh(f"main_{frame.values['noise_type']}")
