#!/usr/bin/python3
"""Draw the figures beyond the paper (conventions.md, "Beyond the paper").

Usage:
  plot_beyond.py velocity-scan CSV OUTSTEM CHAIN BOND INTEGRATOR   eta(v) of `md --velocity-scan`
  plot_beyond.py histogram CSV OUTSTEM CHAIN T                   eta of thermal draws
  plot_beyond.py page DIR                                 the figures of `restitution beyond`

Each figure is written as OUTSTEM.png (300 dpi), .svg and .pdf in the style of plot_figures.py.
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from plot_figures import STYLE, save_figure  # noqa: E402,F401  (importing STYLE applies it)

plt.rcParams.update(STYLE)


def save(fig, stem):
    fig.tight_layout()
    for ext in ("png", "svg", "pdf"):
        save_figure(fig, f"{stem}.{ext}")
    plt.close(fig)


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    return {h: [r[i] for r in body] for i, h in enumerate(head)}


def velocity_scan(csv_path, stem, chain, bond, integrator):
    d = read_csv(csv_path)
    v = np.array(d["velocity[a/t0]"], float)
    eta = np.array(d["eta"], float)
    final = np.array([s in ("receded", "quiet") for s in d["stop_reason"]])
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.semilogx(v[final], eta[final], "o-", label=f"{bond} bonds (MD, {integrator})")
    if (~final).any():
        ax.semilogx(v[~final], eta[~final], "x", color="C3", label="not final")
    ax.set_xlabel(r"approach speed $v_c$ ($a/t_0$)")
    ax.set_ylabel(r"$\eta$")
    ax.set_title(f"Coefficient of restitution against speed\n{chain}, {bond} bonds")
    ax.legend()
    save(fig, stem)


def histogram(csv_path, stem, chain, temperature):
    d = read_csv(csv_path)
    eta = np.array(d["eta"], float)
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.hist(eta, bins=max(10, min(60, len(eta) // 20)), color="C0")
    ax.axvline(1.0, color="C3", ls=":", label=r"$\eta = 1$")
    ax.set_xlabel(r"$\eta$")
    ax.set_ylabel("draws")
    above = float(np.mean(eta > 1.0))
    ax.set_title(f"Thermal draws: {chain}, T = {temperature}\n"
                 f"{len(eta)} draws, P(eta > 1) = {above:.3f}")
    ax.legend()
    save(fig, stem)


def page(directory):
    out = Path(directory)
    data = out / "data"
    with open(data / "two_chains.json") as f:
        two = json.load(f)
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for n1, rows in sorted(two["by_n1"].items(), key=lambda kv: int(kv[0])):
        ratio = np.array([r["n1_over_n2"] for r in rows])
        e = np.array([r["restitution_coefficient"] for r in rows])
        ax.plot(ratio, e, "o-", label=f"n1 = {n1} (exact normal modes)")
    x = np.linspace(0, 1, 50)
    ax.plot(x, x, "k--", label="St Venant: e = n1 / n2")
    ax.set_xlabel(r"length ratio $n_1/n_2$")
    ax.set_ylabel(r"restitution coefficient $e$")
    ax.set_title("Two homogeneous chains colliding: e against the length ratio")
    ax.legend()
    save(fig, out / "two_chains")

    with open(data / "thermal.json") as f:
        thermal = json.load(f)
    fig, axes = plt.subplots(1, len(thermal["temperatures"]), figsize=(11, 3.4), sharey=False)
    for ax, t in zip(axes, thermal["temperatures"]):
        eta = np.array(t["eta"])
        ax.hist(eta, bins=40, color="C0")
        ax.axvline(thermal["cold_eta"], color="k", ls="--", label=r"cold $\eta$")
        ax.axvline(1.0, color="C3", ls=":", label=r"$\eta = 1$")
        ax.set_title(f"T = {t['temperature']:g} m v_c^2: P(eta > 1) = {t['p_eta_above_1']:.3f}")
        ax.set_xlabel(r"$\eta$")
        ax.legend()
    axes[0].set_ylabel("samples")
    fig.suptitle(f"Thermal {thermal['chain']} chain on a hard wall: eta histograms")
    save(fig, out / "thermal")

    with open(data / "bonds.json") as f:
        bonds = json.load(f)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for b in bonds["bonds"]:
        ax.semilogx(b["velocity"], b["eta"], "o-", ms=3, label=b["label"])
    ax.axhline(bonds["harmonic_eta"], color="k", ls="--", label="harmonic (exact)")
    ax.set_xlabel(r"approach speed $v_c$ ($a/t_0$)")
    ax.set_ylabel(r"$\eta$")
    ax.set_title(f"eta against speed for each bond\n{bonds['chain']} chain, hard wall")
    ax.legend(fontsize=7)
    save(fig, out / "bonds")


def main():
    if len(sys.argv) == 7 and sys.argv[1] == "velocity-scan":
        velocity_scan(*sys.argv[2:])
    elif len(sys.argv) == 6 and sys.argv[1] == "histogram":
        histogram(*sys.argv[2:])
    elif len(sys.argv) == 3 and sys.argv[1] == "page":
        page(sys.argv[2])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
