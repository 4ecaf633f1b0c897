"""Stability over the paper's parameter range, and the longer checks (marked slow)."""

import numpy as np
import pytest

from chemomech import ModelParameters
from lagrangian import solve


@pytest.mark.parametrize("params", [ModelParameters(friction=2.0), ModelParameters(friction=200.0),
                                    ModelParameters(friction=0.5), ModelParameters(friction=1000.0),
                                    ModelParameters(poisson_ratio=0.3), ModelParameters(critical_stress=1.0),
                                    ModelParameters(uniform_growth=True)])
def test_default_scene_is_stable_across_parameters(params):
    """xi = 0.5..1000 (beyond the paper's 2..200), compressible, wrinkling, uniform growth: tau 0 -> 5."""
    ds = solve(params, tau_end=5.0, save_every=0.5)
    assert np.all(np.diff(ds.r_b.values) > 0)
    assert np.all(np.diff(ds.r.values[-1]) > 0)  # no inverted element
    if not params.wrinkling:
        assert ds.anisotropy.values.min() > -1e-3


@pytest.mark.slow
def test_default_accuracy_against_the_benchmark_finest_run():
    ds = solve(ModelParameters())
    ref = solve(ModelParameters(), nodes=1601, rtol=1e-8, save_every=5.0)
    for q in (lambda d: d.r_b[-1], lambda d: d.sigma_tt.isel(tau=-1, R0=0)):
        assert abs(float(q(ds)) / float(q(ref)) - 1) < 2e-3


@pytest.mark.slow
def test_stage1_tail_resolution_for_the_threshold():
    """u(1/2) above 1e-8 agrees within 5 % between 101 and 201 nodes (the s7 / T_1 threshold choice)."""
    from comparisons.analysis import stage1_duration

    T = [stage1_duration(solve(ModelParameters(uniform_growth=True, friction=20.0), tau_end=0.1,
                               save_every=0.0005, nodes=n, grading=10, rtol=1e-7), 1e-8) for n in (101, 201)]
    assert abs(T[0] / T[1] - 1) < 0.05
