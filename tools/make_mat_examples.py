#!/usr/bin/python3
"""Writes diagrams/scara/data/circle.mat, the SCARA Part 1 trajectory of data/circle.csv as a
MATLAB MAT-file, for diagrams/scara/jacobian_inverse_mat.json (FromWorkspace reading a .mat):

    /usr/bin/python3 tools/make_mat_examples.py        # from the repository root; needs python3-scipy

One variable, `circle`, a 2501 x 9 double matrix [t, u] in MATLAB's From Workspace layout: time in
the first column, then x, y, z, phi, xdot, ydot, zdot, phidot (circle.csv's columns, in its order).
Every number is circle.csv's, parsed exactly as blockrun parses it (the nearest double), so the
diagram reading the .mat runs bit for bit as the one reading the CSV. Level 7 (level 5's format
with compressed elements, SciPy's do_compression=True), as MATLAB's save writes by default.
"""
import os

import numpy as np
import scipy.io as sio

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "diagrams", "scara", "data")

with open(os.path.join(DATA, "circle.csv")) as f:
    header = f.readline().strip().split(",")
    rows = [[float(x) for x in line.split(",")] for line in f if line.strip()]
m = np.array(rows, dtype=float)
assert header[0] == "t" and m.shape[1] == len(header)
out = os.path.join(DATA, "circle.mat")
sio.savemat(out, {"circle": m}, do_compression=True, oned_as="column")
print(f"wrote {out}: circle, {m.shape[0]} x {m.shape[1]} ([t, {', '.join(header[1:])}])")
