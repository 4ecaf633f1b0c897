r"""Fit the friction xi and the uptake rate Q_0 to measured velocity profiles (Methods; SI Fig. S1).

The objective is the Methods' normalised mean squared distance ("Fitting parameters from
the velocity profiles"; docs/model.md sections 2, 11 item 10 and 12):

.. math::

    \mathrm{MSD}(\xi, Q_0) = \frac{1}{N_t}\sum_{j=1}^{N_t}\frac{1}{N_j + 1}\sum_{i=1}^{N_j+1}
        \Delta s_{i,j}^2,\qquad
    \Delta s_{i,j}^2 = \min_r\Big[\Big(\frac{\hat r_{i,j} - r}{L_0}\Big)^2
        + \Big(\frac{\hat v_{i,j} - v(r, t_j)}{V_0}\Big)^2\Big],

``L_0 = 5 mm``, ``V_0 = 3 um/min``; point ``N_j + 1`` of each time is the edge (biofilm
radius and edge velocity against the kymograph). `comparisons.analysis.curve_squared_distances`
and `comparisons.analysis.methods_msd` compute it; the model is the Lagrangian flat model
(docs/model.md section 4) with every other parameter at its default (section 2).

Procedure (`fit_velocity`):

1. the MSD on a log-spaced grid, ``xi`` in [5, 80] and ``Q_0`` in [0.5, 8], through
   `comparisons.sweep.run_sweep` (local processes or a Dask scheduler; every run is
   cached at once, so an interrupted sweep resumes where it stopped). The sweep task,
   `model_profiles`, returns the model's profiles, not the MSD, so the cache does not
   depend on the data and the bootstrap needs no new runs;
2. Nelder-Mead in ``(ln xi, ln Q_0)`` from the grid's best point (bounded to the grid's
   box), every evaluation a cached run;
3. two uncertainties, both on a local stencil of runs around the optimum (a bicubic
   spline through it):

   * the *near-optimal region* ``MSD <= (1 + f) MSD*``, ``f = NEAR_FRACTION = 0.1``, and
     its extent in ``xi`` and ``Q_0``. (A convention, not a confidence level: if the
     ``n`` points had independent Gaussian errors of variance ``MSD*``, it would be the
     region ``Delta chi^2 <= f n``, about 4.8 for the 48 published points, a 90 % joint
     region);
   * a *bootstrap over the measured points*: within each time its ``N_j + 1`` points
     are resampled with replacement, the MSD recomputed on the stencil and its minimum
     located; the 16-84 % range of those minima is the stated 1-sigma interval.

   If the near-optimal region reaches the stencil's edge, the stencil is widened once,
   to twice its half-width; a region still open is flagged (``near_region_open``) and its
   extent is then a lower bound. On the published data it is open towards large ``Q_0``:
   there the nutrient field is quasi-steady at every time, and the MSD rises only
   slowly with ``Q_0`` (by about 20 % from ``Q_0 = 4`` to 64 at ``xi = 7.7``).

**What differs from the paper because only three of its 40 time points are published.**
The paper fitted 40 profiles, 0-20 h every 30 min, so ``N_t = 40``; here ``N_t = 3``
(1, 6 and 16 h, main Fig. 2D), with 9, 13 and 23 points plus one edge point each. Each
time weighs 1/3 instead of 1/40: the 1 h profile (stage I, slow, set mostly by ``xi``)
counts as much as the 16 h one (stage III, set mostly by ``Q_0`` through the width of the
growing rim), and the transitions between them (2-5 h, 7-15 h, 17-20 h) do not enter at
all. The edge enters at three times too, although the kymograph gives the radius at every
time. The optimum is therefore a refit on a smaller data set, not the paper's number, and
its uncertainty (from 48 points) is wider than the paper's fit had; the model's defaults
stay ``xi = 20``, ``Q_0 = 2`` (docs/model.md section 2), and the fit is reported beside them.

``--data DIR`` (`read_velocity_data`) takes the user's own profiles in the same format:
files ``velocity_profile_<tag>_t<H>h.csv`` (columns ``r_mm, v_mean_um_per_min,
v_std_um_per_min``) and one kymograph ``kymograph_<tag>.csv`` (first columns ``t_h,
biofilm_radius_mm``) for the edge points; any number of times ``H`` (hours, > 0).
"""

from __future__ import annotations

import dataclasses
import logging
import re
import time
from pathlib import Path

import numpy as np

from comparisons.analysis import L0_MM, V0_UM_PER_MIN, curve_squared_distances, fei2021_dir, methods_msd
from comparisons.fit_defaults import FRICTION_RANGE, FULL, NEAR_FRACTION, QUICK, UPTAKE_RANGE, FitSettings

