#!/usr/bin/python3
"""Peak memory of a large result and of two accesses to its trajectory:
with views the accesses add nothing; with copies each added the array's size.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_views.py [n] [record_dt]
"""
import resource
import sys

import restitution as rs


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


n = int(sys.argv[1]) if len(sys.argv) > 1 else 250
dt = float(sys.argv[2]) if len(sys.argv) > 2 else 0.01
r = rs.hard_wall(rs.homogeneous(n), record=["trajectory"], record_dt=dt)
print(f"trajectory {r.trajectory.shape}, {r.trajectory.nbytes / 1e6:.0f} MB")
print(f"peak after the run: {peak_mb():.0f} MB")
a = r.trajectory
print(f"after one access: {peak_mb():.0f} MB")
b = r.trajectory
print(f"after two accesses: {peak_mb():.0f} MB (same memory: {a.ctypes.data == b.ctypes.data})")
