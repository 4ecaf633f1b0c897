"""The Eulerian Cartesian grid: compiled explicit stepping and the film's physics.

* The compiled Euler loop (`eulerian.solver._integrate_explicit_cartesian`: numba rhs and update in
  one call) gives the same saved states, at the same saved times, as py-pde's fixed-step Euler with the
  numpy reference rhs at the same dt; a non-finite rate stops it before it is applied.
* Physics (`eulerian.cartesian.PHYSICS`): the numpy reference (`film_law_numpy`, chemomech's array
  laws in the principal frame) and the numba kernel (`chemomech.kernels.film_stress_2d_k`) give the
  same rate per physics; a single disc on the Cartesian grid matches the polar run at the same
  (dx, eps) per physics.
* History carried with the material (von Mises, previous-step regime): the numpy refresh moves the
  history with the reference map (second order in the displacement) and the rate reads the frozen
  flags; compiled and numpy refresh and rate agree; a single disc matches the polar grid; RK23
  agrees with the compiled Euler loop.
* The Cartesian grid against the polar grid without the compiled kernel: the numpy rate of a stressed
  disc converges to the polar grid's at second order (default suite).

Every test here but the numpy-only ones uses the compiled Cartesian kernel, whose cold compilation
takes ~1 min (a few seconds warm): they are marked slow, as tests/test_eulerian.py marks its own.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from chemomech import ConvergenceError, ModelParameters

sys.path.insert(0, str(Path(__file__).parent))
from disc_states import disc_profiles  # noqa: E402

XI20 = ModelParameters(friction=20.0)
#: a tiny grid: 24 x 24 cells on [-3, 3]^2, eps = 0.3 (1.2 dx); 40 steps of 5e-4
TINY = dict(tau_end=0.02, save_every=0.005, grid="cartesian", cells=24, domain=3.0, interface_width=0.3,
            method="explicit", dataset=False, check_domain=False)


def _fields(res):
    return {k: np.asarray(v[1]) for k, v in res.variables.items()}


@pytest.mark.slow  # compiling the Cartesian kernel (~20-30 s cold; 3.7 s warm, 2 s of it loading the cache)
@pytest.mark.parametrize("transport", ["upwind", "muscl"])
def test_compiled_euler_equals_py_pde_euler(transport):
    from eulerian import solve

    fast = solve(XI20, dt=5e-4, backend="numba", transport=transport, **TINY)
    ref = solve(XI20, dt=5e-4, backend="numpy", transport=transport, **TINY)
    assert fast.attrs["transport"] == transport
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


@pytest.mark.slow  # compiled kernel (cold compile ~20-30 s; < 0.1 s warm)
@pytest.mark.parametrize("transport", ["muscl", "upwind"])
@pytest.mark.parametrize("name", ["flat"] + list(PHYSICS))
def test_physics_numba_rhs_agrees_with_numpy(name, transport):
    from eulerian.cartesian import cartesian_rate_numba, cartesian_rate_numpy
    from eulerian.model import pack_parameters

    g, data = _disc_state()
    prm = XI20 if name == "flat" else PHYSICS[name]
    p = pack_parameters(prm, 0.3, transport=transport)
    ref = cartesian_rate_numpy(data, g, p)
    h = g.discretization[0]
    fast = cartesian_rate_numba(data, h, h, -2.5, -2.5, p, np.empty_like(data))
    scale = np.abs(ref).reshape(5, -1).max(axis=1)[:, None, None]
    # the same discretisation in two codes: rounding (measured <= 8e-13)
    assert np.max(np.abs(fast - ref) / scale) < 1e-10
    if name != "flat":  # the physics does change the rate
        flat = cartesian_rate_numpy(data, g, pack_parameters(XI20 if name != "script" and name != "si" else
                                                             ModelParameters(friction=4.0), 0.3,
                                                             transport=transport))
        assert np.max(np.abs(flat - ref) / scale) > 1e-3
    other = cartesian_rate_numpy(data, g, pack_parameters(prm, 0.3, transport="upwind" if transport == "muscl"
                                                          else "muscl"))
    assert np.max(np.abs(other[:3] - ref[:3]) / scale[:3]) > 1e-4  # the transport does change the rate


@pytest.mark.slow  # compiled kernel; ~1-3 s per physics warm (explicit Euler, 32 x 32 cells, to tau = 0.5)
@pytest.mark.parametrize("name", list(PHYSICS))
def test_single_disc_matches_the_polar_grid(name):
    """One disc, the same (dx, eps) = (0.2, 0.3) on both grids (upwind transport on both): r_b at
    tau = 0.5 within 1 %, the Cartesian grid's agreement with the polar one (tests/test_eulerian_slow.py).
    The growth r_b(tau) - r_b(0) is compared too, within 3 %. Measured (end, growth): script -0.10 %,
    +0.73 %; si -0.09 %, +0.79 %; uniform -0.27 %, -0.20 %; compressible -0.31 %, -0.60 %. At dx = 0.25
    (until the ghost flow grew with its material) the rays' r_b of the Cartesian grid read 0.71 % short
    at tau = 0 (0.28 % at dx = 0.2), and the growth then carried that reading: +3.0 % (script), +3.1 % (si)
    with the growing ghost flow, whose end r_b is closer (-0.05 % against -0.16 % before)."""
    from eulerian import solve

    prm = PHYSICS[name]
    half, dx, eps, tau = 4.0, 0.2, 0.3, 0.5  # polar: >= 16 cells
    # explicit stability: dt* grows with xi (eulerian.solver) and shrinks as dx^2
    dt = (4e-4 if prm.friction > 5 else 2e-4) * (dx / 0.25) ** 2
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


# --- transport (MUSCL) ------------------------------------------------------------------------------

def test_ghost_pad_loops_equal_numpy():
    """The loop form of the ghost pad (compiled inside the kernel; called here as Python) is the numpy
    pad bit for bit, per boundary rule and depth (the kernel's own agreement is the rate test's)."""
    from eulerian.cartesian import _pad, _pad_nb

    a = np.random.default_rng(1).random((7, 9))
    for mode in (0, 1, 2):
        for k in (1, 2):
            g, h = _pad(a, mode, k), _pad_nb(a, mode, k)
            inner = (slice(k, -k), slice(None)), (slice(None), slice(k, -k))  # the corners are never read
            for s in inner:
                assert np.array_equal(g[s], h[s]), (mode, k)


def test_muscl_axis_is_second_order_and_upwind_at_zero_slope():
    """`muscl_axis0` against the exact v du/dx for a smooth monotone u (no extremum, so the van Albada
    limiter is smooth there): the error falls ~4x per halving (second order; measured ratios 3.77, 3.89);
    the upwind difference at a kink where the limiter sets the slope to zero."""
    from eulerian.cartesian import _pad, muscl_axis0

    errs = []
    for n in (16, 32, 64):
        h = 2.0 / n
        x = -1.0 + (np.arange(n) + 0.5) * h
        X, Y = np.meshgrid(x, x, indexing="ij")
        u = np.exp(0.7 * X) + 0.3 * X + 0.1 * Y
        exact = 0.7 * np.exp(0.7 * X) + 0.3
        v = np.where(Y > 0, 1.0, -1.0)  # both upwind sides
        got = muscl_axis0(_pad(u, 0, 2), v, h)
        inner = slice(2, -2)  # the linear ghosts are first order at the boundary
        errs.append(np.max(np.abs(got - v * exact)[inner]))
    assert errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5, errs
    # |x| on cells: a kink, differences of opposite sign at the centre cells -> zero slope there
    x = (np.arange(8) - 3.5)
    u = np.abs(x)[:, None] * np.ones((8, 3))
    got = muscl_axis0(_pad(u, 0, 2), np.ones((8, 3)), 1.0)
    assert got[4, 0] == u[4, 0] - u[3, 0] == 0.0  # both slopes zero at cell 4: the upwind difference


def _numpy_euler(transport, steps=100, dt=0.005, n=20, L=3.0, eps=0.3):
    """Explicit Euler with the numpy reference rate from the initial disc: eps = dx = 0.3 (the sharpest
    interface the grid carries), to tau = steps dt = 0.5 (dt = 0.3 x the stable step ~0.19 dx^2)."""
    from pde import CartesianGrid

    from eulerian.cartesian import cartesian_rate_numpy
    from eulerian.model import pack_parameters

    g = CartesianGrid([[-L, L], [-L, L]], [n, n])
    X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
    p = pack_parameters(XI20, eps, transport=transport)
    d = np.array([X, Y, np.zeros_like(X), np.ones_like(X), np.zeros_like(X)])
    for _ in range(steps):
        d = d + dt * cartesian_rate_numpy(d, g, p)
    return d


def test_muscl_adds_no_oscillation_at_the_interface():
    """MUSCL (limited) against upwind (monotone) across the diffuse rim, eps = dx, tau = 0.5 (~0.3 s each):
    on the four half-axes from the centre |chi| stays monotone (total variation equal to its monotone
    value, to rounding), so phi = phi(|chi|, grad chi) has no new extremum from chi's profile, and
    q = ln lambda_g has no local extremum on the half-axes, as with upwind; q stays below its bound
    tau k_g(c = 1) (advection adds nothing, the source is at most k_g(1); measured 0.49998 of 0.5). The
    two schemes do differ (measured 5e-3 in chi)."""
    runs = {tr: _numpy_euler(tr) for tr in ("muscl", "upwind")}
    kmax = XI20.growth_law().rate(1.0)
    for tr, d in runs.items():
        R = np.hypot(d[0], d[1])
        n = R.shape[0]
        h = n // 2
        for ray in (R[h:, h], R[h - 1::-1, h], R[h, h:], R[h, h - 1::-1]):
            tv_excess = np.sum(np.abs(np.diff(ray))) - abs(ray[-1] - ray[0])
            assert tv_excess < 1e-12, tr  # monotone: rounding only
        for ray in (d[2][h:, h], d[2][h, h:]):
            df = np.diff(ray)
            assert np.sum(df[:-1] * df[1:] < 0) == 0, tr  # no new local extremum of q
        assert d[2].max() <= 0.5 * kmax * (1 + 1e-12), tr
    assert np.max(np.abs(runs["muscl"][0] - runs["upwind"][0])) > 1e-3


def _coarsen2(u, k):
    """Cell averages over k x k blocks (restriction to the k-times coarser grid)."""
    n = u.shape[0] // k
    return u.reshape(n, k, n, k).mean(axis=(1, 3))


@pytest.mark.slow  # ~1.5 min: RK23 at 24, 48 and 96 cells per side to tau = 0.5
def test_muscl_interior_profiles_are_second_order():
    """Self-convergence in dx at fixed eps = 0.3 (dx = 0.3, 0.15, 0.075 on [-3.6, 3.6]^2, xi = 20, tau = 0.5;
    the finer runs cell-averaged onto the coarse cells) on 0.2 <= r <= r_b - 0.4, as the polar test
    (tests/test_eulerian.py). Measured orders 1.80 (R0), 2.00 (sigma_tt), 2.04 (c), from differences of
    5.5e-3, 2.5e-3, 3.1e-3 of the profile maxima at the finer pair. 1.6 excludes first order and leaves
    room for the pre-asymptotic spread of the coarsest rung (eps/dx = 1)."""
    import math

    from eulerian import solve

    runs = [solve(XI20, tau_end=0.5, save_every=0.5, grid="cartesian", cells=cells, domain=3.6, interface_width=0.3,
                  transport="muscl", check_domain=False, mass_tolerance=0.2)  # 2.7 % drift at eps = dx
            for cells in (24, 48, 96)]
    x = runs[0]["x"].values
    X, Y = np.meshgrid(x, x, indexing="ij")
    r = np.hypot(X, Y)
    sel = (r >= 0.2) & (r < float(runs[0]["r_b"][-1]) - 0.4)
    for name in ("R0", "sigma_tt", "c"):
        d = [np.nanmax(np.abs(_coarsen2(a[name].values[-1], ka) - _coarsen2(b[name].values[-1], kb))[sel])
             / np.nanmax(np.abs(_coarsen2(b[name].values[-1], kb)[sel]))
             for (a, ka), (b, kb) in (((runs[0], 1), (runs[1], 2)), ((runs[1], 2), (runs[2], 4)))]
        assert math.log2(d[0] / d[1]) > 1.6, (name, d)


# --- history carried with the material (von Mises, previous-step regime) ----------------------------

#: the memory physics: von Mises at the SI's sigma_Y0 = 0.2 (tests/test_eulerian_parity.py's row) and the
#: script closure's previous-step regime on the early-wrinkling scene of `PHYSICS` (sigma_c = 0.5, xi = 4:
#: the paper's xi = 36, sigma_c = 9 does not wrinkle by tau = 0.5, where the single-disc check stops)
MEMORY = {
    "von-mises": (ModelParameters(plasticity="von-mises", yield_stress=0.2), "current"),
    "previous": (ModelParameters(friction=4.0, critical_stress=0.5, closure="script"), "previous"),
}


def _moved(data):
    """`_disc_state` moved on by a smooth non-radial displacement (a state one step later, for the refresh)."""
    d = data.copy()
    d[0] = d[0] * 1.02 + 0.01 * np.sin(d[1])
    d[1] = d[1] + 0.01 * np.sin(d[0])
    return d


def test_history_refresh_carries_the_history_with_the_material():
    """The numpy refresh (`update_memory_numpy`) moves the von Mises history with the reference map.

    Refreshing at the same state is the identity (the history is its own return's fixed point, to
    rounding). After a translation of the state by k = 1, 2 whole cells along x (chi(x) -> chi(x - u),
    so the history should move k cells with it), the refreshed history at the interior cells and
    x-faces equals the old one k cells back up to the departure point's error, second order in u
    (x* = x + F (chi - chi_old), F the new inverse gradient): measured 6.8e-3 and 3.2e-2 of the
    eps_bar_p maximum 1.67 at k = 1, 2 (ratio 4.7), against 0.41 and 0.78 had the history stayed at its
    lab point. Bounds: a tenth of the frozen error, and a ratio > 3 (second order, not first)."""
    from eulerian.cartesian import CELLS, MEM_CUMULATIVE, MEM_PLASTIC_1, XFACES, update_memory_numpy
    from eulerian.model import pack_parameters

    g, data = _disc_state()
    h = g.discretization[0]
    p = pack_parameters(MEMORY["von-mises"][0], 0.3)
    m0 = update_memory_numpy(data, h, h, -2.5, -2.5, p, np.zeros((7, 3, 31, 31)))
    assert np.max(m0[MEM_CUMULATIVE]) > 1.0                                   # the disc has yielded
    np.testing.assert_allclose(update_memory_numpy(data, h, h, -2.5, -2.5, p, m0), m0, rtol=0, atol=1e-12)
    for s in (CELLS, XFACES):
        for row in (MEM_PLASTIC_1, MEM_CUMULATIVE):
            moved, frozen = [], []
            for k in (1, 2):
                m2 = update_memory_numpy(np.roll(data, k, axis=1), h, h, -2.5, -2.5, p, m0)
                # interior: np.roll wraps the first k rows round, and their neighbours' differences
                new, old, here = m2[row, s, k + 2:28, :30], m0[row, s, 2:28 - k, :30], m0[row, s, k + 2:28, :30]
                moved.append(np.max(np.abs(new - old)))
                frozen.append(np.max(np.abs(here - old)))
            assert moved[0] < 0.1 * frozen[0] and moved[1] < 0.1 * frozen[1], (s, row, moved, frozen)
            assert moved[1] / moved[0] > 3.0, (s, row, moved)


def test_previous_regime_flags_are_the_last_refresh():
    """numpy reference: with the previous-step regime the rate takes the flags of the memory, not of the
    current state: flags refreshed at the undeformed disc (flat: no point is wrinkled) give the flat film's
    rate at a wrinkled state, and flags refreshed at that state give the current-state closure's rate."""
    from eulerian.cartesian import cartesian_rate_numpy, initial_memory_numpy
    from eulerian.model import pack_parameters

    g, data = _disc_state()
    h = g.discretization[0]
    prm, reg = MEMORY["previous"]
    p_prev = pack_parameters(prm, 0.3, wrinkle_regime=reg)
    p_now = pack_parameters(prm, 0.3)
    X, Y = data[0], data[1]
    flat_state = np.array([X, Y, np.zeros_like(X), np.ones_like(X), np.zeros_like(X)])
    m_flat = initial_memory_numpy(flat_state, h, h, -2.5, -2.5, p_prev)
    m_now = initial_memory_numpy(data, h, h, -2.5, -2.5, p_prev)
    assert m_flat[0].max() == 0.0 and m_now[0].max() == 1.0   # no point wrinkled at rest; some are now
    now = cartesian_rate_numpy(data, g, p_now)
    np.testing.assert_array_equal(cartesian_rate_numpy(data, g, p_prev, m_now), now)
    flat = cartesian_rate_numpy(data, g, pack_parameters(ModelParameters(friction=4.0), 0.3))
    lagged = cartesian_rate_numpy(data, g, p_prev, m_flat)
    scale = np.abs(now).reshape(5, -1).max(axis=1)[:, None, None]
    # the flat flags switch the closure off: the flat film's rate to rounding (the same law, another call path)
    assert np.max(np.abs(lagged - flat) / scale) < 1e-12
    assert np.max(np.abs(now - flat) / scale) > 1e-3


