r"""The agar nutrient models of docs/model.md section 5 and their result datasets.

All four solve the same physics (see `nutrient3d.stepper`):

.. math::

    \partial_\tau c = D \nabla^2 c \ \text{in the agar}, \qquad
    -D\,\partial_z c = J_0\,\phi(c) \text{ at } z = 0,\ r < r_b(\tau), \qquad
    \frac{dr_b}{d\tau} = \frac{1}{r_b}\int_0^{r_b} k_a(c(r, 0))\,r\,dr,

zero flux elsewhere, c(tau = 0) = 1, r_b(0) = 1, k_a = 2 phi(c) (docs/model.md section 5), on

* `solve_axisymmetric`: the (r, z) cylinder [0, R_s] x [-H_s, 0] (production model; B and C);
* `solve_box`: a genuinely 3D quarter cylinder on a Cartesian `Grid3D` (check of the reduction);
* `solve_column`: the 1D vertical column of Fig. S2C (a uniformly covered surface);
* `solve_plane`: the depth-averaged plane model of the thin-agar limit,
  dc/dtau = D lap c - (J_0/H_s) phi(c) under the biofilm, zero flux at R_s.

Each returns the shared result schema (docs/model.md section 8): ``c`` on (tau, r, z) (box: x, y, z),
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
from chemomech.errors import check_positive, check_range
from chemomech.results import save_times

from .meshes import (axisymmetric_geometry, box_geometry, column_geometry, depth_count, plane_geometry,
                     radial_count)
from .stepper import NutrientStepper, RimOutsideBand

__all__ = ["solve", "solve_axisymmetric", "solve_box", "solve_column", "solve_plane", "DEFAULTS"]

from .defaults import (ATOL_FACTOR, BOX_DEFAULTS, BYTES_PER_CELL, DEFAULTS, DEPTH_MIN, DR_LIMIT, DR_MAX, DZ_LIMIT,
                       DZ_MAX, GEOMETRY_ROW, HALF_RATE_MIN, INNER_FACTOR, TABLE)


def _spacing(name, value, default, limit, what):
    if value is None:
        return float(default)
    v = check_positive(name, value)
    if v > limit:
        raise ParameterError(name, value, f"(0, {limit:g}] ({what})")
    return v


def _numerics(params, *, dr=None, dz=None, ratio=None, rtol=None, atol=None, tau_end=5.0, save_every=0.1,
              defaults=DEFAULTS, uses=("dr", "dz")):
    """Validated numerical settings (no silent replacement of a bad value by the default)."""
    from chemomech import AgarParameters

    if not isinstance(params, AgarParameters):
        raise ParameterError("params", params, "a chemomech.AgarParameters")
    if params.depth < DEPTH_MIN:
        raise ParameterError("depth", params.depth, f"[{DEPTH_MIN:g}, inf)",
                             hint=f"agar thinner than {DEPTH_MIN:g} R_b0 = {2000 * DEPTH_MIN:g} um is a few gel "
                                  "pores, not a continuum (nutrient3d.defaults.DEPTH_MIN)")
    if params.half_rate < HALF_RATE_MIN:
        raise ParameterError("half_rate", params.half_rate, f"[{HALF_RATE_MIN:g}, inf)",
                             hint=f"below {HALF_RATE_MIN:g} c_0 the Monod uptake is already zero-order to double "
                                  "precision, and its slope K/(K + c)^2 underflows (nutrient3d.defaults.HALF_RATE_MIN)")
    tau_end = check_positive("tau_end", tau_end)
    check_range("save_every", save_every, 0, tau_end, lo_open=True)
    out = {}
    if "dr" in uses:
        out["dr"] = _spacing("dr", dr, defaults["dr"], min(DR_LIMIT, params.radius / 4),
                             f"below {DR_LIMIT:g} and R_s/4 = {params.radius / 4:g}: the biofilm and the agar "
                             "radius need several cells")
    if "dz" in uses:
        out["dz"] = _spacing("dz", dz, defaults["dz"], min(DZ_LIMIT, params.depth / 2),
                             f"below {DZ_LIMIT:g} and H_s/2 = {params.depth / 2:g}: the agar depth needs at "
                             "least two cells")
    out["ratio"] = check_range("ratio", defaults["ratio"] if ratio is None else ratio, 1.0, 2.0)
    out["rtol"] = check_range("rtol", defaults["rtol"] if rtol is None else rtol, 0.0, 0.1, lo_open=True)
    out["atol"] = (ATOL_FACTOR * out["rtol"] if atol is None
                   else check_range("atol", atol, 0.0, 1.0, lo_open=True))
    return out


def _inner(inner_factor, row):
    """The inner radial refinement: the given value (checked), else the table row's, else `INNER_FACTOR`."""
    if inner_factor is None:
        return float(row.get("inner_factor", INNER_FACTOR))
    return check_range("inner_factor", inner_factor, 1.0, 16.0)


