"""Wall time and accuracy of the nutrient3d models, and the FiPy solver-tolerance pitfall (docs/model.md section 13).

Prints, measured side by side in one run (wall times are inflated when other jobs share the
machine; compare the ratios):

1. the figure set of Figs. S2/S3 at the default resolution: models B, C, the 1D column and
   model A (Lagrangian kinematic mode, if importable), each with its wall time, and the total
   against the 90 s bar;
2. accuracy: the temporal error of B and C (difference to a run with tol/8, i.e. half the
   steps), the 1D column against the closed-form linear-uptake solution;
3. the genuinely 3D quarter box against the axisymmetric model at the same coarse spacing;
4. the pitfall: model C to tau = 1 on the coarse graded mesh with FiPy's own eq.solve and
   LinearLUSolver at its default tolerance versus an explicit tolerance 1e-12: c(0, 0, 1),
   the time, and whether any solve was skipped.

Run: ``python benchmarks/nutrient3d_speed.py [--quick]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _timed(f, *a, **k):
    t0 = time.perf_counter()
    out = f(*a, **k)
    return out, time.perf_counter() - t0


def main(quick=False):
    import os

    from chemomech import AGAR_MODELS, AgarParameters, ConvergenceError
    import nutrient3d as n3
    from nutrient3d.analysis import linear_uptake_surface
    from comparisons.calibration import model_a_available

    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    B, C = AGAR_MODELS["B"], AGAR_MODELS["C"]
    from comparisons.agar import scene_numerics

    nums = {n: scene_numerics(n, quick) for n in ("B", "C", "1d")}
    dflt = nums["C"]
    print("\n1. figure set at the figure resolution (scenes.scene_numerics):", nums)
    total = 0.0
    res = {}
    for name, p in (("B", B), ("C", C)):
        kw = nums[name]
        res[name], w = _timed(n3.solve_axisymmetric, p, **kw)
        total += w
        print(f"   model {name}: {w:6.1f} s  cells {res[name].attrs['cells']}, steps {res[name].attrs['stats_steps']}, "
              f"sweeps {res[name].attrs['stats_sweeps']}; r_b(5) = {float(res[name].r_b[-1]):.5f}, "
              f"c(0,0,5) = {float(res[name].c_center[-1]):.5f}")
    col = {k: v for k, v in nums["1d"].items() if k in ("dz", "ratio", "rtol", "dz_max")}  # the column's row
    d1, w = _timed(n3.solve_column, C, **col)
    total += w
    print(f"   1D column: {w:6.1f} s  c(0,0,5) = {float(d1.c_center[-1]):.5f}")
    if model_a_available():
        from chemomech import GrowthLaw, reduced_model_parameters
        from lagrangian import solve

        mp = reduced_model_parameters()
        # numerics: the solver's kinematic row (lagrangian.defaults.TABLE, model A's scene)
        dA, w = _timed(solve, mp, kinematic=True, growth_law=GrowthLaw.areal(0.5), tau_end=5.0, save_every=0.1)
        total += w
        print(f"   model A (lagrangian kinematic): {w:6.1f} s  r_b(5) = {float(dA.r_b[-1]):.5f}")
    else:
        print("   model A: lagrangian not importable, not timed")
    print(f"   total {total:.1f} s (bar: 90 s for all of S2 and S3)")

    print("\n2. accuracy")
    for name, p in (("B", B), ("C", C)):
        kw = dict(nums[name], rtol=nums[name]["rtol"] / 8)
        band = (res[name].attrs["r_band_lo"], res[name].attrs["r_band_hi"])
        fine, w = _timed(n3.solve_axisymmetric, p, r_band=band, **kw)
        dc = float(np.max(np.abs(fine.c_center / res[name].c_center - 1)[1:]))
        drb = float(np.max(np.abs(fine.r_b / res[name].r_b - 1)))
        print(f"   model {name} temporal error (vs tol/8, {fine.attrs['stats_steps']} steps, {w:.1f} s): "
              f"c(0,0,tau) {dc:.1e}, r_b {drb:.1e} (relative, max over tau)")
    h = 5.5
    pl = AgarParameters(depth=10.0, half_rate=1e6, surface_uptake=h * 1e6)
    dl, w = _timed(n3.solve_column, pl, tau_end=2.0, save_every=0.25, rtol=1e-5, dz_max=0.5)
    err = float(np.max(np.abs(dl.c_center.values[1:] - linear_uptake_surface(dl.tau.values[1:], h, pl.diffusivity))))
    print(f"   1D column vs closed-form linear uptake (h = 5.5, tau <= 2): max |error| {err:.1e} ({w:.2f} s)")

    print("\n3. genuinely 3D quarter box vs axisymmetric, model C to tau = 1, dr = 0.2, dz = 0.1")
    kw = dict(tau_end=1.0, save_every=0.5, r_band=(0.8, 2.0))
    ax, wa = _timed(n3.solve_axisymmetric, C, dr=0.2, dz=0.1, ratio=1.3, dr_max=3.0, dz_max=0.5, **kw)
    bx, wb = _timed(n3.solve_box, C, dr=0.2, dz=0.1, **kw)
    print(f"   axisymmetric {wa:.1f} s ({ax.attrs['cells']} cells), box {wb:.1f} s ({bx.attrs['cells']} cells, PCG); "
          f"r_b(1) {float(ax.r_b[-1]):.5f} vs {float(bx.r_b[-1]):.5f} (diff {abs(float(ax.r_b[-1] - bx.r_b[-1])):.1e})")

    print("\n4. FiPy solver-tolerance pitfall: model C to tau = 1, FiPy eq.solve with LinearLUSolver")
    from fipy import LinearLUSolver
    print(f"   FiPy default: tolerance {LinearLUSolver().tolerance}, criterion {LinearLUSolver().criterion!r}")
    from nutrient3d.meshes import axisymmetric_geometry
    from nutrient3d.stepper import NutrientStepper

    g = axisymmetric_geometry(C.radius, C.depth, dr=0.1, dz=0.02, r_lo=0.9, r_hi=2.0, ratio=1.15)
    for tol_s, guard in (("default", True), ("default", False), (1e-12, True)):
        # time tolerance: model C's row (the stepper's tol is the solvers' rtol)
        st = NutrientStepper(g, C, tol=dflt["rtol"], backend="fipy", solver_tolerance=tol_s, guard=guard)
        t0 = time.perf_counter()
        try:
            r = st.run(1.0, [0.0, 1.0])
        except ConvergenceError as exc:
            print(f"   tolerance {tol_s!s:>8} (skip guard on): stopped: {exc}")
            continue
        c00 = float(st.surface(r["c"][-1], r["r_b"][-1])[1][0])
        print(f"   tolerance {tol_s!s:>8} (skip guard {'on' if guard else 'off'}): c(0,0,1) = {c00:.5f}, "
              f"r_b(1) = {r['r_b'][-1]:.5f}, {time.perf_counter() - t0:.1f} s, steps {r['stats']['steps']}, "
              f"sweeps {r['stats']['sweeps']}")

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the figures' quick settings, for a fast look")
    main(quick=ap.parse_args().quick)
