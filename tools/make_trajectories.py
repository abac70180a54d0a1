#!/usr/bin/env python3
"""Writes the data files of the robotics diagrams (diagrams/scara/data, diagrams/lecture/data),
reproducibly, with the Python standard library only:

    python3 tools/make_trajectories.py            # from the repository root

SCARA (diagrams/robots/scara.json: a1 = a2 = 0.5 m, base at z = 1, z = 1 - d3):
  data/circle.csv  t, x, y, z, phi, xdot, ydot, zdot, phidot, sampled every 2 ms over 0..5 s:
      x, y = c + r (cos wt, sin wt), c = 0.82 m at 30 deg, r = 0.08 m, w = 2 pi / 5 rad/s
      z = 0.4 + 0.1 sin wt, phi = 0.2 sin wt, and their exact derivatives.
  It is checked along the whole path through the analytic inverse kinematics (elbow theta2 < 0):
  every joint inside its limits with a margin, |sin theta2| (the SCARA's distance from its
  singularity theta2 = 0) bounded below, and lambda_max(J J^T) of the 4x4 Jacobian reported: the
  Jacobian-transpose diagram's gain K must satisfy dt*K*lambda_max < 2 (forward Euler).
Lecture: data/fk_<robot>.csv, the regular joint values (0, 90, 180 degrees) of the forward
  kinematics checks, one set per second, in radians.
"""
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# --- SCARA ------------------------------------------------------------------------------------
A1 = A2 = 0.5
D0 = 1.0
LIMITS = [(-math.pi / 2, math.pi / 2), (-math.pi / 2, math.pi / 4), (0.25, 1.0), (-2 * math.pi, 2 * math.pi)]

T_FINAL = 5.0
SAMPLE = 0.002
CENTER = (0.82 * math.cos(math.radians(30)), 0.82 * math.sin(math.radians(30)))
RADIUS = 0.08
OMEGA = 2 * math.pi / T_FINAL
DT = 0.001  # the diagrams' step


def circle(t):
    s, c = math.sin(OMEGA * t), math.cos(OMEGA * t)
    x = [CENTER[0] + RADIUS * c, CENTER[1] + RADIUS * s, 0.4 + 0.1 * s, 0.2 * s]
    xd = [-RADIUS * OMEGA * s, RADIUS * OMEGA * c, 0.1 * OMEGA * c, 0.2 * OMEGA * c]
    return x, xd


def scara_ik(x, y, z, phi):
    """Elbow-negative branch (theta2 < 0), the one inside theta2's limits [-pi/2, pi/4]."""
    c2 = (x * x + y * y - A1 * A1 - A2 * A2) / (2 * A1 * A2)
    if abs(c2) > 1:
        raise ValueError("out of reach")
    t2 = -math.acos(c2)
    t1 = math.atan2(y, x) - math.atan2(A2 * math.sin(t2), A1 + A2 * math.cos(t2))
    return [t1, t2, D0 - z, phi - t1 - t2]


def scara_jacobian(q):
    t1, t12 = q[0], q[0] + q[1]
    return [[-A1 * math.sin(t1) - A2 * math.sin(t12), -A2 * math.sin(t12), 0, 0],
            [A1 * math.cos(t1) + A2 * math.cos(t12), A2 * math.cos(t12), 0, 0],
            [0, 0, -1, 0],
            [1, 1, 0, 1]]


def sym_eigenvalues(a):
    """Cyclic Jacobi rotations: the eigenvalues of a small symmetric matrix."""
    n = len(a)
    a = [row[:] for row in a]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-24:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if abs(a[p][q]) < 1e-300:
                    continue
                theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = (1 if theta >= 0 else -1) / (abs(theta) + math.sqrt(theta * theta + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(n):
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return sorted(a[i][i] for i in range(n))


def jjt(J):
    return [[sum(J[i][k] * J[j][k] for k in range(len(J[0]))) for j in range(len(J))] for i in range(len(J))]


def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="\n") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join("%.12g" % (v + 0.0) for v in row) + "\n")  # + 0.0: no "-0"
    print("wrote", os.path.relpath(path, ROOT), "(%d rows)" % len(rows))


def scara_circle():
    steps = round(T_FINAL / SAMPLE)
    rows = []
    worst_margin = [math.inf] * 4
    min_sin2 = math.inf
    lam_max = 0.0
    lam_min = math.inf
    for k in range(steps + 1):
        t = k * SAMPLE
        x, xd = circle(t)
        q = scara_ik(*x)
        for i, (lo, hi) in enumerate(LIMITS):
            margin = min(q[i] - lo, hi - q[i])
            if margin <= 0:
                sys.exit("joint %d leaves its limits at t = %g: q = %r" % (i + 1, t, q))
            worst_margin[i] = min(worst_margin[i], margin)
        min_sin2 = min(min_sin2, abs(math.sin(q[1])))
        ev = sym_eigenvalues(jjt(scara_jacobian(q)))
        lam_max = max(lam_max, ev[-1])
        lam_min = min(lam_min, ev[0])
        rows.append([t] + x + xd)
    write_csv(os.path.join(ROOT, "diagrams/scara/data/circle.csv"),
              ["t", "x", "y", "z", "phi", "xdot", "ydot", "zdot", "phidot"], rows)
    q0 = scara_ik(*circle(0.0)[0])
    print("  q0 = IK(xd(0)) = [%s]" % ", ".join("%.17g" % v for v in q0))
    print("  smallest distance to a limit per joint:", ", ".join("%.4f" % m for m in worst_margin))
    print("  smallest |sin theta2| (singular at 0): %.4f" % min_sin2)
    print("  lambda(J J^T) along the path: min %.5f, max %.5f" % (lam_min, lam_max))
    k_bound = 2 / (DT * lam_max)
    print("  forward Euler bound for J^T: K < 2/(dt*lambda_max) = %.1f" % k_bound)
    for K in (500, 250):
        print("  K = %g: dt*K*lambda_max = %.4f (margin x%.2f to 2)" % (K, DT * K * lam_max, 2 / (DT * K * lam_max)))


# --- Lecture: forward kinematics at regular values ---------------------------------------------
D = math.pi / 180
FK_SETS = {
    "scara": [[0, 0, 0.25, 0], [0, 90 * D, 0.5, 0], [0, -90 * D, 0.5, 90 * D], [90 * D, 0, 1.0, 0],
              [90 * D, 180 * D, 0.5, 180 * D], [-90 * D, 90 * D, 0.25, -180 * D]],
    "planar3": [[0, 0, 0], [0, 90 * D, 0], [90 * D, 0, 0], [0, 90 * D, 90 * D], [90 * D, 180 * D, 0],
                [180 * D, 90 * D, -90 * D]],
    "arm4": [[0, 0, 0, 0], [90 * D, 0, 0, 0], [0, 90 * D, 0, 0], [0, 0, 90 * D, 0],
             [0, 90 * D, -90 * D, 90 * D], [180 * D, 0, 90 * D, -90 * D]],
}


def fk_sets():
    for robot, sets in FK_SETS.items():
        n = len(sets[0])
        rows = [[float(i)] + s for i, s in enumerate(sets)]
        path = os.path.join(ROOT, "diagrams/lecture/data/fk_%s.csv" % robot)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", newline="\n") as f:
            f.write(",".join(["t"] + ["q%d" % (i + 1) for i in range(n)]) + "\n")
            for row in rows:
                f.write(",".join("%.17g" % v for v in row) + "\n")
        print("wrote", os.path.relpath(path, ROOT), "(%d joint sets)" % len(rows))


if __name__ == "__main__":
    scara_circle()
    fk_sets()
