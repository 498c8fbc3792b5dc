"""Speed and size of the Example 2 kernel (the finite-element wing).

One analysis = trim, modes, flutter (no dynamic load cases) at Table 4's initial design, with
the mesh and assembly cached (the design-independent part, built once per geometry), as an
optimizer or an uncertainty study calls it; the first call, which builds the cache, is reported
separately. Measured in this process (BLAS with its default threads) and in a child process with
``OPENBLAS_NUM_THREADS=1`` (one worker per core, the configuration of a parallel study; on this
shared 2-core machine threaded BLAS contends with other processes). Wall and CPU times both.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

CORE = ("modal", "trim", "flutter")
REPEATS = 30


def _measure() -> dict[str, float | int]:
    import numpy as np

    import fuzzywing as fw
    from fuzzywing.structure import build_model

    problem = fw.load_problem("example2")
    t0 = time.perf_counter()
    r = fw.analyze(problem, analyses=CORE)  # builds the mesh/assembly cache
    first = time.perf_counter() - t0
    walls, cpus = [], []
    for _ in range(REPEATS):
        t0, c0 = time.perf_counter(), time.process_time()
        r = fw.analyze(problem, analyses=CORE)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    m = build_model(problem, problem.design.x0[None], problem.nominal())
    t0 = time.perf_counter()
    for _ in range(REPEATS):
        m = build_model(problem, problem.design.x0[None], problem.nominal())
        m.modes(4)
    modes_ms = 1e3 * (time.perf_counter() - t0) / REPEATS
    mesh = m.mesh
    n = mesh.n_elements
    return {
        "analysis_ms_median": round(1e3 * float(np.median(walls)), 2),
        "analysis_ms_min": round(1e3 * float(np.min(walls)), 2),
        "analysis_cpu_ms_median": round(1e3 * float(np.median(cpus)), 2),
        "first_analysis_ms": round(1e3 * first, 1),
        "build_and_4_modes_ms": round(modes_ms, 2),
        "refinement": int(problem.options["refinement"]),
        "nodes_top": mesh.n_top,
        "nodes_mid": mesh.n_mid,
        "elements_triangles": n["triangles"],
        "elements_shear_panels": n["shear_panels"],
        "elements_bars": n["caps"] + n["posts"],
        "dofs_free": m.n_dof,
        "dofs_transverse": int(mesh.transverse_dofs.size),
        "stiffness_nnz": int(m.stiffness_sparse().nnz),
        "flutter_mach": round(float(r["flutter_mach"][0]), 4),
    }


def run() -> dict[str, float | int]:
    """Figures in this process and in a single-threaded-BLAS child process."""
    out: dict[str, float | int] = dict(_measure())
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    child = subprocess.run([sys.executable, __file__, "--child"], env=env, check=True,
                           capture_output=True, text=True)
    out.update({f"blas1_{k}": v for k, v in json.loads(child.stdout).items()
                if k.endswith("ms") or "_ms_" in k})
    return out


if __name__ == "__main__" and "--child" in sys.argv:
    print(json.dumps(_measure()))
