"""Orbit camera, directional light and the model transform: the parts of a frame that aren't
the effect. Matrices are numpy float32, column-vector convention (like GLSL), uploaded
transposed-correctly by :func:`gl_bytes`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from shaderplay.errors import UserError


def perspective(fov_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """``fov_deg`` spans the narrower side, so a tall viewport (a window with side panels)
    does not crop what a square one shows."""
    f = 1.0 / math.tan(math.radians(fov_deg) / 2)
    if aspect < 1.0:
        f *= aspect
    m = np.zeros((4, 4), dtype=np.float64)
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def look_at(eye: np.ndarray, target: np.ndarray, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """The view matrix of a camera at ``eye`` looking at ``target`` (right-handed, -z forward).

    Plain float arithmetic, then one array: numpy's cross and norm on 3-vectors cost ~180 us a
    view (a frame's camera, every frame while it orbits); this is ~10 us, the same numbers."""
    ex, ey, ez = float(eye[0]), float(eye[1]), float(eye[2])
    fx, fy, fz = float(target[0]) - ex, float(target[1]) - ey, float(target[2]) - ez
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    fx, fy, fz = fx / n, fy / n, fz / n
    ux, uy, uz = float(up[0]), float(up[1]), float(up[2])
    sx, sy, sz = fy * uz - fz * uy, fz * ux - fx * uz, fx * uy - fy * ux
    if math.sqrt(sx * sx + sy * sy + sz * sz) < 1e-9:  # looking straight up or down: (0, 0, -1)
        sx, sy, sz = -fy, fx, 0.0
    n = math.sqrt(sx * sx + sy * sy + sz * sz)
    sx, sy, sz = sx / n, sy / n, sz / n
    ux, uy, uz = sy * fz - sz * fy, sz * fx - sx * fz, sx * fy - sy * fx
    return np.array([
        [sx, sy, sz, -(sx * ex + sy * ey + sz * ez)],
        [ux, uy, uz, -(ux * ex + uy * ey + uz * ez)],
        [-fx, -fy, -fz, fx * ex + fy * ey + fz * ez],
        [0.0, 0.0, 0.0, 1.0]])


def gl_bytes(m: np.ndarray) -> bytes:
    """A matrix as GLSL expects it (column-major)."""
    return np.ascontiguousarray(np.asarray(m, dtype=np.float32).T).tobytes()


@dataclass
class Camera:
    """Orbit camera: yaw/pitch in degrees around ``target`` at ``distance``."""

    yaw: float = 30.0
    pitch: float = 20.0
    distance: float = 3.2
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    fov: float = 40.0
    near: float = 0.05
    far: float = 100.0

    @classmethod
    def parse(cls, text: str) -> Camera:
        """``YAW,PITCH,DIST`` (degrees, degrees, units) as given to ``--camera``."""
        try:
            parts = [float(x) for x in text.split(",")]
        except ValueError:
            parts = []
        if len(parts) != 3 or not all(math.isfinite(x) for x in parts):
            raise UserError(f"--camera {text!r} is not YAW,PITCH,DIST (three numbers, "
                            "e.g. 30,20,3.2).")
        yaw, pitch, dist = parts
        if not -90 <= pitch <= 90:
            raise UserError(f"--camera pitch {pitch:g} is out of range [-90, 90] degrees.")
        if not 0 < dist <= 1000:
            raise UserError(f"--camera distance {dist:g} must be in (0, 1000].")
        return cls(yaw=yaw, pitch=pitch, distance=dist)

    @classmethod
    def of(cls, effect: object, mesh: object | None = None) -> Camera:
        """The effect's default camera (``Effect.default_camera``), backed off if ``mesh``
        would not fit in view from there (a loaded model's corners reach past radius 1)."""
        yaw, pitch, dist = getattr(effect, "default_camera", (30.0, 20.0, 3.2))
        cam = cls(yaw=yaw, pitch=pitch, distance=dist)
        if mesh is not None and getattr(effect, "draws_mesh", True):
            cam.distance = max(dist, cam.fit_distance(mesh.positions))
        return cam

    def fit_distance(self, positions: np.ndarray, margin: float = 1.05) -> float:
        """The distance from ``target`` at which every point is in view (square viewport)."""
        v = self.view()[:3, :3]  # rotation part: camera axes, z towards the eye
        p = (np.asarray(positions, dtype=np.float64) - np.asarray(self.target)) @ v.T
        t = math.tan(math.radians(self.fov) / 2) / margin
        # a point (x, y, z) is inside when |x|, |y| <= t * (d - z)
        return float((p[:, 2] + np.abs(p[:, :2]).max(axis=1) / t).max())

    def eye(self) -> np.ndarray:
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        d = np.array([math.sin(y) * math.cos(p), math.sin(p), math.cos(y) * math.cos(p)])
        return np.asarray(self.target, dtype=np.float64) + self.distance * d

    def view(self) -> np.ndarray:
        return look_at(self.eye(), np.asarray(self.target, dtype=np.float64))

    def far_plane(self) -> float:
        """``far``, or further when the camera is so far back that the mesh (normalised to
        [-1, 1]^3 around a target within reach) would lie past it: ``--camera 30,20,101`` with a
        fixed far plane of 100 drew nothing."""
        return max(self.far, self.distance + 2.0 + float(np.linalg.norm(self.target)))

    def projection(self, aspect: float) -> np.ndarray:
        return perspective(self.fov, aspect, self.near, self.far_plane())

    # interactive controls (used by the window)
    def orbit(self, dyaw: float, dpitch: float) -> None:
        self.yaw = (self.yaw + dyaw) % 360.0
        self.pitch = max(-89.0, min(89.0, self.pitch + dpitch))

    def zoom(self, factor: float) -> None:
        self.distance = max(0.2, min(100.0, self.distance * factor))

    def pan(self, dx: float, dy: float) -> None:
        v = self.view()
        right, up = v[0, :3], v[1, :3]
        s = self.distance * math.tan(math.radians(self.fov) / 2)
        self.target = tuple(np.asarray(self.target) + s * (-dx * right + dy * up))

    def frame(self, radius: float) -> None:
        """Fit a sphere of ``radius`` around the origin in view."""
        self.target = (0.0, 0.0, 0.0)
        self.distance = radius / math.sin(math.radians(self.fov) / 2) * 1.05


@dataclass
class Light:
    """A directional light: ``direction`` points from the surface towards the light."""

    direction: tuple[float, float, float] = (0.4, 0.6, 0.7)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.15

    def dir_normalised(self) -> np.ndarray:
        d = np.asarray(self.direction, dtype=np.float64)
        n = np.linalg.norm(d)
        return d / n if n > 0 else np.array([0.0, 0.0, 1.0])


@dataclass
class Scene:
    """What surrounds the effect: camera, light, model transform, background."""

    camera: Camera = field(default_factory=Camera)
    light: Light = field(default_factory=Light)
    model: np.ndarray = field(default_factory=lambda: np.eye(4))
    background: tuple[float, float, float] = (0.08, 0.08, 0.1)  # sRGB
    #: light in view space follows the camera ("headlight"), used for flat lighting tests
    headlight: bool = False
