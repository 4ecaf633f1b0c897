"""``biofilm run coupled``: the frictional biofilm on the FiPy agar block, coupled both ways (issue 27).

`comparisons.coupled.solve_coupled`: the Lagrangian biofilm (every physics of ``run lagrangian``)
grows on the agar of model B or C (``run nutrient3d``), the agar's surface concentration under
each material point setting its growth, the biofilm's footprint and 1/J_e the agar's uptake flux.
Only argparse and light modules at import time.
"""

from __future__ import annotations

from . import add_time_options, fmt, in_range, positive_int, time_settings
from .lagrangian import add_film_arguments, film_settings

__all__ = ["DESCRIPTION", "add_arguments", "settings", "run", "FLAGS"]

DESCRIPTION = "frictional biofilm on the FiPy agar block (models B, C), two-way coupled"
FRICTION = 20.0
TAU_END, SAVE_EVERY, TAU_LIMIT = 5.0, 0.1, 20.0
MODELS = ("B", "C")
FLAGS = {"closure": "--closure", "friction": "--friction", "poisson_ratio": "--compressible",
         "critical_stress": "--critical-stress", "plasticity": "--plasticity", "yield_stress": "--yield-stress",
         "hardening_exponent": "--hardening-exponent", "plastic_modulus": "--plastic-modulus",
         "nodes": "--nodes", "grading": "--grading", "rtol": "--rtol", "tau_end": "--tau-end",
         "save_every": "--save-every", "radius": "--radius", "depth": "--depth", "surface_uptake": "--uptake",
         "half_rate": "--half-rate", "diffusivity": "--diffusivity", "dr": "--dr", "dz": "--dz", "ratio": "--ratio",
         "agar_rtol": "--agar-rtol", "macro_step": "--macro-step", "iterations": "--iterations",
         "geometry": "--geometry"}


