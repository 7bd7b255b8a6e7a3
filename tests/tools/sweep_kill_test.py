#!/usr/bin/python3
"""A sweep killed with SIGKILL part-way and resumed ends with the results of an uninterrupted one.

    sweep_kill_test.py SOFTLAB WORKDIR

Runs the same 8-run sweep three times: whole; killed (SIGKILL as soon as two runs have ended, with
their summary rows, the others in flight or not begun); and `--resume` of the killed folder. The
resumed folder's summary rows and run CSVs must equal the whole sweep's, timing columns aside,
and the resume must keep the runs the kill left complete.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time

SWEEP = ["sweep", "default", "--set", "alpha=0.5,1,2,4", "--set", "gamma=0,1", "--frames", "600", "--jobs", "2"]


def table(path, drop):
    """Rows of a CSV (no # lines) without the columns `drop` says to drop, keyed by first field."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    keep = [k for k, name in enumerate(rows[0]) if not drop(name)]
    return {r[0]: [r[k] for k in keep] for r in rows[1:]}


def same_results(whole, other):
    a = table(os.path.join(whole, "summary.csv"), lambda c: c == "wall_seconds")
    b = table(os.path.join(other, "summary.csv"), lambda c: c == "wall_seconds")
    if a != b:
        print("summary rows differ:\n%s\n%s" % (a, b))
        return False
    for name in sorted(os.listdir(whole)):
        if name.endswith(".csv") and name != "summary.csv":
            if table(os.path.join(whole, name), lambda c: c.startswith("ms_")) != \
               table(os.path.join(other, name), lambda c: c.startswith("ms_")):
                print("%s differs" % name)
                return False
    return True


def finished_rows(path):
    """Rows of a summary for runs that ended (`completed` or `blew_up`): the rows --resume keeps.
    An `interrupted` row is a run cut short, which it redoes."""
    try:
        with open(path) as f:
            lines = [line for line in f if not line.startswith("#") and line.endswith("\n")]
    except FileNotFoundError:
        return 0
    if not lines:
        return 0
    status = next(csv.reader(lines[:1])).index("status")
    return sum(1 for r in csv.reader(lines[1:]) if len(r) > status and r[status] != "interrupted")


BLEW_UP = 3  # softlab's exit status when a run blew up


def main():
    softlab, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    whole, killed = os.path.join(work, "whole"), os.path.join(work, "killed")
    # Four of the eight runs blow up (alpha 2 and 4): a finished sweep with such runs exits 3.
    if subprocess.run([softlab, *SWEEP, "--out", whole], stderr=subprocess.DEVNULL).returncode != BLEW_UP:
        print("FAIL: the sweep with runs that blow up did not exit %d" % BLEW_UP)
        return 1

    proc = subprocess.Popen([softlab, *SWEEP, "--out", killed], stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    summary = os.path.join(killed, "summary.csv")
    while proc.poll() is None and finished_rows(summary) < 2:
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = finished_rows(summary)
    print("killed with %d of 8 runs in summary.csv (exit %d)" % (done, proc.returncode))
    if proc.returncode != -signal.SIGKILL or done >= 8:
        print("FAIL: the sweep ended before the kill; nothing was tested")
        return 1

    run = subprocess.run([softlab, *SWEEP, "--resume", killed], capture_output=True, text=True)
    print(run.stderr.splitlines()[0] if run.stderr else "")
    kept = "%d kept from the last sweep" % done
    if run.returncode != BLEW_UP or kept not in run.stderr:
        print("FAIL: resume exit %d, expected '%s' in:\n%s" % (run.returncode, kept, run.stderr))
        return 1
    if not same_results(whole, killed):
        print("FAIL: the resumed sweep differs from the uninterrupted one")
        return 1
    print("pass: the resumed sweep equals the uninterrupted one")
    return 0


if __name__ == "__main__":
    sys.exit(main())
