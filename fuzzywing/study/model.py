"""The wing kernel seen as an :mod:`uncertainty` model, and the uncertain inputs of a study.

:class:`KernelModel` maps a dict of input arrays (leading batch axis) -- design variables under
``"design.<name>"`` and parameters under their dotted keys -- to a dict of output arrays: the
flutter Mach number, every constraint ``g.<name>`` and the scalar responses of the paper's
tables. This is the one protocol every uncertainty mode and propagation method calls.
"""

from __future__ import annotations

import re
from collections.abc import Container, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.kernel import Response, registered_responses, response_units
from fuzzywing.problem import FuzzySpec, Problem
from uncertainty import TrapezoidalFuzzy

__all__ = ["DESIGN_PREFIX", "KernelModel", "design_fuzzy", "fuzzy_number", "output_unit_pairs",
           "output_units", "response_outputs", "uncertain_parameters"]

DESIGN_PREFIX = "design."


def response_outputs(resp: Response) -> dict[str, np.ndarray]:
    """Float outputs (B,) of a :class:`~fuzzywing.kernel.Response`: responses and ``g.*``."""
    out: dict[str, np.ndarray] = {}
    for name, value in resp.values.items():
        v = np.asarray(value)
        if v.dtype == bool or not np.issubdtype(v.dtype, np.floating):
            continue
        if v.ndim == 1:
            out[name] = v
        elif name == "frequencies":
            for i in range(v.shape[1]):
                out[f"frequency_{i + 1}"] = v[:, i]
    for name, g in resp.constraints.items():
        out[f"g.{name}"] = np.asarray(g, dtype=float)
    return out


#: The output of one natural frequency, ``frequency_<i>`` (a column of ``frequencies``).
_FREQUENCY = re.compile(r"frequency_\d+")


def _response_of(name: str, known: Container[str]) -> str | None:
    """The response an output is made from (None for a constraint ``g.*`` or an unknown name).

    ``frequency_<i>`` is a column of ``frequencies``, a statistic ``<name>_std`` of ``<name>``.
    """
    if name.startswith("g."):
        return None
    if name in known:
        return name
    if _FREQUENCY.fullmatch(name) and "frequencies" in known:
        return "frequencies"
    base = name.removesuffix("_std")
    return base if base != name and base in known else None


def output_units(resp: Response) -> dict[str, str]:
    """The paper's unit of each output of :func:`response_outputs` (``""`` for a pure number).

    The units ``fuzzywing analyze`` prints (:attr:`Response.display_units`); each
    ``frequency_<i>`` takes that of ``frequencies``, and the ``g.*`` are ratios.
    """
    out = {}
    for name in response_outputs(resp):
        source = _response_of(name, resp.display_units)
        out[name] = "" if source is None else resp.display_units[source]
    return out


def output_unit_pairs(problem: Problem, names: Iterable[str]
                      ) -> tuple[dict[str, str], dict[str, str]]:
    """SI and paper's units of outputs named as :func:`response_outputs` names them.

    For results that hold outputs without their :class:`~fuzzywing.kernel.Response` (a study's
    optimum): the units of the registered analyses (:func:`fuzzywing.kernel.response_units`)
    in the problem's ``unit_system``; ``frequency_<i>`` takes that of ``frequencies``, a
    statistic ``<name>_std`` that of ``<name>``; a constraint ``g.*`` and an unknown name
    have ``""``.
    """
    registered = registered_responses()
    sources = {name: _response_of(name, registered) for name in names}
    si_of, paper_of = response_units({s for s in sources.values() if s is not None},
                                     problem.unit_system)
    si = {name: "" if s is None else si_of[s] for name, s in sources.items()}
    paper = {name: "" if s is None else paper_of[s] for name, s in sources.items()}
    return si, paper


