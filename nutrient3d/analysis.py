r"""Diagnostics of the nutrient results used by the tests and Fig. S2.

* `local_slope`: d ln y / d ln tau by centred differences (the tau^(-1/2) law of SI IIE);
* `erf_master`: the similarity profile f(x) = erf(x/2) of f'' + x f'/2 = 0, f(0) = 0, f(inf) = 1
  written in z: f = erf(|z|/(2 sqrt(D tau)));
* `collapse_residual`: max over z of |c(0, z, tau) - [c_0 + (1 - c_0) f]|, c_0 = c(0, 0, tau);
* `linear_uptake_surface`: the closed-form surface value of the semi-infinite column with the
  linear flux -D c_z = h c (Carslaw & Jaeger 2.7): c(0, tau) = exp(h^2 tau/D) erfc(h sqrt(tau/D)).
"""

from __future__ import annotations

import numpy as np

__all__ = ["local_slope", "erf_master", "collapse_residual", "linear_uptake_surface", "linear_uptake_profile"]


def local_slope(tau, y):
    """Local log-log slope d ln y/d ln tau (centred differences, one-sided at the ends)."""
    tau, y = np.asarray(tau, float), np.asarray(y, float)
    return np.gradient(np.log(y), np.log(tau))


def erf_master(z, tau, diffusivity):
    """f = erf(|z| / (2 sqrt(D tau))), the master curve of the collapse."""
    from scipy.special import erf

    return erf(np.abs(z) / (2 * np.sqrt(diffusivity * tau)))


def collapse_residual(z, c_profile, c_surface, tau, diffusivity):
    """max |c(z) - [c_0 + (1 - c_0) f(z)]| over the profile (see module docstring)."""
    pred = c_surface + (1 - c_surface) * erf_master(z, tau, diffusivity)
    return float(np.max(np.abs(np.asarray(c_profile) - pred)))


def linear_uptake_surface(tau, h, diffusivity):
    """c(0, tau) of the semi-infinite column with -D c_z = h c at z = 0 and c(tau = 0) = 1."""
    from scipy.special import erfcx

    return erfcx(h * np.sqrt(np.asarray(tau, float) / diffusivity))


def linear_uptake_profile(z, tau, h, diffusivity):
    """c(z, tau) of the same problem: erf(x) + exp(h x/D + h^2 tau/D) erfc(x + h sqrt(tau/D)), x = |z|/(2 sqrt(D tau))."""
    from scipy.special import erf, erfcx

    x = np.abs(z) / (2 * np.sqrt(diffusivity * tau))
    b = h * np.sqrt(tau / diffusivity)
    # exp(2 x b + b^2) erfc(x + b) = exp(-x^2) erfcx(x + b)
    return erf(x) + np.exp(-x * x) * erfcx(x + b)
