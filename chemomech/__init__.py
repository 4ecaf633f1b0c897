"""chemomech: the shared growth-and-mechanics core of the biofilm study tool.

The one place where the physics lives (docs/model.md section 3): parameters and
scales, the Monod law and growth law, the axisymmetric kinematics and
neo-Hookean plane-stress laws, the stress anisotropy, the wrinkling closure,
the elasto-plastic laws (docs/model.md section 10), the film law that composes them
(`chemomech.film`, its names and codes in `chemomech.codes`) and the leading-angle relation. Every solver imports its laws from here.
"""

#: the distribution's version, its one source (pyproject.toml reads it: ``[tool.setuptools.dynamic]``)
__version__ = "0.1.0"

#: public name -> submodule; imported on first use so that light commands (``--help``) stay light
_LAZY = {
    "ConvergenceError": "errors", "Interrupted": "errors", "ParameterError": "errors",
    "GrowthLaw": "growth", "monod": "growth", "monod_derivative": "growth",
    "leading_angle": "leading_angle", "max_scaled_friction": "leading_angle",
    "anisotropy": "mechanics", "compressible_stress": "mechanics", "incompressible_stress": "mechanics",
    "kinematics": "mechanics", "piola_stress": "mechanics", "piola_stress_derivatives": "mechanics",
    "plane_stress": "mechanics", "plane_stress_derivatives": "mechanics", "film_stress": "film",
    "FilmStress": "film", "FilmLaw": "film",
    "AGAR_MODELS": "parameters", "AgarParameters": "parameters", "ModelParameters": "parameters",
    "Scales": "parameters", "reduced_model_parameters": "parameters",
    "critical_stress": "wrinkling", "friction_factor": "wrinkling", "landau_energy": "wrinkling",
    "wrinkle_closure": "wrinkling", "CLOSURES": "wrinkling", "WrinkleRegime": "wrinkling",
    "wrinkle_closure_derivatives": "wrinkling", "wrinkle_regime": "wrinkling",
    "PLASTICITY_LAWS": "parameters", "PlasticLaw": "plasticity", "PlasticHistory": "plasticity",
    "deformation_stress": "plasticity", "von_mises_stress": "plasticity", "return_map": "plasticity",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'chemomech' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = [  # noqa: F822 - lazily imported (see _LAZY)
    "ConvergenceError",
    "Interrupted",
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
    "film_stress",
    "FilmStress",
    "FilmLaw",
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
    "PLASTICITY_LAWS",
    "PlasticLaw",
    "PlasticHistory",
    "deformation_stress",
    "von_mises_stress",
    "return_map",
]
