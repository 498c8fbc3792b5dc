"""The batched finite-difference NLP: derivatives against closed forms, bounds respected."""

import numpy as np
import pytest

from fuzzywing.study.nlp import BatchedNLP


def _quadratic(Z):
    # f = z0^2 + 3 z0 z1, g = [z0 + z1^2 - 2]
    f = Z[:, 0] ** 2 + 3 * Z[:, 0] * Z[:, 1]
    g = (Z[:, 0] + Z[:, 1] ** 2 - 2.0)[:, None]
    return f, g


def test_gradient_and_jacobian_match_closed_form():
    nlp = BatchedNLP(_quadratic, np.array([-5.0, -5.0]), np.array([5.0, 5.0]))
    z = np.array([0.7, -1.3])
    grad = nlp.jac(z)
    np.testing.assert_allclose(grad, [2 * 0.7 + 3 * -1.3, 3 * 0.7], rtol=1e-5)
    np.testing.assert_allclose(nlp.ineq_jac(z), -np.array([[1.0, 2 * -1.3]]), rtol=1e-5)
    # value, gradient and constraints at one point cost one batched call
    assert nlp.n_calls == 1
    assert nlp.fun(z) == pytest.approx(0.49 - 2.73)
    assert nlp.n_calls == 1


def test_steps_stay_inside_the_bounds():
    seen = []

    def f(Z):
        seen.append(Z.copy())
        return _quadratic(Z)

    upper = np.array([1.0, 1.0])
    nlp = BatchedNLP(f, np.zeros(2), upper)
    nlp.jac(upper.copy())
    assert np.all(np.concatenate(seen) <= upper)
    np.testing.assert_allclose(nlp.jac(upper.copy()), [2 + 3, 3], rtol=1e-5)
