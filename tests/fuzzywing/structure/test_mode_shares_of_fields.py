"""Heave and twist shares of fields whose split is known: a plunge of every strip is all heave,
a rotation of every strip about its own mass centre all twist, no motion gives nothing, and
none of them divides 0 by 0 on the way (beam and FE wing, sample by sample)."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.structure.beam import BeamWing
from fuzzywing.structure.fem import FEWing, Layout, Planform
from fuzzywing.structure.fem.mesh import DOF_W, DOF_WMID


def test_beam_shares_of_no_motion_are_zero():
    m = BeamWing(2.0, 0.3, np.array([10.0, 12.0]), 70e9, 27e9, 2700.0, 0.1, n_elements=4)
    shapes = np.zeros((2, m.n_dof, 2))
    shapes[1, 0, 1] = 1.0  # one moving DOF in one column of one sample
    with np.errstate(all="raise"):
        sh = m.mode_shares(shapes)
    np.testing.assert_array_equal(sh.heave, [[0.0, 0.0], [0.0, 1.0]])
    np.testing.assert_array_equal(sh.twist, [[0.0, 0.0], [0.0, 0.0]])


def _swept():
    pf = Planform([0.0, 10.0], [0.0, 6.0], [0.0, 10.0], [9.0, 10.0])
    return Layout(pf, [0.0, 0.4, 1.0], [0.0, 0.5, 1.0], [0.0, 1.0], 0.06,
                  engine_span_fraction=0.5, engine_chord_fraction=0.3)


def test_fe_shares_of_plunge_and_of_rotations_about_the_strip_mass_centres():
    w = FEWing(_swept(), [[2e-3, 3e-3, 1e-4]] * 2, 70e9, 2700.0, 0.3, np.array([0.0, 5e3]), 300.0,
               subdivisions=(2, 2))
    m, A = w.mesh, w.assembly
    node = np.where(m.dof_kind == DOF_WMID, m.top_of_mid[np.minimum(m.dof_node, m.n_mid - 1)],
                    m.dof_node)
    row = node // m.xi.size
    transverse = np.isin(m.dof_kind, [DOF_W, DOF_WMID])
    shapes = np.zeros((2, w.n_dof, 3))
    for b in range(2):
        # the mass centre of every grid row of this sample (its engine moves it)
        mass, strip, x = w.node_masses(b), A.node_strip, A.node_x
        xbar = np.array([(mass[strip == s] * x[strip == s]).sum() / mass[strip == s].sum()
                         for s in range(m.eta.size)])
        shapes[b, :, 0] = np.where(transverse, 1.0, 0.0)  # plunge (the root row is clamped)
        shapes[b, :, 1] = np.where(transverse, 1e-2 * (m.x[node] - xbar[row]), 0.0)
    with np.errstate(all="raise"):
        sh = w.mode_shares(shapes)
    np.testing.assert_allclose(sh.heave[:, 0], 1.0, rtol=1e-12)
    np.testing.assert_allclose(sh.twist[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(sh.heave[:, 1], 0.0, atol=1e-12)
    np.testing.assert_allclose(sh.twist[:, 1], 1.0, rtol=1e-12)
    np.testing.assert_array_equal(sh.heave[:, 2], 0.0)
    np.testing.assert_array_equal(sh.twist[:, 2], 0.0)
    # the engine's mass moves the second sample's mass centres: its rotation about the
    # first sample's centres is not pure twist (parallel-axis theorem)
    cross = np.stack([shapes[0, :, 1:2]] * 2)
    sh2 = w.mode_shares(cross)
    assert sh2.twist[0, 0] == pytest.approx(1.0, rel=1e-12) and sh2.twist[1, 0] < 1.0 - 1e-6
    assert w.node_masses(1).sum() == pytest.approx(w.node_masses(0).sum() + 5e3, rel=1e-12)
