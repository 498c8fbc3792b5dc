"""Mutation testing of one part of the code with mutmut, run by hand (never in CI).

    python scripts/mutation.py TARGET [--workdir DIR] [--max-children N]

``TARGET`` is a key of :data:`TARGETS` (a module or package of the scoped code and the tests
that exercise it). The repository's tracked files are copied into a scratch folder (default: a
new temporary one), mutmut is configured there for the target alone and run, and the kill rate
is printed as one JSON object: mutants killed (or timed out) over those tested, and the names of
the survivors, which are then looked at one by one (``mutmut show NAME`` in the scratch folder):
each gets a test that kills it, or is listed as an equivalent mutant with its reason
(docs/pins.md, "Mutation testing"). The working tree is never touched.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _analysis_tests(*names: str) -> list[str]:
    """The test files ``tests/fuzzywing/analysis/test_NAME.py`` of ``names``."""
    return [f"tests/fuzzywing/analysis/test_{name}.py" for name in names]


#: target -> (package mutmut copies, the files to mutate within it, the tests to run).
TARGETS: dict[str, tuple[str, list[str], list[str]]] = {
    "montecarlo": ("uncertainty", ["uncertainty/montecarlo.py"], ["tests/uncertainty/"]),
    "interval": ("uncertainty", ["uncertainty/interval.py"], ["tests/uncertainty/"]),
    "penalty": ("optim", ["optim/penalty.py"], ["tests/optim/"]),
    "sqp": ("optim", ["optim/sqp.py"], ["tests/optim/"]),
    "aero": ("fuzzywing", ["fuzzywing/aero/*.py"], ["tests/fuzzywing/aero/"]),
    "structure": ("fuzzywing", ["fuzzywing/structure/*.py", "fuzzywing/structure/*/*.py"],
                  ["tests/fuzzywing/structure/"]),
    "landing": ("fuzzywing", ["fuzzywing/analysis/landing/*.py"],
                ["tests/fuzzywing/analysis/test_landing.py",
                 *_analysis_tests("landing_strut_and_modes", "landing_outputs"), "tests/pins/"]),
    "gust": ("fuzzywing", ["fuzzywing/analysis/gust/*.py"],
             _analysis_tests("gust", "gust_batch", "gust_discrete", "gust_hold", "gust_model",
                             "gust_psd", "gust_root", "gust_closed_forms")),
    "taxiing": ("fuzzywing", ["fuzzywing/analysis/taxiing/*.py"],
                _analysis_tests("taxiing", "taxiing_paths", "taxi_oleo", "taxi_readings",
                                "taxi_stability", "taxi_half_airplane", "taxi_peak_search",
                                "taxi_air_spring_remainder", "taxi_sliding_references")),
    "dynamics": ("fuzzywing", ["fuzzywing/analysis/runway.py", "fuzzywing/analysis/_dynamics.py"],
                 _analysis_tests("runway", "runway_profile_values", "load_case_inputs", "gust",
                                 "taxi_oleo", "taxiing")),
    "flutter": ("fuzzywing", ["fuzzywing/analysis/flutter/*.py"],
                [*_analysis_tests("flutter", "flutter_search", "flutter_closed_form_outcomes",
                                  "flutter_search_mutants", "one_design_path"), "tests/pins/"]),
    "study": ("fuzzywing", ["fuzzywing/study/*.py"], ["tests/fuzzywing/study/"]),
    "trim": ("fuzzywing", ["fuzzywing/analysis/trim.py", "fuzzywing/analysis/weights.py",
                          "fuzzywing/analysis/modal.py"],
             [*_analysis_tests("trim", "tip_deflection", "modal_analysis", "mode_identification",
                               "trim_modal_references"),
              "tests/fuzzywing/test_kernel.py", "tests/pins/"]),
    "analysis_shared": ("fuzzywing", ["fuzzywing/analysis/registry.py",
                                      "fuzzywing/analysis/_numerics.py",
                                      "fuzzywing/analysis/flutter_table/*.py"],
                        [*_analysis_tests("flutter_table", "modal_analysis", "gust_hold",
                                          "taxiing", "landing_outputs", "one_design_path",
                                          "analysis_shared_mutants"),
                         "tests/fuzzywing/test_kernel.py"]),
    # the FE files the whole-structure run did not reach: their mutants run the FE tests only
    "fem": ("fuzzywing", ["fuzzywing/structure/fem/geometry.py", "fuzzywing/structure/fem/wing.py",
                          "fuzzywing/structure/fem/mesh.py"],
            ["tests/fuzzywing/structure/fem/"]),
}

#: The progress line mutmut prints: done/total, then killed, no tests, timeout, suspicious,
#: survived, skipped and caught by the type check, each after its symbol.
_COUNTS = re.compile(r"(\d+)/(\d+)\s+\S+\s+(\d+)\s+\S+\s+(\d+)\s+\S+\s+(\d+)\s+\S+\s+(\d+)\s+\S+\s+"
                     r"(\d+)\s+\S+\s+(\d+)\s+\S+\s+(\d+)")


def _copy_tracked(dest: Path) -> None:
    """Copy the files git tracks (the committed layout, with working-tree contents)."""
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, check=True, capture_output=True,
                           text=True).stdout.splitlines()
    for name in files:
        src = ROOT / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


def _config(package: str, only: list[str], tests: list[str]) -> str:
    # the pins' tests load scripts/regenerate_pins.py and read docs/, so both go along
    others = sorted({"fuzzywing", "uncertainty", "optim"} - {package}) + ["docs", "scripts"]
    lines = ["[mutmut]", f"paths_to_mutate = {package}/",
             "only_mutate = " + "\n    ".join(only),
             "tests_dir = " + "\n    ".join(tests),
             "also_copy = " + "\n    ".join(others)]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("target", choices=sorted(TARGETS))
    parser.add_argument("--workdir", type=Path, default=None,
                        help="scratch folder (default: a new temporary folder)")
    parser.add_argument("--max-children", type=int, default=2)
    args = parser.parse_args(argv)
    package, only, tests = TARGETS[args.target]
    work = args.workdir or Path(tempfile.mkdtemp(prefix=f"mutation-{args.target}-"))
    work.mkdir(parents=True, exist_ok=True)
    _copy_tracked(work)
    (work / "setup.cfg").write_text(_config(package, only, tests))
    run = subprocess.run([sys.executable, "-m", "mutmut", "run", "--max-children",
                          str(args.max_children)], cwd=work, capture_output=True, text=True)
    counts = _COUNTS.findall(run.stdout + run.stderr)
    if run.returncode != 0 or not counts:
        print((run.stdout + run.stderr)[-3000:], file=sys.stderr)
        return 1
    done, total, killed, no_tests, timeout, suspicious, survived, skipped, _ = map(
        int, counts[-1])
    listing = subprocess.run([sys.executable, "-m", "mutmut", "results"], cwd=work,
                             capture_output=True, text=True).stdout
    survivors = [line.split(":")[0].strip() for line in listing.splitlines()
                 if line.strip().endswith("survived")]
    tested = done - skipped - no_tests
    print(json.dumps({
        "target": args.target, "mutants": total, "tested": tested, "killed": killed,
        "timeout": timeout, "suspicious": suspicious, "survived": survived,
        "no_tests": no_tests,
        "kill_rate": round((killed + timeout) / tested, 4) if tested else None,
        "survivors": survivors, "workdir": str(work)}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
