#!/usr/bin/python3
"""Draw the paper's figures from `restitution reproduce` data.

Usage: plot_figures.py DIR

Reads DIR/data/figNN.json and DIR/data/soft_wall_crossover.json (written by
`build/restitution reproduce`) and writes DIR/figNN.png (300 dpi), .svg and .pdf, one per paper
figure, with the paper's axes and quantities, all in one style (STYLE below). Units are the paper's reduced units: m = a = v_c = 1, so times are
in a/v_c, energies in m v_c^2, spring and wall stiffnesses in m v_c^2/a^2.
"""
import json
import os
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# One style for every figure: sizes, fonts, grid, markers.
STYLE = {
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "axes.grid": True,
    "grid.color": "0.9",
    "grid.linewidth": 0.5,
    "lines.markersize": 3.5,
    "lines.linewidth": 1.0,
    "savefig.dpi": 300,
    "svg.fonttype": "none",
    "pdf.fonttype": 42,
}
plt.rcParams.update(STYLE)

T_UNIT = r"$a/v_c$"
E_UNIT = r"$m v_c^2$"
W_UNIT = r"$v_c/a$"


def load(data, name):
    with open(data / f"{name}.json") as f:
        return json.load(f)


def save_figure(fig, path):
    """One figure file, written as the tool writes every file (restitution/files.hpp): never over
    something that is not a regular file, through a new temporary beside it renamed into place,
    so the file is whole or absent."""
    path = Path(path)
    if path.exists() and not path.is_file():
        raise SystemExit(f"error: --out: {path} is not a regular file; restitution writes only "
                         "regular files")
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    temporary = Path(name)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format=path.suffix[1:])
        if path.exists():  # a replaced file keeps its permissions
            os.chmod(temporary, path.stat().st_mode & 0o7777)
        else:
            os.chmod(temporary, 0o666 & ~current_umask())
        os.replace(temporary, path)
    except OSError as e:
        raise SystemExit(f"error: --out: cannot write {path}: {e.strerror or e}")
    finally:
        temporary.unlink(missing_ok=True)


def current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def save(fig, out, name):
    fig.tight_layout()
    for ext in ("png", "svg", "pdf"):
        save_figure(fig, out / f"{name}.{ext}")
    plt.close(fig)


