"""Fit the friction xi and the uptake rate Q_0 to the measured velocity profiles, from Python.

What it shows
-------------
`comparisons.fitting.fit_velocity` is what ``biofilm fit velocity`` runs: the Methods'
normalised mean squared distance between the model's velocity profiles v(r) and the measured
ones (0.7 % agar, 1, 6 and 16 h, main Fig. 2D; shipped in ``comparisons/data/fei2021``) on a
log-spaced (xi, Q_0) grid, Nelder-Mead from the grid's best point, then the near-optimal region
(MSD <= 1.1 MSD*) and a bootstrap over the measured points (docs/model.md section 12). Every
model run is a Lagrangian flat run, cached under ``--out``: a second call reads the cache.
The script writes the fit's Dataset (the MSD landscape, the optimum and its uncertainty in
``attrs``), prints the command line's summary, and, at the optimum, the model's velocity
against the measured one at each time, in um/min.

xi = eta R_b0^2 / (tau_0 G_b H) is the dimensionless friction (docs/model.md sections 1-2); Q_0 is in
c_0 per tau_0 = 10 h. The paper's values are xi = 20, Q_0 = 2, fitted on 40 profiles; only three are
published, so the refit differs (see `comparisons.fitting`).

Run
---
    python examples/03_fit_velocity.py              # 17 x 17 grid, 101 nodes (about a minute)
    python examples/03_fit_velocity.py --quick      # 4 x 4 grid, 31 nodes, seconds
    python examples/03_fit_velocity.py --data MY_PROFILES/   # your own profiles, same CSV format

``--out DIR`` (default ``./examples-output/03_fit_velocity``) receives ``fit-velocity.nc`` and the
run cache ``cache/``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

NAME = "03_fit_velocity"


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="coarse grid and mesh (the command line's --quick)")
    ap.add_argument("--out", type=Path, default=Path("examples-output") / NAME, help="folder for the fit and its cache")
    ap.add_argument("--data", type=Path, default=None, help="folder of profiles (default: the published 0.7 %% data)")
    ap.add_argument("--workers", type=int, default=None,
                    help="local worker processes of the grid (default: one per core; 1 with --quick, in this process)")
    ap.add_argument("--bootstrap", type=int, default=None, help="bootstrap replicates (default: the settings')")
    return ap.parse_args(argv)


def main(argv=None):
    """Fit; print the summary and the profiles at the optimum; return the fit's Dataset."""
    import numpy as np

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.fitting import fit_cache_dir, fit_velocity, model_profiles, read_velocity_data, summary_lines

    args = parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ds = fit_velocity(args.data, quick=args.quick, cache_dir=fit_cache_dir(out, args.quick), progress=False,
                      bootstrap=args.bootstrap, workers=args.workers or (1 if args.quick else None))
    write_atomic(ds, out / "fit-velocity.nc")
    print("fit of xi and Q_0 to the velocity profiles (Methods' normalised MSD):")
    for line in summary_lines(ds):
        print(f"  {line}")

    # the optimum's profiles against the data: one more Lagrangian run at the fit's mesh
    data = read_velocity_data(args.data)
    xi, q = ds.attrs["friction_opt"], ds.attrs["uptake_rate_opt"]
    prof = model_profiles(xi, q, data.hours, nodes=int(ds.attrs["nodes"]))
    sc = Scales()
    print(f"model at the optimum (xi = {xi:.3g}, Q_0 = {q:.3g} c_0 per 10 h) against the data:")
    for j, h in enumerate(data.hours):
        r_m, v_m = np.asarray(prof["r_mm"][j]), np.asarray(prof["v_um_per_min"][j])
        v_at = np.interp(data.r_mm[j], r_m, v_m)
        rms = float(np.sqrt(np.mean((v_at - data.v_um_per_min[j]) ** 2)))
        print(f"  {h:g} h: edge {r_m[-1]:.2f} mm (measured {data.edge_radius_mm[j]:.2f} mm), edge velocity "
              f"{v_m[-1]:.3f} um/min (measured {data.edge_velocity_um_per_min[j]:.3f}), "
              f"rms velocity misfit {rms:.3f} um/min over {len(data.r_mm[j])} points")
    print(f"wrote {out / 'fit-velocity.nc'} (velocity scale R_b0/tau_0 = {sc.velocity_um_per_min(1.0):.3g} um/min)")
    return ds


if __name__ == "__main__":
    main()
