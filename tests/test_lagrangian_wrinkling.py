"""The Lagrangian solver with both wrinkling closures: flat until onset, onset where the flat run first
reaches sigma_c, slower expansion after it, the invariants, the Jacobian, and the previous-step regime."""

import functools

import numpy as np
import pytest

from chemomech import CLOSURES, ModelParameters, ParameterError
from lagrangian import solve
from comparisons.analysis import pattern_extent, prestress, wrinkle_onset
from lagrangian.mesh import graded_mesh
from lagrangian.model import ForceBalanceModel

XI, SC = 4.0, 2.08  # the Fig. 4D scene (softer agar): onset near tau = 1
#: the flat and the wrinkled runs are compared bitwise before the onset, so they must share their numerics:
#: pinned here (the solver's own defaults differ by physics: lagrangian.defaults.resolve)
RUN = dict(tau_end=2.5, save_every=0.05, nodes=61, rtol=3e-5)


@pytest.fixture(scope="module")
def flat():
    return solve(ModelParameters(friction=XI), **RUN)


@pytest.fixture(scope="module", params=CLOSURES)
def wrinkled(request):
    return solve(ModelParameters(friction=XI, critical_stress=SC, closure=request.param), **RUN)


def test_identical_to_the_flat_run_until_the_first_onset(flat, wrinkled):
    k = wrinkle_onset(wrinkled)["index"]
    assert k > 5
    for name in ("r", "c", "growth_stretch", "sigma_tt", "sigma_rr", "v"):
        np.testing.assert_array_equal(wrinkled[name].values[:k], flat[name].values[:k], err_msg=name)
    assert not np.array_equal(wrinkled.r.values[k + 1], flat.r.values[k + 1])


def test_onset_where_and_when_the_flat_hoop_compression_first_reaches_sigma_c(flat, wrinkled):
    on = wrinkle_onset(wrinkled)
    reached = (-flat.sigma_tt.values >= SC).any(axis=1)
    k_flat = int(np.argmax(reached))
    assert abs(on["index"] - k_flat) <= 1                      # within one save interval
    j_flat = int(np.argmax(-flat.sigma_tt.values[k_flat]))
    _, stt0 = prestress(wrinkled)
    j_wr = int(np.argmax(-stt0[on["index"]]))
    assert abs(j_wr - j_flat) <= 1                             # within one node
    assert on["R0"][0] <= wrinkled.R0.values[j_flat] <= on["R0"][1]


def test_wrinkling_slows_the_expansion(flat, wrinkled):
    k = wrinkle_onset(wrinkled)["index"]
    rw, rf = wrinkled.r_b.values, flat.r_b.values
    assert np.all(rw[k + 1:] < rf[k + 1:])
    assert rw[-1] < 0.99 * rf[-1]


def test_relaxed_stresses_obey_the_closure_invariants(wrinkled):
    A, S = wrinkled.amplitude.values, wrinkled.shape.values
    stt, srr = wrinkled.sigma_tt.values, wrinkled.sigma_rr.values
    assert A.max() > 0 and A.min() >= 0 and S.max() > 0 and S.max() <= 1
    np.testing.assert_array_equal(stt[A > 0], -SC)
    np.testing.assert_array_equal(srr[S > 0], -SC)
    assert np.all(stt >= -SC) and np.all(srr >= -SC)
    k = int(np.searchsorted(wrinkled.tau.values, 1.5))  # the pattern is still inside the biofilm
    ext = pattern_extent(wrinkled)
    outer = ext["wrinkled_outer"][k]
    assert ext["zigzag_outer"][k] < outer < float(wrinkled.r_b[k])
    x = wrinkled.r.values[k]
    assert np.all(A[k][x < outer - 0.05] > 0) and np.all(A[k][x > outer + 0.05] == 0)
    zig = ext["zigzag_outer"][k]
    assert np.all(S[k][x < zig - 0.05] > 0) and np.all(S[k][x > zig + 0.05] == 0)


@functools.lru_cache(maxsize=None)
def _wrinkled_end_state(closure):
    """The state (r, lambda_g, c interleaved) at tau = 1.4 of a 15-node wrinkled run: wrinkled, zigzag
    and flat elements side by side (shared by the Jacobian tests; the run does not depend on the regime)."""
    p = ModelParameters(friction=XI, critical_stress=SC, closure=closure)
    ds = solve(p, tau_end=1.4, save_every=1.4, nodes=15, grading=20.0)
    return p, np.stack([ds[k].values[-1] for k in ("r", "growth_stretch", "c")], axis=1).ravel()


def _wrinkled_model(closure, regime):
    """`ForceBalanceModel` on that state, its regime flags set from it; returns (model, y)."""
    p, y = _wrinkled_end_state(closure)
    model = ForceBalanceModel(graded_mesh(15, 20.0), p, p.growth_law(), wrinkle_regime=regime)
    y = y.copy()
    model.update_regime(y)
    return model, y


