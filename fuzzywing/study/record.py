"""The per-evaluation record of a study: one CSV row for every point the kernel evaluates.

Like Dakota's tabular data file or OpenMDAO's case recorder: every kernel call a study makes
(the optimizer's points and finite-difference batches, every vertex of an interval box, every
Monte Carlo sample, the re-check at the optimum) appends its rows to a CSV file while the study
runs. A batch call of ``B`` points gives ``B`` rows.

Columns, in this order:

- ``call``: number of the kernel call the row came from, from 1 (a resumed file goes on
  counting);
- ``point``: the row's place in its call's batch, from 0;
- ``stage``: what the call was for: ``start`` (the start design, which names the constraints
  and scales the objective), ``optimizer`` (the points the optimizer asks for; its first, the
  start design, is not analysed again: :class:`~fuzzywing.study.parallel.CallMemo`),
  ``optimum`` (the final evaluation at the optimum) or ``check`` (the independent re-check
  sample);
- the tags, columns of the caller's choice (the sweep adds ``alpha``, the level);
- the design variables, ``<name> [<unit>]`` in the paper's unit of each (``T [ft]``);
- the parameters the study treats as uncertain, ``<key> [<unit>]`` in the unit of the problem
  file (the paper's); the others keep their nominal values;
- the responses, ``<name> [<unit>]`` in the paper's units that ``fuzzywing analyze`` prints
  (:data:`fuzzywing.units.DISPLAY_UNITS` in the problem's ``unit_system``: Example 1's
  ``stress_taxi [lbf/ft**2]``, ``taxi_tire_force [lbf]``; ``flutter_mach`` and other pure
  numbers carry no unit), then every constraint ``g.<name>`` (a ratio, no unit).

Units are written in pint's syntax without spaces (:func:`fuzzywing.units.column_label`), so
that ``fuzzywing.units.ureg.Unit`` reads them back.

Every cell holds one number (``nan`` where the kernel returned NaN). The parent process is
the only writer: calls that run on worker processes send their batches back
(:func:`collecting`, :func:`replay`) and the parent writes them. Each call's rows are written
with one ``write`` and the file is closed after it, so a reader (``pandas.read_csv`` during the
run) sees every finished call; :func:`read_record` drops a last line still being written.

The studies find the record through a context variable: :func:`recording` makes a record (or
a :class:`Collector`) the one that :func:`~fuzzywing.study.parallel.kernel_outputs`, the single
point where the study layer calls the kernel, reports to.
"""

from __future__ import annotations

import csv
import io
import logging
import os
import re
import threading
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import AbstractContextManager, contextmanager, nullcontext
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import pandas as pd

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.problem import Problem
from fuzzywing.units import column_label, from_si

__all__ = ["RECORD_NAME", "STAGES", "Batch", "Collector", "EvaluationRecord", "collecting",
           "open_record", "read_record", "recording", "replay", "stage"]

log = logging.getLogger(__name__)

#: File name of the record in a study's output folder.
RECORD_NAME = "evaluations.csv"
#: The values of the ``stage`` column.
STAGES = ("start", "optimizer", "optimum", "check")
#: Leading columns of every record, before the tags.
FIXED = ("call", "point", "stage")
#: A stage name that csv writes as it is (no delimiter, quote or line break to quote).
_PLAIN = re.compile(r"[\w.\-]*")


@dataclass(frozen=True)
class Batch:
    """One kernel call: its inputs and outputs, all in SI.

    Attributes
    ----------
    x : numpy.ndarray, shape (B, n_x)
        Designs [SI].
    params : dict[str, numpy.ndarray]
        The parameters passed to the kernel, each broadcast to (B,) [SI].
    outputs : dict[str, numpy.ndarray]
        :func:`~fuzzywing.study.model.response_outputs`, each (B,) [SI].
    units : dict[str, str]
        The paper's unit of each output (:func:`~fuzzywing.study.model.output_units`).
    stage : str or None
        The stage the call was made in, if one was set where it ran.
    """

    x: np.ndarray
    params: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    units: dict[str, str]
    stage: str | None

    @property
    def size(self) -> int:
        """Number of points ``B``."""
        return int(self.x.shape[0])


