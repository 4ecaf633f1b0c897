"""The Eulerian Cartesian grid: compiled explicit stepping and the film's physics.

* The compiled Euler loop (`eulerian.solver._integrate_explicit_cartesian`: numba rhs and update in
  one call) gives the same saved states, at the same saved times, as py-pde's fixed-step Euler with the
  numpy reference rhs at the same dt; a non-finite rate stops it before it is applied.
* Physics (`eulerian.cartesian.PHYSICS`): the numpy reference (`film_law_numpy`, chemomech's array
  laws in the principal frame) and the numba kernel (`chemomech.kernels.film_stress_2d_k`) give the
  same rate per physics; a single disc on the Cartesian grid matches the polar run at the same
  (dx, eps) per physics.

Every test here but the numpy-only ones uses the compiled Cartesian kernel, whose cold compilation
takes ~1 min (a few seconds warm): they are marked slow, as tests/test_eulerian.py marks its own.
"""

from __future__ import annotations

import numpy as np
import pytest

from chemomech import ConvergenceError, ModelParameters

XI20 = ModelParameters(friction=20.0)
#: a tiny grid: 24 x 24 cells on [-3, 3]^2, eps = 0.3 (1.2 dx); 40 steps of 5e-4
TINY = dict(tau_end=0.02, save_every=0.005, grid="cartesian", cells=24, domain=3.0, interface_width=0.3,
            method="explicit", dataset=False, check_domain=False)


def _fields(res):
    return {k: np.asarray(v[1]) for k, v in res.variables.items()}


@pytest.mark.slow  # compiling the Cartesian kernel (~1 min cold; 3.7 s warm, 2 s of it loading the cache)
def test_compiled_euler_equals_py_pde_euler():
    from eulerian import solve

    fast = solve(XI20, dt=5e-4, backend="numba", **TINY)
    ref = solve(XI20, dt=5e-4, backend="numpy", **TINY)
    assert fast.attrs["integrator"] == "compiled" and ref.attrs["integrator"] == "py-pde"
    np.testing.assert_array_equal(fast.coords["tau"], ref.coords["tau"])  # the same time line
    a, b = _fields(fast), _fields(ref)
    assert set(a) == set(b)
    for k in a:
        scale = max(np.nanmax(np.abs(b[k])), 1e-300)
        # the numba rhs and the numpy reference differ by rounding (1e-16 relative per call; 40 steps)
        assert np.nanmax(np.abs(a[k] - b[k])) <= 1e-12 * scale, k
    assert a["r_b"][-1] > a["r_b"][0]  # it did grow


@pytest.mark.slow  # compiled kernel (cold compile)
def test_compiled_euler_unstable_step_is_caught():
    from eulerian import solve

    # dt = 0.05 is ~400 x the stable explicit step at dx = 0.25 (dt* ~ 0.19 dx^2 at xi = 20)
    with pytest.raises(ConvergenceError):
        solve(XI20, dt=0.05, backend="numba", **dict(TINY, tau_end=0.5, save_every=0.25))


@pytest.mark.slow  # compiled kernel (cold compile)
def test_compiled_euler_stops_before_a_non_finite_rate():
    from eulerian.cartesian import cartesian_euler_steps
    from eulerian.model import pack_parameters

    n, L = 20, 3.0
    h = 2 * L / n
    x = -L + (np.arange(n) + 0.5) * h
    X, Y = np.meshgrid(x, x, indexing="ij")
    data = np.array([X, Y, np.zeros_like(X), np.ones_like(X), np.zeros_like(X)])
    p = pack_parameters(XI20, 0.3)
    work = np.empty_like(data)
    done, t = cartesian_euler_steps(data, 0.0, 5, 1e-4, h, h, -L, -L, p, work)
    assert done == 5 and t == pytest.approx(5e-4)
    data[3, 7, 7] = np.nan  # a non-finite nutrient: the rate there is non-finite
    before = data.copy()
    done, t = cartesian_euler_steps(data, t, 5, 1e-4, h, h, -L, -L, p, work)
    assert done == 0 and t == pytest.approx(5e-4)
    np.testing.assert_array_equal(np.nan_to_num(data), np.nan_to_num(before))  # not applied


# --- physics ----------------------------------------------------------------------------------------

#: one scene per physics; sigma_c = 0.5 at xi = 4 wrinkles the disc's rim early (tau < 0.3)
PHYSICS = {
    "compressible": ModelParameters(poisson_ratio=0.37),
    "deformation": ModelParameters(plasticity="deformation", yield_stress=0.2),
    "uniform": ModelParameters(uniform_growth=True),
    "script": ModelParameters(friction=4.0, critical_stress=0.5, closure="script"),
    "si": ModelParameters(friction=4.0, critical_stress=0.5, closure="si"),
}


def _disc_state(n=30, L=2.5):
    """A compressed disc, not radial (chi_y sheared), growth stretch and nutrient dip inside: on grid (n, L)."""
    from pde import CartesianGrid

    g = CartesianGrid([[-L, L], [-L, L]], [n, n])
    X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
    r = np.hypot(X, Y)
    b = np.where(r < 1.4, (1 - np.minimum(r / 1.4, 1) ** 2) ** 3, 0.0)
    return g, np.array([X * (1 - 0.15 * b), Y * (1 - 0.15 * b) * (1 + 0.2 * b * X**2), 0.4 * b, 1 - 0.5 * b, 0.1 * b])


