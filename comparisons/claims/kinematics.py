"""The claims on growth, kinematics, stress and the nutrient (`comparisons.claims`)."""

from __future__ import annotations

import math

import numpy as np

from . import _base
from ._base import CONTRADICTED, NOT_ADDRESSED, PARTLY, REPRODUCED, _grade, _h, _passed, _read, Verdict


# ------------------------------------------------------------------ kinematics

def three_stages(ctx):
    s = _base.figure_summary(ctx, "kinematics")["paper"]
    t2, t3 = s["stage2_start_h"], s["stage3_start_h"]
    ok = math.isfinite(t2) and math.isfinite(t3) and 0.0 < t2 < t3 < 50.0
    return Verdict(
        REPRODUCED if ok else CONTRADICTED,
        f"xi 20, Q_0 2: rho = v(r_b/2)/(v_b/2) rises through 1/2 at {t2:.1f} h (stage II) and falls back at "
        f"{t3:.1f} h (stage III)",
        "reproduced if both boundaries exist and 0 < t_II < t_III < 50 h (comparisons.analysis.kinematic_stages)",
        ("kinematics.png", "s6.png"))


def stage1_duration(ctx):
    s = _base.figure_summary(ctx, "s7")
    slope = s["slope"]
    dev = abs(slope - 1.0)
    return Verdict(
        REPRODUCED if dev <= 0.15 else PARTLY if dev <= 0.3 else CONTRADICTED,
        f"log-log slope of T_1(xi) {slope:.3f} over xi = {s['xi'][0]:g}-{s['xi'][-1]:g} "
        f"(T_1 = first tau with u(1/2) > 1e-8, uniform growth)",
        "slope within 0.15 of 1: reproduced; within 0.3: partly (the threshold's log correction alone gives ~0.93)",
        ("s7.png",))


def stage2_exponents(ctx):
    from comparisons.figures.s8 import PRED_TAU, PRED_XI

    s = _base.figure_summary(ctx, "s8")
    rows, n_ok = [], 0
    for label, measured, pred in ([(f"d ln {k}/d tau", s["tau_slopes"][k], v) for k, v in PRED_TAU.items()]
                                  + [(f"d ln {k}/d ln xi at tau 6", s["xi_slopes"]["6.0"][k], v)
                                     for k, v in PRED_XI.items()]):
        ok = abs(measured - pred) <= max(0.05, 0.2 * abs(pred))
        n_ok += ok
        rows.append(f"{label} {measured:.3f} (SI {pred:g})")
    return Verdict(_grade(n_ok, len(rows)), "; ".join(rows) + f"; {n_ok} of {len(rows)} within the bar",
                   "each exponent within max(0.05, 20 %) of the SI's: all -> reproduced, some -> partly",
                   ("s8.png",))


def steady_edge_velocity(ctx):
    ds = _base.figure_data(ctx, "s6")
    from chemomech import Scales

    sc = Scales()
    t_h = np.asarray(sc.to_h(ds.tau.values))
    vb = np.asarray(sc.velocity_um_per_min(ds.v.values[:, -1]))
    late = t_h >= 30.0 - 1e-9
    spread = float((vb[late].max() - vb[late].min()) / vb[late].mean())
    return Verdict(
        REPRODUCED if spread <= 0.1 else PARTLY if spread <= 0.25 else CONTRADICTED,
        f"xi 20: v_b from {vb[late].min():.2f} to {vb[late].max():.2f} um/min over t = 30-50 h "
        f"(spread {100 * spread:.1f} % of the mean)",
        "(max - min)/mean of v_b over 30-50 h <= 10 %: reproduced; <= 25 %: partly",
        ("s6.png",))


