"""Picklable study tasks shared by the sweep-based figures (accuracy-cost, stability, fig3).

Each task runs one solver setting and returns a small JSON-able dict: the quantities
the comparison measures, the solver's own wall time, and a ``status``:

* ``"ok"``: the run finished;
* ``"unstable"``: the solver's failure detection stopped it (ConvergenceError), with the message.

Tasks are module-level functions so that `comparisons.sweep.run_sweep` can cache them by
their parameters and run them in worker processes or on a Dask cluster.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

__all__ = ["lagrangian_point", "pareto_front", "relative_error", "Target", "TARGETS", "target_error",
           "NUTRIENT_SAVE_EVERY", "NUTRIENT_CENTER_FROM"]


@dataclass(frozen=True)
class Target:
    r"""The accuracy a scene states for its default numerics, and its measure.

    A run meets the target when its error against the converged reference,

    .. math::

        e = \max_{q,\,k} \frac{|q_k - q_k^{ref}|}{\max(|q_k^{ref}|,\ \text{floor}_q)},

    is at most ``bar``: relative ``bar`` where the reference exceeds the floor, absolute
    ``bar * floor`` below it (`target_error`). ``floors`` names the compared quantities
    (keys of the run's result) with their floor (0: purely relative). ``starts`` names the
    quantities compared only from a time on, as (name, tau): the saved times k with
    ``tau_k >= tau`` (the run's ``tau`` series); the others from the first saved time after 0.
    """

    bar: float
    floors: tuple
    statement: str
    starts: tuple = ()

    def describe(self) -> str:
        return f"{self.bar:g}: {self.statement}"


#: quantity floors of the nutrient scenes: r_b relative; c relative above 1e-2, absolute below
_NUTRIENT = (("r_b", 0.0), ("c_center", 1e-2))
#: saved times of the nutrient scenes' runs, where their target is measured: every 0.1 (1 h), the
#: spacing of the figure runs (`comparisons.agar.SAVE_EVERY` is this), whose r_b(tau) Fig. S3 draws
#: at every saved time
NUTRIENT_SAVE_EVERY = 0.1
#: first time at which c(0, 0, tau) is measured, and drawn (Fig. S2C: the centre's Monod factor over
#: t = 10-50 h, where it fits the slope -1/2). Before it the centre sits in the start's boundary layer
#: (c = 1 under a flux switched on at tau = 0, depleted over sqrt(D tau) < 0.82): model C's row resolves
#: it to 4.5e-3 at tau = 0.1 (grid halving: 3.4e-3; time tolerance / 8: 1.6e-3 at tau = 0.2), and 1e-3
#: there needs every cell ~2-3x finer, finer than the converged reference (docs/model.md section 7)
NUTRIENT_CENTER_FROM = 1.0
_NUTRIENT_TEXT = (f"rel. 1e-3 in r_b(tau) at every saved tau = {NUTRIENT_SAVE_EVERY:g}, "
                  f"{2 * NUTRIENT_SAVE_EVERY:g}, ..., 5 and in c(0,0,tau) at every saved tau >= "
                  f"{NUTRIENT_CENTER_FROM:g} (10 h) where c > 1e-2, abs. 1e-5 below (what Figs. S2, S3 draw)")
_NUTRIENT_STARTS = (("c_center", NUTRIENT_CENTER_FROM),)

#: accuracy target of every scene whose default numerics are chosen by
#: ``benchmarks/choose_defaults.py`` (the scene itself: the task of its family below and in
#: `comparisons.figures.accuracy_cost`). Nutrient scenes: models B, C (`chemomech.AGAR_MODELS`),
#: the 1D column (C's parameters), the plane model (B's), model A (`model_a_point`), tau 0-5;
#: Lagrangian flat: xi = 20, tau 0-5 (`lagrangian_point`); wrinkled: the Fig. 4C scene
#: (`wrinkled_point`: xi = 36, sigma_c = 9, tau 0-6); Eulerian: xi = 20, tau 0-3 against the
#: Lagrangian solver (`eulerian_point`).
TARGETS = {
    "nutrient3d-A": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-B": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-C": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-1d": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-plane": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "lagrangian-flat": Target(1e-3, (("r_b", 0.0), ("sigma_tt0", 0.0)), "rel. 1e-3 in r_b(5) and sigma_tt(0, 5)"),
    # the pattern boundaries are read off the kymographs and morphology maps, drawn to ~1 % of r_b
    "lagrangian-wrinkled": Target(1e-2, (("r_b", 0.0), ("stripe_outer_mid", "r_b"), ("zigzag_outer", "r_b")),
                                  "rel. 1e-2 in r_b(6), and in the stripe (tau 3) and zigzag (tau 6) "
                                  "boundaries relative to r_b"),
    # the cross-check's bar (the Eulerian parity issue): r_b(tau) within 1e-3 of the Lagrangian solver's
    "eulerian-polar": Target(1e-3, (("r_b", 0.0),), "rel. 1e-3 in r_b(tau), tau = 0.5..3, vs the Lagrangian solver"),
    "eulerian-cartesian": Target(1e-2, (("r_b", 0.0),),
                                 "rel. 1e-2 in r_b(tau), tau = 0.5..3, vs the Lagrangian solver"),
}


def target_error(target: Target, run: dict, ref: dict, *, skip_first: bool = True) -> float:
    """The error of `Target` of ``run`` against ``ref`` (dicts of the study tasks); inf if the run failed.

    Series are compared from the second saved time when ``skip_first`` (at tau = 0 the runs
    agree by construction, and the nutrient surface value of the discontinuous start depends
    on dz), and from ``tau_k >= tau`` for the quantities of ``target.starts`` (the run and the
    reference must then save the same times). A floor given as a quantity name (``"r_b"``)
    divides by the reference's value of that quantity (a position measured relative to the radius).
    """
    if run.get("status") != "ok":
        return float("inf")
    errs = []
    starts = dict(target.starts)
    for name, floor in target.floors:
        v, r = np.atleast_1d(np.asarray(run[name], float)), np.atleast_1d(np.asarray(ref[name], float))
        if name in starts:
            tau, tau_ref = np.asarray(run["tau"], float), np.asarray(ref["tau"], float)
            if tau.shape != tau_ref.shape or not np.allclose(tau, tau_ref, rtol=0, atol=1e-9):
                raise ValueError(f"target_error: {name} is compared from tau = {starts[name]:g}, but the run "
                                 "and the reference save different times")
            keep = tau >= starts[name] - 1e-9
            if not keep.any():   # a run that ends before the quantity is measured
                continue
            v, r = v[keep], r[keep]
        elif v.size > 1 and skip_first:
            v, r = v[1:], r[1:]
        if isinstance(floor, str):
            scale = np.abs(np.atleast_1d(np.asarray(ref[floor], float)))[-r.size:]
        else:
            scale = np.maximum(np.abs(r), floor)
        errs.append(float(np.max(np.abs(v - r) / scale)))
    return max(errs)

#: material grid on which Lagrangian c profiles are compared
PROFILE_R0 = np.linspace(0.0, 1.0, 201)


def relative_error(value, reference):
    """|value - reference| / |reference| (absolute when the reference is 0)."""
    value, reference = np.asarray(value, float), np.asarray(reference, float)
    scale = np.max(np.abs(reference)) if np.max(np.abs(reference)) > 0 else 1.0
    return float(np.max(np.abs(value - reference)) / scale)


def pareto_front(cost, error):
    """Indices of the points not dominated in (cost, error), ordered by cost."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    order = np.argsort(cost)
    front, best = [], np.inf
    for i in order:
        if np.isfinite(error[i]) and error[i] < best:
            front.append(int(i))
            best = error[i]
    return front


def lagrangian_point(*, nodes, rtol, friction=20.0, tau_end=5.0, fixed_step=None, kinematic=False, grading=None):
    """One Lagrangian run of the default scene: r_b(tau_end), sigma_tt(0, tau_end), c(R0, tau_end)."""
    from chemomech import ConvergenceError, ModelParameters
    from lagrangian import solve

    t0 = time.perf_counter()
    extra = {} if grading is None else {"grading": grading}
    try:
        ds = solve(ModelParameters(friction=friction), tau_end=tau_end, save_every=tau_end, nodes=nodes,
                   rtol=rtol, fixed_step=fixed_step, kinematic=kinematic, **extra)
    except ConvergenceError as exc:
        return {"status": "unstable", "message": str(exc), "wall": time.perf_counter() - t0}
    end = ds.isel(tau=-1)
    return {
        "status": "ok",
        "wall": float(ds.attrs["wall_time_s"]),
        "r_b": float(end["r_b"]),
        "sigma_tt0": float(end["sigma_tt"][0]),
        "c_profile": np.interp(PROFILE_R0, ds["R0"].values, end["c"].values).tolist(),
        "steps": int(ds.attrs.get("stats_steps", 0)),
        "rejected": int(ds.attrs.get("stats_rejected", 0)),
    }


def nutrient3d_point(*, model="C", geometry="axisymmetric", dr=None, dz=None, rtol, ratio=None, tau_end=5.0,
                     surface_uptake=None, inner_factor=None, dr_max=None, dz_max=None):
    """One nutrient3d run of model B or C: r_b(tau), c_center(tau) at tau = 0, 0.1, ..., tau_end
    (`NUTRIENT_SAVE_EVERY`).

    ``geometry`` 'column' (the 1D column, no ``dr``) and 'plane' (no ``dz``) run the named
    model's parameters in that geometry (the 1D column of Fig. S2C: model C; plane: B).
    """
    from chemomech import AGAR_MODELS, ConvergenceError
    import nutrient3d as n3

    p = AGAR_MODELS[model]
    if surface_uptake is not None:
        p = p.replace(surface_uptake=surface_uptake)
    t0 = time.perf_counter()
    try:
        spacing = {k: v for k, v in (("dr", dr), ("dz", dz), ("ratio", ratio), ("inner_factor", inner_factor),
                                     ("dr_max", dr_max), ("dz_max", dz_max)) if v is not None}
        funcs = {"axisymmetric": n3.solve_axisymmetric, "plane": n3.solve_plane, "column": n3.solve_column,
                 "box": n3.solve_box}
        ds = funcs[geometry](p, tau_end=tau_end, save_every=NUTRIENT_SAVE_EVERY, rtol=rtol, **spacing)
    except ConvergenceError as exc:
        return {"status": "unstable", "message": str(exc), "wall": time.perf_counter() - t0}
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]),
            "tau": ds["tau"].values.tolist(), "r_b": ds["r_b"].values.tolist(),
            "c_center": ds["c_center"].values.tolist(), "cells": int(ds.attrs.get("cells", 0))}


