"""The morphology switch with agar concentration: where soft agar starts at the rim and stiff at the centre (sigma_c = k xi^(2/3)), the paper's recipe run literally, and Fig. 4C-D redrawn inside the window.

Computation in `comparisons.switch` (docs/model.md section 9); frictions from the data: 0.7 %
agar xi = 20 (the paper, Q_0 = 2) or 7.7 (this project's velocity refit, Q_0 = 4.2); 0.4 % agar
xi(0.7) x 0.159 (leading-angle data, eta v_b) or x 0.086 (divided by the edge-speed ratio), and a
sweep of the ratio 0.03-0.8 around them. Panels: (A) the place r/r_b of the first wrinkles over
(xi, k) for each family, contours r/r_b = 1/2 and 0.8, hatched where the first pattern is zigzag;
(A') the windows: the k where the soft xi_s starts at the rim (r/r_b >= 1/2, light) or near the
edge (>= 0.8, dark) while the stiff xi_h starts at the centre; (B) the literal recipe (sigma_c
of the soft agar fitted to the 0.4 % onset, 32.5 h; the stiff one by xi^(2/3)) and, hollow, each
agar's sigma_c fitted to its own onset, against the data (stars); (C) Fig. 4C-D at the chosen
pair inside a window, both closures. Printed: the frictions and how they were chosen, every
window, the literal recipe against the data, what would reproduce the data (the exponent m of
sigma_c ~ xi^m), the refinement of the windows and of the (C) runs, and the verdict.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

NAME = "switch"
#: the figures whose cached runs this one reads: `figure all` makes it after them: fig4's flat and wrinkled runs (OUT/cache/wrinkle-figures)
READS = ("fig4",)
FAMILY_TEXT = {"paper": "0.7 % agar xi = 20 (paper), Q_0 = 2", "fit": "0.7 % agar xi = 7.7 (velocity refit), Q_0 = 4.2"}
K_MAP = 121


def _fmt(w):
    return "none" if w is None else f"{w[0]:.4g}-{w[1]:.4g}"


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The study (`comparisons.switch.study`, cached in ``out_dir/cache``) as the figure's Datasets.

    "map": the first wrinkles over (friction, k) (what ``switch.nc`` holds); "kym_{closure}_{side}": the chosen
    pair's wrinkled runs; "panels": a Dataset whose attrs hold what panels A'-B draw (JSON) and "report": one
    holding the printed summary (``printed``) and the returned numbers (``summary``, kept in memory only).
    """
    import xarray as xr

    from comparisons import switch as sw
    from comparisons.studies.families import FIGURE_CACHE as CACHE

    out_dir = Path(out_dir)
    opts = dict(opts, scheduler=scheduler)
    sch = opts.get("scheduler")
    cache = out_dir / "cache" / CACHE
    ratios = (0.05, 0.3) if quick else sw.RATIOS
    st = sw.study(cache, quick=quick, progress=progress, scheduler=sch, ratios=ratios)
    fr = st["frictions"]
    table = sw.window_table(st)
    wref, place_change = sw.window_refinement(cache, st, quick=quick, progress=progress, scheduler=sch)
    pair = sw.chosen_pair(st)
    kym, check, cref, sc = _pair_runs(cache, st, pair, quick=quick, progress=progress, scheduler=sch)

    fam0 = "paper"
    lit0 = st["literal"][(fam0, float(fr[fam0]["soft"]))]
    est_keys = [key for key in st["windows"] if key[2] == "rim" and key[1] in fr[key[0]]["estimates"].values()]
    verdict = sw.verdict(lit0, [st["windows"][key] for key in est_keys], [st["lag"][key] for key in est_keys])
    ds_out, literal, data_out, would = _map_dataset(st, table, verdict, quick)
    text = _printed(st, table, wref, place_change, pair, check, cref, literal, would, verdict, ratios, quick)
    summary = _summary(st, table, wref, place_change, pair, check, cref, literal, data_out, would, verdict, fam0)
    panels = _panels(st, pair, sc, verdict, quick)
    out = {"map": ds_out, "panels": xr.Dataset(attrs={"json": json.dumps(panels)}),
           "report": xr.Dataset(attrs={"printed": text, "summary": summary})}
    for c in kym:
        for side, ds in kym[c].items():
            out[f"kym_{c}_{side}"] = ds
    return out


