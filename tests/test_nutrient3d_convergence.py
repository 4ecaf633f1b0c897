"""Grid and time-step convergence of the figure runs of models B and C (slow).

Issue 4's bar, measured as the scenes' accuracy target measures it (`comparisons.studies.TARGETS`,
`comparisons.studies.target_error`, the measure of ``benchmarks/choose_defaults.py`` and of the
accuracy-cost figure): the figure run (the model's row of the defaults table, saved every 0.1 as
the figures save it, `comparisons.agar.SAVE_EVERY`) changes by at most the bar 1e-3 under halving
of every cell and under halving of the step (`comparisons.agar.convergence_check`, which
``choose_defaults.py`` applies to the point it chooses) -- relative in r_b(tau) at every saved tau
and in c(0, 0, tau) at every saved tau >= 1 (10 h: where Fig. S2 draws it, `NUTRIENT_CENTER_FROM`)
where c > 1e-2, absolute 1e-5 below (model B's centre falls to ~7e-5 by tau = 5, c ~ exp(-r_b/l),
l = 0.36, where a relative bar would ask for a grid far finer than r_b needs).

Halving the spacing halves every cell: dr, dz, the largest cells dr_max and dz_max, and
(ratio - 1). Halving the step: the BDF2 local error scales as h^3, so tol/8 halves the steps (the
step counts are printed to show it).

The early transient (c(0, 0, tau) before tau = 1, which the figures do not draw) is printed, not
asserted: model C's row (dr 0.1, dz 0.08, rtol 1e-3) changed there by 3.4e-3 (grid, tau = 0.1) and
1.6e-3 (step, tau = 0.2) -- the failure of issue 30, when the target was measured at tau = 0.5, 1, ...
while this test measured every 0.1 from 0.1.
"""

import numpy as np
import pytest

from comparisons.agar import SAVE_EVERY, SCENE_TARGETS, convergence_check, scene_numerics
from comparisons.studies import NUTRIENT_CENTER_FROM, NUTRIENT_SAVE_EVERY, TARGETS, target_error


@pytest.mark.slow
@pytest.mark.parametrize("name", ["B", "C"])
def test_grid_and_step_convergence(name):
    target = TARGETS[SCENE_TARGETS[name]]
    errors, (a, grid, step) = convergence_check(name, scene_numerics(name))   # the figure runs' settings
    tau = a.tau.values
    early = (tau > 0) & (tau < NUTRIENT_CENTER_FROM - 1e-9)
    for lab, ds in (("step", step), ("grid", grid)):
        dc = np.abs(ds.c_center.values / a.c_center.values - 1)
        drb = np.abs(ds.r_b.values / a.r_b.values - 1)[1:]
        print(f"{name} {lab}: steps {a.attrs['stats_steps']} -> {ds.attrs['stats_steps']}, cells "
              f"{a.attrs['cells']} -> {ds.attrs['cells']}; target measure {errors[lab]:.2e} (bar {target.bar:g}); "
              f"max rel change r_b {drb.max():.2e}; c(0,0,tau) before tau = {NUTRIENT_CENTER_FROM:g} (not drawn, "
              f"not asserted) {dc[early].max():.2e} at tau = {tau[early][int(dc[early].argmax())]:.1f}; "
              f"wall {ds.attrs['wall_time_s']:.0f} s")
    for lab, err in errors.items():
        assert err <= target.bar, (lab, err)


def test_halved_cells_halves_every_cell():
    from comparisons.agar import halved_cells
    from nutrient3d.defaults import DR_MAX, DZ_MAX

    h = halved_cells({"dr": 0.1, "dz": 0.08, "ratio": 1.15, "rtol": 1e-3, "dz_max": 0.1})
    assert h == pytest.approx({"dr": 0.05, "dz": 0.04, "ratio": 1.075, "rtol": 1e-3, "dz_max": 0.05,
                               "dr_max": DR_MAX / 2})
    assert halved_cells({"dr": 0.1, "dz": 0.08, "ratio": 1.0, "rtol": 1e-3})["dz_max"] == DZ_MAX / 2


def test_the_target_measures_c_from_where_the_figures_draw_it():
    """The nutrient target compares r_b(tau) at every saved time after 0 and c(0, 0, tau) from
    `NUTRIENT_CENTER_FROM` on (synthetic series: a 5 % centre error before it does not count); the run
    and the reference must save the same times; the saved times are the figure runs'."""
    target = TARGETS["nutrient3d-C"]
    tau = [0.0, 0.5, NUTRIENT_CENTER_FROM, 2.0]
    ref = {"status": "ok", "tau": tau, "r_b": [1.0, 1.2, 1.5, 2.0], "c_center": [1.0, 0.5, 0.4, 0.3]}
    run = dict(ref, c_center=[0.9, 0.5 * 1.05, 0.4 * (1 + 4e-4), 0.3], r_b=[1.0, 1.2 * (1 + 6e-4), 1.5, 2.0])
    assert target_error(target, run, ref) == pytest.approx(6e-4)
    assert target_error(target, dict(run, r_b=ref["r_b"]), ref) == pytest.approx(4e-4)
    with pytest.raises(ValueError, match="different times"):
        target_error(target, dict(run, tau=[0.0, 0.5, 1.5, 2.0]), ref)
    assert SAVE_EVERY == NUTRIENT_SAVE_EVERY
