"""SI Fig. S1: the Methods' normalised MSD over (xi, Q_0), its optimum and the paper's (20, 2), and the profiles there.

A: log10 of the normalised MSD (Methods, "Fitting parameters from the velocity
profiles") over the log-spaced grid of `comparisons.fitting`, with the Nelder-Mead
optimum (star), the paper's xi = 20, Q_0 = 2 (circle), the near-optimal region
MSD <= 1.1 MSD* (cyan contour, from the stencil around the optimum, which reaches beyond the grid) and the bootstrap
minima (dots). B: the MSD of each time at the optimum and at (20, 2) (SI Fig. S1B,
which the paper plots for 40 times). C: the model's velocity profiles at the optimum
(solid) and at (20, 2) (dotted) over the measured 0.7 % agar profiles (mean +- std,
``comparisons/data/fei2021/velocity_profile_agar0.7_t{1,6,16}h.csv``) and the measured
edge (kymograph, squares). Only three of the paper's 40 times are published; what that
changes is in the `comparisons.fitting` docstring (docs/model.md section 11, item 10).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s1"


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts):
    """The fit (`comparisons.fitting.fit_velocity`, cached in ``out_dir``), the model's profiles at the optimum
    and at (20, 2), and the measured profiles: one Dataset (what ``s1.nc`` holds, and the measured edge)."""
    from comparisons.fit_defaults import FULL, QUICK
    from comparisons.fitting import fit_cache_dir, fit_velocity, model_runs, read_velocity_data

    out_dir = Path(out_dir)
    st = QUICK if quick else FULL
    cache = fit_cache_dir(out_dir, quick)
    fit = fit_velocity(quick=quick, cache_dir=cache, scheduler=scheduler, progress=progress)
    a = fit.attrs
    data = read_velocity_data()
    opt = (a["friction_opt"], a["uptake_rate_opt"])
    paper = (a["paper_friction"], a["paper_uptake_rate"])
    p_opt, p_paper = model_runs([opt, paper], data, st, cache, workers=1)
    hours = fit.hour.values
    nmax = max(len(r) for r in p_opt["r_mm"])
    prof = {}
    for key, p in (("opt", p_opt), ("paper", p_paper)):
        for var, name in (("r_mm", "r"), ("v_um_per_min", "v")):
            arr = np.full((hours.size, nmax), np.nan)
            for j, row in enumerate(p[var]):
                arr[j, :len(row)] = row
            prof[f"model_{name}_{key}"] = (("hour", "node"), arr,
                                           {"units": "mm" if name == "r" else "um/min",
                                            "long_name": f"model {'r' if name == 'r' else 'v'} at the "
                                                         f"{'optimum' if key == 'opt' else 'paper values'}"})
    ph = np.concatenate([[h] * len(r) for h, r in zip(hours, data.r_mm)])
    out = fit.assign(**prof, data_hour=("point", ph, {"units": "h"}),
                     data_r_mm=("point", np.concatenate(data.r_mm), {"units": "mm"}),
                     data_v_um_per_min=("point", np.concatenate(data.v_um_per_min), {"units": "um/min"}),
                     data_v_std_um_per_min=("point", np.concatenate(data.v_std_um_per_min), {"units": "um/min"}))
    return out.assign(**{k: ("hour", np.asarray(getattr(data, k), float)) for k in _EDGE}).assign_attrs(
        fig_quick=int(quick))


#: the measured edge (kymograph) in `compute`'s Dataset, not written to ``s1.nc``
_EDGE = ("edge_radius_mm", "edge_velocity_um_per_min")


def draw(ds, fig=None):
    """Panels A (the MSD landscape), B (MSD per time) and C (the profiles) from `compute`'s Dataset."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    from comparisons import style

    a = ds.attrs
    quick = bool(a.get("fig_quick"))
    opt = (a["friction_opt"], a["uptake_rate_opt"])
    paper = (a["paper_friction"], a["paper_uptake_rate"])
    fig, (axa, axb, axc) = style.figure(fig, 1, 3, figsize=(17, 6.4), quick=quick,
                                        gridspec_kw=dict(width_ratios=[1.15, 0.8, 1.1]))
    xs, qs = ds.friction.values, ds.uptake_rate.values
    z = np.log10(ds.msd.values.T)
    mesh = axa.pcolormesh(xs, qs, z, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=axa, label=r"$\log_{10}$ normalised MSD")
    sx, sq = ds.stencil_friction.values, ds.stencil_uptake_rate.values
    level = (1 + a["near_fraction"]) * a["msd_opt"]
    axa.contour(sx, sq, ds.stencil_msd.values.T, levels=[level], colors="cyan", linewidths=1.5)
    axa.plot(ds.bootstrap_friction, ds.bootstrap_uptake_rate, ".", color="0.85", ms=2, alpha=0.6)
    axa.plot(*opt, "*", color="red", ms=16, mec="k")
    axa.plot(*paper, "o", color="orange", ms=10, mec="k")
    axa.set(xscale="log", yscale="log", xlabel=r"friction $\xi$", ylabel=r"uptake rate $\tilde Q_0$ ($c_0/\tau_0$)",
            title=f"normalised MSD, {xs.size} x {qs.size} grid, 0.7 % agar",
            xlim=(min(xs[0], sx[0]) / 1.05, max(xs[-1], sx[-1]) * 1.05),
            ylim=(min(qs[0], sq[0]) / 1.05, max(qs[-1], sq[-1]) * 1.05))
    for axis, ticks in ((axa.xaxis, (2, 5, 10, 20, 40, 80, 160)), (axa.yaxis, (0.25, 0.5, 1, 2, 4, 8, 16, 32))):
        axis.set_major_locator(FixedLocator(ticks))
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(NullFormatter())
    # the key below the landscape, off the data (it covered the optimum's valley)
    axa.legend(handles=[Line2D([], [], ls="", marker="*", color="red", mec="k", ms=12,
                               label=rf"optimum $\xi$ = {opt[0]:.3g}, $\tilde Q_0$ = {opt[1]:.3g}"),
                        Line2D([], [], ls="", marker="o", color="orange", mec="k",
                               label=rf"paper $\xi$ = {paper[0]:g}, $\tilde Q_0$ = {paper[1]:g}"),
                        Line2D([], [], color="cyan", label=rf"MSD $\leq$ {1 + a['near_fraction']:g} MSD* (stencil)"),
                        Line2D([], [], ls="", marker=".", color="0.6", label="bootstrap minima")],
               loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)

    hours = ds.hour.values
    w = 0.35
    pos = np.arange(hours.size)
    axb.bar(pos - w / 2, ds.msd_opt_per_time.values, w, color="red", label=f"optimum (mean {a['msd_opt']:.4f})")
    axb.bar(pos + w / 2, ds.msd_paper_per_time.values, w, color="orange",
            label=f"paper (20, 2) (mean {a['msd_paper']:.4f})")
    axb.set_xticks(pos, [f"{h:g} h" for h in hours])
    axb.set(xlabel=r"time $t$", ylabel=r"normalised MSD at time $t$", title="MSD per time")
    axb.legend(loc="best")

    colors = plt.cm.viridis(np.linspace(0, 0.85, hours.size))
    dh = ds.data_hour.values
    for j, (h, col) in enumerate(zip(hours, colors)):
        m = dh == h
        r, v, s = ds.data_r_mm.values[m], ds.data_v_um_per_min.values[m], ds.data_v_std_um_per_min.values[m]
        axc.fill_between(r, v - s, v + s, color=col, alpha=0.25, lw=0)
        axc.plot(r, v, "-", color=col, lw=0.8, alpha=0.7)
        axc.plot(ds.model_r_opt.values[j], ds.model_v_opt.values[j], "-", color=col, lw=2, label=f"{h:g} h")
        axc.plot(ds.model_r_paper.values[j], ds.model_v_paper.values[j], ":", color=col, lw=2)
        axc.plot(ds.edge_radius_mm.values[j], ds.edge_velocity_um_per_min.values[j], "s", color=col, mec="k")
    axc.legend(handles=axc.get_legend_handles_labels()[0] + [
        Line2D([], [], color="k", lw=2, label="model at the optimum"),
        Line2D([], [], color="k", ls=":", lw=2, label="model at (20, 2)"),
        Line2D([], [], color="k", lw=6, alpha=0.25, label="data mean ± std"),
        Line2D([], [], ls="", marker="s", color="w", mec="k", label="edge (kymograph)")], loc="best")
    axc.set(xlabel=r"$r$ (mm)", ylabel=r"radial velocity $v$ (µm/min)", title="velocity profiles, 0.7 % agar")
    style.letter_panels((axa, axb, axc), "ABC")
    fig.suptitle(rf"SI Fig. S1 refit on the three published times: $\xi^*$ = {opt[0]:.3g}, $\tilde Q_0^*$ = {opt[1]:.3g}, "
                 f"MSD* = {a['msd_opt']:.4f}; paper (20, 2): {a['msd_paper']:.4f}" + ("  [quick]" if quick else ""))
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save
    from comparisons.fitting import summary_lines

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ds = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    fig = draw(ds)
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, layout={}, margins=dict(bottom=1.55, wspace=1.3))
    plt.close(fig)
    out = ds.drop_vars(list(_EDGE))
    out.attrs.pop("fig_quick")
    write_atomic(out, out_dir / f"{NAME}.nc")
    a = out.attrs
    fit = out.drop_vars([k for k in out.data_vars if k.startswith(("model_", "data_"))])
    print(f"{NAME}: fit of xi and Q_0 to the 0.7 % agar velocity profiles (Methods' MSD)")
    for line in summary_lines(fit):
        print(f"  {line}")
    return {"friction_opt": a["friction_opt"], "uptake_rate_opt": a["uptake_rate_opt"], "msd_opt": a["msd_opt"],
            "msd_paper": a["msd_paper"], "near_friction": (a["near_friction_min"], a["near_friction_max"]),
            "near_uptake_rate": (a["near_uptake_rate_min"], a["near_uptake_rate_max"])}
