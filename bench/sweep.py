#!/usr/bin/python3
"""The sweep's throughput and per-point overhead: 10^4 points of n = 20 (random
chains, one per seed) with --workers 1 and 2 and under `mpirun -np 2`, idle and beside two busy
loops; the overhead is the wall time per point per worker less the solver's own time for it
(spectrum + dynamics, from the store's timing column). For scale: the same points as a shell
loop of `restitution hard ... --json`, one process each (on a sample).

Usage: bench/sweep.py [--exe build/restitution] [--points 10000] [--n 20] [--no-busy]
"""
import argparse
import json
import os
import shutil
import sqlite3
import subprocess
import tempfile
import time
from pathlib import Path

parser = argparse.ArgumentParser()
parser.add_argument("--exe", default="build/restitution")
parser.add_argument("--points", type=int, default=10000)
parser.add_argument("--n", type=int, default=20)
parser.add_argument("--no-busy", action="store_true")
args = parser.parse_args()
exe = str(Path(args.exe).resolve())
work = Path(tempfile.mkdtemp())
spec = work / "spec.toml"
spec.write_text(f'solver = "hard"\n[options]\npreset = "random"\nn = {args.n}\n'
                f'seed = "1:{args.points}"\n')
mpi_env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def own_seconds(store):
    with sqlite3.connect(store) as db:
        t = [json.loads(x) for (x,) in db.execute("SELECT timing FROM results")]
    return sum(x["spectrum_s"] + x["dynamics_s"] for x in t) / len(t)


def modes(title):
    print(title)
    for label, cmd, workers, env in (
            ("--workers 1", [exe], 1, None),
            ("--workers 2", [exe], 2, None),
            ("mpirun -np 2", ["mpirun", "--oversubscribe", "-np", "2", exe], 2, mpi_env)):
        if label.startswith("mpirun") and shutil.which("mpirun") is None:
            print("  (mpirun not installed)")
            continue
        full = list(cmd)
        extra = ["--workers", label.split()[-1]] if label.startswith("--workers") else []
        store = work / f"{len(list(work.iterdir()))}.sqlite"
        start = time.perf_counter()
        subprocess.run([*full, "sweep", str(spec), "--store", str(store), *extra], check=True,
                       capture_output=True, env=env)
        wall = time.perf_counter() - start
        own = own_seconds(store)
        overhead = wall * workers / args.points - own
        print(f"  {label:<13} {args.points / wall:7.0f} points/s  wall {wall:6.2f} s  solver "
              f"{own * 1e3:.3f} ms/point  overhead {overhead * 1e3:.3f} ms/point per worker")


def shell_loop(sample=200):
    start = time.perf_counter()
    for seed in range(1, sample + 1):
        subprocess.run([exe, "hard", "--preset", "random", "--n", str(args.n), "--seed",
                        str(seed), "--json"], check=True, capture_output=True)
    per = (time.perf_counter() - start) / sample
    print(f"  shell loop    {1 / per:7.0f} points/s  ({per * 1e3:.2f} ms/point: one process "
          f"each, {sample} points)")


try:
    print(f"sweep: {args.points} points of n = {args.n} (random chains), {os.cpu_count()} cores")
    modes("idle:")
    shell_loop()
    if not args.no_busy:
        loops = [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(2)]
        try:
            modes("beside two busy loops:")
            shell_loop()
        finally:
            for p in loops:
                p.kill()
finally:
    shutil.rmtree(work)
