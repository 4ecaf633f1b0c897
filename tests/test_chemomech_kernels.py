"""The numba-compilable kernels equal the array laws they mirror, plain and compiled."""

import numba
import numpy as np
import pytest

from chemomech import GrowthLaw, incompressible_stress, monod
from chemomech.kernels import growth_law_coefficients, growth_rate_k, incompressible_membrane_k, monod_k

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
