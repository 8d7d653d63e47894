"""Checkpoints are safe to point anywhere and to resume from anything: --checkpoint never replaces
the run's chain file, a FIFO or another kind's file (without --force), and says so before the
run; two runs on one checkpoint file refuse each other (a lock held for the whole run); a file
with a valid checksum but bad contents is refused in one line (exit 2); a resumed run's JSON
params are the checkpoint's, not the command line's defaults."""
import json
import os
import signal
import struct
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
CHAIN = '{"springs": [1, 2, 1, 3, 1], "masses": [1, 1, 2, 1, 1, 1]}\n'


def run(*args, timeout=60):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=timeout)


def one_line_error(r, field):
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"error: {field}: "), lines[0]
    return lines[0]


@pytest.mark.parametrize("command", [["hard"], ["soft", "--zeta", "2"]])
def test_checkpoint_over_the_chain_file_is_refused(tmp_path, command):
    chain = tmp_path / "chain.json"
    chain.write_text(CHAIN)
    for target in (chain, tmp_path / "." / "chain.json"):
        for force in ([], ["--force"]):
            r = run(*command, "--chain", chain, "--checkpoint", target, *force)
            assert "is an input of this run" in one_line_error(r, "--checkpoint")
            assert chain.read_text() == CHAIN


@pytest.mark.parametrize("command", [["hard", "--n", "9"], ["soft", "--n", "9", "--zeta", "2"]])
def test_checkpoint_over_another_file_needs_force(tmp_path, command):
    other = tmp_path / "notes.txt"
    other.write_text("not a checkpoint\n")
    r = run(*command, "--checkpoint", other)
    assert "--force" in one_line_error(r, "--checkpoint")
    assert other.read_text() == "not a checkpoint\n"
    # With --force it is replaced by the run's checkpoint at its first write (not before).
    r = run(*command, "--checkpoint", other, "--force", "--json")
    assert r.returncode == 0, r.stderr
    assert other.read_bytes().startswith(b"RSTCKPT\n")
    # A checkpoint (or an empty file) is replaced without --force.
    empty = tmp_path / "empty.ckpt"
    empty.write_bytes(b"")
    assert run(*command, "--checkpoint", empty).returncode == 0
    assert run(*command, "--checkpoint", other).returncode == 0


@pytest.mark.parametrize("force", [[], ["--force"]])
def test_checkpoint_on_a_fifo_is_refused_at_once(tmp_path, force):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for command in (["hard", "--n", "9"], ["soft", "--n", "9", "--zeta", "2"]):
        r = run(*command, "--checkpoint", fifo, *force, timeout=20)
        assert "FIFO" in one_line_error(r, "--checkpoint")
        assert fifo.is_fifo()
    # A directory is no checkpoint either.
    r = run("hard", "--n", "9", "--checkpoint", tmp_path, *force)
    one_line_error(r, "--checkpoint")


def lock_of(checkpoint):
    return checkpoint.parent / f".{checkpoint.name}.restitution-lock"


