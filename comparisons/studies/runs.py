"""The wrinkling scenes' single runs, as sweep tasks (`comparisons.sweep`): a wrinkled run, a flat run
reduced to its onset series. `comparisons.wrinkles` runs them; they import nothing of `comparisons`, so
neither does anything here import back (re-exported by `comparisons.studies`)."""

from __future__ import annotations

import numpy as np

__all__ = ["wrinkled_run", "flat_onset_series", "peak_position", "onset_series"]


def wrinkled_run(*, friction, critical_stress, closure="script", tau_end=6.0, save_every=0.01, nodes=None, rtol=None):
    """One Lagrangian run with wrinkling (``critical_stress = inf``: the flat run), as a Dataset.

    The wrinkle-morphology figures (fig4, s11, s12, kymograph-vs-experiment; docs/model.md
    section 9) share these runs through the sweep cache. Nodes and time tolerance left ``None``:
    the solver's ``wrinkled`` row (`lagrangian.defaults.TABLE`, what `lagrangian.solve` takes for a
    wrinkling run) for the flat baseline too, so that a wrinkled run and its flat baseline
    are the same run up to the first onset (s12 checks it) and differ by physics only.
    """
    from chemomech import ModelParameters
    from lagrangian import solve
    from lagrangian.defaults import TABLE

    p = ModelParameters(friction=float(friction), critical_stress=float(critical_stress), closure=closure)
    return solve(p, tau_end=tau_end, save_every=save_every, nodes=TABLE["wrinkled"]["nodes"] if nodes is None else nodes,
                 rtol=TABLE["wrinkled"]["rtol"] if rtol is None else rtol)


def flat_onset_series(*, friction, tau_end=6.0, save_every=0.01, nodes=101, rtol=None):
    """One flat Lagrangian run at friction xi, reduced by `onset_series` to what decides the first
    wrinkle onset for any sigma_c (the morphology map, docs/model.md section 9).

    ``rtol`` None: the flat row's tolerance (``lagrangian.defaults.TABLE['flat']``, rtol 1e-4), while
    `wrinkled_run` pins its flat baseline to the wrinkled row's (3e-5): at the same ``rtol`` and nodes the
    onsets it gives are the wrinkled runs' (tests/test_morphology.py: the same save index, r/r_b within
    1e-3). The morphology map passes its own (`comparisons.figures.morphology.MAP_NUMERICS`, checked by
    its refinement).
    """
    from chemomech import ModelParameters
    from lagrangian import solve

    extra = {} if rtol is None else {"rtol": rtol}
    ds = solve(ModelParameters(friction=float(friction)), tau_end=tau_end, save_every=save_every, nodes=nodes,
               **extra)
    return {"status": "ok", "wall": float(ds.attrs["wall_time_s"]), **onset_series(ds)}


def peak_position(x, y):
    """Per row of ``y`` (rows, nodes) on the positions ``x`` (rows, nodes): the vertex of the parabola through its
    largest node and that node's neighbours (the node itself at the ends, or where the three are not concave).

    >>> round(float(peak_position(np.array([[0.0, 0.1, 0.3, 0.6]]), -(np.array([[0.0, 0.1, 0.3, 0.6]]) - 0.2) ** 2)[0]), 12)
    0.2
    """
    x, y = np.atleast_2d(np.asarray(x, float)), np.atleast_2d(np.asarray(y, float))
    rows = np.arange(y.shape[0])
    j = y.argmax(axis=1)
    out = x[rows, j].copy()
    inner = (j > 0) & (j < y.shape[1] - 1)
    r, k = rows[inner], j[inner]
    x0, x1, x2 = x[r, k - 1], x[r, k], x[r, k + 1]
    y0, y1, y2 = y[r, k - 1], y[r, k], y[r, k + 1]
    d01, d12 = (y1 - y0) / (x1 - x0), (y2 - y1) / (x2 - x1)
    d012 = (d12 - d01) / (x2 - x0)
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.where(d012 < 0, 0.5 * (x0 + x1) - d01 / (2 * d012), x1)
    out[inner] = np.clip(v, x0, x2)
    return out


def onset_series(ds):
    """Per-save series of a *flat* run that decide the first wrinkle onset for every sigma_c.

    A run with wrinkling equals the flat run until its first onset, so these series of the
    flat pre-stresses (the stresses of a flat run) give the onset for every sigma_c at once
    (`comparisons.wrinkles.onsets`; docs/model.md section 9): ``hoop_max`` = max_R |s0_tt|,
    ``hoop_max_x`` its r/r_b (the node's), ``hoop_max_x_fit`` the vertex of the parabola through that node
    and its neighbours (second order in the node spacing: the node's r/r_b is off by up to half an
    element, ~0.01 at r/r_b 0.3-0.5 on 201 nodes; `peak_position`), ``zigzag_level`` = max_R min(|s0_tt|, 2|s0_rr| - |s0_tt|) (some
    wrinkled element is zigzag iff sigma_c is below it), and ``hoop_centre``,
    ``hoop_edge``, ``hoop_off_centre_max`` (max over r/r_b >= 1/4, away from the central
    plateau), ``r_b``, as lists.
    """
    if "amplitude" in ds:
        raise ValueError("onset_series: needs a flat run (critical_stress = inf), not one with wrinkling")
    ctt, crr = -ds["sigma_tt"].values, -ds["sigma_rr"].values
    x = ds["r"].values / ds["r"].values[:, -1:]
    j = ctt.argmax(axis=1)
    rows = np.arange(ctt.shape[0])
    return {"tau": ds["tau"].values.tolist(), "r_b": ds["r_b"].values.tolist(), "hoop_max": ctt.max(axis=1).tolist(),
            "hoop_max_x": x[rows, j].tolist(), "hoop_max_x_fit": peak_position(x, ctt).tolist(),
            "zigzag_level": np.minimum(ctt, 2 * crr - ctt).max(axis=1).tolist(),
            "hoop_centre": ctt[:, 0].tolist(), "hoop_edge": ctt[:, -1].tolist(),
            "hoop_off_centre_max": np.where(x >= 0.25, ctt, -np.inf).max(axis=1).tolist()}
