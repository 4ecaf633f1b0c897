"""The claim checks of `comparisons.claims`: each verdict follows from its numbers and its stated criterion.

These tests feed a check the numbers a figure would return (no runs): moving a number across the
criterion must move the verdict. The checks on real runs are in tests/test_report.py.
"""

import numpy as np
import pytest

from comparisons import claims
from comparisons.claims import CONTRADICTED, NOT_ADDRESSED, PARTLY, REPRODUCED, VERDICTS, Context, Verdict


def _fake(monkeypatch, summaries):
    """``figure_summary`` answering from ``summaries`` (figure name -> dict); any other figure fails the test."""
    def fake(ctx, name, **options):
        assert name in summaries, f"unexpected figure {name}"
        return summaries[name]

    monkeypatch.setattr(claims._base, "figure_summary", fake)  # where every claim looks it up


def test_claim_table_is_complete():
    keys = [c[0] for c in claims.CLAIMS]
    assert len(keys) == len(set(keys)) >= 21
    for key, section, words, fn in claims.CLAIMS:
        assert section and len(words) > 40 and callable(fn), key


def test_verdict_refuses_an_unknown_verdict():
    with pytest.raises(ValueError, match="verdict"):
        Verdict("fine", "1", "x")
    assert Verdict(NOT_ADDRESSED + " (why)", "-", "-").verdict.startswith(NOT_ADDRESSED)


def test_passed_counts_numpy_bools():
    # numpy's bool + bool is a logical or: a sum of tests must count them
    assert claims._passed((True, np.True_, np.True_)) == 3
    assert claims._grade(3, 3) == REPRODUCED and claims._grade(0, 3) == CONTRADICTED and claims._grade(1, 3) == PARTLY


@pytest.mark.parametrize("slope, verdict", [(1.0, REPRODUCED), (0.868, REPRODUCED), (0.75, PARTLY),
                                            (0.5, CONTRADICTED), (1.4, CONTRADICTED)])
def test_stage1_verdict_follows_the_slope(monkeypatch, tmp_path, slope, verdict):
    _fake(monkeypatch, {"s7": {"slope": slope, "xi": [5.0, 20.0]}})
    v = claims.stage1_duration(Context(tmp_path))
    assert v.verdict == verdict and f"{slope:.3f}" in v.numbers


@pytest.mark.parametrize("msd, verdict", [(0.0064, REPRODUCED), (0.02, PARTLY), (0.09, CONTRADICTED)])
def test_velocity_verdict_follows_the_msd(monkeypatch, tmp_path, msd, verdict):
    _fake(monkeypatch, {"fig2": {"msd": msd}, "s1": {"friction_opt": 6.9, "uptake_rate_opt": 8.0, "msd_opt": 0.003}})
    assert claims.velocity_profiles(Context(tmp_path)).verdict == verdict


@pytest.mark.parametrize("cross, verdict", [(20.0, REPRODUCED), (25.0, REPRODUCED), (6.4, PARTLY), (2.0, CONTRADICTED),
                                            (None, CONTRADICTED)])
def test_crossing_verdict_follows_xi(monkeypatch, tmp_path, cross, verdict):
    _fake(monkeypatch, {"fig3": {"edge_centre_crossing_xi": cross}, "s1": {"friction_opt": 6.87}})
    assert claims.edge_centre_crossing(Context(tmp_path)).verdict == verdict


def test_rstar_grades_its_three_tests(monkeypatch, tmp_path):
    base = {"xi": [2.0, 20.0, 200.0], "r_star_over_rb": [0.88, 0.4, 0.0], "alpha_star": [0.6, 0.2, 0.0]}
    _fake(monkeypatch, {"fig3": base})
    assert claims.rstar_moves_inward(Context(tmp_path)).verdict == REPRODUCED
    _fake(monkeypatch, {"fig3": {**base, "r_star_over_rb": [0.5, 0.6, 0.7], "alpha_star": [0.6, 0.5, 0.4]}})
    assert claims.rstar_moves_inward(Context(tmp_path)).verdict == CONTRADICTED


def test_thin_agar_verdicts(monkeypatch, tmp_path):
    cmp_ = lambda d: {"J0": 0.26, "max_rel_r_b": d, "from_tau": 0.1, "r_b_A_50h": 8.0, "r_b_B_50h": 2.4, "Q0_Hs": 0.1}
    _fake(monkeypatch, {"s3": {"B_vs_A": {"printed": cmp_(0.72), "calibrated": cmp_(0.03)}}})
    assert claims.thin_agar_printed(Context(tmp_path)).verdict == CONTRADICTED
    assert claims.thin_agar_calibrated(Context(tmp_path)).verdict == REPRODUCED
    _fake(monkeypatch, {"s3": {"r_b_50h": {}}})
    assert claims.thin_agar_printed(Context(tmp_path)).verdict.startswith(NOT_ADDRESSED)


