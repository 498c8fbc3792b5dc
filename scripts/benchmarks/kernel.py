"""Speed of the Example 1 kernel: one analysis, and a batch of 10,000 parameter samples.

Both without the dynamic load cases (issue 3's targets: <= 2 ms and <= 2 s on the project's
2-core machine). Each figure is measured twice: in this process (BLAS with its default
threads) and in a child process with ``OPENBLAS_NUM_THREADS=1``, the configuration of a
process-parallel study (one worker per core), where the small matrix products of the kernel
run faster than with threaded BLAS. Wall and CPU (process) times are both reported; on a
shared machine the CPU time is the steadier figure.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

CORE = ("trim", "flutter")  # modal, trim, flutter: the analyses of issue 3
N_BATCH = 10_000


def _measure() -> dict[str, float]:
    import numpy as np

    import fuzzywing as fw

    problem = fw.load_problem("example1")
    fw.analyze(problem, analyses=CORE)  # warm-up (imports, unit-beam matrices)
    walls, cpus = [], []
    for _ in range(200):
        t0, c0 = time.perf_counter(), time.process_time()
        fw.analyze(problem, analyses=CORE)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    rng = np.random.default_rng(2024)
    nominal = problem.nominal()
    params = {k: nominal[k] * (1 + 0.02 * rng.standard_normal(N_BATCH))
              for k in ("material.youngs_modulus", "material.shear_modulus",
                        "material.density", "flight.density")}
    x = problem.design.x0 * (1 + 0.01 * rng.standard_normal((N_BATCH, 2)))
    batch_walls, batch_cpus = [], []
    for _ in range(2):
        t0, c0 = time.perf_counter(), time.process_time()
        r = fw.analyze(problem, x, params, analyses=CORE)
        batch_walls.append(time.perf_counter() - t0)
        batch_cpus.append(time.process_time() - c0)
    return {
        "single_ms_median": round(1e3 * float(np.median(walls)), 3),
        "single_ms_min": round(1e3 * float(np.min(walls)), 3),
        "single_cpu_ms_median": round(1e3 * float(np.median(cpus)), 3),
        "batch10k_s": round(min(batch_walls), 3),
        "batch10k_cpu_s": round(min(batch_cpus), 3),
        "batch10k_flutter_found": int(r["flutter_found"].sum()),
        "batch10k_trim_converged": int(r["trim_converged"].sum()),
    }


def run() -> dict[str, float]:
    """Figures in this process and in a single-threaded-BLAS child process."""
    out = {f"{k}": v for k, v in _measure().items()}
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    child = subprocess.run([sys.executable, __file__, "--child"], env=env, check=True,
                           capture_output=True, text=True)
    out.update({f"blas1_{k}": v for k, v in json.loads(child.stdout).items()})
    return out


if __name__ == "__main__" and "--child" in sys.argv:
    print(json.dumps(_measure()))
