"""2D diffuse-domain Eulerian model on a py-pde `CartesianGrid` (no symmetry assumed).

State: the reference map chi = (chi_x, chi_y), q = ln lambda_g, c and s on
N x N cells of [-L, L]^2. With A = grad chi (A_ij = d chi_i/d x_j),
F = A^-1, F_e = F/lambda_g, rho = 1/J_e = lambda_g^2 det A and, for the
incompressible law, gamma = rho and sigma = F_e F_e^T - gamma^2 I, T = gamma sigma
(the other laws below):

.. math::

    \\partial_\\tau\\chi + (v\\cdot\\nabla)\\chi = 0,\\quad
    \\partial_\\tau q + v\\cdot\\nabla q = k_g(c),\\quad
    \\partial_\\tau s = 2k_g\\phi\\rho,\\\\
    \\xi\\,[1 + \\phi(q_w - 1)]\\,\\phi v = \\nabla\\cdot(\\phi T),\\quad
    \\partial_\\tau c = D\\nabla^2 c - Q_0\\phi\\rho\\frac{c}{K + c} - \\kappa(1 - \\phi)(c - 1),

Film law (`PHYSICS`): besides the incompressible law, the compressible law
(``poisson_ratio``), deformation-theory plasticity and wrinkling with either
closure, through the film law's kernel `chemomech.kernels.film_law_2d_k`: the isotropic laws at the
principal elastic stretches a1 >= a2 of F_e (a1 in the polar kernel's 'rr' role,
a2 in 'tt'), rotated back to the lab frame; gamma is then the law's vertical
stretch, T = gamma sigma, and q_w >= 1 the closure's friction factor, its excess
weighted by phi as on the polar grid (`eulerian.polar`). `film_law_numpy` is the
readable reference (the film law's array form, `chemomech.film.FilmLaw.stress`); the
script closure takes its regime on the current state or, with ``wrinkle_regime='previous'``, the
flags of the last accepted step; von Mises plasticity (``plasticity='von-mises'``) through
the same kernel from the history the material carries (see "History").
Uniform growth is part of the growth law k_g. The flat incompressible film keeps the earlier
kernel bit for bit.

History (von Mises plasticity; the script closure's previous-step regime), as on the polar grid
(`eulerian.polar`, "History") and in the Lagrangian solver, which freezes a memory per material
point during each time step and refreshes it at the accepted state. Here the memory is stored at
every point where the rate evaluates the film law (cells, x-faces, y-faces: shape
(MEMORY_ROWS, 3, n + 1, m + 1)) with the material label chi each point held at the last refresh:

* during a step it is frozen at the point (no lookup by label): the compiled explicit Euler loop
  evaluates the rate once per step, at the state just refreshed, so there it is exactly the
  Lagrangian scheme's memory (frozen during the step, the accepted state's); scipy's RK23 refreshes
  at its accepted steps and re-evaluates the first stage with the new memory, its inner stages see
  the memory at the lab point, which lags the material by dtau v . grad h (the order of the memory
  scheme's own lag, as dtau -> 0 both vanish);
* at the accepted state, `update_memory` gives each point the history its material carried: read
  bilinearly (in the point set's own lattice) at the departure point x* = x + F (chi - chi_old),
  chi_old(x*) = chi(x) to first order in the step (second-order error in the displacement,
  tests/test_eulerian_cartesian.py), then returned (`von_mises_stress_k`, the Lagrangian
  `PlasticLaw.update`; the return leaves the stress at that state unchanged), and the regime flags
  of the flat pre-stress there (`film_regime_2d_k`; with von Mises, of its stress). Limits: the
  flow rule as dtau -> 0 (the history D h/D tau = 0 between returns, each point's return at its
  own stretches), the current-state closure for the flags; and the sharp limit of the diffuse
  domain as eps -> 0, as for the other laws. No advected history field is added to the state (the
  polar grid's reasons: transport would smear the kinks of the yield front);
* the von Mises history is scalar in the principal frame of B: E^p_1 along the major stretch a1,
  E^p_2 along the minor a2 (the 'rr', 'tt' roles of `film_law_2d_k`), with E^p_zz = -E^p_1 -
  E^p_2, as the polar and Lagrangian laws hold E^p_rr, E^p_tt in the radial/hoop axes. For a round
  colony the principal frame is radial/hoop everywhere and the ordering a1 >= a2 is that of
  a_rr, a_tt, so this is the polar history exactly (tests: r_b and eps_bar_p against the polar grid).
  Off axisymmetry it assumes the plastic strain coaxial with B and drops the rotation of the
  principal axes between refreshes (no tensor E^p is carried); where the ordering of a1, a2 flips
  (a1 = a2 crossing, e.g. where two colonies meet) the history is assigned to the other axis. That
  is a modelling limit for the merge scene with von Mises, not measured here.

Friction-free (kinematic) runs are polar-only; the memory physics run with the compiled Euler loop
and scipy's RK23 only (`eulerian.solver` refuses py-pde's steppers and the numpy backend for them).

phi = (1 - tanh(d/eps))/2 with the local signed distance to the rim of the
initial biofilm. The initial biofilm is a union of K inocula, discs of radius 1
centred at c_k (default one disc at the origin), and

.. math::

    d = \\min_k d_k, \\qquad d_k = \\frac{|\\chi - c_k| - 1}{|\\nabla|\\chi - c_k||},
    \\quad \\nabla|\\chi - c_k| = A^T(\\chi - c_k)/|\\chi - c_k| .

The hard minimum is the exact signed distance to the union's rim for the
identity map (tau = 0) outside the discs, and on each colony's side of the
bisector it is that colony's own d_k, so two colonies are phase-field-wise
independent until their layers overlap (a smooth minimum such as
-eps ln sum exp(-d_k/eps) would add an eps ln 2 bridge between them before they
touch). Its kink lies on the bisector. When the colonies approach, the ghost
material between them (|chi - c_k| > 1 for both) is trapped at the stagnation
point of the two sources and pressed into a strip inside both diffuse layers;
weighted by phi it carries the contact force. Measured (two discs 3 apart,
xi = 20, dx = 0.15, eps = 0.24, tau <= 1.2): the facing rims stop about
2 eps apart (phase 0.23 at the midpoint) and the colonies press on each other
across that strip; they do not merge into one phase-field region. The gap
narrows with the interface width but more slowly than eps: at tau = 1 it is
0.60, 0.55, 0.50 for eps = 0.30, 0.24, 0.20 (dx = eps/1.6; a linear fit leaves
0.3 at eps = 0), so whether the sharp limit merges the colonies is not settled here.

Discretisation: the rows of phi T are evaluated on the cell faces, with the
normal derivative of chi compact across the face and the tangential one the
average of the two cells' central differences (no odd-even decoupling); the
velocity is the finite-volume divergence of these face fluxes. Transport of chi and q
(``PACK['transport']``; the nutrient is not advected, it diffuses in the lab frame with central,
second-order terms): ``'upwind'`` (default), first-order upwind per direction (flux splitting), or
``'muscl'``, the polar grid's limited second-order upwinding along each axis (`muscl_axis0`:
v_x (u_{i+1/2} - u_{i-1/2})/dx + v_y (...)/dy, advective form with the cell velocity, face values
from the upwind side of each velocity component, van Albada slopes; two ghost layers, chi linear,
q constant). Outside the biofilm
(phi below phi_cut) v is continued by the potential flow of point sources at
the inocula centres, v = sum_k Q_k (x - c_k)/(2 pi |x - c_k|^2), whose rates
Q_k = -int_{V_k} v . grad phi dA are the fluxes through the diffuse interface
in the cells V_k nearest to c_k (one inoculum: one source at the origin with the
whole interface flux); this ghost flow only carries the reference map outside
the biofilm. It grows with its material: the ghost material grows at the full rate (c = 1
outside), and under the divergence-free flow of the sources alone its area could not follow, so it
was compressed like e^(-2 tau) and its stress, weighted by phi but growing, set RK23's step (the
error estimate largest in the ghost, on the diagonals just outside the rim; the polar grid's finding,
`eulerian.polar`). The ghost flow is therefore w [k_g(1) (x - x_ref) + sum_k Q_k (x - c_k)/(2 pi
|x - c_k|^2)], w = phi_cut/(phi + phi_cut): a uniform expansion of divergence 2 k_g(1) about
x_ref, the mean of the centres (`ghost_reference`: symmetric under every symmetry of the set of
centres), and sources whose Q_k = -int_{V_k} (v - k_g(1) (x - x_ref)) . grad phi dA carry the
interface flux the expansion does not (for one colony at x_ref the flow is continuous across the rim
as on the polar grid). Each source's field is regularised inside a core of the inoculum's radius 1,
x Q_k/(2 pi) there: the ghost flow acts beyond the rims, and the 1/r singularity weighted by
w ~ phi_cut leaked into the colony's centre (a disc's interior rate moved 1.2e-3 -> 2.3e-3 against
the polar grid's, tests/test_eulerian_cartesian.py, before the core). Where the nutrient is depleted outside the rim the ghost grows at k_g(c) <
k_g(1) and is stretched slightly (the polar grid integrates the local k_g). Measured (xi = 20,
dx = eps = 0.1, MUSCL, RK23 rtol 1e-5, 2 shared cores at load ~6-7): to tau = 1.5 on [-4.5, 4.5]^2,
3,224 -> 389 steps (9,788 -> 1,193 rate calls; the largest error estimate moved from the ghost
material to the colony's centre); the default scene to tau = 1 (80^2 cells) 1,056 -> 222 steps,
r_b error against the Lagrangian solver 8.65e-3 -> 8.48e-3 (max over tau >= 0.5), -4.95e-3 ->
-4.73e-3 at tau = 1 (`benchmarks/cartesian_implicit.py`). Until two colonies touch, each source carries its own colony's
flux, so each colony's ghost flow is its single-colony one plus the distant
source of the other, which only the exterior (phi < phi_cut) sees. Boundaries:
chi extrapolated linearly, zero gradient of q, c = 1.

The centres are packed after the `PACK` constants (`pack_inocula`); a vector
without them means one disc at the origin. A cell equidistant from two centres
gives its flux to the first: mirror-symmetric runs need a grid with no cell
centre on the bisector (e.g. an even cell count about a symmetric pair).

Transport measured (xi = 20; machine loaded, 2 shared cores, load average 4-6):

* self-convergence in dx at fixed eps = 0.3 (dx = 0.3, 0.15, 0.075 on [-3.6, 3.6]^2, RK23 to
  tau = 0.5, the finer runs cell-averaged onto the coarse cells, interior 0.2 <= r <= r_b - 0.4,
  differences relative to the profile maximum): MUSCL 1.92e-2 -> 5.54e-3 (R0, order 1.80),
  1.01e-2 -> 2.53e-3 (sigma_tt, 2.00), 1.28e-2 -> 3.09e-3 (c, 2.04), 8.0e-4 -> 2.05e-4
  (lambda_g, 1.97), 2.1e-2 -> 6.0e-3 (v, 1.84); upwind on the same ladder 1.93e-2 -> 5.65e-3
  (1.78), 1.27e-2 -> 3.98e-3 (1.67), 1.28e-2 -> 3.13e-3 (2.03), 4.4e-4 -> 6.0e-5 (2.88),
  2.2e-2 -> 7.9e-3 (1.50). At this short time the interior error is the mechanics' (second
  order in both); MUSCL's gain is in sigma and v (1.6x, 1.3x smaller at the finest pair), its
  lambda_g is 3x worse;
* r_b against the Lagrangian solver (801 nodes) at the default row of `eulerian.defaults.TABLE`
  (dx = 0.08, eps = 1.6 dx, 100 x 100 cells, RK23, tau = 0.25 ... 1): MUSCL -1.22e-2, -1.29e-2,
  -1.06e-2, -7.9e-3 (6545 rhs calls, 337 s); upwind -1.20e-2, -1.18e-2, -8.6e-3, -5.3e-3
  (7127 rhs calls, 331 s, side by side). The r_b error is set by eps, and upwind's is the smaller
  one: MUSCL is not the more accurate for the cost in the scene's measure, so upwind stays the
  default (the table's row is unchanged; both miss the Cartesian target 1e-2 at tau = 0.5).
  To tau = 3 (dx = eps = 0.16, `eulerian.defaults`) the late-time error is MUSCL's smaller
  (+5.4e-3 against upwind's +2.0e-2 at tau = 3; both -1.8e-2 to -2.0e-2 at tau = 0.5, where eps
  sets it), so the choice between the schemes is left to the Cartesian family of
  ``benchmarks/choose_defaults.py``, which has both ladders (not run yet: ~2 h of CPU);
* the interface: across the diffuse rim at eps = dx (tests/test_eulerian_cartesian.py) |chi|
  stays monotone along the axes and q has no new extremum and stays below tau k_g(1), with both
  schemes.

`cartesian_rate_numpy` is the vectorised numpy reference and
`cartesian_rate_numba` the same discretisation written as compiled loops; a
test checks that they agree (every physics, both transports). Cold compilation (numba's compile
events, 24 x 24 cells to tau = 0.2, empty caches, side by side at load average ~5.5): the first
solve took 71 s before (the kernel itself 52 s of it), 33 s now (19 s): the ghost pad
as loops (`_pad_nb`; its whole-array slice assignments compiled ~20 s of shape checks and error
formatting, once per literal (mode, k)), the film law called rather than inlined at its three
call sites (`_law_pt`), and explicit Euler as a Python loop around the compiled rate
(`cartesian_euler_steps`; compiled, it re-optimised the whole kernel in a second entry point, ~5 s).
The memory (von Mises branch, then `_von_mises_pt`, and the frozen flags) added ~3.5 s (~25 %) to the
cold first solve (friction 20, 16 x 16 cells, domain 4.8, tau 0.2, empty caches, process CPU time:
13.2 s before, 17.0 s after, means of 4 and 6 runs alternated side by side, load average ~2.5,
run-to-run spread +-2 s); the compiled refresh `update_memory` compiles only for the memory physics.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from numba.extending import register_jitable

from chemomech.codes import CLOSURE_SCRIPT, CLOSURE_SI, PLASTIC_VON_MISES
from chemomech.kernels import (film_law_2d_k, film_prestress_k, growth_rate_k, incompressible_membrane_2d_k, law_of_k,
                               monod_k, principal_stretches_2d_k, wrinkle_regime_k)

from .model import PACK
from .polar import _limited_slope

__all__ = ["cartesian_rate_numpy", "cartesian_rate_numba", "cartesian_measure", "cartesian_fields",
           "jacobian_pattern", "pack_inocula", "inocula_centres", "check_inocula", "principal_stresses",
           "reference_radius", "cartesian_euler_steps", "film_law_numpy", "principal_stretches_2d", "PHYSICS",
           "cartesian_rate_memory", "cartesian_rate_frozen", "SparseJacobian", "STENCIL", "lattice_colouring",
           "update_memory", "update_memory_numpy", "initial_memory", "initial_memory_numpy",
           "no_memory",
           "MEMORY_ROWS", "ghost_reference"]

_XI, _EPS, _PC, _D, _Q0, _K, _KR, _G, _PREF, _UNI, _KAP = (PACK[k] for k in (
    "friction", "eps", "phi_cut", "diffusivity", "uptake", "half_rate", "residual", "gain",
    "phi_ref", "uniform", "kappa"))
_CMP, _LAME, _WR, _SC, _CL, _B, _PL, _SY, _HN = (PACK[k] for k in (
    "compressible", "lame", "wrinkling", "sigma_c", "closure", "wrinkle_b", "plastic", "yield_stress",
    "hardening_exponent"))
_TR, _RG, _GP = PACK["transport"], PACK["regime"], PACK["plastic_modulus"]
#: ``p[PACK['plastic']]`` of the von Mises law (`chemomech.codes.PLASTIC_CODES`, as `eulerian.model.PLASTIC_CODES`)
_VON_MISES = PLASTIC_VON_MISES
#: rows of the memory carried with the material (module docstring, "History"): the script closure's
#: previous-step regime flags (1.0 / 0.0), the von Mises history in the principal frame of B
#: (E^p along the major stretch a1, along the minor a2, eps_bar_p) and the material label chi it
#: held at the last refresh
MEM_WRINKLED, MEM_ZIGZAG, MEM_PLASTIC_1, MEM_PLASTIC_2, MEM_CUMULATIVE, MEM_LABEL_X, MEM_LABEL_Y = range(7)
MEMORY_ROWS = 7
#: the point sets of a memory of shape (MEMORY_ROWS, 3, n + 1, m + 1): cells [:n, :m], x-faces
#: [:n + 1, :m], y-faces [:n, :m + 1], where the rate evaluates the film law
CELLS, XFACES, YFACES = 0, 1, 2
#: transport schemes of the advected fields chi and q on this grid (read by `eulerian.solver`; the
#: default is `eulerian.defaults.DEFAULTS['cartesian']`'s, upwind: see the module docstring)
TRANSPORTS = ("upwind", "muscl")
#: physics implemented beyond the flat incompressible film (read by `eulerian.solver`); uniform growth
#: is part of the growth law (``PACK['uniform']``)
PHYSICS = ("compressible", "wrinkling", "deformation", "von-mises", "previous-regime")
#: K of the uptake Q_0 c/(K + c) (params.half_rate; the growth law's half_rate is a placeholder for
#: uniform growth, see `eulerian.model.PACK`)
_KU = PACK["uptake_half_rate"]
#: index of the inoculum count in a packed vector; the centres (x, y) follow it
_NINO = len(PACK)


def check_inocula(inocula):
    """The inocula centres as a (K, 2) float array, checked: finite, K >= 1, discs of radius 1 not overlapping.

    Raises `ParameterError` naming ``inocula`` otherwise.
    """
    from chemomech import ParameterError

    c = np.asarray(inocula, dtype=float)
    if c.ndim != 2 or c.shape[1] != 2 or c.shape[0] < 1 or not np.all(np.isfinite(c)):
        raise ParameterError("inocula", inocula, "a non-empty sequence of finite (x, y) centres")
    for i in range(len(c)):
        for j in range(i):
            if np.hypot(*(c[i] - c[j])) < 2.0:
                raise ParameterError("inocula", inocula, "centres at least 2 apart (discs of radius 1 that "
                                     "do not overlap at tau = 0)")
    return c


def pack_inocula(p, inocula):
    """The constants vector `p` (`PACK`) followed by the inoculum count and centres."""
    c = check_inocula(inocula)
    return np.concatenate([np.asarray(p, dtype=float)[:_NINO], [float(len(c))], c.ravel()])


def inocula_centres(p):
    """The (K, 2) centres packed in `p` by `pack_inocula`; none packed: one disc at the origin."""
    if p.shape[0] <= _NINO:
        return np.zeros((1, 2))
    k = int(p[_NINO])
    out = np.empty((k, 2))
    for i in range(k):
        out[i, 0] = p[_NINO + 1 + 2 * i]
        out[i, 1] = p[_NINO + 2 + 2 * i]
    return out


_centres_nb = nb.njit(cache=True)(inocula_centres)


@register_jitable
def _disc_distance(a11, a12, a21, a22, ux, uy):
    """d_k = (|u| - 1)/|A^T u/|u||, u = chi - c_k: the local signed distance to disc k's rim."""
    nrm = np.sqrt(ux * ux + uy * uy)
    inv = 1.0 / np.maximum(nrm, 1e-12)
    gx = (a11 * ux + a21 * uy) * inv  # A^T u/|u|
    gy = (a12 * ux + a22 * uy) * inv
    return (nrm - 1.0) / np.sqrt(gx * gx + gy * gy)


