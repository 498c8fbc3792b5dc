"""Each kernel call of a study made once: the start design, the pipelined batches, the memo.

The studies evaluate their start design to scale the objective, and the optimizer asks for the
same design first: :class:`fuzzywing.study.parallel.CallMemo` answers the repeated call. A spy
on the kernel's entry point (every module of the package that holds
``fuzzywing.kernel.analyze``) notes the inputs of every call, so the tests count what the
kernel really evaluated, not the study layer's own bookkeeping.
"""

import sys
from concurrent.futures import Executor, Future

import numpy as np
import pandas as pd
import pytest

from fuzzywing.study import StudyOptions, optimize_deterministic
from fuzzywing.study.interval import optimize_interval
from fuzzywing.study.parallel import (
    AHEAD,
    MIN_PIECE,
    CallMemo,
    Workers,
    kernel_batches,
    kernel_outputs,
    problem_blob,
    problem_from_blob,
)
from fuzzywing.study.probabilistic import optimize_probabilistic
from fuzzywing.study.record import EvaluationRecord, recording


def _spy_on_the_inputs(mp):
    """Wrap ``fuzzywing.kernel.analyze`` wherever the package holds it; returns its inputs.

    One ``(x, params)`` per call, copied (SI).
    """
    import fuzzywing.kernel as kernel

    real = kernel.analyze
    calls = []

    def spy(problem, x=None, params=None, *args, **kwargs):
        calls.append((np.array(x, dtype=float, copy=True),
                      {k: np.array(v, copy=True) for k, v in (params or {}).items()}))
        return real(problem, x, params, *args, **kwargs)

    for name, module in list(sys.modules.items()):
        if (name == "fuzzywing" or name.startswith("fuzzywing.")) and \
                vars(module).get("analyze") is real:
            mp.setattr(module, "analyze", spy)
    return calls


def _same(a, b):
    (xa, pa), (xb, pb) = a, b
    return (xa.shape == xb.shape and np.array_equal(xa, xb) and pa.keys() == pb.keys()
            and all(np.array_equal(pa[k], pb[k]) for k in pa))


def _analysed_once(calls, first):
    return sum(_same(c, calls[first]) for c in calls) == 1


def test_the_deterministic_start_design_is_analysed_once(example1, monkeypatch):
    calls = _spy_on_the_inputs(monkeypatch)
    res = optimize_deterministic(example1, StudyOptions(maxiter=2))
    start = example1.design.x0[None, :]
    assert np.array_equal(calls[0][0], start)  # the start design comes first
    # the optimizer's first point is the start design: answered, not analysed again
    assert sum(c[0].shape == start.shape and np.array_equal(c[0], start) for c in calls) == 1
    # the analyses reported: the start and the optimizer's points; the optimum's follows
    assert res.nfev == sum(c[0].shape[0] for c in calls) - 1


def test_the_probabilistic_start_sample_is_analysed_once(example1, monkeypatch):
    calls = _spy_on_the_inputs(monkeypatch)
    opts = StudyOptions(maxiter=2, n_samples=8, recheck_samples=30)
    res = optimize_probabilistic(example1, opts)
    # the first call is the start design's sample (no analysis for the constraint names)
    assert calls[0][0].shape == (8, 2)
    assert _analysed_once(calls, 0)
    # the optimum's sample is analysed in one call, whose statistics and means the study
    # reports (the optimizer may have analysed the design too: the record keeps the optimum)
    optimum = len(calls) - 2  # then the re-check, the last call
    assert calls[-1][0].shape[0] == 30 and calls[optimum][0].shape == (8, 2)
    assert _analysed_once(calls[optimum:], 0)
    sizes = [c[0].shape[0] for c in calls]
    assert res.nfev == sum(sizes[:optimum])


def test_the_interval_start_box_is_propagated_once(example1, monkeypatch):
    calls = _spy_on_the_inputs(monkeypatch)
    opts = StudyOptions(maxiter=2, uncertain="none", recheck_samples=20)
    res = optimize_interval(example1, opts)
    assert calls[0][0].shape == (4, 2)  # the start box's vertices
    # the optimizer's first box is the start box: answered, not propagated again; it comes
    # again only as the first box of its finite-difference batch (whose boxes run whole on
    # the workers, when there are some: other calls)
    assert sum(_same(c, calls[0]) for c in calls) == 2
    assert _same(calls[1], calls[0]) and calls[1][0].shape == calls[2][0].shape
    # the analyses reported: every box (the final one too), not the check
    assert res.nfev == sum(c[0].shape[0] for c in calls[:-1])


