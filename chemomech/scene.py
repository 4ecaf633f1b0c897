"""Scenes and the rule that picks the least model a scene needs (docs/model.md section 7).

A `Scene` is one physical set-up: parameters, geometry, which physics, the
times to save and the accuracy its comparison states. Every solver accepts a
scene (``comparisons.scenes.run_scene`` dispatches it). `least_model` decides,
from the scene alone (and, for wrinkling, from a flat run's stresses), the
reductions that are valid:

* axisymmetric geometry -> a 1D radial model (material coordinates, or a
  PolarSymGrid / CylindricalGrid2D) instead of a 2D or 3D grid;
* zero friction -> the kinematic biofilm (J_e = 1, area growth, no force balance);
* compressive stresses that stay below sigma_c -> the flat model, no wrinkling closure;
* no agar block given -> the reduced surface nutrient model (c = 1 at the rim).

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
    axisymmetric : bool
        True when the initial biofilm is a disc with radially symmetric data.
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
    axisymmetric: bool = True
    tau_end: float = 5.0
    save_every: float = 0.1
    tolerance: float = 2e-3
    growth: str = "auto"
    description: str = ""

    def __post_init__(self):
        check_positive("tau_end", self.tau_end)
        check_positive("save_every", self.save_every)
        check_positive("tolerance", self.tolerance)
        if self.growth not in ("auto", "areal"):
            from .errors import ParameterError

            raise ParameterError("growth", self.growth, "'auto' or 'areal'")


class ModelChoice(NamedTuple):
    """What `least_model` picked, and why (recorded in every result's attributes)."""

    solver: str  #: 'lagrangian', 'eulerian' or 'nutrient3d'
    geometry: str  #: 'axisymmetric' or 'cartesian'
    mechanics: str  #: 'kinematic', 'flat' or 'wrinkling'
    nutrient: str  #: 'surface' (reduced 2D) or 'agar' (FiPy block)
    reasons: tuple

    def as_attrs(self) -> dict:
        return {"model_solver": self.solver, "model_geometry": self.geometry,
                "model_mechanics": self.mechanics, "model_nutrient": self.nutrient,
                "model_reasons": "; ".join(self.reasons)}


def least_model(scene: Scene, *, max_compression: float | None = None) -> ModelChoice:
    """The least model the scene needs.

    Parameters
    ----------
    scene : Scene
    max_compression : float, optional
        max over the run of the largest compressive stress |sigma| of a flat run of the scene;
        needed only when the scene has a finite critical stress, to decide whether the
        wrinkling closure can be dropped.
    """
    p = scene.params
    reasons = []
    geometry = "axisymmetric" if scene.axisymmetric else "cartesian"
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
    if scene.agar is not None:
        nutrient = "agar"
        solver = "nutrient3d"
        reasons.append("agar block given: FiPy nutrient diffusion in the block"
                       + (" on the axisymmetric (r, z) grid" if scene.axisymmetric else " on a 3D mesh"))
        if mechanics != "kinematic":
            reasons.append("nutrient3d couples a kinematic biofilm only: friction is ignored there")
            mechanics = "kinematic"
    else:
        nutrient = "surface"
        solver = "lagrangian" if scene.axisymmetric else "eulerian"
        reasons.append("no agar block: reduced surface nutrient model, c = 1 at the rim")
    return ModelChoice(solver, geometry, mechanics, nutrient, tuple(reasons))