@pytest.mark.slow  # compiled kernel and refresh (cold compile ~30 s; < 0.5 s warm)
@pytest.mark.parametrize("transport", ["muscl", "upwind"])
@pytest.mark.parametrize("name", list(MEMORY))
def test_memory_numba_agrees_with_numpy(name, transport):
    """With a history present: the compiled refresh (`update_memory`) against the numpy one, and the
    compiled rate (`cartesian_rate_memory`) against the numpy rate with that memory; the memory does
    change the rate (von Mises: against a zero history; previous regime: flags of another state)."""
    from eulerian.cartesian import (cartesian_rate_memory, cartesian_rate_numpy, initial_memory, update_memory,
                                    update_memory_numpy)
    from eulerian.model import pack_parameters

    g, data = _disc_state()
    h = g.discretization[0]
    prm, reg = MEMORY[name]
    p = pack_parameters(prm, 0.3, wrinkle_regime=reg, transport=transport)
    m0 = initial_memory(data, h, h, -2.5, -2.5, p)
    m0 = update_memory(data, h, h, -2.5, -2.5, p, m0, np.empty_like(m0))   # a history (von Mises yields)
    d1 = _moved(data)
    m1 = update_memory(d1, h, h, -2.5, -2.5, p, m0, np.empty_like(m0))
    # the same arithmetic in two codes: rounding (measured 3e-15)
    np.testing.assert_allclose(m1, update_memory_numpy(d1, h, h, -2.5, -2.5, p, m0), rtol=0, atol=1e-12)
    ref = cartesian_rate_numpy(d1, g, p, m0)
    fast = cartesian_rate_memory(d1, h, h, -2.5, -2.5, p, np.empty_like(d1), m0)
    scale = np.abs(ref).reshape(5, -1).max(axis=1)[:, None, None]
    assert np.max(np.abs(fast - ref) / scale) < 1e-10   # as the other rate tests (measured 2e-12)
    other = np.zeros_like(m0) if name == "von-mises" else initial_memory(np.array(
        [data[0], data[1], 0 * data[2], 1 + 0 * data[3], 0 * data[4]]), h, h, -2.5, -2.5, p)
    assert np.max(np.abs(cartesian_rate_numpy(d1, g, p, other) - ref) / scale) > 1e-3


