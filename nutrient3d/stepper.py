r"""Implicit time stepping of the agar nutrient with the Monod surface flux (FiPy).

Solves, on any `Geometry` (axisymmetric, column, plane or 3D box),

.. math::

    \partial_\tau c = \nabla\cdot(D \nabla c), \qquad
    -D\,\partial_z c = w\,J_0\,\phi(c_s) \text{ at } z = 0, \qquad
    \frac{dr_b}{d\tau} = \frac{1}{r_b}\int_0^{r_b} k_a(c_s)\,r\,dr,

with zero flux on every other boundary, c = 1 at tau = 0, r_b(0) = 1,
phi(c) = c/(K + c) and k_a = `AgarParameters.growth_law().areal_rate`.

Surface flux, exact at the face (docs/model.md section 13): the surface value c_s under the
covered part of a top face is eliminated with the half-cell balance
D (c_P - c_s)/d = J_0 phi(c_s) (d = centre-to-face distance), a quadratic with
one non-negative root. The face then removes U = w A G(c_P), G = D (c_P - c_s)/d,
where w is the exact covered fraction of the face for the current r_b (the
partially covered rim face included). G is Newton-linearised in c_P:
G' = a m/(a + m) with a = D/d, m = J_0 phi'(c_s) (conductances in series).
For d = 0 (the plane model) c_s = c_P.

Time stepping: variable-step BDF2 (BDF1 for the first, tiny, step) for c and
r_b together. Within a step the linearised flux and r_b are swept (Newton for c,
fixed point for r_b, which enters only through w and is weakly coupled) until
the change of both is below ``newton_tol``; usually two linear solves. The local
error is estimated from the difference between the BDF2 solution and a
quadratic extrapolation of the last three steps (Milne's device): with the
error constants C_c (BDF2) and C_p (extrapolation) of the current step sizes,
both computed exactly on t^3/6, err = C_c/(C_p - C_c) (y_BDF2 - y_pred). The
step is accepted when max |err|/(tol max(|y|, floor)) <= 1 over c and r_b and
resized by 0.9 E^(-1/3) (at most x2, so the step ratio stays below BDF2's zero-stability
bound 1 + sqrt 2). Steps land on the save times (the remainder, or half of it when the step
covers more than half), so saved values are step values, not interpolants. The cumulative uptake is advanced with the same BDF2
formula from the linearised flux actually used, so nutrient in the agar plus
uptake is conserved to the linear-solver tolerance.

FiPy pitfall (docs/model.md section 13): the default solver criterion can skip a linear solve on
graded meshes; the solver here gets an explicit ``tolerance=1e-12`` and the
first step checks that c changed.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from chemomech import ConvergenceError, Interrupted, ParameterError, monod, monod_derivative

__all__ = ["surface_elimination", "NutrientStepper", "StepperState", "bdf2_coefficients", "error_constants"]

log = logging.getLogger(__name__)

#: relaxation rate (per unit area; per unit volume in the plane model) of a reservoir face to c = 1
#: (`NutrientStepper.advance`'s ``hold``): c there stays within ~flux/HOLD_RATE of 1
HOLD_RATE = 1e6


def surface_elimination(c_cell, distance, diffusivity, uptake, half_rate):
    """Surface value c_s and face flux G(c_P) = J_0 phi(c_s) with dG/dc_P (see module docstring).

    >>> s, g, dg = surface_elimination(np.array([1.0]), np.array([0.0]), 1.0, 2.0, 1.0)
    >>> float(s[0]), float(g[0])
    (1.0, 1.0)
    """
    cp = np.maximum(np.asarray(c_cell, float), 0.0)
    d = np.asarray(distance, float)
    K, J = half_rate, uptake
    s = cp.copy()
    elim = d > 0
    Je = J[elim] if np.ndim(J) else J   # J per element (a prescribed footprint's density) or one value
    if np.any(elim):
        a = diffusivity / d[elim]
        c = cp[elim]
        b = a * K - a * c + Je         # a s^2 + b s - a K c = 0
        q = a * K * c
        disc = np.sqrt(b * b + 4 * a * q)
        s[elim] = np.where(b > 0, 2 * q / np.maximum(b + disc, 1e-300), (disc - b) / (2 * a))
    g = J * monod(s, K)
    m = J * monod_derivative(s, K)
    dg = m.copy()
    if np.any(elim):
        a = diffusivity / d[elim]
        dg[elim] = a * m[elim] / (a + m[elim])
    return s, g, dg


def bdf2_coefficients(h, h_prev):
    """(a0, a1, a2) of a0 y+ - a1 y - a2' ... : a0 y^{n+1} - a1 y^n + a2 y^{n-1} = h f(y^{n+1})."""
    if h_prev is None:
        return 1.0, 1.0, 0.0
    w = h / h_prev
    return (1 + 2 * w) / (1 + w), 1 + w, w * w / (1 + w)


