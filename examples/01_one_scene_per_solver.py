"""One scene per solver: the three solvers of the project through their Python API.

What it shows
-------------
* The biofilm scene (docs/model.md sections 2-4): the default biofilm, friction xi = 20, on
  0.7 % agar, grown from r_b = 1 (2 mm). The Lagrangian reference solver (`lagrangian.solve`)
  and the Eulerian phase-field solver on its polar grid (`eulerian.solve`) run the same
  equations on different discretisations; the script prints r_b in mm at each saved time from
  both and their relative difference.
* The agar scene (docs/model.md section 5, SI IIE): a friction-free disc grows on an agar block
  and takes up its nutrient. `nutrient3d.solve` diffuses the nutrient through the agar itself,
  thin (model B, 0.1 mm) and thick (model C, 6 mm); the Lagrangian solver's kinematic mode is the
  reduced 2D model A, which holds c = 1 at the rim. The script prints r_b in mm and the nutrient
  at the centre, c(0, 0), in units of the agar's initial concentration c_0, for the three.

All three take a parameters object, ``tau_end`` and ``save_every`` (tau_0 = 10 h) and return an
``xarray.Dataset`` of the same schema (docs/model.md section 8), with the run's wall time in
``attrs["wall_time_s"]``.

Run
---
    python examples/01_one_scene_per_solver.py            # 30 h biofilm, 50 h agar
    python examples/01_one_scene_per_solver.py --quick    # 10 h each, a few seconds

``--out DIR`` (default ``./examples-output/01_one_scene_per_solver``) receives the two scenes'
r_b(t) as CSV (``biofilm_scene.csv``, ``agar_scene.csv``).
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

NAME = "01_one_scene_per_solver"


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="short runs (10 h), a few seconds")
    ap.add_argument("--out", type=Path, default=Path("examples-output") / NAME, help="folder for the CSV files")
    return ap.parse_args(argv)


def biofilm_scene(tau_end, save_every, *, quick):
    """The default biofilm (xi = 20) with the Lagrangian and the Eulerian polar solver."""
    import eulerian
    import lagrangian
    from chemomech import ModelParameters

    params = ModelParameters(friction=20.0)
    lag = lagrangian.solve(params, tau_end=tau_end, save_every=save_every)
    # numpy backend: for a run this short the compiled (numba) kernel costs more to compile than it saves
    eul = eulerian.solve(params, tau_end=tau_end, save_every=save_every, grid="polar",
                         backend="numpy" if quick else "numba")
    return lag, eul


def agar_scene(tau_end, save_every):
    """The friction-free disc on agar: model A (Lagrangian kinematic mode), B and C (nutrient3d)."""
    import lagrangian
    import nutrient3d
    from chemomech import AGAR_MODELS, GrowthLaw, reduced_model_parameters

    model_a = reduced_model_parameters()
    a = lagrangian.solve(model_a, kinematic=True, growth_law=GrowthLaw.areal(model_a.half_rate),
                         tau_end=tau_end, save_every=save_every)
    b = nutrient3d.solve(AGAR_MODELS["B"], geometry="axisymmetric", tau_end=tau_end, save_every=save_every)
    c = nutrient3d.solve(AGAR_MODELS["C"], geometry="axisymmetric", tau_end=tau_end, save_every=save_every)
    return a, b, c


def _write_csv(path, header, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)


def main(argv=None):
    """Run both scenes; print and return their numbers (dimensionless, and in mm, h)."""
    import numpy as np

    from chemomech import Scales

    args = parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sc = Scales()  # R_b0 = 2 mm, tau_0 = 10 h
    bio_end, agar_end = (1.0, 1.0) if args.quick else (3.0, 5.0)
    save_every = 0.5 if args.quick else 1.0

    lag, eul = biofilm_scene(bio_end, save_every, quick=args.quick)
    tau = lag.tau.values
    r_lag, r_eul = lag.r_b.values, np.interp(tau, eul.tau.values, eul.r_b.values)
    rel = np.abs(r_eul / r_lag - 1.0)
    print(f"biofilm scene: xi = 20, tau 0-{bio_end:g} ({sc.to_h(bio_end):g} h)")
    print(f"  {'t (h)':>6} {'r_b Lagrangian (mm)':>20} {'r_b Eulerian (mm)':>18} {'difference':>11}")
    for t, a, e, d in zip(tau, r_lag, r_eul, rel):
        print(f"  {sc.to_h(t):6.1f} {sc.to_mm(a):20.4f} {sc.to_mm(e):18.4f} {100 * d:10.3f} %")
    print(f"  solver wall time: Lagrangian {lag.attrs['wall_time_s']:.2f} s ({lag.attrs['nodes']} nodes), "
          f"Eulerian polar {eul.attrs['wall_time_s']:.2f} s ({eul.attrs['cells']} cells)")
    _write_csv(out / "biofilm_scene.csv", ["t_h", "r_b_lagrangian_mm", "r_b_eulerian_mm"],
               [(sc.to_h(t), sc.to_mm(a), sc.to_mm(e)) for t, a, e in zip(tau, r_lag, r_eul)])

    a, b, c = agar_scene(agar_end, save_every)
    ta = a.tau.values
    runs = {"A (reduced 2D, c = 1 at the rim)": (a.r_b.values, a.c.isel(R0=0).values),
            "B (thin agar, 0.1 mm)": (np.interp(ta, b.tau.values, b.r_b.values),
                                      np.interp(ta, b.tau.values, b.c_center.values)),
            "C (thick agar, 6 mm)": (np.interp(ta, c.tau.values, c.r_b.values),
                                     np.interp(ta, c.tau.values, c.c_center.values))}
    print(f"agar scene: friction-free disc, tau 0-{agar_end:g} ({sc.to_h(agar_end):g} h); "
          "r_b in mm, centre nutrient c(0, 0) in units of c_0")
    for label, (rb, cc) in runs.items():
        print(f"  model {label}: r_b = {sc.to_mm(rb[-1]):.3f} mm, c(0, 0) = {cc[-1]:.3g} c_0 at {sc.to_h(ta[-1]):g} h")
    print("  A holds c = 1 at the rim; in B and C the agar around the disc is depleted too, so they grow slower "
          "(A and B agree once B's J_0 is calibrated: `biofilm figure s3`)")
    e_bound = math.exp(agar_end)
    print(f"  bound: the areal rate 2 phi(c) <= 2 caps r_b at R_b0 e^tau = {sc.to_mm(e_bound):.3f} mm")
    print(f"  solver wall time: A {a.attrs['wall_time_s']:.2f} s, B {b.attrs['wall_time_s']:.2f} s, "
          f"C {c.attrs['wall_time_s']:.2f} s")
    _write_csv(out / "agar_scene.csv", ["t_h"] + [f"r_b_{k[0]}_mm" for k in runs] + [f"c_center_{k[0]}" for k in runs],
               [[sc.to_h(t)] + [sc.to_mm(v[0][i]) for v in runs.values()] + [v[1][i] for v in runs.values()]
                for i, t in enumerate(ta)])
    print(f"wrote {out / 'biofilm_scene.csv'} and {out / 'agar_scene.csv'}")
    return {"tau": tau, "r_b_lagrangian": r_lag, "r_b_eulerian": r_eul, "max_relative_difference": float(rel.max()),
            "agar_tau": ta, "agar": {k[0]: v for k, v in runs.items()}, "agar_tau_end": agar_end}


if __name__ == "__main__":
    main()
