"""Axisymmetric diffuse-domain Eulerian model on py-pde's `PolarSymGrid`.

State (a `FieldCollection` of four `ScalarField`\\ s on cells r_i = (i + 1/2) dr):
the reference map R0(r) (chi = R0 e_r), q = ln lambda_g, the nutrient c and
the cumulative mass source density s. Equations (see `eulerian.model`):

.. math::

    \\partial_\\tau R_0 = -v\\,\\partial_r R_0, \\qquad
    \\partial_\\tau q = -v\\,\\partial_r q + k_g(c), \\qquad
    \\partial_\\tau s = 2 k_g(c)\\,\\phi\\,\\rho,\\\\
    \\partial_\\tau c = D\\frac{1}{r}\\partial_r(r\\partial_r c) - Q_0\\phi\\rho\\,\\frac{c}{K + c}
    - \\kappa(1 - \\phi)(c - 1),\\\\
    \\xi\\phi v = \\frac{1}{r}\\partial_r(r\\,\\phi\\,T_{rr}) - \\frac{\\phi\\,T_{\\theta\\theta}}{r},
    \\qquad T = \\gamma\\sigma,

with F_rr = 1/R0', F_tt = r/R0, F_e = F/lambda_g, rho = gamma = 1/J_e,
d = (R0 - 1)/R0' and phi = (1 - tanh(d/eps))/2.

Discretisation (finite volumes, uniform cells): T_rr and phi on the faces
from the compact difference R0' = (R0_{i+1} - R0_i)/dr, T_tt and phi in the
cells from the central difference; v in the cells is the finite-volume
divergence of the face fluxes r phi T_rr (zero flux on the axis); transport of
R0 and q is first-order upwind by the sign of v (flux splitting
v+ D- + v- D+, monotone); R0 is odd and q, c even at the axis; at the outer
edge R0 is extrapolated linearly, q has zero gradient and c = 1. The velocity
is continued outside the biofilm by v_i += w_i v_{i-1} r_{i-1}/r_i with
w = phi_cut/(phi + phi_cut) (the ghost flow v r = const).

Kinematic mode (xi = 0, docs/model.md section 4): J_e = 1, gamma = rho = 1, no stress,
and r v = int_0^r 2 k_g(c) r' dr' over the whole domain: the ghost material
outside grows too (c = 1 there), so that v is smooth across the interface and
the rim moves exactly with the material, v(r_b) = (1/r_b) int_0^{r_b} 2 k_g r dr.

`polar_rate_numpy` is the readable reference that calls the `chemomech`
laws; `polar_rate_numba` is the compiled loop that the solver uses. A test
checks that they agree.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from chemomech import incompressible_stress
from chemomech.growth import GrowthLaw, monod
from chemomech.kernels import growth_rate_k, incompressible_membrane_k, monod_k

from .model import PACK

__all__ = ["polar_rate_numpy", "polar_rate_numba", "polar_diagnostics"]

_XI, _EPS, _PC, _D, _Q0, _K, _KR, _G, _PREF, _UNI, _KAP, _KIN = (PACK[k] for k in (
    "friction", "eps", "phi_cut", "diffusivity", "uptake", "half_rate", "residual", "gain",
    "phi_ref", "uniform", "kappa", "kinematic"))


def _law(p) -> GrowthLaw:
    if p[_UNI]:
        return GrowthLaw.uniform(p[_G])
    return GrowthLaw(half_rate=p[_K], residual=p[_KR], gain=p[_G], normalise=p[_PREF] != 1.0)


def polar_diagnostics(data, dr, p):
    """Cell fields of the state: dict with phi, v, rho, gamma, sigma_rr, sigma_tt, k_g, F_rr, F_tt, lam.

    Plain numpy, using the `chemomech` laws (the reference for the compiled kernel).
    """
    R0, q, c = data[0], data[1], data[2]
    n = R0.size
    r = (np.arange(n) + 0.5) * dr
    rf = np.arange(n + 1) * dr
    eps, xi, pc = p[_EPS], p[_XI], p[_PC]
    R0g = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
    qg = np.concatenate([[q[0]], q, [q[-1]]])
    G = (R0g[2:] - R0g[:-2]) / (2 * dr)
    lam = np.exp(q)
    F_rr, F_tt = 1.0 / G, r / R0
    phi = 0.5 * (1.0 - np.tanh((R0 - 1.0) / G / eps))
    law = _law(p)
    kg = law.rate(c)
    if p[_KIN]:
        gamma = np.ones(n)
        srr = stt = np.zeros(n)
        rho = np.ones(n)
        rv_face = np.concatenate([[0.0], np.cumsum(2 * kg * r * dr)])
        v = 0.5 * (rv_face[:-1] + rv_face[1:]) / r
    else:
        gamma, srr, stt = incompressible_stress(F_rr / lam, F_tt / lam)
        rho = gamma
        R0f = 0.5 * (R0g[1:] + R0g[:-1])[1:]
        Gf = ((R0g[1:] - R0g[:-1]) / dr)[1:]
        lamf = np.exp(0.5 * (qg[1:] + qg[:-1]))[1:]
        gf, srr_f, _ = incompressible_stress(1.0 / Gf / lamf, rf[1:] / R0f / lamf)
        phif = 0.5 * (1.0 - np.tanh((R0f - 1.0) / Gf / eps))
        flux = np.concatenate([[0.0], rf[1:] * phif * gf * srr_f])
        div = (flux[1:] - flux[:-1]) / (r * dr) - phi * gamma * stt / r
        vf = div / (xi * (phi + pc))
        w = pc / (phi + pc)
        v = np.empty(n)
        prev = 0.0
        for i in range(n):
            ext = prev * r[i - 1] / r[i] if i > 0 else 0.0
            v[i] = vf[i] + w[i] * ext
            prev = v[i]
    return dict(phi=phi, v=v, rho=rho, gamma=gamma, sigma_rr=srr, sigma_tt=stt, k_g=kg,
                F_rr=F_rr, F_tt=F_tt, lam=lam, r=r)


def polar_rate_numpy(data, dr, p):
    """Right-hand side d(state)/dtau, shape (4, n), plain numpy (reference implementation)."""
    R0, q, c = data[0], data[1], data[2]
    dg = polar_diagnostics(data, dr, p)
    v, phi, rho, kg, r = dg["v"], dg["phi"], dg["rho"], dg["k_g"], dg["r"]
    rf = np.arange(R0.size + 1) * dr
    R0g = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
    qg = np.concatenate([[q[0]], q, [q[-1]]])
    cg = np.concatenate([[c[0]], c, [2.0 - c[-1]]])
    vp, vm = np.maximum(v, 0.0), np.minimum(v, 0.0)

    def upwind(g):
        return vp * (g[1:-1] - g[:-2]) / dr + vm * (g[2:] - g[1:-1]) / dr

    lap = (rf[1:] * (cg[2:] - cg[1:-1]) - rf[:-1] * (cg[1:-1] - cg[:-2])) / (r * dr * dr)
    out = np.empty_like(data)
    out[0] = -upwind(R0g)
    out[1] = -upwind(qg) + kg
    out[2] = p[_D] * lap - p[_Q0] * phi * rho * monod(c, p[_K]) - p[_KAP] * (1.0 - phi) * (c - 1.0)
    out[3] = 2.0 * kg * phi * rho
    return out


@nb.njit(cache=True, error_model="numpy")
def _growth_rate(c, p):
    """chemomech's growth law k_g(c) (`chemomech.kernels.growth_rate_k`) with packed coefficients."""
    return growth_rate_k(c, p[_K], p[_KR], p[_G], p[_PREF], p[_UNI] != 0.0)


