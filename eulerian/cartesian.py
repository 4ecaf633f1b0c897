"""2D diffuse-domain Eulerian model on a py-pde `CartesianGrid` (no symmetry assumed).

State: the reference map chi = (chi_x, chi_y), q = ln lambda_g, c and s on
N x N cells of [-L, L]^2. With A = grad chi (A_ij = d chi_i/d x_j),
F = A^-1, F_e = F/lambda_g, gamma = rho = 1/J_e = lambda_g^2 det A and the
incompressible law sigma = F_e F_e^T - gamma^2 I, T = gamma sigma:

.. math::

    \\partial_\\tau\\chi + (v\\cdot\\nabla)\\chi = 0,\\quad
    \\partial_\\tau q + v\\cdot\\nabla q = k_g(c),\\quad
    \\partial_\\tau s = 2k_g\\phi\\rho,\\\\
    \\xi\\phi v = \\nabla\\cdot(\\phi T),\\quad
    \\partial_\\tau c = D\\nabla^2 c - Q_0\\phi\\rho\\frac{c}{K + c} - \\kappa(1 - \\phi)(c - 1),

phi = (1 - tanh(d/eps))/2 with the local signed distance
d = (|chi| - 1)/|grad |chi||, grad |chi| = A^T chi/|chi|.

Discretisation: the rows of phi T are evaluated on the cell faces, with the
normal derivative of chi compact across the face and the tangential one the
average of the two cells' central differences (no odd-even decoupling); the
velocity is the finite-volume divergence of these face fluxes; transport is
first-order upwind per direction (flux splitting). Outside the biofilm
(phi below phi_cut) v is continued by the potential flow of a point source at
the origin (the biofilm's initial centre), v = Q x/(2 pi |x|^2), whose rate
Q = -int v . grad phi dA is the flux through the diffuse interface; this
ghost flow only carries the reference map outside the biofilm. Boundaries:
chi extrapolated linearly, zero gradient of q, c = 1.

`cartesian_rate_numpy` is the vectorised numpy reference and
`cartesian_rate_numba` the same discretisation written as compiled loops; a
test checks that they agree.
Friction-free (kinematic) runs are polar-only.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from chemomech.kernels import incompressible_membrane_2d_k

from .model import PACK

__all__ = ["cartesian_rate_numpy", "cartesian_rate_numba", "cartesian_measure", "cartesian_fields",
           "jacobian_pattern"]

_XI, _EPS, _PC, _D, _Q0, _K, _KR, _G, _PREF, _UNI, _KAP = (PACK[k] for k in (
    "friction", "eps", "phi_cut", "diffusivity", "uptake", "half_rate", "residual", "gain",
    "phi_ref", "uniform", "kappa"))


def _pad(a, mode):
    """One ghost layer: 'lin' linear extrapolation, 'zero' zero gradient, 'one' Dirichlet 1."""
    n, m = a.shape
    g = np.empty((n + 2, m + 2))
    g[1:-1, 1:-1] = a
    if mode == 0:  # linear
        g[0, 1:-1] = 2 * a[0] - a[1]
        g[-1, 1:-1] = 2 * a[-1] - a[-2]
        g[:, 0] = 2 * g[:, 1] - g[:, 2]
        g[:, -1] = 2 * g[:, -2] - g[:, -3]
    elif mode == 1:  # zero gradient
        g[0, 1:-1] = a[0]
        g[-1, 1:-1] = a[-1]
        g[:, 0] = g[:, 1]
        g[:, -1] = g[:, -2]
    else:  # Dirichlet 1 on the boundary faces
        g[0, 1:-1] = 2.0 - a[0]
        g[-1, 1:-1] = 2.0 - a[-1]
        g[:, 0] = 2.0 - g[:, 1]
        g[:, -1] = 2.0 - g[:, -2]
    return g


def _tension(a11, a12, a21, a22, chx, chy, lam, eps):
    """phi, rho and T = gamma sigma (components xx, xy, yy) from grad chi, chi and lambda_g."""
    det = a11 * a22 - a12 * a21
    # F = A^-1; the law is chemomech's (`chemomech.kernels.incompressible_membrane_2d_k`)
    gamma, Txx, Txy, Tyy = incompressible_membrane_2d_k(a22 / det, -a12 / det, -a21 / det, a11 / det, lam)
    nrm = np.sqrt(chx * chx + chy * chy)
    inv = 1.0 / np.maximum(nrm, 1e-12)
    gx = (a11 * chx + a21 * chy) * inv  # A^T chi/|chi|
    gy = (a12 * chx + a22 * chy) * inv
    d = (nrm - 1.0) / np.sqrt(gx * gx + gy * gy)
    phi = 0.5 * (1.0 - np.tanh(d / eps))
    return phi, gamma, Txx, Txy, Tyy


def _rate(data, dx, dy, x0, y0, p):
    X, Y, q, c = data[0], data[1], data[2], data[3]
    n, m = X.shape
    eps, xi, pc = p[_EPS], p[_XI], p[_PC]
    Xg, Yg, qg, cg = _pad(X, 0), _pad(Y, 0), _pad(q, 1), _pad(c, 2)
    lam = np.exp(q)
    # cell gradients (central)
    a11 = (Xg[2:, 1:-1] - Xg[:-2, 1:-1]) / (2 * dx)
    a12 = (Xg[1:-1, 2:] - Xg[1:-1, :-2]) / (2 * dy)
    a21 = (Yg[2:, 1:-1] - Yg[:-2, 1:-1]) / (2 * dx)
    a22 = (Yg[1:-1, 2:] - Yg[1:-1, :-2]) / (2 * dy)
    phi, rho, Txx, Txy, Tyy = _tension(a11, a12, a21, a22, X, Y, lam, eps)
    # x-faces (n+1, m): compact d/dx, averaged d/dy
    a12g, a22g = _pad(a12, 1), _pad(a22, 1)
    fx11 = (Xg[1:, 1:-1] - Xg[:-1, 1:-1]) / dx
    fx21 = (Yg[1:, 1:-1] - Yg[:-1, 1:-1]) / dx
    fx12 = 0.5 * (a12g[1:, 1:-1] + a12g[:-1, 1:-1])
    fx22 = 0.5 * (a22g[1:, 1:-1] + a22g[:-1, 1:-1])
    fxX = 0.5 * (Xg[1:, 1:-1] + Xg[:-1, 1:-1])
    fxY = 0.5 * (Yg[1:, 1:-1] + Yg[:-1, 1:-1])
    fxl = np.exp(0.5 * (qg[1:, 1:-1] + qg[:-1, 1:-1]))
    ph_x, _, Sxx, Sxy, _ = _tension(fx11, fx12, fx21, fx22, fxX, fxY, fxl, eps)
    # y-faces (n, m+1)
    a11g, a21g = _pad(a11, 1), _pad(a21, 1)
    fy12 = (Xg[1:-1, 1:] - Xg[1:-1, :-1]) / dy
    fy22 = (Yg[1:-1, 1:] - Yg[1:-1, :-1]) / dy
    fy11 = 0.5 * (a11g[1:-1, 1:] + a11g[1:-1, :-1])
    fy21 = 0.5 * (a21g[1:-1, 1:] + a21g[1:-1, :-1])
    fyX = 0.5 * (Xg[1:-1, 1:] + Xg[1:-1, :-1])
    fyY = 0.5 * (Yg[1:-1, 1:] + Yg[1:-1, :-1])
    fyl = np.exp(0.5 * (qg[1:-1, 1:] + qg[1:-1, :-1]))
    ph_y, _, _, Ryx, Ryy = _tension(fy11, fy12, fy21, fy22, fyX, fyY, fyl, eps)
    Fxx, Fxy = ph_x * Sxx, ph_x * Sxy  # x-face fluxes of rows x and y of phi T
    Gxy, Gyy = ph_y * Ryx, ph_y * Ryy  # y-face fluxes
    divx = (Fxx[1:] - Fxx[:-1]) / dx + (Gxy[:, 1:] - Gxy[:, :-1]) / dy
    divy = (Fxy[1:] - Fxy[:-1]) / dx + (Gyy[:, 1:] - Gyy[:, :-1]) / dy
    den = xi * (phi + pc)
    vx, vy = divx / den, divy / den
    # ghost flow: point source at the origin with the interface flux Q = -int v.grad phi
    phig = _pad(phi, 1)
    gpx = (phig[2:, 1:-1] - phig[:-2, 1:-1]) / (2 * dx)
    gpy = (phig[1:-1, 2:] - phig[1:-1, :-2]) / (2 * dy)
    Q = -np.sum(vx * gpx + vy * gpy) * dx * dy
    xc = x0 + (np.arange(n) + 0.5) * dx
    yc = y0 + (np.arange(m) + 0.5) * dy
    xx = np.empty((n, m))
    yy = np.empty((n, m))
    for j in range(m):
        xx[:, j] = xc
    for i in range(n):
        yy[i, :] = yc
    r2 = np.maximum(xx * xx + yy * yy, 0.25 * (dx * dx + dy * dy))  # finite in a cell at the origin
    w = pc / (phi + pc)
    vx = vx + w * Q / (2 * np.pi) * xx / r2
    vy = vy + w * Q / (2 * np.pi) * yy / r2
    # upwind transport
    vxp, vxm, vyp, vym = np.maximum(vx, 0.0), np.minimum(vx, 0.0), np.maximum(vy, 0.0), np.minimum(vy, 0.0)
    out = np.empty_like(data)
    for k, g in ((0, Xg), (1, Yg), (2, qg)):
        dmx = (g[1:-1, 1:-1] - g[:-2, 1:-1]) / dx
        dpx = (g[2:, 1:-1] - g[1:-1, 1:-1]) / dx
        dmy = (g[1:-1, 1:-1] - g[1:-1, :-2]) / dy
        dpy = (g[1:-1, 2:] - g[1:-1, 1:-1]) / dy
        out[k] = -(vxp * dmx + vxm * dpx + vyp * dmy + vym * dpy)
    cc = np.maximum(c, 0.0)
    if p[_UNI] != 0.0:
        kg = np.full((n, m), p[_G])
    else:
        kg = p[_KR] + (p[_G] - p[_KR]) * cc / (p[_K] + cc) / p[_PREF]
    out[2] += kg
    lap = ((cg[2:, 1:-1] - 2 * c + cg[:-2, 1:-1]) / (dx * dx)
           + (cg[1:-1, 2:] - 2 * c + cg[1:-1, :-2]) / (dy * dy))
    out[3] = p[_D] * lap - p[_Q0] * phi * rho * cc / (p[_K] + cc) - p[_KAP] * (1.0 - phi) * (c - 1.0)
    out[4] = 2.0 * kg * phi * rho
    return out, vx, vy


def cartesian_rate_numpy(data, grid, p):
    """Right-hand side, shape (5, n, n), plain vectorised numpy (reference)."""
    dx, dy = grid.discretization
    x0, y0 = (a[0] for a in grid.axes_bounds)
    return _rate(data, dx, dy, x0, y0, p)[0]


_pad_nb = nb.njit(cache=True, error_model="numpy")(_pad)


#: the scalar (compiled) form of `_tension`: one definition for numpy and numba
_tension_pt = nb.njit(cache=True, error_model="numpy")(_tension)


@nb.njit(cache=True, error_model="numpy")
def cartesian_rate_numba(data, dx, dy, x0, y0, p, out):
    """Compiled right-hand side: the discretisation of `cartesian_rate_numpy` as loops."""
    X, Y, q, c = data[0], data[1], data[2], data[3]
    n, m = X.shape
    eps, xi, pc = p[_EPS], p[_XI], p[_PC]
    Xg, Yg, qg, cg = _pad_nb(X, 0), _pad_nb(Y, 0), _pad_nb(q, 1), _pad_nb(c, 2)
    A = np.empty((4, n, m))
    phi = np.empty((n, m))
    rho = np.empty((n, m))
    for i in range(n):
        for j in range(m):
            A[0, i, j] = (Xg[i + 2, j + 1] - Xg[i, j + 1]) / (2 * dx)
            A[1, i, j] = (Xg[i + 1, j + 2] - Xg[i + 1, j]) / (2 * dy)
            A[2, i, j] = (Yg[i + 2, j + 1] - Yg[i, j + 1]) / (2 * dx)
            A[3, i, j] = (Yg[i + 1, j + 2] - Yg[i + 1, j]) / (2 * dy)
            ph, g, _, _, _ = _tension_pt(A[0, i, j], A[1, i, j], A[2, i, j], A[3, i, j], X[i, j], Y[i, j],
                                         np.exp(q[i, j]), eps)
            phi[i, j] = ph
            rho[i, j] = g
    Ag = np.empty((4, n + 2, m + 2))
    for k in range(4):
        Ag[k] = _pad_nb(A[k], 1)
    Fxx = np.empty((n + 1, m))
    Fxy = np.empty((n + 1, m))
    for i in range(n + 1):
        for j in range(m):
            ph, _, Sxx, Sxy, _ = _tension_pt(
                (Xg[i + 1, j + 1] - Xg[i, j + 1]) / dx, 0.5 * (Ag[1, i + 1, j + 1] + Ag[1, i, j + 1]),
                (Yg[i + 1, j + 1] - Yg[i, j + 1]) / dx, 0.5 * (Ag[3, i + 1, j + 1] + Ag[3, i, j + 1]),
                0.5 * (Xg[i + 1, j + 1] + Xg[i, j + 1]), 0.5 * (Yg[i + 1, j + 1] + Yg[i, j + 1]),
                np.exp(0.5 * (qg[i + 1, j + 1] + qg[i, j + 1])), eps)
            Fxx[i, j] = ph * Sxx
            Fxy[i, j] = ph * Sxy
    Gxy = np.empty((n, m + 1))
    Gyy = np.empty((n, m + 1))
    for i in range(n):
        for j in range(m + 1):
            ph, _, _, Ryx, Ryy = _tension_pt(
                0.5 * (Ag[0, i + 1, j + 1] + Ag[0, i + 1, j]), (Xg[i + 1, j + 1] - Xg[i + 1, j]) / dy,
                0.5 * (Ag[2, i + 1, j + 1] + Ag[2, i + 1, j]), (Yg[i + 1, j + 1] - Yg[i + 1, j]) / dy,
                0.5 * (Xg[i + 1, j + 1] + Xg[i + 1, j]), 0.5 * (Yg[i + 1, j + 1] + Yg[i + 1, j]),
                np.exp(0.5 * (qg[i + 1, j + 1] + qg[i + 1, j])), eps)
            Gxy[i, j] = ph * Ryx
            Gyy[i, j] = ph * Ryy
    phig = _pad_nb(phi, 1)
    vx = np.empty((n, m))
    vy = np.empty((n, m))
    Q = 0.0
    for i in range(n):
        for j in range(m):
            den = xi * (phi[i, j] + pc)
            vx[i, j] = ((Fxx[i + 1, j] - Fxx[i, j]) / dx + (Gxy[i, j + 1] - Gxy[i, j]) / dy) / den
            vy[i, j] = ((Fxy[i + 1, j] - Fxy[i, j]) / dx + (Gyy[i, j + 1] - Gyy[i, j]) / dy) / den
            gpx = (phig[i + 2, j + 1] - phig[i, j + 1]) / (2 * dx)
            gpy = (phig[i + 1, j + 2] - phig[i + 1, j]) / (2 * dy)
            Q -= (vx[i, j] * gpx + vy[i, j] * gpy) * dx * dy
    for i in range(n):
        x = x0 + (i + 0.5) * dx
        for j in range(m):
            y = y0 + (j + 0.5) * dy
            w = pc / (phi[i, j] + pc) * Q / (2 * np.pi) / max(x * x + y * y, 0.25 * (dx * dx + dy * dy))
            ux = vx[i, j] + w * x
            uy = vy[i, j] + w * y
            uxp, uxm, uyp, uym = max(ux, 0.0), min(ux, 0.0), max(uy, 0.0), min(uy, 0.0)
            for k in range(3):
                g = Xg if k == 0 else (Yg if k == 1 else qg)
                out[k, i, j] = -(uxp * (g[i + 1, j + 1] - g[i, j + 1]) / dx
                                 + uxm * (g[i + 2, j + 1] - g[i + 1, j + 1]) / dx
                                 + uyp * (g[i + 1, j + 1] - g[i + 1, j]) / dy
                                 + uym * (g[i + 1, j + 2] - g[i + 1, j + 1]) / dy)
            cc = max(c[i, j], 0.0)
            if p[_UNI] != 0.0:
                kg = p[_G]
            else:
                kg = p[_KR] + (p[_G] - p[_KR]) * cc / (p[_K] + cc) / p[_PREF]
            out[2, i, j] += kg
            lap = ((cg[i + 2, j + 1] - 2 * c[i, j] + cg[i, j + 1]) / (dx * dx)
                   + (cg[i + 1, j + 2] - 2 * c[i, j] + cg[i + 1, j]) / (dy * dy))
            out[3, i, j] = (p[_D] * lap - p[_Q0] * phi[i, j] * rho[i, j] * cc / (p[_K] + cc)
                            - p[_KAP] * (1.0 - phi[i, j]) * (c[i, j] - 1.0))
            out[4, i, j] = 2.0 * kg * phi[i, j] * rho[i, j]
    return out


def _points(grid, data, pts):
    from scipy.interpolate import RegularGridInterpolator

    ax = grid.axes_coords
    return [RegularGridInterpolator(ax, f, bounds_error=False, fill_value=None)(pts) for f in data]


def cartesian_measure(grid, p):
    """Health-check diagnostics of a Cartesian state (see `eulerian.results.make_measure`)."""
    eps = p[_EPS]
    dx, dy = grid.discretization
    x0, y0 = (a[0] for a in grid.axes_bounds)
    L = grid.axes_bounds[0][1]
    s = np.linspace(0.0, 0.999 * L, 2000)
    angles = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)

    def measure(data):
        with np.errstate(divide="ignore", invalid="ignore"):
            return _measure(data)

    def _measure(data):
        from .results import crossing

        X, Y = data[0], data[1]
        n, m = X.shape
        Xg, Yg = _pad(X, 0), _pad(Y, 0)
        a11 = (Xg[2:, 1:-1] - Xg[:-2, 1:-1]) / (2 * dx)
        a12 = (Xg[1:-1, 2:] - Xg[1:-1, :-2]) / (2 * dy)
        a21 = (Yg[2:, 1:-1] - Yg[:-2, 1:-1]) / (2 * dx)
        a22 = (Yg[1:-1, 2:] - Yg[1:-1, :-2]) / (2 * dy)
        phi, rho, *_ = _tension(a11, a12, a21, a22, X, Y, np.exp(data[2]), eps)
        det = a11 * a22 - a12 * a21
        radii, widths = [], []
        nrm = np.sqrt(X * X + Y * Y)
        for a in angles:
            pts = np.stack([s * np.cos(a), s * np.sin(a)], axis=-1)
            R, ph = _points(grid, [nrm, phi], pts)
            radii.append(crossing(s, -R, -1.0))
            widths.append(crossing(s, ph, 0.1) - crossing(s, ph, 0.9))
        radii = np.array(radii)
        inside = phi > 0.01
        area = float(np.sum(phi) * dx * dy)
        return dict(mass=float(np.sum(phi * rho) * dx * dy), produced=float(np.sum(data[4]) * dx * dy),
                    width=float(np.max(widths)), r_b=float(np.mean(radii)), r_b_area=float(np.sqrt(area / np.pi)),
                    r_edge=float(np.max(radii)), r_b_rays=radii, r_b_spread=float(np.ptp(radii)),
                    min_slope=float(np.min(det[inside])) if inside.any() else -1.0)

    return measure


def cartesian_fields(health, grid, p):
    """Arrays for the result Dataset: |chi| as R0, phase, c, radial/hoop components on (tau, x, y)."""
    eps = p[_EPS]
    dx, dy = grid.discretization
    x, y = grid.axes_coords
    xx, yy = np.meshgrid(x, y, indexing="ij")
    rr = np.sqrt(xx**2 + yy**2)
    er = (xx / rr, yy / rr)
    keys = ("R0", "phase", "c", "v", "growth_stretch", "vertical_stretch", "sigma_rr", "sigma_tt")
    nt = len(health.states)
    arr = {k: np.empty((nt,) + xx.shape) for k in keys}
    for j, data in enumerate(health.states):
        X, Y, q = data[0], data[1], data[2]
        Xg, Yg = _pad(X, 0), _pad(Y, 0)
        a11 = (Xg[2:, 1:-1] - Xg[:-2, 1:-1]) / (2 * dx)
        a12 = (Xg[1:-1, 2:] - Xg[1:-1, :-2]) / (2 * dy)
        a21 = (Yg[2:, 1:-1] - Yg[:-2, 1:-1]) / (2 * dx)
        a22 = (Yg[1:-1, 2:] - Yg[1:-1, :-2]) / (2 * dy)
        lam = np.exp(q)
        phi, gamma, Txx, Txy, Tyy = _tension(a11, a12, a21, a22, X, Y, lam, eps)
        srr = (er[0] ** 2 * Txx + 2 * er[0] * er[1] * Txy + er[1] ** 2 * Tyy) / gamma
        stt = (er[1] ** 2 * Txx - 2 * er[0] * er[1] * Txy + er[0] ** 2 * Tyy) / gamma
        v = _radial_velocity(data, grid, p, er)
        mask = np.where(phi >= 0.5, 1.0, np.nan)
        arr["R0"][j] = np.sqrt(X**2 + Y**2)
        arr["phase"][j] = phi
        arr["c"][j] = data[3]
        arr["v"][j] = v * mask
        arr["growth_stretch"][j] = lam * mask
        arr["vertical_stretch"][j] = gamma * mask
        arr["sigma_rr"][j] = srr * mask
        arr["sigma_tt"][j] = stt * mask
    return arr, {"x": x, "y": y}


def _radial_velocity(data, grid, p, er):
    """v . e_r of the velocity used by the right-hand side."""
    dx, dy = grid.discretization
    x0, y0 = (a[0] for a in grid.axes_bounds)
    _, vx, vy = _rate(data, dx, dy, x0, y0, p)
    return vx * er[0] + vy * er[1]


def jacobian_pattern(nfields, cells):
    """Sparsity of the 9-point stencil in every field block (for BDF/Radau on the Cartesian grid)."""
    from scipy import sparse

    n = cells
    one = sparse.diags([np.ones(n - abs(k)) for k in (-1, 0, 1)], (-1, 0, 1))
    block = sparse.kron(one, one, format="csr")
    return sparse.bmat([[block] * nfields for _ in range(nfields)], format="csr")