def _cap(name, value, row, default):
    """Largest cell size away from the fine regions: the given value (checked), else the row's, else ``default``."""
    if value is None:
        return float(row.get(name, default))
    return check_positive(name, value)


#: the settings that set the cell count of each mesh direction, as a memory refusal names them
_DIRECTION = {"r": ("radius", "dr", "ratio"), "z": ("depth", "dz", "ratio")}


def _check_memory(kind, counts, n_saved):
    """Refuse a mesh whose estimated memory exceeds the budget (`chemomech.limits.check_memory`), before it is built.

    ``counts``: cells per direction, {"r": n_r, "z": n_z} (the box: n_r = cells along x and y, n_r^2 n_z
    cells; the column has "z" only, the plane model "r" only), upper bounds from `meshes.radial_count`
    and `meshes.depth_count`. The refusal names the settings of the direction with the most cells (both
    when within a factor 10): "radius/dr/ratio", "depth/dz/ratio" or "radius/depth/dr/dz/ratio".
    """
    from chemomech.limits import check_memory

    n_r, n_z = counts.get("r", 1), counts.get("z", 1)
    cells = n_r * n_r * n_z if kind == "box" else n_r * n_z
    big = max(counts.values())
    names = []
    for d in ("r", "z"):
        if d in counts and 10 * counts[d] >= big:
            names += [n for n in _DIRECTION[d] if n not in names]
    names.sort(key=["radius", "depth", "dr", "dz", "ratio"].index)
    if kind == "box":
        dims = f"{n_r:,} x {n_r:,} x {n_z:,}"
    else:
        dims = " x ".join(f"{counts[d]:,} {label}" for d, label in (("r", "radial"), ("z", "vertical")) if d in counts)
    check_memory(f"nutrient3d {kind} mesh of {cells:,} cells ({dims})",
                 cells * (BYTES_PER_CELL[kind] + 8 * (n_saved + 4)), flags="/".join(names))


def _surface_values(st, c, r_b):
    """Surface concentration seen by the biofilm: c_s under covered faces, the cell value elsewhere."""
    w, s, _, _ = st.surface(c, r_b)
    return np.where(w > 0, s, c[st.g.cells])


def _result(st, res, params, *, model, settings, wall, dataset=True):
    from chemomech.results import make_result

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
    data["nutrient_total"] = (("tau",), res["nutrient_total"],
                              {"long_name": "nutrient left in the agar", "units": "dimensionless, c_0 R_b0^3"})
    settings = {"model": model, "geometry": g.kind, "cells": int(st.ncell), **settings}
    extra = {"initial_total": res["initial_total"],
             "time_stepping": "variable-step BDF2, Milne error estimate, Newton-linearised face flux"}
    out = make_result(solver="nutrient3d", coords=coords, variables=data, params=params, settings=settings,
                      stats=res["stats"], wall_time_s=wall, extra=extra)
    return out.to_dataset() if dataset else out