@register_jitable
def _distance(a11, a12, a21, a22, chx, chy, centres):
    """d = min_k d_k over the inocula (module docstring)."""
    d = _disc_distance(a11, a12, a21, a22, chx - centres[0, 0], chy - centres[0, 1])
    for k in range(1, centres.shape[0]):
        d = np.minimum(d, _disc_distance(a11, a12, a21, a22, chx - centres[k, 0], chy - centres[k, 1]))
    return d


def _pad(a, mode, k=1):
    """k ghost layers: mode 0 linear extrapolation, 1 zero gradient, 2 Dirichlet 1 (on the boundary faces).

    Layer l = 1..k beyond the first cell: (l + 1) u_0 - l u_1 (linear), u_0 (zero gradient) or
    2 - u_{l-1} (odd about 1); the rows (x ghosts) first, then the columns over all rows. The
    transport reads no corner; k = 1 is the mechanics' pad, k = 2 MUSCL's.
    """
    n, m = a.shape
    g = np.empty((n + 2 * k, m + 2 * k))
    g[k:n + k, k:m + k] = a
    for l in range(1, k + 1):
        if mode == 0:
            lo, hi = (l + 1) * a[0] - l * a[1], (l + 1) * a[-1] - l * a[-2]
        elif mode == 1:
            lo, hi = a[0], a[-1]
        else:
            lo, hi = 2.0 - a[l - 1], 2.0 - a[n - l]
        g[k - l, k:m + k] = lo
        g[n + k - 1 + l, k:m + k] = hi
    for l in range(1, k + 1):
        if mode == 0:
            lo, hi = (l + 1) * g[:, k] - l * g[:, k + 1], (l + 1) * g[:, m + k - 1] - l * g[:, m + k - 2]
        elif mode == 1:
            lo, hi = g[:, k], g[:, m + k - 1]
        else:
            lo, hi = 2.0 - g[:, k + l - 1], 2.0 - g[:, m + k - l]
        g[:, k - l] = lo
        g[:, m + k - 1 + l] = hi
    return g


