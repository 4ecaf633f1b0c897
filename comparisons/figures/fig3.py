"""Main Fig. 3: stresses and anisotropy versus r for xi = 20 and 4 (A-C), and the xi sweep at t = 30 h (D-F).

A-C: |sigma_tt|, |sigma_rr| (kPa) and alpha = (s_tt - s_rr)/(s_tt + s_rr) versus r (mm)
at t = 10, 20, 30, 40, 50 h for xi = 20 (left) and xi = 4 (right). D: sigma_tt/sigma_tt(0)
and alpha versus r/r_b at t = 30 h for xi = e^0.7 ... e^4.7, r* (largest hoop compression)
marked. E: r*/r_b and alpha* = alpha(r*) versus xi. F: |sigma_tt| at r*, at the edge and
at the centre versus xi (the paper: edge above centre -> radial patterns start near the
edge, the transition near 0.7 % agar, i.e. xi ~ 20: the grey dashed line at the paper's
fitted xi = 20). F's insets (drawn below F, where the paper has them inside it): the biofilm
from above at the lowest and highest xi of D, coloured by |sigma_tt|/max |sigma_tt| with r*
ringed: computed from the same runs, not the paper's drawn wrinkles (the flat model has
none; fig4 draws the wrinkled runs). The sweep runs serially.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "fig3"
TIMES_H = (10, 20, 30, 40, 50)
T_SWEEP_H = 30.0
#: the friction the paper fits on 0.7 % agar, where the experiments switch from edge-first to centre-first wrinkles (F's grey line)
XI_07 = 20.0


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


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """The runs: profiles at xi = 20 and 4 at `TIMES_H` ("xi20", "xi4"), the xi curves of panel D
    ("profiles") and the xi sweep of E-F ("sweep"), each a Dataset; the sweeps cached in ``out_dir/cache``."""
    import xarray as xr

    from chemomech import ModelParameters, Scales
    from lagrangian import solve

    out_dir = Path(out_dir)
    sc = Scales()
    nodes = 51 if quick else 101
    taus = [float(sc.from_h(h)) for h in TIMES_H]
    runs = {xi: solve(ModelParameters(friction=xi), tau_end=5.0, save_every=0.5, nodes=nodes, progress=progress)
            .sel(tau=taus, method="nearest") for xi in (20.0, 4.0)}
    tau30 = float(sc.from_h(T_SWEEP_H))
    xi_curves = np.exp([0.7, 1.7, 2.7, 3.7, 4.7])
    xi_sweep = np.exp(np.linspace(0.7, 5.3, 6 if quick else 19))
    cache = out_dir / "cache" / ("fig3-quick" if quick else "fig3")
    _, profiles = _sweep(xi_curves, tau30, nodes, progress, cache, scheduler)
    table, _ = _sweep(xi_sweep, tau30, nodes, progress, cache, scheduler)
    prof = xr.Dataset({k: (("xi", "node"), np.array([p[j] for p in profiles.values()]))
                       for j, k in enumerate(("r_over_rb", "sigma_tt_over_centre", "alpha"))},
                      coords={"xi": list(profiles)})
    prof["r_star_over_rb"] = ("xi", np.array([p[3] for p in profiles.values()]))
    names = ("r_star_over_rb", "alpha_star", "sigma_tt_star", "sigma_tt_edge", "sigma_tt_center", "r_b")
    sweep = xr.Dataset({k: ("xi", table[:, j + 1]) for j, k in enumerate(names)}, coords={"xi": table[:, 0]})
    sweep.attrs.update(time_h=T_SWEEP_H, note="stresses dimensionless (G_b = 1 kPa); xi sweep of main Fig. 3E-F; "
                       "sigma_tt_star as max_hoop_compression gives it, "
                       "sigma_tt_edge and sigma_tt_center the magnitudes -sigma_tt")
    return {"xi20": runs[20.0], "xi4": runs[4.0], "profiles": prof, "sweep": sweep,
            "meta": xr.Dataset(attrs=dict(quick=int(quick)))}


def draw(data, fig=None):
    """Panels A-F from `compute`'s Datasets."""
    import matplotlib.pyplot as plt

    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    fig, ax = style.figure(fig, 3, 4, figsize=(17, 11), quick=bool(data["meta"].attrs.get("quick")))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(TIMES_H)))
    for j, (xi, ds) in enumerate(((20.0, data["xi20"]), (4.0, data["xi4"]))):
        for h, col in zip(TIMES_H, colors):
            d = ds.sel(tau=float(sc.from_h(h)), method="nearest")
            r = sc.to_mm(d.r.values)
            ax[0, j].plot(r, -sc.to_kPa(d.sigma_tt.values), color=col, label=f"{h} h")
            ax[1, j].plot(r, -sc.to_kPa(d.sigma_rr.values), color=col)
            ax[2, j].plot(r, d.anisotropy.values, color=col)
        ax[0, j].set(title=rf"$|\sigma_{{\theta\theta}}|$, $\xi$ = {xi:g}", ylabel=r"$|\sigma_{\theta\theta}|$ (kPa)")
        ax[1, j].set(title=rf"$|\sigma_{{rr}}|$, $\xi$ = {xi:g}", ylabel=r"$|\sigma_{rr}|$ (kPa)")
        ax[2, j].set(title=rf"stress anisotropy, $\xi$ = {xi:g}", ylabel=r"$\alpha_\sigma$")
        for row, letter in enumerate("ABC"):
            ax[row, j].set_xlabel(r"$r$ (mm)")
            style.panel_letter(ax[row, j], letter)
        ax[0, j].legend(loc="best")
    cmap = plt.cm.cool
    prof = data["profiles"]
    for k, xi in enumerate(prof.xi.values):
        col = cmap(k / (prof.xi.size - 1))
        p = prof.sel(xi=xi)
        xs = float(p.r_star_over_rb)
        ax[0, 2].plot(p.r_over_rb.values, p.sigma_tt_over_centre.values, color=col, label=rf"$\xi$ = {xi:.3g}")
        ax[0, 2].axvline(xs, color=col, ls=":", lw=0.8)
        ax[1, 2].plot(p.r_over_rb.values, p.alpha.values, color=col)
        ax[1, 2].axvline(xs, color=col, ls=":", lw=0.8)
    ax[0, 2].set(title=f"$t$ = {T_SWEEP_H:g} h", xlabel=r"$r/r_\mathrm{b}$",
                 ylabel=r"$\sigma_{\theta\theta}/\sigma_{\theta\theta}^0$")
    ax[1, 2].set(title=r"$\alpha_\sigma$ (dotted: $r^*$)", xlabel=r"$r/r_\mathrm{b}$", ylabel=r"$\alpha_\sigma$")
    ax[0, 2].legend(loc="best")
    style.panel_letter(ax[0, 2], "D")
    style.panel_letter(ax[1, 2], "D")
    sw = data["sweep"]
    xi = sw.xi.values
    ax[2, 2].semilogx(xi, sw.r_star_over_rb.values, "k-", label=r"$r^*/r_\mathrm{b}$")
    ax[2, 2].semilogx(xi, sw.alpha_star.values, "m-", label=r"$\alpha_\sigma^* = \alpha_\sigma(r^*)$")
    ax[2, 2].set(title=f"$t$ = {T_SWEEP_H:g} h", xlabel=r"$\xi$", ylabel=r"$r^*/r_\mathrm{b}$, $\alpha_\sigma^*$")
    ax[2, 2].legend(loc="best")
    style.panel_letter(ax[2, 2], "E")
    ax[0, 3].loglog(xi, sc.to_kPa(sw.sigma_tt_star.values), "k-", label=r"$|\sigma_{\theta\theta}|$ at $r^*$")
    ax[0, 3].loglog(xi, sc.to_kPa(sw.sigma_tt_edge.values), "k:", label="edge")
    ax[0, 3].loglog(xi, sc.to_kPa(sw.sigma_tt_center.values), "k--", label="centre")
    ax[0, 3].axvline(XI_07, color="0.55", ls="--", lw=1.2,
                     label=rf"0.7 % agar ($\xi$ = {XI_07:g}): transition seen")
    ax[0, 3].set(title=f"$t$ = {T_SWEEP_H:g} h", xlabel=r"$\xi$", ylabel=r"$|\sigma_{\theta\theta}|$ (kPa)")
    ax[0, 3].legend(loc="upper left", fontsize=7)
    style.panel_letter(ax[0, 3], "F")
    _insets(ax[1, 3], prof)
    ax[2, 3].axis("off")
    return fig


