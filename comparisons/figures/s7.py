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


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The runs: u = r - R0 at tau 0.1, 0.2, 0.3 for xi = 50, 100, 150 ("stage1") and T_1 versus xi ("T1")."""
    import xarray as xr

    from chemomech import ModelParameters
    from comparisons.analysis import stage1_duration
    from lagrangian import solve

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
    R = runs[50.0].R0.values
    u = np.array([[ds.r.sel(tau=tau, method="nearest").values - ds.R0.values for tau in taus] for ds in runs.values()])
    stage1 = xr.Dataset({"u": (("xi", "tau", "R0"), u)}, coords={"xi": list(runs), "tau": list(taus), "R0": R})
    stage1.attrs["quick"] = int(quick)
    return {"stage1": stage1, "T1": xr.Dataset({"T1": ("xi", np.array(T1))}, coords={"xi": xis},
                                               attrs={"threshold": THRESHOLD})}


def draw(data, fig=None):
    """Panels A (with its inset, the collapse) and B from `compute`'s Datasets."""
    from comparisons import style

    st, t1 = data["stage1"], data["T1"]
    fig, (a, b) = style.figure(fig, 1, 2, figsize=(11, 4.2), quick=bool(st.attrs.get("quick")))
    ins = a.inset_axes([0.12, 0.45, 0.4, 0.5])
    styles = {50.0: "-", 100.0: ":", 150.0: "--"}
    colors = {0.1: "tab:blue", 0.2: "tab:green", 0.3: "tab:red"}
    xb = np.linspace(0, 6, 200)
    R = st.R0.values
    for xi in st.xi.values:
        for tau in st.tau.values:
            u = st.u.sel(xi=xi, tau=tau).values
            if xi == 50.0:
                a.plot(R, u, color=colors[tau], label=rf"$\tau$ = {tau:g}")
            ins.plot((1 - R) * np.sqrt(xi / tau), np.sqrt(xi) * tau**-1.5 * u, styles[xi], color=colors[tau], lw=1)
    ins.plot(xb, g_stage1(xb), "k", lw=0.8, label="$g$")
    ins.set(xlim=(0, 6))
    ins.set_xlabel(r"$(1-\tilde R_0)(\xi/\tau)^{1/2}$", fontsize=8)
    ins.set_ylabel(r"$\xi^{1/2}\tau^{-3/2}\tilde u$", fontsize=8)
    ins.tick_params(labelsize=7)
    ins.legend(fontsize=6)
    a.set(xlabel=r"$\tilde R_0$", ylabel=r"$\tilde u = \tilde r - \tilde R_0$",
          title=r"stage I displacement, $\xi$ = 50")
    a.legend(loc="lower right")
    xis, T1 = t1.xi.values, t1.T1.values
    b.loglog(xis, T1, "o-", label=rf"$T_1$ ($\tilde u(1/2)$ > {THRESHOLD:g})")
    b.loglog(xis, T1[0] * xis / xis[0], "k--", label="slope 1")
    b.set(xlabel=r"$\xi$", ylabel=r"$T_1$ ($\tau$)", title="duration of stage I")
    b.legend(loc="best")
    style.letter_panels((a, b), "AB")
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, layout={})
    plt.close(fig)
    write_atomic(data["T1"], out_dir / f"{NAME}.nc")
    xis, T1 = data["T1"].xi.values, data["T1"].T1.values
    slope = float(np.polyfit(np.log(xis), np.log(T1), 1)[0])
    small = xis <= 20
    slope_small = float(np.polyfit(np.log(xis[small]), np.log(T1[small]), 1)[0])
    print(f"{NAME}: T_1 (threshold {THRESHOLD:g}) = " + ", ".join(f"xi {x:g}: {t:.4f}" for x, t in zip(xis, T1)))
    print(f"  log-log slope {slope:.3f} over all xi, {slope_small:.3f} for xi <= 20 (paper: T_1 ~ xi; "
          "leading order with its log correction: 1 - 1/ln(1/threshold) ~ 0.93)")
    return {"xi": xis.tolist(), "T1": T1.tolist(), "slope": slope, "slope_small_xi": slope_small}
