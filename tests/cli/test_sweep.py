"""`restitution sweep` end to end on real components: a real SQLite file, real threads, a real
`mpirun`. A sweep killed with kill -9 (locally and under mpirun -np 3) and rerun has every point
exactly once, each row's result the solver's own --json for that point; --workers 1 and 2 and MPI
give identical stores; a merge of task stores equals the single-store sweep."""
import json
import os
import pty
import random
import shutil
import signal
import sqlite3
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
# (The sanitizer build runs these tests without MPI: OpenMPI's allocations would be leak reports.)
MPIRUN = None if os.environ.get("RESTITUTION_NO_MPI_TESTS") else shutil.which("mpirun")
# OpenMPI refuses to run as root unless told; only this test's processes are told.
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
# The volatile keys the store keeps out of `result` (in the timing column and the meta table).
RUN_KEYS = ("timing", "peak_memory_mb", "provenance", "threads_used")

SMALL = """solver = "hard"
[options]
preset = "random"
n = [20, 30]
seed = "1:40"
spread = 0.5
"""
# Long enough to be killed part-way (~4 s on one core).
LONG = """solver = "hard"
[options]
preset = "random"
n = [40, 80, 120]
seed = "1:1200"
"""


def sweep(*args, env=None, check=True, timeout=300):
    r = subprocess.run([EXE, "sweep", *map(str, args)], capture_output=True, text=True,
                       env=env, timeout=timeout)
    if check:
        assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    return r


def mpi_sweep(np_, *args, check=True):
    r = subprocess.run([MPIRUN, "--oversubscribe", "-np", str(np_), EXE, "sweep", *map(str, args)],
                       capture_output=True, text=True, env=MPI_ENV, timeout=300)
    if check:
        assert r.returncode == 0, (r.returncode, r.stdout[-1000:], r.stderr[-2000:])
    return r


def rows(path):
    with sqlite3.connect(path) as db:
        return {h: (p, r, s) for h, p, r, s in
                db.execute("SELECT hash, params, result, status FROM results")}


def count(path):
    try:
        with sqlite3.connect(path, timeout=30) as db:
            return db.execute("SELECT count(*) FROM results").fetchone()[0]
    except sqlite3.OperationalError:  # not created yet
        return 0


