"""SI Fig. S13: deformation theory and von Mises over a load-unload cycle, scalar and in the deviatoric plane.

The SI's schematic, computed with `chemomech.PlasticLaw` at one material point (sigma_Y0 = 0.2;
deformation theory n = 2; von Mises G' = 0.1; stresses / G_b, G_b = 1 kPa):

* left column (the SI's scalar diagrams): equibiaxial compression (F_e = lambda I, so sigma_e =
  |sigma_rr| and e = lambda^-4 - lambda^2), loading to e = 1 (5 sigma_Y0), unloading to zero
  deformation and reloading. Deformation theory is one curve up and down; von Mises unloads
  elastically (slope 1), yields in reverse and leaves a loop. Prints the residual stress at zero
  deformation and the dissipated work (loop area) of each law.
* middle and right columns (the SI's tensorial diagrams): a non-proportional path in the plane of
  the deviatoric deformation E (middle) and of the deviatoric stress s (right), both drawn in the
  deviatoric (pi) plane of their principal values (rr, theta-theta, zz): in-plane compression along
  r to the numbered state 1 (e = `E_PATH`), the compression turned to theta-theta at the same
  e (state 2), unloading to F_e = I (state 3). Red: the initial yield surface sigma_e = sigma_Y0
  (a circle of radius sqrt(2/3) sigma_Y0 in both planes, as s = E inside it); blue dashed (von
  Mises): the current yield surface at states 1-3 (radius sqrt(2/3) sigma_Y, centred on the plastic
  deformation E^p in the E plane). Prints sigma_e, sigma_Y and |E^p| at the states.

Left out: the SI's arrows of the hypothetical loading path are the drawn paths (the numbered
states mark their order); the film is incompressible and in plane stress, so every state has
sigma_zz = 0 and the path is the one the model's law gives, not a free schematic curve.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s13"
SIGMA_Y0, EXPONENT, MODULUS = 0.2, 2.0, 0.1
#: the equivalent deformation e of the numbered states 1 and 2 of the deviatoric-plane path
E_PATH = 0.6
_R2, _R6 = np.sqrt(2.0), np.sqrt(6.0)


def pi_plane(a_rr, a_tt, a_zz):
    """The deviatoric (pi) plane coordinates of a diagonal traceless tensor: ((rr - tt)/sqrt 2, (2 zz - rr - tt)/sqrt 6),
    whose length is the tensor's norm (sigma_e = sqrt(3/2) |s|)."""
    return (np.asarray(a_rr) - a_tt) / _R2, (2.0 * np.asarray(a_zz) - a_rr - a_tt) / _R6


def tensor_path(law, e_state=E_PATH, steps=200):
    """The non-proportional path of the deviatoric-plane panels: (E, s, sigma_Y, E^p, state index) along it.

    F_e = diag(a, 1) from I to e = ``e_state`` (state 1), then diag(a(t), b(t)) turning the compression
    from r to theta-theta at that e (state 2), then back to I (state 3). E, s, E^p: (3, n) arrays of the
    rr, tt, zz components; sigma_Y: the current yield stress (sigma_Y0 + G' eps_p for von Mises; sigma_Y0
    for deformation theory, which has no evolving surface)."""
    from scipy.optimize import brentq

    from chemomech.plasticity import deviatoric_deformation, equivalent_stress

    def e_of(a, b):
        return float(equivalent_stress(*deviatoric_deformation(a, b)))

    lam = brentq(lambda x: e_of(x, 1.0) - e_state, 0.3, 0.999999)
    leg1 = np.stack([np.linspace(1.0, lam, steps), np.ones(steps)])
    # leg 2: at each angle, the stretches of the same e along the direction (cos, sin) of log-compression
    ang = np.linspace(0.0, 0.5 * np.pi, steps)[1:]
    k = [brentq(lambda t, c=c, s_=s_: e_of(np.exp(-t * c), np.exp(-t * s_)) - e_state, 1e-9, 3.0)
         for c, s_ in zip(np.cos(ang), np.sin(ang))]
    leg2 = np.stack([np.exp(-np.array(k) * np.cos(ang)), np.exp(-np.array(k) * np.sin(ang))])
    leg3 = np.stack([np.ones(steps - 1), np.linspace(leg2[1, -1], 1.0, steps)[1:]])
    a = np.concatenate([leg1, leg2, leg3], axis=1)
    n = a.shape[1]
    E = np.array(deviatoric_deformation(a[0], a[1]))
    s = np.empty((3, n))
    sy = np.full(n, float(law.yield_stress))
    ep = np.zeros((3, n))
    h = law.initial_history(1)
    for j in range(n):
        x, y = a[0, j:j + 1], a[1, j:j + 1]
        _, srr, stt = law.plane_stress(x, y, h)[:3]
        m = (srr[0] + stt[0]) / 3.0  # sigma_zz = 0 (plane stress): s = sigma - tr(sigma)/3
        s[:, j] = (srr[0] - m, stt[0] - m, -m)
        h = law.update(x, y, h)
        if h is not None:
            sy[j] = law.yield_stress + law.plastic_modulus * float(h.cumulative[0])
            ep[:, j] = (h.plastic_rr[0], h.plastic_tt[0], -(h.plastic_rr[0] + h.plastic_tt[0]))
    states = np.array([steps - 1, 2 * steps - 2, n - 1])
    return E, s, sy, ep, states


