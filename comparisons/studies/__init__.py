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
           "NUTRIENT_SAVE_EVERY", "NUTRIENT_CENTER_FROM", "windowed_difference", "WRINKLED_SAMPLE",
           "WRINKLED_SAVE_EVERY", "wrinkled_series_point", "sample_result", "pattern_masks", "pattern_mismatch",
           "mask_excess", "MASK_TOLERANCE"]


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
    ``windows`` names series compared within a time window (`windowed_difference`). A floor of 1
    on a quantity in [0, 1] (a position r/r_b) makes its error absolute.
    """

    bar: float
    floors: tuple
    statement: str
    starts: tuple = ()
    #: (name, dtau): series compared within a time window: the error at a save is the distance to the
    #: other run's curve (linear between its saves) over the times within dtau, taken both ways
    #: (`windowed_difference`), so that a region appearing one save earlier or later (a jump of its outer
    #: radius) or a fast-moving boundary a fraction of a save ahead is not an error
    windows: tuple = ()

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
#: Lagrangian flat: xi = 20, tau 0-5 (`lagrangian_point`); wrinkled: the worst case over the scene
#: sample `WRINKLED_SAMPLE` (`wrinkled_series_point` per scene, tau 0-6; `wrinkled_point`, the
#: accuracy-cost figure's task, measures the script's scene xi = 36, sigma_c = 9 alone at its saves
#: tau = 3, 6); Eulerian: xi = 20, tau 0-3 against the Lagrangian solver (`eulerian_point`).
TARGETS = {
    "nutrient3d-A": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-B": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-C": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-1d": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "nutrient3d-plane": Target(1e-3, _NUTRIENT, _NUTRIENT_TEXT, _NUTRIENT_STARTS),
    "lagrangian-flat": Target(1e-3, (("r_b", 0.0), ("sigma_tt0", 0.0)), "rel. 1e-3 in r_b(5) and sigma_tt(0, 5)"),
    # the pattern boundaries are read off the kymographs and morphology maps, drawn to ~1 % of r_b; the
    # worst case over the scene sample `WRINKLED_SAMPLE` (`wrinkled_series_point`, `sample_result`), at every save
    "lagrangian-wrinkled": Target(1e-2, (("r_b", 0.0), ("wrinkled_outer", 1.0), ("zigzag_outer", 1.0)),
                                  "worst case over the scene sample (xi 2-200, sigma_c = k xi^(2/3), k 0.5-3, both "
                                  "closures): rel. 1e-2 in r_b(tau), abs. 1e-2 in the outer radius r/r_b of the "
                                  "wrinkled (stripe) and of the zigzag region, at every save (0.01) of tau 0-6, "
                                  "matched within one save (each curve linear between saves)", windows=(("wrinkled_outer", 0.01), ("zigzag_outer", 0.01))),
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
    A sample result (`sample_result`: ``scenes``) scores the worst of its scenes, the same scenes as the
    reference's; a result with ``series`` (`wrinkled_point`) is measured on them.
    """
    if run.get("status") != "ok":
        return float("inf")
    if "scenes" in run:   # a sample of scenes (`sample_result`): the worst case over them
        if set(run["scenes"]) != set(ref["scenes"]):
            raise ValueError("target_error: the run and the reference cover different scenes")
        return max(target_error(target, sc, ref["scenes"][name], skip_first=skip_first)
                   for name, sc in run["scenes"].items())
    if "series" in run:   # a result whose measured quantities sit apart from its scalars (`wrinkled_point`)
        return target_error(target, dict(run["series"], status="ok"), ref["series"], skip_first=skip_first)
    errs = []
    starts = dict(target.starts)
    windows = dict(target.windows)
    for name, floor in target.floors:
        v, r = np.atleast_1d(np.asarray(run[name], float)), np.atleast_1d(np.asarray(ref[name], float))
        if name in windows:
            scale = floor if not isinstance(floor, str) else np.abs(np.asarray(ref[floor], float))
            if not np.isscalar(scale) or not scale > 0:
                raise ValueError(f"target_error: the windowed quantity {name} needs a positive number as floor")
            k0 = 1 if skip_first and v.size > 1 else 0
            errs.append(windowed_difference(run["tau"], v, ref["tau"], r, windows[name], start=k0) / scale)
            continue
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