def fig01(d, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    n = np.array(d["n"])
    a.loglog(n, d["one_minus_eta"], "o", ms=4, label="normal modes (exact)")
    fit, paper = d["fit"], d["paper_fit"]
    a.loglog(n, fit["A"] * n ** -fit["beta"], "-",
             label=f"log-log fit {fit['A']:.3f} $n^{{-{fit['beta']:.3f}}}$")
    if "direct_fit" in d:
        dfit = d["direct_fit"]
        a.loglog(n, dfit["A"] * n ** -dfit["beta"], "-.",
                 label=f"direct fit {dfit['A']:.3f} $n^{{-{dfit['beta']:.3f}}}$")
    a.loglog(n, paper["A"] * n ** -paper["beta"], "--",
             label=f"paper {paper['A']} $n^{{-{paper['beta']}}}$")
    a.set_xlabel("chain size $n$")
    a.set_ylabel(r"$1-\eta$")
    a.set_title("homogeneous chain, $n$ = 3 to 50")
    a.legend()
    c = d["continuation"]
    nc = np.array(c["n"])
    b.loglog(n, d["one_minus_eta"], "o", ms=3, color="C0")
    b.loglog(nc, c["one_minus_eta"], "s", ms=4, color="C0", label="normal modes (exact)")
    big = d["largest"]
    b.loglog([big["n"]], [big["one_minus_eta"]], "D", color="C3", label=f"$n$ = {big['n']}")
    grid = np.geomspace(3, max(big["n"], nc.max()), 100)
    b.loglog(grid, d["eq16"]["A"] * grid ** (-2 / 3), ":", color="k",
             label=f"Eq. 16: {d['eq16']['A']:.4f} $n^{{-2/3}}$")
    b.loglog(grid, paper["A"] * grid ** -paper["beta"], "--", color="C2", label="paper's fit")
    b.set_xlabel("chain size $n$")
    b.set_ylabel(r"$1-\eta$")
    b.set_title("continuation towards the thermodynamic limit")
    b.legend()
    save(fig, out, "fig01")


def trajectory(d, out, name, title):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    t = np.array(d["trajectory"]["t"])
    x = np.array(d["trajectory"]["x"])
    ax.plot(t, x, lw=0.8, color="C0")
    for tp in d["impact_times"]:
        ax.axvline(tp, color="0.85", lw=0.5, zorder=0)
    ax.axhline(0, color="k", lw=1)
    fronts = d.get("fronts", {})
    for key, style, label in (("compression", "--", "compression front"),
                              ("release", ":", "release front")):
        points = fronts.get(key, [])
        if len(points) > 1:
            ax.plot([p["t"] for p in points], [p["x"] for p in points], style, color="C3",
                    lw=1.2, label=f"{label} (guide line)")
    if fronts:
        ax.legend(loc="upper right")
    ax.set_xlabel(f"time $t$ [{T_UNIT}]")
    ax.set_ylabel("particle position $x_i$ [$a$]")
    ax.set_title(title)
    save(fig, out, name)


def fig03(d, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    dt, v = d["dt_star"], d["v_star"]
    ax.plot(range(1, len(dt) + 1), dt, "o-", label=r"$\Delta t_p^* = \Delta t_p/\sqrt{m/k}$")
    ax.plot(range(1, len(v) + 1), v, "s-", label=r"$v_p^* = v_p/v_c$")
    ax.axhline(d["lambda"], ls="--", color="C0", label=rf"$\lambda$ = {d['lambda']:.4f}")
    ax.axhline(d["kappa"], ls=":", color="C1", label=rf"$\kappa$ = {d['kappa']:.4f}")
    ax.set_xlabel("collision number $p$")
    ax.set_ylabel("reduced interval and speed (dimensionless)")
    ax.set_title(d["chain"])
    ax.legend()
    save(fig, out, "fig03")


def mode_energies(d, out, name, rest):
    E = np.array(d["energies"])
    p = np.arange(E.shape[0])
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(p, E[:, 0], "o-", label="$E_1$ (c.m.)")
    a.plot(p, E[:, 1], "s-", label="$E_2$")
    a.axhline(d["total_energy"], ls="--", color="k", lw=0.8, label="total energy")
    a.set_xlabel("collision number $p$")
    a.set_ylabel(f"mode energy $E_j^{{(p)}}$ [{E_UNIT}]")
    a.set_title(f"(a) {d['chain']}")
    a.legend()
    b.plot(p, E[:, 2], "o-", label="$E_3$")
    b.plot(p, E[:, 3], "s-", label="$E_4$")
    if rest and E.shape[1] > 4:
        b.plot(p, E[:, 4:].sum(axis=1), "^-", label=f"$E_5 + \\dots + E_{{{E.shape[1]}}}$")
    b.set_xlabel("collision number $p$")
    b.set_ylabel(f"mode energy $E_j^{{(p)}}$ [{E_UNIT}]")
    b.set_title("(b)")
    b.legend()
    save(fig, out, name)


def trapped(d, out, name, threshold=None):
    w, E = np.array(d["omega"]), np.array(d["energy"])
    if threshold is not None:
        keep = E > threshold
        w, E = w[keep], E[keep]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(w, E, "o", ms=3)
    if "scale" in d:
        ax.axvline(d["scale"], ls=":", color="C1",
                   label="$n^{-1/3}\\sqrt{k/m}$: the reinterpreted scale\n(the paper prints "
                         f"$n^{{1/3}}\\sqrt{{k/m}}$ = {d['printed_bound']:.0f},\nabove the band edge)")
        ax.legend(loc="upper right")
    ax.set_xlabel(rf"mode frequency $\omega_j$ [{W_UNIT}]")
    ax.set_ylabel(f"trapped energy $E_j^{{(f)}}$ [{E_UNIT}]")
    title = d["chain"] + (f", modes with E > {threshold}" if threshold else "")
    ax.set_title(title)
    save(fig, out, name)


def fig06(d, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(d["ratio"], d["eta"], "o-", ms=2, lw=0.6)
    ax.set_xlabel("cushion ratio $k_w/k_s$ (dimensionless)")
    ax.set_ylabel(r"$\eta$")
    ax.set_title(f"cushioned chain, $n$ = {d['n']}")
    save(fig, out, "fig06")


def fig07(d, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(d["n"], d["eta"], "o", ms=2)
    ax.set_xlabel("chain size $n$")
    ax.set_ylabel(r"$\eta$")
    ax.set_title(f"cushioned chain, $k_w/k_s$ = {d['ratio']}")
    save(fig, out, "fig07")


def fig09(d, out):
    fig, (a, b) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    a.plot(range(1, len(d["dt"]) + 1), d["dt"], "o-")
    a.set_ylabel(rf"interval $\Delta t_p$ [{T_UNIT}]")
    b.plot(range(1, len(d["v"]) + 1), d["v"], "s-", color="C1")
    b.set_ylabel(r"impact speed $v_p$ [$v_c$]")
    for ax in (a, b):
        if d["break_p"]:
            ax.axvline(d["break_p"] - 0.5, ls="--", color="k", lw=0.8,
                       label=f"phase break, p = {d['break_p']}")
    a.legend()
    b.set_xlabel("collision number $p$")
    a.set_title(d["chain"])
    save(fig, out, "fig09")


def crossover(d, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    z = np.array(d["zeta"])
    # 1 - eta on log-log axes: the perturbative forms are not clipped, and their zeta^2 shows.
    for key, style, label in (("one_sided", "-", "exact one-sided soft wall"),
                              ("well", "-", "exact harmonic well (half period)"),
                              ("eq20", "--", "Eq. 20 (perturbation theory)"),
                              ("eq21", ":", "Eq. 21 (asymptotic)")):
        loss = 1 - np.array(d[key])
        keep = (loss > 0) & (loss <= 1)  # perturbation theory above 1 - eta = 1 means nothing
        ax.loglog(z[keep], loss[keep], style, lw=0.8 if key == "well" else 1.0, label=label)
    ax.axhline(1 - d["hard"], color="k", lw=0.8, label=r"hard wall $1-\eta$")
    ax.axvline(d["k_over_n"], color="0.6", lw=0.8, ls="-.", label="$\\zeta = k/n$")
    ax.set_ylim(top=2)
    ax.set_xlabel(r"wall stiffness $\zeta$ [$m v_c^2/a^2$]")
    ax.set_ylabel(r"$1-\eta$")
    ax.set_title(d["chain"])
    ax.legend()
    save(fig, out, "soft_wall_crossover")


def eq16_asymptote(d, out):
    """A(n) to 10^8 against Eq. 16 and the end-phase theory; the end phase's impulse density."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.5), gridspec_kw={"width_ratios": [3, 2]})
    n, a = np.array(d["n"]), np.array(d["A"])
    ax.semilogx(n, a, "o", ms=3, label=r"$(1-\eta)\,n^{2/3}$ (exact hard wall; dense windows "
                "at $10^5$, $10^6$ averaged)")
    ax.axhline(d["A_closed"], color="k", lw=0.8, label=f"Eq. 16 (sharp end): {d['A_closed']:.4f}")
    ax.axhline(d["A_derived"], color="C3", lw=0.8,
               label=f"end-phase theory: $A_\\infty$ = {d['A_derived']:.4f}")
    if "fit" in d:
        f = d["fit"]
        nn = np.logspace(np.log10(f["from"]), np.log10(n.max()), 100)
        ax.semilogx(nn, f["A_inf"] + f["c1"] * nn ** (-1 / 3), color="C1", lw=0.8,
                    label=f"fit $A_\\infty + c_1 n^{{-1/3}}$ from $10^4$: {d['A_inf']:.4f} "
                          f"$\\pm$ {d['A_inf_error']:.4f}")
    ax.set_xlabel("n (particles)")
    ax.set_ylabel(r"$(1-\eta)\,n^{2/3}$")
    ax.set_title("homogeneous chain, hard wall: the approach to Eq. 16's limit")
    ax.legend(fontsize=7)
    th = d["theory"]
    prof = np.array(th["profile"])
    bx.plot(prof[:, 0], prof[:, 1], color="C3", label=r"$\Phi(\tau) = 1 - 2\,S(a\tau)$")
    for k, run in enumerate(d["engine"]):
        bx.plot(th["profile_taus"], run["profile"], "o", ms=3, color=f"C{k}",
                label=f"engine, n = {run['n']:.0e} (window $\\pm${th['profile_window'] / 2})")
    bx.axvline(th["tau0"], color="0.5", lw=0.6, ls="--", label=r"$\tau_0$")
    bx.set_xlabel(r"$\tau = (t - 2n)\,/\,n^{1/3}$")
    bx.set_ylabel("impulse density (plateau = 1)")
    bx.set_title("the end phase")
    bx.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out, "eq16_asymptote")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    data = out / "data"
    fig01(load(data, "fig01"), out)
    trajectory(load(data, "fig02"), out, "fig02", load(data, "fig02")["chain"])
    fig03(load(data, "fig03"), out)
    mode_energies(load(data, "fig04"), out, "fig04", rest=True)
    trapped(load(data, "fig05"), out, "fig05")
    fig06(load(data, "fig06"), out)
    fig07(load(data, "fig07"), out)
    trajectory(load(data, "fig08"), out, "fig08", load(data, "fig08")["chain"])
    fig09(load(data, "fig09"), out)
    mode_energies(load(data, "fig10"), out, "fig10", rest=False)
    trapped(load(data, "fig11"), out, "fig11", threshold=load(data, "fig11")["threshold"])
    crossover(load(data, "soft_wall_crossover"), out)
    eq16_asymptote(load(data, "eq16_asymptote"), out)


if __name__ == "__main__":
    main()