#: the narrowest fine band a run can choose: r_b(tau) >= r_b(0) = 1, and the band is [0.9, r_b(tau_end) + 0.3]
NARROWEST_BAND = (0.9, 1.3)


def _run_with_band(build, params, *, tau_end, save_every, rtol, atol, r_band, progress, assembly, solver,
                   coarse_build, count, coarse_count, kind, uptake=None, solver_tolerance=1e-12):
    """Run on the mesh ``build(band)``, the band from a coarse pre-run on ``coarse_build()`` unless given.

    ``count(band)`` and ``coarse_count()`` are the meshes' cells per direction from the settings alone:
    every mesh's memory is checked before it is built, and before the pre-run the run's own mesh with the
    narrowest band it can have (`NARROWEST_BAND`), so a resolution that cannot fit is refused at once.
    """
    times = save_times(tau_end, save_every)
    tol, floor = rtol, atol / rtol
    backend = assembly
    if r_band is None:
        _check_memory(kind, count(NARROWEST_BAND), len(times))
        _check_memory("axisymmetric" if kind == "box" else kind, coarse_count(), 2)
        g0 = coarse_build()
        st0 = NutrientStepper(g0, params, uptake=uptake, tol=min(10 * tol, 1e-2), backend=backend,
                              solver=solver, floor=floor)
        rb_end = float(st0.run(tau_end, [0.0, tau_end])["r_b"][-1])
        r_band = (0.9, rb_end + 0.3)
    for attempt in range(4):
        _check_memory(kind, count(r_band), len(times))
        g = build(r_band)
        st = NutrientStepper(g, params, uptake=uptake, tol=tol, backend=backend, solver=solver,
                             r_stop=r_band[1] if r_band[1] < g.r_limit else None,
                             solver_tolerance=solver_tolerance, floor=floor)
        try:
            return st, st.run(tau_end, times, progress=progress), r_band
        except RimOutsideBand as exc:
            r_band = (r_band[0], min(g.r_limit, r_band[1] + max(0.5, 0.5 * (exc.r_b - r_band[0]))))
    raise RuntimeError("could not place the fine band around the rim")  # pragma: no cover


_COMMON_DOC = """
    tau_end : float
        Final time (> 0; units tau_0 = 10 h).
    save_every : float
        Interval of saved times (0 < save_every <= tau_end); `chemomech.results.save_times`.
    rtol, atol : float
        Relative and absolute local time-error tolerances of the BDF2 controller (a step
        is accepted when |err| <= rtol max(|y|, atol/rtol)); default the table's ``rtol``
        and ``ATOL_FACTOR * rtol``.
        Settings left None take the geometry's row of the defaults table
        (`nutrient3d.defaults.TABLE`, `GEOMETRY_ROW`); explicit values override it.
    progress : bool
        Show a progress bar over tau.
    dataset : bool
        False: return the light `chemomech.results.Result` instead of the Dataset.

    Returns
    -------
    xarray.Dataset
        The shared schema (module docstring), run attributes of docs/model.md section 8.
"""


