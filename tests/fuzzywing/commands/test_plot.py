"""``fuzzywing plot``: PNGs of the planform and the mode shapes."""

from __future__ import annotations

import pytest

from fuzzywing.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_plot_example2_writes_the_pictures(tmp_path, capsys):
    assert main(["plot", "example2", str(tmp_path / "out"), "--modes", "2"]) == 0
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == ["mode_1.png", "mode_2.png", "planform.png"]
    for name in names:
        data = (tmp_path / "out" / name).read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 10_000  # a real picture, not empty
    assert "planform.png" in capsys.readouterr().out


def test_plot_example1_uses_the_aero_points(tmp_path):
    assert main(["plot", "example1", str(tmp_path), "--modes", "1"]) == 0
    assert (tmp_path / "mode_1.png").read_bytes().startswith(PNG_MAGIC)


@pytest.mark.parametrize("args", [["--modes", "0"], ["--refinement", "9"]])
def test_plot_bad_input_exits_2(tmp_path, capsys, args):
    assert main(["plot", "example2", str(tmp_path), *args]) == 2
    assert "error" in capsys.readouterr().err
