"""The runs behind Figs. S2 and S3 (docs/model.md section 5), cached in the figure folder.

`scene_run(out_dir, "C", quick=...)` returns model C's dataset (B, C: axisymmetric; "1d": the
column with C's parameters), computed once per parameter set and resolution and stored in
``out_dir/cache``. ``quick`` uses a coarse grid and a looser time tolerance (for tests).
"""

from __future__ import annotations

from pathlib import Path

from chemomech import AGAR_MODELS

from chemomech.results import cached_run

from nutrient3d.models import DEFAULTS, solve_axisymmetric, solve_column

__all__ = ["NUMERICS", "scene_numerics", "scene_parameters", "scene_run", "parameter_text"]

#: numerical settings of the figure runs: full (the converged defaults) and quick
NUMERICS = {
    False: dict(DEFAULTS),
    True: {"dr": 0.1, "dz": 0.05, "ratio": 1.2, "rtol": 3e-3},
}


def scene_numerics(name, quick=False, params=None):
    """Numerical settings of the figure run of model ``name``.

    Model B's centre concentration is exponentially small (c ~ exp(-r_b/l), l = sqrt(D H_s/J_0)
    = 0.36) and falls from 1 to 0.01 by tau = 0.6: its relative accuracy needs dr = 0.0125
    everywhere (inner_factor 1), dz = H_s/8 and rtol = 5e-5 (measured in
    tests/test_nutrient3d_convergence.py; B stays cheap, ~1700 cells).
    """
    num = dict(NUMERICS[bool(quick)])
    if name == "B":
        p = params if params is not None else AGAR_MODELS["B"]
        num["dz"] = min(num["dz"], p.depth / 8)
        if not quick:
            num.update(dr=0.0125, inner_factor=1.0, rtol=5e-5)
    return num


def scene_parameters(name, **changes):
    """`AgarParameters` of model B or C (the 1D column uses C's), with changes (e.g. surface_uptake)."""
    base = AGAR_MODELS["C" if name == "1d" else name]
    return base.replace(**changes) if changes else base


def scene_run(out_dir, name, *, quick=False, progress=False, tau_end=5.0, save_every=0.1, **changes):
    """Cached run of model ``name`` in {"B", "C", "1d"} with parameter changes."""
    p = scene_parameters(name, **changes)
    num = scene_numerics(name, quick, p)
    key = {"model": name, "params": repr(p), "tau_end": tau_end, "save_every": save_every, **num}
    if name == "1d":
        compute = lambda: solve_column(p, tau_end=tau_end, save_every=save_every, dz=num["dz"],
                                       ratio=num["ratio"], rtol=num["rtol"], progress=progress)
    else:
        compute = lambda: solve_axisymmetric(p, tau_end=tau_end, save_every=save_every, progress=progress,
                                             **num)
    return cached_run(Path(out_dir) / "cache", name, key, compute)


def parameter_text(p, label):
    """One-line statement of a model's parameters for a figure."""
    return (f"{label}: R_s = {p.radius:g}, H_s = {p.depth:g}, K = {p.half_rate:g}, "
            f"J_0 = {p.surface_uptake:.4g}, D = {p.diffusivity:.4g} (units R_b0 = 2 mm, tau_0 = 10 h)")
