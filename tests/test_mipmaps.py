"""Mip levels of textures made from arrays (Sampler(mipmaps=True): texture files, fur's strands,
plugins' texture_from_array) are built on the CPU by an exact box filter, not by the driver's
glGenerateMipmap: on llvmpipe that costs ~50-100 ms of JIT per texture kind in every process,
drifts 8-bit data upwards level by level (+5/255 at the last level of uniform noise) and samples
odd sizes (errors up to 96/255). Each level keeps the mean of the one above, odd sizes too."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shaderplay import glraw
from shaderplay.headless import get_context
from shaderplay.resources import Sampler, mip_chain, upload_texture

_FMT = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}
_TYP = {np.dtype(np.uint8): 0x1401, np.dtype(np.uint16): 0x1403,
        np.dtype(np.float16): 0x140B, np.dtype(np.float32): 0x1406}
_TARGET = {"2d": 0x0DE1, "3d": 0x806F, "2d_array": 0x8C1A}


def gl_level(tex, kind: str, level: int, like: np.ndarray) -> np.ndarray:
    """Level ``level`` of ``tex`` as GL holds it (glGetTexImage)."""
    g = glraw.gl()
    out = np.empty(like.shape, like.dtype)
    g.glActiveTexture(glraw.GL_TEXTURE0)
    g.glBindTexture(_TARGET[kind], tex.glo)
    g.glPixelStorei(glraw.GL_PACK_ALIGNMENT, 1)
    g.glGetTexImage(_TARGET[kind], level, _FMT[like.shape[-1]], _TYP[like.dtype],
                    out.ctypes.data_as(ctypes.c_void_p))
    return out


def gl_max_level(tex, kind: str) -> int:
    g = glraw.gl()
    v = ctypes.c_int(0)
    g.glBindTexture(_TARGET[kind], tex.glo)
    g.glGetTexParameteriv(_TARGET[kind], 0x813D, ctypes.byref(v))  # GL_TEXTURE_MAX_LEVEL
    return v.value


@settings(max_examples=60, deadline=None)
@given(h=st.integers(1, 40), w=st.integers(1, 40), c=st.integers(1, 4), seed=st.integers(0, 99))
def test_every_level_keeps_the_mean_and_gl_sizes(h, w, c, seed):
    a = np.random.default_rng(seed).random((h, w, c), dtype=np.float32)
    levels = mip_chain(a, "2d")
    sizes = [(h, w)]
    while sizes[-1] != (1, 1):
        sizes.append((max(1, sizes[-1][0] // 2), max(1, sizes[-1][1] // 2)))
    assert [lv.shape[:2] for lv in levels] == sizes[1:]
    for lv in levels:
        assert lv.dtype == np.float32
        assert np.allclose(lv.mean(axis=(0, 1)), a.mean(axis=(0, 1)), atol=1e-5)


def test_odd_sizes_are_a_box_filter():
    """3 texels -> 1: (1/3)(a + b + c); 5 -> 2: weights (2,2,1)/5 and (1,2,2)/5."""
    a = np.array([[[3.0], [6.0], [9.0]]], np.float32)  # 1 x 3
    assert np.allclose(mip_chain(a, "2d")[0], [[[6.0]]])
    b = np.array([[[1.0], [2.0], [3.0], [4.0], [5.0]]], np.float32)  # 1 x 5
    got = mip_chain(b, "2d")[0][0, :, 0]
    assert np.allclose(got, [(2 * 1 + 2 * 2 + 1 * 3) / 5, (1 * 3 + 2 * 4 + 2 * 5) / 5])


def test_integer_levels_round_to_nearest_without_drift():
    a = np.random.default_rng(3).integers(0, 256, (256, 256, 1), dtype=np.uint8)
    levels = mip_chain(a, "2d")
    assert levels[-1].dtype == np.uint8 and levels[-1].shape == (1, 1, 1)
    assert abs(int(levels[-1][0, 0, 0]) - a.mean()) <= 1.0
    flat = np.full((8, 8, 1), 200, np.uint16)
    assert all(np.all(lv == 200) for lv in mip_chain(flat, "2d"))


@pytest.mark.parametrize("kind,shape,dtype", [
    ("2d", (64, 48, 3), np.uint8), ("2d", (37, 100, 4), np.uint8),
    ("2d", (32, 32, 2), np.uint16), ("2d", (20, 12, 1), np.float16),
    ("2d", (16, 16, 4), np.float32), ("3d", (16, 30, 12, 1), np.uint8),
    ("2d_array", (3, 20, 24, 2), np.float32)])
def test_gl_holds_the_cpu_levels(kind, shape, dtype):
    ctx = get_context()
    rng = np.random.default_rng(7)
    top = {np.uint8: 255, np.uint16: 65535}.get(dtype, 1.0)
    a = (rng.random(shape) * top).astype(dtype)
    tex = upload_texture(ctx, a, kind, Sampler(mipmaps=True))
    try:
        levels = mip_chain(a, kind)
        assert gl_max_level(tex, kind) == len(levels)
        for i, lv in enumerate(levels, start=1):
            assert np.array_equal(gl_level(tex, kind, i, lv), lv), f"level {i}"
        assert np.array_equal(gl_level(tex, kind, 0, a), a)
    finally:
        tex.release()
