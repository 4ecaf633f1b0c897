"""Quick modes of Figs. S2 and S3 (and the calibration, slow): files written, numbers returned."""

import math

import numpy as np
import pytest

from comparisons.figures import make_figure


def test_s2_quick(tmp_path):
    out = make_figure("s2", tmp_path, quick=True, progress=False)
    assert (tmp_path / "s2.png").stat().st_size > 10_000
    assert (tmp_path / "s2.nc").exists()
    lo, hi = out["slope_1d_range"]
    assert -2.0 < lo <= hi < 0.0                  # a decaying Monod factor
    assert out["c_center_C_50h"] > out["c_center_1d_50h"]
    # cached: a second call recomputes nothing and gives the same numbers
    again = make_figure("s2", tmp_path, quick=True, progress=False)
    assert again["slope_C_range"] == out["slope_C_range"]


def test_s3_quick(tmp_path):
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
