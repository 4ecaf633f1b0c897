"""Settings of the velocity-profile fit (`comparisons.fitting`), in a light module.

The command line reads its help text from these constants without importing numpy.
"""

from __future__ import annotations

import dataclasses

__all__ = ["FRICTION_RANGE", "UPTAKE_RANGE", "NEAR_FRACTION", "MAX_BOOTSTRAP", "FitSettings", "FULL", "QUICK"]

#: grid box of the fit (SI Table S2 gives xi in 2-200; the paper's optimum, 20 and 2, lies inside)
FRICTION_RANGE = (5.0, 80.0)
UPTAKE_RANGE = (0.5, 8.0)
#: the near-optimal region is MSD <= (1 + NEAR_FRACTION) MSD*
NEAR_FRACTION = 0.1
#: the largest number of bootstrap replicates the command line accepts
MAX_BOOTSTRAP = 100_000


@dataclasses.dataclass(frozen=True)
class FitSettings:
    """Resolution of the fit.

    Parameters
    ----------
    grid : (int, int)
        Grid points in ``xi`` and ``Q_0`` (log-spaced over `FRICTION_RANGE`, `UPTAKE_RANGE`).
    nodes : int
        Mesh nodes of each Lagrangian run (docs/model.md section 4).
    xatol : float
        Nelder-Mead tolerance on ``ln xi`` and ``ln Q_0``.
    maxiter : int
        Largest number of Nelder-Mead iterations.
    stencil : int
        Points per direction of the local stencil around the optimum.
    halfwidth : float
        Initial half-width of the stencil in ``ln xi`` and ``ln Q_0``.
    widenings : int
        How often a direction of the stencil may be doubled while the near-optimal region
        reaches its edge.
    bootstrap : int
        Bootstrap replicates.
    """

    grid: tuple = (17, 17)
    nodes: int = 101
    xatol: float = 2e-3
    maxiter: int = 200
    stencil: int = 9
    halfwidth: float = 0.25
    widenings: int = 3
    bootstrap: int = 400


FULL = FitSettings()
QUICK = FitSettings(grid=(4, 4), nodes=31, xatol=5e-2, maxiter=10, stencil=4, halfwidth=0.4, widenings=0,
                    bootstrap=100)