def solve_axisymmetric(params, *, tau_end=5.0, save_every=0.1, dr=None, dz=None, ratio=None, rtol=None,
                       atol=None, dr_max=None, dz_max=None, r_band=None, smear=None, assembly="matrix",
                       solver_tolerance=1e-12, inner_factor=None, progress=False, dataset=True):
    """The production model on the graded (r, z) `CylindricalGrid2D` (see module docstring).

    Parameters
    ----------
    params : chemomech.AgarParameters
        R_s, H_s, K, J_0, D (dimensionless, units R_b0, tau_0, c_0).
    dr, dz : float
        Fine radial spacing on the rim band (0 < dr <= min(0.25, R_s/4)) and vertical
        spacing at z = 0 (0 < dz <= min(0.5, H_s/2)); defaults model C's row of the table
        (`nutrient3d.defaults.DEFAULTS`; the thin agar B has its own row, ``TABLE['B']``).
    ratio : float
        Growth ratio of neighbouring cells away from the fine regions, in [1, 2].
    r_band : (float, float), optional
        Fine radial band; default from a coarse pre-run.
    inner_factor : float, optional
        Radial spacing inside r_lo as a multiple of dr (default the table row's, else
        `INNER_FACTOR`).
    dr_max, dz_max : float, optional
        Largest radial / vertical cell away from the fine regions (default the table row's,
        else `DR_MAX`, `DZ_MAX`).
    assembly : {'matrix', 'fipy'}
        'matrix': FiPy assembles the diffusion matrix once and scipy solves each sweep;
        'fipy': FiPy's own ``eq.solve`` every sweep (the reference).
    """ + _COMMON_DOC
    row = TABLE[GEOMETRY_ROW["axisymmetric"]]
    num = _numerics(params, dr=dr, dz=dz, ratio=ratio, rtol=rtol, atol=atol, tau_end=tau_end,
                    save_every=save_every, defaults=row)
    dr, dz, ratio = num["dr"], num["dz"], num["ratio"]
    inner_factor = _inner(inner_factor, row)
    dr_max, dz_max = _cap("dr_max", dr_max, row, DR_MAX), _cap("dz_max", dz_max, row, DZ_MAX)
    settings = dict(num, dr_max=dr_max, dz_max=dz_max, assembly=assembly, inner_factor=inner_factor)
    kw = dict(ratio=ratio, dr_max=dr_max, dz_max=dz_max, smear=smear, inner_factor=inner_factor)
    build = lambda band: axisymmetric_geometry(params.radius, params.depth, dr=dr, dz=dz, r_lo=band[0],
                                               r_hi=band[1], **kw)
    coarse_kw = dict(dr=4 * dr, r_lo=0.9, r_hi=0.5 * params.radius, ratio=ratio, dr_max=dr_max)
    coarse_dz = min(4 * dz, params.depth / 2)
    coarse = lambda: axisymmetric_geometry(params.radius, params.depth, dz=coarse_dz, dz_max=dz_max, **coarse_kw)
    count = lambda band: {"r": radial_count(params.radius, dr=dr, r_lo=band[0], r_hi=band[1], ratio=ratio,
                                            dr_max=dr_max, inner_factor=inner_factor),
                          "z": depth_count(params.depth, dz=dz, ratio=ratio, dz_max=dz_max)}
    coarse_count = lambda: {"r": radial_count(params.radius, **coarse_kw),
                            "z": depth_count(params.depth, dz=coarse_dz, ratio=ratio, dz_max=dz_max)}
    t0 = time.perf_counter()
    st, res, band = _run_with_band(build, params, tau_end=tau_end, save_every=save_every, rtol=num["rtol"],
                                   atol=num["atol"], r_band=r_band, progress=progress, assembly=assembly,
                                   solver="lu", coarse_build=coarse, count=count, coarse_count=coarse_count,
                                   kind="axisymmetric", solver_tolerance=solver_tolerance)
    settings.update(r_band_lo=band[0], r_band_hi=band[1])
    return _result(st, res, params, model="axisymmetric", settings=settings, wall=time.perf_counter() - t0,
                   dataset=dataset)


