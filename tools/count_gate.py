#!/usr/bin/python3
"""softlab's instruction-count gate: work counted, not timed, so a noisy machine cannot flip it.

    tools/perf_gate.py --counts [--bin build/counts/bench/softlab_counts] [--out DIR]
                       [--baseline results/baseline/counts.json] [--threshold 0.01]
                       [--workloads REGEX] [--jobs 2] [--update-baseline]
    tools/count_gate.py --compare BASELINE.json CURRENT.json [--threshold 0.01]
    tools/count_gate.py --repeat 3 [--workloads REGEX]    counts of each run, must repeat
    tools/count_gate.py --times 5                         wall time of each workload, no valgrind
    tools/count_gate.py --self-test                       a planted 5 % must fail, equal must pass

Each workload of softlab_counts (bench/count_workloads.cpp) runs as one process under
`valgrind --tool=cachegrind` with fixed simulated caches (so the miss counts do not depend on the
host's caches). The gate records instructions (Ir), D1 misses and last-level (LL) misses, and the
hash of the workload's result, and compares them with the committed baseline. More than
--threshold (1 %) more instructions on any workload fails. The report then names the functions
whose counts moved most. For every line, run the gate on both commits with their own --out and
use `cg_diff OLD/W.cg.out NEW/W.cg.out > d && cg_annotate d`. Misses are reported and never gated,
because they depend on where the allocator puts the data.

softlab_counts must be a portable build (`cmake --preset counts`, -DSOFTLAB_NATIVE=OFF):
Valgrind 3.19 does not decode AVX-512. It runs on one thread.

Exit status: 0 pass, 1 a count regressed (or a repeat differed), 2 the run itself failed.
"""
import argparse
import concurrent.futures
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "counts", "bench", "softlab_counts")
BASELINE = os.path.join(ROOT, "results", "baseline", "counts.json")
# Simulated caches: size,associativity,line. Fixed, so counts match on any host.
CACHES = ["--I1=32768,8,64", "--D1=32768,8,64", "--LL=8388608,16,64"]
# Every workload runs from the repository root with this environment and the binary named
# relative to it, so neither the checkout's path nor the caller's environment (both copied onto
# the client's stack, both walked by the loader and by path code) moves a count.
ENVIRONMENT = {"PATH": "/usr/bin:/bin", "LC_ALL": "C", "SOFTLAB_MESH_DIR": "data/meshes"}
FUNCTION_SHARE = 0.001  # per-function counts kept in the JSON: those >= 0.1 % of the workload


def list_workloads(binary):
    out = subprocess.run([client(binary), "--list"], check=True, capture_output=True, text=True, cwd=ROOT,
                         env=ENVIRONMENT).stdout
    return [line.split("\t")[0] for line in out.splitlines() if line]


def file_name(workload):
    return re.sub(r"[^A-Za-z0-9_.-]", "_", workload)


def parse_cachegrind(path):
    """Totals by event and Ir by function from a cachegrind.out file."""
    events, totals, functions, fn = [], {}, {}, None
    with open(path) as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("fn="):
                fn = line[3:].rstrip("\n")
            elif line.startswith("summary:"):
                totals = dict(zip(events, map(int, line.split()[1:])))
            elif line[:1].isdigit() and fn is not None:
                fields = line.split()
                if len(fields) > 1:
                    functions[fn] = functions.get(fn, 0) + int(fields[1])
    if not totals:
        raise RuntimeError("%s: no summary line (did valgrind finish?)" % path)
    return totals, functions


def client(binary):
    """The binary as the workloads see it: relative to the repository root when inside it."""
    path = os.path.abspath(binary)
    return os.path.relpath(path, ROOT) if path.startswith(ROOT + os.sep) else path


def count_one(binary, workload, out_dir):
    cg = os.path.abspath(os.path.join(out_dir, file_name(workload) + ".cg.out"))
    cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=yes", *CACHES, "--cachegrind-out-file=" + cg,
           client(binary), workload]
    start = time.monotonic()
    run = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=ENVIRONMENT)
    seconds = time.monotonic() - start
    if run.returncode != 0:
        raise RuntimeError("%s failed (exit %d):\n%s" % (" ".join(cmd), run.returncode, run.stderr[-2000:]))
    result_hash = run.stdout.split()[-1]
    totals, functions = parse_cachegrind(cg)
    ir = totals["Ir"]
    kept = {name: n for name, n in functions.items() if n >= FUNCTION_SHARE * ir}
    return {
        "ir": ir,
        "d1_misses": totals["D1mr"] + totals["D1mw"],
        "ll_misses": totals["DLmr"] + totals["DLmw"] + totals["ILmr"],
        "i1_misses": totals["I1mr"],
        "hash": result_hash,
        "valgrind_seconds": round(seconds, 2),
        "functions": dict(sorted(kept.items(), key=lambda kv: -kv[1])),
    }


