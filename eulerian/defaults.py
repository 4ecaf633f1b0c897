"""Default numerical settings of the Eulerian solver (light module: no heavy imports).

Per grid: the grid spacing ``dr`` (polar: across the radius; Cartesian: per side) and
the interface width in cells, ``eps = eps_cells * dr``; the default integrator, the
transport scheme and its tolerances. ``LEGACY`` holds the settings of the earlier
scheme (first-order upwind transport, py-pde's restarted LSODA), which stays
selectable as ``transport='upwind'`` for side-by-side benchmarks.

Polar default: the row of `TABLE`, chosen by ``benchmarks/choose_defaults.py --models
eulerian-polar`` as the cheapest point of the accuracy-cost front that meets the scene's target
(1e-3 relative in r_b(tau), tau = 0.5..3, against the Lagrangian solver with 801 nodes;
`comparisons.studies.TARGETS`). Its front, measured on the 2-core machine (load average 1.4-2):
MUSCL with eps = dx scores 3.0e-3 (dx 0.06, 0.25 s), 1.4e-3 (0.04, 0.44 s), 7.7e-4 (0.03,
0.73 s: chosen), 5.3e-4 (0.025, 1.1 s), 3.4e-4 (0.02, 2.0 s); eps = 2 dx is off the front
(the r_b error is set by eps, nearly independent of dx), and so is the earlier upwind scheme
(1.9e-3 at dx 0.02, eps 0.04, 247 s). ``benchmarks/eulerian_bench.py --part compare``, every
save tau = 0.1..3: r_b error 9.2e-4 at the chosen row, in 1.19 s against 106 s for the earlier
default (load average 2.8).

Cartesian row: chosen by ``benchmarks/choose_defaults.py --models eulerian-cartesian`` on its family
(target 1e-2 relative in r_b(tau), tau = 0.5..3, against the Lagrangian solver with 801 nodes,
`comparisons.studies.TARGETS['eulerian-cartesian']`): MUSCL transport at dr = eps = 0.1 (120^2 cells).
The family, to tau = 3 with scipy's RK23 (rtol 1e-5), max r_b error and the solver's wall time
(2-core machine, two family points at a time beside other work, load average 2-5: the walls are
inflated about 2x over the process CPU times):

=========================  ==========  =========  ============================
dr, eps, transport          error       wall       r_b error at tau = 0.5 .. 3
=========================  ==========  =========  ============================
0.16, 0.16, MUSCL           2.0e-2      403 s      -2.0e-2 ... +5.4e-3
0.16, 0.16, upwind          2.0e-2      288 s      -1.8e-2 ... +2.0e-2
0.12, 0.12, upwind          1.7e-2      762 s      -1.0e-2 ... +1.7e-2
0.12, 0.12, MUSCL           1.2e-2      994 s      -1.2e-2 ... +5.0e-3
0.10, 0.10, MUSCL           8.65e-3     2687 s     -8.65e-3 ... +4.3e-3: chosen
0.08, 0.128, upwind         1.29e-2     5081 s     -1.19e-2 ... +1.29e-2: the earlier row
=========================  ==========  =========  ============================

The early error (tau = 0.5) is set by the interface width eps (as on the polar grid: ~eps^1.9), the late
one by the transport: upwind's grows to +1.3e-2 - +2.0e-2 by tau = 3, MUSCL's stays below 5.4e-3. The
earlier row (dr 0.08, eps 1.6 dr, upwind) misses the target at both ends and costs ~1.9x the chosen
point. The cost grows as ~dr^-3 (cells x steps: the explicit step is set by stability and shrinks as the
colony grows, 92 steps to tau = 0.5, 8.8k to tau = 3 at dr = 0.16). `ScipySolver` BDF with the sparse
Jacobian pattern (rtol 1e-4, dr 0.16) had not finished after 220 s CPU (stopped).
"""

import json as _json
from pathlib import Path as _Path

#: the table file, written by ``benchmarks/choose_defaults.py`` (JSON: {"rows": {row: {setting: value}}})
TABLE_FILE = _Path(__file__).with_name("defaults.json")
#: the grid spacing and interface width per grid, chosen by ``benchmarks/choose_defaults.py``
#: (polar: the cheapest point of the accuracy-cost front that meets the scene's target,
#: `comparisons.studies.TARGETS['eulerian-polar']`; cartesian: the same on its family, the module
#: docstring; a row may name its ``transport``, which `DEFAULTS` reads)
TABLE = _json.loads(TABLE_FILE.read_text())["rows"]

#: default numerical settings per grid (cells across the domain radius, eps in cells)
DEFAULTS = {
    "polar": dict(TABLE["polar"], method="LSODA", transport="muscl", integrator="banded"),
    # the row may name its transport (``benchmarks/choose_defaults.py`` writes the chosen point's); else upwind
    "cartesian": {**dict(method="runge-kutta", transport="upwind", integrator="py-pde"), **TABLE["cartesian"]},
}
#: the earlier polar scheme, selected by ``transport='upwind'`` (settings of the 2026 default run)
LEGACY = {"polar": dict(dr=0.02, eps_cells=2.0, method="LSODA", transport="upwind", integrator="py-pde")}
DEFAULT_RTOL = 1e-5
DEFAULT_ATOL = 1e-8
METHODS = ("LSODA", "BDF", "Radau", "explicit", "runge-kutta")
TRANSPORTS = ("muscl", "upwind")
#: 'banded': scipy's LSODA called once over the run on the interleaved state with its true banded
#: Jacobian (polar grid); 'py-pde': py-pde's ScipySolver (restarted at each saved time); 'sparse': scipy's
#: BDF (or Radau) over the run with the grouped-difference sparse Jacobian of the compiled rate (Cartesian
#: grid, `eulerian.solver._integrate_sparse_cartesian`)
INTEGRATORS = ("banded", "py-pde", "sparse")
