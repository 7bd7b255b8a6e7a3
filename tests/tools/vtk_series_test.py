#!/usr/bin/env python3
"""A run's --format vtp series, read back with VTK's own readers (Debian python3-vtk9), checked
array by array against what the solver says in its other outputs and against the SPH equations:

  * run.pvd lists every frame at the CSV's simulated time; each file's TimeValue is that time;
  * positions and triangles are the OBJ frames of the same run, bit for bit;
  * velocities give the CSV's kinetic energy, positions its centre of mass and lowest point;
  * contact is 1 exactly where a point lies on the floor, and the run has such frames;
  * density is eq. 3.52 recomputed here from the positions its force evaluation saw (frame 0's
    own, frame k's from frame k-1 with one step a frame), pressure is k (rho - rho0) with rho0
    frame 0's density, and frame 0's pressure is zero;
  * colliders.vtp is the floor; a malformed --format is refused with a message naming it.

usage: vtk_series_test.py SOFTLAB WORKDIR
"""
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

H, K, MASS = 0.08, 0.05, 1.0  # the default scene's SPH support, gas constant and mass, set explicitly


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(softlab, *args):
    p = subprocess.run([softlab, *args], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"softlab {' '.join(args)} exited {p.returncode}: {p.stderr[-800:]}")
    return p


def read_vtp(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        fail(f"{path}: VTK's reader reports error {r.GetErrorCode()}")
    d = r.GetOutput()
    pd = d.GetPointData()
    arrays = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    polys = vtk_to_numpy(d.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    time = d.GetFieldData().GetArray("TimeValue")
    return {"points": vtk_to_numpy(d.GetPoints().GetData()), "polys": polys, "arrays": arrays,
            "time": time.GetValue(0) if time and time.GetNumberOfTuples() == 1 else None,
            "cells": {d.GetCellData().GetArrayName(i): vtk_to_numpy(d.GetCellData().GetArray(i))
                      for i in range(d.GetCellData().GetNumberOfArrays())}}


def read_pvd(path):
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        fail(f"{path}: not a collection")
    return [(float(d.get("timestep")), int(d.get("part")), d.get("file")) for d in root.iter("DataSet")]


def read_obj(path):
    pts, tris = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                pts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                tris.append([int(x) - 1 for x in line.split()[1:4]])
    return np.array(pts), np.array(tris)


def read_csv(path):
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if not l.startswith("#")]
    cols = lines[0].split(",")
    rows = [list(map(float, l.split(","))) for l in lines[1:]]
    return {c: np.array([r[i] for r in rows]) for i, c in enumerate(cols)}


def sph_density(x):
    """Eq. 3.52 with the poly6 kernel, j = i included, brute force."""
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2)
    w = np.where(d2 <= H * H, (H * H - d2) ** 3, 0.0)
    return MASS / len(x) * 315.0 / (64.0 * math.pi * H ** 9) * w.sum(axis=1)


def close(a, b, rel, what):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.abs(b).max(), 1e-300)
    err = np.abs(a - b).max() / scale
    if not err <= rel:
        fail(f"{what}: relative difference {err:.3g} > {rel:g}")


