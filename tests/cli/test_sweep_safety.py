"""`restitution sweep` against hostile and unlucky files, end to end on real components: real
SQLite files, FIFOs and hard links in a temporary directory, a full disk made by RLIMIT_FSIZE,
real signals, a second process on the same store. Each refusal is exit 2 and one line naming the
file or field, within a second; nothing is written over an input; a sweep that is not all
answers exits 3; a point's identity follows its chain file's contents."""
import json
import os
import resource
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))

SMALL = 'solver = "hard"\n[options]\npreset = "random"\nn = 10\nseed = "1:30"\n'
# Planning alone takes tens of seconds (10^6 points), running far longer.
HUGE = 'solver = "hard"\n[options]\npreset = "random"\nn = 10\nseed = "1:1000000"\n'
# About 4 s of work on one core: long enough to be running while another process looks.
LONG = 'solver = "hard"\n[options]\npreset = "random"\nn = [40, 80, 120]\nseed = "1:1200"\n'
SCHEMA = ("CREATE TABLE results(hash TEXT PRIMARY KEY, params TEXT NOT NULL, result TEXT, "
          "status TEXT NOT NULL CHECK (status IN ('done', 'failed')), error TEXT, started TEXT, "
          "finished TEXT, seconds REAL, host TEXT, version TEXT, timing TEXT);"
          "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT);")


def run(*args, timeout=20, preexec_fn=None, stdout=subprocess.PIPE, cwd=None):
    return subprocess.run([EXE, *map(str, args)], stdout=stdout, stderr=subprocess.PIPE,
                          text=True, timeout=timeout, preexec_fn=preexec_fn, cwd=cwd)


def sweep(*args, **kw):
    return run("sweep", *args, **kw)


def refused(r, field, *words):
    """Exit 2 and one line "error: FIELD: ..." holding every word."""
    lines = r.stderr.splitlines()
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    assert len(lines) == 1 and lines[0].startswith(f"error: {field}: "), r.stderr[-2000:]
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert "internal" not in lines[0] and "terminate" not in r.stderr


def spec(tmp_path, text=SMALL, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """A real store of 30 done points (read-only for the tests that use it)."""
    d = tmp_path_factory.mktemp("store")
    path = d / "s.sqlite"
    r = sweep(spec(d), "--store", path, "--workers", "2")
    assert r.returncode == 0, r.stderr
    return path


def hand_made(path, rows, meta=(), schema=SCHEMA):
    """A store written with Python's sqlite3 (journal mode DELETE): rows of (hash, params,
    result, status)."""
    with sqlite3.connect(path) as db:
        db.executescript(schema)
        for h, params, result, status in rows:
            db.execute("INSERT INTO results(hash, params, result, status, error, seconds) "
                       "VALUES(?, ?, ?, ?, '', 0)", (h, params, result, status))
        db.executemany("INSERT INTO meta VALUES(?, ?)", meta)
    db.close()
    return path


def fifo(tmp_path, name="fifo"):
    path = tmp_path / name
    os.mkfifo(path)
    return path


def file_limit(size):
    """A preexec_fn: files may grow to `size` bytes, then writes fail with EFBIG (SIGXFSZ
    ignored, as a full disk fails them with ENOSPC)."""
    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))
    return limit


# ---- exports never over an input, every write checked ----

def test_export_never_writes_over_the_store(store, tmp_path):
    before = store.read_bytes()
    link = tmp_path / "link.sqlite"
    os.link(store, link)
    for target in (store, Path(os.path.relpath(store)), link, Path(str(store) + "-wal")):
        r = sweep("export", store, "--output", target, "--force")
        if target.name.endswith("-wal") and not target.exists():
            continue  # (no log left after a clean close: a new file there is harmless)
        refused(r, "--output", "is an input")
    assert store.read_bytes() == before
    assert run("sweep", "status", store).returncode == 0


def test_export_needs_force_for_an_existing_file_and_never_a_fifo(store, tmp_path):
    out = tmp_path / "out.csv"
    out.write_text("keep me\n")
    refused(sweep("export", store, "--output", out), "--output", "exists", "--force")
    assert out.read_text() == "keep me\n"
    assert sweep("export", store, "--output", out, "--force").returncode == 0
    assert out.read_text().splitlines()[1:] == sweep("export", store).stdout.splitlines()[1:]
    start = time.monotonic()
    refused(sweep("export", store, "--output", fifo(tmp_path)), "--output", "FIFO")
    assert time.monotonic() - start < 5


