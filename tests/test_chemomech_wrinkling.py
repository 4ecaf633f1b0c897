"""Wrinkling closure: the SI's invariants and brute-force minimisation of the Landau energy."""

import numpy as np
import pytest

from chemomech import critical_stress, friction_factor, landau_energy, wrinkle_closure

SC = 0.8  # critical stress used in these checks (any positive value)


def test_flat_below_critical_stress():
    stt = -np.linspace(0, SC, 20)
    srr = 0.7 * stt
    w = wrinkle_closure(srr, stt, SC)
    assert np.all(w.amplitude == 0) and np.all(w.shape == 0) and np.all(w.phase == 0)
    np.testing.assert_array_equal(w.sigma_tt, stt)
    np.testing.assert_array_equal(w.sigma_rr, srr)
    np.testing.assert_array_equal(w.friction_factor, 1.0)


def test_primary_bifurcation_relaxes_hoop_stress_to_critical():
    stt = -np.linspace(SC * 1.01, 3 * SC, 30)
    srr = -0.1 * np.abs(stt)  # strongly anisotropic: stripes
    w = wrinkle_closure(srr, stt, SC)
    assert np.all(w.phase == 1) and np.all(w.shape == 0)
    np.testing.assert_allclose(w.sigma_tt, -SC, rtol=1e-14)
    # amplitude grows as sqrt(|s_tt| - sigma_c) (SI)
    np.testing.assert_allclose(w.amplitude, np.sqrt(np.abs(stt) - SC), rtol=1e-14)


def test_secondary_bifurcation_relaxes_both_stresses():
    rng = np.random.default_rng(0)
    stt = -rng.uniform(SC, 4 * SC, 500)
    srr = stt * rng.uniform(0, 1, 500)
    w = wrinkle_closure(srr, stt, SC)
    zig = 2 * np.abs(srr) > np.abs(stt) + SC
    assert zig.any() and (~zig).any()
    np.testing.assert_array_equal(w.phase == 2, zig)
    np.testing.assert_allclose(w.sigma_tt[zig], -SC, rtol=1e-12)
    np.testing.assert_allclose(w.sigma_rr[zig], -SC, rtol=1e-12)
    assert np.all(w.shape[zig] > 0) and np.all(w.shape[zig] <= 1)
    assert np.all(w.shape[~zig] == 0)


def test_zigzag_threshold_is_continuous():
    # just below and above 2|s_rr| = |s_tt| + sigma_c the shape is ~0 and the stresses match
    stt = -2.0 * SC
    srr_star = -(abs(stt) + SC) / 2
    lo = wrinkle_closure(srr_star * (1 - 1e-7), stt, SC)
    hi = wrinkle_closure(srr_star * (1 + 1e-7), stt, SC)
    assert lo.phase == 1 and hi.phase == 2
    assert hi.shape < 1e-3
    assert abs(lo.amplitude - hi.amplitude) < 1e-6
    assert abs(lo.sigma_rr - hi.sigma_rr) < 1e-6


def test_isotropic_prestress_gives_isotropic_relaxed_stress_and_S_equal_one():
    s = -np.linspace(1.01 * SC, 5 * SC, 10)
    w = wrinkle_closure(s, s, SC)
    np.testing.assert_allclose(w.shape, 1.0, rtol=1e-12)
    np.testing.assert_allclose(w.sigma_rr, w.sigma_tt, rtol=1e-12)
    np.testing.assert_allclose(w.sigma_tt, -SC, rtol=1e-12)


def test_closure_is_the_minimiser_of_the_landau_energy():
    # brute force over a fine (A, S) grid for a grid of pre-stresses
    A = np.linspace(0, 2.5, 1201)[:, None]
    S = np.linspace(0, 1, 801)[None, :]
    for c_tt in np.linspace(0.5 * SC, 3 * SC, 7):
        for ratio in np.linspace(0, 1, 7):
            stt, srr = -c_tt, -ratio * c_tt
            E = landau_energy(A, S, stt, srr, SC)
            i, j = np.unravel_index(np.argmin(E), E.shape)
            w = wrinkle_closure(srr, stt, SC)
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


def test_friction_factor_and_critical_stress():
    assert friction_factor(0.0, 0.3) == 1.0
    assert friction_factor(1.0, 0.0) == pytest.approx(1.25)
    assert friction_factor(1.0, 1.0) == pytest.approx(1 + 0.25 * (1 + 3 * (2 / 3 + 1)))
    assert critical_stress(1 / 3) == pytest.approx(1.0)
    assert critical_stress(8 / 3) == pytest.approx(4.0)
