"""SI Fig. S14: elastic versus elasto-plastic biofilms: v, gamma, |sigma_tt| and alpha against r, four rows.

Rows (docs/model.md section 10; flat, section 2 defaults): (A) elastic, xi = 4; (B) deformation
theory, n = 2, sigma_Y0 = 0.2, xi = 4; (C) von Mises, sigma_Y0 = 0.2, G' = 0.1, xi = 4; (D) elastic,
xi = 30. Colour = time (10-60 h). Prints r_b(t) of B, C, D against each other, the peak |sigma_tt|
of each row against A's, and the friction xi' of the elastic film whose r_b(t) fits B's and C's
best (a 1D minimisation over ln xi of the RMS relative misfit over the saved times), beside the
SI's estimate xi' = xi G_b/G'_tangent = xi (1 + G')/G' = 44 for von Mises.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s14"
XI, XI_D = 4.0, 30.0
ROWS = {"A": ("elastic, xi = 4", dict(friction=XI)),
        "B": ("deformation theory, n = 2, sigma_Y0 = 0.2, xi = 4",
              dict(friction=XI, plasticity="deformation", yield_stress=0.2, hardening_exponent=2.0)),
        "C": ("von Mises, sigma_Y0 = 0.2, G' = 0.1, xi = 4",
              dict(friction=XI, plasticity="von-mises", yield_stress=0.2, plastic_modulus=0.1)),
        "D": ("elastic, xi = 30", dict(friction=XI_D))}
TAU_END = 6.0
HOURS = (30, 45, 60)


def run_rows(*, nodes=101, save_every=0.25, progress=False) -> dict:
    """The four rows' runs (xarray Datasets) to tau = 6."""
    from chemomech import ModelParameters
    from lagrangian import solve

    return {k: solve(ModelParameters(**kw), tau_end=TAU_END, save_every=save_every, nodes=nodes, progress=progress)
            for k, (_, kw) in ROWS.items()}


def rb_misfit(ds, target) -> float:
    """RMS over the saved times (tau > 0) of the relative r_b difference of ds to target."""
    rel = (ds.r_b.values - target.r_b.values) / target.r_b.values
    return float(np.sqrt(np.mean(rel[1:] ** 2)))


def effective_friction(target, *, nodes=101, bounds=(2.0, 400.0), xatol=0.005) -> dict:
    """The elastic friction xi' whose r_b(t) best fits `target`'s (bounded 1D search in ln xi).

    The elastic runs save at `target`'s times (evenly spaced from 0).

    Returns ``{'xi': xi', 'misfit': RMS relative misfit, 'evaluations': n}``.
    """
    from scipy.optimize import minimize_scalar

    from chemomech import ModelParameters
    from lagrangian import solve

    tau_end = float(target.tau[-1])
    save_every = float(target.tau[1] - target.tau[0])

    def misfit(lx):
        ds = solve(ModelParameters(friction=float(np.exp(lx))), tau_end=tau_end, save_every=save_every,
                   nodes=nodes)
        return rb_misfit(ds, target)

    res = minimize_scalar(misfit, bounds=np.log(bounds), method="bounded", options={"xatol": xatol})
    return {"xi": float(np.exp(res.x)), "misfit": float(res.fun), "evaluations": int(res.nfev)}


def effective_friction_grid(targets: dict, xis=(10.0, 20.0, 35.0, 60.0, 100.0), *, nodes=21) -> dict:
    """Cheap version of `effective_friction` for several targets: the misfit on a grid of xi (runs
    shared by the targets), refined by the parabola in ln xi through the grid minimum and its
    neighbours."""
    from chemomech import ModelParameters
    from lagrangian import solve

    first = next(iter(targets.values()))
    tau_end, every = float(first.tau[-1]), float(first.tau[1] - first.tau[0])
    runs = [solve(ModelParameters(friction=xi), tau_end=tau_end, save_every=every, nodes=nodes) for xi in xis]
    lx = np.log(np.asarray(xis))
    out = {}
    for k, tgt in targets.items():
        m = np.array([rb_misfit(ds, tgt) for ds in runs])
        j = int(np.clip(np.argmin(m), 1, len(xis) - 2))
        coef = np.polyfit(lx[j - 1:j + 2], m[j - 1:j + 2], 2)
        a, b, _ = coef
        x = float(np.clip(-b / (2 * a), lx[0], lx[-1])) if a > 0 else float(lx[np.argmin(m)])
        out[k] = {"xi": float(np.exp(x)), "misfit": float(np.polyval(coef, x)),
                  "evaluations": len(xis)}
    return out


