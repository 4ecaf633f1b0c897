r"""The agar nutrient models of SPEC section 4 and their result datasets.

All four solve the same physics (see `nutrient3d.stepper`):

.. math::

    \partial_\tau c = D \nabla^2 c \ \text{in the agar}, \qquad
    -D\,\partial_z c = J_0\,\phi(c) \text{ at } z = 0,\ r < r_b(\tau), \qquad
    \frac{dr_b}{d\tau} = \frac{1}{r_b}\int_0^{r_b} k_a(c(r, 0))\,r\,dr,

zero flux elsewhere, c(tau = 0) = 1, r_b(0) = 1, k_a = 2 phi(c) (SPEC 4), on

* `solve_axisymmetric`: the (r, z) cylinder [0, R_s] x [-H_s, 0] (production model; B and C);
* `solve_box`: a genuinely 3D quarter cylinder on a Cartesian `Grid3D` (check of the reduction);
* `solve_column`: the 1D vertical column of Fig. S2C (a uniformly covered surface);
* `solve_plane`: the depth-averaged plane model of the thin-agar limit,
  dc/dtau = D lap c - (J_0/H_s) phi(c) under the biofilm, zero flux at R_s.

Each returns the shared result schema (SPEC 7): ``c`` on (tau, r, z) (box: x, y, z),
``c_surface`` on (tau, r) (box: x, y), ``c_center(tau)`` = c(0, 0, tau) (the surface value over
the axis cell, second order in dr),
``uptake_total(tau)``, ``r_b(tau)``, plus ``nutrient_total(tau)`` (the nutrient left in the
agar) and the run statistics as attributes.

The fine radial band [r_lo, r_hi] must contain the rim for the whole run. When ``r_band``
is not given, a coarse pre-run (spacing x4, tolerance x10) finds r_b(tau_end) and the band
is [0.9, r_b(tau_end) + 0.3]; a rim leaving the band anyway makes the run restart with a
wider band.
"""

from __future__ import annotations

import math
import time

import numpy as np

from chemomech import ParameterError
from chemomech.errors import check_positive

from .meshes import axisymmetric_geometry, box_geometry, column_geometry, plane_geometry
from .stepper import NutrientStepper, RimOutsideBand

__all__ = ["solve", "solve_axisymmetric", "solve_box", "solve_column", "solve_plane", "DEFAULTS"]

#: default numerical settings of the production model (chosen by the convergence test)
DEFAULTS = {"dr": 0.025, "dz": 0.015, "ratio": 1.08, "tol": 2.5e-4}


def _save_times(tau_end, save_every):
    check_positive("tau_end", tau_end)
    check_positive("save_every", save_every)
    n = int(math.floor(tau_end / save_every + 1e-9))
    t = np.arange(n + 1) * save_every
    if t[-1] < tau_end - 1e-12:
        t = np.append(t, tau_end)
    return t


def _surface_values(st, c, r_b):
    """Surface concentration seen by the biofilm: c_s under covered faces, the cell value elsewhere."""
    w, s, _, _ = st.surface(c, r_b)
    return np.where(w > 0, s, c[st.g.cells])


def _dataset(st, res, params, *, model, settings, dims):
    import xarray as xr

    from chemomech.results import finalize_dataset

    g = st.g
    tau = res["tau"]
    cs = np.array([_surface_values(st, c, rb) for c, rb in zip(res["c"], res["r_b"])])
    coords = {"tau": tau}
    data = {}
    if g.kind == "axisymmetric":
        hr, hz = g.spacing["r"], g.spacing["z"]
        r = np.cumsum(hr) - hr / 2
        z = g.mesh.cellCenters.value[1][:: len(hr)]
        c = res["c"].reshape(len(tau), len(hz), len(hr)).transpose(0, 2, 1)
        coords.update(r=r, z=np.asarray(z))
        data["c"] = (("tau", "r", "z"), c)
        data["c_surface"] = (("tau", "r"), cs)
        center = cs[:, 0]
    elif g.kind == "column":
        hz = g.spacing["z"]
        coords.update(r=np.zeros(1), z=np.asarray(g.mesh.cellCenters.value[0]))
        data["c"] = (("tau", "r", "z"), res["c"][:, None, :])
        data["c_surface"] = (("tau", "r"), cs)
        center = cs[:, 0]
    elif g.kind == "plane":
        hr = g.spacing["r"]
        coords.update(r=np.cumsum(hr) - hr / 2, z=np.zeros(1))
        data["c"] = (("tau", "r", "z"), res["c"][:, :, None])
        data["c_surface"] = (("tau", "r"), cs)
        center = cs[:, 0]
    else:
        hx, hz = g.spacing["x"], g.spacing["z"]
        x = np.cumsum(hx) - hx / 2
        zc = np.asarray(g.mesh.cellCenters.value[2][:: len(hx) ** 2])
        coords.update(x=x, y=x.copy(), z=zc)
        c = res["c"].reshape(len(tau), len(hz), len(hx), len(hx)).transpose(0, 3, 2, 1)
        data["c"] = (("tau", "x", "y", "z"), c)
        # top faces of active cells, ordered as the cells: map back onto the (x, y) grid
        full = np.full((len(tau), len(hx) * len(hx)), np.nan)
        col = g.cells - (len(hz) - 1) * len(hx) ** 2
        full[:, col] = cs
        data["c_surface"] = (("tau", "x", "y"), full.reshape(len(tau), len(hx), len(hx)).transpose(0, 2, 1))
        center = cs[:, np.argmin(g.surface_r)]
    data["c_center"] = (("tau",), center)
    data["r_b"] = (("tau",), res["r_b"])
    data["uptake_total"] = (("tau",), res["uptake_total"])
    data["nutrient_total"] = (("tau",), res["nutrient_total"])
    ds = xr.Dataset(data, coords=coords)
    ds["nutrient_total"].attrs.update(long_name="nutrient left in the agar", units="dimensionless, c_0 R_b0^3")
    extra = {"model": model, "geometry": g.kind, "initial_total": res["initial_total"],
             "cells": int(st.ncell), **{f"num_{k}": v for k, v in settings.items()},
             **{f"stat_{k}": v for k, v in res["stats"].items()},
             "time_stepping": "variable-step BDF2, Milne error estimate, Newton-linearised face flux"}
    return finalize_dataset(ds, solver="nutrient3d", params=params, extra=extra)


