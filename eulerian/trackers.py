"""py-pde trackers: recording the saved states and stopping a run that goes wrong.

`HealthTracker` is called at every saved time. It records the state and stops
the run with a `ConvergenceError` naming the cause when

* the data are not finite ("non-finite data");
* the reference map folds, dR0/dr <= 0 inside the biofilm ("reference map folded");
* the biofilm mass int phi rho dA drifts from its initial value plus the mass
  produced, int s dA, by more than `mass_tolerance` (relative) ("mass drift");
* the measured lab-frame interface width (phi from 0.9 to 0.1) exceeds
  `width_tolerance` times the nominal 2 atanh(0.8) eps ("interface wider than
  allowed"), or the interface is not resolved by the grid;
* the diffuse layer comes within 6 eps of the domain edge ("domain too small").
"""

from __future__ import annotations

import logging

import numpy as np
from pde.trackers.base import TrackerBase

from chemomech import ConvergenceError

__all__ = ["HealthTracker"]

_log = logging.getLogger(__name__)


class HealthTracker(TrackerBase):
    """Record the state at each interrupt and check it (see module docstring).

    Parameters
    ----------
    interrupts : float
        Interval between saved times.
    measure : callable
        ``measure(data) -> dict`` with keys ``mass, produced, width, r_b, min_slope, r_edge``
        (the solver's diagnostics of one state).
    eps : float
        Interface width eps.
    mass_tolerance, width_tolerance : float
        Thresholds (see module docstring).
    """

    name = "eulerian_health"

    def __init__(self, interrupts, *, measure, eps, nominal_width, domain, mass_tolerance=0.02,
                 width_tolerance=2.0, bar=None):
        super().__init__(interrupts=interrupts)
        self.bar = bar
        self.measure = measure
        self.eps = eps
        self.nominal_width = nominal_width
        self.domain = domain
        self.mass_tolerance = mass_tolerance
        self.width_tolerance = width_tolerance
        self.times: list[float] = []
        self.states: list[np.ndarray] = []
        self.metrics: list[dict] = []
        #: the memory carried with the material at each saved state (von Mises history, the
        #: previous-step regime flags; `eulerian.polar.update_memory`), when the physics has one
        self.memories: list[np.ndarray] = []
        self._mass0 = None

    def handle(self, field, t: float, memory=None) -> None:
        data = field.data
        if not np.all(np.isfinite(data)):
            raise ConvergenceError("non-finite data in the state (the step blew up)", tau=t)
        m = self.measure(data, memory) if getattr(self.measure, "reads_memory", False) else self.measure(data)
        if self._mass0 is None:
            self._mass0 = m["mass"]
        drift = (m["mass"] - self._mass0 - m["produced"]) / m["mass"]
        m["mass_drift"] = drift
        if m["min_slope"] <= 0:
            raise ConvergenceError("reference map folded (dR0/dr <= 0 inside the biofilm)", tau=t)
        if not np.isfinite(drift) or abs(drift) > self.mass_tolerance:
            raise ConvergenceError(
                f"mass drift {drift:+.3g} exceeds the tolerance {self.mass_tolerance:g} "
                "(biofilm mass vs initial mass plus the integrated growth 2 k_g rho)", tau=t)
        ratio = m["width"] / self.nominal_width
        if not np.isfinite(ratio) or ratio > self.width_tolerance:
            raise ConvergenceError(
                f"interface wider than allowed: measured width {m['width']:.4g} is {ratio:.3g} x the "
                f"nominal {self.nominal_width:.4g} for eps = {self.eps:g} (limit {self.width_tolerance:g} x; "
                "under-resolved or distorted interface)", tau=t)
        if m["r_edge"] > self.domain - 6 * self.eps:
            raise ConvergenceError(
                f"domain too small: the biofilm edge r_b = {m['r_b']:.4g} came within 6 eps of the "
                f"domain radius {self.domain:g}", tau=t)
        self.times.append(float(t))
        self.states.append(data.copy())
        self.metrics.append(m)
        if memory is not None:
            self.memories.append(memory.copy())
        if self.bar is not None:
            self.bar.update(float(t) - self.bar.n)
        _log.debug("tau=%.4g r_b=%.5g drift=%.2e width ratio=%.3g", t, m["r_b"], drift, ratio)
