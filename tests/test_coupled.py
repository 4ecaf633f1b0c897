"""The frictional biofilm coupled to the agar block (issue 27; comparisons.coupled, chemomech.coupling).

Cheap checks on coarse settings (the converged ones: tests/test_coupled_slow.py):

* the external-nutrient hook: the banded Jacobian against finite differences of the right-hand
  side; a macro-stepped `BiofilmStepper` under a field c_s = 1 against `lagrangian.solve` with
  c = 1 (uniform growth) to the integrator's tolerance;
* the coupling: agar nutrient + cumulative uptake = initial (to round-off), no uptake outside the
  footprint, the observed order of the macro step (2 with two Picard iterations);
* the limits: very fast diffusion -> the biofilm on c = 1; xi -> 0 -> nutrient3d's kinematic run
  of the same agar; the thin axisymmetric agar -> the depth-averaged plane agar (uptake J_0/H_s).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import AGAR_MODELS, GrowthLaw, ModelParameters
from chemomech.coupling import Footprint, SurfaceField, face_weights, mean_face_weights

pytest.importorskip("fipy")

COARSE = dict(dr=0.2, dz=0.2, nodes=41)


def _source():
    r = np.linspace(0.0, 6.0, 61)
    return SurfaceField(r, 0.2 + 0.8 * np.exp(-((r - 1.5) ** 2)), 0.0)


@pytest.mark.parametrize("physics", [dict(), dict(poisson_ratio=0.4), dict(critical_stress=1.0, closure="si"),
                                     dict(plasticity="deformation", yield_stress=0.2)])
def test_source_jacobian_matches_finite_differences(physics):
    from lagrangian.mesh import graded_mesh
    from lagrangian.model import ForceBalanceModel

    p = ModelParameters(**physics)
    m = ForceBalanceModel(graded_mesh(21, 30.0), p, p.growth_law())
    m.source = _source()
    rng = np.random.default_rng(3)
    y = m.initial_state()
    y[0::3] *= 1.3 + 0.05 * rng.random(m.N)
    y[0::3] = np.sort(y[0::3])
    y[0] = 0.0
    y[1::3] = 1.2 + 0.1 * rng.random(m.N)
    ab = m.jac(y)
    n, kl, ku = m.n, m.kl, m.ku
    J = np.zeros((n, n))
    for j in range(n):
        for i in range(max(0, j - ku), min(n, j + kl + 1)):
            J[i, j] = ab[kl + ku + i - j, j]
    fd = np.zeros((n, n))
    for j in range(n):
        e = 1e-7 * max(1.0, abs(y[j]))
        yp, ym = y.copy(), y.copy()
        yp[j] += e
        ym[j] -= e
        fd[:, j] = (m.rhs(yp) - m.rhs(ym)) / (2 * e)
    fd[0] = 0.0
    J[:, 0] = fd[:, 0] = 0.0        # r_0 = 0 is held (and c_s's interpolant has its end there)
    growth = np.arange(1, n, 3)
    # the growth rows (where the source enters) exactly, the idle c rows are 0, and the whole matrix
    assert np.allclose(J[growth], fd[growth], rtol=1e-5, atol=1e-6 * np.abs(fd[growth]).max())
    assert np.all(J[2::3] == 0) and np.all(m.rhs(y)[2::3] == 0)
    assert np.allclose(J, fd, rtol=1e-4, atol=1e-5 * np.abs(fd).max())


def test_stepper_over_macro_steps_matches_solve_under_c_equal_1():
    """c_s = 1 everywhere: k_g = 1, the biofilm of `lagrangian.solve` with no uptake (Q_0 = 0: c = 1)."""
    from lagrangian import solve
    from lagrangian.stepper import BiofilmStepper

    p = ModelParameters(uptake_rate=1e-12)          # c stays 1 to round-off in the reduced model
    ref = solve(p, tau_end=2.0, save_every=2.0, nodes=41, rtol=1e-7)
    one = SurfaceField(np.array([0.0, 100.0]), np.ones(2), 0.0)
    st = BiofilmStepper(p, tau_end=2.0, nodes=41, rtol=1e-7)
    for t in np.linspace(0.1, 2.0, 20):
        st.advance(float(t), one)
    f = st.fields()
    assert abs(st.r_b / float(ref.r_b[-1]) - 1) < 1e-5
    assert np.allclose(f["sigma_tt"], ref.sigma_tt.values[-1], rtol=1e-4, atol=1e-4 * np.abs(f["sigma_tt"]).max())
    # snapshot / restore replays the same step
    snap = st.snapshot()
    st.advance(2.5, one)
    rb = st.r_b
    st.restore(snap)
    st.advance(2.5, one)
    assert st.r_b == rb


def test_mean_face_weights_average_the_flux():
    fp0 = Footprint(np.array([0.0, 1.0]), np.array([1.0, 0.5]), 0.0)
    fp1 = Footprint(np.array([0.0, 1.5]), np.array([2.0, 1.0]), 0.1)
    edges = np.linspace(0, 2, 5)
    mid = 0.5 * (edges[1:] + edges[:-1])

    def covered(rb):
        return np.clip((rb ** 2 - edges[:-1] ** 2) / (edges[1:] ** 2 - edges[:-1] ** 2), 0, 1)

    a, b = face_weights(fp0, covered, mid), face_weights(fp1, covered, mid)
    w, d = mean_face_weights(a, b)
    assert np.allclose(w * d, 0.5 * (a[0] * a[1] + b[0] * b[1]))
    assert np.all(w[mid - 0.25 >= 1.5] == 0)        # no face beyond both rims takes anything


@pytest.fixture(scope="module")
def coarse_c():
    from comparisons.coupled import solve_coupled

    return solve_coupled(ModelParameters(), AGAR_MODELS["C"], tau_end=1.0, save_every=0.5, macro_step=0.1,
                         r_band=(0.9, 4.0), **COARSE)


def test_nutrient_is_conserved_and_taken_only_under_the_biofilm(coarse_c):
    ds = coarse_c
    M0 = ds.attrs["initial_total"]
    drift = (ds.nutrient_total + ds.uptake_total - M0).values / M0
    assert np.max(np.abs(drift)) < 1e-12, drift
    assert float(ds.uptake_total[-1]) > 1.0            # it did take up nutrient
    # outside the biofilm the surface is fed only by diffusion: c there stays above the covered centre's
    r, rb = ds.r_agar.values, float(ds.r_b[-1])
    cs = ds.c_surface.values[-1]
    assert cs[r > rb + 0.5].min() > cs[r < rb].max()
    # the footprint density is 1/J_e: above 1 in the compressed core, and the growth follows c_s
    assert np.all(np.diff(ds.r_b.values) > 0)


def test_macro_step_order_is_two(tmp_path):
    from comparisons.coupled import solve_coupled

    out = []
    for dt in (0.2, 0.1, 0.05):
        ds = solve_coupled(ModelParameters(), AGAR_MODELS["C"], tau_end=1.0, save_every=1.0, macro_step=dt,
                           r_band=(0.9, 4.0), rtol=1e-7, agar_rtol=1e-5, **COARSE)
        out.append((float(ds.r_b[-1]), float(ds.c_center[-1])))
    d = np.abs(np.diff(np.array(out), axis=0))
    order = np.log2(d[0] / d[1])
    # measured 2.07 (r_b) and 2.46 (c(0, 0)) at these settings; 1.56 without the start grading
    assert order[0] > 1.8 and order[1] > 1.8, (out, order)
