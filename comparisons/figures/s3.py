"""SI Fig. S3: reduced 2D model (A) vs full 3D thin (B) and thick (C) agar: surface nutrient c(r, 0)/K under the biofilm coloured by time, and r_b(t); A against B at the printed and the calibrated J_0.

Panels (docs/model.md section 5): (A-C) c(r, z = 0)/K against r inside the biofilm at t = 0, 5, ..., 50 h
(colour = time) for models A, B and C; (D) r_b(t) of the three, with the paper's J_0 (B: 0.26,
C: 2.2). Second row, model A against model B side by side: (E) at the printed J_0 = 0.26 and (F)
at J_0 of B fitted so that r_b(t) matches model A's over t = 0-50 h in least squares
(`comparisons.calibration.calibrate_uptake`): c(r, 0)/K of A (solid) and B (dashed) at 10, 30 and
50 h; (G) the relative difference r_b^B/r_b^A - 1 against t for both J_0. The SI says A and B are
"nearly identical except at very early times", and that the reduced model stands for a thin
substrate with Q_0 = J_0/H_s (here Q_0 H_s = 0.1). All drawn into ``s3.png``. With
``calibrate=True`` (``biofilm figure s3 --calibrate``) J_0 of C is fitted too, the fitted values are
printed beside the paper's, and the calibrated A-C figure is drawn into ``s3_calibrated.png``.
Model A is the Lagrangian solver's kinematic mode; if it cannot be imported, A is left out and
the figure says so. Left out: the SI's top row of schematics (the three models' geometries drawn as
cartoons; no data to compute them from).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

SNAP_EVERY = 0.5                    # 5 h
#: times (tau) of the A-B profiles in panels E-F: 10, 30, 50 h
PROFILE_TAUS = (1.0, 3.0, 5.0)
#: the A-B difference is measured from tau = 0.1 (1 h): "except at very early times tau << H_s^2 = 0.0025"
COMPARE_FROM = 0.1
#: the figures whose cached runs this one reads: `figure all` makes it after them: s2's model C run (OUT/cache)
READS = ("s2",)


def compare_a_b(a, b, J0):
    """Model B's r_b(t) against model A's: the largest and rms |r_b^B/r_b^A - 1| from `COMPARE_FROM` on.

    >>> import xarray as xr
    >>> a = xr.Dataset({"r_b": ("tau", [1.0, 2.0, 3.0])}, coords={"tau": [0.0, 1.0, 2.0]})
    >>> b = xr.Dataset({"r_b": ("tau", [1.0, 2.2, 3.0])}, coords={"tau": [0.0, 1.0, 2.0]})
    >>> round(compare_a_b(a, b, 0.1)["max_rel_r_b"], 3)
    0.1
    """
    tau = b.tau.values
    keep = tau >= COMPARE_FROM - 1e-12
    ra = np.interp(tau, a.tau.values, a.r_b.values)
    rel = b.r_b.values / ra - 1.0
    return {"J0": float(J0), "max_rel_r_b": float(np.max(np.abs(rel[keep]))),
            "rms_rel_r_b": float(np.sqrt(np.mean(rel[keep] ** 2))), "from_tau": COMPARE_FROM,
            "r_b_A_50h": float(a.r_b.values[-1]), "r_b_B_50h": float(b.r_b.values[-1]),
            "tau": tau.tolist(), "rel_r_b": rel.tolist()}


def _draw_a_vs_b(axes, runA, versus, KA, KB):
    """Row E-G: A against B at the printed J_0 (E) and the fitted one (F), and r_b^B/r_b^A - 1 (G)."""
    import matplotlib.pyplot as plt

    from chemomech import Scales

    sc = Scales()
    cols = plt.cm.viridis(np.linspace(0.0, 0.85, len(PROFILE_TAUS)))
    for ax, (which, (dsB, cmp_)) in zip(axes[:2], versus.items()):
        for t, col in zip(PROFILE_TAUS, cols):
            k = int(np.argmin(np.abs(runA.tau.values - t)))
            ax.plot(sc.to_mm(runA.r.values[k]), runA.c.values[k] / KA, "-", color=col, lw=1.4,
                    label=f"A, {sc.to_h(runA.tau.values[k]):.0f} h")
            j = int(np.argmin(np.abs(dsB.tau.values - t)))
            inside = dsB.r.values < float(dsB.r_b[j])
            ax.plot(sc.to_mm(dsB.r.values[inside]), dsB.c_surface.values[j][inside] / KB, "--", color=col, lw=1.4,
                    label=f"B, {sc.to_h(dsB.tau.values[j]):.0f} h")
        ax.set(xlabel=r"$r$ (mm)", ylabel=r"$\tilde c(r, z = 0) / \tilde K$",
               title=f"A vs B, $J_0$ = {cmp_['J0']:.3g} "
                     f"({'printed' if which == 'printed' else 'fitted to A'}):\n"
                     r"max $|r_\mathrm{b}^B/r_\mathrm{b}^A - 1|$ = " f"{100 * cmp_['max_rel_r_b']:.1f} %")
        ax.title.set_fontsize(8)
        ax.legend(fontsize=6, ncol=2)
    ax = axes[2]
    for (which, (_, cmp_)), sty in zip(versus.items(), ("C0--", "C3-")):
        ax.plot(sc.to_h(np.array(cmp_["tau"])), 100 * np.array(cmp_["rel_r_b"]), sty,
                label=f"$J_0$ = {cmp_['J0']:.3g} ({which})")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel=r"$t$ (h)", ylabel=r"$r_\mathrm{b}^B / r_\mathrm{b}^A - 1$ (%)", title="model B against model A")
    ax.legend(loc="best")
    from comparisons import style

    style.letter_panels(axes[:3], "EFG")


def _figure_data(runs, params, *, title, quick, calibrated=None):
    """The Datasets `draw` reads: the runs ("A", "B", "C"; A absent when unavailable), B at the fitted J_0
    ("B_fit", for row 2), and "meta" (each model's K and parameter text, the printed and fitted J_0, the title)."""
    import xarray as xr

    from comparisons.calibration import PAPER_UPTAKE

    meta = {"title": title, "quick": int(quick)}
    for n, v in params.items():
        meta[f"K_{n}"], meta[f"text_{n}"] = v["K"], v["text"]
    out = {n: ds for n, ds in runs.items() if ds is not None}
    if calibrated is not None:
        J, dsB = calibrated
        out["B_fit"] = dsB
        meta.update(J0_printed=PAPER_UPTAKE["B"], J0_fit=float(J))
    out["meta"] = xr.Dataset(attrs=meta)
    return out


def _versus(data):
    """Row 2's comparisons (None without it): {'printed': (B, compare_a_b), 'calibrated': (B_fit, ...)}."""
    if "B_fit" not in data or "A" not in data:
        return None
    m = data["meta"].attrs
    return {"printed": (data["B"], compare_a_b(data["A"], data["B"], m["J0_printed"])),
            "calibrated": (data["B_fit"], compare_a_b(data["A"], data["B_fit"], m["J0_fit"]))}


def draw(data, fig=None):
    """Panels A-C (surface nutrient of models A, B, C over time), D (r_b) and, with B at the fitted J_0 in
    ``data``, row 2: E, F (A against B at the printed and fitted J_0) and G (r_b^B/r_b^A - 1)."""
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    m = data["meta"].attrs
    quick = bool(m.get("quick"))
    versus = _versus(data)
    if versus is None:
        fig, axes = style.figure(fig, 1, 4, figsize=(18, 4.8), quick=quick)
    else:
        fig, grid = style.figure(fig, 2, 4, figsize=(18, 9.8), quick=quick)
        axes, lower = grid[0], grid[1]
        _draw_a_vs_b(lower, data["A"], versus, m["K_A"], m["K_B"])
        lower[3].axis("off")
    norm = Normalize(0, sc.to_h(5.0))
    cmap = plt.cm.viridis
    for ax, name in zip(axes[:3], ("A", "B", "C")):
        ds = data.get(name)
        ax.set(xlabel=r"$r$ (mm)", ylabel=r"$\tilde c_\parallel / \tilde K$", title=f"model {name}")
        style.panel_letter(ax, name)
        if ds is None:
            ax.text(0.5, 0.5, "model A unavailable\n(lagrangian solver not importable)", ha="center",
                    transform=ax.transAxes)
            continue
        taus = ds.tau.values
        K = m[f"K_{name}"]
        for t in np.arange(0.0, taus[-1] + 1e-9, SNAP_EVERY):
            k = int(np.argmin(np.abs(taus - t)))
            if name == "A":
                r, c = ds.r.values[k], ds.c.values[k]
            else:
                inside = ds.r.values < float(ds.r_b[k])
                r, c = ds.r.values[inside], ds.c_surface.values[k][inside]
            ax.plot(sc.to_mm(r), c / K, color=cmap(norm(sc.to_h(taus[k]))), lw=1.2)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes[2], label=r"$t$ (h)")
    ax = axes[3]
    for name, sty in (("A", "k-"), ("B", "C0--"), ("C", "C1-.")):
        ds = data.get(name)
        if ds is not None:
            ax.plot(sc.to_h(ds.tau), sc.to_mm(ds.r_b), sty, label=f"model {name}")
    ax.set(xlabel=r"$t$ (h)", ylabel=r"$r_\mathrm{b}$ (mm)", title="biofilm radius")
    ax.legend(loc="best")
    style.panel_letter(ax, "D")
    lines = [style.tex(m[f"text_{n}"]) for n in ("A", "B", "C") if f"text_{n}" in m]
    fig.suptitle(style.tex(m["title"]) + ("   [quick]" if quick else "") + "\n" + "\n".join(lines), fontsize=8)
    return fig


