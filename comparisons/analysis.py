"""Post-processing of Lagrangian results for the paper's figures (Figs. 2-3, 4, S6-S8, S10).

Pure functions of a result Dataset (schema of docs/model.md section 8); no plotting here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["fei2021_dir", "read_velocity_profile", "read_kymograph", "kymograph_edge", "curve_squared_distances",
           "methods_msd", "velocity_msd", "measure_above",
           "max_hoop_compression", "stage1_duration", "prestress", "pattern_extent", "wrinkle_onset",
           "kinematic_stages", "edge_centre_crossing"]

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


def curve_squared_distances(r_exp, v_exp, r_model, v_model, *, length=L0_MM, velocity=V0_UM_PER_MIN):
    """Normalised squared distance of each measured point to a model profile (Methods).

    .. math::

        \\Delta s_i^2 = \\min_r \\Big[\\Big(\\frac{\\hat r_i - r}{L_0}\\Big)^2
                       + \\Big(\\frac{\\hat v_i - v(r)}{V_0}\\Big)^2\\Big]

    with ``v(r)`` the piecewise-linear profile through the model's nodes
    ``(r_model, v_model)`` on ``0 <= r <= r_b`` (the minimum is exact: each point is
    projected on every segment). Lengths in mm, velocities in um/min; ``L_0 = 5 mm``,
    ``V_0 = 3 um/min`` by default.

    >>> float(curve_squared_distances([0.0], [3.0], [0.0, 5.0], [0.0, 0.0])[0])
    1.0
    """
    p = np.column_stack([np.asarray(r_exp, float) / length, np.asarray(v_exp, float) / velocity])
    q = np.column_stack([np.asarray(r_model, float) / length, np.asarray(v_model, float) / velocity])
    a, b = q[:-1], q[1:]
    ab = b - a
    den = np.maximum(np.einsum("kj,kj->k", ab, ab), 1e-300)
    ap = p[:, None, :] - a[None, :, :]
    t = np.clip(np.einsum("ikj,kj->ik", ap, ab) / den, 0.0, 1.0)
    d = ap - t[..., None] * ab[None, :, :]
    return np.einsum("ikj,ikj->ik", d, d).min(axis=1)


def methods_msd(squared_distances_per_time) -> dict:
    """The Methods' normalised MSD from the squared distances of each time.

    .. math::

        \\mathrm{MSD} = \\frac{1}{N_t}\\sum_{j=1}^{N_t} \\frac{1}{N_j + 1}
                         \\sum_{i=1}^{N_j + 1} \\Delta s_{i,j}^2

    Each time ``t_j`` contributes the mean over its ``N_j`` profile points and its one
    edge point (the Methods' normalisation ``1/((N_j + 1) N_t)`` with ``N_j`` inside the
    sum over times: SI Fig. S1A is a time average of per-time MSDs, S1B plots them).

    >>> methods_msd([[0.0, 1.0], [1.0, 1.0, 1.0, 1.0]])["msd"]
    0.75
    """
    per = [float(np.mean(np.asarray(sq, float))) for sq in squared_distances_per_time]
    return {"msd": float(np.mean(per)), "per_time": per}


def kymograph_edge(hours, data_dir: Path | None = None):
    """Measured (biofilm radius in mm, edge velocity in um/min) at ``hours`` from the 0.7 % kymograph.

    The edge velocity is the kymograph's central difference (``numpy.gradient``), linearly
    interpolated in time.
    """
    tk, rk = read_kymograph(data_dir)
    vk = np.gradient(rk, tk) * 1000.0 / 60.0  # mm/h -> um/min
    return np.interp(hours, tk, rk), np.interp(hours, tk, vk)


def velocity_msd(ds, hours=(1, 6, 16), scales=None, data_dir: Path | None = None) -> dict:
    """Normalised mean squared distance between simulated and measured velocity profiles (Methods).

    For every measured point (r_i, v_i) at time t_j, `curve_squared_distances` with
    L0 = 5 mm, V0 = 3 um/min, plus one point per time for (biofilm radius, edge velocity)
    against the kymograph (`kymograph_edge`); the MSD is `methods_msd`, the mean over
    times of each time's mean. Only the three published profiles (1, 6, 16 h) are
    available, not the paper's 40 times (docs/model.md section 11, item 10).
    ``per_time`` maps each hour to its mean.
    """
    from chemomech import Scales

    sc = scales or Scales()
    rk, vk = kymograph_edge(np.asarray(hours, float), data_dir)
    sq = []
    for j, h in enumerate(hours):
        r_exp, v_exp, _ = read_velocity_profile(h, data_dir)
        d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
        r_mm = np.asarray(sc.to_mm(d.r.values))
        v = np.asarray(sc.velocity_um_per_min(d.v.values))
        pts = curve_squared_distances(r_exp, v_exp, r_mm, v)
        edge = ((rk[j] - r_mm[-1]) / L0_MM) ** 2 + ((vk[j] - v[-1]) / V0_UM_PER_MIN) ** 2
        sq.append(np.append(pts, edge))
    out = methods_msd(sq)
    return {"msd": out["msd"], "per_time": dict(zip(hours, out["per_time"]))}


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


def edge_centre_crossing(friction, edge, centre):
    """The first friction at which the edge and centre hoop stresses cross (main Fig. 3F), or None.

    ``edge`` and ``centre`` are the magnitudes |sigma_tt| at the rim and the centre over the increasing
    ``friction`` values; the crossing is the zero of edge - centre interpolated linearly in ln xi between
    the first two neighbours where the difference changes sign.

    >>> round(edge_centre_crossing([1.0, 10.0, 100.0], [3.0, 1.0, 0.5], [1.0, 2.0, 3.0]), 6)
    4.641589
    """
    xi, edge, centre = (np.asarray(a, dtype=float) for a in (friction, edge, centre))
    diff = edge - centre
    idx = np.where(np.sign(diff[:-1]) != np.sign(diff[1:]))[0]
    if not idx.size:
        return None
    i = idx[0]
    return float(np.exp(np.interp(0.0, [diff[i], diff[i + 1]] if diff[i] < diff[i + 1] else [diff[i + 1], diff[i]],
                                  [np.log(xi[i]), np.log(xi[i + 1])] if diff[i] < diff[i + 1]
                                  else [np.log(xi[i + 1]), np.log(xi[i])])))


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


def prestress(ds):
    """Flat-film pre-stresses (s0_rr, s0_tt) / G_b at the nodes, arrays (tau, R0), incompressible law.

    Recovered from the saved r, lambda_g and gamma: F_e,tt = r/(R0 lambda_g),
    F_e,rr = 1/(gamma F_e,tt), s0_ii = F_e,ii^2 - gamma^2; at R0 = 0 (isotropy)
    F_e = gamma^(-1/2). In a wrinkled run these are the closure's inputs, whereas
    sigma_rr and sigma_tt are the relaxed stresses (docs/model.md section 9).
    """
    if ds.attrs.get("poisson_ratio", "none") != "none":
        raise ValueError("prestress: the incompressible law only (poisson_ratio = none)")
    arr, att = elastic_stretches(ds)
    g = ds.vertical_stretch.values
    return arr**2 - g**2, att**2 - g**2


def material_radius(ds):
    """The nodes' material radius R0 at each save, array (tau, R0).

    A rezoned Lagrangian run (`lagrangian.remesh`) carries it as ``material_radius``: its nodes are
    other material points after each rezone, and the ``R0`` coordinate is the starting mesh's.
    Otherwise it is the ``R0`` coordinate at every save.
    """
    if "material_radius" in ds:
        return ds["material_radius"].values
    return np.broadcast_to(ds.R0.values, (ds.sizes["tau"], ds.sizes["R0"]))


def elastic_stretches(ds):
    """Elastic stretches (F_e,rr, F_e,tt) of the flat film at the nodes, arrays (tau, R0), incompressible law.

    F_e,tt = r/(R0 lambda_g), F_e,rr = 1/(gamma F_e,tt), and F_e = gamma^(-1/2) at R0 = 0 (see
    `prestress`); the pre-strains are |eps0_ii| = 1 - F_e,ii.
    """
    R0 = material_radius(ds)
    r, lam, g = ds.r.values, ds.growth_stretch.values, ds.vertical_stretch.values
    att = np.empty_like(r)
    att[:, 1:] = r[:, 1:] / (R0[:, 1:] * lam[:, 1:])
    att[:, 0] = g[:, 0] ** -0.5
    return 1.0 / (g * att), att


def _outer_crossing(x, m):
    """Largest x where the piecewise-linear m changes from >= 0 (inside) to < 0 going outward; nan if m < 0 everywhere."""
    inside = m >= 0
    if not inside.any():
        return float("nan")
    k = int(np.flatnonzero(inside)[-1])
    if k == len(x) - 1:
        return float(x[-1])
    return float(x[k] + (x[k + 1] - x[k]) * m[k] / (m[k] - m[k + 1]))


def pattern_extent(ds, sigma_c=None):
    """Outer radius r of the wrinkled and the zigzag regions at each saved time (nan where absent).

    The regions are the closure's (both closures share them, docs/model.md section 9):
    wrinkled where D = |s0_tt| - sigma_c >= 0, zigzag where 2|s0_rr| - |s0_tt| - sigma_c >= 0,
    with the pre-stresses of `prestress`. Each boundary is the outermost zero of the
    piecewise-linear margin on the current radius r (second order in the mesh size),
    the rim r_b if the region reaches it.

    Returns
    -------
    dict of ndarray (tau,)
        ``wrinkled_outer``, ``zigzag_outer`` (current radius, units of R_b0 = 2 mm).
    """
    sc = float(ds.attrs["critical_stress"] if sigma_c is None else sigma_c)
    srr0, stt0 = prestress(ds)
    D = -stt0 - sc
    Z = -2 * srr0 + stt0 - sc
    r = ds.r.values
    return dict(wrinkled_outer=np.array([_outer_crossing(r[k], D[k]) for k in range(r.shape[0])]),
                zigzag_outer=np.array([_outer_crossing(r[k], Z[k]) for k in range(r.shape[0])]))


def wrinkle_onset(ds):
    """First saved time with wrinkles, and where: (tau, R0 range, r/r_b range) of the nodes with A~ > 0.

    Returns None if the run never wrinkles. The time resolution is the save interval.
    """
    if "amplitude" not in ds:
        return None
    A = ds.amplitude.values
    on = (A > 0).any(axis=1)
    if not on.any():
        return None
    k = int(np.argmax(on))
    j = np.flatnonzero(A[k] > 0)
    R0 = material_radius(ds)[k]
    x = ds.r.values[k] / ds.r.values[k, -1]
    return dict(tau=float(ds.tau.values[k]), R0=(float(R0[j[0]]), float(R0[j[-1]])),
                r_over_rb=(float(x[j[0]]), float(x[j[-1]])), index=k)


def kinematic_stages(ds, level=0.5):
    """Where the model puts the three kinematic stages of SI III, from its velocity profiles.

    The measure is the velocity at half the radius relative to uniform expansion,
    ``rho(tau) = v(r_b/2) / (v_b/2)``: 0 while the interior is immobile and only the
    edge moves (stage I), 1 for uniform expansion ``v ~ r`` (stage II), falling again
    when the nutrient-starved centre slows while the edge keeps moving (stage III).
    Stage II is taken to start when ``rho`` first rises through ``level`` (midway between
    the two limits by default) and stage III to start when it first falls back below it
    (linear interpolation between saved times).

    Returns
    -------
    dict
        ``tau`` and ``rho`` (arrays), ``stage2_start`` and ``stage3_start`` (tau; nan if not
        reached) and ``rho_max``.
    """
    tau = ds.tau.values
    r, v = ds.r.values, ds.v.values
    rho = np.full(tau.size, np.nan)
    for k in range(tau.size):
        if v[k, -1] > 0:
            rho[k] = np.interp(0.5 * r[k, -1], r[k], v[k]) / (0.5 * v[k, -1])

    def crossing(start, rising):
        for k in range(max(start, 1), tau.size):
            a, b = rho[k - 1], rho[k]
            if np.isfinite(a) and np.isfinite(b) and ((a < level <= b) if rising else (a >= level > b)):
                return float(tau[k - 1] + (tau[k] - tau[k - 1]) * (level - a) / (b - a)), k
        return float("nan"), tau.size

    t2, k2 = crossing(1, True)
    t3, _ = crossing(k2, False)
    return {"tau": tau, "rho": rho, "stage2_start": t2, "stage3_start": t3, "rho_max": float(np.nanmax(rho))}
