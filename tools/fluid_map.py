#!/usr/bin/env python3
"""The fluid map: what the SPH term does to a body, over its weight beta and its strength S.

For the wine-glass blob (Table 5-1's weights, alpha = gamma = delta = 1) and the face (Table
5-2's, gamma = 0.005, no gravity), every beta in {0, 0.5, 1, 2, 5} times every fluid strength S
(body.sph.strength, solver/forces/fluid_strength.hpp) over three decades, in both SPH pressure forms
(symmetric, seed_difference):
  - a run at the scene's step (wine glass 3,000 frames = 1.5 s, face 2,000 frames = 1 s):
    undulation, wavelength, roughness, shape change and volume at its end, the cost per frame;
  - the largest stable step: the same cell at 1/2, 1, 2, 4 and 8 times the scene's step for a
    fixed stretch of simulated time (wine glass 0.6 s, through the impact; face 0.5 s); the
    largest factor that runs, with every smaller one, to the end without a blow-up (a
    collapse, below, is no blow-up).
beta = 0 has no fluid, so it is one cell per scene, whatever S and the form.

Writes OUT/fluid_map.csv (one row per cell) and OUT/fluid_map.png (gnuplot), with the sweeps'
own folders under OUT/runs/ (not committed). About 5 minutes on 2 cores (Release build).

  python3 tools/fluid_map.py [--build build/release] [--out results/experiments/fluid_map] [--quick]
"""
import argparse
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

BETAS = ["0.5", "1", "2", "5"]  # and 0, once
STRENGTHS = ["0.01", "0.1", "1", "10"]
FORMS = ["symmetric", "seed_difference"]
FACTORS = [0.5, 1, 2, 4, 8]
# scene: (base step s, map frames, stability stretch s, min_volume of the map runs, of the
# stability runs)
SCENES = {
    "wine_glass": (5e-4, 3000, 0.6, 0.04, 0.04),
    "face": (5e-4, 2000, 0.5, 0.04, 0.2),
}
# min_volume: a body squeezed below that fraction of its rest volume stops its run as
# "collapsed" (the seed's printed form does this). Collapsed, every point is within h of every
# other and one frame costs 40-150 times more. 4 % in the map runs: the blob at beta = 0 dips to
# 8.5 % on impact and recovers. The face never falls below its rest volume unless it collapses,
# so its stability runs stop at 20 %: a collapse counts as no blow-up, up to where it stopped.
COLUMNS = ["scene", "beta", "strength", "k", "pressure_form", "status", "volume_end_rel", "volume_min_rel",
           "shape_change_end", "undulation_end", "undulation_max", "wavelength_end", "roughness_end",
           "ms_per_frame", "max_stable_factor", "max_stable_dt"]


