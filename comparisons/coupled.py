r"""The frictional biofilm on the FiPy agar block, coupled both ways (issue 27; docs/model.md section 14).

`solve_coupled(params, agar)` runs the Lagrangian force-balance biofilm
(`lagrangian.stepper.BiofilmStepper`: every physics it has) on the agar block of `nutrient3d`
(axisymmetric (r, z) cylinder, or the depth-averaged plane model; any R_s, H_s, J_0, K, D):

* the agar's surface concentration c_s(r) under each material point, at its current position,
  sets its growth rate k_g(c_s) (the biofilm's own growth law, ``params.growth_law()`` unless
  ``growth_law`` is given: c_s replaces the reduced model's c);
* the biofilm's footprint (r < r_b, and 1/J_e at its nodes) sets the surface flux
  -D dc/dz = J_0 phi(c_s)/J_e under it, 0 elsewhere (`chemomech.coupling`).

Scheme: operator splitting over macro steps [tau_n, tau_n+1] of length at most ``macro_step``
(steps land on the save times), Picard-iterated and time-symmetric. Iteration k advances the agar
from tau_n with the footprint linear in time from its value at tau_n to the current guess for
tau_n+1 (covered fraction and flux w J_0/J_e per face interpolated; `NutrientStepper.advance`'s
``weights_end``), then the biofilm from tau_n with the surface field frozen at the mean of
c_s(tau_n) and the agar's new c_s(tau_n+1); the biofilm's new footprint is the next guess (the
first guess: the footprint at tau_n). One iteration holds the agar's footprint at its start value
(first order in it); two or more are second order (the linear footprint and the mean field are both
second-order quadratures of their field over the step). A footprint frozen at the mean of its two
ends (`chemomech.coupling.mean_face_weights`) is second order too, but its jumps between macro
steps cost the agar's BDF2 twice the steps (1,276 + 657 rejected against 577 + 134 on the default
scene) and 2.5 times the error in r_b(5) against a fine run (benchmarks/coupled.py). The macro steps on [0, 1] are graded too (`_macro_times`: the agar's surface value starts like
1 - a tau^(1/2)). Measured (tests/test_coupled.py, test_coupled_slow.py): orders 2.56 / 2.30 in r_b /
c(0, 0) at tau 1 and 1.93 / 2.06 at tau 5. Inside
a macro step each solver keeps its own adaptive integrator (TR-BDF2 and BDF2), carried across
macro steps; a retried iteration restarts both from their tau_n state.

Nutrient: the agar stepper books the uptake it removes (w A G of every face, Newton-linearised as
in `nutrient3d.stepper`), so agar nutrient + cumulative uptake = initial to the linear solver's
tolerance, whatever the footprint (``nutrient_total`` + ``uptake_total``).

The layers: `lagrangian` and `nutrient3d` know only `chemomech.coupling`; this module, in
`comparisons`, drives both.

The result (``solver = 'coupled'``): the biofilm fields of `lagrangian.solve` on (tau, R0) (``c``
is c_s at the node; ``material_radius`` the nodes' R0 after rezoning), the agar's ``c_agar`` on
(tau, r_agar, z) and ``c_surface`` on (tau, r_agar), ``c_center``, ``uptake_total``,
``nutrient_total`` and ``r_b``. The agar's radial coordinate is ``r_agar`` because ``r`` is the
biofilm's current-radius field.
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from chemomech import AgarParameters, ConvergenceError, Interrupted, ModelParameters, ParameterError
from chemomech.coupling import SurfaceField, face_weights
from chemomech.errors import check_positive, check_range
from chemomech.progress import progress_bar
from chemomech.results import cached_run, make_result, save_times

__all__ = ["solve_coupled", "AgarBlock", "MACRO_STEP", "ITERATIONS", "GEOMETRIES", "coupled_run"]

from .coupled_defaults import ITERATIONS, MACRO_STEP, START_GRADING

GEOMETRIES = ("axisymmetric", "plane")


class AgarBlock:
    """The agar of `nutrient3d` driven by a prescribed footprint (`chemomech.coupling.Agar`).

    ``geometry`` 'axisymmetric' (the (r, z) cylinder) or 'plane' (depth-averaged: uptake
    J_0/H_s per unit volume). Spacings default to the model row of `nutrient3d.defaults.TABLE`
    ('B' for thin agar H_s < 0.5, else 'C'; 'plane' its own row). ``r_band`` is the fine radial band
    (it must hold the rim: `solve_coupled` widens it and reruns if the rim leaves it).
    """

    def __init__(self, agar: AgarParameters, *, geometry="axisymmetric", dr=None, dz=None, ratio=None, rtol=None,
                 r_band=(0.9, 4.0), reservoir=False):
        from nutrient3d.defaults import ATOL_FACTOR, DR_MAX, DZ_MAX, INNER_FACTOR, TABLE
        from nutrient3d.meshes import axisymmetric_geometry, plane_geometry
        from nutrient3d.stepper import NutrientStepper

        if geometry not in GEOMETRIES:
            raise ParameterError("geometry", geometry, "one of " + ", ".join(GEOMETRIES))
        row = TABLE["plane" if geometry == "plane" else ("B" if agar.depth < 0.5 else "C")]
        self.row = row
        dr = float(row["dr"]) if dr is None else check_range("dr", dr, 0, min(0.25, agar.radius / 4), lo_open=True)
        ratio = float(row["ratio"]) if ratio is None else check_range("ratio", ratio, 1.0, 2.0)
        rtol = float(row["rtol"]) if rtol is None else check_range("agar_rtol", rtol, 0, 0.1, lo_open=True)
        inner = float(row.get("inner_factor", INNER_FACTOR))
        dr_max = float(row.get("dr_max", DR_MAX))
        self.settings = dict(geometry=geometry, dr=dr, ratio=ratio, agar_rtol=rtol, inner_factor=inner,
                             r_band_lo=float(r_band[0]), r_band_hi=float(r_band[1]))
        if geometry == "plane":
            g = plane_geometry(agar.radius, dr=dr, r_lo=r_band[0], r_hi=r_band[1], ratio=ratio, dr_max=dr_max,
                               inner_factor=inner)
            uptake = agar.surface_uptake / agar.depth
        else:
            dz = float(row["dz"]) if dz is None else check_range("dz", dz, 0, min(0.5, agar.depth / 2), lo_open=True)
            dz_max = float(row.get("dz_max", DZ_MAX))
            g = axisymmetric_geometry(agar.radius, agar.depth, dr=dr, dz=dz, r_lo=r_band[0], r_hi=r_band[1],
                                      ratio=ratio, dr_max=dr_max, dz_max=dz_max, inner_factor=inner)
            self.settings.update(dz=dz, dz_max=dz_max)
            uptake = None
        self.g = g
        self.params = agar
        self.stepper = NutrientStepper(g, agar, uptake=uptake, tol=rtol, floor=ATOL_FACTOR)
        self.state = self.stepper.initial_state()
        if not np.all(np.diff(g.surface_r) > 0):   # the uptake faces in radial order: c_s(r) is read off them
            raise RuntimeError("AgarBlock: the uptake faces are not in radial order")  # pragma: no cover
        self.weights = None    # the footprint weights of the last step
        #: c = 1 held outside the footprint (the reduced model's rim condition; a limit test, not an agar)
        self.reservoir = bool(reservoir)
        self.settings["reservoir"] = self.reservoir

    @property
    def tau(self):
        return self.state.tau

    def weights_of(self, footprint):
        """(w, density) of the uptake faces under a `chemomech.coupling.Footprint` (and, with a reservoir,
        ``hold``: 1 on the faces the biofilm does not touch at all, where c = 1 is held)."""
        w, d = face_weights(footprint, self.g.covered, self.g.surface_r)
        if self.reservoir:
            return w, d, (w <= 0).astype(float)
        return w, d

    def advance(self, tau_to, weights, r_b, weights_end=None):
        """To ``tau_to`` under the face ``weights`` (frozen), or linear from them to ``weights_end``."""
        self.stepper.advance(self.state, tau_to, weights, r_b, weights_end=weights_end)
        self.weights = weights if weights_end is None else weights_end

    def surface_values(self, weights=None):
        """c_s of every uptake face (the eliminated value under the biofilm, the cell value elsewhere)."""
        st, c = self.stepper, self.state.hist[-1][1]
        weights = self.weights if weights is None else weights
        if weights is None:
            return c[self.g.cells].copy()
        st.footprint = weights
        try:
            w, s, _, _ = st.surface(c, None)
        finally:
            st.footprint = None
        return np.where(w > 0, s, c[self.g.cells])

    def surface(self, weights=None) -> SurfaceField:
        """c_s(r) at the faces' radii; ``weights`` (default the last step's): the footprint the surface values
        are eliminated under (the biofilm's at the step's end, not the step's frozen mean)."""
        cs = self.surface_values(weights)
        return SurfaceField(self.g.surface_r, cs, self.tau)

    def snapshot(self):
        return self.state.copy(), self.weights

    def restore(self, snap):
        state, self.weights = snap
        self.state = state.copy()

    def uptake_total(self):
        return float(self.state.hist[-1][3])

    def nutrient_total(self):
        return self.stepper.total(self.state.hist[-1][1])

    def c_field(self):
        """The agar's c on (r, z) (axisymmetric) or (r, 1) (plane), and the coordinates."""
        g, c = self.g, self.state.hist[-1][1]
        hr = g.spacing["r"]
        r = np.cumsum(hr) - hr / 2
        if g.kind == "plane":
            return r, np.zeros(1), c[:, None].copy()
        hz = g.spacing["z"]
        z = np.asarray(g.mesh.cellCenters.value[1][:: len(hr)])
        return r, z, c.reshape(len(hz), len(hr)).T.copy()


def _validate(params, agar, tau_end, save_every, macro_step, iterations):
    if not isinstance(params, ModelParameters):
        raise ParameterError("params", params, "a chemomech.ModelParameters")
    if not isinstance(agar, AgarParameters):
        raise ParameterError("agar", agar, "a chemomech.AgarParameters")
    if params.friction <= 0:
        raise ParameterError("friction", params.friction, "(0, inf): the coupled biofilm has a force balance",
                             hint="the friction-free biofilm on the agar is nutrient3d's kinematic run")
    tau_end = check_positive("tau_end", tau_end)
    save_every = check_range("save_every", save_every, 0, tau_end, lo_open=True)
    macro_step = check_range("macro_step", macro_step, 0, 1.0, lo_open=True)
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or not 1 <= iterations <= 10:
        raise ParameterError("iterations", iterations, "an integer in [1, 10]")
    return tau_end, save_every, macro_step, int(iterations)


def _macro_times(times, macro_step, grading=None):
    """Macro-step ends: every save interval split into equal steps of at most ``macro_step``, and on
    [0, T_g] (T_g = min(1, tau_end)) the graded ends tau_n = T_g (n/N)^p too, N = T_g/macro_step and
    p = ``grading`` (default `START_GRADING`): the agar's surface value starts like 1 - a tau^(1/2)
    (a flux switched on at tau = 0), where frozen means of uniform steps lose an order (measured 1.56
    instead of 2 in r_b(1) with p = 1)."""
    p = START_GRADING if grading is None else grading
    out = []
    for a, b in zip(times[:-1], times[1:]):
        n = max(1, int(math.ceil((b - a) / macro_step - 1e-9)))
        out.extend(a + (b - a) * np.arange(1, n + 1) / n)
        out[-1] = b
    out = np.array(out)
    if p > 1:
        tg = min(1.0, float(times[-1]))
        n = max(1, int(math.ceil(tg / macro_step - 1e-9)))
        graded = tg * (np.arange(1, n + 1) / n) ** p
        out = np.union1d(out, graded)
        out = out[np.concatenate([np.diff(out) > 1e-6 * macro_step, [True]])]   # no slivers (the last is kept)
    return out


class _RimOutside(Exception):
    def __init__(self, r_b):
        self.r_b = r_b


def solve_coupled(params: ModelParameters = ModelParameters(), agar: AgarParameters | None = None, *,
                  tau_end=5.0, save_every=0.1, macro_step=MACRO_STEP, iterations=ITERATIONS,
                  geometry="axisymmetric", dr=None, dz=None, ratio=None, agar_rtol=None, r_band=None,
                  nodes=None, grading=None, rtol=None, growth_law=None, wrinkle_regime=None, progress=False,
                  dataset=True, start_grading=None, reservoir=False):
    """Run the two-way coupled biofilm and agar (module docstring).

    Parameters
    ----------
    params : chemomech.ModelParameters
        The biofilm (friction > 0; compressible, wrinkling, plasticity as in `lagrangian.solve`).
    agar : chemomech.AgarParameters
        The agar block (default model C, `chemomech.AGAR_MODELS`).
    tau_end, save_every : float
        Final time and save interval (macro steps land on the save times).
    macro_step : float
        Largest macro step of the coupling, in (0, 1].
    iterations : int
        Picard iterations per macro step (1: first order; >= 2: second order).
    geometry : {'axisymmetric', 'plane'}
        The agar model: the (r, z) cylinder, or the depth-averaged plane (uptake J_0/H_s).
    dr, dz, ratio, agar_rtol : float, optional
        The agar's numerics (default its row of `nutrient3d.defaults.TABLE`).
    r_band : (float, float), optional
        The agar's fine radial band; default [0.9, r_b(tau_end) + 0.3] from a coarse kinematic
        pre-run of the same agar (k_a = 2 phi), widened and rerun if the rim leaves it.
    nodes, grading, rtol, growth_law, wrinkle_regime
        The biofilm's numerics and growth law (as for `lagrangian.solve`).
    start_grading : float, optional
        The macro steps' grading on [0, 1] (`_macro_times`; default `START_GRADING`, 1: none).
    reservoir : bool
        Hold c = 1 on the agar faces the biofilm does not cover (a limit test: the plane agar then is the
        reduced model, whose rim condition is c = 1; the reservoir's supply counts as negative uptake).
    """
    from lagrangian.stepper import BiofilmStepper

    if agar is None:
        from chemomech import AGAR_MODELS

        agar = AGAR_MODELS["C"]
    tau_end, save_every, macro_step, iterations = _validate(params, agar, tau_end, save_every, macro_step,
                                                            iterations)
    if r_band is None:
        r_band = (0.9, _kinematic_radius(agar, tau_end, geometry) + 0.3)
    for attempt in range(4):
        try:
            return _run(params, agar, r_band=r_band, tau_end=tau_end, save_every=save_every, macro_step=macro_step,
                        iterations=iterations, geometry=geometry, dr=dr, dz=dz, ratio=ratio, agar_rtol=agar_rtol,
                        nodes=nodes, grading=grading, rtol=rtol, growth_law=growth_law,
                        wrinkle_regime=wrinkle_regime, progress=progress, dataset=dataset, stepper=BiofilmStepper,
                        start_grading=start_grading, reservoir=reservoir)
        except _RimOutside as exc:
            r_band = (r_band[0], min(agar.radius - 0.5, r_band[1] + max(0.5, 0.5 * (exc.r_b - r_band[0]))))
    raise RuntimeError("could not place the fine band around the rim")  # pragma: no cover


def _kinematic_radius(agar, tau_end, geometry):
    """r_b(tau_end) of a coarse kinematic run of the same agar (the fine band's first guess)."""
    from nutrient3d.meshes import axisymmetric_geometry, plane_geometry
    from nutrient3d.stepper import NutrientStepper

    if geometry == "plane":
        g = plane_geometry(agar.radius, dr=0.2, r_lo=0.9, r_hi=0.5 * agar.radius, ratio=1.2, dr_max=1.0)
        st = NutrientStepper(g, agar, uptake=agar.surface_uptake / agar.depth, tol=1e-2)
    else:
        g = axisymmetric_geometry(agar.radius, agar.depth, dr=0.2, dz=min(0.2, agar.depth / 2), r_lo=0.9,
                                  r_hi=0.5 * agar.radius, ratio=1.2, dr_max=1.0)
        st = NutrientStepper(g, agar, tol=1e-2)
    try:
        return float(st.run(tau_end, [0.0, tau_end])["r_b"][-1])
    except ConvergenceError:    # the kinematic biofilm outgrew the agar: the band reaches (almost) R_s
        return agar.radius - 0.8


def _run(params, agar, *, r_band, tau_end, save_every, macro_step, iterations, geometry, dr, dz, ratio, agar_rtol,
         nodes, grading, rtol, growth_law, wrinkle_regime, progress, dataset, stepper, start_grading, reservoir):
    t_start = time.perf_counter()
    block = AgarBlock(agar, geometry=geometry, dr=dr, dz=dz, ratio=ratio, rtol=agar_rtol, r_band=r_band,
                      reservoir=reservoir)
    bio = stepper(params, tau_end=tau_end, nodes=nodes, grading=grading, rtol=rtol, growth_law=growth_law,
                  wrinkle_regime=wrinkle_regime)
    times = save_times(tau_end, save_every)
    ends = _macro_times(times, macro_step, start_grading)
    saved = {}
    agar_saved = {"c": [], "c_surface": [], "uptake_total": [], "nutrient_total": []}
    r_agar, z_agar, _ = block.c_field()
    picard = []     # per macro step: the last iteration's change of r_b (relative)

    def store():
        # c_s at the save time, eliminated under the biofilm's footprint there (not the step's frozen mean,
        # which the biofilm grew with): the biofilm's c at its nodes and the agar's c_surface are one field
        surface = block.surface(block.weights_of(bio.footprint()))
        f = bio.fields()
        f["c"] = surface(f["r"])
        for k, v in f.items():
            saved.setdefault(k, []).append(v)
        agar_saved["c"].append(block.c_field()[2])
        agar_saved["c_surface"].append(surface.c)
        agar_saved["uptake_total"].append(block.uptake_total())
        agar_saved["nutrient_total"].append(block.nutrient_total())

    store()
    k_save = 1
    fp_n = bio.footprint()
    w_n = block.weights_of(fp_n)
    cs_n = block.surface()
    bar = progress_bar(tau_end, "coupled", progress, delay=2.0)
    t = 0.0
    try:
        for t1 in ends:
            snap_b, snap_a = bio.snapshot(), block.snapshot()
            guess = fp_n
            rb_prev = None
            for k in range(iterations):
                if k > 0:
                    bio.restore(snap_b)
                    block.restore(snap_a)
                w_1 = block.weights_of(guess)
                block.advance(t1, w_n, guess.r_b, weights_end=w_1)
                cs_1 = block.surface(w_1)
                bio.advance(t1, SurfaceField.mean(cs_n, cs_1))
                guess = bio.footprint()
                if rb_prev is not None:
                    picard.append(abs(guess.r_b - rb_prev) / guess.r_b)
                rb_prev = guess.r_b
            fp_n, w_n, cs_n = guess, block.weights_of(guess), cs_1
            if fp_n.r_b > r_band[1] and r_band[1] < agar.radius - 0.5:
                raise _RimOutside(fp_n.r_b)
            if fp_n.r_b >= agar.radius:
                raise ConvergenceError(f"the biofilm (r_b = {fp_n.r_b:.4g}) outgrew the agar block "
                                       f"(R_s = {agar.radius:g})", tau=float(t1))
            bar.update(t1 - t)
            t = float(t1)
            while k_save < times.size and abs(times[k_save] - t) <= 1e-9 * max(1.0, t):
                store()
                k_save += 1
    except KeyboardInterrupt:
        raise Interrupted(t) from None
    finally:
        bar.close()
    wall = time.perf_counter() - t_start
    variables = {k: (("tau", "R0"), np.array(v)) for k, v in saved.items()}
    variables["r_b"] = (("tau",), np.array(saved["r"])[:, -1].copy())
    variables["c_agar"] = (("tau", "r_agar", "z"), np.array(agar_saved["c"]),
                           {"long_name": "nutrient in the agar", "units": "dimensionless, scaled by c_0"})
    variables["c_surface"] = (("tau", "r_agar"), np.array(agar_saved["c_surface"]),
                              {"long_name": "nutrient at the agar surface (under the biofilm: c_s)",
                               "units": "dimensionless, scaled by c_0"})
    cs = np.array(agar_saved["c_surface"])
    variables["c_center"] = (("tau",), cs[:, 0])
    variables["uptake_total"] = (("tau",), np.array(agar_saved["uptake_total"]))
    variables["nutrient_total"] = (("tau",), np.array(agar_saved["nutrient_total"]),
                                   {"long_name": "nutrient left in the agar", "units": "dimensionless, c_0 R_b0^3"})
    for k in ("r_b", "uptake_total", "nutrient_total", "c_center"):
        if not np.all(np.isfinite(variables[k][1])):
            raise ConvergenceError(f"non-finite {k} in the result", tau=t)
    agar_attrs = {f"agar_{k}": v for k, v in
                  (("radius", agar.radius), ("depth", agar.depth), ("half_rate", agar.half_rate),
                   ("surface_uptake", agar.surface_uptake), ("diffusivity", agar.diffusivity))}
    settings = dict(bio.settings, **block.settings, macro_step=float(macro_step), iterations=int(iterations),
                    macro_steps=int(ends.size), cells=int(block.stepper.ncell))
    stats = {f"biofilm_{k}": v for k, v in bio.integ.stats.items()}
    stats.update({f"agar_{k}": v for k, v in block.stepper.stats.items()})
    stats["rezones"] = len(bio.hooks.rezoned)
    law = bio.law
    extra = dict(agar_attrs, initial_total=float(block.state.initial_total),
                 picard_last_change_max=float(max(picard)) if picard else 0.0,
                 method="two-way coupling over macro steps: Picard-iterated trapezoidal splitting "
                        f"({iterations} iteration(s)); biofilm P1 FEM + TR-BDF2, agar FiPy + BDF2",
                 **{f"growth_law_{f.name}": getattr(law, f.name) for f in dataclasses.fields(law)})
    coords = {"tau": times, "R0": bio.start_mesh.nodes, "r_agar": r_agar, "z": z_agar}
    res = make_result(solver="coupled", coords=coords, variables=variables, params=params, settings=settings,
                      stats=stats, wall_time_s=wall, extra=extra)
    return res.to_dataset() if dataset else res


def coupled_run(cache_dir, name, params, agar, **kw):
    """`solve_coupled` through the run cache (`chemomech.results.cached_run`; keyed on every argument)."""
    key = {"params": repr(params), "agar": repr(agar), **{k: repr(v) for k, v in sorted(kw.items())}}
    return cached_run(Path(cache_dir), name, key, lambda: solve_coupled(params, agar, dataset=False, **kw),
                      packages=("chemomech", "lagrangian", "nutrient3d", "comparisons"))
