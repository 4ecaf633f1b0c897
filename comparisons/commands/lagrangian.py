"""``biofilm run lagrangian``: the axisymmetric model in material coordinates (docs/model.md section 4).

Only argparse and `lagrangian.defaults` at import time; the solver is imported by `run`.
"""

from __future__ import annotations

import math

from . import FRICTION_MIN, add_time_options, flag_error, fmt, friction_setting, in_range, positive_int, refuse, \
    time_settings

__all__ = ["DESCRIPTION", "add_arguments", "settings", "run", "FLAGS"]

DESCRIPTION = "axisymmetric chemo-mechanical model in material coordinates (the reference solver)"
FRICTION = 20.0
TAU_END, SAVE_EVERY, TAU_LIMIT = 5.0, 0.1, 20.0
#: core parameter names -> the flags that set them
FLAGS = {"closure": "--closure", "friction": "--friction", "poisson_ratio": "--compressible", "critical_stress": "--critical-stress",
         "nodes": "--nodes", "grading": "--grading", "rtol": "--rtol", "tau_end": "--tau-end",
         "save_every": "--save-every", "fixed_step": "--fixed-step", "plasticity": "--plasticity",
         "yield_stress": "--yield-stress", "hardening_exponent": "--hardening-exponent",
         "plastic_modulus": "--plastic-modulus"}


def _plastic_defaults():
    """The plastic parameters' defaults, read from `chemomech.ModelParameters` (stated once)."""
    import dataclasses

    from chemomech.parameters import ModelParameters

    return {f.name: f.default for f in dataclasses.fields(ModelParameters)
            if f.name in ("yield_stress", "hardening_exponent", "plastic_modulus")}


def add_film_arguments(g, *, plasticity_laws=None):
    """The film's constitutive flags (compressible law, wrinkling closure, plasticity), shared by the
    solvers that implement them (`film_settings` validates them)."""
    from chemomech.closures import CLOSURES, DEFAULT_CLOSURE
    from chemomech.parameters import PLASTICITY_LAWS

    laws = PLASTICITY_LAWS if plasticity_laws is None else plasticity_laws
    g.add_argument("--compressible", type=float, default=None, metavar="NU",
                   help="compressible neo-Hookean law with Poisson ratio NU in (0, 0.5) (default: incompressible)")
    g.add_argument("--critical-stress", type=float, default=None, metavar="SIGMA_C",
                   help="critical wrinkling stress / G_b, in (0, inf] (default inf: no wrinkling)")
    g.add_argument("--closure", choices=CLOSURES, default=None,
                   help=f"wrinkling closure (with --critical-stress): 'script', the authors' published FEniCS "
                        f"script, which made the paper's panels; 'si', derived from the SI (docs/model.md "
                        f"section 9) (default {DEFAULT_CLOSURE})")
    d = _plastic_defaults()
    g.add_argument("--plasticity", choices=laws, default=None,
                   help="elasto-plastic law (docs/model.md section 10): 'deformation' (power-law deformation "
                        "theory)" + (" or 'von-mises' (linear isotropic hardening)" if "von-mises" in laws
                                     else "; von Mises hardening needs the Lagrangian solver")
                        + "; incompressible and flat only (default: elastic)")
    g.add_argument("--yield-stress", type=float, default=None, metavar="SIGMA_Y0",
                   help=f"initial yield stress / G_b, in (0, inf] (with --plasticity; default "
                        f"{fmt(d['yield_stress'])}: the elastic limit; the SI uses 0.2)")
    g.add_argument("--hardening-exponent", type=float, default=None, metavar="N",
                   help=f"power n of deformation theory, in (1, 100] (with --plasticity deformation; default "
                        f"{fmt(d['hardening_exponent'])})")
    g.add_argument("--plastic-modulus", type=float, default=None, metavar="G",
                   help=f"plastic modulus G'/G_b of von Mises hardening, in (0, 1) (with --plasticity "
                        f"von-mises; default {fmt(d['plastic_modulus'])})")


def _row_help(key):
    """'flat X, wrinkled Y, kinematic Z' (or one value when the rows agree) for a numerics flag's help."""
    from lagrangian.defaults import TABLE

    vals = {row: fmt(TABLE[row][key]) for row in ("flat", "wrinkled", "kinematic")}
    if len(set(vals.values())) == 1:
        return vals["flat"]
    return ", ".join(f"{row} {v}" for row, v in vals.items()) + ": the row of the run's physics"


