"""Main Fig. 3: stresses and anisotropy versus r for xi = 20 and 4 (A-C), and the xi sweep at t = 30 h (D-F).

A-C: |sigma_tt|, |sigma_rr| (kPa) and alpha = (s_tt - s_rr)/(s_tt + s_rr) versus r (mm)
at t = 10, 20, 30, 40, 50 h for xi = 20 (left) and xi = 4 (right). D: sigma_tt/sigma_tt(0)
and alpha versus r/r_b at t = 30 h for xi = e^0.7 ... e^4.7, r* (largest hoop compression)
marked. E: r*/r_b and alpha* = alpha(r*) versus xi. F: |sigma_tt| at r*, at the edge and
at the centre versus xi (the paper: edge above centre -> radial patterns start near the
edge, the transition near 0.7 % agar, i.e. xi ~ 20). The sweep runs serially.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "fig3"
TIMES_H = (10, 20, 30, 40, 50)
T_SWEEP_H = 30.0


def _sweep(xis, tau, nodes, progress, cache, scheduler=None):
    """The xi sweep through the shared sweep runner (parallel, cached in ``cache``)."""
    from comparisons.studies import lagrangian_profile
    from comparisons.sweep import run_sweep
    from comparisons.analysis import max_hoop_compression

    runs = run_sweep(lagrangian_profile, [dict(friction=float(xi), tau=tau, nodes=nodes) for xi in xis],
                     cache_dir=cache, scheduler=scheduler, progress=progress, desc="fig3 xi sweep")
    rows, profiles = [], {}
    for xi, d in zip(xis, runs):
        r, stt, alpha = (np.asarray(d[k]) for k in ("r", "sigma_tt", "anisotropy"))
        rs, ss, als = max_hoop_compression(r, stt, alpha)
        rb = d["r_b"]
        rows.append((xi, rs / rb, als, ss, -float(stt[-1]), -float(stt[0]), rb))
        profiles[xi] = (r / rb, stt / stt[0], alpha, rs / rb)
    return np.array(rows), profiles


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech import ModelParameters, Scales
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save
    from lagrangian import solve

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    nodes = 51 if quick else 101
    taus = [float(sc.from_h(h)) for h in TIMES_H]
    runs = {xi: solve(ModelParameters(friction=xi), tau_end=5.0, save_every=0.5, nodes=nodes, progress=progress)
            .sel(tau=taus, method="nearest") for xi in (20.0, 4.0)}
    tau30 = float(sc.from_h(T_SWEEP_H))
    xi_curves = np.exp([0.7, 1.7, 2.7, 3.7, 4.7])
    xi_sweep = np.exp(np.linspace(0.7, 5.3, 6 if quick else 19))
    cache = out_dir / "cache" / ("fig3-quick" if quick else "fig3")
    scheduler = opts.get("scheduler")
    _, profiles = _sweep(xi_curves, tau30, nodes, progress, cache, scheduler)
    table, _ = _sweep(xi_sweep, tau30, nodes, progress, cache, scheduler)

    fig, ax = plt.subplots(3, 4, figsize=(17, 11))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(TIMES_H)))
    for j, (xi, ds) in enumerate(runs.items()):
        for h, col in zip(TIMES_H, colors):
            d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
            r = sc.to_mm(d.r.values)
            ax[0, j].plot(r, -sc.to_kPa(d.sigma_tt.values), color=col, label=f"{h} h")
            ax[1, j].plot(r, -sc.to_kPa(d.sigma_rr.values), color=col)
            ax[2, j].plot(r, d.anisotropy.values, color=col)
        ax[0, j].set(title=f"A: |sigma_tt|, xi = {xi:g}", ylabel="|sigma_tt| (kPa)")
        ax[1, j].set(title=f"B: |sigma_rr|, xi = {xi:g}", ylabel="|sigma_rr| (kPa)")
        ax[2, j].set(title=f"C: anisotropy, xi = {xi:g}", ylabel="alpha", xlabel="r (mm)")
        ax[0, j].legend(fontsize=7)
    cmap = plt.cm.cool
    for k, (xi, (x, s, a, xs)) in enumerate(profiles.items()):
        col = cmap(k / (len(profiles) - 1))
        ax[0, 2].plot(x, s, color=col, label=f"xi = {xi:.3g}")
        ax[0, 2].axvline(xs, color=col, ls=":", lw=0.8)
        ax[1, 2].plot(x, a, color=col)
        ax[1, 2].axvline(xs, color=col, ls=":", lw=0.8)
    ax[0, 2].set(title=f"D: sigma_tt/sigma_tt(0), t = {T_SWEEP_H:g} h", xlabel="r/r_b")
    ax[1, 2].set(title="D: alpha (dotted: r*)", xlabel="r/r_b", ylabel="alpha")
    ax[0, 2].legend(fontsize=7)
    xi, rstar, astar, sstar, sedge, scen = table[:, 0], table[:, 1], table[:, 2], table[:, 3], table[:, 4], table[:, 5]
    ax[2, 2].semilogx(xi, rstar, "k-", label="r*/r_b")
    ax[2, 2].semilogx(xi, astar, "m-", label="alpha*")
    ax[2, 2].set(title=f"E: t = {T_SWEEP_H:g} h", xlabel="xi")
    ax[2, 2].legend(fontsize=8)
    ax[0, 3].loglog(xi, sc.to_kPa(sstar), "k-", label="|sigma_tt| at r*")
    ax[0, 3].loglog(xi, sc.to_kPa(sedge), "k:", label="edge")
    ax[0, 3].loglog(xi, sc.to_kPa(scen), "k--", label="centre")
    ax[0, 3].set(title=f"F: t = {T_SWEEP_H:g} h", xlabel="xi", ylabel="|sigma_tt| (kPa)")
    ax[0, 3].legend(fontsize=8)
    ax[1, 3].axis("off")
    ax[2, 3].axis("off")
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick, layout={})
    plt.close(fig)

    data = xr.Dataset({"r_star_over_rb": ("xi", rstar), "alpha_star": ("xi", astar),
                       "sigma_tt_star": ("xi", -sstar), "sigma_tt_edge": ("xi", -sedge),
                       "sigma_tt_center": ("xi", -scen), "r_b": ("xi", table[:, 6])}, coords={"xi": xi})
    data.attrs.update(time_h=T_SWEEP_H, note="stresses dimensionless (G_b = 1 kPa); xi sweep of main Fig. 3E-F")
    write_atomic(data, out_dir / f"{NAME}.nc")
    cross = None
    diff = sedge - scen
    idx = np.where(np.sign(diff[:-1]) != np.sign(diff[1:]))[0]
    if idx.size:
        i = idx[0]
        cross = float(np.exp(np.interp(0.0, [diff[i], diff[i + 1]] if diff[i] < diff[i + 1] else [diff[i + 1], diff[i]],
                                       [np.log(xi[i]), np.log(xi[i + 1])] if diff[i] < diff[i + 1]
                                       else [np.log(xi[i + 1]), np.log(xi[i])])))
    print(f"{NAME}: stresses at t = {T_SWEEP_H:g} h versus xi = {xi.min():.3g}..{xi.max():.3g}")
    print(f"  r*/r_b from {rstar[0]:.3f} (xi = {xi[0]:.3g}) to {rstar[-1]:.3f} (xi = {xi[-1]:.3g}); "
          f"alpha* from {astar[0]:.3f} to {astar[-1]:.3f}")
    print(f"  |sigma_tt| edge vs centre cross at xi = {cross if cross is None else round(cross, 2)} "
          "(paper: the morphology transition near 0.7 % agar, fitted xi = 20)")
    for x_, d in runs.items():
        last = d.isel(tau=-1)
        print(f"  xi = {x_:g}, t = 50 h: |sigma_tt|(0) = {-float(last.sigma_tt[0]):.3g} kPa, "
              f"edge {-float(last.sigma_tt[-1]):.3g} kPa, max alpha {float(last.anisotropy.max()):.3f}")
    return {"xi": xi.tolist(), "r_star_over_rb": rstar.tolist(), "alpha_star": astar.tolist(),
            "edge_centre_crossing_xi": cross}


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
