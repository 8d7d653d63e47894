"""`collide` under extreme values: every numeric option, given 1e300, 1e-300, -1, nan or inf,
either runs (where the value is usable) or exits 2 with one line naming that very option, never
an option derived from it; the same for the thermal options and the units checks of the solvers
that run in the units given. And chain B's default is A's mirror image, so that the symmetric
collision is the hard wall of A's contact end for any chain."""
import json
import os
import random
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))

EXTREMES = ["1e300", "1e-300", "-1", "nan", "inf"]
# Each numeric option of collide, with what it needs beside it.
OPTIONS = {
    "--n": [], "--k": [], "--ratio": ["--preset", "cushioned"],
    "--seed": ["--preset", "random"], "--spread": ["--preset", "random"],
    "--mass-spread": ["--preset", "random"],
    "--other-n": [], "--other-k": [], "--other-ratio": ["--other-preset", "cushioned"],
    "--other-seed": ["--other-preset", "random"],
    "--velocity": [], "--other-velocity": [], "--max-impacts": [],
    "--temperature": ["--initial", "thermal"],
    "--thermal-seed": ["--initial", "thermal", "--temperature", "0.01"],
    "--samples": ["--initial", "thermal", "--temperature", "0.01"],
    "--threads": [],
}
# The values that are usable: a run, exit 0.
USABLE = {("--other-velocity", "1e-300"),  # beside v_A = 1: the closing speed is ordinary
          ("--spread", "1e-300"), ("--mass-spread", "1e-300"),  # nearly homogeneous
          ("--temperature", "1e-300")}  # nearly cold


def run(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120)


def test_every_numeric_option_is_covered():
    help_text = run("collide", "--help").stdout
    numeric = set(re.findall(r"^\s+(--[\w-]+) (?:FLOAT|UINT|INT)\b", help_text, re.M))
    assert numeric == set(OPTIONS), numeric ^ set(OPTIONS)


@pytest.mark.parametrize("value", EXTREMES)
@pytest.mark.parametrize("option", list(OPTIONS))
def test_an_extreme_value_names_its_own_option(option, value):
    r = run("collide", "--n", "10", *OPTIONS[option], f"{option}={value}")
    if (option, value) in USABLE:
        assert r.returncode == 0, r.stderr
        return
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"error: {option}: "), lines[0]


# The solvers that run in the units given (thermal states, nonlinear bonds) name the chain's
# parameter or the speed that is out of range, not the speed by default.
@pytest.mark.parametrize("args,option", [
    (["hard", "--initial", "thermal", "--temperature", "1", "--k", "1e300"], "--k"),
    (["hard", "--initial", "thermal", "--temperature", "1", "--k", "1e-300"], "--k"),
    (["hard", "--initial", "thermal", "--temperature", "1", "--preset", "cushioned", "--ratio",
      "1e-300"], "--ratio"),
    (["hard", "--initial", "thermal", "--temperature", "1", "--velocity", "1e300"], "--velocity"),
    (["soft", "--zeta", "1e200", "--initial", "thermal", "--temperature", "1", "--k", "1e200"],
     "--k"),
    (["md", "--bond", "fpu-beta", "--beta", "1", "--k", "1e300"], "--k"),
    (["collide", "--preset", "cushioned", "--n", "11", "--ratio", "1e-300", "--other-preset",
      "homogeneous"], "--ratio"),
    (["collide", "--n", "10", "--other-preset", "cushioned", "--other-ratio", "1e-30"],
     "--other-ratio"),
    (["collide", "--n", "10", "--velocity", "0", "--other-velocity", "1e-300"],
     "--other-velocity"),
])
def test_units_refusals_name_the_option_given(args, option):
    r = run(*args)
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {option}: "), r.stderr


def json_of(*args):
    r = run(*args, "--json")
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def write_chain(path, springs, masses):
    path.write_text(json.dumps({"springs": springs, "masses": masses}))
    return str(path)


def cushioned(n, ratio):
    """The preset's springs (conventions.md): floor((n-1)/2) of k_w in front, k_s behind, series
    stiffness 1."""
    front, back = (n - 1) // 2, (n - 1) - (n - 1) // 2
    k_s = front / ratio + back
    return [ratio * k_s] * front + [k_s] * back, [1.0] * n


def asymmetric(n, seed):
    rng = random.Random(seed)
    return ([rng.uniform(0.8, 1.2) for _ in range(n - 1)],
            [rng.uniform(0.8, 1.2) for _ in range(n)])


# Chain B by default: A's mirror image. At equal and opposite speeds (and at any others: only
# the closing speed matters) the cold collision is the hard wall of A seen from its last mass:
# `hard` on A reversed. (The cushioned chain's stiff end: collide and hard agree to 7e-12 there;
# the random chain's disorder is mild, since stronger disorder is chaotic under repeated impacts
# and amplifies the two solvers' roundings: 9e-10 apart with springs and masses 1 +- 0.5.)
@pytest.mark.parametrize("make", [lambda: cushioned(33, 0.2), lambda: asymmetric(40, 11)],
                         ids=["cushioned", "random"])
def test_default_b_is_the_mirror_image_so_the_collision_is_a_hard_wall(make, tmp_path):
    springs, masses = make()
    a = write_chain(tmp_path / "a.json", springs, masses)
    mirror = write_chain(tmp_path / "mirror.json", springs[::-1], masses[::-1])
    both = json_of("collide", "--chain", a, "--velocity", "0.5", "--other-velocity", "0.5")
    explicit = json_of("collide", "--chain", a, "--other-chain", mirror, "--velocity", "0.5",
                       "--other-velocity", "0.5")
    wall = json_of("hard", "--chain", mirror)
    assert both["other_chain"].startswith("reversed ") and both["other_n"] == both["n"]
    assert both["eta"] == explicit["eta"] and both["collisions"] == explicit["collisions"]
    assert abs(both["eta"] - wall["eta"]) < 2e-11, (both["eta"], wall["eta"])
    assert both["collisions"] == wall["collisions"]
    # Two equal chains were no wall for an asymmetric A (B's first mass is A's first).
    same = json_of("collide", "--chain", a, "--other-chain", a)
    assert abs(same["eta"] - wall["eta"]) > 1e-3


def test_default_b_of_the_cushioned_preset_is_named():
    preset = ["--preset", "cushioned", "--n", "33", "--ratio", "0.2"]
    assert json_of("collide", *preset)["other_chain"] == "reversed " + json_of("hard", *preset)["chain"]


def test_help_says_what_the_default_b_is():
    text = " ".join(run("collide", "--help").stdout.split())
    assert "without --other-preset, -n, -k, -ratio, -seed and -chain, A's mirror image" in text
    assert "equal to A" not in text
