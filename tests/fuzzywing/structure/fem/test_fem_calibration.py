"""The one calibrated dimension of the reconstructed Example 2 wing: the structural depth ratio.

The paper's Figure 2 (the idealization) is missing, so the depth of the box is not known. The
problem file's ``geometry.depth_ratio`` was chosen so that the geometric mean of the first two
natural frequencies at Table 4's initial design equals that of Table 4's interval midpoints:
omega_1 in [7.4455, 7.4696], omega_2 in [22.3271, 22.3514] rad/s (docs/example2.md).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzywing.structure import build_model

OMEGA_1 = 0.5 * (7.4455 + 7.4696)  # Table 4, initial design [rad/s]
OMEGA_2 = 0.5 * (22.3271 + 22.3514)  # Table 4, initial design [rad/s]


def _omega(problem, **geometry):
    params = dict(problem.params)
    for k, v in geometry.items():
        params[f"geometry.{k}"] = dataclasses.replace(params[f"geometry.{k}"], value=v)
    p = dataclasses.replace(problem, params=params)
    return build_model(p, p.design.x0[None], p.nominal()).modes(2).omega[0]


def test_calibrated_depth_reproduces_the_mean_frequency(example2):
    om = _omega(example2)
    # rounding of the depth ratio to 3 significant digits: < 0.3 % in the frequencies
    assert np.sqrt(om[0] * om[1]) == pytest.approx(np.sqrt(OMEGA_1 * OMEGA_2), rel=3e-3)
    # the two frequencies separately: what one free dimension can match
    assert om[0] == pytest.approx(OMEGA_1, rel=0.06)
    assert om[1] == pytest.approx(OMEGA_2, rel=0.06)


def test_frequencies_are_nearly_proportional_to_the_depth(example2):
    # why one dimension calibrates both: the bending stiffness goes as depth^2 while the mass is
    # mostly fuel and engines, so omega ~ depth; the ratio omega_2/omega_1 is the planform's
    d = example2.value("geometry.depth_ratio")
    a, b = _omega(example2), _omega(example2, depth_ratio=1.2 * d)
    np.testing.assert_allclose(b / a, 1.2, rtol=0.03)
    assert b[1] / b[0] == pytest.approx(a[1] / a[0], rel=0.01)
