"""Tests of the Eulerian phase-field solver (default suite: coarse, ~1-2 minutes in all).

Every check compares with something independent: an exact solution (uniform
friction-free growth r_b = e^tau), a conservation law (biofilm mass versus the
integrated growth), another implementation (numpy vs numba right-hand side),
another model (the Lagrangian solver), or a measured failure boundary.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import ConvergenceError, ModelParameters, ParameterError
from comparisons.predict import eulerian_solve as solve  # domain checked against the Lagrangian radius
from eulerian.model import NUTRIENT_PENALTY, effective_rim_offset, pack_parameters

XI20 = ModelParameters(friction=20.0)


def _state(grid_radius=3.0, n=120, *, seed=0):
    """A non-trivial state: compressed centre, stretched rim, nutrient dip, some noise."""
    from pde import FieldCollection, PolarSymGrid, ScalarField

    g = PolarSymGrid(grid_radius, n)
    r = g.axes_coords[0]
    rng = np.random.default_rng(seed)
    R0 = r / (1.4 + 0.3 * np.tanh(r - 1.2)) + 1e-3 * rng.random(n) * r
    q = 0.8 * np.exp(-((r - 1.6) ** 2)) + 0.01 * rng.random(n)
    c = 0.4 + 0.6 / (1 + np.exp(-(r - 1.4) / 0.2))
    s = 0.1 * rng.random(n)
    return FieldCollection([ScalarField(g, a) for a in (R0, q, c, s)])


#: the physics of the polar kernel: each through the chemomech laws (sigma_c = 0.3 wrinkles most of the
#: test state, both stripes and zigzag; yield stress 0.2 is exceeded there)
PHYSICS = {"flat": ModelParameters(friction=20.0), "kinematic": ModelParameters(friction=0.0),
           "compressible": ModelParameters(poisson_ratio=0.3), "uniform": ModelParameters(uniform_growth=True),
           "script": ModelParameters(critical_stress=0.3), "si": ModelParameters(critical_stress=0.3, closure="si"),
           "compressible-si": ModelParameters(poisson_ratio=0.4, critical_stress=0.3, closure="si"),
           "deformation": ModelParameters(plasticity="deformation", yield_stress=0.2)}


# upwind, the earlier polar transport (no default uses it), is slow-only: 1.5 s warm (2-core VM)
@pytest.mark.parametrize("transport", [pytest.param("upwind", marks=pytest.mark.slow), "muscl"])
def test_numpy_and_numba_rhs_agree(transport):
    for physics in PHYSICS:
        _check_rhs_agree(physics, transport, pde_check=physics == "flat")


def _check_rhs_agree(physics, transport, pde_check):
    from eulerian.pde_classes import EulerianPolarPDE
    from eulerian.polar import deinterleave, interleave, interleaved_rate, no_memory, polar_diagnostics

    state = _state()
    eq = EulerianPolarPDE(PHYSICS[physics], interface_width=0.06, transport=transport, python_caller=True)
    ref = eq.evolution_rate(state.copy()).data
    fast = eq.make_evolution_rate(state, "numba")(state.data.copy(), 0.0)
    assert np.all(np.isfinite(ref))
    scale = np.max(np.abs(ref), axis=1, keepdims=True)
    # 1e-10: the rates are equal up to rounding; the velocity divides by xi (phi + phi_cut), which
    # amplifies the rounding of the stresses ~1e5-fold in the exterior cells
    assert np.max(np.abs(fast - ref) / scale) < 1e-10
    # the interleaved form handed to LSODA is the same rate
    n = state.data.shape[1]
    y = interleave(state.data)
    w = np.empty((4, n))
    # the same up to rounding: the interleaved state holds R0 - 1, and (R0 - 1) + 1 rounds R0
    inter = deinterleave(interleaved_rate(y, state.grid.discretization[0], eq.constants, w, w.copy(),
                                          np.empty_like(y), no_memory()), n, rate=True)
    assert np.max(np.abs(inter - fast) / scale) < 1e-10
    if PHYSICS[physics].wrinkling:  # the closure is active: wrinkled and zigzag cells in the test state
        dg = polar_diagnostics(state.data, state.grid.discretization[0], eq.constants)
        assert (dg["amplitude"] > 0).sum() > 10 and (dg["shape"] > 0).sum() > 10
    if pde_check:  # py-pde's own check of the rhs it is handed against evolution_rate
        from pde.backends import get_backend

        rhs = get_backend("numba").make_pde_rhs(eq, state)
        eq.check_rhs_consistency(rhs, state, tol=1e-8 * float(np.max(scale)))


@pytest.mark.parametrize("transport", ["upwind", "muscl"])
def test_banded_jacobian_matches_finite_differences_inside_the_biofilm(transport):
    """The compiled grouped-FD band equals a dense FD Jacobian where the band is the whole coupling."""
    from eulerian.model import pack_parameters
    from eulerian.polar import JACOBIAN_BAND, interleave, interleaved_jacobian, interleaved_rate, no_memory

    state = _state(n=40)
    dr, n = state.grid.discretization[0], 40
    p = pack_parameters(ModelParameters(critical_stress=0.3), 0.15, transport=transport)
    y = interleave(state.data)
    w = np.empty((4, n))
    mem = no_memory()
    rate = lambda z: interleaved_rate(z, dr, p, w, w.copy(), np.empty_like(z), mem)  # noqa: E731
    band = JACOBIAN_BAND[transport]
    J = interleaved_jacobian(y, dr, p, band, w, w.copy(), *(np.empty_like(y) for _ in range(3)),
                             np.empty((2 * band + 1, y.size)), mem)
    f0 = rate(y)
    r = state.grid.axes_coords[0]
    inside = np.nonzero(r < 1.2)[0]   # phi ~ 1 there: the ghost-flow recursion (dropped) is ~1e-5 of v
    worst = 0.0
    for cell in inside[2:-3]:
        for f in range(3):
            j = 3 * cell + f
            z = y.copy()
            h = 1.5e-8 * max(abs(y[j]), 1e-3)
            z[j] += h
            col = (rate(z) - f0) / h
            rows = np.arange(max(0, j - band), min(3 * n, j + band + 1))
            scale = np.max(np.abs(col)) + 1e-30
            worst = max(worst, np.max(np.abs(J[band + rows - j, j] - col[rows])) / scale)
            outside = np.setdiff1d(np.arange(3 * n), rows)
            assert np.max(np.abs(col[outside])) < 1e-3 * scale  # the band holds the coupling
    # same differences and step; the grouped columns add the dropped ghost-flow coupling of the other
    # columns of the group, ~phi_cut = 1e-5 of v inside the biofilm (measured 1e-5)
    assert worst < 1e-4


@pytest.mark.parametrize("transport", ["upwind", "muscl"])
def test_numpy_banded_jacobian_is_the_compiled_one(transport):
    """`interleaved_jacobian_numpy` is `interleaved_jacobian` (same groups, increments, frozen ghost flow,
    dropped rows of s) to the rounding of the two rates, over the whole domain, with and without a memory.

    The entries agree to 2.6e-7 of the largest (measured), the rates' rounding (3e-13) over the
    increment (1.5e-8). Without the frozen ghost flow (the perturbed rates' own recursion) they differ
    by up to 0.45 of the largest, and more entries are non-zero (measured: 1022 against 780).
    """
    from eulerian.model import pack_parameters
    from eulerian.polar import (JACOBIAN_BAND, initial_memory, interleave, interleaved_jacobian,
                                interleaved_jacobian_numpy, no_memory)

    state = _state(n=40)
    dr, n = state.grid.discretization[0], 40
    y = interleave(state.data)
    band = JACOBIAN_BAND[transport]
    w = np.empty((4, n))
    for prm in (PHYSICS["si"], ModelParameters(plasticity="von-mises", yield_stress=0.2)):
        p = pack_parameters(prm, 0.15, transport=transport)
        vm = prm.plasticity == "von-mises"
        mem = initial_memory(state.data, dr, p) if vm else no_memory()
        J = interleaved_jacobian(y, dr, p, band, w, w.copy(), *(np.empty_like(y) for _ in range(3)),
                                 np.empty((2 * band + 1, y.size)), mem)
        Jn = interleaved_jacobian_numpy(y, dr, p, band, mem if vm else None)
        assert np.count_nonzero(J) > 0.9 * np.count_nonzero(Jn) > 0
        assert np.max(np.abs(Jn - J)) < 1e-5 * np.max(np.abs(J))


def test_polar_numpy_backend_steps_as_the_compiled_one():
    """backend='numpy' on the polar grid takes LSODA's path of the numba backend (the same rate and banded
    Jacobian): equal Jacobian and step counts, states equal to LSODA's tolerance, for von Mises plasticity
    (the memory carried with the material: numpy's initial memory and refresh; tau 0.5, 60 cells)."""
    from eulerian import solve as esolve

    prm = ModelParameters(plasticity="von-mises", yield_stress=0.2)
    kw = dict(tau_end=0.5, save_every=0.1, cells=60, domain=2.4, interface_width=0.04)
    fast, ref = (esolve(prm, backend=b, **kw) for b in ("numba", "numpy"))
    stats = [{k: int(v) for k, v in ds.attrs.items() if k.startswith("stats_")} for ds in (fast, ref)]
    # the same steps and Jacobians; the rates agree to rounding only, and LSODA's Newton iteration
    # took one rate call more in one of 358 (measured)
    rhs = [st.pop("stats_rhs") for st in stats]
    assert stats[0] == stats[1] and stats[0]["stats_steps"] > 50
    assert abs(rhs[0] - rhs[1]) <= 0.01 * rhs[0]
    # the paths part there, and the states then agree within LSODA's tolerance (rtol 1e-5), measured
    # 1.9e-8 (r_b), 2.8e-7 (R0), 3.1e-8 (c), 7.9e-7 (sigma_rr) of the largest; with R0 itself as the
    # unknown (before the state held R0 - 1) the paths were equal and the states 5e-12 apart
    for name, tol in (("r_b", 1e-7), ("R0", 1e-6), ("c", 1e-6), ("sigma_rr", 3e-6)):
        a, b = fast[name].values, ref[name].values
        assert np.nanmax(np.abs(a - b)) <= tol * np.nanmax(np.abs(a)), name


@pytest.mark.slow  # stiff stepping / compiling the Cartesian kernel (40 s each cold)
def test_cartesian_numpy_and_numba_rhs_agree_and_respect_symmetry():
    from pde import CartesianGrid, FieldCollection, ScalarField

    from eulerian.pde_classes import EulerianCartesianPDE

    L, n = 2.0, 32
    g = CartesianGrid([[-L, L], [-L, L]], [n, n])
    X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
    R = np.hypot(X, Y)
    f = 1.0 / (1.3 + 0.2 * np.tanh(R - 1.0))
    fields = [X * f, Y * f, 0.5 * np.exp(-R**2), 0.5 + 0.5 * np.tanh(R - 1.0), 0 * X]
    eq = EulerianCartesianPDE(XI20, interface_width=0.2)
    sym = FieldCollection([ScalarField(g, a) for a in fields])
    ref = eq.evolution_rate(sym.copy()).data
    # a radially symmetric state has a rate symmetric under x <-> y (chi_x <-> chi_y)
    np.testing.assert_allclose(ref[0], ref[1].T, atol=1e-12 * np.abs(ref[0]).max())
    np.testing.assert_allclose(ref[3], ref[3].T, atol=1e-12 * np.abs(ref[3]).max())
    rng = np.random.default_rng(1)
    fields[0] = fields[0] + 1e-3 * rng.random(X.shape)  # break the symmetry for the consistency check
    state = FieldCollection([ScalarField(g, a) for a in fields])
    ref = eq.evolution_rate(state.copy()).data
    fast = eq.make_evolution_rate(state, "numba")(state.data.copy(), 0.0)
    scale = np.max(np.abs(ref).reshape(5, -1), axis=1)[:, None, None]
    assert np.max(np.abs(fast - ref) / scale) < 1e-10


def test_penalty_makes_rim_an_exact_dirichlet_condition():
    # beta* = NUTRIENT_PENALTY puts the effective c = 1 on phi = 1/2; beta = 4 half a width inside
    assert abs(effective_rim_offset(NUTRIENT_PENALTY)) < 1e-6
    assert effective_rim_offset(4.0) == pytest.approx(-0.5, abs=1e-6)
    p = pack_parameters(XI20, 0.05)
    assert p[10] == pytest.approx(NUTRIENT_PENALTY * XI20.diffusivity / 0.05**2)


def test_uniform_friction_free_growth_is_exponential():
    params = ModelParameters(friction=0.0, uniform_growth=True)
    errs = []
    for cells in (65, 130):
        ds = solve(params, tau_end=1.5, save_every=0.5, cells=cells, domain=6.5)
        err = np.abs(ds["r_b"].values / np.exp(ds["tau"].values) - 1.0)
        errs.append(err.max())
    assert errs[1] < 1e-3
    assert errs[1] < errs[0] / 2  # converges with the grid (observed ~ second order)


@pytest.mark.slow  # stiff stepping / compiling the Cartesian kernel (40 s each cold)
def test_mass_bookkeeping_converges_with_eps_and_dx():
    """Biofilm mass int phi rho dA = initial mass + int int 2 k_g phi rho dA dtau, error O(eps^2)."""
    drifts = []
    for cells in (56, 112):
        ds = solve(XI20, tau_end=1.0, save_every=0.25, cells=cells, domain=2.8)
        m, m0, prod = ds["mass"].values, ds["mass"].values[0], ds["mass_produced"].values
        assert m[-1] > 2.0 * m0  # the biofilm grew (mass e^{2 k tau}-like)
        drifts.append(np.max(np.abs(m - m0 - prod) / m))
    eps = [2 * 2.8 / 56, 2 * 2.8 / 112]
    assert drifts[1] < 0.5 * eps[1] ** 1  # well inside the O(eps) bound ...
    assert drifts[0] / drifts[1] > 2.5  # ... and better than first order in (dx, eps) together


def test_agrees_with_lagrangian_coarse():
    lagrangian = pytest.importorskip("lagrangian")
    tau = 1.5
    lag = lagrangian.solve(XI20, tau_end=tau, save_every=0.5)
    eul = solve(XI20, tau_end=tau, save_every=0.5, cells=125, domain=3.0)  # dx 0.024, eps 0.048
    eps = eul.attrs["interface_width"]
    rb_l, rb_e = lag["r_b"].values, eul["r_b"].values
    assert np.max(np.abs(rb_e / rb_l - 1)) < 0.005
    # profiles in the interior, 4 eps away from the rim, interpolated to the lab grid
    last_l, last_e = lag.isel(tau=-1), eul.isel(tau=-1)
    r = eul["r"].values
    inside = r < rb_e[-1] - 4 * eps
    for name, tol in (("v", 0.03), ("c", 0.01), ("sigma_tt", 0.05)):
        ref = np.interp(r[inside], last_l["r"].values, last_l[name].values)
        got = last_e[name].values[inside]
        scale = np.max(np.abs(ref))
        assert np.max(np.abs(got - ref)) < tol * scale, name


def test_too_large_explicit_step_is_caught():
    # the earlier scheme (upwind transport, eps = 2 dx), whose stability boundary was measured
    kw = dict(tau_end=0.5, save_every=0.05, cells=60, domain=2.4, method="explicit", transport="upwind")
    ok = solve(XI20, dt=4e-4, **kw)  # inside the measured stability boundary at dx = 0.04
    assert ok["r_b"].values[-1] == pytest.approx(1.2196, rel=2e-3)
    with pytest.raises(ConvergenceError, match="non-finite") as info:
        solve(XI20, dt=1.6e-3, **kw)
    assert info.value.tau is not None and info.value.tau < 0.5
    # twice the stable step survives the first stage but fails once the stresses have grown
    with pytest.raises(ConvergenceError, match="non-finite") as info:
        solve(XI20, dt=8e-4, **kw)
    assert 0.2 < info.value.tau < 0.5


def test_too_small_interface_width_is_caught():
    with pytest.raises(ConvergenceError, match="interface wider than allowed"):
        solve(XI20, tau_end=1.0, save_every=0.1, cells=100, domain=2.5, interface_width=0.3 * 0.025)


def test_mass_drift_threshold_is_enforced():
    # a coarse interface drifts by ~0.6% (measured): a 0.1% threshold must stop the run
    with pytest.raises(ConvergenceError, match="mass drift"):
        solve(XI20, tau_end=0.5, save_every=0.1, cells=50, domain=2.5, mass_tolerance=1e-3)


def test_bad_input_raises_parameter_error():
    with pytest.raises(ParameterError, match="domain"):
        solve(XI20, tau_end=3.0, domain=3.0)  # r_b(3) ~ 4 would not fit
    with pytest.raises(ParameterError, match="grid"):
        solve(XI20, grid="spherical")
    with pytest.raises(ParameterError, match="method"):   # Cartesian: carried by the compiled Euler / RK23 steps
        solve(ModelParameters(plasticity="von-mises", yield_stress=0.2), grid="cartesian", tau_end=0.5, method="BDF")
    with pytest.raises(ParameterError, match="integrator"):   # ... by the banded driver's accepted steps
        solve(ModelParameters(plasticity="von-mises", yield_stress=0.2), tau_end=0.5, integrator="py-pde")
    with pytest.raises(ParameterError, match="integrator"):
        solve(ModelParameters(critical_stress=3.0), tau_end=0.5, wrinkle_regime="previous", method="BDF")
    with pytest.raises(ParameterError, match="growth_until"):
        solve(ModelParameters(growth_until=1.0))
    with pytest.raises(ParameterError, match="wrinkle_regime"):
        solve(ModelParameters(critical_stress=3.0, closure="si"), wrinkle_regime="previous")
    with pytest.raises(ParameterError, match="transport"):
        solve(XI20, transport="weno")
    with pytest.raises(ParameterError, match="integrator"):
        solve(XI20, method="explicit", dt=1e-3, integrator="banded")
    with pytest.raises(ParameterError, match="poisson_ratio"):
        solve(ModelParameters(friction=0.0, poisson_ratio=0.3))  # the kinematic mode is stress-free
    with pytest.raises(ParameterError, match="dt"):
        solve(XI20, method="explicit")
    with pytest.raises(ParameterError, match="cells"):
        solve(XI20, cells=4)
    with pytest.raises(ParameterError, match="interface_width"):
        solve(XI20, interface_width=-1.0)


def test_result_schema():
    ds = solve(XI20, tau_end=0.2, save_every=0.1, cells=40, domain=2.0)
    for name in ("R0", "phase", "c", "v", "growth_stretch", "vertical_stretch", "sigma_rr",
                 "sigma_tt", "anisotropy"):
        assert ds[name].dims == ("tau", "r")
    assert ds["r_b"].dims == ("tau",)
    assert ds.attrs["solver"] == "eulerian" and ds.attrs["friction"] == 20.0
    np.testing.assert_allclose(ds["tau"].values, [0.0, 0.1, 0.2], atol=1e-12)
    # r_b is where the phase field is 1/2 and the reference map crosses 1
    j = -1
    r, ph = ds["r"].values, ds["phase"].values[j]
    i = np.nonzero(ph < 0.5)[0][0]
    assert r[i - 1] <= ds["r_b"].values[j] <= r[i]
    assert math.isfinite(float(ds["sigma_tt"].values[j, 0]))


def test_cli_runs(tmp_path):
    from comparisons.cli import main

    out = tmp_path / "e.nc"
    rc = main(["run", "eulerian", "--tau-end", "0.2", "--save-every", "0.1", "--cells", "40",
               "--domain", "2.0", "--no-progress", "--out", str(out)])
    assert rc == 0 and out.exists()
    rc = main(["run", "eulerian", "--tau-end", "3", "--domain", "2.0", "--no-progress",
               "--out", str(tmp_path / "bad.nc")])
    assert rc == 2 and not (tmp_path / "bad.nc").exists()


def _coarsen(u, k):
    """Cell averages over groups of k cells (restriction to the k-times coarser grid)."""
    m = u.size // k
    return u[: m * k].reshape(m, k).mean(axis=1)


@pytest.fixture(scope="module")
def muscl_ladder():
    """MUSCL runs at fixed eps = 0.08, dx = 0.08, 0.04, 0.02 (xi = 20, tau 0 -> 1)."""
    return [solve(XI20, tau_end=1.0, save_every=0.5, cells=cells, domain=2.56, interface_width=0.08,
                  transport="muscl") for cells in (32, 64, 128)]


def test_muscl_interior_profiles_are_second_order(muscl_ladder):
    """Self-convergence in dx at fixed eps on 0.2 <= r <= r_b - 0.4 (tau = 1): observed order ~2.

    Measured 2.05 (R0), 2.10 (sigma_tt), 2.20 (c); the upwind scheme gives 0.83, 1.14, 1.37 on the
    same ladder (tests/test_eulerian_slow.py checks that it stays below). 1.8 leaves room for
    the pre-asymptotic spread while excluding first order.
    """
    r = muscl_ladder[0]["r"].values
    rb = float(muscl_ladder[0]["r_b"][-1])
    sel = (r >= 0.2) & (r < rb - 0.4)
    for name in ("R0", "sigma_tt", "c"):
        d = []
        for (a, ka), (b, kb) in zip(((muscl_ladder[0], 1), (muscl_ladder[1], 2)),
                                    ((muscl_ladder[1], 2), (muscl_ladder[2], 4))):
            ua, ub = _coarsen(a[name].values[-1], ka), _coarsen(b[name].values[-1], kb)
            d.append(np.max(np.abs(ua - ub)[sel]) / np.nanmax(np.abs(ub)))
        assert math.log2(d[0] / d[1]) > 1.8, (name, d)


def _tv_excess(ds, name, half_width=0.5):
    """Max over saves of TV(f) - |f(left) - f(right)| on r_b +- half_width: 0 for a monotone profile."""
    r, worst = ds["r"].values, 0.0
    for j in range(ds.sizes["tau"]):
        rb = float(ds["r_b"].values[j])
        f = ds[name].values[j][(r > rb - half_width) & (r < rb + half_width)]
        worst = max(worst, float(np.sum(np.abs(np.diff(f))) - abs(f[-1] - f[0])))
    return worst


def test_no_new_oscillation_at_the_interface(muscl_ladder):
    """The limited scheme keeps the phase field, the reference map and the nutrient monotone across
    the interface (total variation = its monotone value, to rounding), at eps = 4 dx and at the
    default eps = dx."""
    sharp = solve(XI20, tau_end=1.0, save_every=0.25, cells=100, domain=2.5)  # eps = dx = 0.025
    for ds in (muscl_ladder[-1], sharp):
        for name in ("phase", "R0", "c"):
            assert _tv_excess(ds, name) < 1e-12, name


@pytest.mark.parametrize("case", ["compressible", "uniform", "script", "si", "deformation"])
def test_physics_agrees_with_lagrangian_coarse(case):
    """Each physics of the chemomech laws against the Lagrangian solver (tau 0 -> 1.5, default numerics).

    Measured at tau = 3 against 801 Lagrangian nodes: max relative r_b difference 1.1e-3
    (compressible), 9.4e-4 (uniform growth), 9.0e-4 (script), 1.5e-3 (si), 1.2e-3 (deformation);
    4e-3 covers the coarser Lagrangian default mesh here. The nutrient inside (r < r_b - 0.3)
    within 0.02 (measured <= 1e-2; uniform growth had 0.12 at tau = 1 before the uptake's Monod constant
    was separated from the growth law's placeholder). With wrinkling, the amplitude profile too.
    """
    lagrangian = pytest.importorskip("lagrangian")
    params = {"compressible": ModelParameters(poisson_ratio=0.3),
              "script": ModelParameters(critical_stress=3.0),
              "si": ModelParameters(critical_stress=3.0, closure="si"),
              "uniform": ModelParameters(uniform_growth=True),
              "deformation": ModelParameters(plasticity="deformation", yield_stress=0.5)}[case]
    lag = lagrangian.solve(params, tau_end=1.5, save_every=0.5)
    eul = solve(params, tau_end=1.5, save_every=0.5)
    assert np.max(np.abs(eul["r_b"].values / lag["r_b"].values - 1)) < 4e-3
    last_l, last_e = lag.isel(tau=-1), eul.isel(tau=-1)
    r = eul["r"].values
    inside = r < float(last_l["r_b"]) - 0.3
    c_ref = np.interp(r[inside], last_l["r"].values, last_l["c"].values)
    assert np.max(np.abs(last_e["c"].values[inside] - c_ref)) < 0.02
    if params.wrinkling:
        ref = np.interp(r[inside], last_l["r"].values, last_l["amplitude"].values)
        assert ref.max() > 0.5  # wrinkled by then
        assert np.max(np.abs(last_e["amplitude"].values[inside] - ref)) < 0.02 * ref.max()


@pytest.mark.slow  # ~4 s (py-pde's LSODA); the default suite checks the upwind rate (test_numpy_and_numba_rhs_agree)
def test_earlier_scheme_stays_selectable():
    """transport='upwind' is the earlier default (dr = 0.02, eps = 2 dr, py-pde's LSODA)."""
    ds = solve(XI20, tau_end=0.2, save_every=0.1, cells=50, domain=2.0, transport="upwind")
    assert ds.attrs["transport"] == "upwind" and ds.attrs["integrator"] == "py-pde"
    assert ds.attrs["interface_width"] == pytest.approx(2 * ds.attrs["domain"] / ds.attrs["cells"])
    new = solve(XI20, tau_end=0.2, save_every=0.1, cells=50, domain=2.0)
    assert new.attrs["transport"] == "muscl" and new.attrs["integrator"] == "banded"
    # the same model: r_b(0.2) differs by the interface error of the coarse eps = 0.08 (measured 0.36 %)
    assert new["r_b"].values[-1] == pytest.approx(ds["r_b"].values[-1], rel=6e-3)


def test_wrinkle_pattern_bounds_read_through_the_material_frame():
    """comparisons.wrinkles reads an Eulerian run as a Lagrangian one through `material_frame`.

    Script closure, xi = 20, sigma_c = 3, tau 0 -> 1.5: the stripe and zigzag outer boundaries
    agree with the Lagrangian run's (measured within 0.02 to tau = 3 at 801 nodes; 0.03 here
    with the default 101 nodes).
    """
    lagrangian = pytest.importorskip("lagrangian")
    from comparisons.wrinkles import pattern_bounds
    from eulerian.results import material_frame

    params = ModelParameters(critical_stress=3.0)
    lag = lagrangian.solve(params, tau_end=1.5, save_every=0.5)
    m = material_frame(solve(params, tau_end=1.5, save_every=0.5))
    assert m["r"].dims == ("tau", "R0") and float(m["R0"][-1]) == 1.0
    np.testing.assert_allclose(m["r"].values[:, -1], m["r_b"].values)
    bl, be = pattern_bounds(lag), pattern_bounds(m)
    for key in ("wrinkled_outer", "zigzag_outer"):
        np.testing.assert_allclose(be[key][1:], bl[key][1:], atol=0.03)


MEMORY_PHYSICS = {"von-mises": (ModelParameters(plasticity="von-mises", yield_stress=0.2), "current"),
                  "previous": (ModelParameters(critical_stress=0.3), "previous")}


@pytest.mark.parametrize("physics", list(MEMORY_PHYSICS))
def test_memory_numpy_and_numba_agree(physics):
    """The memory carried with the material (von Mises history, previous-step regime flags): the compiled
    refresh and the rate that reads it against their numpy references, on a state whose material has
    moved since the memory was taken; and what a refresh does to the rate at its own state."""
    from eulerian.polar import (MEMORY_ROWS, deinterleave, interleave, interleaved_rate, polar_rate_numpy,
                                update_memory, update_memory_numpy)

    def polar_rate_numba(data, dr, p, out, mem):   # the compiled rate the solver's driver calls
        n = data.shape[1]
        w = np.empty((4, n))
        y = interleave(data)
        return deinterleave(interleaved_rate(y, dr, p, w, w.copy(), np.empty_like(y), mem), n, rate=True)

    params, regime = MEMORY_PHYSICS[physics]
    p = pack_parameters(params, 0.06, transport="muscl", wrinkle_regime=regime)
    # C-ordered, as the solver's refresh buffer (eulerian.solver); py-pde's `data` is a strided view of its
    # ghost-padded array, which would compile update_memory a second time for that layout (~2 s cold)
    s0 = np.ascontiguousarray(_state(seed=0).data)
    s1 = s0.copy()
    n = s0.shape[1]
    s1[0] = s0[0] * (1.0 + 0.03 * np.sin(np.linspace(0.0, 3.0, n)))   # the material moved (monotone map)
    s1[1] = s0[1] + 0.05
    dr = 3.0 / n
    zero = np.zeros((MEMORY_ROWS, 2 * n))
    m0 = update_memory_numpy(s0, dr, p, zero)
    np.testing.assert_allclose(update_memory(s0, dr, p, zero, np.empty_like(zero)), m0, rtol=1e-12, atol=1e-12)
    m1 = update_memory_numpy(s1, dr, p, m0)
    np.testing.assert_allclose(update_memory(s1, dr, p, m0, np.empty_like(m0)), m1, rtol=1e-12, atol=1e-12)
    ref = polar_rate_numpy(s1, dr, p, m0)
    fast = polar_rate_numba(s1, dr, p, np.empty_like(s1), m0)
    scale = np.max(np.abs(ref), axis=1, keepdims=True)
    assert np.max(np.abs(fast - ref) / scale) < 1e-10   # as the memory-free physics (see _check_rhs_agree)
    after = polar_rate_numba(s1, dr, p, np.empty_like(s1), m1)
    if physics == "von-mises":
        assert (m0[3] > 0).sum() > 20 and (m1[3] > m0[3] + 1e-9).sum() > 20   # yielded, and yields on
        # the return ends on the surface: the refresh at a state leaves its rate unchanged (to rounding)
        assert np.max(np.abs(after - fast) / scale) < 1e-9
    else:
        assert m0[4].sum() > 20 and m0[5].sum() > 20 and np.any(m1[4] != m0[4])   # stripes, zigzag; flags move
        # flags of the state itself give the current-state closure (each flag is and-ed with the current test)
        current = polar_rate_numba(s1, dr, pack_parameters(params, 0.06, transport="muscl"), np.empty_like(s1),
                                   m1)
        np.testing.assert_array_equal(after, current)
        assert np.max(np.abs(fast - current) / scale) > 1e-6   # ... and the lagged flags matter


def _resampled(lookup, n):
    """A smooth history carried by a uniform flow past fixed columns (spacing 1/n), re-sampled by
    `lookup` at every one of 2n steps of shift 0.05/n (total 0.1): the max error on 0.2 < x < 0.8."""
    x = (np.arange(n) + 0.5) / n
    h = lambda L: np.exp(-((L - 0.5) / 0.15) ** 2)   # noqa: E731
    L, vals = x.copy(), h(x)
    for _ in range(2 * n):
        new = L - 0.05 / n
        vals, L = lookup(new, L, vals), new
    inner = (x > 0.2) & (x < 0.8)
    return float(np.max(np.abs(vals - h(L))[inner]))


def test_history_lookup_resampling_is_not_first_order():
    """The refresh re-samples the von Mises history at the fixed columns at every accepted step (semi-Lagrangian
    transport, `eulerian.polar`, "History"): with linear interpolation the accumulated error is first order
    in the spacing however short the steps; the clipped cubic of `history_lookup` is third order."""
    from eulerian.polar import history_lookup

    orders = {}
    for name, f in (("linear", np.interp), ("cubic", history_lookup)):
        e = [_resampled(f, n) for n in (40, 80, 160)]
        orders[name] = float(np.polyfit(np.log([1 / 40, 1 / 80, 1 / 160]), np.log(e), 1)[0])
    # measured (n = 40, 80, 160): linear 9.1e-2, 4.9e-2, 2.5e-2 (order 0.93), cubic 2.9e-3, 3.7e-4, 4.7e-5
    # (2.97; clipped to the bracketing values alone: 1.6e-2, 6.1e-3, 2.4e-3, order 1.4, the flattened peak)
    assert orders["linear"] < 1.3 and orders["cubic"] > 2.5, orders


def test_nonfinite_guard_raises_or_rejects():
    """The compiled rhs guard (`eulerian.pde_classes._guard_nonfinite`): a finite rhs passes as it is;
    a NaN or inf raises FloatingPointError, or with ``reject`` becomes 1e20 (a trial step scipy's
    implicit integrators then refuse and retry smaller), other entries untouched."""
    from eulerian.pde_classes import _guard_nonfinite

    finite = np.arange(12.0).reshape(3, 4)
    np.testing.assert_array_equal(_guard_nonfinite(finite.copy(), False), finite)
    for bad in (np.nan, np.inf, -np.inf):
        out = finite.copy()
        out[1, 2] = bad
        with pytest.raises(FloatingPointError, match="non-finite"):
            _guard_nonfinite(out.copy(), False)
        fixed = _guard_nonfinite(out, True)
        expect = finite.copy()
        expect[1, 2] = 1e20
        np.testing.assert_array_equal(fixed, expect)


@pytest.mark.parametrize("physics", ["flat", "von-mises", "previous"])
def test_relabelled_state_numpy_and_numba_agree(physics):
    """The relabelled reference map (`eulerian.polar.relabel`: X = r, the stretches so far stored in the memory):
    the compiled rate and refresh against the numpy references on a relabelled state whose material has moved
    since; the relabelling keeps the stretches, rho and r_b of the state it starts from (to the rounding of
    the lookup at its own nodes), and a second relabelling composes the stored stretches."""
    from eulerian.polar import (MEMORY_ROWS, deinterleave, interleave, interleaved_rate, polar_diagnostics,
                                polar_rate_numpy, relabel, reference_map, rim_label, update_memory,
                                update_memory_numpy)
    from eulerian.results import make_measure
    from pde import PolarSymGrid

    params, regime = {"flat": (XI20, "current"), **MEMORY_PHYSICS}[physics]
    p = pack_parameters(params, 0.06, transport="muscl", wrinkle_regime=regime)
    s0 = np.ascontiguousarray(_state(seed=0).data)
    n = s0.shape[1]
    dr = 3.0 / n
    m0 = update_memory_numpy(s0, dr, p, np.zeros((MEMORY_ROWS, 2 * n)))
    x0, mx = relabel(s0, dr, m0)
    assert rim_label(mx) > 1.0 and np.allclose(x0[0], (np.arange(n) + 0.5) * dr)
    # the stretches (and so the density, the stress) of the state are kept; only the phase's distance changes
    before, after = polar_diagnostics(s0, dr, p, m0), polar_diagnostics(x0, dr, p, mx)
    for key in ("F_rr", "F_tt", "rho", "sigma_tt"):
        np.testing.assert_allclose(after[key], before[key], rtol=1e-12, atol=1e-12, err_msg=key)
    np.testing.assert_allclose(reference_map(x0, mx), s0[0], rtol=1e-12)
    measure = make_measure(PolarSymGrid(3.0, n), p, "polar")
    assert measure(x0, mx)["r_b"] == pytest.approx(measure(s0, m0)["r_b"], rel=1e-12)
    # the material moves on (a monotone map of the labels), q grows
    s1 = x0.copy()
    s1[0] = x0[0] * (1.0 + 0.03 * np.sin(np.linspace(0.0, 3.0, n)))
    s1[1] = x0[1] + 0.05
    m1 = update_memory_numpy(s1, dr, p, mx)
    np.testing.assert_allclose(update_memory(s1, dr, p, mx, np.empty_like(mx)), m1, rtol=1e-12, atol=1e-12)
    ref = polar_rate_numpy(s1, dr, p, mx)
    w = np.empty((4, n))
    y = interleave(s1, offset=rim_label(mx))
    fast = deinterleave(interleaved_rate(y, dr, p, w, w.copy(), np.empty_like(y), mx), n, rate=True)
    scale = np.max(np.abs(ref), axis=1, keepdims=True)
    assert np.max(np.abs(fast - ref) / scale) < 1e-10   # as the memory-free physics (see _check_rhs_agree)
    # the stored stretches are read: without them the rate differs
    plain = mx.copy()
    plain[7:9] = 0.0
    assert np.max(np.abs(polar_rate_numpy(s1, dr, p, plain) - ref) / scale) > 1e-3
    # a second relabelling composes: the stretches of s1 are kept through it
    x1, mxx = relabel(s1, dr, m1)
    a, b = polar_diagnostics(s1, dr, p, m1), polar_diagnostics(x1, dr, p, mxx)
    for key in ("F_rr", "F_tt", "rho"):
        np.testing.assert_allclose(b[key], a[key], rtol=1e-12, atol=1e-12, err_msg=key)


def test_layer_growth_numpy_and_numba_agree():
    """``layer_growth``: the growth law reads the nutrient's outer value in the diffuse layer
    (`eulerian.model.layer_nutrient`); the compiled rate against the numpy reference, before and after a
    relabelling, and the factor's ends (the cell's c deep inside, the rim's 1 on and outside the rim)."""
    from eulerian.model import PACK, layer_nutrient
    from eulerian.polar import (MEMORY_ROWS, deinterleave, interleave, interleaved_rate, polar_rate_numpy, relabel,
                                rim_label)

    assert layer_nutrient(0.3, -9.0) == pytest.approx(0.3, abs=1e-15) and layer_nutrient(0.3, 0.0) == 1.0
    assert layer_nutrient(0.3, 2.0) == 1.0
    # the inner profile U(s) ~ s - 0 inside, U(0) = -0.448 at the rim (beta*): 1 + (c - 1) s/U(s)
    assert layer_nutrient(0.0, -1.0) == pytest.approx(1.0 - 1.0 / 1.1179, abs=1e-3)
    s0 = np.ascontiguousarray(_state(seed=0).data)
    n = s0.shape[1]
    dr = 3.0 / n
    p = pack_parameters(XI20, 0.06, transport="muscl")
    zero = np.zeros((MEMORY_ROWS, 2 * n))
    x0, mx = relabel(s0, dr, zero)
    w = np.empty((4, n))
    for mode, (data, mem) in ((1.0, (s0, zero)), (1.0, (x0, mx)), (2.0, (s0, zero)), (2.0, (x0, mx))):
        p[PACK["layer_growth"]] = mode
        ref = polar_rate_numpy(data, dr, p, mem)
        y = interleave(data, offset=rim_label(mem))
        fast = deinterleave(interleaved_rate(y, dr, p, w, w.copy(), np.empty_like(y), mem), n, rate=True)
        scale = np.max(np.abs(ref), axis=1, keepdims=True)
        assert np.max(np.abs(fast - ref) / scale) < 1e-10
    q_off = polar_rate_numpy(s0, dr, pack_parameters(XI20, 0.06, transport="muscl"), zero)[1]
    assert np.max(np.abs(polar_rate_numpy(s0, dr, p, zero)[1] - q_off)) > 1e-3   # it changes the growth
    # mode 2: the ghost grows faster than k_g(1) outside (the colony's outer nutrient continued above 1)
    from eulerian.polar import polar_diagnostics

    dg = polar_diagnostics(s0, dr, p, zero)
    out = (s0[0] - 1.0) / np.gradient(s0[0], dr) > 0.2
    assert np.all(dg["k_g"][out] >= polar_diagnostics(s0, dr, pack_parameters(XI20, 0.06, transport="muscl"),
                                                      zero)["k_g"][out] - 1e-12)
