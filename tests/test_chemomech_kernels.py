"""The numba-compilable kernels equal the array laws they mirror, plain and compiled."""

import numba
import numpy as np
import pytest

from chemomech import GrowthLaw, ModelParameters, incompressible_stress, monod
from chemomech.errors import ParameterError
from chemomech.film import FilmLaw, film_stress
from chemomech.kernels import (CLOSURE_SCRIPT, CLOSURE_SI, LAW_COMPRESSIBLE, LAW_DEFORMATION, LAW_INCOMPRESSIBLE,
                               LAW_VON_MISES, closure_code, compressible_vertical_stretch_k, film_law_2d_k,
                               film_law_arguments, film_law_k, film_prestress_k, film_regime_2d_k, film_stress_2d_k,
                               film_stress_k, growth_law_coefficients, growth_rate_k, incompressible_membrane_k,
                               law_arguments, law_code, law_of_k, membrane_k, monod_k, plane_stress_k,
                               wrinkle_closure_k, von_mises_stress_k, wrinkle_regime_k)
from chemomech.mechanics import compressible_vertical_stretch, lame_ratio, plane_stress
from chemomech.plasticity import PlasticHistory, deformation_stress, von_mises_stress
from chemomech.wrinkling import WrinkleRegime, wrinkle_closure, wrinkle_regime

C = np.linspace(-0.2, 3.0, 41)


def test_monod_kernel():
    np.testing.assert_allclose(monod_k(C, 0.4), monod(C, 0.4), rtol=1e-15)
    jit = numba.njit(monod_k)
    np.testing.assert_allclose([jit(c, 0.4) for c in C], monod(C, 0.4), rtol=1e-15)


@pytest.mark.parametrize("law", [GrowthLaw.normalised(0.5, 0.15), GrowthLaw.areal(0.4), GrowthLaw.uniform()])
def test_growth_rate_kernel(law):
    coef = growth_law_coefficients(law)
    np.testing.assert_allclose(growth_rate_k(C, *coef), law.rate(C), rtol=1e-15)
    jit = numba.njit(growth_rate_k)
    np.testing.assert_allclose([jit(c, *coef) for c in C], law.rate(C), rtol=1e-15)


def test_membrane_kernel():
    rng = np.random.default_rng(0)
    a, b = rng.uniform(0.3, 2, 30), rng.uniform(0.3, 2, 30)
    g, srr, stt = incompressible_stress(a, b)
    gk, nrr, ntt = incompressible_membrane_k(a, b)
    np.testing.assert_allclose(gk, g)
    np.testing.assert_allclose(nrr, g * srr, rtol=1e-14)
    np.testing.assert_allclose(ntt, g * stt, rtol=1e-14)
    jit = numba.njit(incompressible_membrane_k)
    out = np.array([jit(x, y) for x, y in zip(a, b)])
    np.testing.assert_allclose(out[:, 1], g * srr, rtol=1e-14)


def test_kernels_callable_inside_jitted_code():
    @numba.njit
    def loop(c, coef):
        out = np.empty(c.size)
        for i in range(c.size):
            out[i] = growth_rate_k(c[i], coef[0], coef[1], coef[2], coef[3], False)
        return out

    law = GrowthLaw.normalised(0.5, 0.15)
    coef = growth_law_coefficients(law)
    np.testing.assert_allclose(loop(C, np.array(coef[:4])), law.rate(C), rtol=1e-15)


def test_membrane_2d_kernel_reduces_to_axisymmetric_and_is_frame_invariant():
    from chemomech.kernels import incompressible_membrane_2d_k

    a, b, lam = 1.3, 0.7, 1.1
    g, nrr, ntt = incompressible_membrane_k(a / lam, b / lam)
    g2, txx, txy, tyy = incompressible_membrane_2d_k(a, 0.0, 0.0, b, lam)
    np.testing.assert_allclose([g2, txx, txy, tyy], [g, nrr, 0.0, ntt], rtol=1e-14, atol=1e-15)
    # a rotation R of the current frame (F -> R F) rotates T: T' = R T R^T
    th = 0.4
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    F = R @ np.diag([a, b])
    g3, sxx, sxy, syy = numba.njit(incompressible_membrane_2d_k)(F[0, 0], F[0, 1], F[1, 0], F[1, 1], lam)
    T = R @ np.diag([nrr, ntt]) @ R.T
    np.testing.assert_allclose([g3, sxx, sxy, syy], [g, T[0, 0], T[0, 1], T[1, 1]], rtol=1e-12, atol=1e-14)


