#!/usr/bin/env python3
"""Eq. 16's assumptions against the measured impact sequence (README: "Eq. 16's limit").

For each n, records the impacts (convolution engine), then sums every mode directly,
E_j = (g_j^2 / 2) |sum_p 2 v_p exp(i omega_j t_p)|^2 (m = k = v_c = 1), for: the measured
sequence; Eq. 14's plateau (kappa, lambda, f as measured); the first impact at the plateau's speed;
the end phase (second-half impacts off kappa by > 0.1 %) replaced by the plateau continued to the
same contact time. Prints A = (lost energy / E_0) n^(2/3) for each. O(n f): n <= 3 10^4.
Usage: bench/eq16_parts.py --exe build/restitution [--sizes 10000,30000]
"""
import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np
def L(p):
    rows=[l for l in open(p) if not l.startswith('#')][1:]
    return np.array([[float(x) for x in r.split(',')[:4]] for r in rows])
ap = argparse.ArgumentParser()
ap.add_argument("--exe", default="build/restitution")
ap.add_argument("--sizes", default="10000")
args = ap.parse_args()
for n in [int(x) for x in args.sizes.split(",")]:
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.exe, "hard", "--n", str(n), "--engine", "convolution", "--record",
                        "impacts", "--out", tmp, "--force"], check=True, capture_output=True)
        a = L(str(Path(tmp) / "impacts.csv"))
    t=a[:,1]; v=a[:,3]
    q=np.arange(1, n)
    w=2*np.sin(np.pi*q/(2*n)); g2=(2/n)*np.cos(np.pi*q/(2*n))**2
    def lost(tt, vv):
        # E_j = (g_j^2 / 2) |sum_p 2 v_p e^{i w_j t_p}|^2 (m = 1), lost energy / E0 (E0 = n/2)
        E=np.zeros(len(q))
        for s in range(0, len(q), 200):
            ph=np.exp(1j*np.outer(w[s:s+200], tt))
            E[s:s+200]=0.5*g2[s:s+200]*np.abs(ph@(2*vv))**2
        return E.sum()/(n/2)
    f=len(t); kappa=np.median(v); lam=np.median(np.diff(t))
    A=lambda x: x*n**(2/3)
    actual=lost(t,v)
    ideal=lost(np.arange(f)*lam, np.full(f,kappa))
    # the measured sequence with its first impact's speed set to the plateau's (kappa, not v_c)
    v1=v.copy(); v1[0]=kappa
    first=lost(t,v1)
    # the plateau's impacts where |v - kappa| < 1e-3 kappa, the rest (start and end phase) as measured
    dev=np.abs(v-kappa)>1e-3*kappa
    k_end=f-np.argmax(~dev[::-1]) if dev[-1] else f
    tail=int(np.sum(dev[f//2:]))
    head=int(np.sum(dev[:f//2]))
    # the measured sequence with the end phase (deviating impacts in the second half) replaced by
    # the plateau continued to the same contact time
    last_plateau=f//2+np.where(~dev[f//2:])[0].max()
    tt=t[:last_plateau+1]; vv=v[:last_plateau+1]
    extra=int(round((t[-1]-tt[-1])/lam))
    tt=np.concatenate([tt, tt[-1]+lam*np.arange(1,extra+1)]); vv=np.concatenate([vv, np.full(extra,kappa)])
    plateau_end=lost(tt,vv)
    print(json.dumps({"n":n,"f":f,"kappa":kappa,"lambda":lam,"A_actual_lowmodes":A(actual),"A_eq14_plateau":A(ideal),
        "A_first_impact_at_kappa":A(first),"A_end_phase_replaced_by_plateau":A(plateau_end),
        "deviating_impacts_first_half":head,"deviating_impacts_second_half":tail}))
