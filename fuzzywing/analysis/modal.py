"""Natural frequencies of the half wing (the constraints of Eq. (1)).

The number of frequencies constrained, ``p``, is the number of ``frequency_<i>_lower`` limits of
the problem (2 for both examples of the paper).
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from functools import lru_cache

import numpy as np

from fuzzywing.analysis.registry import AnalysisContext, register_analysis

__all__ = ["constrained_frequency_count", "modal_analysis"]

_FREQ = re.compile(r"^limits\.frequency_(\d+)_(lower|upper)$")


def constrained_frequency_count(keys: Iterable[str]) -> int:
    """Largest ``i`` of the ``limits.frequency_<i>_lower|upper`` keys (0 when none)."""
    found = [int(m.group(1)) for k in keys if (m := _FREQ.match(k))]
    return max(found, default=0)


@lru_cache(maxsize=32)
def _frequency_count(keys: tuple[str, ...]) -> int:
    """:func:`constrained_frequency_count` of a problem's keys, remembered (they repeat)."""
    return constrained_frequency_count(keys)


@register_analysis("modal", responses={"frequencies": "rad/s"})
def modal_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Natural frequencies ``omega_1 .. omega_p`` (at least two) [rad/s]."""
    p = max(_frequency_count(tuple(ctx.params)), 2)
    return {"frequencies": ctx.modes(p).omega.copy()}