def check_series(softlab, work):
    # No bounce (restitution 0): from about frame 315 the sphere rests on the floor.
    sets = ["--set", f"h={H}", "--set", f"k={K}", "--set", f"mass={MASS}", "--set", "collider.restitution=0"]
    vtp, obj, csv = os.path.join(work, "vtp"), os.path.join(work, "obj"), os.path.join(work, "run.csv")
    run(softlab, "run", "default", "--frames", "340", "--every", "10", "--format", "vtp", "--frames-out", vtp,
        "--csv", csv, *sets)
    run(softlab, "run", "default", "--frames", "340", "--every", "10", "--format", "obj", "--frames-out", obj,
        "--no-csv", *sets)
    table = read_csv(csv)
    entries = read_pvd(os.path.join(vtp, "run.pvd"))
    if len(entries) != 35:
        fail(f"run.pvd lists {len(entries)} frames, expected 35 (frames 0, 10, ..., 340)")
    rho0, frames_with_contact = None, 0
    for time, part, name in entries:
        frame = int(name[len("frame_"):len("frame_") + 6])
        d = read_vtp(os.path.join(vtp, name))
        x, v, a = d["points"], d["arrays"]["velocity"], d["arrays"]
        if part != 0 or d["time"] != time:
            fail(f"{name}: part {part}, TimeValue {d['time']}, run.pvd says {time}")
        close(time, table["time"][frame], 1e-8, f"{name}: time against the CSV")
        if x.dtype != np.float64 or v.dtype != np.float64:
            fail(f"{name}: a double run's arrays are {x.dtype}, {v.dtype}")
        ox, otris = read_obj(os.path.join(obj, name.replace(".vtp", ".obj")))
        if not np.array_equal(x, ox) or not np.array_equal(d["polys"], otris):
            fail(f"{name}: positions or triangles differ from the OBJ frame of the same run")
        n = len(x)
        close(0.5 * MASS / n * (v * v).sum(), table["kinetic_energy"][frame], 1e-7, f"{name}: kinetic energy")
        close(x[:, 1].mean(), table["com_y"][frame], 1e-7, f"{name}: centre of mass")
        close(x[:, 1].min(), table["lowest_y"][frame], 1e-7, f"{name}: lowest point")
        contact = a["contact"]
        if contact.dtype != np.uint8 or not np.array_equal(contact, (x[:, 1] <= 1e-6).astype(np.uint8)):
            fail(f"{name}: contact is not 1 exactly where y <= 1e-6")
        frames_with_contact += contact.any()
        if frame == 0:
            rho0 = a["density"]
            close(rho0, sph_density(x), 1e-12, "frame 0: density against eq. 3.52")
            if np.any(a["pressure"] != 0):
                fail("frame 0: a body at rest has non-zero SPH pressure")
        close(a["pressure"], K * (a["density"] - rho0), 1e-12, f"{name}: pressure against k (rho - rho0)")
    if frames_with_contact == 0:
        fail("no frame has a point on the floor: the contact check saw nothing")
    c = read_vtp(os.path.join(vtp, "colliders.vtp"))
    if c["points"].shape != (4, 3) or np.any(c["points"][:, 1] != 0) or not np.array_equal(c["cells"]["collider"], [0, 0]):
        fail("colliders.vtp is not the floor's square in y = 0")
    return len(entries), frames_with_contact


def check_density_lag(softlab, work):
    """With one step a frame, frame k's density is eq. 3.52 at frame k-1's positions."""
    out = os.path.join(work, "steps")
    run(softlab, "run", "default", "--frames", "4", "--every", "1", "--format", "vtp", "--frames-out", out,
        "--no-csv", "--set", f"h={H}", "--set", f"k={K}", "--set", f"mass={MASS}")
    frames = [read_vtp(os.path.join(out, f"frame_{k:06d}_body0.vtp")) for k in range(5)]
    for k in range(1, 5):
        close(frames[k]["arrays"]["density"], sph_density(frames[k - 1]["points"]), 1e-12,
              f"frame {k}: density against eq. 3.52 at frame {k - 1}'s positions")
    if np.array_equal(frames[4]["arrays"]["density"], frames[0]["arrays"]["density"]):
        fail("the density never changed: the lag check saw nothing")


def check_refusals(softlab, work):
    p = subprocess.run([softlab, "run", "default", "--frames", "2", "--format", "vtk", "--frames-out",
                        os.path.join(work, "bad")], capture_output=True, text=True)
    if p.returncode == 0 or "--format: vtk not in {obj,ply,vtp}" not in p.stderr:
        fail(f"--format vtk: exit {p.returncode}, stderr {p.stderr!r}")


def main():
    softlab, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    frames, touching = check_series(softlab, work)
    check_density_lag(softlab, work)
    check_refusals(softlab, work)
    print(f"pass: VTK reads {frames} frames with every array matching the solver ({touching} on the floor)")


if __name__ == "__main__":
    main()
