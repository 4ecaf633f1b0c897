"""Leading angle, growth laws, parameters and bad input of the core."""

import math

import numpy as np
import pytest

from chemomech import (
    AgarParameters,
    GrowthLaw,
    ModelParameters,
    ParameterError,
    Scales,
    leading_angle,
    max_scaled_friction,
    monod,
)
from chemomech.results import data_checksum, make_result, read_result, write_atomic


# --- leading angle ---------------------------------------------------------------------------

def test_leading_angle_zero_friction_is_initial_angle():
    for phi0 in [0.1, 0.5, 1.2]:
        assert leading_angle(0.0, phi0) == pytest.approx(phi0, rel=1e-14)


def test_leading_angle_increases_monotonically_and_diverges():
    phi0 = 0.3
    zmax = max_scaled_friction(phi0)
    assert zmax == pytest.approx(1 / math.tan(phi0))
    z = np.linspace(0, zmax * (1 - 1e-9), 2000)
    phi = leading_angle(z, phi0)
    assert np.all(np.diff(phi) > 0)
    assert phi[-1] == pytest.approx(np.pi / 2, abs=1e-3)


@pytest.mark.parametrize("zeta", [1 / math.tan(0.3), 1 / math.tan(0.3) + 1, -0.1, np.nan])
def test_leading_angle_rejects_no_steady_state(zeta):
    with pytest.raises(ParameterError, match="zeta"):
        leading_angle(zeta, 0.3)


def test_leading_angle_rejects_bad_phi0():
    with pytest.raises(ParameterError, match="phi0"):
        leading_angle(0.1, 2.0)


# --- growth laws -----------------------------------------------------------------------------

def test_normalised_growth_law_limits():
    g = GrowthLaw.normalised(half_rate=0.5, residual=0.15)
    assert g.rate(1.0) == pytest.approx(1.0)
    assert g.rate(0.0) == pytest.approx(0.15)
    c = np.linspace(0, 2, 50)
    assert np.all(np.diff(g.rate(c)) > 0)
    # derivative against finite differences
    h = 1e-6
    np.testing.assert_allclose(g.rate_derivative(c[1:]), (g.rate(c[1:] + h) - g.rate(c[1:] - h)) / (2 * h),
                               rtol=1e-6)


def test_areal_growth_law_is_two_phi():
    g = GrowthLaw.areal(half_rate=0.4)
    c = np.linspace(0, 3, 20)
    np.testing.assert_allclose(g.areal_rate(c), 2 * monod(c, 0.4))
    np.testing.assert_allclose(g.rate(c), monod(c, 0.4))


def test_uniform_growth_law():
    g = GrowthLaw.uniform()
    np.testing.assert_array_equal(g.rate(np.array([0.0, 0.5, 2.0])), 1.0)
    assert ModelParameters(uniform_growth=True).growth_law().is_uniform


def test_monod_never_a_source():
    assert monod(-0.1, 0.5) == 0.0
    assert monod(0.5, 0.5) == 0.5


# --- parameters and scales -------------------------------------------------------------------

def test_defaults_and_diffusivity():
    p = ModelParameters()
    assert (p.friction, p.uptake_rate, p.rim_width, p.half_rate, p.residual_growth) == (20, 2, 0.5, 0.5, 0.15)
    assert p.diffusivity == pytest.approx(0.5)
    assert p.lame_ratio == math.inf
    assert ModelParameters(poisson_ratio=0.25).lame_ratio == pytest.approx(1.0)


def test_scales_conversions():
    s = Scales()
    assert s.to_mm(1.0) == 2.0
    assert s.to_h(5.0) == 50.0
    assert s.velocity_um_per_min(1.0) == pytest.approx(10 / 3)
    assert s.velocity_from_um_per_min(s.velocity_um_per_min(0.37)) == pytest.approx(0.37)
    assert s.from_mm(s.to_mm(1.3)) == pytest.approx(1.3)
    assert s.thickness_to_um(2.0) == 100.0


