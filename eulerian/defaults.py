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

Cartesian row: not chosen yet; the table keeps the earlier setting (dr 0.08, eps 1.6 dr, upwind), which
scored 1.2e-2 (upwind) and 1.3e-2 (MUSCL) against the 1e-2 target at tau = 0.5
(`comparisons.studies.TARGETS['eulerian-cartesian']`). Cost law measured to tau = 3 (scipy's RK23,
rtol 1e-5, eps = dr; 2-core machine shared with three other jobs, load average 6-9, process CPU
times): at dr = 0.16 (78^2 cells) upwind 393 s CPU (26.9k rhs calls, 8.9k steps), MUSCL 414 s (26.6k
rhs, 8.8k steps): the same cost; the step is set by stability and shrinks as the colony grows (92 steps
to tau = 0.5, 8.8k to tau = 3). To tau = 1: 1035 steps at dr = 0.1 against 603 at 0.16 (~1/dr), so
the cost grows as ~dr^-3 (cells x steps): ~1.6e3 s CPU at dr = 0.1, ~3e3 s at 0.08. The r_b error
against the Lagrangian solver (801 nodes), tau = 0.5, 1, ..., 3: at dr = 0.16 upwind -1.8e-2, -8.9e-3,
-4.5e-4, +7.3e-3, +1.4e-2, +2.0e-2; MUSCL -2.0e-2, -1.3e-2, -6.9e-3, -1.1e-3, +2.8e-3, +5.4e-3: the
early error is set by eps (as on the polar grid: 2.0e-2 at eps = 0.16 is the polar front's 3.0e-3 at
eps = 0.06 scaled as eps^1.9), the late one by the transport (MUSCL's 4x smaller at tau = 3). At
dr = eps = 0.1, MUSCL (120^2 cells), to tau = 3: -8.65e-3, -4.95e-3, -1.07e-3, +1.59e-3, +3.33e-3,
+4.33e-3: it meets the target (8.65e-3, set at tau = 0.5 by eps) in 1343 s CPU (2235 s wall, load
average 4-9), the cost law's ~dr^-3 (400 s x 1.6^3 = 1.6e3 s); its late error fell only from 5.4e-3
(order ~0.5 in dr at eps = dr). Not measured: dr = 0.12 (eps^1.9 scaling predicts ~1.2e-2 at tau =
0.5, missing the target), upwind at 0.1, and the current row to tau = 3; so the family's choice (the
cheapest point meeting the target; dr = eps = 0.1 MUSCL if 0.12 misses) is left to
``benchmarks/choose_defaults.py --models eulerian-cartesian``. `ScipySolver` BDF with the sparse
Jacobian pattern (rtol 1e-4, dr 0.16) had not finished after 220 s CPU (stopped).
"""

#: the grid spacing and interface width per grid, chosen by ``benchmarks/choose_defaults.py``
#: (polar: the cheapest point of the accuracy-cost front that meets the scene's target,
#: `comparisons.studies.TARGETS['eulerian-polar']`; cartesian: not chosen yet, the earlier setting; a row
#: may name its ``transport``, which `DEFAULTS` reads)
# BEGIN TABLE (written by benchmarks/choose_defaults.py)
TABLE = {
    "polar": {"dr": 0.03, "eps_cells": 1.0},
    "cartesian": {"dr": 0.08, "eps_cells": 1.6},
}
# END TABLE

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
#: Jacobian (polar grid); 'py-pde': py-pde's ScipySolver (restarted at each saved time)
INTEGRATORS = ("banded", "py-pde")
