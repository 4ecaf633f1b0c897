"""Material-point checks of `chemomech.plasticity` (docs/model.md section 10): closed forms under
uniaxial and equibiaxial loading, the von Mises return map and tangent, unloading and hysteresis,
the elastic limit, and the derivatives against finite differences."""

import math

import numpy as np
import pytest

from chemomech import ModelParameters, ParameterError, PlasticHistory, PlasticLaw, plane_stress, return_map
from chemomech.plasticity import deviatoric_deformation, equivalent_stress

SY, G, N = 0.2, 0.1, 2.0


def uniaxial(lam):
    """F_e = diag(lam, lam^-1/2): sigma_tt = sigma_zz = 0, e = |lam^2 - 1/lam|."""
    lam = np.asarray(lam, dtype=float)
    return lam, lam**-0.5, np.abs(lam**2 - 1 / lam)


def equibiaxial(lam):
    """F_e = diag(lam, lam): sigma_rr = sigma_tt, e = |lam^2 - lam^-4|."""
    lam = np.asarray(lam, dtype=float)
    return lam, lam, np.abs(lam**2 - lam**-4)


def cardano(e, sy=SY):
    """The real root of s + s^3/sy^2 = e (deformation theory with n = 2), in closed form."""
    p, q = sy**2, -(sy**2) * e
    disc = np.sqrt(q * q / 4 + p**3 / 27)
    return np.cbrt(-q / 2 + disc) + np.cbrt(-q / 2 - disc)


def von_mises_monotone(e, sy=SY, g=G):
    return np.where(e <= sy, e, sy + g / (1 + g) * (e - sy))


def drive(law, path, kind=uniaxial):
    """Stress |sigma| (signed by the elastic stress) along a path of stretches, history carried."""
    h = law.initial_history(1)
    out = []
    for lam in path:
        a, b, _ = kind(np.array([lam]))
        _, srr, stt = law.plane_stress(a, b, h)
        out.append(float(srr[0]))
        h = law.update(a, b, h)
    return np.array(out)


@pytest.mark.parametrize("kind", [uniaxial, equibiaxial])
def test_deformation_theory_matches_its_closed_form(kind):
    law = PlasticLaw("deformation", SY, hardening_exponent=N)
    lam = np.linspace(0.6, 1.6, 41)
    a, b, e = kind(lam)
    _, srr, stt = law.plane_stress(a, b)
    sel, ref = plane_stress(a, b)[1:], cardano(e)
    np.testing.assert_allclose(np.abs(srr), ref, rtol=1e-12, atol=1e-15)
    assert np.all(np.sign(srr) == np.sign(sel[0]))                 # co-linear with the elastic stress
    if kind is uniaxial:
        np.testing.assert_allclose(stt, 0.0, atol=1e-12)
    else:
        np.testing.assert_allclose(stt, srr, rtol=1e-14)


@pytest.mark.parametrize("kind", [uniaxial, equibiaxial])
@pytest.mark.parametrize("direction", [1, -1], ids=["tension", "compression"])
def test_von_mises_monotone_loading_matches_its_closed_form(kind, direction):
    """Proportional loading: the radial return is exact whatever the increment (coarse and fine paths)."""
    law = PlasticLaw("von-mises", SY, plastic_modulus=G)
    for steps in (3, 60):
        path = 1 + direction * np.linspace(0, 0.3, steps)[1:]
        s = drive(law, path, kind)
        np.testing.assert_allclose(np.abs(s), von_mises_monotone(kind(path)[2]), rtol=1e-12)


def test_return_map_ends_on_the_hardened_surface_with_tangent_G_over_1_plus_G():
    rng = np.random.default_rng(1)
    E = rng.normal(size=(3, 200)) * 0.5
    E -= E.mean(axis=0)                                            # deviatoric
    h = PlasticHistory(0.05 * rng.normal(size=200), 0.05 * rng.normal(size=200), 0.3 * rng.random(200),
                       np.zeros(200, bool))
    rm = return_map(*E, h, SY, G)
    se = equivalent_stress(rm.s_rr, rm.s_tt, rm.s_zz)
    y = rm.history.yielding
    assert 20 < y.sum() < 200
    np.testing.assert_allclose(se[y], SY + G * rm.history.cumulative[y], rtol=1e-12)
    assert np.all(se[~y] <= SY + G * h.cumulative[~y])
    np.testing.assert_array_equal(rm.history.cumulative[~y], h.cumulative[~y])
    # tangent along the stress while yielding: d sigma_e / d e = G'/(1 + G')
    law = PlasticLaw("von-mises", SY, plastic_modulus=G)
    s = drive(law, np.linspace(1, 0.7, 61)[1:], equibiaxial)
    e = equibiaxial(np.linspace(1, 0.7, 61)[1:])[2]
    slope = np.diff(np.abs(s)) / np.diff(e)
    np.testing.assert_allclose(slope[e[1:] > SY + 0.05], G / (1 + G), rtol=1e-10)
    assert law.tangent_ratio == pytest.approx(G / (1 + G))


