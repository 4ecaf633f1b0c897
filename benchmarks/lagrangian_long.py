"""Refinement of the Lagrangian solver's long scene (issue 29 item 1): r_b and sigma_tt(0) to tau = 20.

    python benchmarks/lagrangian_long.py [--nodes 101 201 401 801] [--tau-end 20]

Prints, per node count, r_b and sigma_tt(0) at tau = 5, 8, 10, 12, 16, 20, the rezones, steps and
wall time (one process, runs one after another), and each run's relative r_b difference to the
finest. The default scene (xi = 20) rezones first at tau ~ 5 (`lagrangian.remesh`).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import lagrangian
from chemomech import ModelParameters

TAUS = (5.0, 8.0, 10.0, 12.0, 16.0, 20.0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, nargs="+", default=[101, 201, 401, 801])
    ap.add_argument("--tau-end", type=float, default=20.0)
    args = ap.parse_args(argv)
    taus = [t for t in TAUS if t <= args.tau_end]
    rows = {}
    for n in args.nodes:
        t0 = time.perf_counter()
        ds = lagrangian.solve(ModelParameters(), tau_end=args.tau_end, save_every=1.0, nodes=n)
        wall = time.perf_counter() - t0
        rb = ds.r_b.sel(tau=taus).values
        s0 = ds.sigma_tt.sel(tau=taus).values[:, 0]
        rows[n] = rb
        print(f"{n:5d} nodes  r_b {np.array2string(rb, precision=4)}  sigma_tt(0) "
              f"{np.array2string(s0, precision=3)}  rezones {ds.attrs['stats_rezones']}  steps "
              f"{ds.attrs['stats_steps']}  wall {wall:.1f} s", flush=True)
    finest = max(rows)
    print(f"tau {taus}: |r_b / r_b({finest} nodes) - 1|")
    for n, rb in rows.items():
        print(f"{n:5d} nodes  {np.array2string(np.abs(rb / rows[finest] - 1), precision=2)}")


if __name__ == "__main__":
    main()
