"""The Eulerian Cartesian grid's compiled explicit stepping (`eulerian.solver._integrate_explicit_cartesian`).

Default suite: the compiled Euler loop (numba rhs and update in one call) gives the same saved states,
at the same saved times, as py-pde's fixed-step Euler with the numpy reference rhs at the same dt; a
step too large for stability stops the run with `ConvergenceError` instead of saving non-finite data.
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


def test_compiled_euler_unstable_step_is_caught():
    from eulerian import solve

    # dt = 0.05 is ~400 x the stable explicit step at dx = 0.25 (dt* ~ 0.19 dx^2 at xi = 20)
    with pytest.raises(ConvergenceError):
        solve(XI20, dt=0.05, backend="numba", **dict(TINY, tau_end=0.5, save_every=0.25))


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