__all__ = ["FRICTION_RANGE", "UPTAKE_RANGE", "NEAR_FRACTION", "FitSettings", "FULL", "QUICK", "DataError",
           "VelocityData", "read_velocity_data", "model_profiles", "model_runs", "grid_axes", "squared_distances", "msd", "fit_velocity",
           "summary_lines", "write_synthetic_data", "fit_cache_dir", "PROFILE_COLUMNS", "KYMOGRAPH_COLUMNS"]

log = logging.getLogger(__name__)

#: interval of the model's saved times: 30 min, the paper's sampling of the profiles
SAVE_EVERY = 0.05
#: the latest measured time a fit accepts, in h (the flat model stops being valid with wrinkles)
MAX_HOURS = 60.0
PROFILE_COLUMNS = ("r_mm", "v_mean_um_per_min", "v_std_um_per_min")
KYMOGRAPH_COLUMNS = ("t_h", "biofilm_radius_mm")
_PROFILE_NAME = re.compile(r"^velocity_profile_(?P<tag>.*)_t(?P<hours>\d+(?:\.\d+)?)h\.csv$")


def fit_cache_dir(out_dir, quick: bool) -> Path:
    """The run cache of the fit under an output folder (shared by ``biofilm fit`` and the figures)."""
    return Path(out_dir) / "cache" / ("fit-quick" if quick else "fit")


class DataError(ValueError):
    """Measured data that cannot be used: the message names the file and what is wrong."""


@dataclasses.dataclass(frozen=True)
class VelocityData:
    """Measured velocity profiles and the edge (radius, velocity) at the same times.

    Lengths in mm, velocities in um/min, times in h after the start of expansion
    (docs/model.md section 12).
    """

    hours: tuple
    r_mm: tuple
    v_um_per_min: tuple
    v_std_um_per_min: tuple
    edge_radius_mm: np.ndarray
    edge_velocity_um_per_min: np.ndarray
    files: tuple
    kymograph_t_h: np.ndarray
    kymograph_radius_mm: np.ndarray

    @property
    def n_points(self) -> int:
        """All points of the MSD: the profiles' and one edge point per time."""
        return sum(len(r) for r in self.r_mm) + len(self.hours)


def _read_csv(path: Path, columns) -> np.ndarray:
    try:  # utf-8-sig: a byte-order mark (spreadsheets write one) is no part of the first column's name
        with open(path, encoding="utf-8-sig") as f:
            header = [c.strip() for c in f.readline().strip().split(",")]
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"{path.name}: cannot be read ({type(exc).__name__})") from None
    if tuple(header[:len(columns)]) != tuple(columns):
        found = ",".join(c if c.isprintable() and c.isascii() else ascii(c) for c in header)
        raise DataError(f"{path.name}: the header must start with {','.join(columns)} (found {found})")
    try:
        d = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, usecols=range(len(columns)), encoding="utf-8-sig")
    except (ValueError, IndexError) as exc:
        raise DataError(f"{path.name}: not a table of numbers ({str(exc).splitlines()[0][:80]})") from None
    if d.shape[0] < 3:
        raise DataError(f"{path.name}: {d.shape[0]} data rows; at least 3 are needed")
    if not np.isfinite(d).all():
        raise DataError(f"{path.name}: contains non-finite values (nan or inf)")
    return d


#: a profile point may lie this fraction beyond the colony's radius (the kymograph's at its time; PIV
#: windows reach a little past the edge): farther out there is no biofilm to move
EDGE_SLACK = 0.05
#: the largest speed a measured point may have, in um/min: 20 V_0 (V_0 = 3 um/min, the MSD's scale;
#: colonies expand at a few um/min, and the model's velocity scale is 3.33 um/min)
MAX_SPEED_UM_PER_MIN = 20 * V0_UM_PER_MIN


def _check_physical(path: Path, hours: float, d: np.ndarray, edge_mm: float):
    """Refuse profile points outside the colony (r > (1 + EDGE_SLACK) r_b(t)) or faster than MAX_SPEED_UM_PER_MIN."""
    limit = (1 + EDGE_SLACK) * edge_mm
    rows = np.flatnonzero(d[:, 0] > limit)
    if rows.size:
        i = int(rows[0])
        raise DataError(f"{path.name}: row {i + 2} (r_mm = {d[i, 0]:g}) lies beyond the colony: its radius at "
                        f"{hours:g} h is {edge_mm:.4g} mm (kymograph), and points may reach {limit:.4g} mm "
                        f"({EDGE_SLACK:.0%} more); {rows.size} such row(s)")
    for col, name in ((1, "v_mean_um_per_min"), (2, "v_std_um_per_min")):
        rows = np.flatnonzero(np.abs(d[:, col]) > MAX_SPEED_UM_PER_MIN)
        if rows.size:
            i = int(rows[0])
            raise DataError(f"{path.name}: row {i + 2} ({name} = {d[i, col]:g}) is not a biofilm's speed: "
                            f"|v| <= {MAX_SPEED_UM_PER_MIN:g} um/min")


