"""Screen-space ambient occlusion, the lecture's two methods, beside a ray-traced ground truth.

Pass 1 writes view-space position and normal into a G-buffer; pass 2 computes the occlusion
per pixel (method 1: hemisphere samples tested against the depth; method 2: re-projected
neighbour pixels as disks or spheres projected onto the receiver's hemisphere); pass 3 blurs
it (depth-aware); pass 4 lights with the AO factor on the ambient term, or shows a view.

The ground truth (views truth, side-by-side, error) is per-pixel AO by Embree rays against
the mesh from the G-buffer's points, feeler = R, at ``truth_scale`` of the resolution with
``truth_rays`` rays per pixel. With it, render() measures both methods against the truth
(mean absolute error, bias, correlation over the mesh's pixels), prints the numbers when they
change and keeps them in ``effect.stats``.
"""

from __future__ import annotations

import sys

import numpy as np
from shaderplay import Color, Effect, Enum, Float, Int, Program, Sampler, Target

VIEWS = ("lit", "ao", "ao-raw", "position", "normal", "depth", "truth", "side-by-side", "error",
         "phong")
TRUTH_VIEWS = ("truth", "side-by-side", "error")


def kernel(n: int, seed: int = 0) -> np.ndarray:
    """Method 1's kernel: ``n`` points in the unit hemisphere (z up), denser near the centre."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3))
    v[:, 2] = np.abs(v[:, 2]) + 0.05
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    s = (np.arange(n) + 1) / n
    v *= (0.1 + 0.9 * s * s)[:, None] * rng.uniform(0.5, 1.0, (n, 1)) ** 0.5
    return v.astype(np.float32).reshape(1, n, 3)


def noise(seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).random((4, 4, 2)).astype(np.float32)


def stats(ao: np.ndarray, truth: np.ndarray) -> dict[str, float]:
    """MAE, bias (mean ao - truth) and Pearson correlation of two equally shaped samples."""
    d = ao - truth
    if len(d) < 2 or ao.std() == 0 or truth.std() == 0:
        corr = float("nan")
    else:
        corr = float(np.corrcoef(ao, truth)[0, 1])
    return {"mae": float(np.abs(d).mean()), "bias": float(d.mean()), "corr": corr,
            "pixels": int(len(d))}


class Ssao(Effect):
    title = "Screen-space ambient occlusion"
    description = ("Deferred SSAO, the lecture's method 1 (hemisphere samples vs depth) and "
                   "method 2 (re-projected disks), blurred, beside a ray-traced truth.")
    default_mesh = "box-corner"
    default_camera = (35.0, 30.0, 3.2)
    params = [
        Enum("method", "1", ("1", "2"), group="Occlusion", extra={"host_only": True},
             help="1: points in a normal-oriented hemisphere tested against the depth; "
                  "2: neighbour pixels re-projected as disks/spheres onto the hemisphere."),
        Float("radius", 0.3, min=0.005, max=4.0, soft_max=1.0, log=True, group="Occlusion",
              help="R: the neighbourhood radius in mesh units (meshes are 2 across)."),
        Int("samples", 16, min=1, max=64, group="Occlusion",
            help="Samples per pixel (kernel points / neighbour pixels)."),
        Float("bias", 0.01, min=0.0, max=0.2, soft_max=0.05, group="Occlusion",
              help="Depth bias in mesh units against self-occlusion."),
        Float("power", 1.0, min=0.1, max=4.0, group="Occlusion",
              help="Strength: the AO term is raised to this power."),
        Int("blur", 2, min=0, max=4, group="Occlusion",
            help="Depth-aware box blur radius in pixels (0: off)."),
        Enum("orientation", "receiver", ("receiver", "normal"), group="Method 2",
             help="Disks face the receiver, or lie perpendicular to the normal at q_i."),
        Enum("shape", "disk", ("disk", "sphere"), group="Method 2",
             help="Approximate the surface around q_i by a disk or by a sphere."),
        Enum("coverage", "scaled-area", ("scaled-area", "spherical-cap"), group="Method 2",
             help="Covered solid angle: the disk's area scaled by 1/d^2, or the exact cap."),
        Enum("disk_radius_mode", "footprint", ("footprint", "fixed"), group="Method 2",
             help="footprint: r_i from the surface area each sample stands for (depends on "
                  "distance); fixed: r_i = disk radius in mesh units."),
        Float("disk_radius", 1.0, min=0.0, max=4.0, soft_max=2.0, group="Method 2",
              help="r_i in mesh units (fixed), or the footprint radius' multiplier."),
        Enum("view", "lit", VIEWS, group="View", extra={"host_only": True}, uniform="u_view_choice",
             help="lit result, AO term (blurred / raw), G-buffer channels, the ray-traced "
                  "truth, SSAO | truth | error side by side, error heat map, plain Phong."),
        Color("base_color", (0.8, 0.78, 0.74), label="Base colour", group="View"),
        Float("ambient_level", 0.6, min=0.0, max=1.0, group="View",
              help="Share of the ambient term (the one AO multiplies) in the lighting."),
        Int("truth_rays", 256, min=16, max=4096, group="Ground truth", extra={"host_only": True},
            help="Embree rays per pixel of the ray-traced truth."),
        Float("truth_scale", 0.25, min=0.05, max=1.0, group="Ground truth",
              extra={"host_only": True}, help="Resolution of the truth relative to the frame."),
    ]
    programs = {
        "gbuffer": Program("gbuffer.vert", "gbuffer.frag"),
        "ssao1": Program("fullscreen.vert", "ssao1.frag"),
        "ssao2": Program("fullscreen.vert", "ssao2.frag"),
        "blur": Program("fullscreen.vert", "blur.frag"),
        "compose": Program("fullscreen.vert", "compose.frag"),
        "phong": Program("mesh.vert", "phong.frag"),
    }
    targets = [
        Target("gbuf", components=4, dtype="f4", count=2, filter="nearest"),
        Target("ao_raw", components=1, dtype="f4", depth=False, filter="nearest"),
        Target("ao", components=1, dtype="f4", depth=False),
        Target("other_raw", components=1, dtype="f4", depth=False, filter="nearest"),
        Target("other", components=1, dtype="f4", depth=False),
    ]

    #: the last measurement against the truth: {"method 1": {...}, "method 2": {...}}
    stats: dict = {}
    _truth_key = None
    _truth = None
    _scene = None

    def occlusion(self, frame, method: str, raw, out, g) -> None:
        """Pass 2 (method 1 or 2) into ``raw``, pass 3 (blur) into ``out``."""
        v = frame.values
        n = v["samples"]
        tex = {"t_pos": g.colors[0], "t_normal": g.colors[1],
               "t_noise": frame.texture_from_array(
                   "noise", noise, sampler=Sampler(wrap="repeat", filter="nearest"))}
        uni = {"u_viewport": (float(frame.size[0]), float(frame.size[1]))}
        if method == "1":
            tex["t_kernel"] = frame.texture_from_array(
                "kernel", lambda: kernel(n), version=n,
                sampler=Sampler(wrap="clamp", filter="nearest"))
        frame.draw_fullscreen("ssao" + method, target=raw, uniforms=uni, textures=tex)
        frame.draw_fullscreen("blur", target=out, textures={"t_ao": raw.color,
                                                            "t_pos": g.colors[0]})

    def render(self, frame) -> None:
        v = frame.values
        if v["view"] == "phong":
            frame.clear()
            frame.draw_mesh("phong")
            return
        g = frame.target("gbuf")
        frame.clear(g, color=(0, 0, 0, 0))
        frame.draw_mesh("gbuffer", target=g)
        raw, ao = frame.target("ao_raw"), frame.target("ao")
        self.occlusion(frame, v["method"], raw, ao, g)
        truth = None
        if v["view"] in TRUTH_VIEWS:
            truth = self.truth(frame, g)
            self.measure(frame, g, truth)
        bg = frame.renderer.background_linear(frame.scene)
        frame.clear()
        frame.draw_fullscreen("compose", uniforms={
            "u_view_mode": VIEWS.index(v["view"]), "u_background": tuple(bg),
            "u_far_shown": float(frame.scene.camera.distance + 1.5)},
            textures={"t_pos": g.colors[0], "t_normal": g.colors[1], "t_ao": ao.color,
                      "t_ao_raw": raw.color,
                      "t_truth": truth[0] if truth is not None else ao.color})

    # --- the ray-traced ground truth -----------------------------------------------------
    def truth(self, frame, g):
        """(texture of (A * coverage, coverage), A grid, coverage grid, pixel indices)."""
        from shaderplay.ao_ref import ambient_occlusion, scene_of

        v = frame.values
        w, h = frame.size
        tw, th = max(1, round(w * v["truth_scale"])), max(1, round(h * v["truth_scale"]))
        mv = frame.view @ frame.model
        key = (frame.mesh_data.key, mv.tobytes(), frame.proj.tobytes(), (w, h), (tw, th),
               v["radius"], v["truth_rays"])
        if self._truth_key != key:
            pos = frame.read(g, 0)
            nrm = frame.read(g, 1)
            ys = ((np.arange(th) + 0.5) * h / th).astype(int)
            xs = ((np.arange(tw) + 0.5) * w / tw).astype(int)
            p = pos[ys][:, xs].reshape(-1, 4)
            nn = nrm[ys][:, xs].reshape(-1, 4)[:, :3]
            cov = p[:, 3] > 0.5
            inv = np.linalg.inv(mv)
            pts = (p[cov, :3] @ inv[:3, :3].T) + inv[:3, 3]
            nob = nn[cov] @ mv[:3, :3]  # inverse-transpose of a rotation+uniform scale
            nob /= np.maximum(np.linalg.norm(nob, axis=1, keepdims=True), 1e-12)
            m = frame.mesh_data
            if self._scene is None or self._scene[0] != m.key:
                self._scene = (m.key, scene_of(m.positions, m.faces))
            a = np.ones(tw * th, np.float32)
            if cov.any():
                a[cov] = ambient_occlusion(pts, nob, m.positions, m.faces, v["truth_rays"],
                                           v["radius"], seed=11, scene=self._scene[1])
            grid = np.stack([a * cov, cov.astype(np.float32)], 1).reshape(th, tw, 2)
            self._truth = (grid, a.reshape(th, tw), cov.reshape(th, tw), (ys, xs))
            self._truth_key = key
        grid = self._truth[0]
        tex = frame.texture_from_array("truth", grid, version=hash(key),
                                       sampler=Sampler(wrap="clamp", filter="linear"))
        return (tex, *self._truth[1:])

    def measure(self, frame, g, truth) -> None:
        """Both methods (blurred, as shown) against the truth at the truth's pixels."""
        _, a, cov, (ys, xs) = truth
        out = {}
        for method in ("1", "2"):
            if method == frame.values["method"]:
                img = frame.read(frame.target("ao"))[..., 0]
            else:
                raw, oth = frame.target("other_raw"), frame.target("other")
                self.occlusion(frame, method, raw, oth, g)
                img = frame.read(oth)[..., 0]
            s = img[ys][:, xs]
            out[f"method {method}"] = stats(s[cov], a[cov])
        if out != self.stats:
            type(self).stats = out
            v = frame.values
            txt = "; ".join(f"{k}: MAE {s['mae']:.3f}, bias {s['bias']:+.3f}, "
                            f"correlation {s['corr']:.2f}" for k, s in out.items())
            print(f"ssao vs ray-traced truth (R {v['radius']:g}, {v['samples']} samples, "
                  f"{v['truth_rays']} rays x {out['method 1']['pixels']} px): {txt}",
                  file=sys.stderr)
