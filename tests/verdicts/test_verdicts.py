"""`restitution reproduce` gives the same verdicts with and without --quick, and the same on an
idle machine and beside two busy loops: every judged value is a computed number or a count, never
a wall-clock time (claims.md says so). The full run is the longest test; it has its own ctest
entry (`verdicts`)."""
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))


def verdicts(out, *args, busy=0):
    loops = [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(busy)]
    try:
        r = subprocess.run([EXE, "reproduce", "--no-figures", "--force", "--out", str(out), *args],
                           capture_output=True, text=True, timeout=2400)
    finally:
        for p in loops:
            p.kill()
            p.wait()
    assert r.returncode == 0, r.stderr
    return {row["id"]: row["status"] for row in json.loads((out / "claims.json").read_text())}


def differ(a, b):
    return {k: (a.get(k), b.get(k)) for k in set(a) | set(b) if a.get(k) != b.get(k)}


@pytest.fixture(scope="module")
def quick_idle(tmp_path_factory):
    return verdicts(tmp_path_factory.mktemp("quick_idle"), "--quick")


def test_quick_verdicts_do_not_depend_on_the_load(quick_idle, tmp_path):
    busy = verdicts(tmp_path / "quick_busy", "--quick", busy=2)
    assert differ(quick_idle, busy) == {}


def test_full_verdicts_equal_quick_and_do_not_depend_on_the_load(quick_idle, tmp_path):
    full = verdicts(tmp_path / "full")
    assert differ(quick_idle, full) == {}
    # The one stage that times anything (Sec. II's MD comparison; its times are shown, never
    # judged), in the full run's sizes and repeats, beside two busy loops.
    md_busy = verdicts(tmp_path / "md_busy", "--stages", "md", busy=2)
    assert md_busy and differ(md_busy, {k: full[k] for k in md_busy}) == {}


def test_a_stage_that_does_not_exist_is_one_line_exit_2(tmp_path):
    r = subprocess.run([EXE, "reproduce", "--stages", "fig99", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--stages" in r.stderr, r.stderr
