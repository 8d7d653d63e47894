"""The Python module under misuse: a spectrum of another chain is refused, thermal_samples is
bounded and stops on Ctrl-C, chains pickle (a process pool can take them), and collide's default
chain b is a's mirror image, so that the symmetric collision is a hard wall for any chain."""
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import restitution as rs

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("RESTITUTION_BUILD_DIR", ROOT / "build"))


def mirror(c):
    return rs.Chain(springs=list(c.springs[::-1]), masses=list(c.masses[::-1]),
                    spacing=c.spacing)


# ---- a spectrum must be the chain's own ----

def other_chains(c):
    """Chains of c's size that are not c: its mirror image, other springs, other masses."""
    n = len(c)
    return [mirror(c), rs.random_chain(n, seed=99, spread=0.5, mass_spread=0.3),
            rs.Chain(springs=list(c.springs * (1 + 1e-6)), masses=list(c.masses)),
            rs.Chain(springs=list(c.springs), masses=[*c.masses[:-1], c.masses[-1] * 1.01])]


@pytest.mark.parametrize("chain", [rs.cushioned(33, 0.2), rs.random_chain(24, 5, 0.5, 0.3)],
                         ids=["cushioned", "random"])
@pytest.mark.parametrize("solver", ["auto", "general", "lapack"])
def test_a_spectrum_of_another_chain_is_refused(chain, solver):
    for other in other_chains(chain):
        wrong = rs.spectrum(other, solver=solver)
        assert wrong.size() == len(chain)
        for call in (lambda: rs.hard_wall(chain, spectrum=wrong),
                     lambda: rs.soft_wall(chain, zeta=1.0, spectrum=wrong)):
            with pytest.raises(ValueError, match=r"^spectrum: does not belong to this chain: "):
                call()


def test_the_chains_own_spectrum_from_any_solver_is_accepted():
    for chain in (rs.cushioned(33, 0.2), rs.random_chain(300, 7, 0.9, 0.9), rs.homogeneous(50),
                  rs.Chain(springs=[1e30] * 20, masses=[1e-20] * 21)):
        plain = rs.hard_wall(chain)
        for solver in ("auto", "general", "lapack"):
            s = rs.spectrum(chain, solver=solver)
            r = rs.hard_wall(chain, spectrum=s)
            assert r.stop_reason == "receded"
            if solver == "auto":
                assert r.eta == plain.eta
        rs.soft_wall(chain, zeta=1.0 * chain.springs[0], spectrum=rs.spectrum(chain))


def test_a_tampered_spectrum_is_refused():
    chain = rs.random_chain(20, 3, 0.5, 0.3)
    state = list(rs.spectrum(chain).__getstate__())
    for field, change in ((0, lambda w: np.r_[w[:-1], w[-1] * (1 + 1e-7)]),   # one omega_j
                          (1, lambda g: np.r_[g[1], g[0], g[2:]]),            # two g_j swapped
                          (0, lambda w: w[::-1])):                            # not ascending
        bad = list(state)
        bad[field] = list(change(np.array(state[field])))
        s = rs.Spectrum.__new__(rs.Spectrum)
        s.__setstate__(tuple(bad))
        with pytest.raises(ValueError, match=r"^spectrum: does not belong to this chain: "):
            rs.hard_wall(chain, spectrum=s)


def test_a_spectrum_of_another_size_is_refused():
    with pytest.raises(ValueError, match=r"^spectrum: does not belong to this chain: "):
        rs.hard_wall(rs.homogeneous(10), spectrum=rs.spectrum(rs.homogeneous(11)))


# ---- thermal_samples: bounded and interruptible ----

@pytest.mark.parametrize("samples", [0, -1, 10**6 + 1, 10**12, 10**30])
def test_thermal_samples_refuses_a_count_out_of_range(samples):
    # The count is checked before anything else (here a bad solver, which would otherwise end
    # the call at once instead of a run of 10**12 draws).
    with pytest.raises(ValueError, match=r"^samples: must be from 1 to 1000000, got "):
        rs.thermal_samples(rs.homogeneous(10), temperature=1.0, samples=samples, solver="none")
    assert rs.thermal_samples(rs.homogeneous(3), temperature=1.0, samples=1)["samples"] == 1


def test_thermal_samples_still_gives_the_same_draws():
    d = rs.thermal_samples(rs.homogeneous(10), temperature=0.5, samples=5, seed=3)
    assert d["samples"] == 5 and d["eta"].shape == (5,)
    one = rs.thermal_samples(rs.homogeneous(10), temperature=0.5, samples=1, seed=5)
    assert one["eta"][0] == d["eta"][2]


def run_script(code):
    env = {**os.environ, "PYTHONPATH": str(BUILD / "python")}
    return subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


