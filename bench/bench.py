#!/usr/bin/env python3
"""Benchmarks for `make bench` (never part of `make test`).

Runs build/restitution as a child process per case and reports, for the homogeneous chain:
wall time (best of --repeat runs, whole process: spectrum + dynamics + start-up), the engine's own
dynamics time, ns per (impact x mode), passes over the modes per impact, and peak resident memory
of the child (its own VmHWM, reported in its JSON); then the peers (bench/peer_scipy.py,
bench/peer_lammps.py, our own Euler-Cromer) on the same chain, against both a fresh CLI process's
eta and the per-eta time of 20 in one process (build/python's module), and the general spectrum solver
against the closed form. Run with Debian's /usr/bin/python3 (the scipy peer needs numpy, scipy).
"""
import argparse
import json
import os
import shutil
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
    # The child's own high-water mark (VmHWM, in its JSON): wait4's ru_maxrss also counts this
    # Python process's pages inherited up to exec (12-35 MB here), not the child's use.
    doc["peak_mb"] = doc.get("peak_memory_mb", usage.ru_maxrss / 1024.0)
    return doc


def ratio(a, b):
    return a / b if b > 0 else float("inf")


def scaling(exe, sizes, repeat):
    print(f"restitution hard, homogeneous chain (k = 1), {os.cpu_count()} CPU(s) visible")
    print("ns per (impact x mode) per core = dynamics time x threads used / (impacts x n); the passes")
    print("run on all cores from 48 blocks of 256 modes (12288) on")
    print(f"{'n':>8} {'impacts':>7} {'wall s':>8} {'dynamics s':>10} {'ns/(imp*mode*core)':>18} "
          f"{'passes/impact':>13} {'peak MB':>8}  eta")
    for n in sizes:
        runs = [run_case(exe, ["hard", "--preset", "homogeneous", "--n", str(n)])
                for _ in range(repeat if n <= 100000 else 1)]
        best = min(runs, key=lambda d: d["wall_s"])
        t = best["timing"]
        print(f"{n:>8} {best['collisions']:>7} {best['wall_s']:>8.3f} {t['dynamics_s']:>10.3f} "
              f"{t['ns_per_impact_mode'] * best['threads_used']:>18.2f} {t['passes_per_impact']:>13.2f} "
              f"{max(d['peak_mb'] for d in runs):>8.1f}  {best['eta']:.15f}", flush=True)


def threads_identical(exe, n):
    chain = ["hard", "--preset", "homogeneous", "--n", str(n)]
    one = run_case(exe, ["--threads", "1", *chain])
    two = run_case(exe, ["--threads", "2", *chain])
    same = one["eta"] == two["eta"] and one["collisions"] == two["collisions"]
    print(f"\nthreads: n = {n}, eta with 1 thread {one['eta']!r}, with 2 {two['eta']!r}: "
          f"{'bit-identical' if same else 'DIFFERENT'}; dynamics {one['timing']['dynamics_s']:.3f} s "
          f"vs {two['timing']['dynamics_s']:.3f} s")


