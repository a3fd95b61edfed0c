"""The lecture's procedural brick (Orange Book ch. 6): brick or mortar from object-space x/y."""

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
    ]
    programs = {"main": Program("brick.vert", "brick.frag")}
