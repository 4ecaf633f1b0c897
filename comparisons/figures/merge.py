"""Two inocula 3 apart grow and press on each other (Eulerian Cartesian grid): phase, stress anisotropy,
nutrient and the wrinkle pattern.

A scene no axisymmetric solver can run, and the paper has no such scene: two
discs of radius 1 (R_b0) centred at x = -1.5 and +1.5, xi = 20, the film wrinkling
with sigma_c = 4 G_b (script closure), the reduced surface nutrient model.
`chemomech.scene.least_model` sends it to the Eulerian Cartesian phase-field grid
(the reason is recorded in the result). Rows: the phase field phi, the
principal-stress difference sigma_1 - sigma_2 (the stress anisotropy) and the
nutrient c at four times; the closure's pattern (flat, stripes, zigzag) at the last
three and the zigzag and wrinkled radii over time, each colony's against the single
colony on the same cells and on the polar grid at the same (dx, eps); then each
colony's radius along the axis away from the other and towards it, the stresses and c
on the axis through both centres, and the mass bookkeeping and mirror defects.

What the model predicts (measured at dx = 0.15, eps = 0.24, tau = 1.2, 12 h; the
quick figure, dx = eps = 0.3 to tau = 1, agrees to a few per cent): the colonies do not
merge into one phase-field region; their facing rims stop 1.6 eps apart (0.39), pressing
on each other across a strip of trapped exterior material (phase 0.34 at the midpoint).
Contact (the inward radius 1 % short of the outward one) comes at tau = 0.34; until then
the outward radius equals the single colony's within 2e-6 and the polar run's within
5e-5. The film wrinkles first in the isotropic centre of each colony (zigzag at tau =
0.65, when |sigma| reaches sigma_c there, as for the single colony and the polar run),
then at the facing rims (tau = 0.70), which the other colony compresses: there the free
edge's hoop relief is lost, and the contact zone is zigzag, joining the central core by
tau ~ 0.9, while the free outer rim stays flat (sigma_xx = -2.4, sigma_yy = -3.0 G_b by
12 h). By 12 h the zigzag core reaches 1.05 from each centre outward and 1.35 towards the
other colony (single colony and polar run: 1.05, at the 0.15 cells' resolution). The
wrinkled film carries the closure's relaxed stress, -sigma_c in the zigzag regions
(sigma_1 = sigma_2 = -4 at the centre and the facing rim), so the flat film's contact
compression (-10 G_b at the facing rim, measured without wrinkling) is capped. The facing
rim is nutrient-poorer (c = 0.47 against 0.79 outside), the radius towards the other colony
stalls (1.30 at 12 h against 1.81 outward), and the outward radius runs 0.03 % ahead of
the single colony's. The gap narrowed with the interface width more slowly than eps in the
flat film (0.60, 0.55, 0.50 at tau = 1 for eps = 0.30, 0.24, 0.20; dx = eps/1.6), so these
grids do not show the colonies merging, and the sharp limit is not settled here.

Runs: explicit Euler at a fixed step with the compiled numba right-hand side
(`eulerian.solver`, the same states as py-pde's Euler stepper; py-pde's adaptive
Runge-Kutta recompiles its stepper for every solve, ~100 s on the loaded machine), MUSCL
transport on both grids (the polar default). The step is set by stability (dt ~ dx^2), not
accuracy. The radii on the axis are read on the cell rows at y = +-h/2 and corrected for that
offset (`outward_radius`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

NAME = "merge"
#: `figure all`'s cost hint (larger starts earlier): started first, it compiles the Cartesian and polar Eulerian kernels (numba's disk cache then serves the others)
COST = 4
CENTRES = ((-1.5, 0.0), (1.5, 0.0))
#: the film wrinkles: sigma_c = 4 G_b with the script closure at xi = 20; the single colony's isotropic
#: centre passes it at tau ~ 0.65 (the module docstring's measurement)
CRITICAL_STRESS = 4.0
#: transport of chi and q on both grids (the Cartesian and the polar default)
TRANSPORT = "muscl"
#: pattern codes of the closure (`chemomech.kernels.PHASE_FLAT`, ...) and their names
PATTERNS = {0: "flat", 1: "stripes", 2: "zigzag"}


def scene_params():
    """The scene's parameters: xi = 20 and the wrinkling closure (`CRITICAL_STRESS`, script closure)."""
    from chemomech import ModelParameters

    return ModelParameters(friction=20.0, critical_stress=CRITICAL_STRESS, closure="script")
