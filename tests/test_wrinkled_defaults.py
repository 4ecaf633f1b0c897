"""The wrinkled defaults hold their target over a sample of scenes, not one (issue 25 item 3).

The wrinkled row of `lagrangian.defaults.TABLE` is chosen by ``benchmarks/choose_defaults.py`` on the worst
case over `comparisons.studies.WRINKLED_SAMPLE` (xi 2-200, sigma_c = k xi^(2/3) with k 0.5-3, both
closures): relative 1e-2 in r_b(tau) and absolute 1e-2 in the outer radius r/r_b of the wrinkled and of the
zigzag region at every save (0.01) of tau 0-6, against each scene's converged run, and the pattern the run
draws (stripes: A~ > 0, S~ = 0; zigzag: S~ > 0, on (tau, r/r_b)) may reach at most 1e-2 r_b beyond the
converged run's or fall short of it by `comparisons.studies.MASK_TOLERANCE` (0.05: a drawn edge is resolved to
one element, and a band just after its onset moves up to 0.025 r_b per save; `comparisons.studies.pattern_mismatch`;
a region the converged run lacks scores its distance from the converged run's pattern). Here:

* the measures on synthetic data (a spurious region is caught; a region one save early is not an error);
* default suite: the scene issue 25 names (xi 4, sigma_c 2.08, script closure), where the previous row
  (101 nodes, rtol 1e-3) drew a zigzag region at the rim for tau 4.5-5.4 that the converged run lacks: the
  row meets the target and the masks' check there, and the previous row fails the masks' check (so the
  check sees the defect);
* slow: every scene of the sample against its converged run (801 nodes, rtol 1e-8; the family's
  reference) and that reference's own refinement.
"""

import numpy as np
import pytest

import lagrangian.defaults as ld
from comparisons import studies
from comparisons.studies import (MASK_TOLERANCE, TARGETS, WRINKLED_SAMPLE, mask_excess, pattern_mismatch, sample_result,
                                 sample_scene, target_error, windowed_difference, wrinkled_series_point)

TARGET = TARGETS["lagrangian-wrinkled"]
#: the previous wrinkled row, chosen on the script's scene alone
OLD_ROW = dict(nodes=101, rtol=1e-3)
#: the converged run of the sample's scenes (the family's reference, FAMILY_SPECS['lagrangian-wrinkled'])
CONVERGED = dict(nodes=801, rtol=1e-8)
#: the default suite's stand-in for it: 401 nodes, rtol 1e-7 (within 1.2e-3 of it on the bad scene)
NEAR_CONVERGED = dict(nodes=401, rtol=1e-7)


def _row():
    return {k: ld.TABLE["wrinkled"][k] for k in ("nodes", "rtol")}


# ---- the measures -------------------------------------------------------------------------------------

def test_windowed_difference_forgives_one_save_and_not_more():
    tau = np.arange(0.0, 1.0, 0.01)
    ref = np.where(tau >= 0.5, 0.9, 0.0)                 # a rim-first region appearing at tau = 0.5
    early = np.where(tau >= 0.49, 0.9, 0.0)              # one save earlier
    late = np.where(tau >= 0.53, 0.9, 0.0)               # three saves later
    assert windowed_difference(tau, early, tau, ref, 0.01) == 0.0
    assert windowed_difference(tau, late, tau, ref, 0.01) == pytest.approx(0.9)
    assert windowed_difference(tau, ref + 0.004, tau, ref, 0.01) == pytest.approx(0.004)
    # a boundary moving fast after its onset (0.08 per save), half a save earlier: the reference's curve
    # passes the run's values within the save (the saved values alone are 0.04 apart)
    grow = np.where(tau >= 0.5, np.minimum(0.1 + 8.0 * (tau - 0.5), 0.9), 0.0)   # then at rest by tau 0.6
    half_early = np.where(tau >= 0.495, np.minimum(0.1 + 8.0 * (tau - 0.495), 0.9), 0.0)
    assert windowed_difference(tau, half_early, tau, grow, 0.01) == pytest.approx(0.0, abs=1e-12)
    assert windowed_difference(tau, half_early, tau, grow, 0.0) == pytest.approx(8 * 0.005)


def test_target_is_the_worst_scene_and_a_spurious_outer_region_fails_it():
    tau = np.linspace(0.0, 6.0, 601)
    z = np.where(tau > 1.0, 0.6, 0.0)
    ok = dict(status="ok", wall=1.0, tau=tau.tolist(), r_b=(1 + tau).tolist(), wrinkled_outer=z.tolist(),
              zigzag_outer=z.tolist())
    spurious = dict(ok, zigzag_outer=np.where((tau > 4.5) & (tau < 5.4), 0.99, z).tolist())
    slow = dict(ok, r_b=((1 + tau) * (1 + 5e-3)).tolist())
    ref = sample_result({"a": ok, "b": ok})
    assert target_error(TARGET, sample_result({"a": ok, "b": slow}), ref) == pytest.approx(5e-3)
    assert target_error(TARGET, sample_result({"a": spurious, "b": slow}), ref) == pytest.approx(0.39)
    with pytest.raises(ValueError, match="different scenes"):
        target_error(TARGET, sample_result({"a": ok}), ref)


