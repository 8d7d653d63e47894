"""A typed use of the Python module, checked by mypy against the generated stubs
(tests/python/test_packaging.py): eta against n for the cushioned chain, with one spectrum
reused, results pickled for a process pool, the arrays read as views, and a small sweep into a
SQLite store read back as numpy arrays."""
import pickle
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

import restitution as rs


def eta_of(n: int) -> float:
    chain = rs.cushioned(n, 0.2)
    spectrum: rs.Spectrum = rs.spectrum(chain)
    result: rs.HardWallResult = rs.hard_wall(chain, spectrum=spectrum)
    return result.eta


def main() -> None:
    sizes = [10, 20, 40]
    with ProcessPoolExecutor(max_workers=2) as pool:
        etas = list(pool.map(eta_of, sizes))
    r = rs.hard_wall(rs.homogeneous(9, 8.0), record=["modes"])
    energies: np.ndarray = r.mode_energies
    copy = pickle.loads(pickle.dumps(r))
    assert copy == r
    print(sizes, [round(e, 6) for e in etas], energies.shape, r.stop_reason)
    with tempfile.TemporaryDirectory() as d:
        spec = {"solver": "hard", "options": {"preset": "random", "n": 20, "seed": "1:20"}}
        store: rs.Store = rs.sweep(spec, store=Path(d) / "s.sqlite", workers=2)
        rows: np.ndarray = store.to_numpy(["eta"])
        print(len(store), round(float(rows["eta"].mean()), 6), store.summary([])["count"][0])


if __name__ == "__main__":
    main()
