"""A store written by an earlier version stays usable: tests/sweep/fixture/store.sqlite was made
by commit 7943447 from the specs beside it (every sweep solver; defaults, engines, a chain file, a
thermal start, MD bonds and walls). Today's build must find every one of its points done under the
same hashes, count them in `sweep status`, and compute nothing again when the specs are rerun."""
import json
import os
import shutil
import sqlite3
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
FIXTURE = ROOT / "tests" / "sweep" / "fixture"
SPECS = sorted(p.name for p in FIXTURE.iterdir()
               if p.suffix in (".toml", ".json") and p.name != "chain.json")


@pytest.fixture
def store(tmp_path):
    for p in FIXTURE.iterdir():
        shutil.copy(p, tmp_path / p.name)
    return tmp_path


def run(cwd, *args):
    r = subprocess.run([EXE, "sweep", *args], cwd=cwd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (args, r.stderr[-2000:])
    return json.loads(r.stdout)


def stored(path):
    with sqlite3.connect(path) as db:
        return dict(db.execute("SELECT hash, finished FROM results"))


def test_the_fixture_holds_the_pinned_hashes(store):
    pinned = (FIXTURE / "hashes.txt").read_text().split()
    assert sorted(stored(store / "store.sqlite")) == sorted(pinned) and len(pinned) == 23


@pytest.mark.parametrize("spec", SPECS)
def test_status_counts_every_point_of_an_old_store_done(store, spec):
    status = run(store, "status", "store.sqlite", "--spec", spec, "--json")
    assert status["pending"] == 0 and status["failed"] == 0, status
    assert status["done"] == 23 and status["spec_points"] >= 2


def test_rerunning_the_specs_computes_nothing(store):
    before = stored(store / "store.sqlite")
    for spec in SPECS:
        counts = run(store, spec, "--store", "store.sqlite", "--workers", "1", "--json")
        assert counts["done"] == 0 and counts["already_stored"] == counts["points"], (spec, counts)
    assert stored(store / "store.sqlite") == before
