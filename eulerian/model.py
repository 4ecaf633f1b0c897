"""The diffuse-domain (phase-field) form of the Eulerian model and its constants.

Sharp model (docs/model.md section 6, SI "Eulerian formulation"), lab frame x, on the
biofilm Omega(tau) = {|chi| < 1}:

.. math::

    \\partial_\\tau\\chi + v\\cdot\\nabla\\chi = 0, \\qquad
    \\partial_\\tau\\ln\\lambda_g + v\\cdot\\nabla\\ln\\lambda_g = k_g(c),\\\\
    \\nabla\\cdot(\\gamma\\sigma) = \\xi v \\ \\text{in}\\ \\Omega,\\quad
    (\\gamma\\sigma)\\cdot n = 0 \\ \\text{on}\\ \\partial\\Omega,\\\\
    \\partial_\\tau c = D\\nabla^2 c - Q_0 J_e^{-1}\\phi(c) \\ \\text{in}\\ \\Omega,\\quad
    c = 1 \\ \\text{on}\\ \\partial\\Omega,

with F = (grad chi)^-1, F_e = F/lambda_g, J_e = det F_e, the vertical stretch gamma
(1/J_e for the incompressible law) and the areal density rho = rho_0/J_e; sigma is the
plane stress of the chosen law (incompressible, compressible, deformation theory), relaxed
by the wrinkling closure when ``critical_stress`` is finite, which also multiplies the
friction by q_w >= 1: xi q_w v = div(gamma sigma) (docs/model.md sections 9, 10).
The growth stretch carried with the material is equivalent to the areal density obeying
d rho/dtau + div(rho v) = 2 k_g rho (SI Eq. MassConservation).

Diffuse-domain form solved on the whole fixed grid (Li, Lowengrub, Raetz and
Voigt, Commun. Math. Sci. 7, 81 (2009)): with a phase field phi that is 1 in
the biofilm and 0 outside,

.. math::

    \\nabla\\cdot(\\phi\\,\\gamma\\sigma) = \\xi\\,[1 + \\phi(q_w - 1)]\\,\\phi\\,v, \\qquad
    \\partial_\\tau c = D\\nabla^2 c - Q_0\\,\\phi\\,\\rho\\,\\phi_M(c)
    - \\kappa\\,(1 - \\phi)(c - 1), \\quad \\kappa = \\beta D/\\epsilon^2 .

Why this form has the paper's sharp limit (eps -> 0):

* the stress divergence is taken of phi * (gamma sigma). Integrating against a
  test function w shows that the weak form is int phi (gamma sigma : grad w
  + xi v . w) = 0, whose limit is the weak form of the free-edge problem:
  the traction-free rim S_rr = 0 is natural, no boundary term is added.
  Weighting the *divergence* by phi (phi div(gamma sigma) = xi phi v) instead
  would let the rim carry traction and is a different model;
* outside the biofilm the nutrient relaxes to 1 at the rate kappa, so c
  decays to 1 over the length sqrt(D/kappa) = eps/sqrt(beta) -> 0: the rim
  condition c = 1 is recovered. A fixed relaxation rate would instead give an
  exterior boundary layer of fixed width sqrt(D/kappa) and a nutrient-poorer
  rim in the limit (the earlier attempt of docs/model.md section 13). Across the layer
  (s = d/eps) the inner problem is u'' = beta (1 + tanh s)/2 u for u = c - 1,
  whose solution is linear, u ~ s - s0(beta), inside: the penalty acts as a
  Dirichlet condition at d = s0 eps. beta = 4 gives s0 = -1/2 (pinned half a
  width inside the rim: too much nutrient, r_b(1.5) +0.9% at eps = 0.055),
  beta = 1.7533 gives s0 = 0, so the O(eps) error of the rim condition
  vanishes (`effective_rim_offset` computes s0; a test checks beta*);
* the phase field has a fixed width eps in the *lab* frame. It is built from
  the local signed distance to the rim |chi| = 1,
  d = (|chi| - 1)/|grad |chi||, phi = (1 - tanh(d/eps))/2. A phase field
  tanh((|chi| - 1)/eps) would be eps F_rr wide in the lab frame, about 20 eps
  at the fast-growing rim by tau = 3;
* the wrinkles' excess friction q_w - 1 is weighted by phi once more, so that the
  closure's state inside the diffuse layer (stretches that are neither the biofilm's nor the
  free edge's) does not load the rim; the sharp limit is xi q_w v (see `eulerian.polar`);
* the velocity is algebraic in the state (quasi-static force balance with
  friction): v = div(phi gamma sigma)/(xi phi). Where phi is below
  phi_cut (~1e-5, outside the biofilm) v is continued as the flow of a ghost
  material, so the reference map outside stays smooth (no shock at the outer
  edge of the layer): on the polar grid the ghost grows with its material
  (r v gains int 2 k_g r dr, the kinematic flow continued from the rim; see
  `eulerian.polar`), on the Cartesian grid it is the divergence-free flow of
  point sources. The blend is smooth: v = div(phi T)/(xi (phi + phi_cut))
  + phi_cut/(phi + phi_cut) v_ext.

Friction-free runs (xi = 0) use the kinematic mode of docs/model.md section 4:
J_e = 1, gamma = 1, no stresses, and v from div v = 2 k_g(c) on the whole
domain (the ghost material outside grows too, so the rim moves with the
biofilm material; polar grid only).

The state fields are (R0 = |chi| in the polar case, or chi_x, chi_y), the
log growth stretch q = ln lambda_g, c and the cumulative mass source density
s(x, tau) = int_0^tau 2 k_g phi rho dtau' (so that int s dA is the mass
produced, for the mass bookkeeping check).
"""

