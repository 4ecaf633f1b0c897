"""Eulerian phase-field solver of the biofilm chemo-mechanics model (docs/model.md section 6).

``from eulerian import solve``; see `eulerian.solver.solve`. The model and its
diffuse-domain form are documented in `eulerian.model`; the discretisations in
`eulerian.polar` (axisymmetric, `PolarSymGrid`) and `eulerian.cartesian`
(2D `CartesianGrid`). Heavy imports are lazy so that ``biofilm --help`` stays fast.
"""

__all__ = ["solve", "EulerianPolarPDE", "EulerianCartesianPDE"]


def __getattr__(name):
    if name == "solve":
        from .solver import solve

        return solve
    if name in ("EulerianPolarPDE", "EulerianCartesianPDE"):
        from . import pde_classes

        return getattr(pde_classes, name)
    raise AttributeError(f"module 'eulerian' has no attribute {name!r}")
