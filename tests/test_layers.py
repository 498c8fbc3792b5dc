"""The packages' layering: fuzzywing uses only the public API of uncertainty and optim, and
neither of those imports fuzzywing (ARCHITECTURE: one direction of dependency)."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _imports(package: str):
    """(file, module, names) of every ``from X import ...`` and ``import X`` in a package."""
    for path in sorted((ROOT / package).rglob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                yield path, node.module, [a.name for a in node.names]
            elif isinstance(node, ast.Import):
                for a in node.names:
                    yield path, a.name, []


@pytest.mark.parametrize("lower", ["uncertainty", "optim"])
def test_fuzzywing_uses_only_the_public_api_of(lower):
    public = set(importlib.import_module(lower).__all__)
    bad = []
    for path, module, names in _imports("fuzzywing"):
        if module == lower:
            bad += [f"{path.relative_to(ROOT)}: {n}" for n in names if n not in public]
        elif module.startswith(lower + "."):
            bad.append(f"{path.relative_to(ROOT)}: {module}")
    assert not bad, "non-public names imported:\n" + "\n".join(bad)


@pytest.mark.parametrize("package,forbidden", [("uncertainty", ("fuzzywing",)),
                                               ("optim", ("fuzzywing", "uncertainty"))])
def test_the_lower_packages_do_not_import_the_upper_ones(package, forbidden):
    bad = [f"{p.relative_to(ROOT)}: {m}" for p, m, _ in _imports(package)
           if m.split(".")[0] in forbidden]
    assert not bad, "\n".join(bad)
