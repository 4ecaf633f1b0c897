"""Lagrangian solver: the flat axisymmetric chemo-mechanical biofilm model in material coordinates.

``from lagrangian import solve``; see `lagrangian.solver.solve` (docs/model.md sections 4 and 8).

Design (design orders: 2 in space, 2 in time)
---------------------------------------------
* `mesh`: nodes on R0 in [0, 1], geometric element sizes graded towards the rim
  (h_centre/h_rim = ``grading``, default 300: the rim material is stretched by
  F_rr ~ 400 at tau = 5).
* `model`: P1 finite elements with midpoint quadrature and lumped masses; the
  quasi-static velocity is eliminated by the lumped force balance; the nutrient
  equation in material coordinates; analytic banded Jacobian; the elasto-plastic laws of
  docs/model.md section 10 (von Mises history per element, frozen during a step).
* `kinematic`: the friction-free mode (area law, J_e = 1), model A of docs/model.md section 5.
* `integrator`: adaptive L-stable TR-BDF2 with banded LAPACK LU, Jacobian reuse,
  step rejection and `ConvergenceError` below a floor.
* `stepper`: `BiofilmStepper`, the same model and integrator advanced macro step by macro step
  with an external nutrient c_s(r) (the agar of `nutrient3d`, coupled in `comparisons.coupled`).
* `analysis`: post-processing for the figures (MSD against the velocity data, r*,
  anisotropy range, T_1).

Verification (tests/test_lagrangian*.py): observed orders 2.0 in space and time,
the free edge, alpha >= 0, volume and area bookkeeping, xi -> 0 uniform growth,
the kinematic area law at the nodes, model A against an independent
current-frame solver, the Jacobian against finite differences, and the SI III
stage I/II scalings as measured exponents.

The solver is imported lazily so that ``biofilm --help`` (which imports
`lagrangian.cli`) does not load scipy.
"""

from .defaults import DEFAULT_GRADING, DEFAULT_NODES, DEFAULT_RTOL

__all__ = ["solve", "save_times", "DEFAULT_NODES", "DEFAULT_GRADING", "DEFAULT_RTOL"]


def __getattr__(name):
    if name in ("solve", "save_times"):
        from . import solver

        return getattr(solver, name)
    raise AttributeError(f"module 'lagrangian' has no attribute {name!r}")
