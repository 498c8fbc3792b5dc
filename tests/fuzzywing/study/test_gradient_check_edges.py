"""Edges of the gradient check: a refused ``rtol`` names itself, a fixed variable is quiet."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from fuzzywing.exceptions import DomainError
from fuzzywing.study.gradients import check_gradients, ridders_jacobian


@pytest.mark.parametrize("rtol", [0.0, -1e-3, float("nan")])
def test_a_bad_rtol_is_refused_and_named(example1, rtol):
    # check_gradients' docstring: rtol is the relative difference above which an entry is
    # flagged; DomainError's ``quantity`` names the offending input (fuzzywing.exceptions)
    with pytest.raises(DomainError, match=r"rtol must be a positive number, got ") as info:
        check_gradients(example1, rtol=rtol)
    assert info.value.quantity == "rtol"


def test_a_variable_without_room_gives_nan_without_a_warning():
    # ridders_jacobian's docstring: a variable with lower == upper has no derivative to
    # estimate (NaN, error inf); the other variable's derivative is still exact to rounding.
    # Its zero-width quotients (0/0) must not leak numpy's RuntimeWarning to the caller.
    def func(Z):
        return np.column_stack([Z[:, 0] ** 2 + 3.0 * Z[:, 1]])  # d/dz0 = 2 z0 = 1.4

    z = np.array([0.7, 1.0])
    lower, upper = np.array([-2.0, 1.0]), np.array([2.0, 1.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ref = ridders_jacobian(func, z, lower, upper)
    assert ref.value[0, 0] == pytest.approx(1.4, abs=1e-10)
    assert np.isnan(ref.value[0, 1]) and ref.error[0, 1] == np.inf
