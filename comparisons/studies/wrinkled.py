"""The wrinkled target of the default-choosing study: a sample of scenes over the morphology map,
the pattern masks and their mismatch (`comparisons.studies`; tasks for `comparisons.sweep`)."""

from __future__ import annotations

import time

import numpy as np

#: saves of the wrinkled target's runs: every 0.01, as the full fig4 and kymograph runs save
#: (`comparisons.wrinkles.NUMERICS`); the solver's steps land on the saves, so the spacing is part
#: of the numerics measured
WRINKLED_SAVE_EVERY = 0.01
#: bins of r/r_b on which the pattern masks are drawn (`pattern_masks`): 0.005 wide
MASK_BINS = 200


def _k_scene(friction, k):
    """sigma_c = k xi^(2/3) (the Methods' scaling, `comparisons.wrinkles.k_critical_stress`)."""
    from comparisons.wrinkles import k_critical_stress

    return float(k_critical_stress(k, friction))


def _scaled(friction):
    """sigma_c scaled by xi^(2/3) from the published script's (36, 9) (`comparisons.wrinkles.scaled_critical_stress`)."""
    from comparisons.wrinkles import scaled_critical_stress

    return scaled_critical_stress(friction)


#: the scene sample of the wrinkled target: (name, xi, sigma_c, closure, why), spanning the morphology
#: map (xi 2-200, sigma_c = k xi^(2/3) with k 0.5-3, both closures; onsets from the flat runs at 101
#: nodes). k = 9 / 36^(2/3) = 0.825 is the xi^(2/3) line through the published script's scene.
WRINKLED_SAMPLE = (
    ("xi4-sc2.08-script", 4.0, _scaled(4.0), "script",
     "issue 25's bad case: the old row drew a zigzag region at the rim for tau 4.5-5.4"),
    ("xi36-sc9-si", 36.0, 9.0, "si", "the script's scene with the SI closure: r_b 1.4 % off at the old row"),
    ("xi36-sc9-script", 36.0, 9.0, "script", "the published script's scene (Fig. 4C), the old family's only one"),
    ("xi2-k0.5-si", 2.0, _k_scene(2.0, 0.5), "si", "lowest friction, smallest k: centre zigzag at tau 0.25"),
    ("xi2-k3-script", 2.0, _k_scene(2.0, 3.0), "script", "lowest friction, largest k: rim-first at r/r_b 0.97"),
    ("xi4-k1.5-si", 4.0, _k_scene(4.0, 1.5), "si", "soft agar, rim-first at r/r_b 0.79 (the place moving outward)"),
    ("xi20-k1.2-script", 20.0, _k_scene(20.0, 1.2), "script", "the 0.7 % agar's friction, rim-first at 0.91"),
    ("xi200-k0.5-script", 200.0, _k_scene(200.0, 0.5), "script", "highest friction, centre zigzag at tau 1.8"),
    ("xi200-k1.2-si", 200.0, _k_scene(200.0, 1.2), "si", "highest friction, a late rim-first onset (tau 5.3)"),
)


def sample_scene(name):
    """The keyword arguments (friction, critical_stress, closure) of a scene of `WRINKLED_SAMPLE`."""
    for n, xi, sc, closure, _ in WRINKLED_SAMPLE:
        if n == name:
            return dict(friction=xi, critical_stress=sc, closure=closure)
    raise ValueError(f"sample_scene: {name!r} is not a scene of WRINKLED_SAMPLE; one of "
                     + ", ".join(n for n, *_ in WRINKLED_SAMPLE))