def model_a_point(*, nodes=None, rtol=None, tau_end=5.0, grading=None):
    """The reduced 2D model A (Lagrangian kinematic mode, docs/model.md section 5): r_b(tau), c(0, tau) at
    tau = 0, 0.1, ... (`NUTRIENT_SAVE_EVERY`)."""
    from chemomech import GrowthLaw, reduced_model_parameters
    from lagrangian import solve
    from lagrangian.defaults import TABLE

    row = TABLE["kinematic"]
    ds = solve(reduced_model_parameters(), kinematic=True, growth_law=GrowthLaw.areal(0.5), tau_end=tau_end,
               save_every=NUTRIENT_SAVE_EVERY, nodes=nodes or row["nodes"], rtol=rtol or row["rtol"], grading=grading or row["grading"])
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), "tau": ds["tau"].values.tolist(),
            "r_b": ds["r_b"].values.tolist(), "c_center": ds["c"].isel(R0=0).values.tolist()}


def lagrangian_profile(*, friction, tau, nodes, rtol=None):
    """Lagrangian state at one time tau: r, sigma_tt, anisotropy on the nodes, and r_b (fig3's xi sweep)."""
    from chemomech import ModelParameters
    from lagrangian import solve

    d = solve(ModelParameters(friction=float(friction)), tau_end=tau, save_every=tau, nodes=nodes,
              rtol=rtol).isel(tau=-1)
    return {"r": d["r"].values.tolist(), "sigma_tt": d["sigma_tt"].values.tolist(),
            "anisotropy": d["anisotropy"].values.tolist(), "r_b": float(d["r_b"]),
            "wall": float(d.attrs["wall_time_s"])}


