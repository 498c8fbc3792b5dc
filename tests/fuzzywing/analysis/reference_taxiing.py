"""Reference oracles of the taxi run, one sample at a time (not production code).

The production taxi run (:mod:`fuzzywing.analysis.taxiing`) solves the locked linear system for
the whole batch at once, jumping over chunks of steps with bounds and stepping only where the
bounds leave the answer open. This module keeps the per-design solution it replaced, as the
check it is compared against:

* :func:`locked_solution`: the trapezoidal rule of one sample's locked system, diagonalized and
  run by ``scipy.signal.lfilter`` per eigen-coordinate over every step
  (:func:`fuzzywing.analysis._numerics.linear_recursion`), with the accelerations of the
  equations of motion;
* :func:`reference_taxi`: every sample assembled alone (a batch of one: its own duration and
  steps), the locked solution kept where its oleo forces stay within the friction limits and its
  tire forces non-negative, the production step-by-step nonlinear integration elsewhere (that is
  physics, not a twin; it is tested on its own), and the maximum stress and tire forces over
  every step of the full histories.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.analysis._dynamics import batch_size, stress_history
from fuzzywing.analysis._numerics import linear_recursion
from fuzzywing.analysis.taxiing import GearData
from fuzzywing.analysis.taxiing.stepwise import stepwise_run
from fuzzywing.analysis.taxiing.system import TaxiSystem, assemble, trapezoid

#: Relative slack of the friction and contact checks (the production value, by its meaning:
#: rounding of the locked solution).
CHECK_TOL = 1e-9
#: Time samples per stress evaluation.
STRESS_CHUNK = 2000


def locked_solution(system: TaxiSystem, r: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """States and accelerations (n_a, k) of the locked system of a batch of one over ``r``.

    ``r`` (2, k) is the runway [m] under the main and nose gear at the steps; ``None`` when the
    step matrix is not safely diagonalizable.
    """
    m_l = system.ma[0] + np.einsum("i,in,im->nm", system.mg[0], system.c[0], system.c[0])
    k_l = system.ka[0] + np.einsum("i,in,im->nm", system.kt[0], system.c[0], system.c[0])
    inp = (system.c[0] * system.kt[0][:, None]).T  # tire spring forces k_i r_i at the gears
    ad, bh, _ = trapezoid(m_l, system.ca[0], k_l, inp, system.h)
    s = linear_recursion(ad, bh, bh, r)
    if s is None:
        return None
    na = system.na
    x, xd = s[:na], s[na:]
    minv = np.linalg.inv(m_l)
    acc = (minv @ inp) @ r - (minv @ system.ca[0]) @ xd - (minv @ k_l) @ x
    return x, acc


@dataclass
class Reference:
    """Per-sample reference histories (each over its own ``steps[i] + 1`` times)."""

    steps: np.ndarray
    x: list[np.ndarray]
    tire: list[np.ndarray]
    oleo: list[np.ndarray]
    max_stress: np.ndarray
    max_tire_force: np.ndarray
    locked: np.ndarray
    stepped: np.ndarray


#: Per-mode arguments: batched when 2-D (a 1-D one is shared by the samples).
MODAL = ("omega", "coupling", "gear_shape")
#: The fields of a gear.
GEAR_FIELDS = ("mass", "tire_stiffness", "static_force", "friction")


def _batched(key: str, value: Any) -> bool:
    return isinstance(value, (np.ndarray, list, tuple)) and \
        np.ndim(value) >= (2 if key in MODAL else 1)


def _sample(key: str, value: Any, i: int) -> Any:
    """Sample ``i`` of the argument ``key`` (scalars, shared and other values as they are)."""
    if isinstance(value, GearData):
        return GearData(*(_sample(f, getattr(value, f), i) for f in GEAR_FIELDS))
    if _batched(key, value) and np.shape(value)[0] > 1:
        return np.asarray(value, dtype=float)[i:i + 1]
    return value


def reference_taxi(*, profile: Any, stress: Any = None, method: str = "auto",
                   profile_length: float | None = None, **kw: Any) -> Reference:
    """The taxi run of every sample alone (arguments of ``taxi_response``; see the module notes).

    ``stress`` is evaluated once for the whole batch (a structural model's recovery takes the
    batch), on the modal histories padded with zero states after each sample's own end.
    """
    b = batch_size(*(v for k, v in kw.items() if _batched(k, v)),
                   *(getattr(g, f) for g in kw.values() if isinstance(g, GearData)
                     for f in GEAR_FIELDS))
    length = profile_length if profile_length is not None else getattr(profile, "length", None)
    steps = np.zeros(b, dtype=int)
    xs, tires, oleos = [], [], []
    locked = np.zeros(b, dtype=bool)
    stepped = np.zeros(b, dtype=bool)
    for i in range(b):
        system = assemble(profile_length=length, **{k: _sample(k, v, i) for k, v in kw.items()})
        steps[i] = system.steps[0]
        t = system.h * np.arange(steps[i] + 1)
        x_nose = system.v[0] * t
        r = np.stack([profile(x_nose - system.dist[0]), profile(x_nose)])
        sol = None if method == "stepwise" else locked_solution(system, r)
        if sol is not None:
            x, acc = sol
            ft = system.kt[0][:, None] * (r - system.c[0] @ x)
            fo = system.mg[0][:, None] * (system.c[0] @ acc) - ft
            tire = system.t0[0][:, None] + ft
            ok = bool(np.all(np.abs(fo) <= system.fr[0][:, None] * (1 + CHECK_TOL) + CHECK_TOL)
                      and np.all(tire >= -CHECK_TOL * system.t0[0][:, None]))
            if ok or method == "linear":
                xs.append(x), tires.append(tire), oleos.append(fo)
                locked[i] = ok
                continue
        run = stepwise_run(system, 0, r)
        xs.append(run.x), tires.append(run.tire), oleos.append(run.oleo)
        locked[i], stepped[i] = run.locked, True
    iq = 1 + int(kw.get("pitch_inertia") is not None)
    n = xs[0].shape[0] - iq
    peak = np.zeros(b)
    if stress is not None and n > 0:
        q = np.zeros((b, n, int(steps.max()) + 1))
        for i, x in enumerate(xs):
            q[i, :, :x.shape[1]] = x[iq:]
        # in time chunks (bounds the structural model's work array)
        sig = np.concatenate([stress_history(stress, q[:, :, j:j + STRESS_CHUNK])
                              for j in range(0, q.shape[2], STRESS_CHUNK)], axis=1)
        peak = np.array([sig[i, :steps[i] + 1].max() for i in range(b)])
    return Reference(steps=steps, x=xs, tire=tires, oleo=oleos, max_stress=peak,
                     max_tire_force=np.array([tire.max(axis=1) for tire in tires]),
                     locked=locked, stepped=stepped)
