"""The Eulerian (polar phase-field) solver against the Lagrangian solver on the same scene.

Cross-model checks of the physics beyond the flat incompressible law (docs/model.md
sections 3, 9, 10): the compressible law at the SI's agar values nu = 0.37 and 0.46,
wrinkling with each closure in the paper's scene (xi = 36, sigma_c = 9) and at low friction
(xi = 4, sigma_c = 2.08), the script closure's previous-step regime test, uniform growth, and
deformation-theory and von Mises plasticity (the two with a memory carried with the material). Both solvers
discretise the same equations in different frames (material nodes versus a fixed lab grid with a diffuse rim), so their
agreement is a test of both. The measured quantities are the radius r_b(tau) and, with
wrinkling, the boundaries of the stripe (wrinkled) and zigzag regions, both computed by
`comparisons.wrinkles.pattern_bounds` (the Eulerian run read in the material frame by
`eulerian.results.material_frame`).

Tolerances are the issue's: r_b within 0.5% (compressible, uniform growth; plasticity is
held to the same) and 1% (wrinkling), pattern boundaries within 2% of r_b. The default suite runs at dr = 0.04 (the
Eulerian error then is a fraction of the tolerance, measured in each test's comment); the
slow tests refine dr = 0.08 -> 0.04 -> 0.02 and check that the difference to a fine
Lagrangian reference shrinks at the Eulerian solver's order.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import ModelParameters

lagrangian = pytest.importorskip("lagrangian")
eulerian = pytest.importorskip("eulerian")

from comparisons.wrinkles import pattern_bounds  # noqa: E402
from eulerian.domain import required_domain  # noqa: E402
from eulerian.results import material_frame  # noqa: E402

SAVE = 0.25
#: the Lagrangian reference of the default suite: 401 nodes at rtol 3e-5 (pinned: the solver's own
#: default depends on the physics, and its wrinkled row, rtol 1e-3, is set for the wrinkled scene's 1e-2
#: target, not for a reference); its r_b differs from the slow tests' reference (1601 nodes, rtol 1e-7) by
#: 1.2e-4 (compressible, tau = 3), 1.4e-4 (xi = 36, tau = 6) and 6.8e-4 (uniform growth, tau = 3), a
#: seventh of the tightest tolerance
LAG_NODES = 401
LAG_RTOL = 3e-5


def lagrangian_run(params, tau_end, nodes=LAG_NODES, rtol=LAG_RTOL, **kw):
    return lagrangian.solve(params, tau_end=tau_end, save_every=SAVE, nodes=nodes, rtol=rtol, **kw)


def eulerian_run(params, tau_end, dr, radius, **kw):
    """Polar Eulerian run at spacing dr (eps: the solver's default cells per eps) on the smallest admitted domain."""
    cells = int(math.ceil(required_domain(params, tau_end, dr, radius) / dr)) + 1
    return eulerian.solve(params, tau_end=tau_end, save_every=SAVE, cells=cells, domain=cells * dr,
                          expected_radius=radius, **kw)


def radius_difference(eul, lag):
    """max over the saves of |r_b^E/r_b^L - 1| (same save times)."""
    np.testing.assert_allclose(eul.tau.values, lag.tau.values, atol=1e-9)
    return float(np.max(np.abs(eul.r_b.values / lag.r_b.values - 1.0)))


#: material nodes of the Eulerian run read in the material frame: uniform in R0, so fine enough that
#: the last interval (where r(R0) is steepest: at tau = 6 the outer 4% of the material spans half
#: the radius) is shorter in r than the Eulerian cells; 201 nodes made the zigzag boundary wrong by
#: up to 12% of r_b at xi = 4 (the margin interpolated over one long interval)
FRAME_NODES = 8001


def _material(ds):
    """A result in the Lagrangian (material) layout: Lagrangian as it is, Eulerian via `material_frame`."""
    return ds if "R0" in ds.dims else material_frame(ds, nodes=FRAME_NODES)


def bounds_difference(eul, lag, sigma_c):
    """max over saves and boundaries of |b^E - b^L|/r_b^L (stripe and zigzag inner/outer edges).

    A boundary present in one run and absent in the other at the same save counts as the
    whole radius (a failure), except within one save of its appearance (the two solvers may
    cross the onset on either side of a save).
    """
    be = pattern_bounds(_material(eul), sigma_c)
    bl = pattern_bounds(lag, sigma_c)
    rb = lag.r_b.values
    worst = 0.0
    for key in ("wrinkled_inner", "wrinkled_outer", "zigzag_inner", "zigzag_outer"):
        e, l = be[key], bl[key]
        both = np.isfinite(e) & np.isfinite(l)
        one = np.isfinite(e) ^ np.isfinite(l)
        first = np.flatnonzero(np.isfinite(e) | np.isfinite(l))
        if first.size:
            one[first[0]:first[0] + 2] = False   # onset within one save
        if one.any():
            return 1.0
        if both.any():
            worst = max(worst, float(np.max(np.abs(e[both] - l[both]) / rb[both])))
    return worst


def observed_order(errors, spacings):
    """Least-squares slope of log(error) against log(spacing)."""
    return float(np.polyfit(np.log(spacings), np.log(errors), 1)[0])


# ------------------------------------------------------------------ default suite (coarse)
DR = 0.04
COMPRESSIBLE = [0.37, 0.46]   # the SI's nu for 0.6% and 1.5% agar
#: (xi, sigma_c, closure, tau_end of the default test). At xi = 4 the default test stops at tau = 4:
#: the whole run to tau = 6 costs 2.5-4x the run to tau = 4 (1.6 s vs 3.9-6.9 s CPU at dr = 0.04,
#: measured under load); the slow tests run every scene to tau = 6.
WRINKLING = [(36.0, 9.0, "script", 6.0), (36.0, 9.0, "si", 6.0), (4.0, 2.08, "script", 4.0),
             (4.0, 2.08, "si", 4.0)]


@pytest.mark.parametrize("nu", COMPRESSIBLE)
def test_compressible_radius_agrees(nu):
    p = ModelParameters(poisson_ratio=nu)
    lag = lagrangian_run(p, 3.0)
    eul = eulerian_run(p, 3.0, DR, float(lag.r_b[-1]))
    # issue: r_b within 0.5% to tau = 3 (measured 0.17% at nu = 0.37 and at 0.46, dr = 0.04)
    assert radius_difference(eul, lag) < 0.005


def test_uniform_growth_radius_agrees():
    p = ModelParameters(uniform_growth=True)
    lag = lagrangian_run(p, 3.0)
    eul = eulerian_run(p, 3.0, DR, float(lag.r_b[-1]))
    # issue: r_b within 0.5% (measured 0.16% to tau = 3 at dr = 0.04)
    assert radius_difference(eul, lag) < 0.005


def test_deformation_plasticity_radius_agrees():
    """Beyond the issue: deformation theory at the SI's sigma_Y0 = 0.2, n = 2, held to the flat laws' 0.5%."""
    p = ModelParameters(plasticity="deformation", yield_stress=0.2)
    lag = lagrangian_run(p, 3.0)
    eul = eulerian_run(p, 3.0, DR, float(lag.r_b[-1]))
    # measured 0.31% to tau = 3 at dr = 0.04
    assert radius_difference(eul, lag) < 0.005


VON_MISES = ModelParameters(plasticity="von-mises", yield_stress=0.2)   # the SI's sigma_Y0 = 0.2, G' = 0.1
#: the paper's scene with the published script's regime test on the previous step
PREVIOUS = (ModelParameters(friction=36.0, critical_stress=9.0, closure="script"), 9.0)


def test_von_mises_plasticity_radius_agrees():
    """Von Mises (history carried with the material) at the SI's sigma_Y0 = 0.2, G' = 0.1, held to 0.5%."""
    lag = lagrangian_run(VON_MISES, 3.0)
    eul = eulerian_run(VON_MISES, 3.0, DR, float(lag.r_b[-1]))
    assert float(eul.plastic_strain.max()) > 1.0 and float(lag.plastic_strain.max()) > 1.0   # both yield
    # issue: r_b within 0.5% to tau = 3 (measured 0.486% at dr = 0.04, against
    # the fine reference's 0.487%: a margin of 3%, the interface's part of the error, which converges at
    # order 2, see the slow test; CPU ~0.45 s Eulerian warm, ~1.6 s with the Lagrangian, loaded machine)
    assert radius_difference(eul, lag) < 0.005


@pytest.mark.slow  # 3.5 s (2-core VM, warm): the default suite keeps one wrinkling row per closure below
def test_previous_regime_radius_and_pattern_agree():
    """The script closure's regime test on the previous accepted step, in both solvers (xi = 36, sigma_c = 9)."""
    p, sigma_c = PREVIOUS
    lag = lagrangian_run(p, 6.0, wrinkle_regime="previous")
    eul = eulerian_run(p, 6.0, DR, float(lag.r_b[-1]), wrinkle_regime="previous")
    assert eul.attrs["wrinkle_regime"] == "previous"
    assert np.isfinite(pattern_bounds(lag)["zigzag_outer"]).any()
    # issue: r_b within 1% to tau = 6, boundaries within 2% of r_b; measured at dr = 0.04: r_b 0.21%,
    # boundaries 1.4% (as the current-regime row: the two regimes differ by 1.8e-4 in the Lagrangian r_b).
    # CPU ~3.1-3.2 s Eulerian, 0.45 s Lagrangian (warm, loaded machine), against 2.9-3.1 s and 0.36 s for the
    # current-regime row measured side by side: the cost is the scene's (8092 vs 8089 rhs calls, 851 vs
    # 813 Jacobians), not the memory's (the refresh takes 0.18 s of it). A coarser dr would leave the
    # boundaries at ~2%, and the current-regime Lagrangian run cannot stand in for this one (its r_b
    # differs by 1.8e-4), so this row stays at the current rows' dr
    assert radius_difference(eul, lag) < 0.01
    assert bounds_difference(eul, lag, sigma_c) < 0.02


#: the default suite runs one row per closure and one per scene (xi = 36 with the script closure, xi = 4 with
#: the SI's); the other two rows are slow-only, as are the convergence checks of all four below (the suite's
#: time bar: each default row costs 2-5 s of CPU)
_DEFAULT_ROWS = {(36.0, "script"), (4.0, "si")}


@pytest.mark.parametrize("xi, sigma_c, closure, tau_end", [
    w if (w[0], w[2]) in _DEFAULT_ROWS else pytest.param(*w, marks=pytest.mark.slow) for w in WRINKLING])
def test_wrinkling_radius_and_pattern_agree(xi, sigma_c, closure, tau_end):
    p = ModelParameters(friction=xi, critical_stress=sigma_c, closure=closure)
    lag = lagrangian_run(p, tau_end)
    eul = eulerian_run(p, tau_end, DR, float(lag.r_b[-1]))
    assert np.isfinite(pattern_bounds(lag)["zigzag_outer"]).any()   # the scene does wrinkle, in both regimes
    # issue: r_b within 1% to tau = 6, stripe and zigzag boundaries within 2% of r_b. Measured at
    # dr = 0.04: r_b 0.22% / 0.87% (xi = 36, script / si, tau = 6), 0.07% / 0.27% (xi = 4, tau = 4);
    # boundaries 1.5% / 1.5% (xi = 36), 0.4% / 0.4% (xi = 4)
    assert radius_difference(eul, lag) < 0.01
    assert bounds_difference(eul, lag, sigma_c) < 0.02


# ------------------------------------------------------------------ slow: convergence
LADDER = (0.08, 0.04, 0.02)


def _ladder(p, tau_end, **kw):
    """The fine Lagrangian reference (1601 nodes, rtol 1e-7) and the Eulerian runs at each dr of LADDER."""
    ref = lagrangian_run(p, tau_end, nodes=1601, rtol=1e-7, **kw)
    R = float(ref.r_b[-1])
    return ref, [eulerian_run(p, tau_end, h, R, **kw) for h in LADDER]


def _shrinks(err, order):
    """Each refinement reduces the difference, and the fitted order is at least `order`."""
    assert all(b < a for a, b in zip(err, err[1:])), err
    assert observed_order(err, LADDER) > order, err


@pytest.mark.slow
@pytest.mark.parametrize("nu", COMPRESSIBLE)
def test_compressible_difference_shrinks_at_the_solver_order(nu):
    ref, runs = _ladder(ModelParameters(poisson_ratio=nu), 3.0)
    err = [radius_difference(e, ref) for e in runs]
    assert err[-1] < 0.005
    # second order (MUSCL transport, central stresses): measured 7.0e-3, 1.8e-3, 4.6e-4 (order 1.96)
    # at nu = 0.37 and 5.8e-3, 1.7e-3, 4.3e-4 (1.89) at 0.46
    _shrinks(err, 1.5)


@pytest.mark.slow
def test_uniform_growth_difference_shrinks_at_the_solver_order():
    ref, runs = _ladder(ModelParameters(uniform_growth=True), 3.0)
    err = [radius_difference(e, ref) for e in runs]
    assert err[-1] < 0.005
    # second order: measured 5.4e-3, 1.6e-3, 4.2e-4 (order 1.85)
    _shrinks(err, 1.5)


@pytest.mark.slow
def test_deformation_plasticity_difference_shrinks_at_the_solver_order():
    ref, runs = _ladder(ModelParameters(plasticity="deformation", yield_stress=0.2), 3.0)
    err = [radius_difference(e, ref) for e in runs]
    assert err[-1] < 0.005
    # second order: measured 1.2e-2, 3.1e-3, 7.6e-4 (order 2.0)
    _shrinks(err, 1.5)


@pytest.mark.slow
@pytest.mark.parametrize("xi, sigma_c, closure", [w[:3] for w in WRINKLING])
def test_wrinkling_difference_shrinks_at_the_solver_order(xi, sigma_c, closure):
    ref, runs = _ladder(ModelParameters(friction=xi, critical_stress=sigma_c, closure=closure), 6.0)
    err = [radius_difference(e, ref) for e in runs]
    bnd = [bounds_difference(e, ref, sigma_c) for e in runs]
    assert err[-1] < 0.01 and bnd[-1] < 0.02
    # Below the flat runs' order 2: the closure's stress is kinked at the regime boundaries and
    # the friction factor q jumps at the diffuse rim (an O(eps) = O(dr) effect, larger for the SI
    # closure, whose q - 1 is gamma^2/2 times the script's). Measured (dr = 0.08, 0.04, 0.02), r_b
    # and boundaries:
    #   xi = 36 script: 7.1e-3, 2.2e-3, 7.0e-4 (1.67);  4.9e-2, 1.5e-2, 3.6e-3 (1.89)
    #   xi = 36 si:     1.9e-2, 8.5e-3, 3.8e-3 (1.14);  4.9e-2, 1.5e-2, 5.0e-3 (1.65)
    #   xi = 4 script:  2.6e-3, 9.0e-4, 4.2e-4 (1.31);  1.2e-2, 4.6e-3, 1.9e-3 (1.36)
    #   xi = 4 si:      1.3e-2, 6.7e-3, 3.3e-3 (1.00);  1.3e-2, 6.7e-3, 3.9e-3 (0.87)
    # First order is required, less 20% for a three-run ladder that is not yet asymptotic.
    _shrinks(err, 0.8)
    _shrinks(bnd, 0.8)


@pytest.mark.slow
def test_von_mises_difference_shrinks():
    ref, runs = _ladder(VON_MISES, 3.0)
    err = [radius_difference(e, ref) for e in runs]
    assert err[-1] < 0.005
    # second order: measured 1.37e-2, 4.87e-3, 1.16e-3 (order 1.78; 1.5 and 2.07 pairwise; 2.0e-4 at dr = 0.01);
    # at eps = 0.04 the difference is 4.87e-3, 4.90e-3, 4.93e-3 for dr = 0.04, 0.02, 0.01 (the interface's
    # part, as for the flat laws). With the history looked up linearly in the labels it was 1.38e-2,
    # 5.8e-3, 2.28e-3 (order 1.3): the re-sampling at every refresh diffused the history at first order
    # in dr (see `eulerian.polar`, "History"). Required as the flat-law rows
    _shrinks(err, 1.5)


@pytest.mark.slow
def test_previous_regime_difference_shrinks():
    p, sigma_c = PREVIOUS
    ref, runs = _ladder(p, 6.0, wrinkle_regime="previous")
    err = [radius_difference(e, ref) for e in runs]
    bnd = [bounds_difference(e, ref, sigma_c) for e in runs]
    assert err[-1] < 0.01 and bnd[-1] < 0.02
    # measured (dr = 0.08, 0.04, 0.02): r_b 7.1e-3, 2.2e-3, 7.0e-4 (order 1.67), boundaries 4.9e-2,
    # 1.5e-2, 3.8e-3 (1.85), as the current-regime row; required as there
    _shrinks(err, 0.8)
    _shrinks(bnd, 0.8)
