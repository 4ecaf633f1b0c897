"""A friction sweep on a Dask cluster through the project's sweep runner (main Fig. 3D-F).

What it shows
-------------
`comparisons.sweep.run_sweep` maps a module-level task over a list of keyword dictionaries,
caches every finished run at once (an interrupted sweep resumes) and runs the tasks on local
processes or on a Dask distributed cluster (``scheduler=``: an address or a
``distributed.Client``). Here the task is `comparisons.studies.lagrangian_profile`, the
Lagrangian state at t = 30 h, the one behind ``biofilm figure fig3``'s xi sweep, over the
friction xi = e^0.7 ... e^5.3 (2 to 200). For each xi the script prints the radius r_b, where the
hoop compression is largest (r*/r_b) and the hoop stress |sigma_tt| at the centre and at the
edge, in kPa (G_b = 1 kPa). The paper's reading (main Fig. 3F): at low friction the edge is the
more compressed, at high friction the centre, which decides where the first radial wrinkles
appear; it puts the transition near 0.7 % agar (xi ~ 20). The script prints where the sweep
finds it by two measures: the centre's |sigma_tt| overtaking the edge's, and r* reaching the
centre.

The cluster: ``--scheduler ADDRESS`` (e.g. ``tcp://HOST:8786``, as ``biofilm figure fig3
--scheduler``) uses a running cluster; without it the script starts a local one
(``distributed.LocalCluster``): one worker process per core, or with ``--quick`` one worker of two
threads in this process (starting worker processes costs seconds of imports, more than the quick
runs). If ``dask.distributed`` is not installed the script says so and uses the runner's local
process pool instead (the same results).

Run
---
    python examples/02_sweep_on_dask.py                 # 19 frictions, 101 nodes
    python examples/02_sweep_on_dask.py --quick         # 5 frictions, 51 nodes, seconds
    python examples/02_sweep_on_dask.py --scheduler tcp://HOST:8786

``--out DIR`` (default ``./examples-output/02_sweep_on_dask``) holds the sweep's cache
(``cache/``; rerunning reads it) and the table ``sweep.csv``.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
from pathlib import Path

NAME = "02_sweep_on_dask"
#: the time of the sweep (h), as main Fig. 3D-F
T_SWEEP_H = 30.0


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="5 frictions at 51 nodes, an in-process cluster")
    ap.add_argument("--out", type=Path, default=Path("examples-output") / NAME, help="folder for cache and table")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="a running Dask scheduler (tcp://HOST:PORT); default: start a local cluster")
    return ap.parse_args(argv)


@contextlib.contextmanager
def dask_client(scheduler, *, quick):
    """A ``distributed.Client`` on ``scheduler`` or on a new local cluster; None without dask.distributed."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        print("dask.distributed is not installed: running on the sweep runner's local process pool instead")
        yield None, "local process pool (no dask.distributed)"
        return
    if scheduler is not None:
        with Client(scheduler, timeout=30) as client:
            yield client, f"Dask scheduler {scheduler}"
        return
    if quick:
        kw, what = dict(n_workers=1, threads_per_worker=2, processes=False), "local Dask cluster: 1 worker, 2 threads, in process"
    else:
        kw, what = dict(threads_per_worker=1, processes=True), "local Dask cluster: one worker process per core"
    with LocalCluster(dashboard_address=None, **kw) as cluster, Client(cluster) as client:
        yield client, f"{what} (workers: {len(client.scheduler_info()['workers'])})"


def main(argv=None):
    """Run the sweep; print and return r_b, r*/r_b and the hoop stresses per friction."""
    import numpy as np

    from chemomech import Scales
    from comparisons.analysis import max_hoop_compression
    from comparisons.studies import lagrangian_profile
    from comparisons.sweep import run_sweep

    args = parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    xis = np.exp(np.linspace(0.7, 5.3, 5 if args.quick else 19))
    nodes = 51 if args.quick else 101
    tau = float(sc.from_h(T_SWEEP_H))
    tasks = [dict(friction=float(xi), tau=tau, nodes=nodes) for xi in xis]
    with dask_client(args.scheduler, quick=args.quick) as (client, where):
        print(f"sweep of {len(tasks)} Lagrangian runs ({nodes} nodes) to {T_SWEEP_H:g} h on: {where}")
        runs = run_sweep(lagrangian_profile, tasks, cache_dir=out / "cache", scheduler=client, progress=False)
    rows = []
    print(f"  {'xi':>7} {'r_b (mm)':>9} {'r*/r_b':>7} {'|s_tt| centre (kPa)':>20} {'|s_tt| edge (kPa)':>18}  more compressed")
    for xi, d in zip(xis, runs):
        r, stt, alpha = (np.asarray(d[k]) for k in ("r", "sigma_tt", "anisotropy"))
        r_star, _, _ = max_hoop_compression(r, stt, alpha)
        centre, edge = -sc.to_kPa(stt[0]), -sc.to_kPa(stt[-1])
        rows.append((float(xi), sc.to_mm(d["r_b"]), r_star / d["r_b"], centre, edge))
        print(f"  {xi:7.3g} {rows[-1][1]:9.3f} {rows[-1][2]:7.3f} {centre:20.3f} {edge:18.3f}  "
              f"{'edge' if edge > centre else 'centre'}")
    switch = [f"{a[0]:.3g} and {b[0]:.3g}" for a, b in zip(rows, rows[1:]) if (a[4] > a[3]) != (b[4] > b[3])]
    centre = [f"{a[0]:.3g} and {b[0]:.3g}" for a, b in zip(rows, rows[1:]) if (a[2] > 0) != (b[2] > 0)]
    print("  the centre overtakes the edge between xi = " + (", ".join(switch) or "(nowhere in the sweep)")
          + " (the paper puts this transition near 0.7 % agar, xi ~ 20);")
    print("  the largest hoop compression r* moves to the centre between xi = " + (", ".join(centre) or
                                                                                 "(nowhere in the sweep)"))
    with open(out / "sweep.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["friction", "r_b_mm", "r_star_over_r_b", "hoop_centre_kPa", "hoop_edge_kPa"])
        w.writerows(rows)
    print(f"wrote {out / 'sweep.csv'} (runs cached in {out / 'cache'})")
    return {"friction": xis, "r_b_mm": np.array([x[1] for x in rows]), "r_star_over_r_b": np.array([x[2] for x in rows]),
            "hoop_centre_kPa": np.array([x[3] for x in rows]), "hoop_edge_kPa": np.array([x[4] for x in rows]),
            "tau": tau, "nodes": nodes, "where": where}


if __name__ == "__main__":
    main()