def _run_with_band(build, params, *, tau_end, save_every, tol, r_band, progress, backend, solver,
                   coarse_build, uptake=None, solver_tolerance=1e-12):
    times = _save_times(tau_end, save_every)
    if r_band is None:
        g0 = coarse_build()
        st0 = NutrientStepper(g0, params, uptake=uptake, tol=min(10 * tol, 1e-2), backend=backend,
                              solver=solver)
        rb_end = float(st0.run(tau_end, [0.0, tau_end])["r_b"][-1])
        r_band = (0.9, rb_end + 0.3)
    for attempt in range(4):
        g = build(r_band)
        st = NutrientStepper(g, params, uptake=uptake, tol=tol, backend=backend, solver=solver,
                             r_stop=r_band[1] if r_band[1] < g.r_limit else None,
                             solver_tolerance=solver_tolerance)
        try:
            return st, st.run(tau_end, times, progress=progress), r_band
        except RimOutsideBand as exc:
            r_band = (r_band[0], min(g.r_limit, r_band[1] + max(0.5, 0.5 * (exc.r_b - r_band[0]))))
    raise RuntimeError("could not place the fine band around the rim")  # pragma: no cover


def solve_axisymmetric(params, *, tau_end=5.0, save_every=0.1, dr=None, dz=None, ratio=None, tol=None,
                       dr_max=1.0, dz_max=0.25, r_band=None, smear=None, backend="matrix",
                       solver_tolerance=1e-12, inner_factor=2.0, progress=False):
    """The production model on the graded (r, z) `CylindricalGrid2D` (see module docstring).

    Parameters
    ----------
    params : chemomech.AgarParameters
        R_s, H_s, K, J_0, D (dimensionless, units R_b0, tau_0, c_0).
    dr, dz : float
        Fine radial spacing on the rim band and vertical spacing at z = 0 (defaults `DEFAULTS`).
    ratio : float
        Growth ratio of neighbouring cells away from the fine regions.
    tol : float
        Local time-error tolerance of the BDF2 controller.
    r_band : (float, float), optional
        Fine radial band; default from a coarse pre-run.
    """
    dr, dz = dr or DEFAULTS["dr"], dz or DEFAULTS["dz"]
    ratio, tol = ratio or DEFAULTS["ratio"], tol or DEFAULTS["tol"]
    settings = dict(dr=dr, dz=dz, ratio=ratio, tol=tol, dr_max=dr_max, dz_max=dz_max, backend=backend,
                    inner_factor=inner_factor)
    kw = dict(ratio=ratio, dr_max=dr_max, dz_max=dz_max, smear=smear, inner_factor=inner_factor)
    build = lambda band: axisymmetric_geometry(params.radius, params.depth, dr=dr, dz=dz, r_lo=band[0],
                                               r_hi=band[1], **kw)
    coarse = lambda: axisymmetric_geometry(params.radius, params.depth, dr=4 * dr, dz=4 * dz, r_lo=0.9,
                                           r_hi=0.5 * params.radius, ratio=ratio, dr_max=dr_max,
                                           dz_max=dz_max)
    t0 = time.perf_counter()
    st, res, band = _run_with_band(build, params, tau_end=tau_end, save_every=save_every, tol=tol,
                                   r_band=r_band, progress=progress, backend=backend, solver="lu",
                                   coarse_build=coarse, solver_tolerance=solver_tolerance)
    settings.update(r_band_lo=band[0], r_band_hi=band[1], wall_s=time.perf_counter() - t0)
    return _dataset(st, res, params, model="axisymmetric", settings=settings, dims=("r", "z"))