def read_velocity_data(data_dir=None) -> VelocityData:
    """Read and check velocity profiles and a kymograph (the packaged 0.7 % agar data by default).

    Raises
    ------
    DataError
        A missing folder, no profile files, a bad header, non-numeric or non-finite values,
        fewer than 3 rows, radii that are negative or not increasing, negative standard
        deviations, no or an ambiguous kymograph, times outside the kymograph or (0, 60] h,
        points beyond the colony's radius at their time (more than `EDGE_SLACK` past the
        kymograph's) or speeds above `MAX_SPEED_UM_PER_MIN`. A UTF-8 byte-order mark is read
        past.
    """
    folder = Path(data_dir) if data_dir is not None else fei2021_dir()
    if not folder.is_dir():
        raise DataError(f"{folder} is not a folder")
    found = []
    for p in sorted(folder.iterdir()):
        m = _PROFILE_NAME.match(p.name)
        if m:
            found.append((float(m["hours"]), m["tag"], p))
    if not found:
        raise DataError(f"no velocity profiles velocity_profile_<tag>_t<H>h.csv in {folder}")
    found.sort()
    hours = [h for h, _, _ in found]
    if len(set(hours)) != len(hours):
        raise DataError(f"two profile files for the same time in {folder}")
    all_kymos = sorted(folder.glob("kymograph*.csv"))
    tags = {tag for _, tag, _ in found}
    kymos = all_kymos if len(all_kymos) <= 1 else \
        [k for k in all_kymos if k.stem.split("kymograph_", 1)[-1] in tags]
    if not all_kymos:
        raise DataError(f"needs a kymograph_<tag>.csv ({','.join(KYMOGRAPH_COLUMNS)}) in {folder} for the edge points")
    if len(kymos) != 1:
        raise DataError(f"{len(all_kymos)} kymographs in {folder} and {len(kymos)} named after the profiles' "
                        f"tag {sorted(tags)}: which one gives the edge is ambiguous")
    k = _read_csv(kymos[0], KYMOGRAPH_COLUMNS)
    tk, rk = k[:, 0], k[:, 1]
    if np.any(np.diff(tk) <= 0):
        raise DataError(f"{kymos[0].name}: t_h must increase strictly")
    if np.any(rk <= 0):
        raise DataError(f"{kymos[0].name}: biofilm_radius_mm must be positive")
    rs, vs, ss = [], [], []
    for h, _, p in found:
        if not (0.0 < h <= MAX_HOURS):
            raise DataError(f"{p.name}: time {h:g} h is outside (0, {MAX_HOURS:g}] h")
        if not (tk[0] <= h <= tk[-1]):
            raise DataError(f"{p.name}: time {h:g} h is outside the kymograph's {tk[0]:g}-{tk[-1]:g} h")
        d = _read_csv(p, PROFILE_COLUMNS)
        if np.any(d[:, 0] < 0) or np.any(np.diff(d[:, 0]) <= 0):
            raise DataError(f"{p.name}: r_mm must be >= 0 and increase strictly")
        if np.any(d[:, 2] < 0):
            raise DataError(f"{p.name}: v_std_um_per_min must be >= 0")
        _check_physical(p, h, d, float(np.interp(h, tk, rk)))
        rs.append(d[:, 0])
        vs.append(d[:, 1])
        ss.append(d[:, 2])
    vk = np.gradient(rk, tk) * 1000.0 / 60.0  # mm/h -> um/min, as comparisons.analysis.kymograph_edge
    hrs = np.array(hours)
    return VelocityData(hours=tuple(hours), r_mm=tuple(rs), v_um_per_min=tuple(vs), v_std_um_per_min=tuple(ss),
                        edge_radius_mm=np.interp(hrs, tk, rk), edge_velocity_um_per_min=np.interp(hrs, tk, vk),
                        files=tuple(str(p) for _, _, p in found) + (str(kymos[0]),),
                        kymograph_t_h=tk, kymograph_radius_mm=rk)


