"""Lagrangian solver: the flat axisymmetric chemo-mechanical biofilm model in material coordinates.

``from lagrangian import solve``; see `lagrangian.solver.solve` (SPEC sections 3 and 7).
"""

from .solver import DEFAULT_GRADING, DEFAULT_NODES, DEFAULT_RTOL, save_times, solve

__all__ = ["solve", "save_times", "DEFAULT_NODES", "DEFAULT_GRADING", "DEFAULT_RTOL"]
