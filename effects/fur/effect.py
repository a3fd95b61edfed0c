"""The lecture's shells-and-fins fur: offset shells drawn with instancing, each cut out of a 3D
strand texture, and fins on the silhouette edges (a triangles_adjacency geometry shader) that
hide the shells' gaps there. Plus the "more tricks" slide: colour, combing/length and
distribution textures, gravity and wind, self-shadowing and a Kajiya-Kay highlight."""

from __future__ import annotations

import numpy as np
from shaderplay import Bool, Color, Effect, Enum, Float, Int, Program, Sampler

from .fur_textures import (
    CELL,
    FIN_STRANDS,
    STRAND_SIZE,
    color_texture,
    comb_texture,
    fin_texture,
    strand_texture,
)

#: strand cells per tile of the strand texture (the shader's FUR_TILE_CELLS)
TILE_CELLS = STRAND_SIZE // CELL
DEFINES = {"FUR_TILE_CELLS": TILE_CELLS, "FUR_STRAND_SIZE": STRAND_SIZE, "FUR_FIN_STRANDS": FIN_STRANDS}
#: what to draw over the base mesh (the lecture's "8 shells" vs "8 shells + fins" figure)
SHOW = ("fur", "shells", "fins")
GRAVITY_WORLD = np.array([0.0, -1.0, 0.0])
WIND_WORLD = np.array([1.0, 0.0, 0.35])


