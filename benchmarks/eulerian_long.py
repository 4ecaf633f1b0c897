"""The Eulerian polar grid on the long scene (issue 29 item 1): r_b to tau = 10 against the Lagrangian, refined.

Default parameters (xi = 20) on a domain sized by the Lagrangian r_b(tau_end), against the Lagrangian
solver at 401 nodes (converged: 801 nodes agree to 3e-4 at tau = 10). Two Eulerian resolutions by
default, the polar grid's default cells (dr = eps = 0.03) and dr = eps = 0.015, so that the print shows
the refinement; each with the relabelling of the reference map at its default threshold
(`eulerian.solver.RELABEL_SLOPE`; ``--no-relabel`` for none). Prints r_b of every run every 0.5 tau,
the relative differences, the observed order between the two resolutions, the walls and LSODA's counts.

    python benchmarks/eulerian_long.py [--tau-end 10] [--widths 0.03 0.015] [--no-relabel] [--layer-growth]

Measured (2-core VM, load 2-5; docs/eulerian.md, "The long scene"): r_b error at tau = 10 -2.04e-2
(0.03, 155 s) and -1.08e-2 (0.015, 1,050 s), first order; with --layer-growth -4.56e-3 at 0.03 (215 s).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau-end", type=float, default=10.0)
    ap.add_argument("--widths", type=float, nargs="+", default=[0.03, 0.015],
                    help="dr = eps of each Eulerian run (default: 0.03, the default cells, and 0.015)")
    ap.add_argument("--no-relabel", action="store_true", help="never relabel the reference map")
    ap.add_argument("--layer-growth", action="store_true",
                    help="solve(layer_growth=True): the growth reads the layer's outer nutrient, continued into the ghost")
    a = ap.parse_args(argv)

    from chemomech import ModelParameters
    from eulerian import solve as esolve
    from eulerian.solver import RELABEL_SLOPE
    from lagrangian import solve as lsolve

    params = ModelParameters()
    t0 = time.perf_counter()
    lag = lsolve(params, tau_end=a.tau_end, save_every=0.5, nodes=401, progress=False)
    print(f"Lagrangian 401 nodes: {time.perf_counter() - t0:.1f} s")
    rb_l = lag.r_b.values
    runs = []
    for h in a.widths:
        t0 = time.perf_counter()
        try:
            kw = dict(tau_end=a.tau_end, save_every=0.5, expected_radius=float(rb_l[-1]), interface_width=h,
                      relabel=None if a.no_relabel else RELABEL_SLOPE, layer_growth=a.layer_growth,
                      progress=False)
            domain = None
            if h != 0.03:   # the default domain, cut into cells of h
                probe = esolve(params, **dict(kw, tau_end=1e-3, save_every=1e-3))
                domain = float(probe.attrs["domain"])
                kw["cells"] = int(round(domain / h))
            eul = esolve(params, **kw)
            rb_e, failure = eul.r_b.values, None
        except Exception as exc:  # noqa: BLE001 - the failure is the measurement
            eul, rb_e, failure = None, None, f"{type(exc).__name__}: {exc}"
        wall = time.perf_counter() - t0
        runs.append(rb_e)
        print(f"Eulerian dr = eps = {h:g}: {wall:.1f} s"
              + (f", {eul.r.size} cells on [0, {float(eul.attrs['domain']):.2f}], "
                 f"stats { {k[6:]: int(v) for k, v in eul.attrs.items() if k.startswith('stats_')} }"
                 if eul is not None else f" (failed: {failure})"))
    head = "".join(f"   E {h:<6g} diff    " for h in a.widths)
    print(" tau   r_b Lagrangian" + head + ("  order" if len(a.widths) == 2 else ""))
    for k, t in enumerate(lag.tau.values):
        line = f"{t:4.1f}   {rb_l[k]:14.5f}"
        errs = []
        for rb in runs:
            if rb is not None and k < rb.size:
                e = (rb[k] - rb_l[k]) / rb_l[k]
                errs.append(e)
                line += f"   {rb[k]:9.5f} {e:+.2e}"
            else:
                errs.append(None)
                line += " " * 22
        if len(errs) == 2 and None not in errs and errs[1] != 0 and abs(errs[0]) > 1e-4:
            line += f"   {math.log(abs(errs[0] / errs[1])) / math.log(a.widths[0] / a.widths[1]):5.2f}"
        print(line)


if __name__ == "__main__":
    main()
