"""Main Fig. 2C-D: nutrient c and velocity v versus r over time (xi = 20), with the 0.7 % agar velocity data.

Panel C: c versus r (mm) at t = 1, 6, 16, 30, 50 h, the active growth zone c > 0.5
shaded. Panel D: v (um/min) versus r (mm) at the same times; the measured velocity
profiles of a biofilm on 0.7 % agar (``comparisons/data/fei2021/velocity_profile_agar0.7_t{1,6,16}h.csv``, shipped with the package,
mean +- std) drawn as bands at 1, 6 and 16 h. Prints the normalised mean squared
distance (MSD) of the Methods ("Fitting parameters from the velocity profiles") for
the three published times (the paper fitted 40 times and found its minimum at
xi = 20, Q_0 = 2).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "fig2"
TIMES_H = (1, 6, 16, 30, 50)
DATA_TIMES_H = (1, 6, 16)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt
    from comparisons.figures._quick import save

    from chemomech import ModelParameters, Scales
    from chemomech.results import write_atomic
    from lagrangian import solve
    from comparisons.analysis import fei2021_dir, read_velocity_profile, velocity_msd

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data_dir = fei2021_dir()
    sc = Scales()
    params = ModelParameters()
    ds = solve(params, tau_end=5.0, save_every=0.1 if quick else 0.05, nodes=51 if quick else 101,
               progress=progress)
    taus = [float(sc.from_h(h)) for h in TIMES_H]
    sel = ds.sel(tau=taus, method="nearest")
    fit = velocity_msd(ds, DATA_TIMES_H, sc, data_dir)

    fig, (axc, axv) = plt.subplots(1, 2, figsize=(10, 4))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(TIMES_H)))
    for h, col in zip(TIMES_H, colors):
        d = sel.sel(tau=float(sc.from_h(h)), method="nearest")
        r = sc.to_mm(d.r.values)
        axc.plot(r, d.c.values, color=col, label=f"{h} h")
        axc.fill_between(r, 0, 1, where=d.c.values > 0.5, color="0.6", alpha=0.15, lw=0)
        axv.plot(r, sc.velocity_um_per_min(d.v.values), ":", color=col, lw=2, label=f"model {h} h")
        if h in DATA_TIMES_H:
            re, ve, se = read_velocity_profile(h, data_dir)
            axv.plot(re, ve, "-", color=col, lw=1)
            axv.fill_between(re, ve - se, ve + se, color=col, alpha=0.25, lw=0)
    axc.set(xlabel="r (mm)", ylabel="nutrient c / c(r_b)", ylim=(0, 1.02), title="C: nutrient (c > 0.5 shaded)")
    axv.set(xlabel="r (mm)", ylabel="v (um/min)", title="D: radial velocity (bands: 0.7% agar data)")
    axc.legend(fontsize=8)
    axv.legend(fontsize=8)
    fig.suptitle(f"xi = {params.friction:g}, Q_0 = {params.uptake_rate:g}; normalised MSD = {fit['msd']:.4f}")
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, layout={})
    plt.close(fig)
    out = sel.copy()
    out.attrs["normalised_msd"] = fit["msd"]
    out.attrs["velocity_data"] = str(data_dir / "velocity_profile_agar0.7_t{1,6,16}h.csv")
    write_atomic(out, out_dir / f"{NAME}.nc")

    rb_mm = {h: float(sc.to_mm(sel.r_b.sel(tau=float(sc.from_h(h)), method="nearest"))) for h in TIMES_H}
    zone = {}
    for h in TIMES_H:
        d = sel.sel(tau=float(sc.from_h(h)), method="nearest")
        r = sc.to_mm(d.r.values)
        inside = r[d.c.values > 0.5]
        zone[h] = float(r[-1] - inside.min()) if inside.size else 0.0
    print(f"{NAME}: xi = {params.friction:g}, Q_0 = {params.uptake_rate:g}, a_c = {params.rim_width:g}")
    print(f"  normalised MSD vs 0.7% agar velocity profiles at {DATA_TIMES_H} h: {fit['msd']:.4f} "
          f"(per time: {', '.join(f'{h} h {v:.4f}' for h, v in fit['per_time'].items())})")
    print("  r_b (mm): " + ", ".join(f"{h} h {v:.2f}" for h, v in rb_mm.items()))
    print("  width of the active zone c > 0.5 (mm; paper: a_c ~ 1 mm after ~15 h): "
          + ", ".join(f"{h} h {v:.2f}" for h, v in zone.items()))
    return {"msd": fit["msd"], "msd_per_time": fit["per_time"], "r_b_mm": rb_mm, "active_zone_mm": zone}


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
