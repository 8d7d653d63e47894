#!/usr/bin/python3
"""The CSV writer's speed: a large trajectory record written by `hard --record
trajectory`, its bytes per second of writing (run time minus the dynamics the JSON reports).

Usage: bench/csv_writer.py [--exe build/restitution] [--n 250] [--record-dt 0.01]
"""
import argparse
import json
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

parser = argparse.ArgumentParser()
parser.add_argument("--exe", default="build/restitution")
parser.add_argument("--n", type=int, default=250)
parser.add_argument("--record-dt", type=float, default=0.01)
args = parser.parse_args()
out = Path(tempfile.mkdtemp()) / "run"
try:
    start = time.perf_counter()
    r = subprocess.run([args.exe, "hard", "--n", str(args.n), "--record", "trajectory",
                        "--record-dt", str(args.record_dt), "--out", str(out), "--json"],
                       capture_output=True, text=True, check=True)
    total = time.perf_counter() - start
    doc = json.loads(r.stdout)
    size = (out / "trajectory.csv").stat().st_size
    writing = total - doc["timing"]["dynamics_s"] - doc["timing"]["spectrum_s"]
    numbers = sum(line.count(",") + 1 for line in open(out / "trajectory.csv")
                  if not line.startswith("#")) - (args.n + 1)
    print(f"CSV writer: {size / 1e6:.0f} MB, {numbers:.3g} numbers in {writing:.2f} s: "
          f"{size / writing / 1e6:.0f} MB/s, {writing / numbers * 1e9:.0f} ns per number "
          f"(run {total:.2f} s, dynamics {doc['timing']['dynamics_s']:.2f} s)")
finally:
    shutil.rmtree(out.parent)
