"""Two models of one object: an FE uniform box wing against the beam model of the same wing.

The beam (:class:`fuzzywing.structure.beam.BeamWing`, Euler-Bernoulli bending, St-Venant torsion)
is given the box's section properties: ``EI`` of the covers and caps at half the depth,
``GJ`` by Bredt for the single-cell box (covers and the two edge webs), the FE wing's mass per
length and polar mass moment, and the same parabolic-arc section for the aerodynamics.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzywing.analysis.flutter import AeroelasticSystem, find_flutter
from fuzzywing.structure.base import ModalResult
from fuzzywing.structure.beam import BeamWing
from fuzzywing.structure.fem import FEWing, Layout, Planform

L, C, HR, TAU = 15.0, 2.5, 0.05, 0.03  # semispan, chord [m], depth ratio, thickness ratio
E, NU, RHO = 70e9, 0.3, 2700.0
T, TW, A = 0.003, 0.003, 1e-4
RHO_AIR, A_AIR = 0.5489, 308.0  # air near 25,000 ft [kg/m^3, m/s]; any air serves a comparison


@pytest.fixture(scope="module")
def pair():
    lay = Layout(Planform([0, L], [0, 0], [0, L], [C, C]), [0.0, 1.0], np.linspace(0, 1, 10),
                 [0.0, 1.0], HR, thickness_ratio=TAU)
    fe = FEWing(lay, [T, TW, A], E, RHO, NU, 0.0, 0.0, subdivisions=(2, 4))
    G = E / (2 * (1 + NU))
    h = HR * C
    EI = E * (2 * T * C * (h / 2) ** 2 + 4 * A * (h / 2) ** 2)
    J = 4 * (C * h) ** 2 / (2 * C / T + 2 * h / TW)  # Bredt, single cell
    mesh, M = fe.mesh, fe.mass_sparse()
    k, nd = mesh.dof_kind, mesh.dof_node
    pitch = np.zeros(fe.n_dof)  # rigid pitch about mid-chord: u = z, w = -(x - C/2)
    pitch[k == 0] = mesh.z[nd[k == 0]]
    pitch[k == 2] = -(mesh.x[nd[k == 2]] - C / 2)
    pitch[k == 3] = -(mesh.x[mesh.top_of_mid][nd[k == 3]] - C / 2)
    heave = fe.rigid_vector
    m = fe.structural_mass[0] / L
    ip = m * (pitch @ M @ pitch) / (heave @ M @ heave)
    beam = BeamWing(C, TAU * C, L, E, G, RHO, 0.075)
    beam.bending_stiffness = np.array([EI])
    beam.torsion_stiffness = np.array([G * J])
    beam.mass_per_length = np.array([m])
    beam.polar_mass_per_length = np.array([ip])
    s = beam.surface
    beam.surface = dataclasses.replace(s, thickness_slope=2 * TAU * (1 - 2 * s.x / s.chord))
    return fe, beam


def _torsion_index(model, modal):
    w, wx = model.point_displacement(modal.shapes)
    ratio = np.sqrt((wx[0] ** 2).mean(0)) * C / np.sqrt((w[0] ** 2).mean(0))
    return int(np.argmax(ratio))


def test_first_bending_and_torsion_frequencies_agree(pair):
    fe, beam = pair
    mf, mb = fe.modes(4), beam.modes(4)
    tf, tb = _torsion_index(fe, mf), _torsion_index(beam, mb)
    assert mb.labels[tb] == "torsion 1" and mb.labels[0] == "bending 1"
    assert mf.omega[0, 0] == pytest.approx(mb.omega[0, 0], rel=0.05)
    assert mf.omega[0, tf] == pytest.approx(mb.omega[0, tb], rel=0.05)


def test_bending_torsion_flutter_mach_agrees(pair):
    # flutter of the first bending and first torsion modes (the second bending mode of the box
    # is 7 % lower in the FE model, shear lag in the wide covers, which the beam cannot show;
    # with it in the modal basis the two flutter solutions differ; docs/example2.md)
    res = []
    for model in pair:
        modal = model.modes(4)
        sel = [0, _torsion_index(model, modal)]
        sub = ModalResult(modal.omega[:, sel], modal.shapes[:, :, sel])
        system = AeroelasticSystem.from_model(model, sub, np.array([RHO_AIR]),
                                              np.array([A_AIR]), order=2, gamma=1.4)
        r = find_flutter(system, mach_min=1.0, mach_max=30.0)
        assert r.found[0]
        res.append(float(r.mach[0]))
    assert res[0] == pytest.approx(res[1], rel=0.10)
