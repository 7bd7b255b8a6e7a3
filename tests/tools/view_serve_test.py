#!/usr/bin/env python3
"""softlab view on a sweep and --serve on 127.0.0.1:

  * a two-run sweep with VTK frames under its --out: the sweep's page lists both runs from
    summary.csv and links each to its own run page, which has its data;
  * --serve 0 picks a free port, serves the page's files byte for byte, answers 404 to paths
    that leave the folder, 400 to a bad escape, 405 to other methods, and stops on SIGTERM with exit 0;
  * a missing folder, a folder that is neither a run nor a sweep, and a cut-short frame are
    refused with messages naming them.

usage: view_serve_test.py SOFTLAB WORKDIR
"""
import http.client
import os
import re
import shutil
import signal
import subprocess
import sys
import time


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def softlab_ok(softlab, *args):
    p = subprocess.run([softlab, *args], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"softlab {' '.join(args)}: exit {p.returncode}: {p.stderr[-600:]}")
    return p.stdout


def refused(softlab, args, text):
    p = subprocess.run([softlab, *args], capture_output=True, text=True)
    if p.returncode != 1 or text not in p.stderr:
        fail(f"softlab {' '.join(args)}: exit {p.returncode}, stderr {p.stderr!r}; expected exit 1 and {text!r}")


def check_sweep_page(softlab, work):
    out = os.path.join(work, "sweep")
    softlab_ok(softlab, "sweep", "default", "--set", "alpha=1,2", "--frames", "30", "--every", "10", "--out", out,
               "--frames-out", os.path.join(out, "frames"), "--format", "vtp", "--jobs", "2")
    said = softlab_ok(softlab, "view", out)
    if "2 runs, 2 with frames" not in said:
        fail(f"softlab view {out}: {said!r}")
    page = open(os.path.join(out, "index.html")).read()
    links = re.findall(r'href="(frames/[^"]+/index.html)"', page)
    links.sort()
    if len(links) != 2 or not links[0].startswith("frames/run0_") or not links[1].startswith("frames/run1_"):
        fail(f"the sweep page links {links}, not the frames of run0 and run1")
    for link in links:
        data = os.path.join(out, os.path.dirname(link), "data", "run.js")
        if not os.path.getsize(data) > 1000:
            fail(f"{data} is missing or empty")
    return os.path.join(out, os.path.dirname(links[0]))


def get(port, method, path):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request(method, path)
    r = c.getresponse()
    body = r.read()
    c.close()
    return r.status, body


def check_serve(softlab, folder):
    p = subprocess.Popen([softlab, "view", folder, "--serve", "0"], stdout=subprocess.PIPE, text=True)
    try:
        port = None
        deadline = time.time() + 30
        while port is None and time.time() < deadline:
            line = p.stdout.readline()
            if not line:
                break
            m = re.search(r"at http://127\.0\.0\.1:(\d+)/", line)
            port = int(m.group(1)) if m else None
        if port is None:
            fail("softlab view --serve 0 printed no URL")
        for path, file in [("/", "index.html"), ("/data/run.js", "data/run.js"), ("/lib/three.min.js", "lib/three.min.js")]:
            status, body = get(port, "GET", path)
            if status != 200 or body != open(os.path.join(folder, file), "rb").read():
                fail(f"GET {path}: status {status}, {len(body)} bytes, not {file}")
        for path, want in [("/../run.json", 404), ("/%2e%2e/%2e%2e/etc/passwd", 404), ("/no_such_file", 404),
                           ("/%zz", 400)]:
            status, _ = get(port, "GET", path)
            if status != want:
                fail(f"GET {path}: status {status}, expected {want}")
        status, body = get(port, "HEAD", "/index.html")
        if status != 200 or body:
            fail(f"HEAD: status {status}, {len(body)} bytes of body")
        status, _ = get(port, "POST", "/index.html")
        if status != 405:
            fail(f"POST: status {status}, expected 405")
        p.send_signal(signal.SIGTERM)
        if p.wait(timeout=10) != 0:
            fail(f"--serve exited {p.returncode} on SIGTERM")
        return port
    finally:
        if p.poll() is None:
            p.kill()


def check_refusals(softlab, work, run_folder):
    refused(softlab, ["view", os.path.join(work, "no_such_folder")], "no_such_folder: not a folder")
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    refused(softlab, ["view", empty], "neither a run's frames folder (run.json) nor a sweep's output (summary.csv)")
    broken = os.path.join(work, "broken")
    shutil.copytree(run_folder, broken)
    frame = os.path.join(broken, "frame_000020_body0.vtp")
    data = open(frame, "rb").read()
    open(frame, "wb").write(data[: len(data) // 2])
    refused(softlab, ["view", broken], "frame_000020_body0.vtp: DataArray")


def main():
    softlab, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run0 = check_sweep_page(softlab, work)
    port = check_serve(softlab, run0)
    check_refusals(softlab, work, run0)
    print(f"pass: softlab view wrote a sweep page and its run pages; --serve answered on port {port}")


if __name__ == "__main__":
    main()