def test_a_repeated_call_is_answered_by_the_memo(example1, tmp_path, monkeypatch):
    calls = _spy_on_the_inputs(monkeypatch)
    x = example1.design.x0[None, :] * np.array([[1.0, 1.0], [1.01, 0.99]])
    rho = {"flight.density": example1.value("flight.density") * np.array([1.0, 1.01])}
    memo = CallMemo()
    rec = EvaluationRecord(tmp_path / "r.csv", example1, ["flight.density"])
    with recording(rec):
        first = kernel_outputs(example1, x, rho, memo=memo)
        again = kernel_outputs(example1, x.copy(), {k: v.copy() for k, v in rho.items()},
                               memo=memo)
        # other parameters, or the same call without the memo: analysed
        kernel_outputs(example1, x, {"flight.density": rho["flight.density"][::-1]},
                       memo=memo)
        kernel_outputs(example1, x, rho)
    assert len(calls) == 3 and memo.analyses == 4
    assert again.keys() == first.keys()
    assert all(np.array_equal(again[k], first[k]) for k in first)
    df = pd.read_csv(tmp_path / "r.csv")
    assert df["call"].tolist() == [1, 1, 2, 2, 3, 3]  # the answered call has no rows


def test_the_memo_keeps_the_split_apart(example1):
    # the same batch cut into other pieces is another call (a batch's outputs may differ in
    # the last bit with the batch the kernel is given)
    prob, memo = example1, CallMemo()
    x = np.repeat(prob.design.x0[None, :], 2 * MIN_PIECE, axis=0)
    kernel_outputs(prob, x, memo=memo)
    kernel_outputs(prob, x, memo=memo, workers=Workers(_LazyExecutor(), 2))
    assert memo.analyses == 4 * MIN_PIECE
    kernel_outputs(prob, x, memo=memo, workers=Workers(_LazyExecutor(), 2))
    assert memo.analyses == 4 * MIN_PIECE


def test_the_memo_keeps_the_most_recent_calls(example1):
    memo = CallMemo(size=2)
    xs = [example1.design.x0[None, :] * f for f in (1.0, 1.01, 1.02)]
    for x in xs:
        kernel_outputs(example1, x, memo=memo)
    kernel_outputs(example1, xs[2], memo=memo)
    kernel_outputs(example1, xs[1], memo=memo)
    assert memo.analyses == 3
    kernel_outputs(example1, xs[0], memo=memo)  # the oldest was let go
    assert memo.analyses == 4


class _LazyFuture(Future):
    """A future that runs its task when its result is first asked for."""

    def __init__(self, fn, args):
        super().__init__()
        self._task = (fn, args)

    def result(self, timeout=None):
        if not self.done():
            fn, args = self._task
            self.set_result(fn(*args))
        return super().result(timeout)


class _LazyExecutor(Executor):
    """Notes each piece as it is submitted; runs it only when its result is awaited."""

    def __init__(self):
        self.log = []

    def submit(self, fn, /, *args, **kwargs):
        # uncertainty.submit_tasks sends groups of tasks (blob, x, params, options)
        self.log.append(("submit", sum(task[1].shape[0] for task in args[2])))

        def run(*a):
            self.log.append(("run", sum(task[1].shape[0] for task in a[2])))
            return fn(*a)

        return _LazyFuture(run, args)


def test_batches_send_the_next_pieces_before_awaiting_one(example1, tmp_path):
    assert AHEAD == 2
    rng = np.random.default_rng(3)
    # four batches of two pieces, then one small enough to run here
    sizes = (2 * MIN_PIECE, 2 * MIN_PIECE + 3, 2 * MIN_PIECE + 1, 3 * MIN_PIECE, MIN_PIECE - 1)
    batches = []
    for b in sizes:
        x = example1.design.x0 * (1 + 0.02 * rng.uniform(-1, 1, (b, 2)))
        batches.append((x, {"flight.density": example1.value("flight.density")
                            * (1 + 0.01 * rng.standard_normal(b))}))
    ex = _LazyExecutor()
    rec = EvaluationRecord(tmp_path / "r.csv", example1, ["flight.density"])
    with recording(rec):
        outs = kernel_batches(example1, batches, workers=Workers(ex, 2))
        first = next(outs)
        # the pieces of the first batch and of the two after it were sent before the first
        # was awaited; the fourth batch's, once the first was joined
        assert [e[0] for e in ex.log] == ["submit"] * 6 + ["run"] * 2 + ["submit"] * 2
        rest = list(outs)
        assert [e[0] for e in ex.log].count("submit") == 8
    whole = [kernel_outputs(example1, x, p, workers=Workers(_LazyExecutor(), 2))
             for x, p in batches]
    for got, want in zip([first, *rest], whole, strict=True):
        assert got.keys() == want.keys()
        assert all(np.array_equal(got[k], want[k]) for k in want)  # the same pieces
    df = pd.read_csv(tmp_path / "r.csv")
    assert df.groupby("call").size().tolist() == list(sizes)  # one call per batch, in order


def test_a_pickled_problem_is_rebuilt_once_per_process(example1):
    blob = problem_blob(example1)
    rebuilt = problem_from_blob(blob)
    assert problem_from_blob(bytes(bytearray(blob))) is rebuilt  # equal bytes, one problem
    assert rebuilt.fingerprint == example1.fingerprint
    assert dict(rebuilt.options) == dict(example1.options)


@pytest.mark.parametrize("n", [1, 3])
def test_batches_without_workers_equal_single_calls(example1, n):
    x = example1.design.x0[None, :] * np.linspace(0.98, 1.02, n)[:, None]
    (got,) = kernel_batches(example1, [(x, {})])
    want = kernel_outputs(example1, x)
    assert all(np.array_equal(got[k], want[k]) for k in want)
