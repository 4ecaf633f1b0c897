"""Axisymmetric diffuse-domain Eulerian model on py-pde's `PolarSymGrid`: the rates and their Jacobian.

State (four fields on cells r_i = (i + 1/2) dr): the reference map R0(r), q = ln lambda_g, the
nutrient c and the cumulative mass source density s. R0 and q are advected with the velocity v,
q grows at k_g(c), c diffuses with the Monod uptake under the biofilm, and v is algebraic in the
state (the quasi-static force balance with friction, xi [1 + phi(q_w - 1)] phi v =
(1/r) d(r phi T_rr)/dr - phi T_tt/r, T = gamma sigma), with phi = (1 - tanh(d/eps))/2 and
d = (R0 - 1)/R0'. The film law is chemomech's (`chemomech.kernels.film_law_k`,
`chemomech.film.film_stress`); outside the biofilm v is continued by a ghost flow that grows
with its material.

Use: `eulerian.solve` (grid 'polar') runs it. Here: `polar_rate_numpy` (the readable numpy
reference) and `polar_rate_numba` (the compiled loop) are the same rate; `interleaved_rate` and
`interleaved_jacobian` (with their `_numpy` twins) are its forms for the banded LSODA driver of
`eulerian.solver` (the state interleaved cell by cell and holding R0 - 1: `interleave`);
`update_memory` / `initial_memory` carry the von Mises history and the script closure's
previous-step flags with the material; `relabel` / `relabel_due` reset the reference map to X = r
during a long run, the stretches so far kept in the memory (`reference_map` recovers R0);
`polar_diagnostics` gives the cell fields of a state.
Tests check each numpy/numba pair and the band against dense differences.

The equations in full, the discretisation (finite volumes, MUSCL transport, the ghost flow, the
memory carried with the material) and the measurements behind each choice: docs/eulerian.md,
section "Polar grid".
"""

from __future__ import annotations

import numba as nb
import numpy as np

from chemomech.growth import GrowthLaw, monod
from chemomech.kernels import (CLOSURE_SCRIPT, CLOSURE_SI, film_law_k, film_prestress_k, growth_rate_k, law_of_k,
                               monod_k, wrinkle_regime_k)

from .model import LAYER_DS, LAYER_S0, LAYER_TABLE, PACK, PLASTIC_CODES, layer_nutrient

__all__ = ["polar_rate_numpy", "polar_rate_numba", "polar_diagnostics", "no_memory", "initial_memory",
           "update_memory", "update_memory_numpy", "history_lookup", "MEMORY_ROWS"]

_XI, _EPS, _PC, _D, _Q0, _K, _KR, _G, _PREF, _UNI, _KAP, _KIN = (PACK[k] for k in (
    "friction", "eps", "phi_cut", "diffusivity", "uptake", "half_rate", "residual", "gain",
    "phi_ref", "uniform", "kappa", "kinematic"))
_TR, _CMP, _LAME, _WR, _SC, _CL, _B, _PL, _SY, _HN = (PACK[k] for k in (
    "transport", "compressible", "lame", "wrinkling", "sigma_c", "closure", "wrinkle_b", "plastic",
    "yield_stress", "hardening_exponent"))
_KU, _RG, _GP, _LG = PACK["uptake_half_rate"], PACK["regime"], PACK["plastic_modulus"], PACK["layer_growth"]

#: rows of the memory carried with the material (see the module docstring, "History"): the material
#: label R0 of each column at the last update, the von Mises history E^p_rr, E^p_tt, eps_bar_p there,
#: and the script closure's previous-step regime flags (1.0 / 0.0) of the column's position.
#: The relabelling (docs/eulerian.md, "Relabelling"): the labels X of the stored stretches (the
#: columns' positions at the last relabelling), ln F_rr and ln F_tt of the map from the initial
#: configuration to the relabelling's (the intermediate configuration), and MEM_RIM: column 0 the
#: number of relabellings so far (0: never, the state holds R0 itself), column 1 the rim's label X_b
MEM_LABEL, MEM_PLASTIC_RR, MEM_PLASTIC_TT, MEM_CUMULATIVE, MEM_WRINKLED, MEM_ZIGZAG = range(6)
MEM_RELABEL_X, MEM_LOG_FRR, MEM_LOG_FTT, MEM_RIM = range(6, 10)
MEMORY_ROWS = 10
#: ``p[PACK['plastic']]`` of the von Mises law (`eulerian.model.PLASTIC_CODES`)
_VON_MISES = PLASTIC_CODES["von-mises"]


def _law(p) -> GrowthLaw:
    if p[_UNI]:
        return GrowthLaw.uniform(p[_G])
    return GrowthLaw(half_rate=p[_K], residual=p[_KR], gain=p[_G], normalise=p[_PREF] != 1.0)


def membrane_numpy(Fe_rr, Fe_tt, p, history=None, regime=None):
    """The membrane law of the packed parameters: `chemomech.film.film_stress` (the readable
    reference of `chemomech.kernels.film_stress_k` and `von_mises_stress_k`).

    Returns dict with gamma (of the flat film), the flat pre-stresses s0_rr, s0_tt, the
    (relaxed, if wrinkled) stresses sigma_rr, sigma_tt, the membrane stresses
    T = gamma sigma, the friction factor q (1 unless wrinkled), and the closure's
    amplitude, shape and phase (zeros without wrinkling). Von Mises (``plastic`` = 2): the
    stress returns from the frozen `history` (a `chemomech.plasticity.PlasticHistory`), and
    ``plastic_strain`` is eps_bar_p after that return. `regime` (a
    `chemomech.wrinkling.WrinkleRegime`, script closure): the previous step's flags; None is
    the current state's regime.
    """
    from chemomech.film import film_stress

    plasticity = {code: law for law, code in PLASTIC_CODES.items()}[float(p[_PL])]
    lame = p[_LAME] if p[_CMP] else None
    f = film_stress(Fe_rr, Fe_tt, poisson_ratio=None if lame is None else _poisson_ratio(lame),
                    plasticity=plasticity, yield_stress=p[_SY], hardening_exponent=p[_HN],
                    plastic_modulus=p[_GP], history=history,
                    critical_stress=p[_SC] if p[_WR] else np.inf, wrinkle_shape=p[_B],
                    closure="si" if p[_CL] else "script", regime=regime)
    out = dict(gamma=f.gamma, s0_rr=f.s0_rr, s0_tt=f.s0_tt, sigma_rr=f.sigma_rr, sigma_tt=f.sigma_tt,
               T_rr=f.T_rr, T_tt=f.T_tt, q=f.friction_factor, amplitude=f.amplitude, shape=f.shape,
               wrinkle_phase=f.phase)
    if f.history is not None:
        out["plastic_strain"] = f.history.cumulative
    return out


