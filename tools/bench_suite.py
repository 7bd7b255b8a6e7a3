#!/usr/bin/python3
"""Run a softlab benchmark suite and write Google Benchmark's JSON plus CSV in the seed's layout.

    tools/bench_suite.py SUITE [--out DIR] [--bench PATH] [--repetitions N] [--min-time S]
    tools/bench_suite.py SUITE --convert FILE.json [--out DIR]

Suites (each a filter over build/release/bench/softlab_bench):
    fig4-7     neighbour search, 500..6,000 moving points, every backend  -> fig4-7.csv
    scaling    neighbour search to 1,000,000 points, kd-tree leaf sizes,
               random vs Morton-ordered input                              -> neighbors_scaling.csv
    table4-1   the collision grid, 1,000..7,000 points, cell 5..30, NP rule -> table4-1.csv
    solver     solver steps per scene/backend/threads, sphere sizes,
               integrators, the Bullet peer, the no-SPH kernels (and their
               scalar twins) beside the STREAM triad roofline             -> solver.csv
    blobs      space blobs (seed 5.2): ms per frame against the number of
               162-point blobs, 1 and 2 threads; how many fit in 16.6 ms  -> blobs.csv
    all        every suite above

CSV files start with '# key: value' lines recording the context (commit, compiler, flags,
instruction set, cores, date); gnuplot skips them, and so does `grep -v '^#'`.
"""
import argparse
import csv
import datetime
import json
import os
import re
import math
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_BENCH = os.path.join(ROOT, "build", "release", "bench", "softlab_bench")

SUITES = {
    "fig4-7": r"^neighbors/[^/]+/points:([0-9]|[1-5][0-9]|60)00/",
    "scaling": r"^neighbors/[^/]+/points:(20000|100000|1000000)/|^neighbors_kdtree_leaf/|^neighbors_order/",
    "table4-1": r"^collision_grid/",
    "solver": r"^solver/|^solver_size/|^integrator/|^peer/|^kernels/|^kernels_scalar/|^roofline/",
    "blobs": r"^space_blobs/",
}


def params(name):
    """'neighbors/grid/points:6000/threads:2/real_time' -> ('neighbors', ['grid'], {...})."""
    parts = [p for p in name.split("/") if p not in ("real_time", "process_time")]
    fields, plain = {}, []
    for p in parts[1:]:
        if ":" in p:
            k, v = p.split(":", 1)
            fields[k] = v
        else:
            plain.append(p)
    return parts[0], plain, fields


def runs(data):
    """Per benchmark: the median aggregate if there are repetitions, else the single run, with
    ms_min / ms_max over the repetitions (equal to the single run's time without them)."""
    by_name, times = {}, {}
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("run_type") != "aggregate":
            times.setdefault(name, []).append(ms(b))
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        if b.get("run_type") == "aggregate" or name not in by_name:
            by_name[name] = b
    for name, b in by_name.items():
        t = times.get(name, [ms(b)])
        b["ms_min"], b["ms_max"] = min(t), max(t)
    return by_name


def ms(b):
    unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
    return b["real_time"] * unit


def context_lines(data, suite):
    c = data.get("context", {})
    lines = [
        "suite: " + suite,
        "date: " + c.get("date", ""),
        "host: " + c.get("host_name", ""),
        "cores: %s (%s MHz)" % (c.get("num_cpus", ""), c.get("mhz_per_cpu", "")),
        "softlab_commit: " + c.get("softlab_commit", ""),
        "compiler: " + c.get("compiler", ""),
        "cxx_flags: " + c.get("cxx_flags", ""),
        "kernel_isa: " + c.get("kernel_isa", ""),
        "google_benchmark_build: " + c.get("library_build_type", ""),
    ]
    lines += ["%s: %s" % (k, v) for k, v in sorted(data.get("summary", {}).items())]
    return ["# " + line for line in lines]


