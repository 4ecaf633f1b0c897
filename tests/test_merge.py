"""Two inocula on the Eulerian Cartesian grid: the scene rule, the union-of-discs phase field, and the
merge run (issue item 5).

Default suite (right-hand side only, numpy reference, < 1 s each): one inoculum at the origin is
bitwise the earlier single-disc rhs; one inoculum elsewhere is the same rhs translated; two colonies
apart have, inside each, the rhs of the single colony; a mirror-symmetric state has a
mirror-symmetric rate. Slow (runs through the merge: ~10 s warm with the compiled Euler loop, ~20-30 s
more to compile the Cartesian kernel cold): until the colonies touch, each
colony's radius along the axis away from the other equals the single-colony run at the same
(dx, eps); mass bookkeeping closes; the mirror symmetry x -> -x holds over the run; the wrinkle
pattern is mirror-symmetric and the single colony's matches the polar run's.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from chemomech import AGAR_MODELS, ModelParameters, ParameterError
from chemomech.scene import Scene, least_model

sys.path.insert(0, str(Path(__file__).parent))
from disc_states import bump  # noqa: E402

XI20 = ModelParameters(friction=20.0)
CENTRES = ((-1.5, 0.0), (1.5, 0.0))


def _constants(eps=0.24, inocula=None):
    from eulerian.cartesian import pack_inocula
    from eulerian.model import pack_parameters

    p = pack_parameters(XI20, eps)
    return p if inocula is None else pack_inocula(p, inocula)


def _grid(x, y, n, m):
    from pde import CartesianGrid

    return CartesianGrid([list(x), list(y)], [n, m])


def _colony_state(grid, centres):
    """A non-trivial state: each colony compressed about its centre (map continuous across the bisector:
    the identity outside r = 1.4), growth stretch and nutrient dip inside, small ghost offsets."""
    X, Y = np.meshgrid(*grid.axes_coords, indexing="ij")
    cx = np.asarray(centres, dtype=float)
    d2 = np.stack([(X - a) ** 2 + (Y - b) ** 2 for a, b in cx])
    near = np.argmin(d2, axis=0)
    rx, ry = X - cx[near, 0], Y - cx[near, 1]
    r = np.hypot(rx, ry)
    f = 1.0 - 0.15 * bump(r)
    chx, chy = cx[near, 0] + rx * f, cx[near, 1] + ry * f * (1.0 + 0.2 * bump(r) * rx**2)  # not radial
    q = 0.4 * bump(r)
    c = 1.0 - 0.5 * bump(r)
    return np.array([chx, chy, q, c, 0.1 * bump(r)])


def _rate(data, grid, p):
    from eulerian.cartesian import cartesian_rate_numpy

    return cartesian_rate_numpy(data, grid, p)


def test_one_inoculum_at_origin_is_the_default_disc():
    g = _grid((-2.5, 2.5), (-2.5, 2.5), 40, 40)
    data = _colony_state(g, [(0.0, 0.0)])
    ref = _rate(data, g, _constants())
    got = _rate(data, g, _constants(inocula=[(0.0, 0.0)]))
    assert np.array_equal(ref, got)  # same arithmetic: bitwise


def test_one_inoculum_elsewhere_is_the_translated_disc():
    n = 40
    g0 = _grid((-2.5, 2.5), (-2.5, 2.5), n, n)
    g1 = _grid((-1.0, 4.0), (-2.5, 2.5), n, n)  # shifted by exactly 1.5 (12 cells)
    d0 = _colony_state(g0, [(0.0, 0.0)])
    d1 = _colony_state(g1, [(1.5, 0.0)])
    r0 = _rate(d0, g0, _constants())
    r1 = _rate(d1, g1, _constants(inocula=[(1.5, 0.0)]))
    scale = np.abs(r0).reshape(5, -1).max(axis=1)[:, None, None]
    # chi carries the offset 1.5, so the arithmetic differs at round-off (1e-16 x the map's 4)
    assert np.max(np.abs(r1 - r0) / scale) < 1e-11


def test_each_colony_has_the_single_colony_rate_before_they_touch():
    """Two colonies 3 apart (rims 1 apart, layers eps = 0.24 wide): inside colony 2, the rate is the
    single colony's. phi is each colony's own on its side of the bisector (hard minimum); the only
    coupling is the other source of the ghost flow, weighted by phi_cut/(phi + phi_cut) <= 2e-5 there."""
    n = 60
    two = _grid((-3.0, 3.0), (-3.0, 3.0), 2 * n, 2 * n)
    one = _grid((0.0, 3.0), (-3.0, 3.0), n, 2 * n)  # the half x > 0 of the same cells
    d2 = _colony_state(two, CENTRES)
    d1 = _colony_state(one, [CENTRES[1]])
    np.testing.assert_allclose(d2[:, n:], d1, rtol=0, atol=1e-14)  # cell centres equal to round-off
    r2 = _rate(d2, two, _constants(inocula=CENTRES))[:, n:]
    r1 = _rate(d1, one, _constants(inocula=[CENTRES[1]]))
    from eulerian.cartesian import _cell_gradients, _tension, inocula_centres

    p = _constants(inocula=[CENTRES[1]])
    phi = _tension(*_cell_gradients(d1[0], d1[1], 0.05, 0.05), d1[0], d1[1], np.exp(d1[2]), 0.24,
                   inocula_centres(p))[0]
    inside = phi > 0.5
    assert inside.sum() > 300
    scale = np.abs(r1).reshape(5, -1).max(axis=1)
    for k in range(4):  # chi_x, chi_y, q, c (s is a source, equal by the same argument)
        assert np.max(np.abs(r2[k][inside] - r1[k][inside])) < 1e-4 * scale[k], k


def _mirror(f, odd):
    m = f[::-1, :]
    return -m if odd else m


def test_mirror_symmetric_state_has_mirror_symmetric_rate():
    g = _grid((-3.0, 3.0), (-3.0, 3.0), 60, 60)
    data = _colony_state(g, CENTRES)
    rng = np.random.default_rng(3)
    noise = 1e-3 * rng.standard_normal(data.shape[1:])
    data[0] += noise - noise[::-1, :]  # odd in x for chi_x
    data[1] += noise + noise[::-1, :]  # even for chi_y
    for k in range(5):  # cell centres are mirror images to round-off
        np.testing.assert_allclose(data[k], _mirror(data[k], k == 0), rtol=0, atol=1e-14)
    rate = _rate(data, g, _constants(inocula=CENTRES))
    scale = np.abs(rate).reshape(5, -1).max(axis=1)
    for k in range(5):
        # the two sources' fluxes are summed in mirrored orders: round-off only
        assert np.max(np.abs(rate[k] - _mirror(rate[k], k == 0))) < 1e-12 * scale[k], k


# --- the scene rule -------------------------------------------------------------------------------

def test_two_inocula_go_to_the_cartesian_grid_with_the_reason():
    s = Scene(inocula=CENTRES)
    assert s.axisymmetric is False
    m = least_model(s)
    assert (m.solver, m.geometry, m.mechanics, m.nutrient) == ("eulerian", "cartesian", "flat", "surface")
    assert "two inocula: no axisymmetry; only the Cartesian phase-field grid can run it" in m.reasons
    assert least_model(Scene()).solver == "lagrangian"  # one disc: unchanged
    assert least_model(Scene(inocula=[(0.5, 0.0)])).geometry == "axisymmetric"  # one disc anywhere


@pytest.mark.parametrize("kw, name", [
    (dict(inocula=((-0.9, 0.0), (0.9, 0.0))), "inocula"),  # overlapping discs
    (dict(inocula=()), "inocula"),
    (dict(inocula=((np.nan, 0.0),)), "inocula"),
    (dict(inocula=CENTRES, axisymmetric=True), "axisymmetric"),
    (dict(inocula=CENTRES, agar=AGAR_MODELS["C"]), "agar"),
    (dict(inocula=CENTRES, params=ModelParameters(friction=0.0)), "friction"),
])
def test_bad_inocula_scene(kw, name):
    with pytest.raises(ParameterError, match=name):
        Scene(**kw)


def test_inocula_refused_on_the_polar_grid():
    from eulerian import solve

    with pytest.raises(ParameterError, match="inocula"):
        solve(XI20, tau_end=0.1, save_every=0.1, inocula=CENTRES)


# --- runs through the merge (slow) ----------------------------------------------------------------

@pytest.fixture(scope="module")
def merge_runs():
    """The quick figure's runs (`SETTINGS[True]`: dx = 0.25, eps = 0.3, explicit Euler, to tau = 1): two colonies,
    the single colony on the same cells, the polar run at the same (dx, eps)."""
    from comparisons.figures.merge import SETTINGS, run_pair

    st = SETTINGS[True]
    return run_pair(st["dx"], st["tau_end"], st["dt"], eps=st["eps"], save_every=0.05, cache_dir=None)


@pytest.mark.slow  # the merge runs (~9 s warm; the kernel's cold compile ~1 min)
def test_until_touching_each_colony_matches_the_single_colony(merge_runs):
    from comparisons.figures.merge import outward_radius, touch_time

    two, single = merge_runs["two"], merge_runs["single"]
    t_touch = touch_time(two)  # the radius towards the other colony 1 % short of the outward one
    assert 0.1 < t_touch < 0.85  # before the sharp rims (radius 1, 1 apart) would meet, r_b = 1.5
    r_two = outward_radius(two, CENTRES[1], +1)
    r_left = outward_radius(two, CENTRES[0], -1)
    r_one = outward_radius(single, (0.0, 0.0), +1)
    before = two["tau"].values < t_touch
    # same cells, same (dx, eps): before touching the colonies differ only through the other ghost
    # source (weight <= 1e-4 inside the layer); 2e-3 is 1/10 of the Cartesian-vs-polar difference
    # at these settings
    assert np.max(np.abs(r_two[before] / r_one[before] - 1)) < 2e-3
    np.testing.assert_allclose(r_left, r_two, rtol=1e-9)  # mirror image
    # and against the axisymmetric (polar, same dx and eps, upwind) run: the grids' own difference
    pol = merge_runs["polar"]
    rb_pol = np.interp(two["tau"].values, pol["tau"].values, pol["r_b"].values)
    # the Cartesian grid's 1 % (test_eulerian_slow) was mostly the axis rows' offset h/2 from the centre,
    # now corrected in `outward_radius` (measured 2e-4 at dx = 0.3, against 1.15e-2 uncorrected)
    assert np.max(np.abs(r_two[before] / rb_pol[before] - 1)) < 2e-3


@pytest.mark.slow
def test_merge_mass_bookkeeping_closes(merge_runs):
    two = merge_runs["two"]
    m, prod = two["mass"].values, two["mass_produced"].values
    drift = np.abs(m - m[0] - prod) / m
    single = merge_runs["single"]
    ms, ps = single["mass"].values, single["mass_produced"].values
    drift_single = np.abs(ms - ms[0] - ps) / ms
    assert m[-1] > 2.0 * m[0]
    # the diffuse-domain bookkeeping error is O(eps): the bound of tests/test_eulerian.py (0.5 eps) ...
    eps = two.attrs["interface_width"]
    assert np.max(drift) < 0.5 * eps
    # ... and contact does not make it worse than the single colony's own at the same settings
    # (measured at dx = 0.15: 1.8 % for the pair, 2.6 % for the single colony, at tau = 1.2)
    assert np.max(drift) <= np.max(drift_single)


@pytest.mark.slow
def test_merge_keeps_mirror_symmetry(merge_runs):
    two = merge_runs["two"]
    for name, odd in (("phase", False), ("c", False), ("R0", False), ("sigma_1", False), ("sigma_2", False),
                      ("amplitude", False), ("shape", False)):
        f = two[name].values  # (tau, x, y)
        mirrored = f[:, ::-1, :]
        ok = np.isfinite(f) & np.isfinite(mirrored)
        scale = np.nanmax(np.abs(f))
        # explicit Euler repeats the round-off asymmetry of the fluxes' sums each step (measured 5e-15
        # for phi after 8000 steps at dx = 0.15): round-off accumulation, far below any physical asymmetry
        assert np.max(np.abs(f[ok] - mirrored[ok])) < 1e-12 * scale, name


@pytest.mark.slow
def test_merge_wrinkle_pattern(merge_runs):
    """The closure's pattern (sigma_c = 4, script closure): mirror-symmetric cell for cell; it appears (a
    zigzag core at the centres, and at the facing rims after contact); the single colony's zigzag and
    wrinkled radii on the Cartesian cells match the polar run at the same (dx, eps) within one cell at
    every save (both are read at cell resolution; measured: equal but for one cell at 3 of 21 saves),
    and the first zigzag save is the same."""
    from comparisons.figures.merge import SETTINGS, pattern_code, pattern_radius

    two, single, pol = merge_runs["two"], merge_runs["single"], merge_runs["polar"]
    code = pattern_code(two)
    assert np.array_equal(np.nan_to_num(code, nan=-1.0), np.nan_to_num(code[:, ::-1, :], nan=-1.0))
    assert np.nanmax(code[-1]) == 2
    x, y = two["x"].values, two["y"].values
    j = np.argsort(np.abs(y))[:2]
    facing = (np.abs(x) < 0.5)[:, None] & np.isin(np.arange(y.size), j)[None, :]
    assert np.nanmax(np.where(facing, code[-1], np.nan)) == 2  # zigzag where the colonies press
    dx = SETTINGS[True]["dx"]
    t = single["tau"].values
    for level in (1, 2):
        zs = pattern_radius(single, level)
        zp = np.interp(t, pol["tau"].values, pattern_radius(pol, level))
        assert np.max(np.abs(zs - zp)) <= dx + 1e-9, level
        assert zs[-1] > 0 and np.argmax(zs > 0) == np.argmax(zp > 0), level


@pytest.mark.slow  # compiling the Cartesian kernel (~20-30 s cold)
@pytest.mark.parametrize("transport", ["muscl", "upwind"])
def test_two_inocula_numba_rhs_agrees_with_numpy(transport):
    from eulerian.cartesian import cartesian_rate_numba, pack_inocula
    from eulerian.model import pack_parameters

    g = _grid((-3.0, 3.0), (-3.0, 3.0), 60, 60)
    data = _colony_state(g, CENTRES)
    data[0] += 1e-3 * np.random.default_rng(4).random(data.shape[1:])  # no symmetry left
    p = pack_inocula(pack_parameters(XI20, 0.24, transport=transport), CENTRES)
    ref = _rate(data, g, p)
    fast = cartesian_rate_numba(data, 0.1, 0.1, -3.0, -3.0, p, np.empty_like(data))
    scale = np.abs(ref).reshape(5, -1).max(axis=1)[:, None, None]
    assert np.max(np.abs(fast - ref) / scale) < 1e-10
