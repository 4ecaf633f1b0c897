"""Cross-solver glue that the solver packages may not hold themselves.

The Eulerian solver sizes its fixed domain from an expected biofilm radius. It imports
no other solver, so the prediction by a coarse Lagrangian run (41 nodes, about 0.1 s;
it only sizes the domain and never enters the Eulerian solution) is made here and
handed in (`eulerian.solve(..., expected_radius=...)`).
"""

from __future__ import annotations

import functools

__all__ = ["expected_radius", "eulerian_solve"]


@functools.lru_cache(maxsize=64)
def expected_radius(params, tau_end: float) -> float:
    """r_b(tau_end) predicted by a coarse Lagrangian run (friction-free: the Eulerian bound)."""
    if params.friction <= 0:
        from eulerian.domain import kinematic_radius

        return kinematic_radius(params, float(tau_end))
    from lagrangian import solve

    ds = solve(params, tau_end=float(tau_end), save_every=float(tau_end), nodes=41, dataset=False)
    return float(ds["r_b"][-1])


def eulerian_solve(params=None, **options):
    """`eulerian.solve` with the domain sized from `expected_radius` unless given."""
    from chemomech import ModelParameters
    from eulerian import solve

    params = params if params is not None else ModelParameters()
    if options.get("expected_radius") is None:
        options["expected_radius"] = expected_radius(params, float(options.get("tau_end", 3.0)))
    return solve(params, **options)
