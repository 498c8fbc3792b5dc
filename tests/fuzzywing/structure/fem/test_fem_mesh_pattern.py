"""The mesh generator's default level and its checkerboard of cell diagonals."""

from __future__ import annotations

import numpy as np
from conftest import box_layout

from fuzzywing.structure.fem import generate_mesh
from fuzzywing.structure.fem.mesh import BASE_SUBDIVISIONS


def test_default_level_and_alternating_diagonals():
    lay = box_layout(n_ribs=3)  # ribs at 0, 1/2, 1; spars at 0, 1/2, 1; one skin region
    m = generate_mesh(lay)
    assert m.level == 1
    n_span, n_chord = (2 * b for b in BASE_SUBDIVISIONS)  # level 1: twice the level-0 parts
    assert m.eta.size == 2 * n_span + 1 and m.xi.size == 2 * n_chord + 1
    # each cell is split along one diagonal, the other one in the cells beside it: the
    # diagonal of cell (k, l) joins its corners (k, l) and (k+1, l+1) when k + l is even
    nl = m.xi.size
    for t in m.triangles:
        k, l_ = t // nl, t % nl
        k0, l0 = k.min(), l_.min()
        corners = set(zip(k.tolist(), l_.tolist(), strict=True))
        even = (k0 + l0) % 2 == 0
        diagonal = {(k0, l0), (k0 + 1, l0 + 1)} if even else {(k0, l0 + 1), (k0 + 1, l0)}
        assert diagonal <= corners
    assert len(m.triangles) == 2 * (m.eta.size - 1) * (nl - 1)
    np.testing.assert_allclose(m.y.max(), 20.0)
