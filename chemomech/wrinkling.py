r"""Coarse-grained wrinkling closure (SI VI; main text Eqs. 4-5).

Notation: ``c1 = max(|s0_tt|, |s0_rr|)`` is the larger compressive pre-stress
(circumferential in every scene of the paper), ``c2`` the smaller one, both
``>= 0`` for compression (tensile components count as zero compression would
not: they enter as negative ``c``). Excess stresses ``a = c1 - sigma_c`` and
``d = c2 - sigma_c``.

Derivation (from the SI's beta-parametrisation)
-----------------------------------------------
With the herringbone ansatz ``w = A cos(k x1 - beta1 cos(beta2 k x2))`` the
patch averages are ``<w_1^2> = X (1 + beta1^2/2)/2`` and
``<w_2^2> = X (beta1 beta2)^2/4`` with ``X = (kA)^2 = A~^2``. The SI's relaxed
stresses (Eq. ``eq_stress_relaxation_A``) are exactly

.. math::

    \Delta\sigma = C\,e,\quad C = \begin{pmatrix}4 & 2\\ 2 & 4\end{pmatrix},\quad
    e_i = \tfrac12\langle w_{,i}^2\rangle,

i.e. the incompressible plane-stress stiffness acting on the strain that the
wrinkles absorb. With ``b = 1/beta2^2`` and ``S~^2 = (beta1 beta2)^2/6``:
``e1 = X (1 + 3 b S^2)/4`` and ``e2 = 3 S^2 X/4``. The energy whose
stationarity gives these stresses, with the bending and substrate cost at
the optimal wave number entering as ``sigma_c``, is
``Psi = -(a e1 + d e2) + e^T C e/2``:

.. math::

    \frac{4\Psi}{G_bH} = -\big[a(1 + 3b\tilde S^2) + 3d\tilde S^2\big]\tilde A^2
      + \tfrac12\big[1 + (6b + 3)\tilde S^2 + 9(b^2 + b + 1)\tilde S^4\big]\tilde A^4 .

To order S~^2 this *is* the main text's Eq. 4; main Eq. 4 drops the S~^4 term,
and its minimiser does not reproduce the SI's invariants (its S~ jumps to 1
at the secondary bifurcation). `landau_energy(..., complete=False)` keeps
Eq. 4 verbatim for comparison. The constraint ``0 <= S~ <= 1`` is the cone
``0 <= e2 <= e1`` (for ``b = 2/3``); ``Psi`` is a convex quadratic in ``e``, so
its minimiser on the cone is unique and closed-form:

* flat (``a <= 0``): ``A~ = S~ = 0``, relaxed stress = pre-stress;
* stripes (``0 < a``, ``2d <= a``): ``e2 = 0``, ``e1 = a/4``: ``A~^2 = a``,
  ``S~ = 0``; relaxed ``sigma_1 = -sigma_c`` exactly, ``sigma_2 = s2 + a/2``;
* zigzag (``2d > a``, i.e. ``2|s_rr| > |s_tt| + sigma_c``): ``e = C^{-1}(a, d)``,
  both relaxed stresses ``= -sigma_c`` exactly; isotropic pre-stress gives
  ``e1 = e2`` and ``S~^2 = 1/(3(1 - b)) = 1`` for ``b = 2/3``.

The friction factor on the wrinkled area is ``q = 1 + A~^2 [1 + 3(b+1) S~^2]/4``.
The critical stress of an incompressible film on a thick substrate is
``sigma_c = (3 G_s/G_b)^{2/3}``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .errors import ParameterError, check_positive

__all__ = ["WrinkleState", "wrinkle_closure", "landau_energy", "friction_factor", "critical_stress"]


class WrinkleState(NamedTuple):
    """Result of the closure (arrays broadcast like the inputs)."""

    amplitude: np.ndarray  #: A~ = k_w A, dimensionless amplitude (>= 0)
    shape: np.ndarray  #: S~ in [0, 1], 0 for stripes
    sigma_rr: np.ndarray  #: relaxed radial stress / G_b
    sigma_tt: np.ndarray  #: relaxed circumferential stress / G_b
    friction_factor: np.ndarray  #: q >= 1
    phase: np.ndarray  #: 0 flat, 1 stripes, 2 zigzag


def critical_stress(shear_ratio):
    """sigma_c/G_b = (3 G_s/G_b)^(2/3) for an agar/biofilm shear-modulus ratio G_s/G_b > 0.

    >>> round(float(critical_stress(1/3)), 12)
    1.0
    """
    check_positive("shear_ratio", shear_ratio)
    return (3.0 * shear_ratio) ** (2.0 / 3.0)


def _check_shape_constant(b):
    b = float(b)
    if not (0.0 < b < 1.0):
        raise ParameterError("wrinkle_shape", b, "(0, 1)")
    return b


def friction_factor(amplitude, shape, b=2.0 / 3.0):
    """q = 1 + A~^2 [1 + 3(b + 1) S~^2]/4, the increase of contact area."""
    A = np.asarray(amplitude, dtype=float)
    S = np.asarray(shape, dtype=float)
    return 1.0 + 0.25 * A**2 * (1.0 + 3.0 * (b + 1.0) * S**2)


def landau_energy(amplitude, shape, sigma_tt0, sigma_rr0, sigma_c, b=2.0 / 3.0, *, complete=True):
    """Landau free energy density 4 Psi/(G_b H) of the wrinkled state.

    Parameters
    ----------
    amplitude, shape : array_like
        A~ >= 0 and S~ in [0, 1].
    sigma_tt0, sigma_rr0 : array_like
        Pre-stresses of the flat film / G_b (negative for compression); the
        circumferential one is taken as the primary (largest) compression.
    sigma_c : float
        Critical stress / G_b.
    b : float
        Shape constant (2/3).
    complete : bool
        True (default): with the S~^4 term derived in the module docstring,
        whose minimiser is `wrinkle_closure`. False: main text Eq. 4 verbatim.
    """
    A2 = np.asarray(amplitude, dtype=float) ** 2
    S2 = np.asarray(shape, dtype=float) ** 2
    a = np.abs(np.minimum(sigma_tt0, 0.0)) - sigma_c
    d = np.abs(np.minimum(sigma_rr0, 0.0)) - sigma_c
    lin = -(a * (1 + 3 * b * S2) + 3 * d * S2) * A2
    quad = 1 + (6 * b + 3) * S2
    if complete:
        quad = quad + 9 * (b * b + b + 1) * S2**2
    return lin + 0.5 * quad * A2**2


def wrinkle_closure(sigma_rr0, sigma_tt0, sigma_c, b=2.0 / 3.0) -> WrinkleState:
    """Optimal wrinkle amplitude and shape, and the relaxed stresses.

    Parameters
    ----------
    sigma_rr0, sigma_tt0 : array_like
        Flat-film (pre-)stresses / G_b; compression is negative.
    sigma_c : float
        Critical wrinkling stress / G_b (> 0; ``inf`` means never wrinkle).
    b : float
        Shape constant in (0, 1); the invariants S~ = 1 under isotropy need 2/3.

    Returns
    -------
    WrinkleState

    Notes
    -----
    If the radial compression is the larger one (concentric rings), the roles
    of the two directions are swapped: the amplitude refers to the larger
    compression, and the relaxed stresses are returned in (rr, tt) order.

    Examples
    --------
    >>> w = wrinkle_closure(-0.2, -1.5, 1.0)
    >>> float(w.sigma_tt), float(w.shape)
    (-1.0, 0.0)
    """
    b = _check_shape_constant(b)
    srr = np.asarray(sigma_rr0, dtype=float)
    stt = np.asarray(sigma_tt0, dtype=float)
    srr, stt = np.broadcast_arrays(srr, stt)
    if np.isinf(sigma_c):
        z = np.zeros_like(srr)
        return WrinkleState(z, z.copy(), srr.copy(), stt.copy(), np.ones_like(srr), z.astype(int))
    sigma_c = check_positive("critical_stress", sigma_c)
    # compressions (positive when compressive), primary = larger
    c_rr = -srr
    c_tt = -stt
    swap = c_rr > c_tt
    c1 = np.where(swap, c_rr, c_tt)
    c2 = np.where(swap, c_tt, c_rr)
    s1 = -c1
    s2 = -c2
    a = c1 - sigma_c
    d = c2 - sigma_c
    flat = a <= 0
    zig = (~flat) & (2 * d > a)
    # stripes
    X = np.where(flat, 0.0, a)
    S2 = np.zeros_like(a)
    r1 = np.where(flat, s1, -sigma_c)
    r2 = np.where(flat, s2, s2 + 0.5 * np.maximum(a, 0.0))
    # zigzag: e = C^{-1} (a, d)
    e1 = (2 * a - d) / 6.0
    e2 = (2 * d - a) / 6.0
    Xz = 4 * e1 - 4 * b * e2
    with np.errstate(divide="ignore", invalid="ignore"):
        S2z = np.where(zig, 4 * e2 / (3 * np.where(zig, Xz, 1.0)), 0.0)
    X = np.where(zig, Xz, X)
    S2 = np.where(zig, np.clip(S2z, 0.0, 1.0), S2)
    r1 = np.where(zig, -sigma_c, r1)
    r2 = np.where(zig, -sigma_c, r2)
    A = np.sqrt(np.maximum(X, 0.0))
    S = np.sqrt(S2)
    sig_rr = np.where(swap, r1, r2)
    sig_tt = np.where(swap, r2, r1)
    phase = np.where(flat, 0, np.where(zig, 2, 1))
    return WrinkleState(A, S, sig_rr, sig_tt, friction_factor(A, S, b), phase)
