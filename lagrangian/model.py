r"""Semi-discrete flat model with force balance (docs/model.md section 4), P1 finite elements in R0.

State per node i (interleaved, so the Jacobian is banded): ``y[3i] = r_i``,
``y[3i+1] = lambda_g,i``, ``y[3i+2] = c_i``; r_0 = 0 and c_{N-1} = 1 are held.

Force balance (weak form with hat functions w_i, one-point quadrature at the
element midpoints M_e, where F_rr = (r_{e+1} - r_e)/h_e, F_tt = r(M_e)/M_e and
lambda_g is interpolated):

.. math::

    \sum_e \xi q_e J_e \int_e w_i R_0\,dR_0\; v_i
      = -\sum_e \Big[S_{rr,e} M_e h_e w_i' + S_{\theta\theta,e}\,h_e w_i(M_e)\Big],

i.e. a lumped (diagonal) friction mass, so the quasi-static velocity
v = dr/dtau is eliminated explicitly; the free edge S_rr(1) = 0 is natural.
Nutrient (same weak form, lumped mass, central advection):

.. math::

    \int J R_0 \partial_\tau c\,w - \int r\,c'\,v\,w
      = -\int \frac{D r}{F_{rr}} c' w' - \int Q_0\phi(c)\lambda_g^2 R_0 w .

Growth: d lambda_g,i/dtau = k_g(c_i) lambda_g,i.

The element stresses and their derivatives are the film law's, `chemomech.film.FilmLaw.piola`
and `FilmLaw.piola_derivatives` (dS/dF, dS/dlambda_g from `chemomech.piola_stress_derivatives`;
with wrinkling, the chain rule through `chemomech.plane_stress_derivatives` and
`chemomech.wrinkle_closure_derivatives` for the relaxed stresses and q). The Jacobian is
complete: friction-mass derivative (with dq/dF), the stiff advective coupling c <- v(r, lambda)
(chain rule), and the dependence of the diffusion, advection, mass and uptake coefficients on r
and lambda. It is banded with kl = 8, ku = 5 in the interleaved layout
(checked against finite differences in the tests).

Wrinkling (finite sigma_c; docs/model.md section 9): at each midpoint the flat
pre-stress s0 = `chemomech.plane_stress` goes through `chemomech.wrinkle_closure`
(``params.closure``: 'script' or 'si'), S_rr = gamma sigma_rr F_tt and
S_tt = gamma sigma_tt F_rr use the relaxed stresses, and the friction mass gets the
closure's q (the script's q = 1 + A~^2/(2 gamma^2) with gamma the vertical stretch of
the pre-stressed film). Flat elements keep `chemomech.piola_stress`, so a run is
bitwise the flat run until the first element wrinkles. The script closure's regime
tests are taken on the current state (``params.wrinkle_regime='current'``, default) or, as
in the published script, on the previous accepted step (``'previous'``: per-element
flags frozen during a step, updated by `update_regime` after it).

Elasto-plastic laws (``params.plasticity``; docs/model.md section 10): the element stresses,
their derivatives and the free-edge root come from `chemomech.PlasticLaw`. Deformation
theory is history-free. Von Mises carries its history (E^p_rr, E^p_tt, eps_bar_p) per
element midpoint, the quadrature point of the stresses: it is frozen during a step (both
TR-BDF2 stages return from the history of the last accepted step), and `update_history`
applies the radial return at the accepted state after the step (the same pattern as the
previous-step wrinkle regime). The stress at the accepted state is unchanged by the update
(the return ends on the surface), so only the Jacobian is refreshed, and only when the set of
yielding elements changes. This is backward-Euler integration of the flow rule with the
step of the integrator: exact for proportional loading, first order in dtau where the
loading path turns (measured in tests/test_lagrangian_plasticity.py). Nodal output stresses
return from the element history interpolated linearly to the nodes (constant beyond the end
midpoints).
"""

from __future__ import annotations

import numpy as np

from chemomech import anisotropy, monod, monod_derivative
from chemomech.codes import REGIMES
from chemomech.film import FilmLaw

from .remesh import distance_from_rim, remap

