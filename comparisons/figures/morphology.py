"""Morphology map over (xi, sigma_c): where (centre or rim) and as what (stripes or zigzag) the first wrinkles appear, with onset times.

One flat Lagrangian run per friction xi (through the sweep runner, task
`comparisons.studies.flat_onset_series`, saves every 0.01) decides the first onset for every
sigma_c exactly: a run with wrinkling equals the flat run until then, so the first wrinkles
appear when and where max_R |s0_tt| first reaches sigma_c, and as zigzag if there
2|s0_rr| > |s0_tt| + sigma_c (`comparisons.wrinkles.onsets`; docs/model.md section 9). The
same holds for both closures. Place: r/r_b of the largest flat hoop compression at the first save after
the onset, the vertex of the parabola through its node and the neighbours (`comparisons.studies.peak_position`:
the node alone is off by up to half an element), "centre" below 1/2, "rim" from 1/2 on. The map's
numerics (`MAP_NUMERICS`) are checked by a refinement printed with the figure and written beside it
(``morphology-refinement.csv``: every element halved and the time tolerance / 10, `refinement`). Contours: onset time (h). Marked: the Fig. 4C and 4D scenes and the line
sigma_c = 9 (xi/36)^(2/3) that joins them (sigma_c ~ G_s^(2/3), xi ~ G_s). Printed: for each xi
the sigma_c ranges with a rim-first onset, and along each centre -> rim jump of the map the
flat run's centre and rim hoop compressions at the onset time (equal on the boundary).
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

NAME = "morphology"
CATEGORIES = ("no wrinkles by 60 h", "centre, stripes", "centre, zigzag", "rim, stripes", "rim, zigzag")
COLOURS = ("white", "#9ecae1", "#fdae6b", "#3182bd", "#d94801")
XI_RANGE, SC_RANGE = (2.0, 200.0), (0.5, 30.0)
CONTOURS_H = (2, 5, 10, 20, 30, 40, 50)
#: the onset place must jump by this much in r/r_b between neighbouring cells to count as a centre -> rim jump
JUMP = 0.25


#: numerics of the map's flat runs (full, quick). Full: 201 nodes, rtol 1e-5, checked by the refinement
#: printed with the figure (`refined`, `refinement`); the flat row's 101 nodes, rtol 1e-4 (the map before
#: issue 25) differed from 401 nodes, rtol 1e-6 by up to 0.21 r_b in the onset place and in 25 of 3703 cells'
#: category (node places; measured 23 Dec on this 2-core machine, docs/model.md section 9). 201 nodes, rtol 1e-5
#: against 401 nodes, rtol 1e-6 over the full map (23 xi x 161 sigma_c, fitted places; measured 23 Dec, 2-core
#: machine, load ~5): onset place within 0.0074 r_b off the central plateau (0.20 on it, r/r_b < 1/4 in both:
#: drawn dark in panel B either way), onset time within 0.0027 (tau), category in 1 of 3703 cells (beside a
#: boundary: xi 5.02, sigma_c 2.57, centre stripes -> zigzag); 48 s for the figure with its refinement
MAP_NUMERICS = {False: dict(nodes=201, rtol=1e-5, save_every=0.01), True: dict(nodes=41, save_every=0.05)}
#: the xi of the quick figure's refinement (its 41-node map is a smoke run; the full one refines every xi)
QUICK_REFINED_XI = (4.0, 36.0)
#: the onset place r/r_b below which it lies on the broad central plateau of |s0_tt| (as `JUMP`'s 1/4)
PLATEAU = 0.25


def grids(quick=False):
    """(xi values, sigma_c values, numerics of the flat runs) of the map."""
    extra = (4.0, 20.0, 36.0)          # the Fig. 4 scenes and the friction fitted on 0.7 % agar
    if quick:
        xis, scs = np.geomspace(*XI_RANGE, 4), np.geomspace(*SC_RANGE, 41)
    else:
        xis, scs = np.geomspace(*XI_RANGE, 21), np.geomspace(*SC_RANGE, 161)
    return np.unique(np.round(np.concatenate([xis, extra]), 10)), scs, dict(MAP_NUMERICS[bool(quick)])


def refined(numerics):
    """The refinement of the map's numerics: every element halved (2 n - 1 nodes), the time tolerance / 10
    (the flat row's 1e-4 when unset), the same saves (the onset place is read at the first save after onset)."""
    from lagrangian.defaults import TABLE

    return dict(numerics, nodes=2 * numerics["nodes"] - 1, rtol=numerics.get("rtol", TABLE["flat"]["rtol"]) / 10)


def refinement(m, m_fine, xis, scs):
    """How far the map ``m`` is from the map ``m_fine`` of the refined runs (same xi, sigma_c; `onset_map`).

    Returns the largest |difference| of the onset place r/r_b over the cells of the same category, apart
    from the cells whose place lies on the central plateau in both (r/r_b < `PLATEAU`: the maximum of a
    nearly flat |s0_tt| hops between nodes, drawn as 'centre'), and on the plateau; the largest onset-time
    difference; and the cells whose category differs, each with whether it sits beside a category boundary
    (a neighbouring sigma_c cell of either map has the other category) and its place in both maps.
    """
    cat, cat_f = m["category"], m_fine["category"]
    x, x_f = m["r_over_rb"], m_fine["r_over_rb"]
    same = (cat == cat_f) & np.isfinite(x) & np.isfinite(x_f)
    plateau = (x < PLATEAU) & (x_f < PLATEAU)
    dx = np.abs(x - x_f)
    off, on = same & ~plateau, same & plateau
    flips = []
    for i, j in np.argwhere(cat != cat_f):
        lo, hi = max(j - 1, 0), min(j + 2, cat.shape[1])
        beside = bool((cat[i, lo:hi] != cat[i, j]).any() or (cat_f[i, lo:hi] != cat_f[i, j]).any())
        flips.append(dict(xi=float(xis[i]), sigma_c=float(scs[j]), category=CATEGORIES[cat[i, j]],
                          refined=CATEGORIES[cat_f[i, j]], r_over_rb=float(x[i, j]), refined_r_over_rb=float(x_f[i, j]),
                          beside_boundary=beside))
    both = np.isfinite(m["tau"]) & np.isfinite(m_fine["tau"])
    return dict(place_max=float(dx[off].max()) if off.any() else 0.0,
                place_plateau_max=float(dx[on].max()) if on.any() else 0.0,
                tau_max=float(np.abs(m["tau"] - m_fine["tau"])[both].max()) if both.any() else 0.0,
                cells=int(cat.size), flips=flips)


def flat_series(cache_dir, xis, numerics, *, progress=False, scheduler=None, tau_end=6.0):
    """The flat-run series of each xi through the sweep runner (cached), the place of the largest hoop
    compression the fitted one (``hoop_max_x`` <- ``hoop_max_x_fit``, `comparisons.studies.onset_series`)."""
    from comparisons.studies import flat_onset_series
    from comparisons.sweep import run_sweep

    runs = run_sweep(flat_onset_series, [dict(friction=float(x), tau_end=tau_end, **numerics) for x in xis],
                     cache_dir=cache_dir, scheduler=scheduler, progress=progress, desc="morphology flat runs")
    return [dict(r, hoop_max_x=r["hoop_max_x_fit"]) for r in runs]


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


def _plain(obj):
    """``obj`` (dicts, lists, numpy scalars) as JSON-able Python objects (floats exact; `compute`'s attrs)."""
    return json.loads(json.dumps(obj, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The flat runs (cached in ``out_dir/cache``), the onset map and its refinement.

    Returns "map" (a Dataset over (xi, sigma_c): onset tau, place r/r_b, rim, zigzag, category) and
    "analysis" (a Dataset whose attrs hold, as JSON, the jumps of `jump_boundaries`, the refinement check of
    `refinement` and the cells of the Fig. 4C-D scenes; and the numerics).
    """
    import xarray as xr

    from comparisons.wrinkles import SCENES, onsets

    out_dir = Path(out_dir)
    xis, scs, num = grids(quick)
    cache = out_dir / "cache" / ("morphology-quick" if quick else "morphology")
    series = flat_series(cache, xis, num, progress=progress, scheduler=scheduler)
    m = onset_map(series, scs)
    jumps = jump_boundaries(series, xis, scs, m)
    # the map's own refinement (every xi of the full map; the quick one at QUICK_REFINED_XI)
    fine_num = refined(num)
    rxi = np.array([x for x in xis if not quick or any(np.isclose(x, QUICK_REFINED_XI))])
    fine = flat_series(cache, rxi, fine_num, progress=progress, scheduler=scheduler)
    rows = [int(np.flatnonzero(np.isclose(xis, x))[0]) for x in rxi]
    ref_check = refinement({k: v[rows] for k, v in m.items()}, onset_map(fine, scs), rxi, scs)
    scene_cells = {}
    for name, kw in SCENES.items():
        i = int(np.argmin(np.abs(xis - kw["friction"])))
        o = onsets(series[i], [kw["critical_stress"]])
        scene_cells[name] = dict(xi=float(xis[i]), tau=float(o["tau"][0]), r_over_rb=float(o["r_over_rb"][0]),
                                 zigzag=bool(o["zigzag"][0]))
    grid = xr.Dataset({k: (("xi", "sigma_c"), np.asarray(v)) for k, v in m.items()}, coords={"xi": xis, "sigma_c": scs},
                      attrs={"quick": int(quick)})
    analysis = xr.Dataset(attrs={"jumps": json.dumps(_plain(jumps)), "refinement": json.dumps(_plain(ref_check)),
                                 "scenes": json.dumps(_plain(scene_cells)), "numerics": json.dumps(num),
                                 "refined_numerics": json.dumps(fine_num), "refined_xi": json.dumps(rxi.tolist())})
    return {"map": grid, "analysis": analysis}


def _near_a_scene(text, scenes, decades=0.12):
    """True if the contour label ``text`` sits within ``decades`` (log10 in both axes) of a marked scene."""
    x, y = text.get_position()
    return any(np.hypot(np.log10(x / kw["friction"]), np.log10(y / kw["critical_stress"])) < decades
               for kw in scenes.values())


def draw(data, fig=None):
    """Panels A (category) and B (place) of the map, onset-time contours, the Fig. 4C-D scenes and their line."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from chemomech import Scales
    from comparisons import style
    from comparisons.wrinkles import REFERENCE, SCENES

    s = Scales()
    g = data["map"]
    quick = bool(g.attrs.get("quick"))
    xis, scs = g.xi.values, g.sigma_c.values
    m = {k: g[k].values for k in g.data_vars}
    fig, axes = style.figure(fig, 1, 2, figsize=(15, 6.8), quick=quick)
    t_h = s.to_h(m["tau"]).T
    ax = axes[0]
    ax.pcolormesh(xis, scs, m["category"].T, cmap=ListedColormap(COLOURS), vmin=-0.5, vmax=4.5, shading="nearest")
    ax2 = axes[1]
    im = ax2.pcolormesh(xis, scs, m["r_over_rb"].T, cmap="viridis", vmin=0, vmax=1, shading="nearest")
    fig.colorbar(im, ax=ax2, label=r"place of the first wrinkles, $r / r_\mathrm{b}$")
    for a in axes:
        cs = a.contour(xis, scs, t_h, levels=CONTOURS_H, colors="k", linewidths=0.8)
        for t in a.clabel(cs, fmt="%g h", fontsize=7):
            if _near_a_scene(t, SCENES):  # the scene's star and name stay readable
                t.remove()
        x = np.geomspace(*XI_RANGE, 50)
        a.plot(x, REFERENCE[1] * (x / REFERENCE[0]) ** (2 / 3), color="m", lw=1.2, ls="--",
               label=r"$\sigma_\mathrm{c} = 9\,(\xi/36)^{2/3}$")
        for name, kw in SCENES.items():
            a.plot(kw["friction"], kw["critical_stress"], marker="*", ms=15, mfc="yellow", mec="k", ls="none")
            a.annotate(f"Fig. {name}", (kw["friction"], kw["critical_stress"]), xytext=(7, 5),
                       textcoords="offset points", fontsize=9, fontweight="bold",
                       bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
        a.set(xscale="log", yscale="log", xlabel=r"friction $\xi$",
              ylabel=r"critical stress $\tilde\sigma_\mathrm{c} = \sigma_\mathrm{c} / G_\mathrm{b}$", xlim=XI_RANGE, ylim=SC_RANGE)
    h, _ = ax.get_legend_handles_labels()
    ax.legend(handles=[Patch(facecolor=c, edgecolor="0.5", label=l) for c, l in zip(COLOURS, CATEGORIES)] + h,
              loc="lower right", framealpha=0.9)
    ax.set_title("where and as what the first wrinkles appear (contours: onset time)")
    ax2.set_title(r"place of the first wrinkles, $r/r_\mathrm{b}$ (1/2 splits centre and rim)")
    style.letter_panels(axes, "AB")
    ax2.legend(loc="lower right")
    fig.suptitle(r"Morphology map from one flat run per $\xi$ (exact until the first onset; both closures)"
                 + ("   [quick]" if quick else ""), fontsize=11)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw the map into ``out_dir/morphology.png`` with the data in ``out_dir/morphology.csv``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    # quick: one-line titles; the right margin holds (B)'s colour bar labels
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(top=0.45, right=0.9))
    plt.close(fig)
    _write_tables(out_dir, data)
    summary, rim_ranges = _summary(data)
    _print_summary(data, summary, rim_ranges, quick)
    return summary


def _unpack(data):
    """The map's arrays and the analysis' JSON attributes."""
    g, an = data["map"], data["analysis"].attrs
    m = {k: g[k].values for k in g.data_vars}
    return (g.xi.values, g.sigma_c.values, m, json.loads(an["jumps"]), json.loads(an["refinement"]),
            json.loads(an["scenes"]), json.loads(an["numerics"]), json.loads(an["refined_numerics"]),
            np.array(json.loads(an["refined_xi"])))


def _write_tables(out_dir, data):
    """``morphology.csv`` (every cell) and ``morphology-refinement.csv``."""
    from chemomech import Scales

    s = Scales()
    xis, scs, m, jumps, ref_check, scene_cells, num, fine_num, rxi = _unpack(data)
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

    with open(out_dir / f"{NAME}-refinement.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["quantity", "value", "map numerics", "refined numerics"])
        for k in ("place_max", "place_plateau_max", "tau_max"):
            w.writerow([k, f"{ref_check[k]:.6g}", json.dumps(num), json.dumps(fine_num)])
        for fl in ref_check["flips"]:
            w.writerow([f"category at xi {fl['xi']:.6g}, sigma_c {fl['sigma_c']:.6g}",
                        f"{fl['category']} -> {fl['refined']} (r/r_b {fl['r_over_rb']:.4f} -> "
                        f"{fl['refined_r_over_rb']:.4f}; beside a boundary: {fl['beside_boundary']})",
                        json.dumps(num), json.dumps(fine_num)])


def _summary(data):
    """The numbers `make` returns, and the rim-first sigma_c ranges per xi."""
    xis, scs, m, jumps, ref_check, scene_cells, num, fine_num, rxi = _unpack(data)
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
    mismatch = [abs(b["centre"] - b["off_centre"]) / b["sigma_c"] for b in jumps]
    summary = {"xi": xis.tolist(), "sigma_c": scs.tolist(), "rim_first_ranges": rim_ranges, "jumps": jumps,
               "jump_mismatch_max": max(mismatch) if mismatch else float("nan"),
               "sigma_c_step": float(scs[1] / scs[0] - 1), "scenes": scene_cells,
               "has_rim_first": bool(m["rim"].any()), "has_centre_first": bool((~m["rim"] & np.isfinite(m["tau"])).any()),
               "numerics": num, "refinement": dict(ref_check, numerics=fine_num, xi=rxi.tolist())}

    return summary, rim_ranges


def _print_summary(data, summary, rim_ranges, quick):
    """`make`'s printed lines."""
    from chemomech import Scales

    s = Scales()
    xis, scs, m, jumps, ref_check, scene_cells, num, fine_num, rxi = _unpack(data)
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
    rc = ref_check
    fmt = lambda d: ", ".join(f"{k} {v:g}" for k, v in d.items())
    print(f"  refinement ({fmt(num)} against {fmt(fine_num)}, {len(rxi)} xi x {len(scs)} sigma_c):")
    print(f"    onset place r/r_b: max |difference| {rc['place_max']:.4f} off the central plateau, "
          f"{rc['place_plateau_max']:.4f} on it (r/r_b < {PLATEAU:g} in both: the maximum of a nearly flat "
          f"|s0_tt| hops between nodes; drawn as 'centre'); onset time: max {rc['tau_max']:.2g} (tau)")
    beside = sum(f["beside_boundary"] for f in rc["flips"])
    print(f"    category differs in {len(rc['flips'])} of {rc['cells']} cells ({beside} of them beside a category boundary)")
    for fl in rc["flips"]:
        print(f"      xi = {fl['xi']:.3g}, sigma_c = {fl['sigma_c']:.3g}: {fl['category']} -> {fl['refined']} "
              f"(r/r_b {fl['r_over_rb']:.3f} -> {fl['refined_r_over_rb']:.3f})")
