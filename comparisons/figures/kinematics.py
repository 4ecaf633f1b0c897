"""Biofilm radius r_b(t) on 0.7 % agar, 0-60 h: the model at the fitted xi, Q_0 over the kymograph, with the stages of SI III.

A: r_b (mm) versus t (h), the model at the fit of `comparisons.fitting` (solid) and at
the paper's xi = 20, Q_0 = 2 (dotted), over the measured biofilm radius
(``comparisons/data/fei2021/kymograph_agar0.7.csv``, main Fig. 1B). The three kinematic
stages (SI III; docs/model.md section 4) are shaded where the fitted model puts them, by
`comparisons.analysis.kinematic_stages`: the velocity at half the radius relative to
uniform expansion, rho = v(r_b/2)/(v_b/2), rising through 1/2 starts stage II and falling
back below it starts stage III (the paper's own boundaries are the dotted lines).
B: relative difference (model - data)/data. C: edge velocity v_b (um/min), model and
the kymograph's central differences. D: rho(t). The fit used the profiles at 1, 6 and
16 h only (and the edge at those times); everything after 16 h is a prediction of the
flat, unwrinkled model, while the real biofilm wrinkles from about 16 h on (stripes in
the kymograph).

Late in stage III rho rises again (through 1/2 near 40 h at the fit): the residual growth
``k_r`` expands the starved interior in proportion to r_b while v_b stays nearly constant,
so v(r_b/2) grows relative to v_b/2. The rim still drives the expansion; the stage is
not counted as a return to stage II (only the first fall below 1/2 is a boundary).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "kinematics"
#: the figures whose cached runs this one reads: `figure all` makes it after them: the fit of s1 (cached in OUT/cache/fit*)
READS = ("s1",)
T_END_H = 60.0
#: the fit window (the published profiles span 1-16 h)
FIT_WINDOW_H = 16.0


def _labels(a):
    sets = {"fit": (a["friction_fit"], a["uptake_rate_fit"]), "paper": (a["fig_friction_paper"], a["fig_uptake_rate_paper"])}
    return sets, {k: f"model, xi = {x:.3g}, Q_0 = {q:.3g}" + (" (fit)" if k == "fit" else " (paper)")
                  for k, (x, q) in sets.items()}


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts):
    """The runs at the fit (cached with s1's in ``out_dir``) and at (20, 2) against the kymograph: one Dataset
    (what ``kinematics.nc`` holds, the summary in its attrs, and the run's times ``t_h_fit``, ``t_h_paper``)."""
    import xarray as xr

    from chemomech import ModelParameters, Scales
    from comparisons.analysis import kinematic_stages, read_kymograph
    from comparisons.fitting import fit_cache_dir, fit_velocity
    from lagrangian import solve

    sc = Scales()
    fit = fit_velocity(quick=quick, cache_dir=fit_cache_dir(Path(out_dir), quick), scheduler=scheduler,
                       progress=progress)
    a = fit.attrs
    sets = {"fit": (a["friction_opt"], a["uptake_rate_opt"]), "paper": (a["paper_friction"], a["paper_uptake_rate"])}
    tk, rk = read_kymograph()
    keep = tk <= T_END_H
    tk, rk = tk[keep], rk[keep]
    vk = np.gradient(rk, tk) * 1000.0 / 60.0
    stages, rb, vb, rel = {}, {}, {}, {}
    for key, (xi, q) in sets.items():
        ds = solve(ModelParameters(friction=xi, uptake_rate=q), tau_end=float(sc.from_h(T_END_H)),
                   save_every=0.1 if quick else 0.025, nodes=31 if quick else 101, progress=progress)
        stages[key] = kinematic_stages(ds)
        t_h = np.asarray(sc.to_h(ds.tau.values))
        rb[key] = np.interp(tk, t_h, np.asarray(sc.to_mm(ds.r_b.values)))
        vb[key] = (t_h, np.asarray(sc.velocity_um_per_min(ds.v.values[:, -1])))
        rel[key] = (rb[key] - rk) / rk
    summary = {}
    for key in sets:
        e = np.abs(rel[key])
        w = tk <= FIT_WINDOW_H
        summary[key] = dict(mean_rel=float(e.mean()), max_rel=float(e.max()), t_max_h=float(tk[int(np.argmax(e))]),
                            mean_rel_fit_window=float(e[w].mean()), max_rel_fit_window=float(e[w].max()),
                            stage2_start_h=float(sc.to_h(stages[key]["stage2_start"])),
                            stage3_start_h=float(sc.to_h(stages[key]["stage3_start"])),
                            r_b_60h_mm=float(rb[key][-1]))
    attrs = ({f"{k}_{name}": v for k, d in summary.items() for name, v in d.items()}
             | {"friction_fit": sets["fit"][0], "uptake_rate_fit": sets["fit"][1], "data": "kymograph_agar0.7.csv"})
    lab = _labels(attrs | {"fig_friction_paper": sets["paper"][0], "fig_uptake_rate_paper": sets["paper"][1]})[1]
    out = xr.Dataset(
        {"r_b_measured": ("t", rk, {"units": "mm"}), "v_b_measured": ("t", vk, {"units": "um/min"}),
         **{f"r_b_{k}": ("t", rb[k], {"units": "mm", "long_name": lab[k]}) for k in sets},
         **{f"rho_{k}": (f"tau_{k}", stages[k]["rho"], {"long_name": "v(r_b/2)/(v_b/2)"}) for k in sets},
         **{f"v_b_{k}": (f"tau_{k}", vb[k][1], {"units": "um/min"}) for k in sets}},
        coords={"t": ("t", tk, {"units": "h"}), **{f"tau_{k}": (f"tau_{k}", stages[k]["tau"]) for k in sets}},
        attrs=attrs)
    return out.assign(**{f"t_h_{k}": (f"tau_{k}", vb[k][0]) for k in sets}).assign_attrs(
        fig_friction_paper=sets["paper"][0], fig_uptake_rate_paper=sets["paper"][1], fig_quick=int(quick))


def draw(ds, fig=None):
    """Panels A-D from `compute`'s Dataset."""
    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    a = ds.attrs
    quick = bool(a.get("fig_quick"))
    sets, lab = _labels(a)
    lab = {k: style.tex(v) for k, v in lab.items()}
    tk, rk, vk = ds.t.values, ds.r_b_measured.values, ds.v_b_measured.values
    fig, ax = style.figure(fig, 2, 2, figsize=(13, 9), quick=quick, sharex=True)
    t2, t3 = a["fit_stage2_start_h"], a["fit_stage3_start_h"]
    bounds = [(0.0, t2, "I", "tab:blue"), (t2, t3, "II", "tab:green"), (t3, T_END_H, "III", "tab:orange")]
    for axx in ax.flat:
        for lo, hi, name, col in bounds:
            if np.isfinite(lo) and np.isfinite(hi):
                axx.axvspan(lo, hi, color=col, alpha=0.08, lw=0)
        for tb in (a["paper_stage2_start_h"], a["paper_stage3_start_h"]):
            axx.axvline(tb, color="0.3", ls=":", lw=1)
        axx.axvline(FIT_WINDOW_H, color="k", ls="-.", lw=0.8)
    for lo, hi, name, col in bounds:
        if np.isfinite(lo) and np.isfinite(hi):
            ax[0, 0].text(0.5 * (lo + hi), 0.97, name if hi - lo < 6 else f"stage {name}",
                          transform=ax[0, 0].get_xaxis_transform(), ha="center", va="top", color=col, fontsize=10,
                          weight="bold")
    ax[0, 0].text(FIT_WINDOW_H, 0.03, " end of fitted data (16 h)", transform=ax[0, 0].get_xaxis_transform(),
                  fontsize=8)
    look = {"fit": dict(color="tab:red", lw=2), "paper": dict(color="tab:purple", lw=2, ls=":")}
    ax[0, 0].plot(tk, rk, "k", lw=1.5, label="measured, 0.7 % agar (kymograph)")
    for key in sets:
        rel = (ds[f"r_b_{key}"].values - rk) / rk
        ax[0, 0].plot(tk, ds[f"r_b_{key}"].values, label=lab[key], **look[key])
        ax[0, 1].plot(tk, 100 * rel, label=lab[key], **look[key])
        ax[1, 0].plot(ds[f"t_h_{key}"].values, ds[f"v_b_{key}"].values, label=lab[key], **look[key])
        ax[1, 1].plot(sc.to_h(ds[f"tau_{key}"].values), ds[f"rho_{key}"].values, label=lab[key], **look[key])
    ax[1, 0].plot(tk, vk, "k", lw=1, label="measured (kymograph central differences)")
    ax[1, 1].axhline(0.5, color="k", lw=0.8, ls="--", label=r"stage boundary $\rho$ = 1/2")
    ax[0, 0].set(ylabel=r"biofilm radius $r_\mathrm{b}$ (mm)", title="biofilm radius")
    ax[0, 1].axhline(0, color="k", lw=0.6)
    ax[0, 1].set(ylabel=r"$(r_\mathrm{b}^\mathrm{model} - r_\mathrm{b}^\mathrm{data}) / r_\mathrm{b}^\mathrm{data}$ (%)",
                 title="relative difference")
    ax[1, 0].set(xlabel=r"$t$ (h after expansion starts)", ylabel=r"edge velocity $v_\mathrm{b}$ (µm/min)",
                 title="edge velocity")
    ax[1, 1].set(xlabel=r"$t$ (h after expansion starts)", ylabel=r"$\rho = v(r_\mathrm{b}/2) / (v_\mathrm{b}/2)$",
                 title=r"stage measure (1: uniform expansion $v \propto r$)", ylim=(0, 1.05))
    for axx in ax.flat:
        axx.legend(loc="best")
        axx.set_xlim(0, T_END_H)
    style.letter_panels(ax.flat, "ABCD")
    fig.suptitle("Kinematics on 0.7 % agar: shading = stages of the fitted model, dotted = paper's parameters"
                 + ("  [quick]" if quick else ""))
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ds = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    fig = draw(ds)
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, layout={})
    plt.close(fig)
    out = ds.drop_vars(["t_h_fit", "t_h_paper"])
    out.attrs = {k: v for k, v in out.attrs.items() if not k.startswith("fig_")}
    write_atomic(out, out_dir / f"{NAME}.nc")
    _, lab = _labels(ds.attrs)
    a = out.attrs
    rk = out.r_b_measured.values
    names = ("mean_rel", "max_rel", "t_max_h", "mean_rel_fit_window", "max_rel_fit_window", "stage2_start_h",
             "stage3_start_h", "r_b_60h_mm")
    summary = {k: {n: a[f"{k}_{n}"] for n in names} for k in ("fit", "paper")}
    print(f"{NAME}: r_b(t) on 0.7 % agar, 0-{T_END_H:g} h, {int(out.t.size)} kymograph times")
    for key in summary:
        s = summary[key]
        print(f"  {lab[key]}: |relative difference| mean {100 * s['mean_rel']:.1f} %, largest "
              f"{100 * s['max_rel']:.1f} % (at {s['t_max_h']:g} h); 0-{FIT_WINDOW_H:g} h: mean "
              f"{100 * s['mean_rel_fit_window']:.1f} %, largest {100 * s['max_rel_fit_window']:.1f} %; "
              f"r_b(60 h) = {s['r_b_60h_mm']:.2f} mm (measured {rk[-1]:.2f}); stage II from "
              f"{s['stage2_start_h']:.1f} h, stage III from {s['stage3_start_h']:.1f} h")
    return summary