class _Sink(Protocol):
    def add(self, batch: Batch) -> None: ...


_SINK: ContextVar[_Sink | None] = ContextVar("fuzzywing_record_sink", default=None)
_STAGE: ContextVar[str | None] = ContextVar("fuzzywing_record_stage", default=None)


@contextmanager
def recording(sink: _Sink | None) -> Iterator[None]:
    """Report every kernel call made in this block (in this thread) to ``sink``.

    ``None`` leaves the record of an enclosing block in place.
    """
    if sink is None:
        yield
        return
    token = _SINK.set(sink)
    try:
        yield
    finally:
        _SINK.reset(token)


@contextmanager
def stage(name: str) -> Iterator[None]:
    """Mark the kernel calls of this block with ``name`` (one of :data:`STAGES`)."""
    if name not in STAGES:
        raise FuzzyWingError(f"unknown record stage {name!r}; one of {', '.join(STAGES)}")
    token = _STAGE.set(name)
    try:
        yield
    finally:
        _STAGE.reset(token)


def active() -> bool:
    """Whether a record or collector receives the kernel calls made here."""
    return _SINK.get() is not None


def emit(x: np.ndarray, params: Mapping[str, Any], outputs: Mapping[str, np.ndarray],
         units: Mapping[str, str]) -> None:
    """Report one kernel call (SI inputs and outputs) to the active record, if any."""
    sink = _SINK.get()
    if sink is None:
        return
    x = np.atleast_2d(np.asarray(x, dtype=float))
    b = x.shape[0]
    arrays = {}
    for key, value in params.items():
        v = np.asarray(value, dtype=float)
        if v.ndim > 1 or (v.ndim == 1 and v.shape[0] != b):
            continue  # list-valued data (a polyline), not one number per point
        arrays[key] = np.broadcast_to(v, (b,)).copy()
    sink.add(Batch(x.copy(), arrays, {k: np.asarray(v, dtype=float).copy()
                                      for k, v in outputs.items()},
                   dict(units), _STAGE.get()))


class Collector:
    """Keeps the batches of the kernel calls made in a worker, for the parent to write."""

    def __init__(self) -> None:
        self.batches: list[Batch] = []

    def add(self, batch: Batch) -> None:
        """Keep ``batch``."""
        self.batches.append(batch)


@contextmanager
def collecting() -> Iterator[Collector]:
    """Collect the kernel calls of this block (in a worker process or thread)."""
    collector = Collector()
    with recording(collector):
        yield collector


def replay(batches: Iterable[Batch]) -> None:
    """Report batches collected elsewhere to the active record, in order."""
    sink = _SINK.get()
    if sink is None:
        return
    here = _STAGE.get()
    for batch in batches:
        # a worker that ran a whole study set its own stages; a piece of one did not
        sink.add(batch if batch.stage is not None else
                 Batch(batch.x, batch.params, batch.outputs, batch.units, here))