def muscl_axis0(g, v, h):
    """v du/dx on the cells along axis 0 by MUSCL with the cell velocity (plain numpy).

    `g` is the field with two ghost layers (`_pad` with k = 2), `v` the cell velocity along the
    axis. v_i (u_{i+1/2} - u_{i-1/2})/h with the face values reconstructed from the upwind side
    of v_i: u_{i+1/2} = u_i + s_i/2, u_{i-1/2} = u_{i-1} + s_{i-1}/2 for v_i >= 0, mirrored
    (u_{i+1/2} = u_{i+1} - s_{i+1}/2, u_{i-1/2} = u_i - s_i/2) for v_i < 0, s the van Albada slope
    of the neighbouring differences (`eulerian.polar.van_albada`): the polar grid's scheme
    (`eulerian.polar.muscl_advection`) along each axis. Zero slopes give the upwind scheme.
    """
    from .polar import van_albada

    n, m = v.shape
    G = g[:, 2:m + 2]
    du = G[1:] - G[:-1]                 # du[r] = G[r + 1] - G[r]
    s = van_albada(du[:-1], du[1:])     # s[r - 1]: slope of padded row r = 1 .. n + 2
    sm, sc, sp = s[0:n], s[1:n + 1], s[2:n + 2]  # cells i - 1, i, i + 1 (row i + 2 is cell i)
    um, u0, up = G[1:n + 1], G[2:n + 2], G[3:n + 3]
    plus = (u0 + 0.5 * sc) - (um + 0.5 * sm)
    minus = (up - 0.5 * sp) - (u0 - 0.5 * sc)
    return v * np.where(v >= 0, plus, minus) / h


def _tension(a11, a12, a21, a22, chx, chy, lam, eps, centres):
    """phi, rho and T = gamma sigma (components xx, xy, yy) from grad chi, chi and lambda_g."""
    det = a11 * a22 - a12 * a21
    # F = A^-1; the law is chemomech's (`chemomech.kernels.incompressible_membrane_2d_k`)
    gamma, Txx, Txy, Tyy = incompressible_membrane_2d_k(a22 / det, -a12 / det, -a21 / det, a11 / det, lam)
    d = _distance(a11, a12, a21, a22, chx, chy, centres)
    phi = 0.5 * (1.0 - np.tanh(d / eps))
    return phi, gamma, Txx, Txy, Tyy


@register_jitable
def _growth_rate(c, p):
    """k_g(c), chemomech's growth law (`chemomech.kernels.growth_rate_k`) with the packed coefficients
    (arrays or, inside the compiled rate, scalars)."""
    return growth_rate_k(c, p[_K], p[_KR], p[_G], p[_PREF], p[_UNI] != 0.0)


def _plain(p):
    """True for the flat incompressible film (the earlier kernel, kept bit for bit)."""
    return p[_CMP] == 0.0 and p[_WR] == 0.0 and p[_PL] == 0.0


def principal_stretches_2d(F11, F12, F21, F22, lam):
    """Array form of `chemomech.kernels.principal_stretches_2d_k`: a1 >= a2 and (cos, sin) of a1."""
    l2 = lam * lam
    b11 = (F11 * F11 + F12 * F12) / l2
    b12 = (F11 * F21 + F12 * F22) / l2
    b22 = (F21 * F21 + F22 * F22) / l2
    det = (F11 * F22 - F12 * F21) / l2
    a1 = np.sqrt(0.5 * (b11 + b22) + np.hypot(0.5 * (b11 - b22), b12))
    ang = 0.5 * np.arctan2(2.0 * b12, b11 - b22)
    a2 = det / a1
    c, s = np.cos(ang), np.sin(ang)
    diag = b12 == 0.0  # principal frame already: the diagonal as it is (as the kernel)
    swap = diag & (b11 < b22)
    a1 = np.where(diag, np.sqrt(np.where(swap, b22, b11)), a1)
    a2 = np.where(diag, np.sqrt(np.where(swap, b11, b22)), a2)
    c = np.where(diag, np.where(swap, 0.0, 1.0), c)
    s = np.where(diag, np.where(swap, 1.0, 0.0), s)
    return a1, a2, c, s


def film_law_numpy(a11, a12, a21, a22, chx, chy, lam, eps, centres, p, mem=None):
    """phi, rho, gamma, T = gamma sigma (xx, xy, yy) and the friction factor q_w of the packed law.

    The readable reference: the film law of `chemomech` (`chemomech.film.FilmLaw.stress` of
    `packed_film_law`: the incompressible, compressible, deformation-theory or von Mises stress,
    relaxed by the wrinkling closure) evaluated at the principal elastic stretches a1 >= a2 of F_e = A^-1/lambda_g
    ('rr' = a1, 'tt' = a2, the roles of `chemomech.kernels.film_law_2d_k`) and rotated back to
    the lab frame; rho = 1/J_e = lambda_g^2 det A. The flat incompressible film is `_tension`
    itself. `mem`: the memory rows of these points (shape (MEMORY_ROWS,) + a11.shape, one point
    set of `update_memory`), read as the frozen von Mises history (E^p_1, E^p_2 along a1, a2) and,
    with ``wrinkle_regime='previous'``, the script closure's previous-step flags.
    """
    if _plain(p):
        phi, gamma, Txx, Txy, Tyy = _tension(a11, a12, a21, a22, chx, chy, lam, eps, centres)
        return phi, gamma, gamma, Txx, Txy, Tyy, np.ones_like(gamma)
    det = a11 * a22 - a12 * a21
    a1, a2, c, s = principal_stretches_2d(a22 / det, -a12 / det, -a21 / det, a11 / det, lam)
    f = packed_film_law(p).stress(a1, a2, *_memory_args(mem, p))
    T1, T2 = f.T_rr, f.T_tt
    Txx, Txy, Tyy = c * c * T1 + s * s * T2, c * s * (T1 - T2), s * s * T1 + c * c * T2
    d = _distance(a11, a12, a21, a22, chx, chy, centres)
    phi = 0.5 * (1.0 - np.tanh(d / eps))
    return phi, lam * lam * det, f.gamma, Txx, Txy, Tyy, f.friction_factor


def packed_film_law(p):
    """The film law (`chemomech.film.FilmLaw`) of a packed parameter vector (`eulerian.model.PACK`).

    As `eulerian.polar.membrane_numpy` reads the vector: nu from the packed Lambda, the plastic
    law from its code, sigma_c only with the wrinkling flag on.
    """
    from chemomech.film import FilmLaw

    from .model import PLASTIC_CODES

    lame = p[_LAME] if p[_CMP] else None
    plasticity = {code: law for law, code in PLASTIC_CODES.items()}[float(p[_PL])]
    return FilmLaw(poisson_ratio=None if lame is None else lame / (2.0 * (1.0 + lame)), plasticity=plasticity,
                   yield_stress=p[_SY], hardening_exponent=p[_HN], plastic_modulus=p[_GP],
                   critical_stress=p[_SC] if p[_WR] else np.inf, wrinkle_shape=p[_B],
                   closure="si" if p[_CL] else "script")


def _memory_args(mem, p):
    """(history, regime) of `chemomech.film.FilmLaw.stress` from memory rows `mem` (None: the current state)."""
    history = regime = None
    if mem is None:
        return history, regime
    if p[_PL] == _VON_MISES:
        from chemomech.plasticity import PlasticHistory

        history = PlasticHistory(mem[MEM_PLASTIC_1], mem[MEM_PLASTIC_2], mem[MEM_CUMULATIVE],
                                 np.zeros(mem.shape[1:], dtype=bool))
    if p[_WR] and p[_RG]:
        from chemomech.wrinkling import WrinkleRegime

        regime = WrinkleRegime(mem[MEM_WRINKLED] != 0.0, mem[MEM_ZIGZAG] != 0.0)
    return history, regime


def wrinkle_fields_numpy(a11, a12, a21, a22, lam, p):
    """The wrinkling closure's state of the packed law: amplitude A~, shape S~ and pattern code.

    The readable reference, as `film_law_numpy`: the film law (`chemomech.film.FilmLaw.stress`,
    the closure on the flat pre-stresses) at the principal elastic stretches a1 >= a2 of
    F_e ('rr' = a1, 'tt' = a2: the primary compression is along the minor stretch, as the hoop
    direction on the polar grid), so that an axisymmetric state gives the polar grid's values.
    Returns (amplitude, shape, pattern) with pattern 0 flat, 1 stripes, 2 zigzag
    (`chemomech.kernels.PHASE_FLAT`, ...); zeros without wrinkling.
    """
    det = a11 * a22 - a12 * a21
    a1, a2, _, _ = principal_stretches_2d(a22 / det, -a12 / det, -a21 / det, a11 / det, lam)
    f = packed_film_law(p).stress(a1, a2)
    return f.amplitude, f.shape, f.phase


def _point_sets(data, dx, dy):
    """(A11, A12, A21, A22, chi_x, chi_y, lambda_g) at the cells, the x-faces and the y-faces.

    The points where the rate evaluates the film law (module docstring, "Discretisation"): cells
    with central differences; faces with the normal derivative compact across the face and the
    tangential one the mean of the two cells' central differences; chi and q averaged.
    """
    X, Y, q = data[0], data[1], data[2]
    Xg, Yg, qg = _pad(X, 0), _pad(Y, 0), _pad(q, 1)
    a11, a12, a21, a22 = _cell_gradients(X, Y, dx, dy)
    cells = (a11, a12, a21, a22, X, Y, np.exp(q))
    # x-faces (n+1, m): compact d/dx, averaged d/dy
    a12g, a22g = _pad(a12, 1), _pad(a22, 1)
    xf = ((Xg[1:, 1:-1] - Xg[:-1, 1:-1]) / dx, 0.5 * (a12g[1:, 1:-1] + a12g[:-1, 1:-1]),
          (Yg[1:, 1:-1] - Yg[:-1, 1:-1]) / dx, 0.5 * (a22g[1:, 1:-1] + a22g[:-1, 1:-1]),
          0.5 * (Xg[1:, 1:-1] + Xg[:-1, 1:-1]), 0.5 * (Yg[1:, 1:-1] + Yg[:-1, 1:-1]),
          np.exp(0.5 * (qg[1:, 1:-1] + qg[:-1, 1:-1])))
    # y-faces (n, m+1)
    a11g, a21g = _pad(a11, 1), _pad(a21, 1)
    yf = (0.5 * (a11g[1:-1, 1:] + a11g[1:-1, :-1]), (Xg[1:-1, 1:] - Xg[1:-1, :-1]) / dy,
          0.5 * (a21g[1:-1, 1:] + a21g[1:-1, :-1]), (Yg[1:-1, 1:] - Yg[1:-1, :-1]) / dy,
          0.5 * (Xg[1:-1, 1:] + Xg[1:-1, :-1]), 0.5 * (Yg[1:-1, 1:] + Yg[1:-1, :-1]),
          np.exp(0.5 * (qg[1:-1, 1:] + qg[1:-1, :-1])))
    return cells, xf, yf


