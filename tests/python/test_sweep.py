"""restitution.sweep() and restitution.Store: the CLI's sweep from Python (a dict or a file as
the spec), the same store the CLI writes, and its rows and summaries as numpy arrays."""
import json
import os
import sqlite3
import subprocess
from pathlib import Path

import numpy as np
import pytest

import restitution as rs

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
SPEC = {"solver": "hard", "options": {"preset": "random", "n": [20, 30], "seed": "1:25",
                                      "spread": 0.5}}


def stored(path):
    with sqlite3.connect(path) as db:
        return dict(db.execute("SELECT hash, result FROM results"))


def test_a_dict_spec_gives_the_cli_store(tmp_path):
    calls = []
    store = rs.sweep(SPEC, store=tmp_path / "py.sqlite", workers=2,
                     progress=lambda done, total, failed: calls.append((done, total, failed)))
    assert isinstance(store, rs.Store) and len(store) == 50
    assert store.counts() == {"done": 50, "failed": 0}
    assert calls and calls[-1] == (50, 50, 0)
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(SPEC))
    r = subprocess.run([EXE, "sweep", str(spec), "--store", str(tmp_path / "cli.sqlite"),
                        "--workers", "1"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert stored(tmp_path / "py.sqlite") == stored(tmp_path / "cli.sqlite")
    # A path works as the spec, and rerunning resumes.
    again = rs.sweep(str(spec), store=str(tmp_path / "py.sqlite"), workers=1)
    assert len(again) == 50


def test_to_numpy_is_a_structured_array(tmp_path):
    store = rs.sweep(SPEC, store=tmp_path / "s.sqlite", workers=2)
    a = store.to_numpy(["eta", "collisions", "stop_reason", "missing"])
    assert a.dtype.names == ("hash", "status", "n", "seed", "eta", "collisions", "stop_reason",
                             "missing")
    assert a["n"].dtype == np.int64 and a["eta"].dtype == np.float64
    assert a["collisions"].dtype == np.int64 and a["stop_reason"][0] == "receded"
    assert np.isnan(a["missing"]).all()
    assert len(a) == 50 and (np.diff(a["n"]) >= 0).all()  # ordered by the options
    assert ((a["eta"] > 0) & (a["eta"] < 1)).all()


def test_summary_matches_numpy(tmp_path):
    store = rs.sweep(SPEC, store=tmp_path / "s.sqlite", workers=2)
    a = store.to_numpy(["eta"])
    s = store.summary(["n"], key="eta")
    assert s.dtype.names == ("n", "count", "mean", "std", "sem", "min", "max", "q05", "q50",
                             "q95")
    for row in s:
        eta = a["eta"][a["n"] == row["n"]]
        assert row["count"] == len(eta) == 25
        assert row["mean"] == pytest.approx(eta.mean(), rel=1e-14)
        assert row["std"] == pytest.approx(eta.std(ddof=1), rel=1e-12)
        assert row["q05"] == pytest.approx(np.quantile(eta, 0.05), rel=1e-14)
        assert row["q95"] == pytest.approx(np.quantile(eta, 0.95), rel=1e-14)
    whole = store.summary()
    assert len(whole) == 1 and whole["count"][0] == 50


def test_bad_input_raises_naming_the_field(tmp_path):
    with pytest.raises(ValueError, match="options.n"):
        rs.sweep({"solver": "hard", "options": {"n": []}}, store=tmp_path / "x.sqlite")
    with pytest.raises(ValueError, match="solver"):
        rs.sweep({"solver": "lammps"}, store=tmp_path / "x.sqlite")
    with pytest.raises(ValueError, match="workers"):
        rs.sweep(SPEC, store=tmp_path / "x.sqlite", workers=0)
    with pytest.raises(TypeError, match="spec"):
        rs.sweep(42, store=tmp_path / "x.sqlite")
    with pytest.raises(TypeError, match="progress"):
        rs.sweep(SPEC, store=tmp_path / "x.sqlite", progress=3)
    assert not (tmp_path / "x.sqlite").exists()
    (tmp_path / "text.sqlite").write_text("not sqlite")
    with pytest.raises(ValueError, match="path"):
        rs.Store(tmp_path / "text.sqlite")
    with pytest.raises(ValueError, match="--group-by"):
        rs.sweep({"solver": "hard", "options": {"n": 5}}, store=tmp_path / "y.sqlite").summary(
            ["bogus"])


def test_an_exception_in_progress_stops_the_sweep(tmp_path):
    def stop(done, total, failed):
        raise KeyboardInterrupt

    spec = {"solver": "hard", "options": {"preset": "random", "n": 60, "seed": "1:3000"}}
    with pytest.raises(KeyboardInterrupt):
        rs.sweep(spec, store=tmp_path / "k.sqlite", workers=1, progress=stop)
    done = rs.Store(tmp_path / "k.sqlite")
    assert 0 < len(done) < 3000  # what finished is stored; rerunning resumes
