"""The fidelity table's values are in the paper's units, not in SI.

Reference values: the kernel's SI outputs (``fuzzywing.analyze``) divided by the exact SI size
of the paper's unit, from the definitions of the international foot (0.3048 m) and the
pound-force (4.4482216152605 N): independent of :mod:`fuzzywing.units`.
"""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing
from fuzzywing.study.fidelity import fidelity_designs, fidelity_table

FT = 0.3048  # m, exactly
LBF = 4.4482216152605  # N, exactly
LBF_PER_FT2 = LBF / FT**2  # Pa


def test_values_are_the_kernels_outputs_in_the_papers_units(example1):
    x = fidelity_designs(example1)["initial"]
    table = fidelity_table(example1, readings=[], designs={"initial": x})
    ours = table.set_index("quantity")["value"]
    r = fuzzywing.analyze(example1, x)
    # Table 2 prints the tip deflection in ft and the stresses in lbf/ft^2
    assert ours["tip_deflection"] == pytest.approx(float(r["tip_deflection"][0]) / FT,
                                                   rel=1e-12)
    for q in ("stress_steady", "stress_taxi", "stress_landing", "stress_gust"):
        assert ours[q] == pytest.approx(float(r[q][0]) / LBF_PER_FT2, rel=1e-12), q
    # rad, rad/s and the Mach number are SI already: unchanged
    assert ours["root_aoa"] == pytest.approx(float(r["root_aoa"][0]), rel=1e-15)
    assert ours["frequency_1"] == pytest.approx(float(np.asarray(r["frequencies"])[0, 0]),
                                                rel=1e-15)
    assert ours["flutter_mach"] == pytest.approx(float(r["flutter_mach"][0]), rel=1e-15)
