"""One interface for the three ways of treating uncertain data: :func:`propagate`.

``propagate(model, inputs, mode)`` runs ``model`` (a dict of input arrays with a leading batch
axis to a dict of output arrays) under one of three modes:

* :class:`Deterministic` -- every input at its nominal value (a float itself; the midpoint of
  an interval; the midpoint of a fuzzy number's core; a distribution's mean or median).
* :class:`MonteCarlo` -- inputs are scipy.stats frozen distributions; returns samples and
  statistics (:class:`~uncertainty.montecarlo.MonteCarloResult`).
* :class:`FuzzyAlphaCut` -- inputs are fuzzy numbers (or intervals); at each alpha level the
  cuts form a box and an interval propagation method bounds the outputs; returns nested output
  cuts (:class:`FuzzyResult`).

Modes also live in a registry (:data:`MODES`), so a mode can be named by a string.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from .exceptions import FuzzyNumberError, InputError, UnknownNameError
from .fuzzy import FuzzyNumber, PiecewiseLinearFuzzy, check_alpha
from .interval import Interval
from .model import Evaluator, Model, check_outputs
from .montecarlo import MonteCarloResult, draw_samples, is_distribution, run_montecarlo
from .propagation import BoundKind, Box, IntervalResult, get_method

__all__ = [
    "MODES",
    "Deterministic",
    "DeterministicResult",
    "FuzzyAlphaCut",
    "FuzzyResult",
    "MonteCarlo",
    "propagate",
]


# ------------------------------------------------------------------------------------------
# deterministic
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DeterministicResult:
    """Outputs at the nominal inputs.

    Attributes
    ----------
    values : dict of str to ndarray
        Each output without the batch axis.
    inputs : dict of str to float
        The nominal inputs used.
    nfev : int
        Model evaluations (1).

    """

    values: dict[str, NDArray[np.float64]]
    inputs: dict[str, float]
    nfev: int = 1

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        return self.values[name]


def nominal_value(name: str, v: Any, statistic: str = "mean") -> float:
    """Return the nominal value of one uncertain input."""
    if isinstance(v, Interval):
        if v.size != 1:
            raise InputError(f"input {name!r} must be a scalar Interval, got shape {v.shape}")
        return float(v.mid.reshape(-1)[0])
    if isinstance(v, FuzzyNumber):
        return v.nominal
    if is_distribution(v):
        return float(v.mean() if statistic == "mean" else v.median())
    try:
        return float(v)
    except (TypeError, ValueError) as e:
        raise InputError(
            f"input {name!r} must be a float, Interval, FuzzyNumber or frozen distribution, got "
            f"{type(v).__name__}"
        ) from e


@dataclass(frozen=True)
class Deterministic:
    """Every input at its nominal value; ``nominal`` picks a distribution's mean or median."""

    nominal: str = "mean"

    def values(self, inputs: Mapping[str, Any]) -> dict[str, float]:
        """The nominal value of every input, the point :meth:`run` evaluates."""
        if self.nominal not in ("mean", "median"):
            raise InputError(f"nominal must be 'mean' or 'median', got {self.nominal!r}")
        return {str(n): nominal_value(str(n), v, self.nominal) for n, v in inputs.items()}

    def run(self, model: Model, inputs: Mapping[str, Any]) -> DeterministicResult:
        """Evaluate the model once at the nominal inputs."""
        x = self.values(inputs)
        out = check_outputs(model({n: np.array([v]) for n, v in x.items()}), 1)
        return DeterministicResult({n: v[0] for n, v in out.items()}, x)


# ------------------------------------------------------------------------------------------
# Monte Carlo
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MonteCarlo:
    """Monte Carlo sampling of distribution inputs.

    Parameters
    ----------
    n : int
        Number of samples.
    sampler : {"random", "lhs", "sobol"}
        Sampler (see :mod:`uncertainty.montecarlo`).
    seed : int, SeedSequence or None
        Seed; a fixed seed gives the same samples every call (common random numbers).
    correlation : array or dict, optional
        Normal-score correlation of the distribution inputs (Gaussian copula).
    executor : Executor or Dask Client, optional
        Where chunks run.
    chunk_size : int, optional
        Samples per chunk sent to the model (default: see
        :func:`uncertainty.executors.default_chunk_size`); the results do not depend on it.
    progress : bool or None
        Progress bar: True, False, or None for "on a terminal".

    """

    n: int = 1000
    sampler: str = "random"
    seed: Any = None
    correlation: Any = None
    executor: Any = field(default=None, compare=False)
    chunk_size: int | None = None
    progress: bool | None = None

    def draw(self, inputs: Mapping[str, Any]) -> dict[str, NDArray[np.float64]]:
        """The input samples (n,) by name that :meth:`run` evaluates, without evaluating.

        For a caller that evaluates the same samples itself, at several points at once
        (:func:`uncertainty.montecarlo.draw_samples`).
        """
        return draw_samples(inputs, n=self.n, sampler=self.sampler, seed=self.seed,
                            correlation=self.correlation)

    def run(self, model: Model, inputs: Mapping[str, Any]) -> MonteCarloResult:
        """Sample, evaluate, and return the samples with their statistics."""
        return run_montecarlo(
            model, inputs, n=self.n, sampler=self.sampler, seed=self.seed,
            correlation=self.correlation, executor=self.executor, chunk_size=self.chunk_size,
            progress=self.progress,
        )


