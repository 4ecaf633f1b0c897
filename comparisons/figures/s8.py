"""SI Fig. S8: stage II with uniform growth: r_b, gamma(0), |sigma_tt| at centre and edge versus tau and xi.

Left: versus tau at xi = 20 on log-linear axes with the predicted slopes 3/4, 1/2, 1
(centre) and 1/4 (edge); right: versus xi at tau = 2 (the SI's choice) on log-log axes
with the predicted slopes -1/8, 1/4, 1/2, 1/8. Panels A (r_b), B (gamma(0)) and C (|sigma_tt|
at centre and edge), left and right, as the SI's. Prints the measured slopes, also at
tau = 6 where the edge stress is asymptotic (at tau = 2 it is not yet: its tau-slope
there is ~0.39).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s8"
PRED_TAU = {"r_b": 0.75, "gamma(0)": 0.5, "|sigma_tt(0)|": 1.0, "|sigma_tt(edge)|": 0.25}
PRED_XI = {"r_b": -1 / 8, "gamma(0)": 1 / 4, "|sigma_tt(0)|": 1 / 2, "|sigma_tt(edge)|": 1 / 8}
#: the quantity's name in the data (`compute`) and its symbol on the axes
_VAR = {"r_b": "r_b", "gamma(0)": "gamma_0", "|sigma_tt(0)|": "sigma_tt_0", "|sigma_tt(edge)|": "sigma_tt_edge"}
_TEX = {"r_b": r"$r_\mathrm{b}$", "gamma(0)": r"$\gamma(0)$", "|sigma_tt(0)|": r"$|\sigma_{\theta\theta}(0)|$",
        "|sigma_tt(edge)|": r"$|\sigma_{\theta\theta}(r_\mathrm{b})|$"}
_ROWS = (["r_b"], ["gamma(0)"], ["|sigma_tt(0)|", "|sigma_tt(edge)|"])
_YLABEL = (r"$r_\mathrm{b}$ ($R_\mathrm{b0}$)", r"$\gamma(0)$", r"$|\tilde\sigma_{\theta\theta}|$ ($G_\mathrm{b}$)")


def _q(ds):
    return {"r_b": ds.r_b.values, "gamma(0)": ds.vertical_stretch.isel(R0=0).values,
            "|sigma_tt(0)|": -ds.sigma_tt.isel(R0=0).values, "|sigma_tt(edge)|": -ds.sigma_tt.isel(R0=-1).values}


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts):
    """The runs: the tau series at xi = 20 and the xi sweep at tau = 2 and 6 (uniform growth), as one Dataset."""
    import xarray as xr

    from chemomech import ModelParameters
    from lagrangian import solve

    nodes = 51 if quick else 101
    run = solve(ModelParameters(friction=20.0, uniform_growth=True), tau_end=6.0, save_every=0.25, nodes=nodes,
                progress=progress)
    xis = np.array([5, 10, 20, 40, 80, 160] if not quick else [10, 20, 40], dtype=float)
    at = {}
    for tau in (2.0, 6.0):
        vals = [_q(solve(ModelParameters(friction=xi, uniform_growth=True), tau_end=tau, save_every=tau,
                         nodes=nodes, progress=progress).isel(tau=[-1])) for xi in xis]
        at[tau] = {k: np.array([v[k][0] for v in vals]) for k in PRED_XI}
    data = xr.Dataset({_VAR[k]: ("tau", v) for k, v in _q(run).items()}, coords={"tau": run.tau.values})
    for t_, d in at.items():
        for k, v in d.items():
            data[f"{_VAR[k]}_vs_xi_tau{t_:g}"] = ("xi", v)
    data = data.assign_coords(xi=xis)
    data.attrs["quick"] = int(quick)
    return data


def draw(data, fig=None):
    """Panels A-C (rows), against tau (left) and xi (right), from `compute`'s Dataset."""
    from comparisons import style

    fig, axes = style.figure(fig, 3, 2, figsize=(10, 10), quick=bool(data.attrs.get("quick")))
    tau, xis = data.tau.values, data.xi.values
    sel = tau >= 2.0
    for row, keys in enumerate(_ROWS):
        for key, col in zip(keys, ("k", "m")):
            y = data[_VAR[key]].values
            axes[row, 0].semilogy(tau[1:], y[1:], col, label=_TEX[key])
            p = PRED_TAU[key]
            axes[row, 0].semilogy(tau[sel], y[sel][-1] * np.exp(p * (tau[sel] - tau[sel][-1])), col + ":",
                                  label=f"slope {p:g}")
            z = data[f"{_VAR[key]}_vs_xi_tau2"].values
            axes[row, 1].loglog(xis, z, col + "o-", label=_TEX[key] + r", $\tau$ = 2")
            px = PRED_XI[key]
            axes[row, 1].loglog(xis, z[-1] * (xis / xis[-1]) ** px, col + ":", label=f"slope {px:g}")
        axes[row, 0].set(xlabel=r"$\tau$", ylabel=_YLABEL[row], title=r"$\xi$ = 20, uniform growth")
        axes[row, 1].set(xlabel=r"$\xi$", ylabel=_YLABEL[row], title=r"$\tau$ = 2, uniform growth")
        axes[row, 0].legend(loc="best")
        axes[row, 1].legend(loc="best")
        style.panel_letter(axes[row, 0], "ABC"[row])
        style.panel_letter(axes[row, 1], "ABC"[row] + "'")
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, **opts)
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick, margins={})
    plt.close(fig)
    write_atomic(data, out_dir / f"{NAME}.nc")
    tau, xis = data.tau.values, data.xi.values
    slopes_tau = {k: float(np.polyfit(tau[tau >= 4], np.log(data[_VAR[k]].values[tau >= 4]), 1)[0]) for k in PRED_TAU}
    slopes_xi = {t_: {k: float(np.polyfit(np.log(xis), np.log(data[f"{_VAR[k]}_vs_xi_tau{t_:g}"].values), 1)[0])
                      for k in PRED_XI} for t_ in (2.0, 6.0)}
    print(f"{NAME}: tau-slopes over tau in [4, 6] (predicted {PRED_TAU}):")
    print("  " + ", ".join(f"{k} {v:.3f}" for k, v in slopes_tau.items()))
    for t_, d in slopes_xi.items():
        print(f"  xi-slopes at tau = {t_:g} (predicted -1/8, 1/4, 1/2, 1/8): " + ", ".join(f"{k} {v:.3f}" for k, v in d.items()))
    return {"tau_slopes": slopes_tau, "xi_slopes": {str(k): v for k, v in slopes_xi.items()}}
