#!/usr/bin/python3
"""The histogram of eta over a sweep's store (README: the disorder ensemble), with the
summary's mean, standard error and 5/50/95 % quantiles in the title.

Usage: PYTHONPATH=build/python examples/sweeps/histogram.py STORE OUT.png [--key eta]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import restitution as rs  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("store")
parser.add_argument("out")
parser.add_argument("--key", default="eta")
args = parser.parse_args()
store = rs.Store(args.store)
values = store.to_numpy([args.key])[args.key]
s = store.summary([], key=args.key)[0]
fig, ax = plt.subplots(figsize=(6, 3.6))
ax.hist(values, bins=40, color="#4a7fb5", edgecolor="white")
for q, style in (("q05", ":"), ("q50", "--"), ("q95", ":")):
    ax.axvline(s[q], color="k", linestyle=style, linewidth=1)
ax.set_xlabel(args.key)
ax.set_ylabel("chains")
ax.set_title(f"{s['count']} chains: mean {s['mean']:.5f} ± {s['sem']:.5f} (s.e.), "
             f"std {s['std']:.4f}\n5/50/95 %: {s['q05']:.4f} / {s['q50']:.4f} / {s['q95']:.4f}",
             fontsize=9)
fig.tight_layout()
fig.savefig(args.out, dpi=150)
print(f"{args.out}: {s['count']} values, mean {s['mean']:.6f}, std {s['std']:.6f}")