def test_export_on_a_full_disk_is_one_line_and_keeps_the_old_file(tmp_path):
    big = json.dumps({"eta": 0.5, "stop_reason": "receded", "pad": "x" * 2000})
    s = hand_made(tmp_path / "h.sqlite",
                  [(f"{i:064x}", '{"options":{"seed":%d},"solver":"hard"}' % i, big, "done")
                   for i in range(200)])
    out = tmp_path / "out.jsonl"
    out.write_text("old\n")
    r = sweep("export", s, "--format", "jsonl", "--output", out, "--force",
              preexec_fn=file_limit(100_000))
    refused(r, "--output", "cannot write", str(out))
    assert out.read_text() == "old\n"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    with open(tmp_path / "stdout.jsonl", "w") as sink:  # stdout a file on the full disk
        r = sweep("export", s, "--format", "jsonl", stdout=sink, preexec_fn=file_limit(100_000))
    refused(r, "stdout", "cannot write")


# ---- inputs: regular files only, at once ----

def test_a_fifo_or_a_device_as_an_input_is_refused_at_once(store, tmp_path):
    f = fifo(tmp_path)
    start = time.monotonic()
    refused(sweep(f, "--store", tmp_path / "x.sqlite"), "spec", "FIFO")
    refused(sweep("/dev/zero", "--store", tmp_path / "x.sqlite"), "spec", "/dev/zero")
    refused(sweep(spec(tmp_path), "--store", f), "--store", "FIFO")
    for command in ("status", "export", "summary"):
        refused(sweep(command, f), "--store", "FIFO")
        refused(sweep(command, "/dev/zero"), "--store", "/dev/zero")
    refused(sweep("status", store, "--spec", f), "spec", "FIFO")
    refused(sweep("merge", tmp_path / "m.sqlite", store, f), "parts", "FIFO")
    refused(sweep("merge", tmp_path / "m.sqlite", "/dev/zero"), "parts", "/dev/zero")
    assert time.monotonic() - start < 10  # (13 processes: well under a second each)
    assert not (tmp_path / "x.sqlite").exists()


def test_merge_into_one_of_its_parts_is_refused_at_once(store, tmp_path):
    out = tmp_path / "m.sqlite"
    assert sweep("merge", out, store).returncode == 0
    os.link(out, tmp_path / "same.sqlite")
    for part in (out, tmp_path / "." / "m.sqlite", tmp_path / "same.sqlite"):
        start = time.monotonic()
        refused(sweep("merge", out, store, part), "parts", "is the merged store itself")
        assert time.monotonic() - start < 2


# ---- JSON nesting: nothing deeper than 64 levels is ever held ----

