"""Wrinkling closures: the SI's invariants for both closures, where they agree and where they differ,
the script's formulas verbatim, brute-force minimisation of the Landau energy, analytic derivatives."""

import numpy as np
import pytest

from chemomech import (ModelParameters, ParameterError, critical_stress, friction_factor, landau_energy,
                       wrinkle_closure, wrinkle_closure_derivatives, wrinkle_regime)
from chemomech.wrinkling import CLOSURES, DEFAULT_CLOSURE

SC = 0.8  # critical stress used in these checks (any positive value)


def _closure(srr, stt, closure, sc=SC, gamma=1.7, **kw):
    return wrinkle_closure(srr, stt, sc, closure=closure, vertical_stretch=gamma, **kw)


def _hoop_primary(n=2000, seed=0):
    """Random compressive pre-stresses with |s_rr| <= |s_tt| (every scene of the paper)."""
    rng = np.random.default_rng(seed)
    stt = -rng.uniform(0, 5 * SC, n)
    return stt * rng.uniform(0, 1, n), stt


def script_literal(srr, stt, sc, srr_old=None, stt_old=None):
    """The published script's expressions, transcribed verbatim (X = Asq_positive, Y = Ssq_positive)."""
    if srr_old is None:
        srr_old, stt_old = srr, stt
    D, D12 = -stt - sc, srr - stt
    D_old, D12_old = -stt_old - sc, srr_old - stt_old
    with np.errstate(divide="ignore", invalid="ignore"):
        Ssq = (D - 2.0 * D12) / (D + D12)
        Ssq_E = np.where(D_old - 2.0 * D12_old >= 0, Ssq, 0.0)
        Asq = (D - D12 * Ssq_E / (1 + Ssq_E)) / (1 - Ssq_E / ((1 + Ssq_E) ** 2))
    Asq_E = np.where(D_old >= 0, Asq, 0.0)
    X = np.where(Asq_E >= 0, Asq_E, 0.0)
    Y = np.where(Ssq_E >= 0, Ssq_E, 0.0)
    return X, Y, srr + X * (0.5 + Y) / (1 + Y), stt + X * (1 + 0.5 * Y) / (1 + Y)


# ------------------------------------------------------------------ invariants of both closures
@pytest.mark.parametrize("closure", CLOSURES)
def test_flat_below_critical_stress(closure):
    stt = -np.linspace(0, SC, 20)
    srr = 0.7 * stt
    w = _closure(srr, stt, closure)
    assert np.all(w.amplitude == 0) and np.all(w.shape == 0) and np.all(w.phase == 0)
    np.testing.assert_array_equal(w.sigma_tt, stt)
    np.testing.assert_array_equal(w.sigma_rr, srr)
    np.testing.assert_array_equal(w.friction_factor, 1.0)


@pytest.mark.parametrize("closure", CLOSURES)
def test_primary_bifurcation_relaxes_hoop_stress_to_critical(closure):
    stt = -np.linspace(SC * 1.01, 3 * SC, 30)
    srr = -0.1 * np.abs(stt)  # strongly anisotropic: stripes
    w = _closure(srr, stt, closure)
    assert np.all(w.phase == 1) and np.all(w.shape == 0)
    np.testing.assert_array_equal(w.sigma_tt, -SC)
    # amplitude grows as sqrt(|s_tt| - sigma_c) (SI), the same in both normalisations: A~^2 = D
    np.testing.assert_allclose(w.amplitude, np.sqrt(np.abs(stt) - SC), rtol=1e-14)
    np.testing.assert_allclose(w.sigma_rr, srr + 0.5 * (np.abs(stt) - SC), rtol=1e-14)


@pytest.mark.parametrize("closure", CLOSURES)
def test_secondary_bifurcation_relaxes_both_stresses(closure):
    rng = np.random.default_rng(0)
    stt = -rng.uniform(SC, 4 * SC, 500)
    srr = stt * rng.uniform(0, 1, 500)
    w = _closure(srr, stt, closure)
    zig = 2 * np.abs(srr) > np.abs(stt) + SC
    assert zig.any() and (~zig).any()
    np.testing.assert_array_equal(w.phase == 2, zig)
    np.testing.assert_array_equal(w.sigma_tt[zig], -SC)
    np.testing.assert_array_equal(w.sigma_rr[zig], -SC)
    assert np.all(w.shape[zig] > 0) and np.all(w.shape[zig] <= 1)
    assert np.all(w.shape[~zig] == 0)


