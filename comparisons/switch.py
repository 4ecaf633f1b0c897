r"""The agar-dependent morphology switch, tested (issue 25 item 2; docs/model.md section 9).

The paper's text: on soft, low-concentration agar (small friction xi) "radial wrinkles initiate
near the outer edge, then propagate inward"; on stiff agar (large xi) they "initiate in the
center". Its recipe: sigma_c of the soft scene chosen so that wrinkling starts when it does in
experiment, sigma_c of the stiff one inferred by the Methods' scaling

.. math::

    \sigma_c = k\,\xi^{2/3}\qquad(\sigma_c \sim G_s^{2/3},\ \xi \sim G_s),

so one k describes both agars. This module computes, from flat Lagrangian runs (exact until the
first onset: `comparisons.wrinkles.onsets`; the first wrinkles therefore do not depend on the
closure, which acts only once an element has wrinkled) and wrinkled runs to check them:

* (A) `window`: the k for which the soft friction xi_s starts at the rim (r/r_b >= 1/2, or the
  stricter >= 0.8, "near the edge") while the stiff xi_h starts at the centre (r/r_b < 1/2);
* (B) `literal`: sigma_c of the soft scene fitted so that its first wrinkles come at the 0.4 %
  data's onset, sigma_c of the stiff scene by xi^(2/3); onset times and places of both against the
  0.4 % and 0.7 % data; and what would reproduce the data (`what_would`): the exponent m in
  sigma_c ~ xi^m that puts the stiff onset at the 0.7 % time, and the xi ratios for which
  the 2/3 law gives both places and the order of the onset times.

Frictions from the data (`agar_frictions`). 0.7 % agar: xi = 20 (the paper's fit, Q_0 = 2) and
xi = 7.7 with Q_0 = 4.2 (this project's refit on the three published velocity profiles,
`biofilm fit velocity`, docs/model.md section 11 item 10). 0.4 % agar: no friction is published.
The Methods set eta ~ G_s, so xi(0.4)/xi(0.7) = G_s(0.4)/G_s(0.7); the leading-angle file's
``scaled_friction`` is eta v_b/G_b at 0.6-1.5 % agar, with eta from the same G_s scaling
(`comparisons.figures.fig2e`). The nearest pair, 0.6 and 0.8 %, gives a power law in the agar
concentration, extrapolated to 0.4 and interpolated at 0.7 % (`friction_ratios`): the ratio of
eta v_b; divided by the 0.4/0.7 ratio of the kymographs' edge speeds over 14-38 h (the leading
angle's window), the ratio of eta alone. The first is the choice, the second is drawn
beside it, and the soft friction is swept over `RATIOS` times xi(0.7) around both.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["AGAR_07", "RATIOS", "K_RANGE", "data_onsets", "friction_ratios", "agar_frictions", "critical_stress",
           "place", "window", "fitted_critical_stress", "literal", "what_would", "study", "verdict"]

#: 0.7 % agar: (xi, Q_0) of the paper's fit and of this project's refit (docs/model.md section 11 item 10)
AGAR_07 = {"paper": (20.0, 2.0), "fit": (7.7, 4.2)}
#: xi(0.4 %)/xi(0.7 %) swept around the estimates (`friction_ratios`)
RATIOS = (0.03, 0.05, 0.08, 0.12, 0.2, 0.3, 0.5, 0.8)
#: the k range searched for windows (sigma_c = k xi^(2/3))
K_RANGE = (0.3, 5.0)
#: leading-angle window: 24-48 h after inoculation = 14-38 h of the kymographs (`comparisons.figures.fig2e`)
SPEED_WINDOW_H = (14.0, 38.0)


def _fei(name):
    from comparisons.analysis import fei2021_dir

    d = np.genfromtxt(fei2021_dir() / name, delimiter=",", names=True)
    return {k: np.asarray(d[k], float) for k in d.dtype.names}


#: the friction family of main Fig. 4C-D's panels (`fig4_scenes`)
FIG4_FAMILY = "paper"


def data_onsets():
    """First radial pattern in the measured kymographs (main Fig. 1B; 0 means absent in the files).

    Returns {'0.4': ..., '0.7': ...} with ``t_h``, ``tau`` (tau_0 = 10 h), the radial region's
    ``inner_mm``/``outer_mm``, ``r_b_mm`` and ``r_over_rb`` (the region's middle over r_b), and the
    edge speed ``v_b_mm_per_h`` over `SPEED_WINDOW_H` (least squares).

    >>> d = data_onsets(); d["0.4"]["t_h"], d["0.7"]["t_h"], round(d["0.4"]["r_over_rb"], 2)
    (32.5, 16.25, 0.87)
    """
    from chemomech import Scales

    s = Scales()
    out = {}
    for agar in ("0.4", "0.7"):
        tab = _fei(f"kymograph_agar{agar}.csv")
        t, rb = tab["t_h"], tab["biofilm_radius_mm"]
        k = int(np.argmax(tab["radial_pattern_outer_radius_mm"] > 0))
        inner, outer = float(tab["radial_pattern_inner_radius_mm"][k]), float(tab["radial_pattern_outer_radius_mm"][k])
        win = (t >= SPEED_WINDOW_H[0]) & (t <= SPEED_WINDOW_H[1])
        out[agar] = dict(t_h=float(t[k]), tau=float(s.from_h(t[k])), inner_mm=inner, outer_mm=outer,
                         r_b_mm=float(rb[k]), r_over_rb=0.5 * (inner + outer) / float(rb[k]),
                         v_b_mm_per_h=float(np.polyfit(t[win], rb[win], 1)[0]))
    return out


def friction_ratios():
    """xi(0.4 %)/xi(0.7 %) from the leading-angle data (see the module docstring).

    Returns ``leading_angle`` (the ratio of eta v_b, power law through 0.6 and 0.8 %),
    ``power`` (its exponent in the agar concentration), ``speed_ratio`` (v_b(0.4)/v_b(0.7) of the
    kymographs) and ``leading_angle_per_speed`` (the ratio of eta alone).

    >>> r = friction_ratios(); round(r["leading_angle"], 3), round(r["power"], 2)
    (0.159, 3.28)
    """
    d = _fei("leading_angle.csv")
    a, f = d["agar_percent"], d["scaled_friction_mean"]
    i, j = int(np.argmin(abs(a - 0.6))), int(np.argmin(abs(a - 0.8)))
    p = math.log(f[j] / f[i]) / math.log(a[j] / a[i])
    ratio = (0.4 / 0.7) ** p
    on = data_onsets()
    speed = on["0.4"]["v_b_mm_per_h"] / on["0.7"]["v_b_mm_per_h"]
    return dict(leading_angle=float(ratio), power=float(p), speed_ratio=float(speed),
                leading_angle_per_speed=float(ratio / speed))


def agar_frictions(ratios=RATIOS):
    """Per family ('paper', 'fit'): xi and Q_0 of 0.7 % agar, the estimated xi of 0.4 %, and the swept soft xi.

    >>> f = agar_frictions(); f["paper"]["hard"], round(f["paper"]["soft"], 2)
    (20.0, 3.19)
    """
    r = friction_ratios()
    out = {}
    for fam, (xi_h, q) in AGAR_07.items():
        est = {"leading_angle": round(xi_h * r["leading_angle"], 10),
               "leading_angle_per_speed": round(xi_h * r["leading_angle_per_speed"], 10)}
        out[fam] = dict(hard=xi_h, uptake_rate=q, soft=est["leading_angle"], estimates=est,
                        soft_sweep=sorted({round(xi_h * x, 10) for x in ratios} | set(est.values())))
    return out


def critical_stress(k, friction):
    """sigma_c = k xi^(2/3) (the Methods' scaling: `comparisons.wrinkles.k_critical_stress`)."""
    from comparisons.wrinkles import k_critical_stress

    return k_critical_stress(k, friction)


def place(series, friction, ks):
    """First wrinkles at sigma_c = k xi^(2/3) for each k: `comparisons.wrinkles.onsets` of one flat series."""
    from comparisons.wrinkles import onsets

    return onsets(series, critical_stress(ks, friction))


def _rim_ok(o, threshold):
    return np.isfinite(o["tau"]) & (np.nan_to_num(o["r_over_rb"], nan=-1.0) >= threshold)


def _centre_ok(o):
    from comparisons.wrinkles import RIM_FROM

    return np.isfinite(o["tau"]) & (np.nan_to_num(o["r_over_rb"], nan=2.0) < RIM_FROM)


def window(soft, xi_s, hard, xi_h, threshold, *, k_range=K_RANGE, n=4001, xtol=1e-6):
    """The k intervals where xi_s starts at r/r_b >= ``threshold`` and xi_h at the centre (r/r_b < 1/2).

    ``soft`` and ``hard`` are flat-run series (`comparisons.studies.onset_series`). The condition
    is evaluated on ``n`` log-spaced k in ``k_range`` (exact on each: the flat-run shortcut) and
    each edge refined by bisection to ``xtol`` (relative). Returns a list of (k_min, k_max),
    possibly empty; an interval touching ``k_range`` is cut there.
    """
    def ok(ks):
        ks = np.atleast_1d(ks)
        return _rim_ok(place(soft, xi_s, ks), threshold) & _centre_ok(place(hard, xi_h, ks))

    ks = np.geomspace(*k_range, n)
    flags = ok(ks)

    def edge(lo, hi, inside_lo):
        while hi / lo - 1 > xtol:
            mid = math.sqrt(lo * hi)
            if bool(ok(mid)[0]) == inside_lo:
                lo = mid
            else:
                hi = mid
        return lo if inside_lo else hi

    out, j = [], 0
    while j < n:
        if flags[j]:
            i = j
            while j + 1 < n and flags[j + 1]:
                j += 1
            k0 = float(ks[0]) if i == 0 else edge(float(ks[i - 1]), float(ks[i]), False)
            k1 = float(ks[-1]) if j == n - 1 else edge(float(ks[j]), float(ks[j + 1]), True)
            out.append((k0, k1))
        j += 1
    return out


def fitted_critical_stress(series, tau):
    """The sigma_c whose first wrinkles come at ``tau``: the flat run's running max of max_R |s0_tt| there."""
    M = np.maximum.accumulate(np.asarray(series["hoop_max"], float))
    return float(np.interp(float(tau), np.asarray(series["tau"], float), M))


def _onset(series, sc):
    from comparisons.wrinkles import onsets, place_name

    o = onsets(series, [sc])
    t, x = float(o["tau"][0]), float(o["r_over_rb"][0])
    return dict(sigma_c=float(sc), tau=t, r_over_rb=x, place=place_name(x) if math.isfinite(x) else "none",
                zigzag=bool(o["zigzag"][0]))


def literal(soft, xi_s, hard, xi_h, data):
    """The paper's recipe: sigma_c of xi_s fitted to the 0.4 % onset time, sigma_c of xi_h = that (xi_h/xi_s)^(2/3).

    Returns ``soft`` and ``hard``: sigma_c, k, onset tau and r/r_b, place and first pattern (nan
    time: no wrinkles by the series' end), with the data's onsets beside (``data``).
    """
    sc_s = fitted_critical_stress(soft, data["0.4"]["tau"])
    sc_h = sc_s * (xi_h / xi_s) ** (2.0 / 3.0)
    out = {"soft": dict(friction=float(xi_s), k=sc_s / xi_s ** (2 / 3), **_onset(soft, sc_s)),
           "hard": dict(friction=float(xi_h), k=sc_h / xi_h ** (2 / 3), **_onset(hard, sc_h)),
           "data": {a: dict(tau=data[a]["tau"], t_h=data[a]["t_h"], r_over_rb=data[a]["r_over_rb"]) for a in data}}
    return out


def reproduces(soft_onset, hard_onset, threshold):
    """Both places (soft r/r_b >= threshold, hard < 1/2) and the data's order (the soft agar later)."""
    from comparisons.wrinkles import RIM_FROM

    ok = all(math.isfinite(o["tau"]) for o in (soft_onset, hard_onset))
    return bool(ok and soft_onset["r_over_rb"] >= threshold and hard_onset["r_over_rb"] < RIM_FROM
                and soft_onset["tau"] > hard_onset["tau"])


def what_would(soft, xi_s, hard, xi_h, data):
    """What reproduces both data onsets: sigma_c fitted at each agar's own onset time, and the exponent m it implies.

    sigma_c(xi_s) at the 0.4 % time and sigma_c(xi_h) at the 0.7 % time (each exact from its flat
    run); m = ln(sigma_h/sigma_s)/ln(xi_h/xi_s) is the exponent of sigma_c ~ xi^m that joins them.
    ``m_same_time`` is the exponent at which the stiff agar would wrinkle at the soft agar's
    time: the data's order (stiff first) needs m below it. Returns both onsets (places at those
    sigma_c), m and m_same_time.
    """
    sc_s = fitted_critical_stress(soft, data["0.4"]["tau"])
    sc_h = fitted_critical_stress(hard, data["0.7"]["tau"])
    sc_same = fitted_critical_stress(hard, data["0.4"]["tau"])
    lr = math.log(xi_h / xi_s)
    return dict(m=float(math.log(sc_h / sc_s) / lr), m_same_time=float(math.log(sc_same / sc_s) / lr),
                soft=_onset(soft, sc_s), hard=_onset(hard, sc_h))


def verdict(literal_result, windows, lags=()):
    """("reproduced" | "partly" | "contradicted", reason) from the literal recipe and the windows.

    reproduced: the literal recipe at the estimated frictions gives the soft agar's first wrinkles
    near the edge (r/r_b >= 0.8), the stiff agar's at the centre and the soft agar's later;
    partly: it does not, but some k puts soft at the rim and stiff at the centre (a window);
    contradicted: neither. ``lags``: `lag` in those windows (the reason says whether the order holds).
    """
    from comparisons.wrinkles import EDGE_FROM

    s, h = literal_result["soft"], literal_result["hard"]
    if reproduces(s, h, EDGE_FROM):
        return "reproduced", "the paper's recipe gives the soft agar's first wrinkles near the edge, later than the stiff agar's at the centre"
    some = [w for w in windows if w]
    why = (f"literal recipe: soft at r/r_b {s['r_over_rb']:.2f} ({s['tau'] * 10:.1f} h), stiff "
           + (f"at r/r_b {h['r_over_rb']:.2f} ({h['tau'] * 10:.1f} h)" if math.isfinite(h["tau"]) else "not wrinkled by 60 h")
           + "; data: soft 0.87 r_b at 32.5 h, stiff 0.38 r_b at 16.25 h")
    lags = [x[0] for x in lags if math.isfinite(x[0])]
    if some:
        order = ("; in none of them does the soft agar wrinkle later (largest lag soft - stiff "
                 f"{max(lags) * 10:.1f} h)" if lags and max(lags) <= 0 else
                 (f"; the soft agar wrinkles later somewhere in them, by up to {max(lags) * 10:.1f} h (data: "
                  "16.25 h)" if lags else ""))
        return "partly", why + f"; a k window with soft rim-first and stiff centre-first exists for {len(some)} of the xi pairs" + order
    return "contradicted", why + "; no k puts the soft agar at the rim and the stiff one at the centre"


def study(cache_dir, *, quick=False, progress=False, scheduler=None, ratios=RATIOS):
    """Everything (A) and (B) need, from cached flat runs: a dict (see `comparisons.figures.switch`).

    Keys: ``frictions`` (`agar_frictions`), ``ratios`` (`friction_ratios`), ``data``
    (`data_onsets`), ``series`` {(family, xi): flat series}, ``windows`` {(family, xi_s, criterion):
    [(k_min, k_max), ...]} with criterion 'rim' (r/r_b >= 1/2) or 'edge' (>= 0.8), ``lag`` (`lag` in the
    widest window, same keys), ``literal`` and
    ``what_would`` {(family, xi_s): ...}, ``numerics``.
    """
    from comparisons.wrinkles import EDGE_FROM, FIGURE_NUMERICS, RIM_FROM, figure_series

    num = FIGURE_NUMERICS[bool(quick)]
    fr = agar_frictions(ratios)
    data = data_onsets()
    points = []
    for fam, f in fr.items():
        points += [(fam, f["hard"], f["uptake_rate"])] + [(fam, x, f["uptake_rate"]) for x in f["soft_sweep"]]
    got = figure_series(cache_dir, [(xi, q) for _, xi, q in points], num, progress=progress, scheduler=scheduler)
    series = {(fam, float(xi)): sr for (fam, xi, _), sr in zip(points, got)}
    windows, lit, would, order = {}, {}, {}, {}
    for fam, f in fr.items():
        hard = series[(fam, f["hard"])]
        for xi_s in f["soft_sweep"]:
            soft = series[(fam, float(xi_s))]
            for crit, thr in (("rim", RIM_FROM), ("edge", EDGE_FROM)):
                windows[(fam, float(xi_s), crit)] = w = window(soft, xi_s, hard, f["hard"], thr)
                order[(fam, float(xi_s), crit)] = lag(soft, xi_s, hard, f["hard"], widest(w))
            lit[(fam, float(xi_s))] = literal(soft, xi_s, hard, f["hard"], data)
            would[(fam, float(xi_s))] = what_would(soft, xi_s, hard, f["hard"], data)
    return dict(frictions=fr, ratios=friction_ratios(), data=data, series=series, windows=windows, lag=order,
                literal=lit, what_would=would, numerics=num)


def lag(soft, xi_s, hard, xi_h, w, n=201):
    """The largest onset lag tau_soft - tau_stiff over k in the window ``w`` (n log-spaced k) and its k; nan if no window.

    The data's order (the soft agar later: 32.5 h against 16.25 h) needs it positive somewhere.
    """
    if not w:
        return float("nan"), float("nan")
    ks = np.geomspace(w[0], w[1], n)
    d = place(soft, xi_s, ks)["tau"] - place(hard, xi_h, ks)["tau"]
    j = int(np.nanargmax(d))
    return float(d[j]), float(ks[j])


def fig4_scenes(cache_dir, *, quick=False, progress=False, scheduler=None):
    """The three panels' scenes: {name: dict(friction, critical_stress, uptake_rate, label, how)}.

    C and D from `literal` on the two flat runs (cached in ``cache_dir``), for `comparisons.figures.fig4` and
    the coupled figure.
    """
    from pathlib import Path

    from comparisons.wrinkles import FIGURE_NUMERICS, REFERENCE, figure_series

    f = agar_frictions()[FIG4_FAMILY]
    q, xi_h, xi_s = f["uptake_rate"], f["hard"], f["soft"]
    soft, hard = figure_series(Path(cache_dir), [(xi_s, q), (xi_h, q)], FIGURE_NUMERICS[bool(quick)],
                               progress=progress, scheduler=scheduler)
    data = data_onsets()
    lit = literal(soft, xi_s, hard, xi_h, data)
    r = friction_ratios()
    sc_s, sc_h = lit["soft"]["sigma_c"], lit["hard"]["sigma_c"]
    return {
        "C": dict(friction=xi_s, critical_stress=sc_s, uptake_rate=q,
                  label=f"C (soft, 0.4 %): xi = {xi_s:.3g}, sigma_c = {sc_s:.3g}",
                  how=f"xi = {xi_h:g} x {r['leading_angle']:.3f} (eta v_b ratio 0.4/0.7 % from the leading-angle data); "
                      f"sigma_c fitted: first wrinkles at {data['0.4']['t_h']:g} h (0.4 % data)",
                  short=f"xi: 20 x {r['leading_angle']:.3f} (leading-angle data); sigma_c: onset at "
                        f"{data['0.4']['t_h']:g} h (0.4 % data)"),
        "D": dict(friction=xi_h, critical_stress=sc_h, uptake_rate=q,
                  label=f"D (stiff, 0.7 %): xi = {xi_h:g}, sigma_c = {sc_h:.3g}",
                  how=f"xi = {xi_h:g} (the paper's fit on 0.7 % agar); sigma_c = {sc_s:.3g} ({xi_h:g}/{xi_s:.3g})^(2/3)",
                  short=f"xi: the paper's 0.7 % fit; sigma_c = C's x ({xi_h:g}/{xi_s:.3g})^(2/3)"),
        "script": dict(friction=REFERENCE[0], critical_stress=REFERENCE[1], uptake_rate=2.0,
                       label=f"the authors' script defaults: high friction, xi = {REFERENCE[0]:g}, sigma_c = {REFERENCE[1]:g}",
                       how="the published FEniCS script's parameters (biofilm_morphogenesis_circle_CLEANED.py)",
                       short="the published FEniCS script's parameters"),
    }


def pair_name(family, xi_s, xi_h, uptake_rate):
    """The key of one (soft, stiff) friction pair.

    >>> pair_name("paper", 3.185, 20.0, 2.0)
    'paper: xi_s 3.19 / xi_h 20 (Q_0 2)'
    """
    return f"{family}: xi_s {xi_s:.3g} / xi_h {xi_h:g} (Q_0 {uptake_rate:g})"


def widest(intervals):
    """The widest (k_min, k_max) of a list (ratio k_max/k_min), or None."""
    return max(intervals, key=lambda w: w[1] / w[0]) if intervals else None


def window_table(st, closures=("script", "si")):
    """{closure: {pair_name: {'rim': (k_min, k_max) | None, 'edge': ...}}} from `study` (widest interval each).

    The first wrinkles come before any closure acts (`comparisons.wrinkles.onsets`), so both
    closures have the same windows; `closure_check` measures that on wrinkled runs.
    """
    table = {}
    for fam, f in st["frictions"].items():
        for xi_s in f["soft_sweep"]:
            name = pair_name(fam, xi_s, f["hard"], f["uptake_rate"])
            table[name] = {c: widest(st["windows"][(fam, float(xi_s), c)]) for c in ("rim", "edge")}
    return {c: {k: dict(v) for k, v in table.items()} for c in closures}


def chosen_pair(st):
    """The pair and k of the redrawn Fig. 4 C-D (part C), or None if no estimated pair has a window.

    Preference: an estimated pair (`agar_frictions` estimates, the paper's family first) with a
    window for 'near the edge' (r/r_b >= 0.8); else one with a rim window (>= 1/2). k is the
    geometric middle of that window. Returns dict(family, soft, hard, uptake_rate, criterion, k, window).
    """
    fr = st["frictions"]
    cands = [(fam, xi) for fam in ("paper", "fit") for xi in fr[fam]["estimates"].values()]
    for crit in ("edge", "rim"):
        for fam, xi_s in cands:
            w = widest(st["windows"][(fam, float(xi_s), crit)])
            if w:
                return dict(family=fam, soft=float(xi_s), hard=fr[fam]["hard"], uptake_rate=fr[fam]["uptake_rate"],
                            criterion=crit, k=math.sqrt(w[0] * w[1]), window=w)
    return None


def window_refinement(cache_dir, st, *, quick=False, progress=False, scheduler=None):
    """The windows of the estimated pairs recomputed from flat runs at finer settings (nodes doubled, rtol / 10).

    ``quick``: the paper family's leading-angle pair only. Returns {(family, xi_s, criterion, which):
    dict(chosen=(k_min, k_max) | None, finer=..., change=largest
    relative change of a bound)} and the largest change of the onset place over the k grid of the
    map (r/r_b, where both runs wrinkle; a place that jumps between centre and rim between the two
    runs counts only at k where it does not jump).
    """
    from comparisons.wrinkles import EDGE_FROM, RIM_FROM, figure_series, finer

    fr = st["frictions"]
    if quick:      # the code path only: the paper family's first estimate
        fr = {"paper": dict(fr["paper"], estimates={"leading_angle": fr["paper"]["soft"]})}
    pts = sorted({(fam, float(x)) for fam in fr for x in list(fr[fam]["estimates"].values()) + [fr[fam]["hard"]]})
    ks = np.geomspace(*K_RANGE, 121)
    out, worst_place = {}, 0.0
    for which in ("nodes", "rtol"):
        got = figure_series(cache_dir, [(xi, fr[fam]["uptake_rate"]) for fam, xi in pts], finer(st["numerics"], which),
                            progress=progress, scheduler=scheduler)
        fine = {p: g for p, g in zip(pts, got)}
        for fam, xi in pts:
            a, b = place(st["series"][(fam, xi)], xi, ks), place(fine[(fam, xi)], xi, ks)
            both = np.isfinite(a["r_over_rb"]) & np.isfinite(b["r_over_rb"])
            d = np.abs(a["r_over_rb"] - b["r_over_rb"])[both]
            d = d[d < 0.25]                           # a jump moved across a grid k: judged on the k bounds below
            worst_place = max(worst_place, float(d.max()) if d.size else 0.0)
        for fam, f in fr.items():
            for xi_s in f["estimates"].values():
                for crit, thr in (("rim", RIM_FROM), ("edge", EDGE_FROM)):
                    w0 = widest(st["windows"][(fam, float(xi_s), crit)])
                    w1 = widest(window(fine[(fam, float(xi_s))], xi_s, fine[(fam, f["hard"])], f["hard"], thr))
                    change = (max(abs(w1[0] / w0[0] - 1), abs(w1[1] / w0[1] - 1)) if w0 and w1
                              else (0.0 if w0 is None and w1 is None else float("inf")))
                    out[(fam, float(xi_s), crit, which)] = dict(chosen=w0, finer=w1, change=change)
    return out, worst_place


def closure_check(runs_by_closure, st, pair):
    """The flat-run shortcut's first wrinkles against wrinkled runs of each closure at the chosen pair.

    ``runs_by_closure``: {closure: {'soft': Dataset, 'hard': Dataset}} at sigma_c = k xi^(2/3).
    Returns {closure: {'soft'|'hard': dict(shortcut=r/r_b, run=r/r_b, same_place=bool, tau, run_tau)}}.
    """
    from comparisons.wrinkles import RIM_FROM, run_onset

    out = {}
    for c, sets in runs_by_closure.items():
        out[c] = {}
        for side in ("soft", "hard"):
            xi = pair[side]
            short = place(st["series"][(pair["family"], float(xi))], xi, [pair["k"]])
            x0 = float(short["r_over_rb"][0])
            on = run_onset(sets[side])
            x1 = float("nan") if on is None else on["r_over_rb"]
            out[c][side] = dict(shortcut=x0, run=x1, same_place=bool((x0 >= RIM_FROM) == (x1 >= RIM_FROM)),
                                tau=float(short["tau"][0]), run_tau=float("nan") if on is None else on["tau"])
    return out
