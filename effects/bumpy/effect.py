"""Procedural bump mapping: normals tilted by the analytic gradient of simplex fBm, Phong lit."""

from __future__ import annotations

from shaderplay import Color, Effect, Enum, Float, Int, Program


class Bumpy(Effect):
    title = "Bump mapping"
    description = "Phong shading with the normal perturbed by the analytic simplex-noise gradient."
    default_mesh = "sphere"
    params = [
        Float("amplitude", 0.02, min=0.0, max=0.5, soft_max=0.15, group="Bumps",
              help="Bump height A in object units (0: plain Phong)."),
        Float("frequency", 5.0, min=0.1, max=200.0, soft_max=40.0, log=True, group="Bumps",
              help="Noise lattice cells per object unit."),
        Int("octaves", 3, min=1, max=8, group="Bumps",
            help="Simplex fBm octaves of the height field (lacunarity 2)."),
        Float("persistence", 0.5, min=0.0, max=1.0, group="Bumps",
              help="Gain of successive octaves."),
        Enum("display", "shaded", ("shaded", "normals", "height"), group="Bumps",
             help="shaded: Phong; normals: 0.5 + 0.5 n (world space, linear); height: the "
                  "height field as grey."),
        Color("base_color", (0.75, 0.42, 0.28), label="Base colour", group="Surface",
              help="Diffuse colour (sRGB)."),
        Float("specular", 0.5, min=0.0, max=2.0, group="Surface", help="Specular strength."),
        Float("shininess", 40.0, min=1.0, max=1024.0, log=True, group="Surface",
              help="Phong exponent."),
    ]
    programs = {"main": Program("mesh.vert", "bumpy.frag")}
