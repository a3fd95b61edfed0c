"""Orbit camera, directional light and the model transform: the parts of a frame that aren't
the effect. Matrices are numpy float32, column-vector convention (like GLSL), uploaded
transposed-correctly by :func:`gl_bytes`.
"""

from __future__ import annotations

import math
import sys
from array import array
from dataclasses import dataclass, field
from typing import Any

from shaderplay.errors import UserError
from shaderplay.lazynp import np

#: a 4x4 matrix as plain floats, a tuple of rows (what :func:`scene_matrices` works in: no
#: numpy for a process that renders one PNG, and faster than numpy's calls on 4x4 arrays)
Rows = tuple[tuple[float, float, float, float], ...]

IDENTITY: Rows = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0),
                  (0.0, 0.0, 0.0, 1.0))


def perspective_rows(fov_deg: float, aspect: float, near: float, far: float) -> Rows:
    """:func:`perspective` as plain floats."""
    f = 1.0 / math.tan(math.radians(fov_deg) / 2)
    if aspect < 1.0:
        f *= aspect
    return ((f / aspect, 0.0, 0.0, 0.0), (0.0, f, 0.0, 0.0),
            (0.0, 0.0, (far + near) / (near - far), 2 * far * near / (near - far)),
            (0.0, 0.0, -1.0, 0.0))