def _pair_runs(cache, st, pair, *, quick, progress, scheduler):
    """Panel C's runs: the chosen pair's wrinkled runs, both closures, their check against the flat
    shortcut and their refinement (script closure); empty when no pair has a window."""
    from comparisons import switch as sw
    from comparisons.wrinkles import boundary_differences, figure_runs, finer

    num, sch = st["numerics"], scheduler
    sc = {}
    kym, check, cref = {}, {}, {}
    if pair is not None:
        sc = {side: float(sw.critical_stress(pair["k"], pair[side])) for side in ("soft", "hard")}
        todo = [(pair[side], sc[side], c, pair["uptake_rate"]) for c in ("script", "si") for side in ("soft", "hard")]
        got = figure_runs(cache, todo, num, progress=progress, scheduler=sch)
        kym = {"script": {"soft": got[0], "hard": got[1]}, "si": {"soft": got[2], "hard": got[3]}}
        check = sw.closure_check(kym, st, pair)
        sides = ("soft",) if quick else ("soft", "hard")     # quick: the code path only
        for which in ("nodes", "rtol"):
            fine = figure_runs(cache, todo[:len(sides)], finer(num, which), progress=progress, scheduler=sch)
            for side, ds in zip(sides, fine):
                cref[(side, which)] = boundary_differences(kym["script"][side], ds)
    return kym, check, cref, sc


def _map_dataset(st, table, verdict, quick):
    """The first wrinkles over (friction, k) as ``switch.nc``'s Dataset, with the literal recipe, the data
    and what would reproduce it (also returned, for the printed summary)."""
    import xarray as xr

    from chemomech import Scales
    from comparisons import switch as sw

    s = Scales()
    fr, data, num = st["frictions"], st["data"], st["numerics"]
    ks = np.geomspace(*sw.K_RANGE, 41 if quick else K_MAP)
    maps = {}
    for fam in ("paper", "fit"):
        xis = np.array([fr[fam]["hard"]] + list(fr[fam]["soft_sweep"]))
        xis = np.unique(xis)
        X = np.full((xis.size, ks.size), np.nan)
        Z = np.zeros_like(X)
        T = np.full_like(X, np.nan)
        for i, xi in enumerate(xis):
            o = sw.place(st["series"][(fam, float(xi))], xi, ks)
            X[i], Z[i], T[i] = o["r_over_rb"], o["zigzag"], o["tau"]
        maps[fam] = (xis, X, Z, T)

    rows = [(fam, float(xi)) for fam in ("paper", "fit") for xi in maps[fam][0]]
    X = np.array([maps[fam][1][list(maps[fam][0]).index(xi)] for fam, xi in rows])
    Z = np.array([maps[fam][2][list(maps[fam][0]).index(xi)] for fam, xi in rows])
    T = np.array([maps[fam][3][list(maps[fam][0]).index(xi)] for fam, xi in rows])
    ds_out = xr.Dataset(
        {"r_over_rb": (("point", "k"), X, {"long_name": "place of the first wrinkles r/r_b (nan: none by 60 h)"}),
         "zigzag": (("point", "k"), Z.astype("int8"), {"long_name": "first pattern zigzag (1) or stripes (0)"}),
         "onset_tau": (("point", "k"), T, {"units": "tau_0 = 10 h"})},
        coords={"k": ("k", ks, {"long_name": "sigma_c / xi^(2/3)"}), "family": ("point", [r[0] for r in rows]),
                "friction": ("point", [r[1] for r in rows]),
                "uptake_rate": ("point", [fr[r[0]]["uptake_rate"] for r in rows])})
    literal = {fam: {side: dict(friction=L[side]["friction"], sigma_c=L[side]["sigma_c"], k=L[side]["k"],
                                onset_h=float(s.to_h(L[side]["tau"])), r_over_rb=L[side]["r_over_rb"],
                                place=L[side]["place"], pattern="zigzag" if L[side]["zigzag"] else "stripes")
                     for side in ("soft", "hard")}
               for fam in ("paper", "fit") for L in [st["literal"][(fam, float(fr[fam]["soft"]))]]}
    data_out = {a: dict(onset_h=data[a]["t_h"], r_over_rb=data[a]["r_over_rb"]) for a in data}
    would = {fam: {"m": W["m"], "m_same_time": W["m_same_time"],
                   **{side: dict(sigma_c=W[side]["sigma_c"], onset_h=float(s.to_h(W[side]["tau"])),
                                 r_over_rb=W[side]["r_over_rb"]) for side in ("soft", "hard")}}
             for fam in ("paper", "fit") for W in [st["what_would"][(fam, float(fr[fam]["soft"]))]]}
    ds_out.attrs.update(description="first wrinkles over (friction, k), sigma_c = k xi^(2/3); dimensionless",
                        quick=int(quick), numerics=str(num), windows=json.dumps(table["script"]),
                        literal=json.dumps(literal), data=json.dumps(data_out), verdict=" : ".join(verdict))
    return ds_out, literal, data_out, would