def error_constants(h, h1, h2):
    """Error constants on y''' of the BDF2 step (C_c) and of the quadratic extrapolation (C_p).

    Both are exact for y = t^3/6; for equal steps C_c = -2 h^3/9 and C_p = h^3.

    >>> cc, cp = error_constants(1.0, 1.0, 1.0); round(cc, 12), cp
    (-0.222222222222, 1.0)
    """
    a0, a1, a2 = bdf2_coefficients(h, h1)
    lte = a1 * h**3 / 6 - a2 * (h + h1) ** 3 / 6
    return lte / a0, h * (h + h1) * (h + h1 + h2) / 6


def _extrapolate(ts, ys, t):
    """Lagrange polynomial through (ts[i], ys[i]) evaluated at t (ys: list of arrays)."""
    out = 0.0
    for i, ti in enumerate(ts):
        li = 1.0
        for j, tj in enumerate(ts):
            if j != i:
                li *= (t - tj) / (ti - tj)
        out = out + li * ys[i]
    return out


class NutrientStepper:
    """Adaptive BDF2 integration of the nutrient and the biofilm radius on one `Geometry`.

    Parameters
    ----------
    geometry : Geometry
        Mesh and uptake surface (`nutrient3d.meshes`).
    params : chemomech.AgarParameters
        D, K, J_0 and the growth law (J_0 is replaced by ``uptake`` if given).
    uptake : float, optional
        The flux scale J in G = J phi(c_s) (the plane model passes J_0/H_s).
    tol : float
        Local error tolerance (relative, floor ``floor`` on |c|).
    newton_tol : float
        Stop sweeping when max |change| of c and r_b is below this (default tol/100).
    solver : str
        'lu' (`LinearLUSolver`) or 'pcg' (`LinearPCGSolver`), both with ``solver_tolerance``.
    solver_tolerance : float or 'default'
        Linear solver tolerance ('default' reproduces FiPy's default; see docs/model.md section 13).
    backend : str
        'matrix' (default): FiPy assembles the diffusion matrix once (checked against FiPy's own
        assembly of the full equation), each sweep adds the diagonal and solves with scipy;
        'fipy': FiPy's ``eq.solve`` every sweep (the reference; a test checks they agree).
    dt0, dt_max, max_sweeps : float, float, int
        First step, largest step, sweeps before a step is retried with h/4.
    r_stop : float, optional
        Raise `RimOutsideBand` when r_b passes it (the caller widens the fine band).
    guard : bool
        Stop with `ConvergenceError` if the first step leaves c unchanged (a skipped solve).
    """

    def __init__(self, geometry, params, *, uptake=None, tol=1e-4, newton_tol=None, floor=1e-3,
                 dt0=1e-6, dt_max=0.25, max_sweeps=8, solver="lu", solver_tolerance=1e-12,
                 backend="matrix", r_stop=None, guard=True):
        import fipy as fp

        if not (tol > 0 and math.isfinite(tol)):
            raise ParameterError("tol", tol, "(0, inf)")
        self.g = geometry
        self.p = params
        self.J = params.surface_uptake if uptake is None else float(uptake)
        if self.J < 0:
            raise ParameterError("surface_uptake", self.J, "[0, inf)")
        self.D = params.diffusivity
        self.K = params.half_rate
        self.law = params.growth_law()
        self.tol, self.floor = tol, floor
        self.newton_tol = tol / 100 if newton_tol is None else newton_tol
        self.dt0, self.dt_max, self.max_sweeps = dt0, dt_max, max_sweeps
        self.r_stop = r_stop
        self.guard = guard
        #: None: the kinematic biofilm (r_b by its ODE); else the prescribed uptake weights (`advance`)
        self.footprint = None
        self._ramp = None       # (tau_0, tau_1, weights_0, weights_1): a footprint linear in time (`advance`)
        mesh = geometry.mesh
        self.var = fp.CellVariable(mesh=mesh, value=1.0)
        self.lhs = fp.CellVariable(mesh=mesh, value=0.0)
        self.rhs = fp.CellVariable(mesh=mesh, value=0.0)
        Dface = fp.FaceVariable(mesh=mesh, value=self.D * geometry.face_mask)
        self.eq = fp.ImplicitSourceTerm(coeff=self.lhs) == fp.DiffusionTerm(coeff=Dface) + self.rhs
        kw = {} if solver_tolerance == "default" else {"tolerance": solver_tolerance}
        if solver == "lu":
            self.solver = fp.LinearLUSolver(**kw)
        elif solver == "pcg":
            self.solver = fp.LinearPCGSolver(iterations=2000, **kw)
        else:
            raise ParameterError("solver", solver, "'lu' or 'pcg'")
        self.ncell = mesh.numberOfCells
        self.vol = geometry.volumes
        self.wvol = np.where(geometry.active, geometry.volumes, 0.0)
        self.stats = {"steps": 0, "rejected": 0, "sweeps": 0, "newton_failures": 0}
        if backend not in ("fipy", "matrix"):
            raise ParameterError("backend", backend, "'fipy' or 'matrix'")
        self.backend = backend
        self.solver_name = solver
        self.solver_tolerance = 1e-12 if solver_tolerance == "default" else solver_tolerance
        if backend == "matrix":
            self._assemble_diffusion(fp)

    def _assemble_diffusion(self, fp):
        """Take FiPy's assembled diffusion matrix once and check the cell-term scaling against FiPy.

        FiPy assembles ``lhs c == div(D grad c) + rhs`` as L c = b with L = L_D + diag(V lhs),
        b = V rhs; L_D is constant, so the fast path rebuilds only the diagonal each sweep.
        """
        import scipy.sparse as sp

        def assemble(lhs, rhs):
            self.lhs.value, self.rhs.value = lhs, rhs
            fsol = self.eq._prepareLinearSystem(self.var, fp.LinearLUSolver(tolerance=1e-12), (), None)
            # copies: FiPy's matrix storage can be reused by the next assembly
            return sp.csr_matrix(fsol.matrix.matrix, copy=True), np.array(fsol.RHSvector, float)

        # L_D itself from lhs = 0 (no cell term to subtract: with a small D, say 1e-12, L_D's entries
        # are far below V lhs and a difference L - diag(V lhs) would be round-off), then the cell-term
        # scaling checked with a random probe
        L_D, _ = assemble(0.0, 0.0)
        rng = np.random.default_rng(0)
        probe_l, probe_r = 1.0 + rng.random(self.ncell), rng.random(self.ncell)
        L, b = assemble(probe_l, probe_r)
        cell = self.vol * probe_l
        if (not np.allclose(b, self.vol * probe_r, rtol=1e-12, atol=0)
                or abs(L - L_D - sp.diags(cell)).max() > 1e-12 * (abs(L_D).max() + cell.max())):
            raise RuntimeError("FiPy cell-term scaling differs from V * lhs, V * rhs")
        self.L_D = L_D.tocsc()
        check = self.L_D @ np.ones(self.ncell)
        if np.max(np.abs(check)) > 1e-10 * abs(self.L_D).max():
            raise RuntimeError("FiPy diffusion matrix does not annihilate constants")
        # the sweep matrix L_D + diag(V lhs) is built on L_D's own pattern: the position of each
        # diagonal entry in the CSC data (a cell coupled to no neighbour has none: then the sparse sum)
        L_D = self.L_D
        L_D.sort_indices()
        cols = np.repeat(np.arange(self.ncell), np.diff(L_D.indptr))
        diag = np.flatnonzero(L_D.indices == cols)
        # at most one diagonal entry per column: ncell of them is one in every column
        self._diag_pos = diag if diag.size == self.ncell else None   # else: the general sparse sum

    def _linear_solve(self, lhs, rhs, guess):
        """Solve (L_D + diag(V lhs)) c = V rhs: FiPy's own solve (reference) or the reused matrix."""
        if self.backend == "fipy":
            self.lhs.value = lhs
            self.rhs.value = rhs
            self.var.value = guess
            self.eq.solve(var=self.var, solver=self.solver)
            return np.array(self.var.value)
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla

        if self._diag_pos is not None:
            # the same matrix as the sparse sum below (same pattern, same values), without its
            # format conversions: a third of the sweep's cost on the quick meshes (measured)
            data = self.L_D.data.copy()
            data[self._diag_pos] += self.vol * lhs
            A = sp.csc_matrix((data, self.L_D.indices, self.L_D.indptr), shape=self.L_D.shape)
        else:
            A = (self.L_D + sp.diags(self.vol * lhs)).tocsc()
        b = self.vol * rhs
        if self.solver_name == "lu":
            return spla.splu(A).solve(b)
        d = A.diagonal()
        M = sp.diags(1.0 / d)
        x, info = spla.cg(A, b, x0=guess, rtol=self.solver_tolerance, atol=0.0, M=M, maxiter=5000)
        if info != 0:
            raise ConvergenceError(f"PCG did not converge (info={info})")
        return x

    # -- the model pieces ---------------------------------------------------------------------
    def surface(self, c, r_b):
        """(w, c_s, G, G') of every uptake element for cell values c and radius r_b."""
        g = self.g
        if self.footprint is None:
            w, J = np.clip(g.covered(r_b), 0.0, 1.0), self.J
        else:   # a prescribed footprint: covered fraction and the biofilm's density 1/J_e per face
            w, density = self.footprint[0], self.footprint[1]
            J = self.J * density
        s, G, dG = surface_elimination(c[g.cells], g.distance, self.D, J, self.K)
        return w, s, G, dG

    def radius_rate(self, c, r_b):
        """d r_b/dtau from the surface concentration (growth integral over the covered faces)."""
        g = self.g
        w, s, _, _ = self.surface(c, r_b)
        ka = self.law.areal_rate(s)
        if g.rate_factor is None:
            return 0.5 * r_b * np.sum(w * g.areas * ka) / np.sum(g.areas)
        return g.rate_factor / r_b * np.sum(w * g.areas * ka)

    def total(self, c):
        """Nutrient in the agar (whole block)."""
        return self.g.measure * float(np.dot(self.wvol, c))

    # -- one implicit step ----------------------------------------------------------------------
    def _solve_step(self, h, h_prev, hist, guess):
        """Sweep the BDF2 system from the guess; returns (c, r_b, uptake rate) or None."""
        a0, a1, a2 = bdf2_coefficients(h, h_prev)
        c_n, r_n = hist[-1][1], hist[-1][2]
        c_prev, r_prev = (hist[-2][1], hist[-2][2]) if h_prev is not None else (0.0, 0.0)
        c_hist = (a1 * c_n - a2 * c_prev) / h
        r_hist = a1 * r_n - a2 * r_prev
        c_it, r_it = guess
        g = self.g
        for sweep in range(self.max_sweeps):
            w, s, G, dG = self.surface(c_it, r_it)
            U = w * g.areas * G
            dU = w * g.areas * dG
            if self.footprint is not None and len(self.footprint) > 2:   # a reservoir: c = 1 held at these faces
                hold = self.footprint[2] * g.areas * HOLD_RATE
                U = U + hold * (c_it[g.cells] - 1.0)
                dU = dU + hold
            S0 = np.bincount(g.cells, U, self.ncell) / self.vol
            S1 = np.bincount(g.cells, dU, self.ncell) / self.vol
            c_new = self._linear_solve(a0 / h + S1, c_hist - S0 + S1 * c_it, c_it)
            self.stats["sweeps"] += 1
            if not np.all(np.isfinite(c_new)):
                return None
            if self.footprint is None:
                r_new = (r_hist + h * self.radius_rate(c_new, r_it)) / a0
            else:   # a prescribed footprint: r_b is the biofilm's, not an unknown
                r_new = r_it
            change = max(np.max(np.abs(c_new - c_it)), abs(r_new - r_it))
            rate = g.measure * float(np.sum(U + dU * (c_new - c_it)[g.cells]))
            c_it, r_it = c_new, r_new
            if change <= self.newton_tol:
                return c_it, r_it, rate
        self.stats["newton_failures"] += 1
        return None

    # -- the run --------------------------------------------------------------------------------
    def run(self, tau_end, save_times, *, progress=False, wall_limit=None):
        """Integrate to ``tau_end``; returns dict of arrays at ``save_times`` (steps land on them).

        Keys: tau, c (ntimes, ncells), r_b, uptake_total, nutrient_total, plus 'stats'.
        An interrupt (Ctrl-C) stops it with `chemomech.Interrupted` naming the time reached.
        """
        self.t_reached = None
        try:
            return self._run(tau_end, save_times, progress=progress, wall_limit=wall_limit)
        except KeyboardInterrupt:
            raise Interrupted(self.t_reached) from None

    def _run(self, tau_end, save_times, *, progress=False, wall_limit=None):
        save_times = np.asarray(save_times, float)
        state = self.initial_state()
        M0 = state.initial_total
        out = {"tau": [], "c": [], "r_b": [], "uptake_total": []}
        k_save = 0

        def emit_until(t_hi):
            nonlocal k_save
            hist = state.hist
            while k_save < len(save_times) and save_times[k_save] <= t_hi + 1e-12:
                ts = save_times[k_save]
                last = hist[-1]
                if abs(last[0] - ts) > 1e-9 * max(1.0, ts):
                    raise RuntimeError(f"step missed the save time {ts}")  # pragma: no cover
                out["tau"].append(ts)
                out["c"].append(last[1])
                out["r_b"].append(float(last[2]))
                out["uptake_total"].append(float(last[3]))
                k_save += 1

        def next_stop():
            return save_times[k_save] if k_save < len(save_times) else tau_end

        emit_until(0.0)
        t0 = time.perf_counter()
        from chemomech.progress import progress_bar

        bar = progress_bar(float(tau_end), f"nutrient3d {self.g.kind}", progress)
        self._march(state, tau_end, next_stop, emit_until, bar, wall_limit, t0)
        if bar is not None:
            bar.close()
        emit_until(tau_end + 1e-9)
        res = {k: np.asarray(v) for k, v in out.items()}
        res["nutrient_total"] = np.array([self.total(c) for c in res["c"]])
        res["initial_total"] = M0
        res["stats"] = {k: v for k, v in self.stats.items()}
        res["wall_s"] = time.perf_counter() - t0
        return res

    # -- macro steps under a prescribed footprint (the coupled biofilm, comparisons.coupled) ---------
    def initial_state(self):
        """The state at tau = 0 (c = 1, r_b = 1), for `advance`: a `StepperState`."""
        c0 = np.ones(self.ncell)
        return StepperState(hist=[(0.0, c0, 1.0, 0.0)], h=self.dt0, h_prev=None, initial_total=self.total(c0))

    def advance(self, state, tau_to, weights, r_b, weights_end=None):
        """Advance ``state`` (a `StepperState`, changed in place) to ``tau_to`` under a prescribed footprint.

        ``weights``: ``(w, density)`` of every uptake element, its covered fraction and the
        biofilm's density 1/J_e over the covered part (`chemomech.coupling.Footprint.face_weights`),
        frozen over the step: the face removes w A G with G the flux J_0 density phi(c_s), c_s
        eliminated with that flux (module docstring). A third array ``hold`` (0 or 1 per element) makes a
        reservoir there: the face (the cell, in the plane model) is relaxed to c = 1 at the rate `HOLD_RATE`
        (implicit; the nutrient it supplies is booked as negative uptake, so the balance still closes): the
        plane agar with c = 1 outside the biofilm is the reduced model's rim condition (a limit test). ``r_b``: the biofilm radius recorded at
        the step's end (it no longer has its own ODE, and is left out of the error control). The BDF2
        history and step size carry over from the previous call, so successive calls continue one run;
        the cumulative uptake in ``state.hist[-1][3]`` keeps the conservation of `run`. ``weights_end``:
        the weights at ``tau_to``; then the footprint is linear in time over the step (w and the flux
        w * density interpolated, each step evaluated at its end) instead of frozen. Returns the state.
        """
        self.footprint = tuple(np.asarray(a, float) for a in weights)
        if weights_end is not None:
            self._ramp = (state.tau, float(tau_to), self.footprint, tuple(np.asarray(a, float) for a in weights_end))
        hist = state.hist
        last = hist[-1]
        hist[-1] = (last[0], last[1], float(r_b), last[3])
        try:
            self._march(state, tau_to, lambda: tau_to, None, None, None, time.perf_counter())
        except KeyboardInterrupt:
            raise Interrupted(self.t_reached) from None
        finally:
            self.footprint = None
            self._ramp = None
        return state

    def _ramp_at(self, t):
        """The footprint of a linear ramp (`advance`'s ``weights_end``) at time t."""
        t0, t1, a, b = self._ramp
        s = min(1.0, max(0.0, (t - t0) / (t1 - t0)))
        w = (1 - s) * a[0] + s * b[0]
        flux = (1 - s) * a[0] * a[1] + s * b[0] * b[1]
        out = (w, np.divide(flux, w, out=np.ones_like(flux), where=w > 0))
        return out + tuple((1 - s) * x + s * y for x, y in zip(a[2:], b[2:]))

    def _march(self, state, tau_end, next_stop, emit_until, bar, wall_limit, t0):
        """The BDF2 loop of `run` and `advance` from ``state`` to ``tau_end`` (state changed in place)."""
        hist, h, h_prev, t = state.hist, state.h, state.h_prev, hist_time(state)
        footprint = self.footprint is not None
        while t < tau_end * (1 - 1e-12):
            h = min(h, self.dt_max)
            # land exactly on the next save time (or tau_end) without a tiny step: take the
            # remainder if h reaches it, half of it if h covers more than half
            t_next = next_stop()
            t_next = min(t_next, tau_end)
            remaining = t_next - t
            landing = h >= remaining * (1 - 1e-9)
            if landing:
                h = remaining
            elif h > 0.5 * remaining:
                h = 0.5 * remaining
            if h < 1e-12:
                raise ConvergenceError(f"time step fell to {h:.3g}", tau=t)
            if len(hist) >= 3:
                ts = [p[0] for p in hist[-3:]]
                guess_c = _extrapolate(ts, [p[1] for p in hist[-3:]], t + h)
                guess_r = float(_extrapolate(ts, [p[2] for p in hist[-3:]], t + h))
            else:
                guess_c, guess_r = hist[-1][1], hist[-1][2]
            if footprint:
                guess_r = hist[-1][2]
                if self._ramp is not None:   # the footprint at the step's end (implicit, as the flux)
                    self.footprint = self._ramp_at(t_next if landing else t + h)
            res = self._solve_step(h, h_prev, hist, (guess_c, guess_r))
            if res is None:
                self.stats["rejected"] += 1
                h *= 0.25
                continue
            c_new, r_new, rate = res
            if self.guard and len(hist) == 1 and np.array_equal(c_new, hist[-1][1]) and self.J > 0:
                raise ConvergenceError("the first step left c unchanged: a linear solve was skipped "
                                       "(solver tolerance too loose?)", tau=h)
            # error control (BDF2 steps with three history points)
            E = 0.0
            if len(hist) >= 3:
                h1 = hist[-1][0] - hist[-2][0]
                h2 = hist[-2][0] - hist[-3][0]
                cc, cp = error_constants(h, h1, h2)
                f = cc / (cp - cc)
                ec = np.max(np.abs(f * (c_new - guess_c)) / (self.tol * np.maximum(np.abs(c_new), self.floor)))
                er = 0.0 if footprint else abs(f * (r_new - guess_r)) / (self.tol * r_new)
                E = max(ec, er)
                if E > 1.0:
                    self.stats["rejected"] += 1
                    h *= max(0.2, 0.9 * E ** (-1 / 3))
                    continue
            a0, a1, a2 = bdf2_coefficients(h, h_prev)
            Q_n = hist[-1][3]
            Q_prev = hist[-2][3] if h_prev is not None else 0.0
            Q_new = (a1 * Q_n - a2 * Q_prev + h * rate) / a0
            t = t_next if landing else t + h
            if r_new >= self.g.r_limit:
                raise ConvergenceError(f"the biofilm (r_b = {r_new:.4g}) outgrew the agar block "
                                       f"(R_s = {self.g.r_limit:g})", tau=t)
            if self.r_stop is not None and r_new > self.r_stop:
                raise RimOutsideBand(r_new, t)
            hist.append((t, c_new, r_new, Q_new))
            self.t_reached = t
            del hist[:-4]
            self.stats["steps"] += 1
            if emit_until is not None:
                emit_until(t)
            if bar is not None:
                bar.update(h)
            if wall_limit is not None and time.perf_counter() - t0 > wall_limit:
                raise ConvergenceError(f"wall-time limit {wall_limit} s reached", tau=t)
            h_prev = h
            if len(hist) >= 4:
                h = h * min(2.0, max(0.2, 0.9 * max(E, 1e-10) ** (-1 / 3)))
            else:
                h = h  # keep the start-up steps equal until the estimator has three points
            state.h, state.h_prev = h, h_prev
        state.h, state.h_prev = h, h_prev
        return state


def hist_time(state):
    """The time reached by a `StepperState`."""
    return state.hist[-1][0]


@dataclass
class StepperState:
    """Where a `NutrientStepper` run stands: the last (at most four) steps ``(tau, c, r_b, cumulative
    uptake)``, the next step size and the last one (None before the first step), and the agar's initial
    nutrient. `copy` makes an independent state to retry a macro step from (the arrays are never
    changed in place)."""

    hist: list
    h: float
    h_prev: float | None
    initial_total: float

    def copy(self):
        return StepperState(list(self.hist), self.h, self.h_prev, self.initial_total)

    @property
    def tau(self):
        return self.hist[-1][0]


class RimOutsideBand(ConvergenceError):
    """The biofilm rim left the finely resolved band of the mesh (the caller widens it)."""

    def __init__(self, r_b, tau):
        self.r_b = r_b
        super().__init__(f"rim r_b = {r_b:.4g} left the fine band", tau=tau)
