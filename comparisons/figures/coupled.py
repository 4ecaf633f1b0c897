"""The 3D agar under the frictional biofilm: reduced 2D nutrient against thick (C) and thin (B) agar, coupled both ways.

The paper checks its reduced 2D nutrient model against the full 3D agar only under a kinematic
biofilm (SI IIE, Figs. S2-S3). Here the frictional biofilm (Lagrangian solver, flat film) grows on
the FiPy agar block of `nutrient3d` coupled both ways (`comparisons.coupled`): the agar's surface
concentration under each material point sets its growth rate, the biofilm's footprint and density
1/J_e set the Monod flux out of the agar. Models (SI Table S1, `chemomech.AGAR_MODELS`): C thick
(H_s = 6 mm), B thin (H_s = 0.1 mm), each with the paper's printed J_0 and with J_0 calibrated so
that its kinematic r_b(t) matches the reduced model A (`comparisons.calibration`, as SI Fig. S3
does); the reduced model is the Lagrangian solver's own nutrient equation (Q_0 = 2).

Panels: (A-C) r_b(t) at xi = 4, 20, 36; (D-F) the growth rate k_g(r) and (G-I) the surface
concentration c(r) at 10, 30 and 50 h (xi = 20); (J) the hoop stress |sigma_tt| at the centre and
the edge over time (xi = 20); (K) |sigma_tt| edge minus centre at 30 h against xi, whose zero is
main Fig. 3F's crossing friction; (L) the first wrinkles of main Fig. 4C-D's scenes (C soft,
D stiff; `comparisons.switch.fig4_scenes`, sigma_c as fitted on the reduced model) from each
flat run's hoop pre-stress (the exact flat-run shortcut, `comparisons.wrinkles.onsets`).
Printed: every difference against the reduced model (r_b at 50 h, the crossing friction, the
onset time and place) and the answer to the issue's question.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

NAME = "coupled"
#: the figures whose cached runs this one reads: s3's J_0 calibration, fig4's scene series
READS = ("s3", "fig4")
#: `figure all`'s cost hint: about 50 coupled runs
COST = 2
TIMES_H = (10.0, 30.0, 50.0)
#: the time of main Fig. 3F's crossing
T_CROSS_H = 30.0
#: an onset whose centre and edge |s0_tt| differ by less than this fraction of their maximum is a near tie:
#: its place is not decided. Measured: thick agar at the calibrated J_0, xi 3.19 (the 4C scene), margin +0.052
#: at the figure's 101 nodes, +0.006 at 201 nodes with the macro step and the agar spacings halved (onset
#: 38.6 -> 38.7 h, a tie); the stiff scene's +0.17 kept the centre under the same refinement
TIE = 0.1
#: full and quick settings; quick: coarse agar, printed J_0 only
SETTINGS = {
    False: dict(frictions=(4.0, 20.0, 36.0), sweep=tuple(np.round(np.geomspace(2.0, 60.0, 9), 4)), nodes=101,
                tau_end=6.0, save_every=0.05, calibrated=True, agar={}),
    True: dict(frictions=(20.0,), sweep=(3.0, 8.0, 25.0), nodes=41, tau_end=5.0, save_every=0.1,
               calibrated=False, agar={"B": dict(dr=0.05, dz=0.025, agar_rtol=3e-3, macro_step=0.1),
                                       "C": dict(dr=0.2, dz=0.16, agar_rtol=1e-2, macro_step=0.1)}),
}
#: line style of each nutrient model
STYLE = {"reduced": dict(color="k", ls="-"), "C": dict(color="tab:blue", ls="-"), "B": dict(color="tab:red", ls="-"),
         "C cal": dict(color="tab:blue", ls="--"), "B cal": dict(color="tab:red", ls="--")}
LABEL = {"reduced": "reduced 2D (model A)", "C": r"thick agar C, printed $J_0$", "B": r"thin agar B, printed $J_0$",
         "C cal": r"thick agar C, calibrated $J_0$", "B cal": r"thin agar B, calibrated $J_0$"}


def variants(out_dir, quick, progress=False):
    """{name: (agar, J_0 or None)}: the reduced model and each agar at the printed (and calibrated) J_0."""
    from comparisons.calibration import calibrate_uptake, model_a_available, model_a_run

    out = {"reduced": ("reduced", None), "C": ("C", None), "B": ("B", None)}
    if SETTINGS[bool(quick)]["calibrated"] and model_a_available():
        target = model_a_run(out_dir, quick=quick)
        for m in ("C", "B"):
            out[f"{m} cal"] = (m, float(calibrate_uptake(out_dir, m, target, quick=quick, progress=progress)[0]))
    return out


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The runs (sweeps cached in ``out_dir/cache/coupled``) as Datasets: "runs" (r_b, the hoop stresses and
    c at the centre over (model, xi, tau)), "profiles" (c and k_g over (model, time, node) at xi = 20),
    "cross" (the 30 h hoop stresses over (model, xi)) and "meta" (variants, scenes, settings; JSON attrs)."""
    from chemomech import Scales
    from comparisons.studies.coupled import coupled_point
    from comparisons.studies.families import FIGURE_CACHE
    from comparisons.sweep import run_sweep
    from comparisons.switch import fig4_scenes

    out_dir = Path(out_dir)
    st = SETTINGS[bool(quick)]
    sc = Scales()
    var = variants(out_dir, quick, progress)
    scenes = {k: v for k, v in fig4_scenes(out_dir / "cache" / FIGURE_CACHE, quick=quick, progress=progress,
                                           scheduler=scheduler).items() if k in ("C", "D")}
    frictions = sorted(set(st["frictions"]) | {float(s["friction"]) for s in scenes.values()})
    times = [float(sc.from_h(h)) for h in TIMES_H]
    base = dict(tau_end=st["tau_end"], save_every=st["save_every"], nodes=st["nodes"])

    def task(name, xi, **kw):
        agar, J = var[name]
        return dict(base, friction=float(xi), agar=agar, surface_uptake=J, **st["agar"].get(agar, {}), **kw)

    main = [(n, xi) for n in var for xi in frictions]
    cross = [(n, xi) for n in var for xi in st["sweep"]]
    t30 = float(sc.from_h(T_CROSS_H))
    todo = ([task(n, xi, times=times if xi == 20.0 else ()) for n, xi in main]
            + [task(n, xi, tau_end=t30, save_every=t30 / 10) for n, xi in cross])
    res = run_sweep(coupled_point, todo, cache_dir=out_dir / "cache" / "coupled", scheduler=scheduler,
                    progress=progress, desc="coupled runs")
    got_main, got_cross = res[:len(main)], res[len(main):]
    return _datasets(var, scenes, frictions, main, got_main, cross, got_cross, st, quick)


