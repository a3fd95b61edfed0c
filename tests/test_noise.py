"""Noise library (app/glsl/{hash,value_noise,gradient_noise,simplex_noise,fbm}.glsl) vs app/noise_ref.py.

GPU results come from tests/glsl/eval_*.frag on a standalone EGL context (llvmpipe in CI).
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Iterator

import numpy as np
import pytest
from shaderplay import noise_ref as R

os.environ.setdefault("MESA_SHADER_CACHE_DIR", tempfile.mkdtemp(prefix="sp-mesa-cache-"))

try:  # tests/ on sys.path (pytest's default rootdir-less import) or tests as a package
    from glsl_harness import GLSL_LIB, NoiseHarness, create_context
except ImportError:  # pragma: no cover
    from tests.glsl_harness import GLSL_LIB, NoiseHarness, create_context

LIB_FILES = ["hash.glsl", "value_noise.glsl", "gradient_noise.glsl", "simplex_noise.glsl",
             "fbm.glsl"]


@pytest.fixture(scope="module")
def gpu() -> Iterator[NoiseHarness]:
    """One GL context and compiled harness for the whole module."""
    ctx = create_context()
    yield NoiseHarness(ctx)
    ctx.release()


def _points(dim: int, n: int = 10_000, near: float = 10.0, far: float = 1e4,
            seed: int = 0) -> np.ndarray:
    """Half the points in [-near, near]^dim, half in [-far, far]^dim."""
    rng = np.random.default_rng(seed + dim)
    a = rng.uniform(-near, near, (n // 2, dim))
    b = rng.uniform(-far, far, (n - n // 2, dim))
    return np.concatenate([a, b]).astype(np.float32)


def _ref_in(p: np.ndarray, dim: int) -> np.ndarray:
    return p[:, 0] if dim == 1 else p


# (id, harness family, dim, harness kwargs, reference) for every library entry point
CASES = (
    [(f"value{d}", "value", d, {}, lambda p, d=d: R.value_noise(p, d)) for d in (1, 2, 3, 4)]
    + [(f"gradient{d}-{'cubic' if b == 0 else 'quintic'}", "gradient", d, {"type_": b},
        lambda p, d=d, b=b: R.gradient_noise(p, d, b)) for d in (1, 2, 3, 4) for b in (0, 1)]
    + [(f"simplex{d}", "simplex", d, {}, lambda p, d=d: R.simplex_noise(p, d)) for d in (2, 3, 4)]
)
NOISE_IDS = [c[0] for c in CASES]


# --- static checks -------------------------------------------------------------------------
@pytest.mark.parametrize("name", LIB_FILES)
def test_library_file_conventions(name: str) -> None:
    text = (GLSL_LIB / name).read_text()
    guard = "SP_" + name.replace(".glsl", "").upper() + "_GLSL"
    assert re.search(rf"^#ifndef {guard}\s*\n#define {guard}\s*$", text, re.M), "include guard"
    assert text.rstrip().endswith("#endif // " + guard)
    assert not re.search(r"^\s*#\s*version", text, re.M), "library files carry no #version"
    code = re.sub(r"//[^\n]*", "", text)
    assert not re.search(r"fract\s*\(\s*sin", code), "no fract(sin()) hashing"


# --- hash ----------------------------------------------------------------------------------
def _pcg3d_int(x: int, y: int, z: int) -> tuple[int, int, int]:
    """pcg3d with Python ints, independent of numpy's uint32 wrap-around."""
    m = 0xFFFFFFFF
    x, y, z = ((v * 1664525 + 1013904223) & m for v in (x, y, z))
    for k in range(2):
        x = (x + y * z) & m
        y = (y + z * x) & m
        z = (z + x * y) & m
        if k == 0:
            x, y, z = x ^ (x >> 16), y ^ (y >> 16), z ^ (z >> 16)
    return x, y, z


def test_reference_hash_matches_integer_arithmetic() -> None:
    rng = np.random.default_rng(7)
    words = rng.integers(0, 2**32, (50, 3), dtype=np.uint64).astype(np.uint32)
    got = R.pcg3d(words)
    for w, g in zip(words, got, strict=True):
        assert tuple(int(v) for v in g) == _pcg3d_int(*(int(v) for v in w))