def column_fixed_step_point(*, dz, dt=None, max_sweeps=4, tau_end=5.0, tol=1e-3):
    """The 1D agar column of Fig. S2C (model C's parameters) stepped by FiPy + Newton-linearised
    Monod flux with a fixed step ``dt`` (None: the adaptive BDF2 reference at ``tol``).

    With a fixed step the error control is switched off (tol = 1e9, dt0 = dt_max = dt) and
    each step may sweep the linearised flux ``max_sweeps`` times; a step whose sweeps do not
    converge is retried at dt/4 by the stepper (counted in ``rejected``).
    """
    from chemomech import AGAR_MODELS, ConvergenceError
    from nutrient3d.meshes import column_geometry
    from nutrient3d.stepper import NutrientStepper

    p = AGAR_MODELS["C"]
    g = column_geometry(p.depth, dz=dz)
    if dt is None:
        st = NutrientStepper(g, p, tol=tol)
    else:
        st = NutrientStepper(g, p, tol=1e9, newton_tol=1e-9, dt0=dt, dt_max=dt, max_sweeps=max_sweeps)
    t0 = time.perf_counter()
    try:
        res = st.run(tau_end, np.linspace(0.0, tau_end, 11))
    except (ConvergenceError, FloatingPointError) as exc:
        return {"status": "unstable", "message": str(exc), "wall": time.perf_counter() - t0}
    # cells run bottom to top: the last one is under the surface z = 0
    return {"status": "ok", "wall": time.perf_counter() - t0, "r_b": list(map(float, res["r_b"])),
            "c_top": [float(c[-1]) for c in res["c"]], "rejected": int(st.stats["rejected"] + st.stats["newton_failures"]),
            "steps": int(st.stats["steps"])}


