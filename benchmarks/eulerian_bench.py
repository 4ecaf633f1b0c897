"""Benchmark of the Eulerian phase-field solver: old vs new scheme, accuracy vs Lagrangian, order, stability.

Parts (all printed and saved as csv in --out, default ``benchmarks/results``):

* ``compare`` (the acceptance check): the default polar scene (xi = 20, tau 0 -> 3, domain
  sized as by ``biofilm run eulerian``) with the earlier default scheme
  (``transport='upwind'``: first-order upwind, dr = 0.02, eps = 2 dr, py-pde's ScipySolver
  restarting LSODA at each saved time) and the new default (``transport='muscl'``: MUSCL
  upwinding, dr = 0.025, eps = dr, one LSODA run on the interleaved state with its banded
  Jacobian), side by side in one process, plus the new integrator with the old transport
  (attribution). For each: wall time, r_b error against the Lagrangian solver (801 nodes),
  interior profile errors, rhs and Jacobian counts; then the ratio and the bars
  (new wall <= 10 s, >= 5x faster than the old, r_b error <= 1e-3);
* ``order``: observed order in dx of the interior profiles (R0, lambda_g, v, c, sigma_tt on
  0.2 <= r <= r_b - 0.4, at tau = 1, 2, 3) for both transports at a fixed eps = 0.04
  (self-convergence: dx = 0.04, 0.02, 0.01, finer runs cell-averaged onto the coarse cells),
  and the total-variation check across the interface (no new oscillation);
* ``ladder``: a ladder of (dx, eps = eps_cells dx) for each transport at its default eps/dx:
  wall time, r_b(3), the max relative r_b error over tau against the Lagrangian run,
  interior profile errors and the observed order between rungs;
* ``cartesian``: the 2D CartesianGrid run(s) against the polar run at the same
  (dx, eps): r_b along x, y and diagonals, axisymmetry defect, wall time;
* ``stability``: the largest stable explicit Euler step dt* (bisection, to tau = 1,
  a run counts as stable when the health checks pass) versus dx and xi;
* ``small-eps``: what the mass drift and the interface width do below the smallest usable eps/dx.

Wall times depend on the machine load (2 shared cores here): compare ratios
within one run.

Usage: ``python benchmarks/eulerian_bench.py [--part compare|order|ladder|cartesian|stability|small-eps|all]
[--quick]`` (``all`` runs compare, order and ladder; the others by name).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import time
from pathlib import Path

import numpy as np

from chemomech import ConvergenceError, ModelParameters

#: the interior of the profile comparisons: r0 <= r <= r_b - CUT (the axis cells have an O(dx)
#: absolute error of the cylindrical finite-volume divergence, reported separately from r = 0)
AXIS_SKIP, CUT = 0.2, 0.4


def _reference(params, tau_end):
    from lagrangian import solve as lsolve

    return lsolve(params, tau_end=tau_end, save_every=0.1, nodes=801)


def _profile_error(eul, lag, name, r0, cut=CUT, taus=(1.0, 2.0, 3.0)):
    """Max over taus of max |eul - lag| / max |lag| on r0 <= r <= r_b - cut."""
    worst = 0.0
    for tau in taus:
        if tau > float(eul["tau"][-1]) + 1e-9:
            continue
        e = eul.sel(tau=tau, method="nearest")
        ll = lag.sel(tau=tau, method="nearest")
        r = eul["r"].values
        inside = (r >= r0) & (r < float(ll["r_b"]) - cut)
        ref = np.interp(r[inside], ll["r"].values, ll[name].values)
        worst = max(worst, float(np.max(np.abs(e[name].values[inside] - ref)) / np.max(np.abs(ref))))
    return worst


def _errors(eul, lag, cut=CUT):
    """r_b error (max relative over tau) and interior profile errors, with and without the axis cells."""
    rl = lag["r_b"].interp(tau=eul["tau"]).values
    out = {"rb_err": float(np.max(np.abs(eul["r_b"].values / rl - 1)))}
    for name in ("v", "c", "sigma_tt"):
        out[name + "_err"] = _profile_error(eul, lag, name, AXIS_SKIP, cut)
        out[name + "_err_with_axis"] = _profile_error(eul, lag, name, 0.0, cut)
    return out


def _mass_drift(ds):
    return float(np.max(np.abs(ds["mass"] - ds["mass"][0] - ds["mass_produced"]) / ds["mass"]))


def compare(quick=False):
    """Old default vs new default on the default scene, side by side (see module docstring)."""
    from eulerian import solve

    from comparisons.predict import expected_radius

    params = ModelParameters(friction=20.0)
    tau_end = 1.5 if quick else 3.0
    lag = _reference(params, tau_end)
    rb = expected_radius(params, tau_end)  # as `biofilm run eulerian` sizes the domain
    solve(params, tau_end=0.2, save_every=0.1, expected_radius=rb)  # compile / load the kernels first
    solve(params, tau_end=0.2, save_every=0.1, expected_radius=rb, transport="upwind")
    schemes = [("old default", dict(transport="upwind")),
               ("new default", dict()),
               ("old transport, new integrator", dict(transport="upwind", integrator="banded", cells=None))]
    rows = []
    for label, kw in schemes:
        kw = dict(kw)
        if kw.get("cells", 0) is None:  # the old grid (dr = 0.02, eps = 2 dr) with the banded integrator
            from eulerian.defaults import LEGACY

            kw.pop("cells")
            domain = rows[0]["domain"]
            kw.update(cells=int(math.ceil(domain / LEGACY["polar"]["dr"])), domain=domain)
        t0 = time.perf_counter()
        ds = solve(params, tau_end=tau_end, save_every=0.1, expected_radius=rb, **kw)
        wall = time.perf_counter() - t0
        a = ds.attrs
        row = dict(scheme=label, transport=a["transport"], integrator=a["integrator"], cells=int(a["cells"]),
                   dx=round(a["domain"] / a["cells"], 5), eps=round(float(a["interface_width"]), 5),
                   domain=float(a["domain"]), wall_s=round(wall, 2), solver_wall_s=round(float(a["wall_time_s"]), 2),
                   rhs=int(a.get("stats_rhs", -1)), jacobians=int(a.get("stats_jacobians", -1)),
                   r_b_end=float(ds["r_b"][-1]), r_b_lagrangian=float(lag["r_b"][-1]), mass_drift=_mass_drift(ds),
                   **_errors(ds, lag))
        rows.append(row)
        print(row, flush=True)
    old, new = rows[0], rows[1]
    speedup = old["wall_s"] / new["wall_s"]
    print()
    print(f"{'scheme':32s} {'cells':>5s} {'dx':>6s} {'eps':>6s} {'wall s':>7s} {'r_b err':>9s} {'v err':>8s} "
          f"{'c err':>8s} {'s_tt err':>8s} {'rhs':>6s} {'jac':>5s}")
    for r in rows:
        print(f"{r['scheme']:32s} {r['cells']:5d} {r['dx']:6.3f} {r['eps']:6.3f} {r['wall_s']:7.2f} {r['rb_err']:9.2e} "
              f"{r['v_err']:8.2e} {r['c_err']:8.2e} {r['sigma_tt_err']:8.2e} {r['rhs']:6d} {r['jacobians']:5d}")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"speed-up new vs old default: {speedup:.1f}x (load average {load:.1f} on {os.cpu_count()} cores)")
    ok = new["wall_s"] <= 10.0 and speedup >= 5.0 and new["rb_err"] <= 1e-3
    print(f"bars (new wall <= 10 s, >= 5x faster, r_b err <= 1e-3): {'met' if ok else 'NOT met'}")
    for r in rows:
        r["speedup_vs_old"] = round(old["wall_s"] / r["wall_s"], 2)
    return rows


def _coarsen(u, k):
    """Cell averages of u over groups of k cells (finite-volume restriction to a k-times coarser grid)."""
    m = u.size // k
    return u[: m * k].reshape(m, k).mean(axis=1)


def _total_variation_excess(ds):
    """Max over saves of the total variation of lambda_g and of the phase field across the interface
    (r_b +- 0.5) minus their monotone variation |f(left) - f(right)|: zero when there is no oscillation."""
    r = ds["r"].values
    worst = {"phase": 0.0, "R0": 0.0}
    for j in range(ds.sizes["tau"]):
        rb = float(ds["r_b"].values[j])
        sel = (r > rb - 0.5) & (r < rb + 0.5)
        for k in worst:
            f = ds[k].values[j][sel]
            worst[k] = max(worst[k], float(np.sum(np.abs(np.diff(f))) - abs(f[-1] - f[0])))
    return worst


def order(quick=False):
    """Observed order in dx of the interior profiles at fixed eps, both transports (see module docstring)."""
    from eulerian import solve

    params = ModelParameters(friction=20.0)
    tau_end = 1.5 if quick else 3.0
    eps, domain = 0.04, (3.0 if quick else 5.4)
    dxs = (0.04, 0.02) if quick else (0.04, 0.02, 0.01)
    taus = (1.0, 1.5) if quick else (1.0, 2.0, 3.0)
    rows = []
    for transport in ("upwind", "muscl"):
        runs = []
        for dx in dxs:
            t0 = time.perf_counter()
            ds = solve(params, tau_end=tau_end, save_every=0.5, cells=int(round(domain / dx)), domain=domain,
                       interface_width=eps, transport=transport, integrator="banded", expected_radius=4.0)
            runs.append((dx, ds, time.perf_counter() - t0))
        coarse = runs[0][1]
        r = coarse["r"].values
        row = dict(transport=transport, eps=eps, dxs=" ".join(map(str, dxs)),
                   walls=" ".join(f"{w:.1f}" for _, _, w in runs))
        for name in ("R0", "growth_stretch", "v", "c", "sigma_tt"):
            diffs, diffs_axis = [], []
            for (dx_a, a, _), (dx_b, b, _) in zip(runs[:-1], runs[1:]):
                d = d_axis = 0.0
                for tau in taus:
                    ea, eb = a.sel(tau=tau, method="nearest"), b.sel(tau=tau, method="nearest")
                    ua = _coarsen(ea[name].values, int(round(dxs[0] / dx_a)))
                    ub = _coarsen(eb[name].values, int(round(dxs[0] / dx_b)))
                    rb = min(float(ea["r_b"]), float(eb["r_b"]))
                    n = min(ua.size, ub.size)
                    scale = np.nanmax(np.abs(ub[:n]))
                    inside = (r[:n] >= AXIS_SKIP) & (r[:n] < rb - CUT)
                    with_axis = r[:n] < rb - CUT
                    d = max(d, float(np.max(np.abs(ua[:n] - ub[:n])[inside])) / scale)
                    d_axis = max(d_axis, float(np.max(np.abs(ua[:n] - ub[:n])[with_axis])) / scale)
                diffs.append(d)
                diffs_axis.append(d_axis)
            row[name + "_diffs"] = " ".join(f"{x:.2e}" for x in diffs)
            if len(diffs) > 1:
                row[name + "_order"] = round(math.log(diffs[-2] / diffs[-1]) / math.log(2.0), 2)
                row[name + "_order_with_axis"] = round(math.log(diffs_axis[-2] / diffs_axis[-1]) / math.log(2.0), 2)
        tv = _total_variation_excess(runs[-1][1])
        row.update(tv_excess_phase=tv["phase"], tv_excess_R0=tv["R0"])
        rows.append(row)
        print(row, flush=True)
    return rows


def ladder(quick=False):
    from eulerian import solve
    from eulerian.defaults import DEFAULTS, LEGACY

    params = ModelParameters(friction=20.0)
    tau_end = 1.5 if quick else 3.0
    lag = _reference(params, tau_end)
    rows = []
    domain = 3.1 if quick else 5.6
    plans = {"upwind": (LEGACY["polar"]["eps_cells"], (0.08, 0.04) if quick else (0.08, 0.04, 0.02, 0.01)),
             "muscl": (DEFAULTS["polar"]["eps_cells"], (0.06, 0.03) if quick else (0.06, 0.045, 0.03, 0.02, 0.015))}
    for transport, (k, dxs) in plans.items():
        sub = []
        for dx in dxs:
            cells = int(round(domain / dx))
            t0 = time.perf_counter()
            ds = solve(params, tau_end=tau_end, save_every=0.1, cells=cells, domain=domain, interface_width=k * dx,
                       transport=transport, integrator="banded", expected_radius=float(lag["r_b"][-1]))
            wall = time.perf_counter() - t0
            row = dict(grid="polar", transport=transport, dx=dx, eps=k * dx, cells=cells, wall_s=round(wall, 2),
                       r_b_end=float(ds["r_b"][-1]), r_b_lagrangian=float(lag["r_b"][-1]),
                       mass_drift=_mass_drift(ds), **_errors(ds, lag))
            sub.append(row)
            print(row, flush=True)
        for a, b in zip(sub[:-1], sub[1:]):
            for key in ("rb_err", "v_err", "c_err", "sigma_tt_err"):
                b["order_" + key] = math.log(a[key] / b[key]) / math.log(a["dx"] / b["dx"])
        rows += sub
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
                  interface_width=eps, method="runge-kutta", check_domain=False)
        wall_c = time.perf_counter() - t0
        t0 = time.perf_counter()
        p = solve(params, tau_end=tau_end, save_every=0.5, cells=int(round(domain / dx)), domain=domain,
                  interface_width=eps, transport=c.attrs["transport"], check_domain=False)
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
                   method="explicit", dt=dt, transport="upwind", check_domain=False)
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
        for transport in ("upwind", "muscl"):
            try:
                ds = solve(params, tau_end=1.0, save_every=0.1, cells=100, domain=2.6,
                           interface_width=ratio * 0.026, width_tolerance=1e9, mass_tolerance=1e9,
                           transport=transport, integrator="banded", check_domain=False)
                drift = _mass_drift(ds)
                wr = float(np.max(ds["interface_width"]) / (2 * math.atanh(0.8) * ratio * 0.026))
                rows.append(dict(eps_over_dx=ratio, transport=transport, r_b=float(ds["r_b"][-1]), mass_drift=drift,
                                 width_ratio=wr, outcome="ran (checks disabled)"))
            except ConvergenceError as exc:
                rows.append(dict(eps_over_dx=ratio, transport=transport, outcome=str(exc)))
            print(rows[-1], flush=True)
    return rows


def _save(rows, path):
    keys = sorted({k for r in rows for k in r})
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}")


PARTS = {"compare": compare, "order": order, "ladder": ladder, "cartesian": cartesian, "stability": stability,
         "small-eps": small_eps}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", default="all", choices=(*PARTS, "all"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path, default=Path(__file__).parent / "results")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    chosen = ("compare", "order", "ladder") if args.part == "all" else (args.part,)
    for name in chosen:
        _save(PARTS[name](quick=args.quick), args.out / f"eulerian_{name.replace('-', '_')}.csv")


if __name__ == "__main__":
    main()
