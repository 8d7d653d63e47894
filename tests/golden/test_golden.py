"""The library's layout change after 44d156f moved no bit: eta, inelasticity, contact time,
energy error and collisions of 1044 runs (homogeneous n = 2..1000, 10^4, 2 10^4; the reference
search; extended precision; cushioned 33 and 333; random chains; soft one-sided and well; MD),
each equal to the value recorded before the move (values.json, hex floats; record.py made it).

One deliberate change since: the five MD rows were recorded again when MD went from positions to
displacements (8d0ba16, src/engine/md_integration.hpp), which moved their eta by 1e-14 .. 3e-10
(the old rounding of x_{i+1} - x_i - a); every other row is the 44d156f value. The hard-wall rows
are the modes engine's: since 494b85e `auto` picks the convolution engine from n = 3000, so
they run with --engine modes (the convolution engine is compared with them in its own tests).

The bits depend on the instruction set the build targets (-march=native: FMA decides the
anchor's phases, the vector width the fast passes' sin/cos); recorded_on.txt names the one of
the recording. On another instruction set the same runs are compared to 1e-11 relative with
equal collisions instead (energy errors, rounding noise, within 1e-13 absolute; the inelasticity
within 1e-11 absolute, eta's digits), random chains from n = 100 on, which are chaotic, only for
their energy error, and the test says so."""
import json
import os
import subprocess
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
ROWS = json.loads((HERE / "values.json").read_text())
RECORDED_ISA = (HERE / "recorded_on.txt").read_text().split("isa:")[1].strip()


def build_isa():
    out = subprocess.run([EXE, "--version"], capture_output=True, text=True, check=True).stdout
    return out.split("isa:")[1].strip().rstrip(")") if "isa:" in out else "unknown"


SAME_ISA = build_isa() == RECORDED_ISA


def observed(args):
    if args[0] == "hard" and "--engine" not in args:
        args = [*args, "--engine", "modes"]
    r = subprocess.run([EXE, *args, "--json"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (args, r.stderr)
    return json.loads(r.stdout)


def chaotic(args):
    """Random chains from n = 100 on: two roundings of one run part ways exponentially (docs/
    accuracy.md, Chaos; the modes engine's double and long double differ there by up to 4e-5)."""
    return "random" in args and int(args[args.index("--n") + 1]) >= 100


@pytest.mark.parametrize("row", ROWS, ids=[" ".join(r["args"]) for r in ROWS])
def test_bit_identical_to_the_recorded_values(row):
    doc = observed(row["args"])
    if not SAME_ISA and chaotic(row["args"]):
        # Another rounding of a chaotic run is another valid run: only what holds for every
        # valid run is checked.
        assert doc["energy_error"] <= 1e-12, doc["energy_error"]
        return
    if "collisions" in row:  # (the well counts none)
        assert doc["collisions"] == row["collisions"], (doc["collisions"], row["collisions"])
    # Keys as recorded -> keys now: the well's contact time was printed as its half period.
    renamed = {"contact_time": "half_period"} if "well" in row["args"] and "soft" in row["args"] else {}
    for key in ("eta", "inelasticity", "contact_time", "energy_error", "energy_drift"):
        if key not in row:
            continue
        want = float.fromhex(row[key])
        got = doc[renamed.get(key, key)]
        if SAME_ISA:
            assert got == want, f"{key}: {got!r} ({got.hex()}) != recorded {want!r} ({row[key]})"
        else:
            # Energy errors are rounding noise (~1e-16 .. 1e-13, often exactly 0 on one ISA):
            # relative to themselves they carry no digits, so they get an absolute floor too.
            # The inelasticity 1 - eta is small: its digits are eta's, so the same absolute 1e-11.
            floor = {"energy_error": 1e-13, "energy_drift": 1e-13, "inelasticity": 1e-11}.get(key, 1e-300)
            assert abs(got - want) <= 1e-11 * abs(want) + floor, (key, got, want)


def test_instruction_set_is_the_recording_one():
    if not SAME_ISA:
        pytest.skip(f"build isa {build_isa()!r}, recorded on {RECORDED_ISA!r}: compared to 1e-11")
