"""Beyond the paper on the command line: `collide`, thermal draws (`--initial thermal`,
`--samples`), nonlinear bonds (`md --bond`, `--velocity-scan`) and the `beyond` page."""
import csv
import json
import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))


def run(*args, timeout=300):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


def json_of(*args):
    r = run(*args, "--jsonl")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_collide_keys_and_mirror_symmetry():
    doc = json_of("collide", "--n", "30")
    for key in ("restitution_coefficient", "eta", "collisions", "contact_time", "energy_error",
                "momentum_error", "velocity_a", "velocity_b", "stop_reason", "n", "other_n"):
        assert key in doc, key
    wall = json_of("hard", "--n", "30")
    assert abs(doc["eta"] - wall["eta"]) < 1e-12 and doc["collisions"] == wall["collisions"]
    assert doc["other_n"] == 30 and doc["stop_reason"] == "receded"


def test_collide_other_chain_options_and_records(tmp_path):
    doc = json_of("collide", "--n", "40", "--other-n", "80")
    assert doc["other_n"] == 80 and abs(doc["restitution_coefficient"] - 0.5) < 0.01
    doc = json_of("collide", "--preset", "cushioned", "--n", "17", "--other-preset", "random",
                  "--other-n", "12", "--other-seed", "3", "--velocity", "0.5",
                  "--other-velocity", "0.5")
    assert "random" in doc["other_chain"] and doc["stop_reason"] == "receded"
    r = run("collide", "--n", "10", "--other-n", "15", "--record", "impacts,modes", "--out",
            str(tmp_path / "c"))
    assert r.returncode == 0, r.stderr
    impacts = rows(tmp_path / "c" / "impacts.csv")
    assert impacts[0]["t_p[t0]"] == "0" and float(impacts[0]["J_p[m a/t0]"]) == 1.0
    assert len(rows(tmp_path / "c" / "final_modes_a.csv")) == 10
    assert len(rows(tmp_path / "c" / "final_modes_b.csv")) == 15


def test_thermal_samples_summary_csv_and_histogram(tmp_path):
    doc = json_of("hard", "--n", "10", "--initial", "thermal", "--temperature", "1",
                  "--samples", "60", "--out", str(tmp_path / "t"))
    for key in ("samples", "eta_mean", "eta_std", "eta_quantiles", "velocity_ratio_mean",
                "p_eta_above_1", "tasaki_ratio"):
        assert key in doc, key
    assert doc["samples"] == 60 and set(doc["eta_quantiles"]) == {"q05", "q25", "q50", "q75", "q95"}
    draws = rows(tmp_path / "t" / "thermal_samples.csv")
    assert [int(d["seed"]) for d in draws] == list(range(1, 61))
    assert (tmp_path / "t" / "thermal_histogram.png").stat().st_size > 10000
    # Deterministic per seed: draw 7 of the samples is the single run with seed 7.
    one = json_of("hard", "--n", "10", "--initial", "thermal", "--temperature", "1",
                  "--thermal-seed", "7")
    assert float(draws[6]["eta"]) == one["eta"] and one["initial"] == "thermal"


def test_thermal_on_every_solver():
    for args in (("soft", "--zeta", "2"), ("collide",), ("md", "--integrator", "yoshida4")):
        doc = json_of(*args, "--n", "12", "--initial", "thermal", "--temperature", "0.2",
                      "--samples", "5")
        assert doc["samples"] == 5 and doc["not_final"] == 0, (args, doc)


def test_bonds_and_velocity_scan(tmp_path):
    for bond, extra in (("fpu-alpha", ["--alpha", "-0.3"]), ("fpu-beta", ["--beta", "1"]),
                        ("toda", ["--toda-b", "1"]), ("lennard-jones", []), ("hertz", [])):
        doc = json_of("md", "--n", "10", "--bond", bond, *extra, "--integrator", "yoshida4")
        assert doc["bond"]["kind"] == bond and doc["stop_reason"] in ("receded", "quiet"), doc
        assert doc["energy_drift"] < 1e-8, (bond, doc["energy_drift"])
    r = run("md", "--n", "10", "--bond", "hertz", "--velocity-scan", "0.01:10:4", "--out",
            str(tmp_path / "s"))
    assert r.returncode == 0, r.stderr
    scan = rows(tmp_path / "s" / "velocity_scan.csv")
    assert len(scan) == 4
    etas = [float(s["eta"]) for s in scan]
    assert max(etas) - min(etas) < 1e-10  # hertz: scale invariant
    assert (tmp_path / "s" / "velocity_scan.png").exists()


def test_beyond_page(tmp_path):
    out = tmp_path / "b"
    r = run("beyond", "--quick", "--out", str(out))
    assert r.returncode == 0, r.stderr
    text = (out / "beyond.md").read_text()
    for heading in ("Two homogeneous chains", "Thermal", "eta(v) for each bond"):
        assert heading in text, heading
    for name in ("two_chains", "thermal", "bonds"):
        for ext in ("png", "svg", "pdf"):
            assert (out / f"{name}.{ext}").stat().st_size > 1000, (name, ext)
    two = json.loads((out / "data" / "two_chains.json").read_text())
    e_half = [r["restitution_coefficient"] for r in two["by_n1"]["40"] if r["n2"] == 80][0]
    assert abs(e_half - 0.5) < 0.01


def test_collide_in_a_sweep(tmp_path):
    spec = tmp_path / "two.toml"
    spec.write_text('solver = "collide"\n[options]\nn = 10\nother-n = [10, 20, 30]\n')
    store = tmp_path / "two.sqlite"
    r = run("sweep", str(spec), "--store", str(store), "--workers", "1")
    assert r.returncode == 0, r.stderr
    r = run("sweep", "export", str(store))
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 4 and all(",done," in line for line in lines[1:]), r.stdout
    # Two equal chains: the hard wall's eta.
    equal = [line for line in lines[1:] if ",done,10," in line][0]
    wall = json_of("hard", "--n", "10")
    assert abs(float(equal.split(",")[3]) - wall["eta"]) < 1e-12
