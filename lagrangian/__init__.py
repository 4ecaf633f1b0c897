"""Lagrangian solver: the flat axisymmetric chemo-mechanical biofilm model in material coordinates.

``from lagrangian import solve``; see `lagrangian.solver.solve` (SPEC sections 3 and 7).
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
