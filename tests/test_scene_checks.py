"""run_scene picks each reduction, records why, and the check with the fuller model passes."""

import numpy as np
import pytest

import comparisons.scenes as scenes
from chemomech import ModelParameters
from chemomech.scene import Scene


def test_default_scene_runs_flat_and_records_the_choice():
    ds = scenes.run_scene(Scene(tau_end=1.0, save_every=0.5))
    assert ds.attrs["model_solver"] == "lagrangian"
    assert ds.attrs["model_mechanics"] == "flat"
    assert "axisymmetric" in ds.attrs["model_reasons"]


def test_flat_below_sigma_c_check_is_exact():
    # flat run's compression at tau = 2 is ~7.5 (G_b units); sigma_c far above it
    ds = scenes.run_scene(Scene(params=ModelParameters(critical_stress=1e3), tau_end=2.0), check=True)
    assert ds.attrs["model_mechanics"] == "flat"
    assert "amplitude" not in ds
    assert ds.attrs["check_max_amplitude"] == 0.0
    assert ds.attrs["check_r_b_difference"] < 1e-9


def test_wrinkling_kept_above_sigma_c():
    ds = scenes.run_scene(Scene(params=ModelParameters(critical_stress=0.5), tau_end=2.0))
    assert ds.attrs["model_mechanics"] == "wrinkling"
    assert float(ds["amplitude"].max()) > 0


def test_kinematic_reduction_is_the_zero_friction_limit(monkeypatch):
    # uniform growth: the kinematic biofilm is the exact xi -> 0 limit of the force balance;
    # the difference must vanish at first order in xi
    # 61 nodes (both runs of a check share the numerics): the differences are properties of the
    # models, not of the grid; measured 1.981e-2, 6.515e-3, 2.240e-3 (slope 0.9464) at 61 nodes and
    # 1.981e-2, 6.513e-3, 2.239e-3 (0.9464) at the kinematic row's 241, at half the CPU
    scene = Scene(params=ModelParameters(friction=0.0, uniform_growth=True), tau_end=2.0)
    xis, diffs = [1e-2, 3e-3, 1e-3], []
    for xi in xis:
        monkeypatch.setattr(scenes, "CHECK_FRICTION", xi)
        ds = scenes.run_scene(scene, check=True, rtol=1e-8, nodes=61)
        assert ds.attrs["model_mechanics"] == "kinematic"
        diffs.append(ds.attrs["check_r_b_difference"])
    np.testing.assert_allclose(ds["r_b"].values, np.exp(ds["tau"].values), rtol=1e-5)
    slope = np.polyfit(np.log(xis), np.log(diffs), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.1)


def test_agar_scene_axisymmetric_reduction_checked_against_3d_mesh():
    from chemomech import AGAR_MODELS
    from nutrient3d import solve

    scene = Scene(params=ModelParameters(friction=0.0), agar=AGAR_MODELS["C"], tau_end=1.0, save_every=0.5)
    ds = scenes.run_scene(scene, check=True, dr=0.2, dz=0.1)
    assert ds.attrs["model_solver"] == "nutrient3d" and ds.attrs["model_geometry"] == "axisymmetric"
    # the 3D mesh differs from the axisymmetric model by less than the axisymmetric model's own
    # discretisation difference under one refinement
    fine = solve(AGAR_MODELS["C"], tau_end=1.0, save_every=0.5, dr=0.1, dz=0.05)
    refinement = float(np.max(np.abs(fine["r_b"].values - ds["r_b"].values) / fine["r_b"].values))
    assert ds.attrs["check_r_b_difference"] < refinement


#: coarse numerics of the agar scenes under friction (both models' biofilm; the agar's for the coupled run)
_AGAR_NUMERICS = dict(nodes=41, dr=0.2, dz=0.16, agar_rtol=1e-2)


def test_agar_scene_under_friction_is_decided_by_its_mechanics():
    """Thick agar C under xi = 20: the reduced model's mechanics lie far from the coupled run's (measured at
    these numerics: r_b 0.30 apart by tau 1.5, the centre hoop stress 0.58), so at the usual tolerance the
    coupled model runs; the recorded difference is the one
    measured on the two models run directly. With a tolerance above that difference the reduced model runs
    instead, and with sigma_c = 1 it keeps the closure (its flat run reaches sigma_c) and records the
    first wrinkles' difference too."""
    from chemomech import AGAR_MODELS
    from comparisons.coupled import solve_coupled
    from lagrangian import solve

    params = ModelParameters(friction=20.0)
    scene = Scene(params=params, agar=AGAR_MODELS["C"], tau_end=1.5, save_every=0.5, tolerance=2e-3)
    ds = scenes.run_scene(scene, **_AGAR_NUMERICS)
    assert (ds.attrs["model_solver"], ds.attrs["model_nutrient"]) == ("coupled", "agar") and "c_agar" in ds
    red = solve(params, tau_end=1.5, save_every=0.5, nodes=41)
    cpl = solve_coupled(params, AGAR_MODELS["C"], tau_end=1.5, save_every=0.5, **_AGAR_NUMERICS)
    direct = float(np.max(np.abs(red["r_b"].values - cpl["r_b"].values) / cpl["r_b"].values))
    assert ds.attrs["model_difference_r_b"] == pytest.approx(direct, rel=1e-12)
    assert ds.attrs["model_difference_worst"] > scene.tolerance
    np.testing.assert_array_equal(ds["r_b"].values, cpl["r_b"].values)

    loose = Scene(params=params.replace(critical_stress=1.0), agar=AGAR_MODELS["C"], tau_end=1.5, save_every=0.5,
                  tolerance=10.0)
    ds = scenes.run_scene(loose, **_AGAR_NUMERICS)
    assert (ds.attrs["model_solver"], ds.attrs["model_mechanics"]) == ("lagrangian", "wrinkling")
    assert float(ds["amplitude"].max()) > 0 and "model_difference_onset_tau" in ds.attrs
    assert ds.attrs["model_difference_r_b"] == pytest.approx(direct, rel=1e-12)   # the flat runs' difference


@pytest.mark.slow
def test_non_axisymmetric_scene_runs_eulerian_cartesian_and_symmetry_check():
    scene = Scene(params=ModelParameters(friction=20.0), tau_end=0.5, save_every=0.25)
    ds = scenes.run_scene(scene, check_symmetry=True)
    assert ds.attrs["model_solver"] == "lagrangian"
    # polar and Cartesian Eulerian grids at the same (dx, eps) agree on r_b within 1 % (the Eulerian
    # r_b tolerance of issue 5), and the Cartesian run stays round (r_b over 8 rays within 0.5 %)
    assert ds.attrs["check_symmetry_r_b_difference"] < 1e-2
    assert ds.attrs["check_symmetry_spread"] < 5e-3
    cart = scenes.run_scene(Scene(params=ModelParameters(friction=20.0), axisymmetric=False, tau_end=0.5,
                                  save_every=0.25))
    assert cart.attrs["model_solver"] == "eulerian" and cart.attrs["model_geometry"] == "cartesian"
