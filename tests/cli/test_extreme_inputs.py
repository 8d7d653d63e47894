"""Inputs that once hung or came out silently wrong and that have a right answer: each must
end within seconds with exit 0 and that answer (those without one are refused: bad_inputs.txt).
The references are the ordinary-units run (eta does not depend on the scale of k, m or v_c) or a
value held back from a longer run."""
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))


def run_json(*args):
    r = subprocess.run([EXE, *args, "--json"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, (args, r.returncode, r.stderr)
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def chains(tmp_path_factory):
    d = tmp_path_factory.mktemp("chains")
    files = {
        "heavy_pair.json": {"springs": [1], "masses": [1, 1e6]},
        "heavy_50.json": {"springs": [1] * 49, "masses": [1] * 49 + [1e6]},
        "stiff_pair.json": {"springs": [1e300]},
        "stiff_10.json": {"springs": [1e308] * 9},
        "light_10.json": {"springs": [1] * 9, "masses": [1e-308] * 10},
    }
    for name, doc in files.items():
        (d / name).write_text(json.dumps(doc))
    return d


@pytest.mark.parametrize("args", [["--k", "1e308"], ["--velocity", "1e140"],
                                  ["--velocity", "1e-150"], ["--k", "1e-300"]])
def test_hard_wall_in_extreme_units_gives_the_ordinary_eta(args):
    base = run_json("hard", "--n", "10")
    r = run_json("hard", "--n", "10", *args)
    assert r["collisions"] == base["collisions"] and r["stop_reason"] == "receded"
    assert abs(r["eta"] / base["eta"] - 1) < 1e-13, (r["eta"], base["eta"])


@pytest.mark.parametrize("name", ["stiff_10.json", "light_10.json"])
def test_chain_files_in_extreme_units(chains, name):
    base = run_json("hard", "--n", "10")
    r = run_json("hard", "--chain", str(chains / name))
    assert abs(r["eta"] / base["eta"] - 1) < 1e-13 and r["stop_reason"] == "receded"


def test_md_compare_runs_the_exact_solver_to_its_end(chains):
    # The exact value: 0.9999974146374616 after 88371 impacts (hard wall, receded).
    r = run_json("md", "--chain", str(chains / "heavy_pair.json"), "--compare")
    assert abs(r["eta_exact"] - 0.9999974146374616) < 1e-12
    assert r["collisions_exact"] == 88371 and r["stop_reason"] == "receded"


def test_heavy_backed_chain_is_not_stopped_by_the_default_cap(chains):
    r = run_json("hard", "--chain", str(chains / "heavy_50.json"))
    assert r["stop_reason"] == "receded" and r["collisions"] == 170905


@pytest.mark.parametrize("args", [["--n", "9", "--velocity", "1e-12"], ["--n", "9", "--k", "1e20"],
                                  ["--n", "9", "--velocity", "1e140"],
                                  ["--n", "9", "--duration", "1e300"]])
def test_md_does_not_depend_on_the_scale_of_the_motion(args):
    # MD integrates displacements: the motion may be tiny against the spacing.
    base = run_json("md", "--n", "9")
    r = run_json("md", *args)
    assert r["collisions"] == base["collisions"] and r["stop_reason"] == "receded"
    assert abs(r["eta"] / base["eta"] - 1) < 1e-12, (r["eta"], base["eta"])


def test_md_stiff_pair(chains):
    # n = 2: eta = 1 exactly (docs/numerics.md); k = 1e300 used to run to the horizon.
    r = run_json("md", "--chain", str(chains / "stiff_pair.json"), "--compare")
    assert r["stop_reason"] == "receded" and r["collisions"] == 2
    assert abs(r["eta"] - 1) < 1e-9 and abs(r["eta_exact"] - 1) < 1e-14
