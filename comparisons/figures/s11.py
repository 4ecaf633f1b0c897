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


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw Fig. S11 into ``out_dir/s11.png`` with its data in ``out_dir/s11.nc``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from comparisons.figures._quick import save, subplots
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    import xarray as xr

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.figures.fig4 import CLOSURE_TEXT, runs, scene_label
    from comparisons.wrinkles import SCENES, strain_phases

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = Scales()
    sets = runs(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    n = 121 if quick else 401
    order = ("4D", "4C")
    fig, axes = subplots(quick, 2, 2, figsize=(13, 12))
    cmap = ListedColormap(COLOURS)
    out, data = {}, {}
    for j, scene in enumerate(order):
        rng = EPS_RANGE[scene]
        eps = np.linspace(*rng, n)
        ETT, ERR = np.meshgrid(eps, eps)           # rows: eps_rr, columns: eps_tt
        sc = SCENES[scene]["critical_stress"]
        ph = strain_phases(ETT, ERR, sc)
        same = float(np.mean(ph == strain_phases(ETT, ERR, sc, closure="si")))
        ax = axes[0, j]
        ax.pcolormesh(eps, eps, ph, cmap=cmap, vmin=-0.5, vmax=4.5, shading="nearest")
        x = np.linspace(*rng, 400)
        lin = dict(color="k", lw=1.3)
        on_tt, on_rr = x, 2 * (sc / 4 - x)                 # |eps_tt| + |eps_rr|/2 = sigma_c/4
        ax.plot(*_clip(on_tt, on_rr, on_tt >= on_rr), ls="--", label="linear onset |eps_tt| + |eps_rr|/2 = sigma_c/4",
                **lin)
        ax.plot(*_clip(on_rr, on_tt, on_tt >= on_rr), ls="--", **lin)
        ax.plot(*_clip(x, np.full_like(x, sc / 6), x >= sc / 6), ls=":", label="linear zigzag |eps_rr| = sigma_c/6",
                **lin)
        ax.plot(*_clip(np.full_like(x, sc / 6), x, x >= sc / 6), ls=":", **lin)
        ax.plot(rng, rng, color="0.4", lw=0.8)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.axvline(0, color="0.5", lw=0.6)
        paths = _paths(sets[scene]["flat"])
        t_h = s.to_h(sets[scene]["flat"].tau.values)
        entry = {}
        h_ok = lambda k: round(t_h[k]) in (10, 30, 60)       # fewer labels where the centre path crowds
        for name, col in (("centre", "navy"), ("edge", "darkred")):
            ett, err = paths[name]
            ax.plot(ett, err, color=col, lw=2.2, label=f"{name} path (flat run, 0-60 h)")
            marks = [int(np.argmin(np.abs(t_h - h))) for h in range(10, 61, 10)]
            ax.plot(ett[marks], err[marks], "o", color=col, ms=5)
            for k in marks:
                if rng[0] < ett[k] < rng[1] and rng[0] < err[k] < rng[1] and (name == "edge" or h_ok(k)):
                    ax.annotate(f"{t_h[k]:.0f} h", (ett[k], err[k]), xytext=(4, 4), textcoords="offset points",
                                fontsize=7, color=col)
            k = _first_entry(paths[name], sc)
            entry[name] = float(t_h[k]) if k >= 0 else float("nan")
        ax.set(xlim=rng, ylim=rng, aspect="equal", xlabel="|eps0_tt| = 1 - F_e,tt",
               ylabel="|eps0_rr| = 1 - F_e,rr",
               title=f"A: closure regimes, sigma_c = {sc:.2f} ({scene_label(scene)[:2]} scene: xi = "
                     f"{SCENES[scene]['friction']:g})")
        handles = [Patch(color=c, label=p) for c, p in zip(COLOURS, PHASES)]
        h0, l0 = ax.get_legend_handles_labels()
        ax.legend(handles=handles + h0, fontsize=7, loc="lower left", framealpha=0.9)
        # isotropic onset strain, nonlinear against linear
        diag = np.diag(ph)
        e_iso = float(eps[int(np.argmax(diag > 0))]) if (diag > 0).any() else float("nan")
        out[scene] = {"critical_stress": sc, "isotropic_onset_strain": e_iso, "linear_isotropic_onset": sc / 6,
                      "closures_agree_fraction": same, "centre_wrinkles_h": entry["centre"],
                      "edge_wrinkles_h": entry["edge"]}
        data[scene] = (ph, paths)

        ax = axes[1, j]
        for name, col, idx in (("centre", "navy", 0), ("edge", "darkred", -1)):
            f = sets[scene]["flat"]
            ax.plot(t_h, s.to_kPa(-f.sigma_tt.values[:, idx]), color=col, ls=":", lw=1.5,
                    label=f"{name}, without wrinkling")
            for c, ls in (("script", "-"), ("si", "--")):
                w = sets[scene][c]
                ax.plot(s.to_h(w.tau.values), s.to_kPa(-w.sigma_tt.values[:, idx]), color=col, ls=ls, lw=1.5,
                        label=f"{name}, {CLOSURE_TEXT[c]}")
        ax.axhline(s.to_kPa(sc), color="0.4", lw=1, label=f"sigma_c = {s.to_kPa(sc):.2f} kPa")
        ax.set(yscale="log", xlabel="t (h)", ylabel="|sigma_tt| (kPa)", xlim=(0, 60), ylim=(0.3, None),
               title=f"B: {scene_label(scene)}: hoop stress at centre and edge")
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("SI Fig. S11: closure regimes over the pre-strains, and the hoop stress with and without wrinkling"
                 + ("   [quick]" if quick else ""), fontsize=11)
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(top=0.5))
    plt.close(fig)

    tau = sets["4C"]["flat"].tau.values
    vars_ = {f"phase_{sc}": (("eps_rr_" + sc, "eps_tt_" + sc), data[sc][0],
                             {"flag_values": "0 flat, 1 stripes, 2 zigzag, 3 rings, 4 distorted rings",
                              "critical_stress": SCENES[sc]["critical_stress"]}) for sc in order}
    for name in ("centre", "edge"):
        vars_[f"{name}_eps_tt"] = (("scene", "tau"), np.array([data[sc][1][name][0] for sc in order]))
        vars_[f"{name}_eps_rr"] = (("scene", "tau"), np.array([data[sc][1][name][1] for sc in order]))
    for kind in ("flat", "script", "si"):
        for name, idx in (("centre", 0), ("edge", -1)):
            vars_[f"sigma_tt_{name}_{kind}"] = (("scene", "tau"),
                                                np.array([sets[sc][kind].sigma_tt.values[:, idx] for sc in order]),
                                                {"units": "G_b = 1 kPa", "long_name": f"relaxed hoop stress, {kind}"})
    grids = {f"eps_{d}_{sc}": np.linspace(*EPS_RANGE[sc], n) for sc in order for d in ("rr", "tt")}
    ds = xr.Dataset(vars_, coords={"scene": list(order), **grids, "tau": tau,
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


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
