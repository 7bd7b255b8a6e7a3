"""Hostile tests of what softlab reads and computes: inputs, limits, numbers, statuses, messages."""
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

# ---- reading ----------------------------------------------------------------------------------

def case_inputs_devices():
    d = fresh("inputs")
    fifo = os.path.join(d, "scene.toml")
    os.mkfifo(fifo)
    expect(["run", "/dev/zero"], 1, "/dev/zero: is a character device", timeout=10)
    expect(["run", fifo], 1, "is a FIFO", timeout=10)
    os.symlink("/dev/zero", os.path.join(d, "zero.obj"))
    scene = write(os.path.join(d, "mesh.toml"), TINY.replace(
        'mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }', 'mesh = { file = "zero.obj" }'))
    expect(["run", scene], 1, "zero.obj: is a character device", timeout=10)
    expect(["neighbors", fifo, "--radius", "1"], 1, "is a FIFO", timeout=10)
    page = os.path.join(d, "page")
    expect(["run", "default", "--frames", "2", "--format", "vtp", "--frames-out", page, "--no-csv"], 0)
    os.remove(os.path.join(page, "frame_000000_body0.vtp"))
    os.symlink("/dev/zero", os.path.join(page, "frame_000000_body0.vtp"))
    expect(["view", page], 1, "frame_000000_body0.vtp: is a symbolic link", timeout=10)
    big = write(os.path.join(d, "big.toml"), TINY + "#" * 5000 + "\n")
    expect(["run", big, "--limit", "input_bytes=4096"], 1, "over the limit", "input_bytes", timeout=10)
    print("pass: inputs_devices: /dev/zero, a FIFO and links to them refused as scene, mesh, points and frame; size limit")


def case_deep_keys():
    d = fresh("deep")
    key = "a" + ".a" * 30000
    scene = write(os.path.join(d, "deep.toml"), "[" + key + "]\nx = 1\n" + TINY)
    expect(["run", scene], 1, "deep.toml:1:", "nest")
    arrays = write(os.path.join(d, "arrays.toml"), "x = " + "[" * 100000 + "\n")
    expect(["run", arrays], 1, "arrays.toml:1:", "nest")
    expect(["run", "default", "--set", key + "=1"], 2, "components")
    expect(["sweep", "default", "--set", key + "=1,2"], 2, "components")
    print("pass: deep_keys: a 30,000-component table name, 100,000 nested arrays and --set paths refused, no crash")


def case_disk_full():
    d = fresh("full")
    out = os.path.join(d, "sweep")
    said = expect(["sweep", "default", "--set", "alpha=1,2,3,4", "--frames", "400", "--jobs", "2", "--out", out], 5,
                  "I/O error", "write failed", limit_file_bytes=48 * 1024)
    expect(["run", "default", "--frames", "400", "--csv", os.path.join(d, "run.csv")], 5, "run.csv: write failed",
           limit_file_bytes=48 * 1024)
    left = [f for f in os.listdir(out) if f.startswith(".softlab-") and f.endswith(".tmp")]
    if left:
        fail(f"temporary files left: {left}")
    print("pass: disk_full: a sweep worker's full disk ends the sweep with exit 5 and the file named;", said.count("\n"), "lines")


