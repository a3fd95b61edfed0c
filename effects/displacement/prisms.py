"""CPU side of the prisms: the per-triangle table (corners, normals and UVs of every face, ~100
bytes a face) that the geometry stage reads by gl_PrimitiveID, once per triangle, and passes to
the fragment stage as six flat varyings. (The fragment stage reading it itself cost six texel
fetches per fragment, gathers in llvmpipe: 10-13% of a frame; computing the same values from
vertex attributes in an older geometry shader of 30 EmitVertex call sites was slower still.)"""

from __future__ import annotations

import numpy as np

#: faces per texture row; each face takes TEXELS consecutive RGBA32F texels
FACES_PER_ROW = 512
TEXELS = 6


def fallback_uvs(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F, 3, 2) UVs of meshes without any: each face projected along the axis its normal is
    closest to (box mapping), object units [-1, 1] -> [0, 1]."""
    p = positions.astype(np.float64)[faces]
    a = np.abs(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))
    x_axis = (a[:, 0] >= a[:, 1]) & (a[:, 0] >= a[:, 2])
    y_axis = ~x_axis & (a[:, 1] >= a[:, 2])
    q = np.where(x_axis[:, None, None], p[..., [2, 1]],
                 np.where(y_axis[:, None, None], p[..., [0, 2]], p[..., [0, 1]]))
    return 0.5 * q + 0.5


def face_table(mesh) -> np.ndarray:
    """(rows, FACES_PER_ROW * TEXELS, 4) float32: per face (p0, u0), (e1, v0), (e2, du1),
    (n0, dv1), (dn1, du2), (dn2, dv2) with e_k = p_k - p0, dn_k = n_k - n0, du_k, dv_k the UV
    differences."""
    f = mesh.faces.astype(np.int64)
    p = mesh.positions.astype(np.float32)[f]
    n = mesh.normals.astype(np.float32)[f]
    uv = (mesh.uvs.astype(np.float32)[f] if mesh.uvs is not None
          else fallback_uvs(mesh.positions, f).astype(np.float32))
    d_uv = uv[:, 1:] - uv[:, :1]
    cols = [(p[:, 0], uv[:, 0, 0]), (p[:, 1] - p[:, 0], uv[:, 0, 1]),
            (p[:, 2] - p[:, 0], d_uv[:, 0, 0]), (n[:, 0], d_uv[:, 0, 1]),
            (n[:, 1] - n[:, 0], d_uv[:, 1, 0]), (n[:, 2] - n[:, 0], d_uv[:, 1, 1])]
    texels = np.stack([np.concatenate([v, w[:, None]], 1) for v, w in cols], 1)  # (F, 6, 4)
    rows = -(-len(f) // FACES_PER_ROW)
    out = np.zeros((rows * FACES_PER_ROW, TEXELS, 4), np.float32)
    out[: len(f)] = texels
    return out.reshape(rows, FACES_PER_ROW * TEXELS, 4)
