"""Multisampling of the output target: edges carry exact sub-pixel coverage with MSAA, none
without, the coverage adds up to the polygon's analytic area, and the option is checked."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy.spatial import ConvexHull
from shaderplay.headless import Session
from shaderplay.meshes import get_mesh
from shaderplay.registry import discover
from shaderplay.scene import Camera, Scene

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "effects"
ROOT = Path(__file__).resolve().parents[1]
SIZE = (96, 96)
CAMERA = dict(yaw=30.0, pitch=20.0, distance=6.0)  # the whole cube in view


@pytest.fixture(scope="module")
def fx(session):
    return Session(discover([FIXTURES], entry_points=False))


def coverage(fx, msaa: int) -> np.ndarray:
    """Linear coverage of the white cube on black: 0 outside, 1 inside."""
    scene = Scene(camera=Camera(**CAMERA))
    img = fx.render_array("flatfill", {}, mesh="cube", scene=scene, size=SIZE, linear=True,
                          msaa=msaa)
    return img[..., 0]


def cube_area_pixels() -> float:
    """The exact area of the cube's silhouette in pixels: the hull of its projected corners."""
    cam = Camera(**CAMERA)
    p = get_mesh("cube").positions.astype(np.float64)
    clip = (cam.projection(SIZE[0] / SIZE[1]) @ cam.view() @ np.c_[p, np.ones(len(p))].T).T
    ndc = clip[:, :2] / clip[:, 3:4]
    px = (ndc * 0.5 + 0.5) * np.array(SIZE)
    return float(ConvexHull(px).volume)  # a 2-D hull's "volume" is its area


def test_without_msaa_pixels_are_in_or_out(fx):
    c = coverage(fx, 0)
    assert set(np.unique(np.round(c, 3))) == {0.0, 1.0}


def test_msaa_edges_have_quarter_coverage_steps(fx):
    c = coverage(fx, 4)
    levels = set(np.unique(np.round(c * 4, 2)))
    assert levels <= {0.0, 1.0, 2.0, 3.0, 4.0}, levels        # 4 samples: k/4 exactly
    assert {1.0, 2.0, 3.0} <= levels                           # partial pixels along the edges
    edge = (c > 0) & (c < 1)
    assert 0.05 * SIZE[0] < edge.sum() < 4 * SIZE[0] * 2       # a band along the outline only


def test_msaa_coverage_adds_up_to_the_exact_area(fx):
    exact = cube_area_pixels()
    aa, aliased = coverage(fx, 4).sum(), coverage(fx, 1).sum()
    assert abs(aa - exact) / exact < 0.002, (aa, exact)
    assert abs(aliased - exact) / exact < 0.02, (aliased, exact)


def test_msaa_beyond_the_renderer_uses_its_most(fx):
    most = fx.renderer.ctx.max_samples
    c = coverage(fx, 16)
    assert fx.renderer.samples() == min(16, most)
    assert np.array_equal(c, coverage(fx, most))


def test_silhouette_copies_a_multisampled_output(session):
    """frame.copy() of a multisampled output (colour + depth) into a plain target works:
    the lines pass still sees the surface's depth (lines hidden behind the torus stay hidden)."""
    off = session.render_array("silhouette", {}, size=(128, 128), msaa=0).astype(int)
    on = session.render_array("silhouette", {}, size=(128, 128), msaa=4).astype(int)
    dark_off, dark_on = (off.sum(2) < 60).sum(), (on.sum(2) < 60).sum()
    assert abs(dark_on - dark_off) < 0.15 * dark_off


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "shaderplay.cli", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)


def test_render_msaa_option(tmp_path):
    out = tmp_path / "a.png"
    r = run_cli("render", "brick", "--msaa", "0", "--size", "32x32", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert Image.open(out).text["shaderplay:msaa"] == "0"
    r = run_cli("render", "brick", "--msaa", "3", "--out", str(tmp_path / "b.png"))
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        "shaderplay render: error: --msaa '3' must be 0 or 1 (off), 2, 4, 8 or 16 samples per "
        "pixel."]


def test_frame_read_of_a_multisampled_output_is_resolved(fx):
    """Frame.read() of the output gives the resolved pixels (what the present pass shows)."""
    from shaderplay.renderer import Frame

    r = fx.renderer
    r.msaa = 4
    rt = fx.runtime("flatfill")
    mesh = fx.mesh("cube")
    frame = Frame(r, rt, rt.schema.defaults(), r.gpu_mesh(mesh), Scene(camera=Camera(**CAMERA)),
                  SIZE, 0.0, r.output_target(SIZE))
    rt.effect.render(frame)
    got = frame.read()[::-1, :, 0]
    assert np.array_equal(got, coverage(fx, 4))


