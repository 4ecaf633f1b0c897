"""Every analytic derivative of every film law against an independent difference quotient (issue 31).

The quotient is written here, not taken from the module (`chemomech.mechanics._central_differences`
is what some laws use *as* their derivative): central differences of the law itself at the steps
h = 1e-3 max(|x|, 0.1) and h/2. For a smooth law the central quotient's error is c h^2, so

* the analytic derivative is the limit the quotients converge to at second order: the error at
  h/2 is a quarter of that at h (asserted <= 0.3 of it, up to a floor of 1e-8 of the derivative's
  size, where rounding, ~1e-13 relative at these steps, and c h^2 are both negligible);
* it equals the Richardson extrapolation (4 D(h/2) - D(h))/3 (error O(h^4) ~ 1e-12) to that floor
  (plus a tenth of the plain quotient's error: near the deformation law's kink at E = 0 the
  O(h^4) term is not small).

A wrong derivative fails both: its error does not shrink with h. Piecewise laws (the closures'
regimes, yielding) are compared only at points whose branch is the same at x +- h (the labels
are checked to cover every branch). The free-edge roots are checked by the law they are roots
of: the relaxed sigma_rr vanishes there. Every field a law returns is used by a check below.
"""

import math

import numpy as np
import pytest

# `leading_angle` from the package, not its submodule: importing chemomech.leading_angle binds the package's
# attribute `leading_angle` to the module, and a later `from chemomech import leading_angle` gets the module
from chemomech import (ModelParameters, PlasticHistory, PlasticLaw, kinematics, leading_angle, max_scaled_friction,
                       monod, monod_derivative, piola_stress,
                       piola_stress_derivatives, plane_stress, plane_stress_derivatives, return_map, wrinkle_closure,
                       wrinkle_closure_derivatives, wrinkle_regime)
from chemomech.growth import GrowthLaw
from chemomech.plasticity import (deformation_equivalent_stress, deformation_factor, deviatoric_deformation,
                                  equivalent_stress, von_mises_stress)
from chemomech.wrinkling import free_edge_stretch
from lagrangian.mesh import graded_mesh
from lagrangian.model import ForceBalanceModel

REL = 1e-3
FLOOR = 1e-8
NAMES = ("Frr", "Ftt", "lam")


def quotients(fun, args, i, rel=REL):
    """Central quotients of each output of ``fun(*args)`` in argument i at steps h and h/2.

    Returns (D_h, D_h2, steps): lists over the outputs, and the step h per point.
    """
    x = np.asarray(args[i], dtype=float)
    h = rel * np.maximum(np.abs(x), 0.1)
    res = []
    for step in (h, 0.5 * h):
        up, dn = list(args), list(args)
        up[i], dn[i] = x + step, x - step
        fu, fd = fun(*up), fun(*dn)
        res.append([(np.asarray(a, dtype=float) - np.asarray(b, dtype=float)) / (2 * step) for a, b in zip(fu, fd)])
    return res[0], res[1], h


def same_branch(label, args, i, rel=REL):
    """Mask of the points whose branch label is the same at x and x +- h (h of `quotients`)."""
    x = np.asarray(args[i], dtype=float)
    h = rel * np.maximum(np.abs(x), 0.1)
    mid = np.asarray(label(*args))
    ok = np.ones(mid.shape, dtype=bool)
    for s in (h, -h):
        a = list(args)
        a[i] = x + s
        ok &= np.asarray(label(*a)) == mid
    return ok


def assert_derivative(analytic, D_h, D_h2, mask=None, err_msg=""):
    """`analytic` is the second-order limit of the central quotients D_h, D_h2 (see module docstring)."""
    D_h, D_h2 = np.broadcast_arrays(np.asarray(D_h, float), np.asarray(D_h2, float))
    A = np.broadcast_to(np.asarray(analytic, dtype=float), D_h.shape)
    if mask is not None:
        A, D_h, D_h2 = A[mask], D_h[mask], D_h2[mask]
    rich = (4 * D_h2 - D_h) / 3
    floor = FLOOR * np.maximum(np.abs(rich), 1.0)
    e1, e2 = np.abs(D_h - A), np.abs(D_h2 - A)
    bad = ~(e2 <= 0.3 * e1 + floor)
    assert not bad.any(), (f"{err_msg}: the quotients do not converge to the analytic derivative at second order "
                           f"at {bad.sum()} of {bad.size} points, e.g. analytic {A[bad][:3]}, quotients "
                           f"{D_h[bad][:3]} (h), {D_h2[bad][:3]} (h/2)")
    bad = ~(np.abs(A - rich) <= floor + 0.1 * e1)   # O(h^4) against the plain quotient's O(h^2)
    assert not bad.any(), (f"{err_msg}: analytic {A[bad][:3]} against the extrapolated quotient {rich[bad][:3]} "
                           f"at {bad.sum()} of {bad.size} points")


