r"""Model A (the reduced 2D model, from the Lagrangian solver) and the J_0 calibration of B and C.

docs/model.md section 5: the paper chose its parameters "such that the three models result in similar biofilm
expansion dynamics", but with its J_0 values they do not. `calibrate_uptake` fits J_0 of
model B or C (K, D, H_s kept) so that r_b(tau) matches model A's in least squares over the
saved times in [0, tau_end]:

.. math::

    J_0^* = \arg\min_{J_0} \sum_k \left[r_b^{B|C}(\tau_k; J_0) - r_b^{A}(\tau_k)\right]^2 .

The fit runs on a coarse grid (bounded Brent search in ln J_0), then the fitted J_0 is run at
the requested resolution and the residual reported. This module is the one place in
`nutrient3d` that calls another solver (`lagrangian`), imported inside `model_a_run`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from chemomech import ConvergenceError

from chemomech.results import cached_run

from .agar import scene_parameters, scene_run

__all__ = ["model_a_available", "model_a_run", "calibrate_uptake", "PAPER_UPTAKE"]

#: J_0 of the paper (docs/model.md section 5)
PAPER_UPTAKE = {"B": 0.26, "C": 2.2}


def model_a_available() -> bool:
    """True if the Lagrangian solver (with its kinematic mode) can be imported."""
    try:
        from lagrangian import solve  # noqa: F401
    except ImportError:
        return False
    return True


def model_a_run(out_dir, *, tau_end=5.0, save_every=0.1, quick=False):
    """Model A: `lagrangian.solve(reduced_model_parameters(), kinematic=True, growth_law=areal(0.5))`, cached.

    Numerics: the ``kinematic`` row of `lagrangian.defaults.TABLE` (quick: 41 nodes).
    """
    from chemomech import GrowthLaw, reduced_model_parameters

    from lagrangian.defaults import TABLE

    mp = reduced_model_parameters()
    num = dict(TABLE["kinematic"])  # model A's row, chosen to meet its target (comparisons.studies.TARGETS)
    if quick:
        num["nodes"] = 41

    def compute():
        from lagrangian import solve

        return solve(mp, kinematic=True, growth_law=GrowthLaw.areal(mp.half_rate), tau_end=tau_end,
                     save_every=save_every, **num)

    key = {"model": "A", "params": repr(mp), "tau_end": tau_end, "save_every": save_every, **num}
    return cached_run(Path(out_dir) / "cache", "A", key, compute)


def _misfit(ds, target):
    rb_t = np.interp(ds.tau.values, target.tau.values, target.r_b.values)
    return float(np.sum((ds.r_b.values - rb_t) ** 2))


def calibrate_uptake(out_dir, name, target, *, quick=False, progress=False, bounds=(1e-3, 10.0)):
    """Fit J_0 of model ``name`` ("B" or "C") to the r_b(tau) of ``target`` (model A's dataset).

    Returns ``(J0_fit, dataset_at_J0_fit, info)`` with the rms r_b misfit before and after.
    """
    from scipy.optimize import minimize_scalar

    tau_end = float(target.tau[-1])
    evals = []

    def cost(logj):
        J = float(math.exp(logj))
        try:
            ds = scene_run(out_dir, name, quick=True, tau_end=tau_end, save_every=0.25, surface_uptake=J)
            f = _misfit(ds, target)
        except ConvergenceError:
            # the biofilm outgrew the block: far too little uptake; a penalty decreasing with J
            f = 1e6 * (1 + bounds[1] - J)
        evals.append((J, f))
        return f

    res = minimize_scalar(cost, bounds=(math.log(bounds[0]), math.log(bounds[1])), method="bounded",
                          options={"xatol": 2e-3})
    J_fit = float(math.exp(res.x))
    ds = scene_run(out_dir, name, quick=quick, progress=progress, tau_end=tau_end, surface_uptake=J_fit)
    paper = scene_run(out_dir, name, quick=quick, progress=progress, tau_end=tau_end)
    n = ds.sizes["tau"]
    info = {"J0_paper": PAPER_UPTAKE[name], "J0_fit": J_fit, "evaluations": len(evals),
            "rms_misfit_fit": math.sqrt(_misfit(ds, target) / n),
            "rms_misfit_paper": math.sqrt(_misfit(paper, target) / paper.sizes["tau"]),
            "params": scene_parameters(name, surface_uptake=J_fit)}
    return J_fit, ds, info