@pytest.mark.parametrize("func", ["pcg3d", "pcg4d", "pcg3d_1d", "pcg3d_2d", "hash_to_float",
                                  "hash_to_snorm", "hash_lattice3", "hash_lattice4"])
def test_hash_bit_identical(gpu: NoiseHarness, func: str) -> None:
    rng = np.random.default_rng(11)
    words = rng.integers(0, 2**32, (10_000, 4), dtype=np.uint64).astype(np.uint32)
    words[:4] = [[0, 0, 0, 0], [1, 2, 3, 4], [2**32 - 1] * 4, [2**31, 2**31 - 1, 5, 2**32 - 7]]
    got = gpu.hash(func, words)
    signed = words.view(np.int32)
    ref, cols = {
        "pcg3d": (lambda: R.pcg3d(words[:, :3]), 3),
        "pcg4d": (lambda: R.pcg4d(words), 4),
        "pcg3d_1d": (lambda: R.pcg3d_1d(words[:, 0])[:, None], 1),
        "pcg3d_2d": (lambda: R.pcg3d_2d(words[:, :2]), 2),
        "hash_to_float": (lambda: R.hash_to_float(words).view(np.uint32), 4),
        "hash_to_snorm": (lambda: R.hash_to_snorm(words).view(np.uint32), 4),
        "hash_lattice3": (lambda: R.hash_lattice(signed[:, :3], 3), 3),
        "hash_lattice4": (lambda: R.hash_lattice(signed, 4), 4),
    }[func]
    np.testing.assert_array_equal(got[:, :cols], ref())


def test_hash_to_float_range() -> None:
    x = np.array([0, 255, 256, 2**32 - 1], np.uint32)
    f = R.hash_to_float(x)
    assert f[0] == 0 and f[1] == 0 and f[2] == 2.0**-24 and f[3] == 1 - 2.0**-24
    s = R.hash_to_snorm(x)
    assert s[0] == -1 and s[3] == 1 - 2.0**-23


# --- GPU vs reference ----------------------------------------------------------------------
@pytest.mark.parametrize("case", CASES, ids=NOISE_IDS)
def test_gpu_matches_reference(gpu: NoiseHarness, case) -> None:
    _, family, dim, kw, ref = case
    p = _points(dim)
    got = gpu.eval(family, dim, p, **kw)[:, 0]
    want = ref(_ref_in(p, dim))
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-4)
    assert np.std(want) > 0.1   # not a constant


@pytest.mark.parametrize("dim", [2, 3])
def test_simplex_grad_gpu_matches_reference(gpu: NoiseHarness, dim: int) -> None:
    p = _points(dim)
    got = gpu.eval("simplex_grad", dim, p)[:, : dim + 1]
    want = R.simplex_noise_grad(p, dim)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-4)
    np.testing.assert_allclose(got[:, 0], R.simplex_noise(p, dim), rtol=0, atol=1e-5)


@pytest.mark.parametrize("dim", [2, 3])
def test_simplex_grad_is_the_derivative(dim: int) -> None:
    rng = np.random.default_rng(5)
    p = rng.uniform(-20, 20, (4000, dim)).astype(np.float64)
    g = R.simplex_noise_grad(p.astype(np.float32), dim)[:, 1:].astype(np.float64)
    h = 1.0 / 512
    fd = np.empty_like(g)
    for a in range(dim):
        e = np.zeros(dim)
        e[a] = h
        fd[:, a] = (R.simplex_noise((p + e).astype(np.float32), dim).astype(np.float64)
                    - R.simplex_noise((p - e).astype(np.float32), dim)) / (2 * h)
    scale = np.abs(g).max()
    assert scale > 1.0
    assert np.abs(fd - g).max() < 0.02 * scale


@pytest.mark.parametrize("dim", [2, 3, 4])
@pytest.mark.parametrize("type_", [0, 1, 2, 3])
def test_fbm_gpu_matches_reference(gpu: NoiseHarness, dim: int, type_: int) -> None:
    p = _points(dim, n=4000 if dim == 4 else 10_000, near=10.0, far=1e3)
    octaves = 3 if (dim == 4 and type_ == 0) else 6
    got = gpu.eval("fbm", dim, p, type_=type_, octaves=octaves, gain=0.6, lacunarity=2.03)[:, 0]
    want = R.fbm(p, dim, type_, octaves, 0.6, 2.03)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-4)
    n = gpu.eval("noise_by_type", dim, p, type_=type_)[:, 0]
    np.testing.assert_allclose(n, R.noise_by_type(p, dim, type_), rtol=0, atol=1e-4)


