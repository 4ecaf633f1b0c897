"""Long checks of the Eulerian solver (``pytest -m slow``): full agreement, convergence, Cartesian.

Tolerances: the r_b bar 1e-3 is the acceptance bar of the default (measured 6.3e-4 at
dx = eps = 0.025); the interior profile bound 0.01 (relative to the profile maximum, on
0.2 <= r <= r_b - 0.4) is about twice the largest measured error (c: 4.4e-3). The upwind
ladder's tolerances come from its measured first-order error in (dx, eps) together.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import ModelParameters

pytestmark = pytest.mark.slow

XI20 = ModelParameters(friction=20.0)


def _profile_errors(eul, lag, cut, r0=0.0):
    out = {}
    for name in ("v", "c", "sigma_tt"):
        worst = 0.0
        for tau in (1.0, 2.0, float(eul["tau"][-1])):
            e, ll = eul.sel(tau=tau, method="nearest"), lag.sel(tau=tau, method="nearest")
            r = eul["r"].values
            inside = (r >= r0) & (r < float(ll["r_b"]) - cut)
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

    eul = solve(XI20, expected_radius=expected_radius(XI20, 3.0))  # defaults: tau 0 -> 3, dr = eps = 0.025
    assert eul.attrs["transport"] == "muscl"
    rb_l = reference["r_b"].interp(tau=eul["tau"]).values
    assert np.max(np.abs(eul["r_b"].values / rb_l - 1)) < 1e-3
    errs = _profile_errors(eul, reference, 0.4, r0=0.2)
    for name, err in errs.items():
        assert err < 0.01, (name, err)
    # the axis cells too (the sawtooth of the flux form there was 2.8e-2)
    assert _profile_errors(eul, reference, 0.4)["v"] < 0.01


def test_upwind_convergence_in_dx_and_eps_together(reference):
    """The earlier scheme, four rungs dx = 0.08 ... 0.01, eps = 2 dx: errors shrink, observed order ~1."""
    from eulerian import solve

    dxs = (0.08, 0.04, 0.02, 0.01)
    rb_err, prof = [], []
    for dx in dxs:
        eul = solve(XI20, tau_end=3.0, save_every=0.1, cells=int(round(5.6 / dx)), domain=5.6,
                    interface_width=2 * dx, transport="upwind", integrator="banded",
                    expected_radius=float(reference["r_b"][-1]))
        rb_l = reference["r_b"].interp(tau=eul["tau"]).values
        rb_err.append(np.max(np.abs(eul["r_b"].values / rb_l - 1)))
        prof.append(_profile_errors(eul, reference, 0.4))  # fixed interior region r < r_b - 0.4
    orders = [math.log(a / b) / math.log(2) for a, b in zip(rb_err[:-1], rb_err[1:])]
    assert all(b < a for a, b in zip(rb_err[:-1], rb_err[1:])), rb_err
    assert np.mean(orders) > 0.8, orders
    for name in ("v", "c", "sigma_tt"):
        e = [p[name] for p in prof]
        assert e[-1] < e[0] / 3, (name, e)


def _coarsen(u, k):
    m = u.size // k
    return u[: m * k].reshape(m, k).mean(axis=1)


@pytest.mark.parametrize("transport", ["muscl", "upwind"])
def test_observed_order_at_fixed_eps(transport):
    """Self-convergence of the interior profiles in dx at eps = 0.04 (dx = 0.04, 0.02, 0.01, tau 0 -> 3).

    Measured (benchmarks/eulerian_bench.py part ``order``): MUSCL 2.6 (R0), 2.05 (sigma_tt);
    upwind 0.97, 0.81. Bounds: > 1.8 for MUSCL, < 1.3 for upwind (first order).
    """
    from eulerian import solve

    runs = [solve(XI20, tau_end=3.0, save_every=1.0, cells=int(round(5.4 / dx)), domain=5.4, interface_width=0.04,
                  transport=transport, integrator="banded", expected_radius=4.0) for dx in (0.04, 0.02, 0.01)]
    r = runs[0]["r"].values
    for name in ("R0", "sigma_tt"):
        d = []
        for (a, ka), (b, kb) in (((runs[0], 1), (runs[1], 2)), ((runs[1], 2), (runs[2], 4))):
            worst = 0.0
            for j in (1, 2, 3):
                ua, ub = _coarsen(a[name].values[j], ka), _coarsen(b[name].values[j], kb)
                sel = (r >= 0.2) & (r < float(a["r_b"][j]) - 0.4)
                worst = max(worst, np.max(np.abs(ua - ub)[sel]) / np.nanmax(np.abs(ub)))
            d.append(worst)
        p = math.log2(d[0] / d[1])
        assert (p > 1.8) if transport == "muscl" else (p < 1.3), (name, d, p)


def test_cartesian_agrees_with_polar_and_stays_axisymmetric():
    """2D CartesianGrid (110 x 110, dx = 0.1, eps = 0.16; ~3-4 min) against the polar run at the same (dx, eps).

    Measured here: r_b differs by 0.74% at tau = 3, the spread of r_b over 8 rays is 1.1% of r_b
    (first-order upwinding is anisotropic on the square grid; at dx = 0.07 both shrink, see the
    benchmark), interior profiles along +x within 3.6% (c) and 1.2% (sigma_tt).
    """
    from comparisons.predict import expected_radius
    from eulerian import solve

    dx, domain = 0.1, 5.5
    eps = 1.6 * dx
    rb = expected_radius(XI20, 3.0)  # the domain check needs the radius (else the kinematic bound, 12)
    cart = solve(XI20, tau_end=3.0, save_every=0.25, grid="cartesian", cells=int(round(2 * domain / dx)),
                 domain=domain, interface_width=eps, expected_radius=rb)
    pol = solve(XI20, tau_end=3.0, save_every=0.25, cells=int(round(domain / dx)), domain=domain,
                interface_width=eps, transport=cart.attrs["transport"], expected_radius=rb)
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


def test_long_scene_reaches_tau_10_and_tracks_the_reference():
    """Issue 29 item 1: the polar grid on the long scene (xi = 20, tau 0-10), domain sized by the
    Lagrangian r_b(10), default cells (dr = eps = 0.03), the reference map relabelled (default
    threshold: once, at tau = 5.5).

    Measured (2-core VM, benchmarks/eulerian_long.py and the runs of docs/eulerian.md, "The long
    scene"): |r_b error| <= 7.9e-4 to tau 6, 2.04e-3 at 7, 5.60e-3 at 8, 2.04e-2 at 10 against 401
    Lagrangian nodes (155 s at load ~2), unchanged by the relabelling (the same numbers without it, to
    3 digits). The late error is the diffuse interface's, first order in eps there: -3.86e-2,
    -2.04e-2, -1.08e-2 at tau 10 for eps = 0.06, 0.03 (dr = 0.03) and 0.015 (dr = 0.015), so the
    0.5 % of the issue needs eps ~ 0.007 (the refinement is too slow for this suite: 1050 s for
    dr = eps = 0.015; it is the benchmark's). The bounds: the usual 0.5 % to tau 7 and, past it, the
    measured error with a third of headroom, so that a regression of the long run fails here; and the
    relabelling happens.
    """
    from eulerian import solve as esolve
    from lagrangian import solve as lsolve

    lag = lsolve(ModelParameters(), tau_end=10.0, save_every=0.5, nodes=401)
    eul = esolve(ModelParameters(), tau_end=10.0, save_every=0.5, expected_radius=float(lag.r_b[-1]))
    assert float(eul.tau[-1]) == pytest.approx(10.0)
    assert eul.attrs["stats_relabellings"] >= 1
    err = np.abs(eul.r_b.values - lag.r_b.values) / lag.r_b.values
    assert np.all(err[eul.tau.values <= 7.0] < 5e-3), err
    assert err[eul.tau.values == 8.0][0] < 7.5e-3, err
    assert err[-1] < 0.027, err


def test_long_scene_with_the_layer_growth_agrees_within_half_a_percent():
    """Issue 29 item 1, the 0.5 % at tau = 10: the long scene as above (default cells, relabelled) with
    ``layer_growth=True`` (the growth law reads the nutrient's outer value in the diffuse layer, and the
    ghost's growth continues the colony's, so that q has no kink at the rim; docs/eulerian.md, "The long
    scene"). Measured (2-core VM, load ~4-5, 215 s): r_b error +9.9e-4 at tau 3, -1.15e-3 at 8, -4.56e-3
    at 10 against 401 Lagrangian nodes, |error| <= 4.56e-3 throughout. The bound is the issue's 0.5 %,
    at every saved time (an honest bar: the error without the option is 2.0e-2 at 10).
    """
    from eulerian import solve as esolve
    from lagrangian import solve as lsolve

    lag = lsolve(ModelParameters(), tau_end=10.0, save_every=0.5, nodes=401)
    eul = esolve(ModelParameters(), tau_end=10.0, save_every=0.5, expected_radius=float(lag.r_b[-1]),
                 layer_growth=True)
    assert float(eul.tau[-1]) == pytest.approx(10.0)
    err = np.abs(eul.r_b.values - lag.r_b.values) / lag.r_b.values
    assert np.all(err < 5e-3), err