from __future__ import annotations

import math

import numpy as np

from chemomech import ModelParameters, ParameterError, codes

__all__ = ["PACK", "pack_parameters", "check_supported", "phase_from_distance", "PHI_CUT", "NUTRIENT_PENALTY",
           "CLOSURE_CODES", "REGIME_CODES", "PLASTIC_CODES", "TRANSPORT_CODES", "REGIMES", "has_memory"]

#: phase-field value below which the velocity is continued by the ghost flow
PHI_CUT = 1e-5
#: beta in kappa = beta D / eps^2, chosen so that the penalised layer acts as c = 1 exactly
#: on the rim phi = 1/2 (see `effective_rim_offset`; beta* solves offset(beta) = 0)
NUTRIENT_PENALTY = 1.7532756881

#: index of each constant in the packed parameter vector used by the kernels. The physics flags
#: (all floats): ``lame`` is Lambda = 2 nu/(1 - 2 nu) with ``compressible`` = 1 (0 and 0 for the
#: incompressible law); ``wrinkling`` = 1 with ``sigma_c`` the critical stress (0 and inf without
#: wrinkling), ``closure`` 0 = 'script', 1 = 'si' (`CLOSURE_CODES`), ``wrinkle_b`` the shape constant b,
#: ``regime`` 0 = 'current', 1 = 'previous' (the script closure's regime test, `REGIME_CODES`);
#: ``plastic`` 0 = elastic, 1 = deformation theory, 2 = von Mises (`PLASTIC_CODES`) with
#: ``yield_stress``, ``hardening_exponent`` (deformation theory) and ``plastic_modulus`` G' (von Mises).
#: Uniform growth is ``uniform`` = 1 with rate ``gain``.
#: ``transport`` is the scheme of the advected fields (`TRANSPORT_CODES`): 0 = first-order upwind
#: (the earlier scheme), 1 = 'muscl' (limited second-order upwinding, van Albada limiter).
#: ``uptake_half_rate`` is K of the uptake Q_0 c/(K + c) (``params.half_rate``); ``half_rate`` is
#: the growth law's, a placeholder 1 for uniform growth (using it for the uptake was a bug: the
#: nutrient of uniform-growth runs came out too high, c(0, tau = 1) = 0.16 against 0.04).
#: ``layer_growth`` = 1: the growth law reads the nutrient's outer (sharp-limit) value inside the
#: diffuse layer (`layer_nutrient`; polar grid), 2: that, and the ghost outside grows with the
#: colony's outer nutrient continued, 1 + A min(d/eps, 8) with A = (c - 1)/U(s) at the cell nearest
#: s = -1 (no kink of q at the rim); 0: the cell's own c (the earlier form, the default).
PACK = {name: i for i, name in enumerate(
    ["friction", "eps", "phi_cut", "diffusivity", "uptake", "half_rate", "residual", "gain",
     "phi_ref", "uniform", "kappa", "kinematic",
     "compressible", "lame", "wrinkling", "sigma_c", "closure", "wrinkle_b", "regime",
     "plastic", "yield_stress", "hardening_exponent", "transport", "uptake_half_rate", "plastic_modulus",
     "layer_growth"])}

