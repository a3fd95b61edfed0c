"""The spectral test: tuples of RANDU, rand(), sin-fract and PCG as 2D/3D scatter plots."""

from __future__ import annotations

import math

import numpy as np
from shaderplay import Bool, Color, Effect, Enum, Float, Frame, Int, Program
from shaderplay.scene import Camera, gl_bytes, look_at

GENERATORS = ("randu", "lcg", "sin-fract", "pcg")
#: RANDU's triples satisfy 9 x_k - 6 x_{k+1} + x_{k+2} = 0 (mod 2^31): planes with this normal
RANDU_NORMAL = np.array([9.0, -6.0, 1.0]) / math.sqrt(118.0)


def plane_alignment() -> np.ndarray:
    """Rotation taking RANDU's plane normal to the default camera's screen x axis (edge-on)."""
    cam = Camera()
    v = look_at(cam.eye(), np.asarray(cam.target, dtype=np.float64))
    right, up = v[0, :3], v[1, :3]
    n = RANDU_NORMAL
    t = np.array([0.0, 1.0, 0.0]) - n[1] * n
    t /= np.linalg.norm(t)
    src = np.stack([n, t, np.cross(n, t)], axis=1)
    dst = np.stack([right, up, np.cross(right, up)], axis=1)
    m = np.eye(4)
    m[:3, :3] = dst @ src.T
    return m


def orthographic(camera: Camera, aspect: float) -> np.ndarray:
    """Orthographic projection showing what the perspective camera shows at its target."""
    h = camera.distance * math.tan(math.radians(camera.fov) / 2)
    near, far = 0.01, camera.distance * 2 + 10
    m = np.eye(4)
    m[0, 0], m[1, 1] = 1 / (h * aspect), 1 / h
    m[2, 2], m[2, 3] = -2 / (far - near), -(far + near) / (far - near)
    return m


class RngSpectral(Effect):
    title = "RNG spectral test"
    description = "Scatter plots of successive random numbers: RANDU's 15 planes, LCG, hash, PCG."
    default_mesh = "sphere"
    draws_mesh = False  # a scatter plot: --mesh is ignored (and said so once)
    params = [
        Enum("generator", "randu", GENERATORS, group="Generator",
             help="randu: IBM's 65539 x mod 2^31; lcg: rand()'s 1103515245 x + 12345 mod 2^31; "
                  "sin-fract: fract(sin(x) 43758.5453); pcg: pcg3d from hash.glsl."),
        Int("points", 30000, min=16, max=1_000_000, soft_max=200_000, log=True, group="Generator",
            extra={"host_only": True},
            help="Number of tuples plotted (overlapping: point i uses elements i, i+1, i+2)."),
        Int("seed", 0, min=0, max=100_000, group="Generator",
            help="Start value (RANDU x_0 = 2 seed + 1, odd)."),
        Enum("view", "3d", ("2d", "3d"), group="View", uniform="u_view_mode",
             help="2d: (x_i, x_i+1) in the unit square; 3d: (x_i, x_i+1, x_i+2) in the unit "
                  "cube, orbited with the scene camera (orthographic)."),
        Bool("align_planes", True, group="View", extra={"host_only": True},
             help="3D: turn the cube so RANDU's 15 planes are seen edge-on from the default "
                  "camera; off: x right, y up, z towards the viewer at yaw 0."),
        Float("point_size", 2.0, min=1.0, max=12.0, group="View", help="Point diameter, pixels."),
        Color("point_color", (1.0, 0.78, 0.35), label="Point colour", group="View",
              help="sRGB."),
        Color("frame_color", (0.35, 0.38, 0.45), label="Frame colour", group="View",
              help="The unit square / cube outline (sRGB)."),
    ]
    programs = {
        # the points and (u_is_frame 1) the outline: one program and one draw state, so an
        # edit of points.frag compiles once (llvmpipe compiles a fragment variant per program
        # and blend state: two programs took 360 ms to reload, 99 ms the driver's floor)
        "points": Program("points.vert", "points.frag"),
        "capture": Program("capture.vert", varyings=("v_seq",)),
    }

    def cloud_mvp(self, frame: Frame) -> np.ndarray:
        """Cube [-1,1]^3 through the alignment, the camera's view and an orthographic projection
        that fits the cube's corners into 92% of the narrower side (the 2D square's margin) in
        the current view; the camera's distance zooms relative to the default one."""
        aspect = frame.size[0] / frame.size[1]
        model = plane_alignment() if frame.values["align_planes"] else np.eye(4)
        mv = frame.view @ model
        corners = np.array([[x, y, z, 1.0] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        p = (mv @ corners.T).T[:, :2] - (mv @ np.array([0.0, 0.0, 0.0, 1.0]))[:2]
        # NDC |x| = px / (h aspect), |y| = py / h must stay within the 2D view's 0.92 fit
        fit = float(np.abs(p).max()) / (0.92 * min(aspect, 1.0))
        zoom = frame.scene.camera.distance / self.default_camera[2]
        cam = Camera(distance=fit * zoom / math.tan(math.radians(frame.scene.camera.fov) / 2),
                     fov=frame.scene.camera.fov)
        return orthographic(cam, aspect) @ mv

    def render(self, frame: Frame) -> None:
        """The frame outline, then the points, blended."""
        frame.clear()
        mvp = gl_bytes(self.cloud_mvp(frame))
        edges = 4 if frame.values["view"] == "2d" else 12
        # blended too: its alpha is 1, so blending writes exactly its colour
        frame.draw_points("points", edges * 400, uniforms={"u_cloud_mvp": mvp, "u_is_frame": 1},
                          blend=True, depth_test=False)
        frame.draw_points("points", int(frame.values["points"]),
                          uniforms={"u_cloud_mvp": mvp, "u_is_frame": 0}, blend=True,
                          depth_test=False)
