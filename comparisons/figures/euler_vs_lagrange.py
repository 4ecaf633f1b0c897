"""Eulerian phase-field solver versus the Lagrangian reference: r_b(t) and profiles at xi = 20 and 4.

For each friction (rows), the top panels overlay the two solvers: the biofilm
radius r_b(t) and, at several times, the radial velocity v, the nutrient c, the
hoop and radial stresses sigma_tt, sigma_rr and the thickness h = gamma H
versus the lab radius r; the panels below show Eulerian minus Lagrangian (the
Lagrangian fields interpolated to the Eulerian lab grid, inside both biofilms).
The paper solves only the Lagrangian form (SI IID); the Eulerian form is its
"phase field approach" (docs/model.md section 6).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "euler-vs-lagrange"
#: `figure all`'s cost hint (larger starts earlier): a long figure, its polar runs beside merge's compile
COST = 3
FIELDS = (("v", r"$v$ (µm/min)"), ("c", r"$\tilde c = c / c_0$"), ("sigma_tt", r"$\sigma_{\theta\theta}$ (kPa)"),
          ("sigma_rr", r"$\sigma_{rr}$ (kPa)"), ("vertical_stretch", r"thickness $h = \gamma H$ (µm)"))
FRICTIONS = (20.0, 4.0)


def _convert(name, values, sc):
    if name == "v":
        return sc.velocity_um_per_min(values)
    if name.startswith("sigma"):
        return sc.to_kPa(values)
    if name == "vertical_stretch":
        return sc.thickness_to_um(values)
    return np.asarray(values)


def _run(friction, tau_end, quick, progress):
    from chemomech import ModelParameters
    from lagrangian import solve as lsolve

    from ..predict import eulerian_solve as esolve, expected_radius

    params = ModelParameters(friction=friction)
    lag = lsolve(params, tau_end=tau_end, save_every=0.1)
    from ._quick import polar_backend

    kw = dict(backend=polar_backend(quick))
    if quick:  # coarse: dr ~ 0.04 and eps = dr (the default row is dr = eps = 0.03); the domain is sized
        # as for eps = 0.08, a margin wider than the run needs
        from eulerian.solver import _default_domain

        kw["domain"] = _default_domain(params, tau_end, 0.08, expected_radius(params, tau_end))
        kw["cells"] = int(np.ceil(kw["domain"] / 0.04))
    eul = esolve(params, tau_end=tau_end, save_every=0.1, progress=progress, **kw)
    return lag, eul


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Both solvers at xi = 20 and 4: ``lagrangian_xi20``, ``eulerian_xi20``, ... (their result Datasets) and
    "meta" (the profile times, quick)."""
    import xarray as xr

    tau_end = 0.5 if quick else 3.0
    times = (0.25, 0.5) if quick else (1.0, 2.0, 3.0)
    out = {}
    for xi in FRICTIONS:
        out[f"lagrangian_xi{xi:g}"], out[f"eulerian_xi{xi:g}"] = _run(xi, tau_end, quick, progress)
    out["meta"] = xr.Dataset(attrs=dict(quick=int(quick), tau_end=tau_end, times=list(times)))
    return out


def _compare(lag, eul, tau):
    """At ``tau``: the Eulerian lab grid inside both biofilms, and per field the Eulerian and Lagrangian values."""
    e = eul.sel(tau=tau, method="nearest")
    ll = lag.sel(tau=tau, method="nearest")
    r = eul["r"].values
    inside = (e["phase"].values >= 0.5) & (r <= float(ll["r_b"]))
    return e, ll, r, inside, {name: (e[name].values[inside], np.interp(r[inside], ll["r"].values, ll[name].values))
                              for name, _ in FIELDS}


