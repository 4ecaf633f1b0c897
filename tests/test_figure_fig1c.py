"""fig1c's reading of the edge profile: the wedge fit recovers a known angle, edge and plateau."""

import numpy as np
import pytest

from comparisons.figures import fig1c


def _trapezoid(phi_deg=20.0, plateau=70.0, left=0.6, right=4.4, n=1700, noise=0.0, seed=0):
    """A biofilm of height ``plateau`` (um) on z = 0, with straight rims of angle ``phi_deg`` at both edges (mm)."""
    x = np.linspace(0.0, 5.2, n)
    s = np.tan(np.radians(phi_deg)) * 1000.0  # um per mm
    z = np.minimum(plateau, np.maximum(0.0, np.minimum((x - left) * s, (right - x) * s)))
    return x, z + noise * np.random.default_rng(seed).standard_normal(n)


@pytest.mark.parametrize("side, edge", [("left", 0.6), ("right", 4.4)])
def test_edge_fit_recovers_a_straight_wedge(side, edge):
    x, z = _trapezoid()
    f = fig1c.edge_fit(x, z, side)
    assert np.degrees(np.arctan(f["slope"])) == pytest.approx(20.0, abs=1e-9)
    assert f["edge_mm"] == pytest.approx(edge, abs=1e-9)
    assert f["plateau_um"] == pytest.approx(70.0)
    assert f["n_wedge"] > 10


def test_edge_fit_with_noise_and_the_published_profile():
    x, z = _trapezoid(phi_deg=25.0, noise=1.0)
    f = fig1c.edge_fit(x, z, "left")
    assert np.degrees(np.arctan(f["slope"])) == pytest.approx(25.0, abs=1.0)
    # the shipped profile: both rims between the rest angle (11.4 deg) and 45 deg, the biofilm 3-4 mm across
    xd, zd = fig1c.read_profile()
    left, right = fig1c.edge_fit(xd, zd, "left"), fig1c.edge_fit(xd, zd, "right")
    assert 3.0 < right["edge_mm"] - left["edge_mm"] < 4.5
    for f in (left, right):
        assert 11.4 < np.degrees(np.arctan(f["slope"])) < 45.0
        assert 40.0 < f["plateau_um"] < 100.0
