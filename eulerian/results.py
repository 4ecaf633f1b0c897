"""Diagnostics of a state (mass, interface, r_b) and the shared-schema result Dataset.

The biofilm radius is where the reference map crosses the rim, R0(r_b) = 1
(|chi| = 1), found by linear interpolation between cells; this is also where
phi = 1/2. The biofilm mass is M = int phi rho dA and the mass produced
int s dA, s = int 2 k_g phi rho dtau (cumulative at each lab point).
Fields that only make sense in the biofilm (v, stresses, stretches) are
stored as NaN where phi < 1/2 (documented in each variable's attributes);
R0, phase and c are stored everywhere.
"""

from __future__ import annotations

import numpy as np

from chemomech import anisotropy

from .model import PACK
from .domain import crossing  # noqa: F401 - re-exported (its home: eulerian.domain)

#: description of each transport scheme, stored in the result's attributes
TRANSPORT_NAMES = {"upwind": "first-order upwind (flux splitting)",
                   "muscl": "MUSCL (limited second-order upwinding with the cell velocity, van Albada limiter)"}

__all__ = ["make_measure", "build_dataset", "crossing", "material_frame"]


def _polar_profile(data, g, p, mem=None):
    from .polar import polar_diagnostics

    # a diverging run's state overflows here: the health checks report it, numpy need not warn
    with np.errstate(all="ignore"):
        return polar_diagnostics(data, g.discretization[0], p, mem)


def make_measure(g, p, grid):
    """Function data -> dict(mass, produced, width, r_b, min_slope, r_edge) for the health checks."""
    vol = g.cell_volumes
    eps = p[PACK["eps"]]
    if grid == "polar":
        r = g.axes_coords[0]
        dr = g.discretization[0]

        def measure(data, mem=None):
            from .polar import relabelled, rim_label, stored_stretches

            R0 = data[0]   # the label: R0, or X after a relabelling (`eulerian.polar.relabel`)
            rim = rim_label(mem)
            Rg = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
            slope = (Rg[2:] - Rg[:-2]) / (2 * dr)
            phi = 0.5 * (1.0 - np.tanh((R0 - rim) / slope / eps))
            lam2 = np.exp(2 * data[1])
            rho = np.ones_like(r) if p[PACK["kinematic"]] else lam2 * R0 * slope / r
            if relabelled(mem) and not p[PACK["kinematic"]]:
                f_rr, f_tt = stored_stretches(mem, R0)
                rho = rho / (f_rr * f_tt)
            rb = crossing(r, -R0, -rim)
            width = crossing(r, phi, 0.1) - crossing(r, phi, 0.9)
            inside = phi > 0.01
            return dict(mass=float(np.sum(phi * rho * vol)), produced=float(np.sum(data[3] * vol)),
                        width=float(width), r_b=float(rb), r_edge=float(rb),
                        min_slope=float(np.min(slope[inside])) if inside.any() else -1.0)

        measure.reads_memory = True   # `HealthTracker` hands it the memory (the relabelling's rows)
        return measure
    from .cartesian import cartesian_measure

    return cartesian_measure(g, p)


