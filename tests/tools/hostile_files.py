"""Hostile tests of what softlab writes: targets, links, names, owners and identities."""
import json
import os
import shutil
import signal
import socket
import stat
import subprocess
import time

import hostile_util as u
from hostile_util import TINY, Server, expect, fail, fresh, kind, read, write

# ---- writing ----------------------------------------------------------------------------------

def special_targets(d):
    """A FIFO, and (as root) a character device with /dev/full's numbers, inside the work folder."""
    fifo = os.path.join(d, "fifo.csv")
    os.mkfifo(fifo)
    targets = [fifo]
    if os.geteuid() == 0:
        dev = os.path.join(d, "full.csv")
        os.mknod(dev, 0o600 | stat.S_IFCHR, os.makedev(1, 7))
        targets.append(dev)
    return targets


def case_output_targets():
    d = fresh("targets")
    targets = special_targets(d)
    for t in targets:
        k = kind(t)
        what = "a FIFO" if k == "fifo" else "a character device"
        for args in (["run", "default", "--frames", "2", "--csv", t, "--summary", os.path.join(d, "s.json")],
                     ["run", "default", "--frames", "2", "--csv", os.path.join(d, "a.csv"), "--summary", t],
                     ["run", "default", "--frames", "2", "--no-csv", "--force-budget", t],
                     ["neighbors", u.SOURCE + "/tests/data/points.csv", "--radius", "0.3", "--pairs", t]):
            expect(args, 5, os.path.basename(t), "is " + what, timeout=20)
            if kind(t) != k:
                fail(f"softlab {' '.join(args)}: replaced the {k} {t}")
    frames = os.path.join(d, "frames")
    os.makedirs(frames)
    os.mkfifo(os.path.join(frames, "frame_000000_body0.obj"))
    expect(["run", "default", "--frames", "2", "--no-csv", "--frames-out", frames], 5, "frame_000000_body0.obj",
           "is a FIFO", timeout=20)
    print(f"pass: output_targets: {len(targets)} special files refused as every kind of output, left as they were")


def case_planted_links():
    d = fresh("links")
    victim = write(os.path.join(d, "victim.txt"), "VICTIM\n")
    out = os.path.join(d, "sweep")
    os.makedirs(out)
    os.symlink(victim, os.path.join(out, "run0_alpha-1.csv"))
    expect(["sweep", "default", "--set", "alpha=1,2", "--frames", "5", "--out", out, "--resume", out], 5,
           "run0_alpha-1.csv", "symbolic link")
    for f in os.listdir(out):
        os.remove(os.path.join(out, f))
    os.symlink(victim, os.path.join(out, "summary.csv"))
    expect(["sweep", "default", "--set", "alpha=1,2", "--frames", "5", "--out", out], 5, "summary.csv", "symbolic link")
    os.remove(os.path.join(out, "summary.csv"))
    frames = os.path.join(d, "frames")
    os.makedirs(os.path.join(d, "elsewhere"))
    os.makedirs(frames)
    os.symlink(os.path.join(d, "elsewhere"), os.path.join(frames, "run0_alpha-1"))
    expect(["sweep", "default", "--set", "alpha=1,2", "--frames", "5", "--out", out, "--frames-out", frames], 5,
           "run0_alpha-1", "symbolic link")
    page = os.path.join(d, "page")
    expect(["run", "default", "--frames", "2", "--format", "vtp", "--frames-out", page, "--no-csv"], 0)
    os.symlink(os.path.join(d, "elsewhere"), os.path.join(page, "lib"))
    expect(["view", page], 5, "lib", "symbolic link")
    if read(victim) != "VICTIM\n" or os.listdir(os.path.join(d, "elsewhere")):
        fail("a planted link was written through")
    print("pass: planted_links: links planted as a run file, the summary, a frames folder and a page's lib/ refused")


