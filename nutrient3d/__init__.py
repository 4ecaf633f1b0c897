"""nutrient3d: FiPy models of the nutrient in the agar block under a kinematic biofilm (docs/model.md section 5, SI IIE).

The production model is axisymmetric (`solve_axisymmetric`); `solve_box` is a genuinely 3D
check, `solve_column` the 1D vertical model of Fig. S2C and `solve_plane` the depth-averaged
thin-agar limit. See `nutrient3d.models` for the equations and `nutrient3d.stepper` for the
flux treatment and the time stepping; `NutrientStepper.advance` continues a run under a prescribed
biofilm footprint (the coupled biofilm of `comparisons.coupled`). This package imports no other solver.
"""

from .defaults import DEFAULTS

__all__ = ["DEFAULTS", "solve", "solve_axisymmetric", "solve_box", "solve_column", "solve_plane"]


def __getattr__(name):
    if name in __all__:
        from . import models

        return getattr(models, name)
    raise AttributeError(f"module 'nutrient3d' has no attribute {name!r}")
