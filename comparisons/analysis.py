"""Post-processing of Lagrangian results for the paper's figures (Figs. 2-3, S6-S8, S10).

Pure functions of a result Dataset (schema of docs/model.md section 8); no plotting here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["fei2021_dir", "read_velocity_profile", "read_kymograph", "velocity_msd", "measure_above",
           "max_hoop_compression", "stage1_duration"]

#: characteristic scales of the Methods' normalised squared distance
L0_MM = 5.0
V0_UM_PER_MIN = 3.0


def fei2021_dir() -> Path:
    """The experimental data of the paper, shipped with the package (`comparisons/data/fei2021`).

    Loaded through `importlib.resources`, so it works from an installed wheel as from a
    clone; the files and their columns are described in ``README.md`` beside them and in
    docs/model.md section 12.
    """
    from importlib.resources import files

    path = Path(str(files("comparisons.data") / "fei2021"))
    if not (path / "kymograph_agar0.7.csv").is_file():
        raise FileNotFoundError(f"the packaged experimental data is missing from {path}: reinstall the package")
    return path


def read_velocity_profile(hours: int, data_dir: Path | None = None):
    """(r_mm, v_mean_um_per_min, v_std_um_per_min) of main Fig. 2D, 0.7 % agar, at t = `hours` h."""
    path = (data_dir or fei2021_dir()) / f"velocity_profile_agar0.7_t{hours}h.csv"
    if not path.exists():
        raise FileNotFoundError(f"missing experimental velocity profile {path}")
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    return d[:, 0], d[:, 1], d[:, 2]


def read_kymograph(data_dir: Path | None = None):
    """(t_h, biofilm_radius_mm) on 0.7 % agar (main Fig. 1B)."""
    path = (data_dir or fei2021_dir()) / "kymograph_agar0.7.csv"
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    return d[:, 0], d[:, 1]


def velocity_msd(ds, hours=(1, 6, 16), scales=None, data_dir: Path | None = None) -> dict:
    """Normalised mean squared distance between simulated and measured velocity profiles (Methods).

    For every measured point (r_i, v_i) at time t_j,
    Delta s^2 = min_r [((r_i - r)/L0)^2 + ((v_i - v(r, t_j))/V0)^2], L0 = 5 mm, V0 = 3 um/min,
    plus one point per time for (biofilm radius, edge velocity) against the kymograph
    (edge velocity from its central differences); MSD is the mean over all points.
    Only the three published profiles (1, 6, 16 h) are available, not the paper's 40 times.
    """
    from chemomech import Scales

    sc = scales or Scales()
    tk, rk = read_kymograph(data_dir)
    vk = np.gradient(rk, tk) * 1000.0 / 60.0  # mm/h -> um/min
    per_time = {}
    allsq = []
    for h in hours:
        r_exp, v_exp, _ = read_velocity_profile(h, data_dir)
        d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
        r_mm = np.asarray(sc.to_mm(d.r.values))
        v = np.asarray(sc.velocity_um_per_min(d.v.values))
        rr = np.linspace(0.0, r_mm[-1], 2001)
        vv = np.interp(rr, r_mm, v)
        sq = [np.min(((ri - rr) / L0_MM) ** 2 + ((vi - vv) / V0_UM_PER_MIN) ** 2) for ri, vi in zip(r_exp, v_exp)]
        sq.append(((np.interp(h, tk, rk) - r_mm[-1]) / L0_MM) ** 2
                  + ((np.interp(h, tk, vk) - v[-1]) / V0_UM_PER_MIN) ** 2)
        per_time[h] = float(np.mean(sq))
        allsq.extend(sq)
    return {"msd": float(np.mean(allsq)), "per_time": per_time}


def measure_above(x, y, level):
    """Length of {x : y(x) > level} for the piecewise-linear interpolant of nodal y (x increasing).

    >>> float(measure_above([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], 0.5))
    1.0
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float) - level
    total = 0.0
    for i in range(len(x) - 1):
        a, b = y[i], y[i + 1]
        h = x[i + 1] - x[i]
        if a > 0 and b > 0:
            total += h
        elif a > 0 or b > 0:
            total += h * max(a, b) / abs(b - a)
    return total


def max_hoop_compression(r, sigma_tt, alpha):
    """Position r*, |sigma_tt|(r*) and alpha(r*) of the largest circumferential compression.

    A parabola through the largest sample and its neighbours locates the maximum between nodes.
    """
    s = -np.asarray(sigma_tt)
    k = int(np.argmax(s))
    if 0 < k < len(s) - 1:
        x0, x1, x2 = r[k - 1], r[k], r[k + 1]
        y0, y1, y2 = s[k - 1], s[k], s[k + 1]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        B = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
        if A < 0:
            xs = -B / (2 * A)
            C = y1 - A * x1**2 - B * x1
            return float(xs), float(A * xs**2 + B * xs + C), float(np.interp(xs, r, alpha))
    return float(r[k]), float(s[k]), float(alpha[k])


def stage1_duration(ds, threshold=1e-8, R0=0.5):
    """T_1: first time u(R0) = r - R0 exceeds `threshold` (log-linear interpolation between saves)."""
    u = (ds.r - ds.R0).interp(R0=R0).values
    tau = ds.tau.values
    k = int(np.argmax(u > threshold))
    if k == 0:
        return float("nan")
    lo, hi = np.log(max(u[k - 1], 1e-300)), np.log(u[k])
    return float(np.interp(np.log(threshold), [lo, hi], tau[k - 1:k + 1]))
