r"""Rezoning: a new set of material nodes when the rim outgrows the material mesh (docs/model.md section 4).

Why. The rim material point R0 = 1 sees c = 1 for ever, so lambda_g(1) = e^tau, and the free edge
makes F_rr(1) ~ lambda_g^{3/2} F_tt^{-1/2}: the nutrient-rich rim, about a_c wide in the current
frame, is a material layer of width ~ a_c / F_rr(1) that thins exponentially. A fixed material
mesh stops resolving it: at the default 101 nodes the rim element spans 0.13 of r (a_c = 0.5) at
tau = 5, 1.3 at tau = 7, and beyond that the growing rim element, with lambda_g = e^tau at its outer
node, runs away (r_b doubling every tau; 401 or 1601 nodes do not converge).

What. The nodes stay material points between rezones, so the equations and the discretisation are
those of `lagrangian.model` unchanged. A run rezones (`lagrangian.solver`, after an accepted step)
when some element's current length exceeds `COARSENING` times its length in the starting mesh
scaled by r_b (`coarsening`), or when ln lambda_g changes by more than `LOG_JUMP` across one
element. The new nodes are the material points at the current positions of `layout`: the present
node density kept where it is fine, the rim brought back to a share of the starting density, and
steep lambda_g resolved. lambda_g and c are the P1 fields there (`remap`; r, lambda_g and c are
linear in R0 inside each element), the positions are rebuilt from the elastic stretch and matched
to the old velocity field (`lagrangian.model.ForceBalanceModel.remesh`), and the time integrator
restarts with one backward-Euler step (`lagrangian.integrator.RESTART`). Both triggers are
relative to the mesh, so the run converges with refinement (tests/test_lagrangian_long.py).

Precision. Near the rim the material elements become far smaller than the rounding of R0 near 1
(~1e-16; at tau = 20 the rim layer is ~1e-13 of R0 wide), so material positions are carried as the
distance from the rim, s = 1 - R0, summed from the element sizes, never as differences of R0.
"""

from __future__ import annotations

import numpy as np

from .mesh import Mesh, mesh_from_sizes

__all__ = ["COARSENING", "RIM_SHARE", "LOG_STEP", "LOG_JUMP", "coarsening", "distance_from_rim", "layout", "remap"]

#: The rezoned rim gets at least this fraction of the starting mesh's node density (`layout`).
RIM_SHARE = 0.25
#: The rezoned layout aims at this change of ln lambda_g per element (`layout`); a run rezones when
#: an element's change exceeds `LOG_JUMP` (lambda_g ratio 1.25).
LOG_STEP = 0.05
LOG_JUMP = float(np.log(1.25))

#: A run rezones when an element's current length exceeds COARSENING times its length in the
#: starting mesh scaled by r_b (`coarsening`), or when ln lambda_g changes by more than `LOG_JUMP`
#: across an element. At 100 the default scene (tau 0 -> 5, 101 nodes, largest ratio 99 at tau =
#: 5) runs on its starting mesh unchanged.
COARSENING = 100.0


def distance_from_rim(mesh: Mesh) -> np.ndarray:
    """s_i = 1 - R0_i summed from the rim's element sizes (exact for the rim's tiny elements).

    >>> from lagrangian.mesh import graded_mesh
    >>> distance_from_rim(graded_mesh(5)).tolist()
    [1.0, 0.75, 0.5, 0.25, 0.0]
    """
    s = np.zeros(mesh.n)
    s[:-1] = np.cumsum(mesh.h[::-1])[::-1]
    s[0] = 1.0
    return s


