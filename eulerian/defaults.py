"""Default numerical settings of the Eulerian solver (light module: no heavy imports).

Per grid: the grid spacing ``dr`` (polar: across the radius; Cartesian: per side) and
the interface width in cells, ``eps = eps_cells * dr``; the default integrator, the
transport scheme and its tolerances. ``LEGACY`` holds the settings of the earlier
scheme (first-order upwind transport, py-pde's restarted LSODA), which stays
selectable as ``transport='upwind'`` for side-by-side benchmarks.

Polar default (benchmarks/eulerian_bench.py, xi = 20, tau 0 -> 3, against the Lagrangian
solver with 801 nodes): the r_b error of the MUSCL scheme is set by eps, nearly
independent of dx (eps = dx: 9.2e-4 at 0.03, 7.3e-4 at 0.027, 6.3e-4 at 0.025, 4.1e-4 at
0.02), so the interface is as narrow as the grid resolves, eps = dx; dr = 0.025 keeps a
third below the 1e-3 bar (0.03 is within 8 % of it) for about 2 s (machine loaded).
"""

#: default numerical settings per grid (cells across the domain radius, eps in cells)
DEFAULTS = {
    "polar": dict(dr=0.025, eps_cells=1.0, method="LSODA", transport="muscl", integrator="banded"),
    "cartesian": dict(dr=0.08, eps_cells=1.6, method="runge-kutta", transport="upwind", integrator="py-pde"),
}
#: the earlier polar scheme, selected by ``transport='upwind'`` (settings of the 2026 default run)
LEGACY = {"polar": dict(dr=0.02, eps_cells=2.0, method="LSODA", transport="upwind", integrator="py-pde")}
DEFAULT_RTOL = 1e-5
DEFAULT_ATOL = 1e-8
METHODS = ("LSODA", "BDF", "Radau", "explicit", "runge-kutta")
TRANSPORTS = ("muscl", "upwind")
#: 'banded': scipy's LSODA called once over the run on the interleaved state with its true banded
#: Jacobian (polar grid); 'py-pde': py-pde's ScipySolver (restarted at each saved time)
INTEGRATORS = ("banded", "py-pde")