def test_unloading_is_elastic_and_a_cycle_shows_hysteresis():
    law = PlasticLaw("von-mises", SY, plastic_modulus=G)
    up = np.linspace(1.0, 1.3, 31)
    path = np.concatenate([up, up[::-1][1:]])
    s = drive(law, path)
    e_signed = path**2 - 1 / path
    down = slice(len(up) - 1, None)
    # elastic unloading: slope 1 in e while |s| stays inside the surface (the reverse yield is far)
    sd, ed = s[down], e_signed[down]
    inside = np.abs(sd) < SY
    np.testing.assert_allclose(np.diff(sd)[inside[1:]], np.diff(ed)[inside[1:]], rtol=1e-10)
    # back at zero deformation a compressive residual stress remains, and the loop encloses area
    assert s[-1] < -0.05
    area = -np.trapezoid(s, e_signed)                             # closed path: signed area of the loop
    assert abs(area) > 0.05
    # deformation theory is one-to-one: unloading retraces loading, nothing left
    d = drive(PlasticLaw("deformation", SY, hardening_exponent=N), path)
    np.testing.assert_allclose(d[down], d[: len(up)][::-1], rtol=1e-13)
    assert abs(d[-1]) < 1e-12 and abs(np.trapezoid(d, e_signed)) < 1e-12


@pytest.mark.parametrize("kind", ["deformation", "von-mises"])
def test_infinite_yield_stress_recovers_the_elastic_stresses_exactly(kind):
    law = PlasticLaw(kind)
    a = np.linspace(0.5, 1.5, 23)
    b = 1.2 - 0.4 * a
    h = law.initial_history(a.size)
    for x, y in zip(law.plane_stress(a, b, h), plane_stress(a, b)):
        np.testing.assert_array_equal(x, y)


def test_large_exponent_caps_the_von_mises_stress_near_the_yield_stress():
    law = PlasticLaw("deformation", SY, hardening_exponent=60.0)
    lam = np.linspace(0.3, 0.9, 30)
    a, b, e = equibiaxial(lam)
    _, srr, _ = law.plane_stress(a, b)
    se = np.abs(srr)
    # up to e = 600 sigma_Y0: x (1 + x^60) = 600 gives x = 1.11; with n = 2 it would be 8.4
    assert e.max() > 500 * SY
    assert np.all(se < SY * 1.12) and np.all(se[e > 2 * SY] > SY * 0.99)
    _, s2, _ = PlasticLaw("deformation", SY, hardening_exponent=2.0).plane_stress(a, b)
    assert abs(s2[0]) > 8 * SY


@pytest.mark.parametrize("law", [PlasticLaw("deformation", SY, hardening_exponent=N),
                                 PlasticLaw("deformation", SY, hardening_exponent=1.5),
                                 PlasticLaw("von-mises", SY, plastic_modulus=G)], ids=["n2", "n1.5", "vm"])
def test_piola_derivatives_match_finite_differences(law):
    F = np.array([1.3, 0.7, 2.0, 1.1])
    T = np.array([0.8, 0.6, 1.5, 1.1])
    L = np.array([1.2, 1.1, 1.4, 1.0])
    h = law.initial_history(4)
    if h is not None:
        h = law.update(0.9 * F / L, 1.05 * T / L, h)
    d = law.piola_stress_derivatives(F, T, L, h)
    args = [F, T, L]
    for i, x in enumerate(("Frr", "Ftt", "lam")):
        eps = 1e-6 * args[i]
        up, dn = list(args), list(args)
        up[i], dn[i] = args[i] + eps, args[i] - eps
        su, sd = law.piola_stress(*up, history=h), law.piola_stress(*dn, history=h)
        for k, key in enumerate(("rr_", "tt_")):
            np.testing.assert_allclose(d[key + x], (su[k] - sd[k]) / (2 * eps), rtol=1e-6, atol=1e-8)


def test_deviatoric_measures():
    E = deviatoric_deformation(1.2, 0.9)
    assert sum(E) == pytest.approx(0.0, abs=1e-15)
    _, srr, stt = plane_stress(1.2, 0.9)
    assert srr == pytest.approx(E[0] - E[2]) and stt == pytest.approx(E[1] - E[2])


@pytest.mark.parametrize("kwargs, name", [
    (dict(plasticity="plastic"), "plasticity"),
    (dict(plasticity="von-mises", yield_stress=0.0), "yield_stress"),
    (dict(plasticity="von-mises", yield_stress=-1.0), "yield_stress"),
    (dict(plasticity="von-mises", yield_stress=math.nan), "yield_stress"),
    (dict(yield_stress=0.2), "yield_stress"),
    (dict(plasticity="deformation", hardening_exponent=1.0), "hardening_exponent"),
    (dict(plasticity="deformation", hardening_exponent=500.0), "hardening_exponent"),
    (dict(plasticity="von-mises", plastic_modulus=0.0), "plastic_modulus"),
    (dict(plasticity="von-mises", plastic_modulus=1.0), "plastic_modulus"),
    (dict(plasticity="von-mises", poisson_ratio=0.3), "poisson_ratio"),
    (dict(plasticity="deformation", critical_stress=2.0), "critical_stress"),
    (dict(growth_until=0.0), "growth_until"),
])
def test_bad_parameters_are_named(kwargs, name):
    with pytest.raises(ParameterError, match=name) as err:
        ModelParameters(**kwargs)
    assert err.value.name == name