@pytest.mark.slow  # compiled kernel; ~25-100 s (explicit Euler with a refresh per step, 40 x 40, tau 0.5)
@pytest.mark.parametrize("name", list(MEMORY))
def test_single_disc_with_memory_matches_the_polar_grid(name):
    """As `test_single_disc_matches_the_polar_grid` (dx 0.2, eps 0.3, tau 0.5, upwind on both grids, the
    same tolerances: r_b within 1 %, its growth within 3 %), with the memory carried with the material on
    both grids (polar: banded LSODA). Measured: von Mises -0.35 % (r_b), -1.8 % (growth), eps_bar_p max
    4.363 against 4.374; previous regime -0.10 %, +0.73 % (as the current regime's -0.10 %, +0.73 %)."""
    from eulerian import solve

    prm, reg = MEMORY[name]
    half, dx, eps, tau = 4.0, 0.2, 0.3, 0.5
    dt = (4e-4 if prm.friction > 5 else 2e-4) * (dx / 0.25) ** 2
    cart = solve(prm, tau_end=tau, save_every=0.25, grid="cartesian", cells=int(round(2 * half / dx)), domain=half,
                 transport="upwind", interface_width=eps, method="explicit", dt=dt, check_domain=False,
                 mass_tolerance=0.1, wrinkle_regime=reg)
    pol = solve(prm, tau_end=tau, save_every=0.25, grid="polar", cells=int(round(half / dx)), domain=half,
                interface_width=eps, transport="upwind", integrator="banded", check_domain=False,
                mass_tolerance=0.2, wrinkle_regime=reg)
    rc, rp = cart["r_b"].values, pol["r_b"].values
    assert abs(rc[-1] / rp[-1] - 1) < 0.01
    assert abs((rc[-1] - rc[0]) / (rp[-1] - rp[0]) - 1) < 0.03
    if name == "von-mises":
        ec, ep = np.nanmax(cart["plastic_strain"].values[-1]), np.nanmax(pol["plastic_strain"].values[-1])
        assert ec > 1.0 and abs(ec / ep - 1) < 0.03   # both yield, by as much (measured -0.4 %)
    else:
        assert cart.attrs["wrinkle_regime"] == "previous"
        assert np.nanmax(cart["amplitude"].values[-1]) > 0 and np.nanmax(pol["amplitude"].values[-1]) > 0


