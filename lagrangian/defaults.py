"""Default numerical settings of the Lagrangian solver (light module: no heavy imports).

Chosen with `benchmarks/lagrangian_convergence.py`: the default scene (xi = 20,
tau 0 -> 5) meets a relative error below 2e-3 in r_b(5) and sigma_tt(0, 5)
against the finest run of the ladder.
"""

DEFAULT_NODES = 101
DEFAULT_GRADING = 300.0
DEFAULT_RTOL = 3e-5