def sweep(softlab, scene, out, sets, fixes, jobs):
    """Runs one softlab sweep; returns its summary rows keyed by (beta, strength, form)."""
    # A folder with a summary is resumed: its complete runs are kept (a rerun after a kill).
    resume = (out / "summary.csv").exists()
    cmd = [softlab, "sweep", scene, "--resume" if resume else "--out", str(out), "--jobs", str(jobs)]
    for key, values in sets:
        cmd += ["--set", key + "=" + ",".join(values)]
    for fix in fixes:
        cmd += ["--fix", fix]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(out / "summary.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    keyed = {}
    for r in rows:
        r["k"] = fluid_k(out, r)
        if r["status"] == "blew_up" and "collapse at frame" in r.get("error", ""):
            r["status"] = "collapsed"
        keyed[(r.get("beta", "0"), r.get("strength", ""), r.get("pressure_form", ""))] = r
    return keyed


def fluid_k(out, row):
    """The gas constant the run used, from its summary JSON (empty without fluid)."""
    summary = out / (Path(row["csv"]).stem + ".summary.json")
    try:
        fluid = json.loads(summary.read_text()).get("fluid") or []
        return "%.6g" % fluid[0]["k"] if fluid else ""
    except (OSError, ValueError, KeyError, IndexError):
        return ""


def cells(quick):
    """(beta, strength, form) of every cell: beta 0 once, then the product."""
    strengths = STRENGTHS[1:3] if quick else STRENGTHS
    out = [("0", "", "")]
    out += [(b, s, f) for b in (BETAS[1:3] if quick else BETAS) for s in strengths for f in FORMS]
    return out, strengths


def map_scene(softlab, scene, out, quick, jobs):
    dt, frames, stretch, map_floor, stable_floor = SCENES[scene]
    if quick:
        frames, stretch = frames // 10, stretch / 4
    todo, strengths = cells(quick)
    betas = sorted({b for b, _, _ in todo if b != "0"}, key=float)
    product = [("beta", betas), ("strength", strengths), ("pressure_form", FORMS)]
    runs = out / "runs" / scene

    def both(sub, fixes):  # the fluid cells and the beta = 0 cell, at one step
        rows = sweep(softlab, scene, runs / sub, product, fixes, jobs)
        rows.update(sweep(softlab, scene, runs / (sub + "_beta0"), [("beta", ["0"])], fixes, jobs))
        return rows

    main = both("main", ["min_volume=%g" % map_floor, "frames=%d" % frames])
    stable = {cell: 0.0 for cell in main}
    broken = set()
    for factor in ([1, 2] if quick else FACTORS):
        step = dt * factor
        rows = both("dt_x%g" % factor, ["min_volume=%g" % stable_floor, "dt=%g" % step,
                                         "frames=%d" % max(1, round(stretch / step))])
        for cell, r in rows.items():
            if cell in broken:
                continue
            if r["status"] in ("completed", "collapsed"):  # a collapse is no numerical blow-up
                stable[cell] = factor
            else:
                broken.add(cell)
    table = []
    for cell, r in sorted(main.items(), key=lambda kv: (float(kv[0][0]), float(kv[0][1] or 0), kv[0][2])):
        done = int(r["frames_done"] or 0)
        table.append({
            "scene": scene, "beta": cell[0], "strength": cell[1], "k": r["k"], "pressure_form": cell[2],
            "status": r["status"], "volume_end_rel": r["volume_end_rel"], "volume_min_rel": r["volume_min_rel"],
            "shape_change_end": r["shape_change_end"], "undulation_end": r["undulation_end"],
            "undulation_max": r["undulation_max"], "wavelength_end": r["wavelength_end"],
            "roughness_end": r["roughness_end"],
            "ms_per_frame": "%.3f" % (1e3 * float(r["wall_seconds"]) / done) if done else "",
            "max_stable_factor": "%g" % stable[cell],
            "max_stable_dt": "%g" % (stable[cell] * dt) if stable[cell] else "< %g" % (0.5 * dt),
        })
    return table


def plot(out):
    script = Path(__file__).resolve().parent / "plots" / "fluid_map.gp"
    subprocess.run(["gnuplot", "-e", "dir='%s'" % out, str(script)], check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--out", default="results/experiments/fluid_map")
    ap.add_argument("--quick", action="store_true", help="a tenth of the frames, fewer cells (the test suite)")
    ap.add_argument("--jobs", type=int, default=0, help="runs at once (0: one per core)")
    ap.add_argument("--scenes", default="wine_glass,face")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args()
    softlab = str(Path(a.build) / "tools" / "softlab" / "softlab")
    if not os.access(softlab, os.X_OK):
        sys.exit("fluid_map: %s is not built" % softlab)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    table = []
    for scene in a.scenes.split(","):
        if scene not in SCENES:
            sys.exit("fluid_map: unknown scene '%s' (expected one of: %s)" % (scene, ", ".join(SCENES)))
        table += map_scene(softlab, scene, out, a.quick, a.jobs)
        print("fluid_map: %s done" % scene, file=sys.stderr)
    with open(out / "fluid_map.csv", "w", newline="") as f:
        f.write("# study: fluid_map (tools/fluid_map.py)\n")
        f.write("# strength: fluid strength S (body.sph.strength); k: the gas constant it gives\n")
        f.write("# max_stable_factor: largest of 0.5,1,2,4,8 x the scene's 0.5 ms step that runs (with every smaller one)"
                " the stability stretch without a blow-up; 0: not even 0.5x\n")
        f.write("# ms_per_frame: at the scene's step, runs side by side one per core\n")
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(table)
    if not a.no_plot:
        plot(out)
    print("fluid_map: %s" % (out / "fluid_map.csv"))


if __name__ == "__main__":
    main()