def _set_rows(mem, k, n, m):
    """The memory rows of point set k (`CELLS`, `XFACES`, `YFACES`) on n x m cells; None passes through."""
    if mem is None:
        return None
    return mem[:, k, :n + (k == XFACES), :m + (k == YFACES)]


def _rate(data, dx, dy, x0, y0, p, mem=None):
    X, Y, q, c = data[0], data[1], data[2], data[3]
    n, m = X.shape
    eps, xi, pc = p[_EPS], p[_XI], p[_PC]
    centres = inocula_centres(p)
    Xg, Yg, qg, cg = _pad(X, 0), _pad(Y, 0), _pad(q, 1), _pad(c, 2)
    cells, xf, yf = _point_sets(data, dx, dy)
    phi, rho, _, Txx, Txy, Tyy, qw = film_law_numpy(*cells, eps, centres, p, _set_rows(mem, CELLS, n, m))
    ph_x, _, _, Sxx, Sxy, _, _ = film_law_numpy(*xf, eps, centres, p, _set_rows(mem, XFACES, n, m))
    ph_y, _, _, _, Ryx, Ryy, _ = film_law_numpy(*yf, eps, centres, p, _set_rows(mem, YFACES, n, m))
    Fxx, Fxy = ph_x * Sxx, ph_x * Sxy  # x-face fluxes of rows x and y of phi T
    Gxy, Gyy = ph_y * Ryx, ph_y * Ryy  # y-face fluxes
    divx = (Fxx[1:] - Fxx[:-1]) / dx + (Gxy[:, 1:] - Gxy[:, :-1]) / dy
    divy = (Fxy[1:] - Fxy[:-1]) / dx + (Gyy[:, 1:] - Gyy[:, :-1]) / dy
    den = xi * (1.0 + phi * (qw - 1.0)) * (phi + pc)  # the wrinkles' excess friction phi-weighted (polar's)
    vx, vy = divx / den, divy / den
    # ghost flow: point sources at the centres, each with the interface flux Q_k = -int v.grad phi
    # over the cells nearest to its centre
    phig = _pad(phi, 1)
    gpx = (phig[2:, 1:-1] - phig[:-2, 1:-1]) / (2 * dx)
    gpy = (phig[1:-1, 2:] - phig[1:-1, :-2]) / (2 * dy)
    xc = x0 + (np.arange(n) + 0.5) * dx
    yc = y0 + (np.arange(m) + 0.5) * dy
    xx = np.empty((n, m))
    yy = np.empty((n, m))
    for j in range(m):
        xx[:, j] = xc
    for i in range(n):
        yy[i, :] = yc
    near = _nearest(xx, yy, centres)
    # the ghost flow grows with its material: a uniform expansion k_g(1) (x - x_ref) about the centres'
    # mean, and each source carries the interface flux that expansion does not
    kg1, (xr, yr) = _growth_rate(1.0, p), ghost_reference(centres)
    ex, ey = kg1 * (xx - xr), kg1 * (yy - yr)
    flux = (vx - ex) * gpx + (vy - ey) * gpy
    w = pc / (phi + pc)
    ux, uy = vx + w * ex, vy + w * ey
    for k in range(centres.shape[0]):
        Q = -np.sum(np.where(near == k, flux, 0.0)) * dx * dy
        rx, ry = xx - centres[k, 0], yy - centres[k, 1]
        r2 = np.maximum(rx * rx + ry * ry, 1.0)  # a core of the inoculum's radius (see `cartesian_rate_frozen`)
        ux = ux + w * Q / (2 * np.pi) * rx / r2
        uy = uy + w * Q / (2 * np.pi) * ry / r2
    vx, vy = ux, uy
    out = np.empty_like(data)
    if p[_TR] != 0.0:  # MUSCL per axis (`muscl_axis0`)
        for k, f, mode in ((0, X, 0), (1, Y, 0), (2, q, 1)):
            g2 = _pad(f, mode, 2)
            out[k] = -(muscl_axis0(g2, vx, dx) + muscl_axis0(g2.T, vy.T, dy).T)
    else:  # upwind transport (flux splitting)
        vxp, vxm, vyp, vym = np.maximum(vx, 0.0), np.minimum(vx, 0.0), np.maximum(vy, 0.0), np.minimum(vy, 0.0)
        for k, g in ((0, Xg), (1, Yg), (2, qg)):
            dmx = (g[1:-1, 1:-1] - g[:-2, 1:-1]) / dx
            dpx = (g[2:, 1:-1] - g[1:-1, 1:-1]) / dx
            dmy = (g[1:-1, 1:-1] - g[1:-1, :-2]) / dy
            dpy = (g[1:-1, 2:] - g[1:-1, 1:-1]) / dy
            out[k] = -(vxp * dmx + vxm * dpx + vyp * dmy + vym * dpy)
    kg = _growth_rate(c, p)   # chemomech's growth law and Monod uptake, as the compiled rate
    out[2] += kg
    lap = ((cg[2:, 1:-1] - 2 * c + cg[:-2, 1:-1]) / (dx * dx)
           + (cg[1:-1, 2:] - 2 * c + cg[1:-1, :-2]) / (dy * dy))
    out[3] = p[_D] * lap - p[_Q0] * phi * rho * monod_k(c, p[_KU]) - p[_KAP] * (1.0 - phi) * (c - 1.0)
    out[4] = 2.0 * kg * phi * rho
    return out, vx, vy


@register_jitable
def ghost_reference(centres):
    """x_ref of the ghost flow's uniform expansion k_g(1) (x - x_ref): the mean of the inocula centres
    (the centre of one colony; the midpoint of a pair), so the expansion has every symmetry of the
    set of centres."""
    xr, yr = 0.0, 0.0
    for k in range(centres.shape[0]):
        xr += centres[k, 0]
        yr += centres[k, 1]
    return xr / centres.shape[0], yr / centres.shape[0]


def _nearest(xx, yy, centres):
    """Index of the centre nearest to each lab point (ties: the first)."""
    best = np.full(np.shape(xx), np.inf)
    near = np.zeros(np.shape(xx), dtype=np.int64)
    for k in range(centres.shape[0]):
        r2 = (xx - centres[k, 0]) ** 2 + (yy - centres[k, 1]) ** 2
        near = np.where(r2 < best, k, near)
        best = np.minimum(best, r2)
    return near


def cartesian_rate_numpy(data, grid, p, mem=None):
    """Right-hand side, shape (5, n, n), plain vectorised numpy (reference); `mem` the memory carried
    with the material (`update_memory`), frozen during a step, None when the physics needs none."""
    dx, dy = grid.discretization
    x0, y0 = (a[0] for a in grid.axes_bounds)
    return _rate(data, dx, dy, x0, y0, p, mem)[0]


@register_jitable
def _pad_nb(a, mode, k):
    """Loop form of `_pad` (same values, bit for bit), compiled inside the kernel: whole-array slice
    assignments cost numba ~20 s to compile (their shape checks and error messages), these loops ~1 s.
    Jitable rather than a dispatcher of its own, which compiled one copy per literal (mode, k) (4)."""
    n, m = a.shape
    g = np.empty((n + 2 * k, m + 2 * k))
    for i in range(n):
        for j in range(m):
            g[i + k, j + k] = a[i, j]
    for l in range(1, k + 1):
        for j in range(m):
            if mode == 0:
                lo, hi = (l + 1) * a[0, j] - l * a[1, j], (l + 1) * a[n - 1, j] - l * a[n - 2, j]
            elif mode == 1:
                lo, hi = a[0, j], a[n - 1, j]
            else:
                lo, hi = 2.0 - a[l - 1, j], 2.0 - a[n - l, j]
            g[k - l, j + k] = lo
            g[n + k - 1 + l, j + k] = hi
    for l in range(1, k + 1):
        for i in range(n + 2 * k):
            if mode == 0:
                lo, hi = (l + 1) * g[i, k] - l * g[i, k + 1], (l + 1) * g[i, m + k - 1] - l * g[i, m + k - 2]
            elif mode == 1:
                lo, hi = g[i, k], g[i, m + k - 1]
            else:
                lo, hi = 2.0 - g[i, k + l - 1], 2.0 - g[i, m + k - l]
            g[i, k - l] = lo
            g[i, m + k - 1 + l] = hi
    return g


#: the scalar (compiled) form of `_tension`: one definition for numpy and numba
_tension_pt = nb.njit(cache=True, error_model="numpy")(_tension)


