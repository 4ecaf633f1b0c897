r"""Main Fig. 2E and SI Fig. S9: the leading angle phi versus the normalised friction eta v_b / G_b (main Eq. 3).

Theory (docs/model.md section 3, "Leading angle"; `chemomech.leading_angle`):

.. math::

    \tan^2\phi = \frac{\tan\phi_0 + \zeta}{1/\tan\phi_0 - \zeta},\qquad
    \zeta = F_{e,\theta\theta}\,\frac{\eta v_b}{G_b},

drawn for each measured rest angle ``phi_0``: A (main Fig. 2E) at ``F_e,tt = 0.8``; B
(SI Fig. S9) as the band ``F_e,tt`` in (0.7, 0.9). A steady angle exists only for
``zeta < 1/tan(phi_0)``: each curve ends at ``eta v_b/G_b = 1/(F_e,tt tan phi_0)`` (marked x,
with phi -> 90 degrees), and C shows the plane (``eta v_b/G_b``, ``phi_0``) with the region
where Eq. 3 has no steady solution shaded (the edge bulges out and tumbles).

How the columns of ``comparisons/data/fei2021/leading_angle.csv`` are read
(docs/model.md sections 11 item 11 and 12):

* ``steady_slope_mean/std`` is the steady edge slope ``tan(phi)``, so ``phi = arctan``
  (error bars ``arctan(mean +- std)``, asymmetric in degrees; slopes 0.40-1.85 are
  22-62 degrees, whereas read as radians 1.85 would exceed 90 degrees);
* ``initial_value_mean`` is the initial slope ``tan(phi_0)``, measured 12 h after
  inoculation; it gives each concentration's ``phi_0``;
* ``scaled_friction_mean/std`` is the authors' ``eta v_b/G_b`` without the factor
  ``F_e,tt``, inferred as the Methods say: ``(eta/G_b)* = xi* (H/R_b0)/(R_b0/tau_0)``
  from their fit ``xi* = 20`` on 0.7 % agar, scaled by ``G_s/G_b`` relative to 0.7 %
  and multiplied by the measured ``v_b``. (Check: at 0.7 % the same formula gives
  2.5 h/mm x v_b = 0.45 for v_b = 3 um/min, between the 0.6 % and 0.8 % values.)
  The moduli and velocities behind it are not published, but the column is
  proportional to ``xi*``; the friction inferred from *our* fit (`comparisons.fitting`)
  is therefore the column times ``xi*_fit / 20`` (filled circles), the authors' values
  are drawn too (open circles). Horizontal error bars (dashed, as in the paper) are the
  column's std rescaled, with the fit's relative bootstrap uncertainty of ``xi*`` added
  in quadrature.

The vertical line is 0.7 % agar itself: ``(eta/G_b)* v_b`` with the fitted ``xi*`` and
the kymograph's mean edge speed over 14-38 h (the 24-48 h after inoculation in which
the steady angles were measured; no angle is published for 0.7 %).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures._edge import friction_per_velocity, read_leading_angle, steady_angle  # noqa: F401 (fig2e's names)

NAME = "fig2e"
#: the figures whose cached runs this one reads: `figure all` makes it after them: the fit of s1 (cached in OUT/cache/fit*)
READS = ("s1",)
#: F_e,tt of main Fig. 2E and the band of SI Fig. S9
F_MAIN = 0.8
F_BAND = (0.7, 0.9)
#: kymograph window of the steady angles: 24-48 h after inoculation = 14-38 h after expansion starts
STEADY_WINDOW_H = (14.0, 38.0)


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts):
    """The measured angles, Eq. 3's curves and bands and the frictions (the fit read from s1's cache in
    ``out_dir``): one Dataset, what ``fig2e.nc`` holds (and ``phi0_rad``, the rest angles in radians)."""
    import xarray as xr

    from chemomech.leading_angle import max_scaled_friction
    from comparisons.analysis import read_kymograph
    from comparisons.fitting import fit_cache_dir, fit_velocity

    out_dir = Path(out_dir)
    fit = fit_velocity(quick=quick, cache_dir=fit_cache_dir(out_dir, quick), scheduler=scheduler, progress=progress)
    xi_fit, xi_paper = fit.attrs["friction_opt"], fit.attrs["paper_friction"]
    rel_xi = 0.5 * (np.log(fit.attrs["bootstrap_friction_p84"]) - np.log(fit.attrs["bootstrap_friction_p16"]))
    rel_xi = float(rel_xi) if np.isfinite(rel_xi) else 0.0
    scale = xi_fit / xi_paper

    d = read_leading_angle()
    agar = d["agar_percent"]
    phi0 = np.arctan(d["initial_value_mean"])
    phi = np.arctan(d["steady_slope_mean"])
    phi_lo = np.arctan(np.maximum(d["steady_slope_mean"] - d["steady_slope_std"], 0.0))
    phi_hi = np.arctan(d["steady_slope_mean"] + d["steady_slope_std"])
    x_auth, sx_auth = d["scaled_friction_mean"], d["scaled_friction_std"]
    x_fit = x_auth * scale
    sx_fit = np.hypot(sx_auth * scale, x_fit * rel_xi)

    tk, rk = read_kymograph()
    win = (tk >= STEADY_WINDOW_H[0]) & (tk <= STEADY_WINDOW_H[1])
    vb_07 = float(np.polyfit(tk[win], rk[win], 1)[0])  # mm/h
    x07_fit, x07_paper = friction_per_velocity(xi_fit) * vb_07, friction_per_velocity(xi_paper) * vb_07

    f_all = (F_BAND[0], F_MAIN, F_BAND[1])
    x_star = np.array([[max_scaled_friction(p0) / f for f in f_all] for p0 in phi0])  # (agar, F)
    x_max = max(2.5, 1.3 * float(np.max(x_auth + sx_auth)))
    xg = np.linspace(0.0, x_max, 301 if quick else 1201)
    theory = np.array([[np.degrees(steady_angle(xg, p0, f)) for f in f_all] for p0 in phi0])  # (agar, F, x)

    deg = np.degrees
    phi_pred = np.array([[np.degrees(steady_angle(x, p0, F_MAIN)) for x in (xf, xa)]
                         for p0, xf, xa in zip(phi0, x_fit, x_auth)])
    out = xr.Dataset(
        {"phi_theory_deg": (("agar", "f_tt", "x"), theory, {"long_name": "leading angle of main Eq. 3 "
                                                                            "(NaN: no steady angle)", "units": "deg"}),
         "no_steady_from": (("agar", "f_tt"), x_star, {"long_name": "1/(F_e,tt tan phi_0): Eq. 3 has no steady "
                                                                     "angle at or beyond"}),
         "phi0_deg": ("agar", deg(phi0)), "phi_deg": ("agar", deg(phi)), "phi_lo_deg": ("agar", deg(phi_lo)),
         "phi_hi_deg": ("agar", deg(phi_hi)), "friction_fit": ("agar", x_fit), "friction_fit_std": ("agar", sx_fit),
         "friction_authors": ("agar", x_auth), "friction_authors_std": ("agar", sx_auth),
         "phi_pred_fit_deg": ("agar", phi_pred[:, 0], {"long_name": f"Eq. 3 at F_e,tt = {F_MAIN} and the fit's friction"}),
         "phi_pred_authors_deg": ("agar", phi_pred[:, 1])},
        coords={"agar": ("agar", agar, {"units": "% agar"}), "f_tt": ("f_tt", np.array(f_all)),
                "x": ("x", xg, {"long_name": "eta v_b / G_b"})},
        attrs={"friction_fit_xi": xi_fit, "friction_paper_xi": xi_paper, "friction_rescale": scale,
               "xi_relative_uncertainty": rel_xi, "edge_speed_0.7_mm_per_h": vb_07,
               "friction_0.7_fit": x07_fit, "friction_0.7_paper": x07_paper,
               "data": "leading_angle.csv; kymograph_agar0.7.csv (v_b at 0.7 %)"})
    out["phi0_rad"] = ("agar", phi0)
    return out.assign_attrs(fig_quick=int(quick))


def draw(ds, fig=None):
    """Panels A (main Fig. 2E), B (SI Fig. S9B) and C (where Eq. 3 has a steady angle) from `compute`'s Dataset."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from comparisons import style

    quick = bool(ds.attrs.get("fig_quick"))
    rad = np.radians
    agar, phi0 = ds.agar.values, ds.phi0_rad.values
    phi, phi_lo, phi_hi = rad(ds.phi_deg.values), rad(ds.phi_lo_deg.values), rad(ds.phi_hi_deg.values)
    x_fit, sx_fit = ds.friction_fit.values, ds.friction_fit_std.values
    x_auth = ds.friction_authors.values
    x_star, theory, xg = ds.no_steady_from.values, ds.phi_theory_deg.values, ds.x.values
    f_all = tuple(ds.f_tt.values)
    x_max = float(xg[-1])
    x07_fit, xi_fit, xi_paper = ds.attrs["friction_0.7_fit"], ds.attrs["friction_fit_xi"], ds.attrs["friction_paper_xi"]
    deg = np.degrees
    cmap = plt.cm.plasma
    pmin, pmax = deg(phi0.min()) - 3, deg(phi0.max()) + 3
    col = [cmap((deg(p) - pmin) / (pmax - pmin)) for p in phi0]
    fig, axs = style.figure(fig, 1, 3, figsize=(19, 6.2), quick=quick)
    for k, ax in enumerate(axs[:2]):
        for i in range(agar.size):
            if k == 0:
                ax.plot(xg, theory[i, 1], ":", color=col[i], lw=2)
                xs_ = x_star[i, 1]
            else:
                lo, hi = theory[i, 0], np.where(np.isnan(theory[i, 2]) & ~np.isnan(theory[i, 0]), 90.0, theory[i, 2])
                ax.fill_between(xg, lo, hi, where=~np.isnan(lo), color=col[i], alpha=0.3, lw=0)
                ax.plot(xg, theory[i, 1], ":", color=col[i], lw=1)
                xs_ = x_star[i, 2]  # the band's first divergence (F_e,tt = 0.9)
            if xs_ <= x_max:
                ax.plot([xs_], [90.0], "x", color=col[i], ms=10, mew=2)
            yerr = [[deg(phi[i] - phi_lo[i])], [deg(phi_hi[i] - phi[i])]]
            ax.errorbar(x_fit[i], deg(phi[i]), yerr=yerr, xerr=sx_fit[i], fmt="o", color=col[i], mec="k", ms=8,
                        capsize=3, label=rf"{agar[i]:g} % agar, $\phi_0$ = {deg(phi0[i]):.0f}°")[-1][0].set_linestyle("--")
            ax.errorbar(x_auth[i], deg(phi[i]), yerr=yerr, fmt="o", mfc="none", color=col[i], ms=8, capsize=0,
                        alpha=0.6)
        ax.axvline(x07_fit, color="k", lw=0.8, ls="-.")
        # at the top, left of its line: at the bottom it ran into the 0.6 % point
        ax.text(x07_fit, 0.98, "0.7 % (fit) ", transform=ax.get_xaxis_transform(), fontsize=8, rotation=90,
                va="top", ha="right")
        ax.set(xlabel=r"normalised friction $\eta v_\mathrm{b} / G_\mathrm{b}$", ylabel=r"leading angle $\phi$ (°)",
               xlim=(0, x_max), ylim=(0, 92))
    axs[0].set_title(rf"main Fig. 2E: Eq. 3 with $F_{{\mathrm{{e}},\theta\theta}}$ = {F_MAIN:g}")
    axs[1].set_title(rf"SI Fig. S9B: band $F_{{\mathrm{{e}},\theta\theta}}$ in ({F_BAND[0]:g}, {F_BAND[1]:g})")
    handles = axs[0].get_legend_handles_labels()[0] + [
        Line2D([], [], ls="", marker="o", color="k", mfc="k", label=rf"friction from our fit, $\xi^*$ = {xi_fit:.3g}"),
        Line2D([], [], ls="", marker="o", color="k", mfc="none", label=rf"authors' friction ($\xi^*$ = {xi_paper:g})"),
        Line2D([], [], ls="", marker="x", color="k", mew=2, label=r"no steady angle beyond ($\phi \to$ 90°)")]
    axs[0].legend(handles=handles, fontsize=7.5, loc="lower right")

    ax = axs[2]
    pg = np.radians(np.linspace(1.0, 45.0, 200))
    bound = {f: 1.0 / (f * np.tan(pg)) for f in f_all}
    ax.fill_betweenx(deg(pg), bound[F_BAND[1]], x_max, color="0.8", label=r"no steady angle for any $F_{\mathrm{e},\theta\theta}$ in band")
    ax.fill_betweenx(deg(pg), bound[F_BAND[0]], bound[F_BAND[1]], color="0.9",
                     label=r"no steady angle for some $F_{\mathrm{e},\theta\theta}$")
    for f, ls in zip(f_all, ("--", "-", ":")):
        ax.plot(bound[f], deg(pg), "k", ls=ls, lw=1, label=rf"$\eta v_\mathrm{{b}}/G_\mathrm{{b}} = 1/(F_{{\mathrm{{e}},\theta\theta}} \tan\phi_0)$, $F_{{\mathrm{{e}},\theta\theta}}$ = {f:g}")
    for i in range(agar.size):
        ax.errorbar(x_fit[i], deg(phi0[i]), xerr=sx_fit[i], fmt="o", color=col[i], mec="k", ms=8, capsize=3)
        ax.plot(x_auth[i], deg(phi0[i]), "o", mfc="none", color=col[i], ms=8)
        ax.annotate(f"{agar[i]:g} %", (x_fit[i], deg(phi0[i])), textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.set(xlabel=r"normalised friction $\eta v_\mathrm{b} / G_\mathrm{b}$", ylabel=r"rest angle $\phi_0$ (°)",
           xlim=(0, x_max), ylim=(0, 45), title="where main Eq. 3 has a steady angle")
    ax.legend(fontsize=7.5, loc="upper right")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(pmin, pmax))
    fig.colorbar(sm, ax=axs[1], label=r"rest angle $\phi_0$ (°)", fraction=0.05, pad=0.02)
    if fig.get_layout_engine() is not None:  # the full figure: a gap between B's colour bar label and C's y label
        fig.get_layout_engine().set(wspace=0.07)
    fig.suptitle("Leading angle versus friction (data: the measured leading angles of Fei et al. 2021, "
                 "mean ± std, n = 3)" + ("  [quick]" if quick else ""))
    style.letter_panels(axs, "ABC")
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.leading_angle import max_scaled_friction
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ds = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    fig = draw(ds)
    # quick: no bbox_inches="tight" (a third drawing pass to crop the margin) and fixed margins: one-line
    # titles, the gap after B holding its colour bar's labels
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, margins=dict(top=0.45, wspace=1.4),
         **({} if quick else dict(bbox_inches="tight")))
    plt.close(fig)
    out = ds.drop_vars("phi0_rad")
    out.attrs.pop("fig_quick")
    deg = np.degrees
    phi0, agar = ds.phi0_rad.values, ds.agar.values
    x_fit, x_auth, x_star = ds.friction_fit.values, ds.friction_authors.values, ds.no_steady_from.values
    phi_pred = np.stack([ds.phi_pred_fit_deg.values, ds.phi_pred_authors_deg.values], axis=1)
    a = ds.attrs
    xi_fit, xi_paper, scale, vb_07 = a["friction_fit_xi"], a["friction_paper_xi"], a["friction_rescale"], \
        a["edge_speed_0.7_mm_per_h"]
    x07_fit, x07_paper = a["friction_0.7_fit"], a["friction_0.7_paper"]
    steady = x_fit * F_BAND[1] < max_scaled_friction(phi0)
    write_atomic(out, out_dir / f"{NAME}.nc")

    print(f"{NAME}: leading angle (main Eq. 3), F_e,tt = {F_MAIN:g} (band {F_BAND[0]:g}-{F_BAND[1]:g})")
    print(f"  friction rescaled by xi*_fit / 20 = {xi_fit:.3g} / {xi_paper:g} = {scale:.3f}; 0.7 % agar: "
          f"v_b = {vb_07 * 1000 / 60:.2f} um/min over {STEADY_WINDOW_H[0]:g}-{STEADY_WINDOW_H[1]:g} h, "
          f"eta v_b/G_b = {x07_fit:.3f} (with xi = 20: {x07_paper:.3f})")
    for i in range(agar.size):
        print(f"  {agar[i]:g} %: phi_0 = {deg(phi0[i]):.1f} deg, measured phi = {ds.phi_deg.values[i]:.1f} deg; "
              f"eta v_b/G_b = {x_fit[i]:.3f} (authors {x_auth[i]:.3f}); Eq. 3 gives {phi_pred[i, 0]:.1f} deg "
              f"(authors' friction {phi_pred[i, 1]:.1f}); no steady angle beyond {x_star[i, 2]:.2f}-{x_star[i, 0]:.2f}"
              + ("" if steady[i] else "  [beyond: no steady angle]"))
    return {"phi0_deg": deg(phi0).tolist(), "phi_deg": ds.phi_deg.values.tolist(), "friction_fit": x_fit.tolist(),
            "phi_pred_fit_deg": phi_pred[:, 0].tolist(), "phi_pred_authors_deg": phi_pred[:, 1].tolist(),
            "no_steady_from": x_star.tolist(), "friction_0.7": x07_fit}
