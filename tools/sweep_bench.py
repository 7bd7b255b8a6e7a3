#!/usr/bin/python3
"""Does MPI cost anything on one machine? A sweep run as 1 rank x 2 jobs against 2 ranks x 1 job.

    tools/sweep_bench.py [--softlab build/release/tools/softlab/softlab] [--out results/latest]
                         [--repetitions 3] [--frames 300]

Series (each repeated, median and min-max of the wall time of the whole command):
  throughput  a 24-run sweep of the space-blob scene (32 blobs, --frames F): runs per second for
              `softlab sweep --jobs 2` and for `mpirun -np 2 softlab sweep --jobs 1`
  overhead    sweeps of 24 and 96 one-frame runs, both ways; the slope (T96 - T24) / 72 is the
              cost of one run, and the MPI slope minus the one-process slope the scheduling and
              transfer cost MPI adds per run (mpirun's start-up cancels in the slope)
Writes OUT/sweep_mpi.csv. mpirun gets --allow-run-as-root --oversubscribe.
"""
import argparse
import csv
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"]
AXES_24 = ["--set", "ks=40,45,50,55,60,65", "--set", "kd=0,0.01,0.02,0.05"]
AXES_96 = ["--set", "ks=40,42,44,46,48,50,52,54,56,58,60,62", "--set", "kd=0,0.01,0.02,0.03,0.04,0.05,0.06,0.07"]


def timed(cmd, repetitions):
    times = []
    for _ in range(repetitions):
        out = tempfile.mkdtemp(prefix="softlab-sweep-bench-")
        start = time.monotonic()
        subprocess.run(cmd + ["--out", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.monotonic() - start)
        shutil.rmtree(out)
    return statistics.median(times), min(times), max(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--softlab", default=os.path.join(ROOT, "build", "release", "tools", "softlab", "softlab"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "latest"))
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--frames", type=int, default=300)
    a = ap.parse_args()
    ways = {"1 rank x 2 jobs": [a.softlab, "sweep", "space_blobs", "--jobs", "2"],
            "2 ranks x 1 job": MPIRUN + [a.softlab, "sweep", "space_blobs", "--jobs", "1"]}
    rows = []
    for way, cmd in ways.items():
        med, lo, hi = timed(cmd + AXES_24 + ["--frames", str(a.frames)], a.repetitions)
        rows.append(["throughput", way, 24, a.frames, "%.3f" % med, "%.3f" % lo, "%.3f" % hi, "%.3f" % (24 / med), ""])
        print("throughput %-16s 24 runs x %d frames: %.2f s (%.2f-%.2f), %.2f runs/s" % (way, a.frames, med, lo, hi,
                                                                                        24 / med), flush=True)
    slopes = {}
    for way, cmd in ways.items():
        t24 = timed(cmd + AXES_24 + ["--frames", "1"], a.repetitions)
        t96 = timed(cmd + AXES_96 + ["--frames", "1"], a.repetitions)
        slopes[way] = (t96[0] - t24[0]) / 72
        for n, t in ((24, t24), (96, t96)):
            rows.append(["overhead", way, n, 1, "%.3f" % t[0], "%.3f" % t[1], "%.3f" % t[2], "%.3f" % (n / t[0]),
                         "%.2f" % (1e3 * slopes[way]) if n == 96 else ""])
        print("overhead   %-16s one-frame runs: 24 in %.2f s, 96 in %.2f s: %.2f ms per run" % (
            way, t24[0], t96[0], 1e3 * slopes[way]), flush=True)
    extra = 1e3 * (slopes["2 ranks x 1 job"] - slopes["1 rank x 2 jobs"])
    print("MPI adds %.2f ms per run" % extra)
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "sweep_mpi.csv")
    with open(path, "w", newline="") as f:
        commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True).stdout.strip()
        f.write("# suite: sweep_mpi\n# softlab_commit: %s\n# cores: %d\n# repetitions: %d\n"
                "# mpi_extra_ms_per_run: %.2f\n" % (commit, os.cpu_count(), a.repetitions, extra))
        w = csv.writer(f)
        w.writerow(["series", "way", "runs", "frames", "s_median", "s_min", "s_max", "runs_per_s", "ms_per_run"])
        w.writerows(rows)
    print("wrote %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
