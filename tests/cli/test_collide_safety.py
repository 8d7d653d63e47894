"""`collide`'s chain B by default: A's mirror image, so that the symmetric collision is the
hard wall of A's contact end for any chain."""
import json
import os
import random
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))

def run(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120)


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
    assert "with no --other-* option, A's mirror image" in text
    assert "equal to A" not in text