#: numerics: grid spacing dx, interface width eps, final time, explicit Euler step.
#: Full: eps = 1.6 dx (the Cartesian default ratio); at dx = 0.15 with two colonies (flat film): dt = 8e-4
#: blew up before tau = 0.5, 3e-4 at tau = 0.78 in the ghost material beside the symmetry line, 1.5e-4 ran to
#: 1.2 (measured; with wrinkling it runs too). The runs stop at tau = 1.2 (the flat film's mass drift grew
#: after contact to 1.8 %, close to the solver's 2 % limit; with wrinkling 0.5 %).
#: Quick: eps = dx = 0.3 (the coarsest grid tried that still shows the scene): measured side by side
#: against dx = 0.25 at the same eps, contact at tau = 0.355 against 0.337, outward radius at tau = 1
#: 1.588 against 1.584 (row-offset corrected), towards the other 1.267 against 1.252 (uncorrected: 1.258 and
#: 1.252), the same zigzag core (0.9 against 1.0, one cell), single-vs-polar radius before contact 2e-4; half the
#: cell-steps (38^2 x 1538 against 44^2 x 2222 for the pair). With the wrinkled law (dearer per cell) the
#: warm runs take as long as the flat film's at dx = 0.25 did (8.6 s against 8.5 s for the three, side by
#: side, load average ~4). dt scaled with dx^2 from dx = 0.25, where 7e-4 blew up at tau = 0.88 (flat
#: film) and 4.5e-4 ran: 6.5e-4.
#: dx divides 1.5, so that both grids have even cell counts with the centres on cell faces, cell for
#: cell alike about each colony's centre (and x = 0 a face: no cell equidistant from both centres)
SETTINGS = {True: dict(dx=0.3, eps=0.3, tau_end=1.0, dt=6.5e-4),
            False: dict(dx=0.15, eps=0.24, tau_end=1.2, dt=1.5e-4)}
#: relative difference between the inward and the outward radius that marks contact (`touch_time`)
CONTACT = 0.01


def _domain(dx, tau_end, eps):
    """Half side of the single-colony grid (a multiple of dx) and of the two-colony grid (+1.5: same cell alignment)."""
    from chemomech import ModelParameters
    from eulerian.domain import required_domain

    from ..predict import expected_radius

    p = ModelParameters(friction=20.0)
    need = required_domain(p, tau_end, eps, expected_radius(p, tau_end))
    half = dx * np.ceil(need / dx)
    return float(half), float(half + 1.5)


def run_pair(dx, tau_end, dt, *, save_every=0.05, cache_dir=None, progress=False, mass_tolerance=0.05,
             eps=None, polar_backend="numba"):
    """The two-colony run, the single colony on the same cells and the polar run at the same (dx, eps).

    Returns dict(two=, single=, polar=) of Datasets (cached in ``cache_dir`` when given).
    ``polar_backend``: the polar run's `eulerian.solve` backend (the Cartesian runs: numba).
    """
    from chemomech.results import cached_run
    from chemomech.scene import Scene

    from ..predict import eulerian_solve
    from ..scenes import run_scene

    params = scene_params()
    eps = 1.6 * dx if eps is None else float(eps)
    half1, half2 = _domain(dx, tau_end, eps)
    # the diffuse-domain mass drift grows after contact (1.8 % at tau = 1.2, dx = 0.15): the run guard is
    # raised from 2 % to 5 %; the drift itself is drawn, printed and tested (tests/test_merge.py)
    num = dict(interface_width=eps, method="explicit", dt=dt, progress=progress,
               mass_tolerance=mass_tolerance, transport=TRANSPORT)
    scene = Scene(name="merge", params=params, inocula=CENTRES, tau_end=tau_end, save_every=save_every)
    n_polar = max(16, int(round(half1 / dx)))  # the polar grid's least cell count (a larger domain: ghost flow only)
    jobs = {
        "two": lambda: run_scene(scene, cells=int(round(2 * half2 / dx)), domain=half2, **num),
        "single": lambda: eulerian_solve(params, tau_end=tau_end, save_every=save_every, grid="cartesian",
                                         cells=int(round(2 * half1 / dx)), domain=half1, **num),
        "polar": lambda: eulerian_solve(params, tau_end=tau_end, save_every=save_every, grid="polar",
                                        cells=n_polar, domain=n_polar * dx, interface_width=eps,
                                        transport=TRANSPORT, mass_tolerance=0.2,  # a reference radius only
                                        backend=polar_backend),
    }
    out = {}
    for name, compute in jobs.items():
        key = dict(run=name, dx=dx, eps=eps, dt=dt, tau_end=tau_end, save_every=save_every, params=repr(params),
                   centres=CENTRES, transport=TRANSPORT, **({"backend": polar_backend} if name == "polar" else {}))
        out[name] = compute() if cache_dir is None else cached_run(Path(cache_dir), f"{NAME}-{name}", key, compute)
    return out


