"""The interval study's box check shows its progress bar on a terminal once it has two batches.

fuzzywing.study._progress.progress_bar: a bar is shown on a terminal, but not one over fewer
than ``at_least`` steps, because "a one-step bar says nothing"; a check of two batches or more
has something to show. The check's batches are made smaller here (two points each) so that a
check of four points has two.
"""

from __future__ import annotations

import io
import sys

from fuzzywing.study import StudyOptions, interval
from fuzzywing.study import _progress as progress
from fuzzywing.study.deterministic import constraint_names


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def _check_output(example1, monkeypatch, n):
    monkeypatch.setattr(interval, "chunks", lambda m: progress.chunks(m, 2))
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    opts = StudyOptions(uncertain="none", recheck_samples=n, progress=True)
    check = interval.check_box(example1, example1.design.x0, opts, constraint_names(example1))
    assert check["samples"] == n
    return terminal.getvalue()


def test_a_box_check_of_two_batches_draws_its_bar(example1, monkeypatch):
    assert "box check" in _check_output(example1, monkeypatch, 4)


def test_a_box_check_of_one_batch_draws_none(example1, monkeypatch):
    assert "box check" not in _check_output(example1, monkeypatch, 2)
