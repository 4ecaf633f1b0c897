"""Scalar kernels of the core laws, compilable by numba.

Two kinds. The first (`monod_k`, `growth_rate_k`, `incompressible_membrane_k`,
`incompressible_membrane_2d_k`) are the laws of `chemomech.growth` and
`chemomech.mechanics` written with plain arithmetic and ``np.maximum`` only, so that one
definition serves numpy arrays and ``numba.njit``-compiled loops: each is
``register_jitable``, callable from inside an ``@numba.njit`` function (or compiled alone
with ``numba.njit(kernel)``).

The second are compiled scalar kernels (``numba.njit(cache=True)``) of the full film law,
for the Eulerian solvers to call per cell or face, each a transcription of the array law
it names (the readable reference):

* `plane_stress_k` / `membrane_k`: the flat-film stress of the incompressible law,
  the compressible law (`chemomech.compressible_stress`, Newton for gamma) and
  deformation-theory plasticity (`chemomech.plasticity.deformation_stress`), chosen by
  the codes `LAW_INCOMPRESSIBLE`, `LAW_COMPRESSIBLE`, `LAW_DEFORMATION`;
* `wrinkle_closure_k` (`chemomech.wrinkle_closure`, codes `CLOSURE_SCRIPT`,
  `CLOSURE_SI`) with the script's regime flags `wrinkle_regime_k`;
* `film_law_k`: the film law's one compiled kernel, the mirror of
  `chemomech.film.FilmLaw.stress` (every law, von Mises from a frozen history, both closures
  and regimes), in the Lagrangian model's order, T = gamma sigma (relaxed), A~^2, S~^2, q;
  `film_law_2d_k` the same for a general in-plane F (principal frame of B = F_e F_e^T, roles
  stated there); `film_stress_k` and `film_stress_2d_k` are them for the history-free laws;
* `von_mises_stress_k` (`chemomech.plasticity.von_mises_stress`): the von Mises law's
  stress from a frozen history and the history after the radial return, the two halves of
  the Lagrangian solver's step (stress during the step, `PlasticLaw.update` after it).

`tests/test_chemomech_kernels.py` checks each kernel, plain and compiled, against the
array law it mirrors.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba.extending import register_jitable

from .codes import (CLOSURE_SCRIPT, CLOSURE_SI, LAW_COMPRESSIBLE, LAW_DEFORMATION, LAW_INCOMPRESSIBLE,
                    LAW_VON_MISES, PHASE_FLAT, PHASE_STRIPES, PHASE_ZIGZAG, law_of)
from .errors import ParameterError
from .film import FilmLaw, closure_code, law_code

__all__ = ["monod_k", "growth_rate_k", "incompressible_membrane_k", "incompressible_membrane_2d_k",
           "growth_law_coefficients", "LAW_INCOMPRESSIBLE", "LAW_COMPRESSIBLE", "LAW_DEFORMATION",
           "LAW_VON_MISES", "CLOSURE_SCRIPT", "CLOSURE_SI", "PHASE_FLAT", "PHASE_STRIPES", "PHASE_ZIGZAG", "law_code",
           "closure_code", "law_arguments", "compressible_vertical_stretch_k", "deformation_factor_k",
           "plane_stress_k", "membrane_k", "wrinkle_regime_k", "wrinkle_closure_k", "film_stress_k",
           "principal_stretches_2d_k", "rotate_2d_k", "film_stress_2d_k", "film_regime_2d_k", "von_mises_stress_k",
           "law_of_k", "film_law_arguments", "film_law_k", "film_law_2d_k", "film_prestress_k"]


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


# ---------------------------------------------------------------------------------------------
# Compiled scalar kernels of the full film law (elastic laws, deformation theory, closures).
#
# Each is a scalar transcription of the array law named in its docstring (`chemomech.mechanics`,
# `chemomech.plasticity`, `chemomech.wrinkling`), compiled with ``numba.njit`` so the Eulerian
# kernels can call it per cell or face; the array laws are the readable references and
# tests/test_chemomech_kernels.py checks every kernel against them (to ~1e-12 relative).

# The codes (`chemomech.codes`): LAW_INCOMPRESSIBLE, LAW_COMPRESSIBLE, LAW_DEFORMATION (the laws of
# `plane_stress_k`) and LAW_VON_MISES (`film_law_k` only), CLOSURE_SCRIPT, CLOSURE_SI, PHASE_FLAT,
# PHASE_STRIPES, PHASE_ZIGZAG; re-exported here, where the Eulerian kernels have imported them from.

_jit = nb.njit(cache=True, error_model="numpy")
#: the film law's composite kernels, inlined into their callers (numba IR inlining): called per cell and
#: face, each a call and a 7-14-value tuple otherwise; measured on the Cartesian rate at 60^2 cells,
#: wrinkled and von Mises, 4-6 % slower without (2.39 against 2.25 ms), and the memory refresh ~15 %
_jit_inline = nb.njit(cache=True, error_model="numpy", inline="always")


#: `chemomech.codes.law_of` compiled: the law code of a plastic code and a compressibility flag (the
#: packed parameter vectors of the Eulerian kernels carry those two)
law_of_k = register_jitable(law_of)


def law_arguments(params):
    """(law, lame, yield_stress, exponent, sigma_c, b, closure) of a `chemomech.ModelParameters`.

    The positional arguments that `film_stress_k` and `film_stress_2d_k` take after the
    stretches (and before the regime flags); lame is inf for the incompressible laws. The von
    Mises law carries a history: its arguments are `film_law_arguments`'.
    """
    law = FilmLaw.of(params)
    if law.law == LAW_VON_MISES:
        raise ParameterError("plasticity", params.plasticity, "None or 'deformation'",
                             hint="the von Mises law carries a history: its kernel is film_law_k (film_law_arguments)")
    a = law.kernel_arguments()
    return a[:4] + a[5:]


def film_law_arguments(params):
    """(law, lame, yield_stress, exponent, plastic_modulus, sigma_c, b, closure) of a `chemomech.ModelParameters`.

    The positional arguments of `film_law_k` and `film_law_2d_k` after the stretches
    (`chemomech.film.FilmLaw.kernel_arguments`).
    """
    return FilmLaw.of(params).kernel_arguments()


@_jit
def compressible_vertical_stretch_k(Je, lame):
    """gamma solving (gamma^2 - 1) + Lambda ln(gamma J_e) = 0 (see `compressible_vertical_stretch`).

    Newton in y = ln gamma from y0 = max(0, -ln J_e), monotone (convex increasing residual);
    same tolerance (1e-14) and iteration cap (60) as the array law.
    """
    lnJe = np.log(Je)
    y = max(0.0, -lnJe)
    for _ in range(60):
        e2 = np.exp(2 * y)
        g = e2 - 1.0 + lame * (y + lnJe)
        step = g / (2 * e2 + lame)
        y = y - step
        if abs(step) <= 1e-14 * (1 + abs(y)):
            break
    return np.exp(y)


@_jit
def deformation_factor_k(e, yield_stress, exponent):
    """c = sigma_e/e = 1/(1 + x^n), x = sigma_e/sigma_Y0, e = sigma_e (1 + x^n) (see `deformation_factor`).

    Newton on x + x^(n+1) = e/sigma_Y0 from x0 = min(a, a^(1/(n+1))), as
    `chemomech.plasticity.deformation_equivalent_stress` (tolerance 1e-14, at most 200 steps).
    """
    if np.isinf(yield_stress):
        return 1.0
    n = exponent
    a = abs(e) / yield_stress
    x = min(a, a ** (1.0 / (n + 1.0)))
    for _ in range(200):
        xn = x**n
        step = (x + xn * x - a) / (1.0 + (n + 1.0) * xn)
        x = x - step
        if abs(step) <= 1e-14 * max(x, 1e-300):
            break
    x = (yield_stress * x) / yield_stress   # as the array law: sigma_e, then x = sigma_e/sigma_Y0
    return 1.0 / (1.0 + x**n)


@_jit
def plane_stress_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent):
    """gamma, sigma_rr, sigma_tt (Cauchy / G_b) of the flat film at principal elastic stretches.

    Parameters
    ----------
    Fe_rr, Fe_tt : float
        Principal elastic stretches a_rr, a_tt (F_e = F/lambda_g; dimensionless).
    law : int
        `LAW_INCOMPRESSIBLE` (`incompressible_stress`: gamma = 1/(a_rr a_tt),
        sigma = a^2 - gamma^2), `LAW_COMPRESSIBLE` (`compressible_stress` with
        Lambda = `lame`: gamma from `compressible_vertical_stretch_k`,
        sigma = (a^2 + Lambda ln(gamma J_e) - 1)/(gamma J_e)) or `LAW_DEFORMATION`
        (`deformation_stress`: c(e) times the incompressible stress, e the von Mises
        measure of E = B - tr(B)/3 I).
    lame : float
        Lambda = lambda_b/G_b (compressible law only).
    yield_stress, exponent : float
        sigma_Y0/G_b and n of deformation theory (inf: the elastic law).
    """
    if law == LAW_COMPRESSIBLE:
        Je = Fe_rr * Fe_tt
        gamma = compressible_vertical_stretch_k(Je, lame)
        j3 = gamma * Je
        iso = lame * np.log(j3) - 1.0
        return gamma, (Fe_rr * Fe_rr + iso) / j3, (Fe_tt * Fe_tt + iso) / j3
    gamma = 1.0 / (Fe_rr * Fe_tt)
    Br = Fe_rr * Fe_rr
    Bt = Fe_tt * Fe_tt
    Bz = gamma * gamma
    if law == LAW_DEFORMATION and not np.isinf(yield_stress):
        m = (Br + Bt + Bz) / 3.0
        Er, Et, Ez = Br - m, Bt - m, Bz - m
        e = np.sqrt(1.5 * (Er * Er + Et * Et + Ez * Ez))
        c = deformation_factor_k(e, yield_stress, exponent)
        return gamma, c * (Br - Bz), c * (Bt - Bz)
    return gamma, Br - Bz, Bt - Bz


@_jit
def membrane_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent):
    """gamma, T_rr = gamma sigma_rr, T_tt = gamma sigma_tt of the flat film (`plane_stress_k`).

    The products gamma sigma are the membrane (thickness-integrated) stresses per H G_b.
    """
    g, srr, stt = plane_stress_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent)
    return g, g * srr, g * stt


@_jit
def wrinkle_regime_k(s_rr0, s_tt0, sigma_c):
    """The script closure's regime flags (wrinkled: D >= 0, zigzag: D - 2 D12 >= 0) (`wrinkle_regime`).

    D = -s0_tt - sigma_c, D12 = s0_rr - s0_tt. Passed, from the previous step, as the
    ``regime_wrinkled, regime_zigzag`` arguments of `wrinkle_closure_k`.
    """
    D = -s_tt0 - sigma_c
    D12 = s_rr0 - s_tt0
    return D >= 0, D - 2 * D12 >= 0


@_jit
def wrinkle_closure_k(s_rr0, s_tt0, gamma, sigma_c, b, closure, regime_wrinkled, regime_zigzag):
    """Relaxed stresses, X = A~^2, Y = S~^2, friction factor q and phase (see `wrinkle_closure`).

    Parameters
    ----------
    s_rr0, s_tt0 : float
        Flat-film pre-stresses / G_b (compression negative).
    gamma : float
        Vertical stretch (for the script closure's q = 1 + X/(2 gamma^2)).
    sigma_c : float
        Critical stress / G_b (inf: never wrinkle; relaxed = pre-stress, q = 1).
    b : float
        Shape constant of the SI-derived closure.
    closure : int
        `CLOSURE_SCRIPT` or `CLOSURE_SI`.
    regime_wrinkled, regime_zigzag : bool
        Script closure: the previous step's flags (`wrinkle_regime_k`); True, True is the
        current-state closure (``regime=None``), since each flag is and-ed with the
        current-state test. Ignored by the SI-derived closure.

    Returns
    -------
    s_rr, s_tt, X, Y, q, phase
        X = A~^2 and Y = S~^2 of the returned ``amplitude`` and ``shape`` (Y clipped to
        [0, 1] as ``shape``; the script's relaxed stresses do not depend on Y). The
        SI-derived closure swaps the roles when the radial compression is the larger
        one, as the array law; the script closure takes hoop compression as primary.
    """
    if np.isinf(sigma_c):
        return s_rr0, s_tt0, 0.0, 0.0, 1.0, PHASE_FLAT
    if closure == CLOSURE_SI:
        c_rr = -s_rr0
        c_tt = -s_tt0
        swap = c_rr > c_tt
        if swap:
            c1, c2 = c_rr, c_tt
        else:
            c1, c2 = c_tt, c_rr
        a = c1 - sigma_c
        d = c2 - sigma_c
        if a <= 0:
            return s_rr0, s_tt0, 0.0, 0.0, 1.0, PHASE_FLAT
        if 2 * d > a:
            e1 = (2 * a - d) / 6.0
            e2 = (2 * d - a) / 6.0
            X = 4 * e1 - 4 * b * e2
            S2 = min(max(4 * e2 / (3 * X), 0.0), 1.0)
            r1 = -sigma_c
            r2 = -sigma_c
            phase = PHASE_ZIGZAG
        else:
            X = a
            S2 = 0.0
            r1 = -sigma_c
            r2 = -c2 + 0.5 * a
            phase = PHASE_STRIPES
        A = np.sqrt(max(X, 0.0))
        S = np.sqrt(S2)
        q = 1.0 + 0.25 * A * A * (1.0 + 3.0 * (b + 1.0) * S * S)
        if swap:
            return r1, r2, A * A, S * S, q, phase
        return r2, r1, A * A, S * S, q, phase
    D = -s_tt0 - sigma_c
    D12 = s_rr0 - s_tt0
    num = D - 2 * D12
    den = D + D12
    zig = num > 0 and den > 0 and regime_wrinkled and regime_zigzag
    stripes = D > 0 and regime_wrinkled and not zig
    if zig:
        X = (2.0 / 3.0) * (2 * D - D12)
        Y = num / den
        A = np.sqrt(X)
        S = np.sqrt(min(Y, 1.0))
        return -sigma_c, -sigma_c, A * A, S * S, 1.0 + 0.5 * X / (gamma * gamma), PHASE_ZIGZAG
    if stripes:
        A = np.sqrt(D)
        return s_rr0 + 0.5 * D, -sigma_c, A * A, 0.0, 1.0 + 0.5 * D / (gamma * gamma), PHASE_STRIPES
    return s_rr0, s_tt0, 0.0, 0.0, 1.0, PHASE_FLAT


@_jit
def film_stress_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent, sigma_c, b, closure,
                  regime_wrinkled, regime_zigzag):
    """gamma, T_rr, T_tt (T = gamma sigma, relaxed), X, Y, q and phase of the history-free laws at (a_rr, a_tt).

    `film_law_k` for the laws of `plane_stress_k` (no history), its first seven results;
    arguments as `plane_stress_k` and `wrinkle_closure_k` (`law_arguments(params)` gives those
    between the stretches and the flags).
    """
    return film_law_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent, 0.0, sigma_c, b, closure, 0.0, 0.0, 0.0,
                      regime_wrinkled, regime_zigzag)[:7]


@_jit
def principal_stretches_2d_k(F11, F12, F21, F22, lam):
    """Principal elastic stretches a1 >= a2 of F_e = F/lambda_g and the direction (cos, sin) of a1.

    B = F_e F_e^T (2x2, symmetric): with m = (B11 + B22)/2 and r = sqrt(((B11 - B22)/2)^2
    + B12^2) the eigenvalues are m + r and det B/(m + r) (no cancellation), the major
    eigenvector is at phi = atan2(2 B12, B11 - B22)/2 (phi = 0 at isotropy, where any frame
    is principal). a2 = det F_e/a1 keeps a1 a2 = det F_e. If B12 = 0 the frame is principal
    and the diagonal of B is used as it is (no rounding of T_xy away from 0).
    """
    l2 = lam * lam
    b11 = (F11 * F11 + F12 * F12) / l2
    b12 = (F11 * F21 + F12 * F22) / l2
    b22 = (F21 * F21 + F22 * F22) / l2
    det = (F11 * F22 - F12 * F21) / l2
    if b12 == 0.0:
        if b11 >= b22:
            return np.sqrt(b11), np.sqrt(b22), 1.0, 0.0
        return np.sqrt(b22), np.sqrt(b11), 0.0, 1.0
    h = 0.5 * (b11 - b22)
    big = 0.5 * (b11 + b22) + np.hypot(h, b12)
    a1 = np.sqrt(big)
    phi = 0.5 * np.arctan2(2.0 * b12, b11 - b22)
    return a1, det / a1, np.cos(phi), np.sin(phi)


@_jit
def rotate_2d_k(T1, T2, c, s):
    """(xx, xy, yy) of R diag(T1, T2) R^T, R = [[c, -s], [s, c]] (T1 along (c, s))."""
    return c * c * T1 + s * s * T2, c * s * (T1 - T2), s * s * T1 + c * c * T2


@_jit
def film_stress_2d_k(F11, F12, F21, F22, lam, law, lame, yield_stress, exponent, sigma_c, b, closure,
                     regime_wrinkled, regime_zigzag):
    """gamma, T = gamma sigma (xx, xy, yy, relaxed), X, Y, q and phase of the history-free laws for a general F.

    `film_law_2d_k` for the laws of `plane_stress_k`, its first eight results (the roles of the
    principal stretches are stated there).
    """
    return film_law_2d_k(F11, F12, F21, F22, lam, law, lame, yield_stress, exponent, 0.0, sigma_c, b, closure,
                         0.0, 0.0, 0.0, regime_wrinkled, regime_zigzag)[:8]


@_jit
def film_regime_2d_k(F11, F12, F21, F22, lam, law, lame, yield_stress, exponent, sigma_c):
    """The script closure's regime flags of a general in-plane F (roles as `film_stress_2d_k`)."""
    a1, a2, c, s = principal_stretches_2d_k(F11, F12, F21, F22, lam)
    g, s1, s2 = plane_stress_k(a1, a2, law, lame, yield_stress, exponent)
    return wrinkle_regime_k(s1, s2, sigma_c)


@_jit
def von_mises_stress_k(Fe_rr, Fe_tt, plastic_rr, plastic_tt, cumulative, yield_stress, plastic_modulus):
    """gamma, sigma_rr, sigma_tt of the von Mises law from a frozen history, and the history after the return.

    Transcription of `chemomech.plasticity.von_mises_stress` (and `return_map`) at one point:
    E = B - tr(B)/3 I with B = diag(a_rr^2, a_tt^2, gamma^2), gamma = 1/(a_rr a_tt); trial
    s_tr = E - E^p (E^p_zz = -E^p_rr - E^p_tt), sigma_Y = sigma_Y0 + G' eps_bar_p; inside the
    surface (sigma_e(s_tr) <= sigma_Y) sigma_ii = (B_ii - gamma^2) - (E^p_ii - E^p_zz), else
    beta = (G' + sigma_Y/sigma_e(s_tr))/(1 + G') times that, and the history moves by
    d alpha = 1 - beta: E^p += d alpha s_tr, eps_bar_p += d alpha sigma_e(s_tr).

    Parameters
    ----------
    Fe_rr, Fe_tt : float
        Principal elastic stretches a_rr, a_tt.
    plastic_rr, plastic_tt, cumulative : float
        The frozen history E^p_rr, E^p_tt, eps_bar_p (`chemomech.plasticity.PlasticHistory`).
    yield_stress, plastic_modulus : float
        sigma_Y0/G_b (inf: the elastic law) and G'/G_b.

    Returns
    -------
    gamma, sigma_rr, sigma_tt, plastic_rr, plastic_tt, cumulative, yielding
        The stress (Cauchy / G_b) and the history after the return (unchanged, yielding
        False, inside the surface).
    """
    gamma = 1.0 / (Fe_rr * Fe_tt)
    Br = Fe_rr * Fe_rr
    Bt = Fe_tt * Fe_tt
    Bz = gamma * gamma
    m = (Br + Bt + Bz) / 3.0
    pz = -(plastic_rr + plastic_tt)
    sr = Br - m - plastic_rr
    st = Bt - m - plastic_tt
    sz = Bz - m - pz
    trial = np.sqrt(1.5 * (sr * sr + st * st + sz * sz))
    sy = yield_stress + plastic_modulus * cumulative
    d_rr = (Br - Bz) - (plastic_rr - pz)
    d_tt = (Bt - Bz) - (plastic_tt - pz)
    if trial > sy:
        beta = (plastic_modulus + sy / trial) / (1.0 + plastic_modulus)
        da = 1.0 - beta
        return (gamma, beta * d_rr, beta * d_tt, plastic_rr + da * sr, plastic_tt + da * st,
                cumulative + da * trial, True)
    return gamma, d_rr, d_tt, plastic_rr, plastic_tt, cumulative, False


# ---------------------------------------------------------------------------------------------
# The film law's one compiled kernel (the mirror of `chemomech.film.FilmLaw.stress`).

@_jit_inline
def film_law_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent, plastic_modulus, sigma_c, b, closure,
               plastic_rr, plastic_tt, cumulative, regime_wrinkled, regime_zigzag):
    """The film law at principal elastic stretches (a_rr, a_tt), every law, closure and regime.

    The sequence of `chemomech.film.FilmLaw.stress`: the flat pre-stress s0 of the law
    (`film_prestress_k`: `plane_stress_k` for `LAW_INCOMPRESSIBLE`, `LAW_COMPRESSIBLE`,
    `LAW_DEFORMATION`; `von_mises_stress_k` from the frozen history for `LAW_VON_MISES`), then the closure
    (`wrinkle_closure_k`) relaxes it and gives A~^2, S~^2 and q; T = gamma sigma. Flat points
    return gamma s0 itself.

    Parameters
    ----------
    Fe_rr, Fe_tt : float
        Principal elastic stretches.
    law, lame, yield_stress, exponent, plastic_modulus, sigma_c, b, closure
        The law (`chemomech.film.FilmLaw.kernel_arguments`, `film_law_arguments(params)`;
        a packed vector's law code is `law_of_k`).
    plastic_rr, plastic_tt, cumulative : float
        The frozen von Mises history E^p_rr, E^p_tt, eps_bar_p (read by `LAW_VON_MISES` only).
    regime_wrinkled, regime_zigzag : bool
        The script closure's previous-step flags (`wrinkle_regime_k`); True, True is the
        current state's closure.

    Returns
    -------
    gamma, T_rr, T_tt, X, Y, q, phase, s0_rr, s0_tt, plastic_rr, plastic_tt, cumulative, yielding
        The history after the return (as given, yielding False, for the other laws).
    """
    g, srr, stt, prr, ptt, cum, yielding = film_prestress_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent,
                                                            plastic_modulus, plastic_rr, plastic_tt, cumulative)
    rr, tt, X, Y, q, phase = wrinkle_closure_k(srr, stt, g, sigma_c, b, closure, regime_wrinkled, regime_zigzag)
    return g, g * rr, g * tt, X, Y, q, phase, srr, stt, prr, ptt, cum, yielding


