"""Quick modes of Figs. S2 and S3 (and the calibration, slow): files written, numbers returned."""


import pytest

from comparisons.figures import make_figure


@pytest.fixture(scope="module")
def s2_s3_dir(tmp_path_factory):
    """One folder for the quick S2 and S3 figures of a worker: S3 reads the runs S2 cached there, as in
    ``biofilm figure all`` (S3 after S2: 2.3 s against 3.7 s alone, 2-core VM)."""
    return tmp_path_factory.mktemp("s2-s3")


def test_s2_quick(s2_s3_dir):
    tmp_path = s2_s3_dir
    out = make_figure("s2", tmp_path, quick=True, progress=False)
    assert (tmp_path / "s2.png").stat().st_size > 10_000
    import xarray as xr

    from comparisons.studies import NUTRIENT_CENTER_FROM

    with xr.open_dataset(tmp_path / "s2.nc") as data:   # the centre drawn where the target measures it
        assert float(data.tau.min()) == pytest.approx(NUTRIENT_CENTER_FROM)
        assert float(data.tau_1d.min()) == pytest.approx(NUTRIENT_CENTER_FROM)
    lo, hi = out["slope_1d_range"]
    assert -2.0 < lo <= hi < 0.0                  # a decaying Monod factor
    assert out["c_center_C_50h"] > out["c_center_1d_50h"]
    # cached: a second call recomputes nothing and gives the same numbers
    again = make_figure("s2", tmp_path, quick=True, progress=False)
    assert again["slope_C_range"] == out["slope_C_range"]


def test_s3_quick(s2_s3_dir):
    tmp_path = s2_s3_dir
    out = make_figure("s3", tmp_path, quick=True, progress=False)
    assert (tmp_path / "s3.png").stat().st_size > 10_000
    assert (tmp_path / "s3.nc").exists()
    rb = out["r_b_50h"]
    assert rb["B"] > 1 and rb["C"] > 1
    if out["model_A_available"]:
        assert rb["A"] > 1


@pytest.mark.slow
def test_s3_quick_calibrated(tmp_path):
    out = make_figure("s3", tmp_path, quick=True, progress=False, calibrate=True)
    if not out["model_A_available"]:
        pytest.skip("model A (lagrangian) not available")
    assert (tmp_path / "s3_calibrated.png").exists()
    for name in ("B", "C"):
        cal = out["calibration"][name]
        assert cal["rms_misfit_fit"] < cal["rms_misfit_paper"]


def test_cli_runs_write_the_schema(tmp_path):
    from comparisons.cli import main
    from chemomech.results import read_result

    out = tmp_path / "c1d.nc"
    assert main(["run", "nutrient3d", "--model", "1d", "--tau-end", "0.5", "--no-progress", "--out", str(out)]) == 0
    ds = read_result(out)
    for v in ("c", "c_surface", "uptake_total", "c_center", "r_b"):
        assert v in ds
    assert ds.c.dims == ("tau", "r", "z") and ds.attrs["solver"] == "nutrient3d"
    assert main(["run", "nutrient3d", "--model", "B", "--uptake", "-1", "--out", str(tmp_path / "x.nc")]) == 2
    assert not (tmp_path / "x.nc").exists()


def test_cli_model_a_dispatches_to_lagrangian(tmp_path):
    from comparisons.calibration import model_a_available

    if not model_a_available():
        pytest.skip("lagrangian not importable")
    from comparisons.cli import main
    from chemomech.results import read_result

    out = tmp_path / "a.nc"
    assert main(["run", "nutrient3d", "--model", "A", "--tau-end", "0.5", "--no-progress", "--out", str(out)]) == 0
    ds = read_result(out)
    assert ds.attrs["solver"] == "lagrangian" and float(ds.r_b[-1]) > 1.0
