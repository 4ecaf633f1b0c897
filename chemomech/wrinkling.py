r"""Coarse-grained wrinkling closures (SI VI; main text Eqs. 4-5; docs/model.md section 9).

Everything is dimensionless: stresses are scaled by the biofilm shear modulus
G_b = 1 kPa, the amplitude A~ = k_w A and the shape S~ are pure numbers. The
pre-stresses ``s0`` are the stresses of the flat film (compression negative).

Two closures map the pre-stress to the wrinkle amplitude A~, the shape S~, the
relaxed (patch-averaged) stresses and the friction factor q >= 1 on the
wrinkled area. They share the regime boundaries and the stress invariants but
differ in the normalisation of A~ and S~ and in q; ``closure`` chooses one:

* ``"si"``: derived here from the SI's beta-parametrisation (below);
* ``"script"``: the closure of the authors' published FEniCS script (github
  f-chenyi/biofilm-mechanics-theory, ``biofilm_morphogenesis_circle_CLEANED.py``),
  with which the paper's figures were made (the default, `DEFAULT_CLOSURE`).

Both satisfy, exactly: flat (A~ = 0, relaxed = pre-stress) while
``D = |s0_tt| - sigma_c <= 0``; after the primary bifurcation (radial stripes)
the relaxed hoop stress is ``-sigma_c``; after the secondary one (zigzag,
``2|s0_rr| > |s0_tt| + sigma_c``) both relaxed stresses are ``-sigma_c``; an
isotropic pre-stress gives S~ = 1 and an isotropic relaxed stress. In stripes
both give ``A~^2 = D``; for an isotropic excess D the script gives
``A~^2 = 4D/3``, the SI-derived closure ``2D/9``; the SI's ``q - 1`` is
``gamma^2/2`` times the script's in stripes and for isotropic pre-stress.

SI-derived closure
------------------
Notation: ``c1 = max(|s0_tt|, |s0_rr|)`` is the larger compressive pre-stress
(circumferential in every scene of the paper), ``c2`` the smaller one, both
``>= 0`` for compression (a tensile component enters as a negative ``c``).
Excess stresses ``a = c1 - sigma_c`` and ``d = c2 - sigma_c``.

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
  ``A~^2 = (2/3)[(2 + b) a - (1 + 2b) d]``, ``S~^2 = (2/9)(2d - a)/A~^2``, both
  relaxed stresses ``= -sigma_c`` exactly; isotropic pre-stress gives
  ``e1 = e2`` and ``S~^2 = 1/(3(1 - b)) = 1`` for ``b = 2/3``.

The friction factor on the wrinkled area is ``q = 1 + A~^2 [1 + 3(b+1) S~^2]/4``
(SI, after Eq. forceBalanceWrinkled). If the radial compression is the larger
one (concentric rings) the two directions swap roles.

Script closure
--------------
With ``D = -s0_tt - sigma_c`` (= ``|s0_tt| - sigma_c`` under compression) and
``D12 = s0_rr - s0_tt`` (= ``|s0_tt| - |s0_rr|`` = ``a_rr^2 - a_tt^2`` with the
elastic stretches), the script's variables are the squares ``X = A~^2`` and
``Y = S~^2``:

.. math::

    Y = \frac{D - 2D_{12}}{D + D_{12}}\ \text{if } D - 2D_{12} \ge 0,\ \text{else } 0;\qquad
    X = \frac{D - D_{12}\,Y/(1 + Y)}{1 - Y/(1 + Y)^2}\ \text{if } D \ge 0,\ \text{else } 0;\\
    \sigma_{rr} = s^0_{rr} + X\,\frac{1/2 + Y}{1 + Y},\qquad
    \sigma_{\theta\theta} = s^0_{\theta\theta} + X\,\frac{1 + Y/2}{1 + Y},\qquad
    q = 1 + \frac{X}{2\gamma^2},

with ``X, Y >= 0`` and gamma the vertical stretch (so q needs
``vertical_stretch``). Substituting Y, the zigzag branch simplifies to
``X = 2(2D - D12)/3`` and ``sigma_rr = sigma_tt = -sigma_c``; with ``Y = 0``,
``X = D``, ``sigma_tt = -sigma_c`` and ``sigma_rr = s0_rr + D/2`` (the
SI-derived stripes). This module evaluates these closed forms branch by
branch, so the invariants hold to the last bit.

Regime. The script evaluates the tests ``D >= 0`` and ``D - 2 D12 >= 0`` on
the previous time step's state (its flags lag by one step); the formulas use
the current state. ``regime=None`` (default) is the current-state closure;
``regime=wrinkle_regime(previous pre-stresses)`` the script's lagged one: a
flag that is off keeps its branch off (entering a regime waits one step),
while leaving a regime is immediate, because the clipping ``X, Y >= 0`` then
gives the lower branch's values. Lagged flags make ``Y > 1`` possible in the
script just after onset; ``Y > 1`` also means ``|s0_rr| > |s0_tt|``
(``Y = 1 - 3 D12/(D + D12)``). The reported shape is
``S~ = sqrt(min(Y, 1))``, clipped to [0, 1] as S~ is defined there; the
stresses use the unclipped Y (the invariants hold for any Y). Where
``D - 2 D12 > 0`` but ``D + D12 <= 0`` (radial compression above
``2|s0_tt| - sigma_c``, concentric rings, outside the script's scope and every
scene) this implementation takes Y = 0 (stripes). Two small departures from
the script's text: it feeds the unclipped (possibly negative) Y of a stale
zigzag flag into X, and it reports ``Sp = Y`` even where X = 0; here Y is
clipped at 0 before X is formed and S~ = 0 wherever A~ = 0.

The critical stress of an incompressible film on a thick substrate is
``sigma_c = (3 G_s/G_b)^{2/3}``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .closures import CLOSURES, DEFAULT_CLOSURE, check_closure
from .errors import ParameterError, check_positive

__all__ = ["WrinkleState", "WrinkleRegime", "CLOSURES", "DEFAULT_CLOSURE", "check_closure", "wrinkle_closure",
           "wrinkle_closure_derivatives", "wrinkle_regime", "landau_energy", "friction_factor", "critical_stress",
           "free_edge_stretch"]

class WrinkleState(NamedTuple):
    """Result of the closure (arrays broadcast like the inputs; all dimensionless)."""

    amplitude: np.ndarray  #: A~ = k_w A (>= 0), in the chosen closure's normalisation
    shape: np.ndarray  #: S~ in [0, 1], 0 for stripes
    sigma_rr: np.ndarray  #: relaxed radial stress / G_b
    sigma_tt: np.ndarray  #: relaxed circumferential stress / G_b
    friction_factor: np.ndarray | None  #: q >= 1 (None: script closure without vertical_stretch)
    phase: np.ndarray  #: 0 flat, 1 stripes, 2 zigzag


class WrinkleRegime(NamedTuple):
    """The script closure's regime tests on one state (boolean arrays)."""

    wrinkled: np.ndarray  #: D = |s0_tt| - sigma_c >= 0
    zigzag: np.ndarray  #: D - 2 D12 >= 0, i.e. 2|s0_rr| >= |s0_tt| + sigma_c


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