def _axis_row(ds, name):
    """Field `name` on the line y = 0 (mean of the two rows beside it; the runs are even in y), (tau, x)."""
    y = ds["y"].values
    j = np.argsort(np.abs(y))[:2]
    return np.mean(ds[name].values[:, :, j], axis=2)


def outward_radius(ds, centre, direction):
    """r(tau): where |chi - c| = 1 on the axis y = 0, from the centre along +x (direction +1) or -x (-1).

    The axis is read on the cell rows beside it, at y = +-h/2 (`_axis_row`), so the crossing x_c
    there is the rim point (x_c, h/2): its distance from the centre, sqrt(x_c^2 + h^2/4), is the
    radius (x_c alone read a round colony 0.8 % short at h = 0.25, 1.1 % at h = 0.3: the offset of
    the row, not of the colony).
    """
    from eulerian.results import crossing

    x = ds["x"].values
    y0 = float(np.mean(np.sort(np.abs(ds["y"].values))[:2]))
    R0 = _axis_row(ds, "R0")
    s = direction * (x - centre[0])
    keep = s >= 0
    order = np.argsort(s[keep])
    xc = np.array([crossing(s[keep][order], -row[keep][order], -1.0) for row in R0])
    return np.hypot(xc, y0)


def touch_time(ds, centre=CENTRES[1]):
    """Contact: the first tau at which a colony's radius towards the other falls short of its outward
    radius by `CONTACT` (linear in tau); nan if never. Before it the colonies grow as if alone."""
    r_out = outward_radius(ds, centre, +1)
    r_in = outward_radius(ds, centre, -1 if centre[0] > 0 else +1)
    lag = 1.0 - r_in / r_out
    tau = ds["tau"].values
    k = np.nonzero(lag >= CONTACT)[0]
    if k.size == 0:
        return float("nan")
    k = k[0]
    if k == 0:
        return float(tau[0])
    return float(tau[k - 1] + (CONTACT - lag[k - 1]) / (lag[k] - lag[k - 1]) * (tau[k] - tau[k - 1]))


def midpoint_phase(ds):
    """The phase field at the midpoint (0, 0) between the centres, per saved time."""
    x, y = ds["x"].values, ds["y"].values
    i, j = np.argsort(np.abs(x))[:2], np.argsort(np.abs(y))[:2]
    return ds["phase"].values[:, i][:, :, j].mean(axis=(1, 2))


def axis_profile(ds, tau, name):
    """Field `name` on the axis y = 0 at `tau`: (x, values)."""
    k = int(np.argmin(np.abs(ds["tau"].values - tau)))
    return ds["x"].values, _axis_row(ds, name)[k]


def facing_rims(ds, tau, centre=CENTRES[1]):
    """Values on the axis just inside colony `centre`'s rim facing the other colony and its outer rim.

    The cells with phase >= 1/2 nearest to each rim on y = 0: dict(inner=..., outer=...) of
    sigma_xx (normal to the contact line), sigma_yy (along it), c and x.
    """
    x, ph = axis_profile(ds, tau, "phase")
    inside = np.nonzero((ph >= 0.5) & (x > 0) if centre[0] > 0 else (ph >= 0.5) & (x < 0))[0]
    ii, io = (inside[0], inside[-1]) if centre[0] > 0 else (inside[-1], inside[0])
    out = {}
    for key, i in (("inner", ii), ("outer", io)):
        out[key] = {"x": float(x[i]), **{n: float(axis_profile(ds, tau, n)[1][i]) for n in ("sigma_xx", "sigma_yy", "c")}}
    return out


def pattern_code(ds):
    """The closure's pattern per cell, (tau, ...): 0 flat, 1 stripes, 2 zigzag, nan outside the biofilm.

    The Cartesian results store it (``wrinkle_phase``); for the polar ones it follows from the
    amplitude and shape: wrinkled where A~ > 0, zigzag where also S~ > 0 (both closures).
    """
    if "wrinkle_phase" in ds:
        return ds["wrinkle_phase"].values
    amp, shape = ds["amplitude"].values, ds["shape"].values
    return np.where(np.isfinite(amp), np.where(amp > 0, np.where(shape > 0, 2.0, 1.0), 0.0), np.nan)