#: numeric codes of the closures, the script closure's regime test and the plastic laws in `PACK`
#: (floats of `chemomech.codes`' codes: the packed vector is a float vector)
CLOSURE_CODES = {k: float(v) for k, v in codes.CLOSURE_CODES.items()}
REGIME_CODES = {k: float(v) for k, v in codes.REGIME_CODES.items()}
PLASTIC_CODES = {k: float(v) for k, v in codes.PLASTIC_CODES.items()}
TRANSPORT_CODES = {"upwind": 0.0, "muscl": 1.0}
#: where the script closure takes its regime tests (as the Lagrangian solver's ``wrinkle_regime``)
REGIMES = tuple(REGIME_CODES)


def check_supported(params: ModelParameters, *, wrinkle_regime: str = "current") -> None:
    """Refuse, with a `ParameterError` naming the parameter, the physics the Eulerian solver lacks.

    Implemented: the incompressible and the compressible (``poisson_ratio``) neo-Hookean laws,
    normalised Monod or uniform growth, wrinkling with both closures (``params.closure``; the
    script closure's regime on the current state, or on the previous accepted step with
    ``wrinkle_regime='previous'``), deformation-theory and von Mises plasticity (the history
    carried with the material: `eulerian.polar`, `eulerian.cartesian`; both grids). Refused: a finite
    ``growth_until``.
    """
    if wrinkle_regime not in REGIME_CODES:
        raise ParameterError("wrinkle_regime", wrinkle_regime, " or ".join(map(repr, REGIME_CODES)))
    if wrinkle_regime == "previous" and params.wrinkling and params.closure != "script":
        raise ParameterError("wrinkle_regime", wrinkle_regime, "'current' with closure='si'",
                             hint="the previous-step regime test belongs to the script closure")
    if params.plasticity not in PLASTIC_CODES:
        raise ParameterError("plasticity", params.plasticity,
                             " or ".join(map(repr, PLASTIC_CODES)) + " in the Eulerian solver")
    if math.isfinite(params.growth_until):
        raise ParameterError("growth_until", params.growth_until, "inf in the Eulerian solver")
    if params.friction == 0.0 and (params.compressible or params.wrinkling or params.plasticity is not None):
        name, value = (("poisson_ratio", params.poisson_ratio) if params.compressible
                       else ("plasticity", params.plasticity) if params.plasticity is not None
                       else ("critical_stress", params.critical_stress))
        raise ParameterError(name, value, "its default (None / inf) with friction = 0 (kinematic mode)",
                             hint="the kinematic mode is stress-free: it would be ignored")


def has_memory(p) -> bool:
    """True if the packed parameters `p` need the history carried with the material (`eulerian.polar`):
    von Mises plasticity, or the script closure's previous-step regime with wrinkling on."""
    return bool(p[PACK["plastic"]] == PLASTIC_CODES["von-mises"]
                or (p[PACK["wrinkling"]] != 0.0 and p[PACK["regime"]] == REGIME_CODES["previous"]))


def pack_parameters(params: ModelParameters, eps: float, *, phi_cut: float = PHI_CUT,
                    penalty: float = NUTRIENT_PENALTY, wrinkle_regime: str = "current",
                    transport: str = "upwind", layer_growth: bool = False) -> np.ndarray:
    """Constants of the right-hand side as one float vector (see `PACK`)."""
    check_supported(params, wrinkle_regime=wrinkle_regime)
    if transport not in TRANSPORT_CODES:
        raise ParameterError("transport", transport, " or ".join(map(repr, TRANSPORT_CODES)))
    law = params.growth_law()
    D = params.diffusivity
    plastic = params.plasticity is not None
    vals = dict(friction=params.friction, eps=eps, phi_cut=phi_cut, diffusivity=D,
                uptake=params.uptake_rate, half_rate=law.half_rate, residual=law.residual,
                gain=law.gain, phi_ref=law._phi_ref, uniform=float(law.is_uniform),
                kappa=penalty * D / eps**2, kinematic=float(params.friction == 0.0),
                compressible=float(params.compressible),
                lame=params.lame_ratio if params.compressible else 0.0,
                wrinkling=float(params.wrinkling), sigma_c=params.critical_stress,
                closure=CLOSURE_CODES[params.closure], wrinkle_b=params.wrinkle_shape,
                regime=REGIME_CODES[wrinkle_regime] if params.wrinkling else 0.0,
                plastic=PLASTIC_CODES[params.plasticity],
                yield_stress=params.yield_stress if plastic else math.inf,
                hardening_exponent=params.hardening_exponent, transport=TRANSPORT_CODES[transport],
                uptake_half_rate=params.half_rate, plastic_modulus=params.plastic_modulus,
                layer_growth=float(layer_growth))
    out = np.empty(len(PACK))
    for k, i in PACK.items():
        out[i] = vals[k]
    return out