def _save(fig, out_png, quick):
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    # quick: room for the four-line suptitle and, after (C), its colour bar's labels
    save(fig, out_png, dpi=130, quick=quick, margins=dict(top=1.0, wspace=1.1, hspace=0.9))
    plt.close(fig)


def _write_data(path, runs, extra_attrs, versus=None):
    import xarray as xr

    from chemomech.results import write_atomic

    data = {}
    for name, ds in runs.items():
        if ds is None:
            continue
        data[f"r_b_{name}"] = ((f"tau_{name}",), ds.r_b.values)
        if name == "A":
            data["r_A"] = (("tau_A", "R0"), ds.r.values)
            data["c_A"] = (("tau_A", "R0"), ds.c.values)
        else:
            data[f"c_surface_{name}"] = ((f"tau_{name}", f"r_{name}"), ds.c_surface.values)
    coords = {f"tau_{n}": ds.tau.values for n, ds in runs.items() if ds is not None}
    coords.update({f"r_{n}": ds.r.values for n, ds in runs.items() if ds is not None and n != "A"})
    if runs.get("A") is not None:
        coords["R0"] = runs["A"].R0.values
    if versus is not None:  # row E-G: B at the fitted J_0 and r_b^B/r_b^A - 1 for both J_0
        dsB = versus["calibrated"][0]
        coords["tau_B_fit"], coords["r_B_fit"] = dsB.tau.values, dsB.r.values
        data["r_b_B_fit"] = (("tau_B_fit",), dsB.r_b.values)
        data["c_surface_B_fit"] = (("tau_B_fit", "r_B_fit"), dsB.c_surface.values)
        for w, (ds, c) in versus.items():
            dim = "tau_B" if w == "printed" else "tau_B_fit"
            data[f"rel_r_b_B_{w}"] = ((dim,), np.array(c["rel_r_b"]),
                                      {"long_name": f"r_b^B/r_b^A - 1, J_0 = {c['J0']:.4g} ({w})"})
            extra_attrs = {**extra_attrs, f"J0_B_{w}": c["J0"], f"max_rel_r_b_B_{w}": c["max_rel_r_b"]}
    out = xr.Dataset(data, coords=coords)
    out.attrs.update(extra_attrs)
    write_atomic(out, path)


