"""The runs behind Figs. S2 and S3 (docs/model.md section 5), cached in the figure folder.

`scene_run(out_dir, "C", quick=...)` returns model C's dataset (B, C: axisymmetric; "1d": the
column with C's parameters), computed once per parameter set and resolution and stored in
``out_dir/cache``. The full runs use each model's row of the defaults table
(`nutrient3d.defaults.TABLE`), chosen to meet the scene's accuracy target (`SCENE_TARGETS`);
``quick`` uses a coarse grid and a looser time tolerance (for tests).
"""

from __future__ import annotations

from pathlib import Path

from chemomech import AGAR_MODELS

from chemomech.results import cached_run
from comparisons.studies import NUTRIENT_SAVE_EVERY

from nutrient3d.defaults import model_defaults
from nutrient3d.models import solve_axisymmetric, solve_column

__all__ = ["QUICK", "SAVE_EVERY", "SCENE_TARGETS", "scene_numerics", "scene_parameters", "scene_run", "parameter_text",
           "halved_cells", "convergence_check"]

#: interval of the saved times of the figure runs (1 h): Figs. S2 and S3 draw c(0, 0, tau) and r_b(tau)
#: at each, so the scenes' accuracy target is measured at each (defined with the target)
SAVE_EVERY = NUTRIENT_SAVE_EVERY

#: numerical settings of the quick figure runs (tests); the full runs take each model's row of
#: the defaults table (`nutrient3d.defaults.TABLE`)
QUICK = {"dr": 0.1, "dz": 0.05, "ratio": 1.2, "rtol": 3e-3}

#: the accuracy target of each figure scene, the key of `comparisons.studies.TARGETS` (stated
#: there with its measure): 1e-3 relative in r_b(tau) and in c(0, 0, tau) where c > 1e-2, 1e-5
#: absolute below, against the converged reference. Model B's centre concentration is
#: exponentially small (c ~ exp(-r_b/l), l = sqrt(D H_s/J_0) = 0.36; c(0, 0, 5) ~ 7e-5): a
#: relative bar there would ask for a grid far finer than r_b needs, hence the absolute floor.
SCENE_TARGETS = {"B": "nutrient3d-B", "C": "nutrient3d-C", "1d": "nutrient3d-1d"}


def scene_numerics(name, quick=False, params=None):
    """Numerical settings of the figure run of model ``name`` ("B", "C" or "1d").

    Full: the model's row of the defaults table, the cheapest setting of its accuracy-cost front
    that meets its target (`SCENE_TARGETS`; ``benchmarks/choose_defaults.py``). Quick: `QUICK`,
    never finer than the full row in dr and dz (for B with dz at most H_s/8).
    """
    row = model_defaults(name)
    if not quick:
        return row
    num = dict(QUICK)
    for k in ("dr", "dz"):  # never finer than the full default (model C's row has dz = 0.08)
        if k in row:
            num[k] = max(num[k], row[k])
    if name == "B":
        p = params if params is not None else AGAR_MODELS["B"]
        num["dz"] = min(num["dz"], p.depth / 8)
    return num


def scene_parameters(name, **changes):
    """`AgarParameters` of model B or C (the 1D column uses C's), with changes (e.g. surface_uptake)."""
    base = AGAR_MODELS["C" if name == "1d" else name]
    return base.replace(**changes) if changes else base


def scene_run(out_dir, name, *, quick=False, progress=False, tau_end=5.0, save_every=SAVE_EVERY, **changes):
    """Cached run of model ``name`` in {"B", "C", "1d"} with parameter changes."""
    p = scene_parameters(name, **changes)
    num = scene_numerics(name, quick, p)
    key = {"model": name, "params": repr(p), "tau_end": tau_end, "save_every": save_every, **num}
    if name == "1d":
        compute = lambda: solve_column(p, tau_end=tau_end, save_every=save_every, progress=progress,
                                       **{k: num[k] for k in ("dz", "ratio", "rtol", "dz_max") if k in num})
    else:
        compute = lambda: solve_axisymmetric(p, tau_end=tau_end, save_every=save_every, progress=progress,
                                             **num)
    return cached_run(Path(out_dir) / "cache", name, key, compute)


def parameter_text(p, label):
    """One-line statement of a model's parameters for a figure."""
    return (f"{label}: R_s = {p.radius:g}, H_s = {p.depth:g}, K = {p.half_rate:g}, "
            f"J_0 = {p.surface_uptake:.4g}, D = {p.diffusivity:.4g} (units R_b0 = 2 mm, tau_0 = 10 h)")


def halved_cells(num):
    """Every cell of the numerics ``num`` halved: dr, dz, the largest cells (the row's dr_max, dz_max, else
    the solver's `nutrient3d.defaults.DR_MAX`, `DZ_MAX`) and ratio - 1 (halving dr and dz alone would keep
    the graded cells); inner_factor, a multiple of dr, follows dr."""
    from nutrient3d.defaults import DR_MAX, DZ_MAX

    return dict(num, dr=num["dr"] / 2, dz=num["dz"] / 2, ratio=1 + (num["ratio"] - 1) / 2,
                dr_max=num.get("dr_max", DR_MAX) / 2, dz_max=num.get("dz_max", DZ_MAX) / 2)


def convergence_check(name, num, *, tau_end=5.0):
    """The figure run of model ``name`` ("B" or "C") at numerics ``num`` against every cell halved and
    against the time tolerance / 8 (the BDF2 local error ~ h^3: tol / 8 halves the steps).

    Returns ``({"grid": e, "step": e}, (base, grid, step))``: the scene's target measure
    (`comparisons.studies.target_error` of `SCENE_TARGETS`) of each refined run against the run at
    ``num``, all saved every `SAVE_EVERY` as the figures are, on the fine band of the base run, and
    the three datasets. A setting passes when both are at most the target's bar: the check of
    tests/test_nutrient3d_convergence.py, which ``benchmarks/choose_defaults.py`` applies to the
    point it chooses for B and C.
    """
    from comparisons.studies import TARGETS, target_error

    target = TARGETS[SCENE_TARGETS[name]]
    p = AGAR_MODELS[name]
    base = solve_axisymmetric(p, tau_end=tau_end, save_every=SAVE_EVERY, **num)
    band = (base.attrs["r_band_lo"], base.attrs["r_band_hi"])
    grid = solve_axisymmetric(p, tau_end=tau_end, save_every=SAVE_EVERY, r_band=band, **halved_cells(num))
    step = solve_axisymmetric(p, tau_end=tau_end, save_every=SAVE_EVERY, r_band=band,
                              **dict(num, rtol=num["rtol"] / 8))
    point = lambda ds: {"status": "ok", "tau": ds.tau.values, "r_b": ds.r_b.values, "c_center": ds.c_center.values}
    errors = {lab: target_error(target, point(ds), point(base)) for lab, ds in (("grid", grid), ("step", step))}
    return errors, (base, grid, step)