@pytest.mark.parametrize("msaa", [2, 4])
def test_the_resolve_pass_equals_the_drivers_blit_resolve(session, msaa):
    """The host resolves the multisampled output with its own shader (the mean of the real
    samples: llvmpipe makes a 2x target 4x); it must give exactly what glBlitFramebuffer gives."""
    session.render_array("silhouette", mesh="torus", size=(96, 80), msaa=msaa)
    r = session.renderer
    out = r._output
    ours = np.frombuffer(r.readable(out).fbo.read(components=4, dtype="f2"), np.float16)
    ctx = r.ctx
    tex = ctx.texture(out.size, 4, dtype="f2")
    fbo = ctx.framebuffer([tex])
    try:
        ctx.copy_framebuffer(fbo, out.fbo)
        blit = np.frombuffer(fbo.read(components=4, dtype="f2"), np.float16)
    finally:
        fbo.release()
        tex.release()
    assert np.count_nonzero((ours > 0) & (ours < 1)) > 50  # there are anti-aliased edges
    assert np.array_equal(ours, blit)


@pytest.mark.parametrize("msaa", [2, 4])
def test_frame_copy_equals_the_drivers_blit(session, msaa):
    """frame.copy() of the multisampled output into a plain target (the host's own pass,
    glsl/copy_ms.frag) gives exactly glBlitFramebuffer's colour (the mean) and depth
    (sample 0), where the torus's slanted surface gives every sample its own depth."""
    from shaderplay.targets import Target, make_target

    session.render_array("silhouette", mesh="torus", size=(96, 80), msaa=msaa)
    r = session.renderer
    out = r._output
    spec = Target("probe", components=4, dtype="f2")
    ours, blit = make_target(r.ctx, spec, out.size), make_target(r.ctx, spec, out.size)
    try:
        for rt in (ours, blit):  # something else first: a pass that writes nothing would pass
            rt.fbo.use()
            rt.fbo.clear(0.3, 0.2, 0.1, 1.0, depth=0.25)
        assert r.copy_resolving(ours, out)
        r.ctx.copy_framebuffer(blit.fbo, out.fbo)
        got = [np.frombuffer(rt.color.read(), np.float16) for rt in (ours, blit)]
        depth = [np.frombuffer(rt.depth.read(), np.float32) for rt in (ours, blit)]
    finally:
        ours.release()
        blit.release()
    assert np.count_nonzero((got[1] > 0) & (got[1] < 1)) > 50  # anti-aliased edges
    assert 0.2 < (depth[1] < 1.0).mean() < 0.95  # the torus, and the background at 1
    assert np.array_equal(got[0], got[1])
    assert np.array_equal(depth[0], depth[1])


def test_frame_copy_of_a_plain_output_is_the_blit(session):
    """Without MSAA frame.copy() blits (a copy of equal formats, no shader): the host's pass
    declines the pair."""
    from shaderplay.targets import Target, make_target

    session.render_array("brick", size=(32, 32), msaa=0)
    r = session.renderer
    rt = make_target(r.ctx, Target("probe", components=4, dtype="f2"), (32, 32))
    try:
        assert not r.copy_resolving(rt, r._output)
    finally:
        rt.release()


@pytest.mark.parametrize("msaa", [0, 4])
def test_render_both_reads_one_frame_both_ways(session, msaa):
    """Session.render_both gives exactly what render_array gives without and with linear."""
    srgb, lin = session.render_both("brick", {}, size=(48, 40), msaa=msaa)
    assert srgb.dtype == np.uint8 and srgb.shape == (40, 48, 3)
    assert lin.dtype == np.float32 and lin.shape == (40, 48, 3)
    assert np.array_equal(srgb, session.render_array("brick", {}, size=(48, 40), msaa=msaa))
    assert np.array_equal(lin, session.render_array("brick", {}, size=(48, 40), msaa=msaa,
                                                    linear=True))
    assert 0.2 < (srgb > 0).mean() and lin.max() > 0.1  # the brick sphere is there


def test_more_samples_than_the_renderer_has_are_recorded_as_drawn(tmp_path):
    """QA: `--msaa 8` on a renderer of at most 4 drew 4x and recorded 8 in the PNG, so
    `render --from` it on a GPU with 8 samples drew another image. It records what it drew
    (said once), and --from the PNG draws the same pixels."""
    import moderngl

    most = moderngl.create_standalone_context(backend="egl").max_samples
    if most >= 16:
        pytest.skip("this renderer has 16 samples")
    out = tmp_path / "a.png"
    r = run_cli("render", "brick", "--msaa", "16", "--size", "32x32", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert f"MSAA 16x is not available on this renderer: using {most}x" in r.stderr
    assert Image.open(out).text["shaderplay:msaa"] == str(most)
    again = tmp_path / "b.png"
    r = run_cli("render", "--from", str(out), "--out", str(again))
    assert r.returncode == 0 and "not available" not in r.stderr, r.stderr
    assert np.array_equal(np.asarray(Image.open(out)), np.asarray(Image.open(again)))