def _poisson_ratio(lame):
    """nu of Lambda = 2 nu/(1 - 2 nu) (the packed parameters carry Lambda)."""
    return lame / (2.0 * (1.0 + lame))


def _ghosts(u, k, odd):
    """u with k ghost cells either side: odd (R0) or even (q) at the axis; outside linear (R0) or constant (q)."""
    lo = -u[k - 1::-1] if odd else u[k - 1::-1]
    j = np.arange(1, k + 1)
    hi = u[-1] + j * (u[-1] - u[-2]) if odd else np.full(k, u[-1])
    return np.concatenate([lo, u, hi])


def van_albada(a, b):
    """Limited slope (a^2 b + a b^2)/(a^2 + b^2) where ab > 0, else 0 (van Albada's limiter)."""
    ab = a * b
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(ab > 0, ab * (a + b) / np.where(ab > 0, a * a + b * b, 1.0), 0.0)


def muscl_advection(u, v, dr, odd):
    """v du/dr on the cells by limited second-order upwinding with the cell velocity (plain numpy).

    v_i (u_{i+1/2} - u_{i-1/2})/dr with the face values reconstructed from the upwind side of
    v_i: u_{i+1/2} = u_i + s_i/2 and u_{i-1/2} = u_{i-1} + s_{i-1}/2 for v_i >= 0 (mirrored for
    v_i < 0), s the van Albada slope of the neighbouring differences. Zero slopes give the
    first-order flux splitting of the upwind scheme.
    """
    n = u.size
    ug = _ghosts(u, 2, odd)            # ug[k + 2] = u_k
    du = np.diff(ug)                   # du[k + 2] = u_k - u_{k-1}
    slope = van_albada(du[:-1], du[1:])  # slope[k + 1] of cell k, k = -1 .. n
    k = np.arange(-1, n)               # faces k + 1/2
    left = ug[k + 2] + 0.5 * slope[k + 1]       # from cell k
    right = ug[k + 3] - 0.5 * slope[k + 2]      # from cell k + 1
    i = np.arange(n)
    up = np.where(v >= 0, left[i + 1] - left[i], right[i + 1] - right[i])
    return v * up / dr


def _memory_at(mem, labels, cols, p):
    """The history (`PlasticHistory`, looked up at the material `labels`) and the regime flags
    (`WrinkleRegime`, of the memory columns `cols`) that the rate uses; None where not needed."""
    history = regime = None
    if mem is None:
        return history, regime
    if p[_PL] == _VON_MISES:
        from chemomech.plasticity import PlasticHistory

        rows = (MEM_PLASTIC_RR, MEM_PLASTIC_TT, MEM_CUMULATIVE)
        look = [history_lookup(labels, mem[MEM_LABEL], mem[k]) for k in rows]
        history = PlasticHistory(*look, np.zeros(labels.shape, dtype=bool))
    if p[_WR] and p[_RG]:
        from chemomech.wrinkling import WrinkleRegime

        regime = WrinkleRegime(mem[MEM_WRINKLED, cols] != 0.0, mem[MEM_ZIGZAG, cols] != 0.0)
    return history, regime


def history_lookup(labels, L, values):
    """The history `values` (given at the increasing labels `L`) at `labels`, as the refresh reads it
    (plain numpy; the reference of the compiled `_history_lookup`).

    Four-point Lagrange cubic in the labels around each bracket L[k] <= label < L[k+1], clipped
    to the range of the bracket's two values widened by half the stencil's largest second
    difference (a smooth extremum between the two values keeps its third order; the overshoot at a
    kink stays bounded); linear (`numpy.interp`) in the first and last
    interval, where the four labels are not increasing, and constant beyond the ends. Linear
    interpolation at every refresh would be semi-Lagrangian transport with linear interpolation,
    whose error accumulates to first order in the spacing (see the module docstring, "History").
    """
    labels = np.asarray(labels, dtype=float)
    out = np.interp(labels, L, values)
    m = L.size
    k = np.searchsorted(L, labels, side="right") - 1
    ok = (labels > L[0]) & (labels < L[-1]) & (k >= 1) & (k <= m - 3)
    k = np.where(ok, k, 1)
    x0, x1, x2, x3 = L[k - 1], L[k], L[k + 1], L[k + 2]
    ok &= (x0 < x1) & (x1 < x2) & (x2 < x3)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = labels
        w0 = (x - x1) * (x - x2) * (x - x3) / ((x0 - x1) * (x0 - x2) * (x0 - x3))
        w1 = (x - x0) * (x - x2) * (x - x3) / ((x1 - x0) * (x1 - x2) * (x1 - x3))
        w2 = (x - x0) * (x - x1) * (x - x3) / ((x2 - x0) * (x2 - x1) * (x2 - x3))
        w3 = (x - x0) * (x - x1) * (x - x2) / ((x3 - x0) * (x3 - x1) * (x3 - x2))
        a, b, c, d = values[k - 1], values[k], values[k + 1], values[k + 2]
        cubic = w0 * a + w1 * b + w2 * c + w3 * d
    room = 0.5 * np.maximum(np.abs(a - 2.0 * b + c), np.abs(b - 2.0 * c + d))
    cubic = np.clip(cubic, np.minimum(b, c) - room, np.maximum(b, c) + room)
    return np.where(ok, cubic, out)


def relabelled(mem) -> bool:
    """True if the memory `mem` holds a relabelling (the state's first field is then the label X, not R0)."""
    return mem is not None and mem[MEM_RIM, 0] != 0.0


def rim_label(mem) -> float:
    """The label of the rim: 1 (R0 = 1) before any relabelling, X_b after (see `relabel`)."""
    return float(mem[MEM_RIM, 1]) if relabelled(mem) else 1.0


def stored_stretches(mem, labels):
    """F_rr and F_tt of the intermediate configuration that the material `labels` carry (plain numpy):
    exp of the stored logarithms looked up by `history_lookup` at the labels; ones without a relabelling."""
    labels = np.asarray(labels, dtype=float)
    if not relabelled(mem):
        return np.ones(labels.shape), np.ones(labels.shape)
    L = mem[MEM_RELABEL_X]
    return (np.exp(history_lookup(labels, L, mem[MEM_LOG_FRR])),
            np.exp(history_lookup(labels, L, mem[MEM_LOG_FTT])))