@pytest.mark.slow  # compiled kernel (cold compile)
@pytest.mark.parametrize("name", list(MEMORY))
def test_memory_rk23_agrees_with_compiled_euler(name):
    """The memory physics with scipy's RK23 (memory refreshed at its accepted steps, frozen at each point
    within a step) against explicit Euler (refreshed after every step) at 25 x below RK23's mean step
    (as `test_scipy_rk23_agrees_with_compiled_euler`). Von Mises: measured 1.4e-5 relative in r_b (Euler's
    own error 4e-6: halving its step moves it by that), held to that test's 1e-4. The previous regime
    lags by one step by definition, and RK23's steps are 25 x longer: measured 1.4e-4, held to 1e-3."""
    from eulerian import solve

    kw = dict(TINY, tau_end=0.2, save_every=0.1)
    prm, reg = MEMORY[name]
    rk = solve(prm, **dict(kw, method="runge-kutta"), wrinkle_regime=reg)
    eu = solve(prm, dt=2.5e-4 if prm.friction > 5 else 1.25e-4, **kw, wrinkle_regime=reg)
    assert rk.attrs["integrator"] == "scipy-rk23"
    rb_rk, rb_eu = rk.variables["r_b"][1], eu.variables["r_b"][1]
    assert np.max(np.abs(rb_rk / rb_eu - 1)) < (1e-4 if name == "von-mises" else 1e-3)
    assert rb_rk[-1] > rb_rk[0] + 0.005   # it grew
    if name == "von-mises":
        assert np.nanmax(rk.variables["plastic_strain"][1][-1]) > 0.1   # it yields