def cycle(law, e_max=1.0, steps=200):
    """Signed equivalent deformation e and stress -sigma_rr (compression positive) along load, unload, reload."""
    from scipy.optimize import brentq

    lam_max = brentq(lambda x: x**-4 - x**2 - e_max, 0.3, 1.0)
    lam = np.concatenate([np.linspace(1.0, lam_max, steps), np.linspace(lam_max, 1.0, steps)[1:],
                          np.linspace(1.0, lam_max, steps)[1:]])
    h = law.initial_history(1)
    s = np.empty(lam.size)
    for k, x in enumerate(lam):
        a = np.array([x])
        s[k] = -float(law.plane_stress(a, a, h)[1][0])
        h = law.update(a, a, h)
    return lam**-4 - lam**2, s


def compute(out_dir=None, *, quick: bool = False, progress: bool = True, **opts):
    """The load-unload-reload cycle of both laws: a Dataset of the signed deformation e and the stresses."""
    import xarray as xr

    from chemomech import PlasticLaw

    steps = 60 if quick else 400
    laws = {"deformation": PlasticLaw("deformation", SIGMA_Y0, hardening_exponent=EXPONENT),
            "von-mises": PlasticLaw("von-mises", SIGMA_Y0, plastic_modulus=MODULUS)}
    curves = {k: cycle(law, steps=steps) for k, law in laws.items()}
    data = xr.Dataset({f"sigma_{k.replace('-', '_')}": ("step", s) for k, (_, s) in curves.items()},
                      coords={"step": np.arange(curves["deformation"][0].size),
                              "e": ("step", curves["deformation"][0])})
    for k, law in laws.items():
        E, sd, sy, ep, states = tensor_path(law, steps=steps)
        key = k.replace("-", "_")
        data[f"E_{key}"] = (("component", "point"), E)
        data[f"s_{key}"] = (("component", "point"), sd)
        data[f"yield_{key}"] = ("point", sy)
        data[f"plastic_{key}"] = (("component", "point"), ep)
    data = data.assign_coords(component=["rr", "tt", "zz"], state=("state", [1, 2, 3]))
    data["state_point"] = ("state", states)
    data.attrs.update(yield_stress=SIGMA_Y0, hardening_exponent=EXPONENT, plastic_modulus=MODULUS,
                      note="step: equibiaxial compression cycle; point: the deviatoric-plane path (E, s: rr, tt, zz); stresses / G_b (G_b = 1 kPa)", e_path=E_PATH, steps=steps, quick=int(quick))
    return data


def _curves(data):
    e = data.e.values
    return {"deformation": (e, data.sigma_deformation.values), "von-mises": (e, data.sigma_von_mises.values)}


def _circle(ax, radius, centre=(0.0, 0.0), **kw):
    t = np.linspace(0.0, 2.0 * np.pi, 181)
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), **kw)