def lagrangian_series(*, friction=20.0, tau_end=3.0, save_every=0.5, nodes=801, rtol=1e-7):
    """Lagrangian r_b(tau) (the reference of the Eulerian families)."""
    from chemomech import ModelParameters
    from lagrangian import solve

    ds = solve(ModelParameters(friction=friction), tau_end=tau_end, save_every=save_every, nodes=nodes, rtol=rtol)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), "tau": ds["tau"].values.tolist(),
            "r_b": ds["r_b"].values.tolist()}


def eulerian_point(*, dx, eps_factor=2.0, friction=20.0, tau_end=3.0, save_every=0.5, method=None, dt=None,
                   grid="polar", transport=None, backend="numba"):
    """One Eulerian run on a domain sized for tau_end with spacing dx and eps = eps_factor dx.

    ``dx`` is the cell size on both grids (polar: domain / cells; Cartesian: the side 2 domain / cells
    of the square cells of [-domain, domain]^2, an even count), as ``dr`` of `eulerian.defaults.TABLE`.
    ``backend``: `eulerian.solve`'s (the quick figures' polar runs: 'numpy', `figures._quick.polar_backend`).
    """
    from chemomech import ConvergenceError, ModelParameters
    from eulerian import solve
    from eulerian.domain import required_domain

    from .predict import expected_radius

    p = ModelParameters(friction=friction)
    eps = eps_factor * dx
    rb = expected_radius(p, tau_end)
    domain = required_domain(p, tau_end, eps, rb) + 4 * dx
    per = 2 if grid == "cartesian" else 1  # cells per unit of domain / dx: the Cartesian domain is a half side
    cells = per * int(np.ceil(domain / dx))
    t0 = time.perf_counter()
    try:
        ds = solve(p, tau_end=tau_end, save_every=save_every, cells=cells, domain=cells * dx / per, interface_width=eps,
                   method=method, dt=dt, grid=grid, expected_radius=rb, transport=transport, backend=backend)
    except ConvergenceError as exc:
        return {"status": "unstable", "message": str(exc), "wall": time.perf_counter() - t0}
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]),
            "tau": ds["tau"].values.tolist(), "r_b": ds["r_b"].values.tolist(), "cells": cells,
            "mass_drift": _mass_drift(ds)}


def _mass_drift(ds):
    """|M - (M_0 + produced)| / (M_0 + produced) at the last time (Eulerian bookkeeping)."""
    if "mass" not in ds or "mass_produced" not in ds:
        return float("nan")
    m, prod = ds["mass"].values, ds["mass_produced"].values
    expected = m[0] + prod[-1]
    return float(abs(m[-1] - expected) / expected)


def run_parts(parts, cache_dir, *, quick, progress, scheduler=None):
    """Run the (key, function) parts of a study figure; a part whose solver is missing is skipped.

    Returns (results, skipped): each function's result, and ``"key: reason"`` for the skipped ones.
    """
    results, skipped = [], []
    for key, fn in parts:
        try:
            results.append(fn(cache_dir / key, quick, progress, scheduler))
        except ImportError as exc:
            skipped.append(f"{key}: {exc}")
    return results, skipped


def grid_axes(n, *, ncol, width, height):
    """A figure with n panels on a grid of ``ncol`` columns (unused panels hidden)."""
    import matplotlib.pyplot as plt

    ncol = min(n, ncol)
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(width * ncol, height * nrow), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def wrinkled_run(*, friction, critical_stress, closure="script", tau_end=6.0, save_every=0.01, nodes=101, rtol=None):
    """One Lagrangian run with wrinkling (``critical_stress = inf``: the flat run), as a Dataset.

    The wrinkle-morphology figures (fig4, s11, s12, kymograph-vs-experiment; docs/model.md
    section 9) share these runs through the sweep cache. Time tolerance: the solver's
    ``wrinkled`` row (`lagrangian.defaults.TABLE`, what `lagrangian.solve` takes for a
    wrinkling run) for the flat baseline too, so that a wrinkled run and its flat baseline
    are the same run up to the first onset (s12 checks it) and differ by physics only.
    """
    from chemomech import ModelParameters
    from lagrangian import solve
    from lagrangian.defaults import TABLE

    p = ModelParameters(friction=float(friction), critical_stress=float(critical_stress), closure=closure)
    return solve(p, tau_end=tau_end, save_every=save_every, nodes=nodes,
                 rtol=TABLE["wrinkled"]["rtol"] if rtol is None else rtol)