def model_profiles(friction, uptake_rate, hours, nodes=FULL.nodes):
    """Sweep task: the model's r (mm) and v (um/min) at every node, at ``hours``.

    A Lagrangian run (docs/model.md section 4) with ``xi = friction``, ``Q_0 = uptake_rate``
    and the other parameters at their defaults, saved every 30 min and interpolated
    linearly in time at fixed material point when an hour is not a saved time. A run
    that stops (`chemomech.errors.ConvergenceError`) returns ``{"error": message}``,
    which the fit treats as an infinite MSD.
    """
    from chemomech import ModelParameters, Scales
    from chemomech.errors import ConvergenceError
    from lagrangian import solve

    sc = Scales()
    taus = np.array([float(sc.from_h(h)) for h in hours])
    try:
        res = solve(ModelParameters(friction=float(friction), uptake_rate=float(uptake_rate)), tau_end=float(taus.max()),
                    save_every=SAVE_EVERY, nodes=int(nodes), dataset=False)
    except ConvergenceError as exc:
        return {"error": str(exc)}
    tau, r, v = res["tau"], res["r"], res["v"]
    r_out, v_out = [], []
    for t in taus:
        k = int(np.clip(np.searchsorted(tau, t), 1, tau.size - 1))
        w = (t - tau[k - 1]) / (tau[k] - tau[k - 1])
        w = 1.0 if abs(w - 1) < 1e-9 else (0.0 if abs(w) < 1e-9 else w)
        r_out.append(sc.to_mm((1 - w) * r[k - 1] + w * r[k]).tolist())
        v_out.append(sc.velocity_um_per_min((1 - w) * v[k - 1] + w * v[k]).tolist())
    return {"hours": [float(h) for h in hours], "r_mm": r_out, "v_um_per_min": v_out,
            "wall_time_s": float(res.attrs.get("wall_time_s", float("nan")))}


def squared_distances(profiles: dict, data: VelocityData) -> list:
    """Per time, the ``N_j + 1`` normalised squared distances of the Methods (edge point last)."""
    out = []
    for j in range(len(data.hours)):
        r_m, v_m = np.asarray(profiles["r_mm"][j]), np.asarray(profiles["v_um_per_min"][j])
        pts = curve_squared_distances(data.r_mm[j], data.v_um_per_min[j], r_m, v_m)
        edge = ((data.edge_radius_mm[j] - r_m[-1]) / L0_MM) ** 2 + \
               ((data.edge_velocity_um_per_min[j] - v_m[-1]) / V0_UM_PER_MIN) ** 2
        out.append(np.append(pts, edge))
    return out


def msd(profiles: dict, data: VelocityData) -> dict:
    """The Methods' normalised MSD of one run against ``data`` (inf for a failed run)."""
    if "error" in profiles:
        return {"msd": float("inf"), "per_time": [float("inf")] * len(data.hours)}
    return methods_msd(squared_distances(profiles, data))


def model_runs(points, data: VelocityData, settings: FitSettings, cache_dir, scheduler=None, progress=False,
               desc="fit", workers=None) -> list:
    """`model_profiles` at every ``(xi, Q_0)`` of ``points``, at the data's times, through the sweep runner."""
    from comparisons.sweep import run_sweep

    params = [dict(friction=float(x), uptake_rate=float(q), hours=[float(h) for h in data.hours],
                   nodes=settings.nodes) for x, q in points]
    return run_sweep(model_profiles, params, cache_dir=cache_dir, scheduler=scheduler, progress=progress,
                     desc=desc, workers=workers)


def grid_axes(settings: FitSettings):
    """The fit grid's ``xi`` and ``Q_0`` values (log-spaced over `FRICTION_RANGE`, `UPTAKE_RANGE`)."""
    return np.geomspace(*FRICTION_RANGE, settings.grid[0]), np.geomspace(*UPTAKE_RANGE, settings.grid[1])


def _spline_min(lx, lq, z, fine=121):
    """Minimum of the bicubic spline through z(lx, lq): (lx*, lq*, z*, on_edge) and the fine grid."""
    from scipy.interpolate import RectBivariateSpline

    k = min(3, len(lx) - 1, len(lq) - 1)
    s = RectBivariateSpline(lx, lq, z, kx=k, ky=k, s=0)
    fx, fq = np.linspace(lx[0], lx[-1], fine), np.linspace(lq[0], lq[-1], fine)
    zz = s(fx, fq)
    i, j = np.unravel_index(int(np.argmin(zz)), zz.shape)
    on_edge = i in (0, fine - 1) or j in (0, fine - 1)
    return fx[i], fq[j], float(zz[i, j]), on_edge, (fx, fq, zz)


