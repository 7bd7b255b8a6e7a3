#!/usr/bin/python3
"""MPI sweeps: the same results as one process, whatever the rank count, and resumable after a kill.

    sweep_mpi_test.py SOFTLAB WORKDIR

Runs as root too: every mpirun gets --allow-run-as-root --oversubscribe (3 ranks on 2 cores).
1. mpirun -np 2 and -np 3 sweeps write the summary rows and run CSVs of the one-process sweep
   (timing columns aside).
2. One rank killed with SIGKILL part-way ends the job; --resume under mpirun finishes it, equal
   to the uninterrupted sweep. The same for the whole job killed (its process group).
3. A bad --set value is refused once, by rank 0, before any run.
4. `softlab accuracy --quick` on 2 ranks writes the CSV files of one process (timing columns aside).
"""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csv  # noqa: E402
from sweep_kill_test import SWEEP, data_rows, same_results  # noqa: E402

MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]


def rows(path, drop):
    """Every row of a CSV (no # lines), in order, without the columns `drop` says to drop."""
    with open(path, newline="") as f:
        table = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    keep = [k for k, name in enumerate(table[0]) if not drop(name)]
    return [[r[k] for k in keep] for r in table]


def rank_pids(mpirun_pid):
    """PID of each rank started by this mpirun, from the children's environments."""
    out = {}
    for pid in subprocess.run(["pgrep", "-P", str(mpirun_pid)], capture_output=True, text=True).stdout.split():
        try:
            with open("/proc/%s/environ" % pid, "rb") as f:
                env = dict(kv.split(b"=", 1) for kv in f.read().split(b"\0") if b"=" in kv)
            out[int(env[b"OMPI_COMM_WORLD_RANK"])] = int(pid)
        except (OSError, KeyError, ValueError):
            pass
    return out


def killed_then_resumed(softlab, whole, out, what):
    proc = subprocess.Popen([*MPIRUN, "-np", "2", softlab, *SWEEP, "--out", out], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    summary = os.path.join(out, "summary.csv")
    while proc.poll() is None and data_rows(summary) < 2:
        time.sleep(0.005)
    if what == "one rank":
        pids = rank_pids(proc.pid)
        if 1 not in pids:
            print("FAIL: rank 1 not found among mpirun's children")
            return False
        os.kill(pids[1], signal.SIGKILL)
    else:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done = data_rows(summary)
    print("%s killed with %d of 8 runs in summary.csv (mpirun exit %d)" % (what, done, proc.returncode))
    if done >= 8:
        print("FAIL: the sweep ended before the kill; nothing was tested")
        return False
    run = subprocess.run([*MPIRUN, "-np", "2", softlab, *SWEEP, "--resume", out], capture_output=True, text=True)
    if run.returncode != 0 or "kept from the last sweep" not in run.stderr:
        print("FAIL: resume exit %d:\n%s" % (run.returncode, run.stderr))
        return False
    return same_results(whole, out)


def main():
    softlab, work = sys.argv[1], sys.argv[2]
    subprocess.run(["rm", "-rf", work], check=True)
    whole = os.path.join(work, "whole")
    subprocess.run([softlab, *SWEEP, "--out", whole], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ok = True
    for p in (2, 3):
        out = os.path.join(work, "np%d" % p)
        run = subprocess.run([*MPIRUN, "-np", str(p), softlab, *SWEEP, "--out", out], capture_output=True, text=True)
        same = run.returncode == 0 and same_results(whole, out)
        print("mpirun -np %d: %s" % (p, "same as one process" if same else "DIFFERENT (exit %d)" % run.returncode))
        ok &= same
    for what in ("one rank", "whole job"):
        resumed = killed_then_resumed(softlab, whole, os.path.join(work, what.replace(" ", "_")), what)
        print("%s killed, then --resume: %s" % (what, "same as uninterrupted" if resumed else "DIFFERENT"))
        ok &= resumed
    bad = subprocess.run([*MPIRUN, "-np", "3", softlab, "sweep", "default", "--set", "alpha=1,-2", "--frames", "5",
                          "--out", os.path.join(work, "bad")], capture_output=True, text=True)
    once = bad.stderr.count("weights.alpha: must be > 0") == 1 and bad.returncode != 0
    print("a bad --set on 3 ranks: refused %s" % ("once" if once else "WRONGLY:\n" + bad.stderr))
    ok &= once and not os.path.exists(os.path.join(work, "bad", "summary.csv"))
    acc = {}
    for name, prefix in (("one", []), ("two", [*MPIRUN, "-np", "2"])):
        acc[name] = os.path.join(work, "accuracy_" + name)
        subprocess.run([*prefix, softlab, "accuracy", "--quick", "--out", acc[name]], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    timing = lambda c: c.startswith("ms_") or "speedup" in c
    files = sorted(os.listdir(acc["one"]))
    same = files == sorted(os.listdir(acc["two"])) and len(files) >= 5 and all(
        rows(os.path.join(acc["one"], f), timing) == rows(os.path.join(acc["two"], f), timing) for f in files)
    print("accuracy --quick on 2 ranks: %s" % ("same files as one process" if same else "DIFFERENT"))
    ok &= same
    print("pass: MPI sweeps" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
