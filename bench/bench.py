#!/usr/bin/env python3
"""Benchmarks for `make bench` (never part of `make test`).

Runs build/restitution as a child process per case and reports, for the homogeneous chain:
wall time (best of --repeat runs, whole process: spectrum + dynamics + start-up), the engine's own
dynamics time, ns per (impact x mode), passes over the modes per impact, and peak resident memory
of the child (getrusage ru_maxrss via os.wait4). Standard library only.
"""
import argparse
import json
import os
import subprocess
import sys
import time


def run_case(exe, args):
    start = time.perf_counter()
    proc = subprocess.Popen([exe, *args, "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    out = proc.stdout.read()
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"bench: {' '.join(args)} failed: {err.decode().strip()}")
    doc = json.loads(out)
    doc["wall_s"] = wall
    doc["peak_mb"] = usage.ru_maxrss / 1024.0  # KiB on Linux
    return doc


def md_versus_modes(exe, sizes):
    """The paper's Sec. II claim: normal modes ~20x faster than Euler-Cromer at dt = 0.001."""
    print()
    print("Euler-Cromer MD (dt = 0.001 sqrt(m/k), the paper's) vs normal modes, same chain, this run;")
    print("compute times as each run reports them (process start-up excluded), best of 3 for NM")
    print(f"{'n':>6} {'EC s':>8} {'NM s':>9} {'EC/NM':>7}  {'eta EC':>15} {'eta NM':>17} "
          f"{'EC error':>9} {'NM error':>9}")
    for n in sizes:
        chain = ["--preset", "homogeneous", "--n", str(n)]
        md = run_case(exe, ["md", *chain, "--integrator", "euler-cromer"])
        nm = min((run_case(exe, ["hard", *chain]) for _ in range(3)),
                 key=lambda d: d["timing"]["dynamics_s"])
        ext = run_case(exe, ["hard", *chain, "--precision", "extended"])
        md_s = md["timing"]["md_s"]
        nm_s = nm["timing"]["spectrum_s"] + nm["timing"]["dynamics_s"]
        print(f"{n:>6} {md_s:>8.3f} {nm_s:>9.5f} {md_s / nm_s:>7.0f}  {md['eta']:>15.12f} "
              f"{nm['eta']:>17.15f} {abs(md['eta'] - nm['eta']):>9.2e} {abs(nm['eta'] - ext['eta']):>9.1e}")
    print("(EC error: |eta_EC - eta_NM|; NM error: |eta_NM - eta with --precision extended|)")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--exe", default="build/restitution")
    parser.add_argument("--sizes", default="1000,10000", help="comma-separated n (homogeneous chain)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per case; the best is reported")
    parser.add_argument("--md-sizes", default="100,1000", help="n for the MD comparison ('' to skip)")
    opts = parser.parse_args()

    print(f"restitution hard, homogeneous chain (k = 1), {os.cpu_count()} CPU(s) visible")
    header = (f"{'n':>8} {'f':>7} {'wall s':>8} {'dynamics s':>10} {'ns/(impact*mode)':>17} "
              f"{'passes/impact':>13} {'peak MB':>8}  eta")
    print(header)
    for n in [int(s) for s in opts.sizes.split(",")]:
        runs = [run_case(opts.exe, ["hard", "--preset", "homogeneous", "--n", str(n)])
                for _ in range(opts.repeat)]
        best = min(runs, key=lambda d: d["wall_s"])
        t = best["timing"]
        print(f"{n:>8} {best['collisions']:>7} {best['wall_s']:>8.3f} {t['dynamics_s']:>10.3f} "
              f"{t['ns_per_impact_mode']:>17.2f} {t['passes_per_impact']:>13.2f} "
              f"{max(d['peak_mb'] for d in runs):>8.1f}  {best['eta']:.15f}")
    if opts.md_sizes:
        md_versus_modes(opts.exe, [int(s) for s in opts.md_sizes.split(",")])


if __name__ == "__main__":
    main()