@dataclass
class KernelModel:
    """``inputs -> outputs`` over :func:`fuzzywing.analyze` for one problem.

    Parameters
    ----------
    problem : Problem
        The problem.
    x : numpy.ndarray, shape (n_x,), optional
        Design used for every design variable not among the inputs [SI].
    options : dict, optional
        Overrides of the problem's ``[options]`` passed to the kernel.
    workers : Workers, optional
        Worker processes for large batches (:mod:`fuzzywing.study.parallel`).
    memo : CallMemo, optional
        Answers a call made before with the same inputs
        (:class:`fuzzywing.study.parallel.CallMemo`).
    """

    problem: Problem
    x: np.ndarray | None = None
    options: Mapping[str, object] | None = None
    workers: Any = None
    memo: Any = None
    n_evaluations: int = field(default=0, init=False)

    def _batch(self, inputs: Mapping[str, np.ndarray]) -> tuple[np.ndarray, dict[str, Any]]:
        """The designs (B, n_x) and parameters of a batch of inputs."""
        names = self.problem.design.names
        base = self.problem.design.x0 if self.x is None else np.asarray(self.x, float)
        arrays = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in inputs.items()}
        sizes = {a.shape[0] for a in arrays.values()} or {1}
        if len(sizes) != 1:
            raise FuzzyWingError(f"inputs have different batch sizes {sorted(sizes)}")
        b = sizes.pop()
        x = np.repeat(base[None, :], b, axis=0)
        params = {}
        for key, value in arrays.items():
            if key.startswith(DESIGN_PREFIX):
                x[:, names.index(key[len(DESIGN_PREFIX):])] = value
            else:
                params[key] = value
        return x, params

    def __call__(self, inputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Evaluate the kernel on a batch of inputs; returns the float outputs (B,)."""
        x, params = self._batch(inputs)
        self.n_evaluations += x.shape[0]
        from fuzzywing.study.parallel import kernel_outputs  # it imports this module

        return kernel_outputs(self.problem, x, params, options=self.options,
                              workers=self.workers, memo=self.memo)

    def batches(self, inputs: Iterable[Mapping[str, np.ndarray]]
                ) -> Iterator[dict[str, np.ndarray]]:
        """:meth:`__call__` of each batch of ``inputs``, in order, the pieces sent ahead.

        :func:`fuzzywing.study.parallel.kernel_batches`: the workers go from one batch to the
        next without waiting for this process; the outputs are those of one call per batch.
        """
        from fuzzywing.study.parallel import kernel_batches  # it imports this module

        calls = [self._batch(i) for i in inputs]
        self.n_evaluations += sum(x.shape[0] for x, _ in calls)
        yield from kernel_batches(self.problem, calls, options=self.options,
                                  workers=self.workers, memo=self.memo)


#: Parameters one value of which serves a whole batch: one runway profile is rolled over by
#: every sample (fuzzywing.analysis.runway) and the taxi run has one time grid
#: (fuzzywing.analysis.taxiing.system), so they cannot vary from sample to sample.
BATCH_SHARED = ("options.runway.", "taxi.time_step")


def _batch_shared(key: str) -> bool:
    return any(key == s or (s.endswith(".") and key.startswith(s)) for s in BATCH_SHARED)


def uncertain_parameters(problem: Problem, which: str | Sequence[str]) -> tuple[str, ...]:
    """The parameter keys a study treats as uncertain.

    ``"listed"``: those declared in the file's ``[uncertainty.quantities]``; ``"all"``: every
    scalar parameter with a non-zero spread but those of :data:`BATCH_SHARED`, which keep their
    nominal values; ``"none"``; or an explicit sequence of keys.

    Raises
    ------
    FuzzyWingError
        For an unknown key, or a key of :data:`BATCH_SHARED` named explicitly or listed.
    """
    if isinstance(which, str):
        if which == "none":
            return ()
        if which == "listed":
            listed = problem.raw.get("uncertainty", {}).get("quantities", {})
            keys = tuple(k for k in problem.params if k in listed)
        elif which == "all":
            return tuple(k for k, p in problem.params.items()
                         if p.fuzzy is not None and p.fuzzy.upper > p.fuzzy.lower
                         and not _batch_shared(k))
        else:
            raise FuzzyWingError(f"uncertain={which!r}: expected 'listed', 'all', 'none' or "
                                 f"keys")
    else:
        keys = tuple(which)
    unknown = [k for k in keys if k not in problem.params]
    if unknown:
        raise FuzzyWingError(f"uncertain parameter {unknown[0]!r} is not a parameter of "
                             f"{problem.name}")
    shared = [k for k in keys if _batch_shared(k)]
    if shared:
        raise FuzzyWingError(f"uncertain parameter {shared[0]!r} cannot vary between the "
                             f"samples of a study: one value serves every sample of a batch "
                             f"(one runway, one taxi time grid)")
    return keys


def fuzzy_number(spec: FuzzySpec) -> TrapezoidalFuzzy:
    """A problem file's fuzzy number as an :mod:`uncertainty` fuzzy number [SI].

    The trapezoid ``(lower, core_lower, core_upper, upper)``: a triangle has a one-point core
    (its nominal value), an interval a core equal to its support.
    """
    return TrapezoidalFuzzy(spec.lower, spec.core_lower, spec.core_upper, spec.upper)


def design_fuzzy(problem: Problem, x: np.ndarray) -> dict[str, FuzzySpec]:
    """Each design variable as a triangle ``x -+ tolerance`` about the design ``x`` [SI].

    A triangle (not an interval) so that the alpha = 1 cut is the crisp design, which makes the
    alpha = 1 level of a sweep the deterministic problem.
    """
    out = {}
    for v, xi in zip(problem.design.variables, np.asarray(x, float), strict=True):
        out[DESIGN_PREFIX + v.name] = FuzzySpec("triangular", xi - v.tolerance, xi, xi,
                                                xi + v.tolerance)
    return out
