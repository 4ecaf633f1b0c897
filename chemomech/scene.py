"""Scenes and the rule that picks the least model a scene needs (docs/model.md section 7).

A `Scene` is one physical set-up: parameters, geometry, which physics, the
times to save and the accuracy its comparison states. Every solver accepts a
scene (``comparisons.scenes.run_scene`` dispatches it). `least_model` decides,
from the scene alone (and, for wrinkling, from a flat run's stresses), the
reductions that are valid:

* axisymmetric geometry -> a 1D radial model (material coordinates, or a
  PolarSymGrid / CylindricalGrid2D) instead of a 2D or 3D grid; several inocula
  (discs of radius 1 at given centres) have no axis of symmetry, and only the
  Eulerian Cartesian phase-field grid can run them;
* zero friction -> the kinematic biofilm (J_e = 1, area growth, no force balance);
* compressive stresses that stay below sigma_c -> the flat model, no wrinkling closure;
* no agar block given -> the reduced surface nutrient model (c = 1 at the rim);
* an agar block under a frictional axisymmetric biofilm -> the reduced surface nutrient model when
  its mechanics (r_b, the hoop stresses at the centre and the edge, the first wrinkles' time and
  place) differ from the coupled agar run's by no more than the scene's tolerance, else the coupled
  model (`comparisons.coupled`); the difference is measured on the two flat runs
  (``mechanics_difference``, `comparisons.scenes.mechanics_difference`) and recorded.

The fuller model is run only to check a reduction; that check is a test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

from .errors import check_positive
from .parameters import AgarParameters, ModelParameters

__all__ = ["Scene", "ModelChoice", "least_model"]


@dataclass(frozen=True)
class Scene:
    """One physical set-up.

    Parameters
    ----------
    name : str
        Short label (used in file names).
    params : ModelParameters
        Biofilm model parameters (friction, nutrient, growth, constitutive law, sigma_c).
    agar : AgarParameters or None
        The agar block for the 3D nutrient scenes; None for the reduced surface model.
    axisymmetric : bool, optional
        True when the initial biofilm is a disc with radially symmetric data; default (None):
        True for one inoculum, False for several (True is refused with several).
    inocula : tuple of (x, y)
        Centres of the initial discs of radius 1 (R_b0), at least 2 apart: the initial biofilm
        is their union. Default one disc at the origin.
    tau_end : float
        Final dimensionless time (> 0; tau_0 = 10 h).
    save_every : float
        Interval between saved times (> 0).
    tolerance : float
        Relative accuracy the comparison of this scene states (> 0).
    growth : str
        ``'auto'`` (the parameters' law; areal 2 phi(c) for agar scenes), or
        ``'areal'`` to force the areal law k_a = 2 phi(c) (docs/model.md section 5, model A).
    """

    name: str = "default"
    params: ModelParameters = field(default_factory=ModelParameters)
    agar: AgarParameters | None = None
    axisymmetric: bool | None = None
    tau_end: float = 5.0
    save_every: float = 0.1
    tolerance: float = 2e-3
    growth: str = "auto"
    description: str = ""
    inocula: tuple = ((0.0, 0.0),)

    def __post_init__(self):
        from .errors import ParameterError

        object.__setattr__(self, "inocula", _check_inocula(self.inocula))
        several = len(self.inocula) > 1
        if self.axisymmetric is None:
            object.__setattr__(self, "axisymmetric", not several)
        elif several and self.axisymmetric:
            raise ParameterError("axisymmetric", self.axisymmetric, "False or None with several inocula",
                                 hint="two or more discs have no common axis of symmetry")
        if several and self.agar is not None:
            raise ParameterError("agar", "AgarParameters(...)", "None with several inocula",
                                 hint="the agar solver (nutrient3d) grows one axisymmetric biofilm")
        if several and self.params.friction == 0.0:
            raise ParameterError("friction", self.params.friction, "> 0 with several inocula",
                                 hint="the kinematic mode is polar-only; the Cartesian grid needs friction")
        check_positive("tau_end", self.tau_end)
        check_positive("save_every", self.save_every)
        check_positive("tolerance", self.tolerance)
        if self.growth not in ("auto", "areal"):
            from .errors import ParameterError

            raise ParameterError("growth", self.growth, "'auto' or 'areal'")


def _check_inocula(inocula) -> tuple:
    """Inocula centres as a tuple of float pairs: finite, at least one, discs of radius 1 not overlapping."""
    from .errors import ParameterError

    try:
        out = tuple((float(x), float(y)) for x, y in inocula)
    except (TypeError, ValueError):
        raise ParameterError("inocula", inocula, "a sequence of (x, y) centres") from None
    if not out or not all(math.isfinite(v) for c in out for v in c):
        raise ParameterError("inocula", inocula, "a non-empty sequence of finite (x, y) centres")
    for i, a in enumerate(out):
        for b in out[:i]:
            if math.hypot(a[0] - b[0], a[1] - b[1]) < 2.0:
                raise ParameterError("inocula", inocula, "centres at least 2 apart (discs of radius 1 "
                                     "that do not overlap at tau = 0)")
    return out


class ModelChoice(NamedTuple):
    """What `least_model` picked, and why (recorded in every result's attributes)."""

    solver: str  #: 'lagrangian', 'eulerian', 'nutrient3d' or 'coupled'
    geometry: str  #: 'axisymmetric' or 'cartesian'
    mechanics: str  #: 'kinematic', 'flat' or 'wrinkling'
    nutrient: str  #: 'surface' (reduced 2D) or 'agar' (FiPy block)
    reasons: tuple

    def as_attrs(self) -> dict:
        return {"model_solver": self.solver, "model_geometry": self.geometry,
                "model_mechanics": self.mechanics, "model_nutrient": self.nutrient,
                "model_reasons": "; ".join(self.reasons)}


def least_model(scene: Scene, *, max_compression: float | None = None,
                mechanics_difference: float | None = None) -> ModelChoice:
    """The least model the scene needs.

    Parameters
    ----------
    scene : Scene
    max_compression : float, optional
        max over the run of the largest compressive stress |sigma| of a flat run of the scene;
        needed only when the scene has a finite critical stress, to decide whether the
        wrinkling closure can be dropped.
    mechanics_difference : float, optional
        For an agar scene with friction: the largest relative difference of the mechanical outputs
        of the reduced-nutrient and the coupled flat runs (`comparisons.scenes.mechanics_difference`);
        at most ``scene.tolerance`` picks the reduced model. None: the coupled model (no comparison yet).
    """
    p = scene.params
    reasons = []
    geometry = "axisymmetric" if scene.axisymmetric else "cartesian"
    k = len(scene.inocula)
    if k > 1:
        reasons.append(f"{'two' if k == 2 else k} inocula: no axisymmetry; only the Cartesian phase-field grid "
                       "can run it")
    else:
        reasons.append("axisymmetric scene: 1D radial model" if scene.axisymmetric
                       else "no symmetry: 2D grid")
    if p.friction == 0.0:
        mechanics = "kinematic"
        reasons.append("friction is zero: kinematic biofilm (J_e = 1, area growth), no force balance")
    elif not math.isfinite(p.critical_stress):
        mechanics = "flat"
        reasons.append("no critical stress: flat film")
    elif max_compression is not None and max_compression < p.critical_stress:
        mechanics = "flat"
        reasons.append(f"flat run's compression {max_compression:.4g} < sigma_c = {p.critical_stress:.4g}: "
                       "no wrinkling closure")
    else:
        mechanics = "wrinkling"
        if max_compression is None:
            reasons.append("finite sigma_c and no flat run to rule wrinkling out: wrinkling closure")
        else:
            reasons.append(f"flat run's compression {max_compression:.4g} >= sigma_c = "
                           f"{p.critical_stress:.4g}: wrinkling closure")
    if scene.agar is not None and mechanics != "kinematic" and scene.axisymmetric:
        if mechanics_difference is not None and mechanics_difference <= scene.tolerance:
            nutrient, solver = "surface", "lagrangian"
            reasons.append(f"agar block under a frictional biofilm: the reduced 2D nutrient's mechanics (r_b, hoop "
                           f"stresses, first wrinkles) differ from the coupled agar run's by {mechanics_difference:.3g}"
                           f" <= the scene's tolerance {scene.tolerance:g}: reduced surface nutrient model")
        else:
            nutrient, solver = "agar", "coupled"
            reasons.append("agar block under a frictional biofilm: the FiPy block coupled both ways to the force "
                           "balance" + ("" if mechanics_difference is None else
                                        f" (the reduced 2D nutrient's mechanics differ by {mechanics_difference:.3g}"
                                        f" > the scene's tolerance {scene.tolerance:g})"))
    elif scene.agar is not None:
        nutrient = "agar"
        solver = "nutrient3d"
        reasons.append("agar block given: FiPy nutrient diffusion in the block"
                       + (" on the axisymmetric (r, z) grid" if scene.axisymmetric else " on a 3D mesh"))
        if mechanics != "kinematic":
            reasons.append("no symmetry: the coupled model is axisymmetric, and nutrient3d's 3D mesh grows a "
                           "kinematic biofilm only: friction is ignored there")
            mechanics = "kinematic"
    else:
        nutrient = "surface"
        solver = "lagrangian" if scene.axisymmetric else "eulerian"
        reasons.append("no agar block: reduced surface nutrient model, c = 1 at the rim")
    return ModelChoice(solver, geometry, mechanics, nutrient, tuple(reasons))