@nb.njit(cache=True, error_model="numpy")
def _law_pt(a11, a12, a21, a22, chx, chy, lam, eps, centres, p, mem, k, i, j):
    """Scalar form of `film_law_numpy` through `chemomech.kernels.film_law_2d_k` at point (k, i, j).

    The law code is the packed vector's (`chemomech.kernels.law_of_k`); with
    ``wrinkle_regime='previous'`` the script closure takes the flags frozen at memory point
    (k, i, j), and von Mises returns from the history frozen there (E^p_1, E^p_2 along a1, a2).
    The flat incompressible film is `_tension_pt` (the tensor form of the law). Not inlined into
    the kernel (it is called at the cells and at both face sets); its point-set code ``k`` (0
    cells, 1 x faces, 2 y faces) is passed as a typed int64, not as a literal: numba compiles a
    function once per literal argument value (three specialisations of this one, 4.9 s of compile
    cold against 3.4 s for one; 2-core VM).
    """
    if p[_CMP] == 0.0 and p[_WR] == 0.0 and p[_PL] == 0.0:
        ph, g, Txx, Txy, Tyy = _tension_pt(a11, a12, a21, a22, chx, chy, lam, eps, centres)
        return ph, g, g, Txx, Txy, Tyy, 1.0
    closure = CLOSURE_SI if p[_CL] != 0.0 else CLOSURE_SCRIPT
    wrinkled = zigzag = True   # the current-state closure
    if p[_RG] != 0.0:
        wrinkled = mem[MEM_WRINKLED, k, i, j] != 0.0
        zigzag = mem[MEM_ZIGZAG, k, i, j] != 0.0
    h1 = h2 = hc = 0.0
    if p[_PL] == _VON_MISES:
        h1, h2, hc = mem[MEM_PLASTIC_1, k, i, j], mem[MEM_PLASTIC_2, k, i, j], mem[MEM_CUMULATIVE, k, i, j]
    det = a11 * a22 - a12 * a21
    film = film_law_2d_k(a22 / det, -a12 / det, -a21 / det, a11 / det, lam, law_of_k(p[_PL], p[_CMP] != 0.0),
                         p[_LAME], p[_SY], p[_HN], p[_GP], p[_SC], p[_B], closure, h1, h2, hc, wrinkled, zigzag)
    d = _distance(a11, a12, a21, a22, chx, chy, centres)
    return 0.5 * (1.0 - np.tanh(d / eps)), lam * lam * det, film[0], film[1], film[2], film[3], film[6]


@nb.njit(cache=True, error_model="numpy")
def _muscl_step(umm, um, u0, up, upp, v):
    """u_{i+1/2} - u_{i-1/2} of cell i from its upwind side (`muscl_axis0`; scalar, compiled).

    umm .. upp are u_{i-2} .. u_{i+2} along the axis, v the cell velocity along it; the limiter is
    the polar grid's (`eulerian.polar._limited_slope`, van Albada).
    """
    if v >= 0.0:
        return (u0 + 0.5 * _limited_slope(u0 - um, up - u0)) - (um + 0.5 * _limited_slope(um - umm, u0 - um))
    return (up - 0.5 * _limited_slope(up - u0, upp - up)) - (u0 - 0.5 * _limited_slope(u0 - um, up - u0))


@nb.njit(cache=True, error_model="numpy")
def cartesian_rate_numba(data, dx, dy, x0, y0, p, out):
    """Compiled right-hand side without a memory (`cartesian_rate_memory` with `no_memory`; writes `out`).

    For the physics without history (py-pde's compiled steppers); the solver's own paths call
    `cartesian_rate_memory` from Python, so a cold start compiles one kernel.
    """
    if p[_PL] == _VON_MISES or p[_RG] != 0.0:
        raise ValueError("von Mises plasticity and the previous-step regime need the memory: "
                         "call cartesian_rate_memory")
    return cartesian_rate_memory(data, dx, dy, x0, y0, p, out, np.zeros((MEMORY_ROWS, 3, 1, 1)))


@register_jitable
def _cell_gradients_nb(Xg, Yg, dx, dy, n, m):
    """Loop form of `_cell_gradients`: grad chi = A (rows xx, xy, yx, yy) at the n x m cells by central
    differences of the padded reference map Xg, Yg (one ghost layer); shared by the rate and the
    memory refresh."""
    A = np.empty((4, n, m))
    for i in range(n):
        for j in range(m):
            A[0, i, j] = (Xg[i + 2, j + 1] - Xg[i, j + 1]) / (2 * dx)
            A[1, i, j] = (Xg[i + 1, j + 2] - Xg[i + 1, j]) / (2 * dy)
            A[2, i, j] = (Yg[i + 2, j + 1] - Yg[i, j + 1]) / (2 * dx)
            A[3, i, j] = (Yg[i + 1, j + 2] - Yg[i + 1, j]) / (2 * dy)
    return A


@nb.njit(cache=True, error_model="numpy")
def cartesian_rate_memory(data, dx, dy, x0, y0, p, out, mem):
    """Compiled right-hand side: the discretisation of `cartesian_rate_numpy` as loops (writes `out`).

    `mem`: the memory carried with the material (`update_memory`), frozen during the step;
    `no_memory()` when the physics needs none (never read then).
    """
    return cartesian_rate_frozen(data, dx, dy, x0, y0, p, out, mem, np.zeros(_centres_nb(p).shape[0]), False)


@nb.njit(cache=True, error_model="numpy")
def cartesian_rate_frozen(data, dx, dy, x0, y0, p, out, mem, sources, frozen):
    """`cartesian_rate_memory` with the ghost flow's source rates Q_k given or reported (writes `out`).

    `sources` (one per inoculum): with ``frozen`` False the rates Q_k of this state are computed
    and written into it (the rate is `cartesian_rate_memory`'s); with ``frozen`` True the ghost flow
    uses them as given. The sparse Jacobian (`cartesian_jacobian`) differences the rate with the
    sources frozen at the unperturbed state: Q_k is a sum over the whole interface, the one coupling
    beyond the stencil, which grouped differences would otherwise add to the in-stencil entries
    (as the polar grid freezes its ghost-flow recursion, `eulerian.polar.interleaved_jacobian`).
    """
    X, Y, q, c = data[0], data[1], data[2], data[3]
    n, m = X.shape
    eps, xi, pc = p[_EPS], p[_XI], p[_PC]
    muscl = p[_TR] != 0.0
    centres = _centres_nb(p)
    nk = centres.shape[0]
    # ghost modes and widths as typed int64, not literals: numba compiles `_pad_nb` once per literal
    # (mode, width) pair otherwise (see `_law_pt`)
    linear, constant, mirror, one, two = np.int64(0), np.int64(1), np.int64(2), np.int64(1), np.int64(2)
    # two ghost layers for the transport (MUSCL), the inner one is the mechanics' pad
    X2, Y2, q2 = _pad_nb(X, linear, two), _pad_nb(Y, linear, two), _pad_nb(q, constant, two)
    Xg, Yg, qg = X2[1:-1, 1:-1], Y2[1:-1, 1:-1], q2[1:-1, 1:-1]
    cg = _pad_nb(c, mirror, one)
    A = _cell_gradients_nb(Xg, Yg, dx, dy, n, m)
    phi = np.empty((n, m))
    rho = np.empty((n, m))
    qw = np.empty((n, m))
    k_cells, k_xfaces, k_yfaces = np.int64(0), np.int64(1), np.int64(2)   # not literals (see `_law_pt`)
    for i in range(n):
        for j in range(m):
            ph, rh, _, _, _, _, qf = _law_pt(A[0, i, j], A[1, i, j], A[2, i, j], A[3, i, j], X[i, j], Y[i, j],
                                             np.exp(q[i, j]), eps, centres, p, mem, k_cells, i, j)
            phi[i, j] = ph
            rho[i, j] = rh
            qw[i, j] = qf
    A1g, A3g = _pad_nb(A[1], constant, one), _pad_nb(A[3], constant, one)
    A0g, A2g = _pad_nb(A[0], constant, one), _pad_nb(A[2], constant, one)
    Fxx = np.empty((n + 1, m))
    Fxy = np.empty((n + 1, m))
    for i in range(n + 1):
        for j in range(m):
            ph, _, _, Sxx, Sxy, _, _ = _law_pt(
                (Xg[i + 1, j + 1] - Xg[i, j + 1]) / dx, 0.5 * (A1g[i + 1, j + 1] + A1g[i, j + 1]),
                (Yg[i + 1, j + 1] - Yg[i, j + 1]) / dx, 0.5 * (A3g[i + 1, j + 1] + A3g[i, j + 1]),
                0.5 * (Xg[i + 1, j + 1] + Xg[i, j + 1]), 0.5 * (Yg[i + 1, j + 1] + Yg[i, j + 1]),
                np.exp(0.5 * (qg[i + 1, j + 1] + qg[i, j + 1])), eps, centres, p, mem, k_xfaces, i, j)
            Fxx[i, j] = ph * Sxx
            Fxy[i, j] = ph * Sxy
    Gxy = np.empty((n, m + 1))
    Gyy = np.empty((n, m + 1))
    for i in range(n):
        for j in range(m + 1):
            ph, _, _, _, Ryx, Ryy, _ = _law_pt(
                0.5 * (A0g[i + 1, j + 1] + A0g[i + 1, j]), (Xg[i + 1, j + 1] - Xg[i + 1, j]) / dy,
                0.5 * (A2g[i + 1, j + 1] + A2g[i + 1, j]), (Yg[i + 1, j + 1] - Yg[i + 1, j]) / dy,
                0.5 * (Xg[i + 1, j + 1] + Xg[i + 1, j]), 0.5 * (Yg[i + 1, j + 1] + Yg[i + 1, j]),
                np.exp(0.5 * (qg[i + 1, j + 1] + qg[i + 1, j])), eps, centres, p, mem, k_yfaces, i, j)
            Gxy[i, j] = ph * Ryx
            Gyy[i, j] = ph * Ryy
    phig = _pad_nb(phi, constant, one)
    vx = np.empty((n, m))
    vy = np.empty((n, m))
    Q = np.zeros(nk)
    # the ghost flow's uniform expansion k_g(1) (x - x_ref) (see `ghost_reference`)
    kg1 = _growth_rate(1.0, p)
    xr, yr = ghost_reference(centres)
    for i in range(n):
        x = x0 + (i + 0.5) * dx
        for j in range(m):
            y = y0 + (j + 0.5) * dy
            den = xi * (1.0 + phi[i, j] * (qw[i, j] - 1.0)) * (phi[i, j] + pc)
            vx[i, j] = ((Fxx[i + 1, j] - Fxx[i, j]) / dx + (Gxy[i, j + 1] - Gxy[i, j]) / dy) / den
            vy[i, j] = ((Fxy[i + 1, j] - Fxy[i, j]) / dx + (Gyy[i, j + 1] - Gyy[i, j]) / dy) / den
            gpx = (phig[i + 2, j + 1] - phig[i, j + 1]) / (2 * dx)
            gpy = (phig[i + 1, j + 2] - phig[i + 1, j]) / (2 * dy)
            kn, best = 0, np.inf
            for k in range(nk):
                r2 = (x - centres[k, 0]) ** 2 + (y - centres[k, 1]) ** 2
                if r2 < best:
                    kn, best = k, r2
            Q[kn] -= ((vx[i, j] - kg1 * (x - xr)) * gpx + (vy[i, j] - kg1 * (y - yr)) * gpy) * dx * dy
    if frozen:
        for k in range(nk):
            Q[k] = sources[k]
    else:
        for k in range(nk):
            sources[k] = Q[k]
    for i in range(n):
        x = x0 + (i + 0.5) * dx
        for j in range(m):
            y = y0 + (j + 0.5) * dy
            wg = pc / (phi[i, j] + pc)
            ux = vx[i, j] + wg * kg1 * (x - xr)
            uy = vy[i, j] + wg * kg1 * (y - yr)
            for k in range(nk):
                rx, ry = x - centres[k, 0], y - centres[k, 1]
                # the source's field inside a core of the inoculum's radius 1 is the linear x Q/(2 pi): the ghost
                # flow acts beyond the rim (r > 1), and the weighted 1/r singularity leaked into the colony's
                # centre (w ~ phi_cut there; RK23's largest error estimate sat at the centre)
                w = pc / (phi[i, j] + pc) * Q[k] / (2 * np.pi) / max(rx * rx + ry * ry, 1.0)
                ux += w * rx
                uy += w * ry
            for k in range(3):
                if muscl:  # MUSCL per axis (`muscl_axis0`); cell (i, j) is (i + 2, j + 2) of the 2-ghost pad
                    g2 = X2 if k == 0 else (Y2 if k == 1 else q2)
                    ddx = _muscl_step(g2[i, j + 2], g2[i + 1, j + 2], g2[i + 2, j + 2], g2[i + 3, j + 2],
                                      g2[i + 4, j + 2], ux)
                    ddy = _muscl_step(g2[i + 2, j], g2[i + 2, j + 1], g2[i + 2, j + 2], g2[i + 2, j + 3],
                                      g2[i + 2, j + 4], uy)
                    out[k, i, j] = -(ux * ddx / dx + uy * ddy / dy)
                else:
                    g = Xg if k == 0 else (Yg if k == 1 else qg)
                    uxp, uxm, uyp, uym = max(ux, 0.0), min(ux, 0.0), max(uy, 0.0), min(uy, 0.0)
                    out[k, i, j] = -(uxp * (g[i + 1, j + 1] - g[i, j + 1]) / dx
                                     + uxm * (g[i + 2, j + 1] - g[i + 1, j + 1]) / dx
                                     + uyp * (g[i + 1, j + 1] - g[i + 1, j]) / dy
                                     + uym * (g[i + 1, j + 2] - g[i + 1, j + 1]) / dy)
            kg = _growth_rate(c[i, j], p)
            out[2, i, j] += kg
            lap = ((cg[i + 2, j + 1] - 2 * c[i, j] + cg[i, j + 1]) / (dx * dx)
                   + (cg[i + 1, j + 2] - 2 * c[i, j] + cg[i + 1, j]) / (dy * dy))
            out[3, i, j] = (p[_D] * lap - p[_Q0] * phi[i, j] * rho[i, j] * monod_k(c[i, j], p[_KU])
                            - p[_KAP] * (1.0 - phi[i, j]) * (c[i, j] - 1.0))
            out[4, i, j] = 2.0 * kg * phi[i, j] * rho[i, j]
    return out