def test_mask_excess_measures_a_region_the_reference_lacks_by_its_distance():
    tau = np.arange(5) * 0.01
    ref = np.zeros((5, 200), bool)
    ref[:, :100] = True                                   # a zigzag core out to r/r_b = 0.5
    run = ref.copy()
    run[2:4, 195:] = True                                 # and a region at the rim for two saves
    assert mask_excess(tau, run, tau, ref) == pytest.approx(0.5)   # bin 199 to bin 99
    assert mask_excess(tau, run, tau, np.zeros_like(ref)) == 1.0   # no zigzag at all in the reference
    grown = ref.copy()
    grown[:, 100:102] = True                              # the core 0.01 wider
    assert mask_excess(tau, grown, tau, ref) == pytest.approx(0.01)
    assert mask_excess(tau, ref, tau, grown) == 0.0


def test_every_sample_scene_wrinkles_and_the_sample_spans_the_map():
    xi = [s[1] for s in WRINKLED_SAMPLE]
    k = [s[2] / s[1] ** (2 / 3) for s in WRINKLED_SAMPLE]
    assert min(xi) == 2.0 and max(xi) == 200.0
    assert min(k) == pytest.approx(0.5) and max(k) == pytest.approx(3.0)
    assert {s[3] for s in WRINKLED_SAMPLE} == {"script", "si"}
    assert 6 <= len(WRINKLED_SAMPLE) <= 10
    assert sample_scene("xi4-sc2.08-script")["critical_stress"] == pytest.approx(2.08, abs=5e-3)
    with pytest.raises(ValueError, match="WRINKLED_SAMPLE"):
        sample_scene("xi5")


# ---- the row against the converged runs ---------------------------------------------------------------

def test_row_draws_no_pattern_the_converged_run_lacks_on_the_bad_scene():
    """Issue 25's scene (xi 4, sigma_c 2.08, script closure; ~2 s per run here): the row meets the target and
    the masks' check against 401 nodes, rtol 1e-7; the previous row draws its zigzag region at the rim."""
    scene = sample_scene("xi4-sc2.08-script")
    ref = wrinkled_series_point(**NEAR_CONVERGED, **scene)
    row = wrinkled_series_point(**_row(), **scene)
    err, mm = target_error(TARGET, row, ref), pattern_mismatch(row, ref)
    print(f"row {_row()}: error {err:.2e}, masks {mm}")
    assert err <= TARGET.bar
    assert mm["worst"] <= MASK_TOLERANCE + 1e-12
    if _row() != OLD_ROW:   # the check sees the defect: the previous row fails it, by its zigzag region at the rim
        old = wrinkled_series_point(**OLD_ROW, **scene)
        mo = pattern_mismatch(old, ref)
        print(f"previous row {OLD_ROW}: error {target_error(TARGET, old, ref):.2e}, masks {mo}")
        assert mo["worst"] > MASK_TOLERANCE and mo["zigzag"]["excess"] > 0.1   # r/r_b ~ 0.98, 0.4 from the core


@pytest.mark.slow
@pytest.mark.parametrize("name", [s[0] for s in WRINKLED_SAMPLE])
def test_row_meets_the_wrinkled_target_on_every_scene(name):
    """Each scene (~10-20 s here): the row against the converged run meets the target and the masks' check,
    and the converged run's own refinement (401 nodes, rtol 1e-7) is within a quarter of the bar of it (worst
    measured 2.0e-3, xi 2, sigma_c 0.79, SI closure) and within the masks' tolerance."""
    scene = sample_scene(name)
    ref = wrinkled_series_point(**CONVERGED, **scene)
    row = wrinkled_series_point(**_row(), **scene)
    half = wrinkled_series_point(**NEAR_CONVERGED, **scene)
    err, mm = target_error(TARGET, row, ref), pattern_mismatch(row, ref)
    e_half, m_half = target_error(TARGET, half, ref), pattern_mismatch(half, ref)
    print(f"{name}: row error {err:.2e}, masks {mm['worst']:.3f}; refinement {e_half:.2e}, masks {m_half['worst']:.3f}")
    assert err <= TARGET.bar and mm["worst"] <= MASK_TOLERANCE + 1e-12
    assert e_half <= TARGET.bar / 4 and m_half["worst"] <= MASK_TOLERANCE + 1e-12
