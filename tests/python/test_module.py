"""The Python module `restitution`: its docstring examples run, records come back as numpy
arrays that obey the physics, results match the CLI's JSON, bad input raises ValueError naming
the field, and `cmake --install` gives an importable module."""
import doctest
import json
import math
import os
import pickle
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import restitution as rs

ROOT = Path(__file__).resolve().parents[2]
EXE = os.environ.get("RESTITUTION_EXE", str(ROOT / "build" / "restitution"))
BUILD = Path(os.environ.get("RESTITUTION_BUILD_DIR", ROOT / "build"))


def cli_json(*args):
    r = subprocess.run([EXE, *args, "--json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_docstring_examples_run():
    # The examples live on the extension's objects (restitution._core, re-exported by the package).
    result = doctest.testmod(rs._core, extraglobs={"restitution": rs})
    assert result.attempted >= 15 and result.failed == 0


def test_every_public_function_has_an_example():
    for name in ("homogeneous", "cushioned", "random_chain", "chain_from_json", "spectrum",
                 "wall_spectrum", "hard_wall", "soft_wall", "harmonic_well",
                 "perturbative_inelasticity", "asymptotic_inelasticity", "perturbation_theory",
                 "md", "Chain", "Spectrum", "HardWallResult", "SoftWallResult", "WellResult",
                 "MdResult", "PerturbativeResult"):
        assert ">>>" in getattr(rs, name).__doc__, name


@pytest.mark.parametrize("preset,args", [
    ("homogeneous", ["--n", "9", "--k", "8"]),
    ("cushioned", ["--n", "33", "--ratio", "0.2"]),
    ("random", ["--n", "40", "--seed", "3"]),
])
def test_hard_wall_matches_the_cli(preset, args):
    doc = cli_json("hard", "--preset", preset, *args)
    n = int(args[1])
    chain = {"homogeneous": lambda: rs.homogeneous(n, 8.0),
             "cushioned": lambda: rs.cushioned(n, 0.2),
             "random": lambda: rs.random_chain(n, 3)}[preset]()
    r = rs.hard_wall(chain)
    assert r.eta == doc["eta"]  # the same library, the same arithmetic
    assert r.collisions == doc["collisions"]
    assert r.contact_time == doc["contact_time"]
    d = r.to_dict()
    assert d["eta"] == doc["eta"] and d["lambda"] == doc["lambda"]


def test_soft_and_md_match_the_cli():
    doc = cli_json("soft", "--preset", "cushioned", "--n", "33", "--zeta", "50")
    r = rs.soft_wall(rs.cushioned(33, 0.2), 50.0)
    assert r.eta == doc["eta"] and r.collisions == doc["collisions"]
    assert rs.perturbative_inelasticity(rs.cushioned(33, 0.2), 50.0) == pytest.approx(
        1 - doc["eta_perturbative"], rel=1e-12)
    doc = cli_json("md", "--n", "20", "--integrator", "euler-cromer")
    m = rs.md(rs.homogeneous(20), integrator="euler-cromer")
    assert m.eta == doc["eta"] and m.steps == doc["steps"]


def test_records_are_numpy_and_conserve_energy():
    c = rs.homogeneous(9, 8.0)
    r = rs.hard_wall(c, record=["modes", "trajectory"], modes="all", record_dt=0.01)
    E = r.mode_energies
    assert isinstance(E, np.ndarray) and E.dtype == np.float64
    assert E.shape == (r.collisions + 1, 9) and r.modes == list(range(1, 10))
    # Every impact is elastic: the mode energies sum to E_0 = n m v_c^2 / 2 after each one.
    assert np.max(np.abs(E.sum(axis=1) / 4.5 - 1)) < 1e-12
    assert r.final_energies[1:].sum() / 4.5 == pytest.approx(r.inelasticity, rel=1e-10)
    assert r.omega.shape == (9,) and r.omega[0] == 0
    x = r.trajectory
    assert x.shape == (r.trajectory_times.size, 9)
    assert np.all(x[:, 0] >= -1e-9)  # particle 1 never passes the wall
    assert np.all(np.diff(r.impact_times) > 0) and r.impact_speeds[0] == 1.0


def test_n2_closed_form_and_spectrum():
    r = rs.hard_wall(rs.homogeneous(2, 1.0))
    assert r.impact_times[1] == pytest.approx(math.pi / math.sqrt(2), rel=1e-13)
    c = rs.homogeneous(50)
    closed, general = rs.spectrum(c), rs.spectrum(c, solver="general")
    assert closed.solver == "closed-form" and general.solver == "general"
    assert np.max(np.abs(general.omega[1:] / closed.omega[1:] - 1)) < 1e-12
    assert np.max(np.abs(general.g / closed.g - 1)) < 1e-10


def test_general_and_lapack_solvers_agree():
    c = rs.random_chain(200, seed=4, spread=0.5, mass_spread=0.5)
    general, lapack = rs.spectrum(c, solver="general"), rs.spectrum(c, solver="lapack")
    assert lapack.solver == "lapack" and general.long_double_weights >= 0
    assert np.max(np.abs(general.omega[1:] / lapack.omega[1:] - 1)) < 1e-13
    big = lapack.g > 1e-6
    assert np.max(np.abs(general.g[big] / lapack.g[big] - 1)) < 1e-9
    well = rs.wall_spectrum(c, 2.0), rs.wall_spectrum(c, 2.0, solver="lapack")
    assert np.max(np.abs(well[0].omega / well[1].omega - 1)) < 1e-13


def test_extended_precision_agrees():
    c = rs.cushioned(101, 0.2)
    assert rs.hard_wall(c, precision="extended").eta == pytest.approx(rs.hard_wall(c).eta,
                                                                      abs=1e-13)


@pytest.mark.parametrize("call,field", [
    (lambda: rs.homogeneous(1), "n"),
    (lambda: rs.cushioned(33, 0.0), "ratio"),
    (lambda: rs.Chain(springs=[1.0, -1.0]), "springs"),
    (lambda: rs.Chain(springs=[1.0], masses=[1.0, 1.0, 1.0]), "springs|masses"),
    (lambda: rs.hard_wall(rs.homogeneous(5), record=["modes"], modes=[6]), "modes"),
    (lambda: rs.hard_wall(rs.homogeneous(5), modes=[2]), "modes"),
    (lambda: rs.hard_wall(rs.homogeneous(5), record=["movie"]), "record"),
    (lambda: rs.hard_wall(rs.homogeneous(5), solver="fast"), "solver"),
    (lambda: rs.soft_wall(rs.homogeneous(5), zeta=0.0), "zeta"),
    (lambda: rs.md(rs.homogeneous(5), integrator="rk4"), "integrator"),
    (lambda: rs.md(rs.homogeneous(5), dt=10), "dt"),  # beyond the stability limit: never returned
    (lambda: rs.hard_wall(rs.homogeneous(5), velocity=1e308), "velocity"),  # energies overflow
    (lambda: rs.chain_from_json("{"), "json"),
])
def test_bad_input_raises_value_error_naming_the_field(call, field):
    with pytest.raises(ValueError, match=field):
        call()


def test_cmake_install_gives_an_importable_module(tmp_path):
    prefix = tmp_path / "prefix"
    r = subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    found = list(prefix.rglob("restitution/_core*.so"))
    assert len(found) == 1, found
    package = found[0].parent
    assert (package / "__init__.py").exists() and (package / "py.typed").exists()
    assert (package / "_core.pyi").exists()
    assert (package.parent / f"restitution-{rs.__version__}.dist-info" / "METADATA").exists()
    env = {**os.environ, "PYTHONPATH": str(package.parent)}
    r = subprocess.run([sys.executable, "-c",
                        "import restitution as rs, importlib.metadata as md; print(rs.__file__); "
                        "assert md.version('restitution') == rs.__version__; "
                        "print(rs.hard_wall(rs.homogeneous(9, 8.0)).collisions)"],
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=60)
    assert r.returncode == 0, r.stderr
    assert str(prefix) in r.stdout and r.stdout.strip().endswith("8")
    assert (prefix / "share" / "restitution" / "plot_figures.py").exists()


def cli_options(command):
    out = subprocess.run([EXE, command, "--help"], capture_output=True, text=True).stdout
    return set(re.findall(r"--([a-z][a-z-]*)", out))


@pytest.mark.parametrize("function,command", [(rs.hard_wall, "hard"), (rs.soft_wall, "soft"),
                                              (rs.md, "md")])
def test_keywords_are_the_cli_options(function, command):
    # Python keywords are the CLI's long options with '_' for '-' (the chain is an object here).
    signature = function.__doc__.splitlines()[0]
    keywords = re.findall(r"(\w+): ", signature.split("(", 1)[1])
    options = cli_options(command)
    for keyword in keywords:
        if keyword in ("chain", "spectrum", "progress"):  # Python objects, not options
            continue
        assert keyword.replace("_", "-") in options, (keyword, command)


def test_result_attributes_have_units_in_their_docs():
    assert rs.HardWallResult.contact_time.__doc__.endswith("(t0)")
    assert rs.HardWallResult.impulse.__doc__.endswith("(m a/t0)")
    assert "Eq. 1" in rs.HardWallResult.eta.__doc__


def run_script(code, **popen):
    env = {**os.environ, "PYTHONPATH": str(BUILD / "python")}
    return subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **popen)


# Each call runs far longer than the 1 s before the signal on any machine (auto would give
# n = 40000 to the convolution engine, done within that second on a fast one). The convolution
# engine's n stays moderate: an interrupted run still makes its final modes (one type-2 transform,
# ~0.1 s at 2 10^5, ~0.8 s at 10^6) before it returns.
@pytest.mark.parametrize("call", ["rs.hard_wall(rs.homogeneous(40000), engine='modes')",
                                  "rs.hard_wall(rs.homogeneous(200000), engine='convolution')",
                                  "rs.spectrum(rs.random_chain(40000, 1))"])
def test_ctrl_c_raises_keyboard_interrupt_within_half_a_second(call):
    import signal
    p = run_script(
        "import restitution as rs, sys\n"
        "print('ready', flush=True)\n"
        f"try:\n    {call}\n    print('finished')\nexcept KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt')\n",
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert out.strip() == "KeyboardInterrupt", (out, err)
    assert time.monotonic() - sent < 0.5


def test_fork_child_after_a_threaded_run_does_not_hang():
    # The parent's threaded run (the modes engine from n = 12288: its passes fork) and then a
    # fork child's.
    p = run_script(
        "import multiprocessing as mp, restitution as rs\n"
        "def child(n):\n    return rs.hard_wall(rs.homogeneous(n), threads=2, engine='modes').eta\n"
        "if __name__ == '__main__':\n"
        "    parent = rs.hard_wall(rs.homogeneous(13000), threads=2, engine='modes').eta\n"
        "    with mp.get_context('fork').Pool(1) as pool:\n"
        "        print(pool.apply_async(child, (13000,)).get(timeout=120) == parent)\n")
    out, err = p.communicate(timeout=200)
    assert out.strip() == "True", (out, err)


def test_not_final_is_a_warning():
    with pytest.warns(rs.NotFinalWarning, match="max_impacts"):
        r = rs.hard_wall(rs.homogeneous(50), max_impacts=3)
    assert r.stop_reason == "max_impacts" and r.collisions == 3


def test_threads_keyword_gives_the_same_bits():
    c = rs.homogeneous(13000)
    assert rs.hard_wall(c, threads=1, engine="modes").eta == rs.hard_wall(c, threads=2, engine="modes").eta
    assert rs.hard_wall(c, threads=1).eta == rs.hard_wall(c, threads=2).eta  # auto: convolution
    with pytest.raises(ValueError, match="threads"):
        rs.hard_wall(c, threads=-1)


# ---- Results as Python objects: views, pickling, equality, reuse, progress ----------------

def test_arrays_are_read_only_views_of_the_result():
    r = rs.hard_wall(rs.homogeneous(40), record=["modes", "trajectory"])
    for name in ("trajectory", "trajectory_times", "mode_energies", "impact_times", "omega"):
        a, b = getattr(r, name), getattr(r, name)
        assert np.shares_memory(a, b), name  # the same memory on every access: no copy
        assert not a.flags.writeable and a.base is not None, name
        with pytest.raises(ValueError):
            a[..., 0] = 1.0
    t = r.trajectory
    del r  # the view keeps the result alive
    assert np.isfinite(t).all()


@pytest.mark.parametrize("make", [
    lambda: rs.hard_wall(rs.cushioned(33, 0.2), record=["modes", "impacts", "trajectory"]),
    lambda: rs.soft_wall(rs.homogeneous(8), zeta=2.0),
    lambda: rs.harmonic_well(rs.homogeneous(8), 1e-3),
    lambda: rs.perturbation_theory(rs.cushioned(9, 0.5), 1e-3),  # holds NaN (Eq. 21)
    lambda: rs.md(rs.homogeneous(6)),
])
def test_results_pickle_round_trip_and_compare_equal(make):
    r = make()
    back = pickle.loads(pickle.dumps(r))
    assert back == r and not (back != r)
    assert type(back) is type(r) and repr(back) == repr(r)
    assert back.to_dict() == r.to_dict() or any(v != v for v in r.to_dict().values())
    assert make() == r  # deterministic
    with pytest.raises(TypeError):
        hash(r)


def test_different_results_are_not_equal():
    assert rs.hard_wall(rs.homogeneous(5)) != rs.hard_wall(rs.homogeneous(6))
    assert rs.hard_wall(rs.homogeneous(5)) != 0.5


def test_a_spectrum_is_reused_and_checked():
    chain = rs.random_chain(60, 3)
    s = rs.spectrum(chain)
    assert rs.hard_wall(chain, spectrum=s) == rs.hard_wall(chain)
    assert rs.soft_wall(chain, zeta=0.5, spectrum=s) == rs.soft_wall(chain, zeta=0.5)
    with pytest.raises(ValueError, match="spectrum"):
        rs.hard_wall(rs.random_chain(61, 3), spectrum=s)
    with pytest.raises(TypeError, match="spectrum"):
        rs.hard_wall(chain, spectrum=[1.0])


def test_progress_is_called_and_can_stop_a_run():
    calls = []
    r = rs.hard_wall(rs.homogeneous(2000), progress=lambda p, t: calls.append((p, t)))
    assert calls and calls[-1][0] == r.collisions  # the last call is the end
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))

    def stop(p, t):
        raise KeyError("enough")
    with pytest.raises(KeyError, match="enough"):
        rs.hard_wall(rs.homogeneous(20000), progress=stop)


