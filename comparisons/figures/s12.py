"""SI Fig. S12: what wrinkling changes (Fig. 4C scene): kymograph over (t, r/r_b), Delta|s0_tt| and Delta alpha0 against the flat run, r against r_-w.

Scene of main Fig. 4C (xi = 36, sigma_c = 9, tau 0-6), top row the authors' script's closure,
bottom row the SI-derived one (docs/model.md section 9). (A) the (A~, S~) kymograph over
(t, r/r_b), with the pattern boundaries. (B) Delta|s0_tt| = |s0_tt| - |s0_tt,-w| and
Delta alpha0 = alpha0 - alpha0_-w between the runs with and without (-w) wrinkling, both at
the same (t, r/r_b), drawn on a linear colour scale symmetric about 0 (the SI draws 1 + Delta on a
log scale, which leaves the bins where 1 + Delta <= 0 white; the colour range is the 99th percentile
of |Delta|, so the few bins at the rim where s0_rr -> 0 makes alpha0 jump saturate); s0 is the flat pre-stress (`comparisons.analysis.prestress`),
alpha0 = (s0_tt - s0_rr)/(s0_tt + s0_rr) its anisotropy. (C) the position r of each material
point with wrinkling against its position r_-w without, at 20-60 h. The SI's claims, checked
in print: with wrinkling the biofilm expands more slowly, its pre-stress anisotropy is lower
and its pre-stress higher.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s12"
#: the figures whose cached runs this one reads: `figure all` makes it after them: the Fig. 4C-D scene runs (OUT/cache/wrinkle-scenes), made beside fig4's
READS = ("fig4",)
SCENE = "4C"
TIMES_H = (20, 30, 40, 50, 60)
X_BINS = 100


def _differences(wr, flat, x):
    """Delta|s0_tt| and Delta alpha0 (wrinkled minus flat) on (tau, x = r/r_b)."""
    from chemomech import anisotropy
    from comparisons.analysis import prestress
    from comparisons.wrinkles import on_normalised_radius

    srr_w, stt_w = prestress(wr)
    srr_f, stt_f = prestress(flat)
    d_stt = on_normalised_radius(wr, -stt_w, x) - on_normalised_radius(flat, -stt_f, x)
    d_alpha = (on_normalised_radius(wr, anisotropy(srr_w, stt_w), x)
               - on_normalised_radius(flat, anisotropy(srr_f, stt_f), x))
    return d_stt, d_alpha


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The Fig. 4C scene's runs ("flat", "script", "si"; cached with fig4's scene runs in ``out_dir``) and
    "binned": what ``s12.nc`` holds (the kymograph bins and the differences on (tau, r/r_b), the material
    points), the onsets and the printed numbers (JSON) in its attrs."""
    import json

    import xarray as xr

    from comparisons.studies.families import CLOSURES, wrinkle_scene_runs as runs
    from comparisons.wrinkles import kymograph, run_onset

    sets = runs(out_dir, quick=quick, progress=progress, scheduler=scheduler)[SCENE]
    flat = sets["flat"]
    edges = np.linspace(0.0, 1.0, X_BINS + 1)
    x = 0.5 * (edges[1:] + edges[:-1])
    out, store, onsets = {}, {}, {}
    for c in CLOSURES:
        wr = sets[c]
        on = run_onset(wr)
        k_on = on["index"]
        A, S, _ = kymograph(wr, edges, normalised=True)
        d_stt, d_alpha = _differences(wr, flat, x)
        after = slice(k_on + 1, None)
        out[c] = {"onset_tau": on["tau"],
                  "r_b_ratio_60h": float(wr.r_b[-1] / flat.r_b[-1]),
                  "max_delta_sigma_tt": float(np.nanmax(d_stt[after])),
                  "min_delta_sigma_tt": float(np.nanmin(d_stt[after])),
                  "mean_delta_sigma_tt_after_onset": float(np.nanmean(d_stt[after])),
                  "mean_delta_alpha_after_onset": float(np.nanmean(d_alpha[after])),
                  "identical_before_onset": bool(np.all(d_stt[:k_on] == 0) and np.all(d_alpha[:k_on] == 0))}
        store[c] = (A, S, d_stt, d_alpha, wr.r.values)
        onsets[c] = on["tau"]
    cl = list(CLOSURES)
    stack = lambda j: np.array([store[c][j] for c in cl])
    ds = xr.Dataset({"amplitude": (("closure", "tau", "x"), stack(0)), "shape": (("closure", "tau", "x"), stack(1)),
                     "delta_sigma_tt0": (("closure", "tau", "x"), stack(2),
                                         {"long_name": "|s0_tt| - |s0_tt,-w|", "units": "G_b = 1 kPa"}),
                     "delta_alpha0": (("closure", "tau", "x"), stack(3), {"long_name": "alpha0 - alpha0_-w"}),
                     "r": (("closure", "tau", "R0"), stack(4), {"units": "R_b0 = 2 mm"}),
                     "r_flat": (("tau", "R0"), flat.r.values, {"units": "R_b0 = 2 mm"})},
                    coords={"closure": cl, "tau": flat.tau.values, "x": x, "R0": flat.R0.values})
    ds.attrs.update(description=f"SI Fig. S12, scene {SCENE}; x = r/r_b; dimensionless", quick=int(quick))
    return {**sets, "binned": ds.assign_attrs(fig_numbers=json.dumps(out), fig_onsets=json.dumps(onsets))}


