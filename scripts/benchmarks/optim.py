"""optim against scipy's SLSQP on the Hock-Schittkowski problems of ``optim.testing``.

Every method gets the same problems, start points and forward-difference gradients (no
analytic derivatives anywhere); ``nfev`` counts every objective call, finite differences
included. A run "solves" a problem when it reports success, its f is within 1e-6 of f*
(relative, absolute near 0) and its constraints and bounds hold to 1e-7 (the acceptance test
of tests/optim); the "_loose" figures use 1e-4 in f instead.
"""

from __future__ import annotations

import statistics
import warnings

import optim
from optim.testing import HS_PROBLEMS

RUNS = {
    "sqp_osqp": ("sqp", {"qp_solver": "osqp"}),
    "sqp_clarabel": ("sqp", {"qp_solver": "clarabel"}),
    # the measured KKT test only (a gradient at the last point), for the estimated stop's saving
    "sqp_osqp_measured": ("sqp", {"qp_solver": "osqp", "kkt_estimate": False}),
    "penalty": ("penalty", {}),
    "slsqp": ("slsqp", {"maxiter": 500}),
    # SLSQP's default ftol (1e-6 on the change of f) stops short of the 1e-6 accuracy on
    # several problems; this run asks it for the accuracy the others deliver
    "slsqp_ftol1e-8": ("slsqp", {"maxiter": 500, "ftol": 1e-8}),
}


def run() -> dict[str, float | int | str]:
    out: dict[str, float | int | str] = {"problems": len(HS_PROBLEMS)}
    solved: dict[str, set[str]] = {}
    nfev: dict[str, dict[str, int]] = {}
    for label, (method, options) in RUNS.items():
        solved[label] = set()
        loose = 0
        nfev[label] = {}
        for name, p in HS_PROBLEMS.items():
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                                     method=method, options=dict(options))
            nfev[label][name] = int(res.nfev)
            ok_feas = p.maxcv(res.x) <= 1e-7
            if res.success and ok_feas and p.f_error(res.fun) <= 1e-6:
                solved[label].add(name)
            if res.success and ok_feas and p.f_error(res.fun) <= 1e-4:
                loose += 1
        out[f"{label}.solved"] = len(solved[label])
        out[f"{label}.solved_loose"] = loose
        out[f"{label}.median_nfev"] = statistics.median(nfev[label].values())
        out[f"{label}.total_nfev"] = sum(nfev[label].values())
    for label in ("sqp_osqp", "sqp_clarabel"):
        for ref in ("slsqp", "slsqp_ftol1e-8"):
            missed = sorted(solved[ref] - solved[label])
            out[f"{label}.misses_vs_{ref}"] = ",".join(missed) or "none"
            both = sorted(solved[ref] & solved[label])
            out[f"{label}.median_nfev_common_{ref}"] = statistics.median(
                nfev[label][n] for n in both)
            out[f"{ref}.median_nfev_common_{label}"] = statistics.median(
                nfev[ref][n] for n in both)
    out["slsqp.unsolved"] = ",".join(sorted(set(HS_PROBLEMS) - solved["slsqp"])) or "none"
    out["penalty.unsolved"] = ",".join(sorted(set(HS_PROBLEMS) - solved["penalty"])) or "none"
    return out