def test_memory_physics_refuses_the_py_pde_paths():
    from chemomech import ParameterError
    from eulerian import solve

    with pytest.raises(ParameterError, match="method"):
        solve(MEMORY["von-mises"][0], dt=5e-4, backend="numpy", **TINY)


# --- the Cartesian grid against the polar grid, numpy only (the default suite's check of this pair) ---

def _polar_disc_rate(prm, eps, n, half=3.0):
    from pde import FieldCollection, PolarSymGrid, ScalarField

    from eulerian.pde_classes import EulerianPolarPDE

    g = PolarSymGrid(half, n)
    r = g.axes_coords[0]
    state = FieldCollection([ScalarField(g, a) for a in disc_profiles(r)])
    eq = EulerianPolarPDE(prm, interface_width=eps, transport="muscl", python_caller=True)
    return r, eq.evolution_rate(state).data


def _cartesian_disc_rate_on_the_axis(prm, eps, n, half=3.0):
    """The numpy rate of the same disc on a 2n x 2n grid, on the cell row just above y = 0 (x > 0)."""
    from pde import CartesianGrid, FieldCollection, ScalarField

    from eulerian.pde_classes import EulerianCartesianPDE

    g = CartesianGrid([[-half, half], [-half, half]], [2 * n, 2 * n])
    X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
    r = np.hypot(X, Y)
    R0, q, c, s = disc_profiles(r)
    state = FieldCollection([ScalarField(g, a) for a in (X * R0 / r, Y * R0 / r, q, c, s)])
    eq = EulerianCartesianPDE(prm, interface_width=eps, transport="muscl", python_caller=True)
    rate = eq.evolution_rate(state).data[:, n:, n]
    rr = r[n:, n]
    return rr, X[n:, n] / rr, rate


