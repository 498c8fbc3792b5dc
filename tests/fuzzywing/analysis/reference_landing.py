"""A second landing integrator, one sample at a time: the reference of the production path.

``scipy.integrate.solve_ivp`` (adaptive RK45) with events restarts at every contact and
lift-off, so that it never steps across the kink of the tire law, and locates the peak
compression by an event on ``d delta / dt = 0``; in the air the system is linear and unforced
and is advanced exactly by its matrix exponential, a re-contact located by ``brentq``. It shares
no code with :mod:`fuzzywing.analysis.landing` beyond the equations it solves: the mass matrix
of heave, modes and unsprung mass is written out here from the physical data.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.optimize
from scipy.integrate import solve_ivp

G0 = 9.80665  # standard gravity [m/s^2]


def reference_landing(*, mass, sink_velocity, tire_alpha, tire_beta, duration, omega=(),
                      coupling=(), gear_shape=(), unsprung_mass=0.0, lift_factor=1.0,
                      strut_inclination=0.0, damping=0.0, gravity=G0, n_out=601, rtol=1e-10):
    """One landing impact (scalars and (n,) modal data, SI): histories at ``n_out`` times.

    Returns a dict with ``t`` (k,), ``heave`` (k,), ``modal`` (n, k), ``compression`` (k,) [m]
    (negative in the air) and ``max_compression`` [m].
    """
    om = np.asarray(omega, float)
    cp = np.asarray(coupling, float)
    phi = np.asarray(gear_shape, float)
    n = om.size
    n1 = n + 1
    bvec = np.concatenate([[1.0], phi])
    # kinetic energy of heave z and mass-normalized modes q (wing displacement r z + Phi q):
    # T = (m z'^2 + 2 z' L.q' + q'.q') / 2, plus the unsprung mass moving with the gear point
    mg = np.zeros((n1, n1))
    mg[0, 0] = mass
    mg[0, 1:] = mg[1:, 0] = cp
    mg[1:, 1:] = np.eye(n)
    mg += unsprung_mass * np.outer(bvec, bvec)
    kk = np.concatenate([[0.0], om**2])
    cc = np.concatenate([[0.0], 2.0 * damping * om])
    minv = np.linalg.inv(mg)
    cos_t = np.cos(strut_inclination)
    a0 = (lift_factor - 1.0) * gravity
    vv = sink_velocity
    amat = np.block([[np.zeros((n1, n1)), np.eye(n1)],
                     [-minv * kk[None, :], -minv * cc[None, :]]])

    def compression(t, y):
        return -(-vv * t + 0.5 * a0 * t * t + bvec @ y[:n1]) * cos_t

    def rhs(t, y):
        d = compression(t, y)
        f = tire_alpha * d**tire_beta * cos_t if d > 0.0 else 0.0
        return np.concatenate([y[n1:], minv @ (bvec * f - kk * y[:n1] - cc * y[n1:])])

    def lift_off(t, y):
        return compression(t, y)

    lift_off.terminal = True
    lift_off.direction = -1.0

    def peak(t, y):
        return -(-vv + a0 * t + bvec @ y[n1:]) * cos_t

    peak.direction = -1.0

    t_out = np.linspace(0.0, duration, n_out)
    x_out = np.zeros((n1, n_out))
    d_out = np.zeros(n_out)
    y = np.zeros(2 * n1)
    t0, dmax = 0.0, 0.0
    rigid = ((tire_beta + 1) * mg[0, 0] * vv**2 / (2 * tire_alpha)) ** (1 / (tire_beta + 1))
    atol = 1e-10 * rigid * rtol / 1e-6
    for _ in range(32):  # contact phases
        sol = solve_ivp(rhs, (t0, duration), y, method="RK45", rtol=rtol, atol=atol,
                        events=[lift_off, peak], dense_output=True)
        assert sol.success, sol.message
        t_end = sol.t[-1]
        sel = (t_out >= t0) & (t_out <= t_end)
        if np.any(sel):
            ys = sol.sol(t_out[sel])
            x_out[:, sel] = ys[:n1]
            d_out[sel] = [compression(tt, ys[:, i]) for i, tt in enumerate(t_out[sel])]
        for tt, yy in zip(sol.t_events[1], sol.y_events[1], strict=True):
            dmax = max(dmax, compression(tt, yy))
        if not (sol.status == 1 and t_end < duration):
            dmax = max(dmax, compression(t_end, sol.y[:, -1]))
            break
        # in the air: exact, until the compression turns positive again
        t0, y = t_end, sol.y[:, -1].copy()
        first = int(np.searchsorted(t_out, t0, side="right"))
        contact_at = None
        for k in range(first, n_out):
            cur = scipy.linalg.expm(amat * (t_out[k] - t0)) @ y
            x_out[:, k] = cur[:n1]
            d_out[k] = compression(t_out[k], cur)
            if d_out[k] > 0.0:
                contact_at = k
                break
        if contact_at is None:
            break
        ta = t_out[contact_at - 1] if contact_at > first else t0

        def gap(t, t0=t0, y0=y):
            return compression(t, scipy.linalg.expm(amat * (t - t0)) @ y0)

        t_new = scipy.optimize.brentq(gap, max(ta, t0 + 1e-15), t_out[contact_at],
                                      xtol=1e-13 * duration)
        y = scipy.linalg.expm(amat * (t_new - t0)) @ y
        t0 = t_new
        d_out[contact_at] = 0.0
    return {"t": t_out, "heave": x_out[0], "modal": x_out[1:], "compression": d_out,
            "max_compression": max(dmax, float(d_out.max()))}