#: the table of `layer_nutrient`: s = d/eps from LAYER_S0 to 0 in steps of LAYER_DS
LAYER_S0, LAYER_DS = -8.0, 0.02

def _inner_profile(beta: float, span: float):
    """The decaying solution of u'' = beta (1 + tanh s)/2 u, integrated from s = +span to -span (``solve_ivp``'s
    result, dense): the inner layer of `effective_rim_offset` and `layer_factor_table`."""
    from scipy.integrate import solve_ivp

    k = math.sqrt(beta)
    return solve_ivp(lambda x, y: [y[1], beta * 0.5 * (1.0 + math.tanh(x)) * y[0]], (span, -span), [1.0, -k],
                     rtol=1e-11, atol=1e-14, dense_output=True)


def layer_factor_table(beta: float = NUTRIENT_PENALTY, *, span: float = 30.0) -> np.ndarray:
    """R(s) = s/U(s) on s = LAYER_S0 ... 0 (step LAYER_DS), U the inner nutrient profile of the layer.

    U solves the inner problem of the penalised layer, U'' = beta (1 + tanh s)/2 U (s = d/eps, the
    uptake negligible on the layer's scale), decaying outside and normalised to U ~ s inside (slope
    1; its offset is `effective_rim_offset`, 0 at beta*). Inside the layer the nutrient is
    c = 1 + A U(s) for the outer slope A = eps dc/dr at the rim: its sharp-limit (outer) value there is
    1 + A s = 1 + (c - 1) R(s). At the rim U(0) = -0.448 (beta*), so the cell's own c lies 0.448 eps
    dc/dr below the rim's c = 1: a first-order error for the material in the layer, the rim's above
    all, that `layer_nutrient` removes. R(0) = 0, R(-8) = 1 - 6e-8.
    """
    s = np.linspace(LAYER_S0, 0.0, int(round(-LAYER_S0 / LAYER_DS)) + 1)
    sol = _inner_profile(beta, span)
    U = sol.sol(s)[0] / sol.y[1, -1]
    R = np.zeros_like(s)
    R[:-1] = s[:-1] / U[:-1]
    return R


#: R(s) of `layer_factor_table` at the default penalty (a constant of the compiled kernels)
LAYER_TABLE = layer_factor_table()


def layer_nutrient(c, s):
    """The nutrient the growth law reads in the diffuse layer: 1 + (c - 1) R(s), s = d/eps (`layer_factor_table`).

    c itself deeper than 8 eps inside (R = 1 to 6e-8), 1 on and outside the rim (s >= 0: the sharp
    model's c = 1 there, and in the ghost material). Plain numpy; the compiled kernel's is
    `eulerian.polar._layer_nutrient`.
    """
    c, s = np.asarray(c, dtype=float), np.asarray(s, dtype=float)
    grid = LAYER_S0 + LAYER_DS * np.arange(LAYER_TABLE.size)
    R = np.where(s >= 0.0, 0.0, np.where(s <= LAYER_S0, 1.0, np.interp(s, grid, LAYER_TABLE)))
    return 1.0 + (c - 1.0) * R


def effective_rim_offset(beta: float, *, span: float = 30.0) -> float:
    """s0(beta): where the penalised nutrient layer acts as c = 1, in units of eps from the rim.

    Solves u'' = beta (1 + tanh s)/2 u from s = +span (decaying solution) to
    s = -span and extrapolates the linear interior solution to u = 0.
    """
    u, du = _inner_profile(beta, span).y[:, -1]
    return -span - u / du



def phase_from_distance(d, eps):
    """phi = (1 - tanh(d/eps))/2: 1 inside (d < 0), 1/2 on the rim, 0 outside."""
    return 0.5 * (1.0 - np.tanh(np.asarray(d) / eps))


def nominal_width(eps: float) -> float:
    """Lab-frame distance between phi = 0.9 and phi = 0.1 for the tanh profile: 2 atanh(0.8) eps."""
    return 2.0 * math.atanh(0.8) * eps
