"""Accuracy against cost for every solver family, Pareto fronts and defaults marked.

Each panel is one solver family: error against a named reference versus the solver's
wall time (log-log), every point a real run (cached by its parameters in
``OUT/cache/accuracy-cost``), the non-dominated points joined as the Pareto front and
the solver's default setting drawn as a star. The data beside the picture
(``accuracy-cost.csv``) holds every point with its settings and the machine it ran on.

Families (a family whose solver is not installed is skipped and said so):

* Lagrangian: nodes x time tolerance, default scene (xi = 20, tau 0 -> 5); reference:
  the finest run; error = max relative error of r_b(5) and sigma_tt(0, 5).
* Eulerian: polar grid, (dx, eps = 2 dx or dx) with LSODA and explicit Euler at fixed steps;
  reference: the Lagrangian solver; error = max relative difference of r_b(tau), tau 0-3.
* nutrient3d: (dr, dz, time tolerance) of the axisymmetric FiPy model C; reference: the
  finest run; error = max relative error of r_b(tau) and c(0, 0, tau) over tau 0.5-5.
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
import platform
from pathlib import Path

import numpy as np

from comparisons.studies import grid_axes, lagrangian_point, pareto_front, relative_error, run_parts
from comparisons.sweep import run_sweep

NAME = "accuracy-cost"


def _lagrangian_family(cache, quick, progress, scheduler=None):
    from lagrangian import DEFAULT_NODES, DEFAULT_RTOL

    if quick:
        nodes, rtols, ref = [21, 101], [1e-3], dict(nodes=201, rtol=1e-6)
    else:
        nodes, rtols, ref = [21, 41, 61, 101, 161, 241], [1e-3, 1e-4, 3e-5, 1e-5], dict(nodes=801, rtol=1e-7)
    settings = [dict(nodes=n, rtol=t) for n in nodes for t in rtols]
    if not any(s["nodes"] == DEFAULT_NODES and s["rtol"] == DEFAULT_RTOL for s in settings):
        settings.append(dict(nodes=DEFAULT_NODES, rtol=DEFAULT_RTOL))
    res = run_sweep(lagrangian_point, [ref] + settings, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                    desc="lagrangian")
    r_ref = res[0]
    points = []
    for s, r in zip(settings, res[1:]):
        if r["status"] != "ok":
            err = np.inf
        else:
            err = max(relative_error(r["r_b"], r_ref["r_b"]), relative_error(r["sigma_tt0"], r_ref["sigma_tt0"]))
        points.append(dict(settings=s, error=err, wall=r["wall"], status=r["status"],
                           default=(s["nodes"] == DEFAULT_NODES and s["rtol"] == DEFAULT_RTOL)))
    return dict(name="Lagrangian (xi = 20, tau 0-5)",
                reference=f"finest run: {ref['nodes']} nodes, rtol {ref['rtol']:g}",
                metric="max rel. error of r_b(5), sigma_tt(0,5)", points=points)


def _wrinkled_family(cache, quick, progress, scheduler=None):
    """The wrinkled Lagrangian solver (Fig. 4C scene, script closure) over nodes and rtol."""
    from lagrangian import DEFAULT_NODES, DEFAULT_RTOL

    from comparisons.studies import wrinkled_point

    if quick:
        nodes, rtols, ref = [51, 101], [1e-3], dict(nodes=201, rtol=1e-6)
    else:
        nodes, rtols, ref = [51, 101, 201, 401], [1e-3, 1e-4, 3e-5, 1e-5], dict(nodes=801, rtol=1e-8)
    settings = [dict(nodes=n, rtol=t) for n in nodes for t in rtols]
    res = run_sweep(wrinkled_point, [ref] + settings, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="lagrangian wrinkled")
    r_ref = res[0]
    points = []
    for s, r in zip(settings, res[1:]):
        if r["status"] != "ok":
            err = np.inf
        else:  # r_b relative; the pattern boundaries relative to r_b
            err = max(abs(r["r_b"] / r_ref["r_b"] - 1),
                      abs(r["stripe_outer_mid"] - r_ref["stripe_outer_mid"]) / r_ref["r_b"],
                      abs(r["zigzag_outer"] - r_ref["zigzag_outer"]) / r_ref["r_b"])
        points.append(dict(settings=s, error=err, wall=r["wall"], status=r["status"],
                           default=(s["nodes"] == DEFAULT_NODES and s["rtol"] == DEFAULT_RTOL)))
    return dict(name="Lagrangian, wrinkled (Fig. 4C: xi = 36, sigma_c = 9, script closure, tau 0-6)",
                reference=f"finest run: {ref['nodes']} nodes, rtol {ref['rtol']:g}",
                metric="max of rel. error r_b(6), stripe (tau 3) and zigzag (tau 6) boundaries / r_b",
                points=points)


def _nutrient_error(r, r_ref):
    """max relative error of r_b(tau) and c(0, 0, tau > 0); inf for a failed run.

    c(0, 0, tau = 0) is the surface value of the discontinuous start (c = 1 with a flux at the
    face), which depends on dz by construction: it is compared from the first saved tau > 0.
    """
    if r["status"] != "ok":
        return np.inf
    return max(relative_error(r["r_b"], r_ref["r_b"]), relative_error(r["c_center"][1:], r_ref["c_center"][1:]))


def _nutrient3d_family(cache, quick, progress, scheduler=None):
    from nutrient3d import DEFAULTS

    from comparisons.studies import nutrient3d_point

    base = dict(model="C", geometry="axisymmetric")
    if quick:
        ladder, ref = [(0.2, 0.16, 1e-2), (0.2, 0.16, 3e-3)], (0.1, 0.08, 1e-3)
        base["tau_end"] = 2.0
    else:
        ladder = [(0.2, 0.16, 1e-2), (0.1, 0.08, 3e-3), (0.1, 0.08, 1e-3), (0.05, 0.04, 1e-3),
                  (0.05, 0.04, 3e-4), (DEFAULTS["dr"], DEFAULTS["dz"], DEFAULTS["rtol"])]
        ref = (0.0125, 0.01, 3e-4)
    settings = [dict(base, dr=a, dz=b, rtol=t) for a, b, t in ladder]
    refs = dict(base, dr=ref[0], dz=ref[1], rtol=ref[2])
    res = run_sweep(nutrient3d_point, [refs] + settings, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="nutrient3d")
    r_ref = res[0]
    points = []
    for s, r in zip(settings, res[1:]):
        err = _nutrient_error(r, r_ref)
        points.append(dict(settings=s, error=err, wall=r["wall"], status=r["status"],
                           default=(s["dr"], s["dz"], s["rtol"]) == (DEFAULTS["dr"], DEFAULTS["dz"], DEFAULTS["rtol"])))
    return dict(name=f"nutrient3d, model C (r, z) FiPy, tau 0-{base.get('tau_end', 5.0):g}",
                reference=f"finest run: dr {ref[0]:g}, dz {ref[1]:g}, tol {ref[2]:g}",
                metric="max rel. error of r_b(tau), c(0,0,tau>0)", points=points)


def _mesh_family(cache, quick, progress, scheduler=None):
    """The genuinely 3D FiPy mesh against the axisymmetric (r, z) model, model C to tau = 1."""
    from comparisons.studies import nutrient3d_point

    ref = dict(model="C", geometry="axisymmetric", dr=0.025, dz=0.0125, rtol=1e-4, tau_end=1.0)
    if quick:
        ref.update(dr=0.1, dz=0.05, rtol=1e-3)
    spacings = [(0.2, 0.1)] if quick else [(0.2, 0.1), (0.1, 0.05), (0.07, 0.035)]
    settings = [dict(model="C", geometry=g, dr=a, dz=b, rtol=1e-3, tau_end=1.0)
                for g in ("box", "axisymmetric") for a, b in spacings]
    res = run_sweep(nutrient3d_point, [ref] + settings, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="3D mesh vs axisymmetric")
    r_ref = res[0]
    points = []
    for s, r in zip(settings, res[1:]):
        err = _nutrient_error(r, r_ref)
        points.append(dict(settings=s, error=err, wall=r["wall"], status=r["status"], default=False,
                           marker="s" if s["geometry"] == "box" else "o"))
    return dict(name="nutrient3d: 3D Grid3D mesh (squares) vs axisymmetric (r, z) (circles), model C, tau 0-1",
                reference=f"axisymmetric, dr {ref['dr']:g}, dz {ref['dz']:g}, rtol {ref['rtol']:g}",
                metric="max rel. error of r_b(tau), c(0,0,tau>0)", points=points)


def _model_choice_family(cache, quick, progress, scheduler=None):
    """Reduced 2D model A versus the full 3D thin-agar model B (same expansion, docs/model.md section 5)."""
    from comparisons.studies import model_a_point, nutrient3d_point

    ref = dict(model="B", geometry="axisymmetric", dr=0.05 if quick else 0.025, dz=0.005, rtol=1e-3)
    candidates = [dict(model="B", geometry="plane", dr=0.1, rtol=3e-3), dict(model="B", geometry="plane", dr=0.05, rtol=1e-3)]
    if not quick:
        candidates.insert(0, dict(model="B", geometry="axisymmetric", dr=0.1, dz=0.01, rtol=3e-3))
    res = run_sweep(nutrient3d_point, [ref] + candidates, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="model choice")
    a = run_sweep(model_a_point, [dict()], cache_dir=cache, workers=1, progress=False)[0]
    r_ref = res[0]
    points = [dict(settings=dict(model="A: reduced 2D (Lagrangian kinematic)"),
                   error=relative_error(a["r_b"], r_ref["r_b"]), wall=a["wall"], status="ok", default=False)]
    for s, r in zip(candidates, res[1:]):
        points.append(dict(settings=s, error=relative_error(r["r_b"], r_ref["r_b"]), wall=r["wall"],
                           status=r["status"], default=False))
    return dict(name="model choice: reduced 2D (A; depth-averaged plane) vs full 3D thin agar (B)",
                reference=f"model B, dr {ref['dr']:g}, dz {ref['dz']:g} (paper's J_0 = 0.26)",
                metric="max rel. error of r_b(tau), tau 0-5", points=points)


def _eulerian_family(cache, quick, progress, scheduler=None):
    """Eulerian polar grid: (dx, eps = 2 dx) with LSODA, and explicit Euler; reference: the Lagrangian solver."""
    from comparisons.studies import eulerian_point, lagrangian_series

    tau_end = 0.5 if quick else 3.0
    ref = run_sweep(lagrangian_series, [dict(tau_end=tau_end, nodes=401 if quick else 801)], cache_dir=cache,
                    workers=1, progress=False)[0]
    if quick:
        settings = [dict(dx=0.1), dict(dx=0.1, method="explicit", dt=1e-3)]
    else:
        settings = [dict(dx=0.1), dict(dx=0.08), dict(dx=0.04), dict(dx=0.02), dict(dx=0.01),
                    dict(dx=0.04, eps_factor=1.0), dict(dx=0.02, eps_factor=1.0),
                    dict(dx=0.08, method="explicit", dt=5e-4), dict(dx=0.04, method="explicit", dt=1.2e-4)]
    settings = [dict(s, tau_end=tau_end) for s in settings]
    res = run_sweep(eulerian_point, settings, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                    desc="eulerian")
    points = []
    for s, r in zip(settings, res):
        err = np.inf if r["status"] != "ok" else relative_error(r["r_b"], np.interp(r["tau"], ref["tau"], ref["r_b"]))
        points.append(dict(settings=s, error=err, wall=r["wall"], status=r["status"],
                           default=(s["dx"] == 0.02 and "method" not in s and "eps_factor" not in s)))
    return dict(name=f"Eulerian phase field, polar grid (xi = 20, tau 0-{tau_end:g})",
                reference="the Lagrangian solver (801 nodes, rtol 1e-7)" if not quick else
                "the Lagrangian solver (401 nodes, rtol 1e-7)",
                metric="max rel. difference of r_b(tau)", points=points)


FAMILIES = [("lagrangian", _lagrangian_family), ("lagrangian-wrinkled", _wrinkled_family), ("eulerian", _eulerian_family), ("nutrient3d", _nutrient3d_family),
            ("nutrient3d-mesh", _mesh_family), ("model-choice", _model_choice_family)]


def _draw(families, path):
    import matplotlib.pyplot as plt

    n = len(families)
    fig, axes = grid_axes(n, ncol=2, width=6.4, height=4.8)
    for ax, fam in zip(axes, families):
        pts = [p for p in fam["points"] if np.isfinite(p["error"]) and p["error"] > 0]
        wall = np.array([p["wall"] for p in pts])
        err = np.array([p["error"] for p in pts])
        for mk in sorted({p.get("marker", "o") for p in pts}):
            sel = np.array([p.get("marker", "o") == mk for p in pts])
            ax.loglog(wall[sel], err[sel], mk, color="0.55", ms=5, label="runs" if mk == "o" else "runs (3D mesh)")
        front = pareto_front(wall, err)
        ax.loglog(wall[front], err[front], "-", color="C3", lw=1.5, label="Pareto front")
        for p in pts:
            if p["default"]:
                ax.loglog(p["wall"], p["error"], "*", color="C0", ms=16, mec="k", label="default setting")
        ax.axhline(1e-3, color="0.3", ls=":", lw=1, label="1e-3")
        ax.set_xlabel("solver wall time (s)")
        ax.set_ylabel(f"error: {fam['metric']}")
        ax.set_title(f"{fam['name']}\nreference: {fam['reference']}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Accuracy against cost ({platform.machine()}, {platform.node()})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **_):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cache = out_dir / "cache" / (NAME + ("-quick" if quick else ""))
    families, skipped = run_parts(FAMILIES, cache, quick=quick, progress=progress, scheduler=scheduler)
    _draw(families, out_dir / f"{NAME}.png")
    machine = f"{platform.machine()} {platform.node()}"
    with open(out_dir / f"{NAME}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["family", "reference", "settings", "error", "wall_s", "status", "default", "machine"])
        for fam in families:
            for p in fam["points"]:
                w.writerow([fam["name"], fam["reference"], json.dumps(p["settings"]), p["error"], p["wall"],
                            p["status"], int(p["default"]), machine])
    summary = {}
    for fam in families:
        ok = [p for p in fam["points"] if p["error"] <= 1e-3]
        best = min(ok, key=lambda p: p["wall"]) if ok else None
        dflt = next((p for p in fam["points"] if p["default"]), None)
        summary[fam["name"]] = dict(
            cheapest_1e3=best and dict(settings=best["settings"], wall=best["wall"], error=best["error"]),
            default=dflt and dict(settings=dflt["settings"], wall=dflt["wall"], error=dflt["error"]))
        line = f"{fam['name']}: "
        line += (f"cheapest setting reaching 1e-3: {best['settings']} in {best['wall']:.3g} s "
                 f"(error {best['error']:.2g})") if best else "no setting reached 1e-3"
        if dflt:
            line += f"; default {dflt['settings']}: error {dflt['error']:.2g} in {dflt['wall']:.3g} s"
        print(line)
    for s in skipped:
        print("skipped", s)
    print(f"wrote {out_dir / (NAME + '.png')} and {NAME}.csv")
    return summary


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
