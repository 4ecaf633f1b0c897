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
* axisymmetric agar scene: the genuinely 3D FiPy mesh (`nutrient3d.solve_box`) against the
  axisymmetric (r, z) model at the same coarse spacing;
* axisymmetric biofilm scene (``check_symmetry=True``, minutes): the Eulerian 2D Cartesian
  run against the Eulerian polar run of the same scene;
* agar block under a frictional axisymmetric biofilm: the choice itself is a measurement. The
  reduced-nutrient and the coupled flat runs are both made (the scene's numerics; the agar's
  ``dr``, ``dz``, ``ratio``, ``agar_rtol``, ``macro_step`` go to the coupled run only), their
  mechanical outputs compared (`mechanics_difference`: r_b, the centre and edge hoop stresses,
  and with a finite sigma_c the first wrinkles' time and place), and `least_model` keeps the
  reduced model when the worst difference is within the scene's tolerance; the chosen model then
  runs the scene's physics (the closure if its flat run reaches sigma_c). Every difference is in
  the attributes (``model_difference_*``).

A scene of several inocula has no reduction: `least_model` sends it to the Eulerian
Cartesian grid (the only solver that can run it), which receives the discs' centres.
"""

from __future__ import annotations

import math

import numpy as np

from chemomech import GrowthLaw
from chemomech.scene import ModelChoice, Scene, least_model

__all__ = ["run_scene", "CHECK_FRICTION", "mechanics_difference", "AGAR_NUMERICS"]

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


#: the numerics of a coupled run that belong to its agar (the others go to the biofilm, both models)
AGAR_NUMERICS = ("dr", "dz", "ratio", "agar_rtol", "macro_step", "iterations")


def _run_coupled(scene: Scene, params=None, **numerics):
    from .coupled import solve_coupled

    return solve_coupled(params if params is not None else scene.params, scene.agar, tau_end=scene.tau_end,
                         save_every=scene.save_every, growth_law=_growth_law(scene), **numerics)


def mechanics_difference(reduced, coupled, critical_stress=math.inf) -> dict:
    """How far the reduced-nutrient flat run's mechanics lie from the coupled one's (relative, worst over tau).

    ``r_b``: max |r_b difference| / r_b; ``hoop_centre``, ``hoop_edge``: max |sigma_tt difference| at the
    centre and the edge over max |sigma_tt| there (coupled); with a finite ``critical_stress`` the first
    wrinkles by the flat-run shortcut (`comparisons.wrinkles.onsets`): ``onset_tau`` (relative to the coupled
    onset time) and ``onset_place`` (r/r_b; inf when only one run wrinkles). ``worst``: the largest.
    """
    from .studies.runs import onset_series
    from .wrinkles import onsets

    tau = coupled["tau"].values
    rb = np.interp(tau, reduced["tau"].values, reduced["r_b"].values)
    out = {"r_b": float(np.max(np.abs(rb - coupled["r_b"].values) / coupled["r_b"].values))}
    for key, j in (("hoop_centre", 0), ("hoop_edge", -1)):
        a = np.interp(tau, reduced["tau"].values, reduced["sigma_tt"].values[:, j])
        b = coupled["sigma_tt"].values[:, j]
        out[key] = float(np.max(np.abs(a - b)) / max(float(np.max(np.abs(b))), 1e-300))
    if math.isfinite(critical_stress):
        o = [onsets(onset_series(ds), [critical_stress]) for ds in (reduced, coupled)]
        t = [float(x["tau"][0]) for x in o]
        if all(math.isfinite(v) for v in t):
            out["onset_tau"] = abs(t[0] - t[1]) / t[1]
            out["onset_place"] = abs(float(o[0]["r_over_rb"][0]) - float(o[1]["r_over_rb"][0]))
        elif any(math.isfinite(v) for v in t):
            out["onset_tau"] = out["onset_place"] = math.inf
    out["worst"] = max(out.values())
    return out


def _run_agar_biofilm(scene: Scene, numerics):
    """The agar scene under a frictional biofilm: reduced or coupled, chosen from their mechanics (module docstring)."""
    p = scene.params
    agar_num = {k: numerics[k] for k in AGAR_NUMERICS if k in numerics}
    bio = {k: v for k, v in numerics.items() if k not in AGAR_NUMERICS}
    flat_p = p.replace(critical_stress=math.inf)
    flat_choice = least_model(scene)._replace(mechanics="flat")
    reduced = _run_lagrangian(scene, flat_choice, params=flat_p, **bio)
    coupled = _run_coupled(scene, params=flat_p, **bio, **agar_num)
    diff = mechanics_difference(reduced, coupled, p.critical_stress)
    choice = least_model(scene, mechanics_difference=diff["worst"])
    flat = reduced if choice.solver == "lagrangian" else coupled
    if math.isfinite(p.critical_stress):
        choice = least_model(scene, mechanics_difference=diff["worst"], max_compression=_max_compression(flat))
    if choice.mechanics == "wrinkling":
        ds = (_run_lagrangian(scene, choice, **bio) if choice.solver == "lagrangian"
              else _run_coupled(scene, **bio, **agar_num))
    else:
        ds = flat
    ds.attrs.update(choice.as_attrs())
    ds.attrs["model_compared"] = "reduced 2D nutrient against the coupled agar block, flat runs"
    ds.attrs.update({f"model_difference_{k}": v for k, v in diff.items()})
    return ds


def _run_nutrient3d(scene: Scene, choice: ModelChoice, geometry=None, **numerics):
    from nutrient3d import solve

    geometry = geometry or ("axisymmetric" if choice.geometry == "axisymmetric" else "box")
    return solve(scene.agar, geometry=geometry, tau_end=scene.tau_end, save_every=scene.save_every, **numerics)


def _run_eulerian(scene: Scene, choice: ModelChoice, grid=None, **numerics):
    from .predict import eulerian_solve as solve

    grid = grid or ("polar" if choice.geometry == "axisymmetric" else "cartesian")
    if grid == "cartesian" and scene.inocula != ((0.0, 0.0),):
        numerics = dict(numerics, inocula=scene.inocula)  # the discs' centres (one at the origin: the default)
    return solve(scene.params, tau_end=scene.tau_end, save_every=scene.save_every, grid=grid, **numerics)


def _agar_check(scene, choice, ds, numerics):
    coarse = {k: numerics[k] for k in ("dr", "dz") if k in numerics} or dict(dr=0.2, dz=0.1)
    axi = _run_nutrient3d(scene, choice, geometry="axisymmetric", **coarse)
    box = _run_nutrient3d(scene, choice, geometry="box", **coarse)
    ds.attrs["check_model"] = f"nutrient3d genuinely 3D mesh vs axisymmetric at {coarse}"
    ds.attrs["check_r_b_difference"] = _r_b_difference(box, axi)
    ds.attrs["check_c_center_difference"] = float(np.max(np.abs(box["c_center"].values - axi["c_center"].values)))
    return ds


def run_scene(scene: Scene, *, check: bool = False, check_symmetry: bool = False, **numerics):
    """Run ``scene`` with the least model it needs.

    Parameters
    ----------
    scene : Scene
    check : bool
        Also run the fuller model and record the measured difference in the attributes.
    **numerics
        Solver-specific numerical options (e.g. ``nodes``, ``rtol`` for the Lagrangian solver,
        ``dr``, ``dz`` for nutrient3d, ``cells`` for the Eulerian solver).
    check_symmetry : bool
        For an axisymmetric biofilm scene, also run the Eulerian polar and 2D Cartesian grids and
        record their r_b difference (minutes of compute).

    Returns
    -------
    xarray.Dataset
        The result in the shared schema, with ``model_*`` (and ``check_*``) attributes.
    """
    choice = least_model(scene)
    if choice.solver == "coupled":
        return _run_agar_biofilm(scene, numerics)
    if choice.solver == "nutrient3d":
        ds = _run_nutrient3d(scene, choice, **numerics)
        ds.attrs.update(choice.as_attrs())
        return _agar_check(scene, choice, ds, numerics) if check else ds
    if choice.solver == "eulerian":
        ds = _run_eulerian(scene, choice, **numerics)
        ds.attrs.update(choice.as_attrs())
        return ds
    if choice.mechanics == "wrinkling":
        # decide from a flat run whether the closure is needed at all
        flat = _run_lagrangian(scene, choice._replace(mechanics="flat"), **numerics)
        choice = least_model(scene, max_compression=_max_compression(flat))
        ds = flat if choice.mechanics == "flat" else _run_lagrangian(scene, choice, **numerics)
    else:
        ds = _run_lagrangian(scene, choice, **numerics)
    ds.attrs.update(choice.as_attrs())
    if check:
        # the fuller model at the numerics the reduced run used (the Lagrangian defaults differ by
        # physics, lagrangian.defaults.resolve): the check then measures the reduction only
        numerics = {**{k: ds.attrs[k] for k in ("nodes", "grading", "rtol")}, **numerics}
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
    if check_symmetry and choice.geometry == "axisymmetric":
        cart = _run_eulerian(scene, choice, grid="cartesian")
        a = cart.attrs
        # the polar run at the Cartesian run's spacing and interface width
        polar = _run_eulerian(scene, choice, grid="polar", cells=int(round(a["cells"] / 2)), domain=a["domain"],
                              interface_width=a["interface_width"])
        ds.attrs["check_symmetry_model"] = ("eulerian cartesian 2D vs eulerian polar at the same dx = "
                                            f"{2 * a['domain'] / a['cells']:.3g}, eps = {a['interface_width']:.3g}")
        ds.attrs["check_symmetry_spread"] = float(np.max(cart["r_b_spread"].values / cart["r_b"].values))
        ds.attrs["check_symmetry_r_b_difference"] = _r_b_difference(cart, polar)
    return ds
