"""An adaptive TR-BDF2 integrator for stiff banded systems dy/dtau = f(y).

Method (Bank et al. 1985; Hosea & Shampine 1996, the scheme of MATLAB's ode23tb),
written as a stiffly accurate ESDIRK with gamma = 2 - sqrt(2), d = gamma/2,
w = sqrt(2)/4:

.. math::

    y_g = y_n + d h\\,(f_n + f(y_g)) \\quad\\text{(trapezoidal stage to } t_n + \\gamma h),\\\\
    y_{n+1} = y_n + w h\\,(f_n + f_g) + d h\\,f(y_{n+1}) \\quad\\text{(BDF2 stage)}.

It is second order, L-stable (no ringing of the stiff elastic and diffusive
modes whatever their rate, which grows like e^{6 tau} here) and both stages
share the iteration matrix ``I - d h J``: one banded LU factorisation
(LAPACK ``dgbtrf``) per step serves both simplified-Newton solves and the
error filter. The local error is the difference to the embedded third-order
weights ``((1 - w)/3, (3w + 1)/3, d/3)``,
``e = h[(4w - 1) f_n - f_g + 2 d f_{n+1}]/3``, filtered through
``(I - d h J)^{-1}`` (Shampine's device against the overestimate of stiff
components), measured in the RMS norm weighted by ``atol + rtol |y|``.
Output between steps is the cubic Hermite interpolant (third order).

The Jacobian is kept across steps (as in scipy's BDF and Radau) and
re-evaluated when a simplified-Newton iteration fails or converges slowly;
the LU factors are recomputed whenever h changes. With ``jacobian_at_iterate``
(for right-hand sides with kinks, e.g. yielding), a Newton failure with a fresh
Jacobian is retried once more at the same h with the Jacobian at the last
Newton iterate, whose branch (elastic or plastic) is the one the step enters. A
step whose Newton iteration still diverges, or whose state is not admissible
(``check`` returns a reason), is retried with a quarter of the step; below
``hmin`` the integrator raises `ConvergenceError` with the time and the reason.
"""

from __future__ import annotations

import math

import numpy as np
from chemomech import ConvergenceError

from .lapack import load as _load_lapack

dgbtrf, dgbtrs = _load_lapack()

__all__ = ["TRBDF2", "StepStats", "RESTART"]

#: What ``after_step`` returns when it replaced the state (a rezoned mesh): besides refreshing
#: f and the Jacobian, the predictor forgets the previous step, which lived on the old nodes.
RESTART = "restart"

GAMMA = 2.0 - math.sqrt(2.0)
D = GAMMA / 2.0
W = math.sqrt(2.0) / 4.0
E_COEF = ((4 * W - 1) / 3.0, -1.0 / 3.0, 2 * D / 3.0)


class StepStats(dict):
    """Counters of an integration (steps, rejected, newton, rhs, jacobians)."""