def _points(grid, data, pts):
    from scipy.interpolate import RegularGridInterpolator

    ax = grid.axes_coords
    return [RegularGridInterpolator(ax, f, bounds_error=False, fill_value=None)(pts) for f in data]


def _rays(centres, L):
    """(centre index, angle) of the measuring rays: 8 per centre, those not pointing at another centre.

    A ray from c_k along e is kept when e . (c_j - c_k) <= 0 for every other centre j, so that
    it crosses only colony k's own rim (for two colonies: the half-plane away from the other).
    """
    angles = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    out = []
    for k, ck in enumerate(centres):
        for a in angles:
            e = np.array([np.cos(a), np.sin(a)])
            if all(e @ (cj - ck) <= 1e-12 for j, cj in enumerate(centres) if j != k):
                out.append((k, a))
    return out


def _cell_gradients(X, Y, dx, dy):
    Xg, Yg = _pad(X, 0), _pad(Y, 0)
    return ((Xg[2:, 1:-1] - Xg[:-2, 1:-1]) / (2 * dx), (Xg[1:-1, 2:] - Xg[1:-1, :-2]) / (2 * dy),
            (Yg[2:, 1:-1] - Yg[:-2, 1:-1]) / (2 * dx), (Yg[1:-1, 2:] - Yg[1:-1, :-2]) / (2 * dy))


def reference_radius(X, Y, centres):
    """min_k |chi - c_k|: distance of the reference position to the nearest inoculum centre (< 1 inside)."""
    return np.min([np.hypot(X - cx, Y - cy) for cx, cy in centres], axis=0)


def cartesian_measure(grid, p):
    """Health-check diagnostics of a Cartesian state (see `eulerian.results.make_measure`).

    r_b is the mean over the measuring rays (`_rays`: 8 from each inoculum centre, without those
    pointing at another centre) of the crossing |chi - c_k| = 1; r_edge, for the domain check,
    the largest max(|c_k,x|, |c_k,y|) + crossing; r_b_area = sqrt(int phi dA/(pi K)) for K inocula.
    One inoculum at the origin: 8 rays from the origin.
    """
    eps = p[_EPS]
    dx, dy = grid.discretization
    L = grid.axes_bounds[0][1]
    centres = inocula_centres(p)
    rays = _rays(centres, L)

    def measure(data):
        with np.errstate(divide="ignore", invalid="ignore"):
            return _measure(data)

    def _measure(data):
        from .domain import crossing

        X, Y = data[0], data[1]
        a11, a12, a21, a22 = _cell_gradients(X, Y, dx, dy)
        # phi and rho do not depend on the law's history: a zero one stands in for von Mises
        hist = np.zeros((MEMORY_ROWS,) + X.shape) if p[_PL] == _VON_MISES else None
        phi, rho, *_ = film_law_numpy(a11, a12, a21, a22, X, Y, np.exp(data[2]), eps, centres, p, hist)
        det = a11 * a22 - a12 * a21
        radii, widths, edges = [], [], []
        for k, a in rays:
            ck = centres[k]
            off = float(np.max(np.abs(ck)))
            s = np.linspace(0.0, 0.999 * (L - off), 2000)
            pts = np.stack([ck[0] + s * np.cos(a), ck[1] + s * np.sin(a)], axis=-1)
            R, ph = _points(grid, [np.hypot(X - ck[0], Y - ck[1]), phi], pts)
            radii.append(crossing(s, -R, -1.0))
            widths.append(crossing(s, ph, 0.1) - crossing(s, ph, 0.9))
            edges.append(off + radii[-1])
        radii = np.array(radii)
        inside = phi > 0.01
        area = float(np.sum(phi) * dx * dy)
        return dict(mass=float(np.sum(phi * rho) * dx * dy), produced=float(np.sum(data[4]) * dx * dy),
                    width=float(np.max(widths)), r_b=float(np.mean(radii)),
                    r_b_area=float(np.sqrt(area / (np.pi * len(centres)))),
                    r_edge=float(np.max(edges)), r_b_rays=radii, r_b_spread=float(np.ptp(radii)),
                    min_slope=float(np.min(det[inside])) if inside.any() else -1.0)

    return measure


def principal_stresses(sxx, sxy, syy):
    """sigma_1 >= sigma_2, the eigenvalues of the symmetric in-plane stress."""
    mean = 0.5 * (sxx + syy)
    rad = np.sqrt(0.25 * (sxx - syy) ** 2 + sxy**2)
    return mean + rad, mean - rad


def cartesian_fields(health, grid, p):
    """Arrays for the result Dataset on (tau, x, y).

    R0 = min_k |chi - c_k| (|chi| for one inoculum at the origin), phase, c; v, sigma_rr and
    sigma_tt are radial/hoop components about the nearest inoculum centre; sigma_1 >= sigma_2
    are the principal stresses and sigma_xx, sigma_xy, sigma_yy the lab components (frame-free, for
    several inocula). With wrinkling also the closure's amplitude A~, shape S~ and pattern
    ``wrinkle_phase`` (0 flat, 1 stripes, 2 zigzag; `wrinkle_fields_numpy`), as the polar grid's.
    """
    eps = p[_EPS]
    dx, dy = grid.discretization
    x, y = grid.axes_coords
    xx, yy = np.meshgrid(x, y, indexing="ij")
    centres = inocula_centres(p)
    near = _nearest(xx, yy, centres)
    rx, ry = xx - centres[near, 0], yy - centres[near, 1]
    rr = np.sqrt(rx**2 + ry**2)
    with np.errstate(divide="ignore", invalid="ignore"):  # a cell at a centre: e_r undefined (nan)
        er = (rx / rr, ry / rr)
    wrinkles = p[_WR] != 0.0
    keys = ("R0", "phase", "c", "v", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt",
            "sigma_1", "sigma_2", "sigma_xx", "sigma_xy", "sigma_yy") + (
        ("amplitude", "shape", "wrinkle_phase") if wrinkles else ())
    vm = p[_PL] == _VON_MISES
    keys = keys + (("plastic_strain",) if vm else ())
    nt = len(health.states)
    arr = {k: np.empty((nt,) + xx.shape) for k in keys}
    memories = getattr(health, "memories", None) or [None] * nt
    for j, data in enumerate(health.states):
        X, Y, q = data[0], data[1], data[2]
        a11, a12, a21, a22 = _cell_gradients(X, Y, dx, dy)
        lam = np.exp(q)
        mem = memories[j]
        # reported: the frozen von Mises history, the current state's regime (as the polar grid reports)
        cell = None if mem is None else _set_rows(mem, CELLS, *X.shape)
        if cell is not None and p[_RG]:
            cell = cell.copy()
            cell[MEM_WRINKLED] = cell[MEM_ZIGZAG] = 1.0   # and-ed with the current test: the current regime
        phi, _, gamma, Txx, Txy, Tyy, _ = film_law_numpy(a11, a12, a21, a22, X, Y, lam, eps, centres, p, cell)
        if vm:
            det = a11 * a22 - a12 * a21
            a1, a2, _, _ = principal_stretches_2d(a22 / det, -a12 / det, -a21 / det, a11 / det, lam)
            mask0 = np.where(phi >= 0.5, 1.0, np.nan)
            film = packed_film_law(p).stress(a1, a2, *_memory_args(cell, p))
            arr["plastic_strain"][j] = film.history.cumulative * mask0
        srr = (er[0] ** 2 * Txx + 2 * er[0] * er[1] * Txy + er[1] ** 2 * Tyy) / gamma
        stt = (er[1] ** 2 * Txx - 2 * er[0] * er[1] * Txy + er[0] ** 2 * Tyy) / gamma
        s1, s2 = principal_stresses(Txx / gamma, Txy / gamma, Tyy / gamma)
        v = _radial_velocity(data, grid, p, er, mem)
        mask = np.where(phi >= 0.5, 1.0, np.nan)
        arr["R0"][j] = reference_radius(X, Y, centres)
        arr["phase"][j] = phi
        arr["c"][j] = data[3]
        arr["v"][j] = v * mask
        arr["growth_stretch"][j] = lam * mask
        arr["vertical_stretch"][j] = gamma * mask
        arr["sigma_rr"][j] = srr * mask
        arr["sigma_tt"][j] = stt * mask
        arr["sigma_1"][j] = s1 * mask
        arr["sigma_2"][j] = s2 * mask
        arr["sigma_xx"][j] = Txx / gamma * mask
        arr["sigma_xy"][j] = Txy / gamma * mask
        arr["sigma_yy"][j] = Tyy / gamma * mask
        if wrinkles:
            amp, shape, pattern = wrinkle_fields_numpy(a11, a12, a21, a22, lam, p)
            arr["amplitude"][j] = amp * mask
            arr["shape"][j] = shape * mask
            arr["wrinkle_phase"][j] = pattern * mask
    return arr, {"x": x, "y": y}


