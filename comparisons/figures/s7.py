"""SI Fig. S7: stage I, the self-similar edge layer (xi = 50, 100, 150) and T_1 versus xi, uniform growth.

A: u = r - R0 versus R0 at tau = 0.1, 0.2, 0.3 for xi = 50; inset: xi^{1/2} tau^{-3/2} u
versus (1 - R0)(xi/tau)^{1/2} for xi = 50, 100, 150 with the leading-order solution
g(x) = 24 i^3erfc(x/4) of 8 g'' + x g' - 3 g = 0, g'(0) = -3/2. B: T_1, the first time
u(R0 = 1/2) exceeds a threshold, versus xi on log-log axes with a slope-1 line. The SI
uses the threshold 1e-12, below what a discretised tail resolves; 1e-8 is used here
(values above it agree to < 5 % between 101 and 201 nodes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s7"
THRESHOLD = 1e-8


def g_stage1(x):
    from scipy.special import erfc

    z = np.asarray(x) / 4
    im1 = 2 / np.sqrt(np.pi) * np.exp(-z * z)
    i0 = erfc(z)
    i1 = -z * i0 + 0.5 * im1
    i2 = -(z / 2) * i1 + 0.25 * i0
    return 24 * (-(z / 3) * i2 + i1 / 6)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt
    import xarray as xr

    from chemomech import ModelParameters
    from chemomech.results import write_atomic
    from comparisons.figures._quick import save
    from lagrangian import solve
    from comparisons.analysis import stage1_duration

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    nodes = 61 if quick else 101
    taus = (0.1, 0.2, 0.3)
    runs = {xi: solve(ModelParameters(friction=xi, uniform_growth=True), tau_end=0.3, save_every=0.1, nodes=nodes,
                      grading=10, rtol=1e-6, progress=progress) for xi in (50.0, 100.0, 150.0)}
    xis = np.array([2, 5, 10, 20, 50, 100, 200] if not quick else [5, 10, 20], dtype=float)
    T1 = []
    for xi in xis:
        tau_end = min(1.0, 0.05 + 0.002 * xi)  # T_1 ~ xi/1000 here: leave a margin
        ds = solve(ModelParameters(friction=xi, uniform_growth=True), tau_end=tau_end,
                   save_every=tau_end / (300 if not quick else 100), nodes=nodes, grading=10, rtol=1e-6,
                   progress=progress)
        T1.append(stage1_duration(ds, THRESHOLD))
    T1 = np.array(T1)

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    ins = a.inset_axes([0.12, 0.45, 0.4, 0.5])
    styles = {50.0: "-", 100.0: ":", 150.0: "--"}
    colors = {0.1: "tab:blue", 0.2: "tab:green", 0.3: "tab:red"}
    xb = np.linspace(0, 6, 200)
    for xi, ds in runs.items():
        R = ds.R0.values
        for tau in taus:
            u = ds.r.sel(tau=tau, method="nearest").values - R
            if xi == 50.0:
                a.plot(R, u, color=colors[tau], label=f"tau = {tau:g}")
            ins.plot((1 - R) * np.sqrt(xi / tau), np.sqrt(xi) * tau**-1.5 * u, styles[xi], color=colors[tau], lw=1)
    ins.plot(xb, g_stage1(xb), "k", lw=0.8, label="g")
    ins.set(xlim=(0, 6), xlabel="(1-R0)(xi/tau)^1/2", ylabel="xi^1/2 tau^-3/2 u")
    ins.legend(fontsize=6)
    a.set(xlabel="R0", ylabel="u = r - R0", title="A: stage I displacement, xi = 50")
    a.legend(fontsize=8, loc="lower right")
    b.loglog(xis, T1, "o-", label=f"T_1 (u(1/2) > {THRESHOLD:g})")
    b.loglog(xis, T1[0] * xis / xis[0], "k--", label="slope 1")
    b.set(xlabel="xi", ylabel="T_1 (tau)", title="B: duration of stage I")
    b.legend(fontsize=8)
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, layout={})
    plt.close(fig)
    write_atomic(xr.Dataset({"T1": ("xi", T1)}, coords={"xi": xis}, attrs={"threshold": THRESHOLD}),
                 out_dir / f"{NAME}.nc")
    slope = float(np.polyfit(np.log(xis), np.log(T1), 1)[0])
    small = xis <= 20
    slope_small = float(np.polyfit(np.log(xis[small]), np.log(T1[small]), 1)[0])
    print(f"{NAME}: T_1 (threshold {THRESHOLD:g}) = " + ", ".join(f"xi {x:g}: {t:.4f}" for x, t in zip(xis, T1)))
    print(f"  log-log slope {slope:.3f} over all xi, {slope_small:.3f} for xi <= 20 (paper: T_1 ~ xi; "
          "leading order with its log correction: 1 - 1/ln(1/threshold) ~ 0.93)")
    return {"xi": xis.tolist(), "T1": T1.tolist(), "slope": slope, "slope_small_xi": slope_small}


if __name__ == "__main__":
    from comparisons.figures import script_main

    script_main(__file__)
