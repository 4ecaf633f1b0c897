"""SI Fig. S6: the six fields c, v, gamma, |sigma_tt|, |sigma_rr| and alpha versus r over time (xi = 20).

Parameters as in main Fig. 2C-D (SI Table S2). Colour = time (0-50 h). Panels A-F as the SI's:
A c, B v, C gamma, D |sigma_tt|, E |sigma_rr|, F alpha. Prints the three
kinematic stages' signature: at early times only the edge moves (v(r_b/2)/v(r_b) small),
then v ~ r (stage II), then the centre slows (stage III).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s6"
#: (panel letter, y label, the drawn values of a saved time)
_PANELS = [("A", r"$\tilde c_\parallel$", lambda d, sc: d.c.values),
           ("B", r"$v$ (µm/min)", lambda d, sc: sc.velocity_um_per_min(d.v.values)),
           ("C", r"$\gamma$ (thickness / $H$)", lambda d, sc: d.vertical_stretch.values),
           ("D", r"$|\sigma_{\theta\theta}|$ (kPa)", lambda d, sc: -sc.to_kPa(d.sigma_tt.values)),
           ("E", r"$|\sigma_{rr}|$ (kPa)", lambda d, sc: -sc.to_kPa(d.sigma_rr.values)),
           ("F", r"$\alpha_\sigma$", lambda d, sc: d.anisotropy.values)]


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts):
    """The Lagrangian run of main Fig. 2C-D to tau = 5 (50 h): its result Dataset."""
    from chemomech import ModelParameters
    from lagrangian import solve

    ds = solve(ModelParameters(), tau_end=5.0, save_every=0.5 if quick else 0.25, nodes=51 if quick else 101,
               progress=progress)
    ds.attrs["quick"] = int(quick)
    return ds


def draw(ds, fig=None):
    """Panels A-F from the run `compute` returns."""
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    fig, axes = style.figure(fig, 2, 3, figsize=(13, 7), quick=bool(ds.attrs.get("quick")))
    cmap = plt.cm.plasma
    n = ds.tau.size
    for k in range(n):
        d = ds.isel(tau=k)
        r = sc.to_mm(d.r.values)
        for ax, (_, _, f) in zip(axes.flat, _PANELS):
            ax.plot(r, f(d, sc), color=cmap(k / max(n - 1, 1)), lw=1)
    for ax, (letter, label, _) in zip(axes.flat, _PANELS):
        ax.set(xlabel=r"$r$ (mm)", ylabel=label)
        style.panel_letter(ax, letter)
    if ds.attrs.get("quick"):  # no layout engine (`_quick.subplots`): room for the y labels between panels
        fig.subplots_adjust(left=0.06, right=0.95, wspace=0.32, hspace=0.3)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, float(sc.to_h(ds.tau[-1]))))
    fig.colorbar(sm, ax=axes, label=r"$t$ (h)", shrink=0.8)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    ds = compute(out_dir, quick=quick, progress=progress, **opts)
    fig = draw(ds)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick)
    plt.close(fig)
    out = ds.copy()
    out.attrs.pop("quick", None)
    write_atomic(out, out_dir / f"{NAME}.nc")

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