def count_all(binary, workloads, out_dir, jobs):
    os.makedirs(out_dir, exist_ok=True)
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(count_one, binary, w, out_dir): w for w in workloads}
        for fut in concurrent.futures.as_completed(futures):
            w = futures[fut]
            results[w] = fut.result()
            print("  %-40s %15s Ir  %6.1f s under cachegrind" % (w, "{:,}".format(results[w]["ir"]),
                                                                   results[w]["valgrind_seconds"]), flush=True)
    return {w: results[w] for w in workloads}


def valgrind_version():
    return subprocess.run(["valgrind", "--version"], capture_output=True, text=True).stdout.strip()


def document(workloads):
    sha = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                         text=True).stdout.strip()
    return {"tool": valgrind_version() + " cachegrind " + " ".join(CACHES), "build": "cmake --preset counts "
            "(portable Release, one thread)", "commit": sha, "workloads": workloads}


def short(name, width=100):
    return name if len(name) <= width else name[:width - 3] + "..."


def movers(base, cur, top=5):
    """The functions whose Ir moved most between two workload records, largest change first.
    Each record keeps only functions of at least FUNCTION_SHARE of its Ir, so a function missing
    from one side counts only when the other side's value is far above that side's cut."""
    fb, fc = base.get("functions", {}), cur.get("functions", {})
    cut_b, cut_c = FUNCTION_SHARE * base["ir"], FUNCTION_SHARE * cur["ir"]
    rows = []
    for n in set(fb) | set(fc):
        b, c = fb.get(n), fc.get(n)
        if b is None and c < 10 * cut_b or c is None and b < 10 * cut_c:
            continue  # under the other record's cut: it may not have moved at all
        delta = (c or 0) - (b or 0)
        if delta:
            rows.append((delta, n, b, c))
    rows.sort(key=lambda r: -abs(r[0]))
    return rows[:top]


def fmt(n):
    return "{:,}".format(n) if n is not None else "<0.1%"


def compare(baseline, current, threshold):
    """Prints the comparison; returns the number of failures (regressed or missing workloads)."""
    bw, cw = baseline["workloads"], current["workloads"]
    print("\nInstruction counts against the baseline (commit %s); fail: more than %+.1f%% Ir"
          % (baseline.get("commit", "?"), 100 * threshold))
    print("%-34s %15s %15s %8s %8s %8s  %s" % ("workload", "baseline Ir", "Ir", "change", "D1 miss", "LL miss",
                                               "result"))
    failures, regressed, fell = 0, [], []
    for w in list(bw) + [w for w in cw if w not in bw]:
        if w not in cw:
            print("%-34s %15s %15s %8s %8s %8s  MISSING" % (w, fmt(bw[w]["ir"]), "-", "", "", ""))
            failures += 1
            continue
        if w not in bw:
            print("%-34s %15s %15s %8s %8s %8s  new (no baseline)" % (w, "-", fmt(cw[w]["ir"]), "", "", ""))
            continue
        b, c = bw[w], cw[w]
        change = c["ir"] / b["ir"] - 1
        d1 = c["d1_misses"] / max(b["d1_misses"], 1) - 1
        ll = c["ll_misses"] / max(b["ll_misses"], 1) - 1
        result = "REGRESSED" if change > threshold else "ok"
        if change > threshold:
            failures += 1
            regressed.append(w)
        elif change < -threshold:
            fell.append(w)
        note = "" if b.get("hash") == c.get("hash") else "  (result hash changed)"
        print("%-34s %15s %15s %+7.2f%% %+7.1f%% %+7.1f%%  %s%s" % (w, fmt(b["ir"]), fmt(c["ir"]), 100 * change,
                                                                  100 * d1, 100 * ll, result, note))
    for w in regressed + fell:
        print("\n%s: the functions whose Ir moved most (baseline -> now)" % w)
        for delta, name, b, c in movers(bw[w], cw[w]):
            print("  %+15s  %15s -> %-15s %s" % ("{:,}".format(delta), fmt(b), fmt(c), short(name)))
    if fell:
        print("\n%d workload(s) need %.1f%% fewer instructions: refresh the baseline in the commit that made "
              "them cheaper (--update-baseline), so a later regression to the old count is caught."
              % (len(fell), 100 * threshold))
    return failures


