r"""Wrinkle morphology: scenes, onset, pattern boundaries and kymographs (docs/model.md section 9).

Pure functions of Lagrangian results (the schema of docs/model.md section 8) and of the
compact flat-run series of `comparisons.studies.flat_onset_series`; the runs themselves go
through the sweep runner (`scene_runs`), cached in the figure folder.

**Onset from the flat run.** A run with wrinkling is the flat run until the first element
wrinkles, so the first onset is decided by the flat run alone: it is the first time the
largest flat hoop compression reaches the critical stress,

.. math::

    \tau_\mathrm{on}(\sigma_c) = \min\{\tau : \max_R |s^0_{\theta\theta}|(R, \tau) \ge \sigma_c\},

at the place of that maximum. The first pattern is zigzag if, at the first save after the
onset, some wrinkled element (|s0_tt| >= sigma_c) also passes the closure's secondary test
``2|s0_rr| > |s0_tt| + sigma_c``, i.e. if ``sigma_c < max_R min(|s0_tt|, 2|s0_rr| - |s0_tt|)``
(the "zigzag level" of the series); otherwise stripes. Judging the set rather than the node of
the maximum matters on the broad, nearly isotropic central plateau of |s0_tt|, where the
maximum hops between the centre and its neighbours but the first wrinkled patch holds the
centre. At the centre the film is isotropic, so
a centre-first onset is zigzag at once; anywhere else the anisotropy makes it stripes.
One flat run per friction xi thus gives the onset for every sigma_c (`onsets`).

**Where.** The onset place is the node of largest hoop compression at the first save at or
after the onset, as r/r_b; ``"centre"`` if r/r_b < 1/2, else ``"rim"`` (`RIM_FROM`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["SCENES", "REFERENCE", "RIM_FROM", "EDGE_FROM", "NUMERICS", "FIGURE_NUMERICS", "scaled_critical_stress", "k_critical_stress",
           "scene_runs", "onsets", "run_onset", "pattern_bounds", "kymograph", "place_name", "strain_phases",
           "on_normalised_radius", "figure_run", "figure_flat_series", "figure_runs", "figure_series", "finer",
           "boundary_differences"]

#: the published script's own scene (xi, sigma_c): a high-friction, centre-first scene (the paper's
#: text puts high friction in Fig. 4D, docs/model.md section 9.4); the reference of the xi^(2/3) scaling
REFERENCE = (36.0, 9.0)
#: r/r_b from which an onset counts as at the rim
RIM_FROM = 0.5
#: the stricter "near the outer edge": r/r_b from which an onset counts as at the edge
EDGE_FROM = 0.8
#: numerical settings of the figure runs: full and quick (tau 0-6 in both)
NUMERICS = {False: dict(nodes=101, save_every=0.01), True: dict(nodes=41, save_every=0.1)}


def k_critical_stress(k, friction):
    """sigma_c = k xi^(2/3), the Methods' scaling written with its prefactor k (`scaled_critical_stress`
    writes it through a reference scene; docs/model.md section 9.4).

    >>> round(float(k_critical_stress(1.0, 8.0)), 12)
    4.0
    """
    return np.asarray(k, float) * float(friction) ** (2.0 / 3.0)


def scaled_critical_stress(friction, reference=REFERENCE):
    """sigma_c scaled like xi^(2/3) from ``reference = (xi_ref, sigma_ref)`` (docs/model.md section 9.4).

    sigma_c ~ G_s^(2/3) (thin film on a thick substrate) and xi ~ G_s (friction proportional
    to the substrate modulus, Methods), so sigma_c = sigma_ref (xi/xi_ref)^(2/3).

    >>> round(scaled_critical_stress(4.0), 3)
    2.08
    """
    xi_ref, s_ref = reference
    return float(s_ref * (float(friction) / xi_ref) ** (2.0 / 3.0))


#: the two scenes the first fig4 drew, under its old (wrong) labels: "4C" is the published script's
#: (36, 9), a stiff, centre-first scene; "4D" xi = 4 with sigma_c scaled from it by xi^(2/3),
#: centre-first too. Kept for s11, s12 and morphology, which draw them; fig4 now draws the scenes
#: of `comparisons.figures.fig4` (C soft, D stiff, as the paper's text reads).
SCENES = {"4C": dict(friction=36.0, critical_stress=9.0),
          "4D": dict(friction=4.0, critical_stress=scaled_critical_stress(4.0))}


def place_name(r_over_rb):
    """``'centre'`` or ``'rim'`` for an onset at r/r_b (``RIM_FROM`` = 1/2 splits them)."""
    return "rim" if r_over_rb >= RIM_FROM else "centre"


def scene_runs(cache_dir, runs, *, quick=False, progress=False, tau_end=6.0, scheduler=None):
    """Lagrangian runs ``[(friction, critical_stress, closure), ...]`` through the sweep runner, cached.

    ``critical_stress = inf`` is the flat run (its closure is then irrelevant and recorded as
    'script'). Returns the datasets in order.
    """
    from .studies.runs import wrinkled_run
    from .sweep import run_sweep

    num = NUMERICS[bool(quick)]
    kw = [dict(friction=float(xi), critical_stress=float(sc), closure=closure if math.isfinite(sc) else "script",
               tau_end=float(tau_end), **num) for xi, sc, closure in runs]
    return run_sweep(wrinkled_run, kw, cache_dir=Path(cache_dir), scheduler=scheduler, progress=progress,
                     desc="wrinkle scenes")


#: settings of the fig4 and switch runs (full, quick; tau 0-6). The full row was chosen by a measured
#: refinement (`boundary_differences` against the `finer` settings; fig4 and switch print theirs):
#: at 201 nodes, rtol 1e-6 the stripe region's inner boundary of the xi 20, sigma_c 15.3 SI-closure
#: run moved by 0.032 r_b with the nodes doubled, at 401 nodes, rtol 1e-6 by 0.0096 with rtol / 10;
#: at 401 nodes, rtol 1e-7 the worst change is 0.0043 r_b (measured 23 Dec with `figure_run` and
#: `boundary_differences` on the scenes (3.2, 4.5), (20, 15.3), (36, 9), (4, 2.08), both closures).
#: The quick row is coarse and only for the tests.
FIGURE_NUMERICS = {False: dict(nodes=401, rtol=1e-7, grading=300.0, save_every=0.01),
                   True: dict(nodes=41, rtol=1e-4, grading=300.0, save_every=0.05)}


def finer(numerics, which):
    """The settings ``numerics`` refined once: ``'nodes'`` (nodes doubled, 2n - 1) or ``'rtol'`` (rtol / 10).

    >>> finer(dict(nodes=201, rtol=1e-6), "nodes")["nodes"], finer(dict(nodes=201, rtol=1e-6), "rtol")["rtol"]
    (401, 1e-07)
    """
    out = dict(numerics)
    if which == "nodes":
        out["nodes"] = 2 * int(numerics["nodes"]) - 1
    elif which == "rtol":
        out["rtol"] = float(numerics["rtol"]) / 10.0
    else:
        raise ValueError(f"finer: which must be 'nodes' or 'rtol', not {which!r}")
    return out


def figure_run(*, friction, critical_stress, closure="script", uptake_rate=2.0, tau_end=6.0, save_every=0.01,
               nodes=201, rtol=1e-6, grading=300.0):
    """One Lagrangian run at explicit settings (a sweep task of fig4 and switch): a Dataset.

    ``critical_stress = inf`` is the flat run (its closure is then recorded as 'script').
    ``uptake_rate`` is Q_0 (the velocity fit's optimum moves it with xi). The settings are
    explicit so that the figures do not depend on the solver's default rows.
    """
    from chemomech import ModelParameters
    from lagrangian import solve

    sc = float(critical_stress)
    p = ModelParameters(friction=float(friction), critical_stress=sc, uptake_rate=float(uptake_rate),
                        closure=closure if math.isfinite(sc) else "script")
    return solve(p, tau_end=float(tau_end), save_every=float(save_every), nodes=int(nodes), rtol=float(rtol),
                 grading=float(grading))


def figure_flat_series(*, friction, uptake_rate=2.0, tau_end=6.0, save_every=0.01, nodes=201, rtol=1e-6,
                       grading=300.0):
    """The flat run of `figure_run` reduced to `comparisons.studies.onset_series` (a sweep task): a dict."""
    from .studies.runs import onset_series

    ds = figure_run(friction=friction, critical_stress=math.inf, uptake_rate=uptake_rate, tau_end=tau_end,
                    save_every=save_every, nodes=nodes, rtol=rtol, grading=grading)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), **onset_series(ds)}


def figure_runs(cache_dir, runs, numerics, *, tau_end=6.0, progress=False, scheduler=None):
    """`figure_run` for each ``(friction, critical_stress, closure, uptake_rate)`` at ``numerics``, cached."""
    from .sweep import run_sweep

    kw = [dict(friction=float(xi), critical_stress=float(sc), closure=c if math.isfinite(sc) else "script",
               uptake_rate=float(q), tau_end=float(tau_end), **numerics) for xi, sc, c, q in runs]
    return run_sweep(figure_run, kw, cache_dir=Path(cache_dir), scheduler=scheduler, progress=progress,
                     desc="wrinkle runs")


def figure_series(cache_dir, points, numerics, *, tau_end=6.0, progress=False, scheduler=None):
    """`figure_flat_series` for each ``(friction, uptake_rate)`` at ``numerics``, cached."""
    from .sweep import run_sweep

    kw = [dict(friction=float(xi), uptake_rate=float(q), tau_end=float(tau_end), **numerics) for xi, q in points]
    return run_sweep(figure_flat_series, kw, cache_dir=Path(cache_dir), scheduler=scheduler, progress=progress,
                     desc="flat runs")


def boundary_differences(ds, ref):
    """How far the pattern boundaries and the onset of run ``ds`` are from those of a finer run ``ref``.

    Both runs must save at the same times. Returns a dict: ``boundaries`` = the largest
    difference of the stripe region's outer and inner and the zigzag region's outer boundary,
    in units of r_b, over the saves where both runs have the region; ``presence`` = the number
    of saves where one run has a region the other has not (an onset or a disappearance moved by
    a save); ``r_b`` = the largest relative difference of r_b; ``onset_tau``, ``onset_place``
    (r/r_b) and ``zigzag_tau`` differences (nan if a run never wrinkles).
    """
    if ds.tau.size != ref.tau.size or not np.allclose(ds.tau.values, ref.tau.values):
        raise ValueError("boundary_differences: the two runs must save at the same times")
    ba, bb = pattern_bounds(ds), pattern_bounds(ref)
    rb_a, rb_b = ds.r_b.values, ref.r_b.values
    worst, presence = 0.0, 0
    for key in ("wrinkled_outer", "wrinkled_inner", "zigzag_outer"):
        a, b = ba[key] / rb_a, bb[key] / rb_b
        both = np.isfinite(a) & np.isfinite(b)
        presence += int((np.isfinite(a) != np.isfinite(b)).sum())
        if both.any():
            worst = max(worst, float(np.abs(a[both] - b[both]).max()))
    oa, ob = run_onset(ds), run_onset(ref)
    nan = float("nan")
    return dict(boundaries=worst, presence=presence, r_b=float(np.abs(rb_a / rb_b - 1).max()),
                onset_tau=abs(oa["tau"] - ob["tau"]) if oa and ob else nan,
                onset_place=abs(oa["r_over_rb"] - ob["r_over_rb"]) if oa and ob else nan,
                zigzag_tau=abs(oa["zigzag_tau"] - ob["zigzag_tau"]) if oa and ob else nan)


def onsets(series, critical_stresses):
    """First onset of wrinkling for each sigma_c from one flat run's series (the exact shortcut).

    Parameters
    ----------
    series : dict
        `comparisons.studies.flat_onset_series` output: per save ``tau``, ``hoop_max``
        (max_R |s0_tt|), ``hoop_max_x`` (its r/r_b), ``zigzag_level``
        (max_R min(|s0_tt|, 2|s0_rr| - |s0_tt|)).
    critical_stresses : array_like
        sigma_c values (> 0, in G_b).

    Returns
    -------
    dict of ndarray
        ``tau`` (linear interpolation of the hoop maximum between saves; nan: no onset by
        the last save), ``r_over_rb`` (place, at the first save at or after onset),
        ``zigzag`` (bool: the first pattern is zigzag), ``index`` (that save; -1 if none),
        ``rim`` (bool).

    >>> s = dict(tau=[0.0, 1.0, 2.0], hoop_max=[0.0, 1.0, 3.0], hoop_max_x=[0.0, 0.0, 0.9],
    ...          zigzag_level=[0.0, 1.0, 1.0])
    >>> out = onsets(s, [0.5, 2.0, 5.0])
    >>> out["tau"].tolist(), out["r_over_rb"].tolist()[:2], out["zigzag"].tolist()
    ([0.5, 1.5, nan], [0.0, 0.9], [True, False, False])
    """
    tau = np.asarray(series["tau"], float)
    M = np.maximum.accumulate(np.asarray(series["hoop_max"], float))
    x = np.asarray(series["hoop_max_x"], float)
    Z = np.asarray(series["zigzag_level"], float)
    sc = np.atleast_1d(np.asarray(critical_stresses, float))
    k = np.searchsorted(M, sc, side="left")          # first save with M >= sigma_c (M is non-decreasing)
    ok = (k < len(tau)) & (k > 0)
    kk = np.clip(k, 1, len(tau) - 1)
    m0, m1 = M[kk - 1], M[kk]
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(m1 > m0, (sc - m0) / (m1 - m0), 1.0)
    t_on = np.where(ok, tau[kk - 1] + frac * (tau[kk] - tau[kk - 1]), np.nan)
    place = np.where(ok, x[kk], np.nan)
    zig = ok & (Z[kk] > sc)
    return dict(tau=t_on, r_over_rb=place, zigzag=zig, index=np.where(ok, kk, -1),
                rim=ok & (place >= RIM_FROM))


def _hoop_levels(ds):
    """Per save: max_R |s0_tt|, its node, and the zigzag level, from the pre-stresses of ``ds``."""
    from .analysis import prestress

    srr0, stt0 = prestress(ds)
    ctt, crr = -stt0, -srr0
    return ctt.max(axis=1), ctt.argmax(axis=1), np.minimum(ctt, 2 * crr - ctt).max(axis=1)


def run_onset(ds, sigma_c=None):
    """Onset of a run *with* wrinkling, read from its own output (to check the flat-run shortcut).

    The first save with A~ > 0 anywhere; the time is interpolated where the largest
    pre-stress |s0_tt| reaches sigma_c between that save and the one before (the run is
    flat until then); the place is the node of largest |s0_tt| there (r/r_b), as in `onsets`. ``zigzag`` says
    whether S~ > 0 anywhere at that save; ``zigzag_tau`` is the first zigzag time, likewise
    interpolated on the zigzag level (nan if never). None if the run never wrinkles.
    """
    if "amplitude" not in ds:
        return None
    sc = float(ds.attrs["critical_stress"] if sigma_c is None else sigma_c)
    A, S, tau = ds.amplitude.values, ds.shape.values, ds.tau.values
    on = (A > 0).any(axis=1)
    if not on.any():
        return None
    M, J, Z = _hoop_levels(ds)

    def crossing(flags, level):
        k = int(np.argmax(flags))
        if not flags.any():
            return float("nan"), -1
        if k == 0:
            return float(tau[0]), 0
        lo, hi = level[k - 1], level[k]
        f = (sc - lo) / (hi - lo) if hi > lo else 1.0
        return float(tau[k - 1] + np.clip(f, 0.0, 1.0) * (tau[k] - tau[k - 1])), k

    t_on, k = crossing(on, M)
    j = int(J[k])
    t_zz, kz = crossing((S > 0).any(axis=1), Z)
    x = ds.r.values / ds.r.values[:, -1:]
    return dict(tau=t_on, index=k, r_over_rb=float(x[k, j]), zigzag=bool((S[k] > 0).any()), zigzag_tau=t_zz,
                zigzag_index=kz, zigzag_r_over_rb=float(x[kz, int(np.argmax(S[kz]))]) if kz >= 0 else float("nan"))


def _crossings(r, m):
    """Inner and outer boundary of {m >= 0} on the piecewise-linear m(r): (inner, outer); nan if empty.

    The inner one is 0 if the region contains the centre; the outer one is r_b if it reaches the rim.
    """
    from .analysis import _outer_crossing

    inside = m >= 0
    if not inside.any():
        return float("nan"), float("nan")
    i = int(np.flatnonzero(inside)[0])
    inner = 0.0 if i == 0 else float(r[i - 1] + (r[i] - r[i - 1]) * m[i - 1] / (m[i - 1] - m[i]))
    return inner, _outer_crossing(r, m)


def pattern_bounds(ds, sigma_c=None):
    """Boundaries of the wrinkled (stripe) and zigzag regions at each save, in units of R_b0 (nan: absent).

    The regions of the closure on the run's pre-stresses (D = |s0_tt| - sigma_c >= 0 and
    2|s0_rr| - |s0_tt| - sigma_c >= 0 with D >= 0); each boundary is the zero of the
    piecewise-linear margin on the current radius. ``wrinkled_outer`` and ``zigzag_outer``
    agree with `comparisons.analysis.pattern_extent`; ``wrinkled_inner`` is the innermost
    edge of the wrinkled region (0 when it contains the centre).
    """
    from .analysis import prestress

    sc = float(ds.attrs["critical_stress"] if sigma_c is None else sigma_c)
    srr0, stt0 = prestress(ds)
    D = -stt0 - sc
    Z = np.minimum(D, -2 * srr0 + stt0 - sc)
    r = ds.r.values
    w = np.array([_crossings(r[k], D[k]) for k in range(r.shape[0])])
    z = np.array([_crossings(r[k], Z[k]) for k in range(r.shape[0])])
    return dict(wrinkled_inner=w[:, 0], wrinkled_outer=w[:, 1], zigzag_inner=z[:, 0], zigzag_outer=z[:, 1])


def kymograph(ds, r_edges, *, normalised=False):
    """A~ and S~ binned on (tau, r): node values interpolated at the bin centres (r in units of R_b0).

    Returns (A, S, inside): arrays (tau, bin); ``inside`` is False beyond the edge r_b, where A
    and S are nan. A run without wrinkling gives A = S = 0 inside. ``normalised``: the bins are
    in r/r_b instead.
    """
    rc = 0.5 * (np.asarray(r_edges[1:]) + np.asarray(r_edges[:-1]))
    r = ds.r.values / ds.r.values[:, -1:] if normalised else ds.r.values
    nt = r.shape[0]
    A = np.full((nt, rc.size), np.nan)
    S = np.full((nt, rc.size), np.nan)
    amp = ds.amplitude.values if "amplitude" in ds else np.zeros_like(r)
    shp = ds.shape.values if "shape" in ds else np.zeros_like(r)
    for k in range(nt):
        inside = rc <= r[k, -1]
        A[k, inside] = np.interp(rc[inside], r[k], amp[k])
        S[k, inside] = np.interp(rc[inside], r[k], shp[k])
    return A, S, rc[None, :] <= r[:, -1:]


def strain_phases(eps_tt, eps_rr, sigma_c, closure="script"):
    """The closure's regime on a grid of pre-strains |eps0_ii| = 1 - F_e,ii (incompressible plane stress).

    The pre-stresses are `chemomech.plane_stress` of F_e = 1 - eps; below the diagonal
    (|eps_tt| >= |eps_rr|) the hoop compression is primary: 0 flat, 1 stripes, 2 zigzag; above it
    the roles of rr and tt swap (the closure applied to the swapped pre-stresses): 3 rings,
    4 distorted rings.

    >>> strain_phases([0.0, 0.3, 0.0], [0.0, 0.0, 0.3], 1.0).tolist()
    [0, 1, 3]
    """
    from chemomech import plane_stress, wrinkle_closure

    ett, err = np.broadcast_arrays(np.asarray(eps_tt, float), np.asarray(eps_rr, float))
    _, srr, stt = plane_stress(1.0 - err, 1.0 - ett)
    hoop = ett >= err
    p_tt = wrinkle_closure(srr, stt, sigma_c, closure=closure).phase
    p_rr = wrinkle_closure(stt, srr, sigma_c, closure=closure).phase
    return np.where(hoop, p_tt, np.where(p_rr > 0, p_rr + 2, 0))


def on_normalised_radius(ds, field, x):
    """A nodal field (tau, R0) interpolated at each save onto the normalised radius x = r/r_b (tau, x)."""
    r = ds.r.values / ds.r.values[:, -1:]
    return np.array([np.interp(x, r[k], field[k]) for k in range(r.shape[0])])