class Fur(Effect):
    title = "Fur (shells and fins)"
    description = ("Instanced shells cut from a 3D strand texture plus fins on the silhouette "
                   "edges; combing, gravity, wind, self-shadowing, Kajiya-Kay highlights.")
    default_mesh = "sphere"
    needs_adjacency = True
    animated = True
    params = [
        Int("shells", 16, min=1, max=64, group="Shells",
            help="Number of shells (offset copies of the mesh), drawn in one instanced call."),
        Float("length", 0.1, min=0.0, max=1.0, soft_max=0.4, step=0.005, group="Shells",
              help="Fur length in object units (the mesh spans 2)."),
        Float("strands", 96.0, min=4.0, max=256.0, soft_max=128.0, log=True, group="Strands",
              help="Strands per object unit (the strand texture's cells)."),
        Float("density", 0.9, min=0.0, max=1.0, step=0.01, group="Strands",
              help="Share of the strands that grow."),
        Float("thickness", 0.9, min=0.05, max=1.0, step=0.01, group="Strands",
              help="Strand radius at the root, as a share of the largest; strands thin to "
                   "nothing at their tips."),
        Float("opacity", 1.0, min=0.0, max=1.0, step=0.01, group="Strands",
              help="Alpha of a strand (below 1: gaseous)."),
        Color("root_color", (0.32, 0.2, 0.12), label="Root colour", group="Colour",
              help="Hair colour at the root (sRGB)."),
        Color("tip_color", (0.85, 0.66, 0.45), label="Tip colour", group="Colour",
              help="Hair colour at the tip (sRGB)."),
        Float("color_variation", 0.5, min=0.0, max=1.0, step=0.01, group="Colour",
              help="How much the hair colour texture (patches and streaks) and the per-strand "
                   "tint vary the colour."),
        Float("comb", 0.4, min=0.0, max=3.0, soft_max=1.5, step=0.01, group="Shape",
              help="Bend along the combing texture's direction (down and back, swirling)."),
        Float("length_variation", 0.5, min=0.0, max=1.0, step=0.01, group="Shape",
              help="How much the length map shortens the fur in places."),
        Float("gravity", 0.3, min=0.0, max=3.0, soft_max=1.5, step=0.01, group="Shape",
              help="Bend downwards (world -y), growing towards the tip."),
        Float("wind", 0.0, min=0.0, max=3.0, soft_max=1.5, step=0.01, group="Shape",
              help="Strength of an animated wind bend (world +x, a little +z)."),
        Float("wind_frequency", 0.6, min=0.0, max=10.0, soft_max=3.0, step=0.05, group="Shape",
              help="Wind sway frequency in Hz."),
        Bool("fins", True, group="Fins", extra={"host_only": True},
             help="Draw fins on the silhouette edges (they hide the shells' gaps there)."),
        Float("fin_strength", 0.8, min=0.0, max=1.0, step=0.01, group="Fins",
              help="Opacity of the fins."),
        Enum("show", "fur", SHOW, group="Fins", extra={"host_only": True},
             help="fur: shells (+ fins if on); shells: the shells alone; fins: the fins alone."),
        Float("shadow", 0.6, min=0.0, max=1.0, step=0.01, group="Lighting",
              help="Self-shadowing: darkening towards the roots."),
        Float("highlight", 0.35, min=0.0, max=2.0, step=0.01, group="Lighting",
              help="Strength of the Kajiya-Kay highlight along the strands."),
        Float("shininess", 48.0, min=1.0, max=512.0, soft_max=200.0, log=True, group="Lighting",
              help="Sharpness of the highlight."),
    ]
    programs = {
        # The skin keeps its own program. Drawn with the shells' program (a u_base uniform, tried
        # 2026-12-18) the images were identical but llvmpipe was slower: it JIT-compiles a
        # fragment variant per blend/depth state, so the opaque skin still costs a compile, now
        # of the whole shell shader (reload CPU ~730 -> ~930 ms), and the skin runs the shells'
        # path too (frame +7%). Each program has a fragment shader file of its own: llvmpipe
        # compiles every program whose source text changed (even where only another program's
        # #ifdef branch did), so an edit of fur.frag builds the shells alone.
        "base": Program("fur_shell.vert", "fur_skin.frag", defines={**DEFINES, "FUR_BASE": 1}),
        "shells": Program("fur_shell.vert", "fur.frag", defines=DEFINES),
        "fins": Program("gs_mesh.vert", "fur_fin.frag", "fur_fins.geom", defines=DEFINES),
        # the same silhouette test, one record per fin, for transform feedback (tests)
        "fin_capture": Program("gs_mesh.vert", None, "fur_fins.geom",
                               defines={**DEFINES, "SP_CAPTURE": 1}, varyings=("cap_edge",)),
    }

    def textures(self, frame) -> dict:
        """The three textures of the slide plus the fin strands (made once, host-owned; the
        generated arrays are cached on disk for the next process: ~0.3 s of numpy each time)."""
        repeat = Sampler(wrap="repeat", mipmaps=True)
        field = Sampler(wrap="clamp")
        return {
            "t_strands": frame.texture_from_array("fur.strands", strand_texture, kind="3d",
                                                  sampler=repeat, cache=True),
            "t_fin": frame.texture_from_array("fur.fin", fin_texture, kind="2d",
                                              sampler=Sampler(wrap=("repeat", "clamp"))),
            "t_hair_color": frame.texture_from_array("fur.color", color_texture, kind="3d",
                                                     sampler=field, cache=True),
            "t_comb": frame.texture_from_array("fur.comb", comb_texture, kind="3d",
                                               sampler=field, cache=True),
        }

    def uniforms(self, frame) -> dict:
        """World gravity and wind turned into object space; every program reads them."""
        inv = np.linalg.inv(np.asarray(frame.model, np.float64)[:3, :3])

        def obj(d: np.ndarray) -> tuple[float, ...]:
            v = inv @ d
            return tuple(float(x) for x in v / max(np.linalg.norm(v), 1e-12))

        return {"u_gravity_obj": obj(GRAVITY_WORLD), "u_wind_obj": obj(WIND_WORLD),
                "u_shell_first": 0}

    def render(self, frame) -> None:
        """Skin (opaque), then every shell in one instanced draw from the base outwards
        (blended, depth write off), then the fins."""
        v = frame.values
        tex, uni = self.textures(frame), self.uniforms(frame)
        frame.clear()
        frame.draw_mesh("base", uniforms=uni, textures=tex)
        show = v["show"]
        if show != "fins":
            frame.draw_mesh("shells", uniforms=uni, textures=tex, instances=int(v["shells"]),
                            cull="back", blend="alpha", depth_write=False)
        if show == "fins" or (show == "fur" and v["fins"]):
            frame.draw_mesh("fins", mode="adjacency", uniforms=uni, textures=tex,
                            blend="alpha", depth_write=False)