def flat_onset_series(*, friction, tau_end=6.0, save_every=0.01, nodes=101):
    """One flat Lagrangian run at friction xi, reduced by `onset_series` to what decides the first
    wrinkle onset for any sigma_c (the morphology map, docs/model.md section 9).

    It runs at the flat row's tolerance (``lagrangian.defaults.TABLE['flat']``, rtol 1e-4), while
    `wrinkled_run` pins its flat baseline to the wrinkled row's (1e-3): the onsets it gives agree
    with the wrinkled runs' to the tolerance of tests/test_morphology.py (the same save index, r/r_b
    within 1e-3), not bit for bit. It is left at the flat row: moving it to 1e-3 would change the
    cached morphology map, whose cells near the onset boundary were not re-checked at 1e-3.
    """
    from chemomech import ModelParameters
    from lagrangian import solve

    ds = solve(ModelParameters(friction=float(friction)), tau_end=tau_end, save_every=save_every, nodes=nodes)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), **onset_series(ds)}


def onset_series(ds):
    """Per-save series of a *flat* run that decide the first wrinkle onset for every sigma_c.

    A run with wrinkling equals the flat run until its first onset, so these series of the
    flat pre-stresses (the stresses of a flat run) give the onset for every sigma_c at once
    (`comparisons.wrinkles.onsets`; docs/model.md section 9): ``hoop_max`` = max_R |s0_tt|,
    ``hoop_max_x`` its r/r_b, ``zigzag_level`` = max_R min(|s0_tt|, 2|s0_rr| - |s0_tt|) (some
    wrinkled element is zigzag iff sigma_c is below it), and ``hoop_centre``,
    ``hoop_edge``, ``hoop_off_centre_max`` (max over r/r_b >= 1/4, away from the central
    plateau), ``r_b``, as lists.
    """
    if "amplitude" in ds:
        raise ValueError("onset_series: needs a flat run (critical_stress = inf), not one with wrinkling")
    ctt, crr = -ds["sigma_tt"].values, -ds["sigma_rr"].values
    x = ds["r"].values / ds["r"].values[:, -1:]
    j = ctt.argmax(axis=1)
    rows = np.arange(ctt.shape[0])
    return {"tau": ds["tau"].values.tolist(), "r_b": ds["r_b"].values.tolist(), "hoop_max": ctt.max(axis=1).tolist(),
            "hoop_max_x": x[rows, j].tolist(), "zigzag_level": np.minimum(ctt, 2 * crr - ctt).max(axis=1).tolist(),
            "hoop_centre": ctt[:, 0].tolist(), "hoop_edge": ctt[:, -1].tolist(),
            "hoop_off_centre_max": np.where(x >= 0.25, ctt, -np.inf).max(axis=1).tolist()}


def wrinkled_point(*, nodes, rtol, fixed_step=None, friction=36.0, critical_stress=9.0, closure="script",
                   tau_end=6.0, grading=None, rezone=True):
    """One wrinkled Lagrangian run of the Fig. 4C scene: r_b and the pattern boundaries at tau_end.

    The accuracy-cost figure's wrinkled family and the stability figure's wrinkled map
    (docs/model.md section 9); boundaries from `comparisons.analysis.pattern_extent`.
    """
    from chemomech import ConvergenceError, ModelParameters
    from lagrangian import solve

    from .analysis import pattern_extent

    p = ModelParameters(friction=float(friction), critical_stress=float(critical_stress), closure=closure)
    t0 = time.perf_counter()
    try:
        extra = {} if grading is None else {"grading": grading}
        if not rezone:
            extra["rezone"] = False
        ds = solve(p, tau_end=tau_end, save_every=tau_end / 2, nodes=nodes, rtol=rtol, fixed_step=fixed_step, **extra)
    except ConvergenceError as exc:
        return {"status": "unstable", "message": str(exc), "wall": time.perf_counter() - t0}
    pe = pattern_extent(ds)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), "r_b": float(ds.r_b[-1]),
            "stripe_outer_mid": float(pe["wrinkled_outer"][1]), "zigzag_outer": float(pe["zigzag_outer"][-1]),
            "steps": int(ds.attrs.get("stats_steps", 0)), "rejected": int(ds.attrs.get("stats_rejected", 0))}
