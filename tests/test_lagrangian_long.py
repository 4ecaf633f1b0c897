"""The Lagrangian solver past tau ~ 7: rezoning, its convergence, and the growth guards (issue 29 item 1).

On a fixed material mesh the rim element, whose outer node sees c = 1 for ever (lambda_g = e^tau),
outgrew the mesh: at 101 nodes r_b doubled every tau after tau ~ 7 (216 at tau = 12; 131 at 401
nodes, 85 at 1601: no convergence) and the run exited 0. `lagrangian.remesh` rezones the mesh; the
guards of `lagrangian.solver` stop a run whose growth its law or its mesh cannot produce.
"""

import numpy as np
import pytest

import lagrangian
import lagrangian.solver as lsolver
from chemomech import ConvergenceError, ModelParameters
from lagrangian.mesh import graded_mesh, mesh_from_sizes
from lagrangian.model import ForceBalanceModel
from lagrangian.remesh import coarsening, distance_from_rim, layout, remap


def _rb(n, tau_end, **kw):
    ds = lagrangian.solve(ModelParameters(**kw), tau_end=tau_end, save_every=1.0, nodes=n)
    return ds


def test_long_scene_converges_coarse():
    """tau 0 -> 12 at 101 and 201 nodes: r_b agrees to 1 % (fixed mesh: 216 against 131 at 401 nodes)."""
    a, b = _rb(101, 12.0), _rb(201, 12.0)
    assert a.attrs["stats_rezones"] >= 2 and b.attrs["stats_rezones"] >= 2
    ra, rb_ = a.r_b.values, b.r_b.values
    assert np.all(np.diff(ra) > 0)
    np.testing.assert_allclose(ra, rb_, rtol=1e-2)
    # the default scene's span (tau <= 5) is the fixed-mesh run: the first rezone comes after it
    assert a.attrs["rezoned_at"][0] >= 5.0 - 1e-9
    # the nodes are other material points after a rezone, and the result says which
    R = a.material_radius.values
    assert np.all(np.diff(R, axis=1) > 0) and np.all(R[:, -1] == 1.0)
    np.testing.assert_array_equal(R[0], a.R0.values)


def test_fixed_material_mesh_is_stopped_by_the_resolution_guard(monkeypatch):
    """With rezoning switched off, the old failure is no longer silent: it stops, saying where and why."""
    monkeypatch.setattr(lsolver, "COARSENING", np.inf)
    monkeypatch.setattr(lsolver, "LOG_JUMP", np.inf)
    with pytest.raises(ConvergenceError, match="no longer resolves the growth") as err:
        _rb(101, 12.0)
    assert 6.0 < err.value.tau < 10.0


def test_growth_beyond_the_law_is_stopped(monkeypatch):
    """A right-hand side that grows lambda_g twice as fast as k_g(c) allows is stopped (exit 3)."""
    rhs = ForceBalanceModel.rhs

    def fast(self, y):
        f = rhs(self, y)
        f[1::3] *= 2.0
        return f

    monkeypatch.setattr(ForceBalanceModel, "rhs", fast)
    with pytest.raises(ConvergenceError, match="growth beyond what the growth law allows"):
        lagrangian.solve(ModelParameters(), tau_end=1.0, save_every=0.5, nodes=21)


def test_growth_guard_exits_3_on_the_command_line(monkeypatch, tmp_path, capsys):
    from comparisons import cli

    rhs = ForceBalanceModel.rhs
    monkeypatch.setattr(ForceBalanceModel, "rhs", lambda self, y: rhs(self, y) * np.where(
        np.arange(y.size) % 3 == 1, 2.0, 1.0))
    code = cli.main(["run", "lagrangian", "--tau-end", "1", "--nodes", "21", "--no-progress",
                     "--out", str(tmp_path / "x.nc")])
    assert code == 3
    assert "growth beyond" in capsys.readouterr().err
    assert not (tmp_path / "x.nc").exists()