# ------------------------------------------------------------------------------------------
# fuzzy alpha-cuts
# ------------------------------------------------------------------------------------------
class FuzzyResult:
    """Nested output cuts, one set per alpha level.

    Attributes
    ----------
    levels : ndarray
        Alpha levels, increasing.
    results : list of IntervalResult
        The method's result per level, as computed.
    nested_adjusted : bool
        Whether a level's bounds were widened to the hull of the higher levels' bounds (the
        exact cuts are nested; estimates need not be, and the hull is still valid).
    nfev : int
        Model evaluations in all.

    """

    def __init__(self, levels: NDArray[np.float64], results: list[IntervalResult]) -> None:
        self.levels = levels
        self.results = results
        self._cuts: list[dict[str, Interval]] = [dict(r.bounds) for r in results]
        self.nested_adjusted = False
        for k in range(len(levels) - 2, -1, -1):
            for name, iv in self._cuts[k].items():
                above = self._cuts[k + 1][name]
                if not np.all(iv.contains(above)):
                    self.nested_adjusted = True
                    self._cuts[k][name] = iv.hull(above)
        self.nfev = sum(r.nfev for r in results)

    @property
    def outputs(self) -> list[str]:
        """Output names."""
        return list(self._cuts[0])

    @property
    def kinds(self) -> list[BoundKind]:
        """What the bounds are, per level."""
        return [r.kind for r in self.results]

    def _index(self, alpha: float) -> int:
        a = check_alpha(alpha)
        hits = np.flatnonzero(np.abs(self.levels - a) <= 1e-12)
        if not len(hits):
            raise FuzzyNumberError(
                f"alpha {alpha!r} was not computed; levels are {self.levels.tolist()} "
                f"(membership(output) interpolates between them)"
            )
        return int(hits[0])

    def cut(self, alpha: float) -> dict[str, Interval]:
        """Return the output cuts at a computed level: ``{output: Interval}``."""
        return dict(self._cuts[self._index(alpha)])

    def result(self, alpha: float) -> IntervalResult:
        """Return the propagation method's full result at a computed level."""
        return self.results[self._index(alpha)]

    def membership(self, output: str, index: tuple[int, ...] = ()) -> PiecewiseLinearFuzzy:
        """Rebuild the output's membership function from the cuts (levels 0 and 1 needed)."""
        if output not in self._cuts[0]:
            raise UnknownNameError("output", output, self._cuts[0])
        cuts = [c[output][index] if index or c[output].ndim else c[output] for c in self._cuts]
        if any(c.ndim for c in cuts):
            raise InputError(f"output {output!r} is an array: pass index=(i, ...)")
        return PiecewiseLinearFuzzy.from_cuts(self.levels.tolist(), cuts)

    def to_frame(self) -> pd.DataFrame:
        """Long table: one row per level and output element (alpha, output, lower, upper, ...)."""
        rows = []
        for a, cuts, res in zip(self.levels, self._cuts, self.results, strict=True):
            for name, iv in cuts.items():
                for idx in np.ndindex(*iv.shape):
                    label = name if not idx else f"{name}[{','.join(map(str, idx))}]"
                    rows.append(
                        {
                            "alpha": float(a),
                            "output": label,
                            "lower": float(iv.lo[idx]),
                            "upper": float(iv.hi[idx]),
                            "kind": res.kind.value,
                            "method": res.method,
                            "nfev": res.nfev,
                        }
                    )
        return pd.DataFrame(rows)


def _levels(levels: int | Sequence[float]) -> NDArray[np.float64]:
    if isinstance(levels, (int, np.integer)):
        if levels < 1:
            raise InputError(f"levels must be >= 1 (a count) or a sequence, got {levels!r}")
        return np.linspace(0.0, 1.0, int(levels)) if levels > 1 else np.array([1.0])
    lv = np.array(sorted({check_alpha(a) for a in levels}), dtype=np.float64)
    if not len(lv):
        raise InputError("levels is empty")
    return lv