def fit_velocity(data_dir=None, *, quick=False, settings: FitSettings | None = None, cache_dir="results/cache/fit",
                 scheduler=None, progress=True, near_fraction=NEAR_FRACTION, bootstrap=None, seed=0, workers=None):
    """Fit ``xi`` and ``Q_0`` to the velocity profiles in ``data_dir`` (default: the packaged 0.7 % agar data).

    Parameters
    ----------
    data_dir : path, optional
        Folder of profiles and kymograph (`read_velocity_data`); None: the published data.
    quick : bool
        `QUICK` settings (coarse grid and mesh) unless ``settings`` is given; else `FULL`.
    cache_dir : path
        Cache of the runs (shared by the grid, the optimiser and the stencil).
    scheduler : str, optional
        Dask scheduler address for the grid and the stencil; None: local processes.
    workers : int, optional
        Local worker processes of the grid and the stencil (default: one per core).
    near_fraction : float
        ``f`` of the near-optimal region ``MSD <= (1 + f) MSD*``.
    bootstrap : int, optional
        Bootstrap replicates (default from the settings); 0 skips the bootstrap.
    seed : int
        Seed of the bootstrap's resampling.

    Returns
    -------
    xarray.Dataset
        ``msd(friction, uptake_rate)`` and ``msd_per_time(friction, uptake_rate, hour)`` on the
        grid; the stencil ``stencil_msd``; the optimiser's evaluations; the bootstrap minima;
        and in ``attrs`` the optimum (``friction_opt``, ``uptake_rate_opt``, ``msd_opt``), the
        near-optimal extents (``near_friction_min`` ...), the bootstrap percentiles
        (``bootstrap_friction_p16`` ...), the MSD at the paper's (20, 2) (``msd_paper``),
        the data files and the wall times.
    """
    from chemomech import ModelParameters

    t_start = time.perf_counter()
    st = settings or (QUICK if quick else FULL)
    nboot = st.bootstrap if bootstrap is None else int(bootstrap)
    data = read_velocity_data(data_dir)
    cache_dir = Path(cache_dir)
    run = dict(data=data, st=st, cache_dir=cache_dir, scheduler=scheduler, progress=progress, workers=workers)
    grid = _fit_grid(**run)
    opt = _fit_optimum(grid, **run)
    stencil = _fit_stencil(opt, level=(1 + near_fraction) * opt["m_opt"]["msd"], **run)
    boot = _fit_bootstrap(stencil, nboot, seed, len(data.hours))

    # the paper's optimum, for comparison
    defaults = ModelParameters()
    paper = (float(defaults.friction), float(defaults.uptake_rate))
    (p_paper,) = model_runs([paper], data, st, cache_dir, workers=1)
    m_paper = msd(p_paper, data)
    return _fit_dataset(data, st, grid, opt, stencil, boot, paper, m_paper, near_fraction, nboot, seed, t_start)


def _fit_grid(*, data, st, cache_dir, scheduler, progress, workers):
    """Stage 1 of `fit_velocity`: the MSD on the settings' grid and its best point."""
    t0 = time.perf_counter()
    xs, qs = grid_axes(st)
    nt = len(data.hours)
    grid_runs = model_runs([(x, q) for x in xs for q in qs], data, st, cache_dir, scheduler, progress, "fit grid",
                           workers)
    grid = np.array([msd(p, data)["per_time"] for p in grid_runs]).reshape(len(xs), len(qs), nt)
    landscape = grid.mean(axis=2)
    wall_grid = time.perf_counter() - t0
    if not np.isfinite(landscape).any():
        from chemomech.errors import ConvergenceError

        raise ConvergenceError(f"every run of the fit grid failed, e.g. {grid_runs[0].get('error')}")
    ib, jb = np.unravel_index(int(np.argmin(landscape)), landscape.shape)
    log.info("fit grid: best xi = %.4g, Q_0 = %.4g, MSD = %.5g", xs[ib], qs[jb], landscape[ib, jb])
    return dict(xs=xs, qs=qs, grid=grid, landscape=landscape, ib=ib, jb=jb, wall=wall_grid)


def _fit_optimum(g, *, data, st, cache_dir, scheduler, progress, workers):
    """Stage 2 of `fit_velocity`: Nelder-Mead in log space from the grid's best point."""
    from scipy.optimize import minimize

    xs, qs, ib, jb = g["xs"], g["qs"], g["ib"], g["jb"]
    t0 = time.perf_counter()
    evals = []

    def objective(theta):
        x, q = np.exp(theta)
        (p,) = model_runs([(x, q)], data, st, cache_dir, workers=1)
        m = msd(p, data)["msd"]
        evals.append((x, q, m))
        return m

    dx = np.log(xs[1] / xs[0]) if len(xs) > 1 else 0.2
    dq = np.log(qs[1] / qs[0]) if len(qs) > 1 else 0.2
    th0 = np.log([xs[ib], qs[jb]])
    lo, hi = np.log([FRICTION_RANGE[0], UPTAKE_RANGE[0]]), np.log([FRICTION_RANGE[1], UPTAKE_RANGE[1]])
    simplex = np.array([th0, th0 + [0.5 * dx, 0.0], th0 + [0.0, 0.5 * dq]])
    simplex = np.clip(np.where(simplex > hi, simplex - [dx, dq], simplex), lo, hi)
    res = minimize(objective, th0, method="Nelder-Mead", bounds=list(zip(lo, hi)),
                   options=dict(initial_simplex=simplex, xatol=st.xatol, fatol=1e-7, maxiter=st.maxiter))
    x_opt, q_opt = (float(v) for v in np.exp(res.x))
    (p_opt,) = model_runs([(x_opt, q_opt)], data, st, cache_dir, workers=1)
    m_opt = msd(p_opt, data)
    return dict(x_opt=x_opt, q_opt=q_opt, m_opt=m_opt, res=res, evals=evals, wall=time.perf_counter() - t0)