# --------------------------------------------------------------------------------------------
# compiled kernels of the full film law (elastic laws, deformation theory, closures)
# Tolerances: each kernel transcribes its array law operation by operation, so they agree to
# rounding; the Newton loops (compressible gamma, deformation theory) may stop one step apart
# from the array loop (which iterates until all elements converge), a change below 1e-14
# relative; 1e-12 leaves a margin of a few ulp times the condition of the later arithmetic.

INF = float("inf")
RTOL = 1e-12


def _close(got, want, tol=RTOL):
    """|got - want| <= tol (1 + |want|) elementwise: relative, absolute near zero."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    np.testing.assert_array_less(np.abs(got - want), tol * (1 + np.abs(want)) + 1e-300)


def _stretches(n=200, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.4, 1.8, n), rng.uniform(0.4, 1.8, n)


def _apply(kernel, *columns, args=()):
    """Kernel outputs over the zipped columns, as arrays (one per output)."""
    return [np.array(o) for o in zip(*(kernel(*x, *args) for x in zip(*columns)))]


LAWS = [("incompressible", LAW_INCOMPRESSIBLE, INF, INF, 2.0, lambda a, b: plane_stress(a, b)),
        ("nu=0.37", LAW_COMPRESSIBLE, lame_ratio(0.37), INF, 2.0, lambda a, b: plane_stress(a, b, 0.37)),
        ("nu=0.46", LAW_COMPRESSIBLE, lame_ratio(0.46), INF, 2.0, lambda a, b: plane_stress(a, b, 0.46)),
        ("nu=0.2", LAW_COMPRESSIBLE, lame_ratio(0.2), INF, 2.0, lambda a, b: plane_stress(a, b, 0.2)),
        ("deformation Y=0.2 n=2", LAW_DEFORMATION, INF, 0.2, 2.0, lambda a, b: deformation_stress(a, b, 0.2, 2.0)),
        ("deformation Y=1.5 n=3.5", LAW_DEFORMATION, INF, 1.5, 3.5,
         lambda a, b: deformation_stress(a, b, 1.5, 3.5)),
        ("deformation elastic", LAW_DEFORMATION, INF, INF, 2.0, lambda a, b: deformation_stress(a, b, INF, 2.0))]


@pytest.mark.parametrize("name, law, lame, ys, n, ref", LAWS, ids=[x[0] for x in LAWS])
def test_plane_stress_kernel_matches_array_law(name, law, lame, ys, n, ref):
    a, b = _stretches()
    g, srr, stt = ref(a, b)
    gk, rk, tk = _apply(plane_stress_k, a, b, args=(law, lame, ys, n))
    scale = 1 + np.abs(srr) + np.abs(stt)   # absolute error relative to the stress scale near sigma = 0
    np.testing.assert_allclose(gk, g, rtol=RTOL)
    np.testing.assert_allclose(rk / scale, srr / scale, rtol=0, atol=RTOL)
    np.testing.assert_allclose(tk / scale, stt / scale, rtol=0, atol=RTOL)
    gm, Trr, Ttt = _apply(membrane_k, a, b, args=(law, lame, ys, n))
    np.testing.assert_allclose(Trr / scale, g * srr / scale, rtol=0, atol=RTOL)
    np.testing.assert_allclose(Ttt / scale, g * stt / scale, rtol=0, atol=RTOL)


def test_compressible_vertical_stretch_kernel():
    Je = np.geomspace(0.05, 20.0, 60)
    for nu in (0.1, 0.37, 0.46, 0.499):
        lame = lame_ratio(nu)
        g = np.array([compressible_vertical_stretch_k(j, lame) for j in Je])
        np.testing.assert_allclose(g, compressible_vertical_stretch(Je, lame), rtol=RTOL)
        # and it solves sigma_zz = 0: (gamma^2 - 1) + Lambda ln(gamma J_e) = 0 (residual to rounding)
        np.testing.assert_allclose(g**2 - 1 + lame * np.log(g * Je), 0.0, atol=1e-12 * (1 + lame))


def _prestress_cloud(seed=2):
    """Pre-stresses across every regime: flat, stripes, zigzag, isotropic, mirrored, tensile."""
    rng = np.random.default_rng(seed)
    srr = rng.uniform(-12.0, 3.0, 400)
    stt = rng.uniform(-12.0, 3.0, 400)
    iso = rng.uniform(-12.0, 0.0, 20)
    srr = np.concatenate([srr, iso, [-1.0, -3.0, 0.0]])
    stt = np.concatenate([stt, iso, [-3.0, -1.0, 0.0]])
    gamma = rng.uniform(0.5, 2.5, srr.size)
    return srr, stt, gamma


@pytest.mark.parametrize("closure", ["script", "si"])
@pytest.mark.parametrize("sigma_c", [0.7, 2.08, 9.0, INF])
def test_wrinkle_closure_kernel_matches_array_law(closure, sigma_c):
    srr, stt, gamma = _prestress_cloud()
    w = wrinkle_closure(srr, stt, sigma_c, 2.0 / 3.0, closure=closure, vertical_stretch=gamma)
    out = _apply(wrinkle_closure_k, srr, stt, gamma, args=(sigma_c, 2.0 / 3.0, closure_code(closure), True, True))
    rr, tt, X, Y, q, phase = out
    np.testing.assert_array_equal(phase, w.phase)
    for got, want in ((rr, w.sigma_rr), (tt, w.sigma_tt), (X, w.amplitude**2), (Y, w.shape**2),
                      (q, w.friction_factor)):
        _close(got, want)
    if np.isfinite(sigma_c) and sigma_c < 5:
        # the cloud reaches every regime, including radial compression above hoop (mirrored)
        assert {0, 1, 2} <= set(phase.tolist())
        assert np.any((phase > 0) & (srr < stt))


def test_wrinkle_closure_kernel_with_lagged_regime_flags():
    """Script closure with the previous step's flags: every combination of flags and states."""
    srr, stt, gamma = _prestress_cloud(3)
    rng = np.random.default_rng(4)
    wflag = rng.random(srr.size) < 0.5
    zflag = rng.random(srr.size) < 0.5
    for sigma_c in (0.7, 2.08):
        w = wrinkle_closure(srr, stt, sigma_c, closure="script", vertical_stretch=gamma,
                            regime=WrinkleRegime(wflag, zflag))
        rr, tt, X, Y, q, phase = [np.array(o) for o in zip(*(
            wrinkle_closure_k(a, b, g, sigma_c, 2.0 / 3.0, CLOSURE_SCRIPT, f1, f2)
            for a, b, g, f1, f2 in zip(srr, stt, gamma, wflag, zflag)))]
        np.testing.assert_array_equal(phase, w.phase)
        for got, want in ((rr, w.sigma_rr), (tt, w.sigma_tt), (X, w.amplitude**2), (Y, w.shape**2),
                          (q, w.friction_factor)):
            _close(got, want)
        # the flags change the answer somewhere (the test can fail)
        assert np.any(phase != wrinkle_closure(srr, stt, sigma_c, vertical_stretch=gamma).phase)
        flags = _apply(wrinkle_regime_k, srr, stt, args=(sigma_c,))
        ref = wrinkle_regime(srr, stt, sigma_c)
        np.testing.assert_array_equal(flags[0], ref.wrinkled)
        np.testing.assert_array_equal(flags[1], ref.zigzag)


