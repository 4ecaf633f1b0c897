"""The paper's analysis of expansion stages I and II (SI section III), as measured exponents.

Both stages are analysed for uniform growth (k_g = 1), as in the SI.

Stage I (tau << 1, SI Eq. StageI): xi u_tau = 4 u'' near the edge with
2u' + u = 3 tau at R0 = 1, so u = xi^{-1/2} tau^{3/2} g((1 - R0)(xi/tau)^{1/2}) with
8 g'' + x g' - 3 g = 0, g'(0) = -3/2, g(inf) = 0, i.e. g(x) = 24 i^3erfc(x/4)
(i^n erfc the repeated integrals of erfc: 8g'' + xg' - 3g = 0 is their equation for
n = 3 with z = x/4, and g'(0) = -24/16 i^2erfc(0) = -3/2).

Stage II (tau >> 1): r_b ~ xi^{-1/8} e^{3 tau/4}, gamma(0) ~ xi^{1/4} e^{tau/2},
sigma(0) ~ xi^{1/2} e^{tau}, sigma_tt(edge) ~ xi^{1/8} e^{tau/4}.
"""

import numpy as np
import pytest
from scipy.special import erfc

from chemomech import ModelParameters
from lagrangian import solve


def _i3erfc(z):
    im1 = 2 / np.sqrt(np.pi) * np.exp(-z * z)
    i0 = erfc(z)
    i1 = -z * i0 + 0.5 * im1
    i2 = -(z / 2) * i1 + 0.25 * i0
    return -(z / 3) * i2 + i1 / 6


def g_stage1(x):
    """Self-similar stage-I displacement profile g(x) = 24 i^3erfc(x/4) (SI Eq. gFunc)."""
    return 24 * _i3erfc(np.asarray(x) / 4)


def _uniform(xi, **kw):
    return solve(ModelParameters(uniform_growth=True, friction=xi), **kw)


# ----------------------------------------------------------------------------- stage I
@pytest.fixture(scope="module")
def stage1_runs():
    return {xi: _uniform(xi, tau_end=0.3, save_every=0.05, nodes=101, grading=10, rtol=1e-6)
            for xi in (50, 100, 150)}


def _collapsed(ds, xi, tau, xb):
    d = ds.sel(tau=tau, method="nearest")
    R = ds.R0.values
    x = (1 - R) * np.sqrt(xi / tau)
    G = np.sqrt(xi) * tau**-1.5 * (d.r.values - R)
    return np.interp(xb, x[::-1], G[::-1])


def test_stage1_self_similar_collapse(stage1_runs):
    """xi^{1/2} tau^{-3/2} u versus (1 - R0)(xi/tau)^{1/2} is one curve for xi = 50, 100, 150 (SI Fig. S7A).

    At fixed tau the linearised problem collapses exactly up to O(xi^{-1/2}) terms (the u in
    the edge condition, curvature); measured spread 0.2-0.9 %, tolerance 2 %.
    """
    xb = np.linspace(0, 4, 41)
    for tau in (0.1, 0.2, 0.3):
        C = np.array([_collapsed(ds, xi, tau, xb) for xi, ds in stage1_runs.items()])
        assert np.abs(C - C.mean(0)).max() / C.max() < 0.02


def test_stage1_profile_tends_to_leading_order_solution(stage1_runs):
    """The collapsed profile differs from g by O(tau) (the e^{6 tau} stiffening); extrapolated to tau = 0 it is g."""
    xb = np.linspace(0, 4, 41)
    ds = stage1_runs[150]
    dev = {tau: np.abs(_collapsed(ds, 150, tau, xb) - g_stage1(xb)).max() / g_stage1(0.0) for tau in (0.05, 0.1)}
    assert 1.6 < dev[0.1] / dev[0.05] < 2.4          # linear in tau
    assert abs(2 * dev[0.05] - dev[0.1]) < 0.01      # -> 0 as tau -> 0