def _radial_velocity(data, grid, p, er, mem=None):
    """v . e_r of the velocity used by the right-hand side (with its memory `mem`)."""
    dx, dy = grid.discretization
    x0, y0 = (a[0] for a in grid.axes_bounds)
    _, vx, vy = _rate(data, dx, dy, x0, y0, p, mem)
    return vx * er[0] + vy * er[1]


def jacobian_pattern(nfields, cells, reach=1):
    """Sparsity of the (2 reach + 1)^2-cell stencil in every field block (for BDF/Radau on the Cartesian grid).

    reach 1: the 9-point stencil of the mechanics and the upwind transport; 2 with MUSCL, whose
    reconstruction reads two cells upwind along each axis.
    """
    from scipy import sparse

    n = cells
    offs = tuple(range(-reach, reach + 1))
    one = sparse.diags([np.ones(n - abs(k)) for k in offs], offs)
    block = sparse.kron(one, one, format="csr")
    return sparse.bmat([[block] * nfields for _ in range(nfields)], format="csr")


#: stencil of the rate in cell offsets (di, dj) per column field: a row (any field) at cell P depends on
#: chi_x, chi_y and q at P + offset and on c at P + (c's offsets); nothing depends on s. The velocity at
#: P reads chi and q in the 3 x 3 box (the face fluxes and their divergence), the transport two cells
#: along each axis with MUSCL (one with upwind); c enters by growth and uptake at P and by diffusion
#: on the 5-point star. Checked against a dense difference quotient (tests/test_eulerian_cartesian_implicit.py).
_BOX = tuple((a, b) for a in (-1, 0, 1) for b in (-1, 0, 1))
STENCIL = {"muscl": _BOX + ((-2, 0), (2, 0), (0, -2), (0, 2)), "upwind": _BOX}
_STAR = ((0, 0), (-1, 0), (1, 0), (0, -1), (0, 1))


def lattice_colouring(offsets):
    """Colours (a i + b j) mod M of the cells, the fewest M found, for columns whose rows reach `offsets`.

    Two cells may share a colour when no row depends on both, i.e. their difference is not in
    offsets - offsets; the linear colouring with the smallest M (searched from len(offsets) up) whose
    kernel misses that difference set. Returns (a, b, M).

    >>> lattice_colouring(_STAR)
    (1, 2, 5)
    """
    off = np.array(offsets)
    diff = {(int(u[0] - v[0]), int(u[1] - v[1])) for u in off for v in off} - {(0, 0)}
    for M in range(len(offsets), 4 * len(offsets) * len(offsets)):
        for a in range(1, M):
            for b in range(M):
                if all((a * di + b * dj) % M for di, dj in diff):
                    return a, b, M
    raise ValueError(f"no lattice colouring found for {offsets}")  # pragma: no cover (a box always has one)


class SparseJacobian:
    """The Jacobian d rate/d state of the Cartesian rate by grouped differences on its known stencil.

    The state is the flattened (5, n, m) array (chi_x, chi_y, q, c, s). The pattern (`STENCIL`) is
    fixed by the transport; the columns of each field are coloured by a lattice colouring
    (`lattice_colouring`: 13 colours with MUSCL, 9 with upwind for chi_x, chi_y, q; 5 for c; none
    for s, which nothing reads), so a Jacobian costs 1 + 3 M + 5 rate calls (45 with MUSCL), each
    with every column of one colour perturbed together (Curtis-Powell-Reid). The ghost flow's
    source rates Q_k, a sum over the whole interface, are frozen at the unperturbed state during
    the differencing (`cartesian_rate_frozen`), as the polar grid freezes its ghost-flow recursion.
    Returned as a `scipy.sparse.csc_matrix` for scipy's implicit integrators (`splu`).
    """

    def __init__(self, n, m, transport="muscl", sources=1):
        from scipy import sparse

        if transport not in STENCIL:
            from chemomech import ParameterError

            raise ParameterError("transport", transport, " or ".join(map(repr, STENCIL)))
        self.shape = (5, n, m)
        self.sources = sources
        N = 5 * n * m
        cell = np.arange(n * m).reshape(n, m)
        ii, jj = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
        rows, cols, colour = [], [], np.full(N, -1)
        first = 0
        for fields, offsets in (((0, 1, 2), STENCIL[transport]), ((3,), _STAR)):
            a, b, M = lattice_colouring(offsets)
            for f in fields:
                colour[f * n * m:(f + 1) * n * m] = first + ((a * ii + b * jj) % M).ravel()
                first += M
                for di, dj in offsets:   # row cell P + (di, dj) reads column cell P
                    ok = (ii + di >= 0) & (ii + di < n) & (jj + dj >= 0) & (jj + dj < m)
                    src = f * n * m + cell[ok]
                    dst = cell[(ii + di)[ok], (jj + dj)[ok]]
                    for r in range(5):
                        rows.append(r * n * m + dst)
                        cols.append(src)
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        pattern = sparse.csc_matrix((np.ones(rows.size), (rows, cols)), shape=(N, N))
        pattern.sum_duplicates()
        pattern.sort_indices()
        self.pattern = pattern
        self.colours = first
        col_of = np.repeat(np.arange(N), np.diff(pattern.indptr))
        self.groups = []
        for g in range(first):
            cs = np.flatnonzero(colour == g)
            nz = np.flatnonzero(colour[col_of] == g)
            self.groups.append((cs, nz, pattern.indices[nz], col_of[nz]))

    def __call__(self, y, rate):
        """The Jacobian at `y` (flat state) of ``rate(y, sources, frozen)``, a flat rate with the ghost
        flow's source rates reported (``frozen`` False: written into `sources`, one per inoculum) or
        used as given (True)."""
        from scipy import sparse

        sources = np.zeros(self.sources)
        f0 = np.array(rate(y, sources, False))
        h = 1.5e-8 * np.maximum(np.abs(y), 1.0)
        vals = np.zeros(self.pattern.nnz)
        yp = y.copy()
        for cs, nz, rows, cols in self.groups:
            yp[cs] = y[cs] + h[cs]
            f1 = rate(yp, sources, True)
            vals[nz] = (f1[rows] - f0[rows]) / (yp[cols] - y[cols])
            yp[cs] = y[cs]
        vals[~np.isfinite(vals)] = 0.0
        return sparse.csc_matrix((vals, self.pattern.indices, self.pattern.indptr), shape=self.pattern.shape)


# ------------------------------------------------------------------ memory carried with the material
def no_memory():
    """The memory argument of `cartesian_rate_memory` when the physics needs none (never read)."""
    return np.zeros((MEMORY_ROWS, 3, 1, 1))


@nb.njit(cache=True, error_model="numpy")
def _history_at(mem, k, nx, ny, xs, ys, x0, y0, dx, dy):
    """The von Mises history (E^p_1, E^p_2, eps_bar_p) of point set k bilinearly at the lab point (xs, ys).

    The set's points lie at x0 + (i + ox) dx, y0 + (j + oy) dy (ox = 0 on the x-faces, 1/2
    otherwise; oy likewise); constant beyond the outermost points, as `numpy.interp`.
    """
    ox = 0.0 if k == XFACES else 0.5
    oy = 0.0 if k == YFACES else 0.5
    fi = min(max((xs - x0) / dx - ox, 0.0), nx - 1.0)
    fj = min(max((ys - y0) / dy - oy, 0.0), ny - 1.0)
    i0 = min(int(np.floor(fi)), nx - 2)
    j0 = min(int(np.floor(fj)), ny - 2)
    wi, wj = fi - i0, fj - j0
    w00, w10, w01, w11 = (1 - wi) * (1 - wj), wi * (1 - wj), (1 - wi) * wj, wi * wj
    h1 = (w00 * mem[MEM_PLASTIC_1, k, i0, j0] + w10 * mem[MEM_PLASTIC_1, k, i0 + 1, j0]
          + w01 * mem[MEM_PLASTIC_1, k, i0, j0 + 1] + w11 * mem[MEM_PLASTIC_1, k, i0 + 1, j0 + 1])
    h2 = (w00 * mem[MEM_PLASTIC_2, k, i0, j0] + w10 * mem[MEM_PLASTIC_2, k, i0 + 1, j0]
          + w01 * mem[MEM_PLASTIC_2, k, i0, j0 + 1] + w11 * mem[MEM_PLASTIC_2, k, i0 + 1, j0 + 1])
    hc = (w00 * mem[MEM_CUMULATIVE, k, i0, j0] + w10 * mem[MEM_CUMULATIVE, k, i0 + 1, j0]
          + w01 * mem[MEM_CUMULATIVE, k, i0, j0 + 1] + w11 * mem[MEM_CUMULATIVE, k, i0 + 1, j0 + 1])
    return h1, h2, hc