def _lagrangian_sequence(a, b, poisson_ratio, sigma_c, closure):
    """The Lagrangian model's order: flat pre-stress, closure, T = gamma sigma (lagrangian/model.py)."""
    g, srr, stt = plane_stress(a, b, poisson_ratio)
    w = wrinkle_closure(srr, stt, sigma_c, closure=closure, vertical_stretch=g)
    return g, g * w.sigma_rr, g * w.sigma_tt, w.amplitude**2, w.shape**2, w.friction_factor, w.phase


@pytest.mark.parametrize("closure", ["script", "si"])
@pytest.mark.parametrize("poisson_ratio", [None, 0.37])
def test_film_stress_kernel_is_the_lagrangian_sequence(closure, poisson_ratio):
    a, b = _stretches(300, 5)
    b = b * 0.6   # hoop-compressed states, as in the scenes, besides the random ones
    p = ModelParameters(critical_stress=2.08, closure=closure, poisson_ratio=poisson_ratio)
    args = law_arguments(p)
    ref = _lagrangian_sequence(a, b, poisson_ratio, 2.08, closure)
    out = _apply(film_stress_k, a, b, args=args + (True, True))
    np.testing.assert_array_equal(out[6], ref[6])
    assert {0, 1, 2} <= set(out[6].tolist())
    for got, want in zip(out[:6], ref[:6]):
        _close(got, want)


