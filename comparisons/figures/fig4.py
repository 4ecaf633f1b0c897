"""Main Fig. 4C-D as the paper's text reads: C soft, low-friction agar; D stiff agar; beside them the published script's scene.

The paper's text (main, wrinkle section): on low-concentration agar (small friction) "radial
wrinkles initiate near the outer edge, then propagate inward" (Fig. 4C); on high-concentration
agar (large friction) they "initiate in the center and expand outward" (Fig. 4D). The caption:
sigma_c of C "is chosen such that the wrinkling instability occurs at a time similar to that in
experiment", sigma_c of D "is then inferred" by sigma_c ~ (G_s/G_b)^(2/3) ~ xi^(2/3). The panels'
numbers are not published; here they follow that recipe with frictions from the data
(`comparisons.switch`, docs/model.md section 9):

* D (stiff, 0.7 % agar): xi = 20, the paper's fit on 0.7 % agar;
* C (soft, 0.4 % agar): xi = 20 x 0.159 = 3.19, the ratio of eta v_b at 0.4 and 0.7 % from a power
  law through the leading-angle data at 0.6 and 0.8 % (`comparisons.switch.friction_ratios`);
  sigma_c fitted so that the first wrinkles come at the 0.4 % data's onset, 32.5 h (exact from the
  flat run: the running maximum of max_R |s0_tt| there);
* D's sigma_c = C's x (20/3.19)^(2/3);
* right: the authors' script defaults, xi = 36, sigma_c = 9 (high friction).

Top row: the closure of the authors' script, bottom row the SI-derived one (docs/model.md
sections 9.1-9.3). Each (r, t) bin is coloured by (A~, S~) with one 2D code (key inset), grey
where flat, white outside the biofilm; curves: the edge, the stripe region's outer (and inner)
boundary, the zigzag region's outer boundary; a star at the first wrinkles. Runs at
`comparisons.wrinkles.FIGURE_NUMERICS`; printed: each panel's (xi, sigma_c) and how it was
chosen, r_b at 30/45/60 h, the onsets, and the refinement (nodes doubled, rtol / 10) of every
panel's pattern boundaries. `biofilm figure switch` asks where such a pair exists at all.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

# the scenes' runs and names live with the study families (s11 and s12 draw them too)
from comparisons.figures._wrinkle_plot import draw_kymograph, shared_amax  # noqa: F401
from comparisons.studies.families import CLOSURE_TEXT, CLOSURES, FIGURE_CACHE, scene_label  # noqa: F401
from comparisons.studies.families import wrinkle_scene_runs as runs  # noqa: F401

NAME = "fig4"
TIMES_H = (30.0, 45.0, 60.0)
R_BINS = 160
#: the scenes' order in the figure
ORDER = ("C", "D", "script")
#: the cache folder shared with `comparisons.figures.switch`
CACHE = FIGURE_CACHE


def scenes(out_dir, *, quick=False, progress=False, scheduler=None):
    """The three panels' scenes (`comparisons.switch.fig4_scenes`, cached in ``out_dir/cache/CACHE``)."""
    from comparisons.switch import fig4_scenes

    return fig4_scenes(Path(out_dir) / "cache" / CACHE, quick=quick, progress=progress, scheduler=scheduler)


def scene_sets(out_dir, scene_dict, numerics, *, progress=False, scheduler=None):
    """{scene: {'flat'|'script'|'si': Dataset}} of ``scene_dict`` at ``numerics``, cached in ``out_dir/cache/CACHE``."""
    from comparisons.wrinkles import figure_runs

    todo = []
    for name, kw in scene_dict.items():
        xi, sc, q = kw["friction"], kw["critical_stress"], kw["uptake_rate"]
        todo += [(name, "flat", (xi, math.inf, "script", q))] + [(name, c, (xi, sc, c, q)) for c in CLOSURES]
    got = figure_runs(Path(out_dir) / "cache" / CACHE, [t[2] for t in todo], numerics, progress=progress,
                      scheduler=scheduler)
    out = {}
    for (name, kind, _), ds in zip(todo, got):
        out.setdefault(name, {})[kind] = ds
    return out


