"""The Cartesian grid's implicit integrator against today's RK23, side by side in one run.

The default Cartesian scene (xi = 20, tau 0 -> `--tau-end`, the default grid of
`eulerian.defaults.TABLE['cartesian']`: dx = eps = 0.1, MUSCL; 240 x 240 cells for tau 0-3) is run
with scipy's RK23 (the Cartesian default, ``integrator=None``) and with ``integrator='sparse'``
(BDF with the sparse Jacobian and its Newton matrix's factorisation kept across steps,
`eulerian.sparse_bdf`, `eulerian.solver._integrate_sparse_cartesian`), both at the solver's default
tolerances unless ``--rtol`` is given. Printed per run: wall time of the integration (the kernel
compiled beforehand by a tiny warm-up run), rate calls of the integrator, Jacobians (and the rate
calls spent in them), factorisations, GMRES iterations, steps, and the r_b error against the
Lagrangian reference (`lagrangian.solve`, 401 nodes, rtol 1e-7): the largest relative error over
the saved times tau >= 0.5 (the measure of `comparisons.studies.TARGETS['eulerian-cartesian']`) and
the one at tau_end. One BLAS thread (below). The load is the 1-minute load average of the 2-core
machine, the mean of its values at the start and the end of the run.

Measured (rtol 1e-5; each line one run, the machine shared with other work):

=========================================  ======  =====  =====  ====  ======  =====  ==================  ====
run                                        wall s  rhs    jac    LU    krylov  steps  r_b err (>=0.5; end)  load
=========================================  ======  =====  =====  ====  ======  =====  ==================  ====
tau 0-1, 80^2: scipy BDF (before)          219.8   869    107    164   -       219    8.65e-3; -4.95e-3   1.5-2.2
tau 0-1, 80^2: RK23 (before)               10.6    3272   0      0     -       1056   8.65e-3; -4.95e-3   1.5-2.2
tau 0-1, 80^2: RK23, growing ghost flow    15.7    680    0      0     -       222    8.48e-3; -4.73e-3   7.1
tau 0-1, 80^2: kept LU, BLAS threads       187.7   228    20     1     1585    71     8.48e-3; -4.73e-3   5.7
tau 0-1, 80^2, one run, one BLAS thread:   2.4     680    0      0     -       222    8.48e-3; -4.73e-3   2.7
  RK23, growing ghost flow
  sparse (ILU kept, GMRES)                 12.3    227    20     8     876     71     8.48e-3; -4.73e-3   2.8
tau 0-3, 240^2: RK23 (before, issue 26)    474     51431  0      0     -       14910  -                   -
tau 0-3, 240^2: RK23, growing ghost flow,  410.6   3173   0      0     -       1052   8.48e-3; +4.40e-3   7.1
  BLAS threads
tau 0-3, 240^2: RK23, growing ghost flow,  101.4   3173   0      0     -       1052   8.48e-3; +4.40e-3   4.6
  one BLAS thread
=========================================  ======  =====  =====  ====  ======  =====  ==================  ====

To tau 0.5 at 80^2 cells (one BLAS thread, load ~4): the kept complete LU 20.4 s (1 LU, 812 GMRES
iterations, 40 steps, 11 Jacobians), an incomplete LU refreshed after solves of > 6 iterations 10.5 s
(3 ILUs, 495 iterations, the same 40 steps, r_b equal to 4e-10); the Jacobians (45 rate calls each)
are now as dear as the linear algebra. The kept complete LU on the full scene (240^2) had not
finished after 10 min of wall (stopped; 2 GB of LU fill), nor the ILU after 6.5 min (stopped; RK23
takes 101 s there). With the ghost flow growing, RK23's step is no longer set by the ghost material
(1,052 steps to tau 3) and the implicit path does not pay: its 20 Jacobians to tau 1 (900 rate calls)
alone cost more than RK23's whole run (680 rate calls). The 30 s target for tau 0-3 is not met by
either integrator on this machine.

    nice -n 10 python benchmarks/cartesian_implicit.py                 # tau 0-3, both
    nice -n 10 python benchmarks/cartesian_implicit.py --tau-end 1 --runs sparse
"""

from __future__ import annotations

import argparse
import os
import time

# one BLAS thread, set before numpy loads OpenBLAS: on the 2 shared cores its threads made GMRES's
# vector products and the LU solves 3x slower (80^2 cells to tau 0.5: 80 s against 26 s; a 32k dot
# product 94 us against 15 us at load ~5); RK23's norms run on the same setting
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from chemomech import ModelParameters  # noqa: E402