def _states(n=300, seed=0, fe_rr=(0.6, 1.6), fe_tt=(0.5, 1.3), lam=(1.0, 3.0)):
    """Random total stretches F_rr, F_tt and lambda_g (elastic stretches in the given ranges)."""
    rng = np.random.default_rng(seed)
    L = rng.uniform(*lam, n)
    return rng.uniform(*fe_rr, n) * L, rng.uniform(*fe_tt, n) * L, L


# ------------------------------------------------------------------ elastic laws (incompressible, compressible)
@pytest.mark.parametrize("nu", [None, 0.3, 0.45])
def test_piola_stress_derivatives(nu):
    x = _states(seed=1)
    d = piola_stress_derivatives(*x, nu)
    for i, name in enumerate(NAMES):
        Dh, Dh2, _ = quotients(lambda *a: piola_stress(*a, nu), x, i)
        for k, key in enumerate(("rr_", "tt_")):
            assert_derivative(d[key + name], Dh[k], Dh2[k], err_msg=f"nu={nu} {key}{name}")


@pytest.mark.parametrize("nu", [None, 0.3, 0.45])
def test_plane_stress_derivatives(nu):
    """d(gamma, sigma_rr, sigma_tt)/d(F, lambda_g) of the film at F_e = F/lambda_g (the laws' own variables)."""
    x = _states(seed=2)
    d = plane_stress_derivatives(*x, nu)

    def law(Frr, Ftt, lam):
        return plane_stress(Frr / lam, Ftt / lam, nu)

    for i, name in enumerate(NAMES):
        Dh, Dh2, _ = quotients(law, x, i)
        for k, key in enumerate(("g_", "rr_", "tt_")):
            assert_derivative(d[key + name], Dh[k], Dh2[k], err_msg=f"nu={nu} {key}{name}")


def test_kinematics_fields_are_their_definitions():
    Frr, Ftt, lam = _states(n=20, seed=3)
    k = kinematics(Frr, Ftt, lam)
    np.testing.assert_array_equal(k.F_rr, Frr)
    np.testing.assert_array_equal(k.F_tt, Ftt)
    np.testing.assert_allclose(k.Fe_rr * lam, Frr, rtol=1e-15)
    np.testing.assert_allclose(k.Fe_tt * lam, Ftt, rtol=1e-15)
    np.testing.assert_allclose(k.J, Frr * Ftt, rtol=1e-15)
    np.testing.assert_allclose(k.Je * lam * lam, Frr * Ftt, rtol=1e-15)


def test_anisotropy_is_its_formula():
    """alpha = (s_tt - s_rr)/(s_tt + s_rr): -1, -3 gives 1/2; 0 where both vanish."""
    from chemomech import anisotropy

    np.testing.assert_allclose(anisotropy([-1.0, -3.0, -2.0, 0.0], [-3.0, -1.0, -2.0, 0.0]), [0.5, -0.5, 0.0, 0.0],
                               rtol=1e-15)
    srr, stt, _ = _prestress(n=50, seed=14)
    np.testing.assert_allclose(anisotropy(srr, stt), (stt - srr) / (stt + srr), rtol=1e-14)


# ------------------------------------------------------------------ closures
def _prestress(n=3000, seed=4):
    """Flat pre-stresses of incompressible films: flat, stripes and zigzag with sigma_c = 0.5."""
    Frr, Ftt, lam = _states(n, seed, fe_rr=(0.5, 1.3), fe_tt=(0.4, 1.1))
    g, srr, stt = plane_stress(Frr / lam, Ftt / lam)
    return srr, stt, g