def _datasets(var, scenes, frictions, main, got_main, cross, got_cross, st, quick):
    """`compute`'s Datasets from the sweep's results."""
    import xarray as xr

    names = list(var)
    tau = np.asarray(got_main[0]["series"]["tau"])
    by = {(n, xi): g for (n, xi), g in zip(main, got_main)}
    arr = lambda f: np.array([[f(by[(n, xi)]) for xi in frictions] for n in names])
    runs = xr.Dataset(
        {"r_b": (("model", "xi", "tau"), arr(lambda g: g["series"]["r_b"]), {"units": "R_b0 = 2 mm"}),
         "hoop_centre": (("model", "xi", "tau"), arr(lambda g: g["series"]["hoop_centre"]),
                         {"long_name": "|sigma_tt| at the centre", "units": "G_b = 1 kPa"}),
         "hoop_edge": (("model", "xi", "tau"), arr(lambda g: g["series"]["hoop_edge"]),
                       {"long_name": "|sigma_tt| at the edge", "units": "G_b = 1 kPa"}),
         "hoop_max": (("model", "xi", "tau"), arr(lambda g: g["series"]["hoop_max"]), {"units": "G_b = 1 kPa"}),
         "hoop_max_x": (("model", "xi", "tau"), arr(lambda g: g["series"]["hoop_max_x"]),
                        {"long_name": "r/r_b of the largest |s0_tt|"}),
         "zigzag_level": (("model", "xi", "tau"), arr(lambda g: g["series"]["zigzag_level"]), {"units": "G_b"}),
         "c_centre": (("model", "xi", "tau"), arr(lambda g: g["c_centre"]), {"long_name": "c at the centre, z = 0"}),
         "wall": (("model", "xi"), arr(lambda g: g["wall"]), {"units": "s"})},
        coords={"model": names, "xi": frictions, "tau": tau,
                "surface_uptake": ("model", [np.nan if var[n][1] is None else var[n][1] for n in names])})
    prof = [by[(n, 20.0)]["profiles"] for n in names]
    keys = list(prof[0])
    nodes = len(prof[0][keys[0]]["r"])
    profiles = xr.Dataset(
        {k: (("model", "time", "node"), np.array([[p[t][k] for t in keys] for p in prof]))
         for k in ("r", "c", "k_g")},
        coords={"model": names, "time": [p["tau"] for p in prof[0].values()], "node": np.arange(nodes)})
    cb = {(n, xi): g for (n, xi), g in zip(cross, got_cross)}
    sweep = list(st["sweep"])
    crossd = xr.Dataset(
        {"hoop_edge": (("model", "xi"), np.array([[cb[(n, x)]["series"]["hoop_edge"][-1] for x in sweep] for n in names])),
         "hoop_centre": (("model", "xi"),
                         np.array([[cb[(n, x)]["series"]["hoop_centre"][-1] for x in sweep] for n in names]))},
        coords={"model": names, "xi": sweep})
    meta = xr.Dataset(attrs={"variants": json.dumps(var), "scenes": json.dumps(
        {k: dict(friction=float(v["friction"]), critical_stress=float(v["critical_stress"])) for k, v in scenes.items()}),
        "quick": int(quick), "settings": json.dumps({k: v for k, v in st.items() if k != "agar"})})
    return {"runs": runs, "profiles": profiles, "cross": crossd, "meta": meta}


