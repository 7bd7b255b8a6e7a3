#!/usr/bin/env python3
"""softlab as an installed package, tried as another project would use it:

  * `cmake --install BUILD --prefix P`, then P moved elsewhere: the installed `softlab` runs the
    default scene to the build tree's state hash, and finds the meshes in the moved prefix (a mesh
    removed from there is missed, by its path there);
  * examples/bring_your_own, its own CMake project, configures against the moved prefix with
    find_package(softlab) and builds its lab (softlab_add_lab) with warnings as errors. Its own
    backend, integrator and force term, registered from its code, join softlab's tables: `my_lab
    list` shows them; `my_lab run default` gives softlab's state hash, also with --backend
    my_grid, runs with its integrator, and its drag term changes the run (not at epsilon = 0); my_lab_tests passes the harness's suites on them, and a pair my_grid is
    made to miss fails the exactness suite on my_grid alone; my_lab_bench times my_grid beside grid;
  * examples/pkg_config_consumer.cpp builds from `pkg-config --cflags --libs softlab` alone;
  * every installed header compiles on its own, warnings as errors (Eigen as a system header).

usage: install_test.py BUILD_DIR SOURCE_DIR WORKDIR
"""
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(*args, env=None, cwd=None, expect=0):
    p = subprocess.run(list(args), capture_output=True, text=True, env=env, cwd=cwd)
    if expect is not None and p.returncode != expect:
        fail(f"{' '.join(args)} exited {p.returncode} (expected {expect}):\n{p.stdout[-1500:]}{p.stderr[-1500:]}")
    return p


def state_hash(text):
    m = re.search(r"state hash: ([0-9a-f]{16})", text)
    if not m:
        fail("no state hash in:\n" + text[-800:])
    return m.group(1)


