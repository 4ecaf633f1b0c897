"""Parameters and dimensional scales (docs/model.md section 1; SI Table S2).

Everything in the solvers is dimensionless. Lengths are scaled by the initial
biofilm radius R_b0, times by tau_0 = 1/k_g^max, stresses by the biofilm shear
modulus G_b, nutrient by its value c_0 at the biofilm edge. `Scales` is the one
place that converts to mm, h, um/min and kPa.

All dataclasses are frozen and validate themselves on construction: a bad
value raises `ParameterError` naming the parameter and the allowed type and range
(`chemomech.errors.check_real`: ``'20'`` and ``True`` are not frictions; numpy scalars
of any width are accepted). Numbers are stored as Python floats, so a parameter set
reads the same whatever types built it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass


from .closures import check_closure
from .codes import DEFAULT_CLOSURE, PLASTICITY_LAWS, REGIMES
from .errors import ParameterError, check_choice, check_flag, check_real


def _store(obj, name: str, value):
    """Set a field of a frozen dataclass to its validated (normalised) value."""
    object.__setattr__(obj, name, value)


def _array(x):
    import numpy as np  # here, not at module level: `--help` imports this module

    return np.asarray(x)

__all__ = ["Scales", "ModelParameters", "AgarParameters", "AGAR_MODELS", "as_attrs", "PLASTICITY_LAWS"]


@dataclass(frozen=True)
class Scales:
    """Dimensional scales of the model (SI Table S2).

    Parameters
    ----------
    length_mm : float
        Initial biofilm radius R_b0 in mm (default 2 mm).
    time_h : float
        Time scale tau_0 = 1/k_g^max in hours (default 10 h).
    stress_kPa : float
        Biofilm shear modulus G_b in kPa (default 1 kPa).
    thickness_um : float
        Undeformed biofilm thickness H in um (default 50 um).

    Examples
    --------
    >>> s = Scales()
    >>> round(float(s.velocity_um_per_min(1.0)), 4)
    3.3333
    """

    length_mm: float = 2.0
    time_h: float = 10.0
    stress_kPa: float = 1.0
    thickness_um: float = 50.0

    def __post_init__(self):
        for f in dataclasses.fields(self):
            _store(self, f.name, check_real(f.name, getattr(self, f.name), 0, low_open=True))

    def to_mm(self, x):
        """Dimensionless length -> mm."""
        return _array(x) * self.length_mm

    def from_mm(self, x_mm):
        """mm -> dimensionless length."""
        return _array(x_mm) / self.length_mm

    def to_h(self, tau):
        """Dimensionless time -> hours."""
        return _array(tau) * self.time_h

    def from_h(self, t_h):
        """hours -> dimensionless time."""
        return _array(t_h) / self.time_h

    @property
    def velocity_um_per_min_unit(self) -> float:
        """Velocity scale R_b0/tau_0 in um/min (3.33 um/min by default)."""
        return self.length_mm * 1000.0 / (self.time_h * 60.0)

    def velocity_um_per_min(self, v):
        """Dimensionless velocity -> um/min."""
        return _array(v) * self.velocity_um_per_min_unit

    def velocity_from_um_per_min(self, v_um_min):
        """um/min -> dimensionless velocity."""
        return _array(v_um_min) / self.velocity_um_per_min_unit

    def to_kPa(self, sigma):
        """Dimensionless stress -> kPa."""
        return _array(sigma) * self.stress_kPa

    def thickness_to_um(self, gamma):
        """Vertical stretch gamma -> thickness h = gamma H in um."""
        return _array(gamma) * self.thickness_um


@dataclass(frozen=True)
class ModelParameters:
    """Dimensionless parameters of the flat chemo-mechanical model (docs/model.md section 1-3).

    Parameters
    ----------
    friction : float
        xi, dimensionless friction (>= 0; fitted 20 on 0.7% agar; paper's range 2-200).
    uptake_rate : float
        Q_0, maximum nutrient uptake rate (> 0; default 2.0).
    rim_width : float
        a_c, width of the nutrient-rich rim (> 0; default 0.5). Diffusivity D = Q_0 a_c^2.
    half_rate : float
        K, Monod half-rate constant in units of c_0 (> 0; default 0.5).
    residual_growth : float
        k_r, residual growth rate in [0, 1) (default 0.15).
    critical_stress : float
        sigma_c / G_b, critical wrinkling stress (> 0; ``inf`` disables wrinkling, the default).
    wrinkle_shape : float
        b, wrinkle shape constant in (0, 1) (default 2/3; isotropic stress gives S = 1 only for 2/3).
    closure : str
        Wrinkling closure, ``'script'`` (default: the authors' published script, with which the
        paper's figures were made) or ``'si'`` (derived from SI VI); see `chemomech.wrinkling`
        and docs/model.md section 9. Used only when ``critical_stress`` is finite.
    wrinkle_regime : str
        Where the script closure takes its regime tests: ``'current'`` (default), the current
        state; ``'previous'``, the previous accepted step, as the published script
        (`chemomech.codes.REGIMES`; script closure only). Used only when ``critical_stress`` is
        finite. The solvers' ``wrinkle_regime=`` keyword, where given, replaces it.
    poisson_ratio : float or None
        nu in (0, 1/2) for the compressible neo-Hookean law; None (default) is incompressible.
    uniform_growth : bool
        If True, k_g == 1 everywhere (SI III stage I-II analysis).
    plasticity : str or None
        Elasto-plastic law of docs/model.md section 10: ``'deformation'`` (power-law deformation
        theory), ``'von-mises'`` (von Mises, linear isotropic hardening) or None (elastic, the
        default). Incompressible and flat only (no ``poisson_ratio``, no wrinkling).
    yield_stress : float
        sigma_Y0 / G_b, initial yield stress (> 0; default inf, the elastic limit; SI: 0.2).
        Only with ``plasticity``.
    hardening_exponent : float
        n, power of deformation theory, in (1, 100] (default 2, the SI's).
    plastic_modulus : float
        G' / G_b, von Mises plastic (hardening) modulus, in (0, 1) (default 0.1, the SI's);
        the yielding tangent is G'/(1 + G').
    growth_until : float
        tau at which growth stops (k_g = 0 afterwards; default inf: never). See `growth_law_at`.
    """

    friction: float = 20.0
    uptake_rate: float = 2.0
    rim_width: float = 0.5
    half_rate: float = 0.5
    residual_growth: float = 0.15
    critical_stress: float = math.inf
    wrinkle_shape: float = 2.0 / 3.0
    closure: str = DEFAULT_CLOSURE
    wrinkle_regime: str = "current"
    poisson_ratio: float | None = None
    uniform_growth: bool = False
    plasticity: str | None = None
    yield_stress: float = math.inf
    hardening_exponent: float = 2.0
    plastic_modulus: float = 0.1
    growth_until: float = math.inf

    def __post_init__(self):
        positive = dict(low=0, low_open=True)
        for name, kw in (("friction", dict(low=0)), ("uptake_rate", positive), ("rim_width", positive),
                         ("half_rate", positive), ("residual_growth", dict(low=0, high=1, high_open=True)),
                         ("critical_stress", dict(positive, allow_inf=True)),
                         ("wrinkle_shape", dict(low=0, high=1, low_open=True, high_open=True)),
                         ("yield_stress", dict(positive, allow_inf=True)),
                         ("hardening_exponent", dict(low=1, high=100, low_open=True)),
                         ("plastic_modulus", dict(low=0, high=1, low_open=True, high_open=True)),
                         ("growth_until", dict(positive, allow_inf=True))):
            _store(self, name, check_real(name, getattr(self, name), **kw))
        check_closure(self.closure)
        check_choice("wrinkle_regime", self.wrinkle_regime, REGIMES)
        if self.wrinkle_regime == "previous" and self.closure != "script":
            raise ParameterError("wrinkle_regime", self.wrinkle_regime, "'current' with closure='si'",
                                 hint="the previous-step regime test belongs to the script closure")
        if self.poisson_ratio is not None:
            _store(self, "poisson_ratio", check_real("poisson_ratio", self.poisson_ratio, 0, 0.5,
                                                     low_open=True, high_open=True))
        _store(self, "uniform_growth", check_flag("uniform_growth", self.uniform_growth))
        check_choice("plasticity", self.plasticity, PLASTICITY_LAWS, allow_none=True)
        self._check_plasticity()

    def _check_plasticity(self):
        law, ys = self.plasticity, self.yield_stress
        if law is None:
            if math.isfinite(ys):
                raise ParameterError("yield_stress", ys, "inf without plasticity",
                                     hint="set plasticity='deformation' or 'von-mises'")
            return
        if self.poisson_ratio is not None:
            raise ParameterError("poisson_ratio", self.poisson_ratio, "None with plasticity",
                                 hint="the elasto-plastic laws are written for the incompressible film")
        if math.isfinite(self.critical_stress):
            raise ParameterError("critical_stress", self.critical_stress, "inf with plasticity",
                                 hint="wrinkling of an elasto-plastic film is not implemented")

    @property
    def diffusivity(self) -> float:
        """D = Q_0 a_c^2, nutrient diffusivity of the 2D model."""
        return self.uptake_rate * self.rim_width**2

    @property
    def compressible(self) -> bool:
        return self.poisson_ratio is not None

    @property
    def lame_ratio(self) -> float:
        """Lambda = lambda_b/G_b = 2 nu/(1 - 2 nu) (inf for the incompressible law)."""
        if self.poisson_ratio is None:
            return math.inf
        nu = self.poisson_ratio
        return 2 * nu / (1 - 2 * nu)

    @property
    def wrinkling(self) -> bool:
        return math.isfinite(self.critical_stress)

    def growth_law(self):
        """The growth law of this parameter set (normalised Monod or uniform)."""
        from .growth import GrowthLaw

        if self.uniform_growth:
            return GrowthLaw.uniform()
        return GrowthLaw.normalised(self.half_rate, self.residual_growth)

    def growth_law_at(self, tau, law=None):
        """The growth law in force at time tau: `law` (default `growth_law`) before ``growth_until``,
        `GrowthLaw.stopped` (k_g = 0) from it on.

        >>> ModelParameters(growth_until=3.0).growth_law_at(3.0).rate(1.0).item()
        0.0
        """
        from .growth import GrowthLaw

        if tau >= self.growth_until:
            return GrowthLaw.stopped()
        return self.growth_law() if law is None else law

    def plastic_law(self):
        """The `chemomech.plasticity.PlasticLaw` of this parameter set (None if elastic)."""
        if self.plasticity is None:
            return None
        from .plasticity import PlasticLaw

        return PlasticLaw(self.plasticity, self.yield_stress, self.hardening_exponent, self.plastic_modulus)

    def replace(self, **changes) -> "ModelParameters":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class AgarParameters:
    """Nutrient diffusion in a cylindrical agar block under a kinematic biofilm (docs/model.md section 5).

    Parameters
    ----------
    radius : float
        R_s, agar radius in units of R_b0 (> initial biofilm radius 1; default 22.5 = 45 mm).
    depth : float
        H_s, agar thickness in units of R_b0 (> 0; default 3 = 6 mm).
    half_rate : float
        K, Monod half-rate (> 0; default 0.4).
    surface_uptake : float
        J_0, maximum uptake flux out of the agar at z = 0 under the biofilm (>= 0; default 2.2).
    diffusivity : float
        D, nutrient diffusivity in the agar (> 0; default 2/3, see docs/model.md section 5 on the choice).
    growth_factor : float
        The areal growth rate is k_a = growth_factor * phi(c) (default 2), i.e. the
        growth stretch rate is k_g = k_a/2.
    """

    radius: float = 22.5
    depth: float = 3.0
    half_rate: float = 0.4
    surface_uptake: float = 2.2
    diffusivity: float = 2.0 / 3.0
    growth_factor: float = 2.0

    def __post_init__(self):
        positive = dict(low=0, low_open=True)
        for name, kw in (("radius", dict(low=1.0, low_open=True)), ("depth", positive), ("half_rate", positive),
                         ("surface_uptake", dict(low=0)), ("diffusivity", positive), ("growth_factor", positive)):
            _store(self, name, check_real(name, getattr(self, name), **kw))

    def growth_law(self):
        """Areal growth law k_a = growth_factor * phi(c), no normalisation, no residual."""
        from .growth import GrowthLaw

        return GrowthLaw.areal(self.half_rate, self.growth_factor)

    def replace(self, **changes) -> "AgarParameters":
        return dataclasses.replace(self, **changes)


#: docs/model.md section 5 model parameters. "A" is the reduced 2D model: it uses
#: ModelParameters-like values (uptake Q_0 = 2, K = 0.5, a_c^-2 = 3, D = Q_0 a_c^2 = 2/3).
AGAR_MODELS = {
    "B": AgarParameters(radius=22.5, depth=0.05, half_rate=0.4, surface_uptake=0.26),
    "C": AgarParameters(radius=22.5, depth=3.0, half_rate=0.4, surface_uptake=2.2),
}


def reduced_model_parameters() -> ModelParameters:
    """Model A of docs/model.md section 5: the reduced 2D nutrient model, K = 0.5, Q_0 = 2, a_c^-2 = 3 (D = 2/3).

    Its growth law is ``GrowthLaw.areal(0.5)`` (areal rate 2 phi(c)), not the
    normalised law of `ModelParameters.growth_law`; friction is 0 (kinematic mode).
    """
    return ModelParameters(friction=0.0, uptake_rate=2.0, rim_width=1 / math.sqrt(3.0), half_rate=0.5,
                           residual_growth=0.0)


def as_attrs(obj, prefix: str = "") -> dict:
    """Flatten a parameter dataclass into netCDF-safe attributes (None -> 'none', bool -> int)."""
    out = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if v is None:
            v = "none"
        elif isinstance(v, bool):
            v = int(v)
        elif isinstance(v, float) and math.isinf(v):
            v = "inf"
        out[prefix + f.name] = v
    return out


__all__ += ["reduced_model_parameters"]
