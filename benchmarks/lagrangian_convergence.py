"""Accuracy versus cost of the Lagrangian solver on the default scene (xi = 20, tau 0 -> 5).

A ladder of (nodes, rtol) settings, each run timed (solver wall time, imports excluded,
best of --repeat runs), and its error against the finest run of the ladder in
r_b(tau = 5), sigma_tt(R0 = 0, tau = 5) and the nutrient profile c(r, tau = 5) (max abs
difference on the current radius, r / r_b in [0, 1]). For scale, the same semi-discrete
system is also integrated with scipy's BDF (sparse finite-difference Jacobian of the
same banded pattern), side by side in the same process. Writes
``OUT/lagrangian_convergence.csv`` and ``OUT/lagrangian_convergence.png``.

Run: ``python benchmarks/lagrangian_convergence.py [--out results/benchmarks] [--repeat 3] [--quick]``
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numpy as np

LADDER = [(31, 3e-4), (51, 1e-4), (71, 5e-5), (101, 3e-5), (151, 1e-5), (201, 5e-6), (401, 1e-6), (801, 2e-7)]
FINEST = (1601, 1e-8)


def _quantities(ds):
    last = ds.isel(tau=-1)
    x = last.r.values / float(last.r_b)
    grid = np.linspace(0, 1, 1001)
    return float(last.r_b), float(last.sigma_tt[0]), np.interp(grid, x, last.c.values)


def _timed(fn, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        out = fn()
        best = min(best, out.attrs["wall_time_s"] if hasattr(out, "attrs") and "wall_time_s" in out.attrs else np.inf)
    return out, best


def scipy_bdf(nodes, rtol, grading=None):
    """The same P1 semi-discretisation integrated by scipy's BDF with a sparse Jacobian pattern."""
    import scipy.sparse as sp
    from scipy.integrate import solve_ivp

    from chemomech import ModelParameters
    from lagrangian.defaults import DEFAULT_GRADING
    from lagrangian.mesh import graded_mesh
    from lagrangian.model import ForceBalanceModel

    p = ModelParameters()
    model = ForceBalanceModel(graded_mesh(nodes, grading or DEFAULT_GRADING), p, p.growth_law())
    n = model.n
    pattern = sp.diags([np.ones(n - abs(k)) for k in range(-model.kl, model.ku + 1)],
                       list(range(-model.kl, model.ku + 1)), shape=(n, n))
    t0 = time.perf_counter()
    sol = solve_ivp(lambda t, y: model.rhs(y), (0, 5.0), model.initial_state(), method="BDF", rtol=rtol,
                    atol=rtol, jac_sparsity=pattern)
    wall = time.perf_counter() - t0
    y = sol.y[:, -1]
    f = model.fields(y)
    x = f["r"] / f["r"][-1]
    grid = np.linspace(0, 1, 1001)
    return (f["r"][-1], f["sigma_tt"][0], np.interp(grid, x, f["c"])), wall, sol.nfev


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("results/benchmarks"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="short ladder, finest (401, 1e-6)")
    args = ap.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from chemomech import ModelParameters
    from lagrangian import DEFAULT_NODES, DEFAULT_RTOL, solve

    ladder = LADDER[:5] if args.quick else LADDER
    finest = (401, 1e-6) if args.quick else FINEST
    p = ModelParameters()
    solve(p, nodes=31, rtol=1e-3)  # warm-up (imports, caches)
    ref_ds = solve(p, nodes=finest[0], rtol=finest[1])
    rb_ref, st_ref, c_ref = _quantities(ref_ds)
    print(f"finest: nodes {finest[0]}, rtol {finest[1]:g}: r_b(5) = {rb_ref:.8f}, sigma_tt(0,5) = {st_ref:.8f}, "
          f"{ref_ds.attrs['wall_time_s']:.2f} s, {ref_ds.attrs['stats_steps']} steps")
    rows = []
    hdr = f"{'solver':<10}{'nodes':>6}{'rtol':>9}{'wall s':>9}{'steps':>7}{'err r_b':>10}{'err s_tt0':>11}{'err c':>10}"
    print(hdr)
    for nodes, rtol in ladder:
        ds, wall = _timed(lambda: solve(p, nodes=nodes, rtol=rtol), args.repeat)
        rb, st, c = _quantities(ds)
        row = dict(solver="trbdf2", nodes=nodes, rtol=rtol, wall_s=wall, steps=int(ds.attrs["stats_steps"]),
                   err_rb=abs(rb / rb_ref - 1), err_sigma_tt0=abs(st / st_ref - 1), err_c=float(np.abs(c - c_ref).max()),
                   default=int(nodes == DEFAULT_NODES and rtol == DEFAULT_RTOL))
        rows.append(row)
        print(f"{'trbdf2':<10}{nodes:>6}{rtol:>9.0e}{wall:>9.4f}{row['steps']:>7}{row['err_rb']:>10.2e}"
              f"{row['err_sigma_tt0']:>11.2e}{row['err_c']:>10.2e}" + ("  <- default" if row["default"] else ""))
    for nodes, rtol in ((DEFAULT_NODES, 1e-4), (DEFAULT_NODES, 1e-5), (201, 1e-5)):
        best, out = np.inf, None
        for _ in range(args.repeat):
            q, wall, nfev = scipy_bdf(nodes, rtol)
            best = min(best, wall)
        rb, st, c = q
        row = dict(solver="scipy_bdf", nodes=nodes, rtol=rtol, wall_s=best, steps=int(nfev),
                   err_rb=abs(rb / rb_ref - 1), err_sigma_tt0=abs(st / st_ref - 1),
                   err_c=float(np.abs(c - c_ref).max()), default=0)
        rows.append(row)
        print(f"{'scipy_bdf':<10}{nodes:>6}{rtol:>9.0e}{best:>9.4f}{nfev:>7}{row['err_rb']:>10.2e}"
              f"{row['err_sigma_tt0']:>11.2e}{row['err_c']:>10.2e}  (nfev in 'steps')")
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "lagrangian_convergence.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for solver, mk in (("trbdf2", "o-"), ("scipy_bdf", "s--")):
        sel = [r for r in rows if r["solver"] == solver]
        wall = [r["wall_s"] for r in sel]
        for key, col in (("err_rb", "C0"), ("err_sigma_tt0", "C1"), ("err_c", "C2")):
            ax.loglog(wall, [max(r[key], 1e-12) for r in sel], mk, color=col, ms=4,
                      label=f"{key} ({solver})")
    d = [r for r in rows if r["default"]]
    if d:
        ax.loglog([d[0]["wall_s"]], [max(d[0]["err_rb"], d[0]["err_sigma_tt0"])], "k*", ms=12, label="default")
    ax.axhline(2e-3, color="0.5", ls=":", lw=1)
    ax.axvline(0.3, color="0.5", ls=":", lw=1)
    ax.set(xlabel="solver wall time (s)", ylabel="error vs finest run",
           title=f"Lagrangian default scene (xi = 20, tau 0-5); finest N = {finest[0]}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out / "lagrangian_convergence.png", dpi=120)
    print(f"wrote {args.out / 'lagrangian_convergence.csv'} and .png")
    return rows


if __name__ == "__main__":
    main()
