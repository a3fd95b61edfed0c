"""Noise explorer: the shared noise library by type, dimension and octaves, as slice, graph, solid."""

from __future__ import annotations

from shaderplay import Bool, Effect, Enum, Float, Frame, Int, Program

TYPES = ("value", "gradient-cubic", "gradient-quintic", "simplex")
VIEWS = ("slice", "graph", "mesh")


class NoiseExplorer(Effect):
    title = "Noise explorer"
    description = "Value, gradient and simplex noise and their fBm: 2D slice, octave graph, solid."
    default_mesh = "sphere"
    animated = True
    params = [
        Enum("view", "slice", VIEWS, group="View", extra={"host_only": True},
             help="slice: a full-screen 2D slice (grey = 0.5 + 0.5 n, linear); graph: the curve "
                  "n(x) along y = 0 over the lattice grid; mesh: a solid texture on the mesh."),
        Enum("noise_type", "gradient-quintic", TYPES, group="Noise", extra={"host_only": True},
             help="value (Catmull-Rom), gradient with cubic or quintic blending, simplex."),
        Int("dimension", 2, min=1, max=4, group="Noise", extra={"host_only": True},
            help="Noise dimension: 1D x, 2D (x, y), 3D (x, y, z), 4D (x, y, z, time)."),
        Float("frequency", 4.0, min=0.01, max=256.0, soft_min=0.25, soft_max=50.0, log=True,
              group="Noise", help="Lattice cells per object unit (the slice spans 2 units)."),
        Int("octaves", 1, min=1, max=10, group="fBm", help="Number of octaves summed."),
        Float("persistence", 0.5, min=0.0, max=1.0, group="fBm",
              help="Gain: amplitude ratio of successive octaves."),
        Float("lacunarity", 2.0, min=1.0, max=4.0, group="fBm",
              help="Frequency ratio of successive octaves."),
        Int("solo_octave", 0, min=0, max=10, group="fBm",
            help="0 shows the fBm sum; k shows octave k alone (its raw noise, in [-1, 1])."),
        Bool("show_octaves", False, group="View",
             help="Graph view: draw each octave's contribution as its own coloured curve."),
        Float("line_width", 2.0, min=0.5, max=8.0, group="View",
              help="Graph view: curve width in pixels."),
        Float("time_offset", 0.0, min=-100.0, max=100.0, soft_min=-10.0, soft_max=10.0,
              group="Time", help="Static time coordinate t (noise cells): the 4th dimension in "
                                 "4D, a z offset in 3D, an x scroll in 1D/2D."),
        Float("speed", 0.25, min=0.0, max=10.0, soft_max=2.0, group="Time",
              help="t = time_offset + speed * u_time (seconds): the animation."),
    ]
    # one program per dimension (EXPLORER_DIM) and noise type (SP_NOISE_TYPE), each built when
    # first drawn: each holds only its dimension's and type's noise function. With a uniform
    # dimension llvmpipe compiled (and ran) all four dimensions' functions; with a uniform type
    # all three noise functions (the default frame on llvmpipe, CPU: link 52 -> 30 ms, first
    # draw 324 -> 246, each later frame 20 -> 12 ms at 256x256).
    # And per full-screen view (EXPLORER_GRAPH): the slice's program holds no graph code (the
    # default frame's first draw 518 -> 281 ms on llvmpipe: the graph inlines the noise again)
    programs = {
        f"{view}{d}_{t}": Program(vert, frag, defines={"EXPLORER_DIM": d, "SP_NOISE_TYPE": i,
                                                       **extra})
        for view, vert, frag, extra in (
            ("view", "fullscreen.vert", "view.frag", {}),
            ("graph", "fullscreen.vert", "view.frag", {"EXPLORER_GRAPH": 1}),
            ("solid", "mesh.vert", "solid.frag", {}))
        for d in range(1, 5) for i, t in enumerate(TYPES)
    }

    def render(self, frame: Frame) -> None:
        """Slice and graph are full-screen passes; mesh draws the solid texture."""
        frame.clear()
        variant = f"{int(frame.values['dimension'])}_{frame.values['noise_type']}"
        if frame.values["view"] == "mesh":
            frame.draw_mesh(f"solid{variant}")
        elif frame.values["view"] == "graph":
            frame.draw_fullscreen(f"graph{variant}")
        else:
            frame.draw_fullscreen(f"view{variant}")
