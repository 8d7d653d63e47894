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
FIGURES = [f"fig{i:02d}" for i in range(1, 12)] + ["soft_wall_crossover"]
STATUSES = {"agrees", "disagrees", "not checkable"}


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    r = subprocess.run([EXE, "reproduce", "--quick", "--out", str(out)], capture_output=True,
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
        for ext in ("png", "svg"):
            assert (out / f"{fig}.{ext}").exists(), (fig, ext)


def test_figures_are_pngs_of_plausible_size(quick):
    out, _ = quick
    for fig in FIGURES:
        data = (out / f"{fig}.png").read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", fig
        assert 10_000 < len(data) < 2_000_000, (fig, len(data))
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        assert 400 <= width <= 2000 and 300 <= height <= 1500, (fig, width, height)


def test_claims_rows_are_complete(quick):
    out, _ = quick
    rows = json.loads((out / "claims.json").read_text())
    ids = [row["id"] for row in rows]
    assert len(ids) == len(set(ids)) >= 30
    for row in rows:
        for key in ("id", "section", "claim", "paper", "measured", "status", "rule", "command"):
            assert key in row and row[key] not in (None, ""), (row["id"], key)
        assert row["status"] in STATUSES, row
    # The claims the issue names are all there.
    for needed in ("fig1_A", "fig1_beta", "fig1_continuation", "eq16_closed_form", "eq16_measured",
                   "lambda", "kappa", "n2_interval", "f_over_n", "T_over_2n", "lambda_over_kappa",
                   "fig4_E2", "fig4_E3", "fig4_E4", "fig5_range", "fig6_trend", "fig7_persists",
                   "fig9_phases", "fig9_Tw", "fig9_T", "fig11_E2", "eq21_vs_eq20", "eq20_vs_well",
                   "eq20_vs_one_sided", "md_energy", "md_speed"):
        assert needed in ids, needed
    md = (out / "claims.md").read_text()
    assert md.count("\n| ") >= len(rows)  # header + one line per row


def test_exact_claims_hold(quick):
    """Claims that follow from exact results must agree whatever the machine."""
    out, _ = quick
    rows = {row["id"]: row for row in json.loads((out / "claims.json").read_text())}
    for exact in ("n2_interval", "lambda_over_kappa", "fig9_impacts", "fig9_phases",
                  "fig4_exchange", "eq16_closed_form", "md_energy"):
        assert rows[exact]["status"] == "agrees", rows[exact]
    # Eq. 21 / Eq. 20 -> pi^4/30, the disagreement documented in README.md.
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


def test_bad_out_is_one_line_exit_2(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = subprocess.run([EXE, "reproduce", "--quick", "--out", str(blocker / "sub")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--out" in r.stderr, r.stderr