@pytest.mark.parametrize("closure", CLOSURES)
def test_zigzag_threshold_is_continuous(closure):
    # just below and above 2|s_rr| = |s_tt| + sigma_c the shape is ~0 and the stresses match
    stt = -2.0 * SC
    srr_star = -(abs(stt) + SC) / 2
    lo = _closure(srr_star * (1 - 1e-7), stt, closure)
    hi = _closure(srr_star * (1 + 1e-7), stt, closure)
    assert lo.phase == 1 and hi.phase == 2
    assert hi.shape < 1e-3
    assert abs(lo.amplitude - hi.amplitude) < 1e-6
    assert abs(lo.sigma_rr - hi.sigma_rr) < 1e-6


@pytest.mark.parametrize("closure", CLOSURES)
def test_isotropic_prestress_gives_isotropic_relaxed_stress_and_S_equal_one(closure):
    s = -np.linspace(1.01 * SC, 5 * SC, 10)
    w = _closure(s, s, closure)
    np.testing.assert_allclose(w.shape, 1.0, rtol=1e-12)
    np.testing.assert_array_equal(w.sigma_rr, w.sigma_tt)
    np.testing.assert_allclose(w.sigma_tt, -SC, rtol=1e-12)


# ------------------------------------------------------------------ where the closures agree
def test_closures_share_the_flat_region_and_both_regime_boundaries():
    srr, stt = _hoop_primary(4000)
    si, sc_ = _closure(srr, stt, "si"), _closure(srr, stt, "script")
    np.testing.assert_array_equal(si.phase, sc_.phase)
    flat = si.phase == 0
    assert flat.any() and (si.phase == 1).any() and (si.phase == 2).any()
    np.testing.assert_array_equal(flat, np.abs(stt) <= SC)                     # onset: Delta = 0
    np.testing.assert_array_equal(si.phase == 2, 2 * np.abs(srr) > np.abs(stt) + SC)   # zigzag threshold
    for w in (si, sc_):
        np.testing.assert_array_equal(w.sigma_rr[flat], srr[flat])
        np.testing.assert_array_equal(w.sigma_tt[flat], stt[flat])
        np.testing.assert_array_equal(w.amplitude[flat], 0.0)
    # in stripes the two closures are the same closure
    st = si.phase == 1
    np.testing.assert_allclose(sc_.amplitude[st], si.amplitude[st], rtol=1e-14)
    np.testing.assert_array_equal(sc_.sigma_rr[st], si.sigma_rr[st])


def test_closures_differ_in_normalisation_inside_the_zigzag_region():
    D = np.linspace(0.1, 3.0, 15)
    s = -(SC + D)
    gamma = np.linspace(1.0, 7.0, 15)
    si, sc_ = _closure(s, s, "si", gamma=gamma), _closure(s, s, "script", gamma=gamma)
    np.testing.assert_allclose(sc_.amplitude**2, 4 * D / 3, rtol=1e-13)
    np.testing.assert_allclose(si.amplitude**2, 2 * D / 9, rtol=1e-13)
    # friction: SI's q - 1 is gamma^2/2 times the script's, for isotropic pre-stress ...
    np.testing.assert_allclose(si.friction_factor - 1, 0.5 * gamma**2 * (sc_.friction_factor - 1), rtol=1e-12)
    # ... and in stripes
    srr = -0.1 * np.abs(s)
    si, sc_ = _closure(srr, s, "si", gamma=gamma), _closure(srr, s, "script", gamma=gamma)
    assert np.all(si.phase == 1)
    np.testing.assert_allclose(si.friction_factor - 1, 0.5 * gamma**2 * (sc_.friction_factor - 1), rtol=1e-12)


