"""Default numerical settings and limits of the nutrient models (light module: no heavy imports)."""

#: default numerical settings of the production model (chosen by the convergence test)
DEFAULTS = {"dr": 0.025, "dz": 0.015, "ratio": 1.08, "rtol": 2.5e-4}
#: default numerical settings of the genuinely 3D check (`solve_box`)
BOX_DEFAULTS = {"dr": 0.1, "dz": 0.05, "ratio": 1.3}
#: the absolute time-error floor is ``ATOL_FACTOR * rtol`` unless ``atol`` is given
ATOL_FACTOR = 1e-3
#: largest spacings: the initial biofilm (radius 1) spans at least 4 cells, the depth at least 2
DR_LIMIT = 0.25
DZ_LIMIT = 0.5
#: bytes of memory per cell of a run (FiPy mesh, sparse LU fill, saved fields), measured upper bounds
BYTES_PER_CELL = {"axisymmetric": 6000, "plane": 3000, "column": 3000, "box": 20000}
