"""ao-bake (GPU depth-peeled per-vertex ambient occlusion) and its CPU reference (Embree rays)
against exact answers: analytic scenes, monotone feelers, the cache, the views' pixels."""

from __future__ import annotations

import numpy as np
import pytest
from shaderplay.ao_ref import ambient_occlusion, mesh_ao
from shaderplay.color import srgb_to_linear
from shaderplay.meshes import ao_probe
from shaderplay.scene import Camera, Scene

from tests.conftest import shared_model

SCENES = ["plane", "sphere-floor", "wall-foot", "box-corner"]


def bake(session, mesh_name, mesh=None, **values):
    """Render ao-bake once (the bake runs headless) and return its per-vertex result."""
    if mesh is not None:
        session.meshes[mesh_name] = mesh
    session.render_array("ao-bake", {"view": "ao", **values}, mesh=mesh_name, size=(32, 32))
    return session.runtime("ao-bake").bakes.states["ao"]


@pytest.mark.parametrize("name", SCENES)
def test_cpu_reference_matches_the_analytic_answer(name):
    m, i, exact, feeler = ao_probe(name)
    a = ambient_occlusion(m.positions[i:i + 1], m.normals[i:i + 1], m.positions, m.faces,
                          rays=4096, feeler=feeler)
    assert abs(float(a[0]) - exact) <= 0.02, (name, float(a[0]), exact)


@pytest.mark.parametrize("name", SCENES)
def test_gpu_bake_matches_the_analytic_answer(session, name):
    m, i, exact, feeler = ao_probe(name)
    # the sphere's cap is small: its probe needs more directions for 0.02
    dirs = 512 if name == "sphere-floor" else 256
    st = bake(session, f"probe-{name}", m, feeler=feeler, directions=dirs)
    assert abs(float(st.result[i]) - exact) <= 0.02, (name, float(st.result[i]), exact)


def test_gpu_bake_matches_1024_embree_rays_on_spot(session):
    path = str(shared_model("spot.obj"))
    st = bake(session, path, feeler=0.5, directions=128)
    ref = mesh_ao(session.mesh(path), rays=1024, feeler=0.5, seed=3)
    mae = float(np.abs(st.result - ref).mean())
    assert mae <= 0.03, mae


def test_longer_feelers_never_brighten_a_vertex(session):
    m, _, _, _ = ao_probe("sphere-floor")
    gpu = [bake(session, "mono", m, feeler=f, directions=64).result for f in (0.05, 0.2, 0.8)]
    assert np.all(gpu[1] <= gpu[0]) and np.all(gpu[2] <= gpu[1])
    assert gpu[2].mean() < gpu[0].mean() - 0.02  # and they do darken
    sub = slice(0, m.vertex_count, 7)
    cpu = [ambient_occlusion(m.positions[sub], m.normals[sub], m.positions, m.faces, rays=64,
                             feeler=f, seed=1) for f in (0.05, 0.2, 0.8)]
    assert np.all(cpu[1] <= cpu[0]) and np.all(cpu[2] <= cpu[1])


def test_cache_reload_and_what_rebakes(session):
    from shaderplay.renderer import EffectRuntime

    m, _, _, _ = ao_probe("box-corner")
    st = bake(session, "cache-corner", m, feeler=0.3, directions=32)
    assert not st.from_cache
    # colour, strength and view are not listed: the same bake stays
    for extra in ({"base_color": (0.2, 0.4, 0.9)}, {"strength": 2.0}, {"view": "lit"}):
        assert bake(session, "cache-corner", feeler=0.3, directions=32, **extra) is st
    # a new runtime (as a new process would) reloads identical values from disk
    rt = session.runtime("ao-bake")
    fresh = EffectRuntime(session.renderer, type(rt.effect)(), rt.folder)
    assert fresh.build().ok
    session.runtimes["ao-bake"] = fresh
    try:
        again = bake(session, "cache-corner", feeler=0.3, directions=32)
        assert again.from_cache and np.array_equal(again.result, st.result)
        longer = bake(session, "cache-corner", feeler=0.6, directions=32)
        assert not longer.from_cache and longer.key != st.key
        other = bake(session, "cache-wall", ao_probe("wall-foot")[0], feeler=0.3,
                     directions=32)
        assert not other.from_cache and other.key != st.key
    finally:
        session.runtimes["ao-bake"] = rt
        fresh.release()


def test_views_show_the_ao_term_and_the_base_colour_times_it(session):
    """On the open plane A = 1: the ao view is white, colour is the base colour."""
    m, _, _, _ = ao_probe("plane")
    session.meshes["view-plane"] = m
    scene = Scene(camera=Camera(yaw=0.0, pitch=0.0, distance=2.5))
    kw = dict(mesh="view-plane", scene=scene, size=(32, 32), linear=True)
    ao = session.render_array("ao-bake", {"view": "ao", "directions": 64}, **kw)
    col = session.render_array("ao-bake", {"view": "colour", "directions": 64,
                                           "base_color": (0.8, 0.5, 0.2)}, **kw)
    c = (16, 16)
    assert np.allclose(ao[c], 1.0, atol=0.01)
    assert np.allclose(col[c], [srgb_to_linear(x) for x in (0.8, 0.5, 0.2)], atol=0.01)
    # in the corner scene the ao view darkens towards the walls' foot
    m2, i, _, _ = ao_probe("box-corner")
    st = bake(session, "view-corner", m2, feeler=2.0, directions=64)
    assert st.result[i] < 0.4 and st.result.max() > 0.9
