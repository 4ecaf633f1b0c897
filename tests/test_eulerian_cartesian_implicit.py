"""The Cartesian grid's implicit integrator (``integrator='sparse'``: BDF with a sparse Jacobian whose
Newton matrix's LU is kept across steps, `eulerian.sparse_bdf.ReusedLUBDF`).

* `ReusedLUBDF` is scipy's BDF with fewer factorisations: the same steps and state on a stiff
  reaction-diffusion problem, its LU-reuse hooks in use; the kept factor preconditions other Newton
  matrices (GMRES) and is replaced when it cannot (default suite, no compiled kernel).

* The Jacobian (`eulerian.cartesian.SparseJacobian`, grouped differences on the known stencil with
  the ghost flow's source rates frozen) equals the dense one-column-at-a-time difference quotient of
  the same frozen rate, and the dense quotient has nothing outside the stencil (`STENCIL`): the
  pattern is the rate's, not a guess that drops couplings.
* The colourings are valid: no two columns of one colour are read by one row.
* The integrator agrees with scipy's RK23 path on a small scene to the tolerance both run at, and
  with the Lagrangian solver's r_b to the Cartesian grid's own discretisation error.
* What it does not run is refused by name (the polar grid, explicit methods, the numpy backend, the
  physics with a memory).

The compiled kernel compiles cold in ~20-30 s (a few seconds warm from numba's cache), so the tests
that run it are marked slow, as tests/test_eulerian_cartesian.py marks its own.
"""

from __future__ import annotations

import numpy as np
import pytest

from chemomech import ModelParameters, ParameterError

XI20 = ModelParameters(friction=20.0)


def _disc_state(n=14, L=2.1):
    """A compressed, sheared disc with growth stretch and nutrient dip (tests/test_eulerian_cartesian.py's)."""
    h = 2 * L / n
    x = -L + (np.arange(n) + 0.5) * h
    X, Y = np.meshgrid(x, x, indexing="ij")
    r = np.hypot(X, Y)
    b = np.where(r < 1.4, (1 - np.minimum(r / 1.4, 1) ** 2) ** 3, 0.0)
    data = np.array([X * (1 - 0.15 * b), Y * (1 - 0.15 * b) * (1 + 0.2 * b * X**2), 0.4 * b, 1 - 0.5 * b, 0.1 * b])
    return data, h, -L


@pytest.mark.parametrize("transport", ["muscl", "upwind"])
def test_colouring_separates_the_columns_of_each_row(transport):
    """Every row's pattern entries lie in distinct colours (the grouped differences do not mix columns)."""
    from eulerian.cartesian import SparseJacobian

    jac = SparseJacobian(11, 9, transport)
    col_colour = np.empty(jac.pattern.shape[1], dtype=int)
    col_colour[:] = -1
    for g, (cs, _, _, _) in enumerate(jac.groups):
        col_colour[cs] = g
    pat = jac.pattern.tocsr()
    for r in range(pat.shape[0]):
        cols = pat.indices[pat.indptr[r]:pat.indptr[r + 1]]
        assert len(set(col_colour[cols])) == len(cols), r
    assert jac.colours == {"muscl": 3 * 13 + 5, "upwind": 3 * 9 + 5}[transport]


@pytest.mark.slow  # compiled kernel (cold compile)
@pytest.mark.parametrize("transport", ["muscl", "upwind"])
@pytest.mark.parametrize("inocula", [None, [(-1.05, 0.0), (1.05, 0.1)]])
def test_sparse_jacobian_is_the_dense_difference_quotient(transport, inocula):
    from eulerian.cartesian import SparseJacobian, cartesian_rate_frozen, no_memory, pack_inocula
    from eulerian.model import pack_parameters

    data, h, x0 = _disc_state()
    p = pack_parameters(XI20, 0.3, transport=transport)
    k = 1
    if inocula is not None:
        p, k = pack_inocula(p, inocula), len(inocula)
    shape, mem, work = data.shape, no_memory(), np.empty(data.shape)

    def rate(y, sources, frozen):
        return cartesian_rate_frozen(y.reshape(shape), h, h, x0, x0, p, work, mem, sources, frozen).ravel().copy()

    y = data.ravel().copy()
    sparse = SparseJacobian(shape[1], shape[2], transport, sources=k)(y, rate).toarray()
    sources = np.zeros(k)
    f0 = rate(y, sources, False)
    assert np.all(sources != 0.0)   # the state grows: each colony has a source
    dense = np.zeros((y.size, y.size))
    for j in range(y.size):
        yp = y.copy()
        yp[j] += 1.5e-8 * max(abs(y[j]), 1.0)
        dense[:, j] = (rate(yp, sources, True) - f0) / (yp[j] - y[j])
    scale = np.max(np.abs(dense))
    outside = np.abs(dense[sparse == 0.0])
    # nothing outside the stencil: exact zeros but for rounding of the rate (1e-16 x 1e2 / 1.5e-8)
    assert outside.max() <= 1e-6 * scale
    # the grouped columns give the dense quotient's values (the same differences, other rounding)
    assert np.max(np.abs(sparse - dense)) <= 1e-5 * scale
    assert np.count_nonzero(np.abs(dense) > 1e-3 * scale) > 10 * y.size // 5   # a coupled, non-trivial Jacobian


