"""Structural models of the half wing and the registry that builds them from a problem.

``MODELS`` maps the problem file's ``[problem].model`` to a builder
``build(problem, x, params) -> StructuralModel`` with ``x`` of shape (B, n_x) in SI and
``params`` a dict of dotted keys to arrays (B,) in SI (every key of ``problem.params``).
Builders are imported lazily, so a model whose module is missing only fails when it is asked
for.

``DECLARATIONS`` maps a model to the module that declares what the loader checks a problem file
against before any model is built: ``design_dimensions(names, values)`` (the pint dimension of
each design variable), ``design_names_error(names, values)`` (whether the variables fit the
model) and ``free_dofs(options, values)`` (the model's size, the most modes it has; the
option that sets it is ``SIZE_OPTION``), with ``values`` the problem's SI data by dotted key.
A model without declarations is loaded unchecked on these points.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from types import ModuleType
from typing import TYPE_CHECKING, Any

from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure.base import AeroSurface, ModalResult, StructuralModel

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from fuzzywing.problem import Problem

__all__ = ["DECLARATIONS", "MODELS", "AeroSurface", "ModalResult", "StructuralModel",
           "build_model", "declarations"]

Builder = Callable[["Problem", "np.ndarray", Mapping[str, "np.ndarray"]], StructuralModel]


class _ModelRegistry(Mapping[str, Builder]):
    """Name -> builder; entries are ``"module:function"`` strings resolved on first use."""

    def __init__(self, entries: dict[str, str]) -> None:
        self._entries: dict[str, str | Builder] = dict(entries)

    def register(self, name: str, builder: str | Builder) -> None:
        """Add (or replace) the builder of ``name`` (a callable or ``"module:function"``)."""
        self._entries[name] = builder

    def __getitem__(self, name: str) -> Builder:
        if name not in self._entries:
            raise UnknownNameError("structural model", name, list(self._entries))
        entry = self._entries[name]
        if isinstance(entry, str):
            module, _, func = entry.partition(":")
            entry = getattr(importlib.import_module(module), func)
            self._entries[name] = entry
        return entry

    def __iter__(self) -> Any:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)


#: The structural models by name (``[problem].model``).
MODELS = _ModelRegistry({
    "beam": "fuzzywing.structure.beam:build",
    "fem": "fuzzywing.structure.fem:build",
})


#: The module declaring each model's design-variable dimensions and size (see the module's
#: docstring), imported on first use; ``DECLARATIONS[name] = "module"`` adds a model's.
DECLARATIONS: dict[str, str] = {
    "beam": "fuzzywing.structure.beam",
    "fem": "fuzzywing.structure.fem.wing",
}


def declarations(model: str) -> ModuleType | None:
    """The module of :data:`DECLARATIONS` for ``model``, or None if it declares nothing."""
    name = DECLARATIONS.get(model)
    return None if name is None else importlib.import_module(name)


def build_model(problem: Problem, x: np.ndarray, params: Mapping[str, np.ndarray]
                ) -> StructuralModel:
    """Build the structural model of ``problem`` for designs ``x`` (B, n_x) and ``params``."""
    return MODELS[problem.model](problem, x, params)
