"""`restitution reproduce --quick`: every file is produced, the claims table is complete and
parses, the figures are real PNGs; and the one closed form the table computes (Eq. 16's
integral) against quadrature done here."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
FIGURES = [f"fig{i:02d}" for i in range(1, 12)] + ["soft_wall_crossover", "eq16_asymptote"]
STATUSES = {"agrees", "disagrees", "not checkable"}


# The `build/restitution reproduce --quick --out out/quick` of docs/guide/cli.md, run once here
# for both files.
QUICK_ARGS = ["reproduce", "--quick"]


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    r = subprocess.run([EXE, *QUICK_ARGS, "--out", str(out)], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return out, r


def test_every_file_is_written(quick):
    out, r = quick
    assert "claims" in r.stdout
    for name in ("claims.md", "claims.json"):
        assert (out / name).stat().st_size > 1000, name
    for fig in FIGURES:
        assert (out / "data" / f"{fig}.json").exists(), fig
        for ext in ("png", "svg", "pdf"):
            assert (out / f"{fig}.{ext}").exists(), (fig, ext)


def test_figures_are_pngs_of_plausible_size(quick):
    out, _ = quick
    for fig in FIGURES:
        data = (out / f"{fig}.png").read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", fig
        assert 30_000 < len(data) < 3_000_000, (fig, len(data))
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        # 300 dpi: 6 to 10 inches wide, 4 to 5 high
        assert 1800 <= width <= 3000 and 1200 <= height <= 1500, (fig, width, height)
        assert (out / f"{fig}.pdf").read_bytes()[:5] == b"%PDF-", fig


def test_claims_rows_are_complete(quick):
    out, _ = quick
    rows = json.loads((out / "claims.json").read_text())
    ids = [row["id"] for row in rows]
    assert len(ids) == len(set(ids)) >= 30
    for row in rows:
        for key in ("id", "section", "claim", "paper", "measured", "status", "rule", "command",
                    "check"):
            assert key in row, (row["id"], key)
            assert row[key] not in (None, "") or key == "check", (row["id"], key)
        assert row["status"] in STATUSES, row
    # The paper's central claims are all there.
    for needed in ("fig1_A", "fig1_beta", "fig1_continuation", "eq16_closed_form", "eq16_measured",
                   "lambda", "kappa", "n2_interval", "f_over_n", "T_over_2n", "lambda_over_kappa",
                   "fig4_E2", "fig4_E3", "fig4_E4", "fig5_range", "fig6_trend", "fig7_persists",
                   "fig9_phases", "fig9_Tw", "fig9_T", "fig11_E2", "eq21_vs_eq20", "eq20_vs_well",
                   "eq20_vs_one_sided", "md_energy", "md_speed", "md_order", "eta_scale_free",
                   "fig3_plateau", "fig3_rise_dt", "fig3_rise_v", "front_speed", "eq14",
                   "fig9_kw_plateau",
                   "fig9_overcompressed", "fig10_exchange", "fig10_growth", "fig11_all_sizes",
                   "fig9_main_contact", "fig9_T_rods", "eq17", "omega1_all_chains",
                   "soft_growth_all", "eq16_asymptote", "eq16_derived", "eq16_sharp_end",
                   "eq16_low_mode", "eq16_median_frequency", "eq16_tau0", "eq16_end_profile",
                   "eq16_beta", "md_comparable", "md_less_accurate", "fig8_front_weak",
                   "cushion_eta_limit", "bracketing", "eq19", "vi_high_frequency"):
        assert needed in ids, needed
    for row in rows:
        assert row["kind"] in ("paper", "derived"), row["id"]
        # The margin's sign is the verdict's wherever the check has a distance.
        if isinstance(row.get("margin"), (int, float)) and row["status"] != "not checkable":
            assert (row["margin"] > 0) == (row["status"] == "agrees"), row["id"]
    derived = {row["id"] for row in rows if row["kind"] == "derived"}
    assert {"fig9_main_contact", "fig9_T_rods", "eq16_derived", "eq16_sharp_end"} <= derived
    assert "eq16_asymptote" not in derived and "fig1_A" not in derived
    md = (out / "claims.md").read_text()
    assert md.count("\n| ") >= len(rows)  # header + one line per row


def test_exact_claims_hold(quick):
    """Claims that follow from exact results must agree whatever the machine."""
    out, _ = quick
    rows = {row["id"]: row for row in json.loads((out / "claims.json").read_text())}
    for exact in ("n2_interval", "lambda_over_kappa", "fig9_impacts", "fig9_phases",
                  "fig4_exchange", "eq16_closed_form", "md_energy", "eta_scale_free", "eq17",
                  "omega1_all_chains", "fig9_T_rods", "fig9_main_contact"):
        assert rows[exact]["status"] == "agrees", rows[exact]
    # Eq. 21 / Eq. 20 -> pi^4/30, the disagreement documented in docs/paper.md.
    assert abs(rows["eq21_vs_eq20"]["measured"] - np.pi**4 / 30) < 1e-3


def test_eq16_integral_against_quadrature(quick):
    out, _ = quick
    fig = json.loads((out / "data" / "fig01.json").read_text())
    # I = int_0^inf sin^2(u^3/3)/u^2 du: Simpson on [1e-9, U], the tail's mean 1/(2U) added
    # (its oscillating part is O(U^-4)).
    U = 40.0
    u = np.linspace(1e-9, U, 4_000_001)
    f = np.sin(u**3 / 3) ** 2 / u**2
    h = u[1] - u[0]
    integral = h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum()) + 0.5 / U
    assert abs(fig["eq16"]["A"] - 4 / np.pi * integral) < 1e-5


def test_end_phase_theory_against_an_independent_quadrature(quick):
    """Eq. 16's end-phase constants (src/reproduce/asymptote_theory.cpp) again with scipy's Airy
    function, scipy's adaptive quadrature and a uniform Simpson rule in k: another method for
    every step (x_0, B(k), the k-integral, its tail, the median)."""
    special = pytest.importorskip("scipy.special")
    integrate = pytest.importorskip("scipy.integrate")
    optimize = pytest.importorskip("scipy.optimize")
    out, _ = quick
    rows = {row["id"]: row for row in json.loads((out / "claims.json").read_text())}
    ai = lambda x: special.airy(x)[0]  # noqa: E731
    x0 = optimize.brentq(lambda x: integrate.quad(ai, x, 20, limit=200)[0] - 0.5, -2, 0,
                         xtol=1e-15)
    a = 4 ** (1 / 3)
    # int_{x0}^inf Ai(x) e^{-ikx} dx on a fine Gauss-Legendre grid in x
    g, w = np.polynomial.legendre.leggauss(600)
    xs, ws = x0 + (14 - x0) * (g + 1) / 2, w * (14 - x0) / 2 * ai(x0 + (14 - x0) * (g + 1) / 2)
    K = 30.0
    k = np.linspace(1e-9, K, 600_001)
    dens = np.empty_like(k)
    for i in range(0, k.size, 20_000):
        kk = k[i:i + 20_000]
        F = np.exp(-1j * np.outer(kk, xs)) @ ws
        dens[i:i + 20_000] = np.abs(1 - 2 * np.exp(-1j * kk**3 / 3) * F) ** 2 / kk**2
    h = k[1] - k[0]
    simpson = h / 3 * (dens[0] + dens[-1] + 4 * dens[1:-1:2].sum() + 2 * dens[2:-1:2].sum())
    A_x0 = ai(x0)
    tail = 1 / K + 4 * A_x0**2 / (3 * K**3)  # the smooth part; the rest is O(K^-5)
    A_inf = 2 / (np.pi * a) * (simpson + tail)
    assert abs(rows["eq16_derived"]["paper"] - A_inf) < 2e-6, (rows["eq16_derived"]["paper"], A_inf)
    assert abs(rows["eq16_tau0"]["paper"] - (-x0 / a)) < 1e-9
    assert abs(rows["eq16_low_mode"]["paper"] - 4 * special.airy(x0)[1] ** 2 / a**2) < 1e-9
    cumulative = np.concatenate([[0], np.cumsum((dens[1:] + dens[:-1]) / 2 * h)])
    k50 = np.interp(0.5 * (simpson + tail), cumulative, k)
    assert abs(rows["eq16_median_frequency"]["paper"] - a * k50) < 1e-4


def test_bad_out_is_one_line_exit_2(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = subprocess.run([EXE, "reproduce", "--quick", "--out", str(blocker / "sub")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--out" in r.stderr, r.stderr


# ---- Each verdict comes from its measurement -------------------------------------------------
# A judge written here, apart from the C++ one (src/reproduce/rules.cpp), for the same checks.

def _at(value, pointer):
    for part in [p for p in pointer.split("/") if p]:
        value = value[int(part)] if isinstance(value, list) else value[part]
    return value


def _holds(check, measured):
    x = _at(measured, check["of"]) if "of" in check else measured
    test = check["test"]
    if test == "within":
        if "abs" in check:
            return abs(x - check["target"]) <= check["abs"]
        return abs(x / check["target"] - 1) <= check["rel"]
    if test == "within_errors":
        return abs(x[check["value"]] - check["target"]) <= check["k"] * x[check["error"]]
    if test in (">=", ">", "<=", "<"):
        return {">=": x >= check["bound"], ">": x > check["bound"], "<=": x <= check["bound"],
                "<": x < check["bound"]}[test]
    if test == "==":
        return x == check["value"]
    if test == "true":
        return x is True
    if test == "all":
        return all(_holds(r, x) for r in check["rules"])
    if test == "any":
        return any(_holds(r, x) for r in check["rules"])
    if test == "each":
        items = x.values() if isinstance(x, dict) else x
        return all(_holds(check["rule"], item) for item in items)
    raise AssertionError(f"unknown test {test}")


def _judge(row):
    if row["check"] is None:
        return "not checkable"
    return "agrees" if _holds(row["check"], row["measured"]) else "disagrees"


def _leaves(check, measured, path=""):
    """The JSON pointers of the measured numbers (and booleans) a check reads."""
    if "of" in check:
        path += check["of"]
        measured = _at(measured, check["of"])
    test = check["test"]
    if test in ("all", "any"):
        return [leaf for r in check["rules"] for leaf in _leaves(r, measured, path)]
    if test == "each":
        keys = measured.keys() if isinstance(measured, dict) else range(len(measured))
        return [leaf for k in keys for leaf in _leaves(check["rule"], measured[k], f"{path}/{k}")]
    if test == "within_errors":
        return [f"{path}/{check['value']}", f"{path}/{check['error']}"]
    return [path]


def _constants(check):
    out = []
    for key in ("target", "bound", "value"):
        if isinstance(check.get(key), (int, float)) and not isinstance(check.get(key), bool):
            out.append(check[key])
    for r in check.get("rules", []) + ([check["rule"]] if "rule" in check else []):
        out += _constants(r)
    return out


def _set(value, pointer, new):
    parts = [p for p in pointer.split("/") if p]
    if not parts:
        return new
    parent = _at(value, "/" + "/".join(parts[:-1]))
    if isinstance(parent, list):
        parent[int(parts[-1])] = new
    else:
        parent[parts[-1]] = new
    return value


def _variants(row):
    """The row with one measured number moved at a time, to values around the check's own, and
    with all of them moved together to each of the check's constants (an "all" of two failing
    parts needs both changed)."""
    out = []
    leaves = _leaves(row["check"], row["measured"])
    numeric = [leaf for leaf in leaves if not isinstance(_at(row["measured"], leaf), bool)]
    for c in _constants(row["check"]):
        for new in (c, c + 1e-6 * max(1, abs(c)), c - 1e-6 * max(1, abs(c))):
            variant = json.loads(json.dumps(row))
            for leaf in numeric:
                old = _at(variant["measured"], leaf)
                variant["measured"] = _set(variant["measured"], leaf,
                                           int(new) if isinstance(old, int) else new)
            out.append(variant)
    for leaf in leaves:
        old = _at(row["measured"], leaf)
        if isinstance(old, bool):
            candidates = [not old]
        else:
            candidates = [old + 1, old - 1, -old, 10 * old, old / 10, 0, 1e9, -1e9]
            for c in _constants(row["check"]):
                candidates += [c, c + 1e-6 * max(1, abs(c)), c - 1e-6 * max(1, abs(c)), 2 * c,
                               c / 2, c + 1, c - 1]
            if isinstance(old, int):
                candidates = [int(c) for c in candidates if float(c).is_integer()]
        for new in candidates:
            variant = json.loads(json.dumps(row))
            variant["measured"] = _set(variant["measured"], leaf, new)
            out.append(variant)
    return out


def test_each_status_is_its_check_applied_to_its_measurement(quick):
    out, _ = quick
    rows = json.loads((out / "claims.json").read_text())
    for row in rows:
        assert _judge(row) == row["status"], row["id"]
    r = subprocess.run([EXE, "reproduce", "--rejudge", str(out / "claims.json")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert [x["status"] for x in json.loads(r.stdout)] == [x["status"] for x in rows]


def test_changing_a_measurement_flips_its_verdict(quick, tmp_path):
    """Every checked row has a measured value whose change flips the verdict, and the C++ judge
    (`reproduce --rejudge`) and the one here agree on every changed row."""
    out, _ = quick
    rows = json.loads((out / "claims.json").read_text())
    variants, owner = [], []
    for row in rows:
        if row["check"] is None:
            assert row["status"] == "not checkable", row["id"]
            continue
        for v in _variants(row):
            variants.append(v)
            owner.append(row)
    path = tmp_path / "variants.json"
    path.write_text(json.dumps(variants))
    r = subprocess.run([EXE, "reproduce", "--rejudge", str(path)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    judged = json.loads(r.stdout)
    flipped = set()
    for v, j, row in zip(variants, judged, owner):
        assert j["status"] == _judge(v), (row["id"], v["measured"], j["status"])
        # A margin, where one is given, has the verdict's sign.
        if isinstance(j.get("margin"), (int, float)):
            assert (j["margin"] > 0) == (j["status"] == "agrees"), (row["id"], j["margin"])
        if j["status"] != row["status"]:
            flipped.add(row["id"])
    checked = {row["id"] for row in rows if row["check"] is not None}
    assert checked - flipped == set(), "rows no measurement can flip"
