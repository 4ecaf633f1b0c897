"""Bad input, round two (issue 29): the cases that passed the first round's checks.

The Python API checks the type as well as the range of every public argument
(`chemomech.errors.check_real` / `check_flag` / `check_int` / `check_choice`); the command line
turns write failures, a cluster it cannot reach and bad environment variables into one line and
an exit code. Each test here failed before its fix.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import AgarParameters, ModelParameters, ParameterError
from chemomech.errors import check_flag, check_int, check_real

# ------------------------------------------------------------------ item 7: the shared validators


@pytest.mark.parametrize("value", [9, 9.0, np.float32(9), np.float16(9), np.int8(9), np.uint64(9), np.array(9.0)])
def test_check_real_takes_every_real_type(value):
    out = check_real("x", value, 0, 9)
    assert out == 9.0 and type(out) is float


@pytest.mark.parametrize("value", [True, np.bool_(False), "0.1", None, [1.0], np.array([1.0]), 1j,
                                   math.nan, math.inf, -math.inf])
def test_check_real_refuses_what_is_not_a_finite_real(value):
    with pytest.raises(ParameterError, match=r"'x' = .*allowed: a real number in \[0, inf\)"):
        check_real("x", value, 0)


def test_check_real_bounds_and_infinity():
    assert check_real("x", math.inf, 0, low_open=True, allow_inf=True) == math.inf
    with pytest.raises(ParameterError, match=r"\(0, inf\]"):
        check_real("x", 0.0, 0, low_open=True, allow_inf=True)
    with pytest.raises(ParameterError, match=r"\[0, 1\)"):
        check_real("x", 1.0, 0, 1, high_open=True)
    with pytest.raises(ParameterError, match="is not a real number"):
        check_real("x", "1", 0, 1)


def test_check_flag_and_check_int():
    assert check_flag("f", np.bool_(True)) is True
    for bad in ("no", 0, 1, None, "False"):
        with pytest.raises(ParameterError, match="'f'.*True or False"):
            check_flag("f", bad)
    assert check_int("n", np.int32(20), 16) == 20 and check_int("n", 20.0, 16) == 20
    for bad in (20.5, "20", True, math.inf, 15):
        with pytest.raises(ParameterError, match="'n'"):
            check_int("n", bad, 16)


# ------------------------------------------------------------------ item 7: parameter sets


@pytest.mark.parametrize("field, value", [("friction", "20"), ("friction", True), ("uptake_rate", "2"),
                                          ("critical_stress", "inf"), ("poisson_ratio", "0.3"),
                                          ("residual_growth", False), ("yield_stress", None),
                                          ("growth_until", "3")])
def test_model_parameters_refuse_wrong_types(field, value):
    with pytest.raises(ParameterError, match=f"'{field}'.*is not a real number"):
        ModelParameters(**{field: value})


@pytest.mark.parametrize("value", ["no", "False", 0, 1, None])
def test_uniform_growth_is_a_bool(value):
    """'no' used to switch uniform growth on (any non-empty string is true)."""
    with pytest.raises(ParameterError, match="'uniform_growth'.*True or False"):
        ModelParameters(uniform_growth=value)


def test_numpy_scalars_are_numbers():
    """np.float32 used to be refused as out of range for the fields checked by isinstance."""
    p = ModelParameters(friction=np.float32(9), critical_stress=np.float32(2.0), wrinkle_shape=np.float64(0.5),
                        uniform_growth=np.bool_(False))
    assert (p.friction, p.critical_stress, p.wrinkle_shape) == (9.0, 2.0, 0.5)
    assert all(type(v) is float for v in (p.friction, p.critical_stress, p.wrinkle_shape))
    assert p.uniform_growth is False
    assert ModelParameters(friction=20) == ModelParameters(friction=20.0)
    assert AgarParameters(depth=np.float32(0.5)).depth == 0.5
    with pytest.raises(ParameterError, match="'depth'"):
        AgarParameters(depth="3")


# ------------------------------------------------------------------ item 7: eulerian.solve


@pytest.mark.parametrize("kwargs, name", [
    (dict(method="explicit", dt=math.inf), "dt"),         # returned one time, r_b = [1.0]
    (dict(method="explicit", dt=1e3), "dt"),              # "failed at tau = 1000" for a run to 0.2
    (dict(method="explicit", dt="0.01"), "dt"),
    (dict(atol="x"), "atol"),
    (dict(rtol=None), "rtol"),
    (dict(tau_end="1"), "tau_end"),
    (dict(save_every=True), "save_every"),
    (dict(cells="20"), "cells"),
    (dict(cells=20.5), "cells"),
    (dict(domain=math.nan), "domain"),
    (dict(interface_width="0.1"), "interface_width"),
    (dict(grid=["polar"]), "grid"),                       # unhashable: raw TypeError before
    (dict(wrinkle_regime=["current"]), "wrinkle_regime"),
    (dict(progress="no"), "progress"),
    (dict(dataset="no"), "dataset"),
    (dict(check_domain=0), "check_domain"),
    (dict(mass_tolerance="0.02"), "mass_tolerance"),
])
def test_eulerian_solve_refuses_bad_arguments(kwargs, name):
    import eulerian

    with pytest.raises(ParameterError, match=f"parameter '{name}'"):
        eulerian.solve(tau_end=kwargs.pop("tau_end", 0.2), backend="numpy", **kwargs)


def test_eulerian_solve_refuses_agar_parameters():
    """An AttributeError ('no attribute plasticity') before."""
    import eulerian

    with pytest.raises(ParameterError, match="'params'.*ModelParameters"):
        eulerian.solve(AgarParameters(), tau_end=0.2)