@_jit_inline
def film_prestress_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent, plastic_modulus, plastic_rr, plastic_tt,
                     cumulative):
    """gamma, s0_rr, s0_tt and the history after the return: the law's half of `film_law_k` (no closure).

    The one dispatch over the law codes: `plane_stress_k` for `LAW_INCOMPRESSIBLE`,
    `LAW_COMPRESSIBLE`, `LAW_DEFORMATION`; `von_mises_stress_k` from the frozen history
    (plastic_rr, plastic_tt, cumulative) for `LAW_VON_MISES` (the history is returned as given,
    yielding False, by the other laws). For the memory refreshes, which need the return and the
    flat pre-stress of the regime flags but not the closure.
    """
    if law == LAW_VON_MISES:
        return von_mises_stress_k(Fe_rr, Fe_tt, plastic_rr, plastic_tt, cumulative, yield_stress, plastic_modulus)
    g, srr, stt = plane_stress_k(Fe_rr, Fe_tt, law, lame, yield_stress, exponent)
    return g, srr, stt, plastic_rr, plastic_tt, cumulative, False


@_jit_inline
def film_law_2d_k(F11, F12, F21, F22, lam, law, lame, yield_stress, exponent, plastic_modulus, sigma_c, b, closure,
                  plastic_1, plastic_2, cumulative, regime_wrinkled, regime_zigzag):
    """`film_law_k` for a general in-plane F: gamma, T (xx, xy, yy), X, Y, q, phase, s0_1, s0_2 and the history.

    The laws are isotropic, so they are evaluated in the principal frame of
    B = F_e F_e^T (`principal_stretches_2d_k`) and rotated back. Roles: the major
    stretch a1 plays 'rr', the minor a2 plays 'tt' (the history E^p_1, E^p_2 along them). Every
    law here gives the more compressive principal stress on the smaller stretch, so 'tt' is the
    primary compression, which is what the script closure assumes of the hoop direction (and
    what holds in the paper's scenes). With this rule the kernel is frame-indifferent
    and continuous (at a1 = a2 the relaxed stress is isotropic), and in an axisymmetric
    field with a_tt <= a_rr it is the polar kernel `film_law_k` exactly (to rounding
    in a rotated frame). Where a_rr < a_tt (radial compression the larger) it equals
    the polar kernel with rr and tt swapped: the same for the SI-derived closure, which
    swaps internally, but not for the script closure, which the polar kernel then
    applies with the hoop direction as primary, outside the script's scope. The regime
    flags are those of `wrinkle_regime_k` on the principal pre-stresses s0_1, s0_2.

    Returns
    -------
    gamma, T_xx, T_xy, T_yy, X, Y, q, phase, s0_1, s0_2, plastic_1, plastic_2, cumulative, yielding
    """
    a1, a2, c, s = principal_stretches_2d_k(F11, F12, F21, F22, lam)
    g, T1, T2, X, Y, q, phase, s1, s2, h1, h2, hc, yielding = film_law_k(
        a1, a2, law, lame, yield_stress, exponent, plastic_modulus, sigma_c, b, closure, plastic_1, plastic_2,
        cumulative, regime_wrinkled, regime_zigzag)
    Txx, Txy, Tyy = rotate_2d_k(T1, T2, c, s)
    return g, Txx, Txy, Tyy, X, Y, q, phase, s1, s2, h1, h2, hc, yielding
