"""The morphology switch (comparisons.switch, figure `switch`): the window search on series whose answer is
known, the sigma_c fit against the flat run it inverts, and the quick figure: the flat-run shortcut against
wrinkled runs of both closures, the returned report fields, and a rerun that recomputes nothing."""

import math

import numpy as np
import pytest

from comparisons import switch as sw


def _series(tau, hoop, x):
    return dict(tau=list(tau), hoop_max=list(hoop), hoop_max_x=list(x), zigzag_level=list(np.zeros_like(tau)))


def test_window_bounds_are_where_the_two_places_change():
    """Soft (xi 1): max |s0_tt| = tau, at the centre before tau 2 and at r/r_b 0.9 after: rim-first iff k > 2.
    Stiff (xi 8, sigma_c = 4k): max = 2 tau, at the centre before tau 5: centre-first iff 2k < 5. Window (2, 2.5)."""
    tau = np.linspace(0.0, 6.0, 601)
    soft = _series(tau, tau, np.where(tau < 2.0, 0.0, 0.9))
    hard = _series(tau, 2 * tau, np.where(tau < 5.0, 0.0, 1.0))
    w = sw.window(soft, 1.0, hard, 8.0, 0.5)
    assert len(w) == 1
    assert w[0][0] == pytest.approx(2.0, abs=0.011) and w[0][1] == pytest.approx(2.5, abs=0.011)
    # near the edge (>= 0.95): never, the soft maximum sits at 0.9
    assert sw.window(soft, 1.0, hard, 8.0, 0.95) == []
    # a stiff agar that is rim-first from the start closes the window
    assert sw.window(soft, 1.0, _series(tau, 2 * tau, np.ones_like(tau)), 8.0, 0.5) == []


def test_literal_recipe_scales_sigma_c_by_xi_two_thirds_and_fits_the_soft_onset():
    tau = np.linspace(0.0, 6.0, 601)
    soft = _series(tau, tau ** 2, np.full_like(tau, 0.9))
    hard = _series(tau, 30 * tau, np.zeros_like(tau))
    data = {"0.4": dict(tau=3.25, t_h=32.5, r_over_rb=0.87), "0.7": dict(tau=1.625, t_h=16.25, r_over_rb=0.38)}
    lit = sw.literal(soft, 2.0, hard, 16.0, data)
    assert lit["soft"]["sigma_c"] == pytest.approx(3.25 ** 2, rel=1e-3)
    assert lit["soft"]["tau"] == pytest.approx(3.25, abs=1e-9)
    assert lit["hard"]["sigma_c"] == pytest.approx(lit["soft"]["sigma_c"] * 8 ** (2 / 3), rel=1e-12)
    assert lit["hard"]["tau"] == pytest.approx(lit["hard"]["sigma_c"] / 30, abs=1e-9)
    assert lit["soft"]["k"] == pytest.approx(lit["hard"]["k"], rel=1e-12)
    # soft at 0.9 r_b at 3.25, stiff at the centre at 1.41: both places and the order
    assert sw.reproduces(lit["soft"], lit["hard"], 0.8) and not sw.reproduces(lit["soft"], lit["hard"], 0.95)
    ww = sw.what_would(soft, 2.0, hard, 16.0, data)
    # sigma_c ~ xi^m through the two own-onset values: sigma_s 8^m = 30 x 1.625
    assert ww["m"] == pytest.approx(math.log(30 * 1.625 / lit["soft"]["sigma_c"]) / math.log(8.0), rel=1e-9)
    assert ww["m_same_time"] == pytest.approx(math.log(30 * 3.25 / lit["soft"]["sigma_c"]) / math.log(8.0), rel=1e-9)
    assert ww["hard"]["tau"] == pytest.approx(1.625, abs=1e-9)


def test_fitted_critical_stress_inverts_the_onset_of_a_real_flat_run():
    from comparisons.wrinkles import figure_flat_series, onsets

    sr = figure_flat_series(friction=3.0, tau_end=4.0, save_every=0.05, nodes=41, rtol=1e-4)
    for t in (1.0, 3.25):
        sc = sw.fitted_critical_stress(sr, t)
        assert float(onsets(sr, [sc])["tau"][0]) == pytest.approx(t, abs=1e-9)


def test_switch_quick(tmp_path):
    """The quick figure once (one test: under xdist a module fixture would run on each worker): its report
    fields, the flat-run shortcut against wrinkled runs of both closures, and a study rerun from the cache."""
    from comparisons.figures import make_figure
    from comparisons.figures.fig4 import CACHE
    from comparisons.sweep import default_workers, local_workers

    before = default_workers()
    local_workers(1)
    try:
        res = make_figure("switch", tmp_path, quick=True, progress=False)
        assert (tmp_path / "switch.png").stat().st_size > 10_000 and (tmp_path / "switch.nc").exists()

        win = res["window"]
        assert set(win) == {"script", "si"} and win["script"] == win["si"]
        for pair in win["script"].values():
            for crit in ("rim", "edge"):
                w = pair[crit]
                assert w is None or (len(w) == 2 and 0 < w[0] <= w[1])
            if pair["edge"]:                      # near the edge is stricter than the rim
                assert pair["rim"] and pair["rim"][0] <= pair["edge"][0] and pair["edge"][1] <= pair["rim"][1]
        lit = res["literal"]
        assert lit["data"]["0.4"]["onset_h"] == 32.5 and lit["data"]["0.7"]["onset_h"] == 16.25
        assert lit["soft"]["onset_h"] == pytest.approx(32.5, abs=1e-6)           # the recipe's fit
        assert lit["hard"]["sigma_c"] / lit["soft"]["sigma_c"] == pytest.approx(
            (lit["hard"]["friction"] / lit["soft"]["friction"]) ** (2 / 3), rel=1e-9)
        assert res["verdict"][0] in ("reproduced", "partly", "contradicted") and res["verdict"][1]

        # the first wrinkles of real wrinkled runs, both closures, are where and when the flat run says
        assert res["pair"] is not None
        for c in ("script", "si"):
            for side in ("soft", "hard"):
                d = res["closure_check"][c][side]
                assert d["same_place"] and abs(d["run"] - d["shortcut"]) < 1e-3, (c, side, d)
                assert abs(d["run_tau"] - d["tau"]) < 0.05, (c, side, d)        # within one quick save

        # rerun from the cache: nothing is recomputed (no cache entry rewritten), the same windows
        cache = tmp_path / "cache"
        stamps = {p: p.stat().st_mtime_ns for p in cache.rglob("*") if p.is_file()}
        st = sw.study(cache / CACHE, quick=True, ratios=(0.05, 0.3))
        assert {p: p.stat().st_mtime_ns for p in cache.rglob("*") if p.is_file()} == stamps
        assert sw.window_table(st) == res["window"]
    finally:
        local_workers(before)