def test_switch_claim_without_and_with_the_switch_figure(monkeypatch, tmp_path):
    monkeypatch.setattr(claims._base, "_figure_exists", lambda name: False)
    assert claims.morphology_switch(Context(tmp_path)).verdict == NOT_ADDRESSED + " (switch figure missing)"
    monkeypatch.setattr(claims._base, "_figure_exists", lambda name: True)
    for given, word in (("partly: only for k in 1.1-1.2", PARTLY), (("contradicted", "no pair"), CONTRADICTED),
                        ({"verdict": "reproduced", "reason": "a window"}, REPRODUCED)):
        _fake(monkeypatch, {"switch": {"verdict": given, "window": {"script": [1.1, 1.2]}, "literal": {}}})
        v = claims.morphology_switch(Context(tmp_path))
        assert v.verdict == word and "window" in v.numbers
    _fake(monkeypatch, {"switch": {"window": None}})
    assert claims.morphology_switch(Context(tmp_path)).verdict.startswith(NOT_ADDRESSED)


def test_fig4_claims_need_soft_and_stiff_panels(monkeypatch, tmp_path):
    # the figure's numbers as they were before the redraw (scenes '4C', '4D', no (xi, sigma_c) per panel)
    _fake(monkeypatch, {"fig4": {"4C": {"flat": {}}, "4D": {"flat": {}}}})
    for fn in (claims.fig4_soft, claims.fig4_stiff):
        assert fn(Context(tmp_path)).verdict.startswith(NOT_ADDRESSED)
    # C must be the softer (lower friction) panel
    _fake(monkeypatch, {"fig4": {"C": {"friction": 36.0, "critical_stress": 9.0},
                                 "D": {"friction": 4.0, "critical_stress": 2.08}}})
    assert claims._fig4_scenes(Context(tmp_path)) is None
    _fake(monkeypatch, {"fig4": {"C": {"xi": 4.0, "sigma_c": 2.08}, "D": {"friction": 36.0, "critical_stress": 9.0}}})
    assert claims._fig4_scenes(Context(tmp_path)) == {"C": (4.0, 2.08), "D": (36.0, 9.0)}


def test_loglog_slope_of_a_power_law():
    tau = np.linspace(0.5, 6.0, 60)
    assert claims._loglog_slope(tau, 3.0 * tau ** -0.5) == pytest.approx(-0.5, abs=1e-12)


def test_verdict_words_are_the_report_vocabulary():
    assert VERDICTS == ("reproduced", "partly", "contradicted", "not addressed")


def _fig4_data(path, inner, outer):
    import xarray as xr

    tau = np.linspace(0.0, 6.0, 7)
    shape = (1, 2, tau.size)
    full = lambda a: np.broadcast_to(np.asarray(a, float), shape).copy()
    xr.Dataset({"r_b": (("scene", "closure", "tau"), full(np.ones(tau.size))),
                "wrinkled_inner": (("scene", "closure", "tau"), full(inner)),
                "wrinkled_outer": (("scene", "closure", "tau"), full(outer)),
                "zigzag_outer": (("scene", "closure", "tau"), full(np.full(tau.size, np.nan)))},
               coords={"scene": ["C"], "closure": ["script", "si"], "tau": tau}).to_netcdf(path / "fig4.nc")


@pytest.mark.parametrize("onset_at, inner, verdict", [
    (0.9, [np.nan, np.nan, np.nan, 0.85, 0.5, 0.0, 0.0], REPRODUCED),      # rim first, stripes reach the centre
    (0.9, [np.nan, np.nan, np.nan, 0.85, 0.8, 0.8, 0.8], PARTLY),          # rim first, stuck at the rim
    (0.0, [np.nan, np.nan, np.nan, 0.0, 0.0, 0.0, 0.0], PARTLY)])          # centre first (zigzag test still holds)
def test_fig4_soft_reads_the_onset_and_the_boundaries(monkeypatch, tmp_path, onset_at, inner, verdict):
    _fig4_data(tmp_path, inner, [np.nan, np.nan, np.nan, 1.0, 1.0, 1.0, 1.0])
    on = {"onset_tau": 3.0, "onset_r_over_rb": onset_at, "zigzag_tau": 5.0, "zigzag_r_over_rb": 0.0}
    _fake(monkeypatch, {"fig4": {"C": {"friction": 3.2, "critical_stress": 4.6, "script": on, "si": on},
                                 "D": {"friction": 20.0, "critical_stress": 15.0}}})
    v = claims.fig4_soft(Context(tmp_path))
    assert v.verdict == verdict, v.numbers
