"""Material mesh on R0 in [0, 1], graded towards the rim, and its P1 quadrature weights.

Element sizes form a geometric progression from the centre to the rim,

.. math::

    h_e = h_0\\,q^e,\\qquad q^{N-2} = 1/g,\\qquad \\sum_e h_e = 1,

so ``grading`` g = h_centre/h_rim >= 1 is the ratio of the largest to the
smallest element (g = 1 is uniform). The paper's FEniCS mesh was likewise
refined towards R0 = 1, where the strains and the nutrient gradient are
steepest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from chemomech import ParameterError

__all__ = ["Mesh", "graded_mesh", "mesh_from_sizes"]


@dataclass(frozen=True)
class Mesh:
    """Nodes, element sizes and midpoints, and the P1 weights of the axisymmetric measure.

    Attributes
    ----------
    nodes : ndarray (N,)
        R_i, 0 = R_0 < ... < R_{N-1} = 1.
    h, mid : ndarray (N-1,)
        Element sizes h_e and midpoints M_e.
    w_left, w_right : ndarray (N-1,)
        int_e phi_i R0 dR0 for the element's left node (h (2a + b)/6) and right
        node (h (a + 2b)/6): the exact integrals of the hat functions against R0 dR0.
    weight : ndarray (N,)
        Lumped nodal weight int phi_i R0 dR0 (sums to 1/2).
    """

    nodes: np.ndarray
    h: np.ndarray
    mid: np.ndarray
    w_left: np.ndarray
    w_right: np.ndarray
    weight: np.ndarray

    @property
    def n(self) -> int:
        return self.nodes.size

    def lump(self, elem_left, elem_right=None):
        """Nodal sums of element quantities times the hat weights: sum_e q_e int_e phi_i R0 dR0."""
        if elem_right is None:
            elem_right = elem_left
        out = np.zeros(self.n)
        out[:-1] += elem_left * self.w_left
        out[1:] += elem_right * self.w_right
        return out


def graded_mesh(nodes: int, grading: float = 1.0) -> Mesh:
    """A mesh of `nodes` points on [0, 1] with h_centre/h_rim = `grading`.

    >>> m = graded_mesh(5, 1.0)
    >>> m.nodes.tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> round(float(m.weight.sum()), 12)
    0.5
    """
    if not isinstance(nodes, (int, np.integer)) or nodes < 3:
        raise ParameterError("nodes", nodes, "an integer >= 3")
    try:
        g = float(grading)
    except (TypeError, ValueError):
        raise ParameterError("grading", grading, "a finite number >= 1") from None
    if not np.isfinite(g) or g < 1.0:
        raise ParameterError("grading", grading, "a finite number >= 1")
    ne = nodes - 1
    q = g ** (-1.0 / (ne - 1)) if ne > 1 else 1.0
    h = q ** np.arange(ne)
    h /= h.sum()
    R = np.concatenate([[0.0], np.cumsum(h)])
    R[-1] = 1.0
    return _mesh(R, np.diff(R))


def mesh_from_sizes(h) -> Mesh:
    """The mesh of element sizes `h` (summing to 1), kept exactly as given.

    Node positions are summed from the centre on the inner half and from the rim on the outer
    half, so elements far smaller than the rounding of R0 near 1 (the rezoned rim layer,
    `lagrangian.remesh`) keep their sizes exactly; only the positions round.

    >>> mesh_from_sizes(np.array([0.5, 0.25, 0.25])).nodes.tolist()
    [0.0, 0.5, 0.75, 1.0]
    >>> float(mesh_from_sizes(np.array([1 - 3e-17, 2e-17, 1e-17])).h[-1])
    1e-17
    """
    h = np.asarray(h, dtype=float)
    if h.ndim != 1 or h.size < 2 or not np.all(h > 0):
        raise ParameterError("h", h, "at least two positive element sizes")
    from_centre = np.concatenate([[0.0], np.cumsum(h)])
    from_rim = np.concatenate([np.cumsum(h[::-1])[::-1], [0.0]])
    R = np.where(from_centre < 0.5, from_centre, 1.0 - from_rim)
    R[0], R[-1] = 0.0, 1.0
    return _mesh(R, h)


def _mesh(R, h) -> Mesh:
    a, b = R[:-1], R[1:]
    wl = h * (2 * a + b) / 6.0
    wr = h * (a + 2 * b) / 6.0
    weight = np.zeros(R.size)
    weight[:-1] += wl
    weight[1:] += wr
    return Mesh(R, h, 0.5 * (a + b), wl, wr, weight)