def test_wrong_types_are_type_errors():
    with pytest.raises(TypeError, match="modes"):
        rs.hard_wall(rs.homogeneous(5), record=["modes"], modes=5)


def test_convolution_engine_from_python():
    # The same answer as the modes engine; final modes only; the refusals name their keyword.
    c = rs.homogeneous(400)
    a = rs.hard_wall(c, engine="convolution", record=["modes"])
    b = rs.hard_wall(c, engine="modes")
    assert a.collisions == b.collisions and abs(a.eta - b.eta) < 1e-10
    assert a.mode_energies.shape == (0, 0) and a.final_energies.shape == (400,)
    assert abs(a.final_energies.sum() - 200.0) < 1e-9  # E_0 = M v_c^2 / 2, the c.m. mode included
    for kwargs, name in ((dict(record=["trajectory"]), "record"),
                         (dict(record=["modes"], modes=[1, 2]), "modes"),
                         (dict(precision="extended"), "engine")):
        with pytest.raises(ValueError, match=name):
            rs.hard_wall(c, engine="convolution", **kwargs)


def test_the_solver_table_is_the_clis():
    # solvers() is the table the CLI builds its subcommands from: each solver's fields are the
    # subcommand's options (keywords with '_' for '-'), each with its description.
    table = rs.solvers()
    names = [s["name"] for s in table]
    assert sorted(names) == ["collide", "hard", "md", "soft", "spectrum"], names
    for s in table:
        help_text = subprocess.run([EXE, s["name"], "--help"], capture_output=True,
                                   text=True).stdout
        offered = set(re.findall(r"^\s+--([\w-]+)", help_text, re.M)) - {"help", "json", "jsonl"}
        assert {f["name"] for f in s["fields"]} == offered, s["name"]
        assert all(f["help"] and f["keyword"] == f["name"].replace("-", "_") for f in s["fields"])
        # The identity: the physics fields; the run fields are the front end's.
        assert all(f["identity"] != f["run"] for f in s["fields"])


