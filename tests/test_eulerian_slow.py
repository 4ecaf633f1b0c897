"""Long checks of the Eulerian solver (``pytest -m slow``): full agreement, convergence, Cartesian.

Tolerances of the profile comparisons come from the measured first-order
error in (dx, eps) together: the interior errors at the default eps = 0.04
are about 0.3 eps (v), 0.3 eps (c) and 0.3 eps (sigma_tt) relative to the
profile maximum, so the bound eps (relative) leaves a factor 3.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import ModelParameters

pytestmark = pytest.mark.slow

XI20 = ModelParameters(friction=20.0)


def _profile_errors(eul, lag, cut):
    out = {}
    for name in ("v", "c", "sigma_tt"):
        worst = 0.0
        for tau in (1.0, 2.0, float(eul["tau"][-1])):
            e, ll = eul.sel(tau=tau, method="nearest"), lag.sel(tau=tau, method="nearest")
            r = eul["r"].values
            inside = r < float(ll["r_b"]) - cut
            ref = np.interp(r[inside], ll["r"].values, ll[name].values)
            worst = max(worst, float(np.max(np.abs(e[name].values[inside] - ref)) / np.max(np.abs(ref))))
        out[name] = worst
    return out


@pytest.fixture(scope="module")
def reference():
    lagrangian = pytest.importorskip("lagrangian")
    return lagrangian.solve(XI20, tau_end=3.0, save_every=0.1, nodes=801)


def test_default_run_agrees_with_lagrangian(reference):
    from eulerian import solve

    from comparisons.predict import expected_radius

    eul = solve(XI20, expected_radius=expected_radius(XI20, 3.0))  # defaults: tau 0 -> 3, dr = 0.02, eps = 0.04
    eps = eul.attrs["interface_width"]
    rb_l = reference["r_b"].interp(tau=eul["tau"]).values
    assert np.max(np.abs(eul["r_b"].values / rb_l - 1)) < 0.01
    errs = _profile_errors(eul, reference, 4 * eps)
    for name, err in errs.items():
        assert err < eps, (name, err)


def test_convergence_in_dx_and_eps_together(reference):
    """Four rungs dx = 0.08 ... 0.01, eps = 2 dx: errors shrink, observed order ~1 (first-order upwind)."""
    from eulerian import solve

    dxs = (0.08, 0.04, 0.02, 0.01)
    rb_err, prof = [], []
    for dx in dxs:
        eul = solve(XI20, tau_end=3.0, save_every=0.1, cells=int(round(5.6 / dx)), domain=5.6,
                    interface_width=2 * dx)
        rb_l = reference["r_b"].interp(tau=eul["tau"]).values
        rb_err.append(np.max(np.abs(eul["r_b"].values / rb_l - 1)))
        prof.append(_profile_errors(eul, reference, 0.4))  # fixed interior region r < r_b - 0.4
    orders = [math.log(a / b) / math.log(2) for a, b in zip(rb_err[:-1], rb_err[1:])]
    assert all(b < a for a, b in zip(rb_err[:-1], rb_err[1:])), rb_err
    assert np.mean(orders) > 0.8, orders
    for name in ("v", "c", "sigma_tt"):
        e = [p[name] for p in prof]
        assert e[-1] < e[0] / 3, (name, e)


def test_cartesian_agrees_with_polar_and_stays_axisymmetric():
    """2D CartesianGrid (110 x 110, dx = 0.1, eps = 0.16; ~3-4 min) against the polar run at the same (dx, eps).

    Measured here: r_b differs by 0.74% at tau = 3, the spread of r_b over 8 rays is 1.1% of r_b
    (first-order upwinding is anisotropic on the square grid; at dx = 0.07 both shrink, see the
    benchmark), interior profiles along +x within 3.6% (c) and 1.2% (sigma_tt).
    """
    from eulerian import solve

    dx, domain = 0.1, 5.5
    eps = 1.6 * dx
    cart = solve(XI20, tau_end=3.0, save_every=0.25, grid="cartesian", cells=int(round(2 * domain / dx)),
                 domain=domain, interface_width=eps)
    pol = solve(XI20, tau_end=3.0, save_every=0.25, cells=int(round(domain / dx)), domain=domain,
                interface_width=eps)
    assert np.max(np.abs(cart["r_b"].values / pol["r_b"].values - 1)) < 0.01
    assert np.max(cart["r_b_spread"].values / cart["r_b"].values) < 0.015
    assert np.max(cart["r_b_spread"].values[:5] / cart["r_b"].values[:5]) < 0.002  # tau <= 1
    last_c, last_p = cart.isel(tau=-1), pol.isel(tau=-1)
    x = cart["x"].values
    row = last_c.interp(y=0.0)
    sel = (x > 0.2) & (x < float(last_p["r_b"]) - 4 * eps)
    for name, tol in (("c", 0.05), ("sigma_tt", 0.03)):
        ref = np.interp(x[sel], pol["r"].values, last_p[name].values)
        assert np.max(np.abs(row[name].values[sel] - ref)) < tol * np.max(np.abs(ref)), name