def _printed(st, table, wref, place_change, pair, check, cref, literal, would, verdict, ratios, quick) -> str:
    """The figure's printed summary (see the module docstring)."""
    import contextlib
    import io

    from chemomech import Scales
    from comparisons import switch as sw
    from comparisons.wrinkles import EDGE_FROM

    s = Scales()
    fr, data, num, r_ = st["frictions"], st["data"], st["numerics"], st["ratios"]
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        print(f"{NAME}: the morphology switch, sigma_c = k xi^(2/3), flat runs at {num['nodes']} nodes, rtol {num['rtol']:g}"
              + (" [quick]" if quick else ""))
        print(f"  data: first radial pattern 0.4 % at {data['0.4']['t_h']:g} h, r/r_b {data['0.4']['r_over_rb']:.2f}; "
              f"0.7 % at {data['0.7']['t_h']:g} h, r/r_b {data['0.7']['r_over_rb']:.2f} (middle of the radial region)")
        print(f"  0.4 % friction: xi(0.7) x {r_['leading_angle']:.4f} (eta v_b, power law agar^{r_['power']:.2f} through "
              f"the leading-angle data at 0.6, 0.8 %; the choice) or x {r_['leading_angle_per_speed']:.4f} (divided by the "
              f"kymographs' edge-speed ratio {r_['speed_ratio']:.3f}, 14-38 h); swept ratios {', '.join(f'{x:g}' for x in ratios)}")
        print("  windows (k_min-k_max; soft rim-first r/r_b >= 1/2 | near the edge >= 0.8, stiff centre-first r/r_b < 1/2; "
              "the same for both closures: the first wrinkles precede the closure); [largest onset lag soft - stiff in h]")
        for fam, f in fr.items():
            for xi_s in f["soft_sweep"]:
                name = sw.pair_name(fam, xi_s, f["hard"], f["uptake_rate"])
                w = table["script"][name]
                lags = [st["lag"][(fam, float(xi_s), c)] for c in ("rim", "edge")]
                txt = ["" if not math.isfinite(g) else f" [{g * 10:5.1f} h at k {kk:.3g}]" for g, kk in lags]
                print(f"    {name:45s}: {_fmt(w['rim']):>15s}{txt[0]} | {_fmt(w['edge'])}{txt[1]}")
        both = [f"{fam} {xi / fr[fam]['hard']:.3g} (xi_s {xi:.3g}): {g * 10:.1f} h at k {kk:.3g}"
                for (fam, xi, c), (g, kk) in st["lag"].items() if c == "edge" and math.isfinite(g) and g > 0]
        print(f"  near-the-edge window and the soft agar later (the data's order) at ratios: {'; '.join(both) or 'none'}")
        print("  literal recipe (soft sigma_c fitted to the 0.4 % onset, stiff by xi^(2/3)) at the estimated frictions:")
        for fam in ("paper", "fit"):
            for side in ("soft", "hard"):
                o = literal[fam][side]
                print(f"    {fam:5s} {side}: xi {o['friction']:.3g}, sigma_c {o['sigma_c']:.3g} (k {o['k']:.3g}): "
                      + (f"{o['onset_h']:.1f} h at r/r_b {o['r_over_rb']:.2f} ({o['place']}, {o['pattern']})"
                         if math.isfinite(o["onset_h"]) else "no wrinkles by 60 h"))
            W = would[fam]
            print(f"    {fam:5s} what would: sigma_c fitted at each agar's own onset ({W['soft']['sigma_c']:.3g} soft, "
                  f"{W['hard']['sigma_c']:.3g} stiff) is sigma_c ~ xi^m with m = {W['m']:.3f} (the 2/3 law: 0.667); "
                  f"stiff then at r/r_b {W['hard']['r_over_rb']:.2f}; stiff before soft needs m < {W['m_same_time']:.3f}")
        ms = [(fam, xi, st["what_would"][(fam, float(xi))]) for fam in ("paper", "fit") for xi in fr[fam]["soft_sweep"]]
        good = [f"{fam} {xi / fr[fam]['hard']:.3g}" for fam, xi, W in ms if sw.reproduces(W["soft"], W["hard"], EDGE_FROM)]
        print("    over the swept ratios m = " + ", ".join(f"{fam} {xi / fr[fam]['hard']:.3g}: {W['m']:.2f}" for fam, xi, W in ms))
        lit_ok = [f"{fam} {xi / fr[fam]['hard']:.3g}" for fam in ("paper", "fit") for xi in fr[fam]["soft_sweep"]
                  if sw.reproduces(st["literal"][(fam, float(xi))]["soft"], st["literal"][(fam, float(xi))]["hard"], EDGE_FROM)]
        print(f"    the 2/3 law reproduces both places and the order at ratios: {lit_ok or 'none of those swept'}; "
              f"own-onset sigma_c reproduce them at: {good or 'none'}")
        print(f"  refinement of the windows (flat runs at nodes {num['nodes']} -> {2 * num['nodes'] - 1}, rtol "
              f"{num['rtol']:g} -> {num['rtol'] / 10:g}; estimated pairs): largest relative change of a bound")
        for (fam, xi, crit, which), d in wref.items():
            print(f"    {fam:5s} xi_s {xi:.3g} {crit:4s} {which:5s}: {_fmt(d['chosen'])} -> {_fmt(d['finer'])} ({d['change']:.2g})")
        print(f"    largest change of the onset place over the map's k grid (both runs on the same side): {place_change:.3g} r/r_b")
        if pair is not None:
            print(f"  C: Fig. 4C-D redrawn at {sw.pair_name(pair['family'], pair['soft'], pair['hard'], pair['uptake_rate'])}, "
                  f"k = {pair['k']:.4g} (middle of its '{pair['criterion']}' window {_fmt(pair['window'])})")
            for c, d in check.items():
                print(f"    {c:6s}: first wrinkles soft {s.to_h(d['soft']['run_tau']):.1f} h at r/r_b {d['soft']['run']:.3f} "
                      f"(shortcut {d['soft']['shortcut']:.3f}), stiff {s.to_h(d['hard']['run_tau']):.1f} h at "
                      f"{d['hard']['run']:.3f} (shortcut {d['hard']['shortcut']:.3f}); "
                      + ("soft later, as in the data" if d['soft']['run_tau'] > d['hard']['run_tau'] else
                         "soft earlier: the data's order is reversed"))
            for (side, which), d in cref.items():
                print(f"    refinement {side} {which}: boundaries {d['boundaries']:.2g} r_b, r_b {d['r_b']:.2g}, "
                      f"onset {d['onset_tau']:.2g}, presence {d['presence']}")
        else:
            print("  C: no estimated pair has a window; Fig. 4C-D not redrawn")
        print(f"  verdict: {verdict[0]}: {verdict[1]}")

    return text.getvalue()