def add_arguments(parser):

    g = parser.add_argument_group("physics")
    g.add_argument("--friction", type=float, default=None, metavar="XI",
                   help=f"dimensionless friction xi, in [{fmt(FRICTION_MIN)}, 1e6] (default {fmt(FRICTION)}; "
                        f"the friction-free limit is --kinematic)")
    g.add_argument("--kinematic", action="store_true",
                   help="friction-free kinematic mode (J_e = 1, area law, no force balance)")
    g.add_argument("--uniform-growth", action="store_true", help="k_g = 1 everywhere (SI III)")
    add_film_arguments(g)
    add_time_options(parser, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    n = parser.add_argument_group("numerics")
    n.add_argument("--nodes", type=int, default=None, metavar="N",
                   help=f"mesh nodes on R0 in [0, 1], >= 3 (default {_row_help('nodes')})")
    n.add_argument("--grading", type=float, default=None, metavar="G",
                   help=f"mesh grading h_centre/h_rim, in [1, 1e4] (default {_row_help('grading')})")
    n.add_argument("--rtol", type=float, default=None,
                   help=f"local error tolerance of TR-BDF2, in [1e-10, 0.1] (default {_row_help('rtol')})")
    n.add_argument("--fixed-step", type=float, default=None, metavar="DTAU",
                   help="constant time step without error control (default: adaptive)")


def settings(args) -> dict:
    """Validated settings of one run (raises `ParameterError` naming the flag).

    Numerics not given are those `lagrangian.solve` would take (`lagrangian.defaults.resolve`:
    the row of the run's physics), so the run is the one the Python API makes.
    """
    from lagrangian.defaults import resolve

    out = time_settings(args, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    out["kinematic"] = bool(args.kinematic)
    if args.kinematic:
        refuse(args, {"friction": "--friction", "compressible": "--compressible",
                      "critical_stress": "--critical-stress", "closure": "--closure", "plasticity": "--plasticity"},
               "with --kinematic (friction-free, stress-free mode)")
        out["friction"] = 0.0
    else:
        out["friction"] = friction_setting("--friction", args.friction, default=FRICTION)
    out["uniform_growth"] = bool(args.uniform_growth)
    out.update(film_settings(args))
    _, num = resolve(kinematic=out["kinematic"], critical_stress=out["critical_stress"],
                     nodes=None if args.nodes is None else positive_int("--nodes", args.nodes, 3),
                     grading=None if args.grading is None else in_range("--grading", args.grading, 1, 1e4),
                     rtol=None if args.rtol is None else in_range("--rtol", args.rtol, 1e-10, 0.1))
    out.update(num)
    out["fixed_step"] = (None if args.fixed_step is None
                         else in_range("--fixed-step", args.fixed_step, 0, out["tau_end"], lo_open=True))
    return out  # memory and step-count limits: checked by the solver before it starts (`FLAGS` names them)


def film_settings(args) -> dict:
    """Validated values of the `add_film_arguments` flags (raises `ParameterError` naming the flag)."""
    out = {}
    out["poisson_ratio"] = (None if args.compressible is None
                            else in_range("--compressible", args.compressible, 0, 0.5, lo_open=True, hi_open=True))
    out["critical_stress"] = (math.inf if args.critical_stress is None
                              else in_range("--critical-stress", args.critical_stress, 0, None, lo_open=True,
                                            allow_inf=True))
    if args.closure is not None and math.isinf(out["critical_stress"]):
        hint = ("it applies with a finite --critical-stress only (--critical-stress inf is no wrinkling)"
                if args.critical_stress is not None else "it applies with --critical-stress only")
        raise flag_error("--closure", args.closure, "not given", hint=hint)
    from chemomech.closures import DEFAULT_CLOSURE

    out["closure"] = args.closure or DEFAULT_CLOSURE
    out.update(_plastic_settings(args, out))
    return out


def _plastic_settings(args, out) -> dict:
    d = _plastic_defaults()
    law = args.plasticity
    if law is None:
        refuse(args, {"yield_stress": "--yield-stress", "hardening_exponent": "--hardening-exponent",
                      "plastic_modulus": "--plastic-modulus"}, "without --plasticity")
        return dict(plasticity=None, **d)
    if out["poisson_ratio"] is not None:
        raise flag_error("--compressible", args.compressible, "not given",
                         hint="the elasto-plastic laws are incompressible")
    if not math.isinf(out["critical_stress"]):
        raise flag_error("--critical-stress", args.critical_stress, "not given",
                         hint="wrinkling of an elasto-plastic film is not implemented")
    refuse(args, {"deformation": {"plastic_modulus": "--plastic-modulus"},
                  "von-mises": {"hardening_exponent": "--hardening-exponent"}}[law], f"with --plasticity {law}")
    ys = d["yield_stress"] if args.yield_stress is None else in_range("--yield-stress", args.yield_stress, 0, None,
                                                                       lo_open=True, allow_inf=True)
    n = (d["hardening_exponent"] if args.hardening_exponent is None
         else in_range("--hardening-exponent", args.hardening_exponent, 1, 100, lo_open=True))
    g = (d["plastic_modulus"] if args.plastic_modulus is None
         else in_range("--plastic-modulus", args.plastic_modulus, 0, 1, lo_open=True, hi_open=True))
    return dict(plasticity=law, yield_stress=ys, hardening_exponent=n, plastic_modulus=g)


def run(s: dict, progress: bool):
    """Run the validated settings; returns a `chemomech.results.Result`."""
    from chemomech import ModelParameters
    from lagrangian import solve

    params = ModelParameters(friction=s["friction"], uniform_growth=s["uniform_growth"],
                             poisson_ratio=s["poisson_ratio"], critical_stress=s["critical_stress"],
                             closure=s["closure"], plasticity=s["plasticity"], yield_stress=s["yield_stress"],
                             hardening_exponent=s["hardening_exponent"], plastic_modulus=s["plastic_modulus"])
    return solve(params, tau_end=s["tau_end"], save_every=s["save_every"], nodes=s["nodes"], grading=s["grading"],
                 rtol=s["rtol"], kinematic=s["kinematic"], fixed_step=s["fixed_step"], progress=progress,
                 dataset=False)
