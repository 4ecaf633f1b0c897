"""``biofilm run eulerian``: the phase-field Eulerian solver on a fixed py-pde grid (docs/model.md section 6).

Only argparse and `eulerian.defaults` at import time.
"""

from __future__ import annotations

from . import FRICTION_MIN, add_time_options, fmt, friction_setting, in_range, positive_int, refuse, time_settings

__all__ = ["DESCRIPTION", "add_arguments", "settings", "run", "FLAGS"]

DESCRIPTION = "phase-field Eulerian formulation on a fixed py-pde grid (the cross-check)"
FRICTION = 20.0
TAU_END, SAVE_EVERY, TAU_LIMIT = 3.0, 0.1, 10.0
FLAGS = {"friction": "--friction", "cells": "--cells", "interface_width": "--interface-width",
         "domain": "--domain", "method": "--method", "dt": "--dt", "rtol": "--rtol", "atol": "--atol",
         "tau_end": "--tau-end", "save_every": "--save-every", "grid": "--grid", "transport": "--transport",
         "poisson_ratio": "--compressible", "critical_stress": "--critical-stress", "closure": "--closure",
         "plasticity": "--plasticity", "yield_stress": "--yield-stress",
         "hardening_exponent": "--hardening-exponent", "plastic_modulus": "--plastic-modulus"}


def add_arguments(parser) -> None:
    from eulerian.defaults import DEFAULT_ATOL, DEFAULT_RTOL, DEFAULTS, METHODS, TRANSPORTS

    from .lagrangian import add_film_arguments

    pol, car = DEFAULTS["polar"], DEFAULTS["cartesian"]
    g = parser.add_argument_group("physics")
    g.add_argument("--friction", type=float, default=None, metavar="XI",
                   help=f"dimensionless friction xi, 0 or in [{fmt(FRICTION_MIN)}, 1e6] (0, the kinematic mode: "
                        f"polar grid only; default {fmt(FRICTION)})")
    g.add_argument("--uniform-growth", action="store_true", help="k_g = 1 everywhere (SI III)")
    add_film_arguments(g)   # both plastic laws (von Mises: its history carried with the material, polar grid)
    add_time_options(parser, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    n = parser.add_argument_group("numerics")
    n.add_argument("--grid", choices=("polar", "cartesian"), default="polar",
                   help="axisymmetric PolarSymGrid or 2D CartesianGrid with no symmetry assumed (default polar)")
    n.add_argument("--cells", type=int, default=None, metavar="N",
                   help=f"cells across the domain radius (polar) or per side (cartesian), >= 16 "
                        f"(default: spacing {fmt(pol['dr'])} polar, {fmt(car['dr'])} cartesian)")
    n.add_argument("--interface-width", type=float, default=None, metavar="EPS",
                   help=f"lab-frame width eps of the diffuse interface, > 0 (default {fmt(pol['eps_cells'])} "
                        f"cells polar, {fmt(car['eps_cells'])} cells cartesian)")
    n.add_argument("--domain", type=float, default=None, metavar="L",
                   help="domain radius (half side for cartesian), > 0 (default: the expected r_b(T) "
                        "plus room for the interface)")
    n.add_argument("--transport", choices=TRANSPORTS, default=None,
                   help=f"transport scheme of the reference map, growth stretch and nutrient: 'muscl' "
                        f"(second order, limited) or 'upwind' (the earlier first-order scheme with its own "
                        f"settings) (default {pol['transport']} polar, {car['transport']} cartesian)")
    n.add_argument("--method", choices=METHODS, default=None,
                   help=f"time integrator (default {pol['method']} polar, {car['method']} cartesian)")
    n.add_argument("--dt", type=float, default=None, help="fixed step, > 0 (with --method explicit only)")
    n.add_argument("--rtol", type=float, default=None,
                   help=f"relative tolerance of the integrator, in [1e-12, 0.1] (default {fmt(DEFAULT_RTOL)}; "
                        "not with --method explicit)")
    n.add_argument("--atol", type=float, default=None,
                   help=f"absolute tolerance of the scipy integrators, in (0, 1] (default {fmt(DEFAULT_ATOL)})")


def settings(args) -> dict:
    """Validated settings of one run (raises `ParameterError` naming the flag)."""
    from eulerian.defaults import DEFAULT_ATOL, DEFAULT_RTOL, DEFAULTS

    out = time_settings(args, tau_end=TAU_END, save_every=SAVE_EVERY, tau_limit=TAU_LIMIT)
    grid = out["grid"] = args.grid
    lo_open = grid == "cartesian"
    out["friction"] = friction_setting("--friction", args.friction, default=FRICTION,
                                       zero=None if lo_open else "--friction 0 (polar grid)")
    out["uniform_growth"] = bool(args.uniform_growth)
    from .lagrangian import film_settings

    out.update(film_settings(args))
    out["transport"] = args.transport
    method = out["method"] = args.method or DEFAULTS[grid]["method"]
    out["cells"] = None if args.cells is None else positive_int("--cells", args.cells, 16)
    out["interface_width"] = (None if args.interface_width is None
                              else in_range("--interface-width", args.interface_width, 0, 10, lo_open=True))
    out["domain"] = None if args.domain is None else in_range("--domain", args.domain, 0, 1e3, lo_open=True)
    if method == "explicit":
        if args.dt is None:
            from . import flag_error

            raise flag_error("--dt", None, "a step > 0", hint="--method explicit needs a fixed step")
        refuse(args, {"rtol": "--rtol", "atol": "--atol"}, "to --method explicit (fixed step, no error control)")
        out["dt"] = in_range("--dt", args.dt, 0, out["save_every"], lo_open=True)
    else:
        refuse(args, {"dt": "--dt"}, f"to --method {method} (adaptive)")
        out["dt"] = None
    if method == "runge-kutta":
        refuse(args, {"atol": "--atol"}, "to --method runge-kutta (py-pde's adaptive stepper has one tolerance)")
    out["rtol"] = DEFAULT_RTOL if args.rtol is None else in_range("--rtol", args.rtol, 1e-12, 0.1)
    out["atol"] = DEFAULT_ATOL if args.atol is None else in_range("--atol", args.atol, 0, 1, lo_open=True)
    return out


def run(s: dict, progress: bool):
    """Run the validated settings; returns a `chemomech.results.Result`."""
    from chemomech import ModelParameters

    from ..predict import eulerian_solve

    params = ModelParameters(friction=s["friction"], uniform_growth=s["uniform_growth"],
                             poisson_ratio=s["poisson_ratio"], critical_stress=s["critical_stress"],
                             closure=s["closure"], plasticity=s["plasticity"], yield_stress=s["yield_stress"],
                             hardening_exponent=s["hardening_exponent"], plastic_modulus=s["plastic_modulus"])
    return eulerian_solve(params, tau_end=s["tau_end"], save_every=s["save_every"], grid=s["grid"],
                          transport=s["transport"],
                          cells=s["cells"], interface_width=s["interface_width"], domain=s["domain"],
                          method=s["method"], dt=s["dt"], rtol=s["rtol"], atol=s["atol"], progress=progress,
                          dataset=False)