def _summary(st, table, wref, place_change, pair, check, cref, literal, data_out, would, verdict, fam0) -> dict:
    """The numbers `make` returns."""
    from comparisons import switch as sw

    fr = st["frictions"]
    worst_c = max((d["boundaries"] for d in cref.values()), default=float("nan"))
    summary = {"window": table, "lag_h": {sw.pair_name(fam, xi, fr[fam]["hard"], fr[fam]["uptake_rate"]) + f" {c}": v[0] * 10
                                        for (fam, xi, c), v in st["lag"].items()},
            "literal": {**literal[fam0], "data": data_out, "family": fam0,
                                         "others": {"fit": literal["fit"]}},
            "verdict": verdict, "what_would": would, "pair": pair, "closure_check": check,
            "frictions": {fam: dict(hard=f["hard"], soft=f["soft"], uptake_rate=f["uptake_rate"],
                                    estimates=f["estimates"]) for fam, f in fr.items()},
            "refinement": dict(window_bound_change=max(d["change"] for d in wref.values()),
                               place_change=place_change, boundaries=worst_c)}
    return summary


def _panels(st, pair, sc, verdict, quick) -> dict:
    """What panels A'-B draw (stored as JSON in the "panels" Dataset's attrs)."""
    from comparisons import switch as sw

    fr, data, r_ = st["frictions"], st["data"], st["ratios"]
    panels = dict(frictions={fam: dict(hard=float(f["hard"]), soft=float(f["soft"]),
                                       soft_sweep=[float(x) for x in f["soft_sweep"]],
                                       estimates={k: float(v) for k, v in f["estimates"].items()}) for fam, f in fr.items()},
                  widest=[[fam, float(xi_s), crit, sw.widest(st["windows"][(fam, float(xi_s), crit)])]
                          for fam in ("paper", "fit") for xi_s in fr[fam]["soft_sweep"] for crit in ("rim", "edge")],
                  ratios={k: float(v) for k, v in r_.items() if isinstance(v, (int, float))},
                  data={a: dict(r_over_rb=float(data[a]["r_over_rb"]), t_h=float(data[a]["t_h"])) for a in data},
                  literal={fam: {side: dict(tau=float(L[side]["tau"]), r_over_rb=float(L[side]["r_over_rb"]),
                                            friction=float(L[side]["friction"])) for side in ("soft", "hard")}
                           for fam in ("paper", "fit") for L in [st["literal"][(fam, float(fr[fam]["soft"]))]]},
                  would={fam: {"m": float(W["m"]), **{side: dict(tau=float(W[side]["tau"]), r_over_rb=float(W[side]["r_over_rb"]))
                                                      for side in ("soft", "hard")}}
                         for fam in ("paper", "fit") for W in [st["what_would"][(fam, float(fr[fam]["soft"]))]]},
                  pair=None if pair is None else dict(soft=float(pair["soft"]), hard=float(pair["hard"]), k=float(pair["k"]),
                                                       uptake_rate=float(pair["uptake_rate"]),
                                                       sc={k: float(v) for k, v in sc.items()}),
                  verdict=list(verdict), quick=int(quick))
    return panels