__all__ = ["ForceBalanceModel", "BandBuilder", "nutrient_rate", "add_nutrient_jacobian", "REGIMES"]

#: Where the script closure takes its regime tests: the current state, or the previous accepted step
#: (`chemomech.codes.REGIMES`).


class BandBuilder:
    """Banded matrix in LAPACK storage, ab[kl + ku + i - j, j] = A[i, j], filled by `add`.

    Each `add` call must not repeat a (row, col) pair (fancy-index accumulation);
    repeated calls accumulate. Measured faster here than one bincount over all triples.
    """

    def __init__(self, n, kl, ku):
        self.kl, self.ku = kl, ku
        self.ab = np.zeros((2 * kl + ku + 1, n))

    def add(self, rows, cols, vals):
        self.ab[self.kl + self.ku + rows - cols, cols] += vals

    def array(self):
        return self.ab


def nutrient_rate(c, K, adv, cmass, upt, half_rate):
    """dc_i/dtau of the lumped P1 nutrient equation (0 at the rim node, where c = 1 is held).

    K_e = D r(M_e)/(F_rr h_e) (diffusion), adv_e = r(M_e) v(M_e)/2 (advection, split
    equally between the element's nodes), cmass_i = sum_e J_e int phi_i R0, upt_i the
    uptake weight Q_0 int lambda_g^2 phi_i R0 (lumped).
    """
    dc = c[1:] - c[:-1]
    rate = -upt * monod(c, half_rate)
    rate[:-1] += (K + adv) * dc
    rate[1:] += (adv - K) * dc
    rate /= cmass
    rate[-1] = 0.0
    return rate


def add_nutrient_jacobian(add, ab, c, K, adv, cmass, upt, half_rate, nvar, off):
    """Add d(nutrient_rate)/dc (tridiagonal in c) into the banded Jacobian ``ab``."""
    N = c.size
    e = np.arange(N - 1)
    idx = np.arange(N)
    ic = np.zeros(N)
    ic[:-1] = 1.0 / cmass[:-1]
    ce, ce1 = nvar * e + off, nvar * (e + 1) + off
    # row e: (K + adv)(c_{e+1} - c_e); row e+1: (-K + adv)(c_{e+1} - c_e)
    add(ab, ce, ce, -(K + adv) * ic[e])
    add(ab, ce, ce1, (K + adv) * ic[e])
    add(ab, ce1, ce, (K - adv) * ic[e + 1])
    add(ab, ce1, ce1, -(K - adv) * ic[e + 1])
    add(ab, nvar * idx + off, nvar * idx + off, -upt * monod_derivative(c, half_rate) * ic)