@pytest.mark.parametrize("closure, regime", [("script", "current"), ("script", "previous"), ("si", "current")])
def test_jacobian_of_a_wrinkled_state_matches_finite_differences(closure, regime):
    model, y = _wrinkled_model(closure, regime)
    Frr, Ftt, lm = model.element_kinematics(y[0::3], y[1::3])
    phase = model.film.stress(Frr / lm, Ftt / lm).phase
    assert (phase == 1).any() and (phase == 2).any() and (phase == 0).any()
    ab = model.jac(y)
    J = np.zeros((model.n, model.n))
    for i in range(model.n):
        for j in range(max(0, i - model.kl), min(model.n, i + model.ku + 1)):
            J[i, j] = ab[model.kl + model.ku + i - j, j]
    keep = np.setdiff1d(np.arange(model.n), model.held)
    for j in keep:
        up, dn = y.copy(), y.copy()
        h = 1e-6 * max(1.0, abs(y[j]))
        up[j] += h
        dn[j] -= h
        col = (model.rhs(up) - model.rhs(dn)) / (2 * h)   # the state is away from the regime boundaries
        np.testing.assert_allclose(J[keep, j], col[keep], atol=1e-7 * np.abs(J).max(), err_msg=f"column {j}")


@pytest.mark.parametrize("closure, regime", [("script", "current"), ("script", "previous"), ("si", "current")])
def test_jacobian_evaluates_the_closure_once_and_its_stress_is_the_rhs_stress(closure, regime, monkeypatch):
    """One closure call per Jacobian (it was three), with S_rr, S_tt, q bitwise those of the right-hand side."""
    import chemomech.film as lm_mod   # the film law, which the model calls (chemomech.film.FilmLaw)

    model, y = _wrinkled_model(closure, regime)
    Frr, Ftt, lm = model.element_kinematics(y[0::3], y[1::3])
    calls = []
    real = lm_mod.wrinkle_closure
    monkeypatch.setattr(lm_mod, "wrinkle_closure", lambda *a, **k: calls.append(1) or real(*a, **k))
    model.jac(y)
    assert len(calls) == 1
    Srr, Stt, q, _ = model.stress_and_derivatives(Frr, Ftt, lm)
    for a, b in zip((Srr, Stt, q), model.element_stress(Frr, Ftt, lm)):
        np.testing.assert_array_equal(a, b)
    assert (model._closure(Frr, Ftt, lm)[3].phase > 0).any()    # a wrinkled state


def test_previous_step_regime_lags_by_one_step():
    """The script's lagged regime converges to the current-state one as dtau -> 0 (fixed steps).

    Each element enters its regime up to one step late, an O(dtau) change of the rate for
    O(dtau) time: measured ~dtau^1.9 here, so the lag is no worse than the integrator's error.
    """
    p = ModelParameters(friction=XI, critical_stress=SC, closure="script")
    diff = []
    for dt in (0.04, 0.02):
        run = dict(tau_end=1.6, save_every=0.8, nodes=31, fixed_step=dt, rtol=1e-6)
        cur, lag = solve(p, **run), solve(p, wrinkle_regime="previous", **run)
        diff.append(abs(float(lag.r_b[-1]) - float(cur.r_b[-1])))
    assert diff[1] > 0
    assert 2.5 < diff[0] / diff[1] < 5.0
    assert diff[1] < 1e-4 * float(cur.r_b[-1])


def test_previous_step_regime_needs_the_script_closure():
    with pytest.raises(ParameterError, match="wrinkle_regime"):
        solve(ModelParameters(critical_stress=SC, closure="si"), wrinkle_regime="previous", tau_end=0.1)
    with pytest.raises(ParameterError, match="wrinkle_regime"):
        solve(ModelParameters(critical_stress=SC), wrinkle_regime="lagged", tau_end=0.1)


# --- convergence of wrinkled runs (the closure switches on and off inside the run) ----------

def _wrinkled_ladder(closure, nodes, **kw):
    from comparisons.studies import wrinkled_point

    return [wrinkled_point(nodes=n, closure=closure, **kw) for n in nodes]


def _orders(runs, key):
    vals = np.array([r[key] for r in runs])
    d = np.abs(np.diff(vals))
    return np.log2(d[:-1] / d[1:])


@pytest.mark.slow  # 3.8 s (2-core VM, warm); the default suite keeps the wrinkled row's accuracy target
def test_wrinkled_space_convergence_orders():
    """Fig. 4C scene, script closure, nodes 51/101/201 at rtol 1e-7: r_b(6) and the stripe boundary
    (tau = 3) converge at order >= 1.4 (measured 1.61 and 2.07; 1.83 and 2.16 on 101/201/401), the
    zigzag boundary (tau = 6), whose margin has a kink, at least at order 0.8 (measured 1.54; 0.98
    on 101/201/401)."""
    # On the starting mesh (rezone=False): a rezone (tau ~ 4.9, lagrangian.remesh) lays out a different
    # mesh at each node count, and the differences between levels no longer measure an order (zigzag
    # boundary 4.1884, 4.1805, 4.1727 at 51/101/201: differences 0.0079, 0.0078); the rezoned runs'
    # convergence is `test_rezoned_wrinkled_boundaries_approach_the_converged_run`.
    runs = _wrinkled_ladder("script", (51, 101, 201), rtol=1e-7, rezone=False)
    assert _orders(runs, "r_b")[0] > 1.4
    assert _orders(runs, "stripe_outer_mid")[0] > 1.4
    assert _orders(runs, "zigzag_outer")[0] > 0.8