def selected(binary, pattern):
    names = list_workloads(binary)
    chosen = [w for w in names if re.search(pattern, w)] if pattern else names
    if not chosen:
        raise SystemExit("count_gate: no workload matches '%s' (softlab_counts --list)" % pattern)
    return chosen


def repeat_check(a):
    """Runs each chosen workload --repeat times: the result hash must repeat and the Ir within
    --tolerance, 0.1 % (TBB's threads add up to 44,000 instructions of 264 M run to run, 0.017 %,
    ten times below the gate's threshold)."""
    workloads = selected(a.bin, a.workloads)
    runs = []
    for k in range(a.repeat):
        print("run %d of %d" % (k + 1, a.repeat), flush=True)
        runs.append(count_all(a.bin, workloads, os.path.join(a.out, "repeat%d" % k), a.jobs))
    spread = lambda v: (max(v) - min(v)) / max(min(v), 1)
    print("\n%-36s %15s %10s %11s %14s %14s" % ("workload", "Ir min", "Ir max-min", "Ir spread", "D1 miss spread",
                                               "LL miss spread"))
    differ = 0
    for w in workloads:
        ir = [r[w]["ir"] for r in runs]
        d1 = [r[w]["d1_misses"] for r in runs]
        ll = [r[w]["ll_misses"] for r in runs]
        same_result = len({r[w]["hash"] for r in runs}) == 1
        verdict = ("identical" if len(set(ir)) == 1 else "within %g%%" % (100 * a.tolerance)
                   if spread(ir) <= a.tolerance else "DIFFER")
        if not same_result:
            verdict = "DIFFER (result hash)"
        differ += verdict.startswith("DIFFER")
        print("%-36s %15s %10s %10.5f%% %13.3f%% %13.3f%%  %s" % (w, fmt(min(ir)), fmt(max(ir) - min(ir)),
                                                                 100 * spread(ir), 100 * spread(d1), 100 * spread(ll),
                                                                 verdict))
    print("\nrepeat: %s" % ("FAIL (%d workload(s))" % differ if differ else "pass"))
    return 1 if differ else 0


def time_workloads(a):
    """Wall time of each workload run natively (no valgrind), --times runs each: the noise counts avoid."""
    workloads = selected(a.bin, a.workloads)
    print("%-34s %10s %10s %10s %8s" % ("workload", "median s", "min s", "max s", "spread"))
    for w in workloads:
        t = []
        for _ in range(a.times):
            start = time.monotonic()
            subprocess.run([client(a.bin), w], check=True, stdout=subprocess.DEVNULL, cwd=ROOT, env=ENVIRONMENT)
            t.append(time.monotonic() - start)
        print("%-34s %10.4f %10.4f %10.4f %7.1f%%" % (w, statistics.median(t), min(t), max(t),
                                                     100 * (max(t) - min(t)) / min(t)), flush=True)
    return 0


def run_gate(a):
    if not os.path.exists(a.bin):
        print("count_gate: %s not found; build it: cmake --preset counts && cmake --build --preset counts"
              % a.bin, file=sys.stderr)
        return 2
    workloads = selected(a.bin, a.workloads)
    print("counting %d workloads under %s (%d at a time)" % (len(workloads), valgrind_version(), a.jobs), flush=True)
    start = time.monotonic()
    try:
        current = document(count_all(a.bin, workloads, a.out, a.jobs))
    except RuntimeError as e:
        print("count_gate: %s" % e, file=sys.stderr)
        return 2
    print("counted in %.0f s" % (time.monotonic() - start))
    with open(os.path.join(a.out, "counts.json"), "w") as f:
        json.dump(current, f, indent=1)
    if a.update_baseline:
        with open(a.baseline, "w") as f:
            json.dump(current, f, indent=1)
            f.write("\n")
        print("baseline updated: %s" % a.baseline)
        return 0
    if not os.path.exists(a.baseline):
        print("count_gate: no baseline at %s (--update-baseline makes one)" % a.baseline, file=sys.stderr)
        return 2
    with open(a.baseline) as f:
        baseline = json.load(f)
    if a.workloads:  # a subset: compare only what was run
        baseline["workloads"] = {w: r for w, r in baseline["workloads"].items() if w in current["workloads"]}
    failures = compare(baseline, current, a.threshold)
    print("\ncount gate: %s" % ("FAIL (%d workload(s))" % failures if failures else "pass"))
    return 1 if failures else 0


