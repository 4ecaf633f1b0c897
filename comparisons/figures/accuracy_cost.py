"""Accuracy against cost for every solver family, Pareto fronts and defaults marked.

Each panel is one solver family: error against a named reference versus the solver's
wall time (log-log), every point a real run (cached by its parameters in
``OUT/cache/accuracy-cost``), the non-dominated points joined as the Pareto front, the
scene's accuracy target as a dotted line, the solver's default setting (its row of the
defaults table) drawn as a star and the cheapest run meeting the target ringed: the point
``benchmarks/choose_defaults.py`` chooses as the default, so after the script has written
the tables the star sits in the ring, on the front -- except for models B and C, whose default is
the cheapest point meeting the target that also passes the figure runs' convergence check
(`comparisons.agar.convergence_check`, which this figure does not run): model B's star sits right of
its ring. The data beside the picture
(``accuracy-cost.csv``) holds every point with its settings and the machine it ran on.

Families (a family whose solver is not installed is skipped and said so). The families of
`FAMILY_SPECS` (the default-choosing ones) measure the error with their scene's target
measure (`comparisons.studies.TARGETS`, `comparisons.studies.target_error`) against their
finest run:

* Lagrangian flat: nodes x time tolerance, default scene (xi = 20, tau 0 -> 5): relative
  error of r_b(5) and sigma_tt(0, 5).
* Lagrangian wrinkled: the Fig. 4C scene: r_b(6) and the pattern boundaries relative to r_b.
* nutrient3d models C, B (axisymmetric FiPy, (dr, dz, grading, time tolerance)), the 1D
  column, the plane model and model A (Lagrangian kinematic mode, nodes x tolerance), saved
  every 0.1 as the figure runs are: relative error of r_b(tau) at every saved tau, and of
  c(0, 0, tau) at every saved tau >= 1 (10 h, where Fig. S2 draws it) where c > 1e-2, absolute
  error / 1e-2 below (so the bar 1e-3 is 1e-5 absolute there); the measure of
  tests/test_nutrient3d_convergence.py.
* Eulerian: polar grid, (dx, eps = 2 dx or dx) with LSODA and explicit Euler at fixed steps;
  reference: the Lagrangian solver; error = max relative difference of r_b(tau), tau 0-3.
* Eulerian Cartesian (full figure only): the (x, y) grid at eps = dx with MUSCL and upwind transport, and
  the table's row; reference: the Lagrangian solver (801 nodes); error = max relative difference of
  r_b(tau), tau 0-3. About 2 h of CPU on a 2-core machine (the cost grows like dx^-3); the quick
  figure leaves it out (`FULL_ONLY`): its one point would compile the Cartesian kernel (~15 s cold),
  which the quick merge figure compiles beside it.
* nutrient3d mesh: the genuinely 3D FiPy mesh (Grid3D quarter cylinder) against the axisymmetric
  (r, z) model at the same spacings; reference: a fine axisymmetric run; model C, tau 0-1.
* model choice: two reduced 2D models against the full 3D thin-agar model B, error in r_b(tau)
  relative to a fine B run: model A (Lagrangian kinematic mode, c = 1 at the rim, paper's
  parameters: it differs from B by its physics, docs/model.md section 5) and the depth-averaged plane model
  (uptake J_0/H_s, the exact thin-agar limit), beside a coarse full-3D B run.
"""

from __future__ import annotations

import csv
import json
import math
import platform
from pathlib import Path

import numpy as np

from comparisons.studies import grid_axes, pareto_front, run_parts

NAME = "accuracy-cost"
#: `figure all`'s cost hint (larger starts earlier): a long study figure
COST = 2


# the families live in `comparisons.studies.families`; their names here for the figure's readers (tests,
# benchmarks/choose_defaults.py)
from comparisons.studies.families import (  # noqa: E402,F401
    FAMILIES, FAMILY_SPECS, FULL_ONLY, PART, RETIME_BELOW, WALLS_FILE, Family, _is_row, _wall_key, is_row,
    row_point, run_family, table_row, wall_key)


#: the families' fields kept in their Datasets' attrs (`families_data`)
_FAMILY_ATTRS = ("name", "key", "reference", "metric", "target", "target_text")
#: setting names as the axes write them
_SETTING_TEX = (("tau_end", r"$\tau_\mathrm{end}$"), ("eps_factor", r"$\epsilon/\Delta x$"),
                ("dz_max", r"$\Delta z_\mathrm{max}$"), ("dr_max", r"$\Delta r_\mathrm{max}$"),
                ("inner_factor", "inner factor"))