def velocity_profiles(ctx):
    s = _base.figure_summary(ctx, "fig2")
    fit = _base.figure_summary(ctx, "s1")
    d = math.sqrt(s["msd"])
    return Verdict(
        REPRODUCED if d <= 0.1 else PARTLY if d <= 0.2 else CONTRADICTED,
        f"normalised MSD at xi 20, Q_0 2 against the 1, 6, 16 h profiles {s['msd']:.4f} (rms distance {d:.3f}); "
        f"best fit xi* {fit['friction_opt']:.3g}, Q_0* {fit['uptake_rate_opt']:.3g}, MSD* {fit['msd_opt']:.4f}",
        "rms normalised distance sqrt(MSD) <= 0.1 (0.5 mm or 0.3 um/min, Methods' L_0, V_0): reproduced; "
        "<= 0.2: partly",
        ("fig2.png", "s1.png"))


def active_rim(ctx):
    zone = _base.figure_summary(ctx, "fig2")["active_zone_mm"]
    late = {h: w for h, w in zone.items() if float(h) >= 15.0}
    lo, hi = min(late.values()), max(late.values())
    return Verdict(
        REPRODUCED if 0.7 <= lo and hi <= 1.3 else PARTLY if 0.5 <= lo and hi <= 2.0 else CONTRADICTED,
        "width of c > 0.5 at the rim: " + ", ".join(f"{h} h {w:.2f} mm" for h, w in late.items()),
        "every width after 15 h within 0.7-1.3 mm: reproduced; within 0.5-2 mm: partly",
        ("fig2.png",))


# ------------------------------------------------------------------ stresses before wrinkling

def anisotropy_positive(ctx):
    s6, s14 = _base.figure_data(ctx, "s6"), _base.figure_data(ctx, "s14")
    parts, worst = [], math.inf
    for label, alpha, stt in (("xi 20 (s6)", s6.anisotropy, s6.sigma_tt), ("xi 4 (s14 A)", s14.anisotropy_A,
                              s14.sigma_tt_A), ("xi 30 (s14 D)", s14.anisotropy_D, s14.sigma_tt_D)):
        a, st = np.asarray(alpha.values), np.asarray(stt.values)
        keep = np.isfinite(a) & (np.abs(st) > 1e-6)
        m = float(a[keep].min())
        worst = min(worst, m)
        parts.append(f"{label}: min alpha {m:+.2e}")
    return Verdict(REPRODUCED if worst >= -1e-3 else PARTLY if worst >= -0.05 else CONTRADICTED,
                   "; ".join(parts) + " over all saved times and nodes with |sigma_tt| > 1e-6",
                   "min alpha >= -1e-3: reproduced; >= -0.05: partly", ("s6.png", "s14.png"))


def rstar_moves_inward(ctx):
    s = _base.figure_summary(ctx, "fig3")
    x, a = np.array(s["r_star_over_rb"]), np.array(s["alpha_star"])
    mono = bool(np.all(np.diff(x) <= 0.02))
    ends = x[0] >= 0.8 and x[-1] <= 0.2
    iso = a[-1] <= 0.1 and a[-1] < a[0]
    n_ok = _passed((mono, ends, iso))
    return Verdict(
        _grade(n_ok, 3),
        f"t = 30 h: r*/r_b {x[0]:.2f} at xi {s['xi'][0]:.3g} -> {x[-1]:.2f} at xi {s['xi'][-1]:.3g} "
        f"(non-increasing: {mono}); alpha* {a[0]:.2f} -> {a[-1]:.2f}; {n_ok} of 3 tests hold",
        "three tests: r*/r_b non-increasing in xi (steps <= 0.02); >= 0.8 at the smallest and <= 0.2 at the largest "
        "xi; alpha* at the largest xi <= 0.1 and below its value at the smallest. All: reproduced",
        ("fig3.png",))


