"""What an artist sees of the silhouette effect (issue 15): the outline is one unbroken line
where the mesh's outline is, and the crease defaults draw a CAD mesh's creases but not a dense
scan's noise. Pixels of msaa=0 renders with the lines in pure red over a white fill."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import ndimage
from shaderplay.scene import Camera, Scene

from tests.conftest import shared_model

N = 400
#: lines only: a white fill base pass, red silhouettes, no boundaries or creases
RED = {"base": "fill", "surface_color": (1.0, 1.0, 1.0), "line_color": (1.0, 0.0, 0.0),
       "boundaries": False, "creases": False, "thickness": 2.5}
CREASES = {"base": "fill", "surface_color": (1.0, 1.0, 1.0), "line_color": (1.0, 1.0, 1.0),
           "crease_color": (0.0, 0.0, 1.0), "boundaries": False, "creases": True}


def render(session, values: dict, mesh: str, camera: Camera | None = None) -> np.ndarray:
    scene = Scene(camera=camera) if camera else None
    return session.render_array("silhouette", values, mesh=mesh, size=(N, N), msaa=0,
                                scene=scene).astype(int)


def red(img: np.ndarray) -> np.ndarray:
    return (img[..., 0] - img[..., 1] > 100) & (img[..., 0] - img[..., 2] > 100)


def blue(img: np.ndarray) -> np.ndarray:
    return (img[..., 2] - img[..., 0] > 100) & (img[..., 2] - img[..., 1] > 100)


def coverage(session, mesh: str, camera: Camera | None = None) -> np.ndarray:
    """The mesh's pixels (the white fill, no lines)."""
    img = render(session, {**RED, "thickness": 0.0}, mesh, camera)
    return img.sum(axis=-1) > 600


def outline(mask: np.ndarray) -> np.ndarray:
    """The outermost ring of pixels of the mesh's outline (its holes filled)."""
    outer = ndimage.binary_fill_holes(mask)
    return outer & ~ndimage.binary_erosion(outer, border_value=0)


@pytest.mark.parametrize("contour", ["faces", "smooth"])
def test_sphere_outline_is_one_closed_circle_at_the_projected_radius(session, contour) -> None:
    cam = Camera(yaw=30.0, pitch=20.0, distance=3.2)
    line = red(render(session, {**RED, "contour": contour}, "sphere", cam))
    labels, count = ndimage.label(line, structure=np.ones((3, 3)))
    assert count == 1
    # closed: the line's complement splits into inside and outside
    assert ndimage.label(~line)[1] == 2
    # the unit sphere's outline seen from distance d: a circle of angular radius asin(1/d)
    r = math.tan(math.asin(1.0 / cam.distance)) / math.tan(math.radians(cam.fov) / 2) * N / 2
    y, x = np.nonzero(line)
    dist = np.hypot(x + 0.5 - N / 2, y + 0.5 - N / 2)
    assert abs(np.median(dist) - r) < 0.75, (np.median(dist), r)
    assert dist.min() > r - 3.0 and dist.max() < r + 3.0
    # and every angle has line on it: no gap anywhere along the circle
    angles = np.degrees(np.arctan2(y + 0.5 - N / 2, x + 0.5 - N / 2))
    assert len(np.unique(np.floor(angles))) == 360


@pytest.mark.parametrize("cam", [None, Camera(yaw=-120.0, pitch=10.0, distance=3.6)],
                         ids=["default", "behind"])
@pytest.mark.parametrize("contour", ["faces", "smooth"])
def test_bunny_outline_has_no_gaps(session, cam, contour) -> None:
    """Walking the outline of the bunny's pixels, the line covers (nearly) every pixel."""
    mesh = str(shared_model("stanford-bunny.obj"))
    ring = outline(coverage(session, mesh, cam))
    line = red(render(session, {**RED, "contour": contour}, mesh, cam))
    assert ring.sum() > 1000
    assert line[ring].mean() >= 0.99, line[ring].mean()


def test_mesh_outlines_have_no_gaps(session) -> None:
    for name in ("spot.obj", "fandisk.obj", "cow.obj", "teapot.obj"):
        mesh = str(shared_model(name))
        ring = outline(coverage(session, mesh))
        line = red(render(session, RED, mesh))
        assert line[ring].mean() >= 0.99, (name, line[ring].mean())


def interior_crease_fraction(session, values: dict, mesh: str) -> float:
    inside = ndimage.binary_erosion(coverage(session, mesh), iterations=3)
    return float(blue(render(session, {**CREASES, **values}, mesh))[inside].mean())


@pytest.mark.parametrize("angle", [6.0, 40.0])
def test_dense_scan_shows_no_noise_creases_by_default(session, angle) -> None:
    """The bunny's faces all bend a little (median 4 degrees): at hidden-line's 6 degrees the
    raw test marks a third of its edges. The default noise floor keeps only real creases."""
    bunny = str(shared_model("stanford-bunny.obj"))
    assert interior_crease_fraction(session, {"crease_angle": angle}, bunny) < 0.005
    raw = interior_crease_fraction(session, {"crease_angle": angle, "crease_noise": 0.0}, bunny)
    assert raw > (0.2 if angle == 6.0 else 0.01)


def test_cad_mesh_keeps_its_creases(session) -> None:
    fandisk = str(shared_model("fandisk.obj"))
    with_floor = interior_crease_fraction(session, {"crease_angle": 6.0}, fandisk)
    raw = interior_crease_fraction(session, {"crease_angle": 6.0, "crease_noise": 0.0}, fandisk)
    assert with_floor > 0.005
    assert with_floor == pytest.approx(raw, abs=1e-4)


def test_crease_floor_is_relative_to_the_mesh() -> None:
    import importlib.util

    from shaderplay.meshes import get_mesh

    from tests.conftest import ROOT
    from tests.test_geometry_effects import make_mesh

    spec = importlib.util.spec_from_file_location("silhouette_fx",
                                                  ROOT / "effects" / "silhouette" / "effect.py")
    fx = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fx)
    cube = get_mesh("cube")
    assert fx.median_dihedral(cube.positions, cube.faces) == pytest.approx(0.0, abs=1e-3)
    torus = get_mesh("torus")
    assert 2.0 < fx.median_dihedral(torus.positions, torus.faces) < 3.5
    assert fx.crease_floor(torus, 0.0) == 0.0
    assert fx.crease_floor(torus, 10.0) == pytest.approx(
        10.0 * fx.median_dihedral(torus.positions, torus.faces))
    one = make_mesh("one", np.eye(3), np.array([[0, 1, 2]]))
    assert fx.median_dihedral(one.positions, one.faces) == 0.0