def solve_plane(params, *, tau_end=5.0, save_every=0.1, dr=None, ratio=None, tol=None, dr_max=1.0,
                r_band=None, inner_factor=2.0, progress=False):
    """Depth-averaged plane model: uptake (J_0/H_s) phi(c) per unit volume under the biofilm."""
    dr, ratio, tol = dr or DEFAULTS["dr"], ratio or DEFAULTS["ratio"], tol or DEFAULTS["tol"]
    J = params.surface_uptake / params.depth
    build = lambda band: plane_geometry(params.radius, dr=dr, r_lo=band[0], r_hi=band[1], ratio=ratio,
                                        dr_max=dr_max, inner_factor=inner_factor)
    coarse = lambda: plane_geometry(params.radius, dr=4 * dr, r_lo=0.9, r_hi=0.5 * params.radius,
                                    ratio=ratio, dr_max=dr_max)
    t0 = time.perf_counter()
    st, res, band = _run_with_band(build, params, tau_end=tau_end, save_every=save_every, tol=tol,
                                   r_band=r_band, progress=progress, backend="matrix", solver="lu",
                                   coarse_build=coarse, uptake=J)
    settings = dict(dr=dr, ratio=ratio, tol=tol, r_band_lo=band[0], r_band_hi=band[1],
                    wall_s=time.perf_counter() - t0)
    return _dataset(st, res, params, model="plane", settings=settings, dims=("r", "z"))


def solve_column(params, *, tau_end=5.0, save_every=0.1, dz=None, ratio=None, tol=None, dz_max=0.25,
                 backend="matrix", solver_tolerance=1e-12, progress=False):
    """The 1D vertical column z in [-H_s, 0] under a uniformly covered surface (Fig. S2C).

    r_b(tau) is that of a uniform biofilm fed by the column's surface value,
    d r_b/dtau = r_b k_a(c_s)/2.
    """
    dz, ratio, tol = dz or DEFAULTS["dz"], ratio or DEFAULTS["ratio"], tol or DEFAULTS["tol"]
    t0 = time.perf_counter()
    g = column_geometry(params.depth, dz=dz, ratio=ratio, dz_max=dz_max)
    st = NutrientStepper(g, params, tol=tol, backend=backend, solver_tolerance=solver_tolerance)
    res = st.run(tau_end, _save_times(tau_end, save_every), progress=progress)
    settings = dict(dz=dz, ratio=ratio, tol=tol, dz_max=dz_max, backend=backend,
                    wall_s=time.perf_counter() - t0)
    return _dataset(st, res, params, model="column", settings=settings, dims=("r", "z"))


def solve_box(params, *, tau_end=5.0, save_every=0.1, dr=0.1, dz=0.05, ratio=1.3, tol=None, dr_max=3.0,
              dz_max=0.5, r_band=None, inner_factor=2.0, progress=False):
    """Genuinely 3D quarter cylinder on a Cartesian `Grid3D` (coarse check of the axisymmetric reduction).

    The linear systems are solved by Jacobi-preconditioned conjugate gradients to 1e-12.
    """
    tol = tol or DEFAULTS["tol"]
    kw = dict(ratio=ratio, dr_max=dr_max, dz_max=dz_max, inner_factor=inner_factor)
    build = lambda band: box_geometry(params.radius, params.depth, dr=dr, dz=dz, r_lo=band[0],
                                      r_hi=band[1], **kw)
    coarse = lambda: axisymmetric_geometry(params.radius, params.depth, dr=2 * dr, dz=2 * dz, r_lo=0.9,
                                           r_hi=0.5 * params.radius, **kw)
    t0 = time.perf_counter()
    st, res, band = _run_with_band(build, params, tau_end=tau_end, save_every=save_every, tol=tol,
                                   r_band=r_band, progress=progress, backend="matrix", solver="pcg",
                                   coarse_build=coarse)
    settings = dict(dr=dr, dz=dz, ratio=ratio, tol=tol, dr_max=dr_max, dz_max=dz_max,
                    r_band_lo=band[0], r_band_hi=band[1], wall_s=time.perf_counter() - t0)
    return _dataset(st, res, params, model="box", settings=settings, dims=("x", "y", "z"))


def solve(params, *, geometry="axisymmetric", **options):
    """Dispatch to `solve_axisymmetric`, `solve_box`, `solve_column` or `solve_plane`."""
    funcs = {"axisymmetric": solve_axisymmetric, "box": solve_box, "column": solve_column,
             "plane": solve_plane}
    if geometry not in funcs:
        raise ParameterError("geometry", geometry, "one of " + ", ".join(funcs))
    return funcs[geometry](params, **options)