def test_law_codes_and_arguments():
    assert law_code() == LAW_INCOMPRESSIBLE and law_code(0.46) == LAW_COMPRESSIBLE
    assert law_code(plasticity="deformation") == LAW_DEFORMATION
    assert law_code(plasticity="von-mises") == LAW_VON_MISES
    assert closure_code("si") == CLOSURE_SI and closure_code("script") == CLOSURE_SCRIPT
    with pytest.raises(ParameterError, match="plasticity"):
        law_code(plasticity="plastic")
    with pytest.raises(ParameterError, match="poisson_ratio"):
        law_code(0.3, "deformation")
    with pytest.raises(ParameterError, match="closure"):
        closure_code("fenics")
    p = ModelParameters(plasticity="deformation", yield_stress=0.3, hardening_exponent=2.5)
    assert law_arguments(p)[:4] == (LAW_DEFORMATION, INF, 0.3, 2.5)
    vm = ModelParameters(plasticity="von-mises", yield_stress=0.3, plastic_modulus=0.2)
    with pytest.raises(ParameterError, match="plasticity"):
        law_arguments(vm)   # the history-free kernels' arguments: von Mises needs film_law_k's
    assert film_law_arguments(vm)[:5] == (LAW_VON_MISES, INF, 0.3, 2.0, 0.2)
    assert film_law_arguments(p)[:4] == law_arguments(p)[:4]


@pytest.mark.parametrize("compiled", [False, True])
def test_law_of_packed_codes_is_law_code_of_the_names(compiled):
    """The packed vectors' rule (plastic code, compressibility flag; `law_of_k`, plain and compiled)
    gives the law code of the parameter names (`law_code`), for every law the parameters allow."""
    from chemomech.codes import PLASTIC_CODES

    rule = numba.njit(law_of_k) if compiled else law_of_k
    for plasticity, nu in ((None, None), (None, 0.3), ("deformation", None), ("von-mises", None)):
        assert rule(float(PLASTIC_CODES[plasticity]), nu is not None) == law_code(nu, plasticity)


# ------------------------------------------------------------------- 2D (Cartesian) kernels
def _rot(th):
    return np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])


CASES_2D = [(None, None, "script"), (None, None, "si"), (0.37, None, "script"), (0.46, None, "si"),
            (None, "deformation", None)]


