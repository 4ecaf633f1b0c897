"""The claims on wrinkling, Fig. 4, the morphology switch, the leading angle and plasticity (`comparisons.claims`)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from . import _base
from ._base import CONTRADICTED, NOT_ADDRESSED, PARTLY, REPRODUCED, _grade, _h, _passed, _read, Verdict


def wrinkling_caps_stress(ctx):
    ds = _base.figure_data(ctx, "s11")
    rows, worst, flat_over = [], 0.0, 0.0
    for i, scene in enumerate(ds.scene.values):
        sc = float(ds.critical_stress.values[i])
        for c in ("script", "si"):
            m = max(float(np.nanmax(-ds[f"sigma_tt_{p}_{c}"].values[i])) for p in ("centre", "edge"))
            worst = max(worst, m / sc)
        fl = max(float(np.nanmax(-ds[f"sigma_tt_{p}_flat"].values[i])) for p in ("centre", "edge"))
        flat_over = max(flat_over, fl / sc)
        rows.append(f"{scene} (sigma_c {sc:.3g}): flat max |sigma_tt| {fl / sc:.2f} sigma_c")
    return Verdict(
        REPRODUCED if worst <= 1.02 else PARTLY if worst <= 1.2 else CONTRADICTED,
        f"largest relaxed |sigma_tt| at centre and edge, both closures, both scenes: {worst:.3f} sigma_c; "
        + "; ".join(rows),
        "relaxed |sigma_tt| <= 1.02 sigma_c: reproduced; <= 1.2 sigma_c: partly", ("s11.png",))


def wrinkling_feedback(ctx):
    s = _base.figure_summary(ctx, "s12")
    rows, n_ok, n = [], 0, 0
    for c, o in s.items():
        tests = (o["r_b_ratio_60h"] < 1.0, o["mean_delta_sigma_tt_after_onset"] > 0.0,
                 o["mean_delta_alpha_after_onset"] < 0.0)
        n_ok += _passed(tests)
        n += len(tests)
        rows.append(f"closure {c}: r_b(60 h)/r_b,-w {o['r_b_ratio_60h']:.3f}, mean Delta|s0_tt| "
                    f"{o['mean_delta_sigma_tt_after_onset']:+.2f}, mean Delta alpha0 {o['mean_delta_alpha_after_onset']:+.3f}")
    return Verdict(_grade(n_ok, n), "xi 36, sigma_c 9: " + "; ".join(rows) + f" ({n_ok} of {n} signs as the SI)",
                   "signs after the onset, each closure: r_b ratio < 1 (slower), mean Delta|s0_tt| > 0 (pre-stress "
                   "higher), mean Delta alpha0 < 0 (anisotropy lower). All: reproduced; some: partly",
                   ("s12.png",))


def _scene_runs(ctx, scenes):
    """Wrinkled runs (authors' script closure) of ``scenes`` [(xi, sigma_c)], cached where fig4 caches them."""
    from comparisons.wrinkles import scene_runs

    return scene_runs(ctx.out / "cache" / "wrinkle-scenes", [(xi, sc, "script") for xi, sc in scenes],
                      quick=ctx.quick, progress=ctx.progress)


def _soft_sigma_c():
    from comparisons.wrinkles import scaled_critical_stress

    return scaled_critical_stress(4.0, (36.0, 9.0))


def zigzag_core(ctx):
    from comparisons.analysis import prestress
    from comparisons.wrinkles import pattern_bounds

    _base.figure_summary(ctx, "s12")   # the kymograph of the 36/9 scene, drawn from the same cached runs
    scenes = [(36.0, 9.0), (4.0, _soft_sigma_c())]
    rows, n_ok = [], 0
    for (xi, sc), ds in zip(scenes, _scene_runs(ctx, scenes)):
        b = {k: float(v[-1]) for k, v in pattern_bounds(ds).items()}
        srr, stt = (a[-1] for a in prestress(ds))
        alpha0 = (stt - srr) / (stt + srr)
        r = ds.r.values[-1]
        zz = r <= b["zigzag_outer"] if math.isfinite(b["zigzag_outer"]) else np.zeros(r.size, bool)
        st = (r > b["zigzag_outer"] if zz.any() else True) & (r <= b["wrinkled_outer"]) & (r >= b["wrinkled_inner"])
        rb = float(ds.r_b[-1])
        core = zz.any() and b["zigzag_inner"] == 0.0 and b["zigzag_outer"] < b["wrinkled_outer"]
        iso = zz.any() and np.any(st) and float(np.nanmean(alpha0[zz])) < float(np.nanmean(alpha0[st]))
        n_ok += int(bool(core) and bool(iso))
        rows.append(f"xi {xi:g}, sigma_c {sc:.3g} at 60 h: zigzag r/r_b 0-{b['zigzag_outer'] / rb:.2f}, stripes to "
                    f"{b['wrinkled_outer'] / rb:.2f}; mean alpha0 zigzag "
                    + (f"{np.nanmean(alpha0[zz]):.3f}" if zz.any() else "-") + ", stripes "
                    + (f"{np.nanmean(alpha0[st]):.3f}" if np.any(st) else "-"))
    return Verdict(_grade(n_ok, len(scenes)), "; ".join(rows),
                   "per scene: a zigzag region from the centre inside the stripe annulus, with a lower mean pre-stress "
                   "anisotropy than the stripes. Both scenes: reproduced; one: partly",
                   ("s12.png",))


def _panel_scene(entry):
    """(xi, sigma_c) of one fig4 panel's numbers, or None."""
    if not isinstance(entry, dict):
        return None
    xi = next((entry[k] for k in ("friction", "xi") if isinstance(entry.get(k), (int, float))), None)
    sc = next((entry[k] for k in ("critical_stress", "sigma_c") if isinstance(entry.get(k), (int, float))), None)
    return (float(xi), float(sc)) if xi is not None and sc is not None else None


def _fig4_scenes(ctx):
    """{'C': (xi, sigma_c), 'D': ...} of the redrawn fig4 (C soft, D stiff), or None if fig4 does not give them."""
    s = _base.figure_summary(ctx, "fig4")
    got = {k: _panel_scene(s.get(k)) for k in ("C", "D")}
    if any(v is None for v in got.values()) or not got["C"][0] < got["D"][0]:
        return None
    return got


def _fig4_story(ctx, panel, numbers):
    """Per closure: the onset (fig4's numbers) and how the stripe region moves after it (fig4.nc's boundaries)."""
    ds = _read(ctx, "fig4")
    out = {}
    for c in ("script", "si"):
        o = numbers.get(c)
        if not isinstance(o, dict) or o.get("onset_tau") is None:
            out[c] = None
            continue
        sel = dict(scene=panel, closure=c)
        tau = ds.tau.values
        rb = ds.r_b.sel(**sel).values
        after = tau >= o["onset_tau"] - 1e-9
        inner = ds.wrinkled_inner.sel(**sel).values[after] / rb[after]
        outer = ds.wrinkled_outer.sel(**sel).values[after] / rb[after]
        first = lambda a: a[np.isfinite(a)][0] if np.isfinite(a).any() else math.nan
        out[c] = dict(o, reaches_centre=bool(np.nanmin(inner) == 0.0) if np.isfinite(inner).any() else False,
                      inward=bool(np.isfinite(inner).any() and np.nanmin(inner) < first(inner) - 0.05),
                      outward=bool(np.isfinite(outer).any() and np.nanmax(outer) > first(outer) + 0.05))
    return out


def _fig4_claim(ctx, panel, tests_of, criterion):
    scenes = _fig4_scenes(ctx)
    if scenes is None:
        return Verdict(NOT_ADDRESSED + " (fig4 does not give C = soft, D = stiff panels with (xi, sigma_c))", "-",
                       "-", ("fig4.png",))
    numbers = _base.figure_summary(ctx, "fig4")[panel]
    xi, sc = scenes[panel]
    rows, n_ok, n = [], 0, 0
    for c, o in _fig4_story(ctx, panel, numbers).items():
        if o is None:
            rows.append(f"closure {c}: no wrinkles by 60 h")
            n += 3
            continue
        tests = tests_of(o)
        n_ok += _passed(tests)
        n += len(tests)
        zz = f"{_h(o['zigzag_tau']):.1f} h at r/r_b {o['zigzag_r_over_rb']:.2f}" if math.isfinite(
            o["zigzag_tau"]) else "never"
        rows.append(f"closure {c}: first wrinkles {_h(o['onset_tau']):.1f} h at r/r_b {o['onset_r_over_rb']:.2f}, "
                    f"stripes reach the centre {o['reaches_centre']}, spread outward {o['outward']}, zigzag {zz}")
    return Verdict(_grade(n_ok, n), f"panel {panel}, xi {xi:.3g}, sigma_c {sc:.3g}: " + "; ".join(rows)
                   + f"; {n_ok} of {n} tests hold", criterion, ("fig4.png",))


def fig4_soft(ctx):
    return _fig4_claim(
        ctx, "C", lambda o: (o["onset_r_over_rb"] >= 0.8, o["reaches_centre"],
                             math.isfinite(o["zigzag_tau"]) and o["zigzag_tau"] > o["onset_tau"]
                             and o["zigzag_r_over_rb"] < 0.5),
        "per closure, three tests: onset at r/r_b >= 0.8 ('near the outer edge'); the stripe region then reaches the "
        "centre; zigzags later, in the core (r/r_b < 0.5). All: reproduced")


def fig4_stiff(ctx):
    return _fig4_claim(
        ctx, "D", lambda o: (o["onset_r_over_rb"] < 0.5, o["outward"],
                             math.isfinite(o["zigzag_tau"]) and o["zigzag_tau"] - o["onset_tau"] <= 0.2
                             and o["zigzag_r_over_rb"] < 0.5),
        "per closure, three tests: onset at r/r_b < 0.5 ('in the center'); the stripe region's outer edge then moves "
        "out by > 0.05 r_b; zigzags in the core within 2 h of the onset ('simultaneously'). All: reproduced")


def morphology_switch(ctx):
    if not _base._figure_exists("switch"):
        return Verdict(NOT_ADDRESSED + " (switch figure missing)", "-", "-", ("switch.png",))
    s = _base.figure_summary(ctx, "switch")
    v = s.get("verdict")
    if isinstance(v, dict):
        word, reason = v.get("verdict"), v.get("reason", "")
    elif isinstance(v, (list, tuple)):
        word, reason = (list(v) + [""])[:2]
    else:
        text = str(v)
        word = next((w for w in (REPRODUCED, PARTLY, CONTRADICTED) if text.startswith(w)), None)
        reason = text[len(word):].lstrip(" :;-,") if word else text
    if word not in (REPRODUCED, PARTLY, CONTRADICTED):
        return Verdict(NOT_ADDRESSED + " (the switch figure gives no verdict)", str(v), "-", ("switch.png",))
    window, literal = s.get("window"), s.get("literal")
    return Verdict(word, f"{reason}; window {json.dumps(window, default=str)[:400]}; literal recipe "
                         f"{json.dumps(literal, default=str)[:400]}",
                   "the switch figure's own verdict (comparisons/switch.py): a pair (xi_soft, xi_hard) from the data "
                   "with the soft agar starting at the rim and the stiff one at the centre, in the data's order",
                   ("switch.png",))


# ------------------------------------------------------------------ leading angle, plasticity

def leading_angle(ctx):
    s = _base.figure_summary(ctx, "fig2e")
    phi, pa, pf = (np.array(s[k]) for k in ("phi_deg", "phi_pred_authors_deg", "phi_pred_fit_deg"))
    rms_a = float(np.sqrt(np.mean((pa - phi) ** 2)))
    rms_f = float(np.sqrt(np.mean((pf - phi) ** 2)))
    rising = bool(np.all(np.diff(phi) > 0))
    return Verdict(
        REPRODUCED if rms_a <= 5.0 and rising else PARTLY if rms_a <= 10.0 or rising else CONTRADICTED,
        f"measured phi {', '.join(f'{p:.1f}' for p in phi)} deg rises with agar: {rising}; Eq. 3 (F_e,tt 0.8) "
        f"with the authors' friction: {', '.join(f'{p:.1f}' for p in pa)} deg (rms {rms_a:.1f} deg), with our "
        f"fitted friction: rms {rms_f:.1f} deg",
        "rms(Eq. 3 with the authors' friction - measured) <= 5 deg and phi rising: reproduced; rms <= 10 deg or "
        "phi rising: partly",
        ("fig2e.png",))


def yielded_film(ctx):
    s = _base.figure_summary(ctx, "s14")
    fits, peak = s["effective_friction"], s["peak_sigma_tt"]
    rows, n_ok = [], 0
    for k in ("B", "C"):
        f = fits[k]
        ratio = max(p / pa for p, pa in zip(peak[k], peak["A"]))
        tests = (f["xi"] > 4.0 and f["misfit"] <= 0.03, ratio <= 0.5)
        n_ok += _passed(tests)
        rows.append(f"({k}) best elastic xi' {f['xi']:.1f}, RMS r_b misfit {100 * f['misfit']:.1f} %; peak "
                    f"|sigma_tt| <= {ratio:.2f} of the elastic row's")
    return Verdict(_grade(n_ok, 4), "xi 4: " + "; ".join(rows) + f"; {n_ok} of 4 tests hold",
                   "per plastic row (B deformation theory, C von Mises): an elastic xi' > 4 fits r_b(t) to <= 3 % RMS; "
                   "peak |sigma_tt| <= 0.5 of the elastic row A's at 30/45/60 h. All four: reproduced",
                   ("s14.png",))


#: growth switched off at 30 h, watched to 35 h (SI VII: "the stresses quickly drop when growth is stopped")
GROWTH_STOP_TAU, GROWTH_WATCH = 3.0, 0.5


def _growth_stop_runs(ctx):
    from chemomech import ModelParameters
    from chemomech.results import cached_run

    nodes = 31 if ctx.quick else 101
    out = {}
    for label, kw in (("elastic", {}), ("von Mises", dict(plasticity="von-mises", yield_stress=0.2,
                                                           plastic_modulus=0.1))):
        p = ModelParameters(friction=4.0, growth_until=GROWTH_STOP_TAU, **kw)

        def compute(p=p):
            from lagrangian import solve

            return solve(p, tau_end=GROWTH_STOP_TAU + GROWTH_WATCH, save_every=0.05, nodes=nodes)

        out[label] = cached_run(ctx.out / "cache" / "growth-stop", "growth-stop",
                                {"params": repr(p), "nodes": nodes, "tau_end": GROWTH_STOP_TAU + GROWTH_WATCH,
                                 "save_every": 0.05}, compute)
    return out


def _draw_growth_stop(ctx, runs):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from chemomech.results import atomic_file

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    cols = []
    for label, ds in runs.items():
        t = _h(1.0) * ds.tau.values
        m = np.mean(-ds.sigma_tt.values, axis=1)
        a.plot(t, m, label=label)
        b.plot(t, 2.0 * ds.r_b.values, label=label)
        cols.append((label, t, m, 2.0 * ds.r_b.values))
    for ax in (a, b):
        ax.axvline(_h(GROWTH_STOP_TAU), color="0.5", ls=":", lw=1, label="growth stops")
        ax.set_xlabel("t (h)")
        ax.legend(fontsize=8)
    a.set(ylabel="mean |sigma_tt| over the nodes (kPa, G_b = 1 kPa)", title="hoop stress, xi = 4")
    b.set(ylabel="r_b (mm)", title="biofilm radius")
    fig.suptitle("SI VII: growth switched off at 30 h" + ("   [quick]" if ctx.quick else ""))
    fig.tight_layout()
    with atomic_file(ctx.out / "growth-stop.png") as tmp:
        fig.savefig(tmp, dpi=100, format="png")
    plt.close(fig)
    lines = ["law,t_h,mean_abs_sigma_tt_kPa,r_b_mm"]
    for label, t, m, rb in cols:
        lines += [f"{label},{x:.4f},{y:.6g},{z:.6g}" for x, y, z in zip(t, m, rb)]
    with atomic_file(ctx.out / "growth-stop.csv") as tmp:
        Path(tmp).write_text("\n".join(lines) + "\n")


def growth_stop(ctx):
    runs = _growth_stop_runs(ctx)
    _draw_growth_stop(ctx, runs)
    rows, drop = [], {}
    for label, ds in runs.items():
        tau = ds.tau.values
        k0 = int(np.argmin(np.abs(tau - GROWTH_STOP_TAU)))
        m = np.mean(-ds.sigma_tt.values, axis=1)
        drop[label] = 1.0 - m[-1] / m[k0]
        moved = float(ds.r_b[-1] / ds.r_b[k0] - 1.0)
        drop[label + " moved"] = moved
        rows.append(f"{label}: mean |sigma_tt| falls by {100 * drop[label]:.0f} % in {_h(GROWTH_WATCH):g} h, "
                    f"r_b moves {100 * moved:.1f} %")
    d, moved = drop["von Mises"], drop["von Mises moved"]
    return Verdict(
        REPRODUCED if d >= 0.5 and moved <= 0.05 else PARTLY if d >= 0.2 else CONTRADICTED,
        "xi 4, growth off at 30 h: " + "; ".join(rows),
        "von Mises mean |sigma_tt| falls by >= 50 % within 5 h while r_b moves <= 5 %: reproduced; falls by >= 20 %: "
        "partly", ("growth-stop.png",))

