"""Scalar kernels of the core laws, compilable by numba.

The same laws as `chemomech.growth` and `chemomech.mechanics`, written with plain
arithmetic and ``np.maximum`` only, so that one definition serves numpy arrays and
``numba.njit``-compiled loops: each kernel is ``register_jitable``, so it can be called
directly from inside an ``@numba.njit`` function (or compiled alone with ``numba.njit(kernel)``). `tests/test_chemomech_kernels.py` checks that each kernel,
plain and compiled, equals the array law it mirrors.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

__all__ = ["monod_k", "growth_rate_k", "incompressible_membrane_k", "incompressible_membrane_2d_k",
           "growth_law_coefficients"]


@register_jitable
def monod_k(c, half_rate):
    """phi(c) = max(c, 0)/(K + max(c, 0)) (see `chemomech.growth.monod`)."""
    cc = np.maximum(c, 0.0)
    return cc / (half_rate + cc)


@register_jitable
def growth_rate_k(c, half_rate, residual, gain, phi_ref, uniform):
    """k_g(c) = k_r + (g - k_r) phi(c)/phi_ref, or g if ``uniform`` (see `GrowthLaw.rate`).

    The coefficients of a `GrowthLaw` are `growth_law_coefficients(law)`.
    """
    if uniform:
        return gain + 0.0 * c
    return residual + (gain - residual) * monod_k(c, half_rate) / phi_ref


def growth_law_coefficients(law):
    """(half_rate, residual, gain, phi_ref, uniform) of a `chemomech.GrowthLaw`, for `growth_rate_k`."""
    return (float(law.half_rate), float(law.residual), float(law.gain), float(law._phi_ref),
            bool(law.is_uniform))


@register_jitable
def incompressible_membrane_k(Fe_rr, Fe_tt):
    """gamma, gamma sigma_rr, gamma sigma_tt of the incompressible law (see `incompressible_stress`).

    gamma = 1/(Fe_rr Fe_tt), sigma = F_e F_e^T - gamma^2 I; the products gamma sigma are the
    membrane (thickness-integrated) stresses per H G_b.
    """
    g = 1.0 / (Fe_rr * Fe_tt)
    g2 = g * g
    return g, g * (Fe_rr * Fe_rr - g2), g * (Fe_tt * Fe_tt - g2)


@register_jitable
def incompressible_membrane_2d_k(F11, F12, F21, F22, lam):
    """gamma and T = gamma sigma (xx, xy, yy) of the incompressible law for a general in-plane F.

    F_e = F/lambda_g (isotropic growth), gamma = 1/det F_e = lambda_g^2/det F and
    sigma = F_e F_e^T - gamma^2 I (the tensor form of `incompressible_stress`; for a diagonal
    F it reduces to it).
    """
    l2 = lam * lam
    gamma = l2 / (F11 * F22 - F12 * F21)
    g2 = gamma * gamma
    b11 = (F11 * F11 + F12 * F12) / l2
    b12 = (F11 * F21 + F12 * F22) / l2
    b22 = (F21 * F21 + F22 * F22) / l2
    return gamma, gamma * (b11 - g2), gamma * b12, gamma * (b22 - g2)