def _tex(text):
    """A family's name, reference or metric with the paper's symbols and the settings' names readable."""
    from comparisons import style

    for code, sym in _SETTING_TEX:
        text = text.replace(code, sym)
    return style.tex(text)


def metric_label(metric):
    """The y label of a family's panel: its error measure in words (the target measure of
    `comparisons.studies.TARGETS` is named, not its code path)."""
    if "target_error" in metric:
        return "error: the scene's target measure (relative)"
    return "error: " + _tex(metric)


def families_data(families, quick=False) -> dict:
    """The families (the dicts of `run_family` and the other parts) as `draw`'s data: ``family_{k}`` Datasets over
    ``point`` (settings as JSON, error, wall, status, default, previous, marker; the family's name, reference,
    metric and target in the attrs) and "meta"."""
    import xarray as xr

    out = {}
    for k, fam in enumerate(families):
        pts = fam["points"]
        cols = {"settings": [json.dumps(p["settings"]) for p in pts], "error": [float(p["error"]) for p in pts],
                "wall": [float(p["wall"]) for p in pts], "status": [p["status"] for p in pts],
                "default": [bool(p["default"]) for p in pts], "previous": [bool(p.get("previous", False)) for p in pts],
                "marker": [p.get("marker", "o") for p in pts]}
        ds = xr.Dataset({c: ("point", np.array(v, dtype=object if c in ("settings", "status", "marker") else None))
                         for c, v in cols.items()})
        ds.attrs.update({a: fam[a] for a in _FAMILY_ATTRS if a in fam})
        out[f"family_{k}"] = ds
    out["meta"] = xr.Dataset(attrs={"families": len(families), "quick": int(quick),
                                    "machine": f"{platform.machine()} {platform.node()}"})
    return out


def family_dicts(data) -> list:
    """`families_data`'s Datasets back as the family dicts (points with their settings as dicts)."""
    fams = []
    for k in range(int(data["meta"].attrs["families"])):
        ds = data[f"family_{k}"]
        cols = {c: ds[c].values.tolist() for c in ds.data_vars}
        pts = [dict(settings=json.loads(cols["settings"][i]), error=cols["error"][i], wall=cols["wall"][i],
                    status=cols["status"][i], default=bool(cols["default"][i]), previous=bool(cols["previous"][i]),
                    marker=cols["marker"][i]) for i in range(ds.sizes["point"])]
        fams.append(dict({a: ds.attrs[a] for a in _FAMILY_ATTRS if a in ds.attrs}, points=pts))
    return fams


