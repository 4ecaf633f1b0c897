"""Which numerics put the coupled default scene at its target (issue 27 item 5; a ladder, not yet the defaults).

The default coupled scene (thick agar C, H_s = 6 mm, xi = 20, tau 0-5, saved every 0.1) at a few settings
against a fine coupled run (agar dr = 0.025, dz = 0.02, agar rtol 1e-3, macro step 0.0125, 201 biofilm
nodes, biofilm rtol 1e-5). The measure is the nutrient scenes' (`comparisons.studies.TARGETS`): the
relative error of r_b(tau) at every save after tau = 0 (bar 1e-3), and of c(0, 0, tau) where the fine
run's is above 1e-2, absolute / 1e-2 below (bar 1e-2).

Measured twice (2-core VM, idle: load 0.5-0.9, one run at a time; 24 Dec 2026, the code of 66eaf4c;
the errors identical in both, the walls of both):

    fine reference                                   80.9-81.5 s
    default (agar C row dr 0.1, dz 0.08; macro 0.05)  4.1 s        r_b 1.84e-3   c(0,0) 6.46e-3
    agar dr 0.07, dz 0.056                            6.1-6.8 s    r_b 1.29e-3   c(0,0) 2.68e-3
    agar dr 0.05, dz 0.04                            10.4-10.6 s   r_b 9.57e-4   c(0,0) 1.93e-3
    agar dr 0.05, dz 0.04, macro step 0.025          10.9-13.2 s   r_b 5.94e-4   c(0,0) 1.29e-3

Against a reference at dr 0.05, dz 0.04 (macro 0.0125) instead, halving the macro step, the agar's rtol or
doubling the biofilm nodes moved the default's r_b error only from 1.54e-3 to 1.25-1.54e-3: the agar's
spacing dominates. So the scene meets its target in 11-13 s at half the agar row's spacings; the
defaults are unchanged (the coupled figure's converged picture was made at them), and choosing them on
the accuracy-cost front is issue 27 item 5.

    python benchmarks/coupled_ladder.py
"""

from __future__ import annotations

import time

import numpy as np

LADDER = (dict(), dict(dr=0.07, dz=0.056), dict(dr=0.05, dz=0.04), dict(dr=0.05, dz=0.04, macro_step=0.025))
FINE = dict(macro_step=0.0125, dr=0.025, dz=0.02, agar_rtol=1e-3, nodes=201, rtol=1e-5)


def main():
    import os

    from chemomech import AGAR_MODELS, ModelParameters
    from comparisons.coupled import solve_coupled

    params, agar = ModelParameters(friction=20.0), AGAR_MODELS["C"]

    def run(**kw):
        t0 = time.perf_counter()
        ds = solve_coupled(params, agar, tau_end=5.0, save_every=0.1, **kw)
        return ds, time.perf_counter() - t0

    fine, wall = run(**FINE)
    print(f"fine reference {FINE}: {wall:.1f} s (load {os.getloadavg()[0]:.2f})")
    for kw in LADDER:
        ds, wall = run(**kw)
        rb = np.max(np.abs(ds.r_b.values[1:] / fine.r_b.values[1:] - 1))
        c, cf = ds.c_center.values[1:], fine.c_center.values[1:]
        ec = np.max(np.where(cf > 1e-2, np.abs(c / cf - 1), np.abs(c - cf) / 1e-2))
        print(f"{kw or 'default'}: {wall:.1f} s  r_b {rb:.2e}  c(0,0) {ec:.2e}  (load {os.getloadavg()[0]:.2f})")


if __name__ == "__main__":
    main()