def draw(data, fig=None):
    """Rows A (deformation theory) and B (von Mises): the SI's scalar diagram (left) and the deviatoric planes
    of E (middle) and s (right), from `compute`'s Dataset."""
    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    quick = bool(data.attrs.get("quick"))
    fig, axes = style.figure(fig, 2, 3, figsize=(13.5, 8.6), quick=quick)
    n = int(data.attrs["steps"])
    titles = {"deformation": "deformation theory", "von-mises": "von Mises"}
    r0 = np.sqrt(2.0 / 3.0) * SIGMA_Y0
    states = data.state_point.values
    for row, (k, (e, s)) in enumerate(_curves(data).items()):
        ax = axes[row, 0]
        ax.plot(e, e * sc.stress_kPa, "k:", lw=0.8, label="elastic")
        ax.plot(e[:n], sc.to_kPa(s[:n]), "C0", label="1 load")
        ax.plot(e[n - 1:2 * n - 1], sc.to_kPa(s[n - 1:2 * n - 1]), "C3", label="2 unload")
        ax.plot(e[2 * n - 2:], sc.to_kPa(s[2 * n - 2:]), "C2--", label="3 reload")
        ax.axhline(SIGMA_Y0 * sc.stress_kPa, color="r", lw=0.6)
        ax.set(title=f"{titles[k]}: scalar", xlabel=r"equivalent deformation $e = 3\epsilon_\mathrm{E}/2$",
               ylabel=r"$\sigma_\mathrm{e}$ (kPa), compression positive", ylim=(-0.4, 0.6))
        ax.legend(loc="lower right")
        key = k.replace("-", "_")
        E, sd = data[f"E_{key}"].values, data[f"s_{key}"].values
        sy, ep = data[f"yield_{key}"].values, data[f"plastic_{key}"].values
        for col, (vals, name) in enumerate(((E, "E"), (sd, r"\tilde s"))):
            ax = axes[row, col + 1]
            x, y = pi_plane(*vals)
            _circle(ax, r0, color="r", lw=1.2, label=r"initial yield surface $\sigma_\mathrm{e} = \tilde\sigma_\mathrm{Y}$")
            if k == "von-mises":
                for j, p in enumerate(states):
                    centre = pi_plane(*ep[:, p]) if col == 0 else (0.0, 0.0)
                    _circle(ax, np.sqrt(2.0 / 3.0) * sy[p], centre, color="C0", ls="--", lw=0.9,
                            label="current yield surface at 1-3" if j == 0 else None)
            ax.plot(x, y, "k-", lw=1.2, label="path")
            ax.plot(x[states], y[states], "o", color="0.55", mec="k", ms=8, zorder=5)
            for j, p in enumerate(states):
                ax.annotate(str(j + 1), (x[p], y[p]), textcoords="offset points", xytext=(7, 5), fontsize=10,
                            fontweight="bold")
            lim = 1.15 * max(np.sqrt(2.0 / 3.0) * (sy.max() + np.abs(ep).max() * 1.3), np.hypot(x, y).max())
            sub = "rr", r"\theta\theta", "zz"
            ax.set(xlim=(-lim, lim), ylim=(-lim, lim), aspect="equal",
                   xlabel=rf"$({name}_{{{sub[0]}}} - {name}_{{{sub[1]}}})/\sqrt{{2}}$" + ("" if col == 0 else " (kPa)"),
                   ylabel=rf"$(2{name}_{{{sub[2]}}} - {name}_{{{sub[0]}}} - {name}_{{{sub[1]}}})/\sqrt{{6}}$"
                   + ("" if col == 0 else " (kPa)"),
                   title=f"{titles[k]}: deviatoric " + ("deformation $E$" if col == 0 else r"stress $\tilde s$"))
            ax.axhline(0, color="0.8", lw=0.5)
            ax.axvline(0, color="0.8", lw=0.5)
            if col == 1:
                ax.legend(loc="lower left", fontsize=7)
    style.letter_panels(axes[0], "AAA")
    style.letter_panels(axes[1], "BBB")
    if quick:
        fig.subplots_adjust(left=0.07, right=0.98, wspace=0.45, hspace=0.35)
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    save(fig, out_dir / f"{NAME}.png", dpi=110, quick=quick, layout={})
    plt.close(fig)
    n = int(data.attrs["steps"])
    written = data.copy()
    for k in ("steps", "quick"):
        written.attrs.pop(k)
    write_atomic(written, out_dir / f"{NAME}.nc")
    out = {}
    print(f"{NAME}: load to e = 1, unload, reload (sigma_Y0 = {SIGMA_Y0}, n = {EXPONENT:g}, G' = {MODULUS})")
    for k, (e, s) in _curves(data).items():
        residual = float(s[2 * n - 2])
        work = float(-np.trapezoid(s[: 2 * n - 1], e[: 2 * n - 1]))
        out[k] = {"peak": float(s[n - 1]), "residual": residual, "loop_work": work}
        print(f"  {k}: peak sigma_e {s[n - 1]:.4f}, residual at e = 0: {residual:+.4f} kPa, "
              f"dissipated work {abs(work):.4f} (units G_b)")
        key = k.replace("-", "_")
        sd, sy, ep = data[f"s_{key}"].values, data[f"yield_{key}"].values, data[f"plastic_{key}"].values
        st = data.state_point.values
        se = np.sqrt(1.5 * np.sum(sd[:, st] ** 2, axis=0))
        epn = np.sqrt(np.sum(ep[:, st] ** 2, axis=0))
        out[k]["states"] = {"sigma_e": se.tolist(), "sigma_Y": sy[st].tolist(), "plastic_norm": epn.tolist()}
        print(f"    deviatoric path (e = {E_PATH:g} at states 1 and 2, F_e = I at 3): sigma_e "
              + ", ".join(f"{v:.4f}" for v in se) + "; sigma_Y " + ", ".join(f"{v:.4f}" for v in sy[st])
              + "; |E^p| " + ", ".join(f"{v:.4f}" for v in epn))
    return out
