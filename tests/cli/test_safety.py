"""Safety of the command line under signals: SIGINT and SIGTERM print the partial result with
stop_reason "interrupted" and exit 130; a signal during the spectrum exits 130 with one line."""
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))


def interrupted_run(args, signum, after):
    p = subprocess.Popen([EXE, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(after)
    sent = time.monotonic()
    p.send_signal(signum)
    out, err = p.communicate(timeout=60)
    return p.returncode, out, err, time.monotonic() - sent


# Runs far longer than the 1.5 s before the signal on any machine: the modes engine at 4 10^4
# (~10 s; the whole run makes 34790 impacts) and the convolution engine at 10^6 (~30 s, 869739).
@pytest.mark.parametrize("engine,n,whole", [("modes", 40000, 34790), ("convolution", 1000000, 869739)])
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_prints_the_partial_result(signum, engine, n, whole):
    code, out, err, took = interrupted_run(
        ["hard", "--n", str(n), "--engine", engine, "--json"], signum, 1.5)
    assert code == 130, (code, err)
    doc = json.loads(out)
    assert doc["stop_reason"] == "interrupted"
    assert 0 < doc["collisions"] < 0.98 * whole  # stopped part-way
    assert "not final" in err
    assert took < 5, took


def test_signal_during_md():
    code, out, _, _ = interrupted_run(["md", "--n", "3000", "--json"], signal.SIGINT, 1.0)
    assert code == 130 and json.loads(out)["stop_reason"] == "interrupted"


def test_signal_during_the_spectrum_is_one_line():
    code, out, err, took = interrupted_run(["hard", "--preset", "random", "--n", "40000", "--json"],
                                           signal.SIGINT, 1.0)
    assert code == 130 and out == ""
    assert err.strip().splitlines() == [f"spectrum: interrupted (signal {int(signal.SIGINT)})"]
    assert took < 5, took
