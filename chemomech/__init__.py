"""chemomech: the shared growth-and-mechanics core of the biofilm study tool.

The one place where the physics lives (SPEC section 2): parameters and
scales, the Monod law and growth law, the axisymmetric kinematics and
neo-Hookean plane-stress laws, the stress anisotropy, the wrinkling closure,
and the leading-angle relation. Every solver imports its laws from here.
"""

from .errors import ConvergenceError, ParameterError
from .growth import GrowthLaw, monod, monod_derivative
from .leading_angle import leading_angle, max_scaled_friction
from .mechanics import (
    anisotropy,
    compressible_stress,
    incompressible_stress,
    kinematics,
    piola_stress,
    piola_stress_derivatives,
    plane_stress,
    plane_stress_derivatives,
)
from .parameters import AGAR_MODELS, AgarParameters, ModelParameters, Scales, reduced_model_parameters
from .wrinkling import (CLOSURES, WrinkleRegime, critical_stress, friction_factor, landau_energy, wrinkle_closure,
                        wrinkle_closure_derivatives, wrinkle_regime)

__all__ = [
    "ConvergenceError",
    "ParameterError",
    "GrowthLaw",
    "monod",
    "monod_derivative",
    "leading_angle",
    "max_scaled_friction",
    "anisotropy",
    "compressible_stress",
    "incompressible_stress",
    "kinematics",
    "piola_stress",
    "piola_stress_derivatives",
    "plane_stress",
    "plane_stress_derivatives",
    "AGAR_MODELS",
    "AgarParameters",
    "ModelParameters",
    "Scales",
    "reduced_model_parameters",
    "critical_stress",
    "friction_factor",
    "landau_energy",
    "wrinkle_closure",
    "wrinkle_closure_derivatives",
    "wrinkle_regime",
    "WrinkleRegime",
    "CLOSURES",
]
__version__ = "0.1.0"
