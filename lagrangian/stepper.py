"""`BiofilmStepper`: the frictional biofilm advanced over macro steps with an external nutrient (issue 27).

The same model (`lagrangian.model.ForceBalanceModel`: flat or compressible, either wrinkling
closure, either plastic law), the same integrator (`lagrangian.integrator.TRBDF2`) and the same
after-step hooks (`lagrangian.solver.StepHooks`: step state, growth switch-off, rezoning, growth
guards) as `lagrangian.solve`, but the nutrient is not the reduced 2D equation: each `advance`
takes a frozen surface concentration c_s(r) (`chemomech.coupling.SurfaceField`) and the growth at
node i is k_g(c_s(r_i)) at its current position (``ForceBalanceModel.source``; the c unknowns are
idle). Successive calls continue one run from where the last stopped (state, mesh, plastic history,
regime flags, step size); `snapshot` and `restore` let a coupling retry a macro step. `footprint`
is what the agar needs back (`chemomech.coupling.Footprint`).

With no source, ``ForceBalanceModel`` is unchanged (tests/test_coupled.py: `lagrangian.solve`'s
arrays are bit-identical to the commit before the hook).
"""

from __future__ import annotations

import numpy as np

from chemomech import Interrupted, ModelParameters, ParameterError
from chemomech.coupling import Footprint, SurfaceField

from .defaults import resolve
from .integrator import TRBDF2
from .mesh import graded_mesh
from .model import ForceBalanceModel
from .solver import StepHooks, _validate

__all__ = ["BiofilmStepper"]


class BiofilmStepper:
    """The force-balance biofilm from tau = 0, advanced macro step by macro step (module docstring).

    Parameters
    ----------
    params : chemomech.ModelParameters
        Physics (friction > 0; compressible, wrinkling and plastic films as in `lagrangian.solve`).
    tau_end : float
        The run's last time (sets the integrator's step floor and the growth switch-off, as in `solve`).
    nodes, grading, rtol, atol, growth_law, wrinkle_regime, rezone
        As for `lagrangian.solve` (None: the defaults row of the run's physics).
    """

    def __init__(self, params: ModelParameters, *, tau_end=5.0, nodes=None, grading=None, rtol=None, atol=None,
                 growth_law=None, wrinkle_regime=None, rezone=True):
        if not isinstance(params, ModelParameters):
            raise ParameterError("params", params, "a chemomech.ModelParameters")
        row, num = resolve(kinematic=False, critical_stress=params.critical_stress, nodes=nodes, grading=grading,
                           rtol=rtol)
        nodes, grading, rtol = num["nodes"], num["grading"], num["rtol"]
        tau_end, _, rtol, grading = _validate(params, tau_end, tau_end, nodes, grading, rtol, False, growth_law,
                                              None, atol)
        if wrinkle_regime is not None:
            params = params.replace(wrinkle_regime=wrinkle_regime)
        self.params, self.tau_end, self.defaults_row = params, tau_end, row
        self.settings = dict(nodes=int(nodes), grading=float(grading), rtol=rtol, atol=rtol if atol is None else atol,
                             wrinkle_regime=params.wrinkle_regime, defaults_row=row)
        law = growth_law if growth_law is not None else params.growth_law()
        self.law = law
        mesh = graded_mesh(int(nodes), grading)
        self.start_mesh = mesh
        self.model = ForceBalanceModel(mesh, params, law, wrinkle_regime=params.wrinkle_regime)
        m = self.model
        self.integ = TRBDF2(m.rhs, m.jac, m.kl, m.ku, rtol=rtol, atol=self.settings["atol"], check=m.check,
                            held=m.held, h0=min(1e-2, tau_end / 10), hmin=1e-9 * max(1.0, tau_end),
                            jacobian_at_iterate=params.plasticity is not None)
        self.hooks = StepHooks(m, params, law, tau_end, kinematic=False, rezone=bool(rezone), start_mesh=mesh)
        self.settings["rezone"] = self.hooks.rezone
        self.y = m.initial_state()
        self.t = 0.0
        self.h = self.integ.h0
        self.source = SurfaceField(np.array([0.0, 1.0]), np.ones(2), 0.0)
        if self.hooks.stepwise:
            m.update_regime(self.y)

    # ------------------------------------------------------------------ stepping
    def advance(self, tau_to: float, source: SurfaceField):
        """Advance to ``tau_to`` with growth k_g(c_s(r)) from the frozen field ``source`` (a `SurfaceField`)."""
        if not tau_to > self.t:
            raise ValueError(f"advance: tau_to = {tau_to} is not after tau = {self.t}")
        self.source = source
        self.model.source = source
        self.integ.h0 = self.h
        reached = [self.t]
        last = [self.h]
        eps = 1e-12 * max(1.0, tau_to)

        def on_step(t0, y0, f0, t1, y1, f1):
            reached[0] = t1
            if t1 < tau_to - eps:      # the landing step is clipped: keep the free step for the next call
                last[0] = t1 - t0

        p = self.params
        stops = (p.growth_until,) if self.t < p.growth_until < tau_to else ()
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            try:
                self.y = self.integ.integrate(self.y, self.t, tau_to, on_step, stops=stops, after_step=self.hooks)
            except KeyboardInterrupt:
                raise Interrupted(reached[0]) from None
        self.t = float(tau_to)
        self.h = last[0]
        return self

    def snapshot(self):
        """Everything `advance` changes (the arrays are replaced, never changed in place, except y: copied)."""
        m = self.model
        return (self.y.copy(), self.t, self.h, m.mesh, m.history, m.regime, m.law, self.hooks.jump_after,
                list(self.hooks.rezoned), self.source)

    def restore(self, snap):
        """Back to a `snapshot` (to retry a macro step)."""
        m = self.model
        y, self.t, self.h, m.mesh, m.history, m.regime, m.law, self.hooks.jump_after, rez, self.source = snap
        self.y = y.copy()
        self.hooks.rezoned[:] = rez
        m.source = self.source

    # ------------------------------------------------------------------ outputs
    @property
    def r_b(self) -> float:
        return float(self.y[-3])

    def footprint(self) -> Footprint:
        """The current positions of the nodes and the density 1/J_e = lambda_g^2/(F_rr F_tt) there."""
        m = self.model
        r, lam, _ = m.split(self.y)
        Frr, Ftt = m.nodal_stretch(r, lam)
        return Footprint(r.copy(), lam * lam / (Frr * Ftt), self.t)

    def fields(self) -> dict:
        """The nodal output fields of `lagrangian.solve` at the current state, c the source's c_s(r), and
        ``material_radius``, the nodes' R0 (the mesh changes when it rezones)."""
        out = self.model.fields(self.y)
        out["c"] = np.asarray(self.source(out["r"]), float)
        out["material_radius"] = self.model.mesh.nodes.copy()
        return out

    def __repr__(self):
        return f"BiofilmStepper(tau={self.t:g}, r_b={self.r_b:.6g}, nodes={self.model.N})"
