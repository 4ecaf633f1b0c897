"""The rule that picks the least model a scene needs (pure part; the checks with the fuller
models, which run solvers, are in test_scene_checks.py)."""

import pytest

from chemomech import AGAR_MODELS, ModelParameters, ParameterError
from chemomech.scene import Scene, least_model


def test_default_scene_is_axisymmetric_flat_lagrangian():
    m = least_model(Scene())
    assert (m.solver, m.geometry, m.mechanics, m.nutrient) == ("lagrangian", "axisymmetric", "flat", "surface")


def test_zero_friction_gives_kinematic():
    assert least_model(Scene(params=ModelParameters(friction=0.0))).mechanics == "kinematic"


def test_wrinkling_dropped_only_below_sigma_c():
    sc = ModelParameters(critical_stress=2.0)
    assert least_model(Scene(params=sc)).mechanics == "wrinkling"
    assert least_model(Scene(params=sc), max_compression=1.9).mechanics == "flat"
    assert least_model(Scene(params=sc), max_compression=2.1).mechanics == "wrinkling"


def test_non_axisymmetric_scene_needs_a_2d_grid():
    m = least_model(Scene(axisymmetric=False))
    assert (m.solver, m.geometry) == ("eulerian", "cartesian")


def test_agar_scene_goes_to_nutrient3d():
    m = least_model(Scene(agar=AGAR_MODELS["C"], params=ModelParameters(friction=0.0)))
    assert (m.solver, m.nutrient, m.mechanics) == ("nutrient3d", "agar", "kinematic")
    assert "model_reasons" in m.as_attrs()


@pytest.mark.parametrize("kw, name", [({"tau_end": 0.0}, "tau_end"), ({"save_every": -1.0}, "save_every"),
                                      ({"growth": "x"}, "growth")])
def test_bad_scene(kw, name):
    with pytest.raises(ParameterError, match=name):
        Scene(**kw)
