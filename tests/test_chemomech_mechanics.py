"""Analytic checks of the kinematics and the neo-Hookean plane-stress laws."""

import numpy as np
import pytest

from chemomech import kinematics, piola_stress, piola_stress_derivatives, plane_stress
from chemomech.mechanics import (
    compressible_sigma_zz,
    compressible_stress,
    compressible_vertical_stretch,
    incompressible_stress,
    lame_ratio,
)


@pytest.mark.parametrize("nu", [None, 0.2, 0.3, 0.45])
def test_stress_free_at_identity(nu):
    g, srr, stt = plane_stress(np.ones(3), np.ones(3), nu)
    np.testing.assert_allclose(g, 1.0, atol=1e-14)
    np.testing.assert_allclose(srr, 0.0, atol=1e-14)
    np.testing.assert_allclose(stt, 0.0, atol=1e-14)


def test_pure_growth_is_stress_free():
    # F = lambda_g I gives F_e = I: no stress, J_e = 1, whatever lambda_g
    lam = np.array([1.0, 1.7, 3.2])
    k = kinematics(lam, lam, lam)
    np.testing.assert_allclose(k.Je, 1.0)
    S_rr, S_tt = piola_stress(lam, lam, lam)
    np.testing.assert_allclose(S_rr, 0.0, atol=1e-13)
    np.testing.assert_allclose(S_tt, 0.0, atol=1e-13)


def test_incompressible_uniaxial_by_hand():
    # plane stress, stretch a in rr, the tt stretch chosen so sigma_tt = 0:
    # sigma_tt = b^2 - 1/(a b)^2 = 0  ->  b = a^(-1/2), gamma = a^(-1/2),
    # sigma_rr = a^2 - 1/a (the classical incompressible neo-Hookean uniaxial result)
    a = np.array([0.8, 1.1, 1.5])
    b = a**-0.5
    g, srr, stt = incompressible_stress(a, b)
    np.testing.assert_allclose(stt, 0.0, atol=1e-14)
    np.testing.assert_allclose(g, a**-0.5, rtol=1e-14)
    np.testing.assert_allclose(srr, a**2 - 1 / a, rtol=1e-14)


def test_incompressible_equibiaxial_by_hand():
    # F_e = a I: gamma = a^-2, sigma = a^2 - a^-4 in both directions
    a = np.array([0.7, 0.9, 1.2])
    g, srr, stt = incompressible_stress(a, a)
    np.testing.assert_allclose(g, a**-2)
    np.testing.assert_allclose(srr, a**2 - a**-4)
    np.testing.assert_allclose(stt, a**2 - a**-4)


def test_compressible_equibiaxial_small_strain_modulus():
    # linearised plane stress: sigma = E/(1-nu) eps for equibiaxial strain eps, E = 2(1+nu) G
    nu, eps = 0.3, 1e-6
    _, srr, stt = plane_stress(1 + eps, 1 + eps, nu)
    expected = 2 * (1 + nu) / (1 - nu) * eps
    np.testing.assert_allclose(srr, expected, rtol=1e-4)
    np.testing.assert_allclose(stt, expected, rtol=1e-4)


@pytest.mark.parametrize("nu", [0.1, 0.3, 0.49])
def test_compressible_sigma_zz_vanishes(nu):
    rng = np.random.default_rng(1)
    frr = rng.uniform(0.5, 1.5, 200)
    ftt = rng.uniform(0.5, 1.5, 200)
    L = lame_ratio(nu)
    g, _, _ = compressible_stress(frr, ftt, L)
    np.testing.assert_allclose(compressible_sigma_zz(frr, ftt, g, L), 0.0, atol=1e-12)


def test_compressible_tends_to_incompressible():
    # as nu -> 1/2 (Lambda -> inf) the error decays like 1/Lambda (first order)
    frr, ftt = np.array([0.7, 0.9, 1.3]), np.array([0.8, 0.6, 1.1])
    _, srr_i, stt_i = incompressible_stress(frr, ftt)
    lams, errs = [], []
    for nu in [0.45, 0.49, 0.499, 0.4999, 0.49999]:
        L = lame_ratio(nu)
        _, srr, stt = compressible_stress(frr, ftt, L)
        lams.append(L)
        errs.append(max(np.max(np.abs(srr - srr_i)), np.max(np.abs(stt - stt_i))))
    slope = np.polyfit(np.log(lams), np.log(errs), 1)[0]
    assert np.all(np.diff(errs) < 0)
    assert slope == pytest.approx(-1.0, abs=0.1)


def test_vertical_stretch_solver_converges_for_extreme_strains():
    je = np.logspace(-3, 3, 50)
    for L in [0.1, 10.0, 1e6]:
        g = compressible_vertical_stretch(je, L)
        res = g**2 - 1 + L * np.log(g * je)
        np.testing.assert_allclose(res, 0.0, atol=1e-9 * max(1.0, L))


def test_piola_matches_cauchy_definition():
    rng = np.random.default_rng(2)
    frr, ftt, lam = rng.uniform(0.6, 2, 50), rng.uniform(0.6, 2, 50), rng.uniform(1, 2, 50)
    for nu in [None, 0.3]:
        g, srr, stt = plane_stress(frr / lam, ftt / lam, nu)
        S_rr, S_tt = piola_stress(frr, ftt, lam, nu)
        np.testing.assert_allclose(S_rr, g * srr * ftt, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(S_tt, g * stt * frr, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("nu", [None, 0.3])
def test_piola_derivatives_against_finite_differences(nu):
    rng = np.random.default_rng(3)
    x = [rng.uniform(0.6, 2, 20), rng.uniform(0.6, 2, 20), rng.uniform(1, 2, 20)]
    d = piola_stress_derivatives(*x, nu)
    for i, name in enumerate(("Frr", "Ftt", "lam")):
        h = 1e-5
        up, dn = list(x), list(x)
        up[i] = x[i] + h
        dn[i] = x[i] - h
        Su, Sd = piola_stress(*up, nu), piola_stress(*dn, nu)
        np.testing.assert_allclose(d["rr_" + name], (Su[0] - Sd[0]) / (2 * h), rtol=1e-5, atol=1e-7)
        np.testing.assert_allclose(d["tt_" + name], (Su[1] - Sd[1]) / (2 * h), rtol=1e-5, atol=1e-7)


def test_anisotropy_sign_and_limits():
    from chemomech import anisotropy

    # hoop compression stronger than radial -> alpha > 0; isotropic -> 0; pure hoop -> 1
    assert anisotropy(-0.5, -1.0) > 0
    assert anisotropy(-1.0, -1.0) == 0
    assert anisotropy(0.0, -1.0) == pytest.approx(1.0)
    assert anisotropy(0.0, 0.0) == 0