def _column_stretches(data, dr, mem):
    """Total F_rr, F_tt and the labels at every memory column (cell i: 2i, its upper face: 2i + 1), as the
    rate has them (plain numpy)."""
    R0, q = data[0], data[1]
    n = R0.size
    r = (np.arange(n) + 0.5) * dr
    R0g = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
    G = (R0g[2:] - R0g[:-2]) / (2 * dr)
    rf, R0f, Gf, _ = _face_kinematics(R0, q, dr)
    F_rr, F_tt, labels = np.empty(2 * n), np.empty(2 * n), np.empty(2 * n)
    F_rr[0::2], F_tt[0::2], labels[0::2] = 1.0 / G, r / R0, R0
    F_rr[1::2], F_tt[1::2], labels[1::2] = 1.0 / Gf, rf / R0f, R0f
    f_rr, f_tt = stored_stretches(mem, labels)
    return F_rr * f_rr, F_tt * f_tt, labels


def relabel(data, dr, mem):
    """The state and memory after relabelling the reference map to X = r at the state `data` (plain numpy).

    The total stretches factor through the configuration of now (the intermediate one): F_rr =
    (dr/dX)(dX/dR0), F_tt = (r/X)(X/R0). Each memory column (cell i at (i + 1/2) dr, its upper face
    at (i + 1) dr) stores ln F_rr, ln F_tt of the state as the rate has them (the earlier stored
    factors, looked up at the column's label, times this map's: a second relabelling composes them),
    keyed by the new label X = the column's position. The reference map becomes X = r exactly (its
    central and compact differences are 1), so the rate at the relabelled state has the stretches of
    the old one to the rounding of the lookup at its own nodes; only the phase changes, from
    d = (R0 - 1)/R0' to d = (X - X_b)/X' = r - X_b, X_b = r_b (the crossing of the old rim label).
    The von Mises history's labels (MEM_LABEL) become the columns' positions too (the history values
    stay: they belong to the material at each column); the regime flags stay. Returns (data, mem),
    new arrays; q, c and s are unchanged.
    """
    from .domain import crossing

    n = data.shape[1]
    r = (np.arange(n) + 0.5) * dr
    F_rr, F_tt, _ = _column_stretches(data, dr, mem)
    rb = crossing(r, -data[0], -rim_label(mem))
    if not np.isfinite(rb):
        raise ValueError("no rim crossing to relabel at")
    out = np.array(data, dtype=float, copy=True)
    out[0] = r
    new = np.zeros((MEMORY_ROWS, 2 * n))
    if mem is not None and mem.shape[1] == 2 * n:
        new[:] = mem
    cols = (np.arange(2 * n) + 1) * (0.5 * dr)
    new[MEM_LABEL] = cols
    new[MEM_RELABEL_X] = cols
    new[MEM_LOG_FRR] = np.log(F_rr)
    new[MEM_LOG_FTT] = np.log(F_tt)
    new[MEM_RIM] = 0.0
    new[MEM_RIM, 0] = (mem[MEM_RIM, 0] if mem is not None else 0.0) + 1.0
    new[MEM_RIM, 1] = rb
    return out, new


def relabel_due(data, dr, mem, threshold, eps):
    """True if the labels across the biofilm's edge have squeezed past `threshold` since the last relabelling.

    The measure: the smallest label slope X' (R0' before any relabelling) over the cells within
    4 eps inside the rim, relative to its value right after the last relabelling (1; X = r there).
    """
    X = data[0]
    n = X.size
    Xg = np.concatenate([[-X[0]], X, [2 * X[-1] - X[-2]]])
    G = (Xg[2:] - Xg[:-2]) / (2 * dr)
    with np.errstate(all="ignore"):
        d = (X - rim_label(mem)) / G
    band = (d <= 0.0) & (d > -4.0 * eps)
    return bool(band.any() and np.min(G[band]) < threshold)


def reference_map(data, mem):
    """R0(r) of the state: the state's first field, or after a relabelling R0 = X exp(-ln F_tt stored)(X)
    (F_tt = X/R0 of the intermediate configuration)."""
    X = data[0]
    if not relabelled(mem):
        return X
    L = mem[MEM_RELABEL_X]
    return X * np.exp(-history_lookup(X, L, mem[MEM_LOG_FTT]))


def _face_kinematics(R0, q, dr):
    """Upper faces i + 1/2 of the cells: r, R0, R0' (compact), lambda_g (the rate's face values)."""
    R0g = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
    qg = np.concatenate([[q[0]], q, [q[-1]]])
    rf = np.arange(1, R0.size + 1) * dr
    R0f = 0.5 * (R0g[1:] + R0g[:-1])[1:]
    Gf = ((R0g[1:] - R0g[:-1]) / dr)[1:]
    lamf = np.exp(0.5 * (qg[1:] + qg[:-1]))[1:]
    return rf, R0f, Gf, lamf


def update_memory_numpy(data, dr, p, mem):
    """The memory after an accepted step at state `data` (plain numpy; the reference of `update_memory`).

    Each column (cell i: 2i, its upper face i + 1/2: 2i + 1) gets the material label R0 it
    holds now, the von Mises history after the radial return at its stretches from the
    history its material carried (`mem` looked up at the label: `PlasticLaw.update`, as the
    Lagrangian solver's `update_history`), and the script closure's regime flags of the
    flat pre-stress there (`chemomech.wrinkle_regime`, as its `update_regime`).
    """
    R0, q = data[0], data[1]
    n = R0.size
    r = (np.arange(n) + 0.5) * dr
    R0g = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
    G = (R0g[2:] - R0g[:-2]) / (2 * dr)
    lam = np.exp(q)
    rf, R0f, Gf, lamf = _face_kinematics(R0, q, dr)
    a_rr = np.empty(2 * n)
    a_tt = np.empty(2 * n)
    labels = np.empty(2 * n)
    a_rr[0::2], a_tt[0::2], labels[0::2] = 1.0 / G / lam, r / R0 / lam, R0
    a_rr[1::2], a_tt[1::2], labels[1::2] = 1.0 / Gf / lamf, rf / R0f / lamf, R0f
    if relabelled(mem):
        f_rr, f_tt = stored_stretches(mem, labels)
        a_rr, a_tt = a_rr * f_rr, a_tt * f_tt
    new = np.zeros((MEMORY_ROWS, 2 * n))
    if mem is not None and mem.shape[1] == 2 * n:   # the relabelling's rows are carried as they are
        new[MEM_RELABEL_X:] = mem[MEM_RELABEL_X:]
    new[MEM_LABEL] = labels
    if p[_PL] == _VON_MISES:
        from chemomech.plasticity import von_mises_stress

        history, _ = _memory_at(mem, labels, None, p)   # `history_lookup` at the new labels
        h = von_mises_stress(a_rr, a_tt, history, p[_SY], p[_GP])[3]
        new[MEM_PLASTIC_RR], new[MEM_PLASTIC_TT], new[MEM_CUMULATIVE] = h.plastic_rr, h.plastic_tt, h.cumulative
    if p[_WR] and p[_RG]:
        from chemomech import wrinkle_regime

        m = membrane_numpy(a_rr, a_tt, p)   # its s0_rr, s0_tt: the flat pre-stress
        flags = wrinkle_regime(m["s0_rr"], m["s0_tt"], p[_SC])
        new[MEM_WRINKLED], new[MEM_ZIGZAG] = flags.wrinkled, flags.zigzag
    return new


