"""py-pde `PDEBase` subclasses of the diffuse-domain Eulerian model.

Each class has a numpy `evolution_rate` (the readable reference) and a
`make_evolution_rate(state, backend)` that returns the numba-compiled
right-hand side for the numba backend (py-pde 0.59 ignores an override of
`_make_pde_rhs_numba`; see docs/model.md section 13). The compiled rhs raises
`FloatingPointError` on a non-finite result when ``on_nonfinite='raise'``
(explicit steppers: py-pde's adaptive stepper would otherwise retry a NaN
step at dt_min forever, measured). With ``on_nonfinite='reject'`` (scipy's
implicit integrators) non-finite entries are replaced by 1e20, so that a
Newton iterate or trial step that leaves the admissible states (a folded
map) fails the error test and the step is retried smaller, instead of py-pde
aborting the run on NaN. The equations are in
`eulerian.model`, `eulerian.polar` and `eulerian.cartesian`.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from pde import PDEBase

from chemomech import ModelParameters

from .model import pack_parameters

__all__ = ["EulerianPolarPDE", "EulerianCartesianPDE"]


@nb.njit(error_model="numpy", cache=True)
def _guard_nonfinite(out, reject):
    """Raise on a non-finite rhs, or (``reject``) replace its non-finite entries by 1e20 (see module doc).

    A plain loop over the entries: ``np.all(np.isfinite(out))`` compiled about 0.9 s slower (cold,
    2-core VM), for the same answer.
    """
    flat = out.ravel()
    for k in range(flat.size):
        if not np.isfinite(flat[k]):
            if not reject:
                raise FloatingPointError("non-finite right-hand side")
            flat[k] = 1e20
    return out


def _backend_name(backend) -> str:
    return backend if isinstance(backend, str) else getattr(backend, "name", str(backend))


class _EulerianBase(PDEBase):
    """Common part: parameters, packed constants and the numpy/numba dispatch."""

    explicit_time_dependence = False
    complex_valued = False

    def __init__(self, params: ModelParameters, *, interface_width: float, on_nonfinite: str = "raise",
                 python_caller: bool = False, kernel: str | None = None, transport: str = "upwind",
                 wrinkle_regime: str = "current"):
        super().__init__()
        self.on_nonfinite = on_nonfinite
        #: the rhs implementation: 'numba' (compiled kernels) or 'numpy' (the slow reference);
        #: None follows the backend py-pde asks for. Independent of the backend py-pde compiles
        #: its own stepper with.
        self.kernel = kernel
        #: the rhs is called from Python (scipy's integrators): skip compiling a closure around
        #: the cached kernel (2-7 s per solve, measured) and call the kernel directly
        self.python_caller = python_caller
        self.params = params
        self.interface_width = float(interface_width)
        #: transport scheme of the advected fields ('upwind' or 'muscl', `eulerian.model.TRANSPORT_CODES`)
        self.transport = transport
        self.wrinkle_regime = wrinkle_regime
        self.constants = pack_parameters(params, self.interface_width, transport=transport,
                                         wrinkle_regime=wrinkle_regime)

    def evolution_rate(self, state, t: float = 0):
        out = state.copy()
        out.data[...] = self._numpy_rate(state.data, state.grid)
        return out

    def make_evolution_rate(self, state, backend):
        grid = state.grid
        if (self.kernel or _backend_name(backend)) != "numba":
            numpy_rate = self._numpy_rate

            def rhs_numpy(data, t):
                return numpy_rate(data, grid)

            return rhs_numpy
        return self._numba_rate(grid)


class EulerianPolarPDE(_EulerianBase):
    """Axisymmetric diffuse-domain model on a `PolarSymGrid` (see `eulerian.polar`).

    Parameters
    ----------
    params : ModelParameters
        Physical parameters (the laws listed in `eulerian.model.check_supported`).
    interface_width : float
        eps, lab-frame width of the diffuse interface (units of R_b0).
    transport : {'upwind', 'muscl'}
        Transport scheme of R0 and q (`eulerian.polar`).
    """

    def _numpy_rate(self, data, grid):
        from .polar import polar_rate_numpy

        return polar_rate_numpy(data, grid.discretization[0], self.constants)

    def _numba_rate(self, grid):
        from .polar import no_memory, polar_rate_numba

        dr = float(grid.discretization[0])
        p = self.constants.copy()
        mem = no_memory()   # py-pde's paths run the physics without a memory only (see `eulerian.solver`)

        # numba freezes arrays a compiled closure captures as read-only constants, and a captured
        # bool as a literal: each would be a new signature of the kernel (a second compile of the
        # whole rate, 8-12 s cold). The closure passes writable C-contiguous copies and a run-time flag.
        reject = np.array([self.on_nonfinite == "reject"])

        def rhs(data, t):
            x = np.ascontiguousarray(data)
            out = polar_rate_numba(x, dr, p.copy(), np.empty_like(x), mem.copy())
            return _guard_nonfinite(out, reject[0])

        return rhs if self.python_caller else nb.njit(error_model="numpy")(rhs)


class EulerianCartesianPDE(_EulerianBase):
    """2D diffuse-domain model on a `CartesianGrid`, no symmetry assumed (see `eulerian.cartesian`).

    Parameters
    ----------
    params : ModelParameters
        Physical parameters (what `eulerian.cartesian` implements).
    interface_width : float
        eps, lab-frame width of the diffuse interface (units of R_b0).
    """

    def _numpy_rate(self, data, grid):
        from .cartesian import cartesian_rate_numpy

        return cartesian_rate_numpy(data, grid, self.constants)

    def _numba_rate(self, grid):
        from .cartesian import cartesian_rate_numba

        dx, dy = (float(h) for h in grid.discretization)
        x0, y0 = (float(a[0]) for a in grid.axes_bounds)
        p = self.constants.copy()

        reject = np.array([self.on_nonfinite == "reject"])   # as on the polar grid: no new signatures

        def rhs(data, t):
            x = np.ascontiguousarray(data)
            out = cartesian_rate_numba(x, dx, dy, x0, y0, p.copy(), np.empty_like(x))
            return _guard_nonfinite(out, reject[0])

        return rhs if self.python_caller else nb.njit(error_model="numpy")(rhs)
