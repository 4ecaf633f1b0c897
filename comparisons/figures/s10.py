"""SI Fig. S10: stress-anisotropy range with and without nutrient limitation, and the nutrient-rich zone width.

A: alpha versus r/r_b at t = 30 h, xi = 20, nutrient-limited growth (solid) and uniform
growth (dotted), the region alpha > 0.1 shaded. B: anisotropy range Delta r_alpha / r_b
(the measure of {r : alpha > 0.1} over r_b) versus xi at 30 h for both. C: Delta r_alpha/r_b
and the width Delta r_c of the nutrient-rich zone c > 0.5 (mm) versus t, xi = 20. The paper:
the anisotropy range grows as the nutrient-rich zone narrows, and stays near zero for uniform
growth.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s10"
T_H = 30.0


def _range(d):
    """Delta r_alpha / r_b of one saved time: the measure of {r : alpha > 0.1} over r_b."""
    from comparisons.analysis import measure_above

    return measure_above(d.r.values, d.anisotropy.values, 0.1) / float(d.r_b)


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The runs at xi = 20 ("main": nutrient-limited to 50 h, "uniform": uniform growth at 30 h), the
    anisotropy range versus xi at 30 h ("sweep") and the ranges versus t ("series")."""
    import xarray as xr

    from chemomech import ModelParameters, Scales
    from comparisons.analysis import measure_above
    from lagrangian import solve

    sc = Scales()
    nodes = 51 if quick else 101
    tau30 = float(sc.from_h(T_H))
    main = solve(ModelParameters(), tau_end=5.0, save_every=0.25, nodes=nodes, progress=progress)
    unif = solve(ModelParameters(uniform_growth=True), tau_end=tau30, save_every=tau30, nodes=nodes,
                 progress=progress)
    xis = np.exp(np.linspace(np.log(2), np.log(200), 4 if quick else 10))
    rng = {"nutrient-limited": [], "uniform": []}
    for xi in xis:
        for key, uni in (("nutrient-limited", False), ("uniform", True)):
            d = solve(ModelParameters(friction=float(xi), uniform_growth=uni), tau_end=tau30, save_every=tau30,
                      nodes=nodes, progress=progress).isel(tau=-1)
            rng[key].append(_range(d))
    t_h = sc.to_h(main.tau.values)
    a_t = np.array([_range(main.isel(tau=k)) for k in range(main.tau.size)])
    c_t = np.array([sc.to_mm(measure_above(main.r.values[k], main.c.values[k], 0.5)) for k in range(main.tau.size)])
    data = xr.Dataset({"anisotropy_range_nutrient": ("xi", rng["nutrient-limited"]),
                       "anisotropy_range_uniform": ("xi", rng["uniform"]),
                       "anisotropy_range_vs_t": ("t_h", a_t), "nutrient_zone_width_mm": ("t_h", c_t)},
                      coords={"xi": xis, "t_h": t_h})
    main.attrs["quick"] = int(quick)
    return {"main": main, "uniform": unif, "ranges": data}


def draw(data, fig=None):
    """Panels A-C from `compute`'s Datasets."""
    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    main, unif, rng = data["main"], data["uniform"], data["ranges"]
    fig, (a, b, c) = style.figure(fig, 1, 3, figsize=(14, 4), quick=bool(main.attrs.get("quick")))
    d30 = main.sel(tau=float(sc.from_h(T_H)), method="nearest")
    x = d30.r.values / float(d30.r_b)
    a.plot(x, d30.anisotropy.values, "k-", label="nutrient-limited")
    a.fill_between(x, 0, 1, where=d30.anisotropy.values > 0.1, color="0.5", alpha=0.25, lw=0)
    du = unif.isel(tau=-1)
    a.plot(du.r.values / float(du.r_b), du.anisotropy.values, "k:", label="uniform growth")
    a.set(xlabel=r"$r/r_\mathrm{b}$", ylabel=r"$\alpha_\sigma$", title=rf"$t$ = {T_H:g} h, $\xi$ = 20")
    a.legend(loc="best")
    xis = rng.xi.values
    b.semilogx(xis, rng.anisotropy_range_nutrient.values, "k-o", ms=3, label="nutrient-limited")
    b.semilogx(xis, rng.anisotropy_range_uniform.values, "k:o", ms=3, label="uniform growth")
    b.set(xlabel=r"$\xi$", ylabel=r"$\Delta r_\alpha / r_\mathrm{b}$", title=f"anisotropy range, $t$ = {T_H:g} h")
    b.legend(loc="best")
    t_h = rng.t_h.values
    c.plot(t_h, rng.anisotropy_range_vs_t.values, "k-", label=r"$\Delta r_\alpha / r_\mathrm{b}$")
    c.set(xlabel=r"$t$ (h)", ylabel=r"$\Delta r_\alpha / r_\mathrm{b}$", title=r"$\xi$ = 20")
    c2 = c.twinx()
    c2.plot(t_h, rng.nutrient_zone_width_mm.values, "g--", label=r"$\Delta r_c$ ($\tilde c$ > 0.5)")
    c2.set_ylabel(r"$\Delta r_c$ (mm)", color="g")
    c.legend(loc="upper left")
    c2.legend(loc="upper right")
    style.letter_panels((a, b, c), "ABC")
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    # the quick figure's right margin holds the twin axis of C (its label was clipped)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick, layout={}, margins=dict(right=0.85, wspace=1.1))
    plt.close(fig)
    rng = data["ranges"]
    write_atomic(rng, out_dir / f"{NAME}.nc")
    t_h, a_t, c_t = rng.t_h.values, rng.anisotropy_range_vs_t.values, rng.nutrient_zone_width_mm.values
    du = data["uniform"].isel(tau=-1)
    k30 = int(np.argmin(np.abs(t_h - T_H)))
    print(f"{NAME}: at t = {T_H:g} h, xi = 20: Delta r_alpha/r_b = {a_t[k30]:.3f} (nutrient-limited), "
          f"{_range(du):.3f} (uniform; paper: close to zero)")
    print("  Delta r_c (mm): " + ", ".join(f"{t_h[k]:.0f} h {c_t[k]:.2f}" for k in range(0, t_h.size, 4)))
    print("  Delta r_alpha/r_b: " + ", ".join(f"{t_h[k]:.0f} h {a_t[k]:.3f}" for k in range(0, t_h.size, 4)))
    return {"anisotropy_range_30h": float(a_t[k30]), "anisotropy_range_uniform_30h": float(_range(du)),
            "xi": rng.xi.values.tolist(), "range_nutrient": rng.anisotropy_range_nutrient.values.tolist(),
            "range_uniform": rng.anisotropy_range_uniform.values.tolist()}
