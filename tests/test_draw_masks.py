"""Per-draw colour mask (plugin API item A): a draw with every channel masked writes depth only,
and the mask ends with that draw (moderngl applies a bound framebuffer's colour mask only when
it is bound again: drawstate.apply re-binds)."""

from __future__ import annotations

import numpy as np
from shaderplay.meshes import get_mesh

from tests.test_geometry_effects import frame_for


def test_masked_draw_writes_depth_only(session) -> None:
    fr = frame_for(session, "silhouette", get_mesh("sphere"))
    fr.clear(color=(0.0, 0.0, 0.0, 0.0))
    fr.draw_mesh("base", color_mask=(False, False, False, False))
    assert not fr.read().any(), "a fully masked draw wrote colour"
    # its depth is there: the same mesh drawn again with depth_func '<' is rejected everywhere
    fr.draw_mesh("base", depth_func="<")
    assert not fr.read().any(), "the masked draw wrote no depth"
    fr.draw_mesh("base", depth_func="<=")
    img = fr.read()
    assert (img[..., 3] == 1.0).mean() > 0.3, "the mask leaked into the next draw"
    assert np.isfinite(img).all()
