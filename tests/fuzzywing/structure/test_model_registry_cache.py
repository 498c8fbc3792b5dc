"""The model registry resolves a ``"module:function"`` entry on first use and keeps the builder."""

from __future__ import annotations

import importlib

import fuzzywing.structure as structure
from fuzzywing.structure import beam as beam_module


def test_entries_are_resolved_once(monkeypatch):
    reg = structure._ModelRegistry({"beam": "fuzzywing.structure.beam:build"})
    imports = []
    real = importlib.import_module

    def counting(name, *args):
        imports.append(name)
        return real(name, *args)

    monkeypatch.setattr(importlib, "import_module", counting)
    for _ in range(3):
        assert reg["beam"] is beam_module.build
    assert imports == ["fuzzywing.structure.beam"]