@pytest.mark.parametrize("name", ["flat", "compressible", "deformation", "si"])
def test_cartesian_rate_of_a_disc_converges_to_the_polar_rate(name):
    """A stressed axisymmetric disc (eps = 0.3, MUSCL on both grids): inside the biofilm (r < 1), the
    Cartesian grid's numpy rate of chi_x, q and c at dx = 0.2, 0.1, 0.05 against the polar grid's at
    dr = 0.00625, relative to the polar rate's largest value there. The differences shrink at second
    order: by at least 8x from dx = 0.2 to 0.05 (measured 12-27x for every physics and field), and are
    within 2e-3, 3e-4 and 6e-3 at dx = 0.05 (measured at most 1.2e-3, 1.4e-4, 3.8e-3). This is the
    default suite's coarse agreement of the Cartesian grid with the polar one; the run-level check
    (`test_single_disc_matches_the_polar_grid`) needs the compiled kernel and is slow. The script
    closure is left out here: its zigzag switch is a jump in the friction factor, so a cell whose
    stress sits at the switch takes the other branch on the other grid (one cell of 0.56 at dx = 0.05;
    the run-level check and the Lagrangian parity rows cover it)."""
    prm = {"flat": XI20, "compressible": ModelParameters(poisson_ratio=0.3),
           "deformation": ModelParameters(plasticity="deformation", yield_stress=0.2),
           "si": ModelParameters(critical_stress=0.3, closure="si")}[name]
    eps = 0.3
    rp, ref = _polar_disc_rate(prm, eps, 480)
    diffs = []
    for n in (15, 30, 60):
        rr, cos, rate = _cartesian_disc_rate_on_the_axis(prm, eps, n)
        inside = rr < 1.0
        row = []
        for kc, kp, factor in ((0, 0, cos), (2, 1, 1.0), (3, 2, 1.0)):   # chi_x <-> R0 x/r, q, c
            polar = np.interp(rr, rp, ref[kp]) * factor
            scale = np.max(np.abs(ref[kp][rp < 1.0]))
            row.append(np.max(np.abs(rate[kc][inside] - polar[inside])) / scale)
        diffs.append(row)
    diffs = np.array(diffs)
    assert np.all(diffs[0] / diffs[2] > 8.0), diffs
    assert np.all(diffs[2] < [2e-3, 3e-4, 6e-3]), diffs
