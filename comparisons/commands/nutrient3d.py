"""``biofilm run nutrient3d``: the agar nutrient models of docs/model.md section 5 (SI Figs. S2, S3).

``--model B|C`` runs the axisymmetric FiPy model (or ``--mesh box``, the genuinely 3D
check) with the parameters of `chemomech.AGAR_MODELS`; ``--model 1d`` the vertical
column of Fig. S2C (model C's parameters); ``--model plane`` the depth-averaged
thin-agar limit (model B's); ``--model A`` the reduced 2D model, which is the Lagrangian
solver's kinematic mode (dispatched here, in `comparisons`: nutrient3d imports no
other solver). Only argparse and light modules at import time.
"""

from __future__ import annotations

import math

from . import add_time_options, fmt, in_range, positive_int, refuse, time_settings

__all__ = ["DESCRIPTION", "add_arguments", "settings", "run", "FLAGS", "APPLIES"]

DESCRIPTION = "FiPy nutrient diffusion in the agar block under a kinematic biofilm (no friction)"
TAU_END, SAVE_EVERY, TAU_LIMIT = 5.0, 0.1, 50.0
MODELS = ("A", "B", "C", "1d", "plane")
#: option -> the models it applies to (others refuse it)
APPLIES = {
    "mesh": ("B", "C"),
    "radius": ("B", "C", "plane"),
    "depth": ("B", "C", "1d", "plane"),
    "dr": ("B", "C", "plane"),
    "dz": ("B", "C", "1d"),
    "ratio": ("B", "C", "1d", "plane"),
    "nodes": ("A",),
}
FLAGS = {"radius": "--radius", "depth": "--depth", "surface_uptake": "--uptake", "uptake_rate": "--uptake",
         "half_rate": "--half-rate", "diffusivity": "--diffusivity", "rim_width": "--diffusivity",
         "dr": "--dr", "dz": "--dz", "ratio": "--ratio", "rtol": "--rtol", "atol": "--rtol", "nodes": "--nodes",
         "tau_end": "--tau-end", "save_every": "--save-every",
         # a mesh refused for its memory names the settings of its largest direction(s) (nutrient3d.models)
         "radius/dr/ratio": "--radius/--dr/--ratio", "depth/dz/ratio": "--depth/--dz/--ratio",
         "radius/depth/dr/dz/ratio": "--radius/--depth/--dr/--dz/--ratio"}


