"""Graded FiPy meshes of the agar block and the geometry of its uptake surface.

Every mesh has its top face at z = 0 (the agar surface carrying the biofilm)
and extends down to z = -H_s. Each builder returns a `Geometry`: the FiPy mesh,
the cells' volumes, the face diffusivity mask, and the *uptake elements* (one
per top face: the cell below it, the face area, the distance from the cell
centre to the face used for the half-cell elimination, and a function giving
the covered fraction w of each face for a biofilm radius r_b).

Spacing (all dimensionless, units of R_b0):

* z: ``dz`` at the surface, growing by ``ratio`` per cell downwards, capped at
  ``dz_max``;
* r (axisymmetric) and x, y (3D): ``dr`` on the band ``[r_lo, r_hi]`` swept by
  the biofilm rim, growing by ``ratio`` per cell towards the axis (capped at
  ``inner_factor * dr``) and outwards to R_s (capped at ``dr_max``).

Volumes and areas follow FiPy: `CylindricalGrid2D` carries r but not 2 pi;
`Geometry.measure` is the factor (2 pi, 4 for a quarter box, 1 for a column)
that turns sums over cells into the nutrient of the whole block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from chemomech import ParameterError

__all__ = ["Geometry", "graded", "graded_count", "radial_spacing", "radial_count", "depth_spacing", "depth_count", "axisymmetric_geometry",
           "column_geometry", "plane_geometry", "box_geometry", "disc_rectangle_area"]


@dataclass
class Geometry:
    """A mesh with its uptake surface (see module docstring)."""

    mesh: object
    kind: str                    # 'axisymmetric', 'column', 'plane', 'box'
    volumes: np.ndarray          # FiPy cell volumes
    active: np.ndarray           # cells inside the agar (False outside the curved wall in 3D)
    face_mask: np.ndarray        # 1 on faces that carry diffusion, 0 on faces across the wall
    cells: np.ndarray            # uptake element -> cell index
    areas: np.ndarray            # uptake element -> face area (FiPy measure)
    distance: np.ndarray         # uptake element -> centre-to-face distance (0: no elimination)
    covered: Callable            # r_b -> covered fraction w of each uptake element
    surface_r: np.ndarray        # uptake element -> radial position of the face centre
    measure: float               # FiPy measure -> whole block
    rate_factor: float | None    # d r_b/dtau = rate_factor / r_b * sum(w A k_a); None: uniform biofilm,
                                 # d r_b/dtau = r_b k_a(c_s) / 2 (the column)
    r_limit: float               # the agar radius: r_b beyond it is an error
    spacing: dict                # the spacing arrays used (for the record)


#: most cells `graded` makes along one direction (a bound, far above any resolution that fits in memory:
#: the solvers refuse a mesh from its estimated memory first, `graded_count`)
MAX_GRADED_CELLS = 100_000_000


def graded_count(h0: float, length: float, ratio: float, h_max: float) -> int:
    """An upper bound (exact or at most 4 above) of the number of cells `graded` makes, from the arguments alone.

    The sizes grow geometrically from ``h0`` by ``ratio`` until they reach ``h_max``, then stay
    there: the count follows from the geometric sum, with no allocation, whatever the count.

    >>> graded_count(0.1, 1.0, 1.5, 0.4) >= len(graded(0.1, 1.0, 1.5, 0.4))
    True
    >>> graded_count(1e-9, 3.0, 1.0, 0.25)
    3000000003
    """
    if not length > 0:
        return 0
    if h0 >= length:
        return 1
    h0, length, q = float(h0), float(length), float(ratio) - 1.0
    h_cap = max(min(h_max, length), h0)
    if q > 0 and h_cap > h0:
        n_geo = math.ceil(math.log(h_cap / h0) / math.log1p(q))      # cells below the cap
        s_geo = h0 * math.expm1(n_geo * math.log1p(q)) / q            # their total length
        if s_geo >= length:
            return int(math.ceil(math.log1p(length * q / h0) / math.log1p(q))) + 3
        return n_geo + int(math.ceil((length - s_geo) / h_cap)) + 3
    if h0 > h_max:                                                   # h0, then cells of h_max
        return 1 + int(math.ceil((length - h0) / h_max)) + 3
    return int(math.ceil(length / h0)) + 3                           # uniform (ratio 1)


def graded(h0: float, length: float, ratio: float, h_max: float, *, max_cells: int = MAX_GRADED_CELLS) -> np.ndarray:
    """Cell sizes starting at exactly ``h0`` and growing by ``ratio`` (capped at ``h_max``) to fill ``length``.

    All cells but the first are rescaled by a common factor (within about [2/3, 3/2]) so that
    the sizes sum to ``length`` exactly. More than ``max_cells`` cells (`graded_count`, before
    any allocation) raise `ParameterError`. Vectorised; the same sizes, bit for bit, as the
    plain loop (h_k = min(h_{k-1} ratio, h_max) appended while their running sum is below
    ``length (1 - 1e-12)``; tests/test_nutrient3d_limits.py keeps it and compares).

    >>> h = graded(0.1, 1.0, 1.5, 0.4); round(float(h.sum()), 12), len(h), float(h[0])
    (1.0, 4, 0.1)
    """
    if length <= 0:
        return np.zeros(0)
    if h0 >= length:
        return np.array([float(length)])
    n_max = graded_count(h0, length, ratio, h_max)
    if n_max > max_cells:
        raise ParameterError("h0", h0, f"a first cell giving at most {max_cells:,} cells over {length:g}",
                             hint=f"ratio {ratio:g}, largest cell {h_max:g}: about {n_max:.3g} cells")
    # h_k = min(h_{k-1} ratio, h_max): cumprod multiplies in the loop's order; once capped it stays capped,
    # so only the cells up to the cap are multiplied (no overflow however many cells follow)
    q = float(ratio) - 1.0
    n_geo = n_max if q <= 0 else min(n_max, max(2, math.ceil(math.log(max(h_max, h0) / h0) / math.log1p(q)) + 3))
    grow = np.full(n_geo, float(ratio))
    grow[0] = h0
    sizes = np.concatenate([np.minimum(np.cumprod(grow), h_max), np.full(n_max - n_geo, float(h_max))])
    sizes[0] = h0                                   # the loop's first cell is h0 even above h_max
    total = np.cumsum(sizes)                        # sequential, as the loop's running sum
    n = int(np.argmax(total >= length * (1 - 1e-12))) + 1
    if not total[n - 1] >= length * (1 - 1e-12):    # pragma: no cover - graded_count is an upper bound
        raise RuntimeError("graded: the cell count estimate fell short")
    sizes, total = sizes[:n], float(total[n - 1])
    if len(sizes) > 2 and total - length > 0.5 * sizes[-1]:
        sizes = sizes[:-1]
    rest = sizes[1:]
    return np.concatenate([[h0], rest * ((length - h0) / rest.sum())])


def _check_spacing(dr, dz, ratio):
    if not (dr > 0 and math.isfinite(dr)):
        raise ParameterError("dr", dr, "(0, inf)")
    if not (dz > 0 and math.isfinite(dz)):
        raise ParameterError("dz", dz, "(0, inf)")
    if not (1.0 <= ratio <= 2.0):
        raise ParameterError("ratio", ratio, "[1, 2]")


def _band(radius, dr, r_lo, r_hi):
    """(r_lo, r_hi, cells, width) of the fine band as `radial_spacing` lays it."""
    r_lo = max(0.0, min(r_lo, radius))
    r_hi = min(max(r_hi, r_lo + dr), radius)
    n_band = max(1, int(round((r_hi - r_lo) / dr)))
    return r_lo, r_hi, n_band, (r_hi - r_lo) / n_band


def radial_spacing(radius, *, dr, r_lo, r_hi, ratio, dr_max, inner_factor=3.0) -> np.ndarray:
    """Cell widths on [0, R_s]: fine ``dr`` on the rim band [r_lo, r_hi], graded on both sides."""
    r_lo, r_hi, n_band, width = _band(radius, dr, r_lo, r_hi)
    if n_band > MAX_GRADED_CELLS:
        raise ParameterError("dr", dr, f"a spacing giving at most {MAX_GRADED_CELLS:,} cells on the band "
                             f"[{r_lo:g}, {r_hi:g}]")
    band = np.full(n_band, width)
    inner = graded(band[0], r_lo, ratio, inner_factor * dr)[::-1] if r_lo > 0 else np.zeros(0)
    outer = graded(band[-1], radius - r_hi, ratio, dr_max)
    return np.concatenate([inner, band, outer])


def radial_count(radius, *, dr, r_lo, r_hi, ratio, dr_max, inner_factor=3.0) -> int:
    """Upper bound (at most 8 above) of ``len(radial_spacing(...))``, from the arguments alone (no allocation).

    >>> kw = dict(dr=0.1, r_lo=0.9, r_hi=4.0, ratio=1.15, dr_max=1.0)
    >>> 0 <= radial_count(22.5, **kw) - len(radial_spacing(22.5, **kw)) <= 8
    True
    """
    r_lo, r_hi, n_band, width = _band(radius, dr, r_lo, r_hi)
    inner = graded_count(width, r_lo, ratio, inner_factor * dr) if r_lo > 0 else 0
    return inner + n_band + graded_count(width, radius - r_hi, ratio, dr_max)


def depth_spacing(depth, *, dz, ratio, dz_max) -> np.ndarray:
    """Cell heights listed bottom (z = -H_s) to top (z = 0): ``dz`` at the surface, graded downwards."""
    return graded(min(dz, depth), depth, ratio, dz_max)[::-1]


def depth_count(depth, *, dz, ratio, dz_max) -> int:
    """Upper bound (at most 4 above) of ``len(depth_spacing(...))``, from the arguments alone (no allocation)."""
    return graded_count(min(dz, depth), depth, ratio, dz_max)


def _top_faces(mesh, axis):
    """Exterior faces at z = 0 (coordinate ``axis``), their cells, areas and centre distances."""
    fc = np.asarray(mesh.faceCenters.value)
    ext = np.asarray(mesh.exteriorFaces.value)
    # z = 0 to the round-off of the mesh's extent: FiPy's face positions are running sums of the cell
    # sizes from z = -H_s, off by up to ~1e-16 H_s per cell (1.9e-8 at H_s = 1e4 with 1e5 cells), while
    # the next faces down lie a whole top cell (>= H_s / 1e7 in any mesh that fits in memory) lower
    tol = 1e-9 * max(1.0, float(np.max(np.abs(fc[axis]))))
    faces = np.flatnonzero(ext & (np.abs(fc[axis]) < tol))
    cells = np.asarray(mesh.faceCellIDs[0])[faces].astype(int)
    areas = np.asarray(mesh._faceAreas)[faces]
    cc = np.asarray(mesh.cellCenters.value)
    dist = np.abs(fc[axis, faces] - cc[axis, cells])
    return faces, cells, areas, dist


def _smooth_step_integral(x, delta):
    """P(x) = integral of the smooth step H (3 s^2 - 2 s^3, s = (y/delta + 1)/2) from -inf to x.

    P is C2, P = 0 for x < -delta and P = x for x > delta, so a smeared disc keeps its exact area.
    """
    s = np.clip((x / delta + 1) / 2, 0.0, 1.0)
    return np.where(x > delta, x, 2 * delta * (s**3 - s**4 / 2))


def annulus_fraction(r0, r1, smear):
    """Covered fraction w(r_b) of the annuli [r0, r1] under a disc of radius r_b.

    The disc edge is smeared in u = r^2 by a C1 smooth step of half-width 2 r_b ``smear``
    (``smear`` = the fine spacing dr): w is then C2 in r_b, so the adaptive step does not
    stall at every cell edge the rim crosses, and the covered area is still pi r_b^2
    exactly. ``smear = 0`` gives the exact, kinked, area fraction.
    """
    u0, u1 = r0**2, r1**2

    def covered(r_b):
        if smear <= 0:
            rc = np.clip(r_b, r0, r1)
            return (rc**2 - u0) / (u1 - u0)
        ub, du = r_b**2, 2 * r_b * smear
        return (_smooth_step_integral(ub - u0, du) - _smooth_step_integral(ub - u1, du)) / (u1 - u0)
    return covered


def axisymmetric_geometry(radius, depth, *, dr, dz, r_lo, r_hi, ratio=1.15, dr_max=1.0, dz_max=0.25,
                          inner_factor=3.0, smear=None) -> Geometry:
    """Axisymmetric (r, z) `CylindricalGrid2D` of the agar cylinder [0, R_s] x [-H_s, 0]."""
    from fipy import CylindricalGrid2D

    _check_spacing(dr, dz, ratio)
    hr = radial_spacing(radius, dr=dr, r_lo=r_lo, r_hi=r_hi, ratio=ratio, dr_max=dr_max,
                        inner_factor=inner_factor)
    hz = depth_spacing(depth, dz=dz, ratio=ratio, dz_max=dz_max)
    mesh = CylindricalGrid2D(dr=hr, dz=hz) + ((0.0,), (-depth,))
    faces, cells, areas, dist = _top_faces(mesh, 1)
    edges = np.concatenate([[0.0], np.cumsum(hr)])
    fx = np.asarray(mesh.faceCenters.value)[0, faces]
    idx = np.searchsorted(edges, fx) - 1
    r0, r1 = edges[idx], edges[idx + 1]
    return Geometry(mesh=mesh, kind="axisymmetric", volumes=np.asarray(mesh.cellVolumes),
                    active=np.ones(mesh.numberOfCells, bool), face_mask=np.ones(mesh.numberOfFaces),
                    cells=cells, areas=areas, distance=dist, covered=annulus_fraction(r0, r1, dr if smear is None else smear),
                    surface_r=fx, measure=2 * math.pi, rate_factor=1.0, r_limit=radius,
                    spacing={"r": hr, "z": hz})


def column_geometry(depth, *, dz, ratio=1.15, dz_max=0.25) -> Geometry:
    """The 1D vertical column z in [-H_s, 0] (`Grid1D`), fully covered at z = 0 (per unit area)."""
    from fipy import Grid1D

    _check_spacing(1.0, dz, ratio)
    hz = depth_spacing(depth, dz=dz, ratio=ratio, dz_max=dz_max)
    mesh = Grid1D(dx=hz) + ((-depth,),)
    faces, cells, areas, dist = _top_faces(mesh, 0)
    return Geometry(mesh=mesh, kind="column", volumes=np.asarray(mesh.cellVolumes),
                    active=np.ones(mesh.numberOfCells, bool), face_mask=np.ones(mesh.numberOfFaces),
                    cells=cells, areas=areas, distance=dist, covered=lambda r_b: np.ones(1),
                    surface_r=np.zeros(1), measure=1.0, rate_factor=None, r_limit=math.inf,
                    spacing={"z": hz})


def plane_geometry(radius, *, dr, r_lo, r_hi, ratio=1.15, dr_max=1.0, inner_factor=3.0, smear=None) -> Geometry:
    """Depth-averaged plane model: `CylindricalGrid1D` on [0, R_s], uptake in every cell (no elimination).

    The uptake per cell is w V J phi(c) with J = J_0/H_s (set by the caller).
    """
    from fipy import CylindricalGrid1D

    _check_spacing(dr, 1.0, ratio)
    hr = radial_spacing(radius, dr=dr, r_lo=r_lo, r_hi=r_hi, ratio=ratio, dr_max=dr_max,
                        inner_factor=inner_factor)
    mesh = CylindricalGrid1D(dr=hr)
    edges = np.concatenate([[0.0], np.cumsum(hr)])
    vol = np.asarray(mesh.cellVolumes)
    n = mesh.numberOfCells
    return Geometry(mesh=mesh, kind="plane", volumes=vol, active=np.ones(n, bool),
                    face_mask=np.ones(mesh.numberOfFaces), cells=np.arange(n), areas=vol.copy(),
                    distance=np.zeros(n), covered=annulus_fraction(edges[:-1], edges[1:], dr if smear is None else smear),
                    surface_r=np.asarray(mesh.cellCenters.value)[0], measure=2 * math.pi,
                    rate_factor=1.0, r_limit=radius, spacing={"r": hr})


def _quarter_area(x, y, R):
    """Area of the disc x^2 + y^2 <= R^2 inside [0, x] x [0, y] (x, y >= 0)."""
    x = np.minimum(x, R)
    y = np.minimum(y, R)
    ts = np.sqrt(np.maximum(R**2 - y**2, 0.0))
    ts = np.minimum(ts, x)
    g = lambda t: 0.5 * (t * np.sqrt(np.maximum(R**2 - t**2, 0.0)) + R**2 * np.arcsin(np.clip(t / R, -1, 1)))
    return y * ts + g(x) - g(ts)


def disc_rectangle_area(x0, x1, y0, y1, R):
    """Exact area of the disc of radius R (centre 0) inside rectangles [x0, x1] x [y0, y1] in x, y >= 0.

    >>> round(float(disc_rectangle_area(0, 2, 0, 2, 1.0)), 12) == round(math.pi / 4, 12)
    True
    """
    if R <= 0:
        return np.zeros_like(np.asarray(x0, float))
    F = lambda x, y: _quarter_area(x, y, R)
    return F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0)


def box_geometry(radius, depth, *, dr, dz, r_lo, r_hi, ratio=1.2, dr_max=2.0, dz_max=0.5,
                 inner_factor=3.0, smear=None) -> Geometry:
    """Genuinely 3D quarter cylinder on a `Grid3D` box [0, R_s]^2 x [-H_s, 0] (no symmetry of the solution assumed
    beyond the two mirror planes x = 0, y = 0 of the scene).

    The curved wall r = R_s is made by zeroing the diffusivity on every face whose
    neighbouring cells lie on different sides of it (cells with centres outside are
    inactive: disconnected and excluded from totals).
    """
    from fipy import Grid3D

    _check_spacing(dr, dz, ratio)
    hx = radial_spacing(radius, dr=dr, r_lo=r_lo, r_hi=r_hi, ratio=ratio, dr_max=dr_max,
                        inner_factor=inner_factor)
    hz = depth_spacing(depth, dz=dz, ratio=ratio, dz_max=dz_max)
    mesh = Grid3D(dx=hx, dy=hx, dz=hz) + ((0.0,), (0.0,), (-depth,))
    cc = np.asarray(mesh.cellCenters.value)
    active = np.hypot(cc[0], cc[1]) < radius
    fci = np.asarray(mesh.faceCellIDs.filled(-1))
    a0 = active[fci[0]]
    a1 = np.where(fci[1] >= 0, active[np.maximum(fci[1], 0)], a0)
    face_mask = (a0 & a1).astype(float)
    faces, cells, areas, dist = _top_faces(mesh, 2)
    keep = active[cells]
    faces, cells, areas, dist = faces[keep], cells[keep], areas[keep], dist[keep]
    vx = np.asarray(mesh.vertexCoords)
    fv = np.asarray(mesh.faceVertexIDs)[:, faces]
    xs, ys = vx[0][fv], vx[1][fv]
    x0, x1, y0, y1 = xs.min(0), xs.max(0), ys.min(0), ys.max(0)
    fc = np.asarray(mesh.faceCenters.value)[:, faces]
    smear = dr if smear is None else smear
    # the same smeared edge as the axisymmetric mesh: w = int A(u') H'(u_b - u') du' / A_face,
    # by 8-point Gauss-Legendre quadrature over the kernel H' = 3 (1 - y^2) / (4 du), |y| < 1
    xg, wg = np.polynomial.legendre.leggauss(8)
    kern = wg * 0.75 * (1 - xg**2)
    kern /= kern.sum()
    face_area = (x1 - x0) * (y1 - y0)

    def covered(r_b):
        if smear <= 0:
            return disc_rectangle_area(x0, x1, y0, y1, r_b) / face_area
        ub, du = r_b**2, 2 * r_b * smear
        acc = 0.0
        for y, q in zip(xg, kern):
            acc = acc + q * disc_rectangle_area(x0, x1, y0, y1, math.sqrt(max(ub + du * y, 0.0)))
        return acc / face_area

    return Geometry(mesh=mesh, kind="box", volumes=np.asarray(mesh.cellVolumes), active=active,
                    face_mask=face_mask, cells=cells, areas=areas, distance=dist,
                    covered=covered,
                    surface_r=np.hypot(fc[0], fc[1]), measure=4.0, rate_factor=4.0 / (2 * math.pi),
                    r_limit=radius, spacing={"x": hx, "y": hx, "z": hz})