def polar_diagnostics(data, dr, p, mem=None, upstream=None):
    """Cell fields of the state: dict with phi, v, rho, gamma, sigma_rr, sigma_tt, k_g, F_rr, F_tt, lam,
    the friction factor q, the pre-stresses s0_rr, s0_tt and the closure's amplitude, shape, wrinkle_phase
    (and plastic_strain, eps_bar_p, with von Mises).

    Plain numpy, using the `chemomech` laws (the reference for the compiled kernel). `mem`: the
    memory carried with the material (von Mises, previous-step regime; `update_memory`). The
    velocity is the rate's (with the memory's regime flags); the stresses, amplitude and shape
    reported are those of the current state's regime, as the Lagrangian solver reports them.
    `upstream`: the cell velocities the ghost-flow continuation outside the biofilm reads its
    upstream value from, frozen (a local rate, for the banded Jacobian: ``frozen`` of the
    compiled `_polar_rate`); None: the state's own.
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
    rim = 1.0
    if relabelled(mem):   # the state holds the label X: F = F(X) times the stored F of the label
        rim = rim_label(mem)
        f_rr, f_tt = stored_stretches(mem, R0)
        F_rr, F_tt = F_rr * f_rr, F_tt * f_tt
    phi = 0.5 * (1.0 - np.tanh((R0 - rim) / G / eps))
    law = _law(p)
    if p[_LG]:
        sl = (R0 - rim) / G / eps
        cg = layer_nutrient(c, sl)
        if p[_LG] == 2.0:   # the ghost's nutrient continues the colony's outer profile (no kink in q)
            inside = np.nonzero(sl < 0.0)[0]
            A = 0.0
            if inside.size:
                k = inside[np.argmin(np.abs(sl[inside] + 1.0))]
                A = (cg[k] - 1.0) / sl[k]
            cg = np.where(sl > 0.0, 1.0 + A * np.minimum(sl, 8.0), cg)
        kg = law.rate(cg)
    else:
        kg = law.rate(c)
    if p[_KIN]:
        zero = np.zeros(n)
        m = dict(gamma=np.ones(n), sigma_rr=zero, sigma_tt=zero, s0_rr=zero, s0_tt=zero, q=np.ones(n),
                 amplitude=zero, shape=zero, wrinkle_phase=zero.astype(int))
        rho = np.ones(n)
        rv_face = np.concatenate([[0.0], np.cumsum(2 * kg * r * dr)])
        v = 0.5 * (rv_face[:-1] + rv_face[1:]) / r
    else:
        cells = np.arange(n)
        hc, gc = _memory_at(mem, R0, 2 * cells, p)
        mr = membrane_numpy(F_rr / lam, F_tt / lam, p, hc, gc)   # the rate's (previous step's flags)
        m = mr if gc is None else membrane_numpy(F_rr / lam, F_tt / lam, p, hc)   # reported: current regime
        rho = lam**2 / (F_rr * F_tt)
        _, R0f, Gf, lamf = _face_kinematics(R0, q, dr)
        hf, gf = _memory_at(mem, R0f, 2 * cells + 1, p)
        g_rr, g_tt = stored_stretches(mem, R0f)
        mf = membrane_numpy(g_rr / Gf / lamf, g_tt * rf[1:] / R0f / lamf, p, hf, gf)
        phif = 0.5 * (1.0 - np.tanh((R0f - rim) / Gf / eps))
        flux = np.concatenate([[0.0], rf[1:] * phif * mf["T_rr"]])
        div = (flux[1:] - flux[:-1]) / (r * dr) - phi * mr["T_tt"] / r
        vf = div / (xi * (1.0 + phi * (mr["q"] - 1.0)) * (phi + pc))  # excess friction phi-weighted
        w = pc / (phi + pc)
        # the recursion on Python floats: the same double arithmetic as on numpy scalars, 3x faster
        # (19 against 60 us at 63 cells)
        vl, wl, rl = vf.tolist(), w.tolist(), r.tolist()
        # the ghost flow grows with its material: r v gains int 2 k_g r dr across each cell
        gl = (np.concatenate([[0.0], kg[:-1] + kg[1:]]) * np.arange(n) * dr * dr).tolist()
        ups = None if upstream is None else np.asarray(upstream, dtype=float).tolist()
        v = [0.0] * n
        prev = 0.0
        for i in range(n):
            up = prev if ups is None else ups[i - 1]
            ext = (up * rl[i - 1] + gl[i]) / rl[i] if i > 0 else 0.0
            v[i] = vl[i] + wl[i] * ext
            prev = v[i]
        v = np.array(v)
    out = dict(phi=phi, v=v, rho=rho, k_g=kg, F_rr=F_rr, F_tt=F_tt, lam=lam, r=r)
    out.update({k: m[k] for k in ("gamma", "sigma_rr", "sigma_tt", "s0_rr", "s0_tt", "q", "amplitude", "shape",
                                  "wrinkle_phase", "plastic_strain") if k in m})
    return out


def polar_rate_numpy(data, dr, p, mem=None, upstream=None, velocity=None):
    """Right-hand side d(state)/dtau, shape (4, n), plain numpy (reference implementation).

    `mem`: the memory carried with the material (`update_memory`), frozen during a step;
    `upstream`: frozen upstream velocities of the ghost flow (`polar_diagnostics`). The cell
    velocities are written to `velocity` when it is given (``vbase`` of `_polar_rate`)."""
    R0, q, c = data[0], data[1], data[2]
    dg = polar_diagnostics(data, dr, p, mem, upstream)
    if velocity is not None:
        velocity[...] = dg["v"]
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
    if p[_TR]:
        out[0] = -muscl_advection(R0, v, dr, True)
        out[1] = -muscl_advection(q, v, dr, False) + kg
    else:
        out[0] = -upwind(R0g)
        out[1] = -upwind(qg) + kg
    out[2] = p[_D] * lap - p[_Q0] * phi * rho * monod(c, p[_KU]) - p[_KAP] * (1.0 - phi) * (c - 1.0)
    out[3] = 2.0 * kg * phi * rho
    return out


@nb.njit(cache=True, error_model="numpy")
def _layer_nutrient(c, s):
    """`eulerian.model.layer_nutrient` compiled: 1 + (c - 1) R(s), R linear in the table `LAYER_TABLE`."""
    if s >= 0.0:
        return 1.0
    if s <= LAYER_S0:
        return c
    x = (s - LAYER_S0) / LAYER_DS
    k = min(int(x), LAYER_TABLE.size - 2)
    w = x - k
    return 1.0 + (c - 1.0) * ((1.0 - w) * LAYER_TABLE[k] + w * LAYER_TABLE[k + 1])


@nb.njit(cache=True, error_model="numpy")
def _growth_rate(c, p):
    """chemomech's growth law k_g(c) (`chemomech.kernels.growth_rate_k`) with packed coefficients."""
    return growth_rate_k(c, p[_K], p[_KR], p[_G], p[_PREF], p[_UNI] != 0.0)