def add_arguments(parser):
    from lagrangian.defaults import TABLE as LAGRANGIAN_TABLE
    from nutrient3d.defaults import BOX_DEFAULTS, TABLE

    from chemomech.parameters import AGAR_MODELS, reduced_model_parameters

    B, C, A = AGAR_MODELS["B"], AGAR_MODELS["C"], reduced_model_parameters()
    g = parser.add_argument_group("model and physics")
    g.add_argument("--model", choices=MODELS, default="C",
                   help=f"A: reduced 2D (kinematic biofilm, Q_0 = {fmt(A.uptake_rate)}, K = {fmt(A.half_rate)}); "
                        f"B: thin agar H_s = {fmt(B.depth)}, J_0 = {fmt(B.surface_uptake)}; "
                        f"C: thick agar H_s = {fmt(C.depth)}, J_0 = {fmt(C.surface_uptake)}; "
                        "1d: vertical column (C's parameters); plane: depth-averaged thin-agar limit (B's) "
                        "(default C)")
    g.add_argument("--mesh", choices=["axisymmetric", "box"], default=None,
                   help="B, C: the axisymmetric (r, z) CylindricalGrid2D, or the genuinely 3D quarter box "
                        "(default axisymmetric)")
    g.add_argument("--radius", type=float, default=None, metavar="R_S",
                   help=f"agar radius R_s, > 1 (units R_b0 = 2 mm; B, C, plane; default {fmt(C.radius)})")
    g.add_argument("--depth", type=float, default=None, metavar="H_S",
                   help=f"agar thickness H_s, > 0 (B, C, 1d, plane; default the model's)")
    g.add_argument("--uptake", type=float, default=None, metavar="J0",
                   help="maximum uptake flux J_0 at z = 0, >= 0 (for A: the uptake rate Q_0; default the model's)")
    g.add_argument("--half-rate", type=float, default=None, metavar="K",
                   help="Monod half-rate K, > 0 (default the model's)")
    g.add_argument("--diffusivity", type=float, default=None, metavar="D",
                   help=f"nutrient diffusivity D, > 0 (default {fmt(C.diffusivity)} in every model)")
    add_time_options(parser, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    n = parser.add_argument_group("numerics")
    def per_model(key):
        rows = [f"{m} {fmt(TABLE[m][key])}" for m in ("B", "C", "1d", "plane") if key in TABLE[m]]
        return "default per model: " + ", ".join(rows)

    n.add_argument("--dr", type=float, default=None,
                   help=f"fine radial spacing on the rim band (B, C, plane; {per_model('dr')}, "
                        f"box {fmt(BOX_DEFAULTS['dr'])})")
    n.add_argument("--dz", type=float, default=None,
                   help=f"vertical spacing at z = 0 (B, C, 1d; {per_model('dz')}, box {fmt(BOX_DEFAULTS['dz'])})")
    n.add_argument("--ratio", type=float, default=None,
                   help=f"growth ratio of neighbouring cells away from the fine regions, in [1, 2] "
                        f"({per_model('ratio')}, box {fmt(BOX_DEFAULTS['ratio'])})")
    n.add_argument("--rtol", type=float, default=None,
                   help=f"local time-error tolerance, in (0, 0.1] ({per_model('rtol')}, A "
                        f"{fmt(LAGRANGIAN_TABLE['kinematic']['rtol'])})")
    n.add_argument("--nodes", type=int, default=None,
                   help=f"A only: Lagrangian mesh nodes, >= 3 (default {LAGRANGIAN_TABLE['kinematic']['nodes']})")


def settings(args) -> dict:
    """Validated settings of one run (raises `ParameterError` naming the flag)."""
    model = args.model
    out = time_settings(args, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    out["model"] = model
    refuse(args, {k: f"--{k}" for k, models in APPLIES.items() if model not in models}, f"to --model {model}")
    for dest, flag, lo, lo_open in (("radius", "--radius", 1.0, True), ("depth", "--depth", 0.0, True),
                                    ("uptake", "--uptake", 0.0, False), ("half_rate", "--half-rate", 0.0, True),
                                    ("diffusivity", "--diffusivity", 0.0, True)):
        v = getattr(args, dest)
        out[dest] = None if v is None else in_range(flag, v, lo, 1e6, lo_open=lo_open)
    out["mesh"] = args.mesh or "axisymmetric"
    out["rtol"] = None if args.rtol is None else in_range("--rtol", args.rtol, 0, 0.1, lo_open=True)
    out["nodes"] = None if args.nodes is None else positive_int("--nodes", args.nodes, 3)
    # the spacings and the grading are checked by `nutrient3d.solve` before any work, against the
    # limits of `nutrient3d.defaults` (FLAGS names them on the command line)
    out.update(dr=args.dr, dz=args.dz, ratio=args.ratio)
    return out


def agar_parameters(s: dict):
    """`AgarParameters` of the chosen model with the settings' overrides applied."""
    from chemomech import AGAR_MODELS

    base = AGAR_MODELS["B" if s["model"] in ("B", "plane") else "C"]
    changes = {k: v for k, v in (("radius", s["radius"]), ("depth", s["depth"]), ("surface_uptake", s["uptake"]),
                                 ("half_rate", s["half_rate"]), ("diffusivity", s["diffusivity"])) if v is not None}
    return base.replace(**changes)


def model_a_parameters(s: dict):
    """`ModelParameters` of model A with the settings' overrides (D = Q_0 a_c^2 fixes a_c)."""
    from chemomech import reduced_model_parameters

    mp = reduced_model_parameters()
    changes = {k: v for k, v in (("uptake_rate", s["uptake"]), ("half_rate", s["half_rate"])) if v is not None}
    mp = mp.replace(**changes) if changes else mp
    if s["diffusivity"] is not None:
        mp = mp.replace(rim_width=math.sqrt(s["diffusivity"] / mp.uptake_rate))
    return mp


def run(s: dict, progress: bool):
    """Run the validated settings; returns a `chemomech.results.Result`."""
    common = dict(tau_end=s["tau_end"], save_every=s["save_every"], progress=progress, dataset=False)
    if s["model"] == "A":
        from chemomech import GrowthLaw
        from lagrangian import solve as lagrangian_solve

        from lagrangian.defaults import TABLE

        mp = model_a_parameters(s)
        kw = dict(TABLE["kinematic"])  # model A's row of the defaults table; flags override it
        kw.update({k: s[k] for k in ("nodes", "rtol") if s[k] is not None})
        return lagrangian_solve(mp, kinematic=True, growth_law=GrowthLaw.areal(mp.half_rate), **kw, **common)
    import nutrient3d
    from nutrient3d.defaults import TABLE

    geometry = {"1d": "column", "plane": "plane"}.get(s["model"], s["mesh"])
    num = {k: s[k] for k in ("dr", "dz", "ratio", "rtol")}
    extra = {}
    if geometry == "axisymmetric":
        # the model's row of the defaults table (the solver's own fallback is C's); flags override it
        row = TABLE[s["model"]]
        num = {k: row.get(k) if v is None else v for k, v in num.items()}
        if "inner_factor" in row:
            extra["inner_factor"] = row["inner_factor"]
        return nutrient3d.solve_axisymmetric(agar_parameters(s), **num, **extra, **common)
    return nutrient3d.solve(agar_parameters(s), geometry=geometry, **num, **common)
