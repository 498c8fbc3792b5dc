"""Containers of the FE wing's matrices and the limits of its accessors: grouped matrices keep
their shape, the dense matrices are the sparse ones per sample, node masses default to the first
sample, an assembly made without the optional parts says so, and the tip station's rounding
allowance is inclusive."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp
from conftest import box_layout

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.fem import FEWing
from fuzzywing.structure.fem.assembly import _grouped


def _wing():
    x = [[2e-3, 3e-3, 1e-4], [3e-3, 2e-3, 2e-4]]
    return FEWing(box_layout(), x, 70e9, 2700.0, 0.3, np.array([0.0, 800.0]), 300.0,
                  subdivisions=(1, 1))


def test_grouped_matrices_keep_their_shape_beyond_the_pattern():
    rng = np.random.default_rng(9)
    # entries only in the first 4 rows and 6 columns of a 6 x 9 shape
    mats = [sp.csr_matrix(sp.bmat([[sp.random(4, 6, density=0.4, random_state=rng), None],
                                   [None, sp.csr_matrix((2, 3))]])) for _ in range(2)]
    g = _grouped(mats)
    for i, mat in enumerate(mats):
        assert g.group(i).shape == (6, 9)
        np.testing.assert_array_equal(g.group(i).toarray(), mat.toarray())
    assert g.combine(np.array([1.0, 2.0])).shape == (6, 9)


def test_dense_matrices_are_the_sparse_ones_per_sample():
    w = _wing()
    K, M = w.stiffness_matrix(), w.mass_matrix()
    assert K.shape == M.shape == (2, w.n_dof, w.n_dof)
    for b in range(2):
        np.testing.assert_array_equal(K[b], w.stiffness_sparse(b).toarray())
        np.testing.assert_array_equal(M[b], w.mass_sparse(b).toarray())
    assert np.abs(M[1] - M[0]).max() > 0.0


def test_node_masses_and_missing_parts():
    w = _wing()
    np.testing.assert_array_equal(w.node_masses(), w.node_masses(0))
    assert w.node_masses(1).sum() == pytest.approx(w.node_masses(0).sum() + 800.0
                                                   + 2700.0 * (w.assembly.volume @ (
                                                       w.x[1] - w.x[0])), rel=1e-12)
    bare = _wing()
    bare.assembly = dataclasses.replace(bare.assembly, node_mass=None, strain_energy=None)
    with pytest.raises(DomainError) as info:
        bare.node_masses()
    assert str(info.value) == "the assembly has no node masses"
    assert info.value.quantity == "modes"
    with pytest.raises(DomainError) as info:
        bare.stiffness_energy()
    assert str(info.value) == "the assembly has no strain-energy form"
    assert info.value.quantity == "stiffness"


def test_tip_allowance_is_inclusive():
    w = _wing()
    b = w.mesh.layout.planform.semispan
    np.testing.assert_array_equal(w.station_vector(b * (1 + 1e-12)), w.station_vector(b))
