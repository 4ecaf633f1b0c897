"""The Lagrangian flat model with force balance: convergence orders, invariants, limits, errors."""

import numpy as np
import pytest

from chemomech import ConvergenceError, ModelParameters, ParameterError
from lagrangian import solve
from lagrangian.integrator import TRBDF2
from lagrangian.kinematic import KinematicModel
from lagrangian.mesh import graded_mesh
from lagrangian.model import ForceBalanceModel


def _slope(h, err):
    return np.polyfit(np.log(h), np.log(err), 1)[0]


def _quantities(ds):
    return np.array([float(ds.r_b[-1]), float(ds.sigma_tt.isel(tau=-1, R0=-1))])


def test_space_convergence_order_is_two():
    """P1 with midpoint quadrature and lumped masses: design order 2 in the mesh size.

    Successive differences over three refinements (N - 1 = 25, 50, 100, 200 elements, the
    same geometric grading, i.e. one smooth mesh map), tau = 3, tight time tolerance.
    """
    q = np.array([_quantities(solve(ModelParameters(), nodes=n, rtol=1e-7, tau_end=3.0, save_every=3.0))
                  for n in (26, 51, 101, 201)])
    d = np.abs(np.diff(q, axis=0))
    h = 1.0 / np.array([25, 50, 100])
    for k, name in enumerate(("r_b", "sigma_tt(edge)")):
        p = _slope(h, d[:, k])
        assert abs(p - 2.0) < 0.3, (name, p, d[:, k])


def test_time_convergence_order_is_two():
    """TR-BDF2 is second order: fixed steps 0.05 ... 0.00625 to tau = 3 (rtol: Newton tolerance only)."""
    steps = (0.05, 0.025, 0.0125, 0.00625)
    runs = [solve(ModelParameters(), nodes=51, fixed_step=dt, tau_end=3.0, save_every=3.0, rtol=1e-7)
            for dt in steps]
    assert all(ds.attrs["stats_rejected"] == 0 for ds in runs)  # really constant steps
    d = np.abs(np.diff(np.array([_quantities(ds) for ds in runs]), axis=0))
    for k in range(2):
        assert abs(_slope(np.array(steps[:-1]), d[:, k]) - 2.0) < 0.3, d[:, k]


@pytest.fixture(scope="module")
def default_run():
    return solve(ModelParameters(), tau_end=5.0, save_every=0.05, nodes=201)


def test_free_edge_converges_to_zero():
    """S_rr(1) = 0 is natural (weak): S_rr extrapolated from the last two elements vanishes at order 2.

    Computed here from the saved r and lambda_g with `chemomech.piola_stress`
    (the solver's own rim recovery imposes the condition, so it is not used).
    """
    from chemomech import piola_stress

    vals = []
    for n in (51, 101, 201):
        ds = solve(ModelParameters(), nodes=n, tau_end=3.0, save_every=3.0, rtol=1e-6)
        R = ds.R0.values[-3:]
        r = ds.r.values[-1, -3:]
        lam = ds.growth_stretch.values[-1, -3:]
        mid = 0.5 * (R[1:] + R[:-1])
        Srr, Stt = piola_stress(np.diff(r) / np.diff(R), 0.5 * (r[1:] + r[:-1]) / mid, 0.5 * (lam[1:] + lam[:-1]))
        edge = Srr[1] + (1.0 - mid[1]) * (Srr[1] - Srr[0]) / (mid[1] - mid[0])
        vals.append(abs(edge) / abs(Stt[1]))
    assert vals[-1] < 1e-3
    assert _slope(1.0 / np.array([50, 100, 200]), vals) > 1.7
    assert float(ds.sigma_rr.isel(tau=-1, R0=-1)) == pytest.approx(0.0, abs=1e-9)


def test_anisotropy_non_negative(default_run):
    """|sigma_tt| >= |sigma_rr| (alpha >= 0) everywhere, for low, default and high friction."""
    for ds in (default_run, solve(ModelParameters(friction=4.0), tau_end=5.0, save_every=0.5),
               solve(ModelParameters(friction=100.0), tau_end=5.0, save_every=0.5)):
        a = ds.anisotropy.values[1:]
        assert a.min() > -1e-3 and a.max() <= 1.0 + 1e-9


def test_volume_bookkeeping(default_run):
    """Incompressible: biofilm volume int gamma r dr (current frame) = int lambda_g^2 R0 dR0 = integrated growth."""
    ds = default_run
    vol = np.trapezoid(ds.vertical_stretch.values * ds.r.values, ds.r.values, axis=1)
    law = ModelParameters().growth_law()
    R = ds.R0.values
    lam2 = ds.growth_stretch.values**2
    material = np.trapezoid(lam2 * R, R, axis=1)
    rate = np.trapezoid(law.areal_rate(ds.c.values) * lam2 * R, R, axis=1)
    tau = ds.tau.values
    grown = 0.5 + np.concatenate([[0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(tau))])
    np.testing.assert_allclose(vol, material, rtol=1.5e-3)  # trapezoid in r on the stretched rim (8e-4 at N = 201)
    np.testing.assert_allclose(material, grown, rtol=1e-3)  # trapezoid in time, dt = 0.05


