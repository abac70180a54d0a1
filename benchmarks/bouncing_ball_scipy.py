#!/usr/bin/env python3
"""The bouncing ball of diagrams/hybrid/bouncing_ball.json with SciPy's solve_ivp (RK45, rtol
1e-10, atol 1e-12, max_step 0.01 as the diagram has them, output at every 0.01 s grid time), for
comparing with blockrun's ode45 with zero crossing on the diagram. x' = v, v' = -g from
x(0) = h0, v(0) = 0; each impact is a terminal event (x falling through 0), after which the
integration restarts there with v := -e v, as blockrun's reset does.

    /usr/bin/python3 benchmarks/bouncing_ball_scipy.py [t_final] [repetitions] [BLOCKRUN]
prints the median wall time of one run to t_final (default 12 s, before the impacts accumulate at
12.85 s), per simulated second, the number of impacts and the largest error of an impact time
against the closed form t_1 = sqrt(2 h0/g), t_(k+1) = t_k + 2 e^k v_1/g, v_1 = sqrt(2 g h0).
With BLOCKRUN (build/blockrun) it also times whole `blockrun` processes on the diagram, as
shipped and without its Scope (whose picture, drawn by gnuplot after the run, is most of a
process's time), and prints the ratios per simulated second.
"""
import json
import os
import subprocess
import tempfile
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

h0, e, g = 10.0, 0.8, 9.81
dt, rtol, atol = 0.01, 1e-10, 1e-12


def f(t, y):
    return [y[1], -g]


def impact(t, y):
    return y[0]


impact.terminal = True
impact.direction = -1


def run(t_final):
    grid = np.arange(int(round(t_final / dt)) + 1) * dt
    t, y = 0.0, [h0, 0.0]
    impacts = []
    while t < t_final:
        t_eval = grid[(grid >= t) & (grid <= t_final)]
        sol = solve_ivp(f, (t, t_final), y, method="RK45", t_eval=t_eval, events=impact, rtol=rtol, atol=atol,
                        max_step=dt)
        if sol.status != 1:  # reached t_final
            break
        t = sol.t_events[0][0]
        y = [0.0, -e * sol.y_events[0][0][1]]
        impacts.append(t)
        if len(impacts) > 1 and impacts[-1] - impacts[-2] < 1e-9 * max(1.0, t):  # blockrun's chattering limit
            break
    return impacts


def closed_form(count):
    v1 = np.sqrt(2 * g * h0)
    t = [np.sqrt(2 * h0 / g)]
    for k in range(1, count):
        t.append(t[-1] + 2 * e**k * v1 / g)
    return np.array(t)


def time_blockrun(blockrun, diagram, t_final, reps):
    """The median wall time of `blockrun DIAGRAM --t-final T --out TMP`, a whole process, and the
    median of the step loop's own time, which blockrun's summary line ends with ("..., 0.0113 s")."""
    times, loops = [], []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(reps + 1):  # the first one warms the caches, not counted
            start = time.perf_counter()
            done = subprocess.run([blockrun, diagram, "--t-final", str(t_final), "--out", out], check=True,
                                  capture_output=True, text=True)
            times.append(time.perf_counter() - start)
            loops.append(float(done.stdout.splitlines()[0].rsplit(", ", 1)[1].split()[0]))
    return np.median(times[1:]), np.median(loops[1:])


def compare_with_blockrun(blockrun, t_final, reps, scipy_median):
    here = os.path.dirname(os.path.abspath(__file__))
    shipped = os.path.join(here, "..", "diagrams", "hybrid", "bouncing_ball.json")
    with open(shipped) as f:
        diagram = json.load(f)
    diagram["blocks"] = [b for b in diagram["blocks"] if b["type"] != "Scope"]
    for link in diagram["links"]:
        if isinstance(link["to"], list):
            link["to"] = [t for t in link["to"] if t != "scope"]
    with tempfile.TemporaryDirectory() as folder:
        bare = os.path.join(folder, "bouncing_ball_no_scope.json")
        with open(bare, "w") as f:
            json.dump(diagram, f)
        for name, path in (("as shipped (Scope picture included)", shipped), ("without the Scope", bare)):
            median, loop = time_blockrun(blockrun, path, t_final, reps)
            print(f"blockrun {name}: whole process median {median * 1e3:.1f} ms per {t_final:g} s run "
                  f"({median / t_final * 1e6:.0f} us per simulated second, SciPy / blockrun = {scipy_median / median:.1f}); "
                  f"its step loop {loop * 1e3:.2f} ms ({loop / t_final * 1e6:.0f} us per simulated second, "
                  f"SciPy / blockrun = {scipy_median / loop:.0f})")


if __name__ == "__main__":
    t_final = float(sys.argv[1]) if len(sys.argv) > 1 else 12.0
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    blockrun = sys.argv[3] if len(sys.argv) > 3 else None
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        impacts = run(t_final)
        times.append(time.perf_counter() - start)
    exact = closed_form(len(impacts))
    worst = np.max(np.abs(np.array(impacts) - exact) / exact) if impacts else 0.0
    median = np.median(times)
    print(f"scipy solve_ivp RK45 with events: median {median * 1e3:.1f} ms per {t_final:g} s run "
          f"({median / t_final * 1e6:.0f} us per simulated second), {len(impacts)} impacts, "
          f"largest relative impact-time error {worst:.3g}")
    if blockrun:
        compare_with_blockrun(blockrun, t_final, reps, median)
