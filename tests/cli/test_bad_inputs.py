"""The bad-input corpus (bad_inputs.txt): every case ends within seconds with exit code 2 and one
line on stderr, "error: ...", naming the field. Run against the executable of RESTITUTION_EXE,
so the sanitizer build runs the same corpus (make test-sanitize)."""
import json
import os
import shlex
import subprocess
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
EXE = os.environ.get("RESTITUTION_EXE", str(HERE.parents[1] / "build" / "restitution"))

FILES = {
    "chain.json": '{"springs": [1, 1, 1]}',
    "deep.json": '{"springs": ' + "[" * 100000 + "]" * 100000 + "}",
    "nul_key.json": '{"springs": [1], "\\u0000masses": [1e6, 1]}',
    "duplicate.json": '{"springs": [1], "springs": [1, 2]}',
    "long_string.json": '{"springs": [1, "' + "x" * 20_000_000 + '"]}',
    "wide.json": '{"springs": [1e300, 1e-300]}',
    "syntax.json": '{"springs": [1,\n 2,,\n 3]}',
    "empty.json": "",
    "top_array.json": "[1, 2, 3]",
    "negative.json": '{"springs": [1, -1]}',
    "nested.json": '{"springs": [[1], 2]}',
    "masses_length.json": '{"springs": [1, 1], "masses": [1, 1]}',
    "masses_zero.json": '{"springs": [1, 1], "masses": [1, 0, 1]}',
    "spacing.json": '{"springs": [1], "spacing": -1}',
    "name.json": '{"springs": [1], "name": 5}',
    "no_springs_entries.json": '{"springs": []}',
    "no_springs.json": '{"masses": [1, 2]}',
    "extra.json": '{"springs": [1], "extra": 1}',
    "overflow.json": '{"springs": [1, 1e999]}',
    # Sweep specs: each refused before any point runs.
    "sw_empty_axis.toml": 'solver = "hard"\n[options]\nn = []\n',
    "sw_backwards.toml": 'solver = "hard"\n[options]\nseed = "9:1"\n',
    "sw_unknown_option.toml": 'solver = "hard"\n[options]\nbogus = 1\n',
    "sw_run_option.toml": 'solver = "hard"\n[options]\nrecord = "impacts"\n',
    "sw_threads.toml": 'solver = "md"\n[options]\nthreads = 2\n',
    "sw_wrong_type.toml": 'solver = "hard"\n[options]\nn = "many"\n',
    "sw_float_n.toml": 'solver = "hard"\n[options]\nn = 10.5\n',
    "sw_bad_value.toml": 'solver = "hard"\n[options]\nn = [10, 1]\n',
    "sw_check.toml": 'solver = "md"\n[options]\nzeta = [1, 2]\n',
    "sw_table.toml": 'solver = "hard"\n[options.n]\nx = 1\n',
    "sw_solver.toml": 'solver = "lammps"\n',
    "sw_no_solver.toml": '[options]\nn = 3\n',
    "sw_top_key.toml": 'solver = "hard"\nworkers = 3\n',
    "sw_combine.toml": 'solver = "hard"\ncombine = "outer"\n',
    "sw_zip.toml": 'solver = "hard"\ncombine = "zip"\n[options]\nn = [10, 20]\nk = [1]\n',
    "sw_too_many.toml": 'solver = "hard"\n[options]\nseed = "1:1000"\nn = "10:1010"\n',
    "sw_syntax.toml": 'solver = "hard"\n[options\n',
    "sw_spec.json": '{"solver": "hard", "options": {"n": [}}',
    "sw_not_a_store.sqlite": "plain text, not SQLite\n",
    "sw_good.toml": 'solver = "hard"\n[options]\nn = 5\n',
    # claims files for `reproduce --rejudge`: malformed checks behind a short circuit, alternatives
    "rj_pointer.json": '[{"id": "x", "measured": {"v": 1}, "check": {"test": "<=", "bound": 2, "of": "v"}}]',
    "rj_hidden.json": '[{"id": "x", "measured": {"v": 1}, "check": {"test": "all", "rules": [{"test": ">", "bound": 5, "of": "/v"}, {"bound": 1}]}}]',
    "rj_alt.json": '[{"id": "x", "measured": {"v": 1}, "check": null, "alternatives": [{"name": "a", "check": {"test": "any", "rules": [{"test": "<", "bound": 5, "of": "/v"}, {"test": 7}]}}]}]',
    "rj_alt_type.json": '[{"id": "x", "measured": {"v": 1}, "check": null, "alternatives": 3}]',
    "rj_deep.json": "[" * 100000 + "]" * 100000,
    "rj_wrong_type.json": '[{"id": "x", "measured": {"v": 1}, "check": {"test": "within", "target": "1", "abs": 1, "of": "/v"}}]',
}


def cases():
    out = []
    for line in (HERE / "bad_inputs.txt").read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        field, _, args = line.partition("|")
        out.append((field.strip(), shlex.split(args)))
    return out


CASES = cases()


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad")
    for name, text in FILES.items():
        (d / name).write_text(text)
    os.mkfifo(d / "fifo")
    (d / "directory").mkdir()
    return d


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 60, len(CASES)


@pytest.mark.parametrize("field,args", CASES, ids=[" ".join(a) or "(none)" for _, a in CASES])
def test_bad_input_gives_one_line_naming_the_field_and_exit_2(files, field, args):
    args = [str(files / a[1:]) if a.startswith("@") else a for a in args]
    start = time.monotonic()
    r = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=60)
    took = time.monotonic() - start
    assert r.returncode == 2, (args, r.returncode, r.stderr[-500:])
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, lines[:5]
    assert lines[0].startswith("error: ") and field in lines[0], lines[0][:500]
    assert len(lines[0]) < 600, len(lines[0])
    assert took < 30, took  # within seconds (the sanitizer build is slower)