def test_turbulence_gpu_matches_reference(gpu: NoiseHarness) -> None:
    p = _points(3, far=1e3)
    got = gpu.eval("turbulence", 3, p, type_=3, octaves=5, gain=0.5, lacunarity=2.0)[:, 0]
    want = R.turbulence(p, 3, 3, 5, 0.5, 2.0)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-4)
    assert got.min() >= 0 and got.max() <= 1


def test_fbm_octaves_bounded(gpu: NoiseHarness) -> None:
    p = _points(3, n=2000, far=100.0)
    ten = gpu.eval("fbm", 3, p, type_=3, octaves=10)[:, 0]
    many = gpu.eval("fbm", 3, p, type_=3, octaves=1000)[:, 0]
    nine = gpu.eval("fbm", 3, p, type_=3, octaves=9)[:, 0]
    zero = gpu.eval("fbm", 3, p, type_=3, octaves=0)[:, 0]
    np.testing.assert_array_equal(ten, many)
    assert np.abs(ten - nine).max() > 1e-4
    np.testing.assert_array_equal(zero, 0)


# --- range and moments ---------------------------------------------------------------------
@pytest.mark.parametrize("case", CASES, ids=NOISE_IDS)
def test_range_gpu(gpu: NoiseHarness, case) -> None:
    _, family, dim, kw, _ = case
    p = _points(dim, n=100_000, near=50.0, far=1e4, seed=100)
    got = gpu.eval(family, dim, p, **kw)[:, 0]
    assert np.abs(got).max() <= 1.05
    assert np.abs(got).max() > 0.3          # uses a good part of the range


@pytest.mark.parametrize("dim", [2, 3, 4])
def test_simplex_spans_exactly_minus_one_to_one(gpu: NoiseHarness, dim: int) -> None:
    """The scale constant is what makes simplex noise span [-1, 1]: the maximum over many
    points, then refined by hill-climbing around the best of them, lies within 2% below 1 and
    never above (a scale constant off by 3% either way fails; "max > 0.3" let any through)."""
    rng = np.random.default_rng(7 + dim)
    p = rng.uniform(-40, 40, (30_000, dim)).astype(np.float32)
    v = np.abs(gpu.eval("simplex", dim, p)[:, 0])
    top = p[np.argsort(-v)[:64]].astype(np.float64)
    best = np.sort(v)[-64:][::-1].astype(np.float64)
    for step in (0.03, 0.01, 0.003):
        for _ in range(5):
            cand = top + rng.normal(0.0, step, top.shape)
            cv = np.abs(gpu.eval("simplex", dim, cand.astype(np.float32))[:, 0])
            up = cv > best
            top[up], best[up] = cand[up], cv[up]
    assert 0.98 < best.max() <= 1.0 + 1e-4, best.max()
    assert v.max() <= 1.0 + 1e-4


@pytest.mark.parametrize("case", CASES, ids=NOISE_IDS)
def test_moments_reference(case) -> None:
    _, _, dim, _, ref = case
    n = 20_000 if dim == 4 else 60_000
    p = _points(dim, n=n, near=1e3, far=1e4, seed=200)
    v = ref(_ref_in(p, dim)).astype(np.float64)
    assert np.abs(v).max() <= 1.05
    assert abs(v.mean()) < 0.01
    assert 0.1 < v.std() < 0.6