@nb.njit(cache=True, error_model="numpy")
def update_memory(data, dx, dy, x0, y0, p, mem, new):
    """Compiled `update_memory_numpy`: the memory after an accepted step at `data` (writes and returns `new`).

    `new` has the shape of `mem`, (MEMORY_ROWS, 3, n + 1, m + 1), and must not be `mem` (the
    history is read from `mem` at the material's departure points).
    """
    X, Y, q = data[0], data[1], data[2]
    n, m = X.shape
    linear, constant, one = np.int64(0), np.int64(1), np.int64(1)   # not literals (see `cartesian_rate_memory`)
    Xg, Yg, qg = _pad_nb(X, linear, one), _pad_nb(Y, linear, one), _pad_nb(q, constant, one)
    A = _cell_gradients_nb(Xg, Yg, dx, dy, n, m)
    A0g, A1g, A2g, A3g = (_pad_nb(A[0], constant, one), _pad_nb(A[1], constant, one), _pad_nb(A[2], constant, one),
                          _pad_nb(A[3], constant, one))
    law = law_of_k(p[_PL], p[_CMP] != 0.0)
    vm = p[_PL] == _VON_MISES
    lagged = p[_WR] != 0.0 and p[_RG] != 0.0
    for r in range(MEMORY_ROWS):
        for k in range(3):
            for i in range(n + 1):
                for j in range(m + 1):
                    new[r, k, i, j] = 0.0
    for k in range(3):
        nx = n + 1 if k == XFACES else n
        ny = m + 1 if k == YFACES else m
        for i in range(nx):
            for j in range(ny):
                if k == CELLS:
                    a11, a12, a21, a22 = A[0, i, j], A[1, i, j], A[2, i, j], A[3, i, j]
                    chx, chy, lam = X[i, j], Y[i, j], np.exp(q[i, j])
                elif k == XFACES:   # as the rate's x-faces
                    a11 = (Xg[i + 1, j + 1] - Xg[i, j + 1]) / dx
                    a12 = 0.5 * (A1g[i + 1, j + 1] + A1g[i, j + 1])
                    a21 = (Yg[i + 1, j + 1] - Yg[i, j + 1]) / dx
                    a22 = 0.5 * (A3g[i + 1, j + 1] + A3g[i, j + 1])
                    chx, chy = 0.5 * (Xg[i + 1, j + 1] + Xg[i, j + 1]), 0.5 * (Yg[i + 1, j + 1] + Yg[i, j + 1])
                    lam = np.exp(0.5 * (qg[i + 1, j + 1] + qg[i, j + 1]))
                else:               # the y-faces
                    a11 = 0.5 * (A0g[i + 1, j + 1] + A0g[i + 1, j])
                    a12 = (Xg[i + 1, j + 1] - Xg[i + 1, j]) / dy
                    a21 = 0.5 * (A2g[i + 1, j + 1] + A2g[i + 1, j])
                    a22 = (Yg[i + 1, j + 1] - Yg[i + 1, j]) / dy
                    chx, chy = 0.5 * (Xg[i + 1, j + 1] + Xg[i + 1, j]), 0.5 * (Yg[i + 1, j + 1] + Yg[i + 1, j])
                    lam = np.exp(0.5 * (qg[i + 1, j + 1] + qg[i + 1, j]))
                new[MEM_LABEL_X, k, i, j] = chx
                new[MEM_LABEL_Y, k, i, j] = chy
                if not (vm or lagged):
                    continue
                det = a11 * a22 - a12 * a21
                F11, F12, F21, F22 = a22 / det, -a12 / det, -a21 / det, a11 / det
                h1 = h2 = hc = 0.0
                if vm:
                    # departure point x* of the material now at this point: chi_old(x*) = chi(x),
                    # x* = x + F (chi - chi_old) to first order in the step
                    ex, ey = chx - mem[MEM_LABEL_X, k, i, j], chy - mem[MEM_LABEL_Y, k, i, j]
                    xk = x0 + (i + (0.0 if k == XFACES else 0.5)) * dx
                    yk = y0 + (j + (0.0 if k == YFACES else 0.5)) * dy
                    h1, h2, hc = _history_at(mem, k, nx, ny, xk + F11 * ex + F12 * ey, yk + F21 * ex + F22 * ey,
                                             x0, y0, dx, dy)
                # the film law's pre-stress at the point's principal stretches (roles of `film_law_2d_k`):
                # the von Mises return from the history its material carried, and the flat pre-stress
                # (s0_1, s0_2) whose regime flags the script closure takes
                a1, a2, _, _ = principal_stretches_2d_k(F11, F12, F21, F22, lam)
                _, s1, s2, h1, h2, hc, _ = film_prestress_k(a1, a2, law, p[_LAME], p[_SY], p[_HN], p[_GP], h1, h2, hc)
                if vm:
                    new[MEM_PLASTIC_1, k, i, j], new[MEM_PLASTIC_2, k, i, j] = h1, h2
                    new[MEM_CUMULATIVE, k, i, j] = hc
                if lagged:
                    wr, zz = wrinkle_regime_k(s1, s2, p[_SC])
                    new[MEM_WRINKLED, k, i, j] = 1.0 if wr else 0.0
                    new[MEM_ZIGZAG, k, i, j] = 1.0 if zz else 0.0
    return new


def _bilinear_numpy(h, xs, ys, k, x0, y0, dx, dy):
    """`_history_at` for arrays: the rows `h` (r, nx, ny) of point set k bilinearly at (xs, ys)."""
    nx, ny = h.shape[1:]
    fi = np.clip((xs - x0) / dx - (0.0 if k == XFACES else 0.5), 0.0, nx - 1.0)
    fj = np.clip((ys - y0) / dy - (0.0 if k == YFACES else 0.5), 0.0, ny - 1.0)
    i0 = np.minimum(np.floor(fi).astype(int), nx - 2)
    j0 = np.minimum(np.floor(fj).astype(int), ny - 2)
    wi, wj = fi - i0, fj - j0
    return ((1 - wi) * (1 - wj) * h[:, i0, j0] + wi * (1 - wj) * h[:, i0 + 1, j0]
            + (1 - wi) * wj * h[:, i0, j0 + 1] + wi * wj * h[:, i0 + 1, j0 + 1])


def update_memory_numpy(data, dx, dy, x0, y0, p, mem):
    """The memory after an accepted step at state `data` (plain numpy; the reference of `update_memory`).

    At every point where the rate evaluates the film law (`_point_sets`: cells, x-faces,
    y-faces) the new memory holds the material label chi there; the von Mises history returned
    (`chemomech.plasticity.von_mises_stress`, the Lagrangian `PlasticLaw.update`) at the point's
    principal stretches from the history its material carried, read bilinearly in `mem` at the
    departure point x* = x + F (chi - chi_old) (chi_old the labels of `mem` at x: chi_old(x*) = chi(x)
    to first order in the step); and the script closure's regime flags of the flat pre-stress
    there (`chemomech.wrinkle_regime` in the roles of `film_law_2d_k`).
    """
    from chemomech import wrinkle_regime
    from chemomech.plasticity import PlasticHistory

    film = packed_film_law(p)
    n, m = data[0].shape
    new = np.zeros((MEMORY_ROWS, 3, n + 1, m + 1))
    vm = p[_PL] == _VON_MISES
    lagged = p[_WR] != 0.0 and p[_RG] != 0.0
    for k, (a11, a12, a21, a22, chx, chy, lam) in enumerate(_point_sets(data, dx, dy)):
        nx, ny = a11.shape
        rows, old = new[:, k, :nx, :ny], mem[:, k, :nx, :ny]
        rows[MEM_LABEL_X], rows[MEM_LABEL_Y] = chx, chy
        det = a11 * a22 - a12 * a21
        F11, F12, F21, F22 = a22 / det, -a12 / det, -a21 / det, a11 / det
        a1, a2, _, _ = principal_stretches_2d(F11, F12, F21, F22, lam)
        history = None
        if vm:
            xk = x0 + (np.arange(nx) + (0.0 if k == XFACES else 0.5)) * dx
            yk = y0 + (np.arange(ny) + (0.0 if k == YFACES else 0.5)) * dy
            xx, yy = np.meshgrid(xk, yk, indexing="ij")
            ex, ey = chx - old[MEM_LABEL_X], chy - old[MEM_LABEL_Y]
            look = _bilinear_numpy(mem[[MEM_PLASTIC_1, MEM_PLASTIC_2, MEM_CUMULATIVE], k],
                                   xx + F11 * ex + F12 * ey, yy + F21 * ex + F22 * ey, k, x0, y0, dx, dy)
            history = PlasticHistory(*look, np.zeros(a1.shape, dtype=bool))
        if not (vm or lagged):
            continue
        # the film law's pre-stress (s0_1, s0_2), von Mises: returning from the material's history
        _, s1, s2, h = film.pre_stress(a1, a2, history)
        if vm:
            rows[MEM_PLASTIC_1], rows[MEM_PLASTIC_2], rows[MEM_CUMULATIVE] = h.plastic_rr, h.plastic_tt, h.cumulative
        if lagged:
            flags = wrinkle_regime(s1, s2, p[_SC])
            rows[MEM_WRINKLED], rows[MEM_ZIGZAG] = flags.wrinkled, flags.zigzag
    return new


def initial_memory(data, dx, dy, x0, y0, p):
    """The memory at the initial state: zero history, the labels and the regime flags of the initial
    state (as the Lagrangian solver's `update_regime` at tau = 0)."""
    n, m = data[0].shape
    shape = (MEMORY_ROWS, 3, n + 1, m + 1)
    return update_memory(np.ascontiguousarray(data), float(dx), float(dy), float(x0), float(y0), p,
                         np.zeros(shape), np.zeros(shape))


def initial_memory_numpy(data, dx, dy, x0, y0, p):
    """`initial_memory` by the numpy reference (`update_memory_numpy` from a zero memory)."""
    n, m = data[0].shape
    return update_memory_numpy(data, dx, dy, x0, y0, p, np.zeros((MEMORY_ROWS, 3, n + 1, m + 1)))


def cartesian_euler_steps(data, t, steps, dt, dx, dy, x0, y0, p, work, mem=None, new=None):
    """`steps` explicit Euler steps in place, data <- data + dt f(data) (f = `cartesian_rate_memory`).

    The update of py-pde's fixed-step Euler stepper (`state + dt * rhs`). A Python loop around the
    compiled rate: the loop compiled with the rate cost ~5 s more of cold compilation (numba
    re-optimises the linked kernel in every entry point) and ran no faster (the rate is > 99 %
    of a step; measured at 44 x 44 cells). Stops before applying a non-finite rate; returns
    (steps done, time reached), time reached t + i dt as py-pde counts it. `mem` (with a scratch
    `new` of its shape): the memory carried with the material, refreshed in place after every
    step (each step is accepted: `update_memory`); None when the physics needs none.
    """
    none = mem is None
    if none:
        mem = no_memory()
    for i in range(steps):
        cartesian_rate_memory(data, dx, dy, x0, y0, p, work, mem)
        # a finite sum means every entry is finite (a nan or inf makes it non-finite); a sum that
        # overflows is checked entry by entry
        if not np.isfinite(work.sum()) and not np.isfinite(work).all():
            return i, t + i * dt
        work *= dt   # in place: no temporary per step (the same products as data += dt * work)
        data += work
        if not none:
            mem[...] = update_memory(data, dx, dy, x0, y0, p, mem, new)
    return steps, t + steps * dt