def draw(data, fig=None):
    """For each friction (rows): r_b(t) and the profiles of both solvers (top) and their differences (below)."""
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    m = data["meta"].attrs
    quick, times = bool(m["quick"]), tuple(np.atleast_1d(m["times"]))
    fig, axes = style.figure(fig, 4, 6, figsize=(22, 12.5), quick=quick, sharex="col",
                             gridspec_kw=dict(height_ratios=[2, 1, 2, 1]))
    colors = plt.cm.viridis(np.linspace(0.1, 0.85, len(times)))
    letters = iter("ABCDEFGHIJKLMNOPQRSTUVWX")
    for k, xi in enumerate(FRICTIONS):
        lag, eul = data[f"lagrangian_xi{xi:g}"], data[f"eulerian_xi{xi:g}"]
        top, bot = axes[2 * k], axes[2 * k + 1]
        t_h = sc.to_h(eul["tau"].values)
        rb_l = lag["r_b"].interp(tau=eul["tau"]).values
        rb_e = eul["r_b"].values
        top[0].plot(t_h, sc.to_mm(rb_l), "k-", label="Lagrangian")
        top[0].plot(t_h, sc.to_mm(rb_e), "r--", label="Eulerian")
        top[0].set_ylabel(f"$\\xi$ = {xi:g}\n" + r"$r_\mathrm{b}$ (mm)")
        top[0].legend(loc="best")
        bot[0].plot(t_h, 100 * (rb_e / rb_l - 1), "r-")
        bot[0].set_ylabel(r"$r_\mathrm{b}$ rel. diff. (%)")
        bot[0].set_xlabel(r"$t$ (h)")
        for j, tau in enumerate(times):
            e, ll, r, inside, vals = _compare(lag, eul, tau)
            for col, (name, label) in enumerate(FIELDS, start=1):
                got, ref = vals[name]
                top[col].plot(sc.to_mm(ll["r"].values), _convert(name, ll[name].values, sc), "-",
                              color=colors[j], label=f"{sc.to_h(tau):.0f} h" if col == 1 else None)
                top[col].plot(sc.to_mm(r[inside]), _convert(name, got, sc), "--", color=colors[j])
                bot[col].plot(sc.to_mm(r[inside]), _convert(name, got, sc) - _convert(name, ref, sc),
                              "-", color=colors[j])
                top[col].set_ylabel(label)
                bot[col].set_ylabel("Euler - Lagrange")
                bot[col].set_xlabel(r"$r$ (mm)")
        top[1].legend(title="solid: Lagrangian\ndashed: Eulerian", loc="best")
        for a_top, a_bot in zip(top, bot):
            letter = next(letters)
            style.panel_letter(a_top, letter)
            style.panel_letter(a_bot, letter + "'")
    fig.suptitle("Eulerian phase field (dashed) vs Lagrangian (solid)" + (" [quick]" if quick else ""))
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Run both solvers at xi = 20 and 4, draw the comparison, write NAME.png and NAME.nc."""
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
    png = out_dir / f"{NAME}.png"
    save(fig, png, dpi=90 if quick else 120, quick=quick, layout={})
    plt.close(fig)
    m = data["meta"].attrs
    tau_end, times = m["tau_end"], tuple(np.atleast_1d(m["times"]))
    r_plot = np.linspace(0.0, 6.5, 651)
    summary, rows = {}, []
    for xi in FRICTIONS:
        lag, eul = data[f"lagrangian_xi{xi:g}"], data[f"eulerian_xi{xi:g}"]
        rb_l = lag["r_b"].interp(tau=eul["tau"]).values
        rb_e = eul["r_b"].values
        eps = eul.attrs["interface_width"]
        prof = {name: np.full((2, len(times), r_plot.size), np.nan) for name, _ in FIELDS}
        for j, tau in enumerate(times):
            e, _, r, inside, vals = _compare(lag, eul, tau)
            for name, _ in FIELDS:
                got, ref = vals[name]
                prof[name][0, j] = np.interp(r_plot, r[inside], got, left=np.nan, right=np.nan)
                prof[name][1, j] = np.interp(r_plot, r[inside], ref, left=np.nan, right=np.nan)
                interior = r[inside] < float(e["r_b"]) - 4 * eps
                if interior.any():
                    err = float(np.max(np.abs(got[interior] - ref[interior])) / np.max(np.abs(ref)))
                    key = f"xi{xi:g}_{name}_max_rel_diff_interior"
                    summary[key] = max(summary.get(key, 0.0), err)
        summary[f"xi{xi:g}_r_b_end_mm_lagrangian"] = float(sc.to_mm(rb_l[-1]))
        summary[f"xi{xi:g}_r_b_end_mm_eulerian"] = float(sc.to_mm(rb_e[-1]))
        summary[f"xi{xi:g}_r_b_max_rel_diff"] = float(np.max(np.abs(rb_e / rb_l - 1)))
        summary[f"xi{xi:g}_eulerian_wall_s"] = float(eul.attrs["wall_time_s"])
        rows.append(xr.Dataset(
            {"r_b_eulerian": (("tau",), rb_e), "r_b_lagrangian": (("tau",), rb_l),
             **{f"{n}_eulerian": (("tau_profile", "r"), prof[n][0]) for n, _ in FIELDS},
             **{f"{n}_lagrangian": (("tau_profile", "r"), prof[n][1]) for n, _ in FIELDS}},
            coords={"tau": eul["tau"].values, "tau_profile": list(times), "r": r_plot}).expand_dims(friction=[xi]))
        rows[-1].attrs[f"eulerian_cells_xi{xi:g}"] = int(eul.attrs["cells"])
        rows[-1].attrs[f"eulerian_interface_width_xi{xi:g}"] = float(eps)
    ds = xr.concat(rows, dim="friction", combine_attrs="drop_conflicts")
    ds.attrs.update({k: v for r_ in rows for k, v in r_.attrs.items()})
    ds.attrs["units"] = "dimensionless (scales in chemomech.Scales: 2 mm, 10 h, 1 kPa, 50 um)"
    write_atomic(ds, out_dir / f"{NAME}.nc")
    print(f"{NAME}: r_b at {sc.to_h(tau_end):.0f} h (the paper solves the Lagrangian form only):")
    for xi in FRICTIONS:
        print(f"  xi = {xi:g}: Lagrangian {summary[f'xi{xi:g}_r_b_end_mm_lagrangian']:.3f} mm, "
              f"Eulerian {summary[f'xi{xi:g}_r_b_end_mm_eulerian']:.3f} mm, "
              f"max |rel diff| over t {100 * summary[f'xi{xi:g}_r_b_max_rel_diff']:.2f}%")
    print(f"  wrote {png}")
    return summary
