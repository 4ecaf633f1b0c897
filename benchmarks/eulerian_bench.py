"""Benchmark of the Eulerian phase-field solver: accuracy vs Lagrangian, wall time, stability.

Parts (all printed and saved as csv in --out, default ``benchmarks/results``):

* ``ladder``: xi = 20, tau 0 -> 3, a ladder of (dx, eps = 2 dx) on the polar grid; for
  each: wall time, r_b(3), the max relative r_b error over tau against a fine
  Lagrangian run, and interior profile errors of v, c, sigma_tt (r < r_b - 4 eps,
  relative to the max of the reference profile), and the observed order between
  successive rungs;
* ``cartesian``: the 2D CartesianGrid run(s) against the polar run at the same
  (dx, eps): r_b along x, y and diagonals, axisymmetry defect, wall time;
* ``stability``: the largest stable explicit Euler step dt* (bisection, to tau = 1,
  a run counts as stable when the health checks pass) versus dx and xi, and what
  the mass drift and r_b do just above dt* and below the smallest usable eps/dx.

Wall times depend on the machine load (2 shared cores here): compare ratios
within one run.

Usage: ``python benchmarks/eulerian_bench.py [--part ladder|cartesian|stability|all] [--quick]``
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from pathlib import Path

import numpy as np

from chemomech import ConvergenceError, ModelParameters


def _reference(params, tau_end):
    from lagrangian import solve as lsolve

    return lsolve(params, tau_end=tau_end, save_every=0.1, nodes=801)


def _errors(eul, lag, cut=None):
    """Max relative errors; profiles on r < r_b - cut (default 4 eps; the ladder uses a fixed 0.4)."""
    cut = 4 * eul.attrs["interface_width"] if cut is None else cut
    rl = lag["r_b"].interp(tau=eul["tau"]).values
    out = {"rb_err": float(np.max(np.abs(eul["r_b"].values / rl - 1)))}
    for name in ("v", "c", "sigma_tt"):
        worst = 0.0
        for tau in (1.0, 2.0, float(eul["tau"][-1])):
            e = eul.sel(tau=tau, method="nearest")
            ll = lag.sel(tau=tau, method="nearest")
            r = eul["r"].values
            inside = r < float(ll["r_b"]) - cut
            ref = np.interp(r[inside], ll["r"].values, ll[name].values)
            worst = max(worst, float(np.max(np.abs(e[name].values[inside] - ref)) / np.max(np.abs(ref))))
        out[name + "_err"] = worst
    return out


def ladder(quick=False):
    from eulerian import solve

    params = ModelParameters(friction=20.0)
    tau_end = 1.5 if quick else 3.0
    lag = _reference(params, tau_end)
    rows = []
    dxs = (0.08, 0.04) if quick else (0.08, 0.04, 0.02, 0.01)
    domain = 3.0 if quick else 5.6
    for dx in dxs:
        cells = int(round(domain / dx))
        t0 = time.perf_counter()
        ds = solve(params, tau_end=tau_end, save_every=0.1, cells=cells, domain=domain, interface_width=2 * dx)
        wall = time.perf_counter() - t0
        row = dict(grid="polar", dx=dx, eps=2 * dx, cells=cells, wall_s=round(wall, 2),
                   r_b_end=float(ds["r_b"][-1]), r_b_lagrangian=float(lag["r_b"][-1]),
                   mass_drift=float(np.max(np.abs(ds["mass"] - ds["mass"][0] - ds["mass_produced"]) / ds["mass"])),
                   **_errors(ds, lag, cut=0.4))
        rows.append(row)
        print(row, flush=True)
    for a, b in zip(rows[:-1], rows[1:]):
        for k in ("rb_err", "v_err", "c_err", "sigma_tt_err"):
            b["order_" + k] = math.log(a[k] / b[k]) / math.log(a["dx"] / b["dx"])
    return rows


def cartesian(quick=False):
    from eulerian import solve

    params = ModelParameters(friction=20.0)
    tau_end = 1.0 if quick else 3.0
    rows = []
    for dx in ((0.1,) if quick else (0.1, 0.07)):
        eps = 1.6 * dx
        domain = 3.1 if quick else (5.5 if dx >= 0.1 else 5.3)
        cells = int(round(2 * domain / dx))
        t0 = time.perf_counter()
        c = solve(params, tau_end=tau_end, save_every=0.5, grid="cartesian", cells=cells, domain=domain,
                  interface_width=eps, method="runge-kutta")
        wall_c = time.perf_counter() - t0
        t0 = time.perf_counter()
        p = solve(params, tau_end=tau_end, save_every=0.5, cells=int(round(domain / dx)), domain=domain,
                  interface_width=eps)
        wall_p = time.perf_counter() - t0
        row = dict(grid="cartesian", dx=dx, eps=eps, cells=cells, wall_s=round(wall_c, 1),
                   wall_polar_s=round(wall_p, 2), r_b_cartesian=float(c["r_b"][-1]),
                   r_b_polar=float(p["r_b"][-1]),
                   rb_rel_diff=float(c["r_b"][-1] / p["r_b"][-1] - 1),
                   axisymmetry_defect=float(c["r_b_spread"][-1] / c["r_b"][-1]))
        rows.append(row)
        print(row, flush=True)
    return rows


def _stable(params, dx, dt, tau_end, domain):
    from eulerian import solve

    try:
        ds = solve(params, tau_end=tau_end, save_every=0.05, cells=int(round(domain / dx)), domain=domain,
                   method="explicit", dt=dt)
        return True, ds
    except ConvergenceError as exc:
        return False, str(exc)


def stability(quick=False):
    rows = []
    tau_end = 0.5 if quick else 1.0
    domain = 2.4 if tau_end <= 0.5 else 3.6
    for xi in ((20.0,) if quick else (4.0, 20.0, 100.0)):
        params = ModelParameters(friction=xi)
        for dx in ((0.04,) if quick else (0.08, 0.04, 0.02)):
            lo, hi = 1e-6, 0.05  # bisection on log dt
            for _ in range(6 if quick else 8):
                mid = math.sqrt(lo * hi)
                ok, _ = _stable(params, dx, mid, tau_end, domain)
                lo, hi = (mid, hi) if ok else (lo, mid)
            ok, ds = _stable(params, dx, lo, tau_end, domain)
            bad, msg = _stable(params, dx, hi * 1.05, tau_end, domain)
            row = dict(xi=xi, dx=dx, tau_end=tau_end, dt_stable=lo, dt_unstable=hi,
                       scaled=lo * 1.0 / (xi * dx**2), r_b_at_stable=float(ds["r_b"][-1]) if ok else float("nan"),
                       failure_above=msg if isinstance(msg, str) else "ran at 1.05 dt_unstable (fuzzy boundary)")
            rows.append(row)
            print(row, flush=True)
    return rows


def small_eps(quick=False):
    from eulerian import solve

    rows = []
    params = ModelParameters(friction=20.0)
    for ratio in (2.0, 1.0, 0.5, 0.4, 0.3):
        try:
            ds = solve(params, tau_end=1.0, save_every=0.1, cells=100, domain=2.6, interface_width=ratio * 0.026,
                       width_tolerance=1e9, mass_tolerance=1e9)
            drift = float(np.max(np.abs(ds["mass"] - ds["mass"][0] - ds["mass_produced"]) / ds["mass"]))
            wr = float(np.max(ds["interface_width"]) / (2 * math.atanh(0.8) * ratio * 0.026))
            rows.append(dict(eps_over_dx=ratio, r_b=float(ds["r_b"][-1]), mass_drift=drift, width_ratio=wr,
                             outcome="ran (checks disabled)"))
        except ConvergenceError as exc:
            rows.append(dict(eps_over_dx=ratio, outcome=str(exc)))
        print(rows[-1], flush=True)
    return rows


def _save(rows, path):
    keys = sorted({k for r in rows for k in r})
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", default="all", choices=("ladder", "cartesian", "stability", "small-eps", "all"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    parts = {"ladder": ladder, "cartesian": cartesian, "stability": stability, "small-eps": small_eps}
    for name, fn in parts.items():
        if args.part in (name, "all"):
            _save(fn(quick=args.quick), args.out / f"eulerian_{name.replace('-', '_')}.csv")


if __name__ == "__main__":
    main()