@pytest.mark.parametrize("solver,options", [
    ("hard", {"n": 9, "k": 8}),
    ("hard", {"preset": "random", "n": 30, "seed": 3, "mass_spread": 0.2}),
    ("soft", {"n": 10, "zeta": 2, "model": "well"}),
    ("md", {"n": 8, "bond": "fpu-beta", "beta": 0.5}),
    ("collide", {"n": 8, "other_n": 12}),
])
def test_run_point_gives_the_clis_json(solver, options):
    # The same point through Python and through the command line: the same document, bit for
    # bit, less what describes the process (timing, provenance, memory, threads).
    doc = rs.run_point(solver, **options)
    args = []
    for key, value in options.items():
        args += [f"--{key.replace('_', '-')}", str(value)]
    cli = json.loads(subprocess.run([EXE, "--threads", "1", solver, *args, "--json"],
                                    capture_output=True, text=True, timeout=120).stdout)
    for d in (doc, cli):
        for key in ("timing", "provenance", "peak_memory_mb", "threads_used", "threads"):
            d.pop(key, None)
        d["params"].pop("threads", None)
    assert doc == cli


def test_run_point_names_the_option_it_refuses():
    with pytest.raises(ValueError, match=r"^n: "):
        rs.run_point("hard", n=1)
    with pytest.raises(ValueError, match=r"^colour: "):
        rs.run_point("hard", colour="red")
    with pytest.raises(ValueError, match=r"^solver: "):
        rs.run_point("elastic")
    with pytest.raises(TypeError, match=r"^n: "):
        rs.run_point("hard", n={"a": 1})
