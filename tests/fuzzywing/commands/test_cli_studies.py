"""The optimize and sweep commands."""

import json

import pytest

from fuzzywing.cli import main


def test_optimize_json(capsys, tmp_path):
    rc = main(["optimize", "example1", "--mode", "deterministic", "--json", "--out",
               str(tmp_path)])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert out["mode"] == "deterministic" and out["feasible"] is True
    assert set(out["x"]) == {"T", "C"}
    assert (tmp_path / "result.json").exists() and (tmp_path / "history.csv").exists()


def test_sweep_writes_tables_and_plots(capsys, tmp_path):
    rc = main(["sweep", "example1", "--alphas", "0.5,1", "--out", str(tmp_path),
               "--uncertain", "none", "--recheck-samples", "200", "--no-progress"])
    assert rc == 0
    for name in ("sweep.csv", "level_0.5.csv", "level_1.0.json", "manifest.json",
                 "membership_flutter_mach.png", "membership_design.png"):
        assert (tmp_path / name).exists(), name
    assert "computed 2 level(s)" in capsys.readouterr().out


def test_sweep_bad_alpha_exits_2(capsys, tmp_path):
    assert main(["sweep", "example1", "--alphas", "0,x", "--out", str(tmp_path)]) == 2
    assert "'x' is not a number" in capsys.readouterr().err


@pytest.mark.parametrize("address", ["not an address", "tcp://127.0.0.1", "http://127.0.0.1:1",
                                     "tcp://127.0.0.1:99999"])
def test_sweep_refuses_a_malformed_scheduler_address(capsys, tmp_path, address):
    assert main(["sweep", "example1", "--alphas", "1", "--out", str(tmp_path),
                 "--scheduler", address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "HOST:PORT" in err[0]


def _free_loopback_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("server", ["closed_port", "not_dask"])
def test_sweep_reports_an_unreachable_scheduler_in_one_line(capsys, tmp_path, server):
    # only this machine's loopback: a port nobody listens on, or a small server on 127.0.0.1
    # that accepts connections and never speaks Dask's protocol
    pytest.importorskip("distributed")
    import socket
    import threading

    listener = None
    if server == "closed_port":
        port = _free_loopback_port()
    else:
        listener = socket.socket()
        listener.bind(("127.0.0.1", 0))
        listener.listen()
        port = listener.getsockname()[1]
        accepted = []
        threading.Thread(target=lambda: accepted.append(listener.accept()), daemon=True).start()
    try:
        rc = main(["sweep", "example1", "--alphas", "1", "--out", str(tmp_path), "--no-progress",
                   "--scheduler", f"tcp://127.0.0.1:{port}"])
    finally:
        if listener is not None:
            listener.close()
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no Dask scheduler answered" in err[-1], err
    assert not list(tmp_path.glob("level_*"))  # nothing was computed