def numbers(data) -> dict:
    """What the figure states: r_b at 50 h, the crossing friction at 30 h, each scene's first wrinkles, per model,
    and each difference against the reduced model."""
    from chemomech import Scales
    from comparisons.analysis import edge_centre_crossing
    from comparisons.wrinkles import onsets, place_name

    sc = Scales()
    runs, cr = data["runs"], data["cross"]
    scenes = json.loads(data["meta"].attrs["scenes"])
    t50 = float(sc.from_h(50.0))
    out = {}
    for n in runs.model.values:
        m = runs.sel(model=n)
        o = {"r_b_50h_mm": {f"{xi:g}": float(sc.to_mm(m.r_b.sel(xi=xi).interp(tau=t50))) for xi in runs.xi.values},
             "crossing_xi": edge_centre_crossing(cr.xi.values, cr.hoop_edge.sel(model=n).values,
                                                 cr.hoop_centre.sel(model=n).values),
             "onsets": {}}
        d = cr.hoop_edge.sel(model=n).values - cr.hoop_centre.sel(model=n).values
        o["larger_throughout"] = "edge" if np.all(d > 0) else "centre" if np.all(d < 0) else None
        for s, kw in scenes.items():
            r = m.sel(xi=kw["friction"])
            series = dict(tau=runs.tau.values, hoop_max=r.hoop_max.values, hoop_max_x=r.hoop_max_x.values,
                          zigzag_level=r.zigzag_level.values)
            on = onsets(series, [kw["critical_stress"]])
            t, k = float(on["tau"][0]), int(on["index"][0])
            # how clearly the place is decided: (centre - edge) / max of |s0_tt| at the onset's save
            margin = (float((r.hoop_centre[k] - r.hoop_edge[k]) / r.hoop_max[k]) if k >= 0 else float("nan"))
            o["onsets"][s] = dict(t_h=float(sc.to_h(t)) if math.isfinite(t) else float("nan"),
                                  r_over_rb=float(on["r_over_rb"][0]), zigzag=bool(on["zigzag"][0]),
                                  place=place_name(float(on["r_over_rb"][0])) if math.isfinite(t) else "none",
                                  margin=margin, tie=bool(abs(margin) < TIE))
        out[str(n)] = o
    ref = out["reduced"]
    for n, o in out.items():
        o["differences"] = {
            "r_b_50h_rel": {xi: v / ref["r_b_50h_mm"][xi] - 1 for xi, v in o["r_b_50h_mm"].items()},
            "crossing_xi_rel": (o["crossing_xi"] / ref["crossing_xi"] - 1
                                if o["crossing_xi"] and ref["crossing_xi"] else float("nan")),
            "onset_h": {s: v["t_h"] - ref["onsets"][s]["t_h"] for s, v in o["onsets"].items()},
            "onset_place": {s: v["r_over_rb"] - ref["onsets"][s]["r_over_rb"] for s, v in o["onsets"].items()}}
    return out


