"""The paper's claims about its model, each checked against the model's numbers (``biofilm report``).

One function per claim. Each takes a `Context` (the output folder, ``quick`` for coarse
settings) and returns a `Verdict`: the model's numbers, the criterion they were compared
with, the verdict (`REPRODUCED`, `PARTLY`, `CONTRADICTED` or `NOT_ADDRESSED`) and the
figure(s) it cites. The paper's words and their section are in `CLAIMS`, beside the function.

The checks read what the figures compute: a claim asks for a figure through the registry
(`figure_summary`, which makes it with `comparisons.figures.make_figure` into the output
folder and keeps its returned numbers), reads the data the figure wrote beside its picture,
or calls the computing functions the figures call (`comparisons.wrinkles`,
`comparisons.analysis`). Runs are cached where the figures cache them (``OUT/cache``); the
figures' returned numbers are cached in ``OUT/cache/report`` under a key that covers the
source of the solvers and of `comparisons`, so a rerun recomputes nothing and changed code
recomputes everything it touches.

Every verdict comes from numbers compared with the criterion written in its row; nothing
here states a verdict without computing it.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["CLAIMS", "Context", "Verdict", "REPRODUCED", "PARTLY", "CONTRADICTED", "NOT_ADDRESSED",
           "VERDICTS", "figure_summary", "check", "check_all", "FIGURES"]

REPRODUCED, PARTLY, CONTRADICTED, NOT_ADDRESSED = "reproduced", "partly", "contradicted", "not addressed"
VERDICTS = (REPRODUCED, PARTLY, CONTRADICTED, NOT_ADDRESSED)
#: the solver packages whose source the cached figure numbers depend on (with `_source_names`)
_SOLVERS = ("chemomech", "lagrangian", "eulerian", "nutrient3d")
#: modules of `comparisons` that draw no figure: editing them does not change a figure's numbers
_NOT_FIGURE_CODE = ("__init__", "__main__", "claims", "report", "cli")
#: the Fig. 4C (authors' script: high friction) and the xi^(2/3)-scaled soft scene (xi = 4)
_WRINKLE_SCENES = {"xi 36, sigma_c 9": (36.0, 9.0), "xi 4, sigma_c 2.08": (4.0, None)}


@dataclass
class Context:
    """Where a check writes (``out``: figures, ``out/cache``: runs) and how coarse it runs."""

    out: Path
    quick: bool = False
    progress: bool = False
    log: list = field(default_factory=list)

    def __post_init__(self):
        self.out = Path(self.out)


@dataclass
class Verdict:
    """One claim's check: the model's numbers, the criterion, the verdict and the figures cited."""

    verdict: str
    numbers: str
    criterion: str
    figures: tuple = ()

    def __post_init__(self):
        if not any(self.verdict == v or self.verdict.startswith(v + " (") for v in VERDICTS):
            raise ValueError(f"verdict {self.verdict!r}: allowed {VERDICTS}")


def _jsonable(obj):
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (set, tuple)):
        return list(obj)
    return repr(obj)


def _plain(obj):
    """``obj`` as JSON gives it back (str keys, lists; non-finite floats kept)."""
    return json.loads(json.dumps(obj, default=_jsonable))


def _source_names() -> tuple:
    """What a figure's numbers depend on: the solvers, every module and subpackage of `comparisons`
    (its figures, studies, data) but this module, `comparisons.report` and the command line."""
    here = Path(__file__).parent
    mods = [f"comparisons.{p.stem}" for p in here.glob("*.py") if p.stem not in _NOT_FIGURE_CODE]
    subs = [f"comparisons.{p.parent.name}" for p in here.glob("*/__init__.py")]
    return _SOLVERS + tuple(sorted(mods + subs))


def figure_summary(ctx: Context, name: str, **options) -> dict:
    """The numbers ``make`` of figure ``name`` returns, the figure drawn into ``ctx.out`` (cached).

    The summary is kept in ``ctx.out/cache/report/NAME-<digest>.json``; the digest covers the
    figure, ``quick``, the options and the source of the solvers and of `comparisons` (`_source_names`:
    not of the claims, the report or the command line, so a changed criterion re-judges cached numbers). It is used
    only while the figure's picture is in ``ctx.out`` and not inside
    `chemomech.results.fresh_cache`. What the figure printed goes to ``ctx.log``.
    """
    from chemomech.results import cache_is_fresh, full_key, key_digest, make_folder, atomic_file

    from comparisons.figures import make_figure

    stored = full_key({"figure": name, "quick": bool(ctx.quick), "options": options}, _source_names())
    folder = make_folder(ctx.out / "cache" / "report")
    path = folder / f"{name}-{key_digest(stored)}.json"
    if path.exists() and (ctx.out / f"{name}.png").exists() and not cache_is_fresh():
        try:
            entry = json.loads(path.read_text())
            if entry.get("key") == _plain(stored):
                return entry["summary"]
        except (OSError, ValueError):
            pass
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        summary = make_figure(name, ctx.out, quick=ctx.quick, progress=ctx.progress, **options)
    ctx.log.append(f"--- figure {name}\n{text.getvalue().rstrip()}")
    summary = _plain(summary)
    with atomic_file(path) as tmp:
        Path(tmp).write_text(json.dumps({"key": _plain(stored), "summary": summary}, indent=1))
    return summary


def _figure_exists(name: str) -> bool:
    from comparisons.figures import available

    return name in available()


def _read(ctx, name):
    import xarray as xr

    with xr.open_dataset(ctx.out / f"{name}.nc") as ds:
        return ds.load()


def figure_data(ctx, name):
    """The data file of figure ``name`` at its default options, the figure made first if its cached
    numbers are not fresh (`figure_summary`): never a data file an earlier code left in ``ctx.out``."""
    figure_summary(ctx, name)
    return _read(ctx, name)


def _grade(n_ok: int, n: int) -> str:
    """All criteria met: reproduced; none: contradicted; some: partly."""
    return REPRODUCED if n_ok == n else CONTRADICTED if n_ok == 0 else PARTLY


def _passed(tests) -> int:
    """How many of ``tests`` (bools, numpy bools among them) hold (numpy's bool + bool is a logical or)."""
    return sum(1 for t in tests if bool(t))


def _h(tau) -> float:
    return 10.0 * float(tau)      # tau_0 = 10 h (chemomech.Scales)


# ------------------------------------------------------------------ kinematics

def three_stages(ctx):
    s = figure_summary(ctx, "kinematics")["paper"]
    t2, t3 = s["stage2_start_h"], s["stage3_start_h"]
    ok = math.isfinite(t2) and math.isfinite(t3) and 0.0 < t2 < t3 < 50.0
    return Verdict(
        REPRODUCED if ok else CONTRADICTED,
        f"xi 20, Q_0 2: rho = v(r_b/2)/(v_b/2) rises through 1/2 at {t2:.1f} h (stage II) and falls back at "
        f"{t3:.1f} h (stage III)",
        "reproduced if both boundaries exist and 0 < t_II < t_III < 50 h (comparisons.analysis.kinematic_stages)",
        ("kinematics.png", "s6.png"))


def stage1_duration(ctx):
    s = figure_summary(ctx, "s7")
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

    s = figure_summary(ctx, "s8")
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
    ds = figure_data(ctx, "s6")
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
    s = figure_summary(ctx, "fig2")
    fit = figure_summary(ctx, "s1")
    d = math.sqrt(s["msd"])
    return Verdict(
        REPRODUCED if d <= 0.1 else PARTLY if d <= 0.2 else CONTRADICTED,
        f"normalised MSD at xi 20, Q_0 2 against the 1, 6, 16 h profiles {s['msd']:.4f} (rms distance {d:.3f}); "
        f"best fit xi* {fit['friction_opt']:.3g}, Q_0* {fit['uptake_rate_opt']:.3g}, MSD* {fit['msd_opt']:.4f}",
        "rms normalised distance sqrt(MSD) <= 0.1 (0.5 mm or 0.3 um/min, Methods' L_0, V_0): reproduced; "
        "<= 0.2: partly",
        ("fig2.png", "s1.png"))


def active_rim(ctx):
    zone = figure_summary(ctx, "fig2")["active_zone_mm"]
    late = {h: w for h, w in zone.items() if float(h) >= 15.0}
    lo, hi = min(late.values()), max(late.values())
    return Verdict(
        REPRODUCED if 0.7 <= lo and hi <= 1.3 else PARTLY if 0.5 <= lo and hi <= 2.0 else CONTRADICTED,
        "width of c > 0.5 at the rim: " + ", ".join(f"{h} h {w:.2f} mm" for h, w in late.items()),
        "every width after 15 h within 0.7-1.3 mm: reproduced; within 0.5-2 mm: partly",
        ("fig2.png",))


# ------------------------------------------------------------------ stresses before wrinkling

def anisotropy_positive(ctx):
    s6, s14 = figure_data(ctx, "s6"), figure_data(ctx, "s14")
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
    s = figure_summary(ctx, "fig3")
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
    s = figure_summary(ctx, "fig3")
    fit = figure_summary(ctx, "s1")["friction_opt"]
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
    s = figure_summary(ctx, "s2")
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
    s = figure_summary(ctx, "s3")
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


# ------------------------------------------------------------------ wrinkling

def wrinkling_caps_stress(ctx):
    ds = figure_data(ctx, "s11")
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
    s = figure_summary(ctx, "s12")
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

    figure_summary(ctx, "s12")   # the kymograph of the 36/9 scene, drawn from the same cached runs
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
    s = figure_summary(ctx, "fig4")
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
    numbers = figure_summary(ctx, "fig4")[panel]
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
    if not _figure_exists("switch"):
        return Verdict(NOT_ADDRESSED + " (switch figure missing)", "-", "-", ("switch.png",))
    s = figure_summary(ctx, "switch")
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
    s = figure_summary(ctx, "fig2e")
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
    s = figure_summary(ctx, "s14")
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


#: (key, section, the paper's words, check): one row of the report each
CLAIMS = (
    ("three-stages", "main, 'Biofilm expansion has three kinematic stages'; SI III",
     "In the initial stage, the interior of the biofilm is stationary while the biofilm edge moves slowly outward. "
     "[...] at the second stage, the entire biofilm undergoes uniform expansion with a radial velocity v that is "
     "linearly proportional to r. At later times, in the third stage, the biofilm expansion in the central region "
     "slows due to the depletion of nutrients", three_stages),
    ("stage-1-duration", "SI III, Stage I; Fig. S7",
     "this suggests that the time a biofilm spends in the first stage T_1 is proportional to xi. Both the "
     "self-similar ansatz and the dependence of T_1 on xi are verified in the simulation", stage1_duration),
    ("stage-2-exponents", "SI III, Stage II; Fig. S8",
     "All of the scaling relations derived above are verified by the simulations (Fig. S8).", stage2_exponents),
    ("stage-3-edge-velocity", "main, three kinematic stages; SI III, Stage III",
     "the edge of the biofilm continues to move outward with a steady velocity (Fig. S6)", steady_edge_velocity),
    ("active-rim", "main, 'Biofilm expansion has three kinematic stages'",
     "Once a steadily expanding state is achieved after about 15 h, most of the growth is restricted to the narrow "
     "nutrient-rich zone a_c ~ 1 mm near the rim of the biofilm (Figs. 2C and S3)", active_rim),
    ("velocity-profiles", "main, 'Biofilm expansion has three kinematic stages'; Fig. 2D; Methods",
     "These three kinematic stages are also observed in experiments and our model predictions closely match the "
     "measured velocity profiles (Fig. 2D).", velocity_profiles),
    ("anisotropy-positive", "main, 'Non-uniform biofilm growth results in anisotropic stress'; Fig. 3C",
     "Note that the stress anisotropy is always positive (Fig. 3C), meaning that the compressive hoop stress is "
     "always larger in magnitude than the radial stress.", anisotropy_positive),
    ("r-star-friction", "main, 'Friction favors isotropic stress ...'; Fig. 3D-E",
     "r* is near the biofilm edge when friction is small, while r* is near the biofilm center when friction is large "
     "(Figs. 3D and E). Moreover, the stress anisotropy alpha*_sigma at r* decreases towards zero (isotropic stress "
     "state) with increasing friction", rstar_moves_inward),
    ("edge-centre-crossing", "main, Fig. 3F caption",
     "When the circumferential stress at the edge of the biofilm is larger (smaller) than the circumferential stress "
     "at the center, radial patterns start forming near the edge (near the center) [...] In experiments, the "
     "transition between two different morphologies occurs at 0.7% agar concentration", edge_centre_crossing),
    ("thick-agar-centre", "SI IIE; Fig. S2",
     "Thus the concentration of nutrients underneath the core of biofilm evolves in time as "
     "c(r=0, z=0, tau) ~ tau^(-1/2). [Fig. S2B inset:] the evolution of the nutrient field c_z can be collapsed onto "
     "a master curve", thick_agar_centre),
    ("thin-agar-printed-J0", "SI IIE; Fig. S3 (B: K = 0.4, J = 0.26)",
     "Fig. S3 shows that the results for models A and B are in fact nearly identical except at very early times",
     thin_agar_printed),
    ("thin-agar-calibrated-J0", "SI IIE; Fig. S3 ('Simulation parameters were chosen such that the three models "
     "result in similar biofilm expansion dynamics')",
     "the reduced 2D model of nutrient dynamics approximates the averaged nutrient concentration [...] with the "
     "maximum uptake rate Q_0 = J_0/H_s", thin_agar_calibrated),
    ("wrinkling-caps-stress", "main, 'The evolution of the stress field ...'; SI VI; Fig. S11",
     "Once wrinkling occurs, this relaxation mechanism prevents the magnitude of compressive stresses from "
     "increasing beyond the critical stress", wrinkling_caps_stress),
    ("wrinkling-feedback", "SI VI, 'A coarse-grained description of post-wrinkling evolution'; Figs. S11-S12",
     "compared to the case where the wrinkling instability is prevented [...], the expansion of the wrinkled biofilm "
     "is slowed, the pre-stress anisotropy is reduced, and the magnitude of compressive true stress is reduced while "
     "that of the pre-stress is increased", wrinkling_feedback),
    ("zigzag-core", "main, 'The in-plane stress field determines the morphology ...'",
     "radial wrinkles form in the outer regions, where the stress is predominantly circumferential, whereas zigzag "
     "wrinkles form in the core region where the stress is largely isotropic", zigzag_core),
    ("fig4-soft-agar", "main, 'The evolution of the stress field ...'; Fig. 4C",
     "for biofilms grown on low concentration agar [...] radial wrinkles initiate near the outer edge, then "
     "propagate inward and once they reach the center, zigzag wrinkles form in the core region (Fig. 4C)", fig4_soft),
    ("fig4-stiff-agar", "main, 'The evolution of the stress field ...'; Fig. 4D",
     "for biofilms grown on high concentration agar [...] radial wrinkles initiate in the center and expand outward, "
     "while zigzag wrinkles simultaneously appear in the core region (Figs. 1B and 4D)", fig4_stiff),
    ("morphology-switch", "abstract; Discussion",
     "for biofilms grown on soft agar substrates with low friction, wrinkles first appear in the peripheral region "
     "and propagate inward. In contrast, for biofilms grown on stiff agar substrates with high friction, wrinkles "
     "first appear in the central region and propagate outward.", morphology_switch),
    ("leading-angle", "main, 'Higher friction increases the biofilm leading angle'; Eq. 3; Figs. 2E, S9",
     "it is clear from the measured phi of experimental biofilms that higher friction (i.e., higher concentration "
     "agar) increases the biofilm leading angle (see Methods and Figs. 2E and S9)", leading_angle),
    ("yielded-film", "SI VII; Fig. S14",
     "the kinematic behavior of such a material with friction parameter xi resembles that of a pure elastic material "
     "with a larger xi' (Fig. S14), but the stress (normalized by the linear elasticity modulus G_b) is "
     "significantly smaller", yielded_film),
    ("growth-stop", "SI VII (von Mises)",
     "simulations of such a material model with loading-unloading hysteresis show that the stresses quickly drop "
     "when growth is stopped, while the deformation is maintained (data not shown)", growth_stop),
)

#: the figures the claims make through the registry (the report makes them first, two at a time)
FIGURES = ("s3", "s1", "fig3", "s6", "s14", "s7", "s8", "s11", "s12", "fig2", "fig2e", "kinematics", "fig4", "s2",
           "switch")


def check(key: str, ctx: Context) -> dict:
    """One claim's row: ``key``, ``section``, ``words`` and the `Verdict`'s fields."""
    for k, section, words, fn in CLAIMS:
        if k == key:
            v = fn(ctx)
            return {"key": k, "section": section, "words": words, "verdict": v.verdict, "numbers": v.numbers,
                    "criterion": v.criterion, "figures": list(v.figures)}
    raise ValueError(f"claim {key!r}: allowed {', '.join(c[0] for c in CLAIMS)}")


def check_all(ctx: Context) -> list:
    """Every claim's row, in `CLAIMS` order."""
    return [check(k, ctx) for k, *_ in CLAIMS]
