"""Per-sample reference computations of the gust analysis (the oracles of the gust tests).

:mod:`fuzzywing.analysis.gust` computes a batch together, from stacked eigen-decompositions of
the state matrices. These are the per-sample formulations it once had beside that path, kept
here so that the tests compare two independent routes through the same model:

* the discrete gust of one sample: its delay groups by ``numpy.unique``, its own time grid, the
  first-order-hold matrices from one matrix exponential of the augmented matrix
  (:func:`~fuzzywing.analysis._numerics.expm_small`) and the recursion by ``lfilter`` on the
  eigen-coordinates of the step matrix (:func:`~fuzzywing.analysis._numerics.linear_recursion`),
  or the plain state recursion where the step matrix is not safely diagonalizable;
* the frequency response of one sample: a linear solve ``(i omega I - A) s = B f_g`` at every
  frequency, and ``A_bar`` by ``numpy.trapezoid``.

Also helpers of those tests: a spy on the inputs :func:`gust_of_model` passes to the two
approaches, small random gust models and one sample of a model. Imported by the test modules of
this folder as ``from reference_gust import ...`` (pytest's default ``prepend`` import mode puts
the folder on ``sys.path``).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any
from unittest import mock

import numpy as np

from fuzzywing.analysis._numerics import expm_small, linear_recursion
from fuzzywing.analysis.gust import (
    GustModel,
    gust_model,
    isa,
    one_minus_cosine_gust,
    von_karman_psd,
)
from fuzzywing.units import ureg

#: Tables 1 and 3: gust altitude [m] and forward velocity [m/s].
ALT = ureg.Quantity(24993.6, "ft").to("m").magnitude
SPEED = ureg.Quantity(508, "ft/s").to("m/s").magnitude


def delay_groups(model: GustModel, s: int) -> tuple[np.ndarray, np.ndarray]:
    """Distinct gust delays of sample ``s`` (G,) [s] and the summed gust weights (nx, G)."""
    delays, inverse = np.unique(model.delay[s], return_inverse=True)
    weights = np.zeros((model.n_x, delays.size))
    np.add.at(weights.T, inverse, model.gust_weights[s].T)
    return delays, weights


def foh_response(a: np.ndarray, bmat: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    """States (ns, k) of ``s' = A s + B u`` from rest for ``u`` (m, k) linear between samples.

    The first-order-hold discretization from one matrix exponential of the augmented matrix
    ``[[A, B, 0], [0, 0, I/dt], [0, 0, 0]] dt``; the recursion per eigenvalue of ``A_d`` with
    ``lfilter``, or the plain recursion ``s_{k+1} = A_d s_k + ...`` when ``A_d`` is (nearly)
    defective.
    """
    ns, m = a.shape[0], bmat.shape[1]
    big = np.zeros((ns + 2 * m, ns + 2 * m))
    big[:ns, :ns] = a * dt
    big[:ns, ns:ns + m] = bmat * dt
    big[ns:ns + m, ns + m:] = np.eye(m)
    e = expm_small(big)
    ad = e[:ns, :ns]
    g1 = e[:ns, ns:ns + m]
    g2 = e[:ns, ns + m:]
    # s_{k+1} = Ad s_k + (G1 - G2) u_k + G2 u_{k+1}
    out = linear_recursion(ad, g1 - g2, g2, u)
    if out is None:
        out = np.zeros((ns, u.shape[1]))
        drive = (g1 - g2) @ u[:, :-1] + g2 @ u[:, 1:]
        for i in range(u.shape[1] - 1):
            out[:, i + 1] = ad @ out[:, i] + drive[:, i]
    return out


def time_grid(model: GustModel, s: int, *, speed: float, gust_length: float) -> np.ndarray:
    """The default output times (k,) [s] of sample ``s``: the rule the production documents.

    The gust crossing the wing plus three periods of the first mode, in steps of 1/60 of the
    highest mode's period or 1/200 of the gust's passage, whichever is shorter.
    """
    om = np.asarray(model.omega[s], dtype=float)
    duration = gust_length / speed + model.delay[s].max() + 3.0 * 2.0 * np.pi / om.min()
    step = min(2.0 * np.pi / om.max() / 60.0, gust_length / speed / 200.0)
    count = int(np.ceil(duration / step)) + 1
    return duration / (count - 1) * np.arange(count)


def discrete_gust(model: GustModel, s: int, *, speed: float, u_max: float, gust_length: float,
                  t: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Times (k,) [s] and generalized coordinates (nx, k) of sample ``s`` in a 1-cosine gust.

    On the times ``t`` (evenly spaced from 0) or by default on :func:`time_grid`.
    """
    if t is None:
        t = time_grid(model, s, speed=speed, gust_length=gust_length)
    delays, weights = delay_groups(model, s)
    wg = one_minus_cosine_gust(speed * (t[None, :] - delays[:, None]), u_max, gust_length)
    states = foh_response(model.a[s], model.b[s], weights @ wg, float(t[1] - t[0]))
    return t, states[:model.n_x]


