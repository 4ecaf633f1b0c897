"""Run a `chemomech.scene.Scene` with the least model it needs, and check reductions.

`run_scene` asks `chemomech.scene.least_model` which model the scene needs, runs it,
and records the choice and the reasons in the result's attributes
(``model_solver``, ``model_mechanics``, ``model_reasons``, ...). With ``check=True`` it
also runs the fuller model the reduction replaced and records the measured difference
(``check_model``, ``check_r_b_difference``): the fuller model runs only as a check.

Reductions and their checks:

* flat below sigma_c: the same run with the wrinkling closure switched on must give an
  identical result (no wrinkle anywhere) -- exact;
* kinematic at zero friction: the force-balance model at small friction
  (``CHECK_FRICTION``) -- exact for uniform growth (r = R0 e^tau, stress free);
* axisymmetric: the Eulerian Cartesian 2D run of the same scene (when the scene is run by
  the Eulerian solver).
"""

from __future__ import annotations

import math

import numpy as np

from chemomech import GrowthLaw
from chemomech.scene import ModelChoice, Scene, least_model

__all__ = ["run_scene", "CHECK_FRICTION"]

#: friction of the force-balance run that checks the kinematic (friction-free) reduction
CHECK_FRICTION = 1e-3


def _growth_law(scene: Scene):
    if scene.growth == "areal":
        return GrowthLaw.areal(scene.params.half_rate)
    return None


def _run_lagrangian(scene: Scene, choice: ModelChoice, params=None, **numerics):
    from lagrangian import solve

    p = params if params is not None else scene.params
    if choice.mechanics == "flat" and math.isfinite(p.critical_stress):
        p = p.replace(critical_stress=math.inf)
    return solve(p, tau_end=scene.tau_end, save_every=scene.save_every,
                 kinematic=choice.mechanics == "kinematic", growth_law=_growth_law(scene), **numerics)


def _max_compression(ds) -> float:
    return float(np.max(-np.minimum(np.minimum(ds["sigma_rr"].values, ds["sigma_tt"].values), 0.0)))


def _r_b_difference(a, b) -> float:
    rb_b = np.interp(a["tau"].values, b["tau"].values, b["r_b"].values)
    return float(np.max(np.abs(a["r_b"].values - rb_b) / np.abs(rb_b)))


def run_scene(scene: Scene, *, check: bool = False, **numerics):
    """Run ``scene`` with the least model it needs.

    Parameters
    ----------
    scene : Scene
    check : bool
        Also run the fuller model and record the measured difference in the attributes.
    **numerics
        Solver-specific numerical options (e.g. ``nodes``, ``rtol`` for the Lagrangian solver).

    Returns
    -------
    xarray.Dataset
        The result in the shared schema, with ``model_*`` (and ``check_*``) attributes.
    """
    choice = least_model(scene)
    if choice.solver != "lagrangian":
        raise NotImplementedError(f"run_scene: the {choice.solver} path is not wired yet")
    if choice.mechanics == "wrinkling":
        # decide from a flat run whether the closure is needed at all
        flat = _run_lagrangian(scene, choice._replace(mechanics="flat"), **numerics)
        choice = least_model(scene, max_compression=_max_compression(flat))
        ds = flat if choice.mechanics == "flat" else _run_lagrangian(scene, choice, **numerics)
    else:
        ds = _run_lagrangian(scene, choice, **numerics)
    ds.attrs.update(choice.as_attrs())
    if check:
        if choice.mechanics == "flat" and math.isfinite(scene.params.critical_stress):
            fuller = _run_lagrangian(scene, choice._replace(mechanics="wrinkling"), **numerics)
            ds.attrs["check_model"] = "lagrangian with the wrinkling closure"
            ds.attrs["check_max_amplitude"] = float(np.max(fuller["amplitude"].values))
        elif choice.mechanics == "kinematic":
            fuller = _run_lagrangian(scene, choice._replace(mechanics="flat"),
                                     params=scene.params.replace(friction=CHECK_FRICTION), **numerics)
            ds.attrs["check_model"] = f"lagrangian force balance at friction {CHECK_FRICTION:g}"
        else:
            fuller = None
            ds.attrs["check_model"] = "none: no reduction to check"
        if fuller is not None:
            ds.attrs["check_r_b_difference"] = _r_b_difference(ds, fuller)
            ds.attrs["check_field_difference"] = float(np.max(np.abs(ds["r"].values - fuller["r"].values)
                                                              / np.maximum(np.abs(fuller["r_b"].values), 1e-300)[:, None]))
    return ds
