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
