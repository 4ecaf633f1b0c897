"""scipy's BDF with its Newton matrix factored rarely: a sparse LU kept across steps as a GMRES preconditioner.

`scipy.integrate.BDF` factors its Newton matrix I - c J (c = h / alpha_k) with `splu` whenever the
step size or the order changes, or the Jacobian is re-evaluated: on the Cartesian grid (5 n^2
unknowns, the 5 x 5 MUSCL stencil) that is 0.6-3.3 s per factorisation, and it changed at nearly
every step (`benchmarks/cartesian_implicit.py`). `ReusedLUBDF` is that BDF (its order and step
control, error estimate, dense output and Newton iteration unchanged) with the linear solves of the
Newton iteration done by `KeptFactor`: the LU of the last factored Newton matrix is kept; a solve
with the same matrix is a direct LU solve; a solve with another one (a new step size, order or
Jacobian) is restarted GMRES on the current matrix, preconditioned by the kept LU (its eigenvalues
cluster near 1 on the non-stiff modes and near c_new / c_old on the stiff ones, so a few iterations
suffice for step ratios of a few). The kept LU is replaced when GMRES fails to reach `krylov_rtol` in `max_krylov` iterations
(the solve is then direct with the new LU), and at the next Newton matrix BDF asks for after a
solve that needed more than `refresh_after` iterations.
An inexact linear solve is an inexact Newton step, which BDF's convergence test judges as before.
With ``kind='ilu'`` the kept factorisation is an incomplete LU (`spilu`), cheaper to factor and to
apply, so every solve is GMRES (see `KeptFactor`); the Cartesian path uses it.

It uses BDF's ``lu`` and ``solve_lu`` instance hooks (public attribute names set in
`scipy.integrate.BDF.__init__`, in place since scipy 1.0; tests/test_eulerian_cartesian_implicit.py
checks that they are still called). Counts: ``factorisations`` (LU), ``krylov`` (GMRES iterations),
``direct`` (direct solves), ``requests`` (Newton matrices BDF asked for).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import BDF
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import LinearOperator, gmres, spilu, splu

__all__ = ["KeptFactor", "ReusedLUBDF"]


class KeptFactor:
    """The Newton-matrix solves of `ReusedLUBDF`: one factorisation kept as long as it preconditions well.

    ``kind='lu'``: a complete sparse LU (`splu`), exact for the matrix it is of; ``'ilu'``: an
    incomplete LU (`spilu`, ``drop_tol``, ``fill_factor``), ~10x cheaper to factor and to apply on
    the Cartesian grid's Newton matrix (80^2 cells: 0.15 s and 1.6 ms against 1.4 s and 13 ms) but a
    preconditioner only, so every solve is GMRES; if GMRES fails with a fresh ILU the solve falls back
    to a complete LU.
    """

    def __init__(self, max_krylov: int = 12, krylov_rtol: float = 1e-3, refresh_after: int = 10, *,
                 kind: str = "lu", drop_tol: float = 1e-4, fill_factor: float = 10.0):
        if kind not in ("lu", "ilu"):
            raise ValueError(f"kind: 'lu' or 'ilu', not {kind!r}")
        self.max_krylov, self.krylov_rtol, self.refresh_after = int(max_krylov), float(krylov_rtol), int(refresh_after)
        self.kind, self.drop_tol, self.fill_factor = kind, float(drop_tol), float(fill_factor)
        self.stale = False
        self.A = None      # the matrix the kept factorisation is of
        self.lu_ = None
        self.exact = False  # the kept factorisation is a complete LU
        self.counts = {"factorisations": 0, "krylov": 0, "direct": 0, "requests": 0}

    def _factor(self, A, complete=None):
        self.counts["factorisations"] += 1
        self.stale = False
        complete = self.kind == "lu" if complete is None else complete
        if complete:
            # minimum degree on A^T + A: 3.9e6 entries in L + U against COLAMD's 6.3e6 on the Cartesian
            # grid's Newton matrix (80^2 cells, MUSCL), a faster solve for a 20 % dearer factorisation
            self.lu_ = splu(csc_matrix(A), permc_spec="MMD_AT_PLUS_A")
        else:
            self.lu_ = spilu(csc_matrix(A), drop_tol=self.drop_tol, fill_factor=self.fill_factor)
        self.A, self.exact = A, complete

    def lu(self, A):
        """BDF's ``lu`` hook: the handle of Newton matrix A (factored only if nothing is kept yet)."""
        self.counts["requests"] += 1
        if self.lu_ is None or self.stale:
            self._factor(A)
        return A

    def _gmres(self, A, b):
        n = b.shape[0]
        M = LinearOperator((n, n), matvec=self.lu_.solve, dtype=float)
        its = [0]

        def count(_):
            its[0] += 1

        x, info = gmres(A, b, M=M, rtol=self.krylov_rtol, atol=0.0, restart=self.max_krylov, maxiter=1,
                        callback=count, callback_type="pr_norm")
        self.counts["krylov"] += its[0]
        return (x if info == 0 and np.all(np.isfinite(x)) else None), its[0]

    def solve_lu(self, A, b):
        """BDF's ``solve_lu`` hook: A^-1 b, directly if the kept LU is A's, else preconditioned GMRES."""
        if not (self.exact and A is self.A):
            x, its = self._gmres(A, b)
            if x is not None:
                if its > self.refresh_after:
                    self.stale = True   # converged, but slowly: the next Newton matrix is factored
                return x
            # the kept factorisation no longer preconditions A: factor A and keep it instead
            if self.kind == "ilu" and A is not self.A:
                self._factor(A)
                x, _ = self._gmres(A, b)
                if x is not None:
                    return x
            self._factor(A, complete=True)
        self.counts["direct"] += 1
        return self.lu_.solve(b)


class ReusedLUBDF(BDF):
    """`scipy.integrate.BDF` with a sparse Jacobian whose Newton solves go through a `KeptFactor`.

    Arguments as `scipy.integrate.BDF` (``jac`` returning a sparse matrix), plus ``max_krylov`` and
    ``krylov_rtol`` of the `KeptFactor`; ``self.factor.counts`` holds the linear-algebra counts.
    """

    def __init__(self, fun, t0, y0, t_bound, *, max_krylov=12, krylov_rtol=1e-3, refresh_after=10, kind="lu",
                 drop_tol=1e-4, fill_factor=10.0, **kw):
        super().__init__(fun, t0, y0, t_bound, **kw)
        self.factor = KeptFactor(max_krylov, krylov_rtol, refresh_after, kind=kind, drop_tol=drop_tol,
                                 fill_factor=fill_factor)
        self.lu = self.factor.lu
        self.solve_lu = self.factor.solve_lu
