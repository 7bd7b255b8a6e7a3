"""Helpers of the hostile tests (hostile_test.py): running softlab, checking what it said."""
import os
import re
import resource
import shutil
import signal
import socket
import stat
import subprocess
import sys
import time

SOFTLAB = WORK = SOURCE = None


def configure(softlab, work):
    global SOFTLAB, WORK, SOURCE
    SOFTLAB, WORK = os.path.abspath(softlab), os.path.abspath(work)
    SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    os.makedirs(WORK, exist_ok=True)


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(args, timeout=60, cwd=None, limit_file_bytes=None, stdin=subprocess.DEVNULL):
    def limits():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        if limit_file_bytes is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit_file_bytes, limit_file_bytes))
    try:
        p = subprocess.run([SOFTLAB, *args], capture_output=True, text=True, timeout=timeout, cwd=cwd or WORK,
                           preexec_fn=limits, stdin=stdin, errors="replace")
    except subprocess.TimeoutExpired:
        fail(f"softlab {' '.join(args)[:200]}: still running after {timeout} s")
    return p.returncode, p.stdout, p.stderr


def expect(args, status, *texts, **kw):
    code, out, err = run(args, **kw)
    said = out + err
    if code != status or any(t not in said for t in texts):
        fail(f"softlab {' '.join(args)[:300]}: exit {code}, expected {status} and {texts}; said:\n{said[-1500:]}")
    return said


def path(*parts):
    return os.path.join(WORK, *parts)


def fresh(name):
    d = path(name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def write(p, text):
    os.makedirs(os.path.dirname(p), exist_ok=True)
    with open(p, "w") as f:
        f.write(text)
    return p


def read(p):
    with open(p, errors="replace") as f:
        return f.read()


def kind(p):
    m = os.lstat(p).st_mode
    return "fifo" if stat.S_ISFIFO(m) else "chr" if stat.S_ISCHR(m) else "link" if stat.S_ISLNK(m) else \
        "dir" if stat.S_ISDIR(m) else "file"


TINY = """name = "tiny"
[simulation]
dt = 0.001
frames = 20
[[body]]
mesh = { generator = "icosphere", subdivisions = 1, radius = 0.1 }
translate = [0, 0.3, 0]
[[collider]]
type = "plane"
"""



class Server:
    def __init__(self, folder):
        self.p = subprocess.Popen([SOFTLAB, "view", folder, "--serve", "0"], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True)
        self.port = None
        deadline = time.time() + 60
        while self.port is None and time.time() < deadline:
            line = self.p.stdout.readline()
            if not line:
                break
            m = re.search(r"at http://127\.0\.0\.1:(\d+)/", line)
            self.port = int(m.group(1)) if m else None
        if self.port is None:
            self.stop()
            fail("softlab view --serve 0 printed no URL")

    def raw(self, request, timeout=10):
        """Sends bytes as they are (no client normalises the path) and returns (status, body)."""
        s = socket.create_connection(("127.0.0.1", self.port), timeout=timeout)
        s.sendall(request)
        data = b""
        while True:
            chunk = s.recv(65536)
            if not chunk:
                break
            data += chunk
        s.close()
        head, _, body = data.partition(b"\r\n\r\n")
        m = re.match(rb"HTTP/1\.1 (\d+)", head)
        return (int(m.group(1)) if m else 0), body

    def get(self, target, timeout=10):
        return self.raw(b"GET " + target + b" HTTP/1.1\r\nHost: x\r\n\r\n", timeout)

    def alive(self):
        return self.p.poll() is None

    def stop(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
            try:
                self.p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.p.kill()
        return self.p.returncode