# ------------------------------------------------------------------ the script closure itself
def test_script_closure_is_the_published_formulas():
    srr, stt = _hoop_primary(4000, seed=3)
    for sc in (SC, 2.0):
        X, Y, sig_rr, sig_tt = script_literal(srr, stt, sc)
        w = wrinkle_closure(srr, stt, sc, closure="script")
        np.testing.assert_allclose(w.amplitude**2, X, atol=1e-13)
        np.testing.assert_allclose(w.shape**2, np.minimum(Y, 1.0), atol=1e-13)
        np.testing.assert_allclose(w.sigma_rr, sig_rr, atol=1e-13)
        np.testing.assert_allclose(w.sigma_tt, sig_tt, atol=1e-13)


def test_script_closure_with_previous_step_regime():
    """Lagged flags delay entering a regime by one step; leaving one is immediate (the script's behaviour)."""
    srr, stt = _hoop_primary(4000, seed=4)
    rng = np.random.default_rng(5)
    srr_old, stt_old = srr * rng.uniform(0.9, 1.1, srr.size), stt * rng.uniform(0.9, 1.1, srr.size)
    lagged = wrinkle_closure(srr, stt, SC, closure="script", regime=wrinkle_regime(srr_old, stt_old, SC))
    current = wrinkle_closure(srr, stt, SC, closure="script")
    X, Y, sig_rr, sig_tt = script_literal(srr, stt, SC, srr_old, stt_old)
    # where a stale zigzag flag meets a state below the zigzag threshold the script feeds its
    # negative Y into X (documented departure: Y is clipped first here); elsewhere all agrees
    stale = wrinkle_regime(srr_old, stt_old, SC).zigzag & (2 * np.abs(srr) < np.abs(stt) + SC)
    assert stale.any() and (~stale).sum() > 3500
    np.testing.assert_allclose(lagged.sigma_tt[~stale], sig_tt[~stale], atol=1e-13)
    np.testing.assert_allclose(lagged.sigma_rr[~stale], sig_rr[~stale], atol=1e-12)
    np.testing.assert_allclose(lagged.amplitude[~stale] ** 2, X[~stale], atol=1e-12)
    np.testing.assert_array_equal(lagged.sigma_tt[stale & (lagged.phase > 0)], -SC)
    entering = (lagged.phase < current.phase)
    leaving = (lagged.phase > current.phase)
    assert entering.any() and not leaving.any()
    assert np.all(np.abs(stt_old[entering & (current.phase == 1)]) < SC)
    # the same pre-stress as "previous" is the current-state closure
    same = wrinkle_closure(srr, stt, SC, closure="script", regime=wrinkle_regime(srr, stt, SC))
    np.testing.assert_array_equal(same.sigma_rr, current.sigma_rr)
    np.testing.assert_array_equal(same.amplitude, current.amplitude)


def test_script_shape_is_clipped_to_one_where_radial_compression_dominates():
    stt, srr = -2.0 * SC, -2.2 * SC  # |s_rr| slightly above |s_tt|: Y > 1 in the script
    X, Y, _, _ = script_literal(np.array(srr), np.array(stt), SC)
    assert Y > 1
    w = wrinkle_closure(srr, stt, SC, closure="script")
    assert w.shape == 1.0 and w.sigma_rr == w.sigma_tt == -SC
    assert w.amplitude**2 == pytest.approx(X, rel=1e-13)


# ------------------------------------------------------------------ SI closure: Landau energy
def test_si_closure_is_the_minimiser_of_the_landau_energy():
    # brute force over a fine (A, S) grid for a grid of pre-stresses
    A = np.linspace(0, 2.5, 1201)[:, None]
    S = np.linspace(0, 1, 801)[None, :]
    for c_tt in np.linspace(0.5 * SC, 3 * SC, 7):
        for ratio in np.linspace(0, 1, 7):
            stt, srr = -c_tt, -ratio * c_tt
            E = landau_energy(A, S, stt, srr, SC)
            i, j = np.unravel_index(np.argmin(E), E.shape)
            w = wrinkle_closure(srr, stt, SC, closure="si")
            e_closure = landau_energy(w.amplitude, w.shape, stt, srr, SC)
            # the closure's energy is never above the grid minimum (it is the exact minimiser) ...
            assert e_closure <= E[i, j] + 1e-12
            # ... and the grid minimiser is within grid resolution of it
            assert abs(A[i, 0] - w.amplitude) < 5e-3
            if w.amplitude > 0.05:
                assert abs(S[0, j] - w.shape) < 2e-2