def spec_file(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def own_json(solver, options):
    """The solver's own --json for a point (one thread, as in a sweep), less the run's keys."""
    args = []
    for key, value in options.items():
        if isinstance(value, bool):
            args += [f"--{key}"] if value else []
        else:
            args += [f"--{key}", str(value)]
    r = subprocess.run([EXE, "--threads", "1", solver, *args, "--json"], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode in (0, 3), r.stderr
    doc = json.loads(r.stdout)
    for key in RUN_KEYS:
        doc.pop(key)
    return doc


def check_against_solver(path, spec_keys, sample):
    """Every row's result is the solver's own --json for its point (a random sample of rows)."""
    stored = rows(path)
    rng = random.Random(7)
    for h in rng.sample(sorted(stored), min(sample, len(stored))):
        params, result, status = stored[h]
        state = json.loads(params)
        assert status == "done"
        options = {k: state["options"][k] for k in spec_keys}
        assert json.loads(result) == own_json(state["solver"], options), (h, options)


def test_a_store_holds_the_solvers_own_json(tmp_path):
    spec = spec_file(tmp_path, SMALL)
    r = sweep(spec, "--store", tmp_path / "s.sqlite", "--workers", "2")
    assert "80 points (0 already stored): 80 done, 0 failed" in r.stdout
    check_against_solver(tmp_path / "s.sqlite", ["preset", "n", "seed", "spread"], 12)
    with sqlite3.connect(tmp_path / "s.sqlite") as db:
        assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        cols = [c[1] for c in db.execute("PRAGMA table_info(results)")]
        assert cols[:10] == ["hash", "params", "result", "status", "error", "started",
                             "finished", "seconds", "host", "version"]
        meta = dict(db.execute("SELECT key, value FROM meta"))
        assert json.loads(meta["spec"])["options"]["seed"] == "1:40"
        timing = json.loads(db.execute("SELECT timing FROM results LIMIT 1").fetchone()[0])
        assert timing["dynamics_s"] > 0
        # The params are the state point: canonical, hashed.
        import hashlib
        for h, params in db.execute("SELECT hash, params FROM results"):
            assert hashlib.sha256(params.encode()).hexdigest() == h
            assert params == json.dumps(json.loads(params), sort_keys=True, separators=(",", ":"))
    # Rerunning resumes: nothing left to do.
    again = sweep(spec, "--store", tmp_path / "s.sqlite")
    assert "80 points (80 already stored): 0 done" in again.stdout


def test_workers_1_and_2_and_mpi_give_identical_stores(tmp_path):
    spec = spec_file(tmp_path, SMALL)
    sweep(spec, "--store", tmp_path / "w1.sqlite", "--workers", "1")
    sweep(spec, "--store", tmp_path / "w2.sqlite", "--workers", "2")
    one = rows(tmp_path / "w1.sqlite")
    assert len(one) == 80
    assert rows(tmp_path / "w2.sqlite") == one
    if MPIRUN:
        r = mpi_sweep(3, spec, "--store", tmp_path / "mpi.sqlite")
        assert "3 MPI ranks" in r.stdout
        assert rows(tmp_path / "mpi.sqlite") == one


def test_the_same_point_spelled_twice_is_one_point(tmp_path):
    # k = 1.0 is the default k = 1: the point with k left out.
    sweep(spec_file(tmp_path, 'solver = "hard"\n[options]\nn = 12\n'), "--store",
          tmp_path / "d.sqlite")
    assert count(tmp_path / "d.sqlite") == 1
    spec2 = spec_file(tmp_path, 'solver = "hard"\n[options]\nn = 12\nk = [1, 1.0, 1e0]\n',
                      "b.toml")
    r = sweep(spec2, "--store", tmp_path / "d.sqlite")
    assert "1 points (1 already stored)" in r.stdout, r.stdout


def children(pid):
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def wait_gone(pids, seconds):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if not any(Path(f"/proc/{q}").exists() and "Z" not in
                   Path(f"/proc/{q}/stat").read_text().rsplit(")", 1)[1].split()[0]
                   for q in pids if Path(f"/proc/{q}").exists()):
            return True
        time.sleep(0.1)
    return False


def kill_and_resume(tmp_path, start, store, finish, launcher_only=False):
    """Starts a sweep, kill -9s it once rows are stored (every process of it at once; or, with
    launcher_only, mpirun alone: its ranks must then stop by themselves), reruns it."""
    p = subprocess.Popen(start, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True, env=MPI_ENV)
    deadline = time.monotonic() + 60
    while count(store) < 200 and time.monotonic() < deadline and p.poll() is None:
        time.sleep(0.05)
    time.sleep(0.3)
    assert p.poll() is None, "the sweep ended before it could be killed"
    ranks = children(p.pid)
    for q in ([] if launcher_only else ranks) + [p.pid]:
        os.kill(q, signal.SIGKILL)
    p.wait()
    assert wait_gone(ranks, 20), "ranks still running after their mpirun was killed"
    stored = count(store)
    assert 200 <= stored < 3600, stored  # killed part-way
    with sqlite3.connect(store) as db:
        assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    r = finish()
    assert f"3600 points ({stored} already stored)" in r.stdout, (stored, r.stdout)
    return stored


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The LONG spec swept once, uninterrupted, on two workers."""
    d = tmp_path_factory.mktemp("reference")
    spec = spec_file(d, LONG)
    sweep(spec, "--store", d / "ref.sqlite", "--workers", "2")
    return spec, rows(d / "ref.sqlite")


def test_kill_9_and_rerun_has_every_point_once(tmp_path, reference):
    spec, ref = reference
    store = tmp_path / "k.sqlite"
    kill_and_resume(tmp_path, [EXE, "sweep", str(spec), "--store", str(store), "--workers", "1"],
                    store, lambda: sweep(spec, "--store", store, "--workers", "2"))
    after = rows(store)
    assert len(after) == 3600  # the primary key: each point once
    assert after == ref
    check_against_solver(store, ["preset", "n", "seed"], 6)


@pytest.mark.skipif(MPIRUN is None, reason="mpirun (openmpi-bin) is not installed")
def test_kill_9_under_mpirun_and_rerun(tmp_path, reference):
    spec, ref = reference
    store = tmp_path / "m.sqlite"
    kill_and_resume(tmp_path, [MPIRUN, "--oversubscribe", "-np", "3", EXE, "sweep", str(spec),
                               "--store", str(store)],
                    store, lambda: mpi_sweep(3, spec, "--store", store))
    assert rows(store) == ref


@pytest.mark.skipif(MPIRUN is None, reason="mpirun (openmpi-bin) is not installed")
def test_ranks_stop_when_mpirun_alone_is_killed(tmp_path, reference):
    spec, ref = reference
    store = tmp_path / "o.sqlite"
    kill_and_resume(tmp_path, [MPIRUN, "--oversubscribe", "-np", "3", EXE, "sweep", str(spec),
                               "--store", str(store)],
                    store, lambda: mpi_sweep(2, spec, "--store", store), launcher_only=True)
    assert rows(store) == ref


def test_sigint_stores_what_finished_and_exits_130(tmp_path, reference):
    spec, ref = reference
    store = tmp_path / "i.sqlite"
    p = subprocess.Popen([EXE, "sweep", str(spec), "--store", str(store), "--workers", "2"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while count(store) < 100 and p.poll() is None:
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert "rerun the same command to resume" in err
    part = rows(store)
    assert 100 <= len(part) < 3600
    assert all(ref[h] == v for h, v in part.items())  # no interrupted point was stored


def test_merge_of_task_stores_equals_the_single_store(tmp_path):
    spec = spec_file(tmp_path, SMALL)
    sweep(spec, "--store", tmp_path / "all.sqlite")
    parts = []
    for i in range(3):
        parts.append(tmp_path / f"part{i}.sqlite")
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(10 + i), SLURM_ARRAY_TASK_MIN="10",
                   SLURM_ARRAY_TASK_COUNT="3")
        if i == 0:  # the options, then the environment Slurm sets
            sweep(spec, "--store", parts[-1], "--task-index", "0", "--task-count", "3")
        else:
            sweep(spec, "--store", parts[-1], env=env)
    sizes = [count(p) for p in parts]
    assert sum(sizes) == 80 and all(s > 10 for s in sizes), sizes
    assert not set(rows(parts[0])) & set(rows(parts[1]))
    r = sweep("merge", tmp_path / "merged.sqlite", *parts)
    assert "80 rows (80 done, 0 failed)" in r.stdout
    assert rows(tmp_path / "merged.sqlite") == rows(tmp_path / "all.sqlite")
    status = json.loads(sweep("status", tmp_path / "merged.sqlite", "--json").stdout)
    assert status["pending"] == 0 and status["done"] == 80
    part_status = json.loads(sweep("status", parts[1], "--json").stdout)
    assert part_status["spec_points"] == sizes[1] and part_status["task_index"] == 1


def test_a_changed_spec_adds_only_its_new_points(tmp_path):
    store = tmp_path / "c.sqlite"
    sweep(spec_file(tmp_path, 'solver = "hard"\n[options]\nn = [10, 12]\n'), "--store", store)
    with sqlite3.connect(store) as db:
        before = dict(db.execute("SELECT hash, started FROM results"))
    r = sweep(spec_file(tmp_path, 'solver = "hard"\n[options]\nn = [10, 12, 14]\n', "b.toml"),
              "--store", store)
    assert "3 points (2 already stored): 1 done" in r.stdout
    with sqlite3.connect(store) as db:
        after = dict(db.execute("SELECT hash, started FROM results"))
    assert len(after) == 3 and all(after[h] == s for h, s in before.items())


def test_failures_are_recorded_and_retried_on_request(tmp_path):
    store = tmp_path / "f.sqlite"
    spec = spec_file(tmp_path, 'solver = "hard"\n[options]\nn = 10\nsolver = "closed-form"\n'
                               'preset = ["homogeneous", "random"]\n')
    r = sweep(spec, "--store", store, check=False)
    assert r.returncode == 3 and "1 points failed" in r.stderr, r.stderr
    with sqlite3.connect(store) as db:
        (error, started), = db.execute("SELECT error, started FROM results WHERE status='failed'")
    assert error == "options.solver: closed-form needs a homogeneous chain (equal masses and springs)"
    status = sweep("status", store)
    assert "failed   1" in status.stdout and "closed-form needs" in status.stdout
    assert "2 points (2 already stored): 0 done" in sweep(spec, "--store", store).stdout
    time.sleep(0.01)
    r = sweep(spec, "--store", store, "--retry-failed", check=False)
    assert r.returncode == 3 and "2 points (1 already stored): 0 done, 1 failed" in r.stdout
    with sqlite3.connect(store) as db:
        (again,), = db.execute("SELECT started FROM results WHERE status='failed'")
    assert again > started


def test_status_counts_pending_against_a_spec(tmp_path):
    store = tmp_path / "p.sqlite"
    sweep(spec_file(tmp_path, 'solver = "hard"\n[options]\nn = [10, 12]\n'), "--store", store)
    bigger = spec_file(tmp_path, 'solver = "hard"\n[options]\nn = [10, 12, 14, 16]\n', "b.toml")
    s = json.loads(sweep("status", store, "--spec", bigger, "--json").stdout)
    assert (s["done"], s["failed"], s["pending"], s["spec_points"]) == (2, 0, 2, 4)
    text = sweep("status", store).stdout
    assert "done     2" in text and "pending  0" in text


def test_summary_matches_numpy_on_the_exported_rows(tmp_path):
    store = tmp_path / "s.sqlite"
    sweep(spec_file(tmp_path, SMALL), "--store", store)
    csv = sweep("export", store, "--keys", "eta,collisions").stdout.splitlines()
    header = csv[0].split(",")
    assert header == ["hash", "status", "n", "seed", "eta", "collisions", "error"]
    data = [line.split(",") for line in csv[1:]]
    summary = json.loads(sweep("summary", store, "--group-by", "n", "--key", "eta",
                               "--format", "json").stdout)
    assert [g["group"]["n"] for g in summary] == [20, 30]
    for g in summary:
        eta = np.array([float(d[4]) for d in data if int(d[2]) == g["group"]["n"]])
        assert g["count"] == len(eta) == 40
        assert g["mean"] == pytest.approx(eta.mean(), rel=1e-14)
        assert g["std"] == pytest.approx(eta.std(ddof=1), rel=1e-12)
        assert g["sem"] == pytest.approx(eta.std(ddof=1) / np.sqrt(40), rel=1e-12)
        for q in (5, 50, 95):
            assert g[f"q{q:02d}"] == pytest.approx(np.percentile(eta, q), rel=1e-14)
        assert (g["min"], g["max"]) == (eta.min(), eta.max())
    text = sweep("summary", store, "--group-by", "n").stdout.splitlines()
    assert text[1].split() == ["n", "count", "mean", "std", "sem", "min", "max", "q05", "q50",
                               "q95"]
    jsonl = sweep("export", store, "--format", "jsonl").stdout.splitlines()
    assert len(jsonl) == 80 and json.loads(jsonl[0])["result"]["stop_reason"] == "receded"
    out = tmp_path / "out.csv"
    sweep("export", store, "--output", out)
    assert out.read_text().splitlines() == sweep("export", store).stdout.splitlines()


def test_progress_on_a_terminal(tmp_path, reference):
    spec, _ = reference
    master, slave = pty.openpty()
    p = subprocess.Popen([EXE, "sweep", str(spec), "--store", str(tmp_path / "t.sqlite"),
                          "--workers", "1"], stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    seen = b""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    p.wait()
    os.close(master)
    text = seen.decode(errors="replace")
    assert "sweep: " in text and " of 3600 points, " in text and "/s, 0 failed" in text, text[-500:]
    assert "s left" in text


def test_a_bad_spec_runs_nothing(tmp_path):
    store = tmp_path / "never.sqlite"
    # The second point's n is refused: the first must not run either.
    r = sweep(spec_file(tmp_path, 'solver = "hard"\n[options]\nn = [10, 0]\n'), "--store", store,
              check=False)
    assert r.returncode == 2 and r.stderr.startswith("error: options.n: "), r.stderr
    assert not store.exists()
    if MPIRUN:
        r = mpi_sweep(2, tmp_path / "spec.toml", "--store", store, check=False)
        assert r.returncode == 2 and r.stderr.count("error: options.n") == 1, r.stderr
        assert not store.exists()