def draw(data, fig=None):
    """Panels A-L (module docstring) from `compute`'s Datasets."""
    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    quick = bool(data["meta"].attrs["quick"])
    runs, prof, cr = data["runs"], data["profiles"], data["cross"]
    fig, axes = style.figure(fig, 4, 3, figsize=(16, 18), quick=quick)
    models = list(runs.model.values)
    t_h = sc.to_h(runs.tau.values)
    shown = list(runs.xi.values)[-3:]           # full: 4, 20, 36; quick: the 4C scene's and 20
    for ax in axes[0, len(shown):]:
        ax.set_visible(False)
    for j, xi in enumerate(shown):
        ax = axes[0, j]
        for n in models:
            ax.plot(t_h, sc.to_mm(runs.r_b.sel(model=n, xi=xi).values), label=LABEL[n], **STYLE[n])
        ax.set(xlabel=r"$t$ (h)", ylabel=r"$r_\mathrm{b}$ (mm)", title=rf"$\xi$ = {xi:.3g}")
        if j == 0:
            ax.legend(fontsize=7, loc="upper left")
    for j in range(prof.sizes["time"]):
        h = float(sc.to_h(prof.time.values[j]))
        for row, key, lab in ((1, "k_g", r"growth rate $k_\mathrm{g}$ (1/h)"), (2, "c", r"surface nutrient $\tilde c$")):
            ax = axes[row, j]
            for n in models:
                p = prof.sel(model=n).isel(time=j)
                y = p[key].values / (sc.time_h if key == "k_g" else 1.0)
                ax.plot(sc.to_mm(p.r.values), y, **STYLE[n])
            ax.set(xlabel=r"$r$ (mm)", ylabel=lab, title=rf"$t$ = {h:.0f} h, $\xi$ = 20")
    ax = axes[3, 0]
    for n in models:
        m = runs.sel(model=n, xi=20.0)
        ax.plot(t_h, sc.to_kPa(m.hoop_centre.values), lw=1.0, **STYLE[n])
        ax.plot(t_h, sc.to_kPa(m.hoop_edge.values), lw=2.0, alpha=0.5, **STYLE[n])
    ax.set(xlabel=r"$t$ (h)", ylabel=r"$|\sigma_{\theta\theta}|$ (kPa)",
           title=r"centre (thin) and edge (thick), $\xi$ = 20")
    ax = axes[3, 1]
    for n in models:
        d = cr.sel(model=n)
        ax.semilogx(cr.xi.values, sc.to_kPa(d.hoop_edge.values - d.hoop_centre.values), marker="o", ms=3, **STYLE[n])
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xticks(cr.xi.values, [f"{x:.3g}" for x in cr.xi.values], minor=False)
    ax.minorticks_off()
    ax.set(xlabel=r"friction $\xi$", ylabel=r"$|\sigma_{\theta\theta}|$ edge $-$ centre (kPa)",
           title=rf"$t$ = {T_CROSS_H:g} h: the Fig. 3F crossing is the zero")
    ax = axes[3, 2]
    nums = numbers(data)
    for n in models:
        for s, mk in (("C", "o"), ("D", "s")):
            o = nums[n]["onsets"][s]
            if math.isfinite(o["t_h"]):
                ax.plot(o["r_over_rb"], o["t_h"], marker=mk, ls="none", ms=9, mfc="none" if "cal" in n else None,
                        color=STYLE[n]["color"])
    ax.plot([], [], "ko", mfc="none", label="Fig. 4C scene (soft)")
    ax.plot([], [], "ks", mfc="none", label="Fig. 4D scene (stiff)")
    ax.axvline(0.5, color="0.6", lw=0.8)
    ax.set(xlim=(-0.03, 1.05), xlabel=r"place of the first wrinkles $r/r_\mathrm{b}$", ylabel=r"onset $t$ (h)",
           title="first wrinkles (hollow: calibrated)")
    ax.legend(fontsize=7)
    for ax, letter in zip(axes.flat, "ABCDEFGHIJKL"):     # the docstring's letters, a hidden panel's skipped
        if ax.get_visible():
            style.panel_letter(ax, letter)
    fig.suptitle("The frictional biofilm on the 3D agar block (coupled) against the reduced 2D nutrient model"
                 + ("   [quick]" if quick else ""), fontsize=12)
    if quick:
        fig.subplots_adjust(left=0.07, right=0.98, bottom=0.04, top=0.94, hspace=0.45, wspace=0.3)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw ``out_dir/coupled.png``, write ``coupled.nc``; print and return the numbers (`numbers`)."""
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=80 if quick else 110, quick=quick)
    plt.close(fig)
    nums = numbers(data)
    cr = data["cross"].rename(xi="xi_cross", hoop_edge="hoop_edge_30h", hoop_centre="hoop_centre_30h")
    prof = data["profiles"].rename(r="profile_r", c="profile_c", k_g="profile_k_g")
    out = xr.merge([data["runs"], cr, prof])
    out.attrs.update(data["meta"].attrs, numbers=json.dumps(nums),
                     description="frictional biofilm on the reduced 2D nutrient and on the 3D agar (coupled); "
                                 "dimensionless (R_b0 = 2 mm, tau_0 = 10 h, G_b = 1 kPa)")
    write_atomic(out, out_dir / f"{NAME}.nc")
    _print_summary(nums, data, quick)
    return nums


def _print_summary(nums, data, quick):
    """`make`'s printed lines: each model's numbers and its difference against the reduced model."""
    var = json.loads(data["meta"].attrs["variants"])
    scenes = json.loads(data["meta"].attrs["scenes"])
    print(f"{NAME}: the frictional biofilm on the reduced 2D nutrient and on the 3D agar, coupled both ways"
          + (" [quick: coarse agar, printed J_0 only]" if quick else ""))
    print("  scenes of the first wrinkles: " + "; ".join(
        f"Fig. 4{k}: xi = {v['friction']:.3g}, sigma_c = {v['critical_stress']:.3g}" for k, v in scenes.items()))
    ref = nums["reduced"]
    for n, o in nums.items():
        agar, J = var[n]
        d = o["differences"]
        head = f"  {n:8s}" + (f" (J_0 = {J:.4g})" if J is not None else "")
        print(head + ": r_b(50 h) = " + ", ".join(
            f"xi {xi}: {v:.2f} mm" + ("" if n == "reduced" else f" ({100 * d['r_b_50h_rel'][xi]:+.1f} %)")
            for xi, v in o["r_b_50h_mm"].items()))
        cx = o["crossing_xi"]
        xs = data["cross"].xi.values
        none = (f"none in xi {xs[0]:.3g}-{xs[-1]:.3g}: the {o['larger_throughout']}'s |sigma_tt| is the larger "
                "throughout" if o["larger_throughout"] else "none in the sweep")
        print("           crossing friction at 30 h: " + (none if cx is None else f"xi = {cx:.3g}")
              + ("" if n == "reduced" or cx is None or ref["crossing_xi"] is None
                 else f" ({100 * d['crossing_xi_rel']:+.0f} %)"))
        for s, v in o["onsets"].items():
            extra = "" if n == "reduced" else (f" ({d['onset_h'][s]:+.1f} h, r/r_b {d['onset_place'][s]:+.2f})")
            tie = (f"; (centre - edge)/max |s0_tt| = {v['margin']:+.3f}" + (": a near tie, place undecided" if v["tie"]
                                                                           else "")) if math.isfinite(v["t_h"]) else ""
            print(f"           Fig. 4{s} scene: " + (f"first wrinkles at {v['t_h']:.1f} h, r/r_b = {v['r_over_rb']:.2f} "
                                                     f"({v['place']}, {'zigzag' if v['zigzag'] else 'stripes'})"
                                                     if math.isfinite(v["t_h"]) else "no wrinkles") + extra + tie)
    moved = [f"{n}: crossing {100 * o['differences']['crossing_xi_rel']:+.0f} %" for n, o in nums.items()
             if n != "reduced" and math.isfinite(o["differences"]["crossing_xi_rel"])]
    places = [f"{n} {s}: {ref['onsets'][s]['place']} -> {v['place']}" + (" (near tie)" if v["tie"] else "")
              for n, o in nums.items() if n != "reduced"
              for s, v in o["onsets"].items() if v["place"] != ref["onsets"][s]["place"]]
    print("  answer: the 3D agar moves the crossing friction by " + ("; ".join(moved) or "nothing measurable")
          + "; the onset place changes side in: " + ("; ".join(places) or "none"))