def test_main_text_equation_4_alone_does_not_satisfy_invariants():
    # documents why the closure keeps the S^4 term: minimising main Eq. 4 verbatim for an
    # isotropic pre-stress does not relax the stresses to -sigma_c
    A = np.linspace(0, 2.5, 1001)[:, None]
    S = np.linspace(0, 1, 401)[None, :]
    s = -2 * SC
    E = landau_energy(A, S, s, s, SC, complete=False)
    i, j = np.unravel_index(np.argmin(E), E.shape)
    a2, s2 = A[i, 0] ** 2, S[0, j] ** 2
    b = 2 / 3
    relaxed_tt = s + a2 * (1 + (3 * b + 1.5) * s2)
    assert abs(relaxed_tt + SC) > 0.1


# ------------------------------------------------------------------ derivatives, friction, input
@pytest.mark.parametrize("closure", CLOSURES)
def test_derivatives_match_central_differences(closure):
    rng = np.random.default_rng(7)
    stt = -rng.uniform(0, 4 * SC, 3000)
    srr = stt * rng.uniform(-0.3, 1.2, stt.size)
    g = rng.uniform(1, 6, stt.size)
    d = wrinkle_closure_derivatives(srr, stt, SC, closure=closure, vertical_stretch=g)
    h = 1e-6
    for name, step in (("srr", (h, 0, 0)), ("stt", (0, h, 0)), ("gamma", (0, 0, h))):
        up = _closure(srr + step[0], stt + step[1], closure, gamma=g + step[2])
        dn = _closure(srr - step[0], stt - step[1], closure, gamma=g - step[2])
        same = up.phase == dn.phase  # away from the (non-differentiable) regime boundaries
        assert same.mean() > 0.99
        for key, i in (("rr", 2), ("tt", 3), ("q", 4)):
            fd = (up[i] - dn[i]) / (2 * h)
            exact = d.get(f"{key}_{name}", 0.0)  # the relaxed stresses do not depend on gamma
            np.testing.assert_allclose(np.broadcast_to(exact, fd.shape)[same], fd[same], atol=1e-8, err_msg=f"{key}_{name}")


def test_friction_factor_and_critical_stress():
    assert friction_factor(0.0, 0.3, closure="si") == 1.0
    assert friction_factor(1.0, 0.0, closure="si") == pytest.approx(1.25)
    assert friction_factor(1.0, 1.0, closure="si") == pytest.approx(1 + 0.25 * (1 + 3 * (2 / 3 + 1)))
    assert friction_factor(1.0, 0.7, closure="script", vertical_stretch=2.0) == pytest.approx(1.125)
    assert critical_stress(1 / 3) == pytest.approx(1.0)
    assert critical_stress(8 / 3) == pytest.approx(4.0)


def test_closure_choice_is_validated():
    assert DEFAULT_CLOSURE == "script" and ModelParameters().closure == "script"
    for bad in ("SI", "fenics", None):
        with pytest.raises(ParameterError, match="closure") as info:
            ModelParameters(closure=bad)
        assert "'si'" in str(info.value) and "'script'" in str(info.value)
        with pytest.raises(ParameterError, match="closure"):
            wrinkle_closure(-1.0, -2.0, SC, closure=bad)
    with pytest.raises(ParameterError, match="vertical_stretch"):
        friction_factor(1.0, 0.0, closure="script")
    with pytest.raises(ParameterError, match="regime"):
        wrinkle_closure(-1.0, -2.0, SC, closure="si", regime=wrinkle_regime(-1.0, -2.0, SC))
    assert wrinkle_closure(-1.0, -2.0, SC, closure="script").friction_factor is None