def draw(data, fig=None):
    """A (both friction families): the place of the first wrinkles over (xi, k); A': the k windows; B: the
    recipe's onsets against the data's; C: the chosen pair's kymographs (one A~ scale), from `compute`'s Datasets."""
    import json

    from comparisons import style
    from comparisons.figures._wrinkle_plot import shared_amax

    P = json.loads(data["panels"].attrs["json"])
    quick = bool(P["quick"])
    fr, pair, verdict = P["frictions"], P["pair"], P["verdict"]
    amax = None if pair is None else shared_amax([data[f"kym_{c}_{side}"] for c in ("script", "si")
                                                  for side in ("soft", "hard")])
    fig, axes = style.figure(fig, 2, 4, figsize=(24, 12.5), quick=quick)
    _draw_maps(fig, axes, data["map"], fr)
    _draw_windows(axes[0, 2], P)
    _draw_recipe(axes[0, 3], P)
    _draw_pair(axes, data, pair, amax, quick)
    fig.suptitle(f"Morphology switch: soft agar rim-first, stiff centre-first? Verdict: {verdict[0]}"
                 + ("   [quick]" if quick else ""), fontsize=12)
    return fig


def _draw_maps(fig, axes, mp, fr):
    """Panels A (one per friction family): the place of the first wrinkles over (xi, k)."""
    from matplotlib.ticker import NullFormatter

    from comparisons import style
    from comparisons.wrinkles import EDGE_FROM, RIM_FROM

    ks = mp.k.values
    for j, fam in enumerate(("paper", "fit")):
        ax = axes[0, j]
        sel = mp.family.values == fam
        xis = mp.friction.values[sel]
        X, Z = mp.r_over_rb.values[sel], mp.zigzag.values[sel]
        im = ax.pcolormesh(xis, ks, X.T, cmap="viridis", vmin=0, vmax=1, shading="nearest")
        if xis.size > 1:
            cs = ax.contour(xis, ks, np.nan_to_num(X.T, nan=-1), levels=[RIM_FROM, EDGE_FROM], colors=["w", "r"],
                            linewidths=1.2)
            ax.clabel(cs, fmt={RIM_FROM: r"$r/r_\mathrm{b}$ = 1/2", EDGE_FROM: "0.8"}, fontsize=7)
            ax.contourf(xis, ks, Z.T, levels=[0.5, 1.5], colors="none", hatches=["//"])
        for name, xi in fr[fam]["estimates"].items():
            ax.axvline(xi, color="w", ls=":", lw=1)
        ax.axvline(fr[fam]["hard"], color="m", ls="--", lw=1.2, label=f"0.7 %: $\\xi$ = {fr[fam]['hard']:g}")
        ax.set(xscale="log", yscale="log", xlabel=r"friction $\xi$",
               ylabel=r"$k = \tilde\sigma_\mathrm{c} / \xi^{2/3}$",
               title=r"first wrinkles at $r/r_\mathrm{b}$ (hatched: zigzag)" f"\n{style.tex(FAMILY_TEXT[fam])}\n"
                     "dotted: 0.4 % estimates")
        style.panel_letter(ax, "A")
        ax.legend(fontsize=7, loc="lower left")
        ax.xaxis.set_minor_formatter(NullFormatter())
        fig.colorbar(im, ax=ax, label=r"$r / r_\mathrm{b}$ of the first wrinkles")