@nb.njit(cache=True, error_model="numpy")
def _history_lookup(mem, label, k):
    """The von Mises history (E^p_rr, E^p_tt, eps_bar_p) that the material label R0 = `label` carries.

    `history_lookup` compiled: the four-point Lagrange cubic in the labels of the last update
    (``mem[MEM_LABEL]``, increasing) around the bracket L[k] <= label < L[k+1], clipped as there,
    linear in the end intervals (or where the four labels do not increase), constant beyond the
    first and the last label. The bracket is searched from column `k` (the asking position's own
    column, where the label was at the update).
    """
    k, w0, w1, w2, w3 = _lookup_weights(mem[MEM_LABEL], label, k)
    return (_cubic_value(mem[MEM_PLASTIC_RR], k, w0, w1, w2, w3),
            _cubic_value(mem[MEM_PLASTIC_TT], k, w0, w1, w2, w3),
            _cubic_value(mem[MEM_CUMULATIVE], k, w0, w1, w2, w3))


@nb.njit(cache=True, error_model="numpy")
def _stored_stretches(mem, label, k):
    """F_rr, F_tt of the intermediate configuration that the label X = `label` carries (after a
    relabelling): exp of the stored logarithms, looked up as the history is (`_history_lookup`) in
    the labels ``mem[MEM_RELABEL_X]``, searched from column `k`."""
    k, w0, w1, w2, w3 = _lookup_weights(mem[MEM_RELABEL_X], label, k)
    return (np.exp(_cubic_value(mem[MEM_LOG_FRR], k, w0, w1, w2, w3)),
            np.exp(_cubic_value(mem[MEM_LOG_FTT], k, w0, w1, w2, w3)))


@nb.njit(cache=True, error_model="numpy")
def _lookup_weights(L, label, k):
    """Bracket and weights of `history_lookup` for `label` in the increasing labels `L`, searched from `k`:
    (k, w0, w1, w2, w3) of the values at k - 1 ... k + 2 (w0 = w3 = 0: linear, or constant at the ends)."""
    m = L.size
    w0 = w1 = w2 = w3 = 0.0
    if label <= L[0]:
        k, w1 = 0, 1.0
    elif label >= L[m - 1]:
        k, w2 = m - 2, 1.0
    else:
        k = min(max(k, 0), m - 2)
        while k > 0 and L[k] > label:
            k -= 1
        while k < m - 2 and L[k + 1] <= label:
            k += 1
        if k >= 1 and k <= m - 3 and L[k - 1] < L[k] < L[k + 1] < L[k + 2]:
            x0, x1, x2, x3 = L[k - 1], L[k], L[k + 1], L[k + 2]
            w0 = (label - x1) * (label - x2) * (label - x3) / ((x0 - x1) * (x0 - x2) * (x0 - x3))
            w1 = (label - x0) * (label - x2) * (label - x3) / ((x1 - x0) * (x1 - x2) * (x1 - x3))
            w2 = (label - x0) * (label - x1) * (label - x3) / ((x2 - x0) * (x2 - x1) * (x2 - x3))
            w3 = (label - x0) * (label - x1) * (label - x2) / ((x3 - x0) * (x3 - x1) * (x3 - x2))
        else:
            d = L[k + 1] - L[k]
            w2 = (label - L[k]) / d if d > 0.0 else 0.0
            w1 = 1.0 - w2
    return k, w0, w1, w2, w3


@nb.njit(cache=True, error_model="numpy")
def _cubic_value(u, k, w0, w1, w2, w3):
    """w0 u[k-1] + w1 u[k] + w2 u[k+1] + w3 u[k+2], clipped as `history_lookup` (the outer terms only
    where their weights are non-zero: linear weights never leave the bracket)."""
    b, c = u[k], u[k + 1]
    if w0 == 0.0 and w3 == 0.0:
        return w1 * b + w2 * c
    a, d = u[k - 1], u[k + 2]
    val = w0 * a + w1 * b + w2 * c + w3 * d
    room = 0.5 * max(abs(a - 2.0 * b + c), abs(b - 2.0 * c + d))
    return min(max(val, min(b, c) - room), max(b, c) + room)


@nb.njit(cache=True, error_model="numpy")
def _membrane(Fe_rr, Fe_tt, p, mem, col, label):
    """gamma, T_rr = gamma sigma_rr, T_tt = gamma sigma_tt (relaxed if wrinkled) and the friction factor q.

    `chemomech.kernels.film_stress_k` with the law and closure of the packed flags (see
    `eulerian.model.PACK`); the script closure's regime on the current state, or with
    ``regime`` = 1 the previous step's flags of memory column `col`. Von Mises:
    `chemomech.kernels.von_mises_stress_k` from the history that the material `label` carries.
    """
    closure = CLOSURE_SI if p[_CL] != 0.0 else CLOSURE_SCRIPT
    wrinkled = zigzag = True   # the current-state closure
    if p[_RG] != 0.0:
        wrinkled = mem[MEM_WRINKLED, col] != 0.0
        zigzag = mem[MEM_ZIGZAG, col] != 0.0
    prr = ptt = cum = 0.0
    if p[_PL] == _VON_MISES:
        prr, ptt, cum = _history_lookup(mem, label, col)
    f = film_law_k(Fe_rr, Fe_tt, law_of_k(p[_PL], p[_CMP] != 0.0), p[_LAME], p[_SY], p[_HN], p[_GP], p[_SC], p[_B],
                   closure, prr, ptt, cum, wrinkled, zigzag)
    return f[0], f[1], f[2], f[5]


@nb.njit(cache=True, error_model="numpy")
def _limited_slope(a, b):
    """van Albada limited slope of the one-sided differences a, b: (a^2 b + a b^2)/(a^2 + b^2), 0 if ab <= 0."""
    ab = a * b
    if ab <= 0.0:
        return 0.0
    return ab * (a + b) / (a * a + b * b)