def refinement(out_dir, scene_dict, sets, numerics, *, closures=CLOSURES, progress=False, scheduler=None):
    """`comparisons.wrinkles.boundary_differences` of the wrinkled runs of ``scene_dict`` against nodes doubled and rtol / 10.

    Returns {(scene, closure, 'nodes'|'rtol'): dict} and the worst boundary difference (r/r_b).
    """
    from comparisons.wrinkles import boundary_differences, figure_runs, finer

    keys, todo = [], []
    for which in ("nodes", "rtol"):
        for name, kw in scene_dict.items():
            for c in closures:
                keys.append((name, c, which))
                todo.append((kw["friction"], kw["critical_stress"], c, kw["uptake_rate"]))
    fine = {}
    for which in ("nodes", "rtol"):
        sel = [i for i, k in enumerate(keys) if k[2] == which]
        got = figure_runs(Path(out_dir) / "cache" / CACHE, [todo[i] for i in sel], finer(numerics, which),
                          progress=progress, scheduler=scheduler)
        fine.update({keys[i]: ds for i, ds in zip(sel, got)})
    out = {k: boundary_differences(sets[k[0]][k[1]], ds) for k, ds in fine.items()}
    return out, max(d["boundaries"] for d in out.values())


def scene_numbers(sets, sc):
    """Key numbers of one scene: r_b at TIMES_H, onset (flat shortcut and each wrinkled run)."""
    from chemomech import Scales
    from comparisons.studies import onset_series
    from comparisons.wrinkles import onsets, place_name, run_onset

    s = Scales()
    taus = [float(s.from_h(h)) for h in TIMES_H]
    flat = sets["flat"]
    short = onsets(onset_series(flat), [sc])
    out = {"flat": {"r_b": [float(np.interp(t, flat.tau.values, flat.r_b.values)) for t in taus]},
           "onset_flat": {"tau": float(short["tau"][0]), "r_over_rb": float(short["r_over_rb"][0]),
                          "place": place_name(float(short["r_over_rb"][0])),
                          "pattern": "zigzag" if short["zigzag"][0] else "stripes"}}
    nan = float("nan")
    for c in CLOSURES:
        ds = sets[c]
        on = run_onset(ds) or dict(tau=nan, r_over_rb=nan, zigzag=False, zigzag_tau=nan, zigzag_r_over_rb=nan)
        out[c] = {"r_b": [float(np.interp(t, ds.tau.values, ds.r_b.values)) for t in taus],
                  "onset_tau": on["tau"], "onset_r_over_rb": on["r_over_rb"], "onset_place": place_name(on["r_over_rb"]),
                  "onset_pattern": "zigzag" if on["zigzag"] else "stripes", "zigzag_tau": on["zigzag_tau"],
                  "zigzag_r_over_rb": on["zigzag_r_over_rb"]}
    return out


