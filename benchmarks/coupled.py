"""Cost and accuracy of the coupled biofilm-agar run (issue 27; docs/model.md section 14).

Prints, measured one run at a time (wall times grow with the machine's load, printed with them):

1. the default coupled scene (thick agar C, H_s = 6 mm, xi = 20, tau 0-5) at the default numerics:
   wall, macro steps, the inner steps of both solvers, and its error in r_b(tau) and c(0, 0, tau)
   against a fine coupled run (macro step / 4, the agar's dr, dz and rtol / 2, 2x the biofilm nodes,
   the biofilm's rtol / 10);
2. the first numbers for the figure's question (issue 27, item 3): r_b(50 h) of the reduced model
   (`lagrangian.solve`, the same biofilm) against the coupled B and C at xi = 20, with the paper's
   J_0 (the same for ``--tau-end``).

Measured (2-core VM, nice 10, load 3.8-4.0; 2026-12-24): the default scene 9.3 s (119 macro steps, 458
biofilm steps, 577 agar steps + 134 rejected on 1,248 cells), its error against the fine run (47 s)
1.5e-3 in r_b and 5.1e-3 in c(0, 0) over tau > 0; conservation 1.7e-15. r_b(5): reduced 6.7905, coupled
B 3.0958 (-54.4 %, 27 s), coupled C 4.1248 (-39.3 %, 7 s). With the footprint frozen at its step mean
(before the linear footprint): 12.5-26 s, 1,276 + 657 agar steps, errors 3.9e-3 and 9.8e-3.

Run: ``python benchmarks/coupled.py [--quick] [--tau-end T]`` (``--quick``: item 1 on the coarse
settings of tests/test_coupled.py).
"""

from __future__ import annotations

import argparse
import os
import time


def _load():
    return os.getloadavg()[0]


def _timed(f, *a, **k):
    l0 = _load()
    t0 = time.perf_counter()
    out = f(*a, **k)
    return out, time.perf_counter() - t0, max(l0, _load())


def main(quick=False, tau_end=5.0, skip_fine=False):
    import numpy as np

    from chemomech import AGAR_MODELS, ModelParameters
    from comparisons.coupled import MACRO_STEP, solve_coupled
    from lagrangian import solve

    p = ModelParameters(friction=20.0)
    C = AGAR_MODELS["C"]
    base = dict(dr=0.2, dz=0.2, nodes=41) if quick else {}
    print(f"1. default coupled scene: model C (H_s = {C.depth:g}), xi = 20, tau 0-{tau_end:g}, save every 0.1")
    ds, wall, load = _timed(solve_coupled, p, C, tau_end=tau_end, save_every=0.1, **base)
    a = ds.attrs
    print(f"   default: wall {wall:.1f} s (load {load:.1f}); macro steps {a['macro_steps']} of <= {a['macro_step']:g}, "
          f"{a['iterations']} iterations; biofilm {a['nodes']} nodes, {a['stats_biofilm_steps']} steps; "
          f"agar {a['cells']} cells, {a['stats_agar_steps']} steps; r_b({tau_end:g}) = {float(ds.r_b[-1]):.5f}, "
          f"c(0,0) = {float(ds.c_center[-1]):.5g}")
    M0 = a["initial_total"]
    drift = float(np.max(np.abs(ds.nutrient_total + ds.uptake_total - M0)) / M0)
    print(f"   conservation: max |agar + uptake - initial| / initial = {drift:.2e}")
    if not skip_fine:
        fine_kw = dict(macro_step=MACRO_STEP / 4, dr=a["dr"] / 2, dz=a["dz"] / 2, agar_rtol=a["agar_rtol"] / 2,
                       nodes=2 * (a["nodes"] - 1) + 1, rtol=a["rtol"] / 10)
        fine, wall_f, load_f = _timed(solve_coupled, p, C, tau_end=tau_end, save_every=0.1, **fine_kw)
        err_r = float(np.max(np.abs(ds.r_b.values / fine.r_b.values - 1)))
        # c(0, 0) over tau > 0: at tau = 0 the surface value is the half-cell elimination under the flux
        # switched on at that instant, 1 - O(dz J_0/D), a property of the grid, not of the run
        cc, cf = ds.c_center.values[1:], fine.c_center.values[1:]
        err_c = float(np.max(np.abs(cc - cf) / np.maximum(np.abs(cf), 1e-2)))
        print(f"   fine ({fine_kw}): wall {wall_f:.1f} s (load {load_f:.1f}); r_b({tau_end:g}) = "
              f"{float(fine.r_b[-1]):.5f}")
        print(f"   error of the default against the fine run, max over tau: r_b {err_r:.2e} relative, "
              f"c(0,0) {err_c:.2e} (tau > 0, relative where c > 1e-2)")
    print(f"2. r_b({tau_end:g}) = r_b({10 * tau_end:g} h), xi = 20, the paper's J_0:")
    red, wall_r, _ = _timed(solve, p, tau_end=tau_end, save_every=tau_end)
    print(f"   reduced 2D (lagrangian.solve): {float(red.r_b[-1]):.4f}   ({wall_r:.1f} s)")
    for m in ("B", "C"):
        run, wall_m, load_m = _timed(solve_coupled, p, AGAR_MODELS[m], tau_end=tau_end, save_every=tau_end, **base)
        rb = float(run.r_b[-1])
        print(f"   coupled {m} (H_s = {AGAR_MODELS[m].depth:g}, J_0 = {AGAR_MODELS[m].surface_uptake:g}): {rb:.4f}, "
              f"{100 * (rb / float(red.r_b[-1]) - 1):+.1f} % against reduced   ({wall_m:.1f} s, load {load_m:.1f})")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="coarse settings (seconds)")
    ap.add_argument("--tau-end", type=float, default=5.0)
    ap.add_argument("--skip-fine", action="store_true", help="no fine reference run")
    a = ap.parse_args()
    main(quick=a.quick, tau_end=a.tau_end, skip_fine=a.skip_fine)