@pytest.mark.parametrize(
    "cls, kwargs, name",
    [
        (ModelParameters, {"friction": -1.0}, "friction"),
        (ModelParameters, {"friction": math.nan}, "friction"),
        (ModelParameters, {"half_rate": 0.0}, "half_rate"),
        (ModelParameters, {"half_rate": -2.0}, "half_rate"),
        (ModelParameters, {"residual_growth": 1.0}, "residual_growth"),
        (ModelParameters, {"residual_growth": -0.1}, "residual_growth"),
        (ModelParameters, {"poisson_ratio": 0.5}, "poisson_ratio"),
        (ModelParameters, {"poisson_ratio": 0.0}, "poisson_ratio"),
        (ModelParameters, {"uptake_rate": 0.0}, "uptake_rate"),
        (ModelParameters, {"rim_width": -1.0}, "rim_width"),
        (ModelParameters, {"critical_stress": 0.0}, "critical_stress"),
        (ModelParameters, {"wrinkle_shape": 1.5}, "wrinkle_shape"),
        (Scales, {"length_mm": 0.0}, "length_mm"),
        (Scales, {"time_h": -10.0}, "time_h"),
        (Scales, {"stress_kPa": math.inf}, "stress_kPa"),
        (AgarParameters, {"depth": 0.0}, "depth"),
        (AgarParameters, {"radius": 0.5}, "radius"),
        (AgarParameters, {"surface_uptake": -0.1}, "surface_uptake"),
        (AgarParameters, {"half_rate": 0.0}, "half_rate"),
        (AgarParameters, {"diffusivity": -1.0}, "diffusivity"),
    ],
)
def test_bad_parameters_raise_named_error(cls, kwargs, name):
    with pytest.raises(ParameterError, match=name) as info:
        cls(**kwargs)
    assert info.value.name == name
    assert "allowed" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_bad_growth_law_and_mechanics_input():
    from chemomech.mechanics import lame_ratio
    from chemomech.wrinkling import wrinkle_closure

    with pytest.raises(ParameterError, match="half_rate"):
        GrowthLaw.normalised(half_rate=-1)
    with pytest.raises(ParameterError, match="residual_growth"):
        GrowthLaw.normalised(residual=1.2)
    with pytest.raises(ParameterError, match="poisson_ratio"):
        lame_ratio(0.6)
    with pytest.raises(ParameterError, match="critical_stress"):
        wrinkle_closure(-1.0, -1.0, -0.5)
    with pytest.raises(ParameterError, match="wrinkle_shape"):
        wrinkle_closure(-1.0, -1.0, 0.5, b=1.0)


# --- results ---------------------------------------------------------------------------------

def test_atomic_write_round_trip_and_no_partial_file(tmp_path, monkeypatch):
    import chemomech.files as results  # where write_atomic writes

    res = make_result(solver="test", coords={"tau": np.array([0.0, 1.0])},
                      variables={"r_b": ("tau", np.array([1.0, 1.5]))}, params=ModelParameters(),
                      settings={"nodes": 5, "fixed_step": None}, stats={"steps": 3}, wall_time_s=0.25)
    out = write_atomic(res, tmp_path / "a" / "run.nc")
    back = read_result(out)
    np.testing.assert_array_equal(back["r_b"], [1.0, 1.5])
    assert back.attrs["friction"] == 20.0 and back.attrs["scale_length_mm"] == 2.0
    assert back.attrs["wall_time_s"] == 0.25 and back.attrs["stats_steps"] == 3 and back.attrs["fixed_step"] == "none"
    assert "units" in back["r_b"].attrs
    assert data_checksum(back) == data_checksum(res) == data_checksum(res.to_dataset())
    write_atomic(back, tmp_path / "c.nc")  # an xarray Dataset writes the same way
    assert data_checksum(read_result(tmp_path / "c.nc")) == data_checksum(res)

    def boom(obj, path):
        open(path, "w").write("partial")
        raise OSError("disk full")

    monkeypatch.setattr(results, "_write_netcdf", boom)
    with pytest.raises(OSError):
        write_atomic(res, tmp_path / "b.nc")
    assert not (tmp_path / "b.nc").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "c.nc"]  # no temporary left behind


def test_save_times_rule_is_shared():
    import lagrangian.solver
    from chemomech.results import save_times

    assert save_times(1.0, 0.3).tolist() == [0.0, 0.3, 0.6, 0.8999999999999999, 1.0]
    assert save_times(5.0, 0.1)[-1] == 5.0 and len(save_times(5.0, 0.1)) == 51
    assert lagrangian.solver.save_times is save_times


def test_progress_bar_stops_at_its_total_without_a_warning():
    """A solver's last update may pass tau_end by rounding or by a step beyond the saved time (the
    Cartesian merge run did): the bar stops at its total instead of tqdm's raw TqdmWarning."""
    import warnings

    from chemomech.progress import progress_bar

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bar = progress_bar(1.0, "test", True, delay=0)
        try:
            bar.update(0.7)
            bar.update(0.7)
            assert bar.n == 1.0
        finally:
            bar.close()
