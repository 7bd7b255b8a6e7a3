#!/usr/bin/python3
"""MPI sweeps: the same results as one process, whatever the rank count, and resumable after a kill.

    sweep_mpi_test.py SOFTLAB WORKDIR

Runs as root too: every mpirun gets --allow-run-as-root --oversubscribe (3 ranks on 2 cores).
1. mpirun -np 2 and -np 3 sweeps write the summary rows and run CSVs of the one-process sweep
   (timing columns aside).
2. One rank killed with SIGKILL part-way (while it holds a run) ends the job; --resume under
   mpirun keeps the runs that ended, redoes the rest, and equals the uninterrupted sweep. The
   same for the whole job killed (mpirun and every rank, each in a process group of its own).
3. A bad --set value is refused once, by rank 0, before any run.
4. `softlab accuracy --quick` on 2 ranks writes the CSV files of one process (timing columns aside).
"""
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csv  # noqa: E402
from sweep_kill_test import BLEW_UP, SWEEP, finished_rows, same_results  # noqa: E402

MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]
# The kills' sweep: every run lasts its 600 frames (SWEEP's α = 2 and 4 blow up within a few
# dozen), so the rank killed holding a run cannot end it first, whatever the machine's speed.
KILL_SWEEP = ["sweep", "default", "--set", "alpha=0.25,0.5,0.75,1", "--set", "gamma=0,1", "--frames", "600", "--jobs", "2"]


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


def rank1_holds_a_run(log):
    """True when rank 0's latest progress line shows rank 1 with a run in flight."""
    try:
        with open(log) as f:
            lines = [line for line in f if " done, " in line and " in flight " in line]
    except FileNotFoundError:
        return False
    return bool(lines) and re.search(r"\br1:( \d+)+", lines[-1]) is not None


def killed_then_resumed(softlab, whole, out, what):
    """Kills one rank (rank 1, while it holds a run, which no other rank will finish) or the
    whole job once two runs have ended; --resume must keep those and finish the sweep."""
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, "..", os.path.basename(out) + ".log")
    with open(log, "w") as err:
        proc = subprocess.Popen([*MPIRUN, "-np", "2", softlab, *KILL_SWEEP, "--out", out], stdout=subprocess.DEVNULL,
                                stderr=err, start_new_session=True)
    summary = os.path.join(out, "summary.csv")
    start = time.monotonic()
    pids = {}  # found before the wait, so that no process listing delays the kill
    while what == "one rank" and proc.poll() is None and 1 not in pids and time.monotonic() - start < 60:
        pids = rank_pids(proc.pid)
        time.sleep(0.005)
    while proc.poll() is None and (finished_rows(summary) < 2 or (what == "one rank" and not rank1_holds_a_run(log))):
        time.sleep(0.005)
    waited = time.monotonic() - start
    if what == "one rank":
        if 1 not in pids:
            print("FAIL: rank 1 not found among mpirun's children")
            return False
        os.kill(pids[1], signal.SIGKILL)
    else:  # mpirun and every rank: the ranks are in process groups of their own, in mpirun's session
        subprocess.run(["pkill", "-KILL", "-s", str(proc.pid)])
    proc.wait()
    while subprocess.run(["pgrep", "-s", str(proc.pid)], capture_output=True).returncode == 0:
        time.sleep(0.01)  # until no rank is left to write another row
    done = finished_rows(summary)
    print("%s killed after %.0f s with %d of 8 runs ended in summary.csv (mpirun exit %d)" %
          (what, waited, done, proc.returncode))
    if done >= 8:
        with open(log) as f:
            print("FAIL: the sweep ended before the kill; nothing was tested. Its log:\n" + f.read())
        return False
    run = subprocess.run([*MPIRUN, "-np", "2", softlab, *KILL_SWEEP, "--resume", out], capture_output=True, text=True)
    if run.returncode != 0 or "%d kept from the last sweep" % done not in run.stderr:
        print("FAIL: resume exit %d, expected %d kept:\n%s" % (run.returncode, done, run.stderr))
        return False
    return same_results(whole, out)


def main():
    softlab, work = sys.argv[1], sys.argv[2]
    subprocess.run(["rm", "-rf", work], check=True)
    whole = os.path.join(work, "whole")
    if subprocess.run([softlab, *SWEEP, "--out", whole], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode != BLEW_UP:
        print("FAIL: the one-process sweep (half its runs blow up) did not exit %d" % BLEW_UP)
        return 1
    ok = True
    for p in (2, 3):
        out = os.path.join(work, "np%d" % p)
        run = subprocess.run([*MPIRUN, "-np", str(p), softlab, *SWEEP, "--out", out], capture_output=True, text=True)
        same = run.returncode == BLEW_UP and same_results(whole, out)
        print("mpirun -np %d: %s" % (p, "same as one process" if same else "DIFFERENT (exit %d)" % run.returncode))
        ok &= same
    whole_kill = os.path.join(work, "whole_kill")
    subprocess.run([softlab, *KILL_SWEEP, "--out", whole_kill], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    for what in ("one rank", "whole job"):
        resumed = killed_then_resumed(softlab, whole_kill, os.path.join(work, what.replace(" ", "_")), what)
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
