"""Morphology map over (xi, sigma_c): where (centre or rim) and as what (stripes or zigzag) the first wrinkles appear, with onset times.

One flat Lagrangian run per friction xi (through the sweep runner, task
`comparisons.studies.flat_onset_series`, saves every 0.01) decides the first onset for every
sigma_c exactly: a run with wrinkling equals the flat run until then, so the first wrinkles
appear when and where max_R |s0_tt| first reaches sigma_c, and as zigzag if there
2|s0_rr| > |s0_tt| + sigma_c (`comparisons.wrinkles.onsets`; docs/model.md section 9). The
same holds for both closures. Place: r/r_b of the first wrinkled node, "centre" below 1/2,
"rim" from 1/2 on. Contours: onset time (h). Marked: the Fig. 4C and 4D scenes and the line
sigma_c = 9 (xi/36)^(2/3) that joins them (sigma_c ~ G_s^(2/3), xi ~ G_s). Printed: for each xi
the sigma_c ranges with a rim-first onset, and along each centre -> rim jump of the map the
flat run's centre and rim hoop compressions at the onset time (equal on the boundary).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

NAME = "morphology"
CATEGORIES = ("no wrinkles by 60 h", "centre, stripes", "centre, zigzag", "rim, stripes", "rim, zigzag")
COLOURS = ("white", "#9ecae1", "#fdae6b", "#3182bd", "#d94801")
XI_RANGE, SC_RANGE = (2.0, 200.0), (0.5, 30.0)
CONTOURS_H = (2, 5, 10, 20, 30, 40, 50)
#: the onset place must jump by this much in r/r_b between neighbouring cells to count as a centre -> rim jump
JUMP = 0.25


def grids(quick=False):
    """(xi values, sigma_c values, numerics of the flat runs) of the map."""
    extra = (4.0, 20.0, 36.0)          # the Fig. 4 scenes and the friction fitted on 0.7 % agar
    if quick:
        xis, scs, num = np.geomspace(*XI_RANGE, 4), np.geomspace(*SC_RANGE, 41), dict(nodes=41, save_every=0.05)
    else:
        xis, scs, num = np.geomspace(*XI_RANGE, 21), np.geomspace(*SC_RANGE, 161), dict(nodes=101, save_every=0.01)
    return np.unique(np.round(np.concatenate([xis, extra]), 10)), scs, num


def flat_series(cache_dir, xis, numerics, *, progress=False, scheduler=None, tau_end=6.0):
    """The flat-run series of each xi through the sweep runner (cached)."""
    from comparisons.studies import flat_onset_series
    from comparisons.sweep import run_sweep

    return run_sweep(flat_onset_series, [dict(friction=float(x), tau_end=tau_end, **numerics) for x in xis],
                     cache_dir=cache_dir, scheduler=scheduler, progress=progress, desc="morphology flat runs")


def onset_map(series_list, scs):
    """Arrays (xi, sigma_c) of onset tau, place r/r_b, zigzag flag and category index (`CATEGORIES`)."""
    from comparisons.wrinkles import onsets

    res = [onsets(sr, scs) for sr in series_list]
    tau = np.array([r["tau"] for r in res])
    x = np.array([r["r_over_rb"] for r in res])
    zig = np.array([r["zigzag"] for r in res])
    rim = np.array([r["rim"] for r in res])
    cat = np.where(np.isnan(tau), 0, 1 + zig.astype(int) + 2 * rim.astype(int))
    return dict(tau=tau, r_over_rb=x, zigzag=zig, rim=rim, category=cat)


def jump_boundaries(series_list, xis, scs, m):
    """Jumps of the onset place away from the centre: neighbouring sigma_c cells (same xi) whose place
    jumps from the centre (r/r_b < 1/4) outward by >= JUMP.

    There a maximum of |s0_tt| away from the centre overtakes the central one, so at the
    boundary (geometric mean of the two cells; onset time interpolated) the flat run's centre
    and off-centre (max over r/r_b >= 1/4) hoop compressions are equal up to the grid step;
    the edge value is given beside. Returns a list of dicts.
    """
    from comparisons.wrinkles import onsets

    out = []
    for i, (xi, sr) in enumerate(zip(xis, series_list)):
        x, rim = m["r_over_rb"][i], m["rim"][i]
        for j in range(len(scs) - 1):
            if np.isfinite(x[j:j + 2]).all() and x[j] < 0.25 and x[j + 1] - x[j] >= JUMP:
                sc = float(np.sqrt(scs[j] * scs[j + 1]))
                t = float(onsets(sr, [sc])["tau"][0])
                g = lambda key: float(np.interp(t, sr["tau"], sr[key]))
                out.append(dict(xi=float(xi), sigma_c=sc, sigma_lo=float(scs[j]), sigma_hi=float(scs[j + 1]),
                                tau=t, centre=g("hoop_centre"), off_centre=g("hoop_off_centre_max"),
                                edge=g("hoop_edge"), x_before=float(x[j]), x_after=float(x[j + 1]),
                                rim_after=bool(rim[j + 1])))
    return out


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw the map into ``out_dir/morphology.png`` with the data in ``out_dir/morphology.csv``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from comparisons.figures._quick import save, subplots
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from chemomech import Scales
    from comparisons.wrinkles import REFERENCE, SCENES

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = Scales()
    xis, scs, num = grids(quick)
    cache = out_dir / "cache" / ("morphology-quick" if quick else "morphology")
    series = flat_series(cache, xis, num, progress=progress, scheduler=opts.get("scheduler"))
    m = onset_map(series, scs)
    jumps = jump_boundaries(series, xis, scs, m)

    fig, axes = subplots(quick, 1, 2, figsize=(15, 6.6))
    t_h = s.to_h(m["tau"]).T
    ax = axes[0]
    ax.pcolormesh(xis, scs, m["category"].T, cmap=ListedColormap(COLOURS), vmin=-0.5, vmax=4.5, shading="nearest")
    ax2 = axes[1]
    im = ax2.pcolormesh(xis, scs, m["r_over_rb"].T, cmap="viridis", vmin=0, vmax=1, shading="nearest")
    fig.colorbar(im, ax=ax2, label="place of the first wrinkles, r / r_b")
    for a in axes:
        cs = a.contour(xis, scs, t_h, levels=CONTOURS_H, colors="k", linewidths=0.8)
        a.clabel(cs, fmt="%g h", fontsize=7)
        x = np.geomspace(*XI_RANGE, 50)
        a.plot(x, REFERENCE[1] * (x / REFERENCE[0]) ** (2 / 3), color="m", lw=1.2, ls="--",
               label="sigma_c = 9 (xi/36)^(2/3)")
        for name, kw in SCENES.items():
            a.plot(kw["friction"], kw["critical_stress"], marker="*", ms=15, mfc="yellow", mec="k", ls="none")
            a.annotate(f"Fig. {name}", (kw["friction"], kw["critical_stress"]), xytext=(7, 5),
                       textcoords="offset points", fontsize=9, fontweight="bold")
        a.set(xscale="log", yscale="log", xlabel="friction xi (dimensionless)",
              ylabel="critical stress sigma_c / G_b (kPa, G_b = 1 kPa)", xlim=XI_RANGE, ylim=SC_RANGE)
    h, _ = ax.get_legend_handles_labels()
    ax.legend(handles=[Patch(facecolor=c, edgecolor="0.5", label=l) for c, l in zip(COLOURS, CATEGORIES)] + h,
              fontsize=8, loc="lower right", framealpha=0.9)
    ax.set_title("A: where and as what the first wrinkles appear (contours: onset time)")
    ax2.set_title("B: place of the first wrinkles, r/r_b (1/2 splits centre and rim)")
    ax2.legend(fontsize=8, loc="lower right")
    fig.suptitle("Morphology map from one flat run per xi (exact until the first onset; both closures)"
                 + ("   [quick]" if quick else ""), fontsize=11)
    # quick: one-line titles; the right margin holds (B)'s colour bar labels
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(top=0.45, right=0.9))
    plt.close(fig)

    with open(out_dir / f"{NAME}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["xi", "sigma_c", "onset_tau", "onset_h", "r_over_rb", "place", "first_pattern", "category"])
        for i, xi in enumerate(xis):
            for j, sc in enumerate(scs):
                tau = m["tau"][i, j]
                ok = np.isfinite(tau)
                w.writerow([f"{xi:.6g}", f"{sc:.6g}", f"{tau:.6g}" if ok else "", f"{s.to_h(tau):.4g}" if ok else "",
                            f"{m['r_over_rb'][i, j]:.4g}" if ok else "",
                            ("rim" if m["rim"][i, j] else "centre") if ok else "",
                            ("zigzag" if m["zigzag"][i, j] else "stripes") if ok else "", CATEGORIES[m["category"][i, j]]])

    rim_ranges = {}
    for i, xi in enumerate(xis):
        rim = m["rim"][i]
        runs_, j = [], 0
        while j < len(scs):
            if rim[j]:
                k = j
                while k + 1 < len(scs) and rim[k + 1]:
                    k += 1
                runs_.append((float(scs[j]), float(scs[k])))
                j = k + 1
            else:
                j += 1
        rim_ranges[float(xi)] = runs_
    scene_cells = {}
    for name, kw in SCENES.items():
        from comparisons.wrinkles import onsets
        i = int(np.argmin(np.abs(xis - kw["friction"])))
        o = onsets(series[i], [kw["critical_stress"]])
        scene_cells[name] = dict(xi=float(xis[i]), tau=float(o["tau"][0]), r_over_rb=float(o["r_over_rb"][0]),
                                 zigzag=bool(o["zigzag"][0]))
    mismatch = [abs(b["centre"] - b["off_centre"]) / b["sigma_c"] for b in jumps]
    summary = {"xi": xis.tolist(), "sigma_c": scs.tolist(), "rim_first_ranges": rim_ranges, "jumps": jumps,
               "jump_mismatch_max": max(mismatch) if mismatch else float("nan"),
               "sigma_c_step": float(scs[1] / scs[0] - 1), "scenes": scene_cells,
               "has_rim_first": bool(m["rim"].any()), "has_centre_first": bool((~m["rim"] & np.isfinite(m["tau"])).any())}

    print(f"{NAME}: first wrinkles over xi = {xis[0]:g}..{xis[-1]:g} ({len(xis)} flat runs), "
          f"sigma_c = {scs[0]:g}..{scs[-1]:g}" + (" [quick]" if quick else ""))
    print("  rim-first (r/r_b >= 1/2) sigma_c ranges per xi:")
    for xi, rr in rim_ranges.items():
        txt = ", ".join(f"{a:.3g}-{b:.3g}" for a, b in rr) or "none"
        print(f"    xi = {xi:7.3g}: {txt}")
    print("  jumps of the onset place away from the centre: xi, sigma_c*, onset (h), |s0_tt| at the centre / "
          "off-centre max / edge (kPa), place r/r_b before -> after")
    for b in jumps:
        print(f"    xi = {b['xi']:7.3g}: sigma_c* = {b['sigma_c']:.3g} ({s.to_h(b['tau']):.1f} h): "
              f"{b['centre']:.3f} / {b['off_centre']:.3f} / {b['edge']:.3f}, r/r_b {b['x_before']:.2f} -> "
              f"{b['x_after']:.2f} ({'rim' if b['rim_after'] else 'still centre side'})")
    print(f"  on the jumps |centre - off-centre max|/sigma_c <= {summary['jump_mismatch_max']:.3g} "
          f"(sigma_c grid step {summary['sigma_c_step']:.3g}; the off-centre maximum grows faster, so up to a few "
          f"steps); where the jump lands short of r/r_b = 1/2 (low xi) the place then drifts outward continuously across it")
    for name, c in scene_cells.items():
        print(f"  Fig. {name} (xi = {c['xi']:.3g}): onset {s.to_h(c['tau']):.1f} h at r/r_b = "
              f"{c['r_over_rb']:.2f}, {'zigzag' if c['zigzag'] else 'stripes'}")
    return summary


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
