"""``biofilm run nutrient3d``: the agar nutrient models of SPEC section 4 (Figs. S2, S3).

``--model B|C`` runs the axisymmetric FiPy model (or ``--mesh box``, the 3D check) with
the parameters of `chemomech.AGAR_MODELS`; ``--model 1d`` the vertical column of
Fig. S2C (model C's parameters); ``--model plane`` the depth-averaged thin-agar limit;
``--model A`` dispatches to the Lagrangian solver's kinematic mode (the reduced 2D model,
K = 0.5, Q_0 = 2, D = 2/3), imported only then. Only numpy/argparse at module top.
"""

from __future__ import annotations

import math

__all__ = ["add_arguments", "run", "agar_parameters"]


def add_arguments(parser):
    """Solver options of ``biofilm run nutrient3d`` (defaults: SPEC 4 and `nutrient3d.DEFAULTS`)."""
    g = parser.add_argument_group("nutrient3d")
    g.add_argument("--model", choices=["A", "B", "C", "1d", "plane"], default="C",
                   help="A: reduced 2D (Lagrangian kinematic mode); B: thin agar H_s = 0.05, J_0 = 0.26; "
                        "C: thick agar H_s = 3, J_0 = 2.2; 1d: vertical column (C's parameters); "
                        "plane: depth-averaged thin-agar limit (B's parameters)")
    g.add_argument("--mesh", choices=["axisymmetric", "box"], default="axisymmetric",
                   help="B/C: axisymmetric (r, z) CylindricalGrid2D, or the genuinely 3D quarter box (coarse)")
    g.add_argument("--radius", type=float, default=None, metavar="R_S", help="agar radius R_s (units R_b0 = 2 mm)")
    g.add_argument("--depth", type=float, default=None, metavar="H_S", help="agar thickness H_s (units R_b0)")
    g.add_argument("--uptake", type=float, default=None, metavar="J0",
                   help="maximum uptake flux J_0 at z = 0 (for --model A: the uptake rate Q_0)")
    g.add_argument("--half-rate", type=float, default=None, metavar="K", help="Monod half-rate K")
    g.add_argument("--diffusivity", type=float, default=None, metavar="D",
                   help="nutrient diffusivity D (default 2/3 in every model, SPEC 4)")
    g.add_argument("--dr", type=float, default=None, help="fine radial spacing on the rim band (default 0.025)")
    g.add_argument("--dz", type=float, default=None, help="vertical spacing at z = 0 (default 0.02)")
    g.add_argument("--ratio", type=float, default=None,
                   help="growth ratio of neighbouring cells away from the fine regions (default 1.1)")
    g.add_argument("--tol", type=float, default=None, help="local time-error tolerance of BDF2 (default 1e-3)")
    g.add_argument("--nodes", type=int, default=None, help="--model A only: Lagrangian nodes (its default)")


def agar_parameters(args):
    """`AgarParameters` of the chosen model with the command-line overrides applied."""
    from chemomech import AGAR_MODELS

    base = AGAR_MODELS["B" if args.model in ("B", "plane") else "C"]
    changes = {k: v for k, v in (("radius", args.radius), ("depth", args.depth),
                                 ("surface_uptake", args.uptake), ("half_rate", args.half_rate),
                                 ("diffusivity", args.diffusivity)) if v is not None}
    return base.replace(**changes)


def _run_model_a(args, tau_end, save_every):
    from chemomech import GrowthLaw, reduced_model_parameters
    from lagrangian import solve

    mp = reduced_model_parameters()
    changes = {}
    if args.uptake is not None:
        changes["uptake_rate"] = args.uptake
    if args.half_rate is not None:
        changes["half_rate"] = args.half_rate
    if changes:
        mp = mp.replace(**changes)
    if args.diffusivity is not None:
        mp = mp.replace(rim_width=math.sqrt(args.diffusivity / mp.uptake_rate))
    kw = {} if args.nodes is None else {"nodes": args.nodes}
    return solve(mp, kinematic=True, growth_law=GrowthLaw.areal(mp.half_rate), tau_end=tau_end,
                 save_every=save_every, **kw)


def run(args):
    """Run the chosen model and return the shared-schema dataset (SPEC 7)."""
    tau_end = 5.0 if args.tau_end is None else args.tau_end
    save_every = 0.1 if args.save_every is None else args.save_every
    if args.model == "A":
        return _run_model_a(args, tau_end, save_every)
    import nutrient3d as n3

    p = agar_parameters(args)
    progress = not args.no_progress
    common = dict(tau_end=tau_end, save_every=save_every, tol=args.tol)
    if args.model == "1d":
        return n3.solve_column(p, dz=args.dz, ratio=args.ratio, progress=progress, **common)
    if args.model == "plane":
        return n3.solve_plane(p, dr=args.dr, ratio=args.ratio, progress=progress, **common)
    if args.mesh == "box":
        kw = {k: v for k, v in (("dr", args.dr), ("dz", args.dz), ("ratio", args.ratio)) if v is not None}
        return n3.solve_box(p, progress=progress, **common, **kw)
    return n3.solve_axisymmetric(p, dr=args.dr, dz=args.dz, ratio=args.ratio, progress=progress, **common)
