"""SI Fig. S11: the closure's phase diagram over the pre-strains with the centre and edge paths (A), |sigma_tt| at centre and edge against time (B).

(A) Over the pre-strains |eps0_ii| = 1 - (F_e0)_ii (compression positive; negative means
stretched), mapped to pre-stresses by the incompressible plane-stress law
(`chemomech.plane_stress`), the regime of the wrinkling closure: flat, stripes, zigzag,
and above the diagonal (radial compression the larger, the roles of rr and tt swapped)
rings and distorted rings (`comparisons.wrinkles.strain_phases`). Drawn over it, the
linear-elastic boundaries |eps_tt| + |eps_rr|/2 = sigma_c/4 (onset) and |eps_rr| = sigma_c/6
(zigzag), mirrored, and the paths of the biofilm centre and edge (flat run, tau 0-6) with
the time every 10 h. Left: the Fig. 4D scene (xi = 4, sigma_c = 2.08); right: Fig. 4C
(xi = 36, sigma_c = 9). Both closures share the regimes (docs/model.md section 9); the
script's is drawn and the SI-derived one checked equal. (B) |sigma_tt| (kPa) at the centre
and the edge against t (h): relaxed, with wrinkling (authors' script, SI-derived) and
without (flat run).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s11"
#: the figures whose cached runs this one reads: `figure all` makes it after them: the Fig. 4C-D scene runs (OUT/cache/wrinkle-scenes), made beside fig4's
READS = ("fig4",)
PHASES = ("flat", "stripes", "zigzag", "rings", "distorted rings")
COLOURS = ("0.85", "#7fb2e5", "#e8825a", "#9ad18b", "#b59ad6")
#: pre-strain range drawn per scene (the stiffer scene wrinkles at larger strains)
EPS_RANGE = {"4D": (-0.3, 0.55), "4C": (-0.6, 0.9)}


def _paths(flat):
    """Pre-strains (|eps_tt|, |eps_rr|) of the centre and the edge along the flat run."""
    from comparisons.analysis import elastic_stretches

    frr, ftt = elastic_stretches(flat)
    return {"centre": (1 - ftt[:, 0], 1 - frr[:, 0]), "edge": (1 - ftt[:, -1], 1 - frr[:, -1])}


def _clip(x, y, keep):
    return np.where(keep, x, np.nan), np.where(keep, y, np.nan)


def _first_entry(path, sc):
    """First saved index where a path point is wrinkled (the closure's regime > 0), or -1."""
    from comparisons.wrinkles import strain_phases

    ph = strain_phases(path[0], path[1], sc)
    return int(np.argmax(ph > 0)) if (ph > 0).any() else -1


def _window(rng, paths, entry_index, margin=0.05):
    """The drawn strain window: ``rng`` widened to hold both paths up to where they first wrinkle (and a bit)."""
    lo, hi = rng
    for name, (ett, err) in paths.items():
        k = entry_index[name]
        stop = len(ett) if k < 0 else min(len(ett), k + 1)
        seg = np.concatenate([ett[:stop], err[:stop]])
        seg = seg[np.isfinite(seg)]
        if seg.size:
            lo, hi = min(lo, float(seg.min()) - margin), max(hi, float(seg.max()) + margin)
    return lo, hi


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The Fig. 4C/4D scenes' runs (``{scene}_{flat|script|si}``, cached with fig4's scene runs in ``out_dir``),
    the closure's regimes over the pre-strains ("regimes": the grids written to ``s11.nc``; the numbers in its
    attrs as JSON) and "view": the regimes over the drawn window, which holds both paths until they wrinkle."""
    import json

    import xarray as xr

    from chemomech import Scales
    from comparisons.studies.families import wrinkle_scene_runs as runs
    from comparisons.wrinkles import SCENES, strain_phases

    s = Scales()
    sets = runs(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    n = 121 if quick else 401
    out, grids, view = {}, {}, {}
    for scene in ORDER:
        rng = EPS_RANGE[scene]
        eps = np.linspace(*rng, n)
        ETT, ERR = np.meshgrid(eps, eps)           # rows: eps_rr, columns: eps_tt
        sc = SCENES[scene]["critical_stress"]
        ph = strain_phases(ETT, ERR, sc)
        same = float(np.mean(ph == strain_phases(ETT, ERR, sc, closure="si")))
        paths = _paths(sets[scene]["flat"])
        t_h = s.to_h(sets[scene]["flat"].tau.values)
        k_in = {name: _first_entry(paths[name], sc) for name in paths}
        entry = {name: float(t_h[k]) if k >= 0 else float("nan") for name, k in k_in.items()}
        # isotropic onset strain, nonlinear against linear
        diag = np.diag(ph)
        e_iso = float(eps[int(np.argmax(diag > 0))]) if (diag > 0).any() else float("nan")
        out[scene] = {"critical_stress": sc, "isotropic_onset_strain": e_iso, "linear_isotropic_onset": sc / 6,
                      "closures_agree_fraction": same, "centre_wrinkles_h": entry["centre"],
                      "edge_wrinkles_h": entry["edge"]}
        grids[f"phase_{scene}"] = ((f"eps_rr_{scene}", f"eps_tt_{scene}"), ph,
                                   {"flag_values": "0 flat, 1 stripes, 2 zigzag, 3 rings, 4 distorted rings",
                                    "critical_stress": sc})
        for name in ("centre", "edge"):
            grids[f"{name}_eps_tt_{scene}"] = ("tau", paths[name][0])
            grids[f"{name}_eps_rr_{scene}"] = ("tau", paths[name][1])
            grids[f"{name}_entry_index_{scene}"] = ((), k_in[name])
        win = _window(rng, paths, k_in)
        ev = np.linspace(*win, n)
        EV_TT, EV_RR = np.meshgrid(ev, ev)
        view[f"phase_{scene}"] = ((f"eps_{scene}_rr", f"eps_{scene}_tt"), strain_phases(EV_TT, EV_RR, sc))
        view[f"eps_{scene}"] = ((f"eps_{scene}_tt",), ev)
    coords = {f"eps_{d}_{sc}": np.linspace(*EPS_RANGE[sc], n) for sc in ORDER for d in ("rr", "tt")}
    regimes = xr.Dataset(grids, coords={**coords, "tau": sets["4C"]["flat"].tau.values},
                         attrs={"numbers": json.dumps(out), "quick": int(quick)})
    data = {f"{sc}_{k}": ds for sc in ORDER for k, ds in sets[sc].items()}
    view_ds = xr.Dataset({k: v for k, v in view.items() if k.startswith("phase_")},
                         coords={f"eps_{sc}_{d}": view[f"eps_{sc}"][1] for sc in ORDER for d in ("rr", "tt")})
    return {**data, "regimes": regimes, "view": view_ds}


#: the scenes' order in the figure (columns)
ORDER = ("4D", "4C")


def draw(data, fig=None):
    """A: the closure's regimes over the pre-strains with the centre and edge paths of the flat run, where they
    first wrinkle starred; B: |sigma_tt| at centre and edge against time (one column per scene)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from chemomech import Scales
    from comparisons import style
    from comparisons.studies.families import CLOSURE_TEXT, scene_label
    from comparisons.wrinkles import SCENES

    s = Scales()
    reg, view = data["regimes"], data["view"]
    quick = bool(reg.attrs.get("quick"))
    fig, axes = style.figure(fig, 2, 2, figsize=(13, 12.5), quick=quick)
    cmap = ListedColormap(COLOURS)
    for j, scene in enumerate(ORDER):
        ev = view[f"eps_{scene}_tt"].values
        rng = (float(ev[0]), float(ev[-1]))
        sc = SCENES[scene]["critical_stress"]
        ax = axes[0, j]
        ax.pcolormesh(ev, ev, view[f"phase_{scene}"].values, cmap=cmap, vmin=-0.5, vmax=4.5, shading="nearest")
        x = np.linspace(*rng, 400)
        lin = dict(color="k", lw=1.3)
        on_tt, on_rr = x, 2 * (sc / 4 - x)                 # |eps_tt| + |eps_rr|/2 = sigma_c/4
        ax.plot(*_clip(on_tt, on_rr, on_tt >= on_rr), ls="--",
                label=r"linear onset $|\epsilon^0_{\theta\theta}| + |\epsilon^0_{rr}|/2 = \tilde\sigma_\mathrm{c}/4$",
                **lin)
        ax.plot(*_clip(on_rr, on_tt, on_tt >= on_rr), ls="--", **lin)
        ax.plot(*_clip(x, np.full_like(x, sc / 6), x >= sc / 6), ls=":",
                label=r"linear zigzag $|\epsilon^0_{rr}| = \tilde\sigma_\mathrm{c}/6$", **lin)
        ax.plot(*_clip(np.full_like(x, sc / 6), x, x >= sc / 6), ls=":", **lin)
        ax.plot(rng, rng, color="0.4", lw=0.8)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.axvline(0, color="0.5", lw=0.6)
        t_h = s.to_h(reg.tau.values)
        h_ok = lambda k: round(t_h[k]) in (10, 30, 60)       # fewer labels where the centre path crowds
        for name, col in (("centre", "navy"), ("edge", "darkred")):
            ett, err = reg[f"{name}_eps_tt_{scene}"].values, reg[f"{name}_eps_rr_{scene}"].values
            ax.plot(ett, err, color=col, lw=2.2, label=f"{name} path (flat run, 0-60 h)")
            marks = [int(np.argmin(np.abs(t_h - h))) for h in range(10, 61, 10)]
            ax.plot(ett[marks], err[marks], "o", color=col, ms=5)
            for k in marks:
                if rng[0] < ett[k] < rng[1] and rng[0] < err[k] < rng[1] and (name == "edge" or h_ok(k)):
                    ax.annotate(f"{t_h[k]:.0f} h", (ett[k], err[k]), xytext=(4, 4), textcoords="offset points",
                                fontsize=7, color=col)
            k = int(reg[f"{name}_entry_index_{scene}"])
            if k >= 0:  # where the path first wrinkles: inside the window
                ax.plot(ett[k], err[k], "*", ms=15, mfc="yellow", mec=col, mew=1.5, ls="none",
                        label=f"{name} wrinkles ({t_h[k]:.0f} h)")
        ax.set(xlim=rng, ylim=rng, aspect="equal",
               xlabel=r"$|\epsilon^0_{\theta\theta}| = 1 - F_{\mathrm{e},\theta\theta}$",
               ylabel=r"$|\epsilon^0_{rr}| = 1 - F_{\mathrm{e},rr}$",
               title=f"closure regimes, $\\tilde\\sigma_\\mathrm{{c}}$ = {sc:.2f} (Fig. {scene} scene: "
                     f"$\\xi$ = {SCENES[scene]['friction']:g})")
        handles = [Patch(color=c, label=p) for c, p in zip(COLOURS, PHASES)]
        h0, l0 = ax.get_legend_handles_labels()
        ax.legend(handles=handles + h0, fontsize=7, loc="lower left", framealpha=0.9)
        style.panel_letter(ax, "A")

        ax = axes[1, j]
        for name, col, idx in (("centre", "navy", 0), ("edge", "darkred", -1)):
            f = data[f"{scene}_flat"]
            ax.plot(t_h, s.to_kPa(-f.sigma_tt.values[:, idx]), color=col, ls=":", lw=1.5,
                    label=f"{name}, without wrinkling")
            for c, ls in (("script", "-"), ("si", "--")):
                w = data[f"{scene}_{c}"]
                ax.plot(s.to_h(w.tau.values), s.to_kPa(-w.sigma_tt.values[:, idx]), color=col, ls=ls, lw=1.5,
                        label=f"{name}, {CLOSURE_TEXT[c]}")
        ax.axhline(s.to_kPa(sc), color="0.4", lw=1, label=rf"$\sigma_\mathrm{{c}}$ = {s.to_kPa(sc):.2f} kPa")
        ax.set(yscale="log", xlabel=r"$t$ (h)", ylabel=r"$|\sigma_{\theta\theta}|$ (kPa)", xlim=(0, 60),
               ylim=(0.3, None), title=f"{style.tex(scene_label(scene))}:\nhoop stress at centre and edge")
        ax.title.set_fontsize(9)
        ax.legend(fontsize=7, loc="upper left")
        style.panel_letter(ax, "B")
    fig.suptitle("SI Fig. S11: closure regimes over the pre-strains, and the hoop stress with and without wrinkling"
                 + ("   [quick]" if quick else ""), fontsize=11)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw Fig. S11 into ``out_dir/s11.png`` with its data in ``out_dir/s11.nc``; returns the numbers."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save
    from comparisons.studies.families import scene_label
    from comparisons.wrinkles import SCENES

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(top=0.5, hspace=1.2))
    plt.close(fig)

    reg = data["regimes"]
    order = ORDER
    out = json.loads(reg.attrs["numbers"])
    vars_ = {f"phase_{sc}": reg[f"phase_{sc}"] for sc in order}
    for name in ("centre", "edge"):
        vars_[f"{name}_eps_tt"] = (("scene", "tau"), np.array([reg[f"{name}_eps_tt_{sc}"].values for sc in order]))
        vars_[f"{name}_eps_rr"] = (("scene", "tau"), np.array([reg[f"{name}_eps_rr_{sc}"].values for sc in order]))
    for kind in ("flat", "script", "si"):
        for name, idx in (("centre", 0), ("edge", -1)):
            vars_[f"sigma_tt_{name}_{kind}"] = (("scene", "tau"),
                                                np.array([data[f"{sc}_{kind}"].sigma_tt.values[:, idx] for sc in order]),
                                                {"units": "G_b = 1 kPa", "long_name": f"relaxed hoop stress, {kind}"})
    grids = {f"eps_{d}_{sc}": reg[f"eps_{d}_{sc}"].values for sc in order for d in ("rr", "tt")}
    ds = xr.Dataset(vars_, coords={"scene": list(order), **grids, "tau": reg.tau.values,
                                   "critical_stress": ("scene", [SCENES[sc]["critical_stress"] for sc in order])})
    ds.attrs.update(description="SI Fig. S11; pre-strains |eps0_ii| = 1 - F_e,ii, stresses in G_b = 1 kPa",
                    quick=int(quick))
    write_atomic(ds, out_dir / f"{NAME}.nc")

    print(f"{NAME}: SI Fig. S11, closure regimes over the pre-strains" + (" [quick]" if quick else ""))
    for scene in order:
        o = out[scene]
        print(f"  {scene_label(scene)}: isotropic onset at |eps0| = {o['isotropic_onset_strain']:.3f} "
              f"(linear elasticity: sigma_c/6 = {o['linear_isotropic_onset']:.3f}); script and SI regimes agree on "
              f"{100 * o['closures_agree_fraction']:.1f} % of the grid; the flat run's centre enters the wrinkled "
              f"region at {o['centre_wrinkles_h']:.1f} h, the edge at {o['edge_wrinkles_h']:.1f} h")
    return out