def series_of(ds):
    """The wrinkled target's series of a run with wrinkling, per save: ``tau``, ``r_b`` and the outer radius
    r/r_b of the wrinkled region (``wrinkled_outer``: stripes with any zigzag core) and of the zigzag region
    (``zigzag_outer``), 0 where a region is absent (`comparisons.wrinkles.pattern_bounds`: the closure's
    regions on the pre-stresses, the outer zero of the piecewise-linear margin)."""
    from comparisons.wrinkles import pattern_bounds

    pb = pattern_bounds(ds)
    rb = ds.r_b.values
    return {"tau": ds.tau.values.tolist(), "r_b": rb.tolist(),
            "wrinkled_outer": np.nan_to_num(pb["wrinkled_outer"] / rb, nan=0.0).tolist(),
            "zigzag_outer": np.nan_to_num(pb["zigzag_outer"] / rb, nan=0.0).tolist()}


def pattern_masks(ds, bins=MASK_BINS):
    """The pattern the run draws on (tau, r/r_b): boolean arrays ``stripes`` (A~ > 0, S~ = 0) and ``zigzag``
    (S~ > 0) on ``bins`` equal bins of r/r_b in [0, 1] (the node values interpolated at the bin centres,
    `comparisons.wrinkles.kymograph`: what fig4's kymographs draw)."""
    from comparisons.wrinkles import kymograph

    A, S, _ = kymograph(ds, np.linspace(0.0, 1.0, bins + 1), normalised=True)
    A, S = np.nan_to_num(A), np.nan_to_num(S)
    return {"stripes": (A > 0) & ~(S > 0), "zigzag": S > 0}


def mask_intervals(mask):
    """A boolean (tau, bin) mask as, per save, its runs of set bins [[first, past the last], ...] (JSON-able).

    >>> mask_intervals(np.array([[0, 1, 1, 0, 1], [0, 0, 0, 0, 0]], bool))
    [[[1, 3], [4, 5]], []]
    """
    out = []
    for row in np.asarray(mask, bool):
        d = np.diff(np.concatenate([[0], row.astype(np.int8), [0]]))
        out.append([[int(a), int(b)] for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1))])
    return out


def intervals_mask(intervals, bins=MASK_BINS):
    """The boolean (tau, bin) mask of `mask_intervals` output."""
    m = np.zeros((len(intervals), bins), bool)
    for k, row in enumerate(intervals):
        for a, b in row:
            m[k, a:b] = True
    return m


#: how far (r/r_b) a drawn pattern may reach beyond the converged run's of its kind, or fall short of it, at a
#: save within one save (`pattern_mismatch`): beyond it the run draws a region the converged run does not have
#: (or lacks one). Not the boundary bar (1e-2, held by the target on the outer radii, which are read to below an
#: element as the zero of the piecewise-linear margin): a drawn region's edge is resolved only to one element
#: (the kymograph interpolates node values), and the elements are coarsest at the centre (grading 300: 0.028 R_0
#: at 201 nodes, 0.055 at 101); and a band that has just appeared moves up to 0.025 r_b per save, so the first
#: save after it sees it anywhere along that (401 nodes, rtol 1e-7 against 801 nodes, rtol 1e-8 at xi 200,
#: sigma_c 41, SI closure, tau 5.71: 0.02; 201 nodes at xi 2, sigma_c 0.79, tau 0.26: 0.035, the centre).
#: The defects issue 25 names are 0.2-1.0 (101 nodes, rtol 1e-3: a zigzag region at the rim 0.40 from the
#: converged run's zigzag at xi 4, sigma_c 2.08)
MASK_TOLERANCE = 0.05


