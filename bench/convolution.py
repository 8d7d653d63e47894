#!/usr/bin/env python3
"""The convolution engine's benchmarks (make bench / make bench-large; never part of make test).

  accuracy   eta and collisions of --engine convolution against --engine modes (and, where it
             runs in reasonable time, the modes engine in long double, which tells a well-
             conditioned chain from a chaotic one): homogeneous, cushioned, random chains
  timing     both engines' dynamics time on homogeneous chains, idle and beside two busy loops;
             the crossover n (first size where convolution is faster, log-interpolated) and the
             fitted exponent of time against n
  asymptote  A(n) = (1 - eta) n^(2/3) on log-spaced n (homogeneous, convolution engine), merged
             into docs/data/eq16_asymptote.json (which `reproduce` reads for its eq16_asymptote
             row and figure); sizes already in the file are kept unless --rerun. --dense C adds
             20 sizes evenly spread over C (1 +- 5%), which `reproduce` averages into one point
             (A(n) oscillates with n); --extra N,N,.. adds sizes of its own

Each run is build/restitution as a child process with --json; every figure printed is measured
by this script. Usage: bench/convolution.py --exe build/restitution [accuracy] [timing]
[asymptote --max-n N [--rerun] [--add RUN.json] [--dense C] [--extra N,N]]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STORE = ROOT / "docs" / "data" / "eq16_asymptote.json"


def run(exe, args, timeout=None):
    r = subprocess.run([exe, "hard", *args, "--json"], capture_output=True, text=True, timeout=timeout)
    if r.returncode not in (0, 3):
        sys.exit(f"convolution bench: {' '.join(args)} failed: {r.stderr.strip()}")
    return json.loads(r.stdout)


def accuracy(exe):
    cases = [["--n", str(n)] for n in (2, 3, 10, 100, 1000, 10000, 100000)]
    cases += [["--preset", "cushioned", "--n", str(n), "--ratio", str(r)]
              for n, r in ((101, 0.5), (151, 0.2), (301, 0.3), (1001, 0.5), (3001, 0.3), (10001, 0.5))]
    cases += [["--preset", "random", "--n", str(n), "--seed", str(s)] + extra
              for n, s, extra in ((120, 2, ["--spread", "0.4", "--mass-spread", "0.2"]), (300, 1, []),
                                  (1000, 1, ["--spread", "0.05"]), (3000, 2, ["--spread", "0.05"]),
                                  (10000, 3, ["--spread", "0.05"]), (1000, 3, []))]
    print("| chain | f modes | f conv | eta modes | eta conv - modes | modes double - long double | energy error (conv) |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for args in cases:
        m = run(exe, [*args, "--engine", "modes"])
        c = run(exe, [*args, "--engine", "convolution"])
        n = int(args[args.index("--n") + 1])
        ext = run(exe, [*args, "--engine", "modes", "--precision", "extended"]) if n <= 3001 else None
        cond = f"{ext['eta'] - m['eta']:.1e}" if ext else "(not run)"
        print(f"| {m['chain']} | {m['collisions']} | {c['collisions']} | {m['eta']:.15f} | "
              f"{c['eta'] - m['eta']:.1e} | {cond} | {c['energy_error']:.1e} |", flush=True)
        rows.append({"chain": m["chain"], "modes": m["eta"], "convolution": c["eta"],
                     "extended": ext["eta"] if ext else None})
    return rows


def busy_loops(count):
    return [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(count)]


def timing(exe, sizes, modes_max, load):
    procs = busy_loops(2) if load else []
    try:
        table = []
        for n in sizes:
            c = run(exe, ["--n", str(n), "--engine", "convolution"])
            m = run(exe, ["--n", str(n), "--engine", "modes"]) if n <= modes_max else None
            table.append((n, c["timing"]["dynamics_s"], m["timing"]["dynamics_s"] if m else None,
                          c["peak_memory_mb"]))
            print(f"| {n} | {table[-1][1]:.3f} | {table[-1][2] if m else float('nan'):.3f} | "
                  f"{c['peak_memory_mb']:.0f} |{' (2 busy loops)' if load else ''}", flush=True)
    finally:
        for p in procs:
            p.kill()
    # The crossover: the first size where convolution is faster, between it and the one before.
    cross = None
    for (n0, c0, m0, _), (n1, c1, m1, _) in zip(table, table[1:]):
        if m0 and m1 and c0 >= m0 and c1 < m1:
            d0, d1 = math.log(c0 / m0), math.log(c1 / m1)
            cross = math.exp(math.log(n0) + (math.log(n1) - math.log(n0)) * d0 / (d0 - d1))
    big = [(n, c) for n, c, _, _ in table if n >= 10000]
    if len(big) >= 2:
        xs = [math.log(n) for n, _ in big]
        ys = [math.log(c) for _, c in big]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
        print(f"time ~ n^{slope:.3f} (convolution, n >= 10^4)")
    print(f"crossover: n ~ {cross:.0f}" if cross else "crossover: not within the sizes")
    return cross


def point(d):
    n = d["n"]
    return {"n": n, "eta": d["eta"], "inelasticity": d["inelasticity"],
            "A": d["inelasticity"] * n ** (2 / 3), "collisions": d["collisions"],
            "energy_error": d["energy_error"], "stop_reason": d["stop_reason"],
            "engine": d["engine"], "dynamics_s": d["timing"]["dynamics_s"],
            "peak_memory_mb": d["peak_memory_mb"], "version": d["version"],
            "git_hash": d.get("provenance", {}).get("git_hash", ""),
            "isa": d.get("provenance", {}).get("isa", "")}


def save(store, have):
    store["points"] = [have[k] for k in sorted(have)]
    store["command"] = ("bench/convolution.py --exe build/restitution asymptote --max-n N "
                        "[--dense C] [--extra N,N] "
                        "[--add RUN.json: a run made by hand, e.g. n = 10^8 with --checkpoint]")
    STORE.write_text(json.dumps(store, indent=1) + "\n")


def dense_sizes(center):
    """20 sizes evenly spread over center (1 +- 5%), the window `reproduce` averages."""
    return [int(round(center * (0.95 + 0.1 * i / 19))) for i in range(20)]


def asymptote(exe, max_n, rerun, add, extra=()):
    store = json.loads(STORE.read_text()) if STORE.exists() else {"points": []}
    have = {p["n"]: p for p in store["points"]}
    for path in add:  # runs made outside this script (hours long, checkpointed): their JSON
        d = json.loads(Path(path).read_text())
        if d.get("engine") != "convolution" or d.get("stop_reason") != "receded":
            sys.exit(f"convolution bench: {path} is not a finished convolution run")
        have[d["n"]] = point(d)
        print(f"n = {d['n']}: A = {have[d['n']]['A']:.6f} (from {path})")
        save(store, have)
    sizes = sorted({int(round(10 ** (3 + k / 4))) for k in range(0, 21) if 10 ** (3 + k / 4) <= max_n}
                   | set(extra))
    for n in sizes:
        if n in have and not rerun:
            continue
        started = time.time()
        have[n] = point(run(exe, ["--n", str(n), "--engine", "convolution"]))
        print(f"n = {n}: A = {have[n]['A']:.6f} ({time.time() - started:.1f} s)", flush=True)
        save(store, have)
    for p in store["points"]:
        print(f"| {p['n']} | {p['A']:.6f} | {p['collisions']} | {p['dynamics_s']:.1f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", default=str(ROOT / "build" / "restitution"))
    ap.add_argument("parts", nargs="*", default=["accuracy", "timing"])
    ap.add_argument("--max-n", type=int, default=100000)
    ap.add_argument("--sizes", default="1000,2000,3000,5000,10000,30000,100000")
    ap.add_argument("--modes-max", type=int, default=100000)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--add", action="append", default=[], help="a finished run's --json output")
    ap.add_argument("--dense", action="append", type=float, default=[],
                    help="a centre C: 20 sizes over C (1 +- 5%%)")
    ap.add_argument("--extra", default="", help="more sizes, comma-separated")
    a = ap.parse_args()
    if "accuracy" in a.parts:
        accuracy(a.exe)
    if "timing" in a.parts:
        sizes = [int(s) for s in a.sizes.split(",")]
        print("| n | convolution (s) | modes (s) | convolution peak MB |\n|---|---|---|---|")
        timing(a.exe, sizes, a.modes_max, load=False)
        timing(a.exe, [s for s in sizes if s >= 10000], a.modes_max, load=True)
    if "asymptote" in a.parts:
        extra = [int(float(x)) for x in a.extra.split(",") if x]
        for c in a.dense:
            extra += dense_sizes(c)
        asymptote(a.exe, a.max_n, a.rerun, a.add, extra)


if __name__ == "__main__":
    main()