def pattern_radius(ds, level, centre=(0.0, 0.0), direction=+1):
    """r(tau): outer edge of the cells with pattern >= `level` (1: wrinkled, 2: zigzag) on a ray from `centre`.

    Cartesian results: on the axis y = 0 from `centre` along +x (direction +1) or -x (-1), from the
    first cell at the centre outwards while the pattern holds; polar: from the axis. The edge is the
    face after the last such cell (a resolution of one cell); 0 if the first cell does not reach it.
    """
    code = pattern_code(ds)
    if "r" in ds.dims:
        s, rows = ds["r"].values, code
        h = float(s[1] - s[0])
    else:
        x = ds["x"].values
        rows = np.mean(code[:, :, np.argsort(np.abs(ds["y"].values))[:2]], axis=2)
        s = direction * (x - centre[0])
        keep = s > 0
        order = np.argsort(s[keep])
        s, rows = s[keep][order], rows[:, keep][:, order]
        h = float(x[1] - x[0])
    out = np.zeros(rows.shape[0])
    for k, row in enumerate(rows):
        on = np.nan_to_num(row, nan=-1.0) >= level
        n = int(np.argmin(on)) if not on.all() else on.size  # cells from the centre while the pattern holds
        out[k] = s[n - 1] + 0.5 * h if n > 0 else 0.0
    return out


def mirror_defect(ds, name):
    """max |f(x, y) - f(-x, y)| / max |f| per saved time."""
    f = ds[name].values
    d = np.abs(f - f[:, ::-1, :])
    return np.nanmax(d.reshape(f.shape[0], -1), axis=1) / np.nanmax(np.abs(f))