def _readable_log_x(ax):
    """Wall-time tick labels that do not run into each other: decades only over more than two decades,
    else plain numbers at 1, 2, 5 (1 ... 7 within less than a decade) and no minor labels (matplotlib's
    default labels every minor tick of a short log axis in mathtext, which overlapped at 6.4 in)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    lo, hi = ax.get_xlim()
    ax.xaxis.set_minor_formatter(NullFormatter())
    decades = math.log10(hi / lo)
    if decades > 2:
        return
    subs = (1.0, 2.0, 5.0) if decades > 0.7 else (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0)
    ax.xaxis.set_major_locator(LogLocator(10, subs=subs))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))


def draw(data, fig=None):
    """One panel per family (lettered A, B, ...): error against wall time, the Pareto front, the target, the
    default (star) and the cheapest point meeting the target (ring), from `families_data`'s Datasets."""
    from comparisons import style

    families = family_dicts(data)
    quick = bool(data["meta"].attrs.get("quick"))
    n = len(families)
    fig, axes = grid_axes(n, ncol=2, width=6.4, height=4.9, fig=fig)
    for ax, fam in zip(axes, families):
        pts = [p for p in fam["points"] if np.isfinite(p["error"]) and p["error"] > 0]
        wall = np.array([p["wall"] for p in pts])
        err = np.array([p["error"] for p in pts])
        for mk in sorted({p.get("marker", "o") for p in pts}):
            sel = np.array([p.get("marker", "o") == mk for p in pts])
            ax.loglog(wall[sel], err[sel], mk, color="0.55", ms=5, label="runs" if mk == "o" else "runs (3D mesh)")
        front = pareto_front(wall, err)
        ax.loglog(wall[front], err[front], "-", color="C3", lw=1.5, label="Pareto front")
        bar = fam.get("target")
        for p in pts:
            if p.get("previous"):
                ax.loglog(p["wall"], p["error"], "X", color="0.2", ms=9, label="previous default")
        for p in pts:
            if p["default"]:
                on = " (on the front)" if any(pts[i] is p for i in front) else " (OFF the front)"
                ax.loglog(p["wall"], p["error"], "*", color="C0", ms=16, mec="k", label="default setting" + on)
        if bar is not None:
            ok = [p for p in pts if p["error"] <= bar]
            if ok:  # the cheapest run meeting the target: what benchmarks/choose_defaults.py chooses
                c = min(ok, key=lambda p: p["wall"])
                ax.loglog(c["wall"], c["error"], "o", mfc="none", mec="C2", ms=14, mew=2,
                          label="cheapest meeting the target")
            ax.axhline(bar, color="0.3", ls=":", lw=1, label=f"target {bar:g}")
        else:
            ax.axhline(1e-3, color="0.3", ls=":", lw=1, label="1e-3")
        _readable_log_x(ax)  # the quick figure's short axes too: their default minor labels ran together
        ax.set_xlabel("solver wall time (s)")
        ax.set_ylabel(metric_label(fam["metric"]))
        ax.set_title(f"{_tex(fam['name'])}\nreference: {_tex(fam['reference'])}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=7.5)
    style.letter_panels(axes, [chr(ord("A") + k) for k in range(n)])
    machine = data["meta"].attrs["machine"].replace("_", "-")
    fig.suptitle(f"Accuracy against cost ({machine})", fontsize=10)
    return fig


def draw_families(families, fig=None, quick=False):
    """`draw` of the family dicts ``families`` (`run_family`'s; ``benchmarks/choose_defaults.py`` draws its own)."""
    return draw(families_data(families, quick), fig)


def save_figure(fig, path, quick=False):
    """Write the figure as the figure command does (the top 0.45 in held for the suptitle)."""
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    # the top 0.45 in for the suptitle (tight_layout alone laid the first titles over it)
    save(fig, path, dpi=130, quick=quick, layout={"rect": (0, 0, 1, 1 - 0.45 / fig.get_figheight())})
    plt.close(fig)


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """Every family's runs (cached in ``out_dir/cache``): `families_data`'s Datasets, and the skipped families
    (the meta Dataset's ``skipped``, JSON)."""
    cache = Path(out_dir) / "cache" / (NAME + ("-quick" if quick else ""))
    parts = FAMILIES + ([] if quick else FULL_ONLY)
    families, skipped = run_parts(parts, cache, quick=quick, progress=progress, scheduler=scheduler)
    data = families_data(families, quick)
    data["meta"].attrs["skipped"] = json.dumps(list(skipped))
    return data


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **_):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    save_figure(draw(data), out_dir / f"{NAME}.png", quick)
    families = family_dicts(data)
    skipped = json.loads(data["meta"].attrs["skipped"])
    machine = data["meta"].attrs["machine"]
    with open(out_dir / f"{NAME}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["family", "reference", "settings", "error", "wall_s", "status", "default", "machine"])
        for fam in families:
            for p in fam["points"]:
                w.writerow([fam["name"], fam["reference"], json.dumps(p["settings"]), p["error"], p["wall"],
                            p["status"], int(p["default"]), machine])
    summary = {}
    for fam in families:
        bar = fam.get("target", 1e-3)
        ok = [p for p in fam["points"] if p["error"] <= bar]
        best = min(ok, key=lambda p: p["wall"]) if ok else None
        dflt = next((p for p in fam["points"] if p["default"]), None)
        summary[fam["name"]] = dict(
            target=bar, cheapest_meeting_target=best and dict(settings=best["settings"], wall=best["wall"],
                                                              error=best["error"]),
            default=dflt and dict(settings=dflt["settings"], wall=dflt["wall"], error=dflt["error"]))
        line = f"{fam['name']}: "
        line += (f"cheapest setting meeting {bar:g}: {best['settings']} in {best['wall']:.3g} s "
                 f"(error {best['error']:.2g})") if best else f"no setting reached {bar:g}"
        if dflt:
            line += f"; default {dflt['settings']}: error {dflt['error']:.2g} in {dflt['wall']:.3g} s"
        print(line)
    for s in skipped:
        print("skipped", s)
    print(f"wrote {out_dir / (NAME + '.png')} and {NAME}.csv")
    return summary