def test_stage1_duration_proportional_to_friction():
    """T_1 (u(R0 = 1/2) first exceeds theta) grows like xi (SI Fig. S7B).

    From the self-similar form with its Gaussian tail, u(1/2) ~ exp(-xi/(64 tau)), so
    T_1 = xi/(64 L) with L = ln(1/theta) + O(ln xi): the log-log slope is 1 - 1/L ~ 0.93 for
    theta = 1e-8, and the stiffening 3e^{6 tau} + 1 lowers it further once T_1 is not small.
    Measured where T_1 <= 0.035 (xi = 5, 10, 20); tolerance 0.15 covers the 1/L correction.
    (The SI's threshold 1e-12 is below what the discretised tail resolves: values < 1e-9 differ
    by a factor 2-10 between 101 and 201 nodes, those above 1e-8 by < 5 %.)
    """
    theta = 1e-8
    xis = np.array([5.0, 10.0, 20.0])
    T = []
    for xi in xis:
        ds = _uniform(xi, tau_end=0.06, save_every=0.0005, nodes=101, grading=10, rtol=1e-6)
        u = (ds.r - ds.R0).interp(R0=0.5).values
        k = int(np.argmax(u > theta))
        assert k > 0
        T.append(np.interp(np.log(theta), np.log(np.maximum(u[k - 1:k + 1], 1e-300)), ds.tau.values[k - 1:k + 1]))
    slope = np.polyfit(np.log(xis), np.log(T), 1)[0]
    assert abs(slope - 1.0) < 0.15, (T, slope)


# ---------------------------------------------------------------------------- stage II
def _log_slope(x, y):
    return np.polyfit(x, np.log(y), 1)[0]


@pytest.fixture(scope="module")
def stage2_run():
    return _uniform(20.0, tau_end=6.0, save_every=0.25)


def _stage2_quantities(ds):
    return {"r_b": ds.r_b.values, "gamma(0)": ds.vertical_stretch.isel(R0=0).values,
            "sigma(0)": -ds.sigma_tt.isel(R0=0).values, "sigma_tt(edge)": -ds.sigma_tt.isel(R0=-1).values}


def test_stage2_time_exponents(stage2_run):
    """Slopes of ln Q versus tau over tau in [4, 6] at xi = 20 (SI Fig. S8 left).

    Sub-leading terms decay like e^{-3 tau/4} relative to the leading ones (e.g. the
    F_e F_e^T part of the edge stress), so by tau = 4-6 they shift the slopes by < 0.02
    (measured: 0.751, 0.500, 1.001, 0.26).
    """
    tau = stage2_run.tau.values
    sel = tau >= 4.0
    expected = {"r_b": 0.75, "gamma(0)": 0.5, "sigma(0)": 1.0, "sigma_tt(edge)": 0.25}
    for name, q in _stage2_quantities(stage2_run).items():
        assert abs(_log_slope(tau[sel], q[sel]) - expected[name]) < 0.02, name


def test_stage2_friction_exponents():
    """Log-log slopes versus xi = 10..80 at tau = 6 (SI Fig. S8 right: -1/8, 1/4, 1/2, 1/8).

    At tau = 2 (the SI's choice) the edge stress is not yet asymptotic (local slope 0.15-0.21;
    its tau-slope there is 0.39, not 1/4); at tau = 6 every slope is within 0.005 of the
    prediction; tolerance 0.01.
    """
    xis = np.array([10.0, 20.0, 40.0, 80.0])
    runs = [_stage2_quantities(_uniform(xi, tau_end=6.0, save_every=6.0).isel(tau=[-1])) for xi in xis]
    expected = {"r_b": -1 / 8, "gamma(0)": 1 / 4, "sigma(0)": 1 / 2, "sigma_tt(edge)": 1 / 8}
    for name, p in expected.items():
        q = np.array([r[name][-1] for r in runs])
        assert abs(np.polyfit(np.log(xis), np.log(q), 1)[0] - p) < 0.01, name