@pytest.mark.parametrize("closure", ["script", "si"])
def test_wrinkle_closure_derivatives(closure):
    sc = 0.5
    srr, stt, g = _prestress()
    d = wrinkle_closure_derivatives(srr, stt, sc, closure=closure, vertical_stretch=g)

    def law(a, b, gamma):
        w = wrinkle_closure(a, b, sc, closure=closure, vertical_stretch=gamma)
        return w.sigma_rr, w.sigma_tt, w.friction_factor

    def phase(a, b, gamma):
        return wrinkle_closure(a, b, sc, closure=closure, vertical_stretch=gamma).phase

    x = (srr, stt, g)
    assert {0, 1, 2} <= set(np.unique(phase(*x)))
    if closure == "si":   # the SI-derived closure swaps roles where the radial compression is the larger one
        assert np.any(-srr > -stt)
    for i, name in enumerate(("srr", "stt", "gamma")):
        Dh, Dh2, _ = quotients(law, x, i)
        ok = same_branch(phase, x, i)
        assert ok.mean() > 0.95
        for k, key in enumerate(("rr", "tt", "q")):
            exact = d.get(f"{key}_{name}", 0.0)   # the relaxed stresses do not depend on gamma
            assert_derivative(exact, Dh[k], Dh2[k], ok, err_msg=f"{closure} {key}_{name}")


