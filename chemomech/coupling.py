r"""The interface between the frictional biofilm and the agar block (issue 27; docs/model.md section 14).

Two solvers meet at the agar surface z = 0 and each gives the other one field:

* the agar gives the biofilm its **surface concentration** c_s(r) (`SurfaceField`), read at each
  material point's *current* position r: the growth rate there is k_g(c_s(r)), the same growth law
  as with the reduced 2D nutrient, whose c_parallel it replaces;
* the biofilm gives the agar its **footprint** (`Footprint`): the current positions of its nodes
  (r_b the last one) and its density 1/J_e there (biomass per current area relative to the
  inoculum's, J_e = F_rr F_tt / lambda_g^2). The agar surface then loses

  .. math:: -D\,\partial_z c = J_0\,\phi(c_s)/J_e \quad (r < r_b), \qquad 0 \quad (r > r_b),

  the Monod flux of SI IIE per unit biomass (the kinematic biofilm has J_e = 1).

`SurfaceField.mean` and `face_weights` are what a time-symmetric coupling freezes over a macro step
(the mean of the fields at its two ends, `comparisons.coupled`).

Why here. The layers (tests/test_layers.py) let `lagrangian` and `nutrient3d` import only
`chemomech`, and only `comparisons` import the solvers. The two fields are data both solvers speak,
so they live in `chemomech` (numpy only, no solver in it): `lagrangian.stepper` takes a
`SurfaceField` and returns a `Footprint`, `nutrient3d.NutrientStepper.advance` takes
`face_weights`, and the coupling loop itself, which drives both, lives in `comparisons.coupled`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Protocol

import numpy as np

__all__ = ["SurfaceField", "Footprint", "face_weights", "mean_face_weights", "Agar", "Biofilm"]


@dataclass(frozen=True)
class SurfaceField:
    """What the agar gives the biofilm: the surface concentration c_s at radii ``r`` (increasing) at ``tau``.

    ``field(r)`` is the piecewise-linear interpolant (constant beyond the ends), ``field.slope(r)``
    its derivative (the Jacobian of a growth rate k_g(c_s(r))).

    >>> f = SurfaceField(np.array([0.0, 1.0, 2.0]), np.array([0.2, 0.4, 1.0]), 0.0)
    >>> round(float(f(0.5)), 12), round(float(f.slope(1.5)), 12)
    (0.3, 0.6)
    """

    r: np.ndarray
    c: np.ndarray
    tau: float

    def __call__(self, r):
        return np.interp(r, self.r, self.c)

    @functools.cached_property
    def _segments(self):
        """The slope of each interval (the field is frozen: computed once, not at every rate call)."""
        return np.diff(self.c) / np.diff(self.r)

    def slope(self, r):
        seg = self._segments
        k = np.searchsorted(self.r, r, side="right") - 1
        inside = (k >= 0) & (k < seg.size)
        return np.where(inside, seg[np.clip(k, 0, seg.size - 1)], 0.0)

    @staticmethod
    def mean(a: "SurfaceField", b: "SurfaceField") -> "SurfaceField":
        """The field (a + b)/2 at the mean time (the same radii)."""
        if a.r.shape != b.r.shape or not np.array_equal(a.r, b.r):
            raise ValueError("SurfaceField.mean: the fields are on different radii")
        return SurfaceField(a.r, 0.5 * (a.c + b.c), 0.5 * (a.tau + b.tau))


@dataclass(frozen=True)
class Footprint:
    """What the biofilm gives the agar: its nodes' current radii ``r`` (increasing, r[-1] = r_b) and its
    density 1/J_e there (``density``), at ``tau``."""

    r: np.ndarray
    density: np.ndarray
    tau: float

    @property
    def r_b(self) -> float:
        return float(self.r[-1])


def face_weights(footprint: Footprint, covered, face_r):
    """(w, density) of the agar's uptake faces: ``covered(r_b)`` (the faces' covered fractions) and the
    density at the face centres ``face_r`` (at r_b for a face whose centre is outside).

    >>> fp = Footprint(np.array([0.0, 1.0]), np.array([2.0, 1.0]), 0.0)
    >>> w, d = face_weights(fp, lambda rb: np.clip((rb - np.array([0.0, 1.0])) / 1.0, 0, 1), np.array([0.5, 1.5]))
    >>> w.tolist(), d.tolist()
    ([1.0, 0.0], [1.5, 1.0])
    """
    w = np.clip(np.asarray(covered(footprint.r_b), float), 0.0, 1.0)
    return w, np.interp(face_r, footprint.r, footprint.density)


def mean_face_weights(a, b):
    """(w, density) whose flux w * density is the mean of the two weights' (time-symmetric coupling); further
    arrays after the first two are averaged.

    >>> w, d = mean_face_weights((np.array([1.0, 0.0]), np.array([2.0, 1.0])), (np.array([1.0, 1.0]), np.array([1.0, 3.0])))
    >>> w.tolist(), d.tolist()
    ([1.0, 0.5], [1.5, 3.0])
    """
    (wa, da), (wb, db) = a[:2], b[:2]
    w = 0.5 * (wa + wb)
    flux = 0.5 * (wa * da + wb * db)
    out = (w, np.divide(flux, w, out=np.ones_like(flux), where=w > 0))
    if len(a) > 2:   # any further per-face arrays (a reservoir's hold) are averaged too
        out += tuple(0.5 * (x + y) for x, y in zip(a[2:], b[2:]))
    return out


class Agar(Protocol):
    """An agar block a coupling can drive (`comparisons.coupled`)."""

    def surface(self) -> SurfaceField: ...

    def advance(self, tau_to: float, weights) -> None: ...


class Biofilm(Protocol):
    """A biofilm a coupling can drive (`lagrangian.stepper.BiofilmStepper`)."""

    def footprint(self) -> Footprint: ...

    def advance(self, tau_to: float, source: SurfaceField) -> None: ...