def _parameters():
    from chemomech import reduced_model_parameters
    from comparisons.agar import parameter_text, scene_parameters

    mp = reduced_model_parameters()
    textA = (f"A (reduced 2D, Lagrangian kinematic): K = {mp.half_rate:g}, Q_0 = {mp.uptake_rate:g}, "
             f"a_c^-2 = {mp.rim_width ** -2:.3g}, D = {mp.diffusivity:.4g}, c = 1 at the rim")
    params = {"A": {"K": mp.half_rate, "text": textA}}
    for n in ("B", "C"):
        p = scene_parameters(n)
        params[n] = {"K": p.half_rate, "text": parameter_text(p, n)}
    return params


#: the numbers of `comparisons.calibration.calibrate_uptake`'s info (its ``params`` aside)
_CAL_KEYS = ("J0_paper", "J0_fit", "evaluations", "rms_misfit_fit", "rms_misfit_paper")
#: the title of the figure with the paper's J_0
TITLE = "Fig. S3 with the paper's J_0; row 2: A against B at the printed and the fitted J_0"


def compute(out_dir, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The runs of models A, B, C and B at J_0 fitted to A (all cached in ``out_dir``): `draw`'s Datasets."""
    from comparisons.agar import scene_run
    from comparisons.calibration import calibrate_uptake, model_a_available, model_a_run

    out_dir = Path(out_dir)
    runs = {"A": model_a_run(out_dir, quick=quick) if model_a_available() else None,
            "B": scene_run(out_dir, "B", quick=quick, progress=progress),
            "C": scene_run(out_dir, "C", quick=quick, progress=progress)}
    calibrated = None
    if runs["A"] is not None:
        J, dsB, info = calibrate_uptake(out_dir, "B", runs["A"], quick=quick, progress=progress)
        calibrated = (J, dsB)
    data = _figure_data(runs, _parameters(), title=TITLE, quick=quick, calibrated=calibrated)
    if calibrated is not None:
        data["meta"].attrs.update({f"cal_B_{k}": v for k, v in info.items() if k != "params"})
    return data


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, calibrate: bool = False, **opts) -> dict:
    """Draw Fig. S3 (and with ``calibrate`` the calibrated version); returns the numbers."""
    from chemomech import reduced_model_parameters
    from comparisons.calibration import PAPER_UPTAKE, calibrate_uptake
    from comparisons.agar import parameter_text, scene_parameters

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    mp = reduced_model_parameters()
    data = compute(out_dir, quick=quick, progress=progress)
    _save(draw(data), out_dir / "s3.png", quick)
    runs = {n: data.get(n) for n in ("A", "B", "C")}
    params = _parameters()
    versus = _versus(data)
    m = data["meta"].attrs
    cal = {}
    if "cal_B_J0_fit" in m:   # B's fit (`compute`), as `calibrate_uptake` returned it
        cal["B"] = {k: m[f"cal_B_{k}"] for k in _CAL_KEYS}
        cal["B"]["params"] = scene_parameters("B", surface_uptake=m["cal_B_J0_fit"])
    rb5 = {n: (float(ds.r_b[-1]) if ds is not None else None) for n, ds in runs.items()}
    _write_data(out_dir / "s3.nc", runs, {"description": "Fig. S3 with the paper's J_0 (dimensionless)",
                                          "quick": int(quick), "model_A_available": int(runs["A"] is not None),
                                          **{f"parameters_{n}": v["text"] for n, v in params.items()}},
                versus=versus)
    summary = {"r_b_50h": rb5, "model_A_available": runs["A"] is not None}
    if versus is not None:
        q0_hs = mp.uptake_rate * scene_parameters("B").depth
        summary["B_vs_A"] = {w: {k: v for k, v in c.items() if k not in ("tau", "rel_r_b")} | {"Q0_Hs": q0_hs}
                             for w, (_, c) in versus.items()}
    print("Fig. S3 (paper: A and B nearly identical with J_0 calibrated; C keeps a rich rim, centre ~ t^-1/2)")
    print("  r_b(50 h) in mm: " + ", ".join(f"{n} {2 * v:.3f}" for n, v in rb5.items() if v is not None))
    if runs["A"] is None:
        print("  model A (lagrangian kinematic mode) not available: drawn without it")
    else:
        for w, c in summary["B_vs_A"].items():
            print(f"  A vs B, J_0 = {c['J0']:.4g} ({w}): max |r_b^B/r_b^A - 1| from {10 * c['from_tau']:g} h "
                  f"{100 * c['max_rel_r_b']:.2f} %, rms {100 * c['rms_rel_r_b']:.2f} % (Q_0 H_s = {c['Q0_Hs']:.3g})")
    if calibrate:
        if runs["A"] is None:
            print("  --calibrate needs model A (lagrangian); skipped")
            return summary
        cal_runs = {"A": runs["A"]}
        for n in ("B", "C"):
            if n in cal:    # B: fitted above (cached)
                J, info = cal[n]["J0_fit"], cal[n]
                ds = versus["calibrated"][0]
            else:
                J, ds, info = calibrate_uptake(out_dir, n, runs["A"], quick=quick, progress=progress)
            cal_runs[n] = ds
            cal[n] = info
            p = info["params"]
            params[n] = {"K": p.half_rate, "text": parameter_text(p, n + " (J_0 fitted to A)")}
            print(f"  model {n}: fitted J_0 = {J:.4g} (paper {PAPER_UPTAKE[n]}); rms r_b misfit to A "
                  f"{info['rms_misfit_fit']:.3g} (paper's J_0: {info['rms_misfit_paper']:.3g})")
        cal_data = _figure_data(cal_runs, params, title="Fig. S3 with J_0 of B and C fitted to "
                                "model A's r_b(t) (least squares, t = 0-50 h)", quick=quick)
        _save(draw(cal_data), out_dir / "s3_calibrated.png", quick)
        _write_data(out_dir / "s3_calibrated.nc", cal_runs,
                    {"description": "Fig. S3 with fitted J_0", "quick": int(quick),
                     **{f"J0_fit_{n}": cal[n]["J0_fit"] for n in cal},
                     **{f"rms_misfit_{n}": cal[n]["rms_misfit_fit"] for n in cal}})
        summary["calibration"] = {n: {k: v for k, v in info.items() if k != "params"} for n, info in cal.items()}
        summary["r_b_50h_calibrated"] = {n: float(ds.r_b[-1]) for n, ds in cal_runs.items()}
    return summary
