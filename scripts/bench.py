"""Speed figures of the project, printed as one JSON object of named figures.

Run by hand: ``python scripts/bench.py [GROUP ...]``. Each module ``scripts/benchmarks/NAME.py``
defines ``run() -> dict[str, float | int | str]``; its figures appear as ``"NAME.figure"``.
Timing is not asserted anywhere in the test suite: this script is where speed is measured.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent / "benchmarks"


def discover() -> dict[str, Path]:
    """Benchmark groups by name."""
    return {p.stem: p for p in sorted(HERE.glob("*.py")) if not p.stem.startswith("_")}


def main(argv: list[str] | None = None) -> int:
    groups = discover()
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("groups", nargs="*", metavar="GROUP",
                        help=f"groups to run (default: all of {', '.join(groups)})")
    args = parser.parse_args(argv)
    unknown = [g for g in args.groups if g not in groups]
    if unknown:
        parser.error(f"unknown group(s) {', '.join(unknown)}; available: {', '.join(groups)}")
    out: dict[str, object] = {"python": platform.python_version(), "machine": platform.machine()}
    for name in args.groups or list(groups):
        spec = importlib.util.spec_from_file_location(f"_bench_{name}", groups[name])
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        t0 = time.perf_counter()
        figures = module.run()
        out.update({f"{name}.{k}": v for k, v in figures.items()})
        out[f"{name}._seconds"] = round(time.perf_counter() - t0, 3)
        print(f"{name}: done", file=sys.stderr)
    print(json.dumps(out, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