def _fit_stencil(o, *, level, data, st, cache_dir, scheduler, progress, workers):
    """Stage 3 of `fit_velocity`: the stencil around the optimum, widened until it holds the
    near-optimal region ``MSD <= level``, and that region's extents."""
    x_opt, q_opt = o["x_opt"], o["q_opt"]
    t0 = time.perf_counter()
    wx = wq = st.halfwidth
    for round_ in range(st.widenings + 1):
        lx = np.log(x_opt) + np.linspace(-wx, wx, st.stencil)
        lq = np.log(q_opt) + np.linspace(-wq, wq, st.stencil)
        st_runs = model_runs([(np.exp(a), np.exp(b)) for a in lx for b in lq], data, st, cache_dir, scheduler,
                             progress, "fit stencil", workers)
        # a failed run counts as far away (its squared distances 1e3: outside any region)
        sq = [squared_distances(p, data) if "error" not in p else [np.full(len(r) + 1, 1e3) for r in data.r_mm]
              for p in st_runs]
        z = np.array([methods_msd(s)["msd"] for s in sq]).reshape(len(lx), len(lq))
        *_, (fx, fq, zz) = _spline_min(lx, lq, z)
        inside = zz <= level
        open_x = bool(inside[0].any() or inside[-1].any())
        open_q = bool(inside[:, 0].any() or inside[:, -1].any())
        if not (open_x or open_q) or round_ == st.widenings:
            break
        wx, wq = wx * (2 if open_x else 1), wq * (2 if open_q else 1)
    ix, iq = inside.any(axis=1), inside.any(axis=0)
    near = dict(near_friction_min=float(np.exp(fx[ix].min())) if ix.any() else x_opt,
                near_friction_max=float(np.exp(fx[ix].max())) if ix.any() else x_opt,
                near_uptake_rate_min=float(np.exp(fq[iq].min())) if iq.any() else q_opt,
                near_uptake_rate_max=float(np.exp(fq[iq].max())) if iq.any() else q_opt)
    return dict(lx=lx, lq=lq, sq=sq, z=z, wx=wx, wq=wq, open_x=open_x, open_q=open_q, near=near, t0=t0)


def _fit_bootstrap(s, nboot, seed, nt):
    """The bootstrap of `fit_velocity` on the stencil: each replicate resamples every time's points and
    takes the spline's minimum; returns the minima, how many fell on the stencil's edge and the
    uncertainty stage's wall (from the stencil's start)."""
    lx, lq, sq = s["lx"], s["lq"], s["sq"]
    rng = np.random.default_rng(seed)
    boot = np.full((nboot, 2), np.nan)
    boot_edge = 0
    stack = [np.array([q[j] for q in sq]) for j in range(nt)]  # per time: (stencil points, N_j + 1)
    for b in range(nboot):
        zb = np.zeros(len(sq))
        for j in range(nt):
            n = stack[j].shape[1]
            zb += stack[j][:, rng.integers(0, n, n)].mean(axis=1)
        bx, bq, _, edge, _ = _spline_min(lx, lq, (zb / nt).reshape(len(lx), len(lq)))
        boot[b] = np.exp([bx, bq])
        boot_edge += int(edge)
    return dict(boot=boot, edge=boot_edge, wall=time.perf_counter() - s["t0"])


