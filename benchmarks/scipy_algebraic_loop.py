"""SciPy's side of the algebraic loop inside an ODE (tests/engine/run/algebraic_loop_test.cpp,
AlgebraicLoop.InsideAnOdeAgainstScipy): x' = -v with v = x - 0.5 v^3, x(0) = 1. The loop is
v + 0.5 v^3 = x, solved here in closed form (Cardano: one real root for every x), and the ODE by
solve_ivp (DOP853, rtol 1e-13, atol 1e-15). Prints x and v at t = 1, 2, 3.

usage: /usr/bin/python3 benchmarks/scipy_algebraic_loop.py
"""
import numpy as np
from scipy.integrate import solve_ivp


def v_of(x):
    # v^3 + 2 v - 2 x = 0: p = 2, q = -2x; one real root.
    p, q = 2.0, -2.0 * x
    d = np.sqrt(q * q / 4 + p ** 3 / 27)
    return np.cbrt(-q / 2 + d) + np.cbrt(-q / 2 - d)


sol = solve_ivp(lambda t, x: [-v_of(x[0])], (0, 3), [1.0], method="DOP853", rtol=1e-13, atol=1e-15,
                t_eval=[1, 2, 3], dense_output=False)
for t, x in zip(sol.t, sol.y[0]):
    print(f"t = {t:g}: x = {x:.17g}, v = {v_of(x):.17g}")
