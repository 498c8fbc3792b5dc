"""The record's file: what ``append`` does with an existing file, and the file's mode.

EvaluationRecord's docstring: with ``append`` an existing file is continued and "its header
must be this record's"; an empty file has no header to continue. A file that is not a record
is refused, never replaced: it may be the user's. The mode of a new record is that of a file
made with ``open()`` (fuzzywing.io: "a result takes the mode a file created with open() would
have"), so a data file is not executable.
"""

from __future__ import annotations

import os
import stat

import numpy as np
import pandas as pd
import pytest

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.study.record import Batch, EvaluationRecord

FT = 0.3048  # m


def _batch(problem, b):
    x = np.repeat(problem.design.x0[None, :], b, axis=0)
    return Batch(x, {}, {"flutter_mach": np.arange(b, dtype=float),
                         "tip_deflection": np.full(b, FT)},
                 {"flutter_mach": "", "tip_deflection": "ft"}, "optimizer")


def test_appending_to_an_empty_file_starts_the_record(example1, tmp_path):
    path = tmp_path / "r.csv"
    path.write_bytes(b"")
    rec = EvaluationRecord(path, example1, append=True)
    rec.add(_batch(example1, 2))
    df = pd.read_csv(path)
    assert list(df.columns) == ["call", "point", "stage", "T [ft]", "C [ft]", "flutter_mach",
                                "tip_deflection [ft]"]
    assert df["call"].tolist() == [1, 1] and df["point"].tolist() == [0, 1]


@pytest.mark.parametrize("content", [b"x", b"\n", b"a,b\n"])
def test_appending_to_a_file_that_is_not_a_record_is_refused(example1, tmp_path, content):
    path = tmp_path / "r.csv"
    path.write_bytes(content)
    with pytest.raises(FuzzyWingError, match="not a record"):
        EvaluationRecord(path, example1, append=True)
    assert path.read_bytes() == content  # left as it was


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_a_new_record_has_the_mode_of_a_file_made_by_open(example1, tmp_path, umask):
    old = os.umask(umask)
    try:
        plain = tmp_path / "plain.csv"
        with open(plain, "w") as fh:
            fh.write("x\n")
        rec = EvaluationRecord(tmp_path / "r.csv", example1)
        rec.add(_batch(example1, 1))
    finally:
        os.umask(old)
    mode = stat.S_IMODE((tmp_path / "r.csv").stat().st_mode)
    assert mode == stat.S_IMODE(plain.stat().st_mode) == 0o666 & ~umask
    assert not mode & (stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)


def test_an_output_without_a_unit_entry_is_written_as_a_pure_number(example1, tmp_path):
    # the module's docstring: flutter_mach and other pure numbers carry no unit (no bracket);
    # a Batch whose units leave an output out has no unit to write for it
    x = example1.design.x0[None, :]
    batch = Batch(x, {}, {"flutter_mach": np.array([9.5]), "tip_deflection": np.array([FT])},
                  {"tip_deflection": "ft"}, "optimum")
    EvaluationRecord(tmp_path / "r.csv", example1).add(batch)
    df = pd.read_csv(tmp_path / "r.csv")
    assert list(df.columns)[-2:] == ["flutter_mach", "tip_deflection [ft]"]
    assert df["flutter_mach"].tolist() == [9.5]
    assert df["tip_deflection [ft]"].tolist() == pytest.approx([1.0], rel=1e-15)


def test_a_batch_of_the_wrong_width_is_refused_and_counted(example1, tmp_path):
    # a row holds one value per design variable of the problem (2 for Example 1: T, C)
    x = np.ones((1, 3))
    batch = Batch(x, {}, {"flutter_mach": np.array([9.5])}, {"flutter_mach": ""}, "optimum")
    rec = EvaluationRecord(tmp_path / "r.csv", example1)
    with pytest.raises(FuzzyWingError,
                       match=r"a batch of 3 design variables for example1, which has 2"):
        rec.add(batch)
    assert not (tmp_path / "r.csv").exists()  # nothing written