def compute(out_dir, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """The runs (cached in ``out_dir/cache``): the two colonies ("two"), the single colony on the same cells
    ("single") and on the polar grid ("polar"), and "meta" (the settings)."""
    import xarray as xr

    from comparisons.figures._quick import polar_backend

    out_dir = Path(out_dir)
    st = SETTINGS[bool(quick)]
    runs = run_pair(st["dx"], st["tau_end"], st["dt"], eps=st["eps"], cache_dir=out_dir / "cache", progress=progress,
                    polar_backend=polar_backend(quick))
    return {**runs, "meta": xr.Dataset(attrs={"quick": int(quick)})}


def draw(data, fig=None):
    """Rows: phase, stress anisotropy and nutrient at four times; the closure's pattern at the last three and
    the pattern radii; the radii, the axis profiles, the mass and mirror bookkeeping (panels A-T)."""
    from chemomech import Scales
    from comparisons import style

    sc = Scales()
    quick = bool(data["meta"].attrs.get("quick"))
    st = SETTINGS[quick]
    two = data["two"]
    tau = two["tau"].values
    t_touch = touch_time(two)
    t_end = float(tau[-1])
    times = [float(tau[np.argmin(np.abs(tau - t))]) for t in (0.5 * t_touch, t_touch, 0.5 * (t_touch + t_end), t_end)]
    x_mm, y_mm = sc.to_mm(two["x"].values), sc.to_mm(two["y"].values)
    ext = [x_mm[0], x_mm[-1], y_mm[0], y_mm[-1]]

    r_out = outward_radius(two, CENTRES[1], +1)
    box = float(sc.to_mm(CENTRES[1][0] + np.nanmax(r_out) + 0.6))  # the biofilm and its layer, in mm
    fig, axes = style.figure(fig, 5, 4, figsize=(18, 21.5), quick=quick)
    _draw_fields(fig, axes, two, times, ext, box)
    _draw_patterns(fig, axes, data, times, ext, box, r_out)
    _draw_profiles(axes, data, t_touch, t_end, r_out)
    eps = float(two.attrs["interface_width"])
    fig.suptitle(rf"Two inocula 3 $R_\mathrm{{b0}}$ apart ($\xi$ = 20), Eulerian Cartesian grid $\Delta x$ = {st['dx']:g}, "
                 rf"$\epsilon$ = {eps:.3g}"
                 + (" [quick]" if quick else "") + "; the paper has no such scene")
    if quick:  # fixed margins: a layout pass over the 20 panels took ~4 s of the quick figure's ~20 s (measured)
        fig.subplots_adjust(left=0.05, right=0.97, bottom=0.04, top=0.95, hspace=0.38, wspace=0.38)
    style.letter_panels([a for a in axes.flat if a.get_visible()], "ABCDEFGHIJKLMNOPQRST")
    return fig




def _draw_fields(fig, axes, two, times, ext, box):
    """Rows A-L of `draw`: phase, stress anisotropy and nutrient of the two colonies at four times."""
    from chemomech import Scales

    sc = Scales()
    x_mm, y_mm = sc.to_mm(two["x"].values), sc.to_mm(two["y"].values)
    for col, t in enumerate(times):
        e = two.sel(tau=t, method="nearest")
        panels = ((e["phase"].values, r"phase $\phi$", "viridis", (0, 1)),
                  (sc.to_kPa(e["sigma_1"].values - e["sigma_2"].values), r"$\sigma_1 - \sigma_2$ (kPa)", "magma", None),
                  (e["c"].values, r"$\tilde c = c / c_0$", "cividis", (0, 1)))
        for row, (f, label, cmap, lim) in enumerate(panels):
            ax = axes[row, col]
            im = ax.imshow(f.T, origin="lower", extent=ext, cmap=cmap,
                           vmin=None if lim is None else lim[0], vmax=None if lim is None else lim[1])
            ax.contour(x_mm, y_mm, e["phase"].values.T, levels=[0.5], colors="w", linewidths=0.8)
            ax.set_title(f"{label}, $t$ = {sc.to_h(t):.1f} h")
            ax.set_xlim(-box, box)
            ax.set_ylim(-box, box)
            ax.set_xlabel(r"$x$ (mm)")
            ax.set_ylabel(r"$y$ (mm)")
            fig.colorbar(im, ax=ax, shrink=0.8, label=label)


def _draw_patterns(fig, axes, data, times, ext, box, r_out):
    """Row M-P of `draw`: the closure's pattern at the last three times and the pattern radii over time."""
    from chemomech import Scales

    sc = Scales()
    two, single, polar = data["two"], data["single"], data["polar"]
    tau = two["tau"].values
    x_mm, y_mm = sc.to_mm(two["x"].values), sc.to_mm(two["y"].values)
    # the wrinkle pattern of the closure at the last three times, and its radii over time
    from matplotlib.colors import BoundaryNorm, ListedColormap

    code = pattern_code(two)
    cmap = ListedColormap(["0.88", "tab:blue", "tab:red"])
    norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5], cmap.N)
    for col, t in enumerate(times[1:]):
        ax = axes[3, col]
        k = int(np.argmin(np.abs(tau - t)))
        im = ax.imshow(code[k].T, origin="lower", extent=ext, cmap=cmap, norm=norm, interpolation="nearest")
        ax.contour(x_mm, y_mm, two["phase"].values[k].T, levels=[0.5], colors="k", linewidths=0.8)
        ax.set_title(f"closure's pattern, $t$ = {sc.to_h(t):.1f} h")
        ax.set_xlim(-box, box)
        ax.set_ylim(-box, box)
        ax.set_xlabel(r"$x$ (mm)")
        ax.set_ylabel(r"$y$ (mm)")
        cb = fig.colorbar(im, ax=ax, shrink=0.8, ticks=list(PATTERNS), label="pattern")
        cb.ax.set_yticklabels(list(PATTERNS.values()))
    ax = axes[3, 3]
    t_h = sc.to_h(tau)
    t_pol = sc.to_h(polar["tau"].values)
    zz = {"outward": pattern_radius(two, 2, CENTRES[1], +1), "towards the other": pattern_radius(two, 2, CENTRES[1], -1),
          "single": pattern_radius(single, 2), "polar": pattern_radius(polar, 2)}
    wr = {"outward": pattern_radius(two, 1, CENTRES[1], +1), "single": pattern_radius(single, 1),
          "polar": pattern_radius(polar, 1)}
    ax.plot(t_h, sc.to_mm(zz["outward"]), "r-", label="zigzag edge, two colonies: outward")
    ax.plot(t_h, sc.to_mm(zz["towards the other"]), "r:", label="zigzag edge, towards the other")
    ax.plot(t_h, sc.to_mm(zz["single"]), "k--", label="zigzag edge, single colony")
    ax.plot(t_pol, sc.to_mm(zz["polar"]), "b-.", lw=0.8, label="zigzag edge, polar")
    ax.plot(t_h, sc.to_mm(wr["outward"]), "m-", lw=0.8, label="wrinkled edge, two colonies: outward")
    ax.plot(t_pol, sc.to_mm(wr["polar"]), "c-.", lw=0.8, label="wrinkled edge, polar")
    ax.plot(t_h, sc.to_mm(r_out), "0.6", lw=0.8, label="colony radius, outward")
    ax.set_xlabel(r"$t$ (h)")
    ax.set_ylabel("radius from its centre (mm)")
    ax.set_title(rf"pattern radii ($\sigma_\mathrm{{c}}$ = {sc.to_kPa(CRITICAL_STRESS):g} kPa)")
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(0.0, -0.2), ncol=1)  # below the panel, off the data