def build_result(health, g, eq, *, grid, params, eps, domain, method, dt, rtol, atol, wall, cells,
                 transport="upwind", integrator="py-pde", stats=None, wrinkle_regime="current", memories=None):
    """`chemomech.results.Result` in the shared schema from the recorded states.

    `memories`: the memory carried with the material at each saved state (von Mises history,
    previous-step regime flags), with which the fields are evaluated as the rate has them."""
    from chemomech.results import make_result

    from .polar import reference_map

    tau = np.asarray(health.times)
    p = eq.constants
    if grid == "polar":
        r = g.axes_coords[0]
        extra_keys = (("amplitude", "shape") if params.wrinkling else ()) + (
            ("plastic_strain",) if params.plasticity is not None else ())
        keys = ("R0", "phase", "c", "v", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt") + extra_keys
        arr = {k: np.empty((tau.size, r.size)) for k in keys}
        for j, data in enumerate(health.states):
            dg = _polar_profile(data, g, p, None if memories is None else memories[j])
            mask = np.where(dg["phi"] >= 0.5, 1.0, np.nan)
            arr["R0"][j] = reference_map(data, None if memories is None else memories[j])
            arr["phase"][j] = dg["phi"]
            arr["c"][j] = data[2]
            arr["v"][j] = dg["v"] * mask
            arr["growth_stretch"][j] = dg["lam"] * mask
            arr["vertical_stretch"][j] = dg["gamma"] * mask
            arr["sigma_rr"][j] = dg["sigma_rr"] * mask
            arr["sigma_tt"][j] = dg["sigma_tt"] * mask
            for k in extra_keys:
                arr[k][j] = _extra_field(k, dg, params) * mask
        dims = ("tau", "r")
        coords = {"tau": tau, "r": r}
    else:
        from .cartesian import cartesian_fields

        arr, coords = cartesian_fields(health, g, p)
        dims = ("tau", "x", "y")
        coords = {"tau": tau, **coords}
    outside = {"note": "NaN outside the biofilm (phase < 1/2)"}
    masked = ("v", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt", "amplitude", "shape",
              "plastic_strain", "wrinkle_phase")
    variables = {k: (dims, v, outside if k in masked else {}) for k, v in arr.items()}
    with np.errstate(invalid="ignore", divide="ignore"):
        alpha = anisotropy(arr["sigma_rr"], arr["sigma_tt"])
    alpha = np.where(np.isfinite(arr["sigma_rr"]), alpha, np.nan)
    variables["anisotropy"] = (dims, alpha, outside)
    series = lambda key: np.array([m[key] for m in health.metrics])
    rb_attrs = {}
    variables["mass"] = ("tau", series("mass"), {"long_name": "biofilm mass int phi rho dA", "units": "rho_0 R_b0^2"})
    variables["mass_produced"] = ("tau", series("produced"),
                                  {"long_name": "integrated growth int int 2 k_g phi rho dA dtau",
                                   "units": "rho_0 R_b0^2"})
    if "r_b_spread" in health.metrics[0]:
        variables["r_b_spread"] = ("tau", series("r_b_spread"),
                                   {"long_name": "max - min of r_b over 8 rays (axisymmetry defect)", "units": "R_b0"})
        variables["r_b_area"] = ("tau", series("r_b_area"), {"long_name": "sqrt(int phi dA / pi)", "units": "R_b0"})
        rb_attrs["note"] = "mean over 8 rays of the crossing |chi| = 1"
    variables["r_b"] = ("tau", series("r_b"), rb_attrs)
    variables["interface_width"] = ("tau", series("width"),
                                    {"long_name": "lab-frame distance phi = 0.9 -> 0.1", "units": "R_b0"})
    settings = dict(grid=grid, cells=int(cells), interface_width=float(eps), domain=float(domain),
                    method=method, dt=dt, rtol=rtol, atol=atol, transport=transport, integrator=integrator,
                    wrinkle_regime=wrinkle_regime)
    extra = dict(time_integrator=method if method != "explicit" else "explicit Euler (py-pde)",
                 transport_scheme=TRANSPORT_NAMES[transport],
                 force_balance="v = div(phi gamma sigma)/(xi phi) (algebraic in the state)")
    return make_result(solver="eulerian", coords=coords, variables=variables, params=params, settings=settings,
                       stats={"saved_states": len(health.times), **(stats or {})}, wall_time_s=wall, extra=extra)


def _extra_field(key, dg, params):
    """amplitude / shape of the wrinkle closure, or the plastic strain (von Mises: eps_bar_p after the
    return at the saved state; deformation theory: e - sigma_e), from polar diagnostics."""
    if key in ("amplitude", "shape", "plastic_strain") and key in dg:
        return dg[key]
    law = params.plastic_law()
    return law.plastic_strain(dg["F_rr"] / dg["lam"], dg["F_tt"] / dg["lam"])


def material_frame(ds, nodes: int = 201):
    """An Eulerian polar result seen in material coordinates: dims (tau, R0), R0 in [0, 1], r(tau, R0).

    The Lagrangian solver's layout (r a variable on (tau, R0), the rim R0 = 1 the last node),
    so that analyses written for it (e.g. the pattern boundaries of ``comparisons.wrinkles``,
    which recover the pre-stress from r, lambda_g and gamma) read an Eulerian run the same way.
    At each save, r(R0) inverts the monotone reference map R0(r) (linear interpolation; R0 = 1 at
    r_b), and each field is interpolated there from its cells inside the biofilm (held at its
    last inside value between the last cell with phase >= 1/2 and r_b).
    """
    import xarray as xr

    R0 = np.linspace(0.0, 1.0, nodes)
    rc = ds["r"].values
    taus = ds["tau"].values
    names = [k for k in ("v", "c", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt", "anisotropy",
                         "amplitude", "shape", "plastic_strain") if k in ds]
    r = np.empty((taus.size, nodes))
    out = {k: np.empty((taus.size, nodes)) for k in names}
    for j in range(taus.size):
        R = ds["R0"].values[j]
        rb = float(ds["r_b"].values[j])
        inside = rc < rb
        rr = np.interp(R0, np.concatenate([[0.0], R[inside], [1.0]]), np.concatenate([[0.0], rc[inside], [rb]]))
        r[j] = rr
        for k in names:
            f = ds[k].values[j]
            ok = np.isfinite(f)
            out[k][j] = np.interp(rr, rc[ok], f[ok])
    variables = {"r": (("tau", "R0"), r), **{k: (("tau", "R0"), v, ds[k].attrs) for k, v in out.items()},
                 "r_b": ("tau", ds["r_b"].values)}
    return xr.Dataset(variables, coords={"tau": taus, "R0": R0}, attrs=dict(ds.attrs, frame="material (from eulerian)"))
