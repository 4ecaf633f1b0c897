"""Expected biofilm radius, for sizing and checking the fixed Eulerian domain.

The expected radius r_b(tau_end) is passed in by the caller when it has one
(`comparisons` predicts it by a coarse Lagrangian run); it only sizes the domain
and never enters the Eulerian solution. Without it, the upper bound below is
used: this package imports no other solver.

The friction-free (kinematic, docs/model.md section 4) nutrient-limited biofilm bounds
the radius of the frictional one from above: friction only slows the
spreading, and elastic compression (J_e < 1) only shrinks the area for a given
mass, while its higher density lowers c and hence the growth. The bound is
computed from the reduced model on the scaled coordinate s = r/r_b in [0, 1]:

.. math::

    \\frac{dr_b}{d\\tau} = r_b\\int_0^1 2k_g(c)\\,s\\,ds, \\qquad
    \\partial_\\tau c|_s = \\frac{D}{r_b^2}\\frac{1}{s}\\partial_s(s\\,\\partial_s c)
    + s\\frac{\\dot r_b}{r_b}\\partial_s c - Q_0\\frac{c}{K + c}, \\quad c(1) = 1,

with 40 cells and scipy's BDF (a fraction of a second). For uniform growth it
is exactly e^tau.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from chemomech import ModelParameters, monod

__all__ = ["kinematic_radius", "expected_radius", "required_domain", "crossing"]


def kinematic_radius(params: ModelParameters, tau_end: float, *, cells: int = 40) -> float:
    """r_b(tau_end) of the friction-free kinematic biofilm (an upper bound; see module doc)."""
    law = params.growth_law()
    if law.is_uniform:
        return math.exp(law.gain * tau_end)
    from scipy.integrate import solve_ivp

    n = cells
    ds = 1.0 / n
    s = (np.arange(n) + 0.5) * ds
    sf = np.arange(n + 1) * ds
    D, Q0, K = params.diffusivity, params.uptake_rate, params.half_rate

    def rhs(t, y):
        c, rb = y[:n], y[n]
        kg = law.rate(c)
        rate = rb * np.sum(2 * kg * s * ds)
        cg = np.concatenate([[c[0]], c, [2.0 - c[-1]]])
        lap = (sf[1:] * (cg[2:] - cg[1:-1]) - sf[:-1] * (cg[1:-1] - cg[:-2])) / (s * ds * ds)
        grad = (cg[2:] - cg[:-2]) / (2 * ds)
        dc = D / rb**2 * lap + s * (rate / rb) * grad - Q0 * monod(c, K)
        return np.concatenate([dc, [rate]])

    sol = solve_ivp(rhs, (0.0, tau_end), np.concatenate([np.ones(n), [1.0]]), method="BDF",
                    rtol=1e-6, atol=1e-9)
    return float(sol.y[n, -1])


def expected_radius(params: ModelParameters, tau_end: float, radius: float | None = None) -> float:
    """Predicted r_b(tau_end): ``radius`` when the caller knows it, else `kinematic_radius`.

    The Eulerian solver imports no other solver: a caller that has a better prediction
    (``comparisons`` passes a coarse Lagrangian run's radius) hands it in; otherwise the
    friction-free upper bound sizes the domain (larger, so never too small).
    """
    if radius is not None:
        return float(radius)
    return _kinematic_radius_cached(params, float(tau_end))


@functools.lru_cache(maxsize=64)
def _kinematic_radius_cached(params, tau_end):
    return kinematic_radius(params, tau_end)


def required_domain(params: ModelParameters, tau_end: float, eps: float, radius: float | None = None) -> float:
    """Smallest admissible domain radius: 1.02 x the expected radius plus room for the layer.

    The rim needs 8 eps outside it (phi < 1e-6 there) plus 0.1 for the ghost flow;
    the 2% cover the error of the coarse prediction.
    """
    return 1.02 * expected_radius(params, float(tau_end), radius) + 8.0 * eps + 0.1


def crossing(x, f, level):
    """First x where f (decreasing through `level` from the left) crosses `level`; nan if none."""
    idx = np.nonzero((f[:-1] >= level) & (f[1:] < level))[0]
    if idx.size == 0:
        return np.nan
    i = idx[0]
    return x[i] + (f[i] - level) / (f[i] - f[i + 1]) * (x[i + 1] - x[i])