def case_mpi_scratch():
    mpirun = shutil.which("mpirun")
    if not mpirun:
        print("pass: mpi_scratch: skipped (no mpirun)")
        return
    d = fresh("mpi")
    tmp = os.path.join(d, "tmp")
    os.makedirs(os.path.join(tmp, "softlab-sweep-dead99"))  # a killed rank's leftovers: its lock is free
    write(os.path.join(tmp, "softlab-sweep-dead99", ".softlab.lock"), "1\n")
    env = dict(os.environ, TMPDIR=tmp, ASAN_OPTIONS="detect_leaks=0:abort_on_error=1")
    extra = ["--allow-run-as-root", "--oversubscribe"] if os.geteuid() == 0 else ["--oversubscribe"]
    p = subprocess.run([mpirun, *extra, "-x", "TMPDIR", "-np", "2", u.SOFTLAB, "sweep", "default", "--set", "alpha=1,2,3",
                        "--frames", "5", "--out", os.path.join(d, "out")], capture_output=True, text=True, env=env,
                       timeout=300)
    if p.returncode != 0:
        fail(f"mpirun sweep: exit {p.returncode}: {p.stderr[-800:]}")
    left = os.listdir(tmp)
    if left:
        fail(f"scratch folders left in $TMPDIR after the sweep: {left}")
    print("pass: mpi_scratch: ranks write in private mkdtemp folders, removed; a dead rank's swept")