def peak_hoop(ds, tau) -> float:
    """max over r of |sigma_tt| at time tau."""
    return float(-ds.sigma_tt.sel(tau=tau, method="nearest").min())


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The four rows' runs ("A" .. "D", Datasets) and the effective elastic frictions of B and C ("fits": a
    Dataset whose attrs are ``{row}_xi``, ``{row}_misfit``, ``{row}_evaluations``)."""
    import xarray as xr

    nodes, every = (21, 0.5) if quick else (101, 0.25)
    runs = run_rows(nodes=nodes, save_every=every, progress=progress)
    if quick:
        fits = effective_friction_grid({k: runs[k] for k in ("B", "C")}, nodes=nodes)
    else:
        fits = {k: effective_friction(runs[k], nodes=nodes) for k in ("B", "C")}
    attrs = {f"{k}_{name}": v for k, f in fits.items() for name, v in f.items()}
    return {**runs, "fits": xr.Dataset(attrs=attrs | {"quick": int(quick)})}


def _fits(data):
    a = data["fits"].attrs
    return {k: {"xi": a[f"{k}_xi"], "misfit": a[f"{k}_misfit"], "evaluations": a[f"{k}_evaluations"]}
            for k in ("B", "C")}


def draw(data, fig=None):
    """Rows A-D (v, gamma, |sigma_tt|, alpha against r) from `compute`'s Datasets."""
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    quick = bool(data["fits"].attrs.get("quick"))
    plot_h = np.arange(20, 61, 20) if quick else np.arange(10, 61, 10)
    cols = [("v", r"$v$ (µm/min)", lambda d: sc.velocity_um_per_min(d.v.values)),
            ("vertical_stretch", r"$\gamma$ (thickness / $H$)", lambda d: d.vertical_stretch.values),
            ("sigma_tt", r"$|\sigma_{\theta\theta}|$ (kPa)", lambda d: -sc.to_kPa(d.sigma_tt.values)),
            ("anisotropy", r"$\alpha_\sigma$", lambda d: d.anisotropy.values)]
    fig, axes = style.figure(fig, 4, 4, figsize=(15, 12.5), quick=quick, sharex="col")
    cmap = plt.cm.viridis
    for i, (row, (label, _)) in enumerate(ROWS.items()):
        ds = data[row]
        for h in plot_h:
            d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
            colour = cmap((h - plot_h[0]) / (plot_h[-1] - plot_h[0]))
            for ax, (_, _, f) in zip(axes[i], cols):
                ax.plot(sc.to_mm(d.r.values), f(d), color=colour, lw=1)
        for ax, (_, ylabel, _) in zip(axes[i], cols):
            ax.set_ylabel(ylabel)
            style.panel_letter(ax, row)
        axes[i, 0].set_title(style.tex(label.replace("G'", "$G'$")), loc="left", fontsize=9)
        axes[i, 2].set_yscale("log")
    for ax in axes[-1]:
        ax.set_xlabel(r"$r$ (mm)")
    if quick:  # no layout engine (`_quick.subplots`): room for the y labels between panels
        fig.subplots_adjust(left=0.06, right=0.97, wspace=0.38, hspace=0.3)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(plot_h[0], plot_h[-1]))
    fig.colorbar(sm, ax=axes, label=r"$t$ (h)", shrink=0.6)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=60 if quick else 100, quick=quick)
    plt.close(fig)
    runs = {k: data[k] for k in ROWS}
    fits = _fits(data)

    tau = runs["A"].tau.values
    out = xr.Dataset(coords={"tau": tau, "R0": runs["A"].R0.values})
    for row, ds in runs.items():
        for name in ("r", "v", "vertical_stretch", "sigma_rr", "sigma_tt", "anisotropy"):
            out[f"{name}_{row}"] = (("tau", "R0"), ds[name].values)
        out[f"r_b_{row}"] = ("tau", ds.r_b.values)
    out.attrs.update({f"row_{k}": v[0] for k, v in ROWS.items()})
    out.attrs.update({f"effective_friction_{k}": v["xi"] for k, v in fits.items()})
    out.attrs["note"] = "dimensionless (scales: R_b0 = 2 mm, tau_0 = 10 h, G_b = 1 kPa)"
    write_atomic(out, out_dir / f"{NAME}.nc")
    taus = [float(sc.from_h(h)) for h in HOURS]
    rb = {row: [float(runs[row].r_b.sel(tau=t, method="nearest")) * sc.length_mm for t in taus] for row in ROWS}
    peak = {row: [peak_hoop(runs[row], t) for t in taus] for row in ROWS}
    print(f"{NAME}: r_b (mm) at t = " + ", ".join(f"{h} h" for h in HOURS))
    for row in ROWS:
        print(f"  ({row}) " + ", ".join(f"{x:.3f}" for x in rb[row]) + f"   {ROWS[row][0]}")
    for a, b in (("B", "D"), ("C", "D"), ("B", "C")):
        print(f"  r_b {a}/{b}: " + ", ".join(f"{x / y:.3f}" for x, y in zip(rb[a], rb[b])))
    print("  peak |sigma_tt| (kPa), and / A's: ")
    for row in ROWS:
        print(f"  ({row}) " + ", ".join(f"{p:.3g} ({p / pa:.3f})" for p, pa in zip(peak[row], peak["A"])))
    tangent = 0.1 / 1.1
    for k, f in fits.items():
        print(f"  best elastic xi' for ({k}): {f['xi']:.1f} (RMS r_b misfit {100 * f['misfit']:.2f} %, "
              f"{f['evaluations']} runs); xi = 30: {100 * rb_misfit(runs['D'], runs[k]):.2f} %")
    print(f"  SI estimate xi G_b/G'_tangent = {XI / tangent:.1f} (von Mises tangent G'/(1 + G') = {tangent:.4f})")
    return {"r_b_mm": rb, "peak_sigma_tt": peak, "effective_friction": fits}
