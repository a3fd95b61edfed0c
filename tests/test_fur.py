"""The shells-and-fins fur effect against exact answers: the fins' edge set (transform feedback)
against the CPU silhouette, one shell as the base plus one layer, each shell's coverage against
the strand texture evaluated on the CPU, one draw call for all shells, no state leaking into
the next effect, and wind that moves only the hair."""

from __future__ import annotations

import importlib.util
import json

import numpy as np
import pytest
from shaderplay import topology as topo
from shaderplay.meshes import get_mesh

from tests.conftest import ROOT, shared_model
from tests.test_geometry_effects import (
    EYES,
    check_once,
    eye_object,
    frame_for,
    margin,
    perturbed_sphere,
)

SIZE = (128, 128)
#: fur without anything that bends it: a strand is a straight line along the normal
STRAIGHT = {"gravity": 0.0, "comb": 0.0, "wind": 0.0, "length_variation": 0.0}


def _load_textures():
    spec = importlib.util.spec_from_file_location(
        "fur_textures_under_test", ROOT / "effects" / "fur" / "fur_textures.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


ft = _load_textures()


@pytest.fixture
def single_sample(session):
    """The output without MSAA: per-pixel identities (compositing) hold per sample only."""
    old = session.renderer.msaa
    session.renderer.msaa = 0
    yield session
    session.renderer.msaa = old


def fur_frame(session, mesh, values=None, eye=EYES[0], time=0.0, size=SIZE):
    fr = frame_for(session, "fur", mesh, values, eye, time)
    if size != fr.size:
        fr = type(fr)(fr.renderer, fr.runtime, fr.values, fr.mesh, fr.scene, size, time,
                      fr.renderer.output_target(size))
    return fr


def draw(fr, program: str, **kw) -> None:
    """One of the fur's programs with the textures and uniforms its render() passes."""
    eff = fr.effect
    uniforms = {**eff.uniforms(fr), **kw.pop("uniforms", {})}
    fr.draw_mesh(program, uniforms=uniforms, textures=eff.textures(fr), **kw)


# --------------------------------------------------------------------------- fins


def fin_edges(fr) -> set[tuple[int, int]]:
    """The captured fins as welded, sorted vertex pairs (asserting each edge has one fin)."""
    data, n = fr.capture_mesh("fin_capture", "adjacency", record_bytes=16,
                              uniforms=fr.effect.uniforms(fr))
    rec = np.frombuffer(data, np.int32).reshape(-1, 4)[:n]
    assert (rec[:, 2] == 1).all(), "a fin on an edge that is not a silhouette edge"
    weld = topo.weld_map(fr.mesh.mesh.positions)
    return check_once(np.sort(weld[rec[:, :2]], axis=1))


@pytest.mark.parametrize("which", ["perturbed-sphere", "torus", "spot"])
def test_fins_exactly_on_silhouette_edges(session, which: str) -> None:
    mesh = {"perturbed-sphere": perturbed_sphere, "torus": lambda: get_mesh("torus"),
            "spot": lambda: session.mesh(str(shared_model("spot.obj")))}[which]()
    for eye in EYES:  # a camera where no face is within 1e-5 of a facing tie (see there)
        fr = fur_frame(session, mesh, eye=eye)
        if margin(mesh, eye_object(fr)) > 1e-5:
            break
    else:
        pytest.fail(f"no generic camera for {which}")
    gpu = fin_edges(fr)
    cpu = topo.silhouette_edges(mesh.positions, mesh.faces, eye_object(fr), 0.0)
    assert len(cpu) > 20, "the camera sees no silhouette"
    assert gpu ^ cpu == set(), f"{len(gpu - cpu)} extra fins, {len(cpu - gpu)} missing"


# --------------------------------------------------------------------------- shells


def test_one_shell_is_the_base_plus_one_layer(single_sample) -> None:
    """shells=1: the image is the base image with one layer alpha-blended over it, the layer
    drawn alone (depth-tested against the base) — nothing else."""
    session = single_sample
    mesh = get_mesh("sphere")
    # straight strands: a bent shell can fold over itself near the silhouette, where blending
    # then composites it twice (a fold is two layers)
    vals = {**STRAIGHT, "shells": 1, "show": "shells", "length": 0.15, "shadow": 0.0,
            "strands": 12.0,
            "root_color": (0.5, 0.9, 0.3), "tip_color": (0.9, 0.3, 0.8)}
    fr = fur_frame(session, mesh, vals)
    fr.effect.render(fr)
    image = fr.read()[..., :3]

    fr = fur_frame(session, mesh, vals)
    fr.clear()
    draw(fr, "base")
    base = fr.read()[..., :3]

    fr = fur_frame(session, mesh, vals)
    fr.clear(color=(0.0, 0.0, 0.0, 0.0))
    draw(fr, "base", color_mask=(False, False, False, False))  # its depth only
    draw(fr, "shells", cull="back", depth_write=False)
    layer = fr.read()
    a = layer[..., 3:]
    expected = layer[..., :3] * a + base * (1.0 - a)
    on_mesh = np.abs(base - base[0, 0]).max(axis=-1) > 0
    covered = a[..., 0] > 0
    assert covered.mean() > 0.02, "the layer covers nothing"
    assert (on_mesh & ~covered).mean() > 0.05, "the layer is opaque: the depth pass wrote colour"
    assert np.abs(image - expected).max() < 4e-3  # half-float output
    assert (np.abs(image - base).max(axis=-1) > 1e-3).mean() > 0.02


def plane_points(fr, z: float) -> np.ndarray:
    """Object-space points (H, W, 3) where each pixel centre's ray meets the plane at height z
    (row 0 at the bottom, as Frame.read returns it)."""
    w, h = fr.size
    inv = np.linalg.inv(fr.proj @ fr.view @ fr.model)
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = (np.arange(h) + 0.5) / h * 2 - 1
    xx, yy = np.meshgrid(x, y)
    pts = []
    for zn in (-1.0, 1.0):
        ndc = np.stack([xx, yy, np.full_like(xx, zn), np.ones_like(xx)], axis=-1)
        p = ndc @ inv.T
        pts.append(p[..., :3] / p[..., 3:])
    a, b = pts
    t = (z - a[..., 2]) / (b[..., 2] - a[..., 2])
    return a + t[..., None] * (b - a)


@pytest.mark.parametrize("thickness,density", [(1.0, 1.0), (0.6, 0.7)])
def test_shell_coverage_follows_the_strand_texture(single_sample, thickness, density) -> None:
    """Seen from straight above a plane, shell i covers the share of pixels that the strand
    texture, evaluated on the CPU at the pixels' roots, says it should (within 2%)."""
    session = single_sample
    shells, length, strands = 8, 0.1, 16.0  # 16 strands per unit: the texture is magnified
    vals = {**STRAIGHT, "shells": shells, "length": length, "strands": strands,
            "thickness": thickness, "density": density, "opacity": 1.0}
    tex = ft.strand_texture()
    covers = []
    for i in range(shells):
        h = (i + 0.5) / shells
        fr = fur_frame(session, get_mesh("plane"), vals, eye=(0.0, 0.0, 1.3))
        fr.clear(color=(0.0, 0.0, 0.0, 0.0))
        draw(fr, "shells", uniforms={"u_shell_first": i}, depth_write=False)
        gpu = (fr.read()[..., 3] > 0.5).mean()
        roots = plane_points(fr, h * length) * [1.0, 1.0, 0.0]
        assert np.abs(roots[..., :2]).max() < 1.0, "the view must stay inside the plane"
        cpu = ft.strand_coverage(tex, roots * (strands / (ft.STRAND_SIZE // ft.CELL)), h,
                                 thickness, density).mean()
        assert abs(gpu - cpu) < 0.02, f"shell {i}: GPU covers {gpu:.3f}, texture says {cpu:.3f}"
        covers.append(gpu)
    assert covers[0] > 0.05 and covers[0] > covers[3] > covers[-1], covers


def test_one_draw_call_for_all_shells(session) -> None:
    """Base + shells + fins: three draw calls whatever the shell count; the shells still add up."""
    mesh = get_mesh("sphere")
    counts, images = {}, {}
    for n in (2, 64):
        fr = fur_frame(session, mesh, {"shells": n})
        before = fr.draw_count
        fr.effect.render(fr)
        counts[n] = fr.draw_count - before
        images[n] = fr.read()
    assert counts == {2: 3, 64: 3}
    fr = fur_frame(session, mesh, {"shells": 64, "show": "shells"})
    before = fr.draw_count
    fr.effect.render(fr)
    assert fr.draw_count - before == 2
    assert np.abs(images[2] - images[64]).max() > 0.05


def test_next_effect_renders_as_before(session) -> None:
    """Blending, culling and depth writes set for the shells and fins do not leak: an effect
    rendered after the fur gives the very same pixels as before it."""
    before = {n: session.render_array(n, size=SIZE) for n in ("brick", "silhouette")}
    for show in ("fur", "fins"):
        session.render_array("fur", {"show": show}, size=SIZE)
        for n, img in before.items():
            assert np.array_equal(session.render_array(n, size=SIZE), img), n


@pytest.mark.parametrize("preset", ["long-fur", "ghost"])
def test_wind_moves_only_the_hair(session, preset: str) -> None:
    """Two times of an animated (windy) preset differ, and only where there is hair at either
    time (the skin and the background stay); without wind the times are identical."""
    mesh = get_mesh("sphere")
    vals = json.loads((ROOT / "effects" / "fur" / "presets" / f"{preset}.json").read_text())
    vals = vals["values"]
    assert vals["wind"] > 0
    imgs = []
    for t in (0.0, 0.8):
        fr = fur_frame(session, mesh, vals, time=t)
        fr.effect.render(fr)
        imgs.append(fr.read()[..., :3])
    fr = fur_frame(session, mesh, vals)
    fr.clear()
    draw(fr, "base")
    base = fr.read()[..., :3]
    hair = np.zeros(base.shape[:2], bool)
    for img in imgs:
        hair |= np.abs(img - base).max(axis=-1) > 0
    moved = np.abs(imgs[0] - imgs[1]).max(axis=-1) > 0
    assert moved.mean() > 0.01
    assert not (moved & ~hair).any()
    still = []
    for t in (0.0, 0.6):
        fr = fur_frame(session, mesh, {**vals, "wind": 0.0}, time=t)
        fr.effect.render(fr)
        still.append(fr.read())
    assert np.array_equal(still[0], still[1])


# --------------------------------------------------------------------------- textures


def test_strand_texture_tiles_and_keeps_its_density() -> None:
    tex = ft.strand_texture()
    assert tex.shape == (64, 64, 64, 4) and tex.dtype == np.uint8
    # periodic: a point and the same point one tile further have the same coverage
    rng = np.random.default_rng(3)
    p = rng.random((4000, 3))
    for h in (0.1, 0.4):
        a = ft.strand_coverage(tex, p, h, 0.8, 0.6)
        b = ft.strand_coverage(tex, p + [1.0, -2.0, 3.0], h, 0.8, 0.6)
        assert np.array_equal(a, b)
    # the density cut keeps about that share of the covered area (512 strands a tile)
    q = rng.random((40000, 3))
    full = ft.strand_coverage(tex, q, 0.05, 1.0, 1.0).mean()
    for d in (0.25, 0.5, 0.9):
        assert abs(ft.strand_coverage(tex, q, 0.05, 1.0, d).mean() / full - d) < 0.12
    # strands thin towards the tip: the covered share falls with height
    cov = [ft.strand_coverage(tex, p, h, 1.0, 1.0).mean() for h in (0.0, 0.3, 0.6, 0.95)]
    assert cov[0] > 0.3 and cov == sorted(cov, reverse=True) and cov[-1] == 0.0


def test_fields_cover_the_mesh_box() -> None:
    comb = ft.comb_texture()
    assert comb.dtype == np.float16 and comb.shape == (32, 32, 32, 4)
    assert np.allclose(np.linalg.norm(comb[..., :3].astype(np.float32), axis=-1), 1.0, atol=2e-3)
    assert 0.0 <= comb[..., 3].min() and comb[..., 3].max() <= 1.0
    col = ft.color_texture()
    assert col.dtype == np.uint8 and col[..., :3].std() > 10  # a pattern, not a flat colour
    fin = ft.fin_texture()
    assert fin.shape == (1, ft.FIN_STRANDS * ft.CELL, 4)


def _strand_texture_by_gathering(size: int, seed: int) -> np.ndarray:
    """The strand texture the plain way: every texel looks up its 27 neighbouring cells'
    strands one by one (the shipped version groups texels by cell and broadcasts)."""
    n = size // ft.CELL
    c = np.arange(n)
    cz, cy, cx = np.meshgrid(c, c, c, indexing="ij")
    cells = np.stack([cx, cy, cz], axis=-1)
    a, b = ft._cell_values(cells, seed)
    centre = cells + a
    axis = (np.arange(size) + 0.5) / ft.CELL
    z, y, x = np.meshgrid(axis, axis, axis, indexing="ij")
    pos = np.stack([x, y, z], axis=-1)
    home = np.floor(pos).astype(np.int64)
    best = np.zeros(pos.shape[:-1])
    owner = np.zeros(pos.shape[:-1] + (3,), np.int64)
    for off in np.ndindex(3, 3, 3):
        ci = home + (np.array(off) - 1)
        wrapped = ci % n
        cen = centre[wrapped[..., 2], wrapped[..., 1], wrapped[..., 0]] + (ci - wrapped)
        prof = 1.0 - np.linalg.norm(pos - cen, axis=-1) / ft.R_MAX
        better = prof > best
        best = np.where(better, prof, best)
        owner[better] = wrapped[better]
    bb = b[owner[..., 2], owner[..., 1], owner[..., 0]]
    return np.stack([ft._to_u8(best), ft._to_u8(ft._strand_ids(bb)),
                     ft._to_u8(ft.MIN_LENGTH + (1.0 - ft.MIN_LENGTH) * bb[..., 1]),
                     ft._to_u8(bb[..., 2])], axis=-1)


@pytest.mark.parametrize("size,seed", [(16, 0), (32, 3), (24, 7)])
def test_strand_texture_equals_the_plain_neighbour_search(size, seed):
    assert np.array_equal(ft.strand_texture(size, seed), _strand_texture_by_gathering(size, seed))