def _cut_of(name: str, v: Any, alpha: float) -> tuple[float, float] | float:
    if isinstance(v, FuzzyNumber):
        c = v.cut(alpha)
        return float(c.lo), float(c.hi)
    if isinstance(v, Interval):
        if v.size != 1:
            raise InputError(f"input {name!r} must be a scalar Interval, got shape {v.shape}")
        return float(v.lo.reshape(-1)[0]), float(v.hi.reshape(-1)[0])
    if is_distribution(v):
        raise InputError(
            f"input {name!r} is a probability distribution; FuzzyAlphaCut needs fuzzy numbers, "
            f"intervals or floats (use MonteCarlo for distributions)"
        )
    try:
        return float(v)
    except (TypeError, ValueError) as e:
        raise InputError(
            f"input {name!r} must be a FuzzyNumber, Interval or float, got {type(v).__name__}"
        ) from e


@dataclass(frozen=True)
class FuzzyAlphaCut:
    """Fuzzy propagation by alpha-cuts with an interchangeable interval method.

    Parameters
    ----------
    levels : int or sequence of float
        Number of equally spaced levels from 0 to 1 (default 5), or the levels themselves.
    method : str
        A propagation method name (:func:`uncertainty.propagation.available_methods`).
    options : dict
        Options of the method.
    executor, chunk_size, progress
        Fan-out of the model evaluations.

    """

    levels: int | Sequence[float] = 5
    method: str = "auto"
    options: Mapping[str, Any] = field(default_factory=dict)
    executor: Any = field(default=None, compare=False)
    chunk_size: int | None = None
    progress: bool | None = None

    def run(self, model: Model, inputs: Mapping[str, Any]) -> FuzzyResult:
        """Propagate the cuts of every level; returns nested output cuts."""
        method = get_method(self.method)
        lv = _levels(self.levels)
        names: list[str] = []
        constants: dict[str, float] = {}
        cuts: dict[str, list[tuple[float, float]]] = {}
        for n, v in inputs.items():
            first = _cut_of(str(n), v, float(lv[0]))
            if isinstance(first, tuple):
                names.append(str(n))
                cuts[str(n)] = [_cut_of(str(n), v, float(a)) for a in lv]  # type: ignore[misc]
            else:
                constants[str(n)] = first
        boxes = [
            Box(
                tuple(names),
                np.array([cuts[n][k][0] for n in names], dtype=np.float64),
                np.array([cuts[n][k][1] for n in names], dtype=np.float64),
            )
            for k in range(len(lv))
        ]
        ev = Evaluator(
            model, names, constants=constants, executor=self.executor,
            chunk_size=self.chunk_size, progress=self.progress,
        )
        results = method(ev, boxes, **dict(self.options))
        return FuzzyResult(lv, results)


#: Registry of modes by name (a string passed to :func:`propagate` builds the default mode).
MODES: dict[str, type] = {
    "deterministic": Deterministic,
    "montecarlo": MonteCarlo,
    "fuzzy": FuzzyAlphaCut,
}


def propagate(model: Model, inputs: Mapping[str, Any], mode: Any = None) -> Any:
    """Run ``model`` on uncertain ``inputs`` under ``mode``.

    Parameters
    ----------
    model : callable
        Dict of input arrays (leading batch axis) to dict of output arrays (same batch).
    inputs : dict
        Input name to a float, :class:`~uncertainty.interval.Interval`,
        :class:`~uncertainty.fuzzy.FuzzyNumber` or scipy.stats frozen distribution, as the mode
        accepts.
    mode : Deterministic, MonteCarlo, FuzzyAlphaCut or str, optional
        Default :class:`Deterministic`. A string names a mode in :data:`MODES`.

    Returns
    -------
    DeterministicResult, MonteCarloResult or FuzzyResult

    """
    if not isinstance(inputs, Mapping):
        raise InputError(f"inputs must be a dict of name to value, got {type(inputs).__name__}")
    if mode is None:
        mode = Deterministic()
    elif isinstance(mode, str):
        if mode not in MODES:
            raise UnknownNameError("mode", mode, MODES)
        mode = MODES[mode]()
    run = getattr(mode, "run", None)
    if not callable(run):
        raise InputError(
            f"mode must be Deterministic(), MonteCarlo(...) or FuzzyAlphaCut(...), got {mode!r}"
        )
    return run(model, inputs)
