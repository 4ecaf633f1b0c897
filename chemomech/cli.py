"""The ``biofilm`` command line (SPEC section 7).

``biofilm run SOLVER [options] --out FILE.nc`` runs one scene and writes its
result; ``biofilm figure NAME [--out DIR] [--quick]`` reproduces one figure;
``biofilm figure --list`` names them all.

Solvers plug in through a module ``<solver>.cli`` that defines
``add_arguments(parser)`` and ``run(args) -> xarray.Dataset``; figures are the
modules of `comparisons.figures` (see `comparisons.figures.available`).
Heavy libraries are imported only by the command that needs them.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
import time
from pathlib import Path

__all__ = ["main", "build_parser", "SOLVERS"]

#: solver name -> (module with add_arguments/run, one-line description)
SOLVERS = {
    "lagrangian": ("lagrangian.cli", "axisymmetric chemo-mechanical model in material coordinates (reference)"),
    "eulerian": ("eulerian.cli", "phase-field Eulerian formulation on a fixed py-pde grid"),
    "nutrient3d": ("nutrient3d.cli", "FiPy nutrient diffusion in the agar block under a kinematic biofilm"),
}


def _add_common_run_options(p: argparse.ArgumentParser, solver: str):
    p.add_argument("--friction", type=float, default=None, metavar="XI",
                   help="dimensionless friction xi (>= 0; default 20, or 0 for nutrient3d scenes)")
    p.add_argument("--tau-end", type=float, default=None, metavar="T",
                   help="final dimensionless time (tau_0 = 10 h; default 5, 3 for eulerian)")
    p.add_argument("--save-every", type=float, default=None, metavar="DT",
                   help="interval between saved times (default 0.1)")
    p.add_argument("--no-progress", action="store_true", help="do not show a progress bar")
    p.add_argument("--out", type=Path, default=None, metavar="FILE.nc",
                   help=f"result file (netCDF; default results/{solver}.nc)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="biofilm",
        description="Chemo-mechanics of bacterial biofilms on agar: run solvers, reproduce figures.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress messages")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    prun = sub.add_parser("run", help="run one scene with one solver and write its result",
                          description="Run one scene with one solver and write its result (netCDF).")
    rsub = prun.add_subparsers(dest="solver", metavar="SOLVER")
    for name, (modname, desc) in SOLVERS.items():
        sp = rsub.add_parser(name, help=desc, description=desc,
                             formatter_class=argparse.ArgumentDefaultsHelpFormatter)
        _add_common_run_options(sp, name)
        try:
            mod = importlib.import_module(modname)
        except ImportError:
            sp.set_defaults(_unavailable=True)
            continue
        mod.add_arguments(sp)
        sp.set_defaults(_module=modname)

    pfig = sub.add_parser("figure", help="reproduce a figure of the paper (or a comparison)",
                          description="Reproduce one figure: writes DIR/NAME.png and its data, "
                                      "and prints the numbers the paper states for it.")
    pfig.add_argument("name", nargs="?", help="figure name (see --list), or 'all'")
    pfig.add_argument("--list", action="store_true", help="list the available figures")
    pfig.add_argument("--out", type=Path, default=Path("figures"), metavar="DIR",
                      help="output folder (default: figures)")
    pfig.add_argument("--quick", action="store_true", help="coarse, fast version (for tests)")
    pfig.add_argument("--calibrate", action="store_true",
                      help="(s3) also fit J_0 of models B and C to model A and draw the calibrated figure")
    pfig.add_argument("--no-progress", action="store_true", help="do not show progress bars")
    pfig.add_argument("--scheduler", default=None, metavar="ADDRESS",
                      help="run the figure's parameter sweeps on a Dask distributed cluster "
                           "(e.g. tcp://host:8786); default: local processes")
    return parser


def _cmd_run(args) -> int:
    if getattr(args, "solver", None) is None:
        print("biofilm run: name a solver: " + ", ".join(SOLVERS), file=sys.stderr)
        return 2
    if getattr(args, "_unavailable", False):
        print(f"biofilm run {args.solver}: this solver is not available in this installation", file=sys.stderr)
        return 2
    from .errors import ConvergenceError, ParameterError
    from .results import write_atomic

    mod = importlib.import_module(args._module)
    out = args.out or Path("results") / f"{args.solver}.nc"
    t0 = time.perf_counter()
    try:
        ds = mod.run(args)
    except ParameterError as exc:
        print(f"biofilm run {args.solver}: {exc}", file=sys.stderr)
        return 2
    except ConvergenceError as exc:
        print(f"biofilm run {args.solver}: stopped, nothing written: {exc}", file=sys.stderr)
        return 3
    wall = time.perf_counter() - t0
    write_atomic(ds, out)
    msg = f"wrote {out}  ({wall:.2f} s)"
    if "r_b" in ds:
        rb = ds["r_b"]
        msg += f"  r_b(tau={float(rb['tau'][-1]):g}) = {float(rb[-1]):.6g}"
    print(msg)
    return 0


def _cmd_figure(args) -> int:
    from comparisons.figures import available, make_figure

    figs = available()
    if args.list or not args.name:
        width = max(len(n) for n in figs) if figs else 4
        for name, desc in figs.items():
            print(f"{name:<{width}}  {desc}")
        if not args.list:
            print("\nbiofilm figure: name a figure (above) or 'all'", file=sys.stderr)
            return 2
        return 0
    if args.name != "all" and args.name not in figs:
        print(f"biofilm figure: unknown figure {args.name!r}; available: {', '.join(figs)}, all",
              file=sys.stderr)
        return 2
    from .errors import ConvergenceError, ParameterError

    try:
        make_figure(args.name, out_dir=args.out, quick=args.quick, calibrate=args.calibrate,
                    progress=not args.no_progress, scheduler=args.scheduler)
    except (ParameterError, ConvergenceError) as exc:
        print(f"biofilm figure {args.name}: {exc}", file=sys.stderr)
        return 3
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    if args.command == "run":
        return _cmd_run(args)
    if args.command == "figure":
        return _cmd_figure(args)
    parser.print_help()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