def _plain(obj):
    """``obj`` as JSON-able Python objects (numpy scalars as Python numbers, floats exact)."""
    import json

    return json.loads(json.dumps(obj, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The panels' runs (``{scene}_{flat|script|si}``, Datasets, cached in ``out_dir/cache``) and "meta": a
    Dataset whose attrs hold, as JSON, the scenes (`scenes`), their numbers (`scene_numbers`), the refinement
    (`refinement`: a list of [scene, closure, which, differences]) and the numerics."""
    import json

    import xarray as xr

    from comparisons.wrinkles import FIGURE_NUMERICS

    out_dir = Path(out_dir)
    num = FIGURE_NUMERICS[bool(quick)]
    sd = scenes(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    sets = scene_sets(out_dir, sd, num, progress=progress, scheduler=scheduler)
    # quick: one sample run (C, script closure); full: every panel run
    ref, worst = refinement(out_dir, {"C": sd["C"]} if quick else sd, sets, num,
                            closures=("script",) if quick else CLOSURES, progress=progress, scheduler=scheduler)
    numbers = {name: scene_numbers(sets[name], sd[name]["critical_stress"]) for name in ORDER}
    out = {f"{name}_{kind}": ds for name in ORDER for kind, ds in sets[name].items()}
    out["meta"] = xr.Dataset(attrs={
        "scenes": json.dumps(_plain(sd)), "numbers": json.dumps(_plain(numbers)),
        "refinement": json.dumps(_plain([[*k, d] for k, d in ref.items()])), "worst": float(worst),
        "numerics": json.dumps(_plain(num)), "quick": int(quick)})
    return out


def _meta(data):
    import json

    m = data["meta"].attrs
    return (json.loads(m["scenes"]), json.loads(m["numbers"]), json.loads(m["refinement"]), m["worst"],
            json.loads(m["numerics"]))


def draw(data, fig=None):
    """The six kymographs (scenes C, D and the script's; rows: the two closures) on one (A~, S~) colour code."""
    from chemomech import Scales
    from comparisons import style
    from comparisons.figures._wrinkle_plot import draw_key
    from comparisons.wrinkles import run_onset

    s = Scales()
    sd = _meta(data)[0]
    quick = bool(data["meta"].attrs.get("quick"))
    r_max = max(float(s.to_mm(data[f"{n}_{c}"].r_b.max())) for n in ORDER for c in CLOSURES)
    r_edges = np.linspace(0.0, 1.02 * r_max, R_BINS + 1)
    amax = shared_amax([data[f"{n}_{c}"] for n in ORDER for c in CLOSURES])
    fig, axes = style.figure(fig, 2, 3, figsize=(20, 11.5), quick=quick)
    letters = {"C": "C", "D": "D", "script": "S"}
    for j, name in enumerate(ORDER):
        for i, c in enumerate(CLOSURES):
            ds = data[f"{name}_{c}"]
            how = f"\n{style.tex(sd[name]['short'])}" if i == 0 else ""
            draw_kymograph(axes[i, j], ds, r_edges, amax, onset=run_onset(ds), key=False,
                           title=f"{style.tex(sd[name]['label'])}{how}\n{CLOSURE_TEXT[c]}")
            style.panel_letter(axes[i, j], letters[name] + ("" if i == 0 else "'"))
    # one key for all six panels (one A~ scale), outside the data: right of the top-right panel
    draw_key(axes[0, -1], amax, bounds=(1.06, 0.25, 0.22, 0.5), fontsize=10)
    axes[0, 0].legend(loc="upper left", framealpha=0.9)
    fig.suptitle(r"Main Fig. 4C-D as the text reads (C soft agar, D stiff agar; $\sigma_\mathrm{c}$ of D by "
                 r"$\xi^{2/3}$) and the script's scene (S); colour = ($\tilde A$, $\tilde S$), grey: flat"
                 + ("   [quick]" if quick else ""), fontsize=11)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw Fig. 4C-D and the script's scene into ``out_dir/fig4.png``, data ``out_dir/fig4.nc``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    # the right margin holds the colour key
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(hspace=1.05, right=1.9))
    plt.close(fig)
    sd, numbers, ref_list, worst, num = _meta(data)
    ref = {tuple(k[:3]): k[3] for k in ref_list}
    write_atomic(_dataset(data, sd, num, worst, quick), out_dir / f"{NAME}.nc")
    _print_summary(sd, numbers, ref, worst, num, quick)
    order = list(ORDER)
    numbers["scenes"] = {n: dict(friction=sd[n]["friction"], critical_stress=sd[n]["critical_stress"],
                                 uptake_rate=sd[n]["uptake_rate"], how=sd[n]["how"]) for n in order}
    for n in order:                                  # each panel's numbers carry its (xi, sigma_c) too
        numbers[n].update(numbers["scenes"][n])
    numbers["refinement_worst"] = worst
    return numbers


def _dataset(data, sd, num, worst, quick):
    """``fig4.nc``: the kymographs binned on one radial grid, the radii and pattern boundaries."""
    import xarray as xr

    from chemomech import Scales
    from comparisons.wrinkles import kymograph, pattern_bounds

    s = Scales()
    sets = {n: {k: data[f"{n}_{k}"] for k in ("flat", *CLOSURES)} for n in ORDER}
    r_max = max(float(s.to_mm(sets[n][c].r_b.max())) for n in ORDER for c in CLOSURES)
    r_edges = np.linspace(0.0, 1.02 * r_max, R_BINS + 1)
    binned = {}
    for name in ORDER:
        for c in CLOSURES:
            ds = sets[name][c]
            A, S, _ = kymograph(ds, s.from_mm(r_edges))
            binned[(name, c)] = (A, S, ds.r_b.values, pattern_bounds(ds))

    order = list(ORDER)
    arr = lambda key: np.array([[binned[(sc, c)][key] for c in CLOSURES] for sc in order])
    bnd = lambda key: np.array([[binned[(sc, c)][3][key] for c in CLOSURES] for sc in order])
    tau = sets[order[0]]["script"].tau.values
    ds_out = xr.Dataset(
        {"amplitude": (("scene", "closure", "tau", "r"), arr(0).astype("float32"), {"long_name": "A~ binned (nan: outside)"}),
         "shape": (("scene", "closure", "tau", "r"), arr(1).astype("float32"), {"long_name": "S~ binned (nan: outside)"}),
         "r_b": (("scene", "closure", "tau"), arr(2), {"units": "R_b0 = 2 mm"}),
         "r_b_flat": (("scene", "tau"), np.array([sets[sc]["flat"].r_b.values for sc in order]),
                      {"units": "R_b0 = 2 mm", "long_name": "edge without wrinkling"}),
         **{k: (("scene", "closure", "tau"), bnd(k), {"units": "R_b0 = 2 mm"})
            for k in ("wrinkled_outer", "wrinkled_inner", "zigzag_outer")}},
        coords={"scene": order, "closure": list(CLOSURES), "tau": tau,
                "r": 0.5 * (s.from_mm(r_edges[1:]) + s.from_mm(r_edges[:-1])),
                "friction": ("scene", [sd[sc]["friction"] for sc in order]),
                "critical_stress": ("scene", [sd[sc]["critical_stress"] for sc in order]),
                "uptake_rate": ("scene", [sd[sc]["uptake_rate"] for sc in order])})
    ds_out.attrs.update(description="main Fig. 4C-D kymographs (C soft, D stiff) and the script's scene; "
                                    "dimensionless (R_b0 = 2 mm, tau_0 = 10 h)",
                        quick=int(quick), closures="script: the authors' published script; si: SI-derived",
                        how_chosen="; ".join(f"{n}: {sd[n]['how']}" for n in order),
                        numerics=str(num), refinement_worst_boundary_r_over_rb=worst)
    return ds_out



def _print_summary(sd, numbers, ref, worst, num, quick):
    """`make`'s printed lines."""
    from chemomech import Scales

    s = Scales()
    order = list(ORDER)
    print(f"{NAME}: main Fig. 4C-D as the paper's text reads, tau 0-6 (0-60 h), {num['nodes']} nodes, "
          f"rtol {num['rtol']:g}" + (" [quick]" if quick else ""))
    for name in order:
        n = numbers[name]
        print(f"  {sd[name]['label']}\n    chosen: {sd[name]['how']}")
        for kind in ("script", "si", "flat"):
            rb = n[kind]["r_b"]
            lab = {"script": "closure: authors' script", "si": "closure: SI-derived", "flat": "without wrinkling"}[kind]
            print(f"    r_b at 30/45/60 h = {rb[0]:.3f}/{rb[1]:.3f}/{rb[2]:.3f} R_b0"
                  f" = {s.to_mm(rb[0]):.2f}/{s.to_mm(rb[1]):.2f}/{s.to_mm(rb[2]):.2f} mm  ({lab})")
        o = n["onset_flat"]
        if not math.isfinite(o["tau"]):
            print("    no wrinkles by 60 h")
            continue
        print(f"    onset from the flat run: tau = {o['tau']:.3f} ({s.to_h(o['tau']):.1f} h) at r/r_b = "
              f"{o['r_over_rb']:.2f} ({o['place']}), first pattern {o['pattern']}")
        for c in CLOSURES:
            w = n[c]
            print(f"    {CLOSURE_TEXT[c]}: onset tau = {w['onset_tau']:.3f} ({s.to_h(w['onset_tau']):.1f} h) at "
                  f"r/r_b = {w['onset_r_over_rb']:.2f} ({w['onset_place']}), {w['onset_pattern']}; zigzag from "
                  f"tau = {w['zigzag_tau']:.3f} ({s.to_h(w['zigzag_tau']):.1f} h) at r/r_b = {w['zigzag_r_over_rb']:.2f}")
    print(f"  refinement ({'the C scene, script closure' if quick else 'each panel run'} against nodes {num['nodes']} -> {2 * num['nodes'] - 1} and rtol "
          f"{num['rtol']:g} -> {num['rtol'] / 10:g}): largest change of a pattern boundary (r/r_b), of r_b (rel.), "
          "of the onset time (tau), saves where a region appears in one run only")
    for (name, c, which), d in ref.items():
        print(f"    {name:6s} {c:6s} {which:5s}: boundaries {d['boundaries']:.2g}, r_b {d['r_b']:.2g}, "
              f"onset {d['onset_tau']:.2g}, presence {d['presence']}")
    print(f"  worst boundary change {worst:.3g} r_b (target <= 0.01)")