def perspective(fov_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """``fov_deg`` spans the narrower side, so a tall viewport (a window with side panels)
    does not crop what a square one shows."""
    return np.array(perspective_rows(fov_deg, aspect, near, far))


def look_at_rows(eye, target, up=(0.0, 1.0, 0.0)) -> Rows:
    """:func:`look_at` as plain floats: numpy's cross and norm on 3-vectors cost ~180 us a view
    (a frame's camera, every frame while it orbits); this is ~10 us, the same numbers."""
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
    return ((sx, sy, sz, -(sx * ex + sy * ey + sz * ez)),
            (ux, uy, uz, -(ux * ex + uy * ey + uz * ez)),
            (-fx, -fy, -fz, fx * ex + fy * ey + fz * ez),
            (0.0, 0.0, 0.0, 1.0))


def look_at(eye: np.ndarray, target: np.ndarray, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """The view matrix of a camera at ``eye`` looking at ``target`` (right-handed, -z forward)."""
    return np.array(look_at_rows(eye, target, up))


def rows_of(m) -> Rows:
    """Any 4x4 matrix (numpy array, nested sequences) as plain float rows."""
    return tuple(tuple(float(x) for x in row) for row in m)


def mat_mul(a: Rows, b: Rows) -> Rows:
    cols = tuple(zip(*b, strict=True))
    return tuple(tuple(r[0] * c[0] + r[1] * c[1] + r[2] * c[2] + r[3] * c[3] for c in cols)
                 for r in a)


def mat_inverse(m: Rows) -> Rows:
    """The inverse by Gauss-Jordan elimination with partial pivoting, in float64 as numpy's
    ``linalg.inv``; a singular matrix raises UserError (a model matrix that flattens the mesh)."""
    n = len(m)
    a = [list(map(float, row)) + [1.0 if i == j else 0.0 for j in range(n)]
         for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        if a[p][c] == 0.0 or not math.isfinite(a[p][c]):
            raise UserError(f"a {n}x{n} matrix of the scene (its model matrix?) is singular: "
                            "it has no inverse.")
        a[c], a[p] = a[p], a[c]
        pivot = a[c]
        inv = 1.0 / pivot[c]
        pivot[:] = [x * inv for x in pivot]
        for r in range(n):
            if r != c and a[r][c] != 0.0:
                row, k = a[r], a[r][c]
                row[:] = [x - k * y for x, y in zip(row, pivot, strict=True)]
    return tuple(tuple(row[n:]) for row in a)


def column_major_f32(m) -> bytes:
    """Plain rows (any size) as a GLSL matrix takes them: column-major float32 (inf past
    float32's range, as numpy's astype)."""
    return array("f", [x for col in zip(*m, strict=True) for x in col]).tobytes()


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
        if mesh is None or not getattr(effect, "draws_mesh", True):
            return cam
        if type(cam) is not Camera or not getattr(mesh, "packed", False):
            # a camera subclass, or positions something has read (and may have changed): the
            # fit over every point, as always
            cam.distance = max(dist, cam.fit_distance(mesh.positions))
            return cam
        # a mesh as the cache gave it: its bounding sphere (around the origin, so within
        # radius + |target| of the target) in view from ``dist``, or else its bounding box's
        # corners (the farthest points fit_distance can find): every point is, and
        # fit_distance would give ``dist``; no need to read the positions
        t = math.tan(math.radians(cam.fov) / 2) / 1.05
        reach = mesh.radius() + math.hypot(*map(float, cam.target))
        if reach <= dist * t / math.sqrt(1 + t * t) * (1 - 1e-9) or \
                cam.fit_distance_rows(_corners(*mesh.bounds())) <= dist * (1 - 1e-9):
            return cam
        if "numpy" in sys.modules or mesh.vertex_count > _PLAIN_FIT_VERTICES:
            fit = cam.fit_distance(mesh.positions)
        else:  # a few ms in plain Python (for spot) instead of numpy's import
            fit = cam.fit_distance_rows(mesh.position_triples())
        cam.distance = max(dist, fit)
        return cam

    def fit_distance(self, positions: np.ndarray, margin: float = 1.05) -> float:
        """The distance from ``target`` at which every point is in view (square viewport)."""
        v = self.view()[:3, :3]  # rotation part: camera axes, z towards the eye
        p = (np.asarray(positions, dtype=np.float64) - np.asarray(self.target)) @ v.T
        t = math.tan(math.radians(self.fov) / 2) / margin
        # a point (x, y, z) is inside when |x|, |y| <= t * (d - z)
        return float((p[:, 2] + np.abs(p[:, :2]).max(axis=1) / t).max())

    def fit_distance_rows(self, points, margin: float = 1.05) -> float:
        """:meth:`fit_distance` of a few points in plain floats."""
        (a, b, c, _), (d, e, f, _), (g, h, i, _), _ = self.view_rows()
        t = math.tan(math.radians(self.fov) / 2) / margin
        tx, ty, tz = map(float, self.target)
        best = -math.inf
        for x, y, z in points:  # unrolled: ~2 us a point
            x, y, z = x - tx, y - ty, z - tz
            px, py = abs(a * x + b * y + c * z), abs(d * x + e * y + f * z)
            dist = g * x + h * y + i * z + (px if px > py else py) / t
            if dist > best:
                best = dist
        return best

    def eye_tuple(self) -> tuple[float, float, float]:
        """:meth:`eye` as plain floats."""
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        d = (math.sin(y) * math.cos(p), math.sin(p), math.cos(y) * math.cos(p))
        t = self.target
        return (float(t[0]) + self.distance * d[0], float(t[1]) + self.distance * d[1],
                float(t[2]) + self.distance * d[2])

    def eye(self) -> np.ndarray:
        return np.array(self.eye_tuple())

    def view_rows(self) -> Rows:
        """:meth:`view` as plain floats (from :meth:`eye` when a subclass has its own)."""
        eye = self.eye_tuple() if type(self).eye is Camera.eye else \
            tuple(float(x) for x in self.eye())
        return look_at_rows(eye, self.target)

    def view(self) -> np.ndarray:
        return np.array(self.view_rows())

    def far_plane(self) -> float:
        """``far``, or further when the camera is so far back that the mesh (normalised to
        [-1, 1]^3 around a target within reach) would lie past it: ``--camera 30,20,101`` with a
        fixed far plane of 100 drew nothing."""
        return max(self.far, self.distance + 2.0 + math.hypot(*map(float, self.target)))

    def projection_rows(self, aspect: float) -> Rows:
        """:meth:`projection` as plain floats."""
        return perspective_rows(self.fov, aspect, self.near, self.far_plane())

    def projection(self, aspect: float) -> np.ndarray:
        return np.array(self.projection_rows(aspect))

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


#: up to how many vertices Camera.of fits a mesh in view in plain Python when numpy is not
#: imported yet (~2 us a vertex on the project's machines: 40,000 take about 2/3 of what
#: numpy's import does; spot's 3,225 about 7 ms)
_PLAIN_FIT_VERTICES = 40_000


def _corners(lo, hi) -> list[tuple[float, float, float]]:
    return [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


@dataclass
class Light:
    """A directional light: ``direction`` points from the surface towards the light."""

    direction: tuple[float, float, float] = (0.4, 0.6, 0.7)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.15

    def dir_tuple(self) -> tuple[float, float, float]:
        """:meth:`dir_normalised` as plain floats."""
        x, y, z = map(float, self.direction)
        n = math.sqrt(x * x + y * y + z * z)
        return (x / n, y / n, z / n) if n > 0 else (0.0, 0.0, 1.0)

    def dir_normalised(self) -> np.ndarray:
        return np.array(self.dir_tuple())


class _ModelMatrix:
    """:attr:`Scene.model`: the identity as a numpy array of its own, made the first time it is
    read (a render that never reads it sends the identity without importing numpy)."""

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        if obj is None:
            return None  # the dataclass field's default: the identity
        m = obj.__dict__["_model"]
        if m is None:
            m = obj.__dict__["_model"] = np.eye(4)
        return m

    def __set__(self, obj: Any, value: Any) -> None:
        obj.__dict__["_model"] = value


def model_rows(scene: Scene) -> Rows:
    """The scene's model matrix as plain rows (the identity without numpy when unread)."""
    m = scene.__dict__.get("_model", ...)
    if m is None:
        return IDENTITY
    return rows_of(scene.model)


@dataclass
class Scene:
    """What surrounds the effect: camera, light, model transform, background."""

    camera: Camera = field(default_factory=Camera)
    light: Light = field(default_factory=Light)
    #: a 4x4 numpy array (float64 identity by default)
    model: np.ndarray = _ModelMatrix()
    background: tuple[float, float, float] = (0.08, 0.08, 0.1)  # sRGB
    #: light in view space follows the camera ("headlight"), used for flat lighting tests
    headlight: bool = False