def draw(data, fig=None):
    """A: the (A~, S~) kymograph over (t, r/r_b); B: Delta|s0_tt| and Delta alpha0 against the flat run; C: r
    against r_-w at 20-60 h (rows: the two closures), from `compute`'s Datasets."""
    import json

    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize

    from chemomech import Scales
    from comparisons import style
    from comparisons.figures._wrinkle_plot import CURVES, colour_code, draw_key
    from comparisons.studies.families import CLOSURE_TEXT, CLOSURES, scene_label
    from comparisons.wrinkles import pattern_bounds

    s = Scales()
    b_ = data["binned"]
    quick = bool(b_.attrs.get("quick"))
    onsets = json.loads(b_.attrs["fig_onsets"])
    flat = data["flat"]
    t_h = s.to_h(flat.tau.values)
    dt = t_h[1] - t_h[0]
    ext = (t_h[0] - dt / 2, t_h[-1] + dt / 2, 0.0, 1.0)
    fig, axes = style.figure(fig, 2, 4, figsize=(21, 10.5), quick=quick)
    amax = max(float(np.nanmax(b_.amplitude.values)), 1e-12)   # one A~ scale for both rows
    labels = ((r"$\Delta|\tilde\sigma^0_{\theta\theta}| = |\tilde\sigma^0_{\theta\theta}| - "
               r"|\tilde\sigma^0_{\theta\theta,\mathrm{-w}}|$", "delta_sigma_tt0",
               r"$\Delta|\tilde\sigma^0_{\theta\theta}|$ (kPa)"),
              (r"$\Delta\alpha^0_\sigma = \alpha^0_\sigma - \alpha^0_{\sigma,\mathrm{-w}}$", "delta_alpha0",
               r"$\Delta\alpha^0_\sigma$"))
    for i, c in enumerate(CLOSURES):
        wr = data[c]
        # (A) kymograph over (t, r/r_b)
        ax = axes[i, 0]
        A, S = b_.amplitude.sel(closure=c).values, b_.shape.sel(closure=c).values
        ax.imshow(np.transpose(colour_code(A, S, amax), (1, 0, 2)), origin="lower", aspect="auto", extent=ext,
                  interpolation="nearest")
        b = pattern_bounds(wr)
        rb = wr.r_b.values
        ax.plot(t_h, b["wrinkled_outer"] / rb, **CURVES["wrinkled_outer"])
        if (b["wrinkled_inner"] > 0).any():
            ax.plot(t_h, np.where(b["wrinkled_inner"] > 0, b["wrinkled_inner"] / rb, np.nan), **CURVES["wrinkled_inner"])
        ax.plot(t_h, b["zigzag_outer"] / rb, **CURVES["zigzag_outer"])
        ax.set(xlabel=r"$t$ (h)", ylabel=r"$r / r_\mathrm{b}$",
               title=f"pattern kymograph (scene: suptitle)\n{CLOSURE_TEXT[c]}")  # the scene is long: in the suptitle only
        ax.legend(loc="upper left", fontsize=7)
        draw_key(ax, amax, bounds=(0.08, 0.12, 0.3, 0.3))
        style.panel_letter(ax, "A")
        # (B) differences to the flat run: a linear scale symmetric about 0 (no holes where 1 + Delta <= 0)
        for col, (title, var, cbar) in enumerate(labels):
            ax = axes[i, 1 + col]
            d = b_[var].sel(closure=c).values
            span = max(float(np.nanpercentile(np.abs(d), 99)), 1e-6)    # a few rim bins (s0_rr -> 0) saturate
            im = ax.imshow(d.T, origin="lower", aspect="auto", extent=ext, cmap="RdBu_r",
                           norm=Normalize(-span, span), interpolation="nearest")
            ax.axvline(s.to_h(onsets[c]), color="k", lw=0.8, ls=":", label=f"onset {s.to_h(onsets[c]):.1f} h")
            fig.colorbar(im, ax=ax, extend="both", label=cbar)
            ax.set(xlabel=r"$t$ (h)", ylabel=r"$r / r_\mathrm{b}$", title=f"{title}\n{CLOSURE_TEXT[c]}")
            ax.legend(loc="upper left", fontsize=7)
            style.panel_letter(ax, "B")
        # (C) r against r_-w
        ax = axes[i, 3]
        cols = plt.cm.viridis(np.linspace(0, 0.9, len(TIMES_H)))
        lim = 0.0
        for h, colr in zip(TIMES_H, cols):
            k = int(np.argmin(np.abs(t_h - h)))
            rw, rf = s.to_mm(wr.r.values[k]), s.to_mm(flat.r.values[k])
            ax.plot(rf, rw, color=colr, lw=1.6, label=f"{t_h[k]:.0f} h")
            lim = max(lim, rf.max())
        ax.plot([0, lim], [0, lim], "k:", lw=0.8, label=r"$r = r_{\mathrm{-w}}$")
        ax.set(xlabel=r"$r_{\mathrm{-w}}$, without wrinkling (mm)", ylabel=r"$r$, with wrinkling (mm)", aspect="equal",
               title=f"material points, with against\nwithout wrinkling; {CLOSURE_TEXT[c]}")
        ax.legend(fontsize=7, loc="upper left")
        style.panel_letter(ax, "C")
    fig.suptitle(f"SI Fig. S12: with against without wrinkling, {style.tex(scene_label(SCENE))}"
                 + ("   [quick]" if quick else ""), fontsize=12)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw Fig. S12 into ``out_dir/s12.png`` with its data in ``out_dir/s12.nc``; returns the numbers."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save
    from comparisons.studies.families import CLOSURE_TEXT, CLOSURES, scene_label

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = Scales()
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    # quick: the gaps after (B) hold their colour bars' labels; (C)'s titles run past its square panels
    save(fig, out_dir / f"{NAME}.png", dpi=60 if quick else 100, quick=quick,
         margins=dict(right=1.0, wspace=1.4, hspace=1.05))
    plt.close(fig)
    ds = data["binned"]
    out = json.loads(ds.attrs["fig_numbers"])
    ds = ds.copy()
    ds.attrs = {k: v for k, v in ds.attrs.items() if not k.startswith("fig_")}
    write_atomic(ds, out_dir / f"{NAME}.nc")
    print(f"{NAME}: SI Fig. S12, {scene_label(SCENE)}, with against without wrinkling" + (" [quick]" if quick else ""))
    for c in CLOSURES:
        o = out[c]
        print(f"  {CLOSURE_TEXT[c]}: identical to the flat run before onset ({s.to_h(o['onset_tau']):.1f} h): "
              f"{o['identical_before_onset']}; r_b(60 h)/r_b,-w = {o['r_b_ratio_60h']:.3f} (SI: slower expansion); "
              f"after onset mean Delta|s0_tt| = {o['mean_delta_sigma_tt_after_onset']:+.3f} kPa (range "
              f"{o['min_delta_sigma_tt']:+.2f} .. {o['max_delta_sigma_tt']:+.2f}; SI: pre-stress higher), "
              f"mean Delta alpha0 = {o['mean_delta_alpha_after_onset']:+.4f} (SI: anisotropy lower)")
    return out