def _fit_dataset(data, st, g, o, s, b, paper, m_paper, near_fraction, nboot, seed, t_start):
    """`fit_velocity`'s result Dataset from its stages' outputs."""
    import xarray as xr

    xs, qs, grid, landscape, ib, jb = g["xs"], g["qs"], g["grid"], g["landscape"], g["ib"], g["jb"]
    x_opt, q_opt, m_opt, res, evals = o["x_opt"], o["q_opt"], o["m_opt"], o["res"], o["evals"]
    lx, lq, z, wx, wq, near = s["lx"], s["lq"], s["z"], s["wx"], s["wq"], s["near"]
    open_x, open_q = s["open_x"], s["open_q"]
    open_region = open_x or open_q
    boot, boot_edge = b["boot"], b["edge"]
    wall_grid, wall_opt, wall_unc = g["wall"], o["wall"], b["wall"]
    nt = len(data.hours)

    pct = {}
    for name, col in (("friction", 0), ("uptake_rate", 1)):
        vals = boot[:, col][np.isfinite(boot[:, col])]
        for p in (2.5, 16, 50, 84, 97.5):
            pct[f"bootstrap_{name}_p{p:g}".replace(".", "_")] = float(np.percentile(vals, p)) if vals.size else np.nan
    ev = np.array(evals) if evals else np.zeros((0, 3))
    ds = xr.Dataset(
        {
            "msd": (("friction", "uptake_rate"), landscape,
                    {"long_name": "normalised MSD of the Methods (mean over times)", "units": "1"}),
            "msd_per_time": (("friction", "uptake_rate", "hour"), grid, {"long_name": "per-time normalised MSD"}),
            "stencil_msd": (("stencil_friction", "stencil_uptake_rate"), z,
                            {"long_name": "normalised MSD on the stencil around the optimum"}),
            "eval_friction": ("evaluation", ev[:, 0], {"long_name": "Nelder-Mead evaluations: xi"}),
            "eval_uptake_rate": ("evaluation", ev[:, 1], {"long_name": "Nelder-Mead evaluations: Q_0"}),
            "eval_msd": ("evaluation", ev[:, 2], {"long_name": "Nelder-Mead evaluations: MSD"}),
            "bootstrap_friction": ("replicate", boot[:, 0], {"long_name": "bootstrap minimum: xi"}),
            "bootstrap_uptake_rate": ("replicate", boot[:, 1], {"long_name": "bootstrap minimum: Q_0"}),
            "msd_opt_per_time": ("hour", np.array(m_opt["per_time"]), {"long_name": "per-time MSD at the optimum"}),
            "msd_paper_per_time": ("hour", np.array(m_paper["per_time"]),
                                   {"long_name": "per-time MSD at the paper's xi = 20, Q_0 = 2"}),
        },
        coords={
            "friction": ("friction", xs, {"long_name": "friction xi", "units": "1 (docs/model.md section 1)"}),
            "uptake_rate": ("uptake_rate", qs, {"long_name": "uptake rate Q_0", "units": "c_0/tau_0"}),
            "hour": ("hour", np.array(data.hours), {"long_name": "time of the measured profile", "units": "h"}),
            "stencil_friction": ("stencil_friction", np.exp(lx)),
            "stencil_uptake_rate": ("stencil_uptake_rate", np.exp(lq)),
        },
        attrs=dict(
            title="fit of xi and Q_0 to velocity profiles (Methods' normalised MSD; SI Fig. S1)",
            friction_opt=x_opt, uptake_rate_opt=q_opt, msd_opt=m_opt["msd"],
            grid_friction_best=float(xs[ib]), grid_uptake_rate_best=float(qs[jb]),
            grid_msd_best=float(landscape[ib, jb]),
            paper_friction=paper[0], paper_uptake_rate=paper[1], msd_paper=m_paper["msd"],
            near_fraction=float(near_fraction), near_region_open=int(open_region),
            near_region_open_friction=int(open_x), near_region_open_uptake_rate=int(open_q), **near,
            stencil_halfwidth_ln=[float(wx), float(wq)], bootstrap_replicates=int(nboot), bootstrap_seed=int(seed),
            bootstrap_on_stencil_edge=int(boot_edge), **pct,
            optimizer="scipy.optimize.minimize Nelder-Mead in (ln xi, ln Q_0), bounded to the grid box",
            optimizer_message=str(res.message), optimizer_evaluations=int(len(evals)),
            xatol_ln=float(st.xatol), nodes=int(st.nodes), grid_shape=list(st.grid),
            n_points=int(data.n_points), n_times=int(nt), length_scale_mm=L0_MM, velocity_scale_um_per_min=V0_UM_PER_MIN,
            data_files=";".join(data.files),
            wall_time_grid_s=wall_grid, wall_time_optimizer_s=wall_opt, wall_time_uncertainty_s=wall_unc,
            wall_time_s=time.perf_counter() - t_start,
        ),
    )
    return ds


