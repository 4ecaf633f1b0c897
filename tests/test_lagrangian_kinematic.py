"""Kinematic (friction-free) mode of the Lagrangian solver (docs/model.md section 4; model A of docs/model.md section 5)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from chemomech import GrowthLaw, ModelParameters, monod, reduced_model_parameters
from lagrangian import solve


def _p1_area(R, L):
    """int_0^{R_i} L R dR for L linear on each element, by the closed form (independent of the solver)."""
    a, b = R[:-1], R[1:]
    h = b - a
    La, Lb = L[..., :-1], L[..., 1:]
    elem = La * (b**2 - a**2) / 2 + (Lb - La) / h * ((b**3 - a**3) / 3 - a * (b**2 - a**2) / 2)
    out = np.zeros(L.shape)
    out[..., 1:] = np.cumsum(elem, axis=-1)
    return out


@pytest.fixture(scope="module")
def model_a():
    return solve(reduced_model_parameters(), kinematic=True, growth_law=GrowthLaw.areal(0.5), tau_end=2.0,
                 save_every=0.05, nodes=121, rtol=1e-6)


def test_area_law_exact_at_nodes(model_a):
    R = model_a.R0.values
    lam = model_a.growth_stretch.values
    r = model_a.r.values
    np.testing.assert_allclose(r**2 / 2, _p1_area(R, lam**2), rtol=1e-12, atol=1e-14)


def test_velocity_is_time_derivative_of_position(model_a):
    """v from the areal growth flux equals d r/d tau of the saved r (central differences, O(dt^2))."""
    r = model_a.r.values
    v = model_a.v.values
    dt = float(model_a.tau[1] - model_a.tau[0])
    drdt = (r[2:] - r[:-2]) / (2 * dt)
    err = np.abs(drdt - v[1:-1]).max() / np.abs(v).max()
    assert err < 1e-3  # central differences: dt^2 |r'''|/6 ~ 4e-4 relative here


def test_area_bookkeeping_matches_integrated_growth(model_a):
    """pi r_b^2 grows at the integrated areal rate: d(r_b^2/2)/dtau = int k_a lambda^2 R0 dR0."""
    law = GrowthLaw.areal(0.5)
    tau = model_a.tau.values
    R = model_a.R0.values
    ka = law.areal_rate(model_a.c.values)
    rate = _p1_area(R, ka * model_a.growth_stretch.values**2)[:, -1]
    area = model_a.r_b.values**2 / 2
    integrated = area[0] + np.concatenate([[0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(tau))])
    np.testing.assert_allclose(area, integrated, rtol=2e-4)  # trapezoid in time, dt = 0.05


def test_nutrient_boundary_and_range(model_a):
    c = model_a.c.values
    assert np.all(c[:, -1] == 1.0)
    assert c.min() >= -1e-8 and c.max() <= 1.0 + 1e-12
    assert abs(model_a.r_b.values[0] - 1.0) < 1e-14 and np.all(np.diff(model_a.r_b.values) > 0)


def test_uniform_growth_is_exponential():
    ds = solve(ModelParameters(uniform_growth=True), kinematic=True, tau_end=1.0, save_every=0.5, nodes=11,
               rtol=1e-8)
    # global error of a second-order method under local error control: ~1e-6 at rtol = 1e-8
    np.testing.assert_allclose(ds.r.values, ds.R0.values[None] * np.exp(ds.tau.values)[:, None], rtol=1e-5)


def _current_frame_model_a(tau_end, n=100):
    """Model A written independently in the scaled current coordinate x = r/r_b (finite differences)."""
    D, Q0, K = 2 / 3, 2.0, 0.5
    x = np.linspace(0, 1, n)
    h = x[1]
    xf = 0.5 * (x[1:] + x[:-1])

    def rhs(t, y):
        c = np.append(y[:-1], 1.0)
        rb = y[-1]
        growth = np.trapezoid(2 * monod(c, K) * x, x)
        lap = np.zeros(n)
        fl = xf * np.diff(c) / h
        lap[1:-1] = (fl[1:] - fl[:-1]) / (h * x[1:-1])
        lap[0] = 4 * (c[1] - c[0]) / h**2
        adv = np.zeros(n)
        adv[1:-1] = x[1:-1] * (c[2:] - c[:-2]) / (2 * h)
        dc = D / rb**2 * lap - Q0 * monod(c, K) + growth * adv
        return np.append(dc[:-1], rb * growth)

    sol = solve_ivp(rhs, (0, tau_end), np.ones(n), method="BDF", rtol=1e-7, atol=1e-9)
    return sol.y[-1, -1]


def test_model_a_matches_current_frame_solver(model_a):
    """Material-frame P1 and current-frame finite differences agree on r_b(2) (both second order)."""
    ref = _current_frame_model_a(2.0)
    assert abs(float(model_a.r_b.sel(tau=2.0)) / ref - 1) < 2e-4
