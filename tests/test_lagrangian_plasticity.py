"""The Lagrangian solver with the elasto-plastic laws (docs/model.md section 10): the elastic limit,
the Jacobian, the observed orders in space and time of both laws, and the two SI VII claims.

Measured orders (xi = 4, sigma_Y0 = 0.2, tau = 2-3): deformation theory 2 in space and time; von
Mises 2 in space and 1 in time: its history is frozen during a step and returned after it
(backward Euler for the flow rule), which is the splitting error, first order in dtau.
"""

import numpy as np
import pytest

from chemomech import ModelParameters, ParameterError
from lagrangian import solve
from lagrangian.mesh import graded_mesh
from test_lagrangian import _slope  # the tests folder is on the path (pytest rootdir), as below
from lagrangian.model import ForceBalanceModel

XI = 4.0
DEF = ModelParameters(friction=XI, plasticity="deformation", yield_stress=0.2, hardening_exponent=2.0)
VM = ModelParameters(friction=XI, plasticity="von-mises", yield_stress=0.2, plastic_modulus=0.1)


def _q(ds):
    """r_b, sigma_tt at the centre and the R0-weighted L2 norm of sigma_tt (rim node left out)."""
    s, R = ds.sigma_tt.values[-1, :-1], ds.R0.values[:-1]
    return np.array([float(ds.r_b[-1]), float(ds.sigma_tt[-1, 0]), np.sqrt(np.trapezoid(s**2 * R, R))])


