"""The flat-film compiled kernels against the all-physics ones (eulerian.polar, eulerian.cartesian).

The default scenes (flat incompressible film; polar with either transport, Cartesian with upwind)
run a kernel compiled without the film-law chain, from the same source as the all-physics kernel
(`eulerian.polar._make_polar_rate`, `eulerian.cartesian._make_rate`): on the flat film the two
evaluate the same arithmetic, so they must agree bit for bit, and any other physics must take the
all-physics kernel. Both kernels are compiled by other tests of the default suite too (physics
checks, default solves): warm, these checks take well under a second.
"""

from __future__ import annotations

import numpy as np
import pytest

from chemomech import ModelParameters
from eulerian.model import pack_parameters


def _polar_state(n=60):
    """A non-trivial interleaved-ready state (compressed centre, stretched rim, nutrient dip)."""
    r = (np.arange(n) + 0.5) * (3.0 / n)
    R0 = r / (1.4 + 0.3 * np.tanh(r - 1.2))
    q = 0.8 * np.exp(-((r - 1.6) ** 2))
    c = 0.4 + 0.6 / (1 + np.exp(-(r - 1.4) / 0.2))
    return np.array([R0, q, c, 0.1 * r]), 3.0 / n


@pytest.mark.parametrize("transport", ["muscl", "upwind"])
def test_polar_flat_kernel_equals_the_all_physics_kernel(transport):
    from eulerian.polar import (JACOBIAN_BAND, _interleaved, _interleaved_flat, interleave, interleaved_rate,
                                is_flat, no_memory)

    data, dr = _polar_state()
    n = data.shape[1]
    p = pack_parameters(ModelParameters(friction=20.0), 0.06, transport=transport)
    assert is_flat(p)
    y = interleave(data)
    band = JACOBIAN_BAND[transport]
    mem = no_memory()
    out = {}
    for name, kernel in (("flat", _interleaved_flat), ("full", _interleaved)):
        w = np.empty((4, n))
        f0, f1, yp = np.empty_like(y), np.empty_like(y), np.empty_like(y)
        jac = np.empty((2 * band + 1, y.size))
        kernel(y, dr, p, band, w, w.copy(), f0, f1, yp, jac, mem)
        out[name] = (f0, jac)
    # the same arithmetic compiled twice: identical, not merely close
    np.testing.assert_array_equal(out["flat"][0], out["full"][0])
    np.testing.assert_array_equal(out["flat"][1], out["full"][1])
    assert np.max(np.abs(out["full"][1])) > 0.0 and np.all(np.isfinite(out["full"][0]))
    # the rate alone (band 0) is the first evaluation of the Jacobian's call
    w = np.empty((4, n))
    np.testing.assert_array_equal(interleaved_rate(y, dr, p, w, w.copy(), np.empty_like(y), mem), out["full"][0])
    # any film law or closure beyond the flat one takes the all-physics kernel
    for prm in (ModelParameters(critical_stress=0.3), ModelParameters(poisson_ratio=0.3),
                ModelParameters(plasticity="deformation", yield_stress=0.2),
                ModelParameters(plasticity="von-mises", yield_stress=0.2)):
        assert not is_flat(pack_parameters(prm, 0.06, transport=transport))


def test_cartesian_flat_kernel_equals_the_all_physics_kernel():
    from eulerian.cartesian import _rate_flat, _rate_full, is_flat, no_memory, pack_inocula

    n, L = 16, 2.5
    h = 2 * L / n
    x = -L + (np.arange(n) + 0.5) * h
    X, Y = np.meshgrid(x, x, indexing="ij")
    r = np.hypot(X, Y)
    b = np.where(r < 1.4, (1 - np.minimum(r / 1.4, 1) ** 2) ** 3, 0.0)
    data = np.array([X * (1 - 0.15 * b), Y * (1 - 0.15 * b) * (1 + 0.2 * b * X**2), 0.4 * b, 1 - 0.5 * b, 0.1 * b])
    base = pack_parameters(ModelParameters(friction=20.0), 0.3, transport="upwind")
    for p in (base, pack_inocula(base, [(-1.1, 0.2), (1.2, -0.1)])):
        assert is_flat(p)
        flat = _rate_flat(data, h, h, -L, -L, p, np.empty_like(data), no_memory())
        full = _rate_full(data, h, h, -L, -L, p, np.empty_like(data), no_memory())
        # the same arithmetic compiled twice: identical, not merely close
        np.testing.assert_array_equal(flat, full)
        assert np.all(np.isfinite(full)) and np.max(np.abs(full[0])) > 0.0
    # MUSCL and every physics beyond the flat film take the all-physics kernel
    assert not is_flat(pack_parameters(ModelParameters(friction=20.0), 0.3, transport="muscl"))
    for prm in (ModelParameters(critical_stress=0.5), ModelParameters(poisson_ratio=0.37),
                ModelParameters(plasticity="von-mises", yield_stress=0.2)):
        assert not is_flat(pack_parameters(prm, 0.3, transport="upwind"))
