"""Main Fig. 1C: the measured edge height profile on 0.6 % agar at 22 h against the model's h = gamma H and Eq. 3's angle.

Data: ``surface_profile_agar0.6_t22h.csv`` (a confocal line profile across the biofilm's edge,
0.6 % agar, t = 22 h; z = 0 is the agar surface). The line crosses the edge twice: the height
rises from the agar at about 0.65 mm and falls back at about 4.35 mm, with the wedge-shaped rim,
the plateau and the radial stripes between (the paper's Fig. 1C text). Both edges are read.

What is compared, and how it is scaled (nothing is fitted to this profile):

* *Leading angle.* Measured: a straight line fitted to each rim's wedge (the heights between
  20 % and 80 % of the plateau next to it, the plateau being the median height 0.3-1.0 mm inside
  the edge); its slope is tan(phi), its zero the edge. Model: main Eq. 3 at the 0.6 % agar's rest
  angle phi_0 = arctan(0.201) (``leading_angle.csv``, measured 12 h after inoculation), F_e,tt =
  0.8 (main Fig. 2E's value, as in fig2e) and the 0.6 % friction eta v_b/G_b read as fig2e reads
  it: the authors' value 0.309 rescaled by our fit's xi*/20 (filled), and the authors' own
  (open). The published steady angle of ``leading_angle.csv`` (21.9 +- 3.7 degrees at 0.6 %) is
  drawn as a band.
* *Thickness.* The model's h = gamma H at 22 h (tau = 2.2): the Lagrangian flat run (no wrinkling;
  the parameters of main Fig. 2C-D but the friction) at the 0.6 % agar's xi, against the distance
  from the edge, d = r_b - r. H is the paper's 50 um (SI Table S2: estimated from the thickness on
  0.4 % agar), *not* fitted: the model has no wedge (h(r_b) = gamma(r_b) H > 0), so its profile is
  drawn from the measured edge, with Eq. 3's wedge z = d tan(phi) up to where it meets h. The
  printed ratio of the measured plateau to the model's h at the same d is what H would have to be
  scaled by to match (not used).
* *The 0.6 % friction.* xi ~ eta/G_b, and the authors' column is (eta/G_b)* v_b with
  (eta/G_b)* = xi* (H/R_b0)/(R_b0/tau_0) scaled with G_s (fig2e's docstring). No kymograph of
  0.6 % agar ships, so v_b is the 0.7 % kymograph's 14-38 h edge speed (fig2e's): xi_0.6 =
  xi_fit x (column at 0.6 %) / (column the same formula gives at 0.7 %, with xi* = 20 and that v_b).

Not drawn: the paper's height map (left of Fig. 1C; no map ships, only this line profile).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from comparisons.figures._edge import friction_per_velocity, read_leading_angle, steady_angle

NAME = "fig1c"
#: the figures whose cached runs this one reads: `figure all` makes it after them: the fit of s1 (cached in OUT/cache/fit*)
READS = ("s1",)
AGAR = 0.6
T_H = 22.0
#: F_e,tt of main Fig. 2E (fig2e's F_MAIN)
F_TT = 0.8
#: the plateau next to an edge: median height over this range of distances inside it (mm)
PLATEAU_MM = (0.3, 1.0)
#: the wedge: the heights between these fractions of the plateau
WEDGE = (0.2, 0.8)
#: the 0.7 % kymograph window of the edge speed v_b (h after expansion starts; fig2e's STEADY_WINDOW_H)
STEADY_WINDOW_H = (14.0, 38.0)


def read_profile(data_dir=None):
    """(distance along the line in mm, height in um) of ``surface_profile_agar0.6_t22h.csv``."""
    from comparisons.analysis import fei2021_dir

    path = (Path(data_dir) if data_dir else fei2021_dir()) / "surface_profile_agar0.6_t22h.csv"
    d = np.genfromtxt(path, delimiter=",", names=True)
    return np.asarray(d["distance_mm"], float), np.asarray(d["height_um"], float)


def edge_fit(x, z, side):
    """The rim at one end of the profile (``side`` 'left': rising, 'right': falling): a dict of the plateau
    height (um), the wedge's slope tan(phi) (um/um, positive), the edge's position (mm, where the fitted wedge
    line is at z = 0) and the wedge's points used.

    The edge is first located where the height crosses half the profile's median biofilm height; the plateau
    is the median over `PLATEAU_MM` inside it, the wedge the points between `WEDGE` of it (contiguous, next
    to the edge)."""
    if side == "right":
        out = edge_fit(x[-1] - x[::-1], z[::-1], "left")
        out["edge_mm"] = float(x[-1] - out["edge_mm"])
        out["x_wedge"] = x[-1] - out["x_wedge"]
        return out
    inside = z > 0.5 * np.median(z[z > 0.25 * z.max()])
    k0 = int(np.argmax(inside))  # first point on the biofilm
    x0 = x[k0]
    plateau = float(np.median(z[(x >= x0 + PLATEAU_MM[0]) & (x <= x0 + PLATEAU_MM[1])]))
    lo, hi = WEDGE[0] * plateau, WEDGE[1] * plateau
    # contiguous run of wedge points around the first crossing
    k_lo = k0
    while k_lo > 0 and z[k_lo - 1] >= lo:
        k_lo -= 1
    k_hi = k0
    while k_hi + 1 < z.size and z[k_hi + 1] <= hi:
        k_hi += 1
    sel = slice(k_lo, k_hi + 1)
    slope, icpt = np.polyfit(x[sel] * 1000.0, z[sel], 1)  # um per um
    return {"plateau_um": plateau, "slope": float(slope), "edge_mm": float(-icpt / slope / 1000.0),
            "x_wedge": x[sel].copy(), "n_wedge": int(k_hi + 1 - k_lo)}


def friction_06(xi_fit, xi_paper, vb_07_mm_per_h):
    """The 0.6 % agar's eta v_b/G_b (ours, authors') and its xi (see the module docstring)."""
    d = read_leading_angle()
    k = int(np.argmin(np.abs(d["agar_percent"] - AGAR)))
    col = float(d["scaled_friction_mean"][k])
    x07_paper = friction_per_velocity(xi_paper) * vb_07_mm_per_h
    return {"x_authors": col, "x_fit": col * xi_fit / xi_paper, "xi_06": xi_fit * col / x07_paper,
            "x07_paper": x07_paper, "phi0": float(np.arctan(d["initial_value_mean"][k])),
            "phi_meas": float(np.arctan(d["steady_slope_mean"][k])),
            "phi_meas_lo": float(np.arctan(d["steady_slope_mean"][k] - d["steady_slope_std"][k])),
            "phi_meas_hi": float(np.arctan(d["steady_slope_mean"][k] + d["steady_slope_std"][k]))}


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts):
    """The profile, both rims' fits, Eq. 3's angles and the model's h = gamma H at 22 h: one Dataset
    (what ``fig1c.nc`` holds)."""
    import xarray as xr

    from chemomech import ModelParameters, Scales
    from comparisons.analysis import read_kymograph
    from comparisons.fitting import fit_cache_dir, fit_velocity
    from lagrangian import solve

    out_dir = Path(out_dir)
    sc = Scales()
    fit = fit_velocity(quick=quick, cache_dir=fit_cache_dir(out_dir, quick), scheduler=scheduler, progress=progress)
    xi_fit, xi_paper = float(fit.attrs["friction_opt"]), float(fit.attrs["paper_friction"])
    tk, rk = read_kymograph()
    win = (tk >= STEADY_WINDOW_H[0]) & (tk <= STEADY_WINDOW_H[1])
    vb_07 = float(np.polyfit(tk[win], rk[win], 1)[0])  # mm/h
    fr = friction_06(xi_fit, xi_paper, vb_07)
    phi_fit = float(steady_angle(np.array([fr["x_fit"]]), fr["phi0"], F_TT)[0])
    phi_auth = float(steady_angle(np.array([fr["x_authors"]]), fr["phi0"], F_TT)[0])

    x, z = read_profile()
    fits = {s: edge_fit(x, z, s) for s in ("left", "right")}

    tau = T_H / sc.time_h
    params = ModelParameters(friction=fr["xi_06"])
    ds = solve(params, tau_end=tau, save_every=tau / (4 if quick else 11), nodes=51 if quick else 201,
               progress=progress)
    last = ds.isel(tau=-1)
    if abs(float(last.tau) - tau) > 1e-9:
        raise RuntimeError(f"fig1c: the run ended at tau = {float(last.tau)}, not {tau}")
    r_mm = sc.to_mm(last.r.values)
    rb_mm = float(sc.to_mm(last.r_b.values))
    h_um = last.vertical_stretch.values * sc.thickness_um
    d_model = rb_mm - r_mm[::-1]

    out = xr.Dataset(
        {"height_um": ("x", z, {"long_name": "measured height (0.6 % agar, t = 22 h)", "units": "um"}),
         "model_h_um": ("d", h_um[::-1], {"long_name": "model thickness h = gamma H (H = 50 um), flat run",
                                         "units": "um"})},
        coords={"x": ("x", x, {"long_name": "distance along the line profile", "units": "mm"}),
                "d": ("d", d_model, {"long_name": "distance from the edge r_b - r", "units": "mm"})},
        attrs={"data": "surface_profile_agar0.6_t22h.csv; leading_angle.csv (0.6 %); kymograph_agar0.7.csv (v_b)",
               "H_um": sc.thickness_um, "t_h": T_H, "F_tt": F_TT, "friction_fit_xi": xi_fit,
               "friction_paper_xi": xi_paper, "xi_06": fr["xi_06"], "edge_speed_0.7_mm_per_h": vb_07,
               "friction_06_fit": fr["x_fit"], "friction_06_authors": fr["x_authors"],
               "phi0_deg": np.degrees(fr["phi0"]), "phi_eq3_fit_deg": np.degrees(phi_fit),
               "phi_eq3_authors_deg": np.degrees(phi_auth), "phi_published_deg": np.degrees(fr["phi_meas"]),
               "phi_published_lo_deg": np.degrees(fr["phi_meas_lo"]),
               "phi_published_hi_deg": np.degrees(fr["phi_meas_hi"]), "model_r_b_mm": rb_mm,
               "model_nodes": int(ds.sizes["R0"])})
    for s, f in fits.items():
        out.attrs[f"{s}_edge_mm"] = f["edge_mm"]
        out.attrs[f"{s}_plateau_um"] = f["plateau_um"]
        out.attrs[f"{s}_phi_deg"] = float(np.degrees(np.arctan(f["slope"])))
        out.attrs[f"{s}_wedge_points"] = f["n_wedge"]
        out.attrs[f"{s}_wedge_from_mm"] = float(f["x_wedge"].min())
        out.attrs[f"{s}_wedge_to_mm"] = float(f["x_wedge"].max())
        dp = 0.5 * (PLATEAU_MM[0] + PLATEAU_MM[1])
        out.attrs[f"{s}_model_h_at_plateau_um"] = float(np.interp(dp, d_model, h_um[::-1]))
    return out.assign_attrs(fig_quick=int(quick))


def _from_edge(ds, side):
    """(distance from the edge in mm, measured height) of one rim, from the edge inwards (negative: agar)."""
    x, z = ds.x.values, ds.height_um.values
    e = ds.attrs[f"{side}_edge_mm"]
    d = x - e if side == "left" else e - x
    return d, z


def draw(ds, fig=None):
    """A: the whole line profile with the model's h drawn in from both edges; B: both rims against the
    distance from the edge, with the measured and Eq. 3's angles."""
    from comparisons import style

    a = ds.attrs
    quick = bool(a.get("fig_quick"))
    fig, (axa, axb) = style.figure(fig, 1, 2, figsize=(13, 4.8), quick=quick,
                                   gridspec_kw=dict(width_ratios=(1.5, 1)))
    x, z = ds.x.values, ds.height_um.values
    d_m, h_m = ds.d.values, ds.model_h_um.values
    H = a["H_um"]
    phi_fit = np.radians(a["phi_eq3_fit_deg"])

    def model_edge(d):
        """The model's h from the edge, with Eq. 3's wedge (our friction) up to where it meets h."""
        h = np.interp(d, d_m, h_m, left=np.nan, right=np.nan)
        return np.minimum(h, np.tan(phi_fit) * d * 1000.0)

    axa.plot(x, z, color="k", lw=1.0, label="measured (0.6 % agar, 22 h)")
    for side, sign in (("left", 1.0), ("right", -1.0)):
        e = a[f"{side}_edge_mm"]
        span = 0.5 * (a["right_edge_mm"] - a["left_edge_mm"])
        dd = np.linspace(0.0, span, 400)
        axa.plot(e + sign * dd, model_edge(dd), color="C0", lw=1.6,
                 label=rf"model $h = \gamma H$ ($H$ = {H:g} µm) with Eq. 3's wedge" if side == "left" else None)
        axa.axvline(e, color="0.5", lw=0.7, ls=":")
    axa.set(xlabel="distance along the line profile (mm)", ylabel=r"height $z$ (µm)",
            xlim=(x[0], x[-1]), ylim=(-5, 1.25 * max(z.max(), np.nanmax(h_m))),
            title=rf"line profile across the edge; model at $\xi$ = {a['xi_06']:.3g}, $t$ = {a['t_h']:g} h")
    axa.legend(loc="upper center", ncol=2)

    for side, c in (("left", "k"), ("right", "0.45")):
        d, zz = _from_edge(ds, side)
        axb.plot(d, zz, color=c, lw=1.0, label=f"measured, {side} rim: $\\phi$ = {a[f'{side}_phi_deg']:.1f}°")
    dd = np.linspace(0.0, 1.2, 300)
    axb.plot(dd, np.interp(dd, d_m, h_m), color="C0", lw=1.6, ls="-",
             label=rf"model $h = \gamma H$ (flat run, $r_\mathrm{{b}}$ = {a['model_r_b_mm']:.2f} mm)")
    dw = np.linspace(0.0, 0.45, 50)
    for deg_, ls, lab in ((a["phi_eq3_fit_deg"], "--", "Eq. 3, our friction"),
                          (a["phi_eq3_authors_deg"], "-.", "Eq. 3, authors' friction"),
                          (a["phi0_deg"], ":", r"rest angle $\phi_0$")):
        axb.plot(dw, np.tan(np.radians(deg_)) * dw * 1000.0, color="C3", ls=ls, lw=1.3,
                 label=f"{lab}: {deg_:.1f}°")
    lo, hi = np.tan(np.radians([a["phi_published_lo_deg"], a["phi_published_hi_deg"]]))
    axb.fill_between(dw, lo * dw * 1000.0, hi * dw * 1000.0, color="C2", alpha=0.25, lw=0,
                     label=f"published steady angle {a['phi_published_deg']:.1f}° ± std")
    axb.set(xlabel=r"distance from the edge $r_\mathrm{b} - r$ (mm)", ylabel=r"height $z$ (µm)",
            xlim=(-0.3, 1.2), ylim=(-5, 1.4 * max(a["left_plateau_um"], np.interp(1.2, d_m, h_m))),
            title="the rim: wedge and leading angle")
    axb.legend(loc="lower right", fontsize=7.5)
    fig.suptitle("Edge height profile, measured (Fei et al., main Fig. 1C) and modelled; nothing fitted to the profile"
                 + ("  [quick]" if quick else ""))
    style.letter_panels((axa, axb), "AB")
    return fig


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    import matplotlib.pyplot as plt

    from chemomech.results import write_atomic
    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ds = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    fig = draw(ds)
    save(fig, out_dir / f"{NAME}.png", dpi=120, quick=quick, margins=dict(top=0.55, wspace=1.0))
    plt.close(fig)
    out = ds.copy()
    out.attrs.pop("fig_quick")
    write_atomic(out, out_dir / f"{NAME}.nc")
    a = ds.attrs
    print(f"{NAME}: edge height profile, {AGAR:g} % agar at t = {T_H:g} h (main Fig. 1C), against the model "
          f"(H = {a['H_um']:g} um, the paper's; nothing fitted to the profile)")
    print(f"  0.6 % friction: eta v_b/G_b = {a['friction_06_fit']:.3f} (our fit, xi* = {a['friction_fit_xi']:.3g}; "
          f"authors {a['friction_06_authors']:.3f}); xi = {a['xi_06']:.3g} (v_b of 0.7 % agar, "
          f"{a['edge_speed_0.7_mm_per_h'] * 1000 / 60:.2f} um/min)")
    for s in ("left", "right"):
        print(f"  measured {s} rim: edge at {a[f'{s}_edge_mm']:.3f} mm, phi = {a[f'{s}_phi_deg']:.1f} deg "
              f"({a[f'{s}_wedge_points']} points, {a[f'{s}_wedge_from_mm']:.3f}-{a[f'{s}_wedge_to_mm']:.3f} mm); "
              f"plateau {a[f'{s}_plateau_um']:.1f} um against the model's h = {a[f'{s}_model_h_at_plateau_um']:.1f} um "
              f"at 0.65 mm (ratio {a[f'{s}_plateau_um'] / a[f'{s}_model_h_at_plateau_um']:.2f})")
    print(f"  leading angle: measured here {a['left_phi_deg']:.1f} / {a['right_phi_deg']:.1f} deg; published "
          f"(leading_angle.csv) {a['phi_published_deg']:.1f} deg ({a['phi_published_lo_deg']:.1f}-"
          f"{a['phi_published_hi_deg']:.1f}); Eq. 3 (F_e,tt = {F_TT:g}, phi_0 = {a['phi0_deg']:.1f} deg): "
          f"{a['phi_eq3_fit_deg']:.1f} deg (our friction), {a['phi_eq3_authors_deg']:.1f} deg (authors')")
    print(f"  model at 22 h: r_b = {a['model_r_b_mm']:.2f} mm, h(r_b) = {ds.model_h_um.values[0]:.1f} um, "
          f"h(0) = {ds.model_h_um.values[-1]:.1f} um ({a['model_nodes']} nodes)")
    return {k: (float(v) if isinstance(v, (int, float, np.floating)) else v) for k, v in a.items()
            if k not in ("fig_quick", "data")}
