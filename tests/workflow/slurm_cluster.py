"""A throw-away one-node Slurm cluster on this machine, for the Slurm workflow test.

Everything lives in one folder (``root``): a munge key and a private ``munged``
socket, ``slurm.conf``, the controller's state, the node's spool and the logs.
``slurmctld`` and ``slurmd`` run in the foreground as child processes (as root),
with accounting disabled, so job states come from ``squeue`` alone; ``MinJobAge``
keeps finished jobs visible to it for an hour. Nothing outside ``root`` is touched:
the system's munge and Slurm configuration (if any) stay as they are. Since the
configuration is not in /etc/slurm, ``root/bin/srun`` wraps srun to find it (see
``LocalSlurm._write_srun_wrapper``); ``LocalSlurm.env`` puts that folder first on PATH.

Needs Debian's ``slurm-wlm`` and ``munge`` (``apt-get install -y slurm-wlm munge``)
and root. From a shell::

    python tests/workflow/slurm_cluster.py up /tmp/slurm   # prints the variables to export
    export SLURM_CONF=/tmp/slurm/slurm.conf PATH=/tmp/slurm/bin:$PATH
    sinfo
    python tests/workflow/slurm_cluster.py down /tmp/slurm

In Python, ``with LocalSlurm(root) as cluster:`` and pass ``cluster.env`` to the
commands that talk to it (``sbatch``, ``squeue``, ``snakemake --executor slurm``).
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

#: Debian packages providing the daemons and the client commands.
PACKAGES = ("slurm-wlm", "munge")
#: Programs the cluster needs, all from ``PACKAGES``.
PROGRAMS = ("munged", "slurmctld", "slurmd", "sbatch", "srun", "squeue", "scontrol", "sinfo")
#: Name of the one partition.
PARTITION = "debug"
#: Name of the one node (``slurmd -N``): independent of the machine's host name.
NODE = "localhost"
#: Seconds a finished job stays known to slurmctld, hence to ``squeue`` [s].
MIN_JOB_AGE = 3600


def missing_programs() -> list[str]:
    """Programs of ``PROGRAMS`` not on ``PATH`` (nor in /usr/sbin)."""
    path = os.environ.get("PATH", "") + os.pathsep + "/usr/sbin:/sbin"
    return [p for p in PROGRAMS if shutil.which(p, path=path) is None]


def install_packages(timeout: float = 900) -> str | None:
    """Install ``PACKAGES`` with apt-get if a program is missing.

    Returns
    -------
    str or None
        None when every program is there (afterwards); otherwise why not, for a skip.
    """
    if not missing_programs():
        return None
    if os.geteuid() != 0:
        return "not root: cannot install " + " ".join(PACKAGES)
    if shutil.which("apt-get") is None:
        return "no apt-get: cannot install " + " ".join(PACKAGES)
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", *PACKAGES]):
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return f"{' '.join(cmd)} failed: {exc}"
        if proc.returncode != 0:
            return f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr[-2000:]}"
    missing = missing_programs()
    return f"still missing after apt-get install: {missing}" if missing else None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _memory_mb() -> int:
    """Memory to declare for the node [MB]: 80 % of MemTotal (slurmd refuses more)."""
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(int(line.split()[1]) / 1024 * 0.8)
    return 1024


def _program(name: str) -> str:
    path = os.environ.get("PATH", "") + os.pathsep + "/usr/sbin:/sbin"
    found = shutil.which(name, path=path)
    if found is None:
        raise FileNotFoundError(name)
    return found


class LocalSlurm:
    """One-node Slurm cluster (controller and node on localhost) in the folder ``root``.

    Parameters
    ----------
    root
        Folder holding every file of the cluster (created if needed).
    cpus
        CPUs the node declares [-].
    """

    def __init__(self, root: Path | str, cpus: int = 2) -> None:
        self.root = Path(root).resolve()
        self.cpus = cpus
        self.conf = self.root / "slurm.conf"
        self.munge_socket = self.root / "munge" / "munge.socket"
        self.bin = self.root / "bin"
        self.cluster_name = "slipgait"
        self._procs: dict[str, subprocess.Popen] = {}

    @property
    def env(self) -> dict[str, str]:
        """Environment for commands talking to this cluster (``SLURM_CONF`` set)."""
        path = os.pathsep.join([str(self.bin), os.environ.get("PATH", ""), "/usr/sbin:/sbin"])
        return {**os.environ, "SLURM_CONF": str(self.conf), "PATH": path}

    # --- configuration -------------------------------------------------------------

    def write_config(self) -> Path:
        """Write ``slurm.conf`` (and the munge key) into ``root``; return the conf path."""
        for sub in ("munge", "state", "spool", "log", "bin"):
            (self.root / sub).mkdir(parents=True, exist_ok=True)
        self._write_srun_wrapper()
        os.chmod(self.root / "munge", 0o700)
        key = self.root / "munge" / "munge.key"
        if not key.exists():
            key.write_bytes(os.urandom(1024))
            os.chmod(key, 0o400)
        r = self.root
        lines = [
            f"ClusterName={self.cluster_name}",
            f"SlurmctldHost={NODE}",
            f"SlurmctldPort={_free_port()}",
            f"SlurmdPort={_free_port()}",
            "SlurmUser=root",
            "SlurmdUser=root",
            "AuthType=auth/munge",
            "CredType=cred/munge",
            # the private munged of this cluster, not the system's
            f"AuthInfo=socket={self.munge_socket}",
            f"StateSaveLocation={r / 'state'}",
            f"SlurmdSpoolDir={r / 'spool'}",
            f"SlurmctldPidFile={r / 'slurmctld.pid'}",
            f"SlurmdPidFile={r / 'slurmd.pid'}",
            f"SlurmctldLogFile={r / 'log' / 'slurmctld.log'}",
            f"SlurmdLogFile={r / 'log' / 'slurmd.log'}",
            "SlurmctldDebug=info",
            "SlurmdDebug=info",
            # no cgroups (containers rarely allow them) and no accounting daemon
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none",
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_Core",
            "SchedulerType=sched/backfill",
            "MpiDefault=none",
            "ReturnToService=2",
            # finished jobs stay visible to squeue, which then reports their final state
            f"MinJobAge={MIN_JOB_AGE}",
            "InactiveLimit=0",
            "KillWait=5",
            "Waittime=0",
            f"NodeName={NODE} NodeAddr=127.0.0.1 CPUs={self.cpus} "
            f"RealMemory={_memory_mb()} State=UNKNOWN",
            f"PartitionName={PARTITION} Nodes={NODE} Default=YES MaxTime=INFINITE State=UP",
        ]
        self.conf.write_text("\n".join(lines) + "\n")
        return self.conf

    def _write_srun_wrapper(self) -> None:
        # Inside a job, the plugin's job step drops every SLURM_* variable but a few
        # before it calls srun, SLURM_CONF too: on a real cluster srun then reads
        # /etc/slurm/slurm.conf. This cluster's configuration lives in ``root``, so
        # an srun first on PATH puts SLURM_CONF back (PATH reaches jobs: --export=ALL).
        wrapper = self.bin / "srun"
        wrapper.write_text(
            f"#!/bin/sh\nSLURM_CONF='{self.conf}' exec '{_program('srun')}' \"$@\"\n"
        )
        wrapper.chmod(0o755)

    # --- daemons -------------------------------------------------------------------

    def _spawn(self, name: str, cmd: list[str]) -> None:
        log = open(self.root / "log" / f"{name}.out", "ab")  # noqa: SIM115 (lives with the daemon)
        self._procs[name] = subprocess.Popen(
            cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env, start_new_session=True
        )
        (self.root / f"{name}.daemon-pid").write_text(str(self._procs[name].pid))

    def start(self, timeout: float = 60) -> LocalSlurm:
        """Write the configuration, start munged, slurmctld and slurmd; wait until idle.

        Raises
        ------
        RuntimeError
            If a daemon exits or the node does not come up within ``timeout`` [s].
        """
        self.write_config()
        m = self.root / "munge"
        self._spawn(
            "munged",
            [
                _program("munged"),
                "--foreground",
                "--force",
                f"--socket={self.munge_socket}",
                f"--key-file={m / 'munge.key'}",
                f"--pid-file={m / 'munged.pid'}",
                f"--log-file={self.root / 'log' / 'munged.log'}",
                f"--seed-file={m / 'munged.seed'}",
            ],
        )
        self._wait(lambda: self.munge_socket.exists(), timeout, "munged socket")
        conf = str(self.conf)
        self._spawn("slurmctld", [_program("slurmctld"), "-D", "-c", "-i", "-f", conf])
        self._wait(lambda: self._query(["scontrol", "ping"]).returncode == 0, timeout, "slurmctld")
        self._spawn("slurmd", [_program("slurmd"), "-D", "-N", NODE, "-f", conf])
        self._wait(self._node_ready, timeout, f"node {NODE} idle")
        return self

    def _query(self, cmd: list[str]) -> subprocess.CompletedProcess:
        return subprocess.run(cmd, capture_output=True, text=True, env=self.env, timeout=30)

    def _node_ready(self) -> bool:
        proc = self._query(["sinfo", "--noheader", "--nodes", NODE, "--format=%T"])
        return proc.returncode == 0 and proc.stdout.strip().rstrip("*") in ("idle", "mixed")

    def _wait(self, ready, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for name, proc in self._procs.items():
                if proc.poll() is not None:
                    raise RuntimeError(
                        f"{name} exited ({proc.returncode}) while waiting for {what}:\n"
                        + self.logs()
                    )
            if ready():
                return
            time.sleep(0.5)
        raise RuntimeError(f"timed out after {timeout} s waiting for {what}:\n" + self.logs())

    def logs(self, tail: int = 3000) -> str:
        """The end of every daemon log, for error messages."""
        parts = []
        for path in sorted((self.root / "log").glob("*")):
            parts.append(f"--- {path.name} ---\n{path.read_text(errors='replace')[-tail:]}")
        return "\n".join(parts)

    def stop(self) -> None:
        """Cancel this cluster's jobs, then stop slurmd, slurmctld and munged."""
        if self.conf.exists():
            try:
                self._query(["scancel", "--user", str(os.geteuid())])
                time.sleep(1)
            except (OSError, subprocess.TimeoutExpired):
                pass  # the controller is already gone
        for name in ("slurmd", "slurmctld", "munged"):
            proc = self._procs.pop(name, None)
            if proc is None:
                _stop_pid_file(self.root / f"{name}.daemon-pid")
                continue
            if proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
            (self.root / f"{name}.daemon-pid").unlink(missing_ok=True)

    def __enter__(self) -> LocalSlurm:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


def _stop_pid_file(path: Path) -> None:
    """Stop a daemon started by an earlier ``up`` (its pid recorded in ``path``)."""
    if not path.exists():
        return
    pid = int(path.read_text())
    try:
        os.kill(pid, signal.SIGTERM)
        for _ in range(40):
            os.kill(pid, 0)
            time.sleep(0.5)
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    path.unlink(missing_ok=True)


def main(argv: list[str]) -> int:
    """``up ROOT`` / ``down ROOT`` from a shell (see the module docstring)."""
    if len(argv) != 2 or argv[0] not in ("up", "down"):
        print(__doc__)
        return 2
    cluster = LocalSlurm(argv[1])
    if argv[0] == "down":
        cluster.stop()
        return 0
    reason = install_packages()
    if reason:
        print(reason, file=sys.stderr)
        return 1
    cluster.start()
    # leave the daemons running: forget the Popen objects without stopping them
    cluster._procs.clear()
    print(f"export SLURM_CONF={cluster.conf} PATH={cluster.bin}:$PATH")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
