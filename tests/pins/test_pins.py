"""Regression pins of every documented number, and the doc tables in step with them.

Each group of ``documented.py`` is one table of the docs. The tests recompute each group and
compare it with ``values.json`` (floats to a relative 1e-6, integers and booleans exactly, NaN
equal to NaN), and render each group's table from ``values.json`` and compare it with the text
between its markers in the doc, so that a physics change, an edit of the pins or an edit of a
doc table alone fails. ``python scripts/regenerate_pins.py`` updates both (docs/pins.md).
"""

from __future__ import annotations

import importlib.util
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
VALUES = Path(__file__).resolve().parent / "values.json"


def _load_script():
    name = "fuzzywing_regenerate_pins"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / "regenerate_pins.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


script = _load_script()
documented = script.load_documented()
GROUPS = documented.GROUPS
PINS = json.loads(VALUES.read_text())


def _by_group(slow_marks: bool):
    return [pytest.param(name, marks=pytest.mark.slow if (slow_marks and g.slow) else (),
                         id=name) for name, g in GROUPS.items()]


@pytest.mark.parametrize("name", _by_group(slow_marks=True))
def test_group_reproduces_its_pins(name):
    """The numbers of the table, computed now, are the pinned ones."""
    assert name in PINS, f"{name} is not pinned; run scripts/regenerate_pins.py {name}"
    problems = documented.differences(PINS[name], GROUPS[name].produce())
    assert not problems, (f"{name} ({GROUPS[name].doc}, {GROUPS[name].table}) moved; after an "
                          f"intended change run scripts/regenerate_pins.py {name}:\n"
                          + "\n".join(problems))


@pytest.mark.parametrize("name", _by_group(slow_marks=False))
def test_doc_table_is_the_rendering_of_the_pins(name):
    """The table between the group's markers is exactly what the pins render to."""
    group = GROUPS[name]
    shown = documented.doc_table((ROOT / group.doc).read_text(), name)
    assert shown == group.render(PINS[name]), (
        f"the table of {name} in {group.doc} is not the rendering of values.json; run "
        f"scripts/regenerate_pins.py {name} rather than editing either by hand")


def test_every_marker_has_a_group_and_every_group_a_pin():
    markers = {}
    for path in sorted((ROOT / "docs").glob("*.md")):
        # a marker is a line of its own (docs/pins.md quotes the syntax inside a sentence)
        for name in re.findall(r"^\s*<!-- pins:([\w.-]+) -->\s*$", path.read_text(), re.M):
            markers.setdefault(name, []).append(path.relative_to(ROOT).as_posix())
    assert set(markers) == set(GROUPS), "doc markers and groups differ"
    for name, docs in markers.items():
        assert docs == [GROUPS[name].doc], (name, docs)
    assert list(PINS) == list(GROUPS), "values.json holds other groups than documented.py"


@pytest.mark.parametrize("name", _by_group(slow_marks=False))
def test_every_pin_is_shown_in_its_table(name):
    """Changing any one pin changes the rendered table: no pin is computed but never printed."""
    pins = PINS[name]
    render = GROUPS[name].render
    base = render(pins)
    hidden = []
    for key, value in pins.items():
        if isinstance(value, bool):
            other = not value
        elif isinstance(value, int):
            other = value + 1
        else:
            other = 1.5 * value + 1.0 if math.isfinite(value) else 1.0
        if render({**pins, key: other}) == base:
            hidden.append(key)
    assert not hidden, f"pins of {name} that its table does not show: {hidden}"


