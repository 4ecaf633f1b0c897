"""Sweep tasks of the coupled figure (`comparisons.figures.coupled`): one frictional biofilm run on the
reduced 2D nutrient model or on the FiPy agar block, reduced to what the figure draws.

`coupled_point` runs the Lagrangian solver with its own (reduced) nutrient when ``agar`` is
``'reduced'``, else `comparisons.coupled.solve_coupled` on model ``agar`` ('B' thin, 'C' thick; SI
Table S1 via `chemomech.AGAR_MODELS`), with J_0 replaced by ``surface_uptake`` when given. The
result is a small JSON-able dict (`comparisons.sweep` caches it by its arguments): r_b(tau), the
flat run's onset series (`comparisons.studies.runs.onset_series`: the hoop pre-stress at the centre,
the edge and its maximum, which decide the first wrinkles for every sigma_c), the surface
concentration at the centre, and the profiles c(r) and k_g(r) at the requested times.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["AGARS", "coupled_point"]

#: the nutrient models of the coupled figure: the reduced 2D model and the two agar blocks
AGARS = ("reduced", "B", "C")


def coupled_point(*, friction, agar, surface_uptake=None, tau_end, save_every, nodes, times=(),
                  macro_step=None, dr=None, dz=None, agar_rtol=None):
    """One flat run (module docstring); ``times`` (tau) the saves whose profiles are kept; ``dr``, ``dz``,
    ``agar_rtol`` the agar's numerics (None: its row of `nutrient3d.defaults.TABLE`)."""
    from chemomech import AGAR_MODELS, ModelParameters

    from comparisons.studies.runs import onset_series

    if agar not in AGARS:
        raise ValueError(f"coupled_point: agar {agar!r}: allowed {', '.join(AGARS)}")
    params = ModelParameters(friction=float(friction))
    if agar == "reduced":
        from lagrangian import solve

        ds = solve(params, tau_end=tau_end, save_every=save_every, nodes=nodes)
        c_centre = ds["c"].values[:, 0]
        uptake = float("nan")
    else:
        from comparisons.coupled import MACRO_STEP, solve_coupled

        p = AGAR_MODELS[agar]
        if surface_uptake is not None:
            p = p.replace(surface_uptake=float(surface_uptake))
        ds = solve_coupled(params, p, tau_end=tau_end, save_every=save_every, nodes=nodes,
                           macro_step=MACRO_STEP if macro_step is None else macro_step, dr=dr, dz=dz,
                           agar_rtol=agar_rtol)
        c_centre = ds["c_center"].values
        uptake = float(p.surface_uptake)
    law = params.growth_law()
    tau = ds["tau"].values
    profiles = {}
    for t in times:
        k = int(np.argmin(np.abs(tau - t)))
        r, c = ds["r"].values[k], ds["c"].values[k]
        profiles[f"{float(t):g}"] = {"tau": float(tau[k]), "r": r.tolist(), "c": c.tolist(),
                                     "k_g": np.asarray(law.rate(c), float).tolist()}
    return {"status": "ok", "agar": agar, "friction": float(friction), "surface_uptake": uptake,
            "series": onset_series(ds), "c_centre": np.asarray(c_centre, float).tolist(), "profiles": profiles,
            "wall": float(ds.attrs.get("wall_time_s", math.nan))}