def _draw_profiles(axes, data, t_touch, t_end, r_out):
    """Row Q-T of `draw`: the radii, the axis profiles at the end, the mass and mirror bookkeeping."""
    from chemomech import Scales

    sc = Scales()
    two, single, polar = data["two"], data["single"], data["polar"]
    t_h = sc.to_h(two["tau"].values)
    # radii
    ax = axes[4, 0]
    r_in = outward_radius(two, CENTRES[1], -1)
    r_one = outward_radius(single, (0.0, 0.0), +1)
    ax.plot(t_h, sc.to_mm(r_out), "r-", label="two colonies: outward axis")
    ax.plot(t_h, sc.to_mm(r_in), "r:", label="two colonies: towards the other")
    ax.plot(t_h, sc.to_mm(r_one), "k--", label="single colony, same grid")
    ax.plot(sc.to_h(polar["tau"].values), sc.to_mm(polar["r_b"].values), "b-.", lw=0.8, label="single colony, polar")
    ax.axvline(sc.to_h(t_touch), color="0.5", lw=0.8)
    ax.set_xlabel(r"$t$ (h)")
    ax.set_ylabel("radius from its centre (mm)")
    ax.legend(fontsize=8)
    # the axis through both centres at the end, against the single colony (shifted to the same centre)
    ax = axes[4, 1]
    xa, sxx = axis_profile(two, t_end, "sigma_xx")
    _, syy = axis_profile(two, t_end, "sigma_yy")
    xs, sxx1 = axis_profile(single, t_end, "sigma_xx")
    _, syy1 = axis_profile(single, t_end, "sigma_yy")
    ax.plot(sc.to_mm(xa), sc.to_kPa(sxx), "r-", label=r"$\sigma_{xx}$, two colonies")
    ax.plot(sc.to_mm(xa), sc.to_kPa(syy), "b-", label=r"$\sigma_{yy}$, two colonies")
    ax.plot(sc.to_mm(xs + CENTRES[1][0]), sc.to_kPa(sxx1), "r:", label=r"$\sigma_{xx}$, single colony")
    ax.plot(sc.to_mm(xs + CENTRES[1][0]), sc.to_kPa(syy1), "b:", label=r"$\sigma_{yy}$, single colony")
    ax.set_xlabel(r"$x$ on the axis $y$ = 0 (mm)")
    ax.set_ylabel("stress (kPa)")
    ax.set_title(f"along $y$ = 0, $t$ = {sc.to_h(t_end):.1f} h")
    ax.legend(fontsize=7)
    ax = axes[4, 2]
    _, ca = axis_profile(two, t_end, "c")
    _, c1 = axis_profile(single, t_end, "c")
    _, pa = axis_profile(two, t_end, "phase")
    ax.plot(sc.to_mm(xa), ca, "g-", label=r"$\tilde c$, two colonies")
    ax.plot(sc.to_mm(xs + CENTRES[1][0]), c1, "g:", label=r"$\tilde c$, single colony")
    ax.plot(sc.to_mm(xa), pa, "k-", lw=0.8, label="phase, two colonies")
    ax.set_xlabel(r"$x$ on the axis $y$ = 0 (mm)")
    ax.set_ylabel(r"$\tilde c$, phase $\phi$")
    ax.legend(fontsize=7)
    ins = ax.inset_axes([0.55, 0.12, 0.4, 0.3])
    ins.plot(t_h, midpoint_phase(two), "k-")
    ins.set_title(r"phase at the midpoint vs $t$ (h)", fontsize=7)
    ins.tick_params(labelsize=6)
    ax = axes[4, 3]
    m, prod = two["mass"].values, two["mass_produced"].values
    drift = np.abs(m - m[0] - prod) / m
    ms, ps = single["mass"].values, single["mass_produced"].values
    ax.semilogy(t_h, np.maximum(drift, 1e-16), "r-", label="mass drift, two colonies")
    ax.semilogy(t_h, np.maximum(np.abs(ms - ms[0] - ps) / ms, 1e-16), "k--", label="mass drift, single")
    mirror = mirror_defect(two, "phase")
    ax.semilogy(t_h, np.maximum(mirror, 1e-17), "b-", label=r"mirror defect of $\phi$")
    ax.set_xlabel(r"$t$ (h)")
    ax.set_ylabel("relative defect")
    ax.legend(fontsize=8)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, **opts) -> dict:
    """Run the merge (cached), draw NAME.png, write NAME.nc; print and return the contact-line numbers."""
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    st = SETTINGS[bool(quick)]
    data = compute(out_dir, quick=quick, progress=progress)
    fig = draw(data)
    png = out_dir / f"{NAME}.png"
    save(fig, png, dpi=80 if quick else 110, quick=quick)
    plt.close(fig)
    summary, series = _summary(data, st)
    write_atomic(_dataset(data, series, summary), out_dir / f"{NAME}.nc")
    _print_summary(summary, st, png)
    return summary


