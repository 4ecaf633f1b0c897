"""The coupled figure's numbers (`comparisons.figures.coupled.numbers`) on given series: the crossing
friction, the first wrinkles and every difference against the reduced model follow from the data.

The runs themselves are checked in tests/test_coupled.py; the figure's quick run by the figure lint
(tests/test_figure_style.py, slow).
"""

import json
import math

import numpy as np
import pytest
import xarray as xr

from comparisons.figures.coupled import numbers


def _data(edge_shift=0.0, hoop_scale=1.0, centre_fraction=0.5):
    """Two models on a tiny grid: 'reduced' and 'C', whose edge stress is shifted by ``edge_shift`` at 30 h and
    whose hoop maximum is scaled by ``hoop_scale``; the maximum is at the edge, the centre's hoop stress
    ``centre_fraction`` of it."""
    tau = np.linspace(0.0, 6.0, 61)
    xi = np.array([3.0, 20.0])
    models = ["reduced", "C"]
    r_b = np.array([[1.0 + tau, 1.0 + 0.8 * tau], [1.0 + 0.5 * tau, 1.0 + 0.4 * tau]])
    hoop = np.array([[2.0 * tau, 3.0 * tau], [2.0 * tau * hoop_scale, 3.0 * tau * hoop_scale]])
    x = np.ones((2, 2, tau.size))
    runs = xr.Dataset({"r_b": (("model", "xi", "tau"), r_b), "hoop_max": (("model", "xi", "tau"), hoop),
                       "hoop_max_x": (("model", "xi", "tau"), x), "zigzag_level": (("model", "xi", "tau"), 0 * hoop),
                       "hoop_edge": (("model", "xi", "tau"), hoop),
                       "hoop_centre": (("model", "xi", "tau"), centre_fraction * hoop)},
                      coords={"model": models, "xi": xi, "tau": tau})
    sweep = np.array([1.0, 10.0, 100.0])
    centre = np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]])
    edge = np.array([[3.0, 1.0, 0.5], [3.0 + edge_shift, 1.0 + edge_shift, 0.5 + edge_shift]])
    cross = xr.Dataset({"hoop_edge": (("model", "xi"), edge), "hoop_centre": (("model", "xi"), centre)},
                       coords={"model": models, "xi": sweep})
    meta = xr.Dataset(attrs={"scenes": json.dumps({"C": dict(friction=3.0, critical_stress=4.0),
                                                   "D": dict(friction=20.0, critical_stress=9.0)})})
    return {"runs": runs, "cross": cross, "meta": meta}


def test_numbers_follow_from_the_series():
    n = numbers(_data())
    # r_b at 50 h (tau 5): 6 R_b0 = 12 mm at xi 3 for the reduced model, 3.5 R_b0 = 7 mm for C
    assert n["reduced"]["r_b_50h_mm"]["3"] == pytest.approx(12.0)
    assert n["C"]["differences"]["r_b_50h_rel"]["3"] == pytest.approx(7.0 / 12.0 - 1)
    # the crossing of edge [3, 1, 0.5] and centre [1, 2, 3]: (2/3) ln 10 (as the doctest of edge_centre_crossing)
    assert n["reduced"]["crossing_xi"] == pytest.approx(10 ** (2 / 3))
    assert n["C"]["differences"]["crossing_xi_rel"] == pytest.approx(0.0)
    # hoop maximum 2 tau reaches sigma_c = 4 at tau 2 (20 h), 3 tau reaches 9 at tau 3 (30 h); both at the rim
    assert n["reduced"]["onsets"]["C"]["t_h"] == pytest.approx(20.0)
    assert n["reduced"]["onsets"]["D"]["t_h"] == pytest.approx(30.0)
    assert n["reduced"]["onsets"]["D"]["place"] == "rim"
    assert n["reduced"]["onsets"]["D"]["margin"] == pytest.approx(-0.5) and not n["reduced"]["onsets"]["D"]["tie"]


def test_a_near_tie_of_centre_and_edge_is_flagged():
    n = numbers(_data(centre_fraction=0.97))
    assert n["C"]["onsets"]["C"]["margin"] == pytest.approx(-0.03) and n["C"]["onsets"]["C"]["tie"]


def test_a_shifted_edge_moves_the_crossing_and_a_weaker_stress_delays_the_onset():
    n = numbers(_data(edge_shift=0.5, hoop_scale=0.5))
    assert n["C"]["crossing_xi"] > n["reduced"]["crossing_xi"]            # the edge stays larger for longer
    assert n["C"]["differences"]["crossing_xi_rel"] > 0.1
    assert n["C"]["differences"]["onset_h"]["C"] == pytest.approx(20.0)  # 2 tau / 2 reaches 4 at tau 4
    n = numbers(_data(hoop_scale=0.1))                                    # 0.3 tau never reaches 9 by tau 6
    assert math.isnan(n["C"]["onsets"]["D"]["t_h"]) and n["C"]["onsets"]["D"]["place"] == "none"
