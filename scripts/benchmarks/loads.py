"""Speed of the three dynamic load cases (landing, taxiing, gust) through the kernel.

One Example 1 design: ``fuzzywing.analyze`` with every analysis (modes, trim, flutter and the
three load cases; target <= 30 ms), and each load case alone with the modal analysis it needs.
A batch of 10,000 varied Example 1 samples through ``fuzzywing.analyze`` with every analysis
(target <= 15 s), and each case's share. Measured in this process and, for the single design, in
a child process with ``OPENBLAS_NUM_THREADS=1`` (on a shared 2-core machine threaded BLAS
contends with other processes); wall and CPU time, median and minimum over the repeats. Then
the CPU time per sample of each case for the small batches of the studies (:data:`TABLE`).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

REPEATS = 21


def _measure() -> dict[str, float | int]:
    import numpy as np

    import fuzzywing as fw

    problem = fw.load_problem("example1")
    out: dict[str, float | int] = {}
    for label, analyses in (("all", None), ("landing", ["landing"]), ("taxiing", ["taxiing"]),
                            ("gust", ["gust"]), ("no_loads", ["trim", "flutter"])):
        fw.analyze(problem, analyses=analyses)  # warm caches
        walls, cpus = [], []
        for _ in range(REPEATS):
            w0, c0 = time.perf_counter(), time.process_time()
            fw.analyze(problem, analyses=analyses)
            walls.append(time.perf_counter() - w0)
            cpus.append(time.process_time() - c0)
        out[f"one_{label}_wall_ms_median"] = round(1e3 * float(np.median(walls)), 2)
        out[f"one_{label}_wall_ms_min"] = round(1e3 * float(np.min(walls)), 2)
        out[f"one_{label}_cpu_ms_median"] = round(1e3 * float(np.median(cpus)), 2)
    out["repeats"] = REPEATS
    return out


#: Samples of the batched figure (``LOADS_BATCH`` in the environment overrides it).
BATCH = 10_000


def _measure_batch(b: int) -> dict[str, float | int]:
    """Wall time of each load case through ``fuzzywing.analyze`` for ``b`` Example 1 samples.

    Designs uniformly within +-5 % of the initial design, the material and geometry data and
    the gear data within +-2 % (seeded). Each case is timed as ``analyze(..., analyses=[case])``
    less the modal analysis it requires (timed alone on the same batch).
    """
    import numpy as np

    import fuzzywing as fw

    problem = fw.load_problem("example1")
    rng = np.random.default_rng(2026)
    x0 = problem.design.x0
    x = x0[None, :] * (1 + 0.05 * rng.uniform(-1, 1, (b, x0.size)))
    keys = ("material.youngs_modulus", "geometry.semispan", "taxi.main_tire_stiffness",
            "taxi.nose_tire_stiffness", "taxi.main_static_force", "landing.gear_station")
    params = {k: problem.params[k].value * (1 + 0.02 * rng.uniform(-1, 1, b)) for k in keys}
    fw.analyze(problem, x=x[:2], params={k: v[:2] for k, v in params.items()},
               analyses=["modal"])  # imports and caches
    w0 = time.perf_counter()
    fw.analyze(problem, x=x, params=params, analyses=["modal"])
    modal = time.perf_counter() - w0
    out: dict[str, float | int] = {"batch_samples": b, "batch_modal_seconds": round(modal, 2)}
    w0 = time.perf_counter()
    fw.analyze(problem, x=x, params=params)
    out[f"batch_{b}_all_analyses_seconds"] = round(time.perf_counter() - w0, 2)
    total = 0.0
    for case in ("landing", "taxiing", "gust"):
        w0 = time.perf_counter()
        fw.analyze(problem, x=x, params=params, analyses=[case])
        wall = max(time.perf_counter() - w0 - modal, 0.0)
        out[f"batch_{case}_seconds"] = round(wall, 2)
        out[f"batch_{case}_ms_per_sample"] = round(1e3 * wall / b, 3)
        total += wall
    out[f"batch_{b}_three_cases_seconds"] = round(total, 2)
    return out


#: (problem, case, batch size, repeats) of the small-batch figures.
TABLE = (("example1", "gust", 128, 9), ("example1", "gust", 1000, 5),
         ("example1", "landing", 128, 9), ("example1", "landing", 1000, 5),
         ("example2", "modal", 16, 5), ("example2", "gust", 16, 5),
         ("example2", "landing", 16, 5), ("example2", "taxiing", 16, 5))


def _measure_table() -> dict[str, float]:
    """CPU time per sample [ms] of ``analyze(..., analyses=(case,))`` for small batches.

    The batches of an optimizer's Monte Carlo or an interval vertex set: Young's modulus and
    density within +-1 % (seeded), everything else nominal; the median over the repeats of
    ``time.process_time`` (CPU time of this process, all threads). Example 2's ``modal`` is the
    finite-element eigen-solution every load case of that example includes.
    """
    import numpy as np

    import fuzzywing as fw

    out: dict[str, float] = {}
    for name, case, b, repeats in TABLE:
        problem = fw.load_problem(name)
        rng = np.random.default_rng(1)
        params = {k: problem.params[k].value * (1 + 0.01 * rng.uniform(-1, 1, b))
                  for k in ("material.youngs_modulus", "material.density")}
        fw.analyze(problem, params={k: v[:2] for k, v in params.items()}, analyses=(case,))
        cpu = []
        for _ in range(repeats):
            c0 = time.process_time()
            fw.analyze(problem, params=params, analyses=(case,))
            cpu.append(time.process_time() - c0)
        out[f"table_{name}_{case}_b{b}_cpu_ms_per_sample"] = round(1e3 * float(np.median(cpu)) / b,
                                                                    3)
    return out


def run() -> dict[str, float | int | str]:
    figures: dict[str, float | int | str] = dict(_measure())
    figures.update(_measure_table())
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           "MKL_NUM_THREADS": "1"}
    code = ("import json, importlib.util, sys; "
            f"spec = importlib.util.spec_from_file_location('b', {str(__file__)!r}); "
            "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m); "
            "print(json.dumps(m._measure()))")
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          check=False)
    if proc.returncode == 0:
        child = json.loads(proc.stdout.strip().splitlines()[-1])
        figures.update({f"blas1_{k}": v for k, v in child.items() if k != "repeats"})
    else:
        figures["blas1_error"] = proc.stderr.strip().splitlines()[-1] if proc.stderr else "failed"
    figures["one_all_target_ms"] = 30
    figures.update(_measure_batch(int(os.environ.get("LOADS_BATCH", BATCH))))
    figures["batch_all_analyses_target_seconds"] = 15
    return figures


if __name__ == "__main__":
    print(json.dumps(run(), indent=2))