def friction_factor(amplitude, shape, b=2.0 / 3.0, *, closure=DEFAULT_CLOSURE, vertical_stretch=None):
    """Friction factor q >= 1 on the wrinkled area (the increase of contact area).

    Parameters
    ----------
    amplitude, shape : array_like
        A~ and S~ in the normalisation of `closure` (dimensionless).
    b : float
        Shape constant (2/3); used by the SI-derived closure only.
    closure : {'script', 'si'}
        ``'si'``: q = 1 + A~^2 [1 + 3(b + 1) S~^2]/4. ``'script'``: q = 1 + A~^2/(2 gamma^2).
    vertical_stretch : array_like, optional
        gamma (thickness / H); required by the script closure.

    >>> float(friction_factor(1.0, 0.0, closure="si"))
    1.25
    >>> float(friction_factor(1.0, 0.0, vertical_stretch=2.0))
    1.125
    """
    A = np.asarray(amplitude, dtype=float)
    if check_closure(closure) == "si":
        S = np.asarray(shape, dtype=float)
        return 1.0 + 0.25 * A**2 * (1.0 + 3.0 * (b + 1.0) * S**2)
    if vertical_stretch is None:
        raise ParameterError("vertical_stretch", None, "an array of gamma > 0",
                             hint="the script closure's q = 1 + A~^2/(2 gamma^2) needs the vertical stretch")
    g = np.asarray(vertical_stretch, dtype=float)
    return 1.0 + 0.5 * A**2 / g**2


