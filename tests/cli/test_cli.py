"""The command line end to end: exit codes, one-line errors, JSON keys, record files, and every
`build/restitution ...` command shown in README.md and docs/."""
import csv
import json
import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))


def run(*args, timeout=120):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


def test_version_and_help():
    r = run("--version")
    assert r.returncode == 0 and r.stdout.startswith("restitution ")
    assert "commit " in r.stdout and "isa: x86-64" in r.stdout, r.stdout
    r = run("--help")
    assert r.returncode == 0 and "hard" in r.stdout
    r = run("hard", "--help")
    assert r.returncode == 0
    for flag in ("--preset", "--n", "--k", "--ratio", "--seed", "--chain", "--velocity", "--json",
                 "--record", "--out", "--solver"):
        assert flag in r.stdout, flag


def test_json_has_the_contract_keys():
    r = run("hard", "--preset", "homogeneous", "--n", "9", "--k", "8", "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    for key in ("eta", "velocity_ratio", "collisions", "contact_time", "energy_error", "n"):
        assert key in doc, key
    assert doc["n"] == 9 and doc["collisions"] == 8
    assert abs(doc["velocity_ratio"] ** 2 - doc["eta"]) < 1e-15
    assert doc["energy_error"] < 1e-12
    assert doc["stop_reason"] == "receded"


def test_summary_names_fields_with_units():
    r = run("hard", "--preset", "cushioned", "--n", "33", "--ratio", "0.2")
    assert r.returncode == 0, r.stderr
    assert "eta" in r.stdout and "K_a / K_b" in r.stdout and " t0" in r.stdout
    assert re.search(r"collisions\s+24", r.stdout)


BAD = [
    (["hard", "--n", "1"], "--n"),
    (["hard", "--n", "abc"], "--n"),
    (["hard", "--k", "0"], "--k"),
    (["hard", "--k", "-2"], "--k"),
    (["hard", "--k", "inf"], "--k"),
    (["hard", "--k", "nan"], "--k"),
    (["hard", "--preset", "cushioned", "--ratio", "0"], "--ratio"),
    (["hard", "--preset", "cushioned", "--ratio", "1.5"], "--ratio"),
    (["hard", "--preset", "cushioned", "--k", "2"], "--k"),
    (["hard", "--preset", "homogeneous", "--ratio", "0.5"], "--ratio"),
    (["hard", "--seed", "3"], "--seed"),
    (["hard", "--preset", "random", "--spread", "1"], "--spread"),
    (["hard", "--preset", "bogus"], "--preset"),
    (["hard", "--velocity", "0"], "--velocity"),
    (["hard", "--record", "movies"], "--record"),
    (["hard", "--out", "x"], "--out"),
    (["hard", "--modes", "1,2"], "--modes"),
    (["hard", "--record", "modes", "--modes", "0"], "--modes"),
    (["hard", "--record-dt", "0.1"], "--record-dt"),
    (["hard", "--max-impacts", "0"], "--max-impacts"),
    (["hard", "--preset", "cushioned", "--solver", "closed-form"], "--solver"),
    (["hard", "--solver", "qr"], "--solver"),
    (["hard", "--precision", "quad"], "--precision"),
    (["hard", "--precision", "extended", "--record", "modes"], "--precision"),
    (["hard", "--n", "20", "--record", "trajectory", "--record-dt", "1e-7"], "--record-dt"),
    (["hard", "--chain", "/no/such/file.json"], "--chain"),
    (["hard", "--bogus"], "--bogus"),
    ([], "subcommand"),
    (["md", "--wall", "soft"], "--zeta"),
    (["md", "--zeta", "3"], "--zeta"),
    (["md", "--wall", "well", "--zeta", "1", "--impact", "located"], "--impact"),
    (["md", "--integrator", "rk4"], "--integrator"),
    (["md", "--dt", "0"], "--dt"),
    (["md", "--dt", "-1"], "--dt"),
    (["md", "--wall", "glass", "--zeta", "1"], "--wall"),
    (["md", "--record", "modes"], "--record"),
    (["md", "--record-dt", "0.1"], "--record-dt"),
    (["soft"], "--zeta"),
    (["soft", "--zeta", "0"], "--zeta"),
    (["soft", "--zeta", "1", "--zeta-scan", "1:2:3"], "--zeta"),
    (["soft", "--zeta-scan", "2:1:3"], "--zeta-scan"),
    (["soft", "--zeta-scan", "1:2"], "--zeta-scan"),
    (["soft", "--zeta-scan", "1:2:0"], "--zeta-scan"),
    (["soft", "--zeta", "1", "--model", "rubber"], "--model"),
    (["soft", "--zeta", "1", "--out", "x"], "--out"),
    (["soft", "--zeta-scan", "1:2:3", "--json"], "--json"),
]


@pytest.mark.parametrize("args,field", BAD)
def test_bad_flags_give_one_line_and_exit_2(args, field):
    r = run(*args)
    assert r.returncode == 2, (args, r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: ") and field in lines[0], lines[0]


BAD_FILES = [
    ('{"springs": [1, 1', "chain.json: malformed JSON at line 1, column"),
    ('{"springs": [1, -1]}', "springs[1]"),
    ('{"springs": [1, 1], "masses": [1, 1]}', "masses"),
    ('{"springs": [1, 1], "masses": [1, 0, 1]}', "masses[1]"),
    ('{"springs": []}', "n"),
    ('{"springs": [1, "x"]}', "springs[1]"),
    ('{"masses": [1, 2]}', "springs"),
    ('{"springs": [1], "extra": 1}', "extra"),
]


@pytest.mark.parametrize("text,field", BAD_FILES)
def test_bad_chain_files_give_one_line_and_exit_2(tmp_path, text, field):
    path = tmp_path / "chain.json"
    path.write_text(text)
    r = run("hard", "--chain", str(path))
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and field in lines[0], lines


def test_nearly_decoupled_chain_is_refused_not_a_crash(tmp_path):
    springs = [1.0] * 199
    springs[99] = 1e-14  # two identical halves, their modes degenerate to rounding
    path = tmp_path / "weak.json"
    path.write_text(json.dumps({"springs": springs}))
    for command in ("hard", "spectrum"):
        r = run(command, "--chain", str(path), "--json")
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: chain: modes closer than rounding")


def test_chain_file_conflicts_with_preset_flags(tmp_path):
    path = tmp_path / "chain.json"
    path.write_text('{"springs": [1, 1, 1]}')
    r = run("hard", "--chain", str(path), "--n", "5")
    assert r.returncode == 2 and r.stderr.startswith("error: ")
    assert len(r.stderr.strip().splitlines()) == 1


def test_chain_file_reproduces_the_preset(tmp_path):
    springs = [19.2] * 16 + [96.0] * 16  # cushioned(33, 0.2), K = 1
    path = tmp_path / "cushion.json"
    path.write_text(json.dumps({"springs": springs}))
    a = json.loads(run("hard", "--chain", str(path), "--json").stdout)
    b = json.loads(run("hard", "--preset", "cushioned", "--n", "33", "--ratio", "0.2", "--json").stdout)
    assert a["collisions"] == b["collisions"] == 24
    assert abs(a["eta"] - b["eta"]) < 1e-12


def test_unequal_masses_from_a_file(tmp_path):
    path = tmp_path / "masses.json"
    path.write_text(json.dumps({"springs": [1, 2, 1, 2], "masses": [1, 3, 1, 3, 1]}))
    r = run("hard", "--chain", str(path), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert 0 < doc["eta"] <= 1 and doc["energy_error"] < 1e-12


def test_md_json_and_compare():
    r = run("md", "--n", "100", "--integrator", "euler-cromer", "--json", "--compare")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    for key in ("eta", "velocity_ratio", "collisions", "energy_drift", "steps", "eta_exact", "eta_difference"):
        assert key in doc, key
    assert doc["dt"] == 0.001 and doc["integrator"] == "euler-cromer" and doc["impact_rule"] == "step-end"
    assert doc["energy_drift"] < 5e-4  # the paper's claim, n = 100
    assert doc["collisions"] == doc["collisions_exact"] == 87
    assert abs(doc["eta_difference"]) < 1e-3 and doc["stop_reason"] == "receded"


def test_md_soft_wall_agrees_with_the_exact_solver():
    r = run("md", "--n", "9", "--k", "8", "--wall", "soft", "--zeta", "10", "--json", "--compare")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["wall"] == "soft" and doc["zeta"] == 10
    assert abs(doc["eta_difference"]) < 1e-6 and doc["collisions"] == doc["collisions_exact"]


def test_md_records(tmp_path):
    r = run("md", "--n", "9", "--k", "8", "--record", "impacts,trajectory", "--record-dt", "0.05",
            "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    impacts = read_csv(tmp_path / "impacts.csv")
    assert len(impacts) == 9 and impacts[0][0] == "p"
    traj = read_csv(tmp_path / "trajectory.csv")
    assert traj[0][0] == "t[t0]" and len(traj[0]) == 10 and len(traj) > 100


def test_soft_json_keys():
    r = run("soft", "--n", "30", "--zeta", "1e-4", "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    for key in ("eta", "eta_perturbative", "eta_asymptotic", "collisions", "contact_time", "energy_error"):
        assert key in doc, key
    assert doc["collisions"] == 1 and doc["energy_error"] < 1e-12 and doc["model"] == "one-sided"
    assert 0 < doc["inelasticity"] < 1e-5
    r = run("soft", "--preset", "cushioned", "--n", "33", "--zeta", "1e-3", "--model", "well", "--json")
    doc = json.loads(r.stdout)
    assert r.returncode == 0 and doc["eta_asymptotic"] is None and doc["half_period"] > 0


def test_soft_zeta_scan(tmp_path):
    r = run("soft", "--n", "20", "--zeta-scan", "1e-4:1e4:9", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    rows = read_csv(tmp_path / "zeta_scan.csv")
    assert rows[0][0] == "zeta[m/t0^2]" and len(rows) == 10
    zetas = [float(row[0]) for row in rows[1:]]
    assert abs(zetas[0] - 1e-4) < 1e-18 and abs(zetas[-1] - 1e4) < 1e-8
    r = run("soft", "--n", "10", "--zeta-scan", "1:1:1")  # to stdout
    assert r.returncode == 0 and r.stdout.count("\n") == 2


def read_csv(path):
    # The rows after the "# key: value" provenance lines.
    with open(path, newline="") as f:
        return list(csv.reader(line for line in f if not line.startswith("#")))


def test_records_are_written_with_units(tmp_path):
    out = tmp_path / "rec"
    r = run("hard", "--n", "9", "--k", "8", "--json", "--record", "impacts,modes,trajectory",
            "--out", str(out))
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    f = doc["collisions"]
    impacts = read_csv(out / "impacts.csv")
    assert impacts[0] == ["p", "t_p[t0]", "dt_p[t0]", "v_p[a/t0]", "dt_p_star", "v_p_star"]
    assert len(impacts) == f + 1
    assert float(impacts[1][1]) == 0.0 and float(impacts[1][3]) == 1.0  # t_1 = 0, v_1 = v_c
    energies = read_csv(out / "mode_energies.csv")
    assert energies[0][0] == "p" and energies[0][1] == "E_1[m a^2/t0^2]" and len(energies[0]) == 10
    assert len(energies) == f + 2  # header + p = 0..f
    final = read_csv(out / "final_modes.csv")
    assert final[0] == ["j", "omega_j[1/t0]", "g_j", "E_j[m a^2/t0^2]"] and len(final) == 10
    assert abs(float(final[1][3]) - doc["eta"] * 4.5) < 1e-12  # E_1^(f) = eta M v_c^2 / 2
    traj = read_csv(out / "trajectory.csv")
    assert traj[0][0] == "t[t0]" and len(traj[0]) == 10 and len(traj) > 50
    assert min(float(row[1]) for row in traj[1:]) > -1e-10  # x_1 never behind the wall


def test_max_impacts_is_reported_not_hidden():
    r = run("hard", "--n", "50", "--max-impacts", "3", "--json")
    assert r.returncode == 3
    assert json.loads(r.stdout)["stop_reason"] == "max_impacts"
    assert "warning" in r.stderr and "not final" in r.stderr


# The pages whose `sh` blocks are runnable: README.md and every page of docs/. A command that is
# not meant to run in the tests (hours, gigabytes) is shown in a `text` block instead.
DOC_PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]


def readme_commands():
    commands = []
    for page in DOC_PAGES:
        blocks = re.findall(r"```(?:sh|bash)\n(.*?)```", page.read_text(), re.S)
        commands += [line.strip() for block in blocks for line in block.splitlines()
                     if line.strip().startswith("build/restitution ")]
    return commands


def test_readme_has_commands():
    readme = (ROOT / "README.md").read_text()
    assert re.search(r"```(?:sh|bash)\nbuild/restitution ", readme), "README.md shows no command"
    assert len(readme_commands()) >= 4


@pytest.fixture(scope="module")
def readme_stores(tmp_path_factory):
    return tmp_path_factory.mktemp("readme_stores")


@pytest.mark.parametrize("command", readme_commands())
def test_readme_command_runs(command, tmp_path, readme_stores):
    args = command.split()[1:]
    if args[:2] == ["reproduce", "--quick"] and args[2:3] == ["--out"] and len(args) == 4:
        # The very run test_reproduce.py's fixture makes and checks file by file (~1 min): once.
        from test_reproduce import QUICK_ARGS
        assert args[:2] == QUICK_ARGS
        return
    if "--out" in args:  # keep the repository clean: records go to a temporary directory
        i = args.index("--out") + 1
        args[i] = str(tmp_path / args[i])
    # Sweep stores too, one directory for all the commands (in README order: status reads the
    # store the sweep before it wrote).
    args = [str(readme_stores / a) if a.endswith(".sqlite") else a for a in args]
    r = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, (command, r.stderr)


@pytest.mark.parametrize("result", ["hard", "soft", "well", "md", "perturbative", "collide"])
def test_reference_key_tables_are_the_schema(result):
    # docs/reference/schema.md's key tables are `restitution schema <result>` verbatim (one list
    # feeds both); the table lives there only, so no other page can hold a stale copy.
    page = ROOT / "docs" / "reference" / "schema.md"
    block = re.search(rf"<!-- schema {result} -->\n(.*?)<!-- end schema -->", page.read_text(),
                      re.S)
    assert block, f"{page.name} has no table for {result}"
    r = run("schema", result)
    assert r.returncode == 0, r.stderr
    assert block.group(1) == r.stdout, f"{page.name}'s {result} table differs from `schema {result}`"
    for other in DOC_PAGES:
        assert other == page or f"<!-- schema {result} -->" not in other.read_text(), other


def test_json_keys_are_the_schema_fields():
    # The JSON object carries every scalar field of the schema, and only documented extras.
    doc = json.loads(run("hard", "--n", "20", "--json").stdout)
    table = run("schema", "hard").stdout
    fields = re.findall(r"^\| `(\w+)` \|", table, re.M)
    assert fields and all(f in doc for f in fields)
    extras = set(doc) - set(fields)
    assert extras == {"chain", "velocity", "version", "units", "peak_memory_mb", "spectrum_solver",
                      "precision", "search", "engine", "threads", "threads_used", "timing",
                      "schema_version", "params", "provenance"}, extras


def test_check_digits_tells_a_regular_chain_from_a_chaotic_one():
    # A homogeneous chain keeps ~13 digits in double; a long cushioned chain is chaotic under
    # repeated impacts, so double and long double part after a few digits (docs/accuracy.md, Chaos).
    regular = json.loads(run("hard", "--n", "300", "--check-digits", "--json").stdout)
    assert regular["check_digits"]["digits"] >= 11, regular["check_digits"]
    chaotic = json.loads(run("hard", "--preset", "cushioned", "--n", "1000", "--ratio", "0.2",
                             "--check-digits", "--json").stdout)
    d = chaotic["check_digits"]
    assert d["digits"] < 9 and d["difference"] == abs(chaotic["eta"] - d["eta_extended"]), d
    text = run("hard", "--n", "50", "--check-digits").stdout
    assert "check_digits: extended precision eta" in text


def test_time_unit_is_labelled_for_any_velocity():
    # t0 is the inputs' unit; it is a/v_c only at --velocity 1.
    assert json.loads(run("hard", "--n", "5", "--json").stdout)["units"]["time"] == "t0 = a/v_c"
    for command in ("hard", "soft", "md"):
        extra = ["--zeta", "1"] if command == "soft" else []
        doc = json.loads(run(command, "--n", "5", "--velocity", "4", *extra, "--json").stdout)
        assert "a/v_c = 0.25 t0" in doc["units"]["time"], (command, doc["units"])


def test_json_carries_schema_version_params_and_provenance():
    r = run("hard", "--n", "7", "--k", "2", "--jsonl")
    assert r.returncode == 0 and r.stdout.count("\n") == 1, r.stdout  # JSON Lines: one line
    doc = json.loads(r.stdout)
    assert doc["schema_version"] == 1
    p = doc["params"]
    assert p["n"] == 7 and p["k"] == 2 and p["velocity"] == 1 and p["preset"] == "homogeneous"
    assert p["record"] == [] and p["reference"] is False and p["chain"] is None
    prov = doc["provenance"]
    assert prov["argv"][1:] == ["hard", "--n", "7", "--k", "2", "--jsonl"]
    for key in ("version", "git_hash", "compiler", "flags", "isa", "host", "start_time"):
        assert prov[key], key
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True,
                          text=True)
    if head.returncode == 0:
        assert prov["git_hash"].startswith(head.stdout.strip()), prov["git_hash"]
    # The params are enough to run it again.
    again = json.loads(run("hard", "--n", str(p["n"]), "--k", str(p["k"]), "--json").stdout)
    assert again["eta"] == doc["eta"]


def test_csv_starts_with_provenance_and_out_is_not_overwritten(tmp_path):
    out = tmp_path / "run"
    assert run("hard", "--n", "9", "--record", "impacts", "--out", str(out)).returncode == 0
    lines = (out / "impacts.csv").read_text().splitlines()
    comments = [line for line in lines if line.startswith("# ")]
    assert any(line.startswith("# git_hash: ") for line in comments), comments
    assert lines[len(comments)].startswith("p,t_p[t0]")
    again = run("hard", "--n", "9", "--record", "impacts", "--out", str(out))
    assert again.returncode == 2 and "--out" in again.stderr and "--force" in again.stderr
    assert again.stderr.count("\n") == 1
    assert run("hard", "--n", "9", "--record", "impacts", "--out", str(out),
               "--force").returncode == 0


def test_convolution_engine_gives_the_modes_engines_answer_and_says_which_ran(tmp_path):
    # Same keys, the same collisions and eta to 1e-10; auto picks convolution from n = 3000.
    modes = json.loads(run("hard", "--n", "500", "--engine", "modes", "--json").stdout)
    conv = json.loads(run("hard", "--n", "500", "--engine", "convolution", "--json").stdout)
    assert set(conv) == set(modes)
    assert conv["engine"] == "convolution" and modes["engine"] == "modes"
    assert conv["collisions"] == modes["collisions"]
    assert abs(conv["eta"] - modes["eta"]) < 1e-10
    assert json.loads(run("hard", "--n", "2999", "--json").stdout)["engine"] == "modes"
    assert json.loads(run("hard", "--n", "3000", "--json").stdout)["engine"] == "convolution"
    # --record modes: the final modes (the engine has no per-impact modes), and impacts.
    out = tmp_path / "conv"
    r = run("hard", "--n", "300", "--engine", "convolution", "--record", "impacts,modes",
            "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["final_modes.csv", "impacts.csv"]
    rows = [l for l in (out / "final_modes.csv").read_text().splitlines() if not l.startswith("#")]
    assert len(rows) == 1 + 300


def test_reference_options_tables_are_the_solver_table():
    # docs/reference/options.md's tables are `restitution schema <solver> --options` verbatim: the
    # solver table's field list, the same one the subcommand's --help and a sweep spec read.
    page = (ROOT / "docs" / "reference" / "options.md").read_text()
    blocks = dict(re.findall(r"<!-- options (\w+) -->\n(.*?)<!-- end options -->", page, re.S))
    assert set(blocks) == {"hard", "soft", "md", "collide", "spectrum"}, sorted(blocks)
    for solver, table in blocks.items():
        r = run("schema", solver, "--options")
        assert r.returncode == 0, r.stderr
        assert table == r.stdout, f"options.md's {solver} table differs from `schema {solver} --options`"
        # Every option of the table is an option of the subcommand, and the other way round.
        listed = set(re.findall(r"^\| `(--[\w-]+)` \|", table, re.M))
        help_text = run(solver, "--help").stdout
        offered = set(re.findall(r"^\s+(--[\w-]+)", help_text, re.M)) - {"--help", "--json",
                                                                          "--jsonl"}
        assert listed == offered, (solver, listed ^ offered)
