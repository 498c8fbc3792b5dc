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


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_files_take_the_users_umask(tmp_path, umask):
    # mkstemp makes its files 0600; a result file gets the mode open() would give it
    import os
    import stat

    old = os.umask(umask)
    try:
        for path in (atomic_write_text(tmp_path / "a.md", "x"),
                     atomic_write_json(tmp_path / "b.json", {"x": 1})):
            assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    finally:
        os.umask(old)


def test_output_folder_is_checked_before_any_work(tmp_path):
    import os

    from fuzzywing.exceptions import OutputError
    from fuzzywing.io import prepare_output_dir

    assert prepare_output_dir(tmp_path / "new" / "deeper").is_dir()
    afile = tmp_path / "file.txt"
    afile.write_text("x")
    with pytest.raises(OutputError, match="exists and is not a folder"):
        prepare_output_dir(afile)
    with pytest.raises(OutputError, match="cannot write there"):
        prepare_output_dir(afile / "sub")
    if os.geteuid() != 0:  # root writes anywhere
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        try:
            with pytest.raises(OutputError, match="cannot write there"):
                prepare_output_dir(locked)
        finally:
            locked.chmod(0o700)