def solve_plane(params, *, tau_end=5.0, save_every=0.1, dr=None, ratio=None, rtol=None, atol=None, dr_max=None,
                r_band=None, inner_factor=None, progress=False, dataset=True):
    """Depth-averaged plane model: uptake (J_0/H_s) phi(c) per unit volume under the biofilm.

    Parameters
    ----------
    params : chemomech.AgarParameters
    dr, ratio : float
        As for `solve_axisymmetric`.
    """ + _COMMON_DOC
    row = TABLE[GEOMETRY_ROW["plane"]]
    num = _numerics(params, dr=dr, ratio=ratio, rtol=rtol, atol=atol, tau_end=tau_end, save_every=save_every,
                    defaults=row, uses=("dr",))
    dr, ratio = num["dr"], num["ratio"]
    inner_factor = _inner(inner_factor, row)
    dr_max = _cap("dr_max", dr_max, row, DR_MAX)
    J = params.surface_uptake / params.depth
    build = lambda band: plane_geometry(params.radius, dr=dr, r_lo=band[0], r_hi=band[1], ratio=ratio,
                                        dr_max=dr_max, inner_factor=inner_factor)
    coarse_kw = dict(dr=4 * dr, r_lo=0.9, r_hi=0.5 * params.radius, ratio=ratio, dr_max=dr_max)
    coarse = lambda: plane_geometry(params.radius, **coarse_kw)
    count = lambda band: {"r": radial_count(params.radius, dr=dr, r_lo=band[0], r_hi=band[1], ratio=ratio,
                                            dr_max=dr_max, inner_factor=inner_factor)}
    coarse_count = lambda: {"r": radial_count(params.radius, **coarse_kw)}
    t0 = time.perf_counter()
    st, res, band = _run_with_band(build, params, tau_end=tau_end, save_every=save_every, rtol=num["rtol"],
                                   atol=num["atol"], r_band=r_band, progress=progress, assembly="matrix",
                                   solver="lu", coarse_build=coarse, count=count, coarse_count=coarse_count,
                                   kind="plane", uptake=J)
    settings = dict(num, dr_max=dr_max, inner_factor=inner_factor, r_band_lo=band[0], r_band_hi=band[1])
    return _result(st, res, params, model="plane", settings=settings, wall=time.perf_counter() - t0,
                   dataset=dataset)


def solve_column(params, *, tau_end=5.0, save_every=0.1, dz=None, ratio=None, rtol=None, atol=None, dz_max=None,
                 assembly="matrix", solver_tolerance=1e-12, progress=False, dataset=True):
    """The 1D vertical column z in [-H_s, 0] under a uniformly covered surface (Fig. S2C).

    r_b(tau) is that of a uniform biofilm fed by the column's surface value,
    d r_b/dtau = r_b k_a(c_s)/2.

    Parameters
    ----------
    params : chemomech.AgarParameters
    dz, ratio : float
        As for `solve_axisymmetric`.
    """ + _COMMON_DOC
    row = TABLE[GEOMETRY_ROW["column"]]
    num = _numerics(params, dz=dz, ratio=ratio, rtol=rtol, atol=atol, tau_end=tau_end, save_every=save_every,
                    defaults=row, uses=("dz",))
    dz_max = _cap("dz_max", dz_max, row, DZ_MAX)
    t0 = time.perf_counter()
    times = save_times(tau_end, save_every)
    _check_memory("column", {"z": depth_count(params.depth, dz=num["dz"], ratio=num["ratio"], dz_max=dz_max)},
                  len(times))
    g = column_geometry(params.depth, dz=num["dz"], ratio=num["ratio"], dz_max=dz_max)
    st = NutrientStepper(g, params, tol=num["rtol"], floor=num["atol"] / num["rtol"], backend=assembly,
                         solver_tolerance=solver_tolerance)
    res = st.run(tau_end, times, progress=progress)
    settings = dict(num, dz_max=dz_max, assembly=assembly)
    return _result(st, res, params, model="column", settings=settings, wall=time.perf_counter() - t0,
                   dataset=dataset)


