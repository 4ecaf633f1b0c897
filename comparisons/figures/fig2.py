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


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The run at the fitted parameters ("run": its saved times at `TIMES_H`, the MSD in its attrs) and the
    measured velocity profiles ("data": one Dataset per published time, ``data_{h}``)."""
    import xarray as xr

    from chemomech import ModelParameters, Scales
    from comparisons.analysis import fei2021_dir, read_velocity_profile, velocity_msd
    from lagrangian import solve

    data_dir = fei2021_dir()
    sc = Scales()
    params = ModelParameters()
    ds = solve(params, tau_end=5.0, save_every=0.1 if quick else 0.05, nodes=51 if quick else 101,
               progress=progress)
    taus = [float(sc.from_h(h)) for h in TIMES_H]
    sel = ds.sel(tau=taus, method="nearest")
    fit = velocity_msd(ds, DATA_TIMES_H, sc, data_dir)
    sel.attrs.update(normalised_msd=fit["msd"], velocity_data=str(data_dir / "velocity_profile_agar0.7_t{1,6,16}h.csv"),
                     fig_quick=int(quick))
    for h, v in fit["per_time"].items():
        sel.attrs[f"fig_msd_{h}h"] = v
    out = {"run": sel}
    for h in DATA_TIMES_H:
        re, ve, se = read_velocity_profile(h, data_dir)
        out[f"data_{h}"] = xr.Dataset({"v": ("r", ve), "v_std": ("r", se)}, coords={"r": re},
                                      attrs={"units": "r mm, v um/min"})
    return out


def draw(data, fig=None):
    """Panels C (nutrient) and D (velocity, with the measured bands) from `compute`'s Datasets."""
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    sel = data["run"]
    fig, (axc, axv) = style.figure(fig, 1, 2, figsize=(10, 4.2), quick=bool(sel.attrs.get("fig_quick")))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(TIMES_H)))
    for h, col in zip(TIMES_H, colors):
        d = sel.sel(tau=float(sc.from_h(h)), method="nearest")
        r = sc.to_mm(d.r.values)
        axc.plot(r, d.c.values, color=col, label=f"{h} h")
        axc.fill_between(r, 0, 1, where=d.c.values > 0.5, color="0.6", alpha=0.15, lw=0)
        axv.plot(r, sc.velocity_um_per_min(d.v.values), ":", color=col, lw=2, label=f"model {h} h")
        if h in DATA_TIMES_H:
            m = data[f"data_{h}"]
            re, ve, se = m.r.values, m.v.values, m.v_std.values
            axv.plot(re, ve, "-", color=col, lw=1)
            axv.fill_between(re, ve - se, ve + se, color=col, alpha=0.25, lw=0)
    axc.set(xlabel=r"$r$ (mm)", ylabel=r"nutrient $\tilde c_\parallel$", ylim=(0, 1.02),
            title=r"nutrient ($\tilde c$ > 0.5 shaded)")
    axv.set(xlabel=r"$r$ (mm)", ylabel=r"$v$ (µm/min)", title="radial velocity (bands: 0.7 % agar data)")
    axc.legend(loc="best")
    axv.legend(loc="best")
    style.letter_panels((axc, axv), "CD")
    fig.suptitle(rf"$\xi$ = {sel.attrs['friction']:g}, $\tilde Q_0$ = {sel.attrs['uptake_rate']:g}; "
                 f"normalised MSD = {sel.attrs['normalised_msd']:.4f}")
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, layout={})
    plt.close(fig)
    sel = data["run"]
    a = sel.attrs
    out = sel.copy()
    out.attrs = {k: v for k, v in a.items() if not k.startswith("fig_")}
    write_atomic(out, out_dir / f"{NAME}.nc")

    rb_mm = {h: float(sc.to_mm(sel.r_b.sel(tau=float(sc.from_h(h)), method="nearest"))) for h in TIMES_H}
    zone = {}
    for h in TIMES_H:
        d = sel.sel(tau=float(sc.from_h(h)), method="nearest")
        r = sc.to_mm(d.r.values)
        inside = r[d.c.values > 0.5]
        zone[h] = float(r[-1] - inside.min()) if inside.size else 0.0
    per_time = {h: a[f"fig_msd_{h}h"] for h in DATA_TIMES_H}
    print(f"{NAME}: xi = {a['friction']:g}, Q_0 = {a['uptake_rate']:g}, a_c = {a['rim_width']:g}")
    print(f"  normalised MSD vs 0.7% agar velocity profiles at {DATA_TIMES_H} h: {a['normalised_msd']:.4f} "
          f"(per time: {', '.join(f'{h} h {v:.4f}' for h, v in per_time.items())})")
    print("  r_b (mm): " + ", ".join(f"{h} h {v:.2f}" for h, v in rb_mm.items()))
    print("  width of the active zone c > 0.5 (mm; paper: a_c ~ 1 mm after ~15 h): "
          + ", ".join(f"{h} h {v:.2f}" for h, v in zone.items()))
    return {"msd": a["normalised_msd"], "msd_per_time": per_time, "r_b_mm": rb_mm, "active_zone_mm": zone}
