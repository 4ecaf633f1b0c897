"""Main Fig. 4C-D: wrinkle kymographs over (r, t), coloured by A~ and S~, for xi = 36 and xi = 4, both closures.

C: xi = 36, sigma_c = 9 (the published script's own parameters); D: a softer agar,
xi = 4, with sigma_c scaled like xi^(2/3): sigma_c = 9 (4/36)^(2/3) = 2.08 (docs/model.md
section 9.4). tau 0-6 (0-60 h), other parameters the defaults. The top row uses the
closure of the authors' published script (the one that made the paper's figure), the
bottom row the SI-derived closure (docs/model.md sections 9.1-9.3). Each (r, t) bin is
coloured by (A~, S~) with one 2D code (key inset; A~ in each closure's own normalisation),
grey where flat, white outside the biofilm; curves: the edge, the outer (and inner) boundary
of the stripe region and the outer boundary of the zigzag region. Printed: r_b at 30, 45,
60 h with each closure and without wrinkling, and the onset time and place (from the flat
run, exact, and from each wrinkled run) and the first pattern.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

NAME = "fig4"
TIMES_H = (30.0, 45.0, 60.0)
CLOSURES = ("script", "si")
CLOSURE_TEXT = {"script": "closure: authors' script", "si": "closure: SI-derived"}
R_BINS = 160


def scene_label(scene):
    from comparisons.wrinkles import SCENES

    xi, sc = SCENES[scene]["friction"], SCENES[scene]["critical_stress"]
    if scene == "4D":
        return f"D: xi = {xi:g}, sigma_c = 9 (4/36)^(2/3) = {sc:.2f}"
    return f"C: xi = {xi:g}, sigma_c = {sc:g}"


def runs(out_dir, *, quick=False, progress=False, scheduler=None):
    """{scene: {'flat'|'script'|'si': Dataset}} of main Fig. 4C/4D, cached in ``out_dir/cache/wrinkle-scenes``."""
    from comparisons.wrinkles import SCENES, scene_runs

    todo = []
    for scene, kw in SCENES.items():
        xi, sc = kw["friction"], kw["critical_stress"]
        todo += [(scene, "flat", (xi, math.inf, "script"))] + [(scene, c, (xi, sc, c)) for c in CLOSURES]
    got = scene_runs(Path(out_dir) / "cache" / "wrinkle-scenes", [t[2] for t in todo], quick=quick,
                     progress=progress, scheduler=scheduler)
    out = {}
    for (scene, kind, _), ds in zip(todo, got):
        out.setdefault(scene, {})[kind] = ds
    return out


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
    for c in CLOSURES:
        ds = sets[c]
        on = run_onset(ds)
        out[c] = {"r_b": [float(np.interp(t, ds.tau.values, ds.r_b.values)) for t in taus],
                  "onset_tau": on["tau"], "onset_r_over_rb": on["r_over_rb"], "onset_place": place_name(on["r_over_rb"]),
                  "onset_pattern": "zigzag" if on["zigzag"] else "stripes", "zigzag_tau": on["zigzag_tau"],
                  "zigzag_r_over_rb": on["zigzag_r_over_rb"]}
    return out


def draw_kymograph(ax, ds, r_edges_mm, amax, *, title, key=True, onset=None):
    """One (r [mm], t [h]) kymograph with its curves; returns the (A, S) bins."""
    from chemomech import Scales
    from comparisons.wrinkles import kymograph, pattern_bounds, place_name
    from comparisons.figures._wrinkle_plot import CURVES, colour_code, draw_key

    s = Scales()
    A, S, _ = kymograph(ds, s.from_mm(r_edges_mm))
    t_h = s.to_h(ds.tau.values)
    dt = t_h[1] - t_h[0]
    ax.imshow(colour_code(A, S, amax), origin="lower", aspect="auto", interpolation="nearest",
              extent=(r_edges_mm[0], r_edges_mm[-1], t_h[0] - dt / 2, t_h[-1] + dt / 2))
    b = pattern_bounds(ds)
    ax.plot(s.to_mm(ds.r_b.values), t_h, **CURVES["edge"])
    ax.plot(s.to_mm(b["wrinkled_outer"]), t_h, **CURVES["wrinkled_outer"])
    inner = np.where(b["wrinkled_inner"] > 0, b["wrinkled_inner"], np.nan)
    if np.isfinite(inner).any():
        ax.plot(s.to_mm(inner), t_h, **CURVES["wrinkled_inner"])
    ax.plot(s.to_mm(b["zigzag_outer"]), t_h, **CURVES["zigzag_outer"])
    if onset is not None:
        k = onset["index"]
        r_on = s.to_mm(onset["r_over_rb"] * float(ds.r_b[k]))
        ax.plot(r_on, s.to_h(onset["tau"]), marker="*", ms=13, mfc="yellow", mec="k", ls="none", clip_on=False,
                label="first wrinkles")
        ax.annotate(f"first wrinkles {s.to_h(onset['tau']):.1f} h,\n{place_name(onset['r_over_rb'])}, "
                    f"{'zigzag' if onset['zigzag'] else 'stripes'}", (r_on, s.to_h(onset["tau"])),
                    xytext=(8, -22), textcoords="offset points", fontsize=8,
                    bbox=dict(boxstyle="round", fc="white", alpha=0.8))
    ax.set(xlabel="r (mm)", ylabel="t (h)", title=title, xlim=(r_edges_mm[0], r_edges_mm[-1]),
           ylim=(t_h[0], t_h[-1]))
    if key:
        draw_key(ax, amax)
    return A, S


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Draw Fig. 4C-D into ``out_dir/fig4.png`` with the data in ``out_dir/fig4.nc``; returns the numbers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from comparisons.figures._quick import save, subplots
    import xarray as xr

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.wrinkles import SCENES, pattern_bounds, run_onset

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    s = Scales()
    sets = runs(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    numbers = {sc: scene_numbers(sets[sc], SCENES[sc]["critical_stress"]) for sc in SCENES}
    r_max = max(float(s.to_mm(sets[sc][c].r_b.max())) for sc in SCENES for c in CLOSURES)
    r_edges = np.linspace(0.0, 1.02 * r_max, R_BINS + 1)

    fig, axes = subplots(quick, 2, 2, figsize=(13, 11))
    data = {}
    for j, scene in enumerate(SCENES):
        for i, c in enumerate(CLOSURES):
            ds = sets[scene][c]
            amax = float(np.nanmax(ds.amplitude.values))
            A, S = draw_kymograph(axes[i, j], ds, r_edges, amax, onset=run_onset(ds),
                                  title=f"{scene_label(scene)}\n{CLOSURE_TEXT[c]}")
            b = pattern_bounds(ds)
            data[(scene, c)] = (A, S, ds.r_b.values, b)
    axes[0, 0].legend(loc="upper left", fontsize=8, framealpha=0.9)
    fig.suptitle("Main Fig. 4C-D: wrinkle kymographs, colour = (A~, S~) (grey: flat, white: outside the biofilm)"
                 + ("   [quick]" if quick else ""), fontsize=11)
    save(fig, out_dir / f"{NAME}.png", dpi=72 if quick else 110, quick=quick, margins=dict(hspace=1.05))
    plt.close(fig)

    scenes, closures = list(SCENES), list(CLOSURES)
    arr = lambda key: np.array([[data[(sc, c)][key] for c in closures] for sc in scenes])
    bnd = lambda key: np.array([[data[(sc, c)][3][key] for c in closures] for sc in scenes])
    tau = sets[scenes[0]]["script"].tau.values
    ds_out = xr.Dataset(
        {"amplitude": (("scene", "closure", "tau", "r"), arr(0), {"long_name": "A~ binned (nan: outside)"}),
         "shape": (("scene", "closure", "tau", "r"), arr(1), {"long_name": "S~ binned (nan: outside)"}),
         "r_b": (("scene", "closure", "tau"), arr(2), {"units": "R_b0 = 2 mm"}),
         "r_b_flat": (("scene", "tau"), np.array([sets[sc]["flat"].r_b.values for sc in scenes]),
                      {"units": "R_b0 = 2 mm", "long_name": "edge without wrinkling"}),
         **{k: (("scene", "closure", "tau"), bnd(k), {"units": "R_b0 = 2 mm"})
            for k in ("wrinkled_outer", "wrinkled_inner", "zigzag_outer")}},
        coords={"scene": scenes, "closure": closures, "tau": tau,
                "r": 0.5 * (s.from_mm(r_edges[1:]) + s.from_mm(r_edges[:-1])),
                "friction": ("scene", [SCENES[sc]["friction"] for sc in scenes]),
                "critical_stress": ("scene", [SCENES[sc]["critical_stress"] for sc in scenes])})
    ds_out.attrs.update(description="main Fig. 4C-D kymographs; dimensionless (R_b0 = 2 mm, tau_0 = 10 h)",
                        quick=int(quick), closures="script: the authors' published script; si: SI-derived")
    write_atomic(ds_out, out_dir / f"{NAME}.nc")

    print(f"{NAME}: main Fig. 4C-D, tau 0-6 (0-60 h)" + (" [quick]" if quick else ""))
    for scene in scenes:
        n = numbers[scene]
        print(f"  {scene_label(scene)}")
        for kind in ("script", "si", "flat"):
            rb = n[kind]["r_b"]
            lab = {"script": "closure: authors' script", "si": "closure: SI-derived", "flat": "without wrinkling"}[kind]
            print(f"    r_b at 30/45/60 h = {rb[0]:.3f}/{rb[1]:.3f}/{rb[2]:.3f} R_b0"
                  f" = {s.to_mm(rb[0]):.2f}/{s.to_mm(rb[1]):.2f}/{s.to_mm(rb[2]):.2f} mm  ({lab})")
        o = n["onset_flat"]
        print(f"    onset from the flat run: tau = {o['tau']:.3f} ({s.to_h(o['tau']):.1f} h) at r/r_b = "
              f"{o['r_over_rb']:.2f} ({o['place']}), first pattern {o['pattern']}")
        for c in CLOSURES:
            w = n[c]
            print(f"    {CLOSURE_TEXT[c]}: onset tau = {w['onset_tau']:.3f} ({s.to_h(w['onset_tau']):.1f} h) at "
                  f"r/r_b = {w['onset_r_over_rb']:.2f} ({w['onset_place']}), {w['onset_pattern']}; zigzag from "
                  f"tau = {w['zigzag_tau']:.3f} ({s.to_h(w['zigzag_tau']):.1f} h) at r/r_b = {w['zigzag_r_over_rb']:.2f}")
    return numbers


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
