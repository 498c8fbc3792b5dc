"""Regenerate the regression pins of the documented numbers and the doc tables made from them.

    python scripts/regenerate_pins.py [GROUP ...] [--check]

Every table of computed results in ``docs/example1.md``, ``docs/example2.md``,
``docs/loads.md`` and ``docs/results.md`` is a *group* of ``tests/pins/documented.py``: a
producer that computes the table's numbers from the code and a renderer that prints the table.
Without ``--check`` the script computes the groups named (default: all), writes their values
into ``tests/pins/values.json`` and rewrites each group's table in its doc, between the markers
``<!-- pins:GROUP -->`` and ``<!-- /pins:GROUP -->``; it prints the pins that moved and the
table lines that changed, for review. With ``--check`` it writes nothing and exits 1, listing
the groups whose computed values differ from the pins beyond the relative tolerance (1e-6) or
whose doc table differs from the rendering of the pins. docs/pins.md describes the mechanism.
"""

from __future__ import annotations

import argparse
import difflib
import importlib.util
import json
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

from fuzzywing.io import atomic_write_text

#: The repository's root folder (this file is ``scripts/regenerate_pins.py``).
ROOT = Path(__file__).resolve().parents[1]
#: Where the producers, the renderers and the pins live, relative to the root.
PINS = Path("tests") / "pins"
#: Module name under which ``tests/pins/documented.py`` is loaded (tests and script share it).
MODULE = "fuzzywing_pins_documented"

Pins = dict[str, dict[str, Any]]


def load_documented(root: Path = ROOT) -> ModuleType:
    """Import ``tests/pins/documented.py`` by path (the tests folder is no package).

    The module is registered in :data:`sys.modules` first, as :mod:`dataclasses` needs, and
    reused when it is already there, so that the tests and this script share one copy.
    """
    loaded = sys.modules.get(MODULE)
    if loaded is not None:
        return loaded
    path = root / PINS / "documented.py"
    spec = importlib.util.spec_from_file_location(MODULE, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[MODULE] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[MODULE]
        raise
    return module


def read_pins(path: Path) -> Pins:
    """The pinned values ``{group: {name: value}}`` of ``path`` (empty if there is none)."""
    if not path.exists():
        return {}
    pins: Pins = json.loads(path.read_text())
    return pins


def pins_text(pins: Mapping[str, Mapping[str, Any]]) -> str:
    """``pins`` as the text of ``values.json``: one name per line, NaN written as ``NaN``."""
    return json.dumps(pins, indent=2, allow_nan=True) + "\n"


def compute(groups: Mapping[str, Any], names: Sequence[str],
            log: Callable[[str], None]) -> dict[str, dict[str, Any]]:
    """Run the producers of ``names``; log the number of pins and the seconds of each."""
    values = {}
    for name in names:
        t0 = time.perf_counter()
        values[name] = groups[name].produce()
        log(f"{name}: {len(values[name])} pins in {time.perf_counter() - t0:.2f} s")
    return values


def _table_diff(old: str, new: str, name: str) -> list[str]:
    return list(difflib.unified_diff(old.split("\n"), new.split("\n"), f"{name} (doc)",
                                     f"{name} (rendered)", lineterm="", n=0))


def check(root: Path, names: Sequence[str], log: Callable[[str], None]) -> int:
    """Compare the computed values with the pins and the doc tables with the rendered pins.

    Returns
    -------
    int
        0 when every group reproduces, 1 otherwise (the failing groups are logged).

    """
    doc = load_documented()
    pins = read_pins(root / PINS / "values.json")
    values = compute(doc.GROUPS, names, log)
    failing: dict[str, list[str]] = {}
    for name in names:
        group = doc.GROUPS[name]
        if name not in pins:
            failing[name] = ["not pinned in values.json"]
            continue
        reasons = doc.differences(pins[name], values[name])
        try:
            shown = doc.doc_table((root / group.doc).read_text(), name)
        except ValueError as exc:
            reasons.append(f"{group.doc}: {exc}")
        else:
            rendered = group.render(pins[name])
            if shown != rendered:
                reasons.append(f"the table in {group.doc} differs from the rendered pins:")
                reasons += _table_diff(shown, rendered, name)
        if reasons:
            failing[name] = reasons
    for name, reasons in failing.items():
        log(f"FAIL {name}")
        log("\n".join(f"    {r}" for r in reasons))
    if failing:
        log(f"{len(failing)} group(s) out of date: {' '.join(failing)}")
        return 1
    log(f"{len(names)} group(s) reproduce their pins and doc tables")
    return 0


def regenerate(root: Path, names: Sequence[str], log: Callable[[str], None]) -> int:
    """Recompute ``names``, write them into ``values.json`` and rewrite their doc tables.

    The other groups' pins are kept; ``values.json`` and every changed doc are written
    atomically (a temporary file in the same folder, then ``os.replace``).
    """
    doc = load_documented()
    path = root / PINS / "values.json"
    old = read_pins(path)
    values = compute(doc.GROUPS, names, log)
    for name in names:
        if name in old:
            for line in doc.differences(old[name], values[name]):
                log(f"  {name}.{line}")
    dropped = [g for g in old if g not in doc.GROUPS]
    for g in dropped:
        log(f"dropping pins of {g!r}, which is no group any more")
    # the file keeps the groups in the order of documented.GROUPS
    new = {g: values[g] if g in values else old[g] for g in doc.GROUPS
           if g in values or g in old}
    if pins_text(new) != (path.read_text() if path.exists() else ""):
        atomic_write_text(path, pins_text(new))
        log(f"wrote {path.relative_to(root)}")
    for doc_path in sorted({doc.GROUPS[n].doc for n in names}):
        text = (root / doc_path).read_text()
        updated = text
        for name in (n for n in names if doc.GROUPS[n].doc == doc_path):
            rendered = doc.GROUPS[name].render(values[name])
            shown = doc.doc_table(updated, name)
            if shown != rendered:
                log("\n".join(_table_diff(shown, rendered, name)))
                updated = doc.replace_table(updated, name, rendered)
        if updated != text:
            atomic_write_text(root / doc_path, updated)
            log(f"rewrote tables in {doc_path}")
    return 0


def main(argv: Sequence[str] | None = None, root: Path = ROOT) -> int:
    """Command line: ``[GROUP ...] [--check]``; ``root`` is the repository (tests pass a copy)."""
    groups = load_documented().GROUPS
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("groups", nargs="*", metavar="GROUP",
                        help=f"groups to compute (default: all): {', '.join(groups)}")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if a group differs from its pins or its "
                             "doc table from their rendering")
    args = parser.parse_args(argv)
    unknown = [g for g in args.groups if g not in groups]
    if unknown:
        parser.error(f"unknown group(s) {', '.join(unknown)}; known: {', '.join(groups)}")
    names = list(dict.fromkeys(args.groups)) or list(groups)

    def log(message: str) -> None:
        print(message, flush=True)

    return check(root, names, log) if args.check else regenerate(root, names, log)


if __name__ == "__main__":
    sys.exit(main())