@nb.njit(cache=True, error_model="numpy")
def _ghost(u, i, n, odd):
    """u_i with the ghost cells: odd (R0) or even (q) at the axis; outside, linear (R0) or constant (q)."""
    if i < 0:
        return -u[-i - 1] if odd else u[-i - 1]
    if i >= n:
        k = i - n + 1
        if odd:
            return u[n - 1] + k * (u[n - 1] - u[n - 2])
        return u[n - 1]
    return u[i]


@nb.njit(cache=True, error_model="numpy")
def _face_value(u, i, n, odd, vf):
    """MUSCL value of u on the face i + 1/2 from the upwind side of the face velocity vf."""
    if vf >= 0.0:
        um, u0, up = _ghost(u, i - 1, n, odd), _ghost(u, i, n, odd), _ghost(u, i + 1, n, odd)
        return u0 + 0.5 * _limited_slope(u0 - um, up - u0)
    u0, up, upp = _ghost(u, i, n, odd), _ghost(u, i + 1, n, odd), _ghost(u, i + 2, n, odd)
    return up - 0.5 * _limited_slope(up - u0, upp - up)


@nb.njit(cache=True, error_model="numpy")
def polar_rate_numba(data, dr, p, out, mem):
    """Compiled right-hand side; same discretisation as `polar_rate_numpy` (writes `out`).

    `mem`: the memory carried with the material (`update_memory`; `no_memory()` when the
    physics needs none)."""
    vbase = np.empty(data.shape[1])
    return _polar_rate(data, dr, p, out, vbase, vbase.size < 0, mem)


@nb.njit(cache=True, error_model="numpy")
def _polar_rate(data, dr, p, out, vbase, frozen, mem):
    """`polar_rate_numba` with the cell velocities written to `vbase`; ``frozen``: the ghost-flow
    continuation outside the biofilm reads its upstream velocity from `vbase` instead (a local
    rate, for the banded Jacobian). Callers pass ``frozen`` as a run-time value (not a literal
    True/False), so that numba compiles one specialisation for both uses."""
    n = data.shape[1]
    R0, q, c = data[0], data[1], data[2]
    eps, xi, pc, kin = p[_EPS], p[_XI], p[_PC], p[_KIN] != 0.0
    muscl = p[_TR] != 0.0
    relab = mem[MEM_RIM, 0] != 0.0   # the state holds the label X (see `relabel`)
    rim = mem[MEM_RIM, 1] if relab else 1.0
    v = np.empty(n)
    phi = np.empty(n)
    rho = np.empty(n)
    kg = np.empty(n)   # k_g(c) per cell, evaluated once: the velocity's ghost flow and q's rate read it
    layer = p[_LG] != 0.0
    smooth = p[_LG] == 2.0
    A, best = 0.0, np.inf
    for i in range(n):
        if layer:   # the nutrient's outer value in the diffuse layer (`eulerian.model.layer_nutrient`)
            Rm = R0[i - 1] if i > 0 else -R0[0]
            Rp = R0[i + 1] if i < n - 1 else 2 * R0[n - 1] - R0[n - 2]
            si = (R0[i] - rim) / ((Rp - Rm) / (2 * dr)) / eps
            cgi = _layer_nutrient(c[i], si)
            kg[i] = _growth_rate(cgi, p)
            if smooth:
                rho[i] = si   # scratch: the cells' s (rho is written below)
                if si < 0.0 and abs(si + 1.0) < best:
                    best, A = abs(si + 1.0), (cgi - 1.0) / si
        else:
            kg[i] = _growth_rate(c[i], p)
    if smooth:   # the ghost's nutrient continues the colony's outer profile (no kink in q)
        for i in range(n):
            if rho[i] > 0.0:
                kg[i] = _growth_rate(1.0 + A * min(rho[i], 8.0), p)
    flux_lo = 0.0  # r phi T_rr on the axis face
    rv_lo = 0.0    # kinematic mode: r v on the lower face
    prev = 0.0
    for i in range(n):
        r = (i + 0.5) * dr
        Rm = R0[i - 1] if i > 0 else -R0[0]
        Rp = R0[i + 1] if i < n - 1 else 2 * R0[n - 1] - R0[n - 2]
        G = (Rp - Rm) / (2 * dr)
        lam = np.exp(q[i])
        ph = 0.5 * (1.0 - np.tanh((R0[i] - rim) / G / eps))
        phi[i] = ph
        if kin:
            rho[i] = 1.0
            rv_hi = rv_lo + 2.0 * kg[i] * r * dr
            v[i] = 0.5 * (rv_lo + rv_hi) / r
            rv_lo = rv_hi
            continue
        Fe_rr, Fe_tt = 1.0 / G / lam, r / R0[i] / lam
        if relab:
            f_rr, f_tt = _stored_stretches(mem, R0[i], 2 * i)
            Fe_rr, Fe_tt = f_rr / G / lam, f_tt * r / R0[i] / lam
        rho[i] = 1.0 / (Fe_rr * Fe_tt)
        _, _, Ttt, qf = _membrane(Fe_rr, Fe_tt, p, mem, 2 * i, R0[i])
        # upper face
        rf = (i + 1) * dr
        R0f = 0.5 * (R0[i] + Rp)
        Gf = (Rp - R0[i]) / dr
        qhi = q[i + 1] if i < n - 1 else q[n - 1]
        lamf = np.exp(0.5 * (q[i] + qhi))
        g_rr, g_tt = _stored_stretches(mem, R0f, 2 * i + 1) if relab else (1.0, 1.0)
        _, Trr_f, _, _ = _membrane(g_rr / Gf / lamf, g_tt * rf / R0f / lamf, p, mem, 2 * i + 1, R0f)
        phf = 0.5 * (1.0 - np.tanh((R0f - rim) / Gf / eps))
        flux_hi = rf * phf * Trr_f
        div = (flux_hi - flux_lo) / (r * dr) - ph * Ttt / r
        flux_lo = flux_hi
        up = vbase[i - 1] if frozen else prev
        # the ghost flow grows with its material: r v gains int 2 k_g r dr across the cell
        ext = (up * ((i - 1 + 0.5) * dr) + (kg[i - 1] + kg[i]) * i * dr * dr) / r if i > 0 else 0.0
        # the wrinkles' excess friction q - 1 weighted by phi (see the module docstring)
        v[i] = div / (xi * (1.0 + ph * (qf - 1.0)) * (ph + pc)) + pc / (ph + pc) * ext
        prev = v[i]
    if not frozen:
        for i in range(n):
            vbase[i] = v[i]
    if muscl:
        # limited second-order upwinding with the cell velocity (see `muscl_advection`); the parity
        # flags are run-time values (one compiled `_face_value`, not one per literal)
        odd, even = n > 0, n < 0
        for i in range(n):
            vi = v[i]
            out[0, i] = -vi * (_face_value(R0, i, n, odd, vi) - _face_value(R0, i - 1, n, odd, vi)) / dr
            out[1, i] = -vi * (_face_value(q, i, n, even, vi) - _face_value(q, i - 1, n, even, vi)) / dr
    for i in range(n):
        r = (i + 0.5) * dr
        cm = c[i - 1] if i > 0 else c[0]
        cp = c[i + 1] if i < n - 1 else 2.0 - c[n - 1]
        if muscl:
            out[1, i] += kg[i]
        else:
            vp, vm = max(v[i], 0.0), min(v[i], 0.0)
            Rm = R0[i - 1] if i > 0 else -R0[0]
            Rp = R0[i + 1] if i < n - 1 else 2 * R0[n - 1] - R0[n - 2]
            qm = q[i - 1] if i > 0 else q[0]
            qp = q[i + 1] if i < n - 1 else q[n - 1]
            out[0, i] = -(vp * (R0[i] - Rm) + vm * (Rp - R0[i])) / dr
            out[1, i] = -(vp * (q[i] - qm) + vm * (qp - q[i])) / dr + kg[i]
        lap = ((i + 1) * (cp - c[i]) - i * (c[i] - cm)) * dr / (r * dr * dr)
        out[2, i] = (p[_D] * lap - p[_Q0] * phi[i] * rho[i] * monod_k(c[i], p[_KU])
                     - p[_KAP] * (1.0 - phi[i]) * (c[i] - 1.0))
        out[3, i] = 2.0 * kg[i] * phi[i] * rho[i]
    return out


