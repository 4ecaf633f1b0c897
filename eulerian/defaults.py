"""Default numerical settings of the Eulerian solver (light module: no heavy imports).

Per grid: the grid spacing ``dr`` (polar: across the radius; Cartesian: per side) and
the interface width in cells, ``eps = eps_cells * dr``; the default integrator and its
tolerances.
"""

#: default numerical settings per grid (cells across the domain radius, eps in cells)
DEFAULTS = {
    "polar": dict(dr=0.02, eps_cells=2.0, method="LSODA"),
    "cartesian": dict(dr=0.08, eps_cells=1.6, method="runge-kutta"),
}
DEFAULT_RTOL = 1e-5
DEFAULT_ATOL = 1e-8
METHODS = ("LSODA", "BDF", "Radau", "explicit", "runge-kutta")
