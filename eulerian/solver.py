"""Running the Eulerian phase-field model: `solve` -> shared-schema xarray Dataset.

Time integration on the polar grid (default, ``integrator='banded'``): one scipy LSODA run
(`scipy.integrate.ode`) from 0 to tau_end, asked for the state at each saved time (no
restart), on the state interleaved cell by cell, (R0_i, q_i, c_i) and then the cumulative
source s, so that the true Jacobian of the transported unknowns is banded (half-width 7 with
MUSCL transport, 5 with upwind). The band is computed by one compiled call
(`eulerian.polar.interleaved_jacobian`: grouped finite differences, 2 x band + 1 rate
evaluations inside numba), with the two couplings beyond the band dropped without polluting
it (the ghost-flow recursion outside the biofilm, frozen while differencing; the rows of s).
The stiffness comes from the quasi-static force balance: v is a second-order differential
expression of the reference map, so R0 obeys a nonlinear diffusion equation with
diffusivity ~ (stiffness)/xi. The earlier integration (``integrator='py-pde'``, the default
of ``transport='upwind'``) went through py-pde's `ScipySolver`, which restarts solve_ivp at
every saved time, with LSODA given a band of half-width 2 on the field-major state: that
band missed the coupling across fields, and grouped differences add what lies outside a band
to the entries inside it, so the quasi-Newton iteration kept failing. (The same pollution by
the ghost-flow recursion, before it was frozen, cost the interleaved driver 12006 Jacobians for
32079 rhs calls at 70 cells; frozen, 100 for 1206.) ``method='BDF'``/``'Radau'``
use py-pde's ScipySolver with the block-banded sparsity pattern; ``method='explicit'`` runs
py-pde's explicit Euler with a fixed step, for the stability study; on the Cartesian grid with
``backend='numba'`` it is a compiled loop instead (`_integrate_explicit_cartesian`: the numba rhs
and the update in one call per chunk of steps, on py-pde's time line, the same saved states as
py-pde's Euler with the numpy rhs, ``backend='numpy'``, to rounding).

Transport (`eulerian.polar`): ``transport='muscl'`` (default) is limited second-order
upwinding (van Albada); ``transport='upwind'`` selects the earlier scheme as a whole
(first-order upwind, dr = 0.02, eps = 2 dr, py-pde's LSODA: `eulerian.defaults.LEGACY`), so
old and new run side by side by name.

Measured here (benchmarks/eulerian_bench.py, xi = 20, tau 0 -> 3, against the Lagrangian
solver with 801 nodes; machine loaded, 2 shared cores, load average ~5.5):

* default scene, side by side in one process (part ``compare``, load average 2.8): the earlier
  default (upwind, 250 cells, dx = 0.02, eps = 0.04, py-pde's restarted LSODA) took 106 s, r_b
  error 2.02e-3; the default (MUSCL, dx = eps = 0.03 as `eulerian.defaults.TABLE` has it, 167
  cells, banded LSODA: 3397 rhs calls, 224 Jacobians) 1.19 s, r_b error 9.2e-4: 89x faster.
  Interior profiles (0.2 <= r <= r_b - 0.4, relative to the profile maximum): v 2.8e-3,
  c 5.9e-3, sigma_tt 1.7e-3, against 1.1e-2, 1.3e-2, 5.5e-3 for the earlier default. The earlier
  transport and grid with the new integrator took 2.1 s with the old errors: the integrator
  gives the speed, the transport and the narrower interface the accuracy. The r_b error is set
  by eps (9.2e-4 at eps = dx = 0.03, 6.3e-4 at 0.025, 4.1e-4 at 0.02), nearly independent of dx
  (1.33e-3 at dx = eps = 0.04, 1.59e-3 at dx = 0.01, eps = 0.04);
* observed order in dx at fixed eps = 0.04 (dx = 0.04, 0.02, 0.01, self-convergence of the
  interior profiles 0.2 <= r <= r_b - 0.4 at tau = 1, 2, 3, finer runs cell-averaged onto the
  coarse cells; part ``order``): MUSCL 2.6 (R0), 3.7 (lambda_g), 2.05 (sigma_tt), 1.4 (v),
  1.5 (c), from differences of 1.2e-5 (R0) ... 2.3e-4 (sigma_tt) of the profile maxima at the
  finest pair (v and c are still pre-asymptotic: eps/dx = 1 on the coarsest rung);
  upwind 0.97, 0.82, 0.81, 0.90, 1.07. On the coarser ladder dx = 0.08, 0.04, 0.02 at
  eps = 0.08 to tau = 1 (tests/test_eulerian.py) MUSCL gives 2.05 (R0), 2.10 (sigma_tt), 2.20 (c);
* against the Lagrangian solver with dx and eps refined together (part ``ladder``, domain 5.6):
  MUSCL at eps = dx = 0.06, 0.045, 0.03, 0.02, 0.015: r_b error 3.3e-3, 1.9e-3, 9.2e-4,
  4.1e-4, 2.3e-4 (order 1.9-2.1), sigma_tt 6.1e-3 ... 3.9e-4 (1.8-2.1), v 8.0e-3 ... 9.4e-4
  (1.4-1.6), c 1.7e-2 ... 2.0e-3 (1.3-1.6); upwind at eps = 2 dx = 0.16 ... 0.02: r_b
  1.8e-2, 5.4e-3, 2.0e-3, 8.5e-4 (1.7, 1.4, 1.3), sigma_tt order 0.7-1.3, v and c ~1;
* the phase field, R0 and c stay monotone across the interface (total variation equal to the
  monotone value, to rounding) with both transports, also at eps = dx;
* the largest stable explicit Euler step (upwind, to tau = 1) scales as dx^2 and grows
  sublinearly with xi: dt*/dx^2 ~ 0.09 (xi = 4), 0.19 (20), 0.4 (100).
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from chemomech import ConvergenceError, Interrupted, ModelParameters, ParameterError
from chemomech.errors import check_choice, check_flag, check_int, check_real
from chemomech.limits import check_saved_times
from chemomech.progress import progress_bar

from .defaults import DEFAULT_ATOL, DEFAULT_RTOL, DEFAULTS, INTEGRATORS, LEGACY, METHODS, TRANSPORTS
from .model import REGIME_CODES, check_supported, nominal_width

__all__ = ["solve", "DEFAULTS"]

_log = logging.getLogger(__name__)

#: the label slope below which the banded polar driver relabels (see `solve`'s ``relabel``;
#: docs/eulerian.md, "Relabelling", for the measurements behind the value)
RELABEL_SLOPE = 1e-3



def _band_pattern(nfields: int, n: int, band: int):
    """Sparsity of a Jacobian whose every field block is banded with half-width `band`."""
    from scipy import sparse

    offs = list(range(-band, band + 1))
    block = sparse.diags([np.ones(n - abs(k)) for k in offs], offs, format="csr")
    return sparse.bmat([[block] * nfields for _ in range(nfields)], format="csr")


def solve(params: ModelParameters | None = None, *, tau_end: float = 3.0, save_every: float = 0.1,
          grid: str = "polar", cells: int | None = None, interface_width: float | None = None,
          domain: float | None = None, method: str | None = None, dt: float | None = None,
          rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL, mass_tolerance: float = 0.02,
          width_tolerance: float = 2.0, progress: bool = False, backend: str = "numba",
          check_domain: bool = True, expected_radius: float | None = None, dataset: bool = True,
          transport: str | None = None, integrator: str | None = None, wrinkle_regime: str | None = None,
          inocula=None, relabel: float | None = RELABEL_SLOPE, layer_growth: bool = False):
    """Solve the diffuse-domain Eulerian model (equations in `eulerian.model`).

    Parameters
    ----------
    params : ModelParameters, optional
        Physical parameters (default `ModelParameters()`, xi = 20): the incompressible or
        compressible (``poisson_ratio``) law, deformation-theory plasticity, normalised or
        uniform growth, wrinkling with either closure (``critical_stress``, ``closure``) and von
        Mises plasticity (its history carried with the material: on the polar grid with the
        banded integrator, on the Cartesian grid with its compiled explicit Euler or scipy RK23
        paths; `eulerian.polar` and `eulerian.cartesian`, "History"). A finite ``growth_until``
        raises `ParameterError`.
    tau_end : float
        Final time (> 0; units tau_0 = 10 h).
    save_every : float
        Interval between saved times (0 < save_every <= tau_end).
    grid : {'polar', 'cartesian'}
        Axisymmetric `PolarSymGrid` on [0, domain], or a 2D `CartesianGrid` on
        [-domain, domain]^2 (no symmetry assumed).
    cells : int, optional
        Cells across the domain radius (polar) or per side (cartesian); default from
        `DEFAULTS` (dr = 0.03 polar with MUSCL, 0.02 with ``transport='upwind'``; dx = 0.1
        cartesian, MUSCL).
    interface_width : float, optional
        eps, lab-frame interface width (default dr polar with MUSCL, 2 dr with upwind,
        dx cartesian).
    domain : float, optional
        Domain radius (half side); default the expected r_b(tau_end) plus room for the
        layer. A domain too small for the expected radius raises `ParameterError`.
    method : {'LSODA', 'BDF', 'Radau', 'explicit', 'runge-kutta'}, optional
        Time integrator: scipy's stiff integrators (through py-pde's `ScipySolver`;
        default LSODA on the polar grid), explicit Euler with fixed step `dt`, or adaptive
        explicit Runge-Kutta (default on the Cartesian grid, where py-pde's was faster than
        banded LSODA: 116 s vs 220 s to tau = 1 at 62 x 62, measured side by side under load).
        On the Cartesian grid with the numba backend and no `integrator` given, 'explicit'
        is a compiled Euler loop and 'runge-kutta' scipy's RK23 called with the numba rhs
        (py-pde's adaptive stepper compiles itself anew for every solve: 108 s for 40 x 40
        to tau = 0.2); ``integrator='py-pde'`` selects py-pde's steppers.
    dt : float, optional
        Fixed step for ``method='explicit'`` (required there). On the Cartesian grid the numba
        backend steps in a compiled loop, the numpy backend through py-pde (same states).
    rtol, atol : float
        Tolerances of the scipy integrator.
    mass_tolerance, width_tolerance : float
        Failure thresholds of `eulerian.trackers.HealthTracker`.
    progress : bool
        Show a progress bar over tau (`chemomech.progress`; py-pde's own bar is never used).
    backend : {'numba', 'numpy'}
        Right-hand side implementation. 'numba' (default): the compiled kernels, cached on
        disk; the first run on a fresh machine compiles the polar kernel (up to 12-14 s of CPU on
        a 2-core VM) or the Cartesian one (11-16 s). 'numpy': the plain reference, no compile,
        slower per rate call (about 20x on the polar grid, 3x on the Cartesian one; measured at
        63 and 38 x 38 cells). On the polar grid both take the same banded LSODA
        path (the same Jacobian, states equal to rounding), so numpy is the cheaper choice for
        runs of a few hundred rate calls (the quick figures' polar runs).
    check_domain : bool
        Check the domain against the expected radius before the run (the run-time
        edge check of `HealthTracker` is always on).
    expected_radius : float, optional
        Predicted r_b(tau_end), used only to size and check the domain; default the
        friction-free upper bound `eulerian.domain.kinematic_radius`.

    inocula : sequence of (x, y), optional
        Cartesian grid only: centres of the initial discs of radius 1 (at least 2 apart); the
        initial biofilm is their union (`eulerian.cartesian`). Default one disc at the origin.
    dataset : bool
        False: return the light `chemomech.results.Result` instead of the Dataset.
    relabel : float or None
        Polar grid, banded integrator: relabel the reference map to X = r at a saved time where
        the label slope X' within 4 eps inside the rim has fallen below this value since the last
        relabelling (`eulerian.polar.relabel`; docs/eulerian.md, "Relabelling"); default
        `RELABEL_SLOPE`. None: never (the state holds R0 throughout).
    layer_growth : bool
        Polar grid: the growth law reads the nutrient's outer (sharp-limit) value inside the diffuse
        layer (`eulerian.model.layer_nutrient`) instead of the cell's own c, whose inner profile lies
        0.45 eps dc/dr below the rim's c = 1 there, and the ghost material outside grows with the
        colony's outer nutrient profile continued (c = 1 + eps c'(rim) min(d/eps, 8)), so that q has
        no kink at the rim for the transport to smear (docs/eulerian.md, "The long scene": the long
        scene's r_b error at tau = 10 falls from 2.0e-2 to 4.6e-3 at the default cells). Off by
        default (it moves the early r_b by +2e-4).
    transport : {'muscl', 'upwind'}, optional
        Transport of R0 and q: limited second order (default) or the earlier first-order
        upwind scheme, which also brings back the earlier defaults (`eulerian.defaults.LEGACY`).
        Cartesian grid: chi and q, both schemes on the same defaults; the default is the table
        row's, MUSCL (chosen on the Cartesian family's front: upwind's late r_b error is 3-4x
        MUSCL's by tau = 3, `eulerian.defaults`).
    integrator : {'banded', 'py-pde', 'sparse'}, optional
        'banded': one LSODA run on the interleaved state with its banded Jacobian (polar,
        method 'LSODA'; the default with MUSCL); 'sparse': scipy's BDF (``method`` None or
        'BDF'; or 'Radau') over the run with the sparse grouped-difference Jacobian of the
        compiled rate (cartesian, numba backend, physics without a memory:
        `_integrate_sparse_cartesian`); 'py-pde': py-pde's solvers (the default
        otherwise, but for the Cartesian grid's compiled explicit paths, see `method`; the
        result's ``integrator`` attribute names the one used: 'compiled', 'scipy-rk23').
    wrinkle_regime : {'current', 'previous'}, optional
        Overrides ``params.wrinkle_regime`` (default: the parameters'). Where the script closure
        takes its regime test (as the Lagrangian solver's option):
        on the current state, or on the last accepted step (flags frozen during each accepted
        step and refreshed at its end: the polar grid's banded integrator, the Cartesian grid's
        explicit Euler and RK23 paths; see "History" in `eulerian.polar`, `eulerian.cartesian`); reported stresses, amplitude and shape are the current
        state's, as the Lagrangian solver reports them.

    Returns
    -------
    xarray.Dataset
        Shared schema (docs/model.md section 8): dims (tau, r) or (tau, x, y).

    Raises
    ------
    ParameterError
        Bad input, or a domain too small for the expected radius.
    ConvergenceError
        The run blew up or lost accuracy (message names the cause and tau).
    """
    a = _check_arguments(params, tau_end=tau_end, save_every=save_every, grid=grid, cells=cells,
                         interface_width=interface_width, domain=domain, method=method, dt=dt, rtol=rtol,
                         atol=atol, mass_tolerance=mass_tolerance, width_tolerance=width_tolerance,
                         progress=progress, backend=backend, check_domain=check_domain,
                         expected_radius=expected_radius, dataset=dataset, transport=transport,
                         integrator=integrator, wrinkle_regime=wrinkle_regime)
    relabel = None if relabel is None else check_real("relabel", relabel, 0, 1, low_open=True, high_open=True)
    layer_growth = check_flag("layer_growth", layer_growth)
    (params, tau_end, save_every, cells, interface_width, domain, dt, rtol, atol, mass_tolerance,
     width_tolerance, progress, check_domain, expected_radius, dataset) = (
        a["params"], a["tau_end"], a["save_every"], a["cells"], a["interface_width"], a["domain"], a["dt"],
        a["rtol"], a["atol"], a["mass_tolerance"], a["width_tolerance"], a["progress"], a["check_domain"],
        a["expected_radius"], a["dataset"])
    if wrinkle_regime is not None:
        params = params.replace(wrinkle_regime=wrinkle_regime)
    wrinkle_regime = params.wrinkle_regime
    check_supported(params, wrinkle_regime=wrinkle_regime)
    _check_implemented(params, grid, wrinkle_regime)
    d = _defaults(grid, transport)
    transport = d["transport"]
    integrator_asked = integrator  # None: the Cartesian grid's compiled explicit paths may be used
    if integrator == "sparse":
        method = _check_sparse(params, grid, method, backend, wrinkle_regime)
    if integrator is None:
        integrator = d["integrator"] if method in (None, "LSODA") else "py-pde"
    if grid == "cartesian" and params.friction == 0:
        raise ParameterError("friction", params.friction, "> 0 on the Cartesian grid (kinematic mode is polar-only)")
    if method is None:
        method = d["method"]
    if method == "explicit" and dt is None:
        raise ParameterError("dt", dt, "> 0 (required for method='explicit')")
    if integrator == "banded" and not (grid == "polar" and method == "LSODA"):
        raise ParameterError("integrator", integrator, "'py-pde' unless grid='polar' and method='LSODA'")
    if grid == "polar" and integrator != "banded" and (params.plasticity == "von-mises" or (
            params.wrinkling and wrinkle_regime == "previous")):
        raise ParameterError("integrator", integrator, "'banded' (method 'LSODA'; the default with MUSCL "
                             "transport) for von Mises plasticity and the previous-step regime",
                             hint="their memory is carried with the material and refreshed at the accepted "
                                  "steps of the banded LSODA driver only")
    if grid == "cartesian" and (params.plasticity == "von-mises" or (params.wrinkling and wrinkle_regime == "previous")) \
            and not (backend == "numba" and integrator_asked is None and method in ("explicit", "runge-kutta")):
        raise ParameterError("method", method, "'explicit' or 'runge-kutta' with backend='numba' and no integrator "
                             "for von Mises plasticity and the previous-step regime on the cartesian grid",
                             hint="their memory is carried with the material and refreshed at the accepted steps "
                                  "of the compiled Euler loop and of scipy's RK23 only")
    offset = _inocula_offset(inocula, grid)
    # resolution first (needs a domain guess), then the domain check
    if domain is None:
        h = d["dr"] if cells is None else None
        eps0 = interface_width or (d["eps_cells"] * h if h else 0.05)
        domain = _default_domain(params, tau_end, eps0, expected_radius) + offset
    if cells is None:
        cells = int(math.ceil(domain / d["dr"])) * (2 if grid == "cartesian" else 1)
    h = domain / cells if grid == "polar" else 2 * domain / cells
    eps = interface_width if interface_width is not None else d["eps_cells"] * h
    need = _expected_extent(params, tau_end, eps, expected_radius) + offset if check_domain else 0.0
    if domain < need:
        raise ParameterError("domain", domain, f">= {need:.4g} for tau_end = {tau_end:g}",
                             hint="the expected biofilm radius plus 8 eps would not fit")

    _check_resources(grid, cells, method, tau_end, save_every, dt)

    from pde import CartesianGrid, FieldCollection, PolarSymGrid, ScalarField, ScipySolver

    from .pde_classes import EulerianCartesianPDE, EulerianPolarPDE
    from .trackers import HealthTracker


    policy = "reject" if method in ("LSODA", "BDF", "Radau") else "raise"
    # scipy's integrators call the rhs from Python; so does explicit Euler, stepped by py-pde's
    # Python loop: compiling py-pde's numba stepper around the rhs cost 2-7 s per solve, more
    # than the fixed steps themselves (measured)
    python_caller = method in ("LSODA", "BDF", "Radau", "explicit")
    pde_backend = "numpy" if method == "explicit" else backend
    if grid == "polar":
        g = PolarSymGrid(domain, cells)
        eq = EulerianPolarPDE(params, interface_width=eps, on_nonfinite=policy, python_caller=python_caller,
                              kernel=backend, transport=transport, wrinkle_regime=wrinkle_regime)
        if layer_growth:
            from .model import PACK

            eq.constants[PACK["layer_growth"]] = 2.0   # the layer's outer nutrient and the ghost's continuation
        r = g.axes_coords[0]
        fields = [r.copy(), np.zeros_like(r), np.ones_like(r), np.zeros_like(r)]
    else:
        g = CartesianGrid([[-domain, domain], [-domain, domain]], [cells, cells])
        eq = EulerianCartesianPDE(params, interface_width=eps, on_nonfinite=policy, python_caller=python_caller,
                                  kernel=backend, transport=transport, wrinkle_regime=wrinkle_regime)
        if inocula is not None:
            from .cartesian import pack_inocula

            eq.constants = pack_inocula(eq.constants, inocula)
        X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
        fields = [X.copy(), Y.copy(), np.zeros_like(X), np.ones_like(X), np.zeros_like(X)]
    names = (["R0"] if grid == "polar" else ["chi_x", "chi_y"]) + ["q", "c", "s"]
    state = FieldCollection([ScalarField(g, f, label=nm) for f, nm in zip(fields, names)])

    from . import results

    measure = results.make_measure(g, eq.constants, grid)
    bar = progress_bar(tau_end, f"eulerian {grid}", progress)
    health = HealthTracker(save_every, measure=measure, eps=eps, nominal_width=nominal_width(eps),
                           domain=domain, mass_tolerance=mass_tolerance, width_tolerance=width_tolerance, bar=bar)
    # py-pde's consistency tracker interrupts every second of *real* time by default, which
    # restarts LSODA at clock-dependent points (identical runs differed in the 8th digit, and
    # more under load): check at the saved times instead, where the health tracker stops too
    from pde.trackers import ConsistencyTracker

    trackers = [health, ConsistencyTracker(interrupts=save_every)]

    t0 = time.perf_counter()
    stats = {}
    if integrator == "banded":
        from .polar import JACOBIAN_BAND

        stats = _guarded(lambda: _integrate_banded(eq, state, tau_end, save_every, health, rtol=rtol, atol=atol,
                                                   band=JACOBIAN_BAND[transport], backend=backend,
                                                   relabel=relabel), health, bar)
        solver_kw = None
    elif integrator == "sparse":
        stats = _guarded(lambda: _integrate_sparse_cartesian(eq, state, tau_end, save_every, health, rtol=rtol,
                                                             atol=atol, method=method, transport=transport),
                         health, bar)
        solver_kw = None
    elif method == "runge-kutta" and grid == "cartesian" and backend == "numba" and integrator_asked is None:
        integrator = "scipy-rk23"
        stats = _guarded(lambda: _integrate_rk_cartesian(eq, state, tau_end, save_every, health, rtol=rtol,
                                                         atol=atol), health, bar)
        solver_kw = None
    elif method == "explicit" and grid == "cartesian" and backend == "numba" and integrator_asked is None:
        integrator = "compiled"
        stats = _guarded(lambda: _integrate_explicit_cartesian(eq, state, tau_end, save_every, dt, health),
                         health, bar)
        solver_kw = None
    elif method == "explicit":
        solver_kw = dict(solver="euler", adaptive=False, dt=dt)
    elif method == "runge-kutta":
        solver_kw = dict(solver="runge-kutta", adaptive=True, tolerance=rtol, dt=dt or 1e-4)
    else:
        nf, n = len(names), state.data[0].size
        kw = dict(method=method, rtol=rtol, atol=atol)
        if method in ("BDF", "Radau"):
            if grid == "polar":
                kw["jac_sparsity"] = _band_pattern(nf, n, 2)
            else:
                from .cartesian import jacobian_pattern

                kw["jac_sparsity"] = jacobian_pattern(nf, cells, 2 if transport == "muscl" else 1)
        else:
            # 3-point (polar) / 9-point (cartesian) stencil; Cartesian MUSCL reads 2 cells along each axis
            band = 2 if grid == "polar" else (2 * cells if transport == "muscl" else cells + 1)
            kw.update(lband=band, uband=band)
        solver_kw = dict(solver=ScipySolver, **kw)
    if solver_kw is not None:
        try:
            eq.solve(state, t_range=tau_end, tracker=trackers, backend=pde_backend, **solver_kw)
        except ConvergenceError:
            raise
        except KeyboardInterrupt:  # raised outside py-pde's loop (compilation, a tracker)
            raise Interrupted(health.times[-1] if health.times else None) from None
        except (RuntimeError, FloatingPointError, ZeroDivisionError) as exc:
            t_fail = health.times[-1] if health.times else 0.0
            raise ConvergenceError(f"integrator failed after the last saved state: {exc}", tau=t_fail) from exc
        finally:
            bar.close()
        info = getattr(eq, "diagnostics", {}).get("controller", {})
        if "interrupt" in str(info.get("stop_reason", "")).lower():
            # py-pde catches Ctrl-C and returns normally: pass the interrupt on, with the time reached
            raise Interrupted(health.times[-1] if health.times else None)
    wall = time.perf_counter() - t0
    slack = max(1e-6 * max(1.0, tau_end), 1.01 * (dt or 0.0))  # a fixed step may stop short by < dt
    if not health.times or health.times[-1] < tau_end - slack:
        raise ConvergenceError("run stopped before tau_end (non-finite data caught by the consistency tracker)",
                               tau=health.times[-1] if health.times else 0.0)
    res = results.build_result(health, g, eq, grid=grid, params=params, eps=eps, domain=domain,
                               method=method, dt=dt, rtol=rtol, atol=atol, wall=wall, cells=cells,
                               transport=transport, integrator=integrator, stats=stats,
                               wrinkle_regime=wrinkle_regime, memories=health.memories or None)
    if inocula is not None:
        res.attrs["inocula"] = np.asarray(inocula, dtype=float).ravel()
    return res.to_dataset() if dataset else res


def _check_arguments(params, *, tau_end, save_every, grid, cells, interface_width, domain, method, dt, rtol,
                     atol, mass_tolerance, width_tolerance, progress, backend, check_domain, expected_radius,
                     dataset, transport, integrator, wrinkle_regime) -> dict:
    """Every public argument of `solve` checked for its type and range (`chemomech.errors`), before any work.

    Returns the numbers as Python floats / ints and the switches as bools; raises `ParameterError`
    naming the argument. The combinations (which method on which grid, and so on) are checked
    by `solve` itself afterwards.
    """
    if params is None:
        params = ModelParameters()
    if not isinstance(params, ModelParameters):
        raise ParameterError("params", type(params).__name__, "a chemomech.ModelParameters",
                             hint="AgarParameters describe the agar block of nutrient3d.solve",
                             problem="is not a ModelParameters")
    check_choice("grid", grid, tuple(DEFAULTS))
    check_choice("method", method, METHODS, allow_none=True)
    check_choice("backend", backend, ("numba", "numpy"))
    check_choice("transport", transport, TRANSPORTS, allow_none=True)
    check_choice("integrator", integrator, INTEGRATORS, allow_none=True)
    check_choice("wrinkle_regime", wrinkle_regime, tuple(REGIME_CODES), allow_none=True)
    out = {"params": params}
    out["tau_end"] = t = check_real("tau_end", tau_end, 0, low_open=True)
    out["save_every"] = h = check_real("save_every", save_every, 0, t, low_open=True)
    check_saved_times("save_every", h, t)
    # a fixed (or first) step longer than the saved interval would step past the saved times
    out["dt"] = None if dt is None else check_real("dt", dt, 0, h, low_open=True, hint="at most save_every")
    out["rtol"] = check_real("rtol", rtol, 1e-12, 0.1)
    out["atol"] = check_real("atol", atol, 0, 1, low_open=True)
    out["cells"] = None if cells is None else check_int("cells", cells, 16)
    for name, value in (("interface_width", interface_width), ("domain", domain),
                        ("expected_radius", expected_radius)):
        out[name] = None if value is None else check_real(name, value, 0, low_open=True)
    out["mass_tolerance"] = check_real("mass_tolerance", mass_tolerance, 0, low_open=True)
    out["width_tolerance"] = check_real("width_tolerance", width_tolerance, 0, low_open=True)
    for name, value in (("progress", progress), ("check_domain", check_domain), ("dataset", dataset)):
        out[name] = check_flag(name, value)
    return out


def _check_sparse(params, grid, method, backend, wrinkle_regime):
    """The method of ``integrator='sparse'`` (default 'BDF'), or `ParameterError` for what it does not run."""
    if grid != "cartesian":
        raise ParameterError("integrator", "sparse", "'banded' or 'py-pde' on the polar grid",
                             hint="'sparse' is the Cartesian grid's implicit integrator; the polar grid's is 'banded'")
    if method is None:
        method = "BDF"
    if method not in ("BDF", "Radau"):
        raise ParameterError("method", method, "'BDF' or 'Radau' with integrator='sparse'")
    if backend != "numba":
        raise ParameterError("backend", backend, "'numba' with integrator='sparse' (the compiled rate)")
    if params.plasticity == "von-mises" or (params.wrinkling and wrinkle_regime == "previous"):
        raise ParameterError("integrator", "sparse", "None (RK23) or method='explicit' for von Mises plasticity "
                             "and the previous-step regime on the cartesian grid",
                             hint="their memory is refreshed at accepted steps; the sparse implicit path has no "
                                  "refresh yet")
    return method


def _inocula_offset(inocula, grid) -> float:
    """How far the inocula centres reach from the origin (max-norm; 0 for the default disc)."""
    if inocula is None:
        return 0.0
    if grid != "cartesian":
        raise ParameterError("inocula", inocula, "None on the polar grid (several inocula need grid='cartesian')")
    from .cartesian import check_inocula

    return float(np.max(np.abs(check_inocula(inocula))))


def _defaults(grid, transport):
    """The default settings of `grid` for the transport scheme (`DEFAULTS`, or `LEGACY` for 'upwind')."""
    if transport is not None and transport not in TRANSPORTS:
        raise ParameterError("transport", transport, " or ".join(map(repr, TRANSPORTS)))
    d = dict(DEFAULTS[grid])
    if grid == "cartesian":
        from . import cartesian

        have = cartesian.TRANSPORTS
        if transport is None:  # the table's row (`eulerian.defaults`)
            transport = d["transport"]
        if transport not in have:
            raise ParameterError("transport", transport, " or ".join(map(repr, have)) + " on the cartesian grid")
        d["transport"] = transport
        return d
    if transport == "upwind":
        return dict(LEGACY[grid])
    return d



def _guarded(run, health, bar):
    """``run()`` with Ctrl-C reported as `Interrupted` at the last saved time, and the bar closed.

    An interrupt that lands inside a compiled call comes out of numba as SystemError, which
    scipy's ode re-raises as ValueError: it is passed on as the interrupt it is.
    """
    try:
        return run()
    except KeyboardInterrupt:
        raise Interrupted(health.times[-1] if health.times else None) from None
    except (SystemError, ValueError) as exc:
        if _caused_by_interrupt(exc):
            raise Interrupted(health.times[-1] if health.times else None) from None
        raise
    finally:
        bar.close()

def _caused_by_interrupt(exc) -> bool:
    """True if a KeyboardInterrupt is in the cause/context chain of `exc`."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def _integrate_banded(eq, state, tau_end, save_every, health, *, rtol, atol, band, backend, relabel=None):
    """Integrate the polar model by scipy's LSODA over the whole run, saving at `save_times`.

    The state is handed to LSODA interleaved cell by cell (R0_i, q_i, c_i), with the cumulative
    source s after them (`eulerian.polar.interleave`), so that the Jacobian of the transported
    unknowns is banded with half-width `band`; it is supplied by one compiled call
    (`eulerian.polar.interleaved_jacobian`, grouped finite differences). One LSODA instance runs
    from 0 to tau_end and is asked for the state at each saved time (interpolated within a step,
    no restart), where `health` records and checks it.

    Physics with a memory carried with the material (von Mises plasticity, the script closure's
    previous-step regime: `eulerian.model.has_memory`) is stepped by LSODA one accepted step at
    a time (``step=True``), as the Lagrangian solver steps: the memory is frozen during a step
    (every rate and Jacobian evaluation of the step, and its retries, see the same memory) and
    refreshed at the accepted state after it (`eulerian.polar.update_memory`: the radial return
    of the history the material carries, the regime flags of the accepted state). A saved time
    inside a step is LSODA's interpolant there, recorded with the step's frozen memory.

    ``relabel`` (a label slope, or None): at a saved time where `eulerian.polar.relabel_due`, the
    reference map is relabelled to X = r (`eulerian.polar.relabel`: the stretches so far stored in
    the memory, keyed by the new labels) and LSODA restarts from the relabelled state (as after a
    failure). The memory then always has its full shape (zeros for the physics without one, whose
    rate reads only the relabelling's rows), and every saved state is recorded with it.
    """
    from scipy.integrate import ode

    from chemomech.results import save_times

    from .model import PACK, has_memory
    from .polar import (MEMORY_ROWS, deinterleave, initial_memory, initial_memory_numpy, interleave,
                        interleaved_jacobian, interleaved_jacobian_numpy, interleaved_rate, interleaved_rate_numpy,
                        no_memory, relabel_due, rim_label, update_memory, update_memory_numpy)
    from .polar import relabel as relabelled_state

    dr = float(state.grid.discretization[0])
    p = eq.constants.copy()
    n = state.data.shape[1]
    y0 = interleave(state.data)
    data, work = np.empty((4, n)), np.empty((4, n))
    f0, f1, yp = np.empty_like(y0), np.empty_like(y0), np.empty_like(y0)
    jac = np.empty((2 * band + 1, y0.size))
    counts = {"rhs": 0, "jacobians": 0}
    memory = has_memory(p)
    full = memory or relabel is not None   # a memory of full shape (see above)
    if backend == "numba":
        mem = initial_memory(state.data, dr, p) if memory else (np.zeros((MEMORY_ROWS, 2 * n)) if full
                                                                 else no_memory())

        def rate(t, y):
            counts["rhs"] += 1
            return interleaved_rate(y, dr, p, data, work, np.empty_like(y), mem)

        def jacobian(t, y):
            counts["jacobians"] += 1
            return interleaved_jacobian(y, dr, p, band, data, work, f0, f1, yp, jac, mem)

        buf, new = np.empty((4, n)), np.empty_like(mem)

        def refresh(y):
            buf[:3] = y[: 3 * n].reshape(n, 3).T   # `deinterleave` into a kept buffer
            buf[0] += rim_label(mem)
            buf[3] = y[3 * n:]
            mem[...] = update_memory(buf, dr, p, mem, new)
    else:  # the numpy reference, the same rate and Jacobian: for checks, and for runs too short to
        # repay the polar kernel's compile (see `solve`'s ``backend``). Without a memory the physics
        # reads none (`eulerian.polar._memory_at`), as the compiled rate ignores `no_memory()`.
        mem = initial_memory_numpy(state.data, dr, p) if memory else (np.zeros((MEMORY_ROWS, 2 * n)) if full
                                                                       else no_memory())

        def rate(t, y):
            counts["rhs"] += 1
            return interleaved_rate_numpy(y, dr, p, mem)

        def jacobian(t, y):
            counts["jacobians"] += 1
            return interleaved_jacobian_numpy(y, dr, p, band, mem)

        def refresh(y):
            mem[...] = update_memory_numpy(deinterleave(y, n, offset=rim_label(mem)), dr, p, mem)

    def start(y, t):
        solver = ode(rate, jacobian).set_integrator("lsoda", rtol=rtol, atol=atol, lband=band, uband=band,
                                                    nsteps=100000)
        # scipy's lsoda has the one-step call (itask 2) but does not declare it: without this,
        # integrate(..., step=True) would run to its end time
        solver._integrator.supports_step = 1
        solver.set_initial_value(y, t)
        return solver

    def record(y, t):
        state.data[...] = deinterleave(y, n, offset=rim_label(mem))
        health.handle(state, float(t), mem if full else None)

    solver = start(y0, 0.0)
    record(y0, 0.0)
    y_last, t_last, mem_last = y0, 0.0, mem.copy()
    counts["restarts"] = 0
    if relabel is not None:
        counts["relabellings"] = 0
    eps = float(p[PACK["eps"]])
    if memory:
        counts["steps"] = 0
    for t in save_times(tau_end, save_every)[1:]:
        for attempt in range(2):
            y = _advance(solver, float(t), tau_end, refresh, counts) if memory else solver.integrate(float(t))
            if solver.successful():
                break
            if attempt:
                raise ConvergenceError(f"LSODA failed after the last saved state (istate {code}, and "
                                       f"{solver.get_return_code()} after a restart there)", tau=t_last)
            # repeated Newton or error-test failures (the closure's kinks): restart once from the
            # last saved state with a fresh history and Jacobian before giving up
            code = solver.get_return_code()
            counts["restarts"] += 1
            mem[...] = mem_last
            solver = start(y_last, t_last)
        y_last, t_last, mem_last = y.copy(), float(t), mem.copy()
        record(y, t)
        if relabel is not None and t < tau_end and relabel_due(state.data, dr, mem, relabel, eps):
            data_new, mem_new = relabelled_state(state.data, dr, mem)
            mem[...] = mem_new
            y = interleave(data_new, offset=rim_label(mem))
            solver = start(y, float(t))   # the state changed its variables: a fresh LSODA run from here
            counts["relabellings"] += 1
            _log.debug("relabelled at tau=%.4g (rim label %.6g)", t, rim_label(mem))
            y_last, t_last, mem_last = y.copy(), float(t), mem.copy()
    return counts


def _advance(solver, t, tau_end, refresh, counts):
    """LSODA one accepted step at a time up to the saved time `t`; the state there (see `_integrate_banded`).

    The memory is refreshed at an accepted step's state just before the next step is taken, so a
    saved time inside the last step is interpolated with the memory that step had. The
    integrator's own copy of the last accepted state is kept on ``solver.accepted``.
    """
    tiny = 1e-12 * max(1.0, tau_end)
    acc = getattr(solver, "accepted", None)
    if acc is None:
        acc = solver.accepted = [solver.t, solver.y.copy(), False]   # t, y, refresh due
    while acc[0] < t - tiny:
        if acc[2]:
            refresh(acc[1])
            acc[2] = False
        solver.integrate(2.0 * tau_end, step=True)
        if not solver.successful():
            return None
        counts["steps"] += 1
        acc[0], acc[1], acc[2] = solver.t, solver.y.copy(), True
    if abs(acc[0] - t) <= tiny:
        return acc[1].copy()
    return solver.integrate(t).copy()   # LSODA's interpolant inside its last step (no step taken)


#: explicit Euler steps per compiled call between the saved times: an interrupt (Ctrl-C) is seen
#: between chunks, within ~0.1-0.5 s at 60 x 60 cells
EULER_CHUNK = 64


def _integrate_explicit_cartesian(eq, state, tau_end, save_every, dt, health):
    """Explicit Euler on the Cartesian grid, the numba rhs and the update compiled together.

    The time line is py-pde's fixed-step Euler's (``solver='euler', adaptive=False``) step for
    step: from each saved time to the next, round(interval/dt) steps (at least one), the state
    saved when the time reached exceeds the saved time minus dt/2 (at the end: minus 1e-6 dt),
    the saved times accumulated as py-pde's `ConstantInterrupts` does. So the two paths give the
    same saved states up to the rounding of numba's rhs against numpy's (tests/test_eulerian_cartesian.py).
    A non-finite rate stops the run with `ConvergenceError` at the step where it appeared.

    Physics with a memory carried with the material (von Mises plasticity, the previous-step regime;
    `eulerian.cartesian`, "History"): every Euler step is accepted, so the memory is refreshed after
    each one (`eulerian.cartesian.update_memory`) and is the accepted state's at the only rate
    evaluation of the next step, as in the Lagrangian solver.
    """
    from .cartesian import cartesian_euler_steps, initial_memory
    from .model import has_memory

    grid = state.grid
    dx, dy = (float(h) for h in grid.discretization)
    x0, y0 = (float(a[0]) for a in grid.axes_bounds)
    p = eq.constants.copy()
    data = np.ascontiguousarray(state.data)
    work = np.empty_like(data)
    mem = initial_memory(data, dx, dy, x0, y0, p) if has_memory(p) else None
    new = None if mem is None else np.empty_like(mem)
    atol_loop, atol_end = 0.5 * dt, 1e-6 * dt
    t, steps_done = 0.0, 0
    _handle(health, state, data, t, 0.0, atol_loop, mem)
    t_save = _next_interrupt(0.0, save_every, t)
    while t < tau_end - atol_end:
        t_next = min(t_save, tau_end)
        steps = max(1, round((t_next - t) / dt))
        for first in range(0, steps, EULER_CHUNK):
            chunk = min(steps - first, EULER_CHUNK)
            done, t_bad = cartesian_euler_steps(data, t + first * dt, chunk, dt, dx, dy, x0, y0, p, work, mem, new)
            steps_done += done
            if done < chunk:
                raise ConvergenceError("non-finite right-hand side (the explicit step blew up; a smaller dt "
                                       "is needed)", tau=t_bad)
        t = t + (steps - 1) * dt + dt  # py-pde's count of the time reached
        atol = atol_loop if t < tau_end - atol_end else atol_end
        if _handle(health, state, data, t, t_save, atol, mem):
            t_save = _next_interrupt(t_save, save_every, t)
    return {"rhs": steps_done, "steps": steps_done}


def _cartesian_frame(eq, state):
    """What the Cartesian integrators hand the compiled rate: cell sizes, lower corner, a copy of the packed
    parameters, the state's shape and a scratch array of it."""
    grid = state.grid
    dx, dy = (float(h) for h in grid.discretization)
    x0, y0 = (float(a[0]) for a in grid.axes_bounds)
    return dx, dy, x0, y0, eq.constants.copy(), state.data.shape, np.empty(state.data.shape)


def _integrate_rk_cartesian(eq, state, tau_end, save_every, health, *, rtol, atol):
    """Adaptive explicit Runge-Kutta (scipy's RK23, Bogacki-Shampine) with the numba rhs, Cartesian grid.

    One `scipy.integrate.RK23` run from 0 to tau_end stepped from Python; the state at each saved
    time is its dense output (no restart), passed to `health`. A non-finite rate is replaced by
    1e20 so that the step fails the error test and is retried smaller (`pde_classes` 'reject').

    Physics with a memory carried with the material (`eulerian.cartesian`, "History"): frozen at
    each point during a step (all its stages and retries), refreshed at the accepted state before
    the next step (`eulerian.cartesian.update_memory`), whose first stage is then re-evaluated with
    it; a saved time inside a step is the dense output there, recorded with the step's memory.
    """
    from scipy.integrate import RK23

    from chemomech.results import save_times

    from .cartesian import cartesian_rate_memory, initial_memory, no_memory, update_memory
    from .model import has_memory

    dx, dy, x0, y0, p, shape, work = _cartesian_frame(eq, state)
    counts = {"rhs": 0, "steps": 0, "rejected": 0}
    memory = has_memory(p)
    mem = initial_memory(state.data, dx, dy, x0, y0, p) if memory else no_memory()
    new = np.empty_like(mem)

    def rate(t, y):
        counts["rhs"] += 1
        out = cartesian_rate_memory(y.reshape(shape), dx, dy, x0, y0, p, work, mem).ravel()
        if np.isfinite(out.sum()):  # a finite sum: every entry finite (no compiled guard: ~2 s less to compile)
            return out.copy()
        return np.where(np.isfinite(out), out, 1e20)

    health.handle(state, 0.0, mem if memory else None)
    solver = RK23(rate, 0.0, state.data.ravel().copy(), tau_end, rtol=rtol, atol=atol)
    due = False   # the memory is refreshed at an accepted step's state just before the next step
    for t in save_times(tau_end, save_every)[1:]:
        while solver.t < t and solver.status == "running":
            if due:
                mem[...] = update_memory(solver.y.reshape(shape), dx, dy, x0, y0, p, mem, new)
                # the first stage of the next step (RK23 reuses the last stage's rate) with the new memory
                solver.f = rate(solver.t, solver.y)
            solver.step()
            counts["steps"] += 1
            due = memory
        if solver.status == "failed":
            raise ConvergenceError("RK23 failed after the last saved state (step size too small)",
                                   tau=health.times[-1] if health.times else 0.0)
        y = solver.y if solver.t == t else solver.dense_output()(float(t))
        state.data[...] = y.reshape(shape)
        health.handle(state, float(t), mem if memory else None)
    return counts


def _integrate_sparse_cartesian(eq, state, tau_end, save_every, health, *, rtol, atol, method, transport):
    """BDF with a sparse Jacobian and its Newton matrix's LU kept across steps (or scipy's `Radau`), Cartesian grid.

    The polar grid's banded idea (`_integrate_banded`) carried to 2D: one integrator instance runs
    from 0 to tau_end, stepped from Python, the state at each saved time its dense output (no
    restart). The Jacobian is the grouped finite differences of the compiled rate on its known
    stencil with the ghost flow's source rates frozen (`eulerian.cartesian.SparseJacobian`: 45
    rate calls with MUSCL transport). ``method='BDF'`` (default) is scipy's BDF with the Newton
    solves of `eulerian.sparse_bdf.ReusedLUBDF`: one sparse LU kept across steps, step-size, order
    and Jacobian changes, as the preconditioner of GMRES on the current Newton matrix, refactored only
    when GMRES converges slowly or not at all (scipy's BDF refactored at nearly every step: 164 LUs
    in 219 steps to tau = 1 at 80^2 cells, 220 s against RK23's 10.6 s). ``'Radau'``: scipy's, which
    factors its own matrices. A non-finite rate is replaced by 1e20, so that the step fails and is
    retried smaller (as RK23's path). Physics with a memory is refused by `solve` (no refresh at
    accepted steps on this path yet). Measured: `benchmarks/cartesian_implicit.py`.
    """
    import scipy.integrate

    from chemomech.results import save_times

    from .cartesian import SparseJacobian, cartesian_rate_frozen, inocula_centres, no_memory

    dx, dy, x0, y0, p, shape, work = _cartesian_frame(eq, state)
    mem = no_memory()
    counts = {"rhs": 0, "jacobians": 0, "jacobian_rhs": 0, "steps": 0}
    kept = np.zeros(len(inocula_centres(p)))

    def raw(y, sources, frozen):
        counts["jacobian_rhs"] += 1
        return cartesian_rate_frozen(y.reshape(shape), dx, dy, x0, y0, p, work, mem, sources, frozen).ravel()

    def rate(t, y):
        counts["rhs"] += 1
        out = cartesian_rate_frozen(y.reshape(shape), dx, dy, x0, y0, p, work, mem, kept, False).ravel()
        if np.isfinite(out.sum()):
            return out.copy()
        return np.where(np.isfinite(out), out, 1e20)

    jacobian = SparseJacobian(shape[1], shape[2], transport, sources=len(kept))

    def jac(t, y):
        counts["jacobians"] += 1
        return jacobian(y, raw)

    health.handle(state, 0.0, None)
    if method == "BDF":   # scipy's BDF, its Newton matrix's LU kept across steps (`eulerian.sparse_bdf`)
        from .sparse_bdf import ReusedLUBDF

        # an incomplete LU refreshed after slow GMRES solves: 80^2 cells to tau 0.5, 10.5 s (3 ILUs, 495
        # GMRES iterations) against the complete LU's 20.4 s (1 LU, 812), the same 40 steps (load ~4)
        solver = ReusedLUBDF(rate, 0.0, state.data.ravel().copy(), tau_end, rtol=rtol, atol=atol, jac=jac,
                             kind="ilu", refresh_after=6)
    else:
        solver = scipy.integrate.Radau(rate, 0.0, state.data.ravel().copy(), tau_end, rtol=rtol, atol=atol, jac=jac)
    for t in save_times(tau_end, save_every)[1:]:
        while solver.t < t and solver.status == "running":
            solver.step()
            counts["steps"] += 1
        if solver.status == "failed":
            raise ConvergenceError(f"{method} failed after the last saved state (step size too small)",
                                   tau=health.times[-1] if health.times else 0.0)
        y = solver.y if solver.t == t else solver.dense_output()(float(t))
        state.data[...] = y.reshape(shape)
        health.handle(state, float(t), None)
    if method == "BDF":
        counts["lu"] = solver.factor.counts["factorisations"]
        counts["krylov"] = solver.factor.counts["krylov"]
    else:
        counts["lu"] = int(solver.nlu)
    return counts


def _handle(health, state, data, t, t_save, atol, mem=None):
    """Pass the state (and its memory `mem`) to `health` if `t` is past the saved time `t_save` within
    `atol` (py-pde's rule)."""
    if t > t_save - atol:
        state.data[...] = data
        health.handle(state, t, mem)
        return True
    return False


def _next_interrupt(t_next, every, t):
    """py-pde's `ConstantInterrupts.next`: the next saved time after `t`."""
    t_next += every
    if t_next <= t:
        t_next += every * math.ceil((t - t_next) / every)
        if t_next < t:
            t_next += every
    return t_next


#: physics each grid's kernels implement beyond the flat incompressible model (a kernel module may
#: declare its own with a ``PHYSICS`` tuple of these names)
_PHYSICS = {"polar": ("compressible", "wrinkling", "deformation", "von-mises", "previous-regime")}


def _check_implemented(params, grid, wrinkle_regime="current"):
    """Refuse the physics that `eulerian.model.PACK` can carry but this grid's kernel does not implement."""
    if grid == "cartesian":
        from . import cartesian

        have = cartesian.PHYSICS
    else:
        have = _PHYSICS.get(grid, ())
    checks = (("compressible", "poisson_ratio", params.poisson_ratio, "None"),
              ("wrinkling", "critical_stress", params.critical_stress, "inf"),
              (params.plasticity or "deformation", "plasticity", params.plasticity, "None"))
    if wrinkle_regime == "previous" and params.wrinkling and "previous-regime" not in have:
        raise ParameterError("wrinkle_regime", wrinkle_regime, f"'current' on the {grid} grid",
                             hint="the previous-step regime flags are carried with the material on the grids "
                                  "that declare 'previous-regime'; the Lagrangian solver has them too")
    for name, pname, value, allowed in checks:
        on = value is not None and (pname != "critical_stress" or math.isfinite(value))
        if on and name not in have:
            raise ParameterError(pname, value, f"{allowed} on the {grid} grid (not implemented there yet)")


#: bytes per cell besides the saved states: fields, stencils, integrator work (measured upper bounds)
BYTES_PER_CELL = {"polar": 5000, "cartesian": 3000}


def _check_resources(grid, cells, method, tau_end, save_every, dt):
    """Refuse, before any work, a grid that would not fit in memory or a fixed step with too many steps."""
    from chemomech.limits import check_memory, check_steps

    n = cells if grid == "polar" else cells * cells
    nf = 4 if grid == "polar" else 5
    n_saved = int(tau_end / save_every) + 2
    estimate = n * (BYTES_PER_CELL[grid] + 8 * (nf + 10) * n_saved)
    if grid == "cartesian" and method in ("LSODA", "BDF", "Radau"):
        estimate += 8 * nf * n * (3 * cells + 3)  # banded/sparse Jacobian of the 9-point stencil
    check_memory(f"{grid} grid of {n:,} cells", estimate, flags="cells")
    if method == "explicit":
        check_steps("dt", dt, tau_end / dt)


def _expected_extent(params, tau_end, eps, radius=None) -> float:
    from .domain import required_domain

    return required_domain(params, tau_end, eps, radius)


def _default_domain(params, tau_end, eps, radius=None) -> float:
    return 0.5 * math.ceil(2.0 * (_expected_extent(params, tau_end, eps, radius) + 0.2))
