"""A real one-node Slurm (Debian's slurm-wlm: munged, slurmctld, slurmd, started here with a
private configuration and stopped at the end) runs the shipped job scripts: a 3-task job array
(examples/slurm/sweep.sbatch) whose merged stores equal the single-store sweep, and the MPI
variant (examples/slurm/sweep_mpi.sbatch, mpirun inside the allocation)."""
import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXE = str(Path(os.environ.get("RESTITUTION_EXE", ROOT / "build" / "restitution")).resolve())
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch")
missing = [d for d in DAEMONS if shutil.which(d) is None and not Path(f"/usr/sbin/{d}").exists()]
pytestmark = pytest.mark.skipif(bool(missing), reason=f"Slurm is not installed ({missing})")

SPEC = """solver = "hard"
[options]
preset = "random"
n = [20, 30]
seed = "1:30"
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def daemon(*args):
    path = shutil.which(args[0]) or f"/usr/sbin/{args[0]}"
    r = subprocess.run([path, *args[1:]], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, (args, r.stdout, r.stderr)


def kill_pidfile(path):
    try:
        os.kill(int(Path(path).read_text().split()[0]), signal.SIGTERM)
    except (OSError, ValueError):
        pass


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    d = tmp_path_factory.mktemp("slurm")
    for sub in ("state", "spool", "munge"):
        (d / sub).mkdir()
    key = d / "munge" / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o600)
    socket_path = d / "munge" / "munge.socket"
    host = socket.gethostname()
    conf = d / "slurm.conf"
    conf.write_text(f"""ClusterName=restitution-test
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={socket_path}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName={host} CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
    daemon("munged", f"--socket={socket_path}", f"--key-file={key}",
           f"--pid-file={d}/munge/munged.pid", f"--log-file={d}/munge/munged.log",
           f"--seed-file={d}/munge/seed", "--force")
    env = dict(os.environ, SLURM_CONF=str(conf))
    try:
        daemon("slurmctld", "-f", str(conf))
        daemon("slurmd", "-f", str(conf))
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            r = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True,
                               env=env, timeout=30)
            if r.stdout.strip() == "idle":
                break
            time.sleep(0.5)
        else:
            pytest.fail(f"the Slurm node never came up: {r.stdout} {r.stderr} "
                        f"{(d / 'slurmctld.log').read_text()[-2000:]}")
        yield d, env
    finally:
        for pidfile in ("slurmd.pid", "slurmctld.pid", "munge/munged.pid"):
            kill_pidfile(d / pidfile)
        time.sleep(0.5)


def rows(path):
    with sqlite3.connect(path) as db:
        return dict(db.execute("SELECT hash, result FROM results"))


def sbatch(env, *args, cwd):
    r = subprocess.run(["sbatch", "--wait", *map(str, args)], capture_output=True, text=True,
                       env=env, cwd=cwd, timeout=300)
    assert r.returncode == 0, (r.stdout, r.stderr,
                               [p.read_text()[-2000:] for p in Path(cwd).glob("*.out")])
    return r


@pytest.fixture(scope="module")
def single(tmp_path_factory):
    d = tmp_path_factory.mktemp("single")
    (d / "spec.toml").write_text(SPEC)
    r = subprocess.run([EXE, "sweep", str(d / "spec.toml"), "--store", str(d / "all.sqlite")],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return rows(d / "all.sqlite")


def test_a_job_array_and_its_merge_equal_the_single_store(slurm, single, tmp_path):
    _, env = slurm
    (tmp_path / "spec.toml").write_text(SPEC)
    env = dict(env, RESTITUTION=EXE)
    sbatch(env, "--array=0-2", ROOT / "examples/slurm/sweep.sbatch", "spec.toml", "part",
           cwd=tmp_path)
    parts = sorted(tmp_path.glob("part-*.sqlite"))
    assert [p.name for p in parts] == ["part-0.sqlite", "part-1.sqlite", "part-2.sqlite"]
    sizes = [len(rows(p)) for p in parts]
    assert sum(sizes) == 60 and min(sizes) > 0, sizes
    with sqlite3.connect(parts[1]) as db:
        assert dict(db.execute("SELECT key, value FROM meta"))["task"] == "1 of 3"
    r = subprocess.run([EXE, "sweep", "merge", str(tmp_path / "merged.sqlite"), *map(str, parts)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert rows(tmp_path / "merged.sqlite") == single
    # Submitting the array again resumes: every task finds its points done.
    sbatch(env, "--array=0-2", ROOT / "examples/slurm/sweep.sbatch", "spec.toml", "part",
           cwd=tmp_path)
    logs = " ".join(p.read_text() for p in tmp_path.glob("restitution-sweep-*.out"))
    assert logs.count("already stored): 0 done") == 3, logs


@pytest.mark.skipif(shutil.which("mpirun") is None, reason="mpirun (openmpi-bin) is not installed")
def test_the_mpi_job_script(slurm, single, tmp_path):
    _, env = slurm
    (tmp_path / "spec.toml").write_text(SPEC)
    # (Root in this test only: OpenMPI refuses it unless told.)
    env = dict(env, RESTITUTION=EXE, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               MPIRUN="mpirun --oversubscribe")
    sbatch(env, "--ntasks=2", ROOT / "examples/slurm/sweep_mpi.sbatch", "spec.toml", "mpi.sqlite",
           cwd=tmp_path)
    log = next(tmp_path.glob("restitution-sweep-mpi-*.out")).read_text()
    assert "2 MPI ranks" in log, log
    assert rows(tmp_path / "mpi.sqlite") == single
