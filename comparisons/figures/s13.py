"""SI Fig. S13: scalar stress-strain curves of deformation theory and von Mises over a load-unload cycle.

The SI's schematic, computed with `chemomech.PlasticLaw` at a material point under equibiaxial
compression (F_e = lambda I, so sigma_e = |sigma_rr| and e = lambda^-4 - lambda^2): loading to
e = 1 (5 sigma_Y0), unloading to zero deformation and reloading. Deformation theory (n = 2,
sigma_Y0 = 0.2) is one curve up and down; von Mises (sigma_Y0 = 0.2, G' = 0.1) unloads
elastically (slope 1), yields in reverse and leaves a loop. Prints the residual stress at
zero deformation and the dissipated work (loop area) of each law.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "s13"
SIGMA_Y0, EXPONENT, MODULUS = 0.2, 2.0, 0.1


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
    data.attrs.update(yield_stress=SIGMA_Y0, hardening_exponent=EXPONENT, plastic_modulus=MODULUS,
                      note="equibiaxial compression, stresses / G_b (G_b = 1 kPa)", steps=steps, quick=int(quick))
    return data


def _curves(data):
    e = data.e.values
    return {"deformation": (e, data.sigma_deformation.values), "von-mises": (e, data.sigma_von_mises.values)}


def draw(data, fig=None):
    """Panels A (deformation theory) and B (von Mises), the SI's scalar diagrams, from `compute`'s Dataset."""
    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    fig, axes = style.figure(fig, 1, 2, figsize=(10, 4.2), quick=bool(data.attrs.get("quick")), sharey=True)
    n = int(data.attrs["steps"])
    titles = {"deformation": "deformation theory", "von-mises": "von Mises"}
    for ax, (k, (e, s)) in zip(axes, _curves(data).items()):
        ax.plot(e, e * sc.stress_kPa, "k:", lw=0.8, label="elastic")
        ax.plot(e[:n], sc.to_kPa(s[:n]), "C0", label="1 load")
        ax.plot(e[n - 1:2 * n - 1], sc.to_kPa(s[n - 1:2 * n - 1]), "C3", label="2 unload")
        ax.plot(e[2 * n - 2:], sc.to_kPa(s[2 * n - 2:]), "C2--", label="3 reload")
        ax.axhline(SIGMA_Y0 * sc.stress_kPa, color="r", lw=0.6)
        ax.set(title=titles[k], xlabel=r"equivalent deformation $e = 3\epsilon_\mathrm{E}/2$", ylim=(-0.4, 0.6))
        ax.legend(loc="lower right")
    axes[0].set_ylabel(r"$\sigma_\mathrm{e}$ (kPa), compression positive")
    style.letter_panels(axes, "AB")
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
    return out
