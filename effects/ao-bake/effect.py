"""Object-space ambient occlusion, baked per vertex on the GPU and cached (the lecture's
"light map" of self-occlusion): A(x) = (1/pi) * integral of V(x, w) (n . w) dw, V = 0 when the
mesh lies within the feeler length of x in direction w.

GPU method: depth peeling. For each of ``directions`` directions w (a spherical Fibonacci set,
randomly rotated) the mesh is rendered orthographically along -w into ``layers`` peeled depth
layers (layer k = the nearest surface behind layer k-1). A vertex's nearest occluder towards
w is the deepest layer still in front of it, so a *finite* feeler is an exact test (a single
depth map only tells whether anything at all lies in front). A point pass then adds
(n . w) * visible and (n . w) per vertex into a float accumulator: A = the ratio, a
cosine-weighted estimate normalised by the weights the directions actually gave.

The CPU reference (``shaderplay.ao_ref``: Embree rays) is the ``reference`` view, and
``error`` shows |GPU - reference| as a heat map.
"""

from __future__ import annotations

import math

import numpy as np
from shaderplay import Bake, Color, Effect, Enum, Float, Int, Program, Target
from shaderplay.scene import look_at

VIEWS = ("colour", "ao", "lit", "effect", "reference", "error")
#: other effects' looks the AO can multiply (view "effect")
BASES = ("brick", "gloss", "marble", "wood")
PEEL_SIZE = 512
MAX_LAYERS = 6
ACC_W = 1024


def ortho(r: float, near: float, far: float) -> np.ndarray:
    m = np.eye(4)
    m[0, 0] = m[1, 1] = 1.0 / r
    m[2, 2] = -2.0 / (far - near)
    m[2, 3] = -(far + near) / (far - near)
    return m