def _draw_windows(ax, P):
    """Panel A': the k windows against the friction ratio."""
    from matplotlib.ticker import NullFormatter

    from comparisons import style

    fr, r_ = P["frictions"], P["ratios"]
    widest = {(f, x, c): (tuple(w) if w else w) for f, x, c, w in P["widest"]}
    for fam, col, dx in (("paper", "C0", 0.97), ("fit", "C1", 1.03)):
        for xi_s in fr[fam]["soft_sweep"]:
            r = xi_s / fr[fam]["hard"] * dx
            for crit, lw, alpha in (("rim", 9, 0.35), ("edge", 3, 1.0)):
                w = widest[(fam, float(xi_s), crit)]
                if w:
                    ax.plot([r, r], w, color=col, lw=lw, alpha=alpha, solid_capstyle="butt")
        ax.plot([], [], color=col, lw=6, label=style.tex(FAMILY_TEXT[fam]))
    ax.axvline(r_["leading_angle"], color="k", ls=":", lw=1,
               label=rf"0.4/0.7 % ratio {r_['leading_angle']:.3f} ($\eta v_\mathrm{{b}}$)")
    ax.axvline(r_["leading_angle_per_speed"], color="0.5", ls=":", lw=1,
               label=rf"{r_['leading_angle_per_speed']:.3f} ($\eta$, $v_\mathrm{{b}}$ divided out)")
    ax.set(xscale="log", yscale="log", xlabel=r"$\xi_\mathrm{s} / \xi_\mathrm{h}$ (soft over stiff friction)",
           ylabel=r"$k$ window",
           title="k window: soft rim-first,\nstiff centre-first\n"
                 r"light: $r/r_\mathrm{b} \geq$ 1/2; dark: $\geq$ 0.8")
    style.panel_letter(ax, "A'")
    ax.legend(fontsize=7, loc="upper right")
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks([0.03, 0.05, 0.1, 0.2, 0.5, 1.0], ["0.03", "0.05", "0.1", "0.2", "0.5", "1"])


