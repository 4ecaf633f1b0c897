r"""Elasto-plastic plane-stress laws of the incompressible film (docs/model.md section 10; SI VII).

Deviatoric form of the incompressible neo-Hookean law. With the elastic stretches
a_rr = F_e,rr, a_tt = F_e,tt and the vertical stretch gamma = 1/(a_rr a_tt) (isochoric),

.. math::

    B = \mathrm{diag}(a_{rr}^2, a_{\theta\theta}^2, \gamma^2),\qquad
    E = B - \tfrac13\mathrm{tr}(B)\,I,\qquad \sigma = s - p I,\ p = s_{zz}\ (\sigma_{zz} = 0),

    \sigma_e(s) = \big(\tfrac32 s:s\big)^{1/2},\qquad e = \sigma_e(E) = \tfrac32\epsilon_E,
    \quad \epsilon_E = \big(\tfrac23 E:E\big)^{1/2}.

The elastic law is ``s = E``, i.e. ``sigma_ii = B_ii - gamma^2`` (`chemomech.plane_stress`).
``e`` is the equivalent deformation in stress units (the von Mises stress the elastic law
would give); uniaxial and equibiaxial states have ``sigma_e = |sigma|``.

* **Deformation theory** (power law, history-free): ``E = [1 + (sigma_e/sigma_Y0)^n] s``, so
  ``s = c E`` with ``c = 1/(1 + x^n)``, where ``x = sigma_e/sigma_Y0`` is the one root of

  .. math::  e = \sigma_e\,[1 + (\sigma_e/\sigma_{Y0})^n]

  (the SI prints ``3 eps_E/2 = sigma_e + (sigma_e/sigma_Y0)^n``; contracting its tensor law
  with ``E`` gives the factor ``sigma_e`` on the second term too, which is what makes the
  elastic term dominate below ``sigma_Y0`` as the SI says). The plane stress is ``c`` times
  the elastic one, so the free-edge root and the direction of the stress are the elastic ones.
* **Von Mises, linear isotropic hardening** (history per material point: the plastic
  deformation ``E^p`` (deviatoric, ``E^p_zz = -E^p_rr - E^p_tt``) and the cumulative plastic
  strain ``eps_bar_p``). Trial ``s_tr = E - E^p`` (= ``s_n + dE``), yield stress
  ``sigma_Y = sigma_Y0 + G' eps_bar_p``; elastic if ``sigma_e(s_tr) <= sigma_Y``, otherwise the
  radial return

  .. math::

      d\alpha = \frac{1 - \sigma_Y/\sigma_e(s_{tr})}{1 + G'},\quad s = (1 - d\alpha)\,s_{tr},\quad
      dE^p = d\alpha\,s_{tr},\quad d\bar\epsilon_p = d\alpha\,\sigma_e(s_{tr}),

  which ends on the hardened surface ``sigma_e(s) = sigma_Y0 + G'(eps_bar_p + d eps_bar_p)``
  and has the tangent ``ds = G'/(1 + G') dE`` along ``s``. For proportional loading the map is
  exact whatever the increment; for a turning path it is the backward-Euler (first-order)
  integration of the flow rule.

The elastic law is the limit ``sigma_Y0 -> inf`` of both, and is recovered bitwise
(same floating-point operations). All functions are pure and vectorised; `PlasticLaw`
bundles a parameter set with the stresses, their analytic derivatives (for the solvers'
Jacobians) and the history update.

>>> law = PlasticLaw("von-mises", yield_stress=0.2, plastic_modulus=0.1)
>>> h = law.initial_history(1)
>>> g, srr, stt = law.plane_stress(0.8, 0.8, h)     # equibiaxial compression, yielded
>>> round(float(-srr[0]), 4)                         # 0.2 + (e - 0.2) G'/(1 + G'), e = 1/0.8^4 - 0.8^2
0.3456
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .codes import PLASTICITY_LAWS
from .errors import ParameterError
from .mechanics import piola_stress, piola_stress_derivatives
from .wrinkling import free_edge_stretch

__all__ = ["PLASTICITY_LAWS", "PlasticHistory", "PlasticLaw", "deviatoric_deformation", "equivalent_stress",
           "deformation_equivalent_stress", "deformation_factor", "deformation_stress", "return_map",
           "von_mises_stress"]


class PlasticHistory(NamedTuple):
    """History of the von Mises law at each material point (arrays of one shape).

    plastic_rr, plastic_tt : E^p_rr, E^p_tt (E^p_zz = -E^p_rr - E^p_tt), dimensionless
    cumulative : eps_bar_p, cumulative plastic strain (units of sigma_e, i.e. of G_b)
    yielding : bool, the point yielded in the increment that produced this history
    """

    plastic_rr: np.ndarray
    plastic_tt: np.ndarray
    cumulative: np.ndarray
    yielding: np.ndarray

    @classmethod
    def zeros(cls, n) -> "PlasticHistory":
        z = np.zeros(n)
        return cls(z, z.copy(), z.copy(), np.zeros(n, dtype=bool))

    def at(self, x_new, x_old) -> "PlasticHistory":
        """Linear interpolation from points x_old to x_new (constant beyond the ends)."""
        return PlasticHistory(*(np.interp(x_new, x_old, a) for a in self[:3]),
                              np.interp(x_new, x_old, self.yielding.astype(float)) > 0.5)


def _b(Fe_rr, Fe_tt):
    """B_rr, B_tt, B_zz = gamma^2 and gamma, with the operations of `incompressible_stress`."""
    Fe_rr = np.asarray(Fe_rr, dtype=float)
    Fe_tt = np.asarray(Fe_tt, dtype=float)
    gamma = 1.0 / (Fe_rr * Fe_tt)
    return Fe_rr**2, Fe_tt**2, gamma**2, gamma


def deviatoric_deformation(Fe_rr, Fe_tt):
    """E_rr, E_tt, E_zz of E = B - tr(B)/3 I for the incompressible film (gamma = 1/(a_rr a_tt)).

    >>> [round(float(x), 6) for x in deviatoric_deformation(1.0, 1.0)]
    [0.0, 0.0, 0.0]
    """
    Br, Bt, Bz, _ = _b(Fe_rr, Fe_tt)
    m = (Br + Bt + Bz) / 3.0
    return Br - m, Bt - m, Bz - m


def equivalent_stress(s_rr, s_tt, s_zz):
    """Von Mises stress sigma_e = (3/2 s:s)^(1/2) of a diagonal tensor (e = sigma_e(E) for E)."""
    return np.sqrt(1.5 * (np.square(s_rr) + np.square(s_tt) + np.square(s_zz)))


def deformation_equivalent_stress(e, yield_stress, exponent, *, tol=1e-14, max_iter=200):
    """sigma_e solving e = sigma_e [1 + (sigma_e/sigma_Y0)^n] (deformation theory), and d sigma_e/de.

    Newton's method in x = sigma_e/sigma_Y0 on g(x) = x + x^(n+1) = e/sigma_Y0, convex and
    increasing, from x0 = min(a, a^(1/(n+1))) (a = e/sigma_Y0) where g(x0) >= a: the iterates
    decrease monotonically to the root and never overflow. sigma_Y0 = inf gives sigma_e = e.

    >>> s, ds = deformation_equivalent_stress(0.3, 0.2, 2.0)   # 0.2 x (1 + x^2) = 0.3 ...
    >>> round(float(s * (1 + (s / 0.2) ** 2)), 12)
    0.3
    """
    e = np.abs(np.asarray(e, dtype=float))
    if math.isinf(yield_stress):
        return e, np.ones_like(e)
    n = float(exponent)
    a = e / yield_stress
    x = np.minimum(a, a ** (1.0 / (n + 1.0)))
    for _ in range(max_iter):
        xn = x**n
        step = (x + xn * x - a) / (1.0 + (n + 1.0) * xn)
        x = x - step
        if np.all(np.abs(step) <= tol * np.maximum(x, 1e-300)):
            break
    return yield_stress * x, 1.0 / (1.0 + (n + 1.0) * x**n)


def deformation_factor(e, yield_stress, exponent):
    """Co-linear factor c = sigma_e/e = 1/(1 + x^n) of deformation theory (s = c E) and dc/de.

    dc/de = -n x^(n-1) / (sigma_Y0 (1 + x^n)^2 (1 + (n+1) x^n)), finite at e = 0 (0 for n > 1).
    """
    e = np.asarray(e, dtype=float)
    if math.isinf(yield_stress):
        return np.ones_like(e), np.zeros_like(e)
    n = float(exponent)
    s, _ = deformation_equivalent_stress(e, yield_stress, n)
    x = s / yield_stress
    xn = x**n
    c = 1.0 / (1.0 + xn)
    dc = -n * x ** (n - 1.0) / (yield_stress * (1.0 + xn) ** 2 * (1.0 + (n + 1.0) * xn))
    return c, dc


def deformation_stress(Fe_rr, Fe_tt, yield_stress, exponent):
    """gamma, sigma_rr, sigma_tt of deformation theory: c(e) times the elastic plane stress.

    >>> g, srr, stt = deformation_stress(0.9, 0.9, float("inf"), 2.0)
    >>> round(float(srr), 6) == round(0.9**2 - 1 / 0.9**4, 6)
    True
    """
    Br, Bt, Bz, gamma = _b(Fe_rr, Fe_tt)
    if math.isinf(yield_stress):
        return gamma, Br - Bz, Bt - Bz
    m = (Br + Bt + Bz) / 3.0
    c, _ = deformation_factor(equivalent_stress(Br - m, Bt - m, Bz - m), yield_stress, exponent)
    return gamma, c * (Br - Bz), c * (Bt - Bz)


class ReturnMap(NamedTuple):
    """Result of `return_map`: deviatoric stress, scale factor beta = 1 - d alpha, new history."""

    s_rr: np.ndarray
    s_tt: np.ndarray
    s_zz: np.ndarray
    beta: np.ndarray
    trial: np.ndarray          # sigma_e of the trial stress
    yield_now: np.ndarray      # sigma_Y before the increment
    history: PlasticHistory


def return_map(E_rr, E_tt, E_zz, history: PlasticHistory, yield_stress, plastic_modulus) -> ReturnMap:
    """Von Mises radial return from `history` to the deviatoric deformation E (see module docstring).

    >>> h = PlasticHistory.zeros(1)
    >>> rm = return_map(np.array([0.4]), np.array([-0.2]), np.array([-0.2]), h, 0.2, 0.1)
    >>> round(float(equivalent_stress(rm.s_rr, rm.s_tt, rm.s_zz)[0]), 12) == round(float(rm.history.cumulative[0]) * 0.1 + 0.2, 12)
    True
    """
    Ep_r, Ep_t = history.plastic_rr, history.plastic_tt
    Ep_z = -(Ep_r + Ep_t)
    sr, st, sz = E_rr - Ep_r, E_tt - Ep_t, E_zz - Ep_z
    trial = equivalent_stress(sr, st, sz)
    sy = yield_stress + plastic_modulus * history.cumulative
    yielding = trial > sy
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = np.where(yielding, (plastic_modulus + sy / trial) / (1.0 + plastic_modulus), 1.0)
    dalpha = 1.0 - beta
    new = PlasticHistory(np.where(yielding, Ep_r + dalpha * sr, Ep_r), np.where(yielding, Ep_t + dalpha * st, Ep_t),
                         np.where(yielding, history.cumulative + dalpha * trial, history.cumulative), yielding)
    return ReturnMap(beta * sr, beta * st, beta * sz, beta, trial, sy, new)


def von_mises_stress(Fe_rr, Fe_tt, history: PlasticHistory, yield_stress, plastic_modulus):
    """gamma, sigma_rr, sigma_tt and the updated history of the von Mises law at F_e.

    ``sigma_ii = beta [(B_ii - gamma^2) - (E^p_ii - E^p_zz)]`` (beta = 1 inside the surface, so
    zero history gives the elastic stress bitwise).
    """
    Br, Bt, Bz, gamma = _b(Fe_rr, Fe_tt)
    m = (Br + Bt + Bz) / 3.0
    rm = return_map(Br - m, Bt - m, Bz - m, history, yield_stress, plastic_modulus)
    Ep_z = -(history.plastic_rr + history.plastic_tt)
    d_rr = (Br - Bz) - (history.plastic_rr - Ep_z)
    d_tt = (Bt - Bz) - (history.plastic_tt - Ep_z)
    if not np.any(rm.history.yielding):
        return gamma, d_rr, d_tt, rm.history
    return gamma, rm.beta * d_rr, rm.beta * d_tt, rm.history


def _dB(F_rr, F_tt, lam):
    """B_rr, B_tt, B_zz at F_e = F/lambda_g and their derivatives w.r.t. F_rr, F_tt, lambda_g."""
    Br, Bt = (F_rr / lam) ** 2, (F_tt / lam) ** 2
    Bz = (lam**2 / (F_rr * F_tt)) ** 2
    z = np.zeros_like(Br)
    dBr = {"Frr": 2 * Br / F_rr, "Ftt": z, "lam": -2 * Br / lam}
    dBt = {"Frr": z, "Ftt": 2 * Bt / F_tt, "lam": -2 * Bt / lam}
    dBz = {"Frr": -2 * Bz / F_rr, "Ftt": -2 * Bz / F_tt, "lam": 4 * Bz / lam}
    return (Br, Bt, Bz), (dBr, dBt, dBz)


@dataclass(frozen=True)
class PlasticLaw:
    """One elasto-plastic law of the incompressible film (docs/model.md section 10).

    Parameters
    ----------
    kind : {'deformation', 'von-mises'}
        Deformation theory (power law, history-free) or von Mises with linear isotropic hardening.
    yield_stress : float
        sigma_Y0 / G_b, initial yield stress (> 0; inf is the elastic law).
    hardening_exponent : float
        n of deformation theory (> 1; SI: n = 2).
    plastic_modulus : float
        G' / G_b of the von Mises hardening law, in (0, 1) (SI: 0.1); the tangent while
        yielding is G'/(1 + G').
    """

    kind: str
    yield_stress: float = math.inf
    hardening_exponent: float = 2.0
    plastic_modulus: float = 0.1

    def __post_init__(self):
        if self.kind not in PLASTICITY_LAWS:
            raise ParameterError("plasticity", self.kind, " or ".join(map(repr, PLASTICITY_LAWS)))

    @property
    def has_history(self) -> bool:
        return self.kind == "von-mises"

    @property
    def tangent_ratio(self) -> float:
        """G'_tangent/G_b while yielding: G'/(1 + G') (von Mises; deformation theory's varies)."""
        return self.plastic_modulus / (1.0 + self.plastic_modulus)

    def initial_history(self, n) -> PlasticHistory | None:
        """Zero history at n points (None for the history-free deformation theory)."""
        return PlasticHistory.zeros(n) if self.has_history else None

    # ------------------------------------------------------------------ stresses
    def plane_stress(self, Fe_rr, Fe_tt, history=None):
        """gamma, sigma_rr, sigma_tt (Cauchy / G_b) at F_e, from the frozen `history` (von Mises)."""
        if self.kind == "deformation":
            return deformation_stress(Fe_rr, Fe_tt, self.yield_stress, self.hardening_exponent)
        return von_mises_stress(Fe_rr, Fe_tt, history, self.yield_stress, self.plastic_modulus)[:3]

    def update(self, Fe_rr, Fe_tt, history):
        """The history after the increment to F_e (von Mises; None for deformation theory)."""
        if not self.has_history:
            return None
        return von_mises_stress(Fe_rr, Fe_tt, history, self.yield_stress, self.plastic_modulus)[3]

    def plastic_strain(self, Fe_rr, Fe_tt, history=None):
        """Equivalent plastic strain (units of sigma_e): eps_bar_p after the increment (von Mises),
        e - sigma_e (deformation theory)."""
        if self.has_history:
            return self.update(Fe_rr, Fe_tt, history).cumulative
        E = deviatoric_deformation(Fe_rr, Fe_tt)
        e = equivalent_stress(*E)
        return e - deformation_equivalent_stress(e, self.yield_stress, self.hardening_exponent)[0]

    @property
    def elastic(self) -> bool:
        """sigma_Y0 = inf: the elastic law, whose Piola stresses are `chemomech.piola_stress` itself."""
        return math.isinf(self.yield_stress)

    def piola_stress(self, F_rr, F_tt, lam, history=None):
        """S_rr = gamma sigma_rr F_tt and S_tt = gamma sigma_tt F_rr at F_e = F/lambda_g."""
        if self.elastic:
            return piola_stress(F_rr, F_tt, lam)
        g, srr, stt = self.plane_stress(np.asarray(F_rr) / lam, np.asarray(F_tt) / lam, history)
        return g * srr * F_tt, g * stt * F_rr

    def plane_stress_derivatives(self, F_rr, F_tt, lam, history=None):
        """d(gamma, sigma_rr, sigma_tt)/d(F_rr, F_tt, lambda_g), analytic; keys as `chemomech.plane_stress_derivatives`.

        Von Mises: the algorithmic (consistent) tangent of the return from the frozen history;
        a point exactly on the surface (relative 1e-9) counts as yielding when its history says
        it yielded in the last increment (the loading is then expected to continue).
        """
        F_rr = np.asarray(F_rr, dtype=float)
        F_tt = np.asarray(F_tt, dtype=float)
        lam = np.asarray(lam, dtype=float)
        (Br, Bt, Bz), dB = _dB(F_rr, F_tt, lam)
        g = lam**2 / (F_rr * F_tt)
        out = {"g_Frr": -g / F_rr, "g_Ftt": -g / F_tt, "g_lam": 2 * g / lam}
        m = (Br + Bt + Bz) / 3.0
        Er, Et, Ez = Br - m, Bt - m, Bz - m
        if self.kind == "deformation":
            e = equivalent_stress(Er, Et, Ez)
            c, dc = deformation_factor(e, self.yield_stress, self.hardening_exponent)
            with np.errstate(divide="ignore", invalid="ignore"):
                k = np.where(e > 0, 1.5 * dc / e, 0.0)   # dc/dx = k sum_i E_i dB_i/dx
            for x in ("Frr", "Ftt", "lam"):
                dcx = k * (Er * dB[0][x] + Et * dB[1][x] + Ez * dB[2][x])
                out["rr_" + x] = dcx * (Br - Bz) + c * (dB[0][x] - dB[2][x])
                out["tt_" + x] = dcx * (Bt - Bz) + c * (dB[1][x] - dB[2][x])
            return out
        h = history
        Ep_z = -(h.plastic_rr + h.plastic_tt)
        sr, st, sz = Er - h.plastic_rr, Et - h.plastic_tt, Ez - Ep_z
        trial = equivalent_stress(sr, st, sz)
        sy = self.yield_stress + self.plastic_modulus * h.cumulative
        G = self.plastic_modulus
        plastic = (trial > sy) | (h.yielding & (trial >= sy * (1 - 1e-9)))
        with np.errstate(divide="ignore", invalid="ignore"):
            beta = np.where(plastic, (G + sy / trial) / (1 + G), 1.0)
            k = np.where(plastic, -1.5 * sy / ((1 + G) * trial**3), 0.0)  # d beta/dx = k sum_i s_i dB_i/dx
        d_rr = (Br - Bz) - (h.plastic_rr - Ep_z)
        d_tt = (Bt - Bz) - (h.plastic_tt - Ep_z)
        for x in ("Frr", "Ftt", "lam"):
            db = k * (sr * dB[0][x] + st * dB[1][x] + sz * dB[2][x])
            out["rr_" + x] = db * d_rr + beta * (dB[0][x] - dB[2][x])
            out["tt_" + x] = db * d_tt + beta * (dB[1][x] - dB[2][x])
        return out

    def piola_stress_derivatives(self, F_rr, F_tt, lam, history=None):
        """d(S_rr, S_tt)/d(F_rr, F_tt, lambda_g); keys as `chemomech.piola_stress_derivatives`."""
        if self.elastic:
            return piola_stress_derivatives(F_rr, F_tt, lam)
        F_rr = np.asarray(F_rr, dtype=float)
        F_tt = np.asarray(F_tt, dtype=float)
        g, srr, stt = self.plane_stress(F_rr / lam, F_tt / lam, history)
        d = self.plane_stress_derivatives(F_rr, F_tt, lam, history)
        out = {}
        for x in ("Frr", "Ftt", "lam"):
            out["rr_" + x] = (d["g_" + x] * srr + g * d["rr_" + x]) * F_tt + (g * srr if x == "Ftt" else 0.0)
            out["tt_" + x] = (d["g_" + x] * stt + g * d["tt_" + x]) * F_rr + (g * stt if x == "Frr" else 0.0)
        return out

    def rim_stretch(self, F_tt, lam, history=None) -> float:
        """F_rr at a free edge, sigma_rr(F_rr, F_tt, lambda_g) = 0 (closed form for both laws).

        Deformation theory: the elastic root F_rr = lambda^(3/2) F_tt^(-1/2). Von Mises:
        sigma_rr = 0 means B_rr - gamma^2 = d := E^p_rr - E^p_zz, a quadratic in x = a_rr^2,
        x^2 - d x - 1/a_tt^2 = 0, whether or not the point yields (the return only scales the
        stress by beta > 0). `history` holds the edge point's values (scalars).
        """
        if not self.has_history:
            return float(free_edge_stretch(F_tt, lam))
        att = F_tt / lam
        d = float(history.plastic_rr - (-(history.plastic_rr + history.plastic_tt)))
        x = 0.5 * (d + math.sqrt(d * d + 4.0 / att**2))
        return float(lam * math.sqrt(x))
