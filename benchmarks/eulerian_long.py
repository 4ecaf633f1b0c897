"""The Eulerian polar grid on the long scene (issue 29 item 1): r_b to tau = 10 against the Lagrangian.

Default parameters (xi = 20), the polar grid's default cells (dr = eps = 0.03) on a domain sized by
the converged Lagrangian r_b(tau_end), against the Lagrangian solver at 401 nodes (converged: 801
nodes agree to 3e-4 at tau = 10). Prints r_b of both every 0.5 tau, the relative difference, the
walls and LSODA's counts. Optional: ``--cells N --eps E`` for another Eulerian resolution.

    python benchmarks/eulerian_long.py [--tau-end 10] [--cells N] [--eps E]
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau-end", type=float, default=10.0)
    ap.add_argument("--cells", type=int, default=None)
    ap.add_argument("--eps", type=float, default=None)
    a = ap.parse_args(argv)

    from chemomech import ModelParameters
    from eulerian import solve as esolve
    from lagrangian import solve as lsolve

    params = ModelParameters()
    t0 = time.perf_counter()
    lag = lsolve(params, tau_end=a.tau_end, save_every=0.5, nodes=401, progress=False)
    wall_l = time.perf_counter() - t0
    rb_l = lag.r_b.values
    t0 = time.perf_counter()
    try:
        eul = esolve(params, tau_end=a.tau_end, save_every=0.5, expected_radius=float(rb_l[-1]),
                     cells=a.cells, interface_width=a.eps, progress=False)
        rb_e, failure = eul.r_b.values, None
    except Exception as exc:  # noqa: BLE001 - the failure is the measurement
        eul, rb_e, failure = None, None, f"{type(exc).__name__}: {exc}"
    wall_e = time.perf_counter() - t0
    print(f"Lagrangian 401 nodes: {wall_l:.1f} s; Eulerian polar: {wall_e:.1f} s"
          + (f", {eul.r.size} cells on [0, {float(eul.r[-1]) + float(eul.r[0]):.2f}], "
             f"stats { {k[6:]: int(v) for k, v in eul.attrs.items() if k.startswith('stats_')} }" if eul is not None
             else f" (failed: {failure})"))
    print(" tau   r_b Lagrangian   r_b Eulerian   difference")
    for k, t in enumerate(lag.tau.values):
        if rb_e is not None and k < rb_e.size:
            print(f"{t:4.1f}   {rb_l[k]:14.5f}   {rb_e[k]:12.5f}   {(rb_e[k] - rb_l[k]) / rb_l[k]:+.2e}")
        else:
            print(f"{t:4.1f}   {rb_l[k]:14.5f}")


if __name__ == "__main__":
    main()