def case_limits():
    d = fresh("caps")
    axes = []
    for k in ("alpha", "beta", "gamma", "delta", "ks", "kd", "mass", "h", "k", "mu"):
        axes += ["--set", k + "=" + ",".join(str(1 + v) for v in range(8))]
    t0 = time.time()
    expect(["sweep", "default", *axes], 1, "over the limit", "--limit runs=N", timeout=20)
    copies = write(os.path.join(d, "copies.toml"), TINY.replace("[[body]]", "[[body]]\ncopies = [1000, 1000, 1000]"))
    expect(["run", copies], 1, "copies", "bodies", timeout=20)
    points = write(os.path.join(d, "points.toml"), TINY.replace("subdivisions = 1", "subdivisions = 16"))
    expect(["run", points], 1, "--limit points=N", timeout=20)
    expect(["run", points, "--limit", "points=1e12", "--limit", "bodies=2", "--frames", "0", "--no-csv",
            "--limit", "bogus=1"], 2, "--limit bogus=1")
    if time.time() - t0 > 20:
        fail("the limits were checked only after minutes of work")
    # A page of 200,000 frames is thinned to the page limit, and says so.
    page = os.path.join(d, "page")
    expect(["run", TINY_FILE(d), "--frames", "1", "--format", "vtp", "--frames-out", page, "--no-csv"], 0)
    entries = "".join(f'    <DataSet timestep="{k}" group="" part="0" file="frame_000000_body0.vtp"/>\n'
                      for k in range(200000))
    write(os.path.join(page, "run.pvd"), '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
          "  <Collection>\n" + entries + "  </Collection>\n</VTKFile>\n")
    said = expect(["view", page], 0, "do not fit the page", "every 10-th frame", timeout=120)
    if os.path.getsize(os.path.join(page, "data", "run.js")) > 600e6:
        fail("the page is over its limit")
    print("pass: limits: 1e9 runs, 1e9 bodies, 1e10 points refused at once; a 200,000-frame page thinned:",
          said.strip().splitlines()[-1])


def TINY_FILE(d):
    return write(os.path.join(d, "tiny.toml"), TINY)


# ---- numbers ----------------------------------------------------------------------------------

def case_numbers():
    d = fresh("numbers")
    far = write(os.path.join(d, "far.toml"), TINY + "point = [1e300, 0, 0]\n")
    expect(["run", far], 1, "collider[0].point", "within")
    normal = write(os.path.join(d, "normal.toml"), TINY + "normal = [1e300, 1e300, 1e300]\n")
    expect(["run", normal], 1, "collider[0].normal")
    expect(["run", "default", "--set", "contact_distance=1e300"], 1, "contact_distance", "within")
    two = write(os.path.join(d, "two.toml"), TINY.replace("frames = 20", "frames = 20\ncontact_distance = 0.01") +
                '[[body]]\nname = "twin"\nmesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }\n'
                'translate = [0, 0.3, 0]\n')
    expect(["run", two], 1, "start in contact", "'twin'")
    pts = os.path.join(d, "pts.csv")
    with open(pts, "w") as f:
        for i in range(400):
            f.write(f"{(i * 37 % 101) * 0.01},{(i * 53 % 97) * 0.01},{(i * 71 % 89) * 0.01}\n")
    said = expect(["neighbors", pts, "--radius", "1e9", "--backend", "all"], 0)
    if " NO" in said or said.count(" 79800 ") < 7:
        fail(f"a backend missed pairs at radius 1e9:\n{said}")
    print("pass: numbers: a collider at 1e300, an overflowing normal, contact_distance 1e300, coincident bodies refused;"
          " every backend finds all 79,800 pairs at radius 1e9")


# ---- exit statuses and messages -----------------------------------------------------------------

