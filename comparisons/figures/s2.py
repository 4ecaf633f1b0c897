"""SI Fig. S2: nutrient in the thick agar (model C): c(r, z) at 20 h, c(0, z, t) with its erf collapse, Monod factor at the centre ~ t^(-1/2) vs the 1D column.

Panels (docs/model.md section 5): (A) c(r, z) at t = 20 h with contours 0.2 ... 0.8 and the biofilm drawn on
top; (B) c(0, z, t) at 20, 30, 40, 50 h, inset: (c - c_0)/(1 - c_0) against
|z| tau^(-1/2) with the master curve erf(|z|/(2 sqrt(D tau))); (C) the Monod factor
c_0/(c_0 + K) at r = z = 0 against t = 10-50 h, log-log, model C and the 1D column, with the slope -1/2
guide (from t = 10 h, `comparisons.studies.NUTRIENT_CENTER_FROM`: where the scenes' accuracy target
measures c(0, 0, t); the start's boundary layer before it is not resolved to that target by the
default grids). The measured local slopes over t = 10-50 h and the collapse residuals are printed and
written beside the figure: at H_s = 3 the decay is steeper than -1/2 once sqrt(D tau) nears
H_s (depletion from below), and the centre of C is richer than the 1D column.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

TIMES = (2.0, 3.0, 4.0, 5.0)        # 20, 30, 40, 50 h


def compute(out_dir, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The runs of model C ("C") and of the 1D column ("1d"), cached in ``out_dir`` (`comparisons.agar.scene_run`)."""
    import xarray as xr

    from comparisons.agar import scene_run

    out_dir = Path(out_dir)
    dsC = scene_run(out_dir, "C", quick=quick, progress=progress)
    ds1 = scene_run(out_dir, "1d", quick=quick, progress=progress)
    return {"C": dsC, "1d": ds1, "meta": xr.Dataset(attrs={"quick": int(quick)})}


def _snapshot(dsC, p):
    """c(r, z) at 20 h within 3 r_b, with the surface row z = 0 appended: (r, z, values, r_b)."""
    snap = dsC.sel(tau=2.0, method="nearest")
    rb = float(snap.r_b)
    rmax = min(p.radius, 3.0 * rb)
    sub = snap.c.where(dsC.r <= rmax, drop=True)
    # cell values plus the surface row z = 0 (c_s, the value the biofilm sees)
    surf = snap.c_surface.where(dsC.r <= rmax, drop=True).values
    vals = np.concatenate([sub.values, surf[:, None]], axis=1)
    zz = np.append(sub.z.values, 0.0)
    return sub.r.values, zz, vals, rb


def _numbers(data, D, K):
    """The collapse residual at each of `TIMES` and the local log-log slopes of the centre Monod factor."""
    from nutrient3d.analysis import collapse_residual, local_slope
    from comparisons.studies import NUTRIENT_CENTER_FROM

    dsC = data["C"]
    col, z = dsC.c.isel(r=0), dsC.z.values
    residuals = {t: collapse_residual(z, col.sel(tau=t, method="nearest").values,
                                      float(dsC.c_center.sel(tau=t, method="nearest")), t, D) for t in TIMES}
    slopes = {}
    for ds, lab in ((dsC, "3D (model C)"), (data["1d"], "1D column")):
        sel = ds.tau >= NUTRIENT_CENTER_FROM - 1e-9      # where the target measures c(0, 0, tau)
        c0 = ds.c_center[sel]
        s = local_slope(ds.tau[sel], c0 / (c0 + K))
        slopes[lab] = (float(s.min()), float(s.max()))
    return residuals, slopes