def main():
    build, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    staged, prefix = os.path.join(work, "staged"), os.path.join(work, "moved", "prefix")
    run("cmake", "--install", build, "--prefix", staged)
    os.makedirs(os.path.dirname(prefix))
    os.rename(staged, prefix)  # nothing may point at where it was installed
    softlab = os.path.join(prefix, "bin", "softlab")
    env = {k: v for k, v in os.environ.items() if not k.startswith("SOFTLAB_")}

    # The installed program, run from elsewhere, with the prefix's data.
    installed = state_hash(run(softlab, "run", "default", "--frames", "5", "--no-csv", env=env, cwd=work).stdout)
    built = state_hash(run(os.path.join(build, "tools", "softlab", "softlab"), "run", "default", "--frames", "5",
                           "--no-csv", env=env, cwd=work).stdout)
    if installed != built:
        fail(f"installed softlab gives state hash {installed}, the build tree {built}")
    run(softlab, "run", "wine_glass", "--frames", "1", "--no-csv", env=env, cwd=work)
    goblet = os.path.join(prefix, "share", "softlab", "meshes", "goblet.obj")
    os.rename(goblet, goblet + ".away")
    p = run(softlab, "run", "wine_glass", "--frames", "1", "--no-csv", env=env, cwd=work, expect=1)
    if os.path.join(prefix, "share", "softlab", "meshes") not in p.stderr:
        fail("with goblet.obj gone from the prefix, the error does not name the prefix's meshes:\n" + p.stderr)
    os.rename(goblet + ".away", goblet)
    print("installed softlab: state hash", installed, "as the build tree's; meshes from the moved prefix")

    # A CMake project of its own, against the moved prefix.
    example = os.path.join(work, "example")
    run("cmake", "-S", os.path.join(source, "examples", "bring_your_own"), "-B", example, "-G", "Ninja",
        "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_CXX_FLAGS=-Wall -Wextra -Werror", "-DCMAKE_PREFIX_PATH=" + prefix,
        env=env)
    run("cmake", "--build", example, env=env)
    lab = os.path.join(example, "my_lab")
    listed = run(lab, "list", env=env).stdout
    for name in ("my_grid", "velocity_verlet", "drag"):
        if not re.search(rf"^\s*{name}\b", listed, re.M):
            fail(f"the example's {name} is not in my_lab list:\n{listed}")
    for settings in ([], ["--backend", "my_grid"]):
        ours = state_hash(run(lab, "run", "default", "--frames", "5", "--no-csv", *settings, env=env, cwd=work).stdout)
        if ours != installed:
            fail(f"my_lab run default {settings} gives state hash {ours}, softlab {installed}")
    verlet = run(lab, "run", "default", "--frames", "5", "--no-csv", "--integrator", "velocity_verlet", env=env,
                 cwd=work).stdout
    if state_hash(verlet) == installed:
        fail("my_lab run --integrator velocity_verlet gives the built-in integrator's state hash:\n" + verlet)
    dragged = [run(lab, "run", "default", "--frames", "5", "--no-csv", "--set", "added_term=drag", "--set",
                   f"epsilon={e}", env=env, cwd=work).stdout for e in (1, 0)]
    if state_hash(dragged[0]) == installed or state_hash(dragged[1]) != installed:
        fail("the example's force term drag does not act with epsilon=1, or acts with epsilon=0")
    run(lab, "run", "wine_glass", "--frames", "1", "--no-csv", env=env, cwd=work)  # a mesh file from the prefix

    # The exported suites on the example's entries (and on grid, beside them), then with a pair
    # my_grid misses: the exactness suite must fail on my_grid and on nothing else.
    tests = os.path.join(example, "my_lab_tests")
    ours = "--gtest_filter=*/my_grid:*/velocity_verlet:*/grid"
    passed = run(tests, ours, env=env).stdout
    counted = re.search(r"\[  PASSED  \] (\d+) tests", passed)
    if not counted or int(counted.group(1)) < 20:
        fail("my_lab_tests ran too few of the harness's tests:\n" + passed[-1500:])
    planted = run(tests, ours, env=dict(env, MY_GRID_PLANT_BUG="1"), expect=1).stdout
    failed = set(re.findall(r"^\[  FAILED  \] (All/[^\s,]+)", planted, re.M))
    if not failed or any(not t.endswith("/my_grid") for t in failed):
        fail("a pair my_grid misses is not caught by the exactness suite alone:\n" + "\n".join(sorted(failed)))
    bench = run(os.path.join(example, "my_lab_bench"), "--benchmark_filter=^neighbors/(grid|my_grid)/points:500/threads:1/",
                "--benchmark_min_time=0.001", env=env).stdout
    for name in ("grid", "my_grid"):
        if not re.search(rf"^neighbors/{name}/points:500/threads:1\b", bench, re.M):
            fail(f"my_lab_bench has no row for {name}:\n" + bench)
    print(f"find_package(softlab), softlab_add_lab: my_lab runs softlab's scenes (state hash {installed}, also on "
          f"my_grid, changed by the drag term); my_lab_tests passes {counted.group(1)} tests and fails {len(failed)} on a missed pair, all my_grid's; "
          "my_lab_bench times my_grid beside grid")

    # One file and pkg-config.
    pc_env = dict(env, PKG_CONFIG_PATH=os.path.join(prefix, "lib", "pkgconfig"))
    flags = run("pkg-config", "--cflags", "--libs", "softlab", env=pc_env).stdout.split()
    binary = os.path.join(work, "pairs")
    run("c++", "-std=c++20", os.path.join(source, "examples", "pkg_config_consumer.cpp"), *flags, "-o", binary)
    print(run(binary).stdout.strip(), "from pkg-config alone")

    # Each header alone.
    cflags = run("pkg-config", "--cflags", "softlab", env=pc_env).stdout.split()
    cflags = ["-isystem" + f[2:] if f.startswith("-I/usr") else f for f in cflags]
    include = os.path.join(prefix, "include", "softlab")
    headers = sorted(os.path.relpath(os.path.join(d, f), include)
                     for d, _, files in os.walk(include) for f in files if f.endswith(".hpp"))

    def compile_alone(header):
        p = subprocess.run(["c++", "-std=c++20", "-fsyntax-only", "-Wall", "-Wextra", "-Werror", *cflags, "-x", "c++",
                            "-"], input=f"#include <{header}>\n", capture_output=True, text=True)
        return header, p.returncode, p.stderr

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        bad = [(h, err) for h, rc, err in pool.map(compile_alone, headers) if rc != 0]
    for h, err in bad:
        print(f"{h} does not compile alone:\n{err[-1200:]}")
    if bad or len(headers) < 50:
        fail(f"{len(bad)} of {len(headers)} installed headers do not compile alone")
    print(f"pass: installed, moved, consumed; {len(headers)} headers compile alone")


if __name__ == "__main__":
    main()
