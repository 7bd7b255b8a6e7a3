#!/usr/bin/env python3
"""The cost map's answers (softlab_costmap's CSV), as Markdown a person reads and the README
quotes: for each case and each scheme, the cheapest run whose errors against the engine's own
converged run are within the tolerances, and each case's Pareto front.

usage: cost_front.py [--volume 0.02] [--shape 0.05] FILE.csv [FILE.csv ...]

A run is within the tolerances when it completed, its settled-volume error is at most --volume
(relative) and its RMS shape error at most --shape (of the RMS radius). Bullet's rows are
measured against Bullet's own converged run, softlab's against softlab's."""
import argparse
import csv
import sys


def load(path):
    try:
        with open(path) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    except OSError as e:
        sys.exit("cost_front: %s: %s" % (path, e.strerror))
    need = {"engine", "case", "scheme", "dt", "status", "ms_per_simulated_second", "err_settled_volume", "err_shape_rms"}
    if rows and not need <= rows[0].keys():
        sys.exit("cost_front: %s: missing columns %s" % (path, ", ".join(sorted(need - rows[0].keys()))))
    for r in rows:
        for k in ("dt", "ms_per_step", "ms_per_simulated_second", "err_settled_volume", "err_shape_rms", "settled_volume_rel"):
            try:
                r[k] = float(r[k]) if r.get(k) not in (None, "") else None
            except ValueError:
                sys.exit("cost_front: %s: %s of %s %s dt %s is not a number: %r" % (path, k, r["engine"], r["scheme"], r["dt"], r[k]))
    return rows


def fmt(v, digits=3):
    return "—" if v is None else "%.*g" % (digits, v)


def step(dt):
    for n in (30, 60, 120, 240, 480):
        if abs(dt - 1 / n) < 1e-9:
            return "1/%d" % n
    return "%g" % dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--volume", type=float, default=0.02)
    ap.add_argument("--shape", type=float, default=0.05)
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    rows = [r for path in a.files for r in load(path)]
    ok = lambda r: (r["status"] == "completed" and r["err_settled_volume"] is not None and r["err_shape_rms"] is not None
                    and r["err_settled_volume"] <= a.volume and r["err_shape_rms"] <= a.shape)
    for case in dict.fromkeys(r["case"] for r in rows):
        mine = [r for r in rows if r["case"] == case]
        print("## %s: cheapest run within %g %% settled volume and %g %% RMS shape\n" % (case, 100 * a.volume, 100 * a.shape))
        print("| engine | scheme | dt (s) | ms per simulated second | ms per step | V/V0 | volume error | shape error | largest step completed |")
        print("|---|---|---|---|---|---|---|---|---|")
        best = {}
        for key in dict.fromkeys((r["engine"], r["scheme"]) for r in mine):
            runs = [r for r in mine if (r["engine"], r["scheme"]) == key]
            done = [r for r in runs if r["status"] == "completed"]
            largest = max((r["dt"] for r in done), default=None)
            good = sorted((r for r in runs if ok(r)), key=lambda r: r["ms_per_simulated_second"])
            if good:
                r = good[0]
                best[key] = r
                print("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    r["engine"], r["scheme"], step(r["dt"]), fmt(r["ms_per_simulated_second"]), fmt(r["ms_per_step"]),
                    fmt(r["settled_volume_rel"], 4), fmt(r["err_settled_volume"], 2), fmt(r["err_shape_rms"], 2),
                    step(largest) if largest else "—"))
            else:
                print("| %s | %s | none within | | | | | | %s |" % (key[0], key[1], step(largest) if largest else "none"))
        cheapest = {}  # per engine, its cheapest run within
        for (engine, _), r in best.items():
            if engine not in cheapest or r["ms_per_simulated_second"] < cheapest[engine]["ms_per_simulated_second"]:
                cheapest[engine] = r
        if cheapest:
            print()
            for e, r in cheapest.items():
                print("- cheapest %s run within: %s at %s s, %s ms per simulated second" % (
                    e, r["scheme"], step(r["dt"]), fmt(r["ms_per_simulated_second"])))
            if "softlab" in cheapest and "bullet" in cheapest:
                print("- softlab / Bullet: %.3f" % (cheapest["softlab"]["ms_per_simulated_second"] /
                                                  cheapest["bullet"]["ms_per_simulated_second"]))
        front, m = [], float("inf")
        for r in sorted((r for r in mine if r["engine"] == "softlab" and r["status"] == "completed" and r["err_settled_volume"] is not None),
                        key=lambda r: r["ms_per_simulated_second"]):
            if r["err_settled_volume"] < m:
                m = r["err_settled_volume"]
                front.append(r)
        print("\nsoftlab's Pareto front (cost against settled-volume error): " +
              "; ".join("%s %s: %s ms, %s" % (r["scheme"], step(r["dt"]), fmt(r["ms_per_simulated_second"]), fmt(r["err_settled_volume"], 2))
                        for r in front) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
