"""The Cartesian grid's ghost flow grows with its material (`eulerian.cartesian`, the ghost flow).

Outside the biofilm the ghost material grows at k_g(c), k_g(1) where the nutrient is full; the
continuation flow there is a uniform expansion k_g(1) (x - x_ref) about the centres' mean plus point
sources carrying the interface flux the expansion does not. Checked on the numpy reference (no
compiled kernel, default suite):

* the divergence of the velocity in the exterior (phi < 1e-3 phi_cut, away from the boundary) is 2 k_g(1), the area growth of the ghost material (it was 0 under the sources' flow
  alone, which compressed the ghost like e^(-2 tau));
* the flux through circles about one colony grows with the enclosed area at 2 k_g(1) (the ghost's
  area growth; constant before);
* two colonies placed symmetrically give a mirror-symmetric ghost flow (x_ref on the mirror line).
"""

from __future__ import annotations

import numpy as np
import pytest

from chemomech import ModelParameters

XI20 = ModelParameters(friction=20.0)


def _state(n=60, L=3.0, centres=((0.0, 0.0),)):
    """A compressed disc (sheared) around each centre, growth stretch and a nutrient dip: on [-L, L]^2."""
    from pde import CartesianGrid

    g = CartesianGrid([[-L, L], [-L, L]], [n, n])
    X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
    cx, cy, q, c, s = X.copy(), Y.copy(), np.zeros_like(X), np.ones_like(X), np.zeros_like(X)
    for x0, y0 in centres:
        rx, ry = X - x0, Y - y0
        b = np.where(np.hypot(rx, ry) < 1.4, (1 - np.minimum(np.hypot(rx, ry) / 1.4, 1) ** 2) ** 3, 0.0)
        cx -= 0.15 * b * rx
        cy -= 0.15 * b * ry
        q += 0.4 * b
        c -= 0.5 * b
        s += 0.1 * b
    return g, np.array([cx, cy, q, c, s])


def _rate(g, data, params, centres=None):
    from eulerian.cartesian import _growth_rate, _rate, pack_inocula
    from eulerian.model import pack_parameters

    p = pack_parameters(params, 0.2, transport="muscl")
    if centres is not None:
        p = pack_inocula(p, centres)
    h = g.discretization[0]
    x0 = g.axes_bounds[0][0]
    out, vx, vy = _rate(data, h, h, x0, x0, p)
    return out, vx, vy, float(_growth_rate(1.0, p)), p, h


def test_ghost_flow_divergence_is_the_ghost_growth():
    from eulerian.cartesian import _PC, _point_sets, film_law_numpy, inocula_centres

    g, data = _state(n=80, L=4.0)
    out, vx, vy, kg1, p, h = _rate(g, data, XI20)
    assert kg1 > 0.1
    cells, _, _ = _point_sets(data, h, h)
    phi = film_law_numpy(*cells, 0.2, inocula_centres(p), p)[0]
    div = np.full_like(vx, np.nan)
    div[1:-1, 1:-1] = ((vx[2:, 1:-1] - vx[:-2, 1:-1]) + (vy[1:-1, 2:] - vy[1:-1, :-2])) / (2 * h)
    X, Y = np.meshgrid(*g.axes_coords, indexing="ij")
    # the ghost flow's weight w = phi_cut/(phi + phi_cut) is ~1 where phi << phi_cut = 1e-5 (nearer the
    # rim the phi-weighted mechanics moves the ghost material)
    outside = (phi < 1e-3 * p[_PC]) & (np.hypot(X, Y) < 3.7)
    assert outside.sum() > 200
    # the sources' part is divergence-free away from them, the expansion's is 2 k_g(1)
    assert np.max(np.abs(div[outside] / (2 * kg1) - 1)) < 3e-2


@pytest.mark.parametrize("radius", [2.7, 3.0])   # outside, where phi << phi_cut
def test_flux_around_the_colony_is_the_interface_flux(radius):
    """The flux of the velocity through circles about the colony (bilinear samples) grows with the
    enclosed area by the ghost's area growth only: d(flux)/d(pi r^2) = 2 k_g(1) (0 before)."""
    from scipy.interpolate import RegularGridInterpolator

    g, data = _state(n=80, L=4.0)
    _, vx, vy, kg1, _, _ = _rate(g, data, XI20)
    th = np.linspace(0, 2 * np.pi, 721)[:-1]

    def flux(r):
        pts = np.c_[r * np.cos(th), r * np.sin(th)]
        ux = RegularGridInterpolator(g.axes_coords, vx)(pts)
        uy = RegularGridInterpolator(g.axes_coords, vy)(pts)
        return np.mean(ux * np.cos(th) + uy * np.sin(th)) * 2 * np.pi * r

    r1, r2 = radius, radius + 0.3
    assert (flux(r2) - flux(r1)) / (np.pi * (r2 ** 2 - r1 ** 2)) == pytest.approx(2 * kg1, rel=3e-2)


def test_two_colonies_give_a_mirror_symmetric_ghost_flow():
    centres = np.array([[-1.5, 0.0], [1.5, 0.0]])
    g, data = _state(n=80, L=4.0, centres=centres)
    _, vx, vy, _, _, _ = _rate(g, data, XI20, centres)
    # x -> -x: vx odd, vy even (the cell centres are mirror images: an even cell count about x = 0)
    scale = np.max(np.abs(vx))
    assert np.max(np.abs(vx + vx[::-1, :])) < 1e-10 * scale
    assert np.max(np.abs(vy - vy[::-1, :])) < 1e-10 * scale
