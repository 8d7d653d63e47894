"""kill -9 at any moment loses nothing: a run with --checkpoint, killed with SIGKILL at random
moments and resumed each time (--resume, writing on to the same file), ends with exactly the
uninterrupted run's result: every key of the JSON but timing, bit for bit."""
import json
import os
import random
import signal
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
SKIP = {"timing", "peak_memory_mb", "threads_used", "params", "provenance"}


def run_json(args):
    r = subprocess.run([EXE, *args, "--json"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("command", [
    ["hard", "--n", "20000", "--engine", "modes"],
    ["hard", "--n", "50000", "--engine", "convolution"],
    ["hard", "--preset", "cushioned", "--n", "6001", "--ratio", "0.05", "--reference"],
    ["soft", "--n", "1200", "--zeta", "1000"],
])
def test_kill_9_and_resume_is_bit_identical(tmp_path, command):
    started = time.monotonic()
    whole = run_json(command)
    # Kill moments scale with the run, so the test means the same on a slow (sanitizer) build.
    span = time.monotonic() - started
    checkpoint = tmp_path / "run.ckpt"
    rng = random.Random(7)
    args = [*command, "--checkpoint", str(checkpoint), "--checkpoint-every", "0.1"]
    kills = 0
    for attempt in range(40):
        p = subprocess.Popen([EXE, *args, "--json"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        # Every run writes a checkpoint when its dynamics starts (after the spectrum, or after
        # reading the one it resumes): the kill comes after that, so each attempt gets on. (A
        # fixed delay from the start could fall within a resume's own start-up every time on a
        # fast or a loaded machine, where that start-up is most of the delay.)
        before = checkpoint.stat().st_mtime_ns if checkpoint.exists() else None
        while p.poll() is None and time.monotonic() - started < 600 and (
                not checkpoint.exists() or checkpoint.stat().st_mtime_ns == before):
            time.sleep(0.01)
        time.sleep(rng.uniform(0.1, 0.4) * span)
        if p.poll() is None:
            p.send_signal(signal.SIGKILL)
            p.communicate()
            kills += 1
            assert checkpoint.exists(), "a started run always leaves a checkpoint"
            args = [command[0], "--resume", str(checkpoint), "--checkpoint-every", "0.1"]
            continue
        out, err = p.communicate()
        assert p.returncode == 0, err
        resumed = json.loads(out)
        break
    else:
        pytest.fail("the run never finished")
    assert kills >= 2, f"killed only {kills} times: the run was too short to test"
    different = {k: (whole[k], resumed.get(k)) for k in whole if k not in SKIP and whole[k] != resumed.get(k)}
    assert not different, different
    assert not list(tmp_path.glob("run.ckpt.tmp")), "a temporary file was left behind"