def case_output_is_input():
    d = fresh("same")
    scene = write(os.path.join(d, "scene.toml"), TINY)
    before = read(scene)
    expect(["run", scene, "--csv", scene], 2, "is also the scene file")
    expect(["run", scene, "--csv", os.path.join(d, "x", "..", "scene.toml")], 2, "is also the scene file")
    mesh_scene = write(os.path.join(d, "mesh.toml"), TINY.replace(
        'mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }',
        'mesh = { file = "tet.obj" }\nweights = { alpha = 1, beta = 0, gamma = 0, delta = 1 }'))
    mesh = write(os.path.join(d, "tet.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n")
    expect(["run", mesh_scene, "--csv", mesh], 2, "is also the mesh of body")
    out = os.path.join(d, "o.csv")
    expect(["run", scene, "--csv", out, "--summary", out], 2, "is also the CSV")
    expect(["run", scene, "--csv", out, "--force-budget", out], 2, "is also the CSV")
    expect(["neighbors", mesh, "--radius", "0.5", "--pairs", mesh], 2, "is also the point file")
    sweep = os.path.join(d, "sweep")
    os.makedirs(sweep)
    inside = write(os.path.join(sweep, "run0_alpha-1.csv"), TINY)
    expect(["sweep", inside, "--set", "alpha=1,2", "--out", sweep], 2, "which is the scene file")
    if read(scene) != before or not read(mesh).startswith("v 0 0 0") or read(inside) != TINY:
        fail("an input was overwritten")
    print("pass: output_is_input: outputs onto the scene, a mesh, each other and a sweep's input refused (exit 2)")


def case_names_are_not_paths():
    d = fresh("names")
    work = os.path.join(d, "cwd")
    os.makedirs(work)
    for name, want in (("../escaped", "_.-escaped.csv"), ("/tmp/softlab-abs-name", "-tmp-softlab-abs-name.csv"),
                       ("", "named_by_file.csv")):
        scene = write(os.path.join(d, "named_by_file.toml"), TINY.replace('name = "tiny"', f'name = "{name}"'))
        expect(["run", scene, "--frames", "2"], 0, cwd=work)
        if not os.path.isfile(os.path.join(work, want)):
            fail(f"scene name {name!r}: no {want} in the working folder ({os.listdir(work)})")
    if os.path.exists(os.path.join(d, "escaped.csv")) or os.path.exists("/tmp/softlab-abs-name.csv"):
        fail("a scene name wrote outside the working folder")
    print("pass: names_are_not_paths: '../x', an absolute name and '' stay in the working folder")


def case_two_sweeps():
    d = fresh("two")
    out = os.path.join(d, "out")
    long_sweep = ["sweep", "default", "--set", "alpha=0.5,0.75,1,1.25", "--frames", "3000", "--jobs", "1"]
    first = subprocess.Popen([u.SOFTLAB, *long_sweep, "--out", out], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.time() + 30
        while not os.path.exists(os.path.join(out, "summary.csv")) and time.time() < deadline:
            time.sleep(0.05)
        expect([*long_sweep, "--out", out], 1, "another sweep or merge is writing there", f"pid {first.pid}")
        expect([*long_sweep, "--resume", out], 1, "another sweep or merge is writing there")
        expect(["sweep", "--merge", out], 1, "another sweep or merge is writing there")
    finally:
        first.send_signal(signal.SIGINT)
        first.wait(timeout=60)
    print("pass: two_sweeps: a second sweep, a resume and a merge on a busy folder refused with the holder's pid")


def case_resume_identity():
    d = fresh("resume")
    scene = write(os.path.join(d, "scene.toml"), TINY)
    out = os.path.join(d, "out")
    expect(["sweep", scene, "--set", "alpha=1,2", "--frames", "10", "--out", out], 0)
    expect(["sweep", scene, "--set", "alpha=1,2", "--frames", "12", "--resume", out], 1, "is of another sweep",
           "# set: frames=10")
    expect(["sweep", scene, "--set", "alpha=1,2", "--frames", "10", "--precision", "float", "--resume", out], 1,
           "# precision: double")
    write(scene, TINY.replace("dt = 0.001", "dt = 0.002"))
    expect(["sweep", scene, "--set", "alpha=1,2", "--frames", "10", "--resume", out], 1, "# inputs:")
    write(scene, TINY)
    expect(["sweep", scene, "--set", "alpha=1,2", "--frames", "10", "--resume", out], 0, "2 kept from the last sweep")
    summary = os.path.join(out, "summary.csv")
    lines = read(summary).splitlines()
    row = lines[-1].split(",", 1)
    with open(summary, "a") as f:
        f.write("7," + row[1] + "\n")
    expect(["sweep", "--merge", out, "--out", os.path.join(d, "merged")], 1, "a row of run 7", "# runs: 2")
    print("pass: resume_identity: another --frames, --precision or scene text is another sweep; a row past # runs refused")


def case_page_reads_its_folder():
    d = fresh("page")
    secret = write(os.path.join(d, "secret.csv"), "SECRET,COLUMNS\n1,2\n")
    page = os.path.join(d, "run", "frames")
    expect(["run", "default", "--frames", "2", "--format", "vtp", "--frames-out", page, "--csv",
            os.path.join(d, "run", "run.csv")], 0)
    meta_file = os.path.join(page, "run.json")
    meta = json.load(open(meta_file))
    said = expect(["view", page], 0)  # the run's own CSV beside the frames folder is a softlab frame CSV
    if '"csv":{"columns"' not in read(os.path.join(page, "data", "run.js")).replace(" ", ""):
        fail(f"the run's own CSV was not embedded: {said}")
    for value in ("../../secret.csv", secret, "/etc/passwd"):
        json.dump(dict(meta, csv=value), open(meta_file, "w"))
        expect(["view", page], 0, "nor a softlab frame CSV")
        js = read(os.path.join(page, "data", "run.js"))
        if "SECRET" in js or "root:" in js:
            fail(f"run.json csv {value!r}: a file outside the folder went into the page")
    for key, value in (("series", "../../../secret.csv"), ("series", "/etc/passwd"), ("colliders_file", "../x.vtp")):
        json.dump(dict(meta, **{key: value}), open(meta_file, "w"))
        expect(["view", page], 1, key, "not a file of the folder")
    json.dump(meta, open(meta_file, "w"))
    pvd = os.path.join(page, "run.pvd")
    write(pvd, read(pvd).replace('file="frame_000000_body0.vtp"', 'file="../../secret.csv"'))
    expect(["view", page], 1, "DataSet file", "not a file of the folder")
    print("pass: page_reads_its_folder: run.json's csv, series and colliders_file and run.pvd's files stay in the folder")