def frequency_response(model: GustModel, s: int, omega: np.ndarray,
                       stress_coeff: np.ndarray) -> np.ndarray:
    """Stress per unit gust velocity (S, m) [Pa s/m] of sample ``s`` by a solve per frequency.

    ``stress_coeff`` (S, n) [Pa] are the signed stresses per unit modal coordinate of the
    sample; a unit gust at the first strip reaches the points as ``exp(-i omega tau_p)``.
    """
    delays, weights = delay_groups(model, s)
    phase = np.exp(-1j * np.outer(omega, delays))  # (m, G)
    rhs = (phase @ weights.T) @ model.b[s].T  # (m, ns)
    ns = model.a.shape[1]
    lhs = 1j * omega[:, None, None] * np.eye(ns)[None] - model.a[s][None]
    states = np.linalg.solve(lhs, rhs[:, :, None])[:, :, 0]
    q = states[:, int(model.rigid_body):model.n_x]  # (m, n)
    return np.atleast_2d(stress_coeff) @ q.T


def a_bar(omega: np.ndarray, response: np.ndarray, *, scale: float, speed: float) -> float:
    """RMS stress per unit RMS gust velocity [Pa s/m] of a response (S, m) on ``omega`` (m,).

    The band ``[0, omega_0]`` taken with the response and spectrum of ``omega_0``.
    """
    om = np.concatenate([[0.0], omega])
    h = np.concatenate([response[:, :1], response], axis=1)
    integrand = np.abs(h) ** 2 * von_karman_psd(om, scale, speed)
    return float(np.sqrt(np.trapezoid(integrand, om, axis=1)).max())


@contextmanager
def spy_on_gust_inputs() -> Iterator[dict[str, tuple[GustModel, dict[str, Any]]]]:
    """Record the model and keywords :func:`gust_of_model` passes to the two approaches.

    Yields a dict filled by the calls: ``"discrete"`` and ``"psd"`` map to ``(model, kwargs)``.
    """
    from fuzzywing.analysis.gust import analysis

    seen: dict[str, tuple[GustModel, dict[str, Any]]] = {}

    def spy(name: str, plain: Any) -> Any:
        def call(model: GustModel, **kwargs: Any) -> Any:
            seen[name] = (model, kwargs)
            return plain(model, **kwargs)
        return call

    with mock.patch.object(analysis, "discrete_gust_response",
                           spy("discrete", analysis.discrete_gust_response)), \
            mock.patch.object(analysis, "psd_gust_response",
                              spy("psd", analysis.psd_gust_response)):
        yield seen


def scalar(kwargs: Mapping[str, Any], key: str, s: int) -> float:
    """Sample ``s`` of a scalar keyword (a number or a (B,) array) [SI]."""
    value = np.asarray(kwargs[key], dtype=float)
    return float(value if value.ndim == 0 else value[s if value.size > 1 else 0])


def random_gust_model(b: int, seed: int, *, damping: float | np.ndarray = 0.0,
                      aero: str = "unsteady") -> GustModel:
    """A small two-mode gust model with a free plunge, ``b`` samples of distinct data.

    Six points at random positions, areas and mode values; speed, frequencies, mass and
    couplings varied per sample (seeded).
    """
    rng = np.random.default_rng(seed)
    pts = 6
    rho, a = isa(ALT)
    return gust_model(density=rho, speed=SPEED * (1 + 0.05 * rng.uniform(-1, 1, b)),
                      mach=SPEED / a, area=rng.uniform(0.5, 1.5, (b, pts)),
                      x=rng.uniform(0, 2, (b, pts)), y=rng.uniform(0, 5, (b, pts)),
                      w_shapes=rng.normal(size=(b, pts, 2)) * 0.1,
                      wx_shapes=rng.normal(size=(b, pts, 2)) * 0.01,
                      omega=np.array([20.0, 70.0]) * (1 + 0.1 * rng.uniform(-1, 1, (b, 1))),
                      chord=2.0, mass=500.0 * (1 + 0.1 * rng.uniform(-1, 1, b)),
                      coupling=rng.uniform(0.5, 1.0, (b, 2)), damping=damping, aero=aero)


def sample_of(model: GustModel, s: int) -> GustModel:
    """Sample ``s`` of a gust model as a model of one sample."""
    import dataclasses

    part = slice(s, s + 1)
    return dataclasses.replace(model, a=model.a[part], b=model.b[part],
                               gust_weights=model.gust_weights[part], delay=model.delay[part],
                               omega=model.omega[part])
