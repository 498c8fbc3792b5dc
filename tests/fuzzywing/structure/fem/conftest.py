"""Shared fixtures of the FE-wing tests: the built-in Example 2 problem and a box wing."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing
from fuzzywing.structure.fem import Layout, Planform


@pytest.fixture(scope="module")
def example2():
    return fuzzywing.load_problem("example2")


def box_layout(semispan: float = 20.0, chord: float = 2.0, depth_ratio: float = 0.1,
               n_ribs: int = 11) -> Layout:
    """A slender rectangular box: three spars, equally spaced ribs, one skin region."""
    return Layout(Planform([0.0, semispan], [0.0, 0.0], [0.0, semispan], [chord, chord]),
                  [0.0, 0.5, 1.0], np.linspace(0.0, 1.0, n_ribs), [0.0, 1.0], depth_ratio)


@pytest.fixture(scope="module")
def box():
    return box_layout()
