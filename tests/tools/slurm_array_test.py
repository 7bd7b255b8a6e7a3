#!/usr/bin/python3
"""A real Slurm job array runs a sweep's shards; their merge equals the one-process sweep.

    slurm_array_test.py SOFTLAB WORKDIR

Starts a single-node Slurm inside WORKDIR (munged, slurmctld, slurmd, all as root, on ports
16817/16818), submits `sbatch --array=0-2 --wait` with one `softlab sweep --shard
$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT` per task, merges the shard summaries and compares
the result with the same sweep run in one process (timing columns aside). Stops every daemon it
started. Exit 77 (skipped) when not root or when Slurm or munge is not installed.
"""
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweep_kill_test import same_results  # noqa: E402

SWEEP = ["sweep", "default", "--set", "alpha=0.5,1,2", "--set", "gamma=0,1", "--frames", "100"]


def start_slurm(d):
    host = socket.gethostname().split(".")[0]
    for sub in ("spool", "state", "log", "munge"):
        os.makedirs(os.path.join(d, sub), exist_ok=True)
    key = os.path.join(d, "munge", "munge.key")
    with open(key, "wb") as f:
        f.write(os.urandom(1024))
    os.chmod(os.path.join(d, "munge"), 0o700)
    os.chmod(key, 0o400)
    sock = os.path.join(d, "munge", "munge.socket")
    subprocess.run(["munged", "--key-file=" + key, "--socket=" + sock, "--pid-file=" + os.path.join(d, "munge", "pid"),
                    "--log-file=" + os.path.join(d, "munge", "log"), "--seed-file=" + os.path.join(d, "munge", "seed"),
                    "--force"], check=True)
    conf = os.path.join(d, "slurm.conf")
    with open(conf, "w") as f:
        f.write("""ClusterName=softlab
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={sock}
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmctldPidFile={d}/state/slurmctld.pid
SlurmdPidFile={d}/state/slurmd.pid
SlurmdSpoolDir={d}/spool
StateSaveLocation={d}/state
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName={host} CPUs={cpus} State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
""".format(host=host, sock=sock, d=d, cpus=os.cpu_count()))
    env = dict(os.environ, SLURM_CONF=conf)
    subprocess.run(["slurmctld", "-i"], check=True, env=env)
    subprocess.run(["slurmd"], check=True, env=env)
    for _ in range(100):  # the node registers within a few seconds
        out = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=env).stdout
        if "idle" in out:
            return env
        time.sleep(0.2)
    raise RuntimeError("the Slurm node did not come up: " + out)


def stop_slurm(d):
    """SIGTERM to each daemon, then wait (up to 10 s each) until it has gone, freeing its port."""
    for pid_file in ("state/slurmd.pid", "state/slurmctld.pid", "munge/pid"):
        try:
            with open(os.path.join(d, pid_file)) as f:
                pid = int(f.read().split()[0])
            os.kill(pid, signal.SIGTERM)
            for _ in range(100):
                os.kill(pid, 0)  # raises once the process is gone
                time.sleep(0.1)
        except (OSError, ValueError):
            pass


def main():
    softlab, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    missing = [p for p in ("munged", "slurmctld", "slurmd", "sbatch") if not shutil.which(p)]
    if os.geteuid() != 0 or missing:
        print("skipped: needs root and Slurm (missing: %s)" % (", ".join(missing) or "root"))
        return 77
    shutil.rmtree(work, ignore_errors=True)
    whole, out, d = (os.path.join(work, x) for x in ("whole", "array", "slurm"))
    subprocess.run([softlab, *SWEEP, "--out", whole], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        env = start_slurm(d)
        job = os.path.join(work, "job.sh")
        with open(job, "w") as f:
            f.write("#!/bin/bash\n#SBATCH --array=0-2\n#SBATCH --cpus-per-task=1\n#SBATCH --output=%s/task-%%a.log\n"
                    "%s %s --out %s --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\n"
                    % (work, softlab, " ".join(SWEEP), out))
        run = subprocess.run(["sbatch", "--wait", job], capture_output=True, text=True, env=env, timeout=300)
        print(run.stdout.strip(), run.stderr.strip())
        if run.returncode != 0:
            print("FAIL: the array job failed")
            return 1
    finally:
        stop_slurm(d)
    shards = sorted(f for f in os.listdir(out) if f.startswith("summary.shard-"))
    print("shard summaries:", " ".join(shards))
    subprocess.run([softlab, "sweep", "--merge", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if len(shards) != 3 or not same_results(whole, out):
        print("FAIL: the merged array differs from the one-process sweep")
        return 1
    print("pass: a Slurm array of 3 shards, merged, equals the one-process sweep")
    return 0


if __name__ == "__main__":
    sys.exit(main())
