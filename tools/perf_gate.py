#!/usr/bin/python3
"""softlab's performance gate: a quick benchmark run judged two ways.

    tools/perf_gate.py [--baseline FILE] [--advisory-baseline] [--update-baseline]
                       [--effect 0.20] [--alpha 0.05] [--repetitions 9] [--min-time 0.05]
    tools/perf_gate.py --counts [...]     the instruction-count gate instead (tools/count_gate.py)

(a) Against the committed baseline (results/baseline/gate.json), with Google Benchmark's
    compare.py (Debian libbenchmark-tools): a benchmark regresses when its median real time is
    more than --effect slower (default 20 %) AND compare.py's Mann-Whitney U test finds the
    difference significant (p < --alpha) over --repetitions runs (9, the test's optimum).
(b) Ratio rules measured within this one run, so a uniformly slow or noisy machine cannot flip
    them: grid >= 10x brute and >= 3x kdtree (2.5x with the scalar kernel, on a machine without
    AVX-512) at 6,000 moving points (2 threads), and 2 threads
    >= 1.5x one thread for grid at 100,000 points. Other load on the machine can only make a
    ratio look worse (a busy core halves the 2-thread speed-up), so a rule that fails is
    measured again, up to --retries times, and the best attempt counts; every attempt is shown.

Wall time on a shared machine moves by ±30 % on unchanged code, so (a) can only advise there;
`--counts` runs the gate that can fail on a baseline: instructions counted under cachegrind, which
repeat exactly (see tools/count_gate.py; the options after --counts are that gate's).

Exit status: 0 pass, 1 a rule or a significant regression failed, 2 the run itself failed.
With --advisory-baseline, baseline regressions are reported but do not fail the gate (for a CI
machine other than the one that made the baseline). --update-baseline stores this run as the
new baseline after it passes the ratio rules.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "build", "release", "bench", "softlab_bench")
COMPARE = "/usr/share/benchmark/compare.py"
GATE_FILTER = ("^neighbors/(brute|grid|kdtree)/points:6000/threads:(1|2)/"
               "|^neighbors/grid/points:100000/threads:(1|2)/"
               "|^solver/default/grid/threads:(1|2)/"
               "|^collision_grid/np_rule/points:7000/")
SCALAR_KDTREE = 2.5  # grid / kdtree required of the scalar kernel: measured 3.02-3.75x in 4 runs on AVX2
RULES = [
    # (description, faster benchmark, slower benchmark, required ratio slower/faster: one number,
    # or one per kernel ISA the benchmark reports in its context, `kernel_isa`)
    ("grid >= 10x brute, 6,000 points, 2 threads", "neighbors/grid/points:6000/threads:2",
     "neighbors/brute/points:6000/threads:2", 10.0),
    # grid's distance kernel has an AVX-512 and a scalar form. On an AVX2 machine it runs the
    # scalar one, and grid/kdtree measured 3.02-3.75x there (6.0x with AVX-512), so 3x would
    # sit in the noise; the scalar build must still keep grid well ahead of the kd-tree.
    ("grid >= %gx kdtree, 6,000 points, 2 threads", "neighbors/grid/points:6000/threads:2",
     "neighbors/kdtree/points:6000/threads:2", {"avx512": 3.0, "scalar": SCALAR_KDTREE}),
    ("grid 2 threads >= 1.5x 1 thread, 100,000 points", "neighbors/grid/points:100000/threads:2",
     "neighbors/grid/points:100000/threads:1", 1.5),
]


def medians(data):
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median":
            out[b["run_name"].replace("/real_time", "")] = b["real_time"]
    return out


def rule_ratios(data):
    m = medians(data)
    isa = data.get("context", {}).get("kernel_isa", "avx512")
    out = []
    for text, fast, slow, need in RULES:
        if isinstance(need, dict):
            need = need.get(isa, need["avx512"])
            text = text % need + " (%s kernel)" % isa
        out.append((text, m[slow] / m[fast] if fast in m and slow in m else None, need))
    return out


def print_rules(ratios, title):
    print("\n" + title)
    print("%-52s %10s %10s  %s" % ("rule", "measured", "required", "result"))
    for text, ratio, need in ratios:
        if ratio is None:
            print("%-52s %10s %9.1fx  MISSING" % (text, "-", need))
        else:
            print("%-52s %9.2fx %9.1fx  %s" % (text, ratio, need, "pass" if ratio >= need else "FAIL"))


def check_rules(data, a):
    best = rule_ratios(data)
    print_rules(best, "In-run ratio rules (medians of this run)")
    for attempt in range(1, a.retries + 1):
        failing = [i for i, (_, r, need) in enumerate(best) if r is None or r < need]
        if not failing:
            break
        names = set()
        for i in failing:
            names.update([RULES[i][1], RULES[i][2]])
        pattern = "|".join("^" + n + "/" for n in sorted(names))
        retry_out = a.out + ".retry%d" % attempt
        cmd = [a.bench, "--benchmark_filter=" + pattern, "--benchmark_repetitions=%d" % a.repetitions,
               "--benchmark_min_time=%g" % a.min_time, "--benchmark_out=" + retry_out,
               "--benchmark_out_format=json", "--benchmark_display_aggregates_only=true"]
        print("\nretry %d of the failing rule(s): %s" % (attempt, " ".join(cmd)), flush=True)
        if subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode != 0:
            break
        with open(retry_out) as f:
            again = rule_ratios(json.load(f))
        print_rules([again[i] for i in failing], "Retry %d" % attempt)
        for i in failing:
            if again[i][1] is not None and (best[i][1] is None or again[i][1] > best[i][1]):
                best[i] = again[i]
    if a.retries:
        print_rules(best, "Ratio rules, best attempt")
    return sum(1 for _, r, need in best if r is None or r < need)


def check_baseline(baseline, current, effect, alpha):
    with tempfile.TemporaryDirectory() as tmp:
        dump = os.path.join(tmp, "compare.json")
        cmd = [sys.executable, COMPARE, "--no-color", "-a", "--alpha", str(alpha), "-d", dump,
               "benchmarks", baseline, current]
        print("\n" + " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
        with open(dump) as f:
            report = json.load(f)
    by_name = {e["name"]: e for e in report}
    rows, regressions = [], 0
    for e in report:
        u = e.get("utest") or {}
        if "time_pvalue" not in u:
            continue
        median = by_name.get(e["name"] + "_median")
        if not median:
            continue
        diff = median["measurements"][0]["time"]
        significant = u["time_pvalue"] < alpha
        slower = diff > effect
        bad = significant and slower
        regressions += 1 if bad else 0
        rows.append((e["name"].replace("/real_time", ""), diff, u["time_pvalue"], bad))
    print("\nAgainst the baseline: median change, U-test p (regression = slower than +%d%% and p < %g)"
          % (round(100 * effect), alpha))
    print("%-52s %9s %8s  %s" % ("benchmark", "change", "p", "result"))
    for name, diff, p, bad in rows:
        print("%-52s %+8.1f%% %8.4f  %s" % (name, 100 * diff, p, "REGRESSED" if bad else "ok"))
    return regressions


def main():
    if "--counts" in sys.argv[1:]:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import count_gate
        return count_gate.main([x for x in sys.argv[1:] if x != "--counts"])
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=BENCH)
    ap.add_argument("--baseline", default=os.path.join(ROOT, "results", "baseline", "gate.json"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "latest", "gate.json"))
    ap.add_argument("--repetitions", type=int, default=9)
    ap.add_argument("--min-time", type=float, default=0.05)
    ap.add_argument("--effect", type=float, default=0.20)
    ap.add_argument("--alpha", type=float, default=0.05)
    ap.add_argument("--advisory-baseline", action="store_true")
    ap.add_argument("--update-baseline", action="store_true")
    ap.add_argument("--retries", type=int, default=2, help="re-measure a failing ratio rule this often")
    a = ap.parse_args()
    if not os.path.exists(a.bench):
        print("perf_gate: %s not found; build first" % a.bench, file=sys.stderr)
        return 2
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    cmd = [a.bench, "--benchmark_filter=" + GATE_FILTER, "--benchmark_repetitions=%d" % a.repetitions,
           "--benchmark_min_time=%g" % a.min_time, "--benchmark_out=" + a.out,
           "--benchmark_out_format=json", "--benchmark_display_aggregates_only=true"]
    print(" ".join(cmd), flush=True)
    if subprocess.run(cmd).returncode != 0:
        print("perf_gate: the benchmark run failed", file=sys.stderr)
        return 2
    with open(a.out) as f:
        current = json.load(f)
    failed = check_rules(current, a)
    regressions = 0
    if os.path.exists(a.baseline) and not a.update_baseline:
        regressions = check_baseline(a.baseline, a.out, a.effect, a.alpha)
    elif not a.update_baseline:
        print("\nno baseline at %s: only the ratio rules were checked" % a.baseline)
    if a.update_baseline and failed == 0:
        os.makedirs(os.path.dirname(a.baseline), exist_ok=True)
        shutil.copyfile(a.out, a.baseline)
        print("\nbaseline updated: %s" % a.baseline)
    print()
    if failed:
        print("perf_gate: FAIL (%d ratio rule(s) broken)" % failed)
        return 1
    if regressions and not a.advisory_baseline:
        print("perf_gate: FAIL (%d significant regression(s) against the baseline)" % regressions)
        return 1
    if regressions:
        print("perf_gate: pass (ratio rules hold; %d baseline regression(s) reported as advisory)" % regressions)
    else:
        print("perf_gate: pass")
    return 0


if __name__ == "__main__":
    sys.exit(main())
