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


# --------------------------------------------------------------- image-space outline (issue 15)

def preset(name: str) -> dict:
    import json

    from tests.conftest import ROOT
    path = ROOT / "effects" / "silhouette" / "presets" / f"{name}.json"
    return json.loads(path.read_text())["values"]


def two_spheres(tmp_path) -> tuple[str, np.ndarray, float, np.ndarray, float]:
    """An OBJ of a small sphere in front of a big one, partly overlapping it on screen seen from
    +z: (path, front centre, front radius, back centre, back radius) after the loader's fit."""
    from shaderplay.meshes import get_mesh, normalise_positions
    unit = get_mesh("sphere")
    spheres = [(np.array([0.0, 0.0, 1.0]), 0.5), (np.array([0.9, 0.0, -0.5]), 1.0)]
    pos = np.concatenate([unit.positions * r + c for c, r in spheres])
    faces = np.concatenate([unit.faces, unit.faces + len(unit.positions)])
    lo, hi = pos.min(0), pos.max(0)
    mid, scale = (lo + hi) / 2, 2.0 / float((hi - lo).max())
    assert np.allclose(normalise_positions(pos), (pos - mid) * scale, atol=1e-5)
    path = tmp_path / "two-spheres.obj"
    with open(path, "w") as f:
        f.writelines(f"v {x:.7f} {y:.7f} {z:.7f}\n" for x, y, z in pos)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
    (c0, r0), (c1, r1) = spheres
    return str(path), (c0 - mid) * scale, r0 * scale, (c1 - mid) * scale, r1 * scale


def test_image_outline_of_an_interior_contour_is_one_curve_at_the_analytic_circle(
        session, tmp_path) -> None:
    """The front sphere's outline where it passes over the back sphere (an interior contour: a
    depth step from one surface to another, not to the background) is one unbroken curve on the
    projected circle, within a pixel."""
    path, c0, r0, _, _ = two_spheres(tmp_path)
    cam = Camera(yaw=0.0, pitch=0.0, distance=3.0, target=tuple(c0))
    line = red(render(session, {**RED, "outline": "image"}, path, cam))
    behind = coverage(session, path, cam)
    r = math.tan(math.asin(r0 / cam.distance)) / math.tan(math.radians(cam.fov) / 2) * N / 2
    yy, xx = np.mgrid[0:N, 0:N] + 0.5
    dist = np.hypot(xx - N / 2, yy - N / 2)
    ang = np.degrees(np.arctan2(yy - N / 2, xx - N / 2))
    # the angles where the back sphere is just outside the front one's outline
    probe = [(int(N / 2 + (r + 6) * math.sin(math.radians(a))),
              int(N / 2 + (r + 6) * math.cos(math.radians(a)))) for a in range(-180, 180)]
    over = np.array([behind[y, x] for y, x in probe])
    assert 60 < over.sum() < 300, over.sum()  # an arc of the circle, not all or nothing
    # its middle (5 degrees clear of the ends, where the back sphere's own outline joins)
    arc = ndimage.binary_erosion(np.r_[over, over, over], iterations=5)[360:720]
    arc_px = arc[(np.floor(ang).astype(int) + 180) % 360] & (np.abs(dist - r) < 6)
    on_arc = line & arc_px
    assert ndimage.label(on_arc, structure=np.ones((3, 3)))[1] == 1
    assert len(np.unique(np.floor(ang[on_arc]))) == arc.sum()  # every degree: no gap
    assert abs(np.median(dist[on_arc]) - r) < 1.0, (np.median(dist[on_arc]), r)
    for a in np.nonzero(arc)[0][::10]:  # the line's centre along the arc, degree by degree
        sel = on_arc & (np.floor(ang).astype(int) + 180 == a)
        assert abs(dist[sel].mean() - r) < 1.0, (a - 180, dist[sel].mean(), r)
    # the mesh path draws the same contour (the scene is smooth): the two agree
    mesh_line = red(render(session, {**RED, "outline": "mesh"}, path, cam))
    assert abs(np.median(dist[mesh_line & arc_px]) - np.median(dist[on_arc])) < 1.0


