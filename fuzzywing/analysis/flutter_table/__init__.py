r"""The flutter summary of one design: V-g and V-f tables in the convention of Nastran SOL 145.

A flutter engineer reads the per-mode blocks of MSC Nastran's flutter summary first: for each
mode branch, the damping ``g`` and the frequency against the flight condition (here the Mach
number at the fixed air data of ``[flight]``). This module builds the same picture from the
piston-theory aeroelastic system of :mod:`fuzzywing.analysis.flutter`:

* the eigenvalues ``p`` of the state matrix ``A(M)`` on a Mach grid, ordered by branch with
  :func:`~fuzzywing.analysis.flutter.track_modes` (eigenvector correlation), branch ``j``
  starting at the in-vacuo mode ``j``;
* the damping ``g = 2 Re(p) / |Im(p)|`` (Nastran's: ``p = omega (g / 2 +- i)``, so ``g`` is
  twice the damping ratio for light damping) and the frequency ``|Im(p)|``;
* the flutter point of :func:`~fuzzywing.analysis.flutter.find_flutter`, inserted exactly into
  the grid, and the branch that crosses there (the critical mode).

:func:`flutter_summary` computes it (:mod:`~fuzzywing.analysis.flutter_table.summary`),
:func:`format_flutter_table` prints it (:mod:`~fuzzywing.analysis.flutter_table.table`) and
:func:`plot_vg` draws the V-g and V-f pictures (:mod:`~fuzzywing.analysis.flutter_table.plots`).
Mode and branch numbers are 0-based in the data (:class:`FlutterSummary`, its frame and
dict) and 1-based in text and plots, as Nastran prints them.
"""

from fuzzywing.analysis.flutter_table.plots import plot_vg
from fuzzywing.analysis.flutter_table.summary import (
    FREQUENCY_MATCH,
    TABLE_MACH_STEP,
    TABLE_OVERSHOOT,
    TABLE_ROW_STEP,
    FlutterSummary,
    flutter_summary,
)
from fuzzywing.analysis.flutter_table.table import format_flutter_table

__all__ = [
    "FREQUENCY_MATCH",
    "TABLE_MACH_STEP",
    "TABLE_OVERSHOOT",
    "TABLE_ROW_STEP",
    "FlutterSummary",
    "flutter_summary",
    "format_flutter_table",
    "plot_vg",
]