def test_two_runs_on_one_checkpoint_refuse_each_other(tmp_path):
    checkpoint = tmp_path / "run.ckpt"
    # A run long enough to be caught in the middle (it is stopped by a signal below).
    first = subprocess.Popen([EXE, "hard", "--n", "200000", "--engine", "modes", "--checkpoint",
                              str(checkpoint)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        started = time.monotonic()
        # The lock is taken before the spectrum: the second run need not wait for the first
        # checkpoint to be refused.
        while not lock_of(checkpoint).exists():
            assert first.poll() is None, first.communicate()
            assert time.monotonic() - started < 60
            time.sleep(0.01)
        for second in (["hard", "--n", "9"], ["soft", "--n", "9", "--zeta", "1"]):
            r = run(*second, "--checkpoint", checkpoint)
            message = one_line_error(r, "--checkpoint")
            assert message == f"error: --checkpoint: {checkpoint} is being written by another run"
        while not checkpoint.exists():  # the first checkpoint, once the spectrum is done
            assert first.poll() is None, first.communicate()
            assert time.monotonic() - started < 120
            time.sleep(0.01)
        r = run("hard", "--resume", checkpoint)
        assert "is being written by another run" in one_line_error(r, "--checkpoint")
        before = checkpoint.read_bytes()
    finally:
        first.send_signal(signal.SIGKILL)
        first.communicate()
    # A killed run's lock dies with it: the file is a checkpoint, free to be taken over.
    assert checkpoint.read_bytes() == before
    r = run("hard", "--n", "9", "--checkpoint", checkpoint, "--json")
    assert r.returncode == 0, r.stderr
    assert not lock_of(checkpoint).exists(), "a finished run removes its lock file"


def test_resumed_runs_report_their_own_params(tmp_path):
    hard = tmp_path / "hard.ckpt"
    r = run("hard", "--preset", "cushioned", "--n", "33", "--ratio", "0.3", "--velocity", "2",
            "--max-impacts", "5", "--checkpoint", hard)
    assert r.returncode == 3, r.stderr
    r = run("hard", "--resume", hard, "--json")
    assert r.returncode == 3, r.stderr
    doc = json.loads(r.stdout)
    params = doc["params"]
    assert params["n"] == 33 and params["velocity"] == 2 and params["max-impacts"] == 5
    assert params["engine"] == "modes" and params["precision"] == "double"
    assert params["reference"] is False and params["solver"] == doc["spectrum_solver"]
    assert params["resume"] == str(hard)
    assert all(params[k] is None for k in ("preset", "k", "ratio", "seed", "chain"))
    assert doc["chain"].startswith("cushioned(n=33")

    soft = tmp_path / "soft.ckpt"
    r = run("soft", "--n", "12", "--zeta", "3", "--velocity", "0.5", "--max-impacts", "1",
            "--checkpoint", soft)
    assert r.returncode in (0, 3), r.stderr
    r = run("soft", "--resume", soft, "--json")
    assert r.returncode in (0, 3), r.stderr
    params = json.loads(r.stdout)["params"]
    assert params["n"] == 12 and params["zeta"] == 3 and params["velocity"] == 0.5
    assert params["model"] == "one-sided" and params["max-impacts"] == 1
    assert params["preset"] is None


# ---- files with a valid checksum and bad contents ----

class Checkpoint:
    """A checkpoint's bytes with the header's fields located (checkpoint_io.cpp's order), to
    change one and seal the file again with a valid FNV-1a checksum."""

    def __init__(self, path):
        self.data = bytearray(Path(path).read_bytes())
        self.at = 12  # the magic and the format
        self.fields = {}
        for name, kind in [("solver", 1), ("version", 1), ("isa", 1), ("masses", 8),
                           ("springs", 8), ("spacing", None), ("name", 1), ("omega", 8),
                           ("g", 8), ("spectrum_solver", 1), ("completeness", None),
                           ("long_double_weights", None), ("twisted", None)]:
            self.fields[name] = self.at
            self.at += 8 + (self.u64(self.at) * kind if kind else 0)
        for name, size in [("scaling", 12), ("velocity", 8), ("max_impacts", 8),
                           ("max_passes", 8), ("precision", 4), ("reference", 1),
                           ("engine", 4), ("extended_modes", 8), ("every", 8), ("zeta", 8)]:
            self.fields[name] = self.at
            self.at += size

    def u64(self, at):
        return struct.unpack_from("<Q", self.data, at)[0]

    def set(self, name, fmt, value, index=None):
        at = self.fields[name] + (8 + 8 * index if index is not None else 0)
        struct.pack_into(fmt, self.data, at, value)

    def scale(self, name, index, factor):
        at = self.fields[name] + 8 + 8 * index
        struct.pack_into("<d", self.data, at, struct.unpack_from("<d", self.data, at)[0] * factor)

    def empty(self, name):
        at = self.fields[name]
        del self.data[at + 8:at + 8 + 8 * self.u64(at)]
        struct.pack_into("<Q", self.data, at, 0)

    def write(self, path):
        h = 0xcbf29ce484222325
        for b in self.data[:-8]:
            h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
        struct.pack_into("<Q", self.data, len(self.data) - 8, h)
        Path(path).write_bytes(bytes(self.data))


EDITS = {
    "empty g": (lambda c: c.empty("g"), "the spectrum's g has 0 entries, expected 12"),
    "empty omega": (lambda c: c.empty("omega"), "the spectrum's omega has 0 entries"),
    "NaN omega": (lambda c: c.set("omega", "<d", float("nan"), 4), "omega is not positive"),
    "omega off the chain": (lambda c: c.scale("omega", 11, 1.01), "trace(M^-1 K)"),
    "precision": (lambda c: c.set("precision", "<i", 9), "not one of its values"),
    "flag": (lambda c: c.set("reference", "<B", 2), "neither 0 nor 1"),
    "velocity": (lambda c: c.set("velocity", "<d", -1.0), "velocity is not positive"),
    "negative spring": (lambda c: c.set("springs", "<d", -2.0, 3), "springs[3]"),
}


def checkpoint_of(kind, path):
    command = {"modes": ["hard", "--engine", "modes"],
               "convolution": ["hard", "--engine", "convolution"],
               "soft": ["soft", "--zeta", "5"]}[kind]
    r = run(*command, "--preset", "cushioned", "--n", "12", "--max-impacts", "3",
            "--checkpoint", path)
    assert r.returncode in (0, 3), r.stderr  # (the soft wall's run may end within 3 contacts)
    return command[0]


@pytest.mark.parametrize("kind", ["modes", "convolution", "soft"])
@pytest.mark.parametrize("edit", sorted(EDITS))
def test_bad_contents_under_a_valid_checksum_are_refused(tmp_path, kind, edit):
    good, bad = tmp_path / "good.ckpt", tmp_path / "bad.ckpt"
    solver = checkpoint_of(kind, good)
    c = Checkpoint(good)
    if kind == "soft" and edit == "velocity":
        c.set("zeta", "<d", 0.0)  # the soft wall's own options follow the hard wall's
        expect = "zeta is not positive"
    else:
        change, expect = EDITS[edit]
        change(c)
    c.write(bad)
    written = bad.read_bytes()
    r = run(solver, "--resume", bad)
    message = one_line_error(r, "--resume")
    assert message.startswith(f"error: --resume: {bad}: "), message
    assert expect in message, message
    # The file is left as it was: nothing was run, nothing written.
    assert bad.read_bytes() == written and not lock_of(bad).exists()
    # The unchanged file resumes.
    r = run(solver, "--resume", good, "--json")
    assert r.returncode in (0, 3), r.stderr


def test_force_keeps_the_file_until_the_first_checkpoint(tmp_path):
    # --force allows the first checkpoint to replace the file; a run that ends before writing one
    # (here refused by a later check) leaves the file as it was.
    other = tmp_path / "notes.txt"
    other.write_text("keep me until a checkpoint exists\n")
    r = run("hard", "--n", "20", "--checkpoint", other, "--force", "--velocity", "-1")
    assert r.returncode == 2
    assert other.read_text() == "keep me until a checkpoint exists\n"