class EvaluationRecord:
    """A CSV file that receives one row per point the kernel evaluates.

    Parameters
    ----------
    path : path
        The CSV file.
    problem : Problem
        The problem of the study (the design variables' and parameters' units).
    parameters : sequence of str
        Dotted keys of the parameter columns: those the study varies. A kernel call that
        passes any other parameter is an error (its row could not say what was evaluated).
    append : bool
        Continue an existing file (a resumed run): its header must be this record's, and the
        ``call`` count goes on from its last row. Otherwise an existing file is replaced.
    tags : sequence of str
        Names of extra columns, set with :meth:`tagged` (``nan`` outside it).

    Raises
    ------
    FuzzyWingError
        On append, if the file's columns differ from this record's (another problem or
        other uncertain parameters).
    """

    def __init__(self, path: str | Path, problem: Problem, parameters: Sequence[str] = (), *,
                 append: bool = False, tags: Sequence[str] = ()) -> None:
        self.path = Path(path)
        self.problem = problem
        self.parameters = tuple(dict.fromkeys(parameters))
        unknown = [k for k in self.parameters if k not in problem.params]
        if unknown:
            raise FuzzyWingError(f"record: {unknown[0]!r} is not a parameter of {problem.name}")
        # list-valued data (the FE wing's polylines) are not one number per row: no column
        self.parameters = tuple(k for k in self.parameters
                                if np.ndim(problem.params[k].value) == 0)
        self.tags = tuple(tags)
        self._tag_values: dict[str, Any] = {}
        self._columns: list[str] | None = None
        self._outputs: tuple[str, ...] = ()
        self._lock = threading.Lock()
        #: Rows and calls written by this object.
        self.n_rows = 0
        self.n_calls = 0
        self._existing: list[str] | None = None
        self._first_call = 1
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if append and self.path.exists() and self.path.stat().st_size > 0:
            self._existing, last = _repair_and_read(self.path)
            self._first_call = last + 1
        elif self.path.exists():
            self.path.unlink()  # a new study: the record of an earlier one would mislead

    @property
    def columns(self) -> list[str] | None:
        """The header, known after the first call (or from the file being continued)."""
        return self._columns if self._columns is not None else self._existing

    @contextmanager
    def tagged(self, **values: Any) -> Iterator[None]:
        """Fill the tag columns with ``values`` for the calls of this block."""
        bad = sorted(set(values) - set(self.tags))
        if bad:
            raise FuzzyWingError(f"record: unknown tag(s) {', '.join(bad)}; the record has "
                                 f"{', '.join(self.tags) or 'none'}")
        before = dict(self._tag_values)
        self._tag_values.update(values)
        try:
            yield
        finally:
            self._tag_values = before

    def _header(self, batch: Batch) -> list[str]:
        design = [column_label(v.name, v.unit) for v in self.problem.design.variables]
        params = [column_label(k, self.problem.params[k].unit) for k in self.parameters]
        self._outputs = tuple(batch.outputs)
        outputs = [column_label(k, batch.units.get(k, "")) for k in self._outputs]
        return [*FIXED, *self.tags, *design, *params, *outputs]

    def add(self, batch: Batch) -> None:
        """Append one call's rows and write them out."""
        with self._lock:
            self._add(batch)

    def _add(self, batch: Batch) -> None:
        n_x = len(self.problem.design)
        if batch.x.shape[1] != n_x:
            raise FuzzyWingError(f"record: a batch of {batch.x.shape[1]} design variables for "
                                 f"{self.problem.name}, which has {n_x}")
        extra = sorted(set(batch.params) - set(self.parameters))
        if extra:
            raise FuzzyWingError(f"record: the kernel was passed parameter {extra[0]!r}, "
                                 f"which has no column (columns: "
                                 f"{', '.join(self.parameters) or 'none'})")
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        if self._columns is None:
            header = self._header(batch)
            if self._existing is not None and self._existing != header:
                raise FuzzyWingError(
                    f"record {self.path}: cannot continue it: its columns differ from this "
                    f"study's (another problem or other uncertain parameters); choose another "
                    f"file or remove it")
            if self._existing is None:
                writer.writerow(header)
            self._columns = header
        elif set(batch.outputs) != set(self._outputs):
            # the same outputs in another order are written by name, under the header's order
            raise FuzzyWingError(f"record: the kernel's outputs changed between calls: "
                                 f"{list(self._outputs)} then {list(batch.outputs)}")
        b = batch.size
        call = self._first_call + self.n_calls
        stage_name = batch.stage or ""
        cols: list[np.ndarray] = []  # the numbers after the fixed columns
        for t in self.tags:
            cols.append(np.full(b, float(self._tag_values.get(t, np.nan))))
        for i, v in enumerate(self.problem.design.variables):
            cols.append(np.asarray(from_si(batch.x[:, i], v.unit) if v.unit else batch.x[:, i]))
        for k in self.parameters:
            p = self.problem.params[k]
            si = batch.params[k] if k in batch.params else np.full(b, float(p.value))
            cols.append(np.asarray(from_si(si, p.unit) if p.unit else si))
        for k in self._outputs:
            unit = batch.units.get(k, "")
            out = batch.outputs[k]
            cols.append(np.asarray(from_si(out, unit) if unit else out))
        if _PLAIN.fullmatch(stage_name):
            # each cell as csv.writer writes it -- tolist() gives Python floats, written by
            # repr (the shortest round trip) -- but column by column, a quarter faster than
            # the writer's cell by cell; no cell needs quoting (numbers, a plain stage name)
            cells = [[str(call)] * b, list(map(str, range(b))), [stage_name] * b]
            cells += [list(map(repr, c.tolist())) for c in cols]
            text.write("".join(f"{line}\n" for line in map(",".join, zip(*cells, strict=True))))
        else:
            writer.writerows(zip([call] * b, range(b), [stage_name] * b,
                                 *(c.tolist() for c in cols), strict=True))
        _append(self.path, text.getvalue().encode("utf-8"))
        self.n_calls += 1
        self.n_rows += b


