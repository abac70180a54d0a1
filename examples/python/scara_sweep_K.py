#!/usr/bin/env python3
"""SCARA's Jacobian-transpose inversion: the tracking error against the gain K, and its 1/K law.

A notebook-style script (docs/python.md): runs the shipped sweep diagrams/sweeps/scara_transpose_K.json
(22 values of K, each case the 5 s J^T diagram) with blockrun.sweep, fits e = c / K to the cases
where the loop is stable with NumPy, and plots the error norms against K with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/scara_sweep_K.py [OUT.png]

(or without PYTHONPATH once tools/install-python.sh installed the module). Prints the fit and
writes the figure (default: out/scara_sweep_K.png).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt
import numpy as np

import blockrun

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "scara_sweep_K.png")

# %% The sweep: results.csv as NumPy columns, one row per K.
results = blockrun.sweep(os.path.join(root, "diagrams", "sweeps", "scara_transpose_K.json"))
K, e_max, e_rms = results["K"], results["e_max"], results["e_rms"]

# %% Beyond K ~ 542 the discrete loop (dt = 1 ms) goes unstable: the error grows, then diverges
# (NaN). Where it is stable, K times the error stays within 20% of its value at the smallest K.
stable = np.isfinite(e_max) & (K * e_max < 1.2 * K[0] * e_max[0])
print(f"{stable.sum()} stable cases of {len(K)}: K = {K[stable].min():g} .. {K[stable].max():g}")

# %% The 1/K law: e_rms = c / K, least squares in c; and the slope of log e against log K.
inverse = 1 / K[stable]
c = float(inverse @ e_rms[stable] / (inverse @ inverse))
slope, _ = np.polyfit(np.log(K[stable]), np.log(e_rms[stable]), 1)
residual = np.max(np.abs(c / K[stable] - e_rms[stable]) / e_rms[stable])
print(f"e_rms = {c:.4g} / K (largest relative residual {residual:.1%}); log-log slope {slope:.3f}")

# %% The figure: both error norms against K, log-log, with the fit.
figure, axes = plt.subplots(figsize=(7, 4.5))
axes.loglog(K[stable], e_max[stable], "o", label="max |e| (position)")
axes.loglog(K[stable], e_rms[stable], "s", label="rms |e| (position)")
grid = np.geomspace(K[stable].min(), K[stable].max(), 100)
axes.loglog(grid, c / grid, "-", label=f"fit: {c:.3g} / K")
unstable = K[~stable]
if len(unstable):
    axes.axvspan(unstable.min(), K.max(), color="0.9", label="unstable")
axes.set_xlabel("K")
axes.set_ylabel("tracking error norm (m)")
axes.set_title("SCARA, Jacobian transpose: error against the gain K")
axes.grid(True, which="both", alpha=0.3)
axes.legend()
os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
figure.savefig(out, dpi=120, bbox_inches="tight")
print("wrote", out)