class TRBDF2:
    """Integrate dy/dtau = fun(y) with a banded Jacobian.

    Parameters
    ----------
    fun : callable y -> f
    jac : callable y -> ab
        Banded Jacobian in LAPACK ``dgbtrf`` layout: shape (2 kl + ku + 1, n),
        ``ab[kl + ku + i - j, j] = J[i, j]``.
    kl, ku : int
        Lower and upper bandwidths.
    rtol, atol : float or array
        Error weights atol + rtol |y|.
    fixed_step : float, optional
        If given, no error control: every step has this size (for order studies).
    check : callable y -> str or None, optional
        Returns a reason when a state is inadmissible (step rejected).
    held : index array, optional
        Unknowns held at their initial value (Dirichlet data; their rows of f are 0).
    reuse_jacobian : bool
        Keep the Jacobian across steps (refactoring only when h changes) until a
        Newton iteration fails or needs more than three iterations.
    jacobian_at_iterate : bool
        After a failure with a fresh Jacobian, retry once with the Jacobian at the
        last Newton iterate before shortening the step (default False).
    settle_step : float
        After ``after_step`` returns `RESTART`, the next step is one backward-Euler step of
        at most ``settle_step * max(1, |t|)`` (`_settle`), then TR-BDF2 resumes.
    """

    def __init__(self, fun, jac, kl, ku, *, rtol=1e-3, atol=1e-3, fixed_step=None, check=None,
                 h0=1e-3, hmin=1e-10, hmax=np.inf, newton_tol=0.03, max_newton=6, held=None, reuse_jacobian=True,
                 jacobian_at_iterate=False, settle_step=1e-6):
        self.fun, self.jac, self.kl, self.ku = fun, jac, kl, ku
        self.rtol, self.atol = rtol, atol
        self.fixed_step = fixed_step
        self.check = check
        self.held = held
        self.reuse_jacobian = reuse_jacobian
        self.jacobian_at_iterate = jacobian_at_iterate
        self.settle_step = settle_step
        self._last = None
        self._dh = None
        self._slow = False
        self.h0, self.hmin, self.hmax = h0, hmin, hmax
        self.newton_tol, self.max_newton = newton_tol, max_newton
        self.stats = StepStats(steps=0, rejected=0, newton=0, rhs=0, jacobians=0, factorisations=0)

    # ------------------------------------------------------------------ helpers
    def _factor(self, jab, h):
        ab = (-D * h) * jab
        ab[self.kl + self.ku] += 1.0
        lu, piv, info = dgbtrf(ab, self.kl, self.ku, overwrite_ab=1)
        self.stats["factorisations"] += 1
        return (lu, piv) if info == 0 else None

    def _solve(self, fac, b):
        x, info = dgbtrs(fac[0], self.kl, self.ku, b, fac[1])
        return x

    def _f(self, y):
        self.stats["rhs"] += 1
        return self.fun(y)

    def _newton(self, fac, base, z, scale):
        """Solve z = base + d h f(z) by simplified Newton; returns (z, f(z)) or a failure reason.

        The returned f(z) is (z - base)/(d h), the value the stage equation assigns
        (saves an evaluation; the difference to f(z) is below the Newton tolerance).
        """
        prev = None
        for k in range(self.max_newton):
            fz = self._f(z)
            if not np.all(np.isfinite(fz)):
                return None, "non-finite right-hand side"
            res = z - base - self._dh * fz
            dz = self._solve(fac, -res)
            if self.held is not None:
                dz[self.held] = 0.0
            z = z + dz
            self.stats["newton"] += 1
            w = dz / scale
            nrm = math.sqrt(w.dot(w) / w.size)
            if not np.isfinite(nrm):
                return None, "non-finite Newton update"
            if self.jacobian_at_iterate:  # only then read, by the retry below (a finite update: z finite)
                self._last = z
            if prev is not None:
                rate = nrm / prev
                if rate >= 0.9:
                    return None, f"Newton iteration diverging (rate {rate:.2f})"
                if nrm * rate / (1 - rate) < self.newton_tol:
                    self._slow = self._slow or k >= 3
                    return (z, (z - base) / self._dh), None
            elif nrm < 1e-3 * self.newton_tol:
                return (z, (z - base) / self._dh), None
            prev = nrm
        return None, f"Newton iteration not converged in {self.max_newton} iterations"

    def _settle(self, jab, y, h, scale):
        """One backward-Euler step z = y + h f(z) (L-stable and free of f(y)), or None if Newton fails.

        After a RESTART the state is off the slow manifold: its stiffest modes (the rezoned rim)
        move at rates far beyond 1/h. TR-BDF2's trapezoidal stage uses f(y) explicitly and would
        aim at f(z) = -f(y), which such a mode cannot reach; backward Euler damps it instead, at a
        first-order error O(h) over one short step.
        """
        fac = self._factor(jab, h / D)
        if fac is None:
            return None
        self._dh = h
        out, _ = self._newton(fac, y, y.copy(), scale)
        return out

    # -------------------------------------------------------------- integration
    def integrate(self, y0, t0, t_end, on_step=None, stops=(), after_step=None):
        """Integrate from t0 to t_end; ``on_step(t0, y0, f0, t1, y1, f1)`` after each accepted step.

        Steps are shortened to land exactly on every time in `stops` (output
        times), so that saved states are step end points, not interpolants.
        ``after_step(t1, y1)``, called after `on_step`, may change switches that
        `fun` keeps frozen during a step (e.g. regime flags); it returns True if it
        did, and then f(y1) is re-evaluated and the Jacobian refreshed, so every
        step sees one smooth right-hand side and a consistent Jacobian. It may also
        overwrite y1 in place (a rezoned mesh) and return `RESTART`: the same refresh,
        and the next predictor starts afresh.
        Returns the final state y(t_end).
        """
        t, y = float(t0), np.array(y0, dtype=float)
        f = self._f(y)
        h = self.fixed_step or min(self.h0, t_end - t0)
        stops = np.sort(np.append(np.asarray(stops, dtype=float), t_end))
        eps = 1e-12 * max(1.0, abs(t_end))
        reason = "step size below the floor"
        h_free = h
        jab, fac, h_fac, fresh = None, None, None, False
        moved = False  # Jacobian already taken at a Newton iterate for this step (jacobian_at_iterate)
        y_prev, h_prev = None, None
        settle = False  # the next step is a backward-Euler step (after a RESTART)
        while t < t_end - eps:
            h = min(h_free, self.hmax)
            nxt = stops[np.searchsorted(stops, t + eps, side="right")]
            clipped = t + h >= nxt - 1e-3 * h
            if clipped:  # land on the stop (never leave a sliver)
                h = nxt - t
            if h < self.hmin:
                raise ConvergenceError(f"step size {h:.3g} below the floor {self.hmin:.3g}; last failure: {reason}", tau=t)
            scale = self.atol + self.rtol * np.abs(y)
            if jab is None:
                jab = self.jac(y)
                self.stats["jacobians"] += 1
                fresh, fac = True, None
            if fac is None or h != h_fac:
                fac, h_fac = self._factor(jab, h), h
            if fac is None:
                reason, h_free = "singular iteration matrix", h / 4
                self.stats["rejected"] += 1
                continue
            if settle:
                out = self._settle(jab, y, h, scale)
                if out is None:
                    if not fresh:
                        jab = None
                        continue
                    # leave it to TR-BDF2 and its own step control (a kinked law, e.g. yielding)
                    settle, fac = False, None
                    self.stats["rejected"] += 1
                    continue
                y1, f1 = out
                t_new = nxt if h == nxt - t else t + h
                if on_step is not None:
                    on_step(t, y, f, t_new, y1, f1)
                t, y, f = t_new, y1, f1
                self.stats["steps"] += 1
                settle, fac, h_free = False, None, 4 * h
                continue
            self._dh = D * h
            self._slow = False
            # stage 1: trapezoidal rule to t + gamma h
            # predictor: linear extrapolation of the previous step (follows the slow manifold)
            z0 = y + (GAMMA * h / h_prev) * (y - y_prev) if y_prev is not None else y.copy()
            out, reason = self._newton(fac, y + self._dh * f, z0, scale)
            if out is not None:
                yg, fg = out
                # stage 2: BDF2 to t + h, predictor: linear extrapolation through y, yg
                base = y + W * h * (f + fg)
                out, reason = self._newton(fac, base, y + (yg - y) / GAMMA, scale)
            if out is None:
                if not fresh:  # retry the same step with a fresh Jacobian
                    jab = None
                    continue
                if self.jacobian_at_iterate and not moved and self._last is not None:
                    jab, fac, moved = self.jac(self._last), None, True
                    self.stats["jacobians"] += 1
                    continue
                moved = False
                h_free = h / 4
                self.stats["rejected"] += 1
                continue
            y1, f1 = out
            bad = self.check(y1) if self.check is not None else None
            if bad is not None:
                reason, h_free = bad, h / 4
                self.stats["rejected"] += 1
                continue
            if self.fixed_step is None:
                est = h * (E_COEF[0] * f + E_COEF[1] * fg + E_COEF[2] * f1)
                est = self._solve(fac, est)
                scale1 = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y1))
                err = float(np.sqrt(np.mean((est / scale1) ** 2)))
                if not np.isfinite(err):
                    reason, h_free = "non-finite error estimate", h / 4
                    self.stats["rejected"] += 1
                    continue
                fac_h = 0.9 * err ** (-1.0 / 3.0) if err > 0 else 5.0
                if err > 1.0:
                    reason = f"local error {err:.3g} above tolerance"
                    h_free = h * max(0.2, fac_h)
                    self.stats["rejected"] += 1
                    continue
            t_new = nxt if h == nxt - t else t + h
            if on_step is not None:
                on_step(t, y, f, t_new, y1, f1)
            y_prev, h_prev = y, t_new - t
            t, y, f = t_new, y1, f1
            self.stats["steps"] += 1
            fresh, moved = False, False
            if not self.reuse_jacobian or self._slow:
                jab = None
            changed = after_step(t, y) if after_step is not None else False
            if changed:
                f, jab = self._f(y), None
                if changed is RESTART:
                    y_prev, settle = None, True
            if self.fixed_step is None:
                h_new = h * min(5.0, max(0.2, fac_h))
                h_free = max(h_new, h_free) if clipped else h_new
            else:
                h_free = self.fixed_step
            if settle:
                h_free = min(h_free, self.settle_step * max(1.0, abs(t)))
        return y


def hermite(t0, y0, f0, t1, y1, f1, t):
    """Cubic Hermite interpolant of a step at time t in [t0, t1]."""
    h = t1 - t0
    s = (t - t0) / h
    h00 = (1 + 2 * s) * (1 - s) ** 2
    h10 = s * (1 - s) ** 2
    h01 = s * s * (3 - 2 * s)
    h11 = s * s * (s - 1)
    return h00 * y0 + h10 * h * f0 + h01 * y1 + h11 * h * f1
