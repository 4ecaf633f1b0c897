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

__all__ = ["make_measure", "build_dataset", "crossing", "cartesian_pattern"]


def crossing(x, f, level):
    """First x where f (decreasing through `level` from the left) crosses `level`; nan if none."""
    idx = np.nonzero((f[:-1] >= level) & (f[1:] < level))[0]
    if idx.size == 0:
        return np.nan
    i = idx[0]
    return x[i] + (f[i] - level) / (f[i] - f[i + 1]) * (x[i + 1] - x[i])


def _polar_profile(data, g, p):
    from .polar import polar_diagnostics

    return polar_diagnostics(data, g.discretization[0], p)


def make_measure(g, p, grid):
    """Function data -> dict(mass, produced, width, r_b, min_slope, r_edge) for the health checks."""
    vol = g.cell_volumes
    eps = p[PACK["eps"]]
    if grid == "polar":
        r = g.axes_coords[0]
        dr = g.discretization[0]

        def measure(data):
            R0 = data[0]
            Rg = np.concatenate([[-R0[0]], R0, [2 * R0[-1] - R0[-2]]])
            slope = (Rg[2:] - Rg[:-2]) / (2 * dr)
            phi = 0.5 * (1.0 - np.tanh((R0 - 1.0) / slope / eps))
            lam2 = np.exp(2 * data[1])
            rho = np.ones_like(r) if p[PACK["kinematic"]] else lam2 * R0 * slope / r
            rb = crossing(r, -R0, -1.0)
            width = crossing(r, phi, 0.1) - crossing(r, phi, 0.9)
            inside = phi > 0.01
            return dict(mass=float(np.sum(phi * rho * vol)), produced=float(np.sum(data[3] * vol)),
                        width=float(width), r_b=float(rb), r_edge=float(rb),
                        min_slope=float(np.min(slope[inside])) if inside.any() else -1.0)

        return measure
    from .cartesian import cartesian_measure

    return cartesian_measure(g, p)


def build_dataset(health, g, eq, *, grid, params, eps, domain, method, dt, rtol, atol, wall, cells):
    """xarray Dataset in the shared schema from the recorded states."""
    import xarray as xr

    from chemomech.results import finalize_dataset

    tau = np.asarray(health.times)
    p = eq.constants
    if grid == "polar":
        r = g.axes_coords[0]
        keys = ("R0", "phase", "c", "v", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt")
        arr = {k: np.empty((tau.size, r.size)) for k in keys}
        for j, data in enumerate(health.states):
            dg = _polar_profile(data, g, p)
            mask = np.where(dg["phi"] >= 0.5, 1.0, np.nan)
            arr["R0"][j] = data[0]
            arr["phase"][j] = dg["phi"]
            arr["c"][j] = data[2]
            arr["v"][j] = dg["v"] * mask
            arr["growth_stretch"][j] = dg["lam"] * mask
            arr["vertical_stretch"][j] = dg["gamma"] * mask
            arr["sigma_rr"][j] = dg["sigma_rr"] * mask
            arr["sigma_tt"][j] = dg["sigma_tt"] * mask
        dims = ("tau", "r")
        coords = {"tau": tau, "r": r}
    else:
        from .cartesian import cartesian_fields

        arr, coords = cartesian_fields(health, g, p)
        dims = ("tau", "x", "y")
        coords = {"tau": tau, **coords}
    ds = xr.Dataset({k: (dims, v) for k, v in arr.items()}, coords=coords)
    ds["anisotropy"] = (dims, anisotropy(arr["sigma_rr"], arr["sigma_tt"]))
    ds["anisotropy"] = ds["anisotropy"].where(np.isfinite(arr["sigma_rr"]))
    for k in ("v", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt", "anisotropy"):
        ds[k].attrs["note"] = "NaN outside the biofilm (phase < 1/2)"
    ds["r_b"] = ("tau", np.array([m["r_b"] for m in health.metrics]))
    ds["mass"] = ("tau", np.array([m["mass"] for m in health.metrics]))
    ds["mass"].attrs.update(long_name="biofilm mass int phi rho dA", units="rho_0 R_b0^2")
    ds["mass_produced"] = ("tau", np.array([m["produced"] for m in health.metrics]))
    ds["mass_produced"].attrs.update(long_name="integrated growth int int 2 k_g phi rho dA dtau",
                                     units="rho_0 R_b0^2")
    if "r_b_spread" in health.metrics[0]:
        ds["r_b_spread"] = ("tau", np.array([m["r_b_spread"] for m in health.metrics]))
        ds["r_b_spread"].attrs.update(long_name="max - min of r_b over 8 rays (axisymmetry defect)",
                                      units="R_b0")
        ds["r_b_area"] = ("tau", np.array([m["r_b_area"] for m in health.metrics]))
        ds["r_b_area"].attrs.update(long_name="sqrt(int phi dA / pi)", units="R_b0")
        ds["r_b"].attrs["note"] = "mean over 8 rays of the crossing |chi| = 1"
    ds["interface_width"] = ("tau", np.array([m["width"] for m in health.metrics]))
    ds["interface_width"].attrs.update(long_name="lab-frame distance phi = 0.9 -> 0.1", units="R_b0")
    extra = dict(grid=grid, cells=int(cells), interface_width=float(eps), domain=float(domain),
                 time_integrator=method if method != "explicit" else "explicit Euler (py-pde)",
                 dt=dt, rtol=rtol, atol=atol, wall_time_s=float(wall),
                 transport="first-order upwind (flux splitting)",
                 force_balance="v = div(phi gamma sigma)/(xi phi) (algebraic in the state)")
    return finalize_dataset(ds, solver="eulerian", params=params, extra=extra)


def cartesian_pattern(nfields, cells):
    from .cartesian import jacobian_pattern

    return jacobian_pattern(nfields, cells)
