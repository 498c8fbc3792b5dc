"""The sweep's table files, its per-level callback and its log, the levels on an executor.

``level_<alpha>.csv`` is :func:`fuzzywing.study.sweep.level_table` of the level: one row per
design variable and response, columns ``quantity, lower, upper, unit`` (its docstring), the
design box in the paper's unit (Example 1: ft, 0.3048 m exactly) and the flutter Mach interval.
"""

from __future__ import annotations

import json
import logging
from concurrent.futures import ThreadPoolExecutor

import pandas as pd
import pytest

from fuzzywing.study import StudyOptions
from fuzzywing.study.sweep import level_path, run_sweep

FT = 0.3048  # m, exactly
OPTS = StudyOptions(uncertain="none", recheck_samples=10, maxiter=1, progress=False)


def test_levels_on_an_executor_write_their_tables_and_log_each_level(example1, tmp_path,
                                                                     caplog):
    caplog.set_level(logging.INFO, logger="fuzzywing.study.sweep")
    seen = []  # run_sweep: on_level(alpha, summary) is called after each level is stored
    with ThreadPoolExecutor(2) as pool:
        res = run_sweep(example1, (0.5, 1.0), OPTS, out=tmp_path, executor=pool,
                        progress=False, on_level=lambda a, s: seen.append((a, s["alpha"])))
    assert res.computed == (0.5, 1.0)
    assert seen == [(0.5, 0.5), (1.0, 1.0)]

    # sweep.csv: SweepResult.table, one row per level, the design box in ft
    sweep = pd.read_csv(tmp_path / "sweep.csv")
    assert sweep["alpha"].tolist() == [0.5, 1.0]
    assert list(sweep.columns[:5]) == ["alpha", "T_lo [ft]", "T_hi [ft]", "C_lo [ft]",
                                       "C_hi [ft]"]

    for alpha in (0.5, 1.0):
        summary = json.loads(level_path(tmp_path, alpha).read_text())
        table = pd.read_csv(level_path(tmp_path, alpha).with_suffix(".csv"),
                            keep_default_na=False)
        assert list(table.columns) == ["quantity", "lower", "upper", "unit"]
        rows = table.set_index("quantity")
        assert list(rows.index[:2]) == ["T", "C"]
        (t_lo, c_lo), (t_hi, c_hi) = summary["x_bounds_si"]
        assert rows.loc["T", ["lower", "upper"]].tolist() == pytest.approx([t_lo / FT, t_hi / FT],
                                                                           rel=1e-12)
        assert rows.loc["C", ["lower", "upper"]].tolist() == pytest.approx([c_lo / FT, c_hi / FT],
                                                                           rel=1e-12)
        assert rows.loc["T", "unit"] == "ft"
        assert rows.loc["flutter_mach", ["lower", "upper"]].tolist() == summary["flutter_mach"]
        assert rows.loc["flutter_mach", "unit"] == ""
        row = sweep[sweep["alpha"] == alpha].iloc[0]
        assert [row["T_lo [ft]"], row["T_hi [ft]"]] == pytest.approx([t_lo / FT, t_hi / FT],
                                                                     rel=1e-12)

    # one INFO line as each level is stored, naming it (every line must format)
    done = [r.getMessage() for r in caplog.records
            if r.name == "fuzzywing.study.sweep" and r.levelno == logging.INFO]
    assert any("alpha = 0.5" in m and "done" in m for m in done), done
    assert any("alpha = 1" in m and "done" in m for m in done), done