def test_uniform_growth_without_friction_is_stress_free():
    """Uniform growth, xi -> 0: r -> R0 e^tau and the stress vanishes linearly in xi."""
    out = []
    for xi in (1e-2, 1e-3, 1e-4):
        ds = solve(ModelParameters(friction=xi, uniform_growth=True), nodes=41, tau_end=1.0, save_every=0.5,
                   rtol=1e-7)
        exact = ds.R0.values * np.exp(1.0)
        out.append((np.abs(ds.r.values[-1] - exact).max(), np.abs(ds.sigma_tt.values[-1]).max()))
    (e1, s1), (e2, s2), (e3, s3) = out
    assert e3 < 1e-4 and s3 < 1e-3
    for big, small in ((e1, e2), (s1, s2), (s2, s3)):
        assert 7 < big / small < 14  # lag and stress ~ xi (time error ~2e-5 floors e3)


def test_compressible_tends_to_incompressible():
    ref = float(solve(ModelParameters(), nodes=41, tau_end=2.0, save_every=2.0).r_b[-1])
    errs = [abs(float(solve(ModelParameters(poisson_ratio=nu), nodes=41, tau_end=2.0, save_every=2.0).r_b[-1]) - ref)
            for nu in (0.45, 0.49, 0.499)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 0.1 * errs[0]


def test_wrinkling_invariants():
    ds = solve(ModelParameters(critical_stress=2.0), tau_end=3.0, save_every=0.5, nodes=61)
    A = ds.amplitude.values
    stt = ds.sigma_tt.values
    assert A.max() > 0 and A.min() >= 0
    wr = A > 0
    np.testing.assert_allclose(stt[wr], -2.0, atol=1e-12)
    assert np.all(stt >= -2.0 - 1e-12)
    flat = solve(ModelParameters(), tau_end=3.0, save_every=3.0, nodes=61)
    assert float(ds.r_b[-1]) != pytest.approx(float(flat.r_b[-1]), rel=1e-3)


@pytest.mark.parametrize("params", [ModelParameters(), ModelParameters(poisson_ratio=0.4),
                                    ModelParameters(critical_stress=0.5)])
def test_jacobian_matches_finite_differences(params):
    mesh = graded_mesh(12, 5.0)
    model = ForceBalanceModel(mesh, params, params.growth_law())
    y = model.initial_state()
    R = mesh.nodes
    y[0::3] = R * (1.5 + 0.3 * R**2)
    y[1::3] = 1.4 + 0.3 * np.sin(7 * R)
    y[2::3] = 0.3 + 0.7 * R**2
    _compare_jacobian(model, y, rel=1e-4 if params.critical_stress == np.inf else 1e-3)


def test_kinematic_jacobian_c_block():
    p = ModelParameters()
    model = KinematicModel(graded_mesh(10, 3.0), p, p.growth_law())
    y = model.initial_state()
    y[1::2] = 0.2 + 0.8 * model.mesh.nodes**2
    J = _dense(model, y)
    _, v = model.position_velocity(*model.split(y))
    frozen = model.position_velocity
    model.position_velocity = lambda lam, c: (frozen(lam, c)[0], v)
    Jn = _fd(model, y)
    model.position_velocity = frozen
    # with v frozen, the c <- c and lambda <- (lambda, c) blocks are exact; the dense, weak
    # dependence of v on all inner c and lambda (area law) is left out of the banded Jacobian
    np.testing.assert_allclose(J[1::2, 1::2], Jn[1::2, 1::2], atol=1e-5 * np.abs(Jn).max())
    np.testing.assert_allclose(J[0::2], Jn[0::2], atol=1e-6)


def _dense(model, y):
    ab, kl, ku, n = model.jac(y), model.kl, model.ku, model.n
    J = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - kl), min(n, i + ku + 1)):
            J[i, j] = ab[kl + ku + i - j, j]
    return J


def _fd(model, y):
    f0 = model.rhs(y)
    Jn = np.zeros((model.n, model.n))
    for j in range(model.n):
        yy = y.copy()
        h = 1e-7 * max(1.0, abs(y[j]))
        yy[j] += h
        Jn[:, j] = (model.rhs(yy) - f0) / h
    return Jn


