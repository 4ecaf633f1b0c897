"""SI Fig. S8: stage II with uniform growth: r_b, gamma(0), |sigma_tt| at centre and edge versus tau and xi.

Left: versus tau at xi = 20 on log-linear axes with the predicted slopes 3/4, 1/2, 1
(centre) and 1/4 (edge); right: versus xi at tau = 2 (the SI's choice) on log-log axes
with the predicted slopes -1/8, 1/4, 1/2, 1/8. Prints the measured slopes, also at
tau = 6 where the edge stress is asymptotic (at tau = 2 it is not yet: its tau-slope
there is ~0.39).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s8"
PRED_TAU = {"r_b": 0.75, "gamma(0)": 0.5, "|sigma_tt(0)|": 1.0, "|sigma_tt(edge)|": 0.25}
PRED_XI = {"r_b": -1 / 8, "gamma(0)": 1 / 4, "|sigma_tt(0)|": 1 / 2, "|sigma_tt(edge)|": 1 / 8}


def _q(ds):
    return {"r_b": ds.r_b.values, "gamma(0)": ds.vertical_stretch.isel(R0=0).values,
            "|sigma_tt(0)|": -ds.sigma_tt.isel(R0=0).values, "|sigma_tt(edge)|": -ds.sigma_tt.isel(R0=-1).values}


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech import ModelParameters
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save
    from lagrangian import solve

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    nodes = 51 if quick else 101
    run = solve(ModelParameters(friction=20.0, uniform_growth=True), tau_end=6.0, save_every=0.25, nodes=nodes,
                progress=progress)
    xis = np.array([5, 10, 20, 40, 80, 160] if not quick else [10, 20, 40], dtype=float)
    at = {}
    for tau in (2.0, 6.0):
        vals = [_q(solve(ModelParameters(friction=xi, uniform_growth=True), tau_end=tau, save_every=tau,
                         nodes=nodes, progress=progress).isel(tau=[-1])) for xi in xis]
        at[tau] = {k: np.array([v[k][0] for v in vals]) for k in PRED_XI}

    tau = run.tau.values
    q = _q(run)
    fig, axes = plt.subplots(3, 2, figsize=(10, 10))
    sel = tau >= 2.0
    slopes_tau = {}
    for row, keys in enumerate((["r_b"], ["gamma(0)"], ["|sigma_tt(0)|", "|sigma_tt(edge)|"])):
        for key, col in zip(keys, ("k", "m")):
            y = q[key]
            axes[row, 0].semilogy(tau[1:], y[1:], col, label=key)
            p = PRED_TAU[key]
            axes[row, 0].semilogy(tau[sel], y[sel][-1] * np.exp(p * (tau[sel] - tau[sel][-1])), col + ":",
                                  label=f"slope {p:g}")
            slopes_tau[key] = float(np.polyfit(tau[tau >= 4], np.log(y[tau >= 4]), 1)[0])
            z = at[2.0][key]
            axes[row, 1].loglog(xis, z, col + "o-", label=f"{key}, tau = 2")
            px = PRED_XI[key]
            axes[row, 1].loglog(xis, z[-1] * (xis / xis[-1]) ** px, col + ":", label=f"slope {px:g}")
        axes[row, 0].set(xlabel="tau", title="xi = 20, uniform growth")
        axes[row, 1].set(xlabel="xi", title="tau = 2, uniform growth")
        axes[row, 0].legend(fontsize=7)
        axes[row, 1].legend(fontsize=7)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick, layout={})
    plt.close(fig)
    data = xr.Dataset({k.replace("|", "").replace("(", "_").replace(")", ""): ("tau", v) for k, v in q.items()},
                      coords={"tau": tau})
    for t_, d in at.items():
        for k, v in d.items():
            data[f"{k.replace('|', '').replace('(', '_').replace(')', '')}_vs_xi_tau{t_:g}"] = ("xi", v)
    data = data.assign_coords(xi=xis)
    write_atomic(data, out_dir / f"{NAME}.nc")
    slopes_xi = {t_: {k: float(np.polyfit(np.log(xis), np.log(v), 1)[0]) for k, v in d.items()} for t_, d in at.items()}
    print(f"{NAME}: tau-slopes over tau in [4, 6] (predicted {PRED_TAU}):")
    print("  " + ", ".join(f"{k} {v:.3f}" for k, v in slopes_tau.items()))
    for t_, d in slopes_xi.items():
        print(f"  xi-slopes at tau = {t_:g} (predicted -1/8, 1/4, 1/2, 1/8): " + ", ".join(f"{k} {v:.3f}" for k, v in d.items()))
    return {"tau_slopes": slopes_tau, "xi_slopes": {str(k): v for k, v in slopes_xi.items()}}


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
