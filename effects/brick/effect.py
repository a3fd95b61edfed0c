"""The lecture's procedural brick (Orange Book ch. 6), with the noisy steps 4-7 as parameters."""

from shaderplay import Bool, Color, Effect, Enum, Float, Program, Vec


class Brick(Effect):
    title = "Procedural brick"
    description = "Orange Book brick: brick or mortar from object-space x/y, lit per vertex."
    default_mesh = "sphere"
    params = [
        Color("brick_color", (1.0, 0.3, 0.2), label="Brick colour", group="Colours",
              help="BrickColor (sRGB)."),
        Color("mortar_color", (0.85, 0.86, 0.84), label="Mortar colour", group="Colours",
              help="MortarColor (sRGB)."),
        Vec("brick_size", (0.30, 0.15), min=0.005, max=10.0, soft_min=0.02, soft_max=1.0,
            step=0.005, label="Brick size", group="Pattern",
            help="BrickSize: width and height of one brick plus its mortar, object units."),
        Vec("brick_pct", (0.90, 0.85), min=0.0, max=1.0, step=0.005, label="Brick percent",
            group="Pattern", help="BrickPct: the share of each cell that is brick (x, y)."),
        Bool("antialias", True, group="Pattern",
             help="Box-filter the brick edges over the pixel footprint (fwidth); off shows "
                  "the aliased step of the original shader."),
        Enum("lighting", "lit", ("lit", "unlit"), group="Lighting",
             help="lit: diffuse + specular per vertex; unlit: the bare pattern."),
        Float("specular", 0.3, min=0.0, max=1.0, group="Lighting",
              help="SpecularContribution: the specular share of the vertex lighting."),
        Float("color_noise", 0.0, min=0.0, max=1.0, group="Noise",
              help="Step 4: brick brightness modulated by fBm (0: off)."),
        Float("color_noise_frequency", 12.0, min=0.1, max=200.0, soft_max=60.0, log=True,
              group="Noise", help="Colour noise lattice cells per object unit."),
        Float("brick_variation", 0.0, min=0.0, max=1.0, group="Noise",
              help="Step 5: a random darkening and tint per brick (0: off)."),
        Float("dirt_density", 0.0, min=0.0, max=1.0, group="Noise",
              help="Step 6: the share of the wall under black spots (0: off)."),
        Float("dirt_size", 0.15, min=0.005, max=2.0, soft_max=0.6, log=True, group="Noise",
              help="Scale of the dirt spots in object units."),
        Float("edge_amplitude", 0.0, min=0.0, max=0.5, group="Noise",
              help="Step 7: curvy brick edges, mortar lines displaced by noise (in bricks)."),
        Float("edge_frequency", 6.0, min=0.1, max=100.0, soft_max=40.0, log=True,
              group="Noise", help="Edge displacement noise cells per object unit."),
    ]
    programs = {"main": Program("brick.vert", "brick.frag", defines={"BRICK_NOISE": 0}),
                "noisy": Program("brick.vert", "brick.frag", defines={"BRICK_NOISE": 1})}

    NOISE = ("color_noise", "brick_variation", "dirt_density", "edge_amplitude")

    def render(self, frame) -> None:
        """The plain program unless a noise step is on (llvmpipe runs untaken branches)."""
        frame.clear()
        noisy = any(frame.values[p] > 0.0 for p in self.NOISE)
        frame.draw_mesh("noisy" if noisy else "main")