def test_comparison_rules():
    diff = documented.differences
    assert diff({"a": 1.0}, {"a": 1.0 + 5e-7}) == []
    assert diff({"a": 1.0}, {"a": 1.0 + 2e-6}) != []
    assert diff({"a": -3e6}, {"a": -3e6 * (1 + 2e-6)}) != []
    assert diff({"a": math.nan}, {"a": math.nan}) == []
    assert diff({"a": math.nan}, {"a": 1.0}) != [] and diff({"a": 1.0}, {"a": math.nan}) != []
    assert diff({"a": 0.0}, {"a": 1e-300}) != []  # no absolute tolerance
    assert diff({"n": 1248}, {"n": 1248}) == []
    assert diff({"n": 1248}, {"n": 1249}) != []
    assert diff({"n": 3}, {"n": 3.0}) != []  # a count stays a count
    assert diff({"f": True}, {"f": True}) == []
    assert diff({"f": True}, {"f": 1}) != [] and diff({"f": True}, {"f": False}) != []
    assert diff({"a": 1.0}, {}) != [] and diff({}, {"a": 1.0}) != []


def test_markers_keep_the_indentation_of_a_list_item():
    text = "- item:\n\n  <!-- pins:g -->\n  | a |\n  |---|\n  <!-- /pins:g -->\n\nafter\n"
    assert documented.doc_table(text, "g") == "| a |\n|---|"
    new = documented.replace_table(text, "g", "| b |\n|---|\n| 1 |")
    assert new == "- item:\n\n  <!-- pins:g -->\n  | b |\n  |---|\n  | 1 |\n  <!-- /pins:g -->\n\nafter\n"
    with pytest.raises(ValueError, match="markers"):
        documented.doc_table(text + "<!-- pins:g -->\n", "g")
    with pytest.raises(ValueError, match="markers"):
        documented.doc_table("no markers here", "g")


@pytest.fixture
def repo_copy(tmp_path):
    """The docs and the pins copied to a scratch root, for the script to work on."""
    shutil.copytree(ROOT / "docs", tmp_path / "docs", ignore=shutil.ignore_patterns("*.png"))
    (tmp_path / "tests" / "pins").mkdir(parents=True)
    shutil.copy(VALUES, tmp_path / "tests" / "pins" / "values.json")
    return tmp_path


def test_script_check_finds_a_moved_pin_and_an_edited_table(repo_copy, capsys):
    name = "example1_readings"
    values = repo_copy / "tests" / "pins" / "values.json"
    doc = repo_copy / GROUPS[name].doc
    assert script.main([name, "--check"], root=repo_copy) == 0

    pins = json.loads(values.read_text())
    pins[name]["slug_n3.root_aoa"] *= 1 + 1e-5
    values.write_text(json.dumps(pins))
    capsys.readouterr()
    assert script.main([name, "--check"], root=repo_copy) == 1
    out = capsys.readouterr().out
    assert f"FAIL {name}" in out and "slug_n3.root_aoa" in out
    # the doc is left alone by --check; the pins file too
    assert json.loads(values.read_text())[name]["slug_n3.root_aoa"] == pins[name]["slug_n3.root_aoa"]

    # regenerating restores the pin and keeps the other groups' pins as they were
    assert script.main([name], root=repo_copy) == 0
    restored = json.loads(values.read_text())
    assert documented.differences(PINS[name], restored[name]) == []
    assert {g: v for g, v in restored.items() if g != name} == \
        {g: v for g, v in PINS.items() if g != name}

    # a hand edit of the table fails the check and regenerating puts the rendering back
    original = doc.read_text()
    doc.write_text(original.replace("| **0.357** |", "| **0.358** |", 1))
    assert doc.read_text() != original
    assert script.main([name, "--check"], root=repo_copy) == 1
    assert script.main([name], root=repo_copy) == 0
    assert doc.read_text() == original
    assert not [p for p in values.parent.iterdir() if p.name != "values.json"]  # no temp files


def test_script_runs_as_a_command():
    proc = subprocess.run([sys.executable, "scripts/regenerate_pins.py", "example1_damping",
                           "--check"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 group(s) reproduce" in proc.stdout


def test_script_refuses_an_unknown_group(capsys):
    with pytest.raises(SystemExit) as exc:
        script.main(["no_such_group", "--check"])
    assert exc.value.code == 2 and "unknown group" in capsys.readouterr().err