RUNS = {"rk23": {}, "sparse": {"integrator": "sparse"}}


def _warm_up():
    """Compile (or load from numba's cache) the Cartesian kernel outside the timed runs."""
    from eulerian import solve

    kw = dict(tau_end=0.02, save_every=0.01, grid="cartesian", cells=20, domain=4.0, interface_width=0.4, dataset=False,
              check_domain=False)
    solve(ModelParameters(friction=20.0), **kw)
    solve(ModelParameters(friction=20.0), integrator="sparse", **kw)


def rb_errors(res, lag_tau, lag_rb, start=0.5):
    """(max relative r_b error over the saved tau >= start, the relative error at the last saved tau)."""
    tau = np.asarray(res.coords["tau"])
    rb = np.asarray(res.variables["r_b"][1])
    ref = np.interp(tau, lag_tau, lag_rb)
    rel = rb / ref - 1.0
    keep = tau >= start - 1e-9
    return float(np.max(np.abs(rel[keep]))), float(rel[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau-end", type=float, default=3.0, help="final time (default 3, the default scene)")
    ap.add_argument("--save-every", type=float, default=0.1, help="saved interval (default 0.1)")
    ap.add_argument("--runs", default="rk23,sparse", help="comma list of rk23, sparse (default both)")
    ap.add_argument("--rtol", type=float, default=None, help="relative tolerance of both (default the solver's)")
    ap.add_argument("--cells", type=int, default=None, help="cells per side (default the table's grid)")
    args = ap.parse_args(argv)
    runs = [r.strip() for r in args.runs.split(",") if r.strip()]
    for r in runs:
        if r not in RUNS:
            raise SystemExit(f"--runs: {r!r} is not one of {', '.join(RUNS)}")

    import lagrangian
    from eulerian import solve

    params = ModelParameters(friction=20.0)
    t0 = time.perf_counter()
    lag = lagrangian.solve(params, tau_end=args.tau_end, save_every=args.save_every, nodes=401, rtol=1e-7,
                           dataset=False)
    wall_lag = time.perf_counter() - t0
    lag_tau, lag_rb = np.asarray(lag.coords["tau"]), np.asarray(lag.variables["r_b"][1])
    _warm_up()
    extra = {} if args.rtol is None else {"rtol": args.rtol}
    if args.cells is not None:
        extra["cells"] = args.cells
    rows = []
    for name in runs:
        load0 = os.getloadavg()[0]
        res = solve(params, tau_end=args.tau_end, save_every=args.save_every, grid="cartesian", dataset=False,
                    **RUNS[name], **extra)
        a = res.attrs
        err, err_end = rb_errors(res, lag_tau, lag_rb)
        stats = {k[len("stats_"):]: v for k, v in a.items() if k.startswith("stats_")}
        rows.append(dict(run=name, integrator=a.get("integrator"), cells=a.get("cells"), wall=a.get("wall_time_s"),
                         rhs=stats.get("rhs"), jac=stats.get("jacobians", 0), jac_rhs=stats.get("jacobian_rhs", 0),
                         lu=stats.get("lu", 0), krylov=stats.get("krylov", 0), steps=stats.get("steps"), err=err, err_end=err_end,
                         load=0.5 * (load0 + os.getloadavg()[0])))
        print(f"done {name}: {rows[-1]}", flush=True)
    print(f"\nCartesian default scene, xi = 20, tau 0-{args.tau_end:g}; Lagrangian reference 401 nodes, "
          f"rtol 1e-7 ({wall_lag:.1f} s); {os.cpu_count()} cores")
    head = (f"{'run':8s} {'integrator':>11s} {'cells':>6s} {'wall s':>8s} {'rhs':>7s} {'jac':>5s} {'jac rhs':>8s} "
            f"{'LU':>5s} {'krylov':>6s} {'steps':>6s} {'r_b err':>9s} {'at end':>9s} {'load':>5s}")
    print(head)
    for r in rows:
        print(f"{r['run']:8s} {str(r['integrator']):>11s} {str(r['cells']):>6s} {r['wall']:8.1f} {r['rhs']!s:>7s} "
              f"{r['jac']!s:>5s} {r['jac_rhs']!s:>8s} {r['lu']!s:>5s} {r['krylov']!s:>6s} {r['steps']!s:>6s} {r['err']:9.2e} "
              f"{r['err_end']:+9.2e} {r['load']:5.1f}")
    return rows


if __name__ == "__main__":
    main()
