"""The discrete 1-cosine gust: time histories of the gust model, exact for the sampled input."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzywing.analysis._dynamics import StressRecovery, batch_param, stress_history
from fuzzywing.analysis._numerics import max_stress
from fuzzywing.analysis.gust.hold import _hold_response
from fuzzywing.analysis.gust.model import GustModel, _delay_groups, _stacked_eig
from fuzzywing.exceptions import DomainError

__all__ = ["GustResult", "discrete_gust_response", "one_minus_cosine_gust"]

#: Time samples per call of the stress recovery on the discrete gust's history.
_STRESS_CHUNK = 64
#: Default output steps per period of the highest mode and per passage of the gust; the step
#: is the shorter (converged to 1e-4 against 20,000 steps, docs/loads.md).
_STEPS_PER_PERIOD = 60.0
_STEPS_PER_PASSAGE = 200.0
#: Periods of the first mode simulated after the gust has crossed the wing (the plunge and lag
#: states relax without oscillating).
_PERIODS_AFTER = 3.0


@dataclass(frozen=True)
class GustResult:
    """Time histories of a discrete-gust encounter (batch axis first, SI units).

    Attributes
    ----------
    t : ndarray (B, k)
        Times [s] (the gust front reaches the first strip at 0). Each sample has its own
        step and duration; a sample's grid shorter than the batch's longest continues
        evenly, with zero states beyond its own duration.
    gust_velocity : ndarray (B, k)
        Gust velocity at the first strip [m/s].
    plunge : ndarray (B, k)
        Rigid plunge [m] (0 for a clamped wing).
    modal : ndarray (B, n, k)
        Modal coordinates [kg^(1/2) m].
    stress : ndarray (B, k) or None
        Stress magnitude [Pa] (``None`` without ``keep_stress``).
    max_stress : ndarray (B,)
        Its maximum over time [Pa].

    """

    t: np.ndarray
    gust_velocity: np.ndarray
    plunge: np.ndarray
    modal: np.ndarray
    stress: np.ndarray | None
    max_stress: np.ndarray


#: Most time steps of one sample's discrete gust. The examples take a few thousand; the limit
#: keeps a design far outside its bounds (a very stiff or very slender wing) from asking for
#: tens of GiB of history before anything is computed.
MAX_GUST_STEPS = 2_000_000


def one_minus_cosine_gust(s: np.ndarray, u_max: np.ndarray | float, length: np.ndarray | float
                          ) -> np.ndarray:
    """Gust velocity ``(U/2)(1 - cos(2 pi s / L_g))`` [m/s] for ``0 <= s <= L_g``, else 0.

    Parameters
    ----------
    s : ndarray
        Distance the gust front has travelled past the point [m].
    u_max : float or ndarray
        Maximum gust velocity ``U`` [m/s] (broadcast against ``s``).
    length : float or ndarray
        Gust length ``L_g`` [m].

    """
    s = np.asarray(s, dtype=float)
    inside = (s >= 0.0) & (s <= length)
    return np.where(inside, 0.5 * u_max * (1.0 - np.cos(2.0 * np.pi * s / length)), 0.0)


def discrete_gust_response(model: GustModel, *, speed: float | np.ndarray,
                           u_max: float | np.ndarray, gust_length: float | np.ndarray,
                           stress: StressRecovery | None = None, duration: float | None = None,
                           n_out: int | None = None, keep_stress: bool = True) -> GustResult:
    """Response to a discrete 1-cosine gust, exact for the sampled (piecewise-linear) input.

    The gust force of each group of points with one arrival delay is summed into the input
    and the model integrated by the first-order hold (:mod:`~fuzzywing.analysis.gust.hold`)
    for the whole batch at once; a batch of one takes the same steps.

    Parameters
    ----------
    model : GustModel
        From :func:`~fuzzywing.analysis.gust.model.gust_model`.
    speed : float or ndarray (B,)
        Flight speed [m/s].
    u_max : float or ndarray (B,)
        Maximum gust velocity [m/s] (upward positive).
    gust_length : float or ndarray (B,)
        Gust length ``L_g`` [m], > 0.
    stress : StressRecovery, optional
        Stress recovery of the modal coordinates.
    duration : float, optional
        Simulated time [s]; default: the gust crossing the wing plus three periods of the
        first mode.
    n_out : int, optional
        Output samples (also the hold steps of the input); default: a step of 1/60 of the
        highest mode's period and 1/200 of the gust's passage, whichever is shorter.
    keep_stress : bool
        Return the stress history; if false (and ``stress`` is a callable), only its maximum
        is found, exactly, by the bounded search of
        :func:`~fuzzywing.analysis._numerics.max_stress`, and ``stress`` is ``None``.

    """
    b = model.a.shape[0]
    v = batch_param("speed", speed, b, positive=True)
    um = batch_param("u_max", u_max, b)
    lg = batch_param("gust_length", gust_length, b, positive=True)
    # each sample's own time grid, from its own data only: a sample's result does not depend on
    # the other samples of its batch (the batch runs to the longest grid; the states of a
    # sample beyond its own grid are set to zero)
    om = np.asarray(model.omega, dtype=float).reshape(b, -1)
    if duration is None:
        dur = (lg / v + model.delay.max(axis=1)
               + _PERIODS_AFTER * 2.0 * np.pi / om.min(axis=1))
    else:
        dur = np.full(b, batch_param("duration", duration, 1, positive=True)[0])
    if n_out is None:
        step = np.minimum(2.0 * np.pi / om.max(axis=1) / _STEPS_PER_PERIOD,
                          lg / v / _STEPS_PER_PASSAGE)
        counts = np.ceil(dur / step).astype(int) + 1
    else:
        counts = np.full(b, int(n_out))
    if np.any(counts < 3):
        raise DomainError("n_out must be at least 3", quantity="n_out")
    if np.any(counts > MAX_GUST_STEPS):
        k = int(np.argmax(counts))
        raise DomainError(f"the discrete gust of sample {k} needs {int(counts[k]):,} time steps "
                          f"(its highest mode, {float(om[k].max()):.4g} rad/s, against a "
                          f"gust passage of {float(lg[k] / v[k]):.4g} s), more than the limit "
                          f"of {MAX_GUST_STEPS:,}: the design or data lie far outside the "
                          f"model's range", quantity="gust")
    dt = dur / (counts - 1)
    n_out = int(counts.max())
    t = dt[:, None] * np.arange(n_out)[None, :]  # (B, k)
    nx = model.n_x
    tau, wts = _delay_groups(model)
    # the gust force, one delay group after the other: a sample's padded groups (weight 0)
    # come last and add exact zeros
    force = np.empty((b, nx, n_out))
    wg_first = None
    for g in range(tau.shape[1]):
        wg = one_minus_cosine_gust(v[:, None] * (t - tau[:, g, None]), um[:, None], lg[:, None])
        if g:
            force += wts[:, :, g, None] * wg[:, None, :]
        else:
            np.multiply(wts[:, :, 0, None], wg[:, None, :], out=force)
            wg_first = wg
    x_out = _hold_response(model.a, model.b, force, dt, rows=nx, eig=_stacked_eig(model))
    np.copyto(x_out, 0.0, where=np.arange(n_out)[None, None, :] >= counts[:, None, None])
    rigid = model.rigid_body
    q = x_out[:, int(rigid):, :]
    sig: np.ndarray | None
    if stress is None:
        sig = np.zeros((b, n_out))
        peak = sig.max(axis=1)
    elif not keep_stress and callable(stress):
        sig, peak = None, max_stress(stress, q)
    else:  # in time chunks: the structural model's work arrays stay small for large batches
        sig = np.concatenate([stress_history(stress, q[:, :, i:i + _STRESS_CHUNK])
                              for i in range(0, n_out, _STRESS_CHUNK)], axis=1)
        peak = sig.max(axis=1)
    if wg_first is None or np.any(tau[:, 0] != 0.0):
        # the first group is not the first strip's (delays not measured from the first point)
        wg_first = one_minus_cosine_gust(v[:, None] * t, um[:, None], lg[:, None])
    return GustResult(t=t, gust_velocity=wg_first,
                      plunge=x_out[:, 0, :] if rigid else np.zeros((b, n_out)), modal=q,
                      stress=sig, max_stress=peak)