@pytest.mark.slow  # ~10 s (2-core VM): the 801-node reference
def test_rezoned_wrinkled_boundaries_approach_the_converged_run():
    """Fig. 4C scene, script closure, rezoned as the solver runs by default: the errors of r_b(6) and of the
    zigzag boundary (tau = 6) against 801 nodes, rtol 1e-8 shrink with every doubling of the nodes 51/101/201
    (rtol 1e-7), the zigzag boundary's to < 0.01 r_b at 201 (measured 0.0208, 0.0129, 0.0050 in units of
    R_b0, r_b 6.74; the starting mesh's 0.095, 0.035, 0.013)."""
    from comparisons.studies import wrinkled_point

    ref = wrinkled_point(nodes=801, closure="script", rtol=1e-8)
    runs = _wrinkled_ladder("script", (51, 101, 201), rtol=1e-7)
    for key in ("r_b", "zigzag_outer"):
        err = [abs(r[key] - ref[key]) for r in runs]
        assert err[0] > err[1] > err[2], (key, err)
    assert abs(runs[-1]["zigzag_outer"] - ref["zigzag_outer"]) < 0.01 * ref["r_b"]


@pytest.mark.slow  # 10 s: the fixed step 0.01 takes 600 steps
def test_wrinkled_time_convergence_with_fixed_steps():
    """Fixed steps 0.04 and 0.01 against the adaptive run (rtol 1e-8) at 101 nodes: the errors of
    r_b(6), the stripe boundary (tau 3) and the zigzag boundary (tau 6) all shrink at least 4-fold
    over the two halvings, i.e. at least first order (measured 17x, 5.6x, 12x; the boundaries move in
    steps as the closure switches node by node, so the order is not clean: docs/model.md section 9)."""
    from comparisons.studies import wrinkled_point

    # On the starting mesh: a rezone (here at tau ~ 4.9, lagrangian.remesh) happens after the step
    # that crosses its trigger, a different state in each run, so with it the errors of the three
    # runs stop shrinking with the step (measured 1.5e-4 -> 7.6e-5 in r_b); this test is the time
    # integrator's order, the rezoned runs' convergence in space is tests/test_lagrangian_long.py's.
    ref = wrinkled_point(nodes=101, rtol=1e-8, rezone=False)
    coarse, fine = (wrinkled_point(nodes=101, rtol=1e-6, fixed_step=h, rezone=False) for h in (0.04, 0.01))
    for key in ("r_b", "stripe_outer_mid", "zigzag_outer"):
        e_coarse, e_fine = abs(coarse[key] - ref[key]), abs(fine[key] - ref[key])
        assert e_fine < e_coarse / 4, (key, e_coarse, e_fine)
    assert abs(coarse["r_b"] / ref["r_b"] - 1) < 3e-5  # measured 1.5e-5


@pytest.mark.slow
def test_wrinkled_space_convergence_orders_fine_both_closures():
    """The same ladder one level finer (101/201/401), both closures: r_b and the stripe boundary at
    order >= 1.5 (script 1.83 / 2.16, SI 1.76 / 2.18), the zigzag boundary shrinking (script 0.98)."""
    for closure in ("script", "si"):
        runs = _wrinkled_ladder(closure, (101, 201, 401), rtol=1e-8, rezone=False)   # starting mesh: see above
        assert _orders(runs, "r_b")[0] > 1.5, closure
        assert _orders(runs, "stripe_outer_mid")[0] > 1.5, closure
        assert _orders(runs, "zigzag_outer")[0] > 0.8, closure


def test_wrinkle_regime_is_a_parameter_and_the_keyword_still_replaces_it():
    """`ModelParameters.wrinkle_regime` (validated there) runs bitwise as the solver's keyword did;
    the keyword, where given, replaces it, and the result records what ran."""
    p = ModelParameters(friction=XI, critical_stress=SC, closure="script")
    run = dict(tau_end=1.2, save_every=0.4, nodes=21)
    by_field = solve(p.replace(wrinkle_regime="previous"), **run)
    by_keyword = solve(p, wrinkle_regime="previous", **run)
    current = solve(p.replace(wrinkle_regime="previous"), wrinkle_regime="current", **run)
    np.testing.assert_array_equal(by_field.r.values, by_keyword.r.values)
    assert by_field.attrs["wrinkle_regime"] == by_keyword.attrs["wrinkle_regime"] == "previous"
    assert current.attrs["wrinkle_regime"] == "current"
    assert np.any(current.r.values != by_field.r.values)   # the lag changes the run (by a step's worth)
    np.testing.assert_array_equal(current.r.values, solve(p, **run).r.values)
    with pytest.raises(ParameterError, match="wrinkle_regime"):
        ModelParameters(critical_stress=SC, closure="si", wrinkle_regime="previous")
    with pytest.raises(ParameterError, match="wrinkle_regime"):
        ModelParameters(wrinkle_regime="lagged")
