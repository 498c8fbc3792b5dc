"""The CLI's common behaviour: help, problems, show, exit code 2 without traceback."""

from __future__ import annotations

import subprocess
import sys

import pytest

from fuzzywing.cli import build_parser, main


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "fuzzywing", *args], capture_output=True,
                          text=True, timeout=120)


def test_problems_lists_both(capsys):
    assert main(["problems"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert any(line.startswith("example1") and "beam" in line for line in out)
    assert any(line.startswith("example2") and "fem" in line for line in out)


def test_show_prints_units(capsys):
    assert main(["show", "example1"]) == 0
    out = capsys.readouterr().out
    assert "youngs_modulus" in out and "psi" in out
    assert "1.595e+07" in out  # Table 1: E = 15.95e6 psi, shown in the paper's unit


def test_help_at_every_level(capsys):
    parser = build_parser()
    with pytest.raises(SystemExit) as info:
        parser.parse_args(["--help"])
    assert info.value.code == 0
    top = capsys.readouterr().out
    sub = [a for a in parser._subparsers._group_actions[0].choices]  # type: ignore[union-attr]
    assert {"problems", "show"} <= set(sub)
    for name in sub:
        assert name in top
        with pytest.raises(SystemExit) as info:
            parser.parse_args([name, "--help"])
        assert info.value.code == 0
        assert "usage: fuzzywing " + name in capsys.readouterr().out


def test_bad_problem_exits_2_without_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[problem\nname='x'\n")
    proc = run_cli("show", str(bad))
    assert proc.returncode == 2
    assert "malformed TOML" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_verbose_shows_traceback(tmp_path):
    proc = run_cli("-v", "show", str(tmp_path / "absent.toml"))
    assert proc.returncode == 2
    assert "Traceback" in proc.stderr and "no such problem file" in proc.stderr


def test_no_command_prints_help(capsys):
    assert main([]) == 2
    assert "usage: fuzzywing" in capsys.readouterr().out