def linear_depth(session, cam: Camera, size: int) -> np.ndarray:
    """The output's depth (the base pass's: lines write none), linearised, row 0 at the top."""
    d = np.frombuffer(session.renderer.output_target((size, size)).depth.read(), np.float32)
    z = d.reshape(size, size)[::-1].astype(np.float64) * 2.0 - 1.0
    return 2.0 * cam.near * cam.far / (cam.far + cam.near - z * (cam.far - cam.near))


def depth_steps(z: np.ndarray, rel: float) -> np.ndarray:
    """Pixels on the near side of a step in linear depth of more than ``rel`` times the depth
    to a 4-neighbour."""
    near = np.zeros(z.shape, bool)
    for axis in (0, 1):
        a = np.take(z, range(z.shape[axis] - 1), axis)
        b = np.take(z, range(1, z.shape[axis]), axis)
        step = np.abs(b - a) > rel * np.minimum(a, b)
        pad = [(0, 0), (0, 0)]
        pad[axis] = (0, 1)
        near |= np.pad(step & (a < b), pad)
        pad[axis] = (1, 0)
        near |= np.pad(step & (b < a), pad)
    return near


def test_bunny_toon_interior_contours_are_continuous(session) -> None:
    """The toon preset (outline=image) on the bunny at 800x800: every interior depth step of
    2% (the hind leg over the body, the ear over the head) is under the line, and the interior
    lines come in fewer, longer pieces than the mesh edges' dashes (outline=mesh)."""
    size = 800
    bunny = str(shared_model("stanford-bunny.obj"))
    cam = Camera.of(session.runtime("silhouette").effect, session.mesh(bunny))
    values = {**preset("toon"), **RED, "thickness": preset("toon")["thickness"]}

    def lines(outline: str) -> tuple[np.ndarray, np.ndarray]:
        img = session.render_array("silhouette", {**values, "outline": outline}, mesh=bunny,
                                   size=(size, size), msaa=0, scene=Scene(camera=cam))
        return red(img.astype(int)), linear_depth(session, cam, size)

    pieces = {}
    for outline in ("mesh", "image"):
        line, z = lines(outline)
        background = z > 0.5 * cam.far
        interior = ~ndimage.binary_dilation(background, iterations=5)
        steps = depth_steps(z, 0.02) & interior
        assert steps.sum() > 300  # the leg, the ears, the chin
        if outline == "image":
            assert line[steps].mean() >= 0.99, line[steps].mean()
        labels, count = ndimage.label(line & interior, structure=np.ones((3, 3)))
        sizes = np.bincount(labels.ravel())[1:]
        pieces[outline] = int((sizes >= 5).sum())
    assert pieces["image"] < pieces["mesh"], pieces


def luminance(img: np.ndarray) -> np.ndarray:
    return (0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2]) / 255.0


@pytest.mark.parametrize("paper", [False, True])
def test_hidden_line_outline_contrasts_with_the_paper(session, paper) -> None:
    """hidden-line draws dark lines on near-white paper; on the scene's dark background (paper
    off, as before issue 15) its near-black outline could not be seen."""
    bunny = str(shared_model("stanford-bunny.obj"))
    inside = ndimage.binary_fill_holes(coverage(session, bunny))
    # the line is centred on the outline: its outer half lies on the first pixels outside
    outer = ndimage.binary_dilation(inside) & ~inside
    img = render(session, {**preset("hidden-line"), "paper": paper}, bunny)
    lum = luminance(img)
    ground = np.median(lum[:20, :20])
    contrast = np.abs(lum[outer] - ground)
    if paper:
        assert ground > 0.9
        assert np.median(contrast) > 0.5, np.median(contrast)
    else:
        assert np.median(contrast) < 0.1, np.median(contrast)