def _summary(data, st):
    """The contact-line numbers `make` prints and returns, and the series ``merge.nc`` holds."""
    from chemomech import Scales

    sc = Scales()
    two, single, polar = data["two"], data["single"], data["polar"]
    tau = two["tau"].values
    t_touch = touch_time(two)
    t_end = float(tau[-1])
    r_out = outward_radius(two, CENTRES[1], +1)
    r_in = outward_radius(two, CENTRES[1], -1)
    r_one = outward_radius(single, (0.0, 0.0), +1)
    code = pattern_code(two)
    zz = {"outward": pattern_radius(two, 2, CENTRES[1], +1), "towards the other": pattern_radius(two, 2, CENTRES[1], -1),
          "single": pattern_radius(single, 2), "polar": pattern_radius(polar, 2)}
    wr = {"outward": pattern_radius(two, 1, CENTRES[1], +1), "single": pattern_radius(single, 1),
          "polar": pattern_radius(polar, 1)}
    m, prod = two["mass"].values, two["mass_produced"].values
    drift = np.abs(m - m[0] - prod) / m
    mirror = mirror_defect(two, "phase")
    eps = float(two.attrs["interface_width"])

    # numbers: the facing rims against the outer rims and the centres
    before = tau < t_touch
    rel = np.abs(r_out[before] / r_one[before] - 1)
    rb_pol = np.interp(tau, polar["tau"].values, polar["r_b"].values)
    rims = facing_rims(two, t_end)
    ctr = two.sel(tau=t_end, method="nearest").sel(x=CENTRES[1][0], y=0.0, method="nearest")
    mid = midpoint_phase(two)
    gap = 2.0 * (CENTRES[1][0] - r_in[-1])
    summary = dict(
        dx=st["dx"], eps=eps, tau_end=t_end, touch_tau=t_touch, touch_h=float(sc.to_h(t_touch)),
        outward_vs_single_max_rel_before_touch=float(np.max(rel)) if rel.size else float("nan"),
        outward_vs_polar_max_rel_before_touch=float(np.max(np.abs(r_out[before] / rb_pol[before] - 1))),
        outward_vs_single_rel_end=float(r_out[-1] / r_one[-1] - 1),
        outward_radius_end=float(r_out[-1]), inward_radius_end=float(r_in[-1]), single_radius_end=float(r_one[-1]),
        gap_end=float(gap), gap_end_over_eps=float(gap / eps), midpoint_phase_end=float(mid[-1]),
        midpoint_phase_max=float(np.max(mid)),
        inner_rim_sigma_xx=rims["inner"]["sigma_xx"], inner_rim_sigma_yy=rims["inner"]["sigma_yy"],
        inner_rim_c=rims["inner"]["c"], outer_rim_sigma_xx=rims["outer"]["sigma_xx"],
        outer_rim_sigma_yy=rims["outer"]["sigma_yy"], outer_rim_c=rims["outer"]["c"],
        centre_sigma_1=float(ctr["sigma_1"]), centre_sigma_2=float(ctr["sigma_2"]), centre_c=float(ctr["c"]),
        max_mass_drift=float(np.max(drift)), max_mirror_defect_phase=float(np.max(mirror)),
        critical_stress=CRITICAL_STRESS, transport=TRANSPORT,
        zigzag_radius_outward_end=float(zz["outward"][-1]), zigzag_radius_inward_end=float(zz["towards the other"][-1]),
        zigzag_radius_single_end=float(zz["single"][-1]), zigzag_radius_polar_end=float(zz["polar"][-1]),
        wrinkled_radius_outward_end=float(wr["outward"][-1]), wrinkled_radius_polar_end=float(wr["polar"][-1]),
        pattern_mirror_mismatch_cells=int(np.sum(np.nan_to_num(code, nan=-1) != np.nan_to_num(code[:, ::-1, :], nan=-1))),
        model_reasons=two.attrs.get("model_reasons", ""), wall_time_s=float(two.attrs["wall_time_s"]),
    )
    series = dict(r_out=r_out, r_in=r_in, r_one=r_one, rb_pol=rb_pol, code=code, zz=zz, wr=wr, drift=drift,
                  mirror=mirror)
    return summary, series