@pytest.mark.parametrize("poisson_ratio, plasticity, closure", CASES_2D)
def test_film_stress_2d_is_the_polar_kernel_in_rotated_axisymmetric_states(poisson_ratio, plasticity, closure):
    """F = R diag(F_rr, F_tt) Q: the 2D kernel gives R diag(T_rr, T_tt) R^T of the polar kernel.

    R is the polar frame at a point (rotation of the current frame), Q any rotation of the
    reference frame (B = F_e F_e^T does not see it). Hoop compression primary (a_tt <= a_rr):
    the polar kernel itself; radial primary: the same for symmetric laws and the SI closure,
    the polar kernel with rr and tt swapped for the script closure (the roles of film_stress_2d_k).
    """
    if plasticity:
        p = ModelParameters(plasticity=plasticity, yield_stress=0.3)
    else:
        p = ModelParameters(critical_stress=2.08, closure=closure, poisson_ratio=poisson_ratio)
    args = law_arguments(p)
    rng = np.random.default_rng(6)
    n = 120
    Frr, Ftt, lam = rng.uniform(0.5, 2.5, n), rng.uniform(0.5, 2.5, n), rng.uniform(0.8, 2.0, n)
    th, ph = rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)
    phases = set()
    for i in range(n):
        F = _rot(th[i]) @ np.diag([Frr[i], Ftt[i]]) @ _rot(ph[i])
        g, Txx, Txy, Tyy, X, Y, q, phase = film_stress_2d_k(F[0, 0], F[0, 1], F[1, 0], F[1, 1], lam[i], *args,
                                                            True, True)
        a_rr, a_tt = Frr[i] / lam[i], Ftt[i] / lam[i]
        swapped = a_tt > a_rr and closure == "script"
        if swapped:
            g0, T_tt, T_rr, X0, Y0, q0, phase0 = film_stress_k(a_tt, a_rr, *args, True, True)
        else:
            g0, T_rr, T_tt, X0, Y0, q0, phase0 = film_stress_k(a_rr, a_tt, *args, True, True)
        T = _rot(th[i]) @ np.diag([T_rr, T_tt]) @ _rot(th[i]).T
        scale = 1 + abs(T_rr) + abs(T_tt)
        # rounding of B and its eigen decomposition: a few ulp of the stretches, times the stress's
        # sensitivity (at most ~ 10 here); 1e-12 of the stress scale
        np.testing.assert_allclose(np.array([Txx, Txy, Tyy]) / scale, [T[0, 0] / scale, T[0, 1] / scale,
                                   T[1, 1] / scale], rtol=0, atol=RTOL)
        _close([g, X, Y, q], [g0, X0, Y0, q0])
        assert phase == phase0
        phases.add(phase)
        if not swapped:
            # unrotated (B12 = 0): the polar kernel, T_xy = 0 exactly
            out = film_stress_2d_k(Frr[i], 0.0, 0.0, Ftt[i], lam[i], *args, True, True)
            ref = film_stress_k(a_rr, a_tt, *args, True, True)
            assert out[2] == 0.0 and out[7] == ref[6]
            _close(np.array(out)[[0, 1, 3, 4, 5, 6]], np.array(ref[:6]), 1e-13)
        if closure == "script":
            f2 = film_regime_2d_k(F[0, 0], F[0, 1], F[1, 0], F[1, 1], lam[i], *args[:5])
            _, s1, s2 = plane_stress_k(max(a_rr, a_tt), min(a_rr, a_tt), *args[:4])
            assert f2 == wrinkle_regime_k(s1, s2, args[4])
    if plasticity is None:
        assert phases == {0, 1, 2}


def test_film_stress_2d_isotropic_state():
    """At B = a^2 I (any rotation) the relaxed stress is isotropic: T = T_rr I, for both closures."""
    for closure in ("script", "si"):
        args = law_arguments(ModelParameters(critical_stress=0.5, closure=closure))
        for a in (0.6, 1.0, 1.3):
            F = a * _rot(0.7)
            g, Txx, Txy, Tyy, X, Y, q, phase = film_stress_2d_k(F[0, 0], F[0, 1], F[1, 0], F[1, 1], 1.0, *args,
                                                                True, True)
            g0, T_rr, T_tt, *_ = film_stress_k(a, a, *args, True, True)
            np.testing.assert_allclose([Txx, Txy, Tyy], [T_rr, 0.0, T_tt], rtol=1e-13, atol=1e-13 * abs(T_rr))