def write_csv(path, header, rows, data, suite):
    with open(path + ".tmp", "w", newline="") as f:
        for line in context_lines(data, suite):
            f.write(line + "\n")
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(path + ".tmp", path)
    print("wrote", path, "(%d rows)" % len(rows))


def convert(data, suite, out):
    selected = runs(data)
    if suite in ("fig4-7", "scaling"):
        rows = []
        for name, b in sorted(selected.items(), key=lambda kv: kv[0]):
            group, plain, f = params(name)
            if group == "neighbors":
                kind, backend, variant = "backend", plain[0], ""
            elif group == "neighbors_kdtree_leaf":
                kind, backend, variant = "kdtree_leaf", "kdtree", "leaf:" + f["leaf"]
            elif group == "neighbors_order":
                kind, backend, variant = "input_order", plain[0], "order:" + f["order"]
            else:
                continue
            rows.append([int(f["points"]), backend, int(f["threads"]), kind, variant,
                         "%.4g" % b["fps"], "%.6g" % ms(b), "%.6g" % b.get("ms_build", 0),
                         "%.6g" % b.get("ms_query", 0), int(b.get("pairs", 0)),
                         "%.4g" % b.get("mean_neighbors", 0), int(b.get("memory_bytes", 0)),
                         "%.6g" % b["ms_min"], "%.6g" % b["ms_max"]])
        rows.sort(key=lambda r: (r[3], r[1], r[4], r[2], r[0]))
        write_csv(os.path.join(out, "fig4-7.csv" if suite == "fig4-7" else "neighbors_scaling.csv"),
                  ["points", "backend", "threads", "series", "variant", "fps", "ms_per_frame",
                   "ms_build", "ms_query", "pairs", "mean_neighbors", "memory_bytes", "ms_min", "ms_max"],
                  rows, data, suite)
    elif suite == "table4-1":
        rows = []
        for name, b in selected.items():
            group, plain, f = params(name)
            rule = "np_rule" if plain and plain[0] == "np_rule" else "fixed"
            rows.append([int(f["points"]), rule, "%.4g" % b["cell_size"], int(b["cells"]),
                         "%.4g" % b["density"], "%.4g" % b["occupied"], "%.5g" % b["fps"],
                         "%.6g" % ms(b), "%.4g" % b["pairs"]])
        rows.sort(key=lambda r: (r[0], r[1] == "np_rule", float(r[2])))
        best = {}
        for r in rows:
            if r[1] == "fixed":
                best[r[0]] = max(best.get(r[0], 0.0), float(r[6]))
        for r in rows:
            r.append("%.4f" % (float(r[6]) / best[r[0]]) if best.get(r[0]) else "")
        write_csv(os.path.join(out, "table4-1.csv"),
                  ["points", "rule", "cell_size", "cells", "density", "points_per_occupied_cell",
                   "fps", "ms_per_frame", "pairs", "fps_relative_to_best_cell"], rows, data, suite)
    elif suite == "blobs":
        rows = []
        for name, b in selected.items():
            group, plain, f = params(name)
            rows.append([int(f["blobs"]), int(f["threads"]), int(b.get("points", 0)), "%.6g" % ms(b),
                         "%.6g" % b["ms_min"], "%.6g" % b["ms_max"], "%.1f" % b.get("contacts_per_step", 0)])
        rows.sort()
        # Blobs that fit in a 16.6 ms frame (one step per frame, as the seed counts frames):
        # log-log interpolation between the two measured sizes around the budget.
        fits = {}
        for t in sorted({r[1] for r in rows}):
            series = [(r[0], float(r[3])) for r in rows if r[1] == t]
            fit = series[0][0] if series and series[0][1] <= 16.6 else 0
            for (n0, m0), (n1, m1) in zip(series, series[1:]):
                if m0 <= 16.6 < m1:
                    fit = int(math.exp(math.log(n0) + (math.log(16.6) - math.log(m0)) *
                                       (math.log(n1) - math.log(n0)) / (math.log(m1) - math.log(m0))))
                elif m1 <= 16.6:
                    fit = n1
            fits[t] = fit
        for r in rows:
            r.append("yes" if float(r[3]) <= 16.6 else "no")
        data = dict(data, summary={"blobs_in_16.6ms_threads_%d" % t: str(n) for t, n in fits.items()})
        write_csv(os.path.join(out, "blobs.csv"), ["blobs", "threads", "points", "ms_per_frame", "ms_min", "ms_max",
                                                   "contacts_per_step", "fits_16.6ms"],
                  rows, data, suite)
    elif suite == "solver":
        rows = []
        for name, b in sorted(selected.items()):
            group, plain, f = params(name)
            rows.append([group, "/".join(plain), f.get("threads", "1"), f.get("precision", "double"),
                         int(b.get("points", f.get("points", 0))), "%.6g" % ms(b), "%.6g" % b["ms_min"],
                         "%.6g" % b["ms_max"]] +
                        ["%.6g" % b.get(k, 0) for k in ("ms_neighbors", "ms_spring", "ms_sph",
                                                       "ms_pressure", "ms_gravity", "ms_integrate",
                                                       "ms_collide", "ms_check", "GBps", "spring_GBps",
                                                       "pressure_GBps", "integrate_GBps")])
        write_csv(os.path.join(out, "solver.csv"),
                  ["series", "what", "threads", "precision", "points", "ms_per_step", "ms_min", "ms_max",
                   "ms_neighbors",
                   "ms_spring", "ms_sph", "ms_pressure", "ms_gravity", "ms_integrate", "ms_collide",
                   "ms_check", "GBps", "spring_GBps", "pressure_GBps", "integrate_GBps"],
                  rows, data, suite)