# Short draws (each far below the 0.1 s poll of one run: only the loop's own check can see the
# signal) and long ones (n = 3000: the run's observer), either way hours of work in all.
@pytest.mark.parametrize("call", [
    "rs.thermal_samples(rs.homogeneous(8), temperature=1.0, samples=10**6)",
    "rs.thermal_samples(rs.homogeneous(3000), temperature=1.0, samples=10**6)",
    "rs.thermal_samples(rs.homogeneous(8), temperature=1.0, samples=10**6, wall='soft', "
    "zeta=1.0)"])
def test_ctrl_c_stops_thermal_samples(call):
    p = run_script("import restitution as rs\n"
                   "print('ready', flush=True)\n"
                   f"try:\n    {call}\n    print('finished')\nexcept KeyboardInterrupt:\n"
                   "    print('KeyboardInterrupt')\n")
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=10)
        assert out.strip() == "KeyboardInterrupt", (out, err)
        assert time.monotonic() - sent < 2.0
    finally:
        p.kill()
        p.wait()


# ---- pickling: chains and what a pool of workers passes ----

def test_chain_pickles_with_every_field():
    for c in (rs.homogeneous(9, k=8.0), rs.cushioned(33, 0.2),
              rs.Chain(springs=[1.0, 2.5], masses=[1.0, 3.0, 0.5], spacing=0.25),
              rs.random_chain(40, seed=3, spread=0.5, mass_spread=0.4).reversed()):
        back = pickle.loads(pickle.dumps(c))
        assert back == c and back is not c
        assert back.name == c.name and back.spacing == c.spacing
        assert np.array_equal(back.masses, c.masses) and np.array_equal(back.springs, c.springs)
    assert rs.homogeneous(9) != rs.homogeneous(10) and rs.homogeneous(9) != "homogeneous(9)"


def test_an_unpickled_chain_is_validated():
    state = rs.homogeneous(4).__getstate__()
    c = rs.Chain.__new__(rs.Chain)
    with pytest.raises(ValueError, match="masses"):
        c.__setstate__((state[0][:-1], *state[1:]))  # 3 masses for 3 springs
    with pytest.raises(ValueError, match="pickle"):
        c.__setstate__(state[:3])


POOL_SCRIPT = """
import multiprocessing as mp
import restitution as rs

def eta_of(chain):
    return rs.hard_wall(chain).eta

if __name__ == "__main__":
    chains = [rs.homogeneous(9, k=8.0), rs.cushioned(33, 0.2), rs.random_chain(50, 4, 0.5, 0.3),
              rs.random_chain(30, 8).reversed()]
    here = [eta_of(c) for c in chains]
    # spawn: the workers get the chains by pickle alone (fork would copy the parent's memory).
    with mp.get_context("spawn").Pool(2) as pool:
        there = pool.map(eta_of, chains)
    print(there == here, [x.hex() for x in there], [x.hex() for x in here])
"""


def test_a_process_pool_maps_hard_wall_over_chains(tmp_path):
    # A script of its own: spawned workers import the main module by its path, which a test
    # module is not (pytest imports it under names of its own).
    script = tmp_path / "pool.py"
    script.write_text(POOL_SCRIPT)
    env = {**os.environ, "PYTHONPATH": str(BUILD / "python")}
    r = subprocess.run([sys.executable, str(script)], env=env, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split()[0] == "True", r.stdout  # bit for bit


def test_spectra_and_results_pickle_for_a_pool():
    c = rs.random_chain(30, 2, 0.5, 0.3)
    s = rs.spectrum(c)
    back = pickle.loads(pickle.dumps(s))
    assert np.array_equal(back.omega, s.omega) and np.array_equal(back.g, s.g)
    assert rs.hard_wall(c, spectrum=back) == rs.hard_wall(c)
    r = rs.collide(c, c)
    assert pickle.loads(pickle.dumps(r)) == r


# ---- collide's default chain b ----

@pytest.mark.parametrize("chain", [rs.cushioned(33, 0.2), rs.random_chain(40, 11, 0.5, 0.5),
                                   rs.homogeneous(30)], ids=["cushioned", "random", "homogeneous"])
def test_collide_default_b_is_the_mirror_image_and_a_hard_wall(chain):
    # Equal and opposite speeds: the symmetric collision, each chain at half the closing speed.
    r = rs.collide(chain, velocity=0.5, other_velocity=0.5)
    assert r == rs.collide(chain, chain.reversed(), velocity=0.5, other_velocity=0.5)
    # a's last mass meets the wall: the hard wall of a seen from that end. (The cushioned chain's
    # stiff end: the two solvers agree to 7e-12 there, to 1e-14 on its soft end.)
    wall = rs.hard_wall(chain.reversed())
    assert abs(r.eta - wall.eta) < 2e-11
    assert r.collisions == wall.collisions
    # Only the closing speed matters.
    assert abs(rs.collide(chain).eta - r.eta) < 1e-12


def test_collide_default_b_makes_the_soft_end_hit_for_the_reversed_cushion():
    c = rs.cushioned(33, 0.2)
    assert abs(rs.collide(c.reversed()).eta - rs.hard_wall(c).eta) < 1e-12