def test_sparse_integrator_refuses_what_it_does_not_run():
    from eulerian import solve

    kw = dict(tau_end=0.1, save_every=0.05, grid="cartesian", cells=16, domain=3.0, dataset=False,
              integrator="sparse")
    with pytest.raises(ParameterError, match="integrator"):
        solve(XI20, **dict(kw, grid="polar"))
    with pytest.raises(ParameterError, match="method"):
        solve(XI20, method="runge-kutta", **kw)
    with pytest.raises(ParameterError, match="backend"):
        solve(XI20, backend="numpy", **kw)
    vm = ModelParameters(friction=20.0, plasticity="von-mises", yield_stress=1.0)
    with pytest.raises(ParameterError, match="integrator"):
        solve(vm, **kw)
    script = ModelParameters(friction=20.0, critical_stress=1.0)
    with pytest.raises(ParameterError, match="integrator"):
        solve(script, wrinkle_regime="previous", **kw)


@pytest.mark.slow  # compiled kernel; ~10-20 s warm (two runs of 32 x 32 cells to tau = 0.6)
def test_sparse_bdf_agrees_with_rk23_and_the_lagrangian_radius():
    """BDF with the sparse Jacobian against scipy's RK23 path at the same grid, both at rtol 1e-6:
    r_b(tau) agrees to ~10 x rtol relative, far inside the grid's own error against the Lagrangian
    solver (~1e-2 at dx = eps = 0.2), which both reproduce to 3e-2 (the Cartesian target at this coarse grid)."""
    import lagrangian
    from eulerian import solve

    # the run guard's mass drift on these coarse cells (eps = dx = 0.2): -1.8 % at tau = 0.6 with the
    # divergence-free ghost flow, -2.06 % with the growing one (RK23; the ghost tail's density no longer
    # grows like e^(2 tau)), past the default 2 % guard: the guard is raised to 3 %; the assertions below
    # are the test
    kw = dict(tau_end=0.6, save_every=0.2, grid="cartesian", cells=32, domain=3.2, interface_width=0.2,
              dataset=False, rtol=1e-6, atol=1e-9, check_domain=False, mass_tolerance=0.03)
    rk = solve(XI20, **kw)
    bdf = solve(XI20, integrator="sparse", **kw)
    assert rk.attrs["integrator"] == "scipy-rk23" and bdf.attrs["integrator"] == "sparse"
    a, b = np.asarray(rk.variables["r_b"][1]), np.asarray(bdf.variables["r_b"][1])
    assert b[-1] > b[0] + 0.1   # it grew
    assert np.max(np.abs(a - b) / a) < 1e-4
    for k in ("c", "growth_stretch"):   # the nutrient and the growth stretch lambda_g = e^q (the result has no q)
        u, w = np.asarray(rk.variables[k][1]), np.asarray(bdf.variables[k][1])
        assert np.nanmax(np.abs(u - w)) < 1e-3 * np.nanmax(np.abs(u)), k
    ref = lagrangian.solve(XI20, tau_end=0.6, save_every=0.2, nodes=201, rtol=1e-7, dataset=False)
    r_lag = np.asarray(ref.variables["r_b"][1])
    assert np.max(np.abs(b[1:] - r_lag[1:]) / r_lag[1:]) < 3e-2