def run(suite, out, bench, repetitions, min_time):
    if not os.path.exists(bench):
        sys.exit("bench_suite: %s not found; build first (cmake --build --preset release)" % bench)
    os.makedirs(out, exist_ok=True)
    json_path = os.path.join(out, suite + ".json")
    cmd = [bench, "--benchmark_filter=" + SUITES[suite], "--benchmark_out=" + json_path + ".tmp",
           "--benchmark_out_format=json", "--benchmark_min_time=%g" % min_time]
    if repetitions > 1:
        # Every repetition goes to the JSON (for the min-max), only the aggregates to the screen.
        # Repetitions of all the rows run in a random order, so a slow spell of the machine
        # spreads over every row instead of falling on the few that ran in it.
        cmd += ["--benchmark_repetitions=%d" % repetitions, "--benchmark_display_aggregates_only=true",
                "--benchmark_enable_random_interleaving=true"]
    print("running:", " ".join(cmd), flush=True)
    started = datetime.datetime.now()
    subprocess.run(cmd, check=True)
    os.replace(json_path + ".tmp", json_path)
    print("suite %s took %.0f s" % (suite, (datetime.datetime.now() - started).total_seconds()))
    with open(json_path) as f:
        convert(json.load(f), suite, out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("suite", nargs="?", choices=sorted(SUITES) + ["all"])
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "latest"))
    ap.add_argument("--bench", default=DEFAULT_BENCH)
    ap.add_argument("--repetitions", type=int, default=1)
    ap.add_argument("--min-time", type=float, default=0.2, help="seconds per benchmark (plain seconds)")
    ap.add_argument("--convert", metavar="FILE.json", help="only convert an existing JSON file")
    a = ap.parse_args()
    if a.convert:
        if not a.suite or a.suite == "all":
            sys.exit("bench_suite: --convert needs the suite the JSON came from")
        with open(a.convert) as f:
            convert(json.load(f), a.suite, a.out)
        return
    if not a.suite:
        ap.error("name a suite")
    for s in (sorted(SUITES) if a.suite == "all" else [a.suite]):
        run(s, a.out, a.bench, a.repetitions, a.min_time)


if __name__ == "__main__":
    main()
