#!/usr/bin/env python3
"""Peer: scipy's solve_ivp on the same chain, the way a physicist would write it.

DOP853, rtol = 1e-10, a terminal event at x_1 = 0 (direction -1), flip v_1 and restart; the
first impact is at t = 0. Homogeneous chain, m = a = 1, spring k, approach speed v (eta does
not depend on v). The end is not detected from the state: the run goes to --t-end (give the
exact contact time plus a margin), which favours the peer. Prints one JSON line.
"""
import argparse
import json
import time

import numpy as np
from scipy.integrate import solve_ivp


def run(n, k, v, t_end, rtol, atol):
    def rhs(_t, s):
        x, u = s[:n], s[n:]
        f = k * np.diff(x)  # tensions of the springs (x are displacements from rest)
        a = np.zeros(n)
        a[:-1] += f
        a[1:] -= f
        return np.concatenate((u, a))

    def wall(_t, s):
        return s[0]

    wall.terminal = True
    wall.direction = -1

    state = np.concatenate((np.zeros(n), -v * np.ones(n)))
    state[n] = v  # the impact at t = 0
    t, impacts, steps = 0.0, 1, 0
    while t < t_end:
        sol = solve_ivp(rhs, (t, t_end), state, method="DOP853", rtol=rtol, atol=atol, events=wall)
        steps += sol.t.size
        if sol.status == 1 and sol.t_events[0].size:
            t = float(sol.t_events[0][0])
            state = sol.y_events[0][0].copy()
            state[0] = 0.0
            state[n] = -state[n]
            impacts += 1
        else:
            state = sol.y[:, -1]
            break
    cm_velocity = float(np.mean(state[n:]))
    return {"eta": cm_velocity ** 2 / v ** 2, "collisions": impacts, "steps": steps}


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--n", type=int, required=True)
    p.add_argument("--k", type=float, default=1.0)
    p.add_argument("--velocity", type=float, default=1.0)
    p.add_argument("--t-end", type=float, required=True)
    p.add_argument("--rtol", type=float, default=1e-10)
    p.add_argument("--atol", type=float, default=1e-12)
    a = p.parse_args()
    start = time.perf_counter()
    out = run(a.n, a.k, a.velocity, a.t_end, a.rtol, a.atol)
    out["seconds"] = time.perf_counter() - start
    out["peer"] = "scipy solve_ivp DOP853"
    print(json.dumps(out))


if __name__ == "__main__":
    main()
