"""`solve`: run the flat Lagrangian model and return the shared result schema (docs/model.md sections 4, 8).

Design (see the module docstrings of `mesh`, `model`, `kinematic` and `integrator`):
P1 finite elements on a material mesh graded towards the rim, one-point
(midpoint) quadrature and lumped masses (second order in space); the
quasi-static velocity eliminated through the lumped force balance, so the
semi-discrete system is a stiff ODE in (r, lambda_g, c) with a banded
Jacobian (kl = 8, ku = 5), integrated by an adaptive L-stable TR-BDF2 (second
order in time) with an analytic banded Jacobian, kept across steps, and a
banded LU (LAPACK dgbtrf) refactored when the step changes. Steps land on the
output times, so saved states are step end points.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from chemomech import ConvergenceError, GrowthLaw, Interrupted, ModelParameters, ParameterError
from chemomech.errors import check_finite, check_flag, check_real
from chemomech.limits import check_memory, check_steps
from chemomech.progress import progress_bar
from chemomech.results import make_result, save_times

from .defaults import DEFAULT_GRADING, DEFAULT_NODES, DEFAULT_RTOL, resolve
from .integrator import RESTART, TRBDF2, hermite
from .kinematic import KinematicModel
from .mesh import graded_mesh
from .model import ForceBalanceModel
from .remesh import COARSENING, LOG_JUMP, coarsening, layout

__all__ = ["solve", "DEFAULT_NODES", "DEFAULT_GRADING", "DEFAULT_RTOL", "save_times"]

#: A run stops (`ConvergenceError`) if lambda_g anywhere exceeds GROWTH_SLACK e^(k_max tau), the most
#: the growth law allows (k_max its rate at c = 1; the slack covers the time integrator's error), or
#: changes by more than MAX_GROWTH_JUMP across one element: the mesh then no longer resolves the growing
#: rim (what a fixed material mesh did after tau ~ 7, `lagrangian.remesh`: the jump at the rim was 2.5
#: at tau 7 and 5.5 at tau 8 at 101 nodes). A rezoned run keeps it below 1.25 (`remesh.LOG_JUMP`).
GROWTH_SLACK = 1.05
MAX_GROWTH_JUMP = 3.0

#: bytes per node besides the saved fields: state, banded Jacobian and LU (3 fields x 14 bands), work
#: arrays (an upper bound read off a 10^6-node run)
BYTES_PER_NODE = 3000

FIELDS = ("r", "v", "c", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt", "anisotropy")


def _validate(params, tau_end, save_every, nodes, grading, rtol, kinematic, growth_law, fixed_step, atol=None):
    if not isinstance(params, ModelParameters):
        raise ParameterError("params", params, "a chemomech.ModelParameters")
    tau_end = check_finite("tau_end", tau_end)
    if tau_end <= 0:
        raise ParameterError("tau_end", tau_end, "(0, inf)")
    save_every = check_finite("save_every", save_every)
    if save_every <= 0:
        raise ParameterError("save_every", save_every, "(0, inf)")
    if isinstance(nodes, bool) or not isinstance(nodes, (int, np.integer)) or nodes < 3:
        raise ParameterError("nodes", nodes, "an integer >= 3")
    rtol = check_real("rtol", rtol, 1e-10, 0.1)
    if growth_law is not None and not isinstance(growth_law, GrowthLaw):
        raise ParameterError("growth_law", growth_law, "a chemomech.GrowthLaw or None")
    if not kinematic and params.friction <= 0:
        raise ParameterError("friction", params.friction, "(0, inf) with force balance",
                             hint="xi = 0 is the kinematic mode: pass kinematic=True")
    if kinematic and (params.poisson_ratio is not None or params.wrinkling or params.plasticity is not None):
        name, value = (("poisson_ratio", params.poisson_ratio) if params.poisson_ratio is not None
                       else ("plasticity", params.plasticity) if params.plasticity is not None
                       else ("critical_stress", params.critical_stress))
        raise ParameterError(name, value, "its default (None / inf) in kinematic mode",
                             hint="the kinematic mode is stress-free: it would be ignored")
    grading = check_real("grading", grading, 1.0, 1e4)
    if atol is not None:   # error weights atol + rtol |y|: the state is O(1)-O(1e9), so atol <= 0.1 like rtol
        check_real("atol", atol, 0.0, 0.1, low_open=True, hint="absolute error weight, like rtol")
    if fixed_step is not None:
        fixed_step = check_real("fixed_step", fixed_step, 0.0, None, low_open=True)
        if not (0 < fixed_step <= tau_end):
            raise ParameterError("fixed_step", fixed_step, f"(0, tau_end = {tau_end:g}]")
        check_steps("fixed_step", fixed_step, tau_end / fixed_step)
    n_saved = int(tau_end / save_every) + 2
    check_memory(f"{int(nodes):,} nodes", int(nodes) * (BYTES_PER_NODE + 8 * (len(FIELDS) + 2) * n_saved),
                 flags="nodes")
    return tau_end, save_every, rtol, grading


def solve(params: ModelParameters = ModelParameters(), *, tau_end=5.0, save_every=0.1, nodes=None,
          grading=None, rtol=None, kinematic=False, growth_law: GrowthLaw | None = None,
          progress=False, fixed_step=None, atol=None, dataset=True, wrinkle_regime=None, rezone=True):
    """Run the flat axisymmetric biofilm model in material coordinates R0 in [0, 1].

    .. math::

        \\xi q J v = \\partial_{R_0} S_{rr} + (S_{rr} - S_{\\theta\\theta})/R_0,\\quad v = \\partial_\\tau r,\\\\
        \\partial_\\tau c - \\frac{c' v}{F_{rr}} = \\frac{1}{J R_0}\\Big(\\frac{D r c'}{F_{rr}}\\Big)'
            - \\frac{Q_0 \\phi(c)}{J_e},\\qquad \\partial_\\tau\\lambda_g = k_g(c)\\lambda_g,

    with r(0) = 0, S_rr(1) = 0, c(1) = 1, c'(0) = 0 and r = R0, lambda_g = c = 1 at tau = 0.
    With ``kinematic=True``: J_e = gamma = 1, r^2/2 = int_0^R0 lambda_g^2 R dR, no force balance.

    Parameters
    ----------
    params : chemomech.ModelParameters
        Physics (friction xi, Q_0, a_c, K, k_r, sigma_c, poisson_ratio, uniform_growth).
    tau_end : float
        Final time (> 0; tau_0 = 10 h).
    save_every : float
        Interval of saved times (> 0); tau_end is always saved.
    nodes : int, optional
        Number of mesh nodes (>= 3).
    grading : float, optional
        h_centre/h_rim of the geometric mesh (>= 1).
    rtol, atol : float, optional
        Relative and absolute local error tolerances of the time integrator (error
        weights atol + rtol |y|); ``atol`` defaults to ``rtol``.
    nodes, grading, rtol : None
        Default: the row of the run's physics in `lagrangian.defaults.TABLE`
        (`lagrangian.defaults.resolve`): ``'kinematic'`` with ``kinematic=True``,
        ``'wrinkled'`` when ``params.critical_stress`` is finite, else ``'flat'``; each
        row is the cheapest setting that meets its scene's accuracy target
        (``benchmarks/choose_defaults.py``). The result records the values that ran and
        the row (attribute ``defaults_row``).
    kinematic : bool
        Friction-free mode (``params.friction`` is not used; the result records friction = 0) of docs/model.md section 4 (the reduced model A of docs/model.md section 5).
    growth_law : chemomech.GrowthLaw, optional
        Default ``params.growth_law()``.
    progress : bool
        Show a tqdm bar (it appears only if the run lasts more than 2 s).
    fixed_step : float, optional
        Constant time step without error control (for convergence studies); `rtol`
        then only sets the Newton tolerance (0.03 rtol in the weighted norm).
    params.growth_until : float
        If finite and before tau_end, a step lands on it and growth is switched off there
        (`chemomech.ModelParameters.growth_law_at`: k_g = 0 afterwards; the nutrient is still
        taken up). The von Mises history and the previous-step regime flags are refreshed after
        each accepted step through the same hook.
    wrinkle_regime : {None, 'current', 'previous'}
        Where the script closure (``params.closure == 'script'``) takes its regime tests
        D >= 0 and D - 2 D12 >= 0 (docs/model.md section 9); None (default) takes
        ``params.wrinkle_regime`` (`chemomech.ModelParameters`, validated there), a value
        replaces it (the run and its result record the replaced parameters). ``'current'``: on
        the state itself, so the right-hand side is a function of the state and the
        result converges to the same limit as any time step. ``'previous'``: as the
        published script, on the last accepted step, with per-element flags frozen
        during a step and updated after it (the Jacobian is refreshed when a flag
        changes); entering a regime then lags by one step, a step-size dependent
        effect (measured ~dtau^1.9 with fixed steps). On Fig. 4C/4D at the defaults (the
        ``wrinkled`` row, rtol 1e-3; saves every 0.1) it changes r_b(6) by 4e-4/2.3e-3
        relative and the zigzag boundary at tau = 6 by 2e-3/7e-3 of r_b, within the
        wrinkled scene's target (1e-2 of r_b; benchmarks/lagrangian_wrinkling.py; at rtol
        3e-5 it was ~5e-5 and 5e-4/4e-3), and refreshes the Jacobian at every flag change. Outputs
        (amplitude, shape, stresses) are always evaluated on the saved state's current regime.

    rezone : bool
        Rezone the material mesh when the rim outgrows it (`lagrangian.remesh`, docs/model.md
        section 4; default True). False keeps the starting mesh, e.g. to measure the time
        integrator's order alone; such a run stops where the resolution guard fires (~tau 7 at
        101 nodes). Von Mises runs never rezone.

    Returns
    -------
    xarray.Dataset
        Dims (tau, R0); variables r, v, c, growth_stretch, vertical_stretch, sigma_rr,
        sigma_tt, anisotropy (+ amplitude, shape with wrinkling) and r_b(tau);
        run attributes of docs/model.md section 8 (``wall_time_s``, ``stats_*``, the settings).
        With ``dataset=False``: the same content as a `chemomech.results.Result`
        (no xarray import; the command line writes it straight to netCDF).

    Raises
    ------
    ParameterError
        Bad input (named, with its allowed range).
    ConvergenceError
        The step size fell below its floor (at which tau, and why).

    Examples
    --------
    >>> from chemomech import ModelParameters
    >>> ds = solve(ModelParameters(uniform_growth=True), kinematic=True, tau_end=0.5, save_every=0.5, nodes=5,
    ...            rtol=1e-8)
    >>> round(float(ds.r_b[-1]), 4)   # r_b = e^tau
    1.6487
    """
    if not isinstance(params, ModelParameters):
        raise ParameterError("params", params, "a chemomech.ModelParameters")
    kinematic = check_flag("kinematic", kinematic)
    row, num = resolve(kinematic=kinematic, critical_stress=params.critical_stress, nodes=nodes,
                       grading=grading, rtol=rtol)
    nodes, grading, rtol = num["nodes"], num["grading"], num["rtol"]
    tau_end, save_every, rtol, grading = _validate(params, tau_end, save_every, nodes, grading, rtol, kinematic,
                                                   growth_law, fixed_step, atol)
    if wrinkle_regime is not None:   # the keyword replaces the parameters' (validated there)
        params = params.replace(wrinkle_regime=wrinkle_regime)
    wrinkle_regime = params.wrinkle_regime
    if kinematic:
        params = dataclasses.replace(params, friction=0.0)  # what runs, and what the result records
    law = growth_law if growth_law is not None else params.growth_law()
    mesh = graded_mesh(int(nodes), grading)
    model = (KinematicModel(mesh, params, law) if kinematic
             else ForceBalanceModel(mesh, params, law, wrinkle_regime=wrinkle_regime))
    times = save_times(tau_end, save_every)
    wrinkles = params.wrinkling and not kinematic
    names = FIELDS + (("amplitude", "shape") if wrinkles else ()) + (
        ("plastic_strain",) if params.plasticity is not None and not kinematic else ())
    data = {k: np.empty((times.size, mesh.n)) for k in names}
    material = np.empty((times.size, mesh.n))   # the nodes' material radius R0 at each save (rezoning)
    saved = [0]

    def store(k, y):
        for name, val in model.fields(y).items():
            data[name][k] = val
        material[k] = model.mesh.nodes

    bar = progress_bar(tau_end, "lagrangian", progress, delay=2.0)

    def on_step(t0, y0, f0, t1, y1, f1):
        k = saved[0]
        while k < times.size and times[k] <= t1 + 1e-12:
            if abs(times[k] - t1) < 1e-12:
                store(k, y1)
            else:
                yk = hermite(t0, y0, f0, t1, y1, f1, times[k])
                yk[model.held] = y1[model.held]
                store(k, yk)
            k += 1
        saved[0] = k
        reached[0] = t1
        bar.update(t1 - t0)

    atol = rtol if atol is None else atol
    integ = TRBDF2(model.rhs, model.jac, model.kl, model.ku, rtol=rtol, atol=atol, fixed_step=fixed_step,
                   check=model.check, held=model.held, h0=min(1e-2, tau_end / 10), hmin=1e-9 * max(1.0, tau_end),
                   jacobian_at_iterate=params.plasticity is not None and not kinematic)
    t_start = time.perf_counter()
    y0 = model.initial_state()
    store(0, y0)
    saved[0] = 1
    reached = [0.0]
    rezone = check_flag("rezone", rezone)
    hooks = StepHooks(model, params, law, tau_end, kinematic=kinematic, rezone=rezone, start_mesh=mesh)
    stepwise, stop_growth, rezoned, rezone = hooks.stepwise, hooks.stop_growth, hooks.rezoned, hooks.rezone
    if stepwise:
        model.update_regime(y0)
    after_step = hooks

    stops = times[1:]
    if stop_growth and not np.any(np.abs(stops - params.growth_until) <= 1e-9 * tau_end):
        stops = np.sort(np.append(stops, params.growth_until))   # a step lands where growth stops
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        try:
            integ.integrate(y0, 0.0, tau_end, on_step, stops=stops, after_step=after_step)
        except KeyboardInterrupt:
            raise Interrupted(reached[0]) from None
        finally:
            bar.close()
    wall = time.perf_counter() - t_start
    for name, arr in data.items():
        if not np.all(np.isfinite(arr)):
            raise ConvergenceError(f"non-finite {name} in the result", tau=float(times[saved[0] - 1]))
    if rezoned:   # the nodes are other material points after a rezone: their R0 at each save
        data["material_radius"] = material
    stats = dict(integ.stats, rezones=len(rezoned))
    res = _result(times, mesh, data, params, law, wall, stats,
                  dict(nodes=int(nodes), grading=float(grading), rtol=rtol, atol=atol, kinematic=bool(kinematic),
                       fixed_step=fixed_step, wrinkle_regime=wrinkle_regime, defaults_row=row, rezone=bool(rezone),
                       rezoned_at=np.array(rezoned), rezone_coarsening=COARSENING))
    return res.to_dataset() if dataset else res


class StepHooks:
    """What a run does after each accepted step (`TRBDF2.integrate`'s ``after_step``), for `solve` and
    `lagrangian.stepper.BiofilmStepper`: refresh the frozen step state (previous-step regime flags,
    von Mises history), switch growth off at ``params.growth_until``, rezone the mesh when the rim
    outgrows it (returns `RESTART`) and stop a run whose growth its law cannot produce or whose mesh no
    longer resolves it (`GROWTH_SLACK`, `MAX_GROWTH_JUMP`). ``rezoned`` lists the tau of each rezone.
    """

    def __init__(self, model, params, law, tau_end, *, kinematic, rezone, start_mesh):
        self.model, self.params, self.law, self.tau_end = model, params, law, tau_end
        self.stepwise = getattr(model, "has_step_state", False)   # previous-step regime, plastic history
        self.stop_growth = params.growth_until < tau_end
        self.rezoned = []                   # tau of each rezone
        # von Mises runs keep their material mesh: moving the plastic history onto new nodes put the
        # peak hoop stress of SI Fig. S14's row C 20 % off at tau = 6 (6.1 against 5.10 converged on
        # fixed meshes of 401 and 801 nodes); the resolution guard below still stops them
        self.rezone = rezone and not kinematic and getattr(model, "history", None) is None
        self.mesh = start_mesh
        self.jump_after = 0.0
        self.k_max = law.max_rate
        self.lam_of = (lambda y: y[0::2]) if kinematic else (lambda y: y[1::3])

    @staticmethod
    def _log_jump(y):
        return float(np.max(np.abs(np.diff(np.log(y[1::3])))))

    def __call__(self, t, y):
        model, params = self.model, self.params
        changed = model.after_step(y) if self.stepwise else False
        if self.stop_growth and t >= params.growth_until - 1e-9 * self.tau_end and model.law.gain > 0:
            model.law = params.growth_law_at(params.growth_until, self.law)   # k_g = 0 from here on
            changed = True
        if self.rezone and (coarsening(y[0::3], self.mesh.nodes) > COARSENING
                            or self._log_jump(y) > max(LOG_JUMP, 1.5 * self.jump_after)):
            target = layout(y[0::3], self.mesh.nodes, y[1::3])
            y[:] = model.remesh(y, target)
            self.jump_after = self._log_jump(y)   # too few nodes to meet LOG_JUMP: do not rezone every step
            self.rezoned.append(float(t))
            self.check_growth(t, y)
            return RESTART
        self.check_growth(t, y)
        return changed

    def check_growth(self, t, y):
        """Stop a run whose growth its growth law cannot produce, or whose mesh no longer resolves it."""
        model = self.model
        lam = self.lam_of(y)
        top, bound = float(np.max(lam)), math.exp(self.k_max * t)
        if top > GROWTH_SLACK * bound:
            i = int(np.argmax(lam))
            raise ConvergenceError(f"growth beyond what the growth law allows: lambda_g = {top:.6g} at R0 = "
                                   f"{model.mesh.nodes[i]:.6g}, above e^(k_max tau) = {bound:.6g}", tau=t)
        jump = lam[1:] / lam[:-1]
        e = int(np.argmax(jump))
        if jump[e] > MAX_GROWTH_JUMP:
            raise ConvergenceError(
                f"the mesh no longer resolves the growth: lambda_g changes by a factor {jump[e]:.3g} across "
                f"the element R0 in [{model.mesh.nodes[e]:.6g}, {model.mesh.nodes[e + 1]:.6g}]; "
                "refine the mesh (nodes, grading)", tau=t)


def _result(times, mesh, data, params, law, wall, stats, settings):
    variables = {k: (("tau", "R0"), v) for k, v in data.items()}
    variables["r_b"] = (("tau",), data["r"][:, -1].copy())
    extra = {f"growth_law_{f.name}": getattr(law, f.name) for f in dataclasses.fields(law)}
    extra["method"] = "P1 FEM (lumped), graded mesh, TR-BDF2 with banded analytic Jacobian"
    if settings["kinematic"]:
        extra["note"] = "kinematic mode: no force balance, stresses reported as 0, J_e = gamma = 1"
    return make_result(solver="lagrangian", coords={"tau": times, "R0": mesh.nodes}, variables=variables,
                       params=params, settings=settings, stats=stats, wall_time_s=wall, extra=extra)