@pytest.mark.parametrize("closure", ["script", "si"])
def test_closure_fields(closure):
    """amplitude, shape, phase and q of both closures against their closed forms, written out here."""
    sc, b = 0.5, 2.0 / 3.0
    srr, stt, g = _prestress(seed=5)
    w = wrinkle_closure(srr, stt, sc, closure=closure, vertical_stretch=g)
    c_rr, c_tt = -srr, -stt
    c1, c2 = np.maximum(c_rr, c_tt), np.minimum(c_rr, c_tt)
    a, dd = c1 - sc, c2 - sc
    if closure == "script":
        D, D12 = -stt - sc, srr - stt
        zig = (D - 2 * D12 > 0) & (D + D12 > 0)
        stripes = (D > 0) & ~zig
        X = np.where(zig, 2 * (2 * D - D12) / 3, np.where(stripes, D, 0.0))
        Y = np.where(zig, (D - 2 * D12) / np.where(zig, D + D12, 1.0), 0.0)
        q = 1 + X / (2 * g**2)
    else:
        zig = (a > 0) & (2 * dd > a)
        stripes = (a > 0) & ~zig
        X = np.where(zig, (2.0 / 3.0) * ((2 + b) * a - (1 + 2 * b) * dd), np.where(stripes, a, 0.0))
        Y = np.where(zig, (2.0 / 9.0) * (2 * dd - a) / np.where(zig, X, 1.0), 0.0)
        q = 1 + X * (1 + 3 * (b + 1) * Y) / 4
    np.testing.assert_array_equal(w.phase, np.where(zig, 2, np.where(stripes, 1, 0)))
    np.testing.assert_allclose(w.amplitude**2, X, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(w.shape**2, np.minimum(Y, 1.0), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(w.friction_factor, q, rtol=1e-12)
    flat = ~(zig | stripes)
    np.testing.assert_array_equal(w.sigma_rr[flat], srr[flat])
    np.testing.assert_array_equal(w.sigma_tt[flat], stt[flat])
    assert flat.any() and stripes.any() and zig.any()


def test_regime_flags_are_the_script_tests():
    srr, stt, _ = _prestress(seed=6)
    r = wrinkle_regime(srr, stt, 0.5)
    D, D12 = -stt - 0.5, srr - stt
    np.testing.assert_array_equal(r.wrinkled, D >= 0)
    np.testing.assert_array_equal(r.zigzag, D - 2 * D12 >= 0)


# ------------------------------------------------------------------ plastic laws
SY, GP = 0.2, 0.1


def _vm_history(law, x, seed=7):
    """A yielded von Mises history at each point: one return from zero at a state off the present one."""
    rng = np.random.default_rng(seed)
    Frr, Ftt, lam = x
    return law.update(Frr / lam * rng.uniform(0.9, 1.1, Frr.size), Ftt / lam * rng.uniform(0.9, 1.1, Frr.size),
                      law.initial_history(Frr.size))


def _plastic_cases():
    return [("deformation n=2", PlasticLaw("deformation", SY, hardening_exponent=2.0)),
            ("deformation n=1.5", PlasticLaw("deformation", SY, hardening_exponent=1.5)),
            ("von-mises", PlasticLaw("von-mises", SY, plastic_modulus=GP))]


@pytest.mark.parametrize("name, law", _plastic_cases(), ids=[c[0] for c in _plastic_cases()])
def test_plastic_plane_and_piola_derivatives(name, law):
    x = _states(n=400, seed=8, fe_rr=(0.7, 1.3), fe_tt=(0.7, 1.3), lam=(1.0, 2.0))
    h = _vm_history(law, x) if law.has_history else None

    def yielding(Frr, Ftt, lam):
        if h is None:
            return np.zeros(np.shape(Frr), dtype=bool)
        return law.update(Frr / lam, Ftt / lam, h).yielding

    if h is not None:
        y = yielding(*x)
        assert 0.1 < y.mean() < 0.9     # both the elastic and the plastic tangent are checked
    dp = law.plane_stress_derivatives(*x, h)
    dS = law.piola_stress_derivatives(*x, h)
    for i, nm in enumerate(NAMES):
        ok = same_branch(yielding, x, i)
        Dh, Dh2, _ = quotients(lambda F, T, L: law.plane_stress(F / L, T / L, h), x, i)
        for k, key in enumerate(("g_", "rr_", "tt_")):
            assert_derivative(dp[key + nm], Dh[k], Dh2[k], ok, err_msg=f"{name} plane {key}{nm}")
        Dh, Dh2, _ = quotients(lambda F, T, L: law.piola_stress(F, T, L, h), x, i)
        for k, key in enumerate(("rr_", "tt_")):
            assert_derivative(dS[key + nm], Dh[k], Dh2[k], ok, err_msg=f"{name} piola {key}{nm}")


@pytest.mark.parametrize("n", [2.0, 1.5])
def test_deformation_equivalent_stress_and_factor_derivatives(n):
    e = np.linspace(0.01, 2.0, 200)
    s, ds = deformation_equivalent_stress(e, SY, n)
    np.testing.assert_allclose(s * (1 + (s / SY) ** n), e, rtol=1e-13)   # the root it claims to be
    c, dc = deformation_factor(e, SY, n)
    np.testing.assert_allclose(c, s / e, rtol=1e-13)
    Dh, Dh2, _ = quotients(lambda ee: (deformation_equivalent_stress(ee, SY, n)[0],
                                       deformation_factor(ee, SY, n)[0]), (e,), 0)
    assert_derivative(ds, Dh[0], Dh2[0], err_msg="d sigma_e/de")
    assert_derivative(dc, Dh[1], Dh2[1], err_msg="dc/de")


def test_return_map_fields():
    """s, beta, trial, yield_now and the new history of the radial return, from its formulas written here."""
    rng = np.random.default_rng(9)
    n = 200
    E = deviatoric_deformation(rng.uniform(0.85, 1.15, n), rng.uniform(0.85, 1.15, n))
    h = PlasticHistory(rng.uniform(-0.1, 0.1, n), rng.uniform(-0.1, 0.1, n), rng.uniform(0, 0.3, n),
                       np.zeros(n, dtype=bool))
    rm = return_map(*E, h, SY, GP)
    pz = -(h.plastic_rr + h.plastic_tt)
    s = (E[0] - h.plastic_rr, E[1] - h.plastic_tt, E[2] - pz)
    trial = np.sqrt(1.5 * (s[0] ** 2 + s[1] ** 2 + s[2] ** 2))
    sy = SY + GP * h.cumulative
    yl = trial > sy
    assert 0.1 < yl.mean() < 0.9
    np.testing.assert_allclose(rm.trial, trial, rtol=1e-14)
    np.testing.assert_allclose(rm.yield_now, sy, rtol=1e-15)
    np.testing.assert_array_equal(rm.history.yielding, yl)
    # on yielding: the returned stress lies on the hardened surface, along the trial stress
    se = equivalent_stress(rm.s_rr, rm.s_tt, rm.s_zz)
    np.testing.assert_allclose(se[yl], SY + GP * rm.history.cumulative[yl], rtol=1e-13)
    np.testing.assert_allclose(rm.beta[~yl], 1.0)
    np.testing.assert_allclose(rm.beta[yl] * trial[yl], se[yl], rtol=1e-13)
    for got, si in zip((rm.s_rr, rm.s_tt, rm.s_zz), s):
        np.testing.assert_allclose(got, rm.beta * si, rtol=1e-13, atol=1e-16)
    # the plastic increment is the part of the trial stress the return removed
    da = 1 - rm.beta
    np.testing.assert_allclose(rm.history.plastic_rr, h.plastic_rr + da * s[0], rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(rm.history.plastic_tt, h.plastic_tt + da * s[1], rtol=1e-13, atol=1e-16)
    np.testing.assert_allclose(rm.history.cumulative, h.cumulative + da * trial, rtol=1e-13, atol=1e-16)


def test_von_mises_stress_uses_the_plastic_deformation_difference():
    """sigma_ii = beta [(B_ii - gamma^2) - (E^p_ii - E^p_zz)], and gamma = 1/(a_rr a_tt), from a non-zero history."""
    rng = np.random.default_rng(10)
    n = 100
    a, b = rng.uniform(0.7, 1.4, n), rng.uniform(0.7, 1.4, n)
    h = PlasticHistory(rng.uniform(-0.1, 0.1, n), rng.uniform(-0.1, 0.1, n), np.full(n, 100.0), np.zeros(n, bool))
    g, srr, stt, new = von_mises_stress(a, b, h, SY, GP)   # sigma_Y = 10.2: inside the surface, beta = 1
    assert not new.yielding.any()
    pz = -(h.plastic_rr + h.plastic_tt)
    np.testing.assert_allclose(g, 1 / (a * b), rtol=1e-15)
    np.testing.assert_allclose(srr, a**2 - g**2 - (h.plastic_rr - pz), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(stt, b**2 - g**2 - (h.plastic_tt - pz), rtol=1e-13, atol=1e-15)


# ------------------------------------------------------------------ free-edge roots
def test_free_edge_stretch_is_the_root_of_the_relaxed_radial_stress():
    rng = np.random.default_rng(11)
    lam = rng.uniform(1.0, 3.0, 200)
    Ftt = rng.uniform(0.4, 1.6, 200) * lam
    for sc in (np.inf, 0.3, 1.0):
        F = free_edge_stretch(Ftt, lam, sc)
        g, srr, stt = plane_stress(F / lam, Ftt / lam)
        w = wrinkle_closure(srr, stt, sc, vertical_stretch=g) if np.isfinite(sc) else None
        rel = srr if w is None else w.sigma_rr
        np.testing.assert_allclose(rel, 0.0, atol=1e-12, err_msg=f"sigma_c={sc}")
        if w is not None:
            assert np.all(w.phase < 2)                  # the edge is flat or in stripes, never zigzag
            assert np.any(w.phase == 1) and np.any(w.phase == 0)
            np.testing.assert_allclose(w.sigma_rr, 0.0, atol=1e-12)
            for cl in ("si",):   # both closures relax the stripes' radial stress alike
                np.testing.assert_allclose(wrinkle_closure(srr, stt, sc, closure=cl).sigma_rr, 0.0, atol=1e-12)


@pytest.mark.parametrize("name, law", _plastic_cases(), ids=[c[0] for c in _plastic_cases()])
def test_plastic_rim_stretch_is_the_root_of_the_radial_stress(name, law):
    rng = np.random.default_rng(12)
    for k in range(12):
        lam = float(rng.uniform(1.0, 2.5))
        Ftt = float(rng.uniform(0.6, 1.4)) * lam
        h = None
        if law.has_history:   # a history with E^p_rr - E^p_zz of either sign, yielding or not at the root
            h = PlasticHistory(*(np.float64(v) for v in rng.uniform(-0.15, 0.15, 2)),
                               np.float64(rng.uniform(0.0, 0.5)), np.bool_(k % 2))
        F = law.rim_stretch(Ftt, lam, h)
        _, srr, _ = law.plane_stress(np.array([F / lam]), np.array([Ftt / lam]), h)
        assert abs(float(np.ravel(srr)[0])) < 1e-12, (name, k, F, srr)


def test_lagrangian_rim_stretch_compressible_is_the_root():
    p = ModelParameters(poisson_ratio=0.4)
    model = ForceBalanceModel(graded_mesh(6), p, p.growth_law())
    for Ftt, lam in ((1.3, 1.2), (0.9, 2.0), (2.5, 1.5)):
        F = model.rim_stretch(1.0, Ftt, lam)
        S = model.element_stress(np.array([F]), np.array([Ftt]), np.array([lam]), current=True)[0]
        assert abs(float(S[0])) < 1e-10


# ------------------------------------------------------------------ growth and leading angle
def test_growth_derivatives():
    c = np.linspace(0.0, 1.0, 101)[1:]
    for K in (0.2, 0.5):
        Dh, Dh2, _ = quotients(lambda cc: (monod(cc, K),), (c,), 0)
        assert_derivative(monod_derivative(c, K), Dh[0], Dh2[0], err_msg="monod")
        np.testing.assert_allclose(monod(c, K), c / (K + c), rtol=1e-15)
    for law in (GrowthLaw.normalised(0.3, 0.2), GrowthLaw.normalised(), GrowthLaw.areal(0.4), GrowthLaw.uniform(1.5)):
        Dh, Dh2, _ = quotients(lambda cc: (law.rate(cc),), (c,), 0)
        assert_derivative(law.rate_derivative(c), Dh[0], Dh2[0], err_msg=str(law))


def test_growth_law_closed_forms():
    """k_g(c) = k_r + (1 - k_r) phi(c)/phi(1) (normalised), phi(c) (areal), 1 (uniform), 0 (stopped); the
    constructors' defaults are the parameter sets' (docs/model.md section 3 table: K 0.5, k_r 0.15; agar K 0.4)."""
    from chemomech import AgarParameters

    c = np.linspace(0, 1, 11)
    assert GrowthLaw.normalised() == GrowthLaw() == ModelParameters().growth_law()
    assert GrowthLaw.areal() == AgarParameters().growth_law()
    law = GrowthLaw.normalised(0.3, 0.2)
    np.testing.assert_allclose(law.rate(c), 0.2 + 0.8 * (c / (0.3 + c)) / (1 / 1.3), rtol=1e-14)
    areal = GrowthLaw.areal(0.4)
    np.testing.assert_allclose(areal.rate(c), c / (0.4 + c), rtol=1e-14)
    np.testing.assert_allclose(areal.areal_rate(c), 2 * c / (0.4 + c), rtol=1e-14)
    np.testing.assert_array_equal(GrowthLaw.uniform().rate(c), 1.0)
    np.testing.assert_array_equal(GrowthLaw.uniform(2.5).rate(c), 2.5)
    np.testing.assert_array_equal(GrowthLaw.stopped().rate(c), 0.0)


def test_leading_angle_is_equation_3():
    """tan^2 phi = (tan phi0 + zeta)/(1/tan phi0 - zeta), written here; the bound zeta* = 1/tan phi0 is sharp."""
    for phi0 in (0.1, 0.5, 1.2):
        zmax = 1 / math.tan(phi0)
        assert max_scaled_friction(phi0) == pytest.approx(zmax, rel=1e-15)
        zeta = np.linspace(0, 0.999 * zmax, 50)
        phi = leading_angle(zeta, phi0)
        np.testing.assert_allclose(np.tan(phi) ** 2, (math.tan(phi0) + zeta) / (zmax - zeta), rtol=1e-11)
        assert np.all((phi >= phi0 - 1e-15) & (phi < math.pi / 2))
        from chemomech import ParameterError

        with pytest.raises(ParameterError):
            leading_angle(zmax, phi0)
    from chemomech import ParameterError

    for bad in (0.0, math.pi / 2, 2.0):
        with pytest.raises(ParameterError):
            leading_angle(0.0, bad)


# ------------------------------------------------------------------ the Lagrangian model's composition
def _model_cases():
    return [("incompressible", ModelParameters(), "current"),
            ("compressible", ModelParameters(poisson_ratio=0.4), "current"),
            ("script", ModelParameters(critical_stress=0.5), "current"),
            ("script lagged", ModelParameters(critical_stress=0.5), "previous"),
            ("si", ModelParameters(critical_stress=0.5, closure="si"), "current"),
            ("compressible si", ModelParameters(critical_stress=0.5, closure="si", poisson_ratio=0.4), "current"),
            ("deformation", ModelParameters(plasticity="deformation", yield_stress=SY), "current"),
            ("von-mises", ModelParameters(plasticity="von-mises", yield_stress=SY, plastic_modulus=GP), "current")]


@pytest.mark.parametrize("name, params, regime", _model_cases(), ids=[c[0] for c in _model_cases()])
def test_lagrangian_stress_and_derivatives(name, params, regime):
    """d(S_rr, S_tt, q)/d(F_rr, F_tt, lambda_g) of `ForceBalanceModel.stress_and_derivatives` (the Jacobian's
    film law, chain rule through the closure or the plastic law) against quotients of its own stresses."""
    model = ForceBalanceModel(graded_mesh(6), params, params.growth_law(), wrinkle_regime=regime)
    x = _states(n=600, seed=13, fe_rr=(0.5, 1.3), fe_tt=(0.4, 1.1), lam=(1.0, 2.5))
    if model.plastic is not None and model.plastic.has_history:
        model.history = _vm_history(model.plastic, x)
    if regime == "previous":   # flags of a slightly different earlier state: some lag
        _, srr, stt = plane_stress(x[0] / x[2] * 1.02, x[1] / x[2] * 1.03, params.poisson_ratio)
        model.regime = wrinkle_regime(srr, stt, params.critical_stress)
    Srr, Stt, q, d = model.stress_and_derivatives(*x)
    S0 = model.element_stress(*x)
    np.testing.assert_array_equal(Srr, S0[0])
    np.testing.assert_array_equal(Stt, S0[1])

    def law(F, T, L):
        Sr, St, qq = model._stress(F, T, L, model.regime)[:3]
        return Sr, St, np.broadcast_to(qq, np.shape(F))

    def branch(F, T, L):
        lab = np.zeros(np.shape(F), dtype=int)
        if params.wrinkling:
            lab = model._closure(F, T, L, model.regime)[3].phase
        if model.plastic is not None and model.plastic.has_history:
            lab = model.plastic.update(F / L, T / L, model.history).yielding.astype(int)
        return lab

    if params.wrinkling:   # flat elements keep piola_stress itself (bitwise the flat run until an onset)
        flat = model._closure(*x, model.regime)[3].phase == 0
        Sf = piola_stress(*x, params.poisson_ratio)
        np.testing.assert_array_equal(Srr[flat], Sf[0][flat])
        np.testing.assert_array_equal(Stt[flat], Sf[1][flat])
    labels = set(np.unique(branch(*x)))
    assert labels == ({0, 1, 2} if params.wrinkling else {0, 1} if model.history is not None else {0})
    for i, nm in enumerate(NAMES):
        ok = same_branch(branch, x, i)
        Dh, Dh2, _ = quotients(law, x, i)
        for k, key in enumerate(("rr_", "tt_", "q_")):
            exact = d.get(key + nm, 0.0)   # q = 1 without wrinkling
            assert_derivative(exact, Dh[k], Dh2[k], ok, err_msg=f"{name} {key}{nm}")


# ------------------------------------------------------------------ the mutation check's mutator (benchmarks/)
def _mutation_check():
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "benchmarks" / "mutation_check.py"
    spec = importlib.util.spec_from_file_location("mutation_check", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("mutation_check", mod)   # its dataclass looks its module up there
    spec.loader.exec_module(sys.modules["mutation_check"])
    return sys.modules["mutation_check"]


def test_mutation_check_sample_is_reproducible_and_each_mutant_changes_one_token():
    import ast

    mc = _mutation_check()
    a = mc.sample(["chemomech/growth.py", "chemomech/mechanics.py"], 5, seed=3)
    b = mc.sample(["chemomech/growth.py", "chemomech/mechanics.py"], 5, seed=3)
    assert [m.key for m in a] == [m.key for m in b] and len(a) == 10
    assert [m.key for m in mc.sample(["chemomech/mechanics.py"], 5, seed=4)] != [m.key for m in a[5:]]
    for m in a + mc.issue_mutants():
        text = (mc.ROOT / m.path).read_text()
        new = m.apply(text)
        ast.parse(new)
        old_lines, new_lines = text.split("\n"), new.split("\n")
        diff = [i for i, (x, y) in enumerate(zip(old_lines, new_lines)) if x != y]
        assert diff == [m.line - 1] and len(old_lines) == len(new_lines)
        o, n = old_lines[m.line - 1].encode(), new_lines[m.line - 1].encode()
        assert o[m.col:m.end_col] == m.old.encode() and n[m.col:m.col + len(m.new.encode())] == m.new.encode()
        assert n[:m.col] == o[:m.col] and n[m.col + len(m.new.encode()):] == o[m.end_col:]
    kinds = {m.kind for m in mc.candidates("chemomech/plasticity.py", (mc.ROOT / "chemomech/plasticity.py").read_text())}
    assert kinds == {"binop", "compare", "constant"}