def test_deep_specs_are_refused(tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    cases = {
        "d.json": '{"solver": "hard", "combine": %s}' % deep,
        "d2.json": '{"solver": "hard", "options": {"n": %s}}' % deep,
        "d.toml": 'solver = "hard"\n[' + ".".join(["a"] * 100_000) + "]\nx = 1\n",
        "d2.toml": 'solver = "hard"\n' + ".".join(["a"] * 100_000) + " = 1\n",
        "d3.toml": 'solver = "hard"\ncombine = ' + "[" * 200 + "]" * 200 + "\n",
    }
    for name, text in cases.items():
        refused(sweep(spec(tmp_path, text, name), "--store", tmp_path / "x.sqlite"), "spec",
                "nested deeper than 64 levels")
    long = spec(tmp_path, '{"solver": "hard", "combine": "%s"}' % ("x" * 100_000), "l.json")
    r = sweep(long, "--store", tmp_path / "x.sqlite")
    refused(r, "combine", "expected")
    assert len(r.stderr) < 300


def hostile(tmp_path, name, result, params='{"options":{"n":10},"solver":"hard"}'):
    return hand_made(tmp_path / name, [("ab" * 32, params, result, "done")],
                     meta=[("spec", '{"solver":"hard","options":{"n":10}}'), ("task", "0 of 1")])


def test_hostile_rows_are_one_line_naming_the_store(tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    stores = {
        "deep": hostile(tmp_path, "deep.sqlite", '{"eta": %s}' % deep),
        "not json": hostile(tmp_path, "bad.sqlite", '{"eta": '),
        "deep params": hostile(tmp_path, "dp.sqlite", '{"eta": 1}',
                               '{"options": {"n": %s}}' % deep),
        "params": hostile(tmp_path, "p.sqlite", '{"eta": 1}', '[1]'),
    }
    for what, s in stores.items():
        for command in (["summary", s], ["export", s, "--format", "jsonl"], ["export", s]):
            refused(sweep(*command), "--store", str(s), "row abababababab")
        if what != "deep params" and what != "params":
            refused(sweep("status", s), "--store", str(s), "row abababababab")


# ---- stores: regular files of our schema, every SQLite error one line ----

def test_foreign_and_damaged_stores_are_refused_and_left_alone(tmp_path):
    foreign = tmp_path / "foreign.sqlite"
    with sqlite3.connect(foreign) as db:
        db.execute("CREATE TABLE people(name TEXT)")
    db.close()
    before = foreign.read_bytes()
    refused(sweep(spec(tmp_path), "--store", foreign), "--store", "not a sweep store")
    assert foreign.read_bytes() == before  # no tables added to another program's file
    missing = hand_made(tmp_path / "m.sqlite", [],
                        schema=SCHEMA.replace(", timing TEXT", ""))
    refused(sweep(spec(tmp_path), "--store", missing), "--store", "no column timing")
    refused(sweep("status", missing), "--store", "no column timing")
    text = tmp_path / "text.sqlite"
    text.write_text("not a database at all, but long enough to be read as one " * 20)
    refused(sweep(spec(tmp_path), "--store", text), "--store", "text.sqlite")
    refused(sweep("status", tmp_path / "absent.sqlite"), "--store", "absent.sqlite")
    assert not (tmp_path / "absent.sqlite").exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes read-only files")
def test_a_read_only_store_is_refused(store, tmp_path):
    copy = tmp_path / "ro.sqlite"
    copy.write_bytes(store.read_bytes())
    copy.chmod(0o444)
    refused(sweep(spec(tmp_path), "--store", copy), "--store", "read-only")


def test_a_full_disk_while_running_is_one_line(tmp_path):
    s = tmp_path / "full.sqlite"
    many = 'solver = "hard"\n[options]\npreset = "random"\nn = 6\nseed = "1:600"\n'
    r = sweep(spec(tmp_path, many), "--store", s, "--workers", "2",
              preexec_fn=file_limit(120_000), timeout=60)
    refused(r, "--store", "full.sqlite")
    with sqlite3.connect(s) as db:  # what was committed is whole
        assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    db.close()


# ---- Ctrl-C while planning ----

def wait_stopped(p, limit):
    start = time.monotonic()
    out, err = p.communicate(timeout=limit + 5)
    return p.returncode, err, time.monotonic() - start


@pytest.mark.parametrize("which", ["run", "status"])
def test_sigint_stops_planning_at_once(tmp_path, store, which):
    huge = spec(tmp_path, HUGE)
    args = [huge, "--store", tmp_path / "h.sqlite"] if which == "run" else \
        ["status", store, "--spec", huge]
    p = subprocess.Popen([EXE, "sweep", *map(str, args)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    assert p.poll() is None, "planned 10^6 points in 1.5 s: the test needs a bigger spec"
    p.send_signal(signal.SIGINT)
    code, err, seconds = wait_stopped(p, 3)
    assert code == 130 and seconds < 1.5, (code, seconds, err)
    assert "interrupted" in err
    assert not (tmp_path / "h.sqlite").exists()


PY_SWEEP = """
import restitution as rs, sys
try:
    rs.sweep(sys.argv[1], store=sys.argv[2], workers=2)
except KeyboardInterrupt:
    print("KeyboardInterrupt")
"""


def test_sigint_stops_pythons_planning(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "build" / "python"))
    p = subprocess.Popen([sys.executable, "-c", PY_SWEEP, str(spec(tmp_path, HUGE)),
                          str(tmp_path / "h.sqlite")], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env)
    time.sleep(2.5)
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGINT)
    start = time.monotonic()
    out, err = p.communicate(timeout=10)
    assert "KeyboardInterrupt" in out and time.monotonic() - start < 1.5, (out, err)


# ---- a point's identity: its chain file's contents ----

def chain_rows(path):
    with sqlite3.connect(path) as db:
        found = {h: (json.loads(p), json.loads(r)["eta"]) for h, p, r in
                 db.execute("SELECT hash, params, result FROM results")}
    db.close()
    return found


def test_a_chain_files_contents_are_part_of_the_point(tmp_path):
    chain = tmp_path / "c.json"
    chain.write_text('{"springs": [1, 2, 3], "masses": [1, 1, 1, 1]}')
    s = spec(tmp_path, 'solver = "hard"\n[options]\nchain = "%s"\n' % chain)
    store = tmp_path / "c.sqlite"
    assert sweep(s, "--store", store).returncode == 0
    first = chain_rows(store)
    # Reformatted, the same chain: the same point, not run again.
    chain.write_text('{ "masses": [1.0, 1, 1, 1],\n  "springs": [1, 2.0, 3] }\n')
    r = sweep(s, "--store", store)
    assert r.returncode == 0 and "(1 already stored): 0 done" in r.stdout, r.stdout
    # Another chain in the same file: a new point, with its own eta.
    chain.write_text('{"springs": [1, 2, 4], "masses": [1, 1, 1, 1]}')
    r = sweep(s, "--store", store)
    assert r.returncode == 0 and "(0 already stored): 1 done" in r.stdout, r.stdout
    after = chain_rows(store)
    assert len(after) == 2 and set(first) < set(after)
    (new,) = set(after) - set(first)
    assert after[new][1] != first[next(iter(first))][1]
    direct = run("hard", "--chain", chain, "--json")
    assert json.loads(direct.stdout)["eta"] == after[new][1]


def test_a_bad_chain_file_is_found_by_the_plan(tmp_path):
    chain = tmp_path / "c.json"
    chain.write_text("not json")
    store = tmp_path / "c.sqlite"
    s = spec(tmp_path, 'solver = "hard"\n[options]\nchain = "%s"\nvelocity = [1, 2]\n' % chain)
    refused(sweep(s, "--store", store), "options.chain", "c.json")
    chain.unlink()
    refused(sweep(s, "--store", store), "options.chain", "c.json")
    assert not store.exists()


# The hashes of points without chain files, as every earlier version computed them: a change of
# the identity's form would silently rerun (or mismatch) every stored sweep.
PINNED = {
    'solver = "hard"\n[options]\nn = [5, 8]\npreset = ["homogeneous", "random"]\n': {
        "d01a46b89bfbc83022a165a0521fe040e451e21f7981e1c5529f4b298aa145a3",
        "95d2c538e309b161d217a5816a4af9b429c78a5dc8277e2d4f7fbb4fc406a4f9",
        "dfb13508b3d88f7e1f33dbfd08b391cf0c15d19e544648374217b441321874b1",
        "91c4635b6fe307b8a80569b6f7eaec00c955ac1ab192f727ec36660c9992509b"},
    'solver = "md"\n[options]\nn = 5\n': {
        "0f54d7bc6a054b39da1b2be91ca4e6db3eaf85033760d7d2946e32bb10f7e4e1"},
    'solver = "soft"\n[options]\nn = 6\nzeta = 2.0\n': {
        "776f531d9dd2a016e75c83f7483246f29e2196a8771b1483bd4b6fffc07f302e"},
    'solver = "collide"\n[options]\nn = 4\n': {
        "1dcb1cf10490f214b9cecafdcd03f5706a4fd57b6510c66571647044901f0f7d"},
}


@pytest.mark.parametrize("text", list(PINNED))
def test_points_without_chain_files_keep_their_hashes(tmp_path, text):
    store = tmp_path / "pin.sqlite"
    assert sweep(spec(tmp_path, text), "--store", store, "--workers", "1").returncode == 0
    with sqlite3.connect(store) as db:
        hashes = {h for (h,) in db.execute("SELECT hash FROM results")}
    db.close()
    assert hashes == PINNED[text]


# ---- one sweep per store ----

def test_a_second_sweep_on_a_store_is_refused_while_readers_work(tmp_path):
    store = tmp_path / "l.sqlite"
    long = spec(tmp_path, LONG)
    first = subprocess.Popen([EXE, "sweep", str(long), "--store", str(store), "--workers", "1"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:  # until it has stored something
            if sweep("status", store).returncode == 0 and \
                    " 0 rows" not in sweep("status", store).stdout:
                break
            time.sleep(0.1)
        start = time.monotonic()
        refused(sweep(long, "--store", store), "--store",
                f"is in use by another sweep (pid {first.pid})")
        assert time.monotonic() - start < 2
        refused(sweep("merge", store, _part(tmp_path)), "out",
                "is in use by another sweep")
        env = dict(os.environ, PYTHONPATH=str(ROOT / "build" / "python"))
        py = subprocess.run([sys.executable, "-c", "import restitution as rs, sys\n"
                             "try:\n rs.sweep(sys.argv[1], store=sys.argv[2], workers=1)\n"
                             "except ValueError as e:\n print(e)\n", str(long), str(store)],
                            capture_output=True, text=True, env=env, timeout=20)
        assert "is in use by another sweep" in py.stdout, (py.stdout, py.stderr)
        for reader in (["status", store], ["export", store], ["summary", store]):
            assert sweep(*reader).returncode == 0, sweep(*reader).stderr
        assert first.poll() is None, "the first sweep ended before the checks: make LONG longer"
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=20)
    assert first.returncode == 130
    # Its lock went with it.
    assert sweep(spec(tmp_path, SMALL, "small.toml"), "--store", store,
                 "--workers", "1").returncode == 0


def _part(tmp_path):
    part = tmp_path / "part.sqlite"
    if not part.exists():
        assert sweep(spec(tmp_path, SMALL, "part.toml"), "--store", part).returncode == 0
    return part


# ---- exit codes ----

def test_a_sweep_with_points_not_final_exits_3(tmp_path):
    s = spec(tmp_path, 'solver = "hard"\n[options]\nn = 20\nmax-impacts = [1, 100000]\n')
    r = sweep(s, "--store", tmp_path / "nf.sqlite", "--json")
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert json.loads(r.stdout)["not_final"] == 1
    assert "1 points stopped before their end was proved" in r.stderr
    assert "1 not final" in sweep("status", tmp_path / "nf.sqlite").stdout