@pytest.mark.parametrize("yield_stress, modulus", [(0.2, 0.1), (1.5, 0.3), (INF, 0.1)])
def test_von_mises_kernel_matches_array_law(yield_stress, modulus):
    """Stress from a frozen history and the history after the return: `von_mises_stress` at each point.

    Histories drawn so that some points are inside the surface and some far outside (yielding),
    with hardening already accumulated; the elastic limit sigma_Y0 = inf keeps the history.
    """
    a, b = _stretches()
    rng = np.random.default_rng(7)
    h = PlasticHistory(rng.uniform(-0.3, 0.3, a.size), rng.uniform(-0.3, 0.3, a.size),
                       rng.uniform(0.0, 0.5, a.size), np.zeros(a.size, dtype=bool))
    g, srr, stt, new = von_mises_stress(a, b, h, yield_stress, modulus)
    out = _apply(von_mises_stress_k, a, b, h.plastic_rr, h.plastic_tt, h.cumulative, args=(yield_stress, modulus))
    for got, want in zip(out, (g, srr, stt, new.plastic_rr, new.plastic_tt, new.cumulative)):
        _close(got, want)
    np.testing.assert_array_equal(out[6].astype(bool), new.yielding)
    if np.isfinite(yield_stress):
        assert 0 < new.yielding.sum() < a.size   # both branches are exercised
    else:
        assert not new.yielding.any()


FILM_CASES = [dict(), dict(poisson_ratio=0.37), dict(plasticity="deformation", yield_stress=0.2),
              dict(critical_stress=2.08), dict(critical_stress=2.08, closure="si"),
              dict(critical_stress=2.08, poisson_ratio=0.46, closure="si")]


@pytest.mark.parametrize("case", FILM_CASES, ids=lambda c: ",".join(f"{k}={v}" for k, v in c.items()) or "elastic")
@pytest.mark.parametrize("lagged", [False, True])
def test_film_stress_array_law_is_what_the_kernel_mirrors(case, lagged):
    """`chemomech.film.film_stress` (the one array dispatch over the laws and the closure) against
    `film_stress_k` and `film_law_k` with the law arguments of the same parameters; with the script's
    lagged regime flags of another state where `lagged`."""
    p = ModelParameters(**case)
    a, b = _stretches(300, 11)
    b = b * 0.6
    kw = {k: getattr(p, k) for k in ("poisson_ratio", "plasticity", "yield_stress", "hardening_exponent",
                                     "critical_stress", "closure")}
    kw["wrinkle_shape"] = p.wrinkle_shape
    if lagged and (not p.wrinkling or p.closure != "script"):
        pytest.skip("the lagged regime belongs to the script closure")
    regime, flags = None, (np.ones(a.size, bool), np.ones(a.size, bool))
    if lagged:
        g0, s0rr, s0tt = plane_stress(a * 1.03, b * 1.05, p.poisson_ratio)   # the previous state
        regime = wrinkle_regime(s0rr, s0tt, p.critical_stress)
        flags = regime
    f = film_stress(a, b, regime=regime, **kw)
    out = [np.array(o) for o in zip(*(film_stress_k(x, y, *law_arguments(p), bool(w), bool(z))
                                      for x, y, w, z in zip(a, b, *flags)))]
    for got, want in zip(out[:3], (f.gamma, f.T_rr, f.T_tt)):
        _close(got, want)
    _close(out[3], f.amplitude**2)
    _close(out[4], f.shape**2)
    _close(out[5], f.friction_factor)
    np.testing.assert_array_equal(out[6], f.phase)
    if p.wrinkling:
        assert {0, 1, 2} <= set(out[6].tolist())
    full = [np.array(o) for o in zip(*(film_law_k(x, y, *FilmLaw.of(p).kernel_arguments(), 0.0, 0.0, 0.0,
                                                  bool(w), bool(z)) for x, y, w, z in zip(a, b, *flags)))]
    for got, want in zip(full[:7], out):
        np.testing.assert_array_equal(got, want)   # film_stress_k is film_law_k without a history
    _close(full[7], f.s0_rr)
    _close(full[8], f.s0_tt)


