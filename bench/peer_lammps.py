#!/usr/bin/env python3
"""Peer: LAMMPS (`lmp`, Debian package `lammps`) on the same chain, the way its users would do it.

Atoms on the x axis at spacing a = 1, mass 1, harmonic bonds E = K (r - 1)^2 with K = k/2 (so
the spring constant is k), `fix nve` (velocity Verlet) and `fix wall/reflect xlo EDGE` (the hard
wall at x = 0: an atom that crossed it is mirrored back, velocity flipped). Initial state as in
conventions.md, the impact at t = 0 already applied (v_1 = +v, the rest -v). The approach speed
is small (v = 0.01 a sqrt(k/m)) because LAMMPS bonds act on |r| and the strains scale with v;
eta does not depend on v. The run goes to --t-end (give the exact contact time plus a margin),
then eta = (v_cm / v)^2. Prints one JSON line; the time is LAMMPS's own "Loop time".
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile


def write_data(path, n, v):
    with open(path, "w") as f:
        f.write(f"chain of {n}\n\n{n} atoms\n{n - 1} bonds\n1 atom types\n1 bond types\n\n")
        f.write(f"0 {n + 10} xlo xhi\n-5 5 ylo yhi\n-5 5 zlo zhi\n\nMasses\n\n1 1.0\n\nAtoms # bond\n\n")
        for i in range(n):
            f.write(f"{i + 1} 1 1 {float(i)} 0 0\n")
        f.write("\nVelocities\n\n")
        for i in range(n):
            f.write(f"{i + 1} {v if i == 0 else -v} 0 0\n")
        f.write("\nBonds\n\n")
        for i in range(n - 1):
            f.write(f"{i + 1} 1 {i + 1} {i + 2}\n")


def run(n, k, v, t_end, dt, lmp):
    with tempfile.TemporaryDirectory() as tmp:
        write_data(os.path.join(tmp, "chain.data"), n, v)
        steps = int(round(t_end / dt))
        script = f"""units lj
dimension 3
boundary f p p
atom_style bond
atom_modify map array
read_data chain.data
pair_style zero 1.0
pair_coeff * *
bond_style harmonic
bond_coeff 1 {k / 2} 1.0
special_bonds lj 0 1 1
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
comm_modify cutoff 3.0
fix 1 all nve
fix 2 all wall/reflect xlo EDGE
timestep {dt}
thermo {max(1, steps // 10)}
variable vcm equal vcm(all,x)
run {steps}
print "VCM ${{vcm}}"
"""
        with open(os.path.join(tmp, "in.chain"), "w") as f:
            f.write(script)
        proc = subprocess.run([lmp, "-in", "in.chain", "-log", "none", "-nocite"], cwd=tmp,
                              capture_output=True, text=True)
        if proc.returncode != 0:
            sys.exit(f"peer_lammps: lmp failed: {(proc.stdout + proc.stderr)[-2000:]}")
        vcm = float(re.search(r"^VCM (\S+)", proc.stdout, re.M).group(1))
        loop = float(re.search(r"Loop time of (\S+)", proc.stdout).group(1))
        return {"eta": vcm ** 2 / v ** 2, "seconds": loop, "steps": steps}


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--n", type=int, required=True)
    p.add_argument("--k", type=float, default=1.0)
    p.add_argument("--velocity", type=float, default=0.01)
    p.add_argument("--t-end", type=float, required=True, help="in sqrt(m/k) units")
    p.add_argument("--dt", type=float, default=0.001)
    p.add_argument("--lmp", default=shutil.which("lmp"))
    a = p.parse_args()
    if not a.lmp:
        sys.exit("peer_lammps: lmp not found (Debian package lammps)")
    out = run(a.n, a.k, a.velocity, a.t_end, a.dt, a.lmp)
    out["peer"] = "LAMMPS fix nve + wall/reflect"
    print(json.dumps(out))


if __name__ == "__main__":
    main()
