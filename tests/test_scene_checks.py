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
    scene = Scene(params=ModelParameters(friction=0.0, uniform_growth=True), tau_end=2.0)
    xis, diffs = [1e-2, 1e-3, 1e-4], []
    for xi in xis:
        monkeypatch.setattr(scenes, "CHECK_FRICTION", xi)
        ds = scenes.run_scene(scene, check=True, rtol=1e-8)
        assert ds.attrs["model_mechanics"] == "kinematic"
        diffs.append(ds.attrs["check_r_b_difference"])
    np.testing.assert_allclose(ds["r_b"].values, np.exp(ds["tau"].values), rtol=1e-5)
    slope = np.polyfit(np.log(xis), np.log(diffs), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.1)