def _reaction_diffusion(n=40):
    """A stiff nonlinear test problem: y' = L y - y^3 on n x n cells of the unit square (L the 5-point
    Laplacian, Dirichlet 0), its sparse Jacobian, and a rough initial state."""
    from scipy import sparse

    d = sparse.diags([np.ones(n - 1), -2 * np.ones(n), np.ones(n - 1)], [-1, 0, 1]) * (n + 1) ** 2
    L = sparse.kronsum(d, d).tocsc()
    x = np.linspace(0, 1, n)
    X, Y = np.meshgrid(x, x)
    y0 = (np.sin(np.pi * X) * np.sin(np.pi * Y)).ravel() + 0.1 * np.random.default_rng(0).random(n * n)
    return (lambda t, y: L @ y - y ** 3), (lambda t, y: (L - sparse.diags(3 * y ** 2)).tocsc()), y0


@pytest.mark.parametrize("kind", ["lu", "ilu"])
def test_reused_lu_bdf_is_scipy_bdf_with_fewer_factorisations(kind):
    """`eulerian.sparse_bdf.ReusedLUBDF` against `scipy.integrate.BDF` on a stiff problem, both at rtol 1e-5:
    the same steps (its step and order control are BDF's; an inexact Newton solve to 1e-3 moves nothing
    the error test sees here: measured 164 steps both), the same state to 1e-4 of its scale (measured 5e-9),
    and far fewer LU factorisations (measured 35 -> 13): the hooks are in use. With an incomplete LU
    (``kind='ilu'``) every solve is GMRES: the same checks but the factorisation count."""
    from scipy.integrate import BDF

    from eulerian.sparse_bdf import ReusedLUBDF

    f, jac, y0 = _reaction_diffusion()
    runs = {}
    for cls in (BDF, ReusedLUBDF):
        s = cls(f, 0.0, y0, 0.3, rtol=1e-5, atol=1e-8, jac=jac, **({} if cls is BDF else {"kind": kind}))
        steps = 0
        while s.status == "running":
            s.step()
            steps += 1
        assert s.status == "finished"
        runs[cls.__name__] = (s, steps)
    (ref, n_ref), (new, n_new) = runs["BDF"], runs["ReusedLUBDF"]
    assert abs(n_new - n_ref) <= 0.05 * n_ref
    assert np.max(np.abs(new.y - ref.y)) < 1e-4 * np.max(np.abs(ref.y))
    c = new.factor.counts
    assert c["requests"] >= ref.nlu > 0          # BDF asked for as many Newton matrices
    assert c["factorisations"] > 0 and c["krylov"] > 0
    if kind == "lu":
        assert c["factorisations"] < 0.6 * ref.nlu


def test_kept_factor_solves_another_matrix_and_refactors_when_it_must():
    """A kept LU of I - c J preconditions I - c' J (GMRES to the asked tolerance); a matrix it cannot
    precondition within `max_krylov` iterations is factored itself and solved directly."""
    from scipy import sparse

    from eulerian.sparse_bdf import KeptFactor

    _, jac, y0 = _reaction_diffusion(30)
    J = jac(0.0, y0)
    eye = sparse.identity(J.shape[0], format="csc")
    b = np.random.default_rng(1).random(J.shape[0])
    k = KeptFactor(max_krylov=12, krylov_rtol=1e-6)
    A0 = k.lu(eye - 1e-3 * J)
    x0 = k.solve_lu(A0, b)
    assert np.linalg.norm(A0 @ x0 - b) < 1e-10 * np.linalg.norm(b) and k.counts["direct"] == 1
    A1 = k.lu(eye - 1.5e-3 * J)                      # a step 1.5 x longer: the same LU, GMRES
    x1 = k.solve_lu(A1, b)
    assert k.counts["factorisations"] == 1 and k.counts["krylov"] > 0
    assert np.linalg.norm(A1 @ x1 - b) < 1e-6 * np.linalg.norm(b) * 1.01
    A2 = k.lu(eye - 1.0 * J)                          # 1000 x longer: not preconditioned in 12 iterations
    x2 = k.solve_lu(A2, b)
    assert k.counts["factorisations"] == 2
    assert np.linalg.norm(A2 @ x2 - b) < 1e-10 * np.linalg.norm(b)
