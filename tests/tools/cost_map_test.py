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
    bad = subprocess.run([binary, "--bogus"], capture_output=True, text=True)
    if bad.returncode != 2 or "usage: softlab_costmap" not in bad.stderr:
        print("FAIL an unknown argument gives the usage and exit code 2 (got %d: %s)" % (bad.returncode, bad.stderr))
        return 1
    blocked = os.path.join(work, "a_file")
    open(blocked, "w").close()
    bad = subprocess.run([binary, "--quick", "--out", os.path.join(blocked, "sub")], capture_output=True, text=True)
    if bad.returncode != 1 or "softlab_costmap:" not in bad.stderr or blocked not in bad.stderr:
        print("FAIL an output folder that cannot be made is named in the error (got %d: %s)" % (bad.returncode, bad.stderr))
        return 1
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

    # tools/cost_front.py names, per case, the cheapest run within the tolerances: the same one
    # this test finds in the rows.
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    front = subprocess.run([sys.executable, os.path.join(root, "tools", "cost_front.py"), "--volume", "0.05", "--shape", "0.5",
                            os.path.join(work, "cost_map.csv")], capture_output=True, text=True)
    check("cost_front.py runs (%s)" % front.stderr.strip(), front.returncode == 0)
    for case in ("sphere_floor", "blob_floor"):
        within = [r for r in rows if r["case"] == case and r["engine"] == "softlab" and r["status"] == "completed"
                  and float(r["err_settled_volume"]) <= 0.05 and float(r["err_shape_rms"]) <= 0.5]
        if within:
            best = min(within, key=lambda r: float(r["ms_per_simulated_second"]))
            line = "- cheapest softlab run within: %s at " % best["scheme"]
            section = front.stdout.split("## " + case)[1].split("## ")[0] if ("## " + case) in front.stdout else ""
            check("cost_front.py names %s's cheapest run within 5 %% volume, 50 %% shape: %s" % (case, best["scheme"]), line in section)
    bad = subprocess.run([sys.executable, os.path.join(root, "tools", "cost_front.py"), os.path.join(work, "missing.csv")],
                         capture_output=True, text=True)
    check("cost_front.py names a missing file", bad.returncode != 0 and "missing.csv" in bad.stderr)

    # tools/plots/cost_map.gp draws the map from the same file.
    plot = subprocess.run(["gnuplot", "-e", "dir='%s'" % work, os.path.join(root, "tools", "plots", "cost_map.gp")],
                          capture_output=True, text=True)
    png = os.path.join(work, "cost_map.png")
    errors = [l for l in plot.stderr.splitlines() if "warning: Skipping data file" not in l]
    check("cost_map.gp draws a PNG %s" % errors, plot.returncode == 0 and os.path.exists(png)
          and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n")
    print("pass: cost map" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