@nb.njit(cache=True, error_model="numpy")
def _rr_tension(F_rr, F_tt, lam):
    """gamma sigma_rr and gamma of chemomech's incompressible law (`chemomech.kernels`)."""
    g, Trr, _ = incompressible_membrane_k(F_rr / lam, F_tt / lam)
    return Trr, g


@nb.njit(cache=True, error_model="numpy")
def polar_rate_numba(data, dr, p, out):
    """Compiled right-hand side; same discretisation as `polar_rate_numpy` (writes `out`)."""
    n = data.shape[1]
    R0, q, c = data[0], data[1], data[2]
    eps, xi, pc, kin = p[_EPS], p[_XI], p[_PC], p[_KIN] != 0.0
    v = np.empty(n)
    phi = np.empty(n)
    rho = np.empty(n)
    flux_lo = 0.0  # r phi T_rr on the axis face
    rv_lo = 0.0    # kinematic mode: r v on the lower face
    prev = 0.0
    for i in range(n):
        r = (i + 0.5) * dr
        Rm = R0[i - 1] if i > 0 else -R0[0]
        Rp = R0[i + 1] if i < n - 1 else 2 * R0[n - 1] - R0[n - 2]
        G = (Rp - Rm) / (2 * dr)
        lam = np.exp(q[i])
        ph = 0.5 * (1.0 - np.tanh((R0[i] - 1.0) / G / eps))
        phi[i] = ph
        if kin:
            rho[i] = 1.0
            rv_hi = rv_lo + 2.0 * _growth_rate(c[i], p) * r * dr
            v[i] = 0.5 * (rv_lo + rv_hi) / r
            rv_lo = rv_hi
            continue
        g, _, Ttt = incompressible_membrane_k(1.0 / G / lam, r / R0[i] / lam)
        rho[i] = g
        # upper face
        rf = (i + 1) * dr
        R0f = 0.5 * (R0[i] + Rp)
        Gf = (Rp - R0[i]) / dr
        qhi = q[i + 1] if i < n - 1 else q[n - 1]
        lamf = np.exp(0.5 * (q[i] + qhi))
        Trr_f, _ = _rr_tension(1.0 / Gf, rf / R0f, lamf)
        phf = 0.5 * (1.0 - np.tanh((R0f - 1.0) / Gf / eps))
        flux_hi = rf * phf * Trr_f
        div = (flux_hi - flux_lo) / (r * dr) - ph * Ttt / r
        flux_lo = flux_hi
        ext = prev * (r - dr) / r if i > 0 else 0.0
        v[i] = div / (xi * (ph + pc)) + pc / (ph + pc) * ext
        prev = v[i]
    for i in range(n):
        r = (i + 0.5) * dr
        vp, vm = max(v[i], 0.0), min(v[i], 0.0)
        Rm = R0[i - 1] if i > 0 else -R0[0]
        Rp = R0[i + 1] if i < n - 1 else 2 * R0[n - 1] - R0[n - 2]
        qm = q[i - 1] if i > 0 else q[0]
        qp = q[i + 1] if i < n - 1 else q[n - 1]
        cm = c[i - 1] if i > 0 else c[0]
        cp = c[i + 1] if i < n - 1 else 2.0 - c[n - 1]
        kg = _growth_rate(c[i], p)
        out[0, i] = -(vp * (R0[i] - Rm) + vm * (Rp - R0[i])) / dr
        out[1, i] = -(vp * (q[i] - qm) + vm * (qp - q[i])) / dr + kg
        lap = ((i + 1) * (cp - c[i]) - i * (c[i] - cm)) * dr / (r * dr * dr)
        out[2, i] = (p[_D] * lap - p[_Q0] * phi[i] * rho[i] * monod_k(c[i], p[_K])
                     - p[_KAP] * (1.0 - phi[i]) * (c[i] - 1.0))
        out[3, i] = 2.0 * kg * phi[i] * rho[i]
    return out
