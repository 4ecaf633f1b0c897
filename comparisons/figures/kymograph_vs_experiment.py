"""Model kymograph against the measured ones (0.7 % and 0.4 % agar): edge and pattern boundaries, sigma_c fitted to the 0.7 % onset.

Data: ``kymograph_agar0.7.csv`` and ``kymograph_agar0.4.csv`` of the paper's main Fig. 1B
(docs/model.md section 12; 0 means absent). Model: the Lagrangian solver with wrinkling,
closure of the authors' script, tau 0-6 (0-60 h).

*0.7 % agar.* xi = 20 (the friction fitted on 0.7 % agar, docs/model.md section 2), and
sigma_c fitted so that the first wrinkles appear when the first radial pattern does in the
data (the first non-zero ``radial_pattern_outer_radius_mm``, read from the file): a sigma_c
grid through the sweep runner (`comparisons.studies.wrinkled_run`) brackets the data's onset
time, Brent's method refines it on the run's interpolated onset time (each evaluation one
cached run of the sweep runner), and the flat-run shortcut (max_R |s0_tt| at the data's onset
time, docs/model.md section 9) checks it.

*0.4 % agar.* The Methods scale the friction with the substrate stiffness (eta/G_b
proportional to G_s/G_b, so xi ~ G_s) and sigma_c like G_s^(2/3). The paper gives no friction
for 0.4 % agar in docs/model.md; we use xi = 4, the paper's own soft-agar scene (main Fig. 4D,
docs/model.md section 9.4), and sigma_c = sigma_c,0.7 (4/20)^(2/3). As a cross-check only, a
power law through the measured scaled frictions eta v_b/G_b at 0.6 and 0.8 % agar
(``leading_angle.csv``) extrapolated to 0.4 % gives the ratio printed beside (it mixes in v_b).

A table of onset times and places (first wrinkles, first zigzag), model against data, is
printed and written to ``kymograph-vs-experiment.csv``; the curves to ``.nc``.

What the model does not reproduce (the run prints the numbers): on 0.7 % agar the data show
stripes first (from 16 h, outside the inoculation core) and the zigzag region only ~6 h later,
whereas a centre-first onset in the model is zigzag at once (the centre is isotropic); the
model has no inoculation core. On 0.4 % agar the data's first stripes appear at the rim at
32.5 h, whereas the model with xi = 4 and the xi^(2/3)-scaled sigma_c wrinkles at the centre
within ~10 h: the scaled sigma_c is far too low for that agar, and the data's "zigzag" column
on 0.4 % is the disordered central region present from t = 0, not a wrinkle onset.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

NAME = "kymograph-vs-experiment"
#: the figures whose cached runs this one reads: `figure all` makes it after them: the wrinkle scene runs (OUT/cache/wrinkle-scenes)
READS = ("fig4",)
XI_07 = 20.0
XI_04 = 4.0
AGARS = ("0.7", "0.4")


def read_kymograph_table(agar):
    """All columns of ``kymograph_agar{agar}.csv`` as a dict of arrays (mm, h; 0 = absent)."""
    from comparisons.analysis import fei2021_dir

    path = fei2021_dir() / f"kymograph_agar{agar}.csv"
    d = np.genfromtxt(path, delimiter=",", names=True)
    return {k: np.asarray(d[k], float) for k in d.dtype.names}


def data_onsets(tab):
    """First radial pattern and first zigzag in a measured kymograph: time (h), radii (mm) and r/r_b."""
    t, rb = tab["t_h"], tab["biofilm_radius_mm"]
    out = {}
    k = int(np.argmax(tab["radial_pattern_outer_radius_mm"] > 0))
    inner = tab["radial_pattern_inner_radius_mm"][k]
    outer = tab["radial_pattern_outer_radius_mm"][k]
    out["radial"] = dict(t_h=float(t[k]), inner_mm=float(inner), outer_mm=float(outer), r_b_mm=float(rb[k]),
                         r_over_rb=float(0.5 * (inner + outer) / rb[k]))
    z = tab["zigzag_pattern_outer_radius_mm"] > 0
    kz = int(np.argmax(z))
    out["zigzag"] = dict(t_h=float(t[kz]), outer_mm=float(tab["zigzag_pattern_outer_radius_mm"][kz]),
                         r_b_mm=float(rb[kz]), from_start=bool(kz == 0),
                         r_over_rb=float(0.5 * tab["zigzag_pattern_outer_radius_mm"][kz] / rb[kz]))
    return out


def friction_ratio_from_leading_angle():
    """xi(0.4 %)/xi(0.7 %) from a power law through eta v_b/G_b at 0.6 and 0.8 % agar (a rough cross-check)."""
    from comparisons.analysis import fei2021_dir

    d = np.genfromtxt(fei2021_dir() / "leading_angle.csv", delimiter=",", names=True)
    a, f = np.asarray(d["agar_percent"]), np.asarray(d["scaled_friction_mean"])
    i, j = int(np.argmin(abs(a - 0.6))), int(np.argmin(abs(a - 0.8)))
    p = math.log(f[j] / f[i]) / math.log(a[j] / a[i])
    return (0.4 / 0.7) ** p, p


def _onset_tau(sigma_c, cache, num, tau_end, closure="script"):
    """Interpolated onset time of one wrinkled run at xi = XI_07 (tau_end + 1 if none), through the sweep runner."""
    from comparisons.studies import wrinkled_run
    from comparisons.sweep import run_sweep
    from comparisons.wrinkles import run_onset

    ds = run_sweep(wrinkled_run, [dict(friction=XI_07, critical_stress=float(sigma_c), closure=closure,
                                       tau_end=float(tau_end), **num)], cache_dir=cache, progress=False)[0]
    on = run_onset(ds)
    return tau_end + 1.0 if on is None else on["tau"]


def fit_critical_stress(t_target_h, cache, *, quick=False, progress=False, scheduler=None):
    """sigma_c at xi = 20 whose first onset is at ``t_target_h``: sweep-runner grid, then Brent's method.

    Returns (sigma_c, info) with the grid, the evaluations and the flat-run shortcut's value.
    """
    from scipy.optimize import brentq

    from chemomech import Scales
    from comparisons.studies import flat_onset_series, wrinkled_run
    from comparisons.sweep import run_sweep
    from comparisons.wrinkles import NUMERICS, run_onset

    s = Scales()
    target = float(s.from_h(t_target_h))
    num = NUMERICS[bool(quick)]
    tau_end = round(target + 0.6, 2)            # the fit runs need to pass the onset only
    grid = np.geomspace(3.0, 12.0, 4 if quick else 7)
    runs = run_sweep(wrinkled_run, [dict(friction=XI_07, critical_stress=float(g), closure="script", tau_end=tau_end,
                                         **num) for g in grid], cache_dir=cache, scheduler=scheduler,
                     progress=progress, desc="sigma_c grid")
    onsets = [run_onset(d) for d in runs]
    taus = np.array([tau_end + 1.0 if on is None else on["tau"] for on in onsets])
    f = taus - target
    k = int(np.argmax(f > 0))
    if not (f[0] < 0 < f[-1]) or k == 0:
        raise RuntimeError(f"sigma_c grid {grid.round(2).tolist()} does not bracket the onset at {t_target_h} h "
                           f"(onsets tau = {taus.round(3).tolist()})")
    evals = []

    def g(sc):
        t = _onset_tau(sc, cache, num, tau_end)
        evals.append((float(sc), float(t)))
        return t - target

    sigma = brentq(g, grid[k - 1], grid[k], xtol=1e-3 if quick else 1e-5, rtol=1e-6)
    series = run_sweep(flat_onset_series, [dict(friction=XI_07, tau_end=tau_end, **num)], cache_dir=cache,
                       progress=False)[0]
    M = np.maximum.accumulate(series["hoop_max"])
    shortcut = float(np.interp(target, series["tau"], M))
    return float(sigma), dict(grid=grid.tolist(), grid_onset_tau=taus.tolist(), evaluations=evals,
                              shortcut=shortcut, target_tau=target)


def needed_critical_stress(friction, t_h, cache, *, quick=False):
    """The sigma_c whose first onset at ``friction`` is at ``t_h`` (flat-run shortcut), and the onset place there."""
    from chemomech import Scales
    from comparisons.studies import flat_onset_series
    from comparisons.sweep import run_sweep
    from comparisons.wrinkles import NUMERICS, onsets

    tau = float(Scales().from_h(t_h))
    sr = run_sweep(flat_onset_series, [dict(friction=float(friction), tau_end=6.0, **NUMERICS[bool(quick)])],
                   cache_dir=cache, progress=False)[0]
    sc = float(np.interp(tau, sr["tau"], np.maximum.accumulate(sr["hoop_max"])))
    o = onsets(sr, [sc])
    return dict(sigma_c=sc, r_over_rb=float(o["r_over_rb"][0]), zigzag=bool(o["zigzag"][0]))


def _model_rows(ds, data, s):
    """Onsets of one model run in the table's units."""
    from comparisons.wrinkles import place_name, run_onset

    on = run_onset(ds)
    if on is None:
        return dict(radial_h=float("nan"), radial_x=float("nan"), zigzag_h=float("nan"), zigzag_x=float("nan"))
    return dict(radial_h=float(s.to_h(on["tau"])), radial_x=on["r_over_rb"], radial_place=place_name(on["r_over_rb"]),
                radial_pattern="zigzag" if on["zigzag"] else "stripes",
                zigzag_h=float(s.to_h(on["zigzag_tau"])), zigzag_x=on["zigzag_r_over_rb"])


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The measured kymographs ("data_0.7", "data_0.4": Datasets of their columns), the model runs
    (``{agar}_{closure}``, cached in ``out_dir/cache``) and "analysis": a Dataset whose attrs hold, as JSON, the
    fitted and scaled sigma_c, the fit, the data onsets, the onset table and the leading-angle cross-check."""
    import json

    import xarray as xr

    from chemomech import Scales
    from comparisons.wrinkles import place_name, scaled_critical_stress, scene_runs

    out_dir = Path(out_dir)
    s = Scales()
    opts = dict(opts, scheduler=scheduler)
    tabs = {a: read_kymograph_table(a) for a in AGARS}
    dat = {a: data_onsets(tabs[a]) for a in AGARS}
    cache = out_dir / "cache" / ("kymo-fit-quick" if quick else "kymo-fit")
    sc07, fit = fit_critical_stress(dat["0.7"]["radial"]["t_h"], cache, quick=quick, progress=progress,
                                    scheduler=opts.get("scheduler"))
    sc04 = scaled_critical_stress(XI_04, reference=(XI_07, sc07))
    ratio, power = friction_ratio_from_leading_angle()
    scenes = {"0.7": (XI_07, sc07), "0.4": (XI_04, sc04)}
    need = needed_critical_stress(XI_04, dat["0.4"]["radial"]["t_h"], cache, quick=quick)
    todo = [(xi, sc, c) for a in AGARS for (xi, sc) in [scenes[a]] for c in ("script", "si")]
    got = scene_runs(out_dir / "cache" / "wrinkle-scenes", todo, quick=quick, progress=progress,
                     scheduler=opts.get("scheduler"))
    model = {(a, c): got[2 * i + j] for i, a in enumerate(AGARS) for j, c in enumerate(("script", "si"))}

    rows = []
    for a in AGARS:
        d = dat[a]
        for c in ("script", "si"):
            m = _model_rows(model[(a, c)], d, s)
            zz_data = "present from 0 h (disordered core)" if d["zigzag"]["from_start"] else f"{d['zigzag']['t_h']:.2f}"
            rows.append(dict(agar=a, closure=c, xi=scenes[a][0], sigma_c=scenes[a][1],
                             model_first_h=m["radial_h"], data_first_h=d["radial"]["t_h"],
                             model_first_r_over_rb=m["radial_x"], data_first_r_over_rb=d["radial"]["r_over_rb"],
                             model_first_place=m.get("radial_place", ""), data_first_place=place_name(d["radial"]["r_over_rb"]),
                             model_first_pattern=m.get("radial_pattern", ""), data_first_pattern="stripes",
                             model_zigzag_h=m["zigzag_h"], data_zigzag_h=zz_data))
    data = {f"data_{a}": xr.Dataset({k: ("row", v) for k, v in tabs[a].items()}) for a in AGARS}
    data.update({f"{a}_{c}": ds for (a, c), ds in model.items()})
    data["analysis"] = xr.Dataset(attrs={"numbers": json.dumps(_plain(dict(
        sc07=sc07, sc04=sc04, fit=fit, ratio=ratio, power=power, need=need, dat=dat, rows=rows))),
        "quick": int(quick)})
    return data


def _plain(obj):
    """``obj`` as JSON-able Python objects (numpy scalars as Python numbers, floats exact)."""
    import json

    return json.loads(json.dumps(obj, default=lambda o: o.item() if hasattr(o, "item") else str(o)))


def _numbers(data):
    import json

    n = json.loads(data["analysis"].attrs["numbers"])
    return n["sc07"], n["sc04"], n["fit"], n["ratio"], n["power"], n["need"], n["dat"], n["rows"]


def draw(data, fig=None):
    """The measured and modelled pattern boundaries at 0.7 and 0.4 % agar (A, B) and the onset table (C)."""
    from chemomech import Scales
    from comparisons import style
    from comparisons.figures._wrinkle_plot import CURVES
    from comparisons.wrinkles import pattern_bounds

    s = Scales()
    quick = bool(data["analysis"].attrs.get("quick"))
    sc07, sc04, fit, ratio, power, need, dat, rows = _numbers(data)
    scenes = {"0.7": (XI_07, sc07), "0.4": (XI_04, sc04)}
    tabs = {a: {k: data[f"data_{a}"][k].values for k in data[f"data_{a}"].data_vars} for a in AGARS}
    model = {(a, c): data[f"{a}_{c}"] for a in AGARS for c in ("script", "si")}
    fig, axes = style.figure(fig, 1, 3, figsize=(19, 6.6), quick=quick, gridspec_kw=dict(width_ratios=(1, 1, 0.9)))
    for ax, a in zip(axes, AGARS):
        tab = tabs[a]
        t = tab["t_h"]
        sel = t <= 60.0
        nz = lambda col: np.where(tab[col] > 0, tab[col], np.nan)[sel]
        ax.plot(t[sel], tab["biofilm_radius_mm"][sel], "o", color="k", ms=3, mfc="none", label="data: biofilm edge")
        ax.plot(t[sel], nz("radial_pattern_outer_radius_mm"), "s", color="tab:blue", ms=3, mfc="none",
                label="data: radial (stripe) region, outer")
        ax.plot(t[sel], nz("radial_pattern_inner_radius_mm"), "v", color="tab:cyan", ms=3, mfc="none",
                label="data: radial region, inner (core)")
        ax.plot(t[sel], nz("zigzag_pattern_outer_radius_mm"), "^", color="tab:red", ms=3, mfc="none",
                label="data: zigzag region, outer")
        ds = model[(a, "script")]
        th = s.to_h(ds.tau.values)
        b = pattern_bounds(ds)
        ax.plot(th, s.to_mm(ds.r_b.values), **{**CURVES["edge"], "label": "model: edge"})
        ax.plot(th, s.to_mm(b["wrinkled_outer"]), **{**CURVES["wrinkled_outer"], "color": "tab:blue",
                                                     "label": "model: stripe region, outer"})
        ax.plot(th, s.to_mm(np.where(b["wrinkled_inner"] > 0, b["wrinkled_inner"], np.nan)),
                **{**CURVES["wrinkled_inner"], "color": "tab:cyan", "label": "model: stripe region, inner"})
        ax.plot(th, s.to_mm(b["zigzag_outer"]), **{**CURVES["zigzag_outer"], "color": "tab:red",
                                                   "label": "model: zigzag region, outer"})
        xi, sc = scenes[a]
        how = ("fitted to the onset" if a == "0.7" else
               rf"$= \sigma_{{\mathrm{{c}},0.7}}\,({XI_04:g}/{XI_07:g})^{{2/3}}$")
        ax.set(xlabel=r"$t$ (h)", ylabel=r"$r$ (mm)", xlim=(0, 60), ylim=(0, None),
               title=rf"{a} % agar: $\xi$ = {xi:g}, $\sigma_\mathrm{{c}}$ = {sc:.2f} ({how})" "\nclosure: authors' script")
        ax.legend(fontsize=7, loc="upper left")
        style.panel_letter(ax, "AB"[AGARS.index(a)])

    ax = axes[2]
    ax.axis("off")
    lines = ["onset, model (authors' script | SI) vs data", ""]
    for a in AGARS:
        rs = [r for r in rows if r["agar"] == a]
        r0 = rs[0]
        lines += [f"{a} % agar (xi = {r0['xi']:g}, sigma_c = {r0['sigma_c']:.2f})",
                  f"  first wrinkles: model {rs[0]['model_first_h']:.1f} | {rs[1]['model_first_h']:.1f} h, "
                  f"data {r0['data_first_h']:.2f} h",
                  f"  where: model r/r_b = {r0['model_first_r_over_rb']:.2f} ({r0['model_first_place']}, "
                  f"{r0['model_first_pattern']}),",
                  f"         data r/r_b = {r0['data_first_r_over_rb']:.2f} ({r0['data_first_place']}, stripes)",
                  f"  first zigzag: model {rs[0]['model_zigzag_h']:.1f} | {rs[1]['model_zigzag_h']:.1f} h, "
                  f"data {r0['data_zigzag_h']}" + ("" if r0["data_zigzag_h"].startswith("present") else " h"), ""]
    lines += [f"sigma_c fit at xi = 20: {sc07:.3f} ({len(fit['evaluations'])} Brent steps);",
              f"flat-run shortcut: {fit['shortcut']:.3f}",
              f"0.4 %: xi = {XI_04:g} (main Fig. 4D scene); leading-angle",
              f"power law (p = {power:.2f}) would give xi = {XI_07 * ratio:.1f}"]
    lines += ["", f"xi = {XI_04:g} needs sigma_c = {need['sigma_c']:.2f} for a first",
              f"onset at {dat['0.4']['radial']['t_h']:.1f} h (there r/r_b = {need['r_over_rb']:.2f})"]
    ax.text(0.0, 1.0, style.tex("\n".join(lines)), va="top", fontsize=9, transform=ax.transAxes)
    style.panel_letter(ax, "C", x=0.02)
    fig.suptitle("Kymographs: model against experiment (the measured kymographs at 0.7 and 0.4 % agar)"
                 + ("   [quick]" if quick else ""), fontsize=11)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw the comparison into ``out_dir/kymograph-vs-experiment.png``; table ``.csv``, curves ``.nc``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    # quick: the text panel's lines run on to its right, into a wider right margin
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(right=1.0))
    plt.close(fig)
    sc07, sc04, fit, ratio, power, need, dat, rows = _numbers(data)
    _write_data(out_dir, data, rows, sc07, sc04, quick)
    misses = _misses(rows)
    edge = _edges(data, misses)
    _print_summary(rows, dat, fit, sc07, sc04, ratio, power, need, edge, misses, quick)
    return {"sigma_c_07": sc07, "sigma_c_04": sc04, "friction_07": XI_07, "friction_04": XI_04,
            "shortcut_sigma_c": fit["shortcut"], "fit": fit, "table": rows, "data": dat, "not_reproduced": misses,
            "leading_angle_friction_04": XI_07 * ratio, "needed_sigma_c_04": need,
            "edge_mm": {f"{a}/{h:g}h": v for (a, h), v in edge.items()}}


def _write_data(out_dir, data, rows, sc07, sc04, quick):
    """The table (``.csv``) and the model curves (``.nc``)."""
    import xarray as xr

    from chemomech.results import write_atomic
    from comparisons.wrinkles import pattern_bounds

    model = {(a, c): data[f"{a}_{c}"] for a in AGARS for c in ("script", "si")}
    curves = {}
    for a in AGARS:
        ds = model[(a, "script")]
        curves[a] = dict(tau=ds.tau.values, r_b=ds.r_b.values, **pattern_bounds(ds))
    keys = list(rows[0])
    with open(out_dir / f"{NAME}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    nc = xr.Dataset({f"{k}_{a.replace('.', '_')}": (("tau",), v, {"units": "R_b0 = 2 mm"})
                     for a in AGARS for k, v in curves[a].items() if k != "tau"},
                    coords={"tau": curves["0.7"]["tau"]})
    nc.attrs.update(description="model curves of kymograph-vs-experiment (closure: authors' script)",
                    sigma_c_07=sc07, sigma_c_04=sc04, friction_07=XI_07, friction_04=XI_04, quick=int(quick))
    write_atomic(nc, out_dir / f"{NAME}.nc")


def _misses(rows) -> list:
    """What the model does not reproduce in the table (the script closure's rows): onsets beyond 2 h,
    the place, the first pattern."""
    misses = []
    for r in rows:
        if r["closure"] != "script":
            continue
        if abs(r["model_first_h"] - r["data_first_h"]) > 2.0:
            misses.append(f"{r['agar']} %: first wrinkles at {r['model_first_h']:.1f} h, data {r['data_first_h']:.2f} h")
        if r["model_first_place"] != r["data_first_place"]:
            misses.append(f"{r['agar']} %: first wrinkles at the {r['model_first_place']}, data at the "
                          f"{r['data_first_place']}")
        if r["model_first_pattern"] != "stripes":
            misses.append(f"{r['agar']} %: the first pattern is {r['model_first_pattern']} (isotropic centre), "
                          "data: stripes first")
        if not r["data_zigzag_h"].startswith("present"):
            dz = float(r["data_zigzag_h"])
            if abs(r["model_zigzag_h"] - dz) > 2.0:
                misses.append(f"{r['agar']} %: zigzag from {r['model_zigzag_h']:.1f} h, data {dz:.2f} h "
                              f"(data: {dz - r['data_first_h']:.1f} h after the stripes)")
    return misses


def _edges(data, misses) -> dict:
    """Edge r_b (mm) model / data at 30 and 60 h; a difference beyond 10 % joins ``misses``."""
    from chemomech import Scales

    s = Scales()
    tabs = {a: {k: data[f"data_{a}"][k].values for k in data[f"data_{a}"].data_vars} for a in AGARS}
    model = {a: data[f"{a}_script"] for a in AGARS}
    edge = {}
    for a in AGARS:
        ds, tab = model[a], tabs[a]
        for h in (30.0, 60.0):
            rm = float(s.to_mm(np.interp(s.from_h(h), ds.tau.values, ds.r_b.values)))
            rd = float(np.interp(h, tab["t_h"], tab["biofilm_radius_mm"]))
            edge[(a, h)] = (rm, rd)
            if abs(rm / rd - 1) > 0.1:
                misses.append(f"{a} %: edge at {h:g} h {rm:.1f} mm, data {rd:.1f} mm")
    return edge


def _print_summary(rows, dat, fit, sc07, sc04, ratio, power, need, edge, misses, quick):
    """`make`'s printed lines."""
    from comparisons.wrinkles import place_name

    print(f"{NAME}: model (closure: authors' script) against kymograph_agar0.7.csv and kymograph_agar0.4.csv"
          + (" [quick]" if quick else ""))
    print(f"  data 0.7 %: first radial pattern {dat['0.7']['radial']['t_h']:.2f} h, first zigzag "
          f"{dat['0.7']['zigzag']['t_h']:.2f} h; 0.4 %: first radial pattern {dat['0.4']['radial']['t_h']:.2f} h "
          f"at r = {dat['0.4']['radial']['inner_mm']:.2f}-{dat['0.4']['radial']['outer_mm']:.2f} mm of "
          f"{dat['0.4']['radial']['r_b_mm']:.2f} mm")
    print(f"  sigma_c fitted at xi = {XI_07:g}: {sc07:.4f} (grid {np.round(fit['grid'], 2).tolist()}, "
          f"{len(fit['evaluations'])} Brent evaluations; flat-run shortcut {fit['shortcut']:.4f})")
    print(f"  0.4 %: xi = {XI_04:g} (the paper's soft-agar scene; Methods: xi ~ G_s, no number given), "
          f"sigma_c = {sc04:.4f} (xi^(2/3)); leading-angle cross-check: xi(0.4 %) ~ {XI_07 * ratio:.2f} "
          f"(power {power:.2f} in agar %)")
    print("  agar closure  first wrinkles: model h / data h, model r/r_b / data r/r_b  |  first zigzag: model h / data")
    for r in rows:
        print(f"  {r['agar']:4s} {r['closure']:6s}  {r['model_first_h']:6.2f} / {r['data_first_h']:6.2f}, "
              f"{r['model_first_r_over_rb']:.2f} ({r['model_first_place']}, {r['model_first_pattern']}) / "
              f"{r['data_first_r_over_rb']:.2f} ({r['data_first_place']})  |  {r['model_zigzag_h']:6.2f} / {r['data_zigzag_h']}")
    print("  edge r_b (mm) model / data: " + ", ".join(f"{a} % {h:g} h {v[0]:.2f} / {v[1]:.2f}"
                                                       for (a, h), v in edge.items()))
    print("  not reproduced: " + ("; ".join(misses) if misses else "nothing beyond 2 h, 10 % or the place"))
    print(f"  at xi = {XI_04:g} the first wrinkles would come at the 0.4 % onset time "
          f"({dat['0.4']['radial']['t_h']:.2f} h) with sigma_c = {need['sigma_c']:.2f} (flat-run shortcut), "
          f"at r/r_b = {need['r_over_rb']:.2f} ({place_name(need['r_over_rb'])}): "
          f"{need['sigma_c'] / sc04:.1f} times the xi^(2/3)-scaled value")
    print("  (the model has no inoculation core; the 0.4 % 'zigzag' column is the disordered core present from 0 h)")
