#!/usr/bin/env python3
"""softlab_costmap --quick: every scheme at every step has a row, and the rows say what the
stability and accuracy maps say (symplectic Euler blows up at 1/60 s on the sphere, the
implicit and large-step schemes run it, a smaller step is closer to the converged run).

usage: cost_map_test.py SOFTLAB_COSTMAP WORKDIR"""
import csv
import os
import subprocess
import sys


def main():
    binary, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    subprocess.run([binary, "--quick", "--out", work], check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(work, "cost_map.csv")) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    by = {(r["engine"], r["case"], r["scheme"], round(float(r["dt"]), 6)): r for r in rows}
    ok = True

    def check(what, cond):
        nonlocal ok
        print(("ok   " if cond else "FAIL ") + what)
        ok &= bool(cond)

    steps = (0.001, round(1 / 60, 6))
    schemes = ("symplectic_euler", "backward_euler", "xpbd_it4", "fast_mass_spring_it4")
    for case in ("sphere_floor", "blob_floor"):
        for s in schemes:
            for dt in steps:
                check("row %s %s dt %g" % (case, s, dt), ("softlab", case, s, dt) in by)
    if not ok:
        return 1
    sphere = lambda s, dt: by[("softlab", "sphere_floor", s, dt)]
    check("symplectic Euler blows up on the sphere at 1/60 s", sphere("symplectic_euler", steps[1])["status"] == "blew_up")
    for s in schemes[1:]:
        r = sphere(s, steps[1])
        check("%s runs the sphere at 1/60 s" % s, r["status"] == "completed")
    be = lambda dt: float(sphere("backward_euler", dt)["err_shape_rms"])
    check("backward Euler's shape error falls with the step (%.3g at 1/60 s, %.3g at 1 ms)" % (be(steps[1]), be(steps[0])),
          be(steps[0]) < be(steps[1]))
    for r in rows:
        if r["status"] == "completed":
            check("%s %s %s dt %s: errors and cost are numbers" % (r["engine"], r["case"], r["scheme"], r["dt"]),
                  all(r[k] != "" for k in ("ms_per_simulated_second", "settled_volume_rel", "err_settled_volume", "err_shape_rms")))
    bullet = [r for r in rows if r["engine"] == "bullet"]
    if bullet:
        check("Bullet's rows cover both steps", len(bullet) == len(steps))
    print("pass: cost map" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
