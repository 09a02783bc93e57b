"""tests/cluster: a one-node SLURM cluster on localhost for the tests that submit jobs.

``slurm_cluster`` (session-scoped) starts munged with its own key and socket, and
slurmctld + slurmd with their own slurm.conf, all in a temporary folder (state, spool and
logs too; proctrack/linuxproc, task/none, no cgroups, no accounting database), waits until
``sinfo`` shows the node idle and tears everything down at the end: the daemons are killed
by the pids they wrote and the folder is removed.  Missing binaries or daemons that do not
come up skip the tests with the reason.  slurmd runs under ``nice``: the jobs inherit it.

Tests marked ``slurm`` need the daemons; a quick run (``tests/run --quick``, which
deselects ``slow``) skips them too.

License: GPL-3.0-or-later
"""
from __future__ import annotations

import os
import secrets
import shutil
import signal
import socket
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

DAEMONS = ("munged", "slurmctld", "slurmd")
CLIENTS = ("sbatch", "squeue", "sinfo", "scancel", "scontrol")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slurm: needs the local SLURM daemons (tests/cluster)")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    expr = config.getoption("markexpr") or ""
    if "not slow" in expr and "slurm" not in expr:
        skip = pytest.mark.skip(reason="needs the SLURM daemons: left out of a quick run")
        for item in items:
            if "slurm" in item.keywords:
                item.add_marker(skip)


@dataclass
class SlurmCluster:
    root: Path
    conf: Path
    env: dict[str, str]          # SLURM_CONF for the clients

    def run(self, *cmd: str, check: bool = True) -> subprocess.CompletedProcess:
        proc = subprocess.run(list(cmd), env={**os.environ, **self.env}, capture_output=True,
                              text=True, timeout=60)
        if check and proc.returncode != 0:
            raise AssertionError(f"{' '.join(cmd)}: {proc.stderr or proc.stdout}")
        return proc

    def jobs(self) -> list[str]:
        out = self.run("squeue", "-h", "-r", "-o", "%i").stdout
        return [line.strip() for line in out.splitlines() if line.strip()]

    def wait_empty(self, timeout: float = 300) -> None:
        t0 = time.monotonic()
        while self.jobs():
            if time.monotonic() - t0 > timeout:
                raise AssertionError(f"jobs still queued after {timeout:.0f} s: {self.jobs()}")
            time.sleep(0.5)


def _binary(name: str) -> str | None:
    return shutil.which(name) or next((str(p) for p in (Path("/usr/sbin") / name,)
                                       if p.exists()), None)


def _free_ports(n: int) -> list[int]:
    socks = [socket.socket() for _ in range(n)]
    for s in socks:
        s.bind(("127.0.0.1", 0))
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def _conf(root: Path, ctld_port: int, d_port: int, user: str) -> str:
    return f"""# vibroBed tests/cluster: one-node SLURM cluster on localhost
ClusterName=vibrobedtest
SlurmctldHost=localhost
SlurmUser={user}
SlurmdUser=root
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={root}/munge/munge.socket,cred_expire=10
# requeued jobs wait cred_expire seconds before they may start again (default 120)
StateSaveLocation={root}/state
SlurmdSpoolDir={root}/spool
SlurmctldPidFile={root}/slurmctld.pid
SlurmdPidFile={root}/slurmd.pid
SlurmctldLogFile={root}/log/slurmctld.log
SlurmdLogFile={root}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=600
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=60 State=UP
"""


def _kill(pidfile: Path) -> None:
    try:
        pid = int(pidfile.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    for _ in range(50):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.1)
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[SlurmCluster]:
    missing = [b for b in (*DAEMONS, *CLIENTS) if _binary(b) is None]
    if missing:
        pytest.skip(f"SLURM test cluster: {', '.join(missing)} not installed (Debian: "
                    "apt-get install slurm-wlm munge, or bin/vibrobed-setup)")
    if os.geteuid() != 0:
        pytest.skip("SLURM test cluster: slurmd must run as root")
    root = tmp_path_factory.mktemp("slurm", numbered=True)
    for sub in ("munge", "state", "spool", "log"):
        (root / sub).mkdir()
    root.chmod(0o755)
    (root / "munge").chmod(0o700)
    key = root / "munge" / "munge.key"
    key.write_bytes(secrets.token_bytes(1024))
    key.chmod(0o400)
    ctld_port, d_port = _free_ports(2)
    conf = root / "slurm.conf"
    conf.write_text(_conf(root, ctld_port, d_port, "root"))
    env = {"SLURM_CONF": str(conf)}
    pidfiles = [root / "slurmd.pid", root / "slurmctld.pid", root / "munge" / "munged.pid"]
    try:
        starts = [
            [_binary("munged"), f"--key-file={key}", f"--socket={root}/munge/munge.socket",
             f"--pid-file={root}/munge/munged.pid", f"--log-file={root}/log/munged.log",
             f"--seed-file={root}/munge/seed", "--force"],
            [_binary("slurmctld"), "-f", str(conf), "-c", "-i"],
            ["nice", "-n", "10", _binary("slurmd"), "-f", str(conf)],
        ]
        for cmd in starts:
            proc = subprocess.run(cmd, env={**os.environ, **env}, capture_output=True,
                                  text=True, timeout=60)
            if proc.returncode != 0:
                logs = "\n".join(p.read_text()[-800:] for p in sorted((root / "log").glob("*")))
                pytest.skip(f"SLURM test cluster: {Path(cmd[0]).name} did not start "
                            f"(exit {proc.returncode}): {(proc.stderr or proc.stdout).strip()}"
                            f"\n{logs}")
        cluster = SlurmCluster(root, conf, env)
        t0 = time.monotonic()
        while True:
            out = cluster.run("sinfo", "-h", "-N", "-o", "%N %t", check=False).stdout.split()
            if out[-1:] == ["idle"]:
                break
            if time.monotonic() - t0 > 60:
                logs = "\n".join(p.read_text()[-1500:] for p in sorted((root / "log").glob("*")))
                pytest.skip(f"SLURM test cluster: the node is not idle after 60 s (sinfo: "
                            f"{' '.join(out)})\n{logs}")
            time.sleep(0.5)
        yield cluster
    finally:
        # cancel what a failed test left and let slurmstepd end its jobs before slurmd goes
        client_env = {**os.environ, **env}
        subprocess.run(["scancel", "--full", "-u", "root"], env=client_env,
                       capture_output=True, timeout=30, check=False)
        t0 = time.monotonic()
        while time.monotonic() - t0 < 30:
            left = subprocess.run(["squeue", "-h", "-o", "%i"], env=client_env, text=True,
                                  capture_output=True, timeout=30, check=False)
            if left.returncode != 0 or not left.stdout.strip():
                break
            time.sleep(0.5)
        for pidfile in pidfiles:
            _kill(pidfile)
        shutil.rmtree(root, ignore_errors=True)