def fibonacci_directions(n: int, seed: int = 0) -> np.ndarray:
    """``n`` near-uniform unit vectors on the sphere, randomly rotated (deterministic)."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = i * math.pi * (3.0 - math.sqrt(5.0))
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    d = np.stack([r * np.cos(phi), r * np.sin(phi), z], 1)
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return d @ q.T


class AoBake(Effect):
    title = "Ambient occlusion (baked)"
    description = ("Per-vertex ambient occlusion baked on the GPU by depth peeling from many "
                   "directions, cached; the feeler length sets how far occluders count.")
    default_mesh = "sphere-floor"
    default_camera = (30.0, 25.0, 3.0)
    params = [
        Float("feeler", 0.5, min=0.001, max=100.0, soft_min=0.01, soft_max=4.0, log=True,
              group="Bake", help="Occlusion feeler length in mesh units (meshes are 2 across): "
              "long feelers darken everything, short ones only creases."),
        Int("directions", 256, min=16, max=4096, soft_max=512, group="Bake",
            help="Directions rendered (each: one depth-peeled view of the mesh)."),
        Int("layers", 4, min=1, max=MAX_LAYERS, group="Bake",
            help="Depth layers peeled per direction; a vertex behind more surfaces than this "
                 "counts as occluded."),
        Enum("gpu_method", "kbuffer", ("kbuffer", "peel"), group="Bake",
             help="peel: one mesh pass per layer (depth peeling); kbuffer: all layers in one "
                  "pass (image atomics keep each pixel's K nearest depths)."),
        Float("bias", 0.5, min=0.0, max=8.0, group="Bake",
              help="Depth bias in peel texels against self-occlusion "
                   "(beyond the tangent plane)."),
        Int("reference_rays", 256, min=16, max=4096, group="Reference",
            help="Embree rays per vertex of the CPU reference (views reference and error)."),
        Enum("view", "colour", VIEWS, extra={"host_only": True}, uniform="u_view_choice",
             help="colour: base colour x A; ao: A alone (pixel value = A); lit: Lambert + ambient, both x A; "
                  "effect: another effect's look x A; reference: the CPU rays' A; error: "
                  "|GPU - reference| (black 0, red 0.05, yellow 0.1+)."),
        Enum("base_effect", "brick", BASES, extra={"host_only": True},
             help="The effect whose look the AO multiplies in view 'effect'."),
        Color("base_color", (0.85, 0.82, 0.78), label="Base colour",
              help="Surface colour multiplied by A (sRGB)."),
        Float("strength", 1.0, min=0.0, max=4.0, help="A is raised to this power."),
    ]
    programs = {
        "peel": Program("peel.vert", "peel.frag"),
        "gather": Program("gather.vert", "gather.frag"),
        "kbuf": Program("peel.vert", "kbuf.frag"),
        "gather_kb": Program("gather.vert", "gather.frag", defines={"SP_KBUFFER": 1}),
        "shade": Program("ao.vert", "ao.frag"),
    }
    targets = [Target(f"peel{k}", components=1, dtype="f4", size=(PEEL_SIZE, PEEL_SIZE),
                      filter="nearest") for k in range(MAX_LAYERS)] + [
        Target("acc_a", components=2, dtype="f4", depth=False, size=(ACC_W, ACC_W),
               filter="nearest"),
        Target("acc_b", components=2, dtype="f4", depth=False, size=(ACC_W, ACC_W),
               filter="nearest"),
        Target("base", components=4, dtype="f2", filter="nearest"),
    ]
    bakes = [
        Bake("ao", method="bake_ao",
             params=("feeler", "directions", "layers", "bias", "gpu_method"),
             attribute="in_ao", version=4, label="ambient occlusion"),
        Bake("reference", method="bake_reference", params=("feeler", "reference_rays"),
             version=1, label="reference rays"),
    ]

    _ref_bound = None

    # --- the GPU bake ----------------------------------------------------------------------
    def bake_ao(self, job):
        """Depth layers (peeled, or a K-buffer) from ``directions`` directions; yields after
        every mesh draw."""
        f, mesh, v = job.frame, job.mesh, job.values
        if mesh.vertex_count > ACC_W * ACC_W:
            raise ValueError(f"ao-bake handles up to {ACC_W * ACC_W} vertices, the mesh has "
                             f"{mesh.vertex_count}")
        rows = -(-mesh.vertex_count // ACC_W)
        acc = [f.target("acc_a"), f.target("acc_b")]
        for t in acc:
            f.clear(t, color=(0, 0, 0, 0))
        nl = v["layers"]
        peels = [f.target(f"peel{k}") for k in range(nl if v["gpu_method"] == "peel" else 1)]
        centre = (mesh.positions.max(0) + mesh.positions.min(0)).astype(np.float64) / 2
        r = float(np.linalg.norm(mesh.positions - centre, axis=1).max()) * 1.01 + 1e-3
        dirs = fibonacci_directions(max(1, v["directions"] // 2))  # each serves d and -d
        proj = ortho(r, 0.0, 2 * r + 0.02)
        common = {"u_range": 2 * r + 0.02, "u_texel": 2 * r / PEEL_SIZE,
                  "u_feeler": float(v["feeler"]), "u_bias": float(v["bias"]),
                  "u_layers": nl, "u_acc_size": (ACC_W, ACC_W)}
        layer_tex = {f"t_peel{k}": peels[min(k, len(peels) - 1)].color for k in range(MAX_LAYERS)}
        kb = None
        if v["gpu_method"] == "kbuffer":
            import moderngl

            kb = f.ctx.texture_array((PEEL_SIZE, PEEL_SIZE, nl), 1, dtype="u4")
            kb.filter = (moderngl.NEAREST, moderngl.NEAREST)
            empty = np.full(PEEL_SIZE * PEEL_SIZE * nl, 0xFFFFFFFF, np.uint32).tobytes()
        src = 0
        try:
            for i, d in enumerate(dirs):
                eye = centre + d * (r + 0.01)
                up = (0.0, 1.0, 0.0) if abs(d[1]) < 0.9 else (1.0, 0.0, 0.0)
                mvp = (proj @ look_at(eye, centre, up)).astype(np.float32)
                m = np.ascontiguousarray(mvp.T).tobytes()
                if kb is not None:
                    kb.write(empty)
                    kb.bind_to_image(0, read=True, write=True)
                    f.draw_mesh("kbuf", target=peels[0], depth_test=False, depth_write=False,
                                color_mask=(False, False, False, False),
                                uniforms={"u_dir_mvp": m, "u_layers": nl})
                    f.ctx.memory_barrier()
                    yield (i + 0.5) / len(dirs)
                    gather, tex = "gather_kb", {"t_kbuf": kb}
                else:
                    for k, pt in enumerate(peels):
                        f.clear(pt, color=(1, 1, 1, 1))
                        f.draw_mesh("peel", target=pt,
                                    uniforms={"u_dir_mvp": m, "u_first": int(k == 0)},
                                    textures={"t_prev": peels[k - 1].color if k else pt.color})
                        # one mesh draw a chunk: the window gets a frame in between
                        yield (i + (k + 1) / (len(peels) + 1)) / len(dirs)
                    gather, tex = "gather", layer_tex
                f.draw_mesh(gather, target=acc[1 - src], mode="points", depth_test=False,
                            uniforms={**common, "u_dir_mvp": m, "u_dir": tuple(map(float, d))},
                            textures={**tex, "t_acc": acc[src].color})
                src = 1 - src
                yield (i + 1) / len(dirs)
        finally:
            if kb is not None:
                kb.release()
        sums = f.read(acc[src]).reshape(-1, 2)[: mesh.vertex_count]
        del rows
        return np.where(sums[:, 1] > 0, sums[:, 0] / np.maximum(sums[:, 1], 1e-12),
                        1.0).astype(np.float32)

    # --- the CPU reference (Embree) --------------------------------------------------------
    def bake_reference(self, job):
        from shaderplay.ao_ref import ambient_occlusion, scene_of

        m, v = job.mesh, job.values
        scene = scene_of(m.positions, m.faces)
        out = np.empty(m.vertex_count, np.float32)
        step = max(1, 200_000 // v["reference_rays"])
        for s in range(0, m.vertex_count, step):
            e = min(m.vertex_count, s + step)
            out[s:e] = ambient_occlusion(m.positions[s:e], m.normals[s:e], m.positions,
                                         m.faces, v["reference_rays"], v["feeler"],
                                         seed=s, scene=scene)
            yield e / m.vertex_count
        return out

    # --- drawing ---------------------------------------------------------------------------
    def render(self, frame) -> None:
        view = frame.values["view"]
        ao = frame.bake("ao")
        ref = None
        if view in ("reference", "error"):
            ref = frame.bake("reference")
            if ref is not None and (self._ref_bound is not ref or
                                    frame.mesh_data.attribute("in_ao_ref") is None):
                frame.set_attribute("in_ao_ref", ref)
                self._ref_bound = ref
        mode = VIEWS.index(view)
        if ref is None and view in ("reference", "error"):
            mode = VIEWS.index("ao")  # until the reference exists
        textures = {}
        if view == "effect":
            frame.draw_effect(frame.values["base_effect"])
            base = frame.target("base")
            frame.copy(base)
            textures["t_base"] = base.color
        frame.clear()
        frame.draw_mesh("shade", uniforms={"u_view_mode": mode,
                                           "u_ready": int(ao is not None)}, textures=textures)
