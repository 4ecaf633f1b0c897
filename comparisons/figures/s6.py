"""SI Fig. S6: the six fields c, v, gamma, |sigma_tt|, |sigma_rr| and alpha versus r over time (xi = 20).

Parameters as in main Fig. 2C-D (SI Table S2). Colour = time (0-50 h). Prints the three
kinematic stages' signature: at early times only the edge moves (v(r_b/2)/v(r_b) small),
then v ~ r (stage II), then the centre slows (stage III).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s6"


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt
    from comparisons.figures._quick import save

    from chemomech import ModelParameters, Scales
    from chemomech.results import write_atomic
    from lagrangian import solve

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    ds = solve(ModelParameters(), tau_end=5.0, save_every=0.5 if quick else 0.25, nodes=51 if quick else 101,
               progress=progress)
    panels = [("c", "nutrient c", lambda d: d.c.values),
              ("v", "v (um/min)", lambda d: sc.velocity_um_per_min(d.v.values)),
              ("vertical_stretch", "gamma (thickness / H)", lambda d: d.vertical_stretch.values),
              ("sigma_tt", "|sigma_tt| (kPa)", lambda d: -sc.to_kPa(d.sigma_tt.values)),
              ("sigma_rr", "|sigma_rr| (kPa)", lambda d: -sc.to_kPa(d.sigma_rr.values)),
              ("anisotropy", "alpha", lambda d: d.anisotropy.values)]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    cmap = plt.cm.plasma
    n = ds.tau.size
    for k in range(n):
        d = ds.isel(tau=k)
        r = sc.to_mm(d.r.values)
        for ax, (_, label, f) in zip(axes.flat, panels):
            ax.plot(r, f(d), color=cmap(k / max(n - 1, 1)), lw=1)
    for ax, (_, label, _) in zip(axes.flat, panels):
        ax.set(xlabel="r (mm)", ylabel=label)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, float(sc.to_h(ds.tau[-1]))))
    fig.colorbar(sm, ax=axes, label="t (h)", shrink=0.8)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick)
    plt.close(fig)
    write_atomic(ds, out_dir / f"{NAME}.nc")

    stages = {}
    for h in (5, 15, 50):
        d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
        v_half = float(np.interp(0.5 * float(d.r_b), d.r.values, d.v.values))
        stages[h] = v_half / float(d.v[-1])
    print(f"{NAME}: v(r_b/2)/v(r_b) (0.5 would be v ~ r): "
          + ", ".join(f"{h} h {v:.3f}" for h, v in stages.items()))
    print(f"  gamma(0) at 50 h = {float(ds.vertical_stretch.isel(tau=-1, R0=0)):.2f}, "
          f"max |sigma_tt| = {-float(ds.sigma_tt.min()):.3g} kPa")
    return {"v_half_over_v_edge": stages}


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
