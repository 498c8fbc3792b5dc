"""Monte Carlo propagation: samplers, Gaussian-copula correlation, statistics with errors.

Inputs are scipy.stats frozen distributions (``scipy.stats.norm(1, 0.5)``) or floats (crisp).
The sampler draws points of the unit cube, which are mapped to the inputs by their inverse
CDFs (``ppf``), after a Gaussian copula when a correlation matrix is given:

    z = Phi^-1(u),  z' = L z  (L L^T = R),  u' = Phi(z'),  x_i = F_i^-1(u'_i)

so ``R`` is the correlation of the normal scores (equal to the Pearson correlation of the
inputs when they are Gaussian; close to it otherwise).

Samplers: ``"random"`` (independent uniforms), ``"lhs"`` (scipy.stats.qmc.LatinHypercube) and
``"sobol"`` (scipy.stats.qmc.Sobol, scrambled). Seeds: ``SeedSequence(seed)`` spawns one child
for the LHS/Sobol design and one parent whose children seed consecutive blocks of
:data:`STREAM_BLOCK` samples of the random sampler (block ``i`` always gets child ``i``), so the
samples depend on ``seed`` and ``n`` only. They are drawn in the calling process; the chunks
that go to the executor carry input arrays and run only the model, so the results depend
neither on the executor, nor on the number of workers, nor on the chunk size.

A fixed seed gives the same uniforms on every call: used inside an optimizer,
that is the method of *common random numbers* (the objective becomes a smooth, deterministic
function of the design, and differences between designs carry no sampling noise).

Standard errors are those of independent sampling. For LHS they are conservative up to a factor
``sqrt(n/(n-1))``: the variance of an LHS mean never exceeds ``sigma**2/(n-1)`` (Owen, *J. R.
Statist. Soc. B* 59 (1997) 541-551). For scrambled Sobol points they usually overstate the error
of smooth integrands by far, but are no bound.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from .exceptions import InputError, ModelOutputError, UnknownNameError
from .executors import chunk_slices, default_chunk_size, run_tasks
from .interval import Interval
from .model import Model, _call_model

__all__ = [
    "SAMPLERS",
    "STREAM_BLOCK",
    "Estimate",
    "MonteCarloResult",
    "ProbabilityEstimate",
    "clopper_pearson_interval",
    "correlation_factor",
    "draw_samples",
    "draw_uniforms",
    "is_distribution",
    "run_montecarlo",
    "wilson_interval",
]

SAMPLERS = ("lhs", "random", "sobol")
#: Samples per independent random stream of the "random" sampler (one spawned seed each).
STREAM_BLOCK = 10_000

#: Uniforms are kept inside [2**-54, 1 - 2**-53] so that ppf never returns an infinity.
_U_MIN = 2.0**-54
_U_MAX = 1.0 - 2.0**-53


def is_distribution(v: Any) -> bool:
    """Whether ``v`` looks like a scipy.stats frozen distribution."""
    return hasattr(v, "ppf") and hasattr(v, "cdf") and hasattr(v, "mean")


# ------------------------------------------------------------------------------------------
# sampling
# ------------------------------------------------------------------------------------------
def _seeds(seed: Any) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
    ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    design, chunks = ss.spawn(2)
    return design, chunks


def draw_uniforms(
    n: int, d: int, sampler: str = "random", seed: Any = None
) -> NDArray[np.float64]:
    """Return the ``(n, d)`` uniforms that a Monte Carlo run with these settings uses."""
    if sampler not in SAMPLERS:
        raise UnknownNameError("sampler", sampler, SAMPLERS)
    design, chunks = _seeds(seed)
    if sampler == "random":
        slices = chunk_slices(n, STREAM_BLOCK)
        kids = chunks.spawn(len(slices))
        parts = [_random_chunk(k, s.stop - s.start, d) for k, s in zip(kids, slices, strict=True)]
        return np.concatenate(parts) if parts else np.zeros((0, d))
    return _design(sampler, n, d, design)


def _random_chunk(seed: np.random.SeedSequence, size: int, d: int) -> NDArray[np.float64]:
    return np.random.default_rng(seed).random((size, d))


def _design(sampler: str, n: int, d: int, seed: np.random.SeedSequence) -> NDArray[np.float64]:
    from scipy.stats import qmc

    if d == 0:
        return np.zeros((n, 0))
    rng = np.random.default_rng(seed)
    if sampler == "lhs":
        return qmc.LatinHypercube(d=d, rng=rng).random(n)
    import warnings

    with warnings.catch_warnings():
        # Sobol balance properties hold for n a power of 2; other n are valid, only less even.
        warnings.simplefilter("ignore", UserWarning)
        return qmc.Sobol(d=d, scramble=True, rng=rng).random(n)


def correlation_factor(
    correlation: Any, names: Sequence[str]
) -> NDArray[np.float64] | None:
    """Cholesky factor ``L`` of the normal-score correlation matrix, or None.

    ``correlation`` is None, a ``(d, d)`` matrix in the order of ``names``, or a dict
    ``{(a, b): rho}`` of off-diagonal entries.
    """
    if correlation is None:
        return None
    d = len(names)
    if isinstance(correlation, Mapping):
        R = np.eye(d)
        index = {n: i for i, n in enumerate(names)}
        for key, rho in correlation.items():
            try:
                a, b = key
                i, j = index[a], index[b]
            except (KeyError, TypeError, ValueError) as e:
                raise InputError(
                    f"correlation key {key!r} must be a pair of distribution input names "
                    f"({', '.join(names)})"
                ) from e
            R[i, j] = R[j, i] = float(rho)
    else:
        R = np.asarray(correlation, dtype=np.float64)
    if R.shape != (d, d):
        raise InputError(
            f"correlation matrix must be {d}x{d} (inputs {list(names)}), got {R.shape}"
        )
    if not np.all(np.isfinite(R)) or not np.allclose(R, R.T, rtol=0, atol=1e-12):
        raise InputError("correlation matrix must be finite and symmetric")
    if not np.allclose(np.diag(R), 1.0, rtol=0, atol=1e-12) or np.any(np.abs(R) > 1):
        raise InputError("correlation matrix must have a unit diagonal and entries in [-1, 1]")
    try:
        return np.asarray(np.linalg.cholesky(R), dtype=np.float64)
    except np.linalg.LinAlgError as e:
        raise InputError("correlation matrix is not positive definite") from e


def to_inputs(
    U: NDArray[np.float64], dists: Sequence[Any], chol: NDArray[np.float64] | None
) -> NDArray[np.float64]:
    """Map uniforms ``(k, d)`` to input samples through the copula and the inverse CDFs."""
    U = np.clip(U, _U_MIN, _U_MAX)
    if chol is not None:
        Z = stats.norm.ppf(U) @ chol.T
        U = np.clip(stats.norm.cdf(Z), _U_MIN, _U_MAX)
    X = np.empty_like(U)
    for i, dist in enumerate(dists):
        X[:, i] = dist.ppf(U[:, i])
    return X


def _split_inputs(inputs: Mapping[str, Any], n: Any, sampler: str
                  ) -> tuple[int, list[str], list[Any], dict[str, float]]:
    """Check the settings; the distribution inputs (names, dists) and the constant ones."""
    if sampler not in SAMPLERS:
        raise UnknownNameError("sampler", sampler, SAMPLERS)
    if int(n) != n or n < 2:
        raise InputError(f"Monte Carlo needs an integer n >= 2, got {n!r}")
    names, dists, constants = [], [], {}
    for key, v in inputs.items():
        if is_distribution(v):
            names.append(str(key))
            dists.append(v)
        elif isinstance(v, (int, float, np.floating, np.integer)):
            constants[str(key)] = float(v)
        else:
            raise InputError(
                f"Monte Carlo input {key!r} must be a scipy.stats frozen distribution or a "
                f"float, got {type(v).__name__} (fuzzy numbers and intervals belong to "
                f"FuzzyAlphaCut)"
            )
    return int(n), names, dists, constants


def draw_samples(
    inputs: Mapping[str, Any],
    *,
    n: int,
    sampler: str = "random",
    seed: Any = None,
    correlation: Any = None,
) -> dict[str, NDArray[np.float64]]:
    """The input samples ``(n,)`` by name that a Monte Carlo run with these settings evaluates.

    The same draw as :func:`run_montecarlo` (and :meth:`uncertainty.MonteCarlo.run`), for a
    caller that evaluates the samples itself: at several designs at once, say, with the same
    samples at each (common random numbers across an optimizer's iterates). Constant inputs
    come back as arrays of their value.
    """
    n, names, dists, constants = _split_inputs(inputs, n, sampler)
    X = to_inputs(draw_uniforms(n, len(names), sampler, seed), dists,
                  correlation_factor(correlation, names))
    out = {nm: X[:, i] for i, nm in enumerate(names)}
    for nm, v in constants.items():
        out[nm] = np.full(n, v)
    return out


def run_montecarlo(
    model: Model,
    inputs: Mapping[str, Any],
    *,
    n: int,
    sampler: str = "random",
    seed: Any = None,
    correlation: Any = None,
    executor: Any = None,
    chunk_size: int | None = None,
    progress: bool | None = None,
) -> MonteCarloResult:
    """Run a Monte Carlo propagation (see :class:`uncertainty.modes.MonteCarlo`)."""
    n, names, _, constants = _split_inputs(inputs, n, sampler)
    # Samples are drawn and mapped to the inputs here, in the calling process (vectorized and
    # cheap); only the model runs in the chunks. Shipping frozen distributions to workers would
    # cost more than drawing them: unpickling one rebuilds its scipy generator.
    in_dict = draw_samples(inputs, n=n, sampler=sampler, seed=seed, correlation=correlation)
    X = np.stack([in_dict[nm] for nm in names], axis=1) if names else np.zeros((n, 0))
    size = default_chunk_size(n, executor, chunk_size)
    slices = chunk_slices(n, n if size is None else size)
    parts = run_tasks(
        _call_model, [(X[s],) for s in slices], executor, shared=(model, names, constants),
        progress=progress, desc="Monte Carlo",
    )
    outputs = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    return MonteCarloResult(in_dict, outputs, sampler=sampler, seed=seed)


# ------------------------------------------------------------------------------------------
# statistics
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Estimate:
    """A statistic with its standard error and a confidence interval.

    Attributes
    ----------
    estimate : float or ndarray
        The point estimate.
    stderr : float or ndarray
        Its standard error.
    ci : Interval
        Confidence interval at level ``confidence``.
    confidence : float
        Confidence level of ``ci``.

    """

    estimate: Any
    stderr: Any
    ci: Interval
    confidence: float


@dataclass(frozen=True)
class ProbabilityEstimate:
    """The estimate of a probability ``k / n`` with a binomial confidence interval."""

    estimate: float
    ci: Interval
    k: int
    n: int
    method: str
    confidence: float

    @property
    def stderr(self) -> float:
        """Binomial standard error ``sqrt(p (1 - p) / n)``."""
        p = self.estimate
        return float(np.sqrt(p * (1 - p) / self.n))


def _check_finite(name: str, values: NDArray, hint: str = "") -> None:
    """Raise :class:`ModelOutputError` naming the non-finite samples of ``values``, if any."""
    bad = ~np.isfinite(values)
    if bad.ndim > 1:
        bad = bad.reshape(bad.shape[0], -1).any(axis=1)
    if not np.any(bad):
        return
    idx = np.flatnonzero(bad)
    first = ", ".join(str(int(i)) for i in idx[:5])
    raise ModelOutputError(
        f"output {name!r} is not finite in {idx.size} of its {bad.size} samples (first: "
        f"{first}); the model failed there, and an estimate over the rest would not be the "
        f"one asked for" + (f"; {hint}" if hint else ""))


def wilson_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (Wilson, *JASA* 22 (1927) 209-212)."""
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def clopper_pearson_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Clopper-Pearson ("exact") interval from beta quantiles (*Biometrika* 26 (1934) 404)."""
    a = 1 - confidence
    lo = 0.0 if k == 0 else float(stats.beta.ppf(a / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(stats.beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi


_PROBABILITY_METHODS: dict[str, Callable[[int, int, float], tuple[float, float]]] = {
    "wilson": wilson_interval,
    "clopper-pearson": clopper_pearson_interval,
}


def _check_confidence(confidence: float) -> float:
    c = float(confidence)
    if not 0 < c < 1:
        raise InputError(f"confidence must lie in (0, 1), got {confidence!r}")
    return c


class MonteCarloResult:
    """Samples of a Monte Carlo run and statistics over them.

    Attributes
    ----------
    inputs : dict of str to ndarray
        Input samples, ``(n,)`` each.
    outputs : dict of str to ndarray
        Output samples, ``(n, ...)`` each.
    n : int
        Number of samples (= model evaluations).

    """

    def __init__(
        self,
        inputs: dict[str, NDArray],
        outputs: dict[str, NDArray],
        *,
        sampler: str,
        seed: Any,
    ) -> None:
        self.inputs = inputs
        self.outputs = outputs
        self.sampler = sampler
        self.seed = seed
        self.n = len(next(iter(outputs.values())))
        self.nfev = self.n

    @property
    def samples(self) -> pd.DataFrame:
        """Inputs and outputs as one DataFrame (array outputs as ``name[i,j]`` columns)."""
        cols: dict[str, NDArray] = dict(self.inputs)
        for name, v in self.outputs.items():
            if v.ndim == 1:
                cols[name] = v
            else:
                for idx in np.ndindex(*v.shape[1:]):
                    cols[f"{name}[{','.join(map(str, idx))}]"] = v[(slice(None), *idx)]
        return pd.DataFrame(cols)

    def _values(self, output: str | None) -> NDArray:
        if output is None:
            if len(self.outputs) != 1:
                raise InputError(
                    f"name the output: there are several ({', '.join(self.outputs)})"
                )
            output = next(iter(self.outputs))
        if output in self.outputs:
            values = self.outputs[output]
        elif output in self.inputs:
            values = self.inputs[output]
        else:
            raise UnknownNameError("output", output, list(self.outputs) + list(self.inputs))
        _check_finite(output, values)
        return values

    def mean(self, output: str | None = None, confidence: float = 0.95) -> Estimate:
        """Sample mean, its standard error ``s / sqrt(n)`` and a normal-theory interval."""
        c = _check_confidence(confidence)
        v = self._values(output)
        m = v.mean(axis=0)
        se = v.std(axis=0, ddof=1) / np.sqrt(self.n)
        z = float(stats.norm.ppf(0.5 + c / 2))
        return Estimate(m, se, Interval(m - z * se, m + z * se), c)

    def std(self, output: str | None = None, confidence: float = 0.95) -> Estimate:
        """Sample standard deviation with the large-sample standard error.

        ``se(s) = sqrt((m4 - s**4) / (4 n s**2))`` by the delta method, with ``m4`` the fourth
        central moment (exact for any distribution with a finite fourth moment as n grows).
        """
        c = _check_confidence(confidence)
        v = self._values(output)
        s = v.std(axis=0, ddof=1)
        m4 = np.mean((v - v.mean(axis=0)) ** 4, axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            se = np.sqrt(np.maximum(m4 - s**4, 0.0) / (4 * self.n * s**2))
        se = np.where(s > 0, se, 0.0)
        z = float(stats.norm.ppf(0.5 + c / 2))
        return Estimate(s, se, Interval(np.maximum(s - z * se, 0.0), s + z * se), c)

    def quantile(self, q: float, output: str | None = None, confidence: float = 0.95) -> Estimate:
        """Sample quantile with a distribution-free confidence interval.

        The interval runs between the order statistics whose ranks are the ``(1-c)/2`` and
        ``(1+c)/2`` quantiles of ``Binomial(n, q)`` (e.g. Hahn & Meeker, *Statistical
        Intervals*, Sec. 5.2); the standard error is its half-width over the normal ``z``.
        """
        c = _check_confidence(confidence)
        if not 0 <= q <= 1:
            raise InputError(f"quantile level must lie in [0, 1], got {q!r}")
        v = np.sort(self._values(output), axis=0)
        est = np.quantile(v, q, axis=0)
        lo_rank = int(stats.binom.ppf((1 - c) / 2, self.n, q))
        hi_rank = int(stats.binom.ppf((1 + c) / 2, self.n, q)) + 1
        lo = v[max(lo_rank - 1, 0)]
        hi = v[min(hi_rank - 1, self.n - 1)]
        z = float(stats.norm.ppf(0.5 + c / 2))
        ci = Interval(np.minimum(lo, est), np.maximum(hi, est))
        return Estimate(est, (hi - lo) / (2 * z), ci, c)

    def probability(
        self,
        predicate: Callable[[dict[str, NDArray]], ArrayLike],
        *,
        method: str = "wilson",
        confidence: float = 0.95,
        allow_nonfinite: bool = False,
    ) -> ProbabilityEstimate:
        """Probability that ``predicate`` holds, with a binomial confidence interval.

        Parameters
        ----------
        predicate : callable
            Called with a dict of all input and output samples by name; returns a boolean
            array of length ``n`` (e.g. ``lambda s: s["stress"] > 3e8``).
        method : {"wilson", "clopper-pearson"}
            Interval construction.
        confidence : float
            Confidence level.
        allow_nonfinite : bool
            Let the predicate see outputs with NaN or inf samples. By default they are an
            error: a comparison with NaN is False, so a failed sample would silently count as
            one where the event does not happen.

        Raises
        ------
        ModelOutputError
            If an output has non-finite samples (without ``allow_nonfinite``); the message
            gives their count and the first sample indices.

        """
        c = _check_confidence(confidence)
        if method not in _PROBABILITY_METHODS:
            raise UnknownNameError("probability interval method", method, _PROBABILITY_METHODS)
        if not allow_nonfinite:
            for name, values in self.outputs.items():
                _check_finite(name, values, "pass allow_nonfinite=True if the predicate "
                                            "decides for them")
        hits = np.asarray(predicate({**self.inputs, **self.outputs}))
        if hits.shape != (self.n,):
            raise InputError(
                f"the predicate must return {self.n} booleans (one per sample), got shape "
                f"{hits.shape}"
            )
        k = int(np.count_nonzero(hits))
        lo, hi = _PROBABILITY_METHODS[method](k, self.n, c)
        p = k / self.n
        return ProbabilityEstimate(p, Interval(min(lo, p), max(hi, p)), k, self.n, method, c)