# --- lattice zeros -------------------------------------------------------------------------
def _integer_points(dim: int, n: int = 2000) -> np.ndarray:
    rng = np.random.default_rng(9)
    return np.concatenate([rng.integers(-20, 20, (n // 2, dim)),
                           rng.integers(-10_000, 10_000, (n // 2, dim))]).astype(np.float32)


@pytest.mark.parametrize("dim", [1, 2, 3, 4])
@pytest.mark.parametrize("blend", [0, 1])
def test_gradient_noise_zero_at_lattice(gpu: NoiseHarness, dim: int, blend: int) -> None:
    p = _integer_points(dim)
    assert np.all(gpu.eval("gradient", dim, p, type_=blend)[:, 0] == 0.0)
    assert np.all(R.gradient_noise(_ref_in(p, dim), dim, blend) == 0.0)
    off = gpu.eval("gradient", dim, p + np.float32(0.37), type_=blend)[:, 0]
    assert np.mean(np.abs(off) > 1e-3) > 0.9


@pytest.mark.parametrize("dim", [1, 2, 3, 4])
def test_value_noise_not_zero_at_lattice(gpu: NoiseHarness, dim: int) -> None:
    p = _integer_points(dim)
    got = gpu.eval("value", dim, p)[:, 0]
    assert np.mean(np.abs(got) > 1e-3) > 0.9
    # at a lattice point the interpolating spline returns the (scaled) lattice value itself
    c = p.astype(np.int32)
    lat = R.hash_to_snorm(R.hash_lattice(c[:, 0] if dim == 1 else c, dim)[..., 0])
    np.testing.assert_allclose(got, lat * R.VALUE_SCALE[dim], atol=1e-6)


@pytest.mark.parametrize("dim", [2, 3, 4])
def test_simplex_zero_at_simplex_vertices(gpu: NoiseHarness, dim: int) -> None:
    G = {2: R.G2, 3: R.G3, 4: R.G4}[dim]
    rng = np.random.default_rng(13)
    skewed = rng.integers(-20, 20, (2000, dim)).astype(np.float64)
    vertices = (skewed - skewed.sum(axis=1, keepdims=True) * float(G)).astype(np.float32)
    at_vertex = gpu.eval("simplex", dim, vertices)[:, 0]
    # vertex positions are irrational (rounded to float32): zero up to |grad| * rounding
    assert np.abs(at_vertex).max() < 2e-5
    assert np.abs(R.simplex_noise(vertices, dim)).max() < 2e-5
    assert gpu.eval("simplex", dim, np.zeros((1, dim), np.float32))[0, 0] == 0.0
    # but the integer points of the unskewed grid are not zeros of simplex noise
    ints = gpu.eval("simplex", dim, _integer_points(dim)[:1000])[:, 0]
    assert np.mean(np.abs(ints) > 1e-3) > 0.5


# --- spectra -------------------------------------------------------------------------------
CELL_PX = 8          # lattice cell size in pixels for the spectral tests
SPEC_N = 512


def _power(gpu: NoiseHarness, family: str, dim: int, images: int = 2, **kw) -> tuple:
    """Summed |FFT|^2 of mean-free 2D images and the radial frequency in cycles per cell."""
    total = 0.0
    for j in range(images):
        img = gpu.image(family, dim, SPEC_N, SPEC_N, 1.0 / CELL_PX,
                        offset=(j * 1013.5, j * 377.25, 0.5, 0.5), **kw).astype(np.float64)
        total = total + np.abs(np.fft.fft2(img - img.mean())) ** 2
    k = np.fft.fftfreq(SPEC_N) * CELL_PX
    ky, kx = np.meshgrid(k, k, indexing="ij")
    return total, np.hypot(kx, ky), np.arctan2(ky, kx)


def _low_share(P: np.ndarray, r: np.ndarray) -> float:
    return float(P[(r > 0) & (r < 0.25)].sum() / P[r > 0].sum())


def test_spectrum_low_frequency_share(gpu: NoiseHarness) -> None:
    value = _low_share(*_power(gpu, "value", 2)[:2])
    cubic = _low_share(*_power(gpu, "gradient", 2, type_=0)[:2])
    quintic = _low_share(*_power(gpu, "gradient", 2, type_=1)[:2])
    assert value > 0.2, value
    assert cubic < 0.05, cubic
    assert quintic < 0.05, quintic


def _angular_cv(P: np.ndarray, r: np.ndarray, ang: np.ndarray, bins: int = 24) -> float:
    m = (r > 0.25) & (r < 1.5)
    a = np.mod(ang[m], np.pi)
    idx = np.minimum((a / np.pi * bins).astype(int), bins - 1)
    mean = np.bincount(idx, weights=P[m], minlength=bins) / np.bincount(idx, minlength=bins)
    return float(mean.std() / mean.mean())


def test_isotropy_simplex_beats_gradient(gpu: NoiseHarness) -> None:
    simplex = _angular_cv(*_power(gpu, "simplex", 2, images=3))
    classic = _angular_cv(*_power(gpu, "gradient", 2, images=3, type_=1))
    assert simplex < 0.8 * classic, (simplex, classic)


# --- continuity ----------------------------------------------------------------------------
def _second_derivative_jump(gpu: NoiseHarness, dim: int, blend: int, h: float) -> float:
    """Median |f''(x0+) - f''(x0-)| over integer x0, from one-sided second differences."""
    rng = np.random.default_rng(21)
    m = 300
    x0 = rng.integers(-50, 50, m).astype(np.float32)
    rest = rng.uniform(-50, 50, (m, 3)).astype(np.float32)[:, : dim - 1]
    offs = np.arange(-2, 3, dtype=np.float32) * np.float32(h)
    x = (x0[:, None] + offs[None]).reshape(-1, 1)
    pts = np.concatenate([x, np.repeat(rest, 5, axis=0)], axis=1)
    f = gpu.eval("gradient", dim, pts, type_=blend)[:, 0].reshape(m, 5).astype(np.float64)
    left = (f[:, 0] - 2 * f[:, 1] + f[:, 2]) / h**2
    right = (f[:, 2] - 2 * f[:, 3] + f[:, 4]) / h**2
    return float(np.median(np.abs(right - left)))


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_continuity_quintic_c2_cubic_c1(gpu: NoiseHarness, dim: int) -> None:
    h0, h1 = 1 / 32, 1 / 128
    quintic = _second_derivative_jump(gpu, dim, 1, h1) / _second_derivative_jump(gpu, dim, 1, h0)
    cubic = _second_derivative_jump(gpu, dim, 0, h1) / _second_derivative_jump(gpu, dim, 0, h0)
    assert 0.15 < quintic < 0.4, quintic       # shrinks like h (ratio h1/h0 = 0.25): C2
    assert cubic > 0.8, cubic                  # a finite jump that stays: C1 only
    assert _second_derivative_jump(gpu, dim, 0, h1) > 1.0


# --- fBm spectrum --------------------------------------------------------------------------
@pytest.mark.parametrize("gain", [0.5, 0.7])
@pytest.mark.parametrize("type_", [2, 3])
def test_fbm_spectral_slope(gpu: NoiseHarness, gain: float, type_: int) -> None:
    """Ring-averaged 2D power spectrum ~ f^beta, beta = -2 - 2 log2(1/gain) (lacunarity 2).

    Octave k has amplitude gain^k at frequency 2^k f0; its power gain^2k spreads over a ring of
    area ~4^k, so the power density falls by gain^2/4 per octave. Fitted over octaves 1..4 of 8.
    """
    n, base_cell = 512, 128            # octave 0: 128 px per cell -> f0 = 1/128 cycles/px
    total = 0.0
    for j in range(3):
        img = gpu.image("fbm", 2, n, n, 1.0 / base_cell, offset=(j * 311.7, j * 71.3),
                        type_=type_, octaves=8, gain=gain, lacunarity=2.0).astype(np.float64)
        w = np.hanning(n)
        total = total + np.abs(np.fft.fft2((img - img.mean()) * np.outer(w, w))) ** 2
    k = np.fft.fftfreq(n)
    r = np.hypot(*np.meshgrid(k, k, indexing="ij"))
    f0 = 1.0 / base_cell
    edges = np.geomspace(2 * f0, 16 * f0, 13)
    idx = np.digitize(r, edges)
    centres = np.sqrt(edges[1:] * edges[:-1])
    power = np.array([total[idx == i].mean() for i in range(1, len(edges))])
    slope = np.polyfit(np.log2(centres), np.log2(power), 1)[0]
    target = -2 - 2 * np.log2(1 / gain)
    assert abs(slope - target) < 0.3, (slope, target)


# --- determinism ---------------------------------------------------------------------------
def test_two_renders_byte_identical(gpu: NoiseHarness) -> None:
    a = gpu.image("fbm", 3, 256, 256, 1 / 16, offset=(3.5, -7.25, 1.5), type_=3, octaves=6)
    b = gpu.image("fbm", 3, 256, 256, 1 / 16, offset=(3.5, -7.25, 1.5), type_=3, octaves=6)
    assert a.tobytes() == b.tobytes()
    c = gpu.image("fbm", 3, 256, 256, 1 / 16, offset=(3.5, -7.25, 1.75), type_=3, octaves=6)
    assert a.tobytes() != c.tobytes()
