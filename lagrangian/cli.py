"""``biofilm run lagrangian``: command-line options of the Lagrangian solver (SPEC 7).

Only argparse here at import time; the solver (scipy, xarray) is imported by `run`.
"""

from __future__ import annotations

import math

__all__ = ["add_arguments", "run"]


def add_arguments(parser):
    """Add the solver's options (the common --friction, --tau-end, --save-every, --out exist already)."""
    from .defaults import DEFAULT_GRADING, DEFAULT_NODES, DEFAULT_RTOL

    g = parser.add_argument_group("lagrangian solver")
    g.add_argument("--nodes", type=int, default=DEFAULT_NODES, metavar="N", help="mesh nodes in R0 in [0, 1]")
    g.add_argument("--grading", type=float, default=DEFAULT_GRADING, metavar="G",
                   help="mesh grading h_centre/h_rim (geometric sizes; 1 = uniform)")
    g.add_argument("--rtol", type=float, default=DEFAULT_RTOL, help="local error tolerance of TR-BDF2")
    g.add_argument("--kinematic", action="store_true",
                   help="friction-free kinematic mode (J_e = 1, area law, no force balance)")
    g.add_argument("--uniform-growth", action="store_true", help="k_g = 1 everywhere (SI III)")
    g.add_argument("--compressible", type=float, default=None, metavar="NU",
                   help="compressible neo-Hookean law with Poisson ratio NU in (0, 0.5); not given: incompressible")
    g.add_argument("--critical-stress", type=float, default=math.inf, metavar="SIGMA_C",
                   help="critical wrinkling stress / G_b (inf: no wrinkling)")


def run(args):
    """Run the scene described by `args` and return the result Dataset."""
    from chemomech import ModelParameters

    from .solver import solve

    kinematic = bool(args.kinematic)
    friction = args.friction if args.friction is not None else (0.0 if kinematic else 20.0)
    params = ModelParameters(friction=friction, uniform_growth=bool(args.uniform_growth),
                             poisson_ratio=args.compressible, critical_stress=args.critical_stress)
    return solve(params, tau_end=5.0 if args.tau_end is None else args.tau_end,
                 save_every=0.1 if args.save_every is None else args.save_every,
                 nodes=args.nodes, grading=args.grading, rtol=args.rtol, kinematic=kinematic,
                 progress=not args.no_progress)