def _dataset(data, series, summary):
    """``merge.nc``: the two colonies' fields and the radii and bookkeeping series."""
    import xarray as xr

    two, polar = data["two"], data["polar"]
    tau = two["tau"].values
    r_out, r_in, r_one, rb_pol, code, zz, wr, drift, mirror = (series[k] for k in (
        "r_out", "r_in", "r_one", "rb_pol", "code", "zz", "wr", "drift", "mirror"))
    return xr.Dataset(
        {"phase": (("tau", "x", "y"), two["phase"].values), "c": (("tau", "x", "y"), two["c"].values),
         "sigma_1": (("tau", "x", "y"), two["sigma_1"].values), "sigma_2": (("tau", "x", "y"), two["sigma_2"].values),
         "wrinkle_pattern": (("tau", "x", "y"), code,
                             {"long_name": "wrinkle pattern of the closure", "units": "1",
                              "flag_values": "0 1 2", "flag_meanings": "flat stripes zigzag",
                              "note": "nan outside the biofilm (phase < 1/2)"}),
         "wrinkle_amplitude": (("tau", "x", "y"), two["amplitude"].values,
                               {"long_name": "closure amplitude A~ = k_w A", "units": "1"}),
         "wrinkle_shape": (("tau", "x", "y"), two["shape"].values, {"long_name": "closure shape S~", "units": "1"}),
         "zigzag_radius_outward": (("tau",), zz["outward"], {"units": "R_b0"}),
         "zigzag_radius_inward": (("tau",), zz["towards the other"], {"units": "R_b0"}),
         "zigzag_radius_single": (("tau",), zz["single"], {"units": "R_b0"}),
         "zigzag_radius_polar": (("tau",), np.interp(tau, polar["tau"].values, zz["polar"]), {"units": "R_b0"}),
         "wrinkled_radius_outward": (("tau",), wr["outward"], {"units": "R_b0"}),
         "wrinkled_radius_polar": (("tau",), np.interp(tau, polar["tau"].values, wr["polar"]), {"units": "R_b0"}),
         "radius_outward": (("tau",), r_out), "radius_inward": (("tau",), r_in),
         "radius_single": (("tau",), r_one), "radius_polar": (("tau",), rb_pol), "mass_drift": (("tau",), drift),
         "mirror_defect_phase": (("tau",), mirror)},
        coords={"tau": tau, "x": two["x"].values, "y": two["y"].values},
        attrs={"units": "dimensionless (chemomech.Scales: R_b0 = 2 mm, tau_0 = 10 h, G_b = 1 kPa)",
               "centres": np.ravel(CENTRES), **{k: v for k, v in summary.items() if isinstance(v, (int, float, str))}})


def _print_summary(summary, st, png):
    """`make`'s printed lines."""
    eps, t_touch, t_end = summary["eps"], summary["touch_tau"], summary["tau_end"]
    print(f"{NAME}: two inocula of radius 1 at x = -1.5, +1.5 (the paper has no such scene); "
          f"dx = {st['dx']:g}, eps = {eps:.3g}")
    print(f"  model: {summary['model_reasons']}")
    print(f"  contact (radius towards the other {100 * CONTACT:g}% short of the outward one) at tau = "
          f"{t_touch:.3f} ({summary['touch_h']:.1f} h); before it the outward radius matches the single colony "
          f"on the same cells within {100 * summary['outward_vs_single_max_rel_before_touch']:.3f}% and the polar "
          f"run within {100 * summary['outward_vs_polar_max_rel_before_touch']:.2f}%")
    print(f"  at tau = {t_end:g} the colonies have not merged: the facing rims stop {summary['gap_end']:.3f} apart "
          f"({summary['gap_end_over_eps']:.2f} eps; phase at the midpoint {summary['midpoint_phase_end']:.2f}); "
          f"outward radius {summary['outward_radius_end']:.3f} vs single {summary['single_radius_end']:.3f}, "
          f"towards the other {summary['inward_radius_end']:.3f}")
    print(f"  facing rim: sigma_xx = {summary['inner_rim_sigma_xx']:.3g} (normal), sigma_yy = "
          f"{summary['inner_rim_sigma_yy']:.3g}, c = {summary['inner_rim_c']:.3g}; outer rim: sigma_xx = "
          f"{summary['outer_rim_sigma_xx']:.3g}, sigma_yy = {summary['outer_rim_sigma_yy']:.3g}, c = "
          f"{summary['outer_rim_c']:.3g}; centre sigma_1,2 = {summary['centre_sigma_1']:.3g}, "
          f"{summary['centre_sigma_2']:.3g}, c = {summary['centre_c']:.3g}")
    print(f"  wrinkles (sigma_c = {CRITICAL_STRESS:g}, script closure): at tau = {t_end:g} the zigzag core reaches "
          f"{summary['zigzag_radius_outward_end']:.3g} outward and {summary['zigzag_radius_inward_end']:.3g} towards the "
          f"other colony (single colony {summary['zigzag_radius_single_end']:.3g}, polar "
          f"{summary['zigzag_radius_polar_end']:.3g}; cells of {st['dx']:g}); wrinkled out to "
          f"{summary['wrinkled_radius_outward_end']:.3g} (polar {summary['wrinkled_radius_polar_end']:.3g}); "
          f"pattern cells not mirror-symmetric: {summary['pattern_mirror_mismatch_cells']}")
    print(f"  mass drift max {summary['max_mass_drift']:.2e}; mirror defect of phi max "
          f"{summary['max_mirror_defect_phase']:.1e}")
    print(f"  wrote {png}")
