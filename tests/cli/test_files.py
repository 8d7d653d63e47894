"""The output-safety rule and the input rule (include/restitution/files.hpp), end to end: no file
of the user's is replaced without --force, an input of the run or a non-regular file never is,
every write is checked (a full disk is simulated by RLIMIT_FSIZE: writes past it fail with
EFBIG), and every file read is a regular file of bounded size with JSON of bounded depth.

Every target here is a file or a FIFO in a temporary directory; nothing is aimed at a device."""
import json
import os
import resource
import signal
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))


def run(*args, limit_bytes=None, stdout=subprocess.PIPE, timeout=60):
    def preexec():
        if limit_bytes is not None:
            # A "full disk" for this process: writes past limit_bytes fail with EFBIG (SIGXFSZ
            # ignored so the write returns the error instead of killing the process).
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return subprocess.run([EXE, *map(str, args)], stdout=stdout, stderr=subprocess.PIPE,
                          text=True, timeout=timeout, preexec_fn=preexec)


def one_error_line(r, *words):
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


@pytest.fixture
def chain_file(tmp_path):
    path = tmp_path / "chain.json"
    path.write_text(json.dumps({"springs": [1.0, 2.0, 1.5], "masses": [1, 1, 2, 1]}))
    return path


# ---- outputs ----

def test_spectrum_out_keeps_an_existing_file_without_force(tmp_path):
    target = tmp_path / "modes.csv"
    target.write_text("mine\n")
    r = run("spectrum", "--n", "10", "--out", target)
    assert r.returncode == 2
    one_error_line(r, "--out", "exists", "--force")
    assert target.read_text() == "mine\n"
    r = run("spectrum", "--n", "10", "--out", target, "--force")
    assert r.returncode == 0, r.stderr
    assert target.read_text().startswith("j,omega_j")


def test_spectrum_out_never_replaces_the_chain_it_reads(chain_file):
    before = chain_file.read_bytes()
    for extra in ([], ["--force"]):
        r = run("spectrum", "--chain", chain_file, "--out", chain_file, *extra)
        assert r.returncode == 2
        one_error_line(r, "--out", "input")
        assert chain_file.read_bytes() == before


def test_outputs_never_replace_a_fifo(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    r = run("spectrum", "--n", "10", "--out", fifo, "--force", timeout=10)
    assert r.returncode == 2
    one_error_line(r, "--out", "FIFO")
    assert Path(fifo).is_fifo()


def test_checkpoint_never_replaces_a_fifo_or_a_users_file(tmp_path, chain_file):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    r = run("hard", "--n", "50", "--checkpoint", fifo, "--checkpoint-every", "0.001", timeout=20)
    assert r.returncode == 2, r.stderr
    one_error_line(r, "--checkpoint", "FIFO")
    assert fifo.is_fifo()
    before = chain_file.read_bytes()
    r = run("hard", "--chain", chain_file, "--checkpoint", chain_file, "--checkpoint-every",
            "0.001", timeout=20)
    assert r.returncode == 2, r.stderr
    one_error_line(r, "--checkpoint")
    assert chain_file.read_bytes() == before
    other = tmp_path / "notes.txt"
    other.write_text("my notes\n")
    r = run("hard", "--n", "50", "--checkpoint", other, "--checkpoint-every", "0.001", timeout=20)
    assert r.returncode == 2, r.stderr
    one_error_line(r, "--checkpoint", "not a restitution checkpoint")
    assert other.read_text() == "my notes\n"
    # Neither leaves a temporary file behind.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["chain.json", "notes.txt", "pipe"]


def test_a_checkpoint_replaces_its_own_earlier_checkpoint(tmp_path):
    ck = tmp_path / "run.ckpt"
    for _ in range(2):
        r = run("hard", "--n", "60", "--checkpoint", ck, "--checkpoint-every", "0.000001",
                "--json", timeout=30)
        assert r.returncode == 0, r.stderr
    assert ck.read_bytes().startswith(b"RSTCKPT\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.ckpt"]


# ---- writes that fail ----

@pytest.mark.skipif(not Path("/dev/full").is_char_device(), reason="no /dev/full here")
def test_stdout_on_a_full_device_is_an_error():
    with open("/dev/full", "w") as full:  # written to, never replaced
        r = run("hard", "--n", "20", "--json", stdout=full)
    assert r.returncode == 2
    one_error_line(r, "stdout", "No space left")


@pytest.mark.parametrize("case", ["spectrum", "record", "zeta-scan", "velocity-scan", "thermal"])
def test_a_full_disk_is_an_error_and_leaves_no_part_file(tmp_path, case):
    out = tmp_path / "out"
    args = {
        "spectrum": ["spectrum", "--n", "3000", "--out", tmp_path / "modes.csv"],
        "record": ["hard", "--n", "400", "--record", "impacts", "--out", out],
        "zeta-scan": ["soft", "--n", "30", "--zeta-scan", "0.5:2:200", "--out", out],
        "velocity-scan": ["md", "--n", "8", "--velocity-scan", "0.5:2:200", "--out", out],
        "thermal": ["hard", "--n", "16", "--initial", "thermal", "--temperature", "0.01", "--samples", "400",
                    "--out", out],
    }[case]
    r = run(*args, limit_bytes=4096, timeout=120)
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    one_error_line(r, "--out", "cannot write")
    assert "Traceback" not in r.stderr
    if case == "spectrum":
        assert not (tmp_path / "modes.csv").exists()
        assert sorted(p.name for p in tmp_path.iterdir()) == []
    if case == "record":  # whole files only: the record is absent, not cut
        assert not (out / "impacts.csv").exists()
        assert [p.name for p in out.iterdir() if p.name.endswith(".tmp")] == []


# ---- inputs ----

def test_inputs_must_be_regular_files(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for args, field in ((["hard", "--chain", fifo], "--chain"),
                        (["reproduce", "--rejudge", fifo], "--rejudge"),
                        (["reproduce", "--rejudge", "/dev/zero"], "--rejudge"),
                        (["hard", "--resume", fifo], "--resume")):
        r = run(*args, timeout=10)
        assert r.returncode == 2, (args, r.stderr)
        one_error_line(r, field)


def test_deep_json_is_refused_where_it_is_read(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100000 + "]" * 100000)
    r = run("reproduce", "--rejudge", deep, timeout=20)
    assert r.returncode == 2, r.stderr[-500:]
    one_error_line(r, "--rejudge", "deeper than 64")
    chain = tmp_path / "chain.json"
    chain.write_text('{"springs": ' + "[" * 100000 + "]" * 100000 + "}")
    r = run("hard", "--chain", chain, timeout=20)
    assert r.returncode == 2, r.stderr[-500:]
    one_error_line(r)
