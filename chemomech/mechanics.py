"""Axisymmetric kinematics and neo-Hookean plane-stress laws (docs/model.md section 3).

Kinematics in material coordinates R0 (axisymmetric, flat film):

.. math::

    F = \\mathrm{diag}(F_{rr}, F_{\\theta\\theta}),\\quad F_{rr} = \\partial r/\\partial R_0,\\quad
    F_{\\theta\\theta} = r/R_0,\\quad F_e = F/\\lambda_g,\\quad J = F_{rr}F_{\\theta\\theta},\\quad
    J_e = J/\\lambda_g^2 .

Incompressible neo-Hookean plane stress (default): gamma = 1/J_e and
sigma = F_e F_e^T - gamma^2 I. Compressible (Lambda = 2 nu/(1 - 2 nu)): gamma
solves (gamma^2 - 1) + Lambda ln(gamma J_e) = 0 and
sigma = (gamma J_e)^{-1} [F_e F_e^T + (Lambda ln(gamma J_e) - 1) I],
so that sigma_zz = 0. Stresses are scaled by G_b; gamma is the vertical
stretch (thickness h = gamma H).

The force balance in material coordinates uses the Piola-type stresses
S_rr = gamma sigma_rr F_tt and S_tt = gamma sigma_tt F_rr (force per unit
reference length, per H G_b). For the incompressible law they are explicit:

.. math::

    S_{rr} = F_{rr} - \\frac{\\lambda_g^6}{F_{rr}^3F_{\\theta\\theta}^2},\\qquad
    S_{\\theta\\theta} = F_{\\theta\\theta} - \\frac{\\lambda_g^6}{F_{rr}^2F_{\\theta\\theta}^3}.

All functions are pure and vectorised over numpy arrays.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .errors import ParameterError

__all__ = [
    "Kinematics",
    "kinematics",
    "plane_stress",
    "incompressible_stress",
    "compressible_stress",
    "compressible_vertical_stretch",
    "piola_stress",
    "piola_stress_derivatives",
    "plane_stress_derivatives",
    "anisotropy",
    "lame_ratio",
]


class Kinematics(NamedTuple):
    """Stretches of an axisymmetric flat film (all dimensionless)."""

    F_rr: np.ndarray
    F_tt: np.ndarray
    Fe_rr: np.ndarray
    Fe_tt: np.ndarray
    J: np.ndarray
    Je: np.ndarray


def kinematics(F_rr, F_tt, growth_stretch) -> Kinematics:
    """Total and elastic stretches from F_rr = dr/dR0, F_tt = r/R0 and lambda_g.

    >>> k = kinematics(2.0, 2.0, 2.0)
    >>> float(k.Je)
    1.0
    """
    F_rr = np.asarray(F_rr, dtype=float)
    F_tt = np.asarray(F_tt, dtype=float)
    lam = np.asarray(growth_stretch, dtype=float)
    J = F_rr * F_tt
    return Kinematics(F_rr, F_tt, F_rr / lam, F_tt / lam, J, J / lam**2)


def lame_ratio(poisson_ratio) -> float:
    """Lambda = lambda_b/G_b = 2 nu/(1 - 2 nu) for nu in (0, 1/2); inf for None (incompressible)."""
    if poisson_ratio is None:
        return math.inf
    nu = float(poisson_ratio)
    if not (0.0 < nu < 0.5):
        raise ParameterError("poisson_ratio", poisson_ratio, "(0, 0.5)")
    return 2 * nu / (1 - 2 * nu)


def incompressible_stress(Fe_rr, Fe_tt):
    """Incompressible neo-Hookean plane stress.

    Returns
    -------
    gamma, sigma_rr, sigma_tt
        Vertical stretch gamma = 1/(Fe_rr Fe_tt) and Cauchy stresses / G_b.

    >>> g, srr, stt = incompressible_stress(1.0, 1.0)
    >>> float(g), float(srr), float(stt)
    (1.0, 0.0, 0.0)
    """
    Fe_rr = np.asarray(Fe_rr, dtype=float)
    Fe_tt = np.asarray(Fe_tt, dtype=float)
    gamma = 1.0 / (Fe_rr * Fe_tt)
    g2 = gamma**2
    return gamma, Fe_rr**2 - g2, Fe_tt**2 - g2


def compressible_vertical_stretch(Je, lame, *, tol=1e-14, max_iter=60):
    """Vertical stretch gamma solving (gamma^2 - 1) + Lambda ln(gamma J_e) = 0.

    Newton's method in y = ln gamma: g(y) = e^{2y} - 1 + Lambda (y + ln J_e) is
    convex and increasing, and the start y0 = max(0, -ln J_e) has g(y0) >= 0,
    so the iteration decreases monotonically to the root.
    """
    Je = np.asarray(Je, dtype=float)
    lnJe = np.log(Je)
    y = np.maximum(0.0, -lnJe)
    for _ in range(max_iter):
        e2 = np.exp(2 * y)
        g = e2 - 1.0 + lame * (y + lnJe)
        step = g / (2 * e2 + lame)
        y = y - step
        if np.all(np.abs(step) <= tol * (1 + np.abs(y))):
            break
    return np.exp(y)


def compressible_stress(Fe_rr, Fe_tt, lame):
    """Compressible neo-Hookean plane stress with Lambda = `lame` (> 0).

    Returns gamma, sigma_rr, sigma_tt (stresses / G_b); sigma_zz = 0 by construction.
    """
    Fe_rr = np.asarray(Fe_rr, dtype=float)
    Fe_tt = np.asarray(Fe_tt, dtype=float)
    Je = Fe_rr * Fe_tt
    gamma = compressible_vertical_stretch(Je, lame)
    j3 = gamma * Je
    iso = lame * np.log(j3) - 1.0
    return gamma, (Fe_rr**2 + iso) / j3, (Fe_tt**2 + iso) / j3


def compressible_sigma_zz(Fe_rr, Fe_tt, gamma, lame):
    """sigma_zz = (gamma J_e)^{-1} [gamma^2 + Lambda ln(gamma J_e) - 1] (zero at the solved gamma)."""
    j3 = gamma * Fe_rr * Fe_tt
    return (gamma**2 + lame * np.log(j3) - 1.0) / j3


def plane_stress(Fe_rr, Fe_tt, poisson_ratio=None):
    """gamma, sigma_rr, sigma_tt for the incompressible law (None) or compressible with nu."""
    if poisson_ratio is None:
        return incompressible_stress(Fe_rr, Fe_tt)
    return compressible_stress(Fe_rr, Fe_tt, lame_ratio(poisson_ratio))


def piola_stress(F_rr, F_tt, growth_stretch, poisson_ratio=None):
    """Piola-type stresses S_rr = gamma sigma_rr F_tt and S_tt = gamma sigma_tt F_rr.

    Parameters
    ----------
    F_rr, F_tt : array_like
        Total stretches dr/dR0 and r/R0.
    growth_stretch : array_like
        lambda_g.
    poisson_ratio : float or None
        None for the incompressible law.

    Returns
    -------
    S_rr, S_tt : ndarray
    """
    F_rr = np.asarray(F_rr, dtype=float)
    F_tt = np.asarray(F_tt, dtype=float)
    lam = np.asarray(growth_stretch, dtype=float)
    if poisson_ratio is None:
        l6 = lam**6
        return F_rr - l6 / (F_rr**3 * F_tt**2), F_tt - l6 / (F_rr**2 * F_tt**3)
    gamma, srr, stt = compressible_stress(F_rr / lam, F_tt / lam, lame_ratio(poisson_ratio))
    return gamma * srr * F_tt, gamma * stt * F_rr


def piola_stress_derivatives(F_rr, F_tt, growth_stretch, poisson_ratio=None):
    """Partial derivatives of (S_rr, S_tt) with respect to F_rr, F_tt and lambda_g.

    Returns a dict with keys ``'rr_Frr', 'rr_Ftt', 'rr_lam', 'tt_Frr', 'tt_Ftt', 'tt_lam'``.
    Analytic for the incompressible law; central differences (relative step
    1e-6, error ~1e-10) for the compressible law.
    """
    F_rr = np.asarray(F_rr, dtype=float)
    F_tt = np.asarray(F_tt, dtype=float)
    lam = np.asarray(growth_stretch, dtype=float)
    if poisson_ratio is None:
        l6 = lam**6
        a = l6 / (F_rr**3 * F_tt**2)
        b = l6 / (F_rr**2 * F_tt**3)
        return {
            "rr_Frr": 1 + 3 * a / F_rr,
            "rr_Ftt": 2 * a / F_tt,
            "rr_lam": -6 * a / lam,
            "tt_Frr": 2 * b / F_rr,
            "tt_Ftt": 1 + 3 * b / F_tt,
            "tt_lam": -6 * b / lam,
        }
    return _central_differences(lambda *a: piola_stress(*a, poisson_ratio), (F_rr, F_tt, lam), ("rr_", "tt_"))


def plane_stress_derivatives(F_rr, F_tt, growth_stretch, poisson_ratio=None):
    """Partial derivatives of (gamma, sigma_rr, sigma_tt) of `plane_stress` with respect to F_rr, F_tt, lambda_g.

    The stresses are those of the flat film at F_e = F/lambda_g (dimensionless, scaled
    by G_b). Returns a dict with keys ``'g_Frr', 'g_Ftt', 'g_lam', 'rr_Frr', ...,
    'tt_lam'``. Analytic for the incompressible law (gamma = lambda_g^2/(F_rr F_tt),
    sigma_ii = (F_ii/lambda_g)^2 - gamma^2); central differences (relative step 1e-6)
    for the compressible law.

    >>> d = plane_stress_derivatives(1.0, 1.0, 1.0)
    >>> float(d["g_Frr"]), float(d["rr_Frr"]), float(d["tt_Frr"]), float(d["rr_lam"])
    (-1.0, 4.0, 2.0, -6.0)
    """
    F_rr = np.asarray(F_rr, dtype=float)
    F_tt = np.asarray(F_tt, dtype=float)
    lam = np.asarray(growth_stretch, dtype=float)
    if poisson_ratio is None:
        g = lam**2 / (F_rr * F_tt)
        g2 = g * g
        il2 = 1.0 / lam**2
        return {
            "g_Frr": -g / F_rr,
            "g_Ftt": -g / F_tt,
            "g_lam": 2 * g / lam,
            "rr_Frr": 2 * F_rr * il2 + 2 * g2 / F_rr,
            "rr_Ftt": 2 * g2 / F_tt,
            "rr_lam": -2 * F_rr**2 * il2 / lam - 4 * g2 / lam,
            "tt_Frr": 2 * g2 / F_rr,
            "tt_Ftt": 2 * F_tt * il2 + 2 * g2 / F_tt,
            "tt_lam": -2 * F_tt**2 * il2 / lam - 4 * g2 / lam,
        }
    return _central_differences(lambda Frr, Ftt, lm: plane_stress(Frr / lm, Ftt / lm, poisson_ratio),
                                (F_rr, F_tt, lam), ("g_", "rr_", "tt_"))


def _central_differences(fun, args, keys):
    """d fun_k / d args_i by central differences (relative step 1e-6), as {keys[k] + name_i: ...}."""
    out = {}
    for i, name in enumerate(("Frr", "Ftt", "lam")):
        h = 1e-6 * np.maximum(np.abs(args[i]), 1e-3)
        up, dn = list(args), list(args)
        up[i] = args[i] + h
        dn[i] = args[i] - h
        fu, fd = fun(*up), fun(*dn)
        for k, key in enumerate(keys):
            out[key + name] = (fu[k] - fd[k]) / (2 * h)
    return out


def anisotropy(sigma_rr, sigma_tt):
    """Stress anisotropy alpha = (s_tt - s_rr)/(s_tt + s_rr) (for compressive stresses).

    Zero where both stresses vanish (the stress-free state is isotropic).
    """
    srr = np.asarray(sigma_rr, dtype=float)
    stt = np.asarray(sigma_tt, dtype=float)
    den = stt + srr
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (stt - srr) / den
    return np.where(np.abs(den) > 1e-300, a, 0.0)