def test_remap_keeps_the_finite_element_fields():
    """New nodes at the target positions; the P1 fields there are those of the old mesh (np.interp)."""
    m = graded_mesh(9, 4.0)
    R = m.nodes
    r = R * (1 + R**4)
    lam = 1 + R**2
    new, r_new, f, s = remap(m, r, {"lam": lam}, np.linspace(0, 1, 9))
    np.testing.assert_allclose(r_new, np.linspace(0, 1, 9) * r[-1])
    np.testing.assert_allclose(new.h.sum(), 1.0, rtol=1e-14)
    np.testing.assert_allclose(s, 1 - new.nodes, atol=1e-15)
    np.testing.assert_allclose(np.interp(new.nodes, R, r), r_new, rtol=1e-13)   # the P1 map puts them there
    np.testing.assert_allclose(f["lam"], np.interp(new.nodes, R, lam), rtol=1e-13)


def test_tiny_rim_elements_keep_their_size():
    """Elements far below the rounding of R0 near 1 (the rezoned rim late in a run) are carried exactly."""
    h = np.array([0.5, 0.5 - 3e-15, 2e-15, 1e-15])
    m = mesh_from_sizes(h)
    np.testing.assert_array_equal(m.h, h)
    np.testing.assert_allclose(distance_from_rim(m)[-3:], [3e-15, 1e-15, 0.0], rtol=1e-12)


def test_layout_restores_the_rim_and_keeps_the_interior():
    start = graded_mesh(41, 300.0).nodes
    r = start * 5.0
    r[-1] = r[-2] + 100 * (r[-1] - r[-2])            # a rim element 100 times its start size
    assert coarsening(r, start) > 90.0                # relative to the new r_b
    rho = layout(r, start)
    assert coarsening(rho * r[-1], start) < 100.0 / 3      # the rim refined (the same number of nodes)
    ratio = np.diff(rho * r[-1])[:20] / np.diff(r)[:20]     # the interior's spacing kept, give or take
    assert np.all((0.8 < ratio) & (ratio < 1.25))           # the nodes the rim took from it


@pytest.mark.slow
def test_long_scene_converges():
    """tau 0 -> 20 at 201, 401 and 801 nodes: r_b converges with refinement.

    Measured (2-core VM, 22 Dec): r_b(8, 10, 12, 20) = 12.720, 21.184, 38.969, 530.72 at 801 nodes;
    401 within 1.4e-3 of it, 201 within 4e-3 (101 nodes: 6e-3 at tau 12, 2.3e-2 at 20).
    """
    runs = {n: _rb(n, 20.0) for n in (201, 401, 801)}
    r = {n: ds.r_b.sel(tau=[8.0, 10.0, 12.0, 20.0]).values for n, ds in runs.items()}
    e1 = np.abs(r[201] / r[801] - 1)
    e2 = np.abs(r[401] / r[801] - 1)
    assert np.all(e2 < 2e-3)
    assert np.all(e2[2:] < e1[2:])       # refinement closes in on it where the rezones matter


@pytest.mark.parametrize("kw, name", [(dict(atol=-1), "atol"), (dict(atol=1e6), "atol"), (dict(atol="x"), "atol"),
                                      (dict(grading="x"), "grading"), (dict(fixed_step="0.1"), "fixed_step"),
                                      (dict(kinematic="no"), "kinematic")])
def test_solve_refuses_nonsense_settings(kw, name):
    """Issue 29 item 7, the Lagrangian side: each refused with its name (atol=-1 and 1e6 ran before;
    the strings ended in raw TypeErrors or, for kinematic='no', switched the kinematic mode on)."""
    from chemomech import ParameterError

    with pytest.raises(ParameterError, match=f"'{name}'"):
        lagrangian.solve(ModelParameters(), tau_end=0.2, **kw)


def test_prestress_of_a_rezoned_run_reads_the_material_radius():
    """comparisons.analysis recovers F_e,tt = r/(R0 lambda_g) with the nodes' own R0 after a rezone:
    in a flat run the recovered pre-stress is the solver's own sigma_tt (the starting mesh's R0
    coordinate would put it off by far more)."""
    from comparisons.analysis import material_radius, prestress

    ds = _rb(101, 8.0)
    assert ds.attrs["stats_rezones"] >= 1
    assert not np.allclose(material_radius(ds)[-1], ds.R0.values)   # the coordinate is the starting mesh's
    _, s0tt = prestress(ds)
    stt = ds.sigma_tt.values
    np.testing.assert_allclose(s0tt[:, 1:], stt[:, 1:], rtol=1e-9, atol=1e-9 * np.abs(stt).max())