def case_exit_codes():
    d = fresh("codes")
    expect(["run", "--no-such-option"], 2)
    expect(["run", "default", "--frames", "-1"], 2)
    expect(["run", "default", "--backend", "nope"], 1, "simulation.backend", "backend 'nope'", "(with backend=nope)")
    expect(["frobnicate"], 2)
    expect([], 2)
    expect(["sweep", "default", "--set", "alpha=1", "--shard", "1/1"], 2, "--shard")
    expect(["run", u.SOURCE + "/tests/data/bad_alpha.toml"], 1, "bad_alpha.toml:")
    boom = write(os.path.join(d, "boom.toml"), TINY.replace("dt = 0.001", "dt = 0.5"))
    expect(["run", boom, "--csv", os.path.join(d, "boom.csv")], 3, "simulation stopped")
    if len(read(os.path.join(d, "boom.csv")).splitlines()) < 2:
        fail("the rows before the blow-up were not kept")
    expect(["sweep", boom, "--set", "alpha=1,2", "--out", os.path.join(d, "boom")], 3, "2 of 2 run(s) blew up")
    expect(["run", "default", "--frames", "2", "--csv", "/proc/no/such.csv"], 5, "I/O error")
    for sig, status in ((signal.SIGHUP, 129), (signal.SIGTERM, 143), (signal.SIGINT, 130)):
        summary = os.path.join(d, f"sig{sig}.json")
        p = subprocess.Popen([u.SOFTLAB, "run", "default", "--frames", "100000", "--csv", os.path.join(d, "sig.csv"),
                              "--summary", summary], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.5)
        p.send_signal(sig)
        if p.wait(timeout=30) != status or '"status": "interrupted"' not in read(summary):
            fail(f"signal {sig}: exit {p.returncode}, summary {read(summary)[:200]}")
    # SIGPIPE: the reader of stdout goes away.
    p = subprocess.Popen([u.SOFTLAB, "run", "default", "--frames", "100000", "--csv", os.path.join(d, "pipe.csv"),
                          "--summary", os.path.join(d, "pipe.json")], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    p.stdout.close()
    time.sleep(1.0)
    p.send_signal(signal.SIGPIPE)
    if p.wait(timeout=30) != 141 or '"status": "interrupted"' not in read(os.path.join(d, "pipe.json")):
        fail(f"SIGPIPE: exit {p.returncode}")
    render = os.path.join(os.path.dirname(u.SOFTLAB), "..", "render", "softlab-render")
    if os.path.exists(render):
        mesh = write(os.path.join(d, "tet.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n")
        for args, status in (([mesh, "--out", "/proc/no/x.png"], 5), (["--bogus"], 2), ([os.path.join(d, "none.obj")], 1)):
            p = subprocess.run([render, *args], capture_output=True, text=True)
            if p.returncode != status:
                fail(f"softlab-render {args}: exit {p.returncode}, expected {status}: {p.stderr}")
    print("pass: exit_codes: usage 2, bad input 1, blow-up 3 (a sweep too), I/O 5, SIGHUP/SIGTERM/SIGINT/SIGPIPE "
          "128+N with the summary interrupted; softlab-render the same")


def case_messages():
    d = fresh("messages")
    tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    for name, faces, text in (("dup.obj", "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\nf 1 4 3\n", "repeats the corners"),
                              ("flip.obj", "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 3 4\n", "wound against their neighbours")):
        write(os.path.join(d, name), tet + faces)
        scene = write(os.path.join(d, name + ".toml"), TINY.replace(
            'mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }', f'mesh = {{ file = "{name}" }}'))
        expect(["run", scene], 1, name, text)
    write(os.path.join(d, "flat.obj"), "v 0 0 0\nv 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n")
    scene = write(os.path.join(d, "flat.toml"), TINY.replace(
        'mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }',
        'mesh = { file = "flat.obj" }\nweights = { alpha = 1, beta = 0, gamma = 1, delta = 1 }\npressure = { N = 1.0 }'))
    expect(["run", scene], 1, "flat.obj", "coincide", "not welded")
    missing = write(os.path.join(d, "missing.toml"), TINY.replace(
        'mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }', 'mesh = { file = "nowhere.obj" }'))
    said = expect(["run", missing], 1, "nowhere.obj", "not found", "beside the scene")
    if "looked in  and" in said:
        fail(f"the missing-mesh message names an empty folder: {said}")
    typo = write(os.path.join(d, "typo.csv"), "1,2,3x\n4,5,6\n")
    expect(["neighbors", typo, "--radius", "1"], 1, "typo.csv:1:", "bad number")
    expect(["run", "default", "--frames", "2", "--no-csv", "--set", "gravity=[0,-5,0]"], 0)
    expect(["sweep", "default", "--frames", "2", "--set", "gravity=[0,-5,0],[0,-1,0]", "--out", os.path.join(d, "g")], 0,
           "2 run(s)")
    print("pass: messages: duplicated faces, flipped triangles, coincident points and missing meshes named with the file;"
          " a typo in a points file's first row; arrays in --set and sweeps")