@pytest.mark.parametrize("yield_stress", [0.2, INF])
def test_film_law_kernel_von_mises_is_the_array_law(yield_stress):
    """`film_law_k` with the von Mises code: the array law's stress and the history after the return
    (`chemomech.film.FilmLaw.stress`), from histories that put points inside and outside the surface."""
    rng = np.random.default_rng(13)
    a, b = np.exp(rng.normal(0, 0.1, 200)), np.exp(rng.normal(0, 0.1, 200))   # near the surface sigma_Y0 = 0.2
    h = PlasticHistory(rng.normal(0, 0.1, a.size), rng.normal(0, 0.1, a.size), np.abs(rng.normal(0, 0.2, a.size)),
                       np.zeros(a.size, bool))
    law = FilmLaw(plasticity="von-mises", yield_stress=yield_stress, plastic_modulus=0.15)
    f = law.stress(a, b, h)
    out = [np.array(o) for o in zip(*(film_law_k(x, y, *law.kernel_arguments(), h1, h2, hc, True, True)
                                      for x, y, h1, h2, hc in zip(a, b, *h[:3])))]
    for got, want in zip(out[:3] + out[7:12], (f.gamma, f.T_rr, f.T_tt, f.s0_rr, f.s0_tt, *f.history[:3])):
        _close(got, want)
    np.testing.assert_array_equal(out[12], f.history.yielding)
    if np.isfinite(yield_stress):
        assert 0 < out[12].sum() < a.size
    np.testing.assert_array_equal(out[5], np.ones(a.size))
    pre = [np.array(o) for o in zip(*(film_prestress_k(x, y, *law.kernel_arguments()[:5], h1, h2, hc)
                                      for x, y, h1, h2, hc in zip(a, b, *h[:3])))]
    for got, want in zip(pre, [out[0]] + out[7:13]):   # the law's half of film_law_k
        np.testing.assert_array_equal(got, want)


def test_film_law_2d_von_mises_is_the_polar_kernel_in_rotated_states():
    """F = R diag(F_rr, F_tt) Q with a_tt <= a_rr: `film_law_2d_k` gives R diag(T_rr, T_tt) R^T and the
    history of `film_law_k` (E^p_1, E^p_2 along a1 = a_rr, a2 = a_tt)."""
    rng = np.random.default_rng(8)
    law = FilmLaw(plasticity="von-mises", yield_stress=0.2, plastic_modulus=0.1).kernel_arguments()
    for _ in range(80):
        lam = rng.uniform(0.8, 2.0)
        Ftt = rng.uniform(0.5, 2.0)
        Frr = Ftt * rng.uniform(1.01, 1.8)
        th, ph = rng.uniform(-np.pi, np.pi, 2)
        h = rng.normal(0, 0.1, 2).tolist() + [abs(rng.normal(0, 0.2))]
        F = _rot(th) @ np.diag([Frr, Ftt]) @ _rot(ph)
        out = film_law_2d_k(F[0, 0], F[0, 1], F[1, 0], F[1, 1], lam, *law, *h, True, True)
        ref = film_law_k(Frr / lam, Ftt / lam, *law, *h, True, True)
        T = _rot(th) @ np.diag(ref[1:3]) @ _rot(th).T
        np.testing.assert_allclose([out[1], out[2], out[3]], [T[0, 0], T[0, 1], T[1, 1]], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(out[8:13], ref[7:12], rtol=1e-9, atol=1e-12)
        assert out[13] == ref[12]


def test_film_stress_von_mises_is_the_history_law():
    a, b = _stretches(100, 3)
    h = PlasticHistory(np.full(a.size, 0.05), np.full(a.size, -0.02), np.full(a.size, 0.1), np.zeros(a.size, bool))
    f = film_stress(a, b, plasticity="von-mises", yield_stress=0.2, plastic_modulus=0.1, history=h)
    g, srr, stt, new = von_mises_stress(a, b, h, 0.2, 0.1)
    np.testing.assert_array_equal(f.sigma_rr, srr)
    np.testing.assert_array_equal(f.history.cumulative, new.cumulative)
    np.testing.assert_array_equal(f.friction_factor, np.ones(a.size))