def draw(data, fig=None):
    """Panels A (c(r, z) at 20 h), B (centre profiles and their erf collapse) and C (the centre Monod factor)."""
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from comparisons import style
    from comparisons.agar import parameter_text, scene_parameters
    from comparisons.studies import NUTRIENT_CENTER_FROM
    from nutrient3d.analysis import erf_master

    sc = Scales()
    p = scene_parameters("C")
    D, K = p.diffusivity, p.half_rate
    dsC, ds1 = data["C"], data["1d"]
    quick = bool(data["meta"].attrs.get("quick"))
    residuals, slopes = _numbers(data, D, K)
    fig, axes = style.figure(fig, 1, 3, figsize=(15, 5.0), quick=quick)
    # (A) c(r, z) at 20 h
    ax = axes[0]
    r, zz, vals, rb = _snapshot(dsC, p)
    R, Z = np.meshgrid(sc.to_mm(r), sc.to_mm(zz), indexing="ij")
    pcm = ax.contourf(R, Z, vals, levels=np.linspace(0, 1, 21), cmap="viridis")
    cs = ax.contour(R, Z, vals, levels=[0.2, 0.4, 0.6, 0.8], colors="w", linewidths=0.8)
    ax.clabel(cs, fmt="%.1f", fontsize=7)
    ax.plot([0, sc.to_mm(rb)], [0, 0], color="tab:red", lw=5, solid_capstyle="butt", label="biofilm")
    fig.colorbar(pcm, ax=ax, label=r"$\tilde c = c / c_0$")
    ax.set(xlabel=r"$r$ (mm)", ylabel=r"$z$ (mm)", title=f"model C, $t$ = {sc.to_h(2.0):.0f} h")
    ax.legend(loc="lower right")

    # (B) c(0, z, t) and the collapse
    ax = axes[1]
    ins = ax.inset_axes([0.14, 0.16, 0.38, 0.36])
    col = dsC.c.isel(r=0)
    z = dsC.z.values
    for k, t in enumerate(TIMES):
        prof = col.sel(tau=t, method="nearest").values
        c0 = float(dsC.c_center.sel(tau=t, method="nearest"))
        color = plt.cm.plasma(k / len(TIMES))
        ax.plot(sc.to_mm(np.append(z, 0.0)), np.append(prof, c0), color=color, label=f"{sc.to_h(t):.0f} h")
        ins.plot(np.abs(z) / np.sqrt(t), (prof - c0) / (1 - c0), color=color, lw=1)
    x = np.linspace(0, np.abs(z).max() / np.sqrt(TIMES[0]), 200)
    ins.plot(x, erf_master(x, 1.0, D), "k--", lw=1, label=r"$\mathrm{erf}(x/2\sqrt{D})$")
    ins.set(xlabel=r"$|\tilde z|\,\tau^{-1/2}$", ylabel=r"$(\tilde c - \tilde c_0)/(1 - \tilde c_0)$",
            xlim=(0, 3 * np.sqrt(D) * 2))
    ins.tick_params(labelsize=6)
    ins.xaxis.label.set_size(7)
    ins.yaxis.label.set_size(7)
    ins.legend(fontsize=6, loc="lower right")
    ax.set(xlabel=r"$z$ (mm)", ylabel=r"$\tilde c(0, z, t)$", title="model C, centre profiles")
    ax.legend(loc="upper right")

    # (C) Monod factor at the centre vs t, log-log
    ax = axes[2]
    for ds, lab, sty in ((dsC, "3D (model C)", "-"), (ds1, "1D column", "--")):
        sel = ds.tau >= NUTRIENT_CENTER_FROM - 1e-9      # where the target measures c(0, 0, tau)
        c0 = ds.c_center[sel]
        ax.loglog(sc.to_h(ds.tau[sel]), c0 / (c0 + K), sty, label=lab)
    tt = np.array([10.0, 50.0])
    anchor = float((dsC.c_center / (dsC.c_center + K)).sel(tau=1.0, method="nearest"))
    ax.loglog(tt, 1.3 * anchor * (tt / 10.0) ** -0.5, "k:", label="slope -1/2")
    ax.set(xlabel=r"$t$ (h)", ylabel=r"$\tilde c_0 / (\tilde c_0 + \tilde K)$ at $r = z = 0$",
           title="centre Monod factor")
    ax.legend(loc="upper right")
    txt = "\n".join(f"{k}: local slope {a:.2f} .. {b:.2f} ($t$ = 10-50 h)" for k, (a, b) in slopes.items())
    ax.text(0.03, 0.03, txt, transform=ax.transAxes, fontsize=7, va="bottom")
    style.letter_panels(axes, "ABC")
    fig.suptitle(style.tex(parameter_text(p, "model C")) + ("   [quick]" if quick else ""), fontsize=9)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw Fig. S2 into ``out_dir/s2.png`` with its data in ``out_dir/s2.nc``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech.results import write_atomic
    from comparisons.agar import parameter_text, scene_parameters
    from comparisons.figures._quick import save
    from comparisons.studies import NUTRIENT_CENTER_FROM

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    p = scene_parameters("C")
    D, K = p.diffusivity, p.half_rate
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    # quick: one-line titles; the gap after (A) holds its colour bar's labels
    save(fig, out_dir / "s2.png", dpi=130, quick=quick, margins=dict(top=0.4, wspace=1.2))
    plt.close(fig)

    dsC, ds1 = data["C"], data["1d"]
    residuals, slopes = _numbers(data, D, K)
    r, zz, vals, _ = _snapshot(dsC, p)
    col, z = dsC.c.isel(r=0), dsC.z.values
    centre = lambda ds: ds.c_center.where(ds.tau >= NUTRIENT_CENTER_FROM - 1e-9, drop=True)  # as drawn
    out = xr.Dataset(
        {"c_20h": (("r", "z_20h"), vals), "c_center_profiles": (("t_profile", "z"),
                                                                   np.array([col.sel(tau=t, method="nearest").values for t in TIMES])),
         "monod_center_C": (("tau",), (centre(dsC) / (centre(dsC) + K)).values),
         "monod_center_1d": (("tau_1d",), (centre(ds1) / (centre(ds1) + K)).values),
         "collapse_residual": (("t_profile",), [residuals[t] for t in TIMES])},
        coords={"r": r, "z_20h": zz, "z": z, "t_profile": list(TIMES), "tau": centre(dsC).tau.values,
                "tau_1d": centre(ds1).tau.values})
    out.attrs.update(description="Fig. S2, model C and the 1D column; dimensionless (R_b0 = 2 mm, tau_0 = 10 h)",
                     parameters=parameter_text(p, "model C"), quick=int(quick),
                     slope_C=str(slopes["3D (model C)"]), slope_1d=str(slopes["1D column"]))
    write_atomic(out, out_dir / "s2.nc")

    summary = {"slope_C_range": slopes["3D (model C)"], "slope_1d_range": slopes["1D column"],
               "collapse_residual": residuals, "c_center_C_50h": float(dsC.c_center[-1]),
               "c_center_1d_50h": float(ds1.c_center[-1])}
    print("Fig. S2 (paper: centre Monod factor decays like t^(-1/2); profiles collapse onto erf)")
    for k, (a, b) in slopes.items():
        print(f"  {k}: local log-log slope over t = 10-50 h: {a:.3f} .. {b:.3f} (paper: -1/2)")
    print("  collapse residual max|c - c0 - (1 - c0) erf| at 20/30/40/50 h: "
          + ", ".join(f"{residuals[t]:.3f}" for t in TIMES))
    print(f"  c(0, 0, 50 h): model C {summary['c_center_C_50h']:.4f}, 1D column {summary['c_center_1d_50h']:.4f}")
    return summary
