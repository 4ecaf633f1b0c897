"""Two inocula 3 apart grow and press on each other (Eulerian Cartesian grid): phase, stress anisotropy, nutrient.

A scene no axisymmetric solver can run, and the paper has no such scene: two
discs of radius 1 (R_b0) centred at x = -1.5 and +1.5, xi = 20, the reduced
surface nutrient model. `chemomech.scene.least_model` sends it to the Eulerian
Cartesian phase-field grid (the reason is recorded in the result). Rows: the
phase field phi, the principal-stress difference sigma_1 - sigma_2 (the stress
anisotropy) and the nutrient c at four times; then each colony's radius along
the axis away from the other and towards it against the single colony on the
same cells and on the polar grid at the same (dx, eps), the stresses and c on
the axis through both centres, and the mass bookkeeping and mirror defects.

What the model predicts at the contact (measured at dx = 0.15, eps = 0.24,
tau = 1.2, 12 h): the colonies do not merge into one phase-field region; their
facing rims stop about 2 eps apart, pressing on each other across a strip of
trapped exterior material (phase 0.23 at the midpoint). The facing rim is
compressed about isotropically and three to four times harder than the free
outer rim (sigma_xx = -10.0, sigma_yy = -9.5 against -2.6, -3.1 G_b), where
the hoop relief of a free edge is lost; it is nutrient-poorer (c = 0.49 against
0.77 at the outer rim), as the uptake of both colonies draws on the strip; the
radius towards the other colony stalls (1.23 at 12 h against 1.83 outward),
while the outward radius runs 0.3 % ahead of the single colony's. The gap
narrows with the interface width, more slowly than eps (0.60, 0.55, 0.50 at
tau = 1 for eps = 0.30, 0.24, 0.20; dx = eps/1.6), so these grids do not show
the colonies merging, and the sharp limit is not settled here. Until
contact (the inward radius 1 % short of the outward one, tau = 0.33) the
outward radius equals the single colony's within 3e-6.

The scene is a flat film (no critical stress). The Cartesian grid now has the
wrinkling closures (`eulerian.cartesian.PHYSICS`), but no wrinkling panel is drawn yet.
Runs: explicit Euler at a fixed step, compiled with the numba right-hand side
(`eulerian.solver`, the same states as py-pde's Euler stepper; py-pde's adaptive
Runge-Kutta recompiles its stepper for every solve, ~100 s on the loaded machine).
The step is set by stability (dt ~ dx^2), not accuracy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "merge"
CENTRES = ((-1.5, 0.0), (1.5, 0.0))
#: numerics: grid spacing dx, interface width eps, final time, explicit Euler step.
#: Full: eps = 1.6 dx (the Cartesian default ratio); at dx = 0.15 with two colonies: dt = 8e-4 blew up
#: before tau = 0.5, 3e-4 at tau = 0.78 in the ghost material beside the symmetry line, 1.5e-4 ran to
#: 1.2 (measured). The mass drift grows after contact (1.8 % at tau = 1.2, dx = 0.15), close to the
#: solver's 2 % limit: the runs stop at tau = 1.2.
#: Quick: the quick figure's earlier eps = 0.3 on a coarser grid, dx = 0.25 (eps = 1.2 dx): measured
#: side by side against dx = 0.1875 at the same eps, contact at tau = 0.325 against 0.326, outward
#: radius at tau = 1 1.599 against 1.600, towards the other 1.184 against 1.200, mass drift 2.6 %
#: against 2.8 %; the runs take ~1/2.5 of the time. dt = 7e-4 blew up at tau = 0.88 (9e-4 at 0.74),
#: 5e-4 ran; 4.5e-4 is used.
#: dx divides 1.5, so that both grids have even cell counts with the centres on cell faces, cell for
#: cell alike about each colony's centre (and x = 0 a face: no cell equidistant from both centres)
SETTINGS = {True: dict(dx=0.25, eps=0.3, tau_end=1.0, dt=4.5e-4),
            False: dict(dx=0.15, eps=0.24, tau_end=1.2, dt=1.5e-4)}
#: relative difference between the inward and the outward radius that marks contact (`touch_time`)
CONTACT = 0.01


def _domain(dx, tau_end, eps):
    """Half side of the single-colony grid (a multiple of dx) and of the two-colony grid (+1.5: same cell alignment)."""
    from chemomech import ModelParameters
    from eulerian.domain import required_domain

    from ..predict import expected_radius

    p = ModelParameters(friction=20.0)
    need = required_domain(p, tau_end, eps, expected_radius(p, tau_end))
    half = dx * np.ceil(need / dx)
    return float(half), float(half + 1.5)


def run_pair(dx, tau_end, dt, *, save_every=0.05, cache_dir=None, progress=False, mass_tolerance=0.05,
             eps=None):
    """The two-colony run, the single colony on the same cells and the polar run at the same (dx, eps).

    Returns dict(two=, single=, polar=) of Datasets (cached in ``cache_dir`` when given).
    """
    from chemomech import ModelParameters
    from chemomech.results import cached_run
    from chemomech.scene import Scene

    from ..predict import eulerian_solve
    from ..scenes import run_scene

    params = ModelParameters(friction=20.0)
    eps = 1.6 * dx if eps is None else float(eps)
    half1, half2 = _domain(dx, tau_end, eps)
    # the diffuse-domain mass drift grows after contact (1.8 % at tau = 1.2, dx = 0.15): the run guard is
    # raised from 2 % to 5 %; the drift itself is drawn, printed and tested (tests/test_merge.py)
    num = dict(interface_width=eps, method="explicit", dt=dt, progress=progress,
               mass_tolerance=mass_tolerance)
    scene = Scene(name="merge", params=params, inocula=CENTRES, tau_end=tau_end, save_every=save_every)
    jobs = {
        "two": lambda: run_scene(scene, cells=int(round(2 * half2 / dx)), domain=half2, **num),
        "single": lambda: eulerian_solve(params, tau_end=tau_end, save_every=save_every, grid="cartesian",
                                         cells=int(round(2 * half1 / dx)), domain=half1, **num),
        "polar": lambda: eulerian_solve(params, tau_end=tau_end, save_every=save_every, grid="polar",
                                        cells=int(round(half1 / dx)), domain=half1, interface_width=eps,
                                        transport="upwind", mass_tolerance=0.2),  # a reference radius only
    }
    out = {}
    for name, compute in jobs.items():
        key = dict(run=name, dx=dx, eps=eps, dt=dt, tau_end=tau_end, save_every=save_every, params=repr(params),
                   centres=CENTRES)
        out[name] = compute() if cache_dir is None else cached_run(Path(cache_dir), f"{NAME}-{name}", key, compute)
    return out


def _axis_row(ds, name):
    """Field `name` on the line y = 0 (mean of the two rows beside it; the runs are even in y), (tau, x)."""
    y = ds["y"].values
    j = np.argsort(np.abs(y))[:2]
    return np.mean(ds[name].values[:, :, j], axis=2)


def outward_radius(ds, centre, direction):
    """r(tau): where |chi - c| = 1 on the axis y = 0, from the centre along +x (direction +1) or -x (-1)."""
    from eulerian.results import crossing

    x = ds["x"].values
    R0 = _axis_row(ds, "R0")
    s = direction * (x - centre[0])
    keep = s >= 0
    order = np.argsort(s[keep])
    return np.array([crossing(s[keep][order], -row[keep][order], -1.0) for row in R0])


def touch_time(ds, centre=CENTRES[1]):
    """Contact: the first tau at which a colony's radius towards the other falls short of its outward
    radius by `CONTACT` (linear in tau); nan if never. Before it the colonies grow as if alone."""
    r_out = outward_radius(ds, centre, +1)
    r_in = outward_radius(ds, centre, -1 if centre[0] > 0 else +1)
    lag = 1.0 - r_in / r_out
    tau = ds["tau"].values
    k = np.nonzero(lag >= CONTACT)[0]
    if k.size == 0:
        return float("nan")
    k = k[0]
    if k == 0:
        return float(tau[0])
    return float(tau[k - 1] + (CONTACT - lag[k - 1]) / (lag[k] - lag[k - 1]) * (tau[k] - tau[k - 1]))


def midpoint_phase(ds):
    """The phase field at the midpoint (0, 0) between the centres, per saved time."""
    x, y = ds["x"].values, ds["y"].values
    i, j = np.argsort(np.abs(x))[:2], np.argsort(np.abs(y))[:2]
    return ds["phase"].values[:, i][:, :, j].mean(axis=(1, 2))


def axis_profile(ds, tau, name):
    """Field `name` on the axis y = 0 at `tau`: (x, values)."""
    k = int(np.argmin(np.abs(ds["tau"].values - tau)))
    return ds["x"].values, _axis_row(ds, name)[k]


def facing_rims(ds, tau, centre=CENTRES[1]):
    """Values on the axis just inside colony `centre`'s rim facing the other colony and its outer rim.

    The cells with phase >= 1/2 nearest to each rim on y = 0: dict(inner=..., outer=...) of
    sigma_xx (normal to the contact line), sigma_yy (along it), c and x.
    """
    x, ph = axis_profile(ds, tau, "phase")
    inside = np.nonzero((ph >= 0.5) & (x > 0) if centre[0] > 0 else (ph >= 0.5) & (x < 0))[0]
    ii, io = (inside[0], inside[-1]) if centre[0] > 0 else (inside[-1], inside[0])
    out = {}
    for key, i in (("inner", ii), ("outer", io)):
        out[key] = {"x": float(x[i]), **{n: float(axis_profile(ds, tau, n)[1][i]) for n in ("sigma_xx", "sigma_yy", "c")}}
    return out


def mirror_defect(ds, name):
    """max |f(x, y) - f(-x, y)| / max |f| per saved time."""
    f = ds[name].values
    d = np.abs(f - f[:, ::-1, :])
    return np.nanmax(d.reshape(f.shape[0], -1), axis=1) / np.nanmax(np.abs(f))


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Run the merge (cached), draw NAME.png, write NAME.nc; print and return the contact-line numbers."""
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech import Scales
    from chemomech.results import write_atomic

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    st = SETTINGS[bool(quick)]
    runs = run_pair(st["dx"], st["tau_end"], st["dt"], eps=st["eps"], cache_dir=out_dir / "cache", progress=progress)
    two, single, polar = runs["two"], runs["single"], runs["polar"]
    tau = two["tau"].values
    t_touch = touch_time(two)
    t_end = float(tau[-1])
    times = [float(tau[np.argmin(np.abs(tau - t))]) for t in (0.5 * t_touch, t_touch, 0.5 * (t_touch + t_end), t_end)]
    x_mm, y_mm = sc.to_mm(two["x"].values), sc.to_mm(two["y"].values)
    ext = [x_mm[0], x_mm[-1], y_mm[0], y_mm[-1]]

    r_out = outward_radius(two, CENTRES[1], +1)
    box = float(sc.to_mm(CENTRES[1][0] + np.nanmax(r_out) + 0.6))  # the biofilm and its layer, in mm
    fig, axes = plt.subplots(4, 4, figsize=(18, 17))
    for col, t in enumerate(times):
        e = two.sel(tau=t, method="nearest")
        panels = ((e["phase"].values, "phase phi", "viridis", (0, 1)),
                  (sc.to_kPa(e["sigma_1"].values - e["sigma_2"].values), "sigma_1 - sigma_2 (kPa)", "magma", None),
                  (e["c"].values, "c / c_0", "cividis", (0, 1)))
        for row, (f, label, cmap, lim) in enumerate(panels):
            ax = axes[row, col]
            im = ax.imshow(f.T, origin="lower", extent=ext, cmap=cmap,
                           vmin=None if lim is None else lim[0], vmax=None if lim is None else lim[1])
            ax.contour(x_mm, y_mm, e["phase"].values.T, levels=[0.5], colors="w", linewidths=0.8)
            ax.set_title(f"{label}, t = {sc.to_h(t):.1f} h")
            ax.set_xlim(-box, box)
            ax.set_ylim(-box, box)
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            fig.colorbar(im, ax=ax, shrink=0.8)
    # radii
    ax = axes[3, 0]
    r_in = outward_radius(two, CENTRES[1], -1)
    r_one = outward_radius(single, (0.0, 0.0), +1)
    t_h = sc.to_h(tau)
    ax.plot(t_h, sc.to_mm(r_out), "r-", label="two colonies: outward axis")
    ax.plot(t_h, sc.to_mm(r_in), "r:", label="two colonies: towards the other")
    ax.plot(t_h, sc.to_mm(r_one), "k--", label="single colony, same grid")
    ax.plot(sc.to_h(polar["tau"].values), sc.to_mm(polar["r_b"].values), "b-.", lw=0.8, label="single colony, polar")
    ax.axvline(sc.to_h(t_touch), color="0.5", lw=0.8)
    ax.set_xlabel("t (h)")
    ax.set_ylabel("radius from its centre (mm)")
    ax.legend(fontsize=8)
    # the axis through both centres at the end, against the single colony (shifted to the same centre)
    ax = axes[3, 1]
    xa, sxx = axis_profile(two, t_end, "sigma_xx")
    _, syy = axis_profile(two, t_end, "sigma_yy")
    xs, sxx1 = axis_profile(single, t_end, "sigma_xx")
    _, syy1 = axis_profile(single, t_end, "sigma_yy")
    ax.plot(sc.to_mm(xa), sc.to_kPa(sxx), "r-", label="sigma_xx, two colonies")
    ax.plot(sc.to_mm(xa), sc.to_kPa(syy), "b-", label="sigma_yy, two colonies")
    ax.plot(sc.to_mm(xs + CENTRES[1][0]), sc.to_kPa(sxx1), "r:", label="sigma_xx, single colony")
    ax.plot(sc.to_mm(xs + CENTRES[1][0]), sc.to_kPa(syy1), "b:", label="sigma_yy, single colony")
    ax.set_xlabel("x on the axis y = 0 (mm)")
    ax.set_ylabel("stress (kPa)")
    ax.set_title(f"axis through the centres, t = {sc.to_h(t_end):.1f} h")
    ax.legend(fontsize=7)
    ax = axes[3, 2]
    _, ca = axis_profile(two, t_end, "c")
    _, c1 = axis_profile(single, t_end, "c")
    _, pa = axis_profile(two, t_end, "phase")
    ax.plot(sc.to_mm(xa), ca, "g-", label="c, two colonies")
    ax.plot(sc.to_mm(xs + CENTRES[1][0]), c1, "g:", label="c, single colony")
    ax.plot(sc.to_mm(xa), pa, "k-", lw=0.8, label="phase, two colonies")
    ax.set_xlabel("x on the axis y = 0 (mm)")
    ax.set_ylabel("c / c_0, phase")
    ax.legend(fontsize=7)
    ins = ax.inset_axes([0.55, 0.12, 0.4, 0.3])
    ins.plot(t_h, midpoint_phase(two), "k-")
    ins.set_title("phase at the midpoint vs t (h)", fontsize=7)
    ins.tick_params(labelsize=6)
    ax = axes[3, 3]
    m, prod = two["mass"].values, two["mass_produced"].values
    drift = np.abs(m - m[0] - prod) / m
    ms, ps = single["mass"].values, single["mass_produced"].values
    ax.semilogy(t_h, np.maximum(drift, 1e-16), "r-", label="mass drift, two colonies")
    ax.semilogy(t_h, np.maximum(np.abs(ms - ms[0] - ps) / ms, 1e-16), "k--", label="mass drift, single")
    mirror = mirror_defect(two, "phase")
    ax.semilogy(t_h, np.maximum(mirror, 1e-17), "b-", label="mirror defect of phi")
    ax.set_xlabel("t (h)")
    ax.set_ylabel("relative defect")
    ax.legend(fontsize=8)
    eps = float(two.attrs["interface_width"])
    fig.suptitle(f"Two inocula 3 R_b0 apart (xi = 20), Eulerian Cartesian grid dx = {st['dx']:g}, eps = {eps:.3g}"
                 + (" [quick]" if quick else "") + "; the paper has no such scene")
    if quick:  # tight_layout of the 16 panels took ~4 s of the quick figure's ~20 s (measured)
        fig.subplots_adjust(left=0.05, right=0.97, bottom=0.04, top=0.95, hspace=0.35, wspace=0.35)
    else:
        fig.tight_layout()
    png = out_dir / f"{NAME}.png"
    fig.savefig(png, dpi=80 if quick else 110)
    plt.close(fig)

    # numbers: the facing rims against the outer rims and the centres
    before = tau < t_touch
    rel = np.abs(r_out[before] / r_one[before] - 1)
    rb_pol = np.interp(tau, polar["tau"].values, polar["r_b"].values)
    rims = facing_rims(two, t_end)
    ctr = two.sel(tau=t_end, method="nearest").sel(x=CENTRES[1][0], y=0.0, method="nearest")
    mid = midpoint_phase(two)
    gap = 2.0 * (CENTRES[1][0] - r_in[-1])
    summary = dict(
        dx=st["dx"], eps=eps, tau_end=t_end, touch_tau=t_touch, touch_h=float(sc.to_h(t_touch)),
        outward_vs_single_max_rel_before_touch=float(np.max(rel)) if rel.size else float("nan"),
        outward_vs_polar_max_rel_before_touch=float(np.max(np.abs(r_out[before] / rb_pol[before] - 1))),
        outward_vs_single_rel_end=float(r_out[-1] / r_one[-1] - 1),
        outward_radius_end=float(r_out[-1]), inward_radius_end=float(r_in[-1]), single_radius_end=float(r_one[-1]),
        gap_end=float(gap), gap_end_over_eps=float(gap / eps), midpoint_phase_end=float(mid[-1]),
        midpoint_phase_max=float(np.max(mid)),
        inner_rim_sigma_xx=rims["inner"]["sigma_xx"], inner_rim_sigma_yy=rims["inner"]["sigma_yy"],
        inner_rim_c=rims["inner"]["c"], outer_rim_sigma_xx=rims["outer"]["sigma_xx"],
        outer_rim_sigma_yy=rims["outer"]["sigma_yy"], outer_rim_c=rims["outer"]["c"],
        centre_sigma_1=float(ctr["sigma_1"]), centre_sigma_2=float(ctr["sigma_2"]), centre_c=float(ctr["c"]),
        max_mass_drift=float(np.max(drift)), max_mirror_defect_phase=float(np.max(mirror)),
        model_reasons=two.attrs.get("model_reasons", ""), wall_time_s=float(two.attrs["wall_time_s"]),
    )
    data = xr.Dataset(
        {"phase": (("tau", "x", "y"), two["phase"].values), "c": (("tau", "x", "y"), two["c"].values),
         "sigma_1": (("tau", "x", "y"), two["sigma_1"].values), "sigma_2": (("tau", "x", "y"), two["sigma_2"].values),
         "radius_outward": (("tau",), r_out), "radius_inward": (("tau",), r_in),
         "radius_single": (("tau",), r_one), "radius_polar": (("tau",), rb_pol), "mass_drift": (("tau",), drift),
         "mirror_defect_phase": (("tau",), mirror)},
        coords={"tau": tau, "x": two["x"].values, "y": two["y"].values},
        attrs={"units": "dimensionless (chemomech.Scales: R_b0 = 2 mm, tau_0 = 10 h, G_b = 1 kPa)",
               "centres": np.ravel(CENTRES), **{k: v for k, v in summary.items() if isinstance(v, (int, float, str))}})
    write_atomic(data, out_dir / f"{NAME}.nc")
    print(f"{NAME}: two inocula of radius 1 at x = -1.5, +1.5 (the paper has no such scene); "
          f"dx = {st['dx']:g}, eps = {eps:.3g}")
    print(f"  model: {summary['model_reasons']}")
    print(f"  contact (radius towards the other {100 * CONTACT:g}% short of the outward one) at tau = "
          f"{t_touch:.3f} ({summary['touch_h']:.1f} h); before it the outward radius matches the single colony "
          f"on the same cells within {100 * summary['outward_vs_single_max_rel_before_touch']:.3f}% and the polar "
          f"run within {100 * summary['outward_vs_polar_max_rel_before_touch']:.2f}%")
    print(f"  at tau = {t_end:g} the colonies have not merged: the facing rims stop {summary['gap_end']:.3f} apart "
          f"({summary['gap_end_over_eps']:.2f} eps; phase at the midpoint {summary['midpoint_phase_end']:.2f}); "
          f"outward radius {summary['outward_radius_end']:.3f} vs single {summary['single_radius_end']:.3f}, "
          f"towards the other {summary['inward_radius_end']:.3f}")
    print(f"  facing rim: sigma_xx = {summary['inner_rim_sigma_xx']:.3g} (normal), sigma_yy = "
          f"{summary['inner_rim_sigma_yy']:.3g}, c = {summary['inner_rim_c']:.3g}; outer rim: sigma_xx = "
          f"{summary['outer_rim_sigma_xx']:.3g}, sigma_yy = {summary['outer_rim_sigma_yy']:.3g}, c = "
          f"{summary['outer_rim_c']:.3g}; centre sigma_1,2 = {summary['centre_sigma_1']:.3g}, "
          f"{summary['centre_sigma_2']:.3g}, c = {summary['centre_c']:.3g}")
    print(f"  mass drift max {summary['max_mass_drift']:.2e}; mirror defect of phi max "
          f"{summary['max_mirror_defect_phase']:.1e}")
    print(f"  wrote {png}")
    return summary


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