def _insets(host, prof):
    """F's insets, below F: the biofilm seen from above at the lowest and the highest xi of D, coloured by
    |sigma_tt|/max |sigma_tt| at t = 30 h (one colour scale), r* ringed: where the first radial wrinkles form."""
    import matplotlib.pyplot as plt

    host.axis("off")
    host.set_title(r"F, insets: $|\sigma_{\theta\theta}|/\max|\sigma_{\theta\theta}|$ from above, $t$ = "
                   f"{T_SWEEP_H:g} h", fontsize=9)
    norm = plt.Normalize(0.0, 1.0)
    theta = np.linspace(0.0, 2.0 * np.pi, 121)
    mesh = None
    for k, (x0, xi) in enumerate(((0.0, prof.xi.values[0]), (0.52, prof.xi.values[-1]))):
        p = prof.sel(xi=xi)
        r = p.r_over_rb.values
        v = np.abs(p.sigma_tt_over_centre.values)
        v = v / v.max()
        ins = host.inset_axes([x0, 0.12, 0.46, 0.76])
        T, R = np.meshgrid(theta, r)
        mesh = ins.pcolormesh(R * np.cos(T), R * np.sin(T), np.repeat(v[:, None], theta.size, axis=1), cmap="magma",
                              norm=norm, shading="gouraud")
        rs = float(p.r_star_over_rb)
        ins.plot(rs * np.cos(theta), rs * np.sin(theta), "c--", lw=1.0)
        ins.plot(np.cos(theta), np.sin(theta), "k-", lw=0.8)
        ins.set(aspect="equal", xlim=(-1.05, 1.05), ylim=(-1.05, 1.05))
        ins.axis("off")
        where = "edge" if rs > 0.5 else "centre"
        ins.set_title(rf"$\xi$ = {xi:.3g}, $r^*/r_\mathrm{{b}}$ = {rs:.2f}:" + f"\n{where} first", fontsize=8)
    cb = host.figure.colorbar(mesh, ax=host, orientation="horizontal", fraction=0.06, pad=0.02, shrink=0.8)
    cb.set_label(r"$|\sigma_{\theta\theta}|/\max_r|\sigma_{\theta\theta}|$ (dashed: $r^*$)")


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.analysis import edge_centre_crossing
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=opts.get("scheduler"))
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick, layout={})
    plt.close(fig)

    sw = data["sweep"]
    xi, rstar, astar = sw.xi.values, sw.r_star_over_rb.values, sw.alpha_star.values
    sedge, scen = sw.sigma_tt_edge.values, sw.sigma_tt_center.values
    out = sw.copy()
    out["sigma_tt_star"] = -out["sigma_tt_star"]
    out["sigma_tt_edge"] = -out["sigma_tt_edge"]
    out["sigma_tt_center"] = -out["sigma_tt_center"]
    out.attrs["note"] = "stresses dimensionless (G_b = 1 kPa); xi sweep of main Fig. 3E-F"
    write_atomic(out, out_dir / f"{NAME}.nc")
    cross = edge_centre_crossing(xi, sedge, scen)
    print(f"{NAME}: stresses at t = {T_SWEEP_H:g} h versus xi = {xi.min():.3g}..{xi.max():.3g}")
    print(f"  r*/r_b from {rstar[0]:.3f} (xi = {xi[0]:.3g}) to {rstar[-1]:.3f} (xi = {xi[-1]:.3g}); "
          f"alpha* from {astar[0]:.3f} to {astar[-1]:.3f}")
    print(f"  |sigma_tt| edge vs centre cross at xi = {cross if cross is None else round(cross, 2)} "
          "(paper: the morphology transition near 0.7 % agar, fitted xi = 20)")
    for x_, key in ((20.0, "xi20"), (4.0, "xi4")):
        last = data[key].isel(tau=-1)
        print(f"  xi = {x_:g}, t = 50 h: |sigma_tt|(0) = {-float(last.sigma_tt[0]):.3g} kPa, "
              f"edge {-float(last.sigma_tt[-1]):.3g} kPa, max alpha {float(last.anisotropy.max()):.3f}")
    return {"xi": xi.tolist(), "r_star_over_rb": rstar.tolist(), "alpha_star": astar.tolist(),
            "edge_centre_crossing_xi": cross}