def mask_excess(tau, mask, tau_ref, mask_ref, *, window=WRINKLED_SAVE_EVERY):
    """How far (in r/r_b) the pattern of a run reaches beyond the reference's: the largest distance from a set
    bin of ``mask`` to the nearest set bin of ``mask_ref`` at the saves within ``window`` of its own; 1 (the
    whole radius) where the reference has no such bin (a region the reference does not have). 0 if ``mask``
    is empty. Masks are (tau, bin) over equal bins of r/r_b in [0, 1] (`pattern_masks`).

    >>> m = np.zeros((2, 200), bool); r = m.copy(); m[1, 10:20] = True; r[1, 12:20] = True
    >>> mask_excess([0, 1], m, [0, 1], r, window=0.5)
    0.01
    >>> mask_excess([0, 1], r, [0, 1], np.zeros_like(r), window=0.5)
    1.0
    """
    tau, tau_ref = np.asarray(tau, float), np.asarray(tau_ref, float)
    mask, mask_ref = np.asarray(mask, bool), np.asarray(mask_ref, bool)
    width = 1.0 / mask.shape[1]
    worst = 0.0
    for k in np.flatnonzero(mask.any(axis=1)):
        near = np.abs(tau_ref - tau[k]) <= window + 1e-9
        ref_bins = np.flatnonzero(mask_ref[near].any(axis=0))
        if ref_bins.size == 0:
            return 1.0
        bins = np.flatnonzero(mask[k])
        j = np.clip(np.searchsorted(ref_bins, bins), 1, max(ref_bins.size - 1, 1))
        d = np.minimum(np.abs(bins - ref_bins[j - 1]), np.abs(bins - ref_bins[np.minimum(j, ref_bins.size - 1)]))
        worst = max(worst, float(d.max()) * width)
    return round(worst, 12)


def pattern_mismatch(run, ref, *, window=WRINKLED_SAVE_EVERY):
    """Per pattern (``stripes``, ``zigzag``): how far the run's pattern reaches beyond the reference's
    (``excess``: a region the reference does not have scores its distance from the reference's pattern of
    that kind, 1 if the reference has none) and the reference's beyond the run's (``missing``),
    from two `wrinkled_series_point` results (their ``masks``); and ``worst``, the largest of the four,
    which the defaults' check holds to `MASK_TOLERANCE`."""
    out = {}
    for kind in ("stripes", "zigzag"):
        m = intervals_mask(run["masks"][kind], run["mask_bins"])
        mr = intervals_mask(ref["masks"][kind], ref["mask_bins"])
        out[kind] = dict(excess=mask_excess(run["tau"], m, ref["tau"], mr, window=window),
                         missing=mask_excess(ref["tau"], mr, run["tau"], m, window=window))
    out["worst"] = max(v for kind in ("stripes", "zigzag") for v in out[kind].values())
    return out


def wrinkled_series_point(*, nodes, rtol, friction, critical_stress, closure="script", tau_end=6.0,
                          save_every=WRINKLED_SAVE_EVERY, grading=None):
    """One wrinkled Lagrangian run of a scene, measured for the wrinkled target at every save: `series_of`
    (r_b and the outer radii of the wrinkled and zigzag regions) and the drawn pattern (`pattern_masks`, as
    ``masks``: per save the runs of set bins, `mask_intervals`, on ``mask_bins`` bins of r/r_b)."""
    from chemomech import ConvergenceError, ModelParameters
    from lagrangian import solve

    p = ModelParameters(friction=float(friction), critical_stress=float(critical_stress), closure=closure)
    t0 = time.perf_counter()
    extra = {} if grading is None else {"grading": grading}
    try:
        ds = solve(p, tau_end=tau_end, save_every=save_every, nodes=nodes, rtol=rtol, **extra)
    except ConvergenceError as exc:
        return {"status": "unstable", "message": str(exc), "wall": time.perf_counter() - t0}
    masks = pattern_masks(ds)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), **series_of(ds),
            "masks": {k: mask_intervals(v) for k, v in masks.items()}, "mask_bins": MASK_BINS,
            "steps": int(ds.attrs.get("stats_steps", 0)), "rejected": int(ds.attrs.get("stats_rejected", 0))}


def sample_result(results):
    """The runs of one setting over `WRINKLED_SAMPLE` (``{scene name: wrinkled_series_point result}``) as one
    result for `target_error` (its worst case over the scenes): status ``ok`` if every scene's is, and
    ``wall`` the mean solver wall per run."""
    ok = all(r["status"] == "ok" for r in results.values())
    return {"status": "ok" if ok else "unstable", "wall": float(np.mean([r["wall"] for r in results.values()])),
            "scenes": {n: r for n, r in results.items()}}