def _compare_jacobian(model, y, rel):
    J, Jn = _dense(model, y), _fd(model, y)
    keep = np.setdiff1d(np.arange(model.n), model.held)
    J, Jn = J[np.ix_(keep, keep)], Jn[np.ix_(keep, keep)]
    assert np.abs(J - Jn).max() <= rel * np.abs(Jn).max()


@pytest.mark.parametrize("kwargs", [dict(tau_end=0.0), dict(tau_end=-1.0), dict(tau_end=np.nan),
                                    dict(save_every=np.inf), dict(nodes=2), dict(nodes=10.5),
                                    dict(grading=0.5), dict(grading=np.nan), dict(rtol=0.0)])
def test_bad_input(kwargs):
    with pytest.raises(ParameterError):
        solve(ModelParameters(), **kwargs)


def test_bad_physics_input():
    with pytest.raises(ParameterError, match="friction"):
        ModelParameters(friction=-1.0)
    with pytest.raises(ParameterError, match="friction"):
        solve(ModelParameters(friction=0.0))  # xi = 0 needs the kinematic mode
    with pytest.raises(ParameterError, match="uptake_rate"):
        ModelParameters(uptake_rate=np.inf)


def test_integrator_gives_up_with_convergence_error():
    """y' = y^2, y(0) = 1 blows up at tau = 1: steps shrink to the floor, the error names tau ~ 1."""
    def jac(y):
        ab = np.zeros((1, 1))
        ab[0, 0] = 2 * y[0]
        return ab

    integ = TRBDF2(lambda y: y**2, jac, 0, 0, rtol=1e-6, atol=1e-6, hmin=1e-8)
    with pytest.raises(ConvergenceError) as exc:
        integ.integrate(np.array([1.0]), 0.0, 2.0)
    assert 0.99 < exc.value.tau <= 1.0
    assert "tau = " in str(exc.value)


def test_failed_run_leaves_no_file(tmp_path, monkeypatch):
    """A run that cannot converge (Newton allowed no iteration) exits 3 and writes nothing."""
    import lagrangian.solver as solver_mod
    from comparisons.cli import main

    class Failing(TRBDF2):
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            self.max_newton = 0

    monkeypatch.setattr(solver_mod, "TRBDF2", Failing)
    out = tmp_path / "x.nc"
    assert main(["run", "lagrangian", "--no-progress", "--tau-end", "0.5", "--out", str(out)]) == 3
    assert not out.exists() and not list(tmp_path.iterdir())


def test_cli_run_writes_schema(tmp_path):
    from comparisons.cli import main
    from chemomech.results import read_result

    out = tmp_path / "x.nc"
    assert main(["run", "lagrangian", "--no-progress", "--tau-end", "1", "--nodes", "41", "--out", str(out)]) == 0
    ds = read_result(out)
    for name in ("r", "v", "c", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt", "anisotropy", "r_b"):
        assert name in ds
    assert ds.attrs["solver"] == "lagrangian" and ds.attrs["nodes"] == 41 and ds.attrs["wall_time_s"] > 0


def test_default_resolution_meets_the_accuracy_bar():
    """Issue bar: default settings within 2e-3 (relative) of a much finer run in r_b(5) and sigma_tt(0, 5).

    The reference (801 nodes, rtol 2e-7) is itself within ~2e-5 of the benchmark's finest run
    (1601 nodes, rtol 1e-8; benchmarks/lagrangian_convergence.py).
    """
    ds = solve(ModelParameters())
    ref = solve(ModelParameters(), nodes=801, rtol=2e-7, save_every=5.0)
    for q in (lambda d: d.r_b[-1], lambda d: d.sigma_tt.isel(tau=-1, R0=0)):
        assert abs(float(q(ds)) / float(q(ref)) - 1) < 2e-3


@pytest.mark.parametrize("modname", ["lagrangian.mesh", "lagrangian.solver", "comparisons.analysis"])
def test_doctests(modname):
    import doctest
    import importlib

    failures, _ = doctest.testmod(importlib.import_module(modname))
    assert failures == 0


def test_rim_velocity_is_the_rim_speed():
    """The reported v(R0 = 1) equals dr_b/dtau (centred differences of the saved r_b) at two resolutions."""
    from chemomech import ModelParameters
    from lagrangian import solve

    for nodes in (101, 401):
        d = solve(ModelParameters(friction=4.0), tau_end=1.2, save_every=0.01, nodes=nodes, rtol=1e-6)
        rb, t = d["r_b"].values, d["tau"].values
        drb = (rb[2:] - rb[:-2]) / (t[2:] - t[:-2])
        v_rim = d["v"].values[1:-1, -1]
        # centred differences are O(dtau^2 r_b''') ~ 1e-4 accurate here
        assert np.max(np.abs(v_rim[10:] - drb[10:]) / drb[10:]) < 2e-3, nodes