class ForceBalanceModel:
    """Right-hand side, banded Jacobian and derived fields of the flat model."""

    nvar = 3
    kl, ku = 8, 5

    def __init__(self, mesh, params, growth_law, *, wrinkle_regime=None):
        if wrinkle_regime is not None:   # the keyword replaces the parameters' (validated there)
            params = params.replace(wrinkle_regime=wrinkle_regime)
        wrinkle_regime = params.wrinkle_regime
        self.mesh, self.p, self.law = mesh, params, growth_law
        self.closure = params.closure
        self.film = FilmLaw.of(params)      # the film law (chemomech.film): stresses and their derivatives
        self.plastic = self.film.plastic    # None: elastic
        self.history = None if self.plastic is None else self.plastic.initial_history(mesh.n - 1)
        self.lagged = params.wrinkling and wrinkle_regime == "previous"
        self.regime = None  # per-element WrinkleRegime flags, frozen during a step (lagged mode)
        self.N = mesh.n
        self.nu = params.poisson_ratio
        self.D = params.diffusivity
        self.Q0 = params.uptake_rate
        self.xi = params.friction
        self.sigma_c = params.critical_stress
        self.b = params.wrinkle_shape
        n = 3 * self.N
        self.n = n
        self._ab_shape = (2 * self.kl + self.ku + 1, n)
        self.held = np.array([0, self.n - 1])  # unknowns fixed by Dirichlet data
        #: None: the reduced 2D nutrient (the c unknowns). Else an external nutrient, a frozen surface
        #: concentration c_s(r) with ``source(r)`` and ``source.slope(r)`` (`chemomech.coupling.SurfaceField`):
        #: growth k_g(c_s(r_i)) at each node's current position, and the c unknowns are idle (rate 0).
        self.source = None

    def initial_state(self):
        y = np.zeros(self.n)
        y[0::3] = self.mesh.nodes
        y[1::3] = 1.0
        y[2::3] = 1.0
        return y

    def split(self, y):
        return y[0::3], y[1::3], y[2::3]

    # ---------------------------------------------------------------- stresses
    def element_kinematics(self, r, lam):
        m = self.mesh
        Frr = np.diff(r) / m.h
        Ftt = 0.5 * (r[:-1] + r[1:]) / m.mid
        lm = 0.5 * (lam[:-1] + lam[1:])
        return Frr, Ftt, lm

    def element_stress(self, Frr, Ftt, lm, *, current=False):
        """Piola stresses S_rr, S_tt and friction factor q at element midpoints (relaxed if wrinkled).

        `chemomech.film.FilmLaw.piola`: flat elements use `chemomech.piola_stress` whether or not
        wrinkling is on, so a wrinkling run is bitwise the flat run until the first element
        wrinkles. The closure's regime is the frozen one (`update_regime`) unless ``current`` is True.
        """
        return self.film.piola(Frr, Ftt, lm, self.history, None if current else self.regime)[:3]

    def _stress(self, Frr, Ftt, lm, regime):
        """(S_rr, S_tt, q, closed): `element_stress` under the closure's ``regime`` flags, and the film law's
        `chemomech.film.FilmStress` ``closed`` at the midpoints (None for the flat and plastic films)."""
        return self.film.piola(Frr, Ftt, lm, self.history, regime)

    def _closure(self, Frr, Ftt, lm, regime=None):
        """(gamma, s0_rr, s0_tt, closed): the film law at the midpoints' elastic stretches (`FilmLaw.stress`)."""
        closed = self.film.stress(Frr / lm, Ftt / lm, regime=regime)
        return closed.gamma, closed.s0_rr, closed.s0_tt, closed

    def stress_and_derivatives(self, Frr, Ftt, lm):
        """(S_rr, S_tt, q, derivatives): `element_stress` (frozen regime) and d(S_rr, S_tt, q)/d(F_rr,
        F_tt, lambda_g) at the midpoints (`chemomech.film.FilmLaw.piola_derivatives`: analytic, chain
        rule through the closure, evaluated once: the Jacobian needs both)."""
        return self.film.piola_derivatives(Frr, Ftt, lm, self.history, self.regime)

    def update_history(self, y) -> bool:
        """Von Mises: radial return at the accepted state y, which becomes the frozen history.

        Returns True when the set of yielding elements changed (the integrator then refreshes
        the Jacobian, whose tangent is elastic or plastic per element); False otherwise and for
        history-free laws. The stress at y itself is the same before and after the update.
        """
        if self.history is None:
            return False
        r, lam, _ = self.split(y)
        Frr, Ftt, lm = self.element_kinematics(r, lam)
        new = self.film.pre_stress(Frr / lm, Ftt / lm, self.history)[3]
        changed = not np.array_equal(new.yielding, self.history.yielding)
        self.history = new
        return changed

    def after_step(self, y) -> bool:
        """Everything frozen during a step and refreshed after it (regime flags, plastic history)."""
        return bool(self.update_regime(y)) | bool(self.update_history(y))

    @property
    def has_step_state(self) -> bool:
        """True if `after_step` must be called after each accepted step."""
        return self.lagged or self.history is not None

    def update_regime(self, y) -> bool:
        """Freeze the script closure's regime flags at state y (previous-step regime only).

        Returns True when a flag changed, i.e. the right-hand side changed: the
        integrator then re-evaluates f(y) and the Jacobian (`TRBDF2.integrate`'s ``after_step``).
        """
        if not self.lagged:
            return False
        r, lam, _ = self.split(y)
        Frr, Ftt, lm = self.element_kinematics(r, lam)
        new = self.film.regime_flags(Frr / lm, Ftt / lm)
        old, self.regime = self.regime, new
        return old is None or any(not np.array_equal(a, b) for a, b in zip(old, new))

    def remesh(self, y, layout):
        """Rezone (`lagrangian.remesh`): new material nodes at the current positions r_b * layout.

        lambda_g and c are the P1 fields at the new nodes. The positions are not taken from the
        P1 map: near the rim S_rr = lambda_g [F_e,rr - 1/(F_e,rr^3 F_e,tt^2)] is a small difference of
        large terms, and a new element inside an old one that kept the old F_rr but not its
        lambda_g moved at 10^6 (tau ~ 11). They start from the elastic stretch, F_e,rr = F_rr/lambda_g
        (element midpoints, and the free-edge value at the rim) interpolated in the material
        coordinate, r_{e+1} = r_e + h_e lambda_g(M_e) F_e,rr(M_e), mapped piecewise linearly so that
        the old nodes (r_b among them) keep their positions, and are then corrected by Newton's
        method (`_match_velocity`) until the nodal velocities of the force balance on the new mesh
        are the old velocity field at the new positions: the remapped state lies on the slow
        manifold, and the run does not restart in a transient far faster than its time step. The
        mesh becomes the new one and the previous-step regime flags are taken anew. Returns the
        remapped state. A von Mises history is not moved (ValueError): moving it put the peak
        hoop stress of SI Fig. S14's row C 20 % off, so such runs keep their material mesh.
        """
        if self.history is not None:
            raise ValueError("remesh: a von Mises history is not moved onto new nodes (lagrangian.solver "
                             "keeps such runs on their material mesh)")
        r, lam, c = self.split(y)
        old = self.mesh
        Frr_e, Ftt_e, lm = self.element_kinematics(r, lam)
        v_old = self.reported_velocity(r, lam, Frr_e, Ftt_e, lm)   # the rim node's extrapolated (smooth)
        Frr_nodes, _ = self.nodal_stretch(r, lam)            # the free-edge F_rr at the rim
        mesh, _, f, s_new = remap(old, r, {"lam": lam, "c": c}, layout)
        s_old = distance_from_rim(old)
        mid_old = (s_old[1:] + 0.5 * old.h)[::-1]           # increasing, for np.interp
        mid_new = (s_new[1:] + 0.5 * mesh.h)[::-1]
        fe_old = np.concatenate([[Frr_nodes[-1] / lam[-1]], (Frr_e / lm)[::-1]])
        fe_new = np.interp(mid_new, np.concatenate([[0.0], mid_old]), fe_old)[::-1]
        lam_new = f["lam"]
        rec = np.zeros_like(r)
        rec[1:] = np.cumsum(mesh.h * 0.5 * (lam_new[:-1] + lam_new[1:]) * fe_new)
        # anchored at the old nodes: inside each old element the new nodes are spread by the
        # elastic stretch, and the old nodes (r_b among them) keep their positions
        rec_at_old = np.interp(s_old[::-1], s_new[::-1], rec[::-1])[::-1]
        r_new = np.interp(rec, rec_at_old, r)
        r_new[0], r_new[-1] = 0.0, r[-1]
        self.mesh = mesh
        out = np.empty_like(y)
        out[0::3], out[1::3], out[2::3] = r_new, lam_new, f["c"]
        if self.lagged:
            self.update_regime(out)
        self.velocity_mismatch = self._match_velocity(out, r, v_old)
        return out

    def _match_velocity(self, y, r_old, v_old, *, iterations=20):
        """Newton on the positions (lambda_g, c fixed) for v(y) = v_old at the new positions, in place.

        dv/dr is tridiagonal (the r-rows and r-columns of `jac`). Keeps the iterate with the
        smallest velocity mismatch if it is below a tenth of the starting one, else the starting
        positions (Newton does not converge on a coarse rim or across a kink of the film law);
        returns the mismatch kept, relative to max |v_old|. What is left is damped by the time integrator's
        backward-Euler restart step.
        """
        from scipy.linalg import solve_banded

        N, kl, ku = self.N, self.kl, self.ku
        start = y[0::3].copy()
        i = np.arange(1, N)
        vmax = float(np.max(np.abs(v_old))) or 1.0
        slope = np.gradient(v_old, r_old)
        best, best_r, first = np.inf, start, None
        for _ in range(iterations):
            r, lam, _c = self.split(y)
            Frr, Ftt, lm = self.element_kinematics(r, lam)
            if np.any(Frr <= 0):
                break
            v, _ = self.velocity(r, lam, Frr, Ftt, lm)
            res = v[1:] - np.interp(r[1:], r_old, v_old)
            err = float(np.max(np.abs(res))) / vmax
            if not np.isfinite(err):
                break
            first = err if first is None else first
            if err < best:
                best, best_r = err, r.copy()
            if err < 1e-10:
                break
            ab = self.jac(y)

            def entry(rows, cols):
                return ab[kl + ku + rows - cols, cols]

            band = np.zeros((3, N - 1))
            band[1] = entry(3 * i, 3 * i) - np.interp(r[1:], r_old, slope)   # d(v_i - target_i)/d r_i
            band[0, 1:] = entry(3 * i[:-1], 3 * i[1:])                       # d v_i / d r_{i+1}
            band[2, :-1] = entry(3 * i[1:], 3 * i[:-1])                      # d v_{i+1} / d r_i
            try:
                dr = solve_banded((1, 1), band, -res)
            except (ValueError, np.linalg.LinAlgError):
                break
            if not np.all(np.isfinite(dr)):
                break
            y[3::3] += dr
        if first is not None and best > 0.1 * first:   # no real improvement (a coarse or kinked film):
            y[0::3] = start                            # keep the positions it started from
            return first
        y[0::3] = best_r
        return best

    # ---------------------------------------------------------- right-hand side
    def velocity(self, r, lam, Frr, Ftt, lm, stress=None):
        """Nodal velocity from the lumped force balance (v_0 = 0), and the friction mass.

        ``stress``: (S_rr, S_tt, q) at the midpoints if already evaluated (else `element_stress`).
        """
        m = self.mesh
        Srr, Stt, q = self.element_stress(Frr, Ftt, lm) if stress is None else stress
        A = Srr * m.mid
        B = m.h * Stt
        G = np.zeros(self.N)
        G[:-1] += A - 0.5 * B
        G[1:] += -A - 0.5 * B
        mass = self.xi * m.lump(q * Frr * Ftt)
        v = np.zeros(self.N)
        v[1:] = G[1:] / mass[1:]
        return v, mass

    def rhs(self, y):
        r, lam, c = self.split(y)
        m = self.mesh
        Frr, Ftt, lm = self.element_kinematics(r, lam)
        v, _ = self.velocity(r, lam, Frr, Ftt, lm)
        f = np.empty(self.n)
        f[0::3] = v
        if self.source is not None:   # the external nutrient at the current positions
            f[1::3] = self.law.rate(self.source(r)) * lam
            f[2::3] = 0.0
            return f
        f[1::3] = self.law.rate(c) * lam
        f[2::3] = self._nutrient_rate(c, lam, v, r, Frr, Ftt)
        return f

    def _nutrient_terms(self, c, lam, v, r, Frr, Ftt):
        m = self.mesh
        rm = 0.5 * (r[:-1] + r[1:])
        K = self.D * rm / (r[1:] - r[:-1])          # D r(M_e)/(F_rr h_e)
        adv = 0.25 * rm * (v[:-1] + v[1:])
        cmass = m.lump(Frr * Ftt)
        l2 = lam * lam
        upt = self.Q0 * m.lump(0.5 * (l2[:-1] + l2[1:]))
        return K, adv, cmass, upt

    def _nutrient_rate(self, c, lam, v, r, Frr, Ftt):
        K, adv, cmass, upt = self._nutrient_terms(c, lam, v, r, Frr, Ftt)
        return nutrient_rate(c, K, adv, cmass, upt, self.p.half_rate)

    # ----------------------------------------------------------------- Jacobian
    @staticmethod
    def _add(ab, rows, cols, vals):
        ab.add(rows, cols, vals)

    def jac(self, y):
        r, lam, c = self.split(y)
        m, N = self.mesh, self.N
        Frr, Ftt, lm = self.element_kinematics(r, lam)
        Srr, Stt, q, d = self.stress_and_derivatives(Frr, Ftt, lm)   # the closure once per Jacobian
        v, mass = self.velocity(r, lam, Frr, Ftt, lm, stress=(Srr, Stt, q))
        ab = BandBuilder(self.n, self.kl, self.ku)
        e = np.arange(N - 1)
        # dA_e, dB_e with respect to r_e, r_{e+1}, lam_e, lam_{e+1}
        hinv = 1.0 / m.h
        half_M = 0.5 / m.mid
        dA = {"r0": m.mid * (-d["rr_Frr"] * hinv + d["rr_Ftt"] * half_M),
              "r1": m.mid * (d["rr_Frr"] * hinv + d["rr_Ftt"] * half_M),
              "l": 0.5 * m.mid * d["rr_lam"]}
        dB = {"r0": m.h * (-d["tt_Frr"] * hinv + d["tt_Ftt"] * half_M),
              "r1": m.h * (d["tt_Frr"] * hinv + d["tt_Ftt"] * half_M),
              "l": 0.5 * m.h * d["tt_lam"]}
        q = np.broadcast_to(q, Frr.shape)
        dJ0 = self.xi * q * (-Ftt * hinv + Frr * half_M)   # d(xi q F_rr F_tt)/dr_e
        dJ1 = self.xi * q * (Ftt * hinv + Frr * half_M)    # ... /dr_{e+1}
        dJl = np.zeros_like(Frr)                           # ... /dlambda_{e or e+1}
        if "q_Frr" in d:  # wrinkling: q depends on the stretches through the closure
            J = self.xi * Frr * Ftt
            dJ0 = dJ0 + J * (-d["q_Frr"] * hinv + d["q_Ftt"] * half_M)
            dJ1 = dJ1 + J * (d["q_Frr"] * hinv + d["q_Ftt"] * half_M)
            dJl = 0.5 * J * d["q_lam"]
        inv = np.zeros(N)
        inv[1:] = 1.0 / mass[1:]
        # Jv[i, o]: dv_i/dy[3i + o], o = -3..4 -> column o + 3
        Jv = np.zeros((N, 8))
        # element e: node e row gets (A - B/2), node e+1 row gets (-A - B/2); v = G/m
        for node, sA, o, W in ((e, 1.0, 0, m.w_left), (e + 1, -1.0, -3, m.w_right)):
            s = inv[node]
            mv = s * v[node] * W
            Jv[node, o + 3] += s * (sA * dA["r0"] - 0.5 * dB["r0"]) - mv * dJ0
            Jv[node, o + 6] += s * (sA * dA["r1"] - 0.5 * dB["r1"]) - mv * dJ1
            dl = s * (sA * dA["l"] - 0.5 * dB["l"])
            Jv[node, o + 4] += dl - mv * dJl
            Jv[node, o + 7] += dl - mv * dJl
        Jv[0] = 0.0
        idx = np.arange(N)
        offs = np.arange(-3, 5)
        rows = np.broadcast_to(3 * idx[:, None], (N, 8))
        cols = 3 * idx[:, None] + offs[None, :]
        ok = (cols >= 0) & (cols < self.n)
        self._add(ab, rows[ok], cols[ok], Jv[ok])
        if self.source is not None:   # growth k_g(c_s(r_i)) lambda_i; the idle c rows stay 0
            cs = self.source(r)
            self._add(ab, 3 * idx + 1, 3 * idx + 1, self.law.rate(cs))
            self._add(ab, 3 * idx + 1, 3 * idx, self.law.rate_derivative(cs) * self.source.slope(r) * lam)
            ab = ab.array()
            row = 0
            cols = np.arange(max(0, row - self.ku), min(self.n, row + self.kl + 1))
            ab[self.kl + self.ku + row - cols, cols] = 0.0
            return ab
        # growth
        self._add(ab, 3 * idx + 1, 3 * idx + 1, self.law.rate(c))
        self._add(ab, 3 * idx + 1, 3 * idx + 2, self.law.rate_derivative(c) * lam)
        # nutrient: tridiagonal in c, and its advective dependence on v (chain rule through Jv)
        K, adv, cmass, upt = self._nutrient_terms(c, lam, v, r, Frr, Ftt)
        add_nutrient_jacobian(self._add, ab, c, K, adv, cmass, upt, self.p.half_rate, self.nvar, 2)
        g = 0.25 * 0.5 * (r[:-1] + r[1:]) * np.diff(c)   # d adv_e dc_e / d v_{e or e+1}
        ic = np.zeros(N)
        ic[:-1] = 1.0 / cmass[:-1]
        B = np.zeros((N, 3))        # B[i, s + 1] = d(rate_i)/d v_{i+s}
        B[1:, 0] += g                # element i-1 -> v_{i-1}
        B[1:, 1] += g                # element i-1 -> v_i
        B[:-1, 1] += g               # element i -> v_i
        B[:-1, 2] += g               # element i -> v_{i+1}
        B *= ic[:, None]
        for sft in (-1, 0, 1):
            i = idx[max(0, -sft):N - max(0, sft)]
            j = i + sft
            col = 3 * j[:, None] + offs[None, :]
            row = np.broadcast_to(3 * i[:, None] + 2, col.shape)
            ok = (col >= 0) & (col < self.n)
            self._add(ab, row[ok], col[ok], (B[i, sft + 1][:, None] * Jv[j])[ok])
        # nutrient coefficients' own dependence on r (K_e, adv_e, J_e) and on lambda (uptake)
        rate = nutrient_rate(c, K, adv, cmass, upt, self.p.half_rate)
        dr_ = np.diff(r)
        rm = 0.5 * (r[:-1] + r[1:])
        dc_ = np.diff(c)
        dK0 = self.D * (0.5 / dr_ + rm / dr_**2)
        dK1 = self.D * (0.5 / dr_ - rm / dr_**2)
        dadv = 0.125 * (v[:-1] + v[1:])
        dcm0 = -Ftt * hinv + Frr * half_M
        dcm1 = Ftt * hinv + Frr * half_M
        phi = monod(c, self.p.half_rate)
        for node, sK, W in ((e, 1.0, m.w_left), (e + 1, -1.0, m.w_right)):
            s = ic[node]
            for col, dK, dcm in ((3 * e, dK0, dcm0), (3 * (e + 1), dK1, dcm1)):
                self._add(ab, 3 * node + 2, col, s * ((sK * dK + dadv) * dc_ - rate[node] * W * dcm))
            du = -s * phi[node] * self.Q0 * W
            self._add(ab, 3 * node + 2, 3 * e + 1, du * lam[e])
            self._add(ab, 3 * node + 2, 3 * (e + 1) + 1, du * lam[e + 1])
        ab = ab.array()
        # zero the rows of held unknowns (r_0, c_{N-1})
        for row in (0, 3 * (N - 1) + 2):
            cols = np.arange(max(0, row - self.ku), min(self.n, row + self.kl + 1))
            ab[self.kl + self.ku + row - cols, cols] = 0.0
        return ab

    def check(self, y):
        r, lam, c = self.split(y)
        Frr = np.diff(r)
        if np.any(Frr <= 0) or np.any(lam <= 0):
            return "an element inverted (F_rr <= 0)"
        return None

    # ------------------------------------------------------------ derived fields
    def rim_stretch(self, Frr0, Ftt, lam, history=None):
        """F_rr at the rim from the free-edge condition S_rr(F_rr, F_tt, lambda_g) = 0 (relaxed stress).

        The weak form imposes S_rr(1) = 0 only in the limit h -> 0, and the rim
        layer is so stretched (F_rr ~ e^{9 tau/8}) that extrapolating F_rr there
        is poor; the exact solution satisfies the condition, so the rim stress is
        recovered with it: `chemomech.film.FilmLaw.rim_stretch` (from the extrapolated ``Frr0``;
        the plastic laws from the rim element's history).
        """
        h = None
        if self.plastic is not None:
            h = self.history if history is None else history
            if h is not None:
                h = type(h)(*(float(a[-1]) for a in h))   # the rim element's history
        return self.film.rim_stretch(Frr0, Ftt, lam, h)

    def nodal_stretch(self, r, lam=None, history=None):
        """Nodal F_rr (second-order recovery; free-edge condition at the rim) and F_tt = r/R0."""
        m = self.mesh
        R = m.nodes
        De = np.diff(r) / m.h
        Frr = np.empty(self.N)
        h0, h1 = m.h[:-1], m.h[1:]
        Frr[1:-1] = (h1 * De[:-1] + h0 * De[1:]) / (h0 + h1)
        # rim: one-sided quadratic through the last three nodes
        ha, hb = m.h[-2], m.h[-1]
        Frr[-1] = De[-1] + hb * (De[-1] - De[-2]) / (ha + hb)
        if lam is not None:
            Frr[-1] = self.rim_stretch(max(Frr[-1], De[-1]), r[-1], lam[-1], history)
        # centre: r odd in R0, r = a R + b R^3 through nodes 1 and 2
        R1, R2 = R[1], R[2]
        a = (r[1] * R2**3 - r[2] * R1**3) / (R1 * R2**3 - R2 * R1**3)
        Frr[0] = a
        Ftt = np.empty(self.N)
        Ftt[1:] = r[1:] / R[1:]
        Ftt[0] = a
        return Frr, Ftt

    def reported_velocity(self, r, lam, Frr, Ftt, lm):
        """Nodal velocity as the results report it: the force balance's, the rim node's extrapolated.

        The rim node's lumped force balance is the stiffest mode: its v_N is set by the
        error-controlled gap r_N - r_{N-1} and is noise (it grew with refinement: 2.0 vs 4.3
        at 101 vs 401 nodes, xi = 4, tau = 1, while dr_b/dtau = 1.288). The rim velocity is the
        quadratic extrapolation in R0 from the three inner nodes instead; a test checks it
        against dr_b/dtau.
        """
        v, _ = self.velocity(r, lam, Frr, Ftt, lm)
        R = self.mesh.nodes
        if R.size >= 4:
            v = v.copy()
            x = R[-4:-1]
            v[-1] = float(np.polyval(np.polyfit(x - R[-1], v[-4:-1], 2), 0.0))
        return v

    def fields(self, y):
        """Nodal output fields of the shared schema (dict of arrays).

        Stresses at the nodes come from the recovered nodal stretches (`nodal_stretch`:
        the derivative of the quadratic through neighbouring nodes inside, the odd fit
        r = a R0 + b R0^3 at the centre, the free-edge condition at the rim) and
        `chemomech.plane_stress` (+ `wrinkle_closure` when sigma_c is finite).
        """
        r, lam, c = self.split(y)
        Frr_e, Ftt_e, lm = self.element_kinematics(r, lam)
        v = self.reported_velocity(r, lam, Frr_e, Ftt_e, lm)
        if self.plastic is not None:
            # von Mises: the element history after the return at y (a function of y and the frozen
            # history), interpolated to the nodes; returning at the nodes from the frozen history
            # instead gave an output that did not converge with the step (interpolated returns)
            h = h_el = None
            if self.history is not None:
                h_el = self.film.pre_stress(Frr_e / lm, Ftt_e / lm, self.history)[3]
                h = h_el.at(self.mesh.nodes, self.mesh.mid)
            Frr, Ftt = self.nodal_stretch(r, lam, h_el)
            f = self.film.stress(Frr / lam, Ftt / lam, h)
            gamma, srr, stt = f.gamma, f.sigma_rr, f.sigma_tt
            out = dict(r=r.copy(), v=v, c=c.copy(), growth_stretch=lam.copy(), vertical_stretch=gamma,
                       plastic_strain=self.plastic.plastic_strain(Frr / lam, Ftt / lam, h))
            out.update(sigma_rr=srr, sigma_tt=stt, anisotropy=anisotropy(srr, stt))
            return out
        Frr, Ftt = self.nodal_stretch(r, lam)
        f = self.film.stress(Frr / lam, Ftt / lam)   # current-state regime at the nodes, whatever the solver's
        srr, stt = f.sigma_rr, f.sigma_tt
        out = dict(r=r.copy(), v=v, c=c.copy(), growth_stretch=lam.copy(), vertical_stretch=f.gamma)
        if self.p.wrinkling:
            out["amplitude"], out["shape"] = f.amplitude, f.shape
        out.update(sigma_rr=srr, sigma_tt=stt, anisotropy=anisotropy(srr, stt))
        return out
