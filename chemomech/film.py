r"""The film law, in one place: choose the law, compute the stress, close the wrinkles, form gamma sigma.

The whole constitutive law of the film of docs/model.md sections 3, 9 and 10, as every solver
uses it, in the order of the Lagrangian model:

1. the law (`law_code`: incompressible or compressible neo-Hookean, deformation-theory or von
   Mises plasticity) gives the flat pre-stress s0 and the vertical stretch gamma at the elastic
   stretches (a_rr, a_tt) = (F_rr, F_tt)/lambda_g (von Mises: returning from a frozen history);
2. with a finite critical stress the wrinkling closure (``closure`` 'script' or 'si'; the script's
   regime flags of the current state or of the previous step) relaxes s0 to sigma and gives the
   amplitude A~, the shape S~ and the friction factor q;
3. the membrane stresses T = gamma sigma (Eulerian solvers) or the Piola-type stresses
   S_rr = gamma sigma_rr F_tt, S_tt = gamma sigma_tt F_rr with their derivatives and the
   free-edge root S_rr = 0 (the Lagrangian solver's force balance, Jacobian and rim).

`FilmLaw` holds one choice of the law (`FilmLaw.of` a `chemomech.ModelParameters`);
`FilmLaw.stress` is the array function (`film_stress` the same with keywords), and its compiled
scalar mirror is `chemomech.kernels.film_law_k`, whose arguments are `FilmLaw.kernel_arguments`
(tests/test_chemomech_kernels.py checks that they agree). The names and codes of the choices are
in `chemomech.codes`.

>>> f = FilmLaw(critical_stress=0.2).stress(1.3, 0.8)   # radially stretched, hoop compression beyond sigma_c
>>> float(f.sigma_tt), int(f.phase)
(-0.2, 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .closures import check_closure
from .codes import (CLOSURE_CODES, LAW_COMPRESSIBLE, LAW_DEFORMATION, LAW_INCOMPRESSIBLE, LAW_VON_MISES, PLASTIC_CODES,
                    law_of)
from .errors import ParameterError
from .mechanics import (compressible_stress, incompressible_stress, lame_ratio, piola_stress,
                        piola_stress_derivatives, plane_stress_derivatives)
from .plasticity import PlasticLaw, deformation_stress, von_mises_stress
from .wrinkling import free_edge_stretch, wrinkle_closure, wrinkle_closure_derivatives, wrinkle_regime

__all__ = ["FilmLaw", "FilmStress", "film_stress", "law_code", "closure_code"]


def law_code(poisson_ratio=None, plasticity=None) -> int:
    """The law code (`chemomech.codes`) of a ``poisson_ratio`` (None: incompressible) or a ``plasticity``.

    >>> law_code(), law_code(0.37), law_code(plasticity="deformation"), law_code(plasticity="von-mises")
    (0, 1, 2, 3)
    """
    if not (plasticity is None or (isinstance(plasticity, str) and plasticity in PLASTIC_CODES)):
        raise ParameterError("plasticity", plasticity, "None, 'deformation' or 'von-mises'")
    if plasticity is not None and poisson_ratio is not None:
        raise ParameterError("poisson_ratio", poisson_ratio, "None with plasticity",
                             hint="the elasto-plastic laws are written for the incompressible film")
    return law_of(PLASTIC_CODES[plasticity], poisson_ratio is not None)


def closure_code(closure) -> int:
    """The closure code (`chemomech.codes`) of a closure name of `chemomech.codes.CLOSURES`.

    >>> closure_code("script"), closure_code("si")
    (0, 1)
    """
    return CLOSURE_CODES[check_closure(closure)]


class FilmStress(NamedTuple):
    """The film law at a pair of elastic stretches (`FilmLaw.stress`); arrays of one shape.

    gamma (vertical stretch), the flat pre-stresses s0_rr, s0_tt, the stresses sigma_rr, sigma_tt
    (relaxed where wrinkled), the membrane stresses T = gamma sigma, the closure's amplitude A~,
    shape S~, friction factor q (1 where flat) and phase (0 flat, 1 stripes, 2 zigzag), and the
    von Mises history after the return (None for the other laws).
    """

    gamma: np.ndarray
    s0_rr: np.ndarray
    s0_tt: np.ndarray
    sigma_rr: np.ndarray
    sigma_tt: np.ndarray
    T_rr: np.ndarray
    T_tt: np.ndarray
    amplitude: np.ndarray
    shape: np.ndarray
    friction_factor: np.ndarray
    phase: np.ndarray
    history: object = None


@dataclass(frozen=True)
class FilmLaw:
    """One choice of the film law (docs/model.md sections 3, 9, 10); stresses scaled by G_b.

    Parameters
    ----------
    poisson_ratio : float or None
        nu in (0, 1/2) of the compressible neo-Hookean law; None is incompressible.
    plasticity : {None, 'deformation', 'von-mises'}
        The elasto-plastic law (incompressible elastic part), or None (elastic).
    yield_stress, hardening_exponent, plastic_modulus : float
        sigma_Y0/G_b (inf: elastic), n of deformation theory, G'/G_b of von Mises hardening.
    critical_stress : float
        sigma_c/G_b of the wrinkling closure (inf: never wrinkles).
    wrinkle_shape : float
        b, shape constant of the SI-derived closure.
    closure : {'script', 'si'}
        The wrinkling closure.

    The derived ``law`` (the code of `law_code`), ``lame`` (Lambda = 2 nu/(1 - 2 nu), inf when
    incompressible) and ``plastic`` (the `chemomech.plasticity.PlasticLaw`, None when elastic)
    are set on construction.
    """

    poisson_ratio: float | None = None
    plasticity: str | None = None
    yield_stress: float = math.inf
    hardening_exponent: float = 2.0
    plastic_modulus: float = 0.1
    critical_stress: float = math.inf
    wrinkle_shape: float = 2.0 / 3.0
    closure: str = "script"

    def __post_init__(self):
        object.__setattr__(self, "law", law_code(self.poisson_ratio, self.plasticity))
        object.__setattr__(self, "lame", lame_ratio(self.poisson_ratio))
        check_closure(self.closure)
        plastic = None if self.plasticity is None else PlasticLaw(self.plasticity, self.yield_stress,
                                                                  self.hardening_exponent, self.plastic_modulus)
        object.__setattr__(self, "plastic", plastic)

    @classmethod
    def of(cls, params) -> "FilmLaw":
        """The film law of a `chemomech.ModelParameters`."""
        return cls(params.poisson_ratio, params.plasticity, params.yield_stress, params.hardening_exponent,
                   params.plastic_modulus, params.critical_stress, params.wrinkle_shape, params.closure)

    @property
    def wrinkling(self) -> bool:
        return math.isfinite(self.critical_stress)

    def kernel_arguments(self) -> tuple:
        """(law, lame, yield_stress, exponent, plastic_modulus, sigma_c, b, closure) of `chemomech.kernels.film_law_k`.

        The arguments after the stretches; the kernel takes the history (E^p_rr, E^p_tt,
        eps_bar_p) and the script's regime flags after them.
        """
        return (self.law, float(self.lame), float(self.yield_stress), float(self.hardening_exponent),
                float(self.plastic_modulus), float(self.critical_stress), float(self.wrinkle_shape),
                closure_code(self.closure))

    # ------------------------------------------------------------------ at elastic stretches
    def pre_stress(self, Fe_rr, Fe_tt, history=None):
        """gamma, s0_rr, s0_tt (the flat film's Cauchy stresses / G_b) and the von Mises history after the return.

        The law of ``law``: `incompressible_stress`, `compressible_stress` (Lambda = ``lame``),
        `deformation_stress` or `von_mises_stress` from the frozen `history` (the returned
        history is None for the history-free laws).
        """
        if self.law == LAW_VON_MISES:
            return von_mises_stress(Fe_rr, Fe_tt, history, self.yield_stress, self.plastic_modulus)
        if self.law == LAW_DEFORMATION:
            return (*deformation_stress(Fe_rr, Fe_tt, self.yield_stress, self.hardening_exponent), None)
        if self.law == LAW_COMPRESSIBLE:
            return (*compressible_stress(Fe_rr, Fe_tt, self.lame), None)
        return (*incompressible_stress(Fe_rr, Fe_tt), None)

    def stress(self, Fe_rr, Fe_tt, history=None, regime=None) -> FilmStress:
        """The film law at elastic stretches (a_rr, a_tt): `pre_stress`, then the closure, then T = gamma sigma.

        With a finite ``critical_stress`` the closure (`chemomech.wrinkle_closure` with
        ``closure``, ``wrinkle_shape`` and the script's `regime` flags, None: the current state's)
        relaxes s0 and gives A~, S~ and q; T = gamma sigma with gamma of the pre-stressed film.
        The compiled mirror is `chemomech.kernels.film_law_k`.
        """
        Fe_rr = np.asarray(Fe_rr, dtype=float)
        Fe_tt = np.asarray(Fe_tt, dtype=float)
        gamma, s0rr, s0tt, new = self.pre_stress(Fe_rr, Fe_tt, history)
        gamma, s0rr, s0tt = np.broadcast_arrays(gamma, s0rr, s0tt)
        zero = np.zeros_like(gamma)
        srr, stt, amp, shape, q, phase = s0rr, s0tt, zero, zero, np.ones_like(gamma), zero.astype(int)
        if self.wrinkling:
            wr = wrinkle_closure(s0rr, s0tt, self.critical_stress, self.wrinkle_shape, closure=self.closure,
                                 vertical_stretch=gamma, regime=regime)
            srr, stt, amp, shape, phase = wr.sigma_rr, wr.sigma_tt, wr.amplitude, wr.shape, wr.phase
            q = np.asarray(wr.friction_factor, dtype=float) + zero
        return FilmStress(gamma, s0rr, s0tt, srr, stt, gamma * srr, gamma * stt, amp, shape, q, phase, new)

    def regime_flags(self, Fe_rr, Fe_tt, history=None):
        """The script closure's regime flags (`chemomech.wrinkle_regime`) of the flat pre-stress at (a_rr, a_tt)."""
        _, s0rr, s0tt, _ = self.pre_stress(Fe_rr, Fe_tt, history)
        return wrinkle_regime(s0rr, s0tt, self.critical_stress)

    # ------------------------------------------------------------------ Piola form (Lagrangian)
    def piola(self, F_rr, F_tt, lam, history=None, regime=None):
        """(S_rr, S_tt, q, closed): the Piola-type stresses S_rr = gamma sigma_rr F_tt, S_tt = gamma sigma_tt F_rr.

        At total stretches F and growth stretch lambda_g; ``closed`` is the `FilmStress` at
        F/lambda_g when the closure ran (None for the flat and the plastic films). Flat points keep
        `chemomech.piola_stress` (and plastic films `PlasticLaw.piola_stress`), so a wrinkling run
        is bitwise the flat run until the first point wrinkles.
        """
        if self.plastic is not None:
            Srr, Stt = self.plastic.piola_stress(F_rr, F_tt, lam, history)
            return Srr, Stt, 1.0, None
        Srr, Stt = piola_stress(F_rr, F_tt, lam, self.poisson_ratio)
        if not self.wrinkling:
            return Srr, Stt, 1.0, None
        closed = self.stress(F_rr / lam, F_tt / lam, regime=regime)
        on = closed.phase > 0
        if on.any():
            Srr = np.where(on, closed.gamma * closed.sigma_rr * F_tt, Srr)
            Stt = np.where(on, closed.gamma * closed.sigma_tt * F_rr, Stt)
        return Srr, Stt, closed.friction_factor, closed

    def piola_derivatives(self, F_rr, F_tt, lam, history=None, regime=None):
        """(S_rr, S_tt, q, d): `piola` and d(S_rr, S_tt, q)/d(F_rr, F_tt, lambda_g), the closure evaluated once.

        ``d`` has the keys of `chemomech.piola_stress_derivatives` (``'rr_Frr'``, ...) and, when
        the closure ran, ``'q_Frr'``, ``'q_Ftt'``, ``'q_lam'``: analytic, by the chain rule through
        `chemomech.plane_stress_derivatives` and `chemomech.wrinkle_closure_derivatives` where
        wrinkled; the plastic films' are `PlasticLaw.piola_stress_derivatives`.
        """
        Srr, Stt, q, closed = self.piola(F_rr, F_tt, lam, history, regime)
        if self.plastic is not None:
            return Srr, Stt, q, self.plastic.piola_stress_derivatives(F_rr, F_tt, lam, history)
        d = piola_stress_derivatives(F_rr, F_tt, lam, self.poisson_ratio)
        if closed is None:
            return Srr, Stt, q, d
        gamma = closed.gamma
        on = closed.phase > 0
        cd = wrinkle_closure_derivatives(closed.s0_rr, closed.s0_tt, self.critical_stress, self.wrinkle_shape,
                                         closure=self.closure, vertical_stretch=gamma, regime=regime)
        pd = plane_stress_derivatives(F_rr, F_tt, lam, self.poisson_ratio)
        for x in ("Frr", "Ftt", "lam"):
            ds_rr = cd["rr_srr"] * pd["rr_" + x] + cd["rr_stt"] * pd["tt_" + x]
            ds_tt = cd["tt_srr"] * pd["rr_" + x] + cd["tt_stt"] * pd["tt_" + x]
            dg = pd["g_" + x]
            dSrr = (dg * closed.sigma_rr + gamma * ds_rr) * F_tt + (gamma * closed.sigma_rr if x == "Ftt" else 0.0)
            dStt = (dg * closed.sigma_tt + gamma * ds_tt) * F_rr + (gamma * closed.sigma_tt if x == "Frr" else 0.0)
            d["rr_" + x] = np.where(on, dSrr, d["rr_" + x])
            d["tt_" + x] = np.where(on, dStt, d["tt_" + x])
            d["q_" + x] = cd["q_srr"] * pd["rr_" + x] + cd["q_stt"] * pd["tt_" + x] + cd["q_gamma"] * dg
        return Srr, Stt, q, d

    def rim_stretch(self, F_rr0, F_tt, lam, history=None) -> float:
        """F_rr at a traction-free edge, S_rr(F_rr, F_tt, lambda_g) = 0 with the relaxed stress (current regime).

        Incompressible law: the closed form of `chemomech.wrinkling.free_edge_stretch` (flat:
        F_rr = lambda^{3/2} F_tt^{-1/2}; in stripes the root of the closures' relaxed
        sigma_rr = 0). Plastic laws: `PlasticLaw.rim_stretch` (von Mises from the edge point's
        `history`, scalars). Compressible law: Newton in ln F_rr on `piola` from ``F_rr0``
        (returned as it is where Newton fails).
        """
        if self.plastic is not None:
            return self.plastic.rim_stretch(F_tt, lam, history)
        if self.law == LAW_INCOMPRESSIBLE:
            return float(free_edge_stretch(F_tt, lam, self.critical_stress if self.wrinkling else np.inf))
        x = np.log(F_rr0)
        for _ in range(40):
            F = np.exp(x)
            g = self.piola(np.array([F]), np.array([F_tt]), np.array([lam]))[0][0]
            dF = 1e-7 * F
            g2 = self.piola(np.array([F + dF]), np.array([F_tt]), np.array([lam]))[0][0]
            slope = (g2 - g) / dF * F
            if not np.isfinite(slope) or slope <= 0:
                return F_rr0
            step = g / slope
            x -= np.clip(step, -1.0, 1.0)
            if abs(step) < 1e-13:
                return float(np.exp(x))
        return F_rr0


def film_stress(Fe_rr, Fe_tt, *, poisson_ratio=None, plasticity=None, yield_stress=math.inf,
                hardening_exponent=2.0, plastic_modulus=0.1, history=None, critical_stress=math.inf,
                wrinkle_shape=2.0 / 3.0, closure="script", regime=None) -> FilmStress:
    """`FilmLaw.stress` with the law given by keywords (`FilmLaw`'s fields, the frozen von Mises
    `history` and the script's `regime` flags).

    >>> f = film_stress(0.9, 0.9)
    >>> round(float(f.sigma_tt), 6) == round(0.9**2 - 1 / 0.9**4, 6), float(f.friction_factor)
    (True, 1.0)
    """
    law = FilmLaw(poisson_ratio, plasticity, yield_stress, hardening_exponent, plastic_modulus, critical_stress,
                  wrinkle_shape, closure)
    return law.stress(Fe_rr, Fe_tt, history, regime)