def solve_box(params, *, tau_end=5.0, save_every=0.1, dr=None, dz=None, ratio=None, rtol=None, atol=None,
              dr_max=3.0, dz_max=0.5, r_band=None, inner_factor=INNER_FACTOR, progress=False, dataset=True):
    """Genuinely 3D quarter cylinder on a Cartesian `Grid3D` (coarse check of the axisymmetric reduction).

    The linear systems are solved by Jacobi-preconditioned conjugate gradients to 1e-12.

    Parameters
    ----------
    params : chemomech.AgarParameters
    dr, dz, ratio : float
        As for `solve_axisymmetric`; defaults `BOX_DEFAULTS` (coarse: the box is a check).
    """ + _COMMON_DOC
    num = _numerics(params, dr=dr, dz=dz, ratio=ratio, rtol=rtol, atol=atol, tau_end=tau_end,
                    save_every=save_every, defaults={**BOX_DEFAULTS, "rtol": DEFAULTS["rtol"]})
    dr, dz, ratio = num["dr"], num["dz"], num["ratio"]
    kw = dict(ratio=ratio, dr_max=dr_max, dz_max=dz_max, inner_factor=inner_factor)
    build = lambda band: box_geometry(params.radius, params.depth, dr=dr, dz=dz, r_lo=band[0],
                                      r_hi=band[1], **kw)
    coarse_dz = min(2 * dz, params.depth / 2)
    coarse = lambda: axisymmetric_geometry(params.radius, params.depth, dr=2 * dr, dz=coarse_dz,
                                           r_lo=0.9, r_hi=0.5 * params.radius, **kw)
    count = lambda band: {"r": radial_count(params.radius, dr=dr, r_lo=band[0], r_hi=band[1], ratio=ratio,
                                            dr_max=dr_max, inner_factor=inner_factor),
                          "z": depth_count(params.depth, dz=dz, ratio=ratio, dz_max=dz_max)}
    coarse_count = lambda: {"r": radial_count(params.radius, dr=2 * dr, r_lo=0.9, r_hi=0.5 * params.radius,
                                              ratio=ratio, dr_max=dr_max, inner_factor=inner_factor),
                            "z": depth_count(params.depth, dz=coarse_dz, ratio=ratio, dz_max=dz_max)}
    t0 = time.perf_counter()
    st, res, band = _run_with_band(build, params, tau_end=tau_end, save_every=save_every, rtol=num["rtol"],
                                   atol=num["atol"], r_band=r_band, progress=progress, assembly="matrix",
                                   solver="pcg", coarse_build=coarse, count=count, coarse_count=coarse_count,
                                   kind="box")
    settings = dict(num, dr_max=dr_max, dz_max=dz_max, r_band_lo=band[0], r_band_hi=band[1])
    return _result(st, res, params, model="box", settings=settings, wall=time.perf_counter() - t0,
                   dataset=dataset)


GEOMETRIES = ("axisymmetric", "box", "column", "plane")


def solve(params, *, geometry="axisymmetric", tau_end=5.0, save_every=0.1, dr=None, dz=None, ratio=None,
          rtol=None, atol=None, progress=False, dataset=True):
    """Run one agar model; the common entry point with the other solvers' argument names.

    Parameters
    ----------
    params : chemomech.AgarParameters
        The agar scene (model B or C of `chemomech.AGAR_MODELS`, or changed).
    geometry : {'axisymmetric', 'box', 'column', 'plane'}
        `solve_axisymmetric` (production), `solve_box` (3D check), `solve_column` (1D, Fig.
        S2C; no ``dr``) or `solve_plane` (depth-averaged thin-agar limit; no ``dz``).
    dr, dz, ratio : float, optional
        Spacings and grading (defaults per geometry); a spacing the geometry does not
        have must be None.
    """ + _COMMON_DOC
    funcs = {"axisymmetric": solve_axisymmetric, "box": solve_box, "column": solve_column, "plane": solve_plane}
    if geometry not in funcs:
        raise ParameterError("geometry", geometry, "one of " + ", ".join(funcs))
    kw = dict(tau_end=tau_end, save_every=save_every, ratio=ratio, rtol=rtol, atol=atol, progress=progress,
              dataset=dataset)
    for name, value, absent in (("dr", dr, "column"), ("dz", dz, "plane")):
        if geometry == absent:
            if value is not None:
                raise ParameterError(name, value, f"None for geometry '{geometry}' (it has no {name})")
        else:
            kw[name] = value
    return funcs[geometry](params, **kw)