def windowed_difference(tau, values, tau_ref, values_ref, window, *, start=0) -> float:
    r"""The largest distance between two series, each value matched within a time window, taken both ways.

    .. math::

        d = \max\Big(\max_k \operatorname{dist}\big(v_k, \{v^{ref}(t): |t - \tau_k| \le w\}\big),\
                       \max_j \operatorname{dist}\big(v^{ref}_j, \{v(t): |t - \tau^{ref}_j| \le w\}\big)\Big)

    over the saves from index ``start`` on, each series taken piecewise linear in time between its saves (the
    set is the interval between the least and the largest value of the curve over the window): a Hausdorff
    distance in value with the time matched to within ``w``. A pattern boundary jumps where a region appears
    (a rim-first region at r/r_b ~ 0.9) and moves fast just after it (a centre zigzag core grows ~0.08 r_b per
    save 0.01 at xi 2, sigma_c 0.79, tau 0.26): two runs whose onsets fall a fraction of a save apart differ
    there by that motion at one save, not by their accuracy. Matching only the saved values (no interpolation)
    scored 1.0e-2 for 401 nodes, rtol 1e-5 against 801 nodes, rtol 1e-8 there (0.081 against the saved 0.071
    and 0.15); the curve passes 0.081 within the save.

    >>> windowed_difference([0, 1, 2, 3], [0, 0, 5, 5], [0, 1, 2, 3], [0, 5, 5, 5], 1.0)
    0.0
    >>> windowed_difference([0, 1, 2, 3], [0, 0, 5, 5], [0, 1, 2, 3], [0, 0, 0, 5], 0.5)
    2.5
    >>> windowed_difference([0, 1, 2, 3], [0, 0, 5, 5], [0, 1, 2, 3], [0, 0, 0, 5], 0.0)
    5.0
    """
    t, v = np.asarray(tau, float)[start:], np.asarray(values, float)[start:]
    tr, vr = np.asarray(tau_ref, float)[start:], np.asarray(values_ref, float)[start:]
    if t.size == 0 or tr.size == 0:
        return 0.0

    def directed(ta, va, tb, vb):
        # the curve (tb, vb) over [t - w, t + w] (clipped to its span): its saves inside and its two ends
        lo, hi = np.clip(ta - window, tb[0], tb[-1]), np.clip(ta + window, tb[0], tb[-1])
        ends_lo, ends_hi = np.interp(lo, tb, vb), np.interp(hi, tb, vb)
        vmin, vmax = np.minimum(ends_lo, ends_hi), np.maximum(ends_lo, ends_hi)
        i0 = np.searchsorted(tb, lo - 1e-9, side="left")
        i1 = np.searchsorted(tb, hi + 1e-9, side="right")
        for k in range(ta.size):   # the saves inside each window (a few: the window is about one save)
            if i1[k] > i0[k]:
                inside = vb[i0[k]:i1[k]]
                vmin[k], vmax[k] = min(vmin[k], inside.min()), max(vmax[k], inside.max())
        return float(np.max(np.maximum(np.maximum(vmin - va, va - vmax), 0.0)))

    return max(directed(t, v, tr, vr), directed(tr, vr, t, v))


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

    from comparisons.predict import expected_radius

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


def grid_axes(n, *, ncol, width, height, fig=None):
    """A figure (``fig``, or a new one) with n panels on a grid of ``ncol`` columns (unused panels hidden), in
    the package's style (`comparisons.style`); no layout engine (the figures lay it out when they save)."""
    import matplotlib.pyplot as plt

    from comparisons import style

    style.apply()
    ncol = min(n, ncol)
    nrow = (n + ncol - 1) // ncol
    size = (width * ncol, height * nrow)
    if fig is None:
        fig = plt.figure(figsize=size)
    else:
        fig.set_size_inches(size)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def wrinkled_point(*, nodes, rtol, fixed_step=None, friction=36.0, critical_stress=9.0, closure="script",
                   tau_end=6.0, grading=None, rezone=True):
    """One wrinkled Lagrangian run of the Fig. 4C scene: r_b and the pattern boundaries at tau_end.

    The accuracy-cost figure's wrinkled family and the stability figure's wrinkled map
    (docs/model.md section 9); boundaries from `comparisons.analysis.pattern_extent`.
    """
    from chemomech import ConvergenceError, ModelParameters
    from lagrangian import solve

    from comparisons.analysis import pattern_extent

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
    # r_b, stripe_outer_mid, zigzag_outer: the scalars of the stability map and the convergence tests
    # (units of R_b0); "series": the wrinkled target's quantities at the saves tau = 0, 3, 6 (`series_of`)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), "r_b": float(ds.r_b[-1]),
            "stripe_outer_mid": float(pe["wrinkled_outer"][1]), "zigzag_outer": float(pe["zigzag_outer"][-1]),
            "series": series_of(ds),
            "steps": int(ds.attrs.get("stats_steps", 0)), "rejected": int(ds.attrs.get("stats_rejected", 0))}


# the wrinkling scenes' single runs live in `comparisons.studies.runs`
from comparisons.studies.runs import flat_onset_series, onset_series, peak_position, wrinkled_run  # noqa: E402,F401
# the wrinkled target (a sample of scenes over the morphology map) lives in `comparisons.studies.wrinkled`
from comparisons.studies.wrinkled import (  # noqa: E402,F401
    WRINKLED_SAVE_EVERY, MASK_BINS, _k_scene, _scaled, WRINKLED_SAMPLE, sample_scene, series_of, pattern_masks, mask_intervals, intervals_mask, MASK_TOLERANCE, mask_excess, pattern_mismatch, wrinkled_series_point, sample_result)
