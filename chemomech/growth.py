"""Monod uptake and the one parametrised growth law (docs/model.md section 3).

.. math::

    \\phi(c) = \\frac{c}{K + c}, \\qquad
    k_g(c) = k_r + (g - k_r)\\,\\frac{\\phi(c)}{\\phi_\\mathrm{ref}}

`GrowthLaw.rate` is always the *stretch* rate k_g: the growth stretch obeys
d lambda_g/dtau = k_g(c) lambda_g at a fixed material point, and the areal
density (or area) grows at the areal rate k_a = 2 k_g (`GrowthLaw.areal_rate`).

* ``normalised`` (main model): g = 1, phi_ref = phi(1), so k_g(1) = 1 and k_g(0) = k_r;
* ``areal`` (3D-vs-2D scenes, docs/model.md section 5): areal rate k_a = 2 phi(c), i.e. k_g = phi(c)
  (phi_ref = 1, k_r = 0, g = 1);
* ``uniform``: k_g == 1 everywhere (SI III);
* ``stopped``: k_g == 0 (growth switched off, e.g. a biofilm moved to 4 C; docs/model.md section 10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import check_positive, check_range

__all__ = ["monod", "monod_derivative", "GrowthLaw"]


def monod(c, half_rate):
    """Monod factor phi(c) = c/(K + c), dimensionless.

    Negative c (a numerical undershoot) is clipped to 0 so the uptake never
    becomes a source.

    >>> float(monod(0.5, 0.5))
    0.5
    """
    c = np.maximum(np.asarray(c, dtype=float), 0.0)
    return c / (half_rate + c)


def monod_derivative(c, half_rate):
    """d phi/dc = K/(K + c)^2 (0 for c < 0, matching the clipping of `monod`)."""
    c = np.asarray(c, dtype=float)
    d = half_rate / (half_rate + np.maximum(c, 0.0)) ** 2
    return np.where(c < 0, 0.0, d)


@dataclass(frozen=True)
class GrowthLaw:
    """Growth rate k(c) = k_r + (g - k_r) phi(c)/phi_ref (see module docstring).

    Parameters
    ----------
    half_rate : float
        K (> 0).
    residual : float
        k_r in [0, 1), the rate at c = 0 (relative to g for the normalised law).
    gain : float
        g, the rate reached at the reference concentration (1 normalised, 2 areal).
    normalise : bool
        If True phi_ref = phi(1), else phi_ref = 1.
    is_uniform : bool
        If True the rate is `gain` everywhere, independent of c.
    """

    half_rate: float = 0.5
    residual: float = 0.15
    gain: float = 1.0
    normalise: bool = True
    is_uniform: bool = False

    def __post_init__(self):
        check_positive("half_rate", self.half_rate)
        check_range("residual_growth", self.residual, 0, 1, hi_open=True)
        check_range("growth_factor", self.gain, 0, None, lo_open=not self.is_uniform)

    @classmethod
    def normalised(cls, half_rate=0.5, residual=0.15):
        """Main model: k_g(c) = (1 - k_r) phi(c)/phi(1) + k_r."""
        return cls(half_rate=half_rate, residual=residual, gain=1.0, normalise=True)

    @classmethod
    def areal(cls, half_rate=0.4, areal_gain=2.0):
        """3D-vs-2D scenes: areal rate k_a(c) = areal_gain * phi(c) (2 phi(c)), so k_g = k_a/2.

        >>> float(GrowthLaw.areal(0.4).areal_rate(0.4))
        1.0
        """
        return cls(half_rate=half_rate, residual=0.0, gain=areal_gain / 2.0, normalise=False)

    @classmethod
    def uniform(cls, rate=1.0):
        """k == rate everywhere."""
        return cls(half_rate=1.0, residual=0.0, gain=rate, normalise=False, is_uniform=True)

    @classmethod
    def stopped(cls):
        """k == 0 everywhere: no growth (`ModelParameters.growth_until`)."""
        return cls(half_rate=1.0, residual=0.0, gain=0.0, normalise=False, is_uniform=True)

    @property
    def _phi_ref(self) -> float:
        return 1.0 / (self.half_rate + 1.0) if self.normalise else 1.0

    def rate(self, c):
        """Stretch growth rate k_g(c), dimensionless (scaled by k_g^max = 1/tau_0)."""
        c = np.asarray(c, dtype=float)
        if self.is_uniform:
            return np.full_like(c, self.gain)
        return self.residual + (self.gain - self.residual) * monod(c, self.half_rate) / self._phi_ref

    @property
    def max_rate(self) -> float:
        """The largest stretch rate the law gives for 0 <= c <= 1 (the agar's c = 1 bounds the nutrient).

        k is monotone in c, so it is k(1) or k_r at c = 0, whichever is larger; a run's lambda_g
        cannot exceed e^(max_rate tau).

        >>> GrowthLaw.normalised().max_rate, GrowthLaw.uniform(2.0).max_rate
        (1.0, 2.0)
        """
        if self.is_uniform:
            return float(self.gain)
        return float(max(self.rate(1.0), self.residual))

    def areal_rate(self, c):
        """k_a = 2 k_g(c), the rate of areal growth (area or areal density)."""
        return 2.0 * self.rate(c)

    def rate_derivative(self, c):
        """dk/dc."""
        c = np.asarray(c, dtype=float)
        if self.is_uniform:
            return np.zeros_like(c)
        return (self.gain - self.residual) * monod_derivative(c, self.half_rate) / self._phi_ref