def _draw_recipe(ax, P):
    """Panel B: the recipe's onsets (filled) and each agar's own onset (hollow) against the data's."""
    from chemomech import Scales
    from comparisons import style
    from comparisons.wrinkles import EDGE_FROM, RIM_FROM

    s = Scales()
    data_ = P["data"]
    for a, mk in (("0.4", "*"), ("0.7", "*")):
        ax.plot(data_[a]["r_over_rb"], data_[a]["t_h"], marker=mk, ms=16, color="k" if a == "0.7" else "0.5", ls="none",
                label=f"data {a} % agar")
    for fam, col in (("paper", "C0"), ("fit", "C1")):
        L = P["literal"][fam]
        W = P["would"][fam]
        for side, mk in (("soft", "o"), ("hard", "s")):
            o = L[side]
            t = s.to_h(o["tau"]) if math.isfinite(o["tau"]) else 62.0
            ax.plot(o["r_over_rb"] if math.isfinite(o["r_over_rb"]) else 1.02, t, marker=mk, color=col, ms=9, ls="none",
                    label=f"{fam}: {side} ($\\xi$ {o['friction']:.3g}), recipe")
            w = W[side]
            ax.plot(w["r_over_rb"], s.to_h(w["tau"]), marker=mk, mfc="none", mec=col, ms=12, ls="none",
                    label=f"{fam}: {side}, own $\\sigma_\\mathrm{{c}}$ (m = {W['m']:.2f})" if side == "hard" else None)
    ax.axvline(RIM_FROM, color="0.6", lw=0.8)
    ax.axvline(EDGE_FROM, color="0.6", lw=0.8, ls="--")
    ax.set(xlabel=r"place of the first wrinkles, $r / r_\mathrm{b}$", ylabel=r"onset time $t$ (h)", xlim=(-0.03, 1.06),
           ylim=(0, 63), title=r"the recipe: filled, soft fitted to" "\n" r"32.5 h, stiff by $\xi^{2/3}$;" "\n"
                               "hollow: each agar's own onset")
    style.panel_letter(ax, "B")
    ax.legend(fontsize=6.5, loc="upper left", ncol=1)


def _draw_pair(axes, data, pair, amax, quick):
    """Row C: the chosen pair's kymographs, both closures (one A~ scale), or why there are none."""
    from chemomech import Scales
    from comparisons import style
    from comparisons.figures._wrinkle_plot import draw_kymograph
    from comparisons.wrinkles import run_onset

    s = Scales()
    if pair is not None:
        kym = {c: {side: data[f"kym_{c}_{side}"] for side in ("soft", "hard")} for c in ("script", "si")}
        sc = pair["sc"]
        r_max = max(float(s.to_mm(kym[c][side].r_b.max())) for c in kym for side in kym[c])
        edges = np.linspace(0.0, 1.02 * r_max, 81 if quick else 161)
        for j, (c, side) in enumerate((("script", "soft"), ("script", "hard"), ("si", "soft"), ("si", "hard"))):
            ds = kym[c][side]
            on = run_onset(ds)
            lab = "C (soft)" if side == "soft" else "D (stiff)"
            draw_kymograph(axes[1, j], ds, edges, amax, onset=on, key=j == 0,
                           title=f"{lab}, $\\xi$ = {pair[side]:.3g}, $\\sigma_\\mathrm{{c}}$ = {sc[side]:.3g}\nk = {pair['k']:.3g}; "
                                 f"closure: {'authors script' if c == 'script' else 'SI-derived'}")
            style.panel_letter(axes[1, j], "C")
    else:
        for j in range(4):
            axes[1, j].set_axis_off()
        axes[1, 0].text(0, 0.5, "no estimated friction pair has a window: Fig. 4C-D not redrawn", fontsize=12)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw the switch figure into ``out_dir/switch.png`` (data ``switch.nc``); returns window, literal, verdict."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 100, quick=quick, margins=dict(hspace=1.35, wspace=1.25))
    plt.close(fig)
    write_atomic(data["map"], out_dir / f"{NAME}.nc")
    print(data["report"].attrs["printed"], end="")
    return data["report"].attrs["summary"]