def edge_centre_crossing(ctx):
    s = _base.figure_summary(ctx, "fig3")
    fit = _base.figure_summary(ctx, "s1")["friction_opt"]
    x = s["edge_centre_crossing_xi"]
    if x is None:
        return Verdict(CONTRADICTED, "edge and centre |sigma_tt| at 30 h never cross over the xi sweep",
                       "a crossing within a factor 1.5 of xi(0.7 %)", ("fig3.png",))
    near = lambda ref: abs(math.log(x / ref)) <= math.log(1.5)
    return Verdict(
        REPRODUCED if near(20.0) else PARTLY if near(fit) else CONTRADICTED,
        f"edge = centre |sigma_tt| (30 h) at xi {x:.3g}; 0.7 % agar: xi 20 (paper), xi* {fit:.3g} (our fit of the "
        "velocity profiles)",
        "crossing within a factor 1.5 of the paper's xi 20: reproduced; only of our fitted xi*: partly",
        ("fig3.png",))


# ------------------------------------------------------------------ nutrient models

def _loglog_slope(tau, y, lo=1.0, hi=5.0):
    """Least-squares slope of ln y against ln tau over lo <= tau <= hi (10-50 h)."""
    tau, y = np.asarray(tau, float), np.asarray(y, float)
    keep = (tau >= lo - 1e-9) & (tau <= hi + 1e-9) & (y > 0)
    return float(np.polyfit(np.log(tau[keep]), np.log(y[keep]), 1)[0])


def thick_agar_centre(ctx):
    s = _base.figure_summary(ctx, "s2")
    ds = _read(ctx, "s2")
    slope_c = _loglog_slope(ds.tau.values, ds.monod_center_C.values)
    slope_1 = _loglog_slope(ds.tau_1d.values, ds.monod_center_1d.values)
    (c_lo, c_hi), (o_lo, o_hi) = s["slope_C_range"], s["slope_1d_range"]
    res = max(s["collapse_residual"].values())
    tests = (abs(slope_c + 0.5) <= 0.1, abs(slope_1 + 0.5) <= 0.1, res <= 0.05)
    n_ok = _passed(tests)
    return Verdict(
        _grade(n_ok, 3),
        f"log-log slope of the centre Monod factor over 10-50 h (least squares): model C {slope_c:.3f}, 1D column "
        f"{slope_1:.3f} (local slopes C {c_lo:.2f} .. {c_hi:.2f}, column {o_lo:.2f} .. {o_hi:.2f}); largest "
        f"collapse residual {res:.3f}; {n_ok} of 3 tests hold",
        "three tests: each least-squares slope (C, 1D column) within 0.1 of -1/2; collapse residual "
        "max|c - c_0 - (1 - c_0) erf| <= 0.05. All: reproduced, none: contradicted",
        ("s2.png",))


def _thin_agar(ctx, which):
    s = _base.figure_summary(ctx, "s3")
    b = s.get("B_vs_A", {}).get(which)
    if b is None:
        return Verdict(NOT_ADDRESSED + " (s3 gives no A-B comparison)", "-", "-", ("s3.png",))
    d = b["max_rel_r_b"]
    return Verdict(
        REPRODUCED if d <= 0.05 else PARTLY if d <= 0.15 else CONTRADICTED,
        f"J_0 = {b['J0']:.3g} ({'printed' if which == 'printed' else 'fitted to A'}): largest |r_b^B/r_b^A - 1| "
        f"over t = {_h(b['from_tau']):g}-50 h {100 * d:.1f} %, r_b(50 h) A {2 * b['r_b_A_50h']:.2f} mm, "
        f"B {2 * b['r_b_B_50h']:.2f} mm" + ("" if which == "printed" else
                                           f"; Q_0 H_s = {b['Q0_Hs']:.3g} (SI: Q_0 = J_0/H_s)"),
        "largest relative r_b difference <= 5 %: reproduced ('nearly identical'); <= 15 %: partly",
        ("s3.png",))


def thin_agar_printed(ctx):
    return _thin_agar(ctx, "printed")


def thin_agar_calibrated(ctx):
    return _thin_agar(ctx, "calibrated")