# ------------------------------------------------------------------ memory carried with the material
def no_memory():
    """The memory argument of the compiled rates when the physics needs none (never read)."""
    return np.zeros((MEMORY_ROWS, 1))


@nb.njit(cache=True, error_model="numpy")
def update_memory(data, dr, p, mem, new):
    """Compiled `update_memory_numpy`: the memory after an accepted step at `data` (writes and returns `new`).

    Columns 2i (cell i) and 2i + 1 (its upper face) with the stretches the rate uses there;
    `new` has shape (MEMORY_ROWS, 2n) and must not be `mem` (the history is read from `mem`
    at the new labels).
    """
    n = data.shape[1]
    R0, q = data[0], data[1]
    law = law_of_k(p[_PL], p[_CMP] != 0.0)
    vm = p[_PL] == _VON_MISES
    lagged = p[_WR] != 0.0 and p[_RG] != 0.0
    relab = mem[MEM_RIM, 0] != 0.0
    for col in range(2 * n):
        i = col // 2
        Rp = R0[i + 1] if i < n - 1 else 2 * R0[n - 1] - R0[n - 2]
        if col % 2 == 1:   # the face i + 1/2 (compact difference, mean lambda_g)
            label = 0.5 * (R0[i] + Rp)
            qhi = q[i + 1] if i < n - 1 else q[n - 1]
            lam = np.exp(0.5 * (q[i] + qhi))
            a_rr = 1.0 / ((Rp - R0[i]) / dr) / lam
            a_tt = (i + 1) * dr / label / lam
        else:              # the cell i (central difference)
            label = R0[i]
            Rm = R0[i - 1] if i > 0 else -R0[0]
            lam = np.exp(q[i])
            a_rr = 1.0 / ((Rp - Rm) / (2 * dr)) / lam
            a_tt = (i + 0.5) * dr / label / lam
        for row in range(MEM_RELABEL_X, MEMORY_ROWS):   # the relabelling's rows, carried as they are
            new[row, col] = mem[row, col]
        if relab:
            f_rr, f_tt = _stored_stretches(mem, label, col)
            a_rr, a_tt = a_rr * f_rr, a_tt * f_tt
        new[MEM_LABEL, col] = label
        new[MEM_PLASTIC_RR, col] = new[MEM_PLASTIC_TT, col] = new[MEM_CUMULATIVE, col] = 0.0
        new[MEM_WRINKLED, col] = new[MEM_ZIGZAG, col] = 0.0
        if not (vm or lagged):
            continue
        prr = ptt = cum = 0.0
        if vm:
            prr, ptt, cum = _history_lookup(mem, label, col)
        # the film law's pre-stress: the von Mises return, and the flat pre-stress of the regime flags
        _, s0rr, s0tt, prr, ptt, cum, _ = film_prestress_k(a_rr, a_tt, law, p[_LAME], p[_SY], p[_HN], p[_GP],
                                                           prr, ptt, cum)
        if vm:
            new[MEM_PLASTIC_RR, col], new[MEM_PLASTIC_TT, col], new[MEM_CUMULATIVE, col] = prr, ptt, cum
        if lagged:
            wr, zz = wrinkle_regime_k(s0rr, s0tt, p[_SC])
            new[MEM_WRINKLED, col] = 1.0 if wr else 0.0
            new[MEM_ZIGZAG, col] = 1.0 if zz else 0.0
    return new


def initial_memory(data, dr, p):
    """The memory at the initial state: zero history, and the regime flags of the initial state
    (as the Lagrangian solver's `update_regime` at tau = 0)."""
    n = data.shape[1]
    return update_memory(np.ascontiguousarray(data), dr, p, np.zeros((MEMORY_ROWS, 2 * n)),
                         np.zeros((MEMORY_ROWS, 2 * n)))


def initial_memory_numpy(data, dr, p):
    """`initial_memory` by the numpy reference (`update_memory_numpy` from a zero memory)."""
    return update_memory_numpy(data, dr, p, np.zeros((MEMORY_ROWS, 2 * data.shape[1])))


# ------------------------------------------------------------------ interleaved form for the stiff driver
def interleaved_rate(y, dr, p, data, work, out, mem):
    """Rate of the interleaved state y = (R0_0 - 1, q_0, c_0, R0_1 - 1, ...; s_0 ... s_{n-1}) (see `interleave`).

    `data` and `work` are (4, n) scratch arrays, `mem` the memory carried with the material
    (`update_memory`, or `no_memory()`); writes and returns `out` (shape of y). A Python call of
    the compiled `_interleaved_rate` (the specialisation `interleaved_jacobian` uses too), not a
    compiled wrapper of its own: one compilation fewer on a cold start.
    """
    return _interleaved_rate(y, float(dr), p, data, work, out, np.empty(data.shape[1]), False, mem)


