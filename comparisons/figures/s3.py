"""SI Fig. S3: reduced 2D model (A) vs full 3D thin (B) and thick (C) agar: surface nutrient c(r, 0)/K under the biofilm coloured by time, and r_b(t).

Panels (docs/model.md section 5): (A-C) c(r, z = 0)/K against r inside the biofilm at t = 0, 5, ..., 50 h
(colour = time) for models A, B and C; (D) r_b(t) of the three. Drawn with the paper's
J_0 (B: 0.26, C: 2.2) into ``s3.png``; with ``calibrate=True`` (``biofilm figure s3
--calibrate``) J_0 of B and C is also fitted so that r_b(t) matches model A's over
t = 0-50 h in least squares, the fitted values are printed beside the paper's, and the
calibrated figure is drawn into ``s3_calibrated.png``. Model A is the Lagrangian solver's
kinematic mode; if it cannot be imported, A is left out and the figure says so.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

SNAP_EVERY = 0.5                    # 5 h


def _draw(out_png, runs, params, *, title, quick):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from comparisons.figures._quick import save, subplots
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    from chemomech import Scales

    sc = Scales()
    fig, axes = subplots(quick, 1, 4, figsize=(18, 4.6))
    norm = Normalize(0, sc.to_h(5.0))
    cmap = plt.cm.viridis
    for ax, name in zip(axes[:3], ("A", "B", "C")):
        ds = runs.get(name)
        ax.set(xlabel="r (mm)", ylabel="c(r, z = 0) / K", title=f"({name}) model {name}")
        if ds is None:
            ax.text(0.5, 0.5, "model A unavailable\n(lagrangian solver not importable)", ha="center",
                    transform=ax.transAxes)
            continue
        taus = ds.tau.values
        K = params[name]["K"]
        for t in np.arange(0.0, taus[-1] + 1e-9, SNAP_EVERY):
            k = int(np.argmin(np.abs(taus - t)))
            if name == "A":
                r, c = ds.r.values[k], ds.c.values[k]
            else:
                inside = ds.r.values < float(ds.r_b[k])
                r, c = ds.r.values[inside], ds.c_surface.values[k][inside]
            ax.plot(sc.to_mm(r), c / K, color=cmap(norm(sc.to_h(taus[k]))), lw=1.2)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes[2], label="t (h)")
    ax = axes[3]
    for name, sty in (("A", "k-"), ("B", "C0--"), ("C", "C1-.")):
        ds = runs.get(name)
        if ds is not None:
            ax.plot(sc.to_h(ds.tau), sc.to_mm(ds.r_b), sty, label=f"model {name}")
    ax.set(xlabel="t (h)", ylabel="r_b (mm)", title="(D) biofilm radius")
    ax.legend(fontsize=8)
    lines = [params[n]["text"] for n in ("A", "B", "C") if n in params]
    fig.suptitle(title + ("   [quick]" if quick else "") + "\n" + "\n".join(lines), fontsize=8)
    # quick: room for the four-line suptitle and, after (C), its colour bar's labels
    save(fig, out_png, dpi=130, quick=quick, margins=dict(top=0.6, wspace=1.1))
    plt.close(fig)


def _write_data(path, runs, extra_attrs):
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
    out = xr.Dataset(data, coords=coords)
    out.attrs.update(extra_attrs)
    write_atomic(out, path)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, calibrate: bool = False, **opts) -> dict:
    """Draw Fig. S3 (and with ``calibrate`` the calibrated version); returns the numbers."""
    from chemomech import reduced_model_parameters
    from comparisons.calibration import PAPER_UPTAKE, calibrate_uptake, model_a_available, model_a_run
    from comparisons.agar import parameter_text, scene_parameters, scene_run

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    mp = reduced_model_parameters()
    runs = {"A": model_a_run(out_dir, quick=quick) if model_a_available() else None,
            "B": scene_run(out_dir, "B", quick=quick, progress=progress),
            "C": scene_run(out_dir, "C", quick=quick, progress=progress)}
    textA = (f"A (reduced 2D, Lagrangian kinematic): K = {mp.half_rate:g}, Q_0 = {mp.uptake_rate:g}, "
             f"a_c^-2 = {mp.rim_width ** -2:.3g}, D = {mp.diffusivity:.4g}, c = 1 at the rim")
    params = {"A": {"K": mp.half_rate, "text": textA}}
    for n in ("B", "C"):
        p = scene_parameters(n)
        params[n] = {"K": p.half_rate, "text": parameter_text(p, n)}
    _draw(out_dir / "s3.png", runs, params, title="Fig. S3 with the paper's J_0", quick=quick)
    rb5 = {n: (float(ds.r_b[-1]) if ds is not None else None) for n, ds in runs.items()}
    _write_data(out_dir / "s3.nc", runs, {"description": "Fig. S3 with the paper's J_0 (dimensionless)",
                                          "quick": int(quick), "model_A_available": int(runs["A"] is not None),
                                          **{f"parameters_{n}": v["text"] for n, v in params.items()}})
    summary = {"r_b_50h": rb5, "model_A_available": runs["A"] is not None}
    print("Fig. S3 (paper: A and B nearly identical with J_0 calibrated; C keeps a rich rim, centre ~ t^-1/2)")
    print("  r_b(50 h) in mm: " + ", ".join(f"{n} {2 * v:.3f}" for n, v in rb5.items() if v is not None))
    if runs["A"] is None:
        print("  model A (lagrangian kinematic mode) not available: drawn without it")
    if calibrate:
        if runs["A"] is None:
            print("  --calibrate needs model A (lagrangian); skipped")
            return summary
        cal_runs = {"A": runs["A"]}
        cal = {}
        for n in ("B", "C"):
            J, ds, info = calibrate_uptake(out_dir, n, runs["A"], quick=quick, progress=progress)
            cal_runs[n] = ds
            cal[n] = info
            p = info["params"]
            params[n] = {"K": p.half_rate, "text": parameter_text(p, n + " (J_0 fitted to A)")}
            print(f"  model {n}: fitted J_0 = {J:.4g} (paper {PAPER_UPTAKE[n]}); rms r_b misfit to A "
                  f"{info['rms_misfit_fit']:.3g} (paper's J_0: {info['rms_misfit_paper']:.3g})")
        _draw(out_dir / "s3_calibrated.png", cal_runs, params, title="Fig. S3 with J_0 of B and C fitted to "
              "model A's r_b(t) (least squares, t = 0-50 h)", quick=quick)
        _write_data(out_dir / "s3_calibrated.nc", cal_runs,
                    {"description": "Fig. S3 with fitted J_0", "quick": int(quick),
                     **{f"J0_fit_{n}": cal[n]["J0_fit"] for n in cal},
                     **{f"rms_misfit_{n}": cal[n]["rms_misfit_fit"] for n in cal}})
        summary["calibration"] = {n: {k: v for k, v in info.items() if k != "params"} for n, info in cal.items()}
        summary["r_b_50h_calibrated"] = {n: float(ds.r_b[-1]) for n, ds in cal_runs.items()}
    return summary


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