def _append(path: Path, data: bytes) -> None:
    """Append ``data`` with one ``write`` (repeated only if the OS writes part of it)."""
    # 0o666 less the umask (the OS applies it): the mode open() gives a new file
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
    finally:
        os.close(fd)


def _repair_and_read(path: Path) -> tuple[list[str], int]:
    """Header and last ``call`` of a record to continue; drops a last row cut off by a kill.

    A run killed while writing can leave a line without its newline: appending after it would
    merge two rows, so the file is cut back to its last whole line.
    """
    with open(path, "rb+") as fh:
        fh.seek(0, os.SEEK_END)
        size = fh.tell()
        tail_start = max(0, size - 65536)
        fh.seek(tail_start)
        tail = fh.read()
        if not tail.endswith(b"\n"):
            cut = tail.rfind(b"\n")
            if cut < 0 and tail_start == 0:
                raise FuzzyWingError(f"record {path}: not a record (no whole line)")
            keep = tail_start + cut + 1
            log.warning("%s: its last row was cut off (a killed run); it is dropped", path)
            fh.truncate(keep)
            tail = tail[:cut + 1]
        fh.seek(0)
        header_line = fh.readline().decode("utf-8")
    header = next(csv.reader([header_line]))
    if list(header[:len(FIXED)]) != list(FIXED):
        raise FuzzyWingError(f"record {path}: not a record (its header starts "
                             f"{header[:len(FIXED)]})")
    lines = tail.rstrip(b"\n").split(b"\n")
    last = lines[-1].decode("utf-8") if lines else ""
    first = last.split(",", 1)[0]
    try:
        call = int(first)
    except ValueError:  # the header alone: no call yet
        call = 0
    return header, call


def read_record(path: str | Path) -> pd.DataFrame:
    """The rows of a record as a DataFrame, also while a study is writing it.

    Only whole lines are read: a last row still being written is left out.
    """
    data = Path(path).read_bytes()
    end = data.rfind(b"\n")
    return pd.read_csv(io.BytesIO(data[:end + 1]))


def open_record(record: str | Path | EvaluationRecord | None, problem: Problem,
                parameters: Sequence[str]) -> AbstractContextManager[Any]:
    """The block of a study that writes its kernel calls to ``record``.

    A path starts a new record with the study's ``parameters`` as columns; an
    :class:`EvaluationRecord` is used as it is; ``None`` keeps the record of the caller (a
    sweep's), if any.
    """
    if record is None:
        return nullcontext()
    if not isinstance(record, EvaluationRecord):
        record = EvaluationRecord(record, problem, parameters)
    return recording(record)