def test_principal_frame_law_is_frame_indifferent():
    """The numpy reference of the 2D law: rotating the deformation by 90 degrees rotates T (and leaves
    phi, rho, gamma, q_w) to rounding, for every physics; wrinkling relaxes the stress somewhere."""
    from eulerian.cartesian import _cell_gradients, film_law_numpy, inocula_centres
    from eulerian.model import pack_parameters

    g, data = _disc_state()
    h = g.discretization[0]
    X, Y, lam = data[0], data[1], np.exp(data[2])
    A = _cell_gradients(X, Y, h, h)
    for name, prm in PHYSICS.items():
        p = pack_parameters(prm, 0.3)
        c = inocula_centres(p)
        phi, rho, gam, Txx, Txy, Tyy, qw = film_law_numpy(*A, X, Y, lam, 0.3, c, p)
        # the map rotated by 90 degrees: chi' = R chi(R^T x), A' = R A R^T with R = [[0, -1], [1, 0]]
        a11, a12, a21, a22 = A
        rot = film_law_numpy(a22, -a21, -a12, a11, -Y, X, lam, 0.3, c, p)
        for u, w in ((phi, rot[0]), (rho, rot[1]), (gam, rot[2]), (qw, rot[6]), (Txx, rot[5]), (Tyy, rot[3]),
                     (Txy, -rot[4])):
            # one law evaluated in two frames: rounding of the eigen-decomposition (1e-16 x the stresses ~ 10)
            assert np.max(np.abs(u - w)) < 1e-12 * max(1.0, np.max(np.abs(u))), name
        if name in ("script", "si"):
            assert np.max(qw) > 1.0, name  # the state wrinkles: the friction factor is on


@pytest.mark.slow  # compiled kernel (cold compile ~1 min; < 0.1 s warm)
@pytest.mark.parametrize("name", ["flat"] + list(PHYSICS))
def test_physics_numba_rhs_agrees_with_numpy(name):
    from eulerian.cartesian import cartesian_rate_numba, cartesian_rate_numpy
    from eulerian.model import pack_parameters

    g, data = _disc_state()
    prm = XI20 if name == "flat" else PHYSICS[name]
    p = pack_parameters(prm, 0.3)
    ref = cartesian_rate_numpy(data, g, p)
    h = g.discretization[0]
    fast = cartesian_rate_numba(data, h, h, -2.5, -2.5, p, np.empty_like(data))
    scale = np.abs(ref).reshape(5, -1).max(axis=1)[:, None, None]
    # the same discretisation in two codes: rounding (measured <= 8e-13)
    assert np.max(np.abs(fast - ref) / scale) < 1e-10
    if name != "flat":  # the physics does change the rate
        flat = cartesian_rate_numpy(data, g, pack_parameters(XI20 if name != "script" and name != "si" else
                                                             ModelParameters(friction=4.0), 0.3))
        assert np.max(np.abs(flat - ref) / scale) > 1e-3


@pytest.mark.slow  # compiled kernel; ~1-3 s per physics warm (explicit Euler, 32 x 32 cells, to tau = 0.5)
@pytest.mark.parametrize("name", list(PHYSICS))
def test_single_disc_matches_the_polar_grid(name):
    """One disc, the same (dx, eps) = (0.25, 0.3) on both grids (upwind transport on both): r_b at
    tau = 0.5 within 1 %, the Cartesian grid's agreement with the polar one (tests/test_eulerian_slow.py).
    Measured: -0.58 % compressible, -0.69 % deformation, -0.42 % uniform, -0.16 % script, -0.14 % si
    (the rays' r_b of the Cartesian grid reads 0.71 % short at tau = 0 on these cells). The growth
    r_b(tau) - r_b(0) is compared too, within 3 %: measured +0.6 %, -0.3 %, +1.1 %, +2.4 %, +2.5 %
    (the wrinkling scenes' margin is thin: the closure's kinks on a coarse grid)."""
    from eulerian import solve

    prm = PHYSICS[name]
    half, dx, eps, tau = 4.0, 0.25, 0.3, 0.5  # polar: >= 16 cells
    dt = 4e-4 if prm.friction > 5 else 2e-4  # explicit stability: dt* grows with xi (eulerian.solver)
    cart = solve(prm, tau_end=tau, save_every=0.25, grid="cartesian", cells=int(round(2 * half / dx)), domain=half,
                 transport="upwind",
                 interface_width=eps, method="explicit", dt=dt, check_domain=False, mass_tolerance=0.1)
    pol = solve(prm, tau_end=tau, save_every=0.25, grid="polar", cells=int(round(half / dx)), domain=half,
                interface_width=eps, transport="upwind", check_domain=False, mass_tolerance=0.2)
    rc, rp = cart["r_b"].values, pol["r_b"].values
    assert abs(rc[-1] / rp[-1] - 1) < 0.01
    assert abs((rc[-1] - rc[0]) / (rp[-1] - rp[0]) - 1) < 0.03
    if prm.wrinkling:
        assert np.nanmax(pol["amplitude"].values[-1]) > 0  # the scene does wrinkle by tau_end


@pytest.mark.slow  # compiled kernel (cold compile)
def test_scipy_rk23_agrees_with_compiled_euler():
    """The Cartesian default method ('runge-kutta', scipy's RK23 with the numba rhs) against explicit Euler
    at a step 25 x below RK23's mean step: both first/third order in time, so they agree to the Euler
    error, O(dt) ~ 1e-4 relative in r_b (measured 2.2e-5 on this grid: RK23 took 11 steps, 35 rhs calls)."""
    from eulerian import solve

    kw = dict(TINY, tau_end=0.2, save_every=0.1)
    rk = solve(XI20, **dict(kw, method="runge-kutta"))
    eu = solve(XI20, dt=2.5e-4, **kw)
    assert rk.attrs["integrator"] == "scipy-rk23"
    rb_rk, rb_eu = rk.variables["r_b"][1], eu.variables["r_b"][1]
    assert np.max(np.abs(rb_rk / rb_eu - 1)) < 1e-4
    assert rb_rk[-1] > rb_rk[0] + 0.02  # it grew