@nb.njit(cache=True, error_model="numpy")
def _interleaved_rate(y, dr, p, data, work, out, vbase, frozen, mem):
    n = data.shape[1]
    rim = mem[MEM_RIM, 1] if mem[MEM_RIM, 0] != 0.0 else 1.0
    for i in range(n):
        data[0, i] = y[3 * i] + rim   # the interleaved state holds R0 - 1, or X - X_b (see `interleave`)
        data[1, i] = y[3 * i + 1]
        data[2, i] = y[3 * i + 2]
        data[3, i] = y[3 * n + i]
    _polar_rate(data, dr, p, work, vbase, frozen, mem)
    for i in range(n):
        out[3 * i] = work[0, i]
        out[3 * i + 1] = work[1, i]
        out[3 * i + 2] = work[2, i]
        out[3 * n + i] = work[3, i]
    for k in range(out.size):
        if not np.isfinite(out[k]):
            out[k] = 1e20  # outside the admissible states: the step fails the error test (see pde_classes)
    return out


@nb.njit(cache=True, error_model="numpy")
def interleaved_jacobian(y, dr, p, band, data, work, f0, f1, yp, jac, mem):
    """Banded finite-difference Jacobian of `interleaved_rate` in LAPACK band storage, one compiled call.

    ``jac[band + i - j, j] = d rate_i / d y_j`` for |i - j| <= band (shape (2 band + 1, y.size)),
    by Curtis-Powell-Reid grouping: the columns j = k mod (2 band + 1) are perturbed together
    (2 band + 1 rate evaluations). Two couplings reach beyond the band and are dropped, each
    without polluting the band (the grouping would add them to the in-band entries otherwise):
    the ghost-flow continuation of v outside the biofilm, a recursion v_i += w_i v_{i-1} r_{i-1}/r_i
    (w = phi_cut/(phi + phi_cut), negligible inside), whose upstream velocity is frozen at the
    unperturbed state during the differencing; and the rows of the cumulative source s (stored
    after the 3n transported unknowns, which nothing depends on), set to zero. The Newton
    iteration of the implicit integrator converges with that approximate Jacobian. `mem` (the
    memory carried with the material) is frozen, as during a step.
    """
    N = y.size
    n = data.shape[1]
    m = 2 * band + 1
    vbase = np.empty(n)
    _interleaved_rate(y, dr, p, data, work, f0, vbase, N < 0, mem)
    for k in range(N):
        yp[k] = y[k]
    for j in range(jac.shape[1]):
        for b in range(jac.shape[0]):
            jac[b, j] = 0.0
    for color in range(m):
        for j in range(color, N, m):
            h = 1.5e-8 * max(abs(y[j]), 1e-3)
            yp[j] = y[j] + h
        _interleaved_rate(yp, dr, p, data, work, f1, vbase, N >= 0, mem)
        for j in range(color, N, m):
            h = yp[j] - y[j]
            lo = max(0, j - band)
            hi = min(3 * n, j + band + 1)
            for i in range(lo, hi):
                jac[band + i - j, j] = (f1[i] - f0[i]) / h
            yp[j] = y[j]
    return jac


def interleaved_rate_numpy(y, dr, p, mem=None, upstream=None, velocity=None):
    """`interleaved_rate` by the numpy reference (`polar_rate_numpy`), non-finite entries set to 1e20 as
    there; `upstream` and `velocity` as in `polar_rate_numpy`."""
    n = y.size // 4
    out = interleave(polar_rate_numpy(deinterleave(y, n, offset=rim_label(mem)), dr, p, mem, upstream, velocity),
                     rate=True)
    return np.where(np.isfinite(out), out, 1e20)


def interleaved_jacobian_numpy(y, dr, p, band, mem=None):
    """`interleaved_jacobian` by the numpy reference: the same grouped differences, increments, frozen
    ghost flow and dropped rows of s (LAPACK band storage, shape (2 band + 1, y.size)).

    2 band + 2 calls of `interleaved_rate_numpy`, 17 ms at 100 cells with MUSCL (2-core VM): for runs
    too short to repay numba's compile of the polar kernel (the quick figures').
    """
    N = y.size
    n = N // 4
    m = 2 * band + 1
    vbase = np.empty(n)
    f0 = interleaved_rate_numpy(y, dr, p, mem, velocity=vbase)
    jac = np.zeros((m, N))
    h_all = 1.5e-8 * np.maximum(np.abs(y), 1e-3)
    for color in range(m):
        cols = np.arange(color, N, m)
        yp = y.copy()
        yp[cols] = y[cols] + h_all[cols]
        f1 = interleaved_rate_numpy(yp, dr, p, mem, upstream=vbase)
        h = yp[cols] - y[cols]
        for d in range(-band, band + 1):   # row i = j + d of column j, stored at jac[band + d, j]
            rows = cols + d
            ok = (rows >= 0) & (rows < 3 * n)
            jac[band + d, cols[ok]] = (f1[rows[ok]] - f0[rows[ok]]) / h[ok]
    return jac


def interleave(data, *, rate=False, offset=1.0):
    """(4, n) field-major state -> the interleaved vector of `interleaved_rate`.

    The interleaved state holds the label's offset R0 - 1 in place of R0 (``rate=True``: a rate,
    passed as it is). LSODA's error weights rtol |y| + atol then scale with the distance to the rim
    in labels, where the labels squeeze: the rim grows at the full rate, so the label difference
    across a cell there falls like e^(-2 tau) (7e-7 at tau = 8, dr = 0.03), and with R0 itself as the
    unknown the relative tolerance (1e-5 of R0 ~ 1) allowed errors of many cells' label difference
    (the polar run lost 0.5 % of r_b by tau = 8 and LSODA stopped at tau = 8.7). The finite-difference
    increments of `interleaved_jacobian` (1.5e-8 |y|) scale the same way. After a relabelling
    (`relabel`) the state holds X - X_b, the offset to the rim's label: ``offset`` = X_b (`rim_label`).
    """
    n = data.shape[1]
    y = np.empty(4 * n)
    y[: 3 * n] = data[:3].T.ravel()
    if not rate:
        y[0: 3 * n: 3] -= offset
    y[3 * n:] = data[3]
    return y


def deinterleave(y, n, *, rate=False, offset=1.0):
    """Inverse of `interleave`: the (4, n) field-major state (``rate=True``: a rate)."""
    data = np.empty((4, n))
    data[:3] = y[: 3 * n].reshape(n, 3).T
    if not rate:
        data[0] += offset
    data[3] = y[3 * n:]
    return data


#: half-width of the Jacobian band of the interleaved state per transport scheme: the R0 and q rows
#: reach the R0 and q of 1 (upwind) or 2 (MUSCL: the reconstruction's upwind-side slope) cells either
#: side, v_i and the c row (phi, rho) the R0 of one cell either side (offset -5 from c_i to R0_{i-1})
JACOBIAN_BAND = {"upwind": 5, "muscl": 7}
