"""The frictional biofilm coupled to the agar block (issue 27; comparisons.coupled, chemomech.coupling).

Cheap checks on coarse settings (the converged ones: tests/test_coupled_slow.py):

* the external-nutrient hook: the banded Jacobian against finite differences of the right-hand
  side; a macro-stepped `BiofilmStepper` under a field c_s = 1 against `lagrangian.solve` with
  c = 1 (uniform growth) to the integrator's tolerance;
* the coupling: agar nutrient + cumulative uptake = initial (to round-off), no uptake outside the
  footprint, the observed order of the macro step (2 with two Picard iterations);
* the limits: very fast diffusion -> the biofilm on c = 1; xi -> 0 -> nutrient3d's kinematic run
  of the same agar; the thin axisymmetric agar -> the depth-averaged plane agar (uptake J_0/H_s); the
  plane agar with c = 1 held outside the biofilm -> the reduced model with Q_0 = J_0/H_s;
* ``biofilm run coupled`` refuses bad input (exit 2, the flag named).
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
    assert np.all(np.diff(ds.r_b.values) > 0)
    # the biofilm's c is the agar's surface field at the nodes' current positions
    for k in range(ds.tau.size):
        assert np.allclose(ds.c.values[k], np.interp(ds.r.values[k], r, ds.c_surface.values[k]), rtol=0, atol=1e-14)


def test_macro_step_order_is_two(tmp_path):
    from comparisons.coupled import solve_coupled

    out = []
    for dt in (0.2, 0.1, 0.05):
        ds = solve_coupled(ModelParameters(), AGAR_MODELS["C"], tau_end=1.0, save_every=1.0, macro_step=dt,
                           r_band=(0.9, 4.0), rtol=1e-7, agar_rtol=1e-5, **COARSE)
        out.append((float(ds.r_b[-1]), float(ds.c_center[-1])))
    d = np.abs(np.diff(np.array(out), axis=0))
    order = np.log2(d[0] / d[1])
    # measured 2.56 (r_b) and 2.30 (c(0, 0)) at these settings (r_b(1) = 1.405744, 1.403452, 1.403063); with a
    # footprint frozen at its mean over each step 2.07 and 2.46, and 1.56 in r_b without the start grading
    assert order[0] > 1.8 and order[1] > 1.8, (out, order)


# ------------------------------------------------------------------------------------------ the limits
def test_fast_diffusion_approaches_the_biofilm_on_c_equal_1():
    """D -> inf: the agar is uniform, c_s -> its mean, which the uptake lowers by O(uptake/agar) only.

    Reference: `lagrangian.solve` with no uptake (c = 1). Measured at tau 1 (coarse): r_b -5.8e-3 at
    D = 1e2, -1.2e-3 at 1e3, -6.8e-4 at 1e4; what is left at D -> inf is the agar's depletion (0.33 %
    at tau 1: k_g drops by at most 0.283 * 0.33 %, so r_b by at most ~9e-4).
    """
    from comparisons.coupled import solve_coupled
    from lagrangian import solve

    ref = solve(ModelParameters(uptake_rate=1e-12), tau_end=1.0, save_every=1.0, nodes=41)
    errs = []
    for D in (1e2, 1e4):
        ds = solve_coupled(ModelParameters(), AGAR_MODELS["C"].replace(diffusivity=D), tau_end=1.0, save_every=1.0,
                           macro_step=0.1, r_band=(0.9, 4.0), **COARSE)
        errs.append(abs(float(ds.r_b[-1]) / float(ref.r_b[-1]) - 1))
        depletion = 1 - float(ds.nutrient_total[-1]) / ds.attrs["initial_total"]
    # err = O(1/D) + the depleted mean's: k_g drops by at most max dk_g/dc (1 - c_mean) <= 0.283 * depletion
    # (normalised law, K = 0.5, k_r = 0.15, at c = 1), so r_b by at most 0.283 * depletion * tau
    assert errs[1] < 0.3 * depletion + errs[0] / 10, (errs, depletion)
    assert errs[1] < errs[0] / 2, errs
    cs = ds.c.values[-1]
    assert cs.max() - cs.min() < 1e-3 and abs(cs.mean() - (1 - depletion)) < 5e-3


def test_small_friction_approaches_the_kinematic_agar_run():
    """xi -> 0 with the areal growth law of the agar scenes: r_b -> nutrient3d's kinematic r_b.

    Not exactly: non-uniform growth is incompatible, so even at xi -> 0 the film keeps elastic strain
    (J_e = 1.04 at the centre at xi = 1e-2 and 1e-3, gamma = 0.96), and the agar under it sees
    1/J_e != 1. Measured at tau 1 (coarse): r_b -3.8 % at xi = 1, -0.49 % at 0.1, -0.048 % at 0.01,
    -2.5e-5 at 1e-3 (first order in xi); c(0, 0) +3.8 % at 0.01 and +3.9 % at 1e-3 (the density's 4 %).
    """
    import nutrient3d
    from comparisons.coupled import solve_coupled

    ag = AGAR_MODELS["C"]
    kw = dict(dr=0.2, dz=0.2, r_band=(0.9, 4.0))
    kin = nutrient3d.solve_axisymmetric(ag, tau_end=1.0, save_every=1.0, rtol=1e-4, **kw)
    rel = []
    for xi in (0.1, 0.01):
        ds = solve_coupled(ModelParameters(friction=xi), ag, tau_end=1.0, save_every=1.0, macro_step=0.05, nodes=41,
                           agar_rtol=1e-4, growth_law=GrowthLaw.areal(ag.half_rate), **kw)
        rel.append(abs(float(ds.r_b[-1]) / float(kin.r_b[-1]) - 1))
    assert rel[1] < 1e-3 and rel[1] < rel[0] / 5, rel
    gamma0 = float(ds.vertical_stretch[-1, 0])            # 1/J_e at the centre (incompressible)
    assert abs(gamma0 - 1) > 0.01                          # the residual strain the kinematic run lacks
    assert abs(float(ds.c_center[-1]) / float(kin.c_center[-1]) - 1) < 2 * abs(gamma0 - 1)


def test_thin_axisymmetric_agar_approaches_the_plane_agar():
    """H_s -> 0 at fixed J_0/H_s = 5.2 (model B's): the (r, z) agar -> the depth-averaged plane agar.

    Measured at tau 1 (coarse, dz = H_s/4, agar rtol 1e-5): r_b -6.6e-4 at H_s = 0.05 (model B), -4.1e-5 at
    0.0125: the O(H_s^2) of the depth average (the vertical drop J_0 H_s/(2D) = Q H_s^2/(2D) relative).
    """
    from comparisons.coupled import solve_coupled

    rel = []
    for H in (0.05, 0.0125):
        ag = AGAR_MODELS["B"].replace(depth=H, surface_uptake=5.2 * H)
        kw = dict(tau_end=1.0, save_every=1.0, macro_step=0.1, dr=0.1, nodes=41, r_band=(0.9, 3.0), agar_rtol=1e-5)
        a = solve_coupled(ModelParameters(), ag, dz=H / 4, **kw)
        p = solve_coupled(ModelParameters(), ag, geometry="plane", **kw)
        rel.append(abs(float(a.r_b[-1]) / float(p.r_b[-1]) - 1))
    assert rel[1] < rel[0] / 4, rel


# ------------------------------------------------------------------------------- the command line
BAD = [
    (["--model", "A"], "--model"), (["--friction", "0"], "--friction"), (["--friction", "nan"], "--friction"),
    (["--friction", "1e-6"], "--friction"), (["--critical-stress", "0"], "--critical-stress"),
    (["--closure", "si"], "--closure"), (["--compressible", "0.5"], "--compressible"),
    (["--plasticity", "von-mises", "--critical-stress", "2"], "--critical-stress"),
    (["--yield-stress", "0.2"], "--yield-stress"), (["--tau-end", "0"], "--tau-end"),
    (["--tau-end", "100"], "--tau-end"), (["--save-every", "0"], "--save-every"),
    (["--macro-step", "0"], "--macro-step"), (["--macro-step", "1.5"], "--macro-step"),
    (["--macro-step", "nan"], "--macro-step"), (["--iterations", "0"], "--iterations"),
    (["--iterations", "11"], "--iterations"), (["--radius", "1"], "--radius"), (["--depth", "0"], "--depth"),
    (["--uptake", "-1"], "--uptake"), (["--half-rate", "0"], "--half-rate"),
    (["--diffusivity", "0"], "--diffusivity"), (["--dr", "0.5"], "--dr"), (["--dz", "0"], "--dz"),
    (["--geometry", "plane", "--dz", "0.1"], "--dz"), (["--ratio", "3"], "--ratio"),
    (["--agar-rtol", "0.5"], "--agar-rtol"), (["--nodes", "2"], "--nodes"), (["--grading", "0.5"], "--grading"),
    (["--rtol", "1"], "--rtol"), (["--geometry", "box"], "--geometry"),
]


@pytest.mark.parametrize("argv, flag", BAD)
def test_run_coupled_refuses_bad_input(argv, flag, tmp_path, capsys):
    from comparisons.cli import main

    out = tmp_path / "x.nc"
    try:
        code = main(["run", "coupled", *argv, "--out", str(out), "--no-progress"])
    except SystemExit as exc:  # argparse's own errors (bad choice or type)
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and flag in err and "Traceback" not in err, err
    assert not out.exists()


@pytest.mark.parametrize("physics", [dict(poisson_ratio=0.4), dict(critical_stress=1.0, closure="script"),
                                     dict(critical_stress=1.0, closure="si"),
                                     dict(plasticity="deformation", yield_stress=0.2),
                                     dict(plasticity="von-mises", yield_stress=0.2)],
                         ids=["compressible", "script", "si", "deformation", "von-mises"])
def test_every_film_runs_coupled_and_conserves(physics):
    from comparisons.coupled import solve_coupled

    ds = solve_coupled(ModelParameters(**physics), AGAR_MODELS["C"], tau_end=0.6, save_every=0.3, macro_step=0.1,
                       r_band=(0.9, 3.0), **COARSE)
    M0 = ds.attrs["initial_total"]
    assert np.max(np.abs(ds.nutrient_total + ds.uptake_total - M0)) < 1e-12 * M0
    assert np.all(np.diff(ds.r_b.values) > 0) and np.all(np.isfinite(ds.sigma_tt.values))
    if "critical_stress" in physics:
        assert float(ds.amplitude.max()) > 0          # it wrinkled (sigma_c = 1 is reached by tau 0.6)


def test_coupled_run_is_cached(tmp_path):
    from comparisons.coupled import coupled_run

    kw = dict(tau_end=0.2, save_every=0.1, macro_step=0.1, r_band=(0.9, 2.0), **COARSE)
    a = coupled_run(tmp_path, "c", ModelParameters(), AGAR_MODELS["C"], **kw)
    b = coupled_run(tmp_path, "c", ModelParameters(), AGAR_MODELS["C"], **kw)
    assert len(list(tmp_path.glob("c-*.nc"))) == 1
    assert np.array_equal(a.r_b.values, b.r_b.values) and a.attrs["created"] == b.attrs["created"]


def test_plane_agar_with_a_reservoir_outside_is_the_reduced_model():
    """The plane agar (uptake J_0/H_s = 5.2, model B's) with c = 1 held outside the biofilm is the reduced
    model with Q_0 = J_0/H_s, the same D and K: the same biofilm (xi 20) must grow alike, to O(dr) (the
    held region starts at the first uncovered cell, within dr of r_b).

    Measured at tau 1: r_b -4.2 %, -2.4 %, -1.1 % at dr = 0.1, 0.05, 0.025 against `lagrangian.solve`'s
    r_b(1); c(0, 0) 0.00391, 0.00416, 0.00424 against 0.00428. Without the reservoir (the real plane
    agar, depleted outside) r_b(5) is 37 % short (docs/model.md section 14).
    """
    from comparisons.coupled import solve_coupled
    from lagrangian import solve

    B = AGAR_MODELS["B"]
    Q = B.surface_uptake / B.depth
    p = ModelParameters(half_rate=B.half_rate, uptake_rate=Q, rim_width=math.sqrt(B.diffusivity / Q))
    red = float(solve(p, tau_end=1.0, save_every=1.0).r_b[-1])
    rel = []
    for dr in (0.1, 0.05, 0.025):
        ds = solve_coupled(p, B, geometry="plane", reservoir=True, tau_end=1.0, save_every=1.0, dr=dr,
                           r_band=(0.9, 4.0))
        rel.append(abs(float(ds.r_b[-1]) / red - 1))
    assert rel[1] < 0.7 * rel[0] and rel[2] < 0.7 * rel[1] and rel[2] < 0.015, rel
