#!/usr/bin/env python3
"""The continuous computed-torque run of diagrams/dynamics/computed_torque_continuous.json with
SciPy's solve_ivp (RK45, rtol 1e-10, atol 1e-12, output at every 1 ms grid time), for comparing
with blockrun's ode45 (build-bench/benchmarks/continuous_benchmark). The two-link planar arm of
diagrams/robots/planar2.json in closed form (uniform rods, centres of mass at mid-link).

    python3 benchmarks/scipy_computed_torque.py [repetitions]
prints the median wall time of one 3 s run and the largest joint error |q - q_d|.
"""
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

m1, m2, a1, a2 = 5.0, 3.0, 1.0, 1.0
l1, l2 = 0.5, 0.5
I1, I2 = 5 * 1.0012 / 12, 3 * 1.0012 / 12
g = 9.81
kp, kv, t1 = 100.0, 20.0, 2.0
qi = np.array([-np.pi / 2, 0.0])
qf = np.array([0.0, np.pi / 2])


def B(q):
    c2 = np.cos(q[1])
    b11 = I1 + m1 * l1**2 + I2 + m2 * (a1**2 + l2**2 + 2 * a1 * l2 * c2)
    b12 = I2 + m2 * (l2**2 + a1 * l2 * c2)
    b22 = I2 + m2 * l2**2
    return np.array([[b11, b12], [b12, b22]])


def h(q, qd):
    s2 = np.sin(q[1])
    hh = -m2 * a1 * l2 * s2
    c = np.array([hh * (2 * qd[0] * qd[1] + qd[1] ** 2), -hh * qd[0] ** 2])
    g1 = (m1 * l1 + m2 * a1) * g * np.cos(q[0]) + m2 * l2 * g * np.cos(q[0] + q[1])
    g2 = m2 * l2 * g * np.cos(q[0] + q[1])
    return c + np.array([g1, g2])


def desired(t):
    s = min(max(t / t1, 0.0), 1.0)
    inside = 1.0 if 0 < t < t1 else 0.0
    return (qi + (qf - qi) * (3 * s * s - 2 * s**3),
            (qf - qi) * (6 * s - 6 * s * s) / t1 * inside,
            (qf - qi) * (6 - 12 * s) / t1**2 * inside)


def f(t, x):
    q, qd = x[:2], x[2:]
    pos, vel, acc = desired(t)
    tau_prime = acc + kv * (vel - qd) + kp * (pos - q)
    Bq, hq = B(q), h(q, qd)
    tau = Bq @ tau_prime + hq
    qdd = np.linalg.solve(Bq, tau - hq)
    return np.concatenate([qd, qdd])


def run():
    grid = np.arange(3001) * 0.001
    return solve_ivp(f, (0.0, 3.0), np.concatenate([qi, [0.0, 0.0]]), method="RK45", t_eval=grid,
                     rtol=1e-10, atol=1e-12, max_step=0.001)


if __name__ == "__main__":
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        sol = run()
        times.append(time.perf_counter() - start)
    err = max(np.max(np.abs(sol.y[:2, k] - desired(t)[0])) for k, t in enumerate(sol.t))
    print(f"scipy solve_ivp RK45: median {np.median(times) * 1e3:.1f} ms per 3 s run "
          f"({np.median(times) / 3 * 1e6:.0f} us per simulated second), {sol.nfev} evaluations, "
          f"max |q - q_d| = {err:.3g} rad")