def layout(r: np.ndarray, start: np.ndarray, lam: np.ndarray | None = None, share: float = RIM_SHARE) -> np.ndarray:
    r"""Target node positions relative to r_b: the present nodes, with the rim's resolution restored.

    The node density (nodes per unit length of the current radius) is

    .. math::

        n(r) \propto \max\big(n_{now}(r),\ s\, n_{start}(r),\ |\partial_r \ln\lambda_g| / \delta\big),

    equidistributed over the same number of nodes (so each demand is met up to the common factor
    that the sum asks of it), where n_now is the density of the present
    nodes, n_start that of the starting mesh scaled by r_b (graded towards the rim) and s =
    ``share``. Where the material mesh is still fine (the interior: the material nodes spread with
    the material they follow) it is kept; at the rim, which outruns the material mesh, the nodes
    come back to s times the starting mesh's density; and wherever lambda_g (``lam``, nodal) is
    steep, the nodes are dense enough for ln lambda_g to change by about delta = `LOG_STEP` per
    element (late in stage III the rim's lambda_g falls off within ever fewer nodes).

    >>> start = np.array([0.0, 0.5, 0.8, 0.95, 1.0])
    >>> rho = layout(np.array([0.0, 1.0, 2.0, 3.0, 8.0]), start, share=1.0)
    >>> float(rho[0]), float(rho[-1]), bool(np.all(np.diff(rho) > 0)), bool(rho[-2] > 3.0 / 8.0)
    (0.0, 1.0, True, True)
    """
    r_b = float(r[-1])
    target = r_b * start
    cuts = np.unique(np.concatenate([r, target]))
    mid = 0.5 * (cuts[:-1] + cuts[1:])

    def density(nodes):
        e = np.clip(np.searchsorted(nodes, mid) - 1, 0, nodes.size - 2)
        return 1.0 / np.diff(nodes)[e]

    n = np.maximum(density(r), share * density(target))
    if lam is not None:
        e = np.clip(np.searchsorted(r, mid) - 1, 0, r.size - 2)
        n = np.maximum(n, (np.abs(np.diff(np.log(lam))) / (LOG_STEP * np.diff(r)))[e])
    cum = np.concatenate([[0.0], np.cumsum(n * np.diff(cuts))])
    out = np.interp(np.linspace(0.0, cum[-1], r.size), cum, cuts) / r_b
    out[0], out[-1] = 0.0, 1.0
    return out


def coarsening(r: np.ndarray, layout: np.ndarray) -> float:
    """max_e (r_{e+1} - r_e) / (r_b (rho_{e+1} - rho_e)): how much coarser than the layout the mesh is now."""
    return float(np.max(np.diff(r) / (r[-1] * np.diff(layout))))


def remap(mesh: Mesh, r: np.ndarray, fields: dict, layout: np.ndarray):
    """New material nodes at current positions r_b * layout, and the P1 fields there.

    Parameters
    ----------
    mesh : Mesh
        The material mesh now.
    r : ndarray (N,)
        Current positions of its nodes (increasing, r_0 = 0).
    fields : dict of ndarray (N,)
        Nodal P1 fields (lambda_g, c, ...) to evaluate at the new nodes.
    layout : ndarray (N,)
        Target positions relative to r_b, 0 = rho_0 < ... < rho_{N-1} = 1.

    Returns
    -------
    (Mesh, ndarray, dict, ndarray)
        The new mesh, the new positions r_b * layout, the fields at the new nodes, and the new
        nodes' distance from the rim (to move element data, e.g. the elastic stretch, with the material).

    Examples
    --------
    >>> from lagrangian.mesh import graded_mesh
    >>> m = graded_mesh(3)
    >>> new, r, f, s = remap(m, np.array([0.0, 1.0, 4.0]), {"c": np.array([0.0, 1.0, 2.0])},
    ...                      np.array([0.0, 0.5, 1.0]))
    >>> np.round(new.nodes, 4).tolist(), r.tolist(), np.round(f["c"], 4).tolist()   # r = 2 a third into element 1
    ([0.0, 0.6667, 1.0], [0.0, 2.0, 4.0], [0.0, 1.3333, 2.0])
    """
    N = mesh.n
    target = r[-1] * layout
    target[0], target[-1] = 0.0, r[-1]
    e = np.clip(np.searchsorted(r, target, side="right") - 1, 0, N - 2)
    theta = np.clip((target - r[e]) / (r[e + 1] - r[e]), 0.0, 1.0)
    s = distance_from_rim(mesh)
    s_new = s[e + 1] + (1.0 - theta) * mesh.h[e]
    s_new[0], s_new[-1] = 1.0, 0.0
    h_new = s_new[:-1] - s_new[1:]
    new = {k: v[e] * (1.0 - theta) + v[e + 1] * theta for k, v in fields.items()}
    return mesh_from_sizes(h_new), target, new, s_new
