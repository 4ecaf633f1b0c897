"""The ``biofilm run SOLVER`` commands: one module per solver.

Each module defines

* ``DESCRIPTION``: one line for ``biofilm run --help``;
* ``add_arguments(parser)``: its options, every default taken from the constant the
  code uses and stated once in the help;
* ``settings(args) -> dict``: every option validated *before any work starts*, with the
  flag's name, the value typed and the allowed range (`flag_error`); options that do
  not apply to the chosen model are refused, not ignored;
* ``run(settings, progress) -> chemomech.results.Result``: the run itself.

Only argparse and the light default modules are imported at module level, so that
``biofilm --help`` stays fast.
"""

from __future__ import annotations

import math

__all__ = ["flag_error", "in_range", "positive_int", "refuse", "fmt", "add_time_options", "time_settings",
           "FRICTION_MIN", "friction_setting"]

#: the smallest friction a run accepts (but 0, the kinematic mode, where a solver has it). The force
#: balance's stiffness grows as 1/xi, and so does the work (measured, loaded 2-core machine): the
#: Lagrangian default scene to tau = 5 took 0.55 s at xi = 1e-3, 0.64 s at 1e-4, 3.7 s at 1e-6 and
#: 210 s at 1e-9; the Eulerian polar grid to tau = 1 took 4 s at 1e-3, 7 s at 1e-4, 48 s at 1e-5 and
#: more than 120 s at 1e-6, where its r_b(1) = 2.4773 at 1e-4 and 1e-5 is within 0.1 % of
#: friction 0's 2.4748
FRICTION_MIN = 1e-4

def fmt(value) -> str:
    """A default as the help states it."""
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:g}"
    return str(value)


def flag_error(flag: str, value, allowed: str, hint: str = ""):
    """`chemomech.ParameterError` naming the command-line flag."""
    from chemomech import ParameterError

    return ParameterError(flag, value, allowed, hint=hint)


def in_range(flag: str, value, lo=None, hi=None, *, lo_open=False, hi_open=False, allow_inf=False) -> float:
    """``lo <= value <= hi`` (strict where open), finite unless ``allow_inf`` (then +inf only)."""
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
        raise flag_error(flag, value, _interval(lo, hi, lo_open, hi_open, allow_inf))
    bad = (lo is not None and (v <= lo if lo_open else v < lo)) or \
          (hi is not None and not math.isinf(v) and (v >= hi if hi_open else v > hi))
    if bad:
        raise flag_error(flag, value, _interval(lo, hi, lo_open, hi_open, allow_inf))
    return v


def _interval(lo, hi, lo_open, hi_open, allow_inf):
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    if allow_inf:
        right = "]"
    lo_s = "-inf" if lo is None else fmt(float(lo))
    hi_s = "inf" if hi is None or allow_inf else fmt(float(hi))
    return f"{left}{lo_s}, {hi_s}{right}"


def positive_int(flag: str, value, lo: int) -> int:
    if int(value) != value or value < lo:
        raise flag_error(flag, value, f"an integer >= {lo}")
    return int(value)


def refuse(args, flags: dict, why: str):
    """Refuse every given option of ``flags`` (dest -> flag) that does not apply."""
    for dest, flag in flags.items():
        v = getattr(args, dest, None)
        if v is not None and v is not False:
            raise flag_error(flag, v, "not given", hint=f"it does not apply {why}")


def friction_setting(flag: str, value, *, default: float, zero: str | None = None) -> float:
    """``--friction``: ``default`` if not given, else in [`FRICTION_MIN`, 1e6] (or 0 where ``zero`` says how)."""
    if value is None:
        return default
    if zero is not None and value == 0:
        return 0.0
    hint = (f"below {fmt(FRICTION_MIN)} the force balance grows stiff as 1/xi and a run takes minutes to hours; "
            f"the friction-free mode: {zero or '--kinematic'}")
    v = in_range(flag, value, 0, 1e6, lo_open=True)
    if v < FRICTION_MIN:
        raise flag_error(flag, value, f"[{fmt(FRICTION_MIN)}, 1e+06]" + (" or 0" if zero else ""), hint=hint)
    return v


def add_time_options(parser, *, tau_end: float, save_every: float, tau_limit: float):
    g = parser.add_argument_group("time")
    g.add_argument("--tau-end", type=float, default=None, metavar="T",
                   help=f"final dimensionless time, in (0, {fmt(tau_limit)}] (tau_0 = 10 h; default {fmt(tau_end)})")
    g.add_argument("--save-every", type=float, default=None, metavar="DT",
                   help=f"interval between saved times, in (0, T] (default {fmt(save_every)})")


def time_settings(args, *, tau_end: float, save_every: float, tau_limit: float) -> dict:
    t = tau_end if args.tau_end is None else in_range("--tau-end", args.tau_end, 0, tau_limit, lo_open=True)
    h = save_every if args.save_every is None else in_range("--save-every", args.save_every, 0, t, lo_open=True)
    if args.save_every is None and h > t:
        h = t
    from chemomech.limits import check_saved_times

    check_saved_times("--save-every", h, t)
    return {"tau_end": t, "save_every": h}
