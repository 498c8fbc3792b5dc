"""Atomic writers keep the old file when a write fails."""

import json

import numpy as np
import pytest

from fuzzywing.io import atomic_write_json, atomic_write_text, to_jsonable


def test_write_and_replace(tmp_path):
    p = tmp_path / "sub" / "a.txt"
    atomic_write_text(p, "one")
    atomic_write_text(p, "two")
    assert p.read_text() == "two"
    assert [f.name for f in p.parent.iterdir()] == ["a.txt"]  # no temporary left behind


def test_failed_write_keeps_old_file(tmp_path):
    p = tmp_path / "r.json"
    atomic_write_json(p, {"x": 1})

    class Boom:
        pass

    with pytest.raises(TypeError):
        atomic_write_json(p, {"x": Boom()})
    assert json.loads(p.read_text()) == {"x": 1}
    assert len(list(tmp_path.iterdir())) == 1


def test_numpy_to_json():
    out = to_jsonable({"a": np.arange(3), "b": np.float64(2.5), "c": (np.int64(1), float("nan"))})
    assert out == {"a": [0, 1, 2], "b": 2.5, "c": [1, None]}


def test_written_files_are_readable_by_all(tmp_path):
    # mkstemp makes its files 0600; a result file must be as readable as any other output
    import stat

    for path in (atomic_write_text(tmp_path / "a.md", "x"),
                 atomic_write_json(tmp_path / "b.json", {"x": 1})):
        assert stat.S_IMODE(path.stat().st_mode) == 0o644