def landau_energy(amplitude, shape, sigma_tt0, sigma_rr0, sigma_c, b=2.0 / 3.0, *, complete=True):
    """Landau free energy density 4 Psi/(G_b H) of the wrinkled state (SI-derived closure).

    Parameters
    ----------
    amplitude, shape : array_like
        A~ >= 0 and S~ in [0, 1] (dimensionless, SI normalisation).
    sigma_tt0, sigma_rr0 : array_like
        Pre-stresses of the flat film / G_b (negative for compression); the
        circumferential one is taken as the primary (largest) compression.
    sigma_c : float
        Critical stress / G_b.
    b : float
        Shape constant (2/3).
    complete : bool
        True (default): with the S~^4 term derived in the module docstring,
        whose minimiser is `wrinkle_closure` with ``closure='si'``. False: main text Eq. 4 verbatim.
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


def wrinkle_regime(sigma_rr0, sigma_tt0, sigma_c) -> WrinkleRegime:
    """The script's regime tests D >= 0 and D - 2 D12 >= 0 on pre-stresses (to pass as ``regime``).

    >>> wrinkle_regime(-0.5, -2.0, 1.0)
    WrinkleRegime(wrinkled=array(True), zigzag=array(False))
    """
    srr = np.asarray(sigma_rr0, dtype=float)
    stt = np.asarray(sigma_tt0, dtype=float)
    D = -stt - sigma_c
    D12 = srr - stt
    return WrinkleRegime(np.asarray(D >= 0), np.asarray(D - 2 * D12 >= 0))


def _si_closure(srr, stt, sigma_c, b):
    """SI-derived closure on broadcast arrays: (A~, S~, sigma_rr, sigma_tt, phase).

    The branches that no element takes are skipped (same values, fewer array passes).
    """
    # compressions (positive when compressive), primary = larger
    c_rr = -srr
    c_tt = -stt
    swap = c_rr > c_tt
    swapped = bool(swap.any())
    if swapped:
        c1 = np.where(swap, c_rr, c_tt)
        c2 = np.where(swap, c_tt, c_rr)
    else:
        c1, c2 = c_tt, c_rr
    s1 = -c1
    s2 = -c2
    a = c1 - sigma_c
    d = c2 - sigma_c
    flat = a <= 0
    if flat.all():
        z = np.zeros_like(a)
        return z, z.copy(), srr.copy(), stt.copy(), np.zeros(a.shape, dtype=int)
    zig = (~flat) & (2 * d > a)
    # stripes
    X = np.where(flat, 0.0, a)
    S2 = np.zeros_like(a)
    r1 = np.where(flat, s1, -sigma_c)
    r2 = np.where(flat, s2, s2 + 0.5 * np.maximum(a, 0.0))
    if zig.any():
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
    if swapped:
        sig_rr = np.where(swap, r1, r2)
        sig_tt = np.where(swap, r2, r1)
    else:
        sig_rr, sig_tt = r2, r1
    phase = np.where(flat, 0, np.where(zig, 2, 1))
    return A, S, sig_rr, sig_tt, phase


def _script_branches(srr, stt, sigma_c, regime):
    """D, D12, the zigzag and stripe masks of the script closure (current state or lagged flags)."""
    D = -stt - sigma_c
    D12 = srr - stt
    num = D - 2 * D12
    den = D + D12
    zig = (num > 0) & (den > 0)          # implies D = (2 den + num)/3 > 0
    wr = D > 0
    if regime is not None:
        wr = wr & regime.wrinkled
        zig = zig & regime.wrinkled & regime.zigzag
    return D, D12, num, den, zig, wr & ~zig


def _script_closure(srr, stt, sigma_c, regime):
    """Script closure on broadcast arrays: (X = A~^2, Y = S~^2 unclipped, sigma_rr, sigma_tt, phase)."""
    D, D12, num, den, zig, stripes = _script_branches(srr, stt, sigma_c, regime)
    X = np.where(zig, (2.0 / 3.0) * (2 * D - D12), np.where(stripes, D, 0.0))
    Y = np.where(zig, num / np.where(zig, den, 1.0), 0.0)
    sig_tt = np.where(zig | stripes, -sigma_c, stt)
    sig_rr = np.where(zig, -sigma_c, np.where(stripes, srr + 0.5 * D, srr))
    phase = np.where(zig, 2, np.where(stripes, 1, 0))
    return X, Y, sig_rr, sig_tt, phase


def _prepare(sigma_rr0, sigma_tt0, sigma_c, b, closure, regime):
    b = _check_shape_constant(b)
    closure = check_closure(closure)
    srr, stt = np.broadcast_arrays(np.asarray(sigma_rr0, dtype=float), np.asarray(sigma_tt0, dtype=float))
    if regime is not None and closure != "script":
        raise ParameterError("regime", regime, "None with closure='si'",
                             hint="the previous-step regime test belongs to the script closure")
    if not np.isinf(sigma_c):
        sigma_c = check_positive("critical_stress", sigma_c)
    return srr, stt, float(sigma_c), b, closure


def wrinkle_closure(sigma_rr0, sigma_tt0, sigma_c, b=2.0 / 3.0, *, closure=DEFAULT_CLOSURE, vertical_stretch=None,
                    regime=None) -> WrinkleState:
    """Wrinkle amplitude and shape, and the relaxed stresses, from the flat pre-stresses.

    Parameters
    ----------
    sigma_rr0, sigma_tt0 : array_like
        Flat-film (pre-)stresses / G_b (dimensionless, G_b = 1 kPa); compression is negative.
    sigma_c : float
        Critical wrinkling stress / G_b (> 0; ``inf`` means never wrinkle).
    b : float
        Shape constant in (0, 1) of the SI-derived closure; the invariant S~ = 1 under
        isotropy needs 2/3. Validated but unused by the script closure.
    closure : {'script', 'si'}
        Which closure (module docstring; docs/model.md section 9).
    vertical_stretch : array_like, optional
        gamma, for the script closure's friction factor q = 1 + A~^2/(2 gamma^2); without
        it that closure returns ``friction_factor=None``. Unused by ``'si'``.
    regime : WrinkleRegime, optional
        Script closure only: the regime flags of the previous time step
        (`wrinkle_regime` of its pre-stresses), broadcastable to the inputs.
        None (default): the regime of the current state.

    Returns
    -------
    WrinkleState

    Notes
    -----
    SI-derived closure: if the radial compression is the larger one (concentric
    rings) the amplitude refers to it, and the relaxed stresses are returned in
    (rr, tt) order. The script closure assumes the hoop compression is the primary one.

    Examples
    --------
    >>> w = wrinkle_closure(-0.2, -1.5, 1.0, closure="si")
    >>> float(w.sigma_tt), float(w.shape)
    (-1.0, 0.0)
    >>> w = wrinkle_closure(-2.0, -2.0, 1.0, vertical_stretch=1.0)   # script: A~^2 = 4 D/3
    >>> float(w.amplitude**2), float(w.shape), float(w.sigma_rr), float(w.friction_factor)
    (1.3333333333333333, 1.0, -1.0, 1.6666666666666665)
    """
    srr, stt, sigma_c, b, closure = _prepare(sigma_rr0, sigma_tt0, sigma_c, b, closure, regime)
    if np.isinf(sigma_c):
        z = np.zeros_like(srr)
        return WrinkleState(z, z.copy(), srr.copy(), stt.copy(), np.ones_like(srr), z.astype(int))
    if closure == "si":
        A, S, sig_rr, sig_tt, phase = _si_closure(srr, stt, sigma_c, b)
        return WrinkleState(A, S, sig_rr, sig_tt, friction_factor(A, S, b, closure="si"), phase)
    X, Y, sig_rr, sig_tt, phase = _script_closure(srr, stt, sigma_c, regime)
    q = None if vertical_stretch is None else 1.0 + 0.5 * X / np.asarray(vertical_stretch, dtype=float) ** 2
    return WrinkleState(np.sqrt(X), np.sqrt(np.minimum(Y, 1.0)), sig_rr, sig_tt, q, phase)


def wrinkle_closure_derivatives(sigma_rr0, sigma_tt0, sigma_c, b=2.0 / 3.0, *, closure=DEFAULT_CLOSURE,
                                vertical_stretch=None, regime=None) -> dict:
    """Partial derivatives of the relaxed stresses and of q with respect to s0_rr, s0_tt and gamma.

    Same arguments as `wrinkle_closure` (``vertical_stretch`` is required for
    ``closure='script'``). Returns a dict of arrays with keys ``rr_srr, rr_stt,
    tt_srr, tt_stt`` (d sigma_rr / d s0_rr, ...), ``q_srr, q_stt, q_gamma``.
    Exact on each branch of the closure (one-sided on the boundaries, where the
    closure is continuous but not differentiable); the clip S~ <= 1 of the
    SI-derived closure (inactive up to rounding) is not differentiated.

    >>> d = wrinkle_closure_derivatives(-0.5, -2.0, 1.0, vertical_stretch=2.0)   # stripes
    >>> float(d["rr_stt"]), float(d["tt_stt"]), float(d["q_stt"]), float(d["q_gamma"])
    (-0.5, 0.0, -0.125, -0.125)
    """
    srr, stt, sigma_c, b, closure = _prepare(sigma_rr0, sigma_tt0, sigma_c, b, closure, regime)
    one, zero = np.ones_like(srr), np.zeros_like(srr)
    if np.isinf(sigma_c):
        return dict(rr_srr=one, rr_stt=zero, tt_srr=zero.copy(), tt_stt=one.copy(), q_srr=zero.copy(),
                    q_stt=zero.copy(), q_gamma=zero.copy())
    if closure == "si":
        return _si_derivatives(srr, stt, sigma_c, b)
    if vertical_stretch is None:
        raise ParameterError("vertical_stretch", None, "an array of gamma > 0",
                             hint="the script closure's q = 1 + A~^2/(2 gamma^2) needs the vertical stretch")
    g = np.asarray(vertical_stretch, dtype=float)
    D, D12, num, den, zig, stripes = _script_branches(srr, stt, sigma_c, regime)
    flat = ~(zig | stripes)
    # D_srr = 0, D_stt = -1; D12_srr = 1, D12_stt = -1
    X = np.where(zig, (2.0 / 3.0) * (2 * D - D12), np.where(stripes, D, 0.0))
    X_srr = np.where(zig, -2.0 / 3.0, 0.0)
    X_stt = np.where(zig, -2.0 / 3.0, np.where(stripes, -1.0, 0.0))
    ig2 = 0.5 / g**2
    return dict(rr_srr=np.where(zig, 0.0, 1.0), rr_stt=np.where(stripes, -0.5, 0.0),
                tt_srr=zero, tt_stt=np.where(flat, 1.0, 0.0),
                q_srr=X_srr * ig2, q_stt=X_stt * ig2, q_gamma=-2.0 * X * ig2 / g)


def _si_derivatives(srr, stt, sigma_c, b):
    """Branch-wise derivatives of the SI-derived closure (see `wrinkle_closure_derivatives`)."""
    c_rr, c_tt = -srr, -stt
    swap = c_rr > c_tt
    c1 = np.where(swap, c_rr, c_tt)
    c2 = np.where(swap, c_tt, c_rr)
    a = c1 - sigma_c
    d = c2 - sigma_c
    flat = a <= 0
    zig = (~flat) & (2 * d > a)
    stripes = ~(flat | zig)
    # derivatives with respect to the primary/secondary pre-stresses s1 = -c1, s2 = -c2 (a_s1 = d_s2 = -1)
    r1_s1 = np.where(flat, 1.0, 0.0)
    r2_s1 = np.where(stripes, -0.5, 0.0)
    r2_s2 = np.where(zig, 0.0, 1.0)
    Xz = (2.0 / 3.0) * ((2 + b) * a - (1 + 2 * b) * d)
    X = np.where(zig, Xz, np.where(stripes, a, 0.0))
    X_s1 = np.where(zig, -(2.0 / 3.0) * (2 + b), np.where(stripes, -1.0, 0.0))
    X_s2 = np.where(zig, (2.0 / 3.0) * (1 + 2 * b), 0.0)
    Xs = np.where(zig, Xz, 1.0)
    S2 = np.where(zig, np.clip((2.0 / 9.0) * (2 * d - a) / Xs, 0.0, 1.0), 0.0)
    S2_s1 = np.where(zig, (2.0 / 9.0) * (Xs - (2 * d - a) * X_s1) / Xs**2, 0.0)
    S2_s2 = np.where(zig, (2.0 / 9.0) * (-2 * Xs - (2 * d - a) * X_s2) / Xs**2, 0.0)
    k = 3 * (b + 1)
    q_s1 = 0.25 * (X_s1 * (1 + k * S2) + X * k * S2_s1)
    q_s2 = 0.25 * (X_s2 * (1 + k * S2) + X * k * S2_s2)
    zero = np.zeros_like(a)
    return dict(rr_srr=np.where(swap, r1_s1, r2_s2), rr_stt=np.where(swap, zero, r2_s1),
                tt_srr=np.where(swap, r2_s1, zero), tt_stt=np.where(swap, r2_s2, r1_s1),
                q_srr=np.where(swap, q_s1, q_s2), q_stt=np.where(swap, q_s2, q_s1), q_gamma=zero)


def free_edge_stretch(hoop_stretch, growth_stretch=1.0, sigma_c=np.inf):
    r"""Radial stretch F_rr at a traction-free edge (relaxed sigma_rr = 0) of the incompressible film.

    In the elastic stretches a = F/lambda_g (neo-Hookean plane stress, gamma^2 = 1/(a_rr^2 a_tt^2),
    s0_ii = a_ii^2 - gamma^2), flat: s0_rr = 0 gives a_rr^2 = gamma^2, i.e.

    .. math::

        F_{rr} = \lambda_g^{3/2} F_{\theta\theta}^{-1/2}.

    If at that root D = |s0_tt| - sigma_c = 1/a_tt - a_tt^2 - sigma_c > 0 the edge is in radial
    stripes (zigzag needs a relaxed sigma_rr = -sigma_c, not 0), where both closures relax the
    radial stress to sigma_rr = s0_rr + D/2 (docs/model.md section 9); sigma_rr = 0 is then the
    quadratic in x = a_rr^2

    .. math::

        x^2 - x\,\frac{a_{\theta\theta}^2 + \sigma_c}{2} - \frac{1}{2 a_{\theta\theta}^2} = 0,
        \qquad F_{rr} = \lambda_g \sqrt{x_+}.

    Parameters
    ----------
    hoop_stretch : float or array_like
        F_tt = r/R0 at the edge (> 0).
    growth_stretch : float or array_like
        lambda_g at the edge (> 0).
    sigma_c : float
        Critical wrinkling stress / G_b (inf: no wrinkling).

    >>> round(float(free_edge_stretch(4.0)), 6)        # flat, lambda_g = 1: F_tt^(-1/2)
    0.5
    >>> float(free_edge_stretch(0.5, 1.0, 0.5)) < float(free_edge_stretch(0.5))   # stripes: s0_rr = -D/2 < 0
    True
    """
    Ftt, lam = np.asarray(hoop_stretch, float), np.asarray(growth_stretch, float)
    F = lam**1.5 / np.sqrt(Ftt)
    if np.isinf(sigma_c):
        return F
    att = Ftt / lam
    D = 1.0 / att - att**2 - sigma_c   # gamma^2 = 1/a_tt at the flat root
    B = 0.5 * (att**2 + sigma_c)
    x = 0.5 * (B + np.sqrt(B * B + 2.0 / att**2))
    return np.where(D > 0, lam * np.sqrt(x), F)