@pytest.mark.parametrize("law", ["deformation", "von-mises"])
def test_infinite_yield_stress_is_the_elastic_run(law):
    el = solve(ModelParameters(friction=XI), tau_end=2.0, save_every=0.5, nodes=31)
    pl = solve(ModelParameters(friction=XI, plasticity=law), tau_end=2.0, save_every=0.5, nodes=31)
    for name in ("r", "v", "c", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt"):
        np.testing.assert_allclose(pl[name].values, el[name].values, rtol=1e-12, atol=1e-12, err_msg=name)
    assert float(np.abs(pl.plastic_strain).max()) == 0.0


@pytest.mark.parametrize("params", [DEF, VM], ids=["deformation", "von-mises"])
def test_jacobian_matches_finite_differences(params):
    from test_lagrangian import _compare_jacobian

    ds = solve(params, tau_end=1.0, save_every=1.0, nodes=12, grading=5.0)
    model = ForceBalanceModel(graded_mesh(12, 5.0), params, params.growth_law())
    y = np.empty(model.n)
    y[0::3], y[1::3], y[2::3] = (ds[k].values[-1] for k in ("r", "growth_stretch", "c"))
    if model.history is not None:   # a yielded history, and a state a little further along the path
        y0 = y.copy()
        y0[0::3] *= 0.999
        model.update_history(y0)
    _compare_jacobian(model, y, rel=1e-4)


@pytest.mark.parametrize("params", [DEF, VM], ids=["deformation", "von-mises"])
def test_space_convergence_order_is_two(params):
    """Successive differences over N - 1 = 25, 50, 100, 200 elements at tau = 2.

    Von Mises: r_b and the L2 norm of sigma_tt converge at order 2; the centre value only at
    ~1 (measured 0.9-1.1): the history has kinks where the yield and unloading fronts passed,
    and the nodal value interpolates it across them.
    """
    # rtol 1e-6: the time error stays below the spatial differences; the slopes measured at rtol 1e-6 are
    # those at 1e-7 to 0.011 (deformation 2.064, 1.962, 1.953 vs 2.062, 1.962, 1.953; von Mises 2.101,
    # 0.893, 1.992 vs 2.090, 0.896, 1.992), at 30-45% of the CPU
    q = np.array([_q(solve(params, nodes=n, rtol=1e-6, tau_end=2.0, save_every=2.0)) for n in (26, 51, 101, 201)])
    d = np.abs(np.diff(q, axis=0))
    h = 1.0 / np.array([25, 50, 100])
    for k, name in enumerate(("r_b", "sigma_tt(0)", "|sigma_tt|_2")):
        if params.plasticity == "von-mises" and k == 1:
            assert 0.7 < _slope(h, d[:, k]) < 1.5, (name, _slope(h, d[:, k]), d[:, k])
            continue
        assert abs(_slope(h, d[:, k]) - 2.0) < 0.3, (name, _slope(h, d[:, k]), d[:, k])


def test_time_convergence_order_deformation_theory_is_two():
    """Fixed steps 0.04 ... 0.005 to tau = 3 on 26 nodes: r_b and sigma_tt(0) at order 2.

    The time error does not depend on the grid here: measured slopes 2.18 and 1.93 at 26 nodes,
    2.22 and 1.94 at 51 (successive differences within 4% of each other), at 60% of the CPU."""
    steps = (0.04, 0.02, 0.01, 0.005)
    runs = [solve(DEF, nodes=26, fixed_step=dt, tau_end=3.0, save_every=3.0, rtol=1e-7) for dt in steps]
    d = np.abs(np.diff(np.array([_q(ds) for ds in runs]), axis=0))
    for k in range(2):
        assert abs(_slope(np.array(steps[:-1]), d[:, k]) - 2.0) < 0.3, d[:, k]


def _vm_time(ds):
    return np.array([float(ds.sigma_tt[-1, 0]), float(ds.plastic_strain[-1, 0]), float(ds.sigma_tt[-1, 20])])


def test_time_convergence_order_von_mises_is_one():
    """The splitting error: history frozen during a step, returned after it (backward-Euler flow rule).

    Fixed steps 0.04 ... 0.005 to tau = 2 (41 nodes): sigma_tt and eps_bar_p at the centre and
    sigma_tt at mid-radius converge at order 1 (measured 1.0-1.1), not 2; r_b's differences
    are ~1e-5, at the Newton tolerance. The error at dtau = 0.005 is ~2e-5 in sigma_tt(0).
    """
    steps = (0.04, 0.02, 0.01, 0.005)
    runs = [solve(VM, nodes=41, fixed_step=dt, tau_end=2.0, save_every=2.0, rtol=1e-7) for dt in steps]
    d = np.abs(np.diff(np.array([_vm_time(ds) for ds in runs]), axis=0))
    for k in range(3):
        assert 0.8 < _slope(np.array(steps[:-1]), d[:, k]) < 1.4, d[:, k]


@pytest.mark.slow
def test_time_error_von_mises_against_a_fine_step():
    """Errors against dtau = 0.00125 (the same measure as above, without successive differences)."""
    steps = (0.04, 0.02, 0.01, 0.005, 0.00125)
    q = np.array([_vm_time(solve(VM, nodes=41, fixed_step=dt, tau_end=2.0, save_every=2.0, rtol=1e-7))
                  for dt in steps])
    e = np.abs(q[:-1] - q[-1])
    for k in range(3):
        assert 0.8 < _slope(np.array(steps[:-1]), e[:, k]) < 1.5, e[:, k]


def test_growth_stops_at_growth_until():
    base = solve(ModelParameters(friction=XI), tau_end=1.0, save_every=0.1, nodes=21)
    ds = solve(ModelParameters(friction=XI, growth_until=0.5), tau_end=1.0, save_every=0.1, nodes=21)
    lam = ds.growth_stretch.values
    k = int(np.argmin(np.abs(ds.tau.values - 0.5)))
    np.testing.assert_allclose(ds.r.values[: k + 1], base.r.values[: k + 1], rtol=1e-6)
    np.testing.assert_array_equal(lam[k:], np.broadcast_to(lam[k], lam[k:].shape))
    assert np.all(lam[k] > 1.0)


@pytest.fixture(scope="module")
def s14_runs():
    from comparisons.figures.s14 import run_rows

    return run_rows(nodes=31, save_every=0.5)


def test_yielded_film_moves_like_an_elastic_film_with_a_larger_friction(s14_runs):
    """SI VII: B-D similar kinematics; the plastic stresses are much smaller than the elastic ones.

    Measured (31 nodes): best elastic xi' for von Mises (C) ~35 (RMS r_b misfit ~1.8 %), for
    deformation theory (B) ~54 (~4.5 %); the SI's xi G_b/G'_tangent = 44 for C; xi = 4 misses by > 30 %.
    """
    from comparisons.figures.s14 import effective_friction_grid, peak_hoop, rb_misfit

    fits = effective_friction_grid({k: s14_runs[k] for k in ("B", "C")}, nodes=31)
    assert 20 < fits["C"]["xi"] < 50 and fits["C"]["misfit"] < 0.03
    assert 30 < fits["B"]["xi"] < 80 and fits["B"]["misfit"] < 0.06
    for k in ("B", "C"):
        assert rb_misfit(s14_runs["A"], s14_runs[k]) > 10 * fits[k]["misfit"]
        assert rb_misfit(s14_runs["D"], s14_runs[k]) < 0.12                      # row D (xi = 30)
        for tau in (3.0, 4.5, 6.0):
            assert peak_hoop(s14_runs[k], tau) < 0.3 * peak_hoop(s14_runs["A"], tau)


def test_with_von_mises_the_stresses_fall_when_growth_stops_while_the_deformation_stays():
    """SI VII (data not shown there): growth off at tau = 3 (30 h), watched for 5 h.

    Measured at the 31 nodes run here: von Mises mean |sigma_tt| falls by 65 % while r_b moves
    2.3 %; the elastic film (xi = 4) loses 22 % of its stress and moves 6.9 % (at 51 nodes: ~75 %,
    2.3 %, 23 %, 6.9 %).
    """
    out = {}
    for name, kw in (("elastic", {}), ("von-mises", dict(plasticity="von-mises", yield_stress=0.2))):
        ds = solve(ModelParameters(friction=XI, growth_until=3.0, **kw), tau_end=3.5, save_every=0.5, nodes=31)
        s0, s1 = (float(np.abs(ds.sigma_tt.sel(tau=t).values).mean()) for t in (3.0, 3.5))
        r0, r1 = (float(ds.r_b.sel(tau=t)) for t in (3.0, 3.5))
        out[name] = (1 - s1 / s0, r1 / r0 - 1)
    drop, moved = out["von-mises"]
    assert drop > 0.6 and moved < 0.03
    assert out["elastic"][0] < 0.4 and out["elastic"][1] > 2 * moved
