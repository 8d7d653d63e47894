"""Records the golden values of tests/golden/runs.json with a build's CLI.

Usage: /usr/bin/python3 tests/golden/record.py build/restitution > tests/golden/values.json

The values were recorded once, at 44d156f (before the library's layout change), so that the
test `Golden.BitIdenticalToTheRecordedValues` can show that a change of layout moved no bit.
The MD rows were recorded again after MD moved to displacements (8d0ba16; test_golden.py).
Each case is the CLI's arguments; values are stored as hex floats (exact)."""
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main():
    exe = sys.argv[1]
    runs = json.loads((HERE / "runs.json").read_text())
    out = []
    for args in runs:
        r = subprocess.run([exe, *args, "--json"], capture_output=True, text=True, check=True)
        doc = json.loads(r.stdout)
        row = {"args": args}
        for key in ("eta", "inelasticity", "contact_time", "energy_error", "energy_drift"):
            if isinstance(doc.get(key), float):
                row[key] = doc[key].hex()
        for key in ("collisions", "contacts"):
            if isinstance(doc.get(key), int):
                row["collisions"] = doc[key]
        out.append(row)
    sys.stdout.write("[\n" + ",\n".join(json.dumps(row) for row in out) + "\n]\n")


main()