def warm_etas(exe, n, count=20):
    """Per-eta time in one process (a sweep, a notebook): `count` etas of the same chain through
    the Python module built beside the CLI, spectrum included, best and median. The CLI row is a
    fresh process's first eta, which on this VM also pays ~1 ms of first touches (page faults
    cost ~10 us each here, code included)."""
    module_dir = os.path.join(os.path.dirname(os.path.abspath(exe)), "python")
    if module_dir not in sys.path:
        sys.path.insert(0, module_dir)
    try:
        import restitution as rs
    except ImportError as e:
        return None, str(e)
    chain = rs.homogeneous(n)
    times, eta = [], None
    for _ in range(count):
        start = time.perf_counter()
        eta = rs.hard_wall(chain).eta
        times.append(time.perf_counter() - start)
    times.sort()
    return (times[0], times[len(times) // 2], eta), None


def peer(script, args):
    out = subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
    if out.returncode != 0:
        return None, out.stderr.strip().splitlines()[-1] if out.stderr.strip() else "failed"
    return json.loads(out.stdout), None


def peers(exe, n, lammps_n):
    """Normal modes against the peers a physicist would otherwise use, same chain, this run."""
    here = os.path.dirname(os.path.abspath(__file__))
    print(f"\nPeers, homogeneous chain n = {n}: compute time as each reports it (start-up "
          "excluded); eta error against the long-double reference (--precision extended)")
    chain = ["--preset", "homogeneous", "--n", str(n)]
    ext = run_case(exe, ["hard", *chain, "--precision", "extended"])
    truth = ext["eta"]
    rows = []
    for threads in ("1", str(os.cpu_count() or 1)):
        nm = min((run_case(exe, ["--threads", threads, "hard", *chain]) for _ in range(7)),
                 key=lambda d: d["timing"]["dynamics_s"])
        rows.append((f"normal modes, {threads} thread(s)",
                     nm["timing"]["spectrum_s"] + nm["timing"]["dynamics_s"], nm["eta"]))
    nm_s = rows[0][1]
    warm, why = warm_etas(exe, n)
    if warm:
        rows.append(("normal modes, warm (best of 20)", warm[0], warm[2]))
        rows.append(("normal modes, warm (median of 20)", warm[1], warm[2]))
    else:
        print(f"  (warm normal-mode timing skipped: {why})")
    ec = run_case(exe, ["--threads", "1", "md", *chain, "--integrator", "euler-cromer"])
    rows.append(("Euler-Cromer dt = 0.001 (ours)", ec["timing"]["md_s"], ec["eta"]))
    t_end = f"{ext['contact_time'] + 10:.6f}"
    sp, why = peer(os.path.join(here, "peer_scipy.py"), ["--n", str(n), "--t-end", t_end])
    if sp:
        rows.append(("scipy solve_ivp DOP853 rtol 1e-10", sp["seconds"], sp["eta"]))
    else:
        print(f"  (scipy peer skipped: {why})")
    print(f"  {'method':<36} {'seconds':>10} {'x normal modes':>15} {'x warm':>7} {'eta':>19} "
          f"{'eta error':>10}")
    for name, sec, eta in rows:
        warm_ratio = f"{ratio(sec, warm[0]):>7.0f}" if warm else f"{'':>7}"
        print(f"  {name:<36} {sec:>10.4f} {ratio(sec, nm_s):>15.0f} {warm_ratio} {eta:>19.15f} "
              f"{abs(eta - truth):>10.1e}")
    print("  (x normal modes: against the single-thread CLI run, a fresh process's first eta; "
          "x warm: against the best warm eta; targets >= 300 for Euler-Cromer, >= 1000 for scipy)")

    if not shutil.which("lmp"):
        print("\n(LAMMPS peer skipped: no `lmp` on PATH; Debian package lammps)")
        return
    chain = ["--preset", "homogeneous", "--n", str(lammps_n)]
    ext = run_case(exe, ["hard", *chain, "--precision", "extended"])
    nm = min((run_case(exe, ["--threads", "1", "hard", *chain]) for _ in range(7)),
             key=lambda d: d["timing"]["dynamics_s"])
    ec = run_case(exe, ["--threads", "1", "md", *chain, "--integrator", "euler-cromer"])
    vv = run_case(exe, ["--threads", "1", "md", *chain, "--integrator", "velocity-verlet"])
    lm, why = peer(os.path.join(here, "peer_lammps.py"),
                   ["--n", str(lammps_n), "--t-end", f"{ext['contact_time'] + 10:.6f}"])
    print(f"\nLAMMPS (fix nve + wall/reflect, dt = 0.001, v_c = 0.01), n = {lammps_n}:")
    nm_s = nm["timing"]["spectrum_s"] + nm["timing"]["dynamics_s"]
    rows = [("normal modes, 1 thread", nm_s, nm["eta"]),
            ("Euler-Cromer dt = 0.001 (ours)", ec["timing"]["md_s"], ec["eta"]),
            ("velocity Verlet dt = 0.001 (ours)", vv["timing"]["md_s"], vv["eta"])]
    if lm:
        rows.append(("LAMMPS 1 process", lm["seconds"], lm["eta"]))
    else:
        print(f"  (LAMMPS run failed: {why})")
    for name, sec, eta in rows:
        print(f"  {name:<36} {sec:>10.4f} {ratio(sec, nm_s):>15.0f} {eta:>19.15f} "
              f"{abs(eta - ext['eta']):>10.1e}")


def spectrum_errors(doc, closed):
    dw = max(abs(a - b) / b for a, b in zip(doc["omega"][1:], closed["omega"][1:]))
    dg = [abs(a - b) / abs(b) for a, b in zip(doc["g"], closed["g"])]
    half = len(dg) // 2
    return dw, max(dg[:half]), max(dg[half:])


def general_spectrum(exe, n, lapack_n):
    """The general solvers on the homogeneous chain against its closed form."""
    print(f"\ngeneral spectrum solvers on the homogeneous chain against the closed form "
          f"(targets at n = 10^5: 60 s, omega 1e-12, g 1e-10)")
    print(f"{'solver':>8} {'n':>7} {'s':>8} {'peak MB':>8} {'omega err':>10} {'g err low':>10} "
          f"{'g err high':>10} {'long-dbl g':>10} {'twisted g':>9}")
    cases = [("general", n)] + ([("general", lapack_n), ("lapack", lapack_n)] if lapack_n else [])
    for solver, size in cases:
        closed = run_case(exe, ["spectrum", "--n", str(size), "--solver", "closed-form", "--json"])
        doc = run_case(exe, ["spectrum", "--n", str(size), "--solver", solver, "--json"])
        dw, dg_low, dg_high = spectrum_errors(doc, closed)
        print(f"{solver:>8} {size:>7} {doc['timing']['spectrum_s']:>8.2f} {doc['peak_mb']:>8.1f} "
              f"{dw:>10.1e} {dg_low:>10.1e} {dg_high:>10.1e} {doc.get('long_double_weights', 0):>10} "
              f"{doc.get('twisted_weights', 0):>9}")
    # Chains without a closed form: most of their modes are localised (or evanescent at particle
    # 1), and their tiny g_j come from the twisted factorisation; LAPACK beside for the time.
    print(f"\nchains without a closed form, n = {lapack_n}: general against lapack")
    print(f"{'chain':>52} {'general s':>9} {'lapack s':>9} {'omega diff':>10} {'g diff':>9} "
          f"{'twisted g':>9}")
    for preset in (["--preset", "random", "--seed", "1", "--spread", "0.3", "--mass-spread", "0.3"],
                   ["--preset", "cushioned", "--ratio", "0.05"]):
        if not lapack_n:
            break
        a = run_case(exe, ["spectrum", *preset, "--n", str(lapack_n), "--solver", "general", "--json"])
        b = run_case(exe, ["spectrum", *preset, "--n", str(lapack_n), "--solver", "lapack", "--json"])
        dw = max(abs(x - y) / y for x, y in zip(a["omega"][1:], b["omega"][1:]))
        dg = max((abs(x - y) / y for x, y in zip(a["g"], b["g"]) if y > 1e-8), default=0.0)
        print(f"{a['chain']:>52} {a['timing']['spectrum_s']:>9.2f} {b['timing']['spectrum_s']:>9.2f} "
              f"{dw:>10.1e} {dg:>9.1e} {a['twisted_weights']:>9}")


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


def busy_loops(count):
    """Other processes holding cores: `count` shell busy loops (stopped by the caller)."""
    return [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(count)]


def under_load(exe, sizes, loops_list, repeat):
    """Threads that never hurt: the default thread count (adaptive) against one thread, with other
    processes busy; whole-process wall time, the two configurations alternated, best of `repeat`."""
    print("\nthreads under load: default (adaptive) against --threads 1, n homogeneous, "
          f"{os.cpu_count()} CPU(s); busy loops beside (target: default / one <= 1.1)")
    print(f"{'n':>8} {'busy loops':>10} {'default s':>10} {'one thread s':>12} {'ratio':>6} "
          f"{'threads used':>12}")
    for loops in loops_list:
        for n in sizes:
            busy = busy_loops(loops)
            try:
                time.sleep(0.5)
                default, one = [], []
                for _ in range(repeat):
                    default.append(run_case(exe, ["hard", "--n", str(n)]))
                    one.append(run_case(exe, ["hard", "--n", str(n), "--threads", "1"]))
            finally:
                for p in busy:
                    p.kill()
                    p.wait()
            d = min(x["wall_s"] for x in default)
            o = min(x["wall_s"] for x in one)
            assert len({x["eta"] for x in default + one}) == 1, "eta depends on the threads"
            print(f"{n:>8} {loops:>10} {d:>10.2f} {o:>12.2f} {d / o:>6.2f} "
                  f"{max(x['threads_used'] for x in default):>12}", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--exe", default="build/restitution")
    parser.add_argument("--sizes", default="1000,10000,100000",
                        help="comma-separated n (homogeneous chain)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per case; the best is reported")
    parser.add_argument("--peers-n", type=int, default=1000, help="n for the peer comparison (0: skip)")
    parser.add_argument("--lammps-n", type=int, default=100, help="n for the LAMMPS comparison")
    parser.add_argument("--spectrum-n", type=int, default=100000,
                        help="n for the general spectrum solver check (0: skip)")
    parser.add_argument("--lapack-n", type=int, default=10000,
                        help="n for the two general solvers side by side (0: skip)")
    parser.add_argument("--md-sizes", default="100,1000",
                        help="n for the paper's MD comparison ('' to skip)")
    parser.add_argument("--load-sizes", default="30000,100000",
                        help="n for the threads-under-load rows ('' to skip)")
    parser.add_argument("--load-loops", default="0,1,2",
                        help="busy loops beside the runs under load")
    opts = parser.parse_args()

    scaling(opts.exe, [int(s) for s in opts.sizes.split(",") if s], opts.repeat)
    threads_identical(opts.exe, 20000)  # above the threshold where passes fork (12288 modes)
    if opts.peers_n:
        peers(opts.exe, opts.peers_n, opts.lammps_n)
    if opts.spectrum_n:
        general_spectrum(opts.exe, opts.spectrum_n, opts.lapack_n)
    if opts.md_sizes:
        md_versus_modes(opts.exe, [int(s) for s in opts.md_sizes.split(",")])
    if opts.load_sizes:
        under_load(opts.exe, [int(s) for s in opts.load_sizes.split(",")],
                   [int(s) for s in opts.load_loops.split(",")], 1)


if __name__ == "__main__":
    main()