def add_arguments(parser):
    from chemomech.parameters import AGAR_MODELS

    from ..coupled_defaults import ITERATIONS, MACRO_STEP

    B, C = AGAR_MODELS["B"], AGAR_MODELS["C"]
    g = parser.add_argument_group("agar")
    g.add_argument("--model", choices=MODELS, default="C",
                   help=f"B: thin agar H_s = {fmt(B.depth)}, J_0 = {fmt(B.surface_uptake)}; C: thick agar "
                        f"H_s = {fmt(C.depth)}, J_0 = {fmt(C.surface_uptake)} (default C)")
    g.add_argument("--geometry", choices=["axisymmetric", "plane"], default=None,
                   help="the agar: the (r, z) cylinder, or the depth-averaged plane model (uptake J_0/H_s) "
                        "(default axisymmetric)")
    g.add_argument("--radius", type=float, default=None, metavar="R_S",
                   help=f"agar radius R_s, in (2, 1e6] (units R_b0 = 2 mm; the fine band starts at 0.9; default {fmt(C.radius)})")
    g.add_argument("--depth", type=float, default=None, metavar="H_S",
                   help="agar thickness H_s, in [1e-3, 1e6] (default the model's)")
    g.add_argument("--uptake", type=float, default=None, metavar="J0",
                   help="maximum uptake flux J_0 at z = 0, in [0, 1e6] (default the model's)")
    g.add_argument("--half-rate", type=float, default=None, metavar="K",
                   help="Monod half-rate K of the agar's uptake, in (0, 1e6] (default the model's)")
    g.add_argument("--diffusivity", type=float, default=None, metavar="D",
                   help=f"nutrient diffusivity in the agar, in (0, 1e6] (default {fmt(C.diffusivity)})")
    f = parser.add_argument_group("biofilm")
    f.add_argument("--friction", type=float, default=None, metavar="XI",
                   help=f"dimensionless friction xi, in [1e-4, 1e6] (default {fmt(FRICTION)})")
    add_film_arguments(f)
    add_time_options(parser, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    n = parser.add_argument_group("numerics")
    n.add_argument("--macro-step", type=float, default=None, metavar="DTAU",
                   help=f"largest macro step of the coupling, in (0, 1] (default {fmt(MACRO_STEP)})")
    n.add_argument("--iterations", type=int, default=None,
                   help=f"Picard iterations per macro step, in [1, 10] (1: first order, 2+: second; "
                        f"default {ITERATIONS})")
    n.add_argument("--nodes", type=int, default=None, metavar="N",
                   help="biofilm mesh nodes, >= 3 (default the lagrangian row of the run's physics)")
    n.add_argument("--grading", type=float, default=None, metavar="G",
                   help="biofilm mesh grading h_centre/h_rim, in [1, 1e4] (default the lagrangian row)")
    n.add_argument("--rtol", type=float, default=None,
                   help="biofilm TR-BDF2 tolerance, in [1e-10, 0.1] (default the lagrangian row)")
    n.add_argument("--dr", type=float, default=None,
                   help="agar radial spacing on the rim band, in (0, min(0.25, R_s/4)] (default the model's row)")
    n.add_argument("--dz", type=float, default=None,
                   help="agar vertical spacing at z = 0, in (0, min(0.5, H_s/2)] (default the model's row)")
    n.add_argument("--ratio", type=float, default=None,
                   help="agar cell growth ratio away from the fine regions, in [1, 2] (default the model's row)")
    n.add_argument("--agar-rtol", type=float, default=None,
                   help="agar BDF2 tolerance, in (0, 0.1] (default the model's row)")


def settings(args) -> dict:
    """Validated settings of one run (raises `ParameterError` naming the flag)."""
    from chemomech.parameters import AGAR_MODELS
    from lagrangian.defaults import resolve
    from nutrient3d.defaults import DEPTH_MIN, HALF_RATE_MIN

    from ..coupled_defaults import ITERATIONS, MACRO_STEP

    out = time_settings(args, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    out["model"] = args.model
    out["geometry"] = args.geometry or "axisymmetric"
    out["friction"] = _friction(args.friction)
    out.update(film_settings(args))
    base = AGAR_MODELS[args.model]
    radius = base.radius if args.radius is None else in_range("--radius", args.radius, 2, 1e6, lo_open=True)
    depth = base.depth if args.depth is None else in_range("--depth", args.depth, DEPTH_MIN, 1e6)
    out.update(radius=radius, depth=depth,
               uptake=None if args.uptake is None else in_range("--uptake", args.uptake, 0, 1e6),
               half_rate=None if args.half_rate is None else in_range("--half-rate", args.half_rate, HALF_RATE_MIN,
                                                                      1e6),
               diffusivity=None if args.diffusivity is None else in_range("--diffusivity", args.diffusivity, 0, 1e6,
                                                                          lo_open=True))
    out["macro_step"] = MACRO_STEP if args.macro_step is None else in_range("--macro-step", args.macro_step, 0, 1,
                                                                            lo_open=True)
    out["iterations"] = ITERATIONS if args.iterations is None else _iterations(args.iterations)
    _, num = resolve(kinematic=False, critical_stress=out["critical_stress"],
                     nodes=None if args.nodes is None else positive_int("--nodes", args.nodes, 3),
                     grading=None if args.grading is None else in_range("--grading", args.grading, 1, 1e4),
                     rtol=None if args.rtol is None else in_range("--rtol", args.rtol, 1e-10, 0.1))
    out.update(num)
    out["dr"] = None if args.dr is None else in_range("--dr", args.dr, 0, min(0.25, radius / 4), lo_open=True)
    if args.dz is not None and out["geometry"] == "plane":
        from . import flag_error

        raise flag_error("--dz", args.dz, "not given", hint="the plane agar has no depth cells")
    out["dz"] = None if args.dz is None else in_range("--dz", args.dz, 0, min(0.5, depth / 2), lo_open=True)
    out["ratio"] = None if args.ratio is None else in_range("--ratio", args.ratio, 1, 2)
    out["agar_rtol"] = None if args.agar_rtol is None else in_range("--agar-rtol", args.agar_rtol, 0, 0.1,
                                                                    lo_open=True)
    return out


def _friction(value):
    """``--friction`` in [FRICTION_MIN, 1e6]; the friction-free biofilm on the agar is ``run nutrient3d``."""
    from . import FRICTION_MIN, flag_error

    if value is None:
        return FRICTION
    hint = (f"the friction-free biofilm on the agar is 'biofilm run nutrient3d --model B|C'; below "
            f"{fmt(FRICTION_MIN)} the force balance grows stiff as 1/xi")
    v = float(value)
    if not (v >= FRICTION_MIN and v <= 1e6):   # also nan
        raise flag_error("--friction", value, f"[{fmt(FRICTION_MIN)}, 1e+06]", hint=hint)
    return v


def _iterations(value):
    from . import flag_error

    if int(value) != value or not 1 <= value <= 10:
        raise flag_error("--iterations", value, "an integer in [1, 10]")
    return int(value)


def run(s: dict, progress: bool):
    """Run the validated settings; returns a `chemomech.results.Result`."""
    from chemomech import ModelParameters

    from ..coupled import solve_coupled

    params = ModelParameters(friction=s["friction"], poisson_ratio=s["poisson_ratio"],
                             critical_stress=s["critical_stress"], closure=s["closure"], plasticity=s["plasticity"],
                             yield_stress=s["yield_stress"], hardening_exponent=s["hardening_exponent"],
                             plastic_modulus=s["plastic_modulus"])
    from .nutrient3d import agar_parameters   # the same overrides of model B or C

    return solve_coupled(params, agar_parameters(s), tau_end=s["tau_end"], save_every=s["save_every"],
                         macro_step=s["macro_step"], iterations=s["iterations"], geometry=s["geometry"], dr=s["dr"],
                         dz=s["dz"], ratio=s["ratio"], agar_rtol=s["agar_rtol"], nodes=s["nodes"],
                         grading=s["grading"], rtol=s["rtol"], progress=progress, dataset=False)