def summary_lines(ds) -> list:
    """The fit's numbers as printed lines."""
    a = ds.attrs
    hours = ", ".join(f"{h:g}" for h in ds.hour.values)
    lines = [
        f"data: {a['n_points']} points at {a['n_times']} times ({hours} h): "
        + ", ".join(Path(f).name for f in a["data_files"].split(";")),
        f"grid {a['grid_shape'][0]} x {a['grid_shape'][1]} (xi {FRICTION_RANGE[0]:g}-{FRICTION_RANGE[1]:g}, "
        f"Q_0 {UPTAKE_RANGE[0]:g}-{UPTAKE_RANGE[1]:g}, log-spaced): best xi = {a['grid_friction_best']:.3g}, "
        f"Q_0 = {a['grid_uptake_rate_best']:.3g}, MSD = {a['grid_msd_best']:.5f}",
        f"optimum (Nelder-Mead, {a['optimizer_evaluations']} runs): xi* = {a['friction_opt']:.4g}, "
        f"Q_0* = {a['uptake_rate_opt']:.4g}, MSD* = {a['msd_opt']:.5f} "
        f"(per time: {', '.join(f'{h:g} h {v:.5f}' for h, v in zip(ds.hour.values, ds.msd_opt_per_time.values))})",
        f"near-optimal region MSD <= {1 + a['near_fraction']:g} MSD*: xi in [{a['near_friction_min']:.3g}, "
        f"{a['near_friction_max']:.3g}], Q_0 in [{a['near_uptake_rate_min']:.3g}, {a['near_uptake_rate_max']:.3g}]"
        + (" (reaches the stencil's edge: at least this wide)" if a["near_region_open"] else ""),
    ]
    if a["bootstrap_replicates"]:
        lines.append(
            f"bootstrap over the measured points ({a['bootstrap_replicates']} replicates), 16-84 %: "
            f"xi in [{a['bootstrap_friction_p16']:.3g}, {a['bootstrap_friction_p84']:.3g}], "
            f"Q_0 in [{a['bootstrap_uptake_rate_p16']:.3g}, {a['bootstrap_uptake_rate_p84']:.3g}]"
            + (f"; {a['bootstrap_on_stencil_edge']} minima on the stencil's edge" if a["bootstrap_on_stencil_edge"]
               else ""))
    lines.append(f"paper's xi = {a['paper_friction']:g}, Q_0 = {a['paper_uptake_rate']:g} (40 profiles): "
                 f"MSD = {a['msd_paper']:.5f} on these data ({a['msd_paper'] / a['msd_opt']:.3f} x MSD*)")
    lines.append(f"wall time {a['wall_time_s']:.1f} s (grid {a['wall_time_grid_s']:.1f} s, optimiser "
                 f"{a['wall_time_optimizer_s']:.1f} s, uncertainty {a['wall_time_uncertainty_s']:.1f} s)")
    return lines


def write_synthetic_data(folder, friction, uptake_rate, *, template=None, seed=0, nodes=FULL.nodes,
                         radius_noise_mm=None, velocity_noise=True):
    """Write velocity profiles and a kymograph that the model itself made, with measured-size noise.

    The profiles are the model's ``v`` at the template's radii (those inside the model's
    biofilm) plus Gaussian noise of the template's ``v_std`` (none if ``velocity_noise`` is
    False); the kymograph is the model's
    ``r_b`` every 15 min from 0 to the last time plus Gaussian noise of ``radius_noise_mm``
    (default: the template kymograph's own scatter, estimated from its second differences).
    For checking that the fit recovers known parameters. Returns the folder.
    """
    from chemomech import ModelParameters, Scales
    from lagrangian import solve

    tpl = template or read_velocity_data()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    sc = Scales()
    t_end = max(tpl.hours)
    ds = solve(ModelParameters(friction=float(friction), uptake_rate=float(uptake_rate)),
               tau_end=float(sc.from_h(t_end)), save_every=0.025, nodes=nodes)
    for h, r_t, s_t in zip(tpl.hours, tpl.r_mm, tpl.v_std_um_per_min):
        d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
        r_m, v_m = sc.to_mm(d.r.values), sc.velocity_um_per_min(d.v.values)
        keep = r_t <= r_m[-1]
        v = np.interp(r_t[keep], r_m, v_m) + rng.normal(0.0, 1.0, keep.sum()) * s_t[keep] * velocity_noise
        rows = np.column_stack([r_t[keep], v, s_t[keep]])
        np.savetxt(folder / f"velocity_profile_synthetic_t{h:g}h.csv", rows, delimiter=",", fmt="%.6g",
                   header=",".join(PROFILE_COLUMNS), comments="")
    if radius_noise_mm is None:
        sel = tpl.kymograph_t_h <= t_end + 1
        radius_noise_mm = float(np.std(np.diff(tpl.kymograph_radius_mm[sel], 2)) / np.sqrt(6))
    t = np.arange(0.0, t_end + 1e-9, 0.25)
    rb = np.interp(sc.from_h(t), ds.tau.values, sc.to_mm(ds.r_b.values)) + rng.normal(0.0, radius_noise_mm, t.size)
    np.savetxt(folder / "kymograph_synthetic.csv", np.column_stack([t, rb]), delimiter=",", fmt="%.6g",
               header=",".join(KYMOGRAPH_COLUMNS), comments="")
    return folder