def compare_files(a):
    with open(a.compare[0]) as f:
        baseline = json.load(f)
    with open(a.compare[1]) as f:
        current = json.load(f)
    failures = compare(baseline, current, a.threshold)
    print("\ncount gate: %s" % ("FAIL (%d workload(s))" % failures if failures else "pass"))
    return 1 if failures else 0


def self_test():
    """The gate fails a planted 5 % regression and names its function; equal or +0.5 % pass."""
    def record(ir, hot):
        return {"ir": ir, "d1_misses": 1000, "ll_misses": 100, "i1_misses": 10, "hash": "00ff",
                "functions": {"softlab::hot_loop()": hot, "main": ir - hot}}
    base = {"commit": "base", "workloads": {"a": record(10_000_000, 6_000_000), "b": record(2_000_000, 1_000_000)}}
    cases = [("equal counts", base["workloads"]["a"]["ir"], 0),
             ("+0.5 % (under the threshold)", 10_050_000, 0),
             ("planted +5 %", 10_500_000, 1),
             ("-5 % (cheaper: passes, with a note)", 9_500_000, 0)]
    failed = 0
    with tempfile.TemporaryDirectory() as tmp:
        b_path = os.path.join(tmp, "base.json")
        with open(b_path, "w") as f:
            json.dump(base, f)
        for text, ir, want in cases:
            cur = json.loads(json.dumps(base))
            cur["workloads"]["a"] = record(ir, 6_000_000 + ir - 10_000_000)
            c_path = os.path.join(tmp, "cur.json")
            with open(c_path, "w") as f:
                json.dump(cur, f)
            run = subprocess.run([sys.executable, os.path.abspath(__file__), "--compare", b_path, c_path],
                                 capture_output=True, text=True)
            ok = run.returncode == want
            if ok and ir != 10_000_000:  # a moved count must name the function that moved
                ok = ("softlab::hot_loop()" in run.stdout) == (abs(ir / 10_000_000 - 1) > 0.01)
            print("%-40s exit %d (want %d)  %s" % (text, run.returncode, want, "ok" if ok else "WRONG"))
            if not ok:
                print(run.stdout + run.stderr)
                failed += 1
        missing = json.loads(json.dumps(base))
        del missing["workloads"]["b"]
        c_path = os.path.join(tmp, "missing.json")
        with open(c_path, "w") as f:
            json.dump(missing, f)
        run = subprocess.run([sys.executable, os.path.abspath(__file__), "--compare", b_path, c_path],
                             capture_output=True, text=True)
        ok = run.returncode == 1 and "MISSING" in run.stdout
        print("%-40s exit %d (want 1)  %s" % ("a workload gone from the run", run.returncode, "ok" if ok else "WRONG"))
        failed += 0 if ok else 1
    return 1 if failed else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=BIN, help="the portable softlab_counts")
    ap.add_argument("--baseline", default=BASELINE)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "counts", "gate"),
                    help="folder for counts.json and each workload's cachegrind.out")
    ap.add_argument("--threshold", type=float, default=0.01, help="fail above this relative Ir increase")
    ap.add_argument("--workloads", default="", help="only the workloads matching this regular expression")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="valgrind processes at a time")
    ap.add_argument("--update-baseline", action="store_true", help="store this run as the baseline")
    ap.add_argument("--compare", nargs=2, metavar=("BASELINE", "CURRENT"), help="compare two counts.json files")
    ap.add_argument("--repeat", type=int, default=0, help="run each workload this often; counts must repeat")
    ap.add_argument("--tolerance", type=float, default=1e-3, help="--repeat: largest relative Ir spread allowed")
    ap.add_argument("--times", type=int, default=0, help="time each workload natively this often")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args(argv)
    if a.self_test:
        return self_test()
    if a.compare:
        return compare_files(a)
    if a.repeat:
        return repeat_check(a)
    if a.times:
        return time_workloads(a)
    return run_gate(a)


if __name__ == "__main__":
    sys.exit(main())
