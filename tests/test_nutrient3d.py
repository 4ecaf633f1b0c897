"""nutrient3d: conservation, limits, analytic solutions, the 3D check and bad input (docs/model.md section 5).

Every tolerance below is derived in the test's docstring; measured values are printed
(``pytest -s``) so the report can quote them.
"""

import math

import numpy as np
import pytest

from chemomech import AGAR_MODELS, AgarParameters, ConvergenceError, ParameterError
import nutrient3d as n3
from nutrient3d.analysis import collapse_residual, linear_uptake_profile, linear_uptake_surface, local_slope
from nutrient3d.meshes import axisymmetric_geometry, disc_rectangle_area
from nutrient3d.stepper import NutrientStepper, surface_elimination

B, C = AGAR_MODELS["B"], AGAR_MODELS["C"]


@pytest.mark.parametrize("name", ["B", "C"])
def test_conservation(name):
    """Nutrient in the agar + cumulative uptake = initial nutrient, to 1e-8 relative (BDF2 bookkeeping)."""
    p = AGAR_MODELS[name]
    ds = n3.solve_axisymmetric(p, tau_end=2.0, save_every=0.25, dr=0.1, dz=p.depth / 6 if name == "B" else 0.04)
    m0 = ds.attrs["initial_total"]
    err = np.abs(ds.nutrient_total + ds.uptake_total - m0) / m0
    print(f"{name}: max relative conservation error {float(err.max()):.2e}, uptake {float(ds.uptake_total[-1]):.4g}")
    assert float(ds.uptake_total[-1]) > 1e-3 * m0          # the sink really acts
    assert float(err.max()) < 1e-8


def test_surface_elimination_balance():
    """The eliminated surface value satisfies D (c_P - c_s)/d = J_0 phi(c_s); G' matches a difference quotient."""
    cp = np.linspace(0, 1.5, 31)
    d = np.full_like(cp, 0.01)
    s, G, dG = surface_elimination(cp, d, 2 / 3, 2.2, 0.4)
    assert np.allclose(2 / 3 * (cp - s) / 0.01, 2.2 * s / (0.4 + s), rtol=1e-12, atol=1e-14)
    assert np.allclose(G, 2.2 * s / (0.4 + s))
    e = 1e-7
    _, Gp, _ = surface_elimination(cp[1:] + e, d[1:], 2 / 3, 2.2, 0.4)
    _, Gm, _ = surface_elimination(cp[1:] - e, d[1:], 2 / 3, 2.2, 0.4)
    assert np.allclose(dG[1:], (Gp - Gm) / (2 * e), rtol=1e-6)


def test_covered_fraction_exact_area():
    """Covered fractions integrate to the disc area pi r_b^2 exactly, also with the smeared edge."""
    g = axisymmetric_geometry(22.5, 3.0, dr=0.05, dz=0.02, r_lo=0.9, r_hi=3.0)
    for rb in (1.0, 1.234, 2.71):
        for smear in (0.0, 0.05):
            g2 = axisymmetric_geometry(22.5, 3.0, dr=0.05, dz=0.02, r_lo=0.9, r_hi=3.0, smear=smear)
            area = 2 * math.pi * np.sum(g2.covered(rb) * g2.areas)
            assert area == pytest.approx(math.pi * rb**2, rel=1e-12)
    assert float(disc_rectangle_area(0.0, 3.0, 0.0, 3.0, 1.7)) == pytest.approx(math.pi * 1.7**2 / 4, rel=1e-12)
    parts = sum(float(disc_rectangle_area(x, x + 0.5, y, y + 0.5, 1.3)) for x in np.arange(0, 2, 0.5)
                for y in np.arange(0, 2, 0.5))
    assert parts == pytest.approx(math.pi * 1.3**2 / 4, rel=1e-12)


def test_fast_path_matches_fipy_solve():
    """The reused FiPy-assembled matrix (fast path) and FiPy's own eq.solve give the same run.

    Both solve the same linear systems to 1e-12; sweeps stop once the Newton change is below
    newton_tol = 1e-5, leaving a quadratic remainder ~1e-10 per step: hence 1e-8 over the run.
    """
    p = C
    kw = dict(tau_end=0.3, save_every=0.1, dr=0.2, dz=0.1, r_band=(0.9, 1.5))
    a = n3.solve_axisymmetric(p, assembly="matrix", **kw)
    b = n3.solve_axisymmetric(p, assembly="fipy", **kw)
    assert a.attrs["stats_steps"] == b.attrs["stats_steps"]
    assert np.max(np.abs(a.c.values - b.c.values)) < 1e-8
    assert np.max(np.abs(a.r_b.values - b.r_b.values)) < 1e-8


def test_first_step_changes_c():
    """docs/model.md section 13 pitfall guard: every solve changes c (here: the first sweep moves the surface cell)."""
    g = axisymmetric_geometry(C.radius, C.depth, dr=0.2, dz=0.1, r_lo=0.9, r_hi=1.5)
    st = NutrientStepper(g, C, tol=1e-3, backend="fipy")
    res = st.run(1e-3, [0.0, 1e-3])
    top = g.cells[0]
    assert res["c"][-1][top] < 1 - 1e-4


def test_thin_limit_plane_model():
    r"""Thin agar B against the depth-averaged plane model, three thicknesses at fixed Q_0 = J_0/H_s.

    Past a few H_s^2/D the vertical profile is quasi-steady: the flux falls linearly from
    J_0 phi at z = 0 to 0 at z = -H_s, so the surface lies below the depth average by
    J_0 phi H_s/(3 D) <= Q_0 H_s^2/(3 D) (phi <= 1). That is the tolerance on
    |c_surface^B - c^plane| inside the biofilm for tau >= 5 H_s^2/D; the difference must also
    shrink as H_s^2 (by more than 2.5x per halving of H_s). Both use the same radial grid.
    """
    Q0, D = B.surface_uptake / B.depth, B.diffusivity
    diffs = []
    for H in (0.05, 0.025, 0.0125):
        p = B.replace(depth=H, surface_uptake=Q0 * H)
        # the same radial grid and tolerance in both (their default rows differ)
        kw = dict(tau_end=1.0, save_every=0.05, dr=0.05, ratio=1.08, inner_factor=2.0, rtol=2.5e-4, r_band=(0.9, 1.6))
        a = n3.solve_axisymmetric(p, dz=H / 8, **kw)
        b = n3.solve_plane(p, **kw)
        assert np.allclose(a.r.values, b.r.values)
        sel = a.tau >= 5 * H**2 / D
        d = float(np.abs(a.c_surface - b.c_surface).where(a.r < a.r_b).max("r")[sel].max())
        tol = Q0 * H**2 / (3 * D)
        print(f"H_s = {H}: max |c_B - c_plane| = {d:.3e} (bound {tol:.3e}); "
              f"|r_b diff| = {float(abs(a.r_b - b.r_b).max()):.2e}")
        assert d < tol
        diffs.append(d)
    assert diffs[0] / diffs[1] > 2.5 and diffs[1] / diffs[2] > 2.5


def test_deep_column_half_power_and_erf_collapse():
    r"""On a deep column (H_s = 150 >> sqrt(D tau) = 11.5 at tau = 200) c(0, tau) ~ tau^(-1/2).

    The slope of ln c(0) between tau = 100 and 200 must lie within 0.03 of -1/2 (SI IIE). The
    profiles collapse onto c_0 + (1 - c_0) erf(|z|/(2 sqrt(D tau))): for the linear regime c_0 << K
    reached here, the exact solution minus the collapse form is a difference of two terms each
    in [0, c_0] (see `analysis.linear_uptake_profile`), so the residual must be below c_0(tau).
    """
    p = C.replace(depth=150.0)
    ds = n3.solve_column(p, tau_end=200.0, save_every=10.0, dz_max=2.0, rtol=1e-4)
    c0 = ds.c_center.values
    tau = ds.tau.values
    slope = math.log(c0[20] / c0[10]) / math.log(2.0)
    print(f"deep column: slope over tau 100-200 = {slope:.4f}; local slopes "
          f"{np.round(local_slope(tau[1:], c0[1:])[[0, 9, 19]], 4)}")
    assert abs(slope + 0.5) < 0.03
    for k in (10, 20):
        res = collapse_residual(ds.z.values, ds.c.values[k, 0], c0[k], tau[k], p.diffusivity)
        print(f"  tau = {tau[k]:.0f}: c_0 = {c0[k]:.4g}, collapse residual {res:.3e}")
        assert res < c0[k]


@pytest.mark.slow  # full-resolution FiPy runs (20 s each)
def test_model_C_and_column_at_paper_depth_report():
    r"""H_s = 3 (the paper's block): measure the local slope over tau in [1, 5] and the collapse residual.

    Reported, not hidden: once sqrt(D tau) approaches H_s the block depletes from below and the
    1D decay is steeper than -1/2; lateral supply keeps the centre of C richer than the 1D column.
    Both effects are asserted as measured facts (either could fail).
    """
    d1 = n3.solve_column(C, tau_end=5.0, save_every=0.1)
    dc = n3.solve_axisymmetric(C, tau_end=5.0, save_every=0.1, dr=0.1, dz=0.04)
    for name, ds in (("1D", d1), ("C", dc)):
        sel = ds.tau >= 1.0
        s = local_slope(ds.tau[sel], ds.c_center[sel])
        prof = ds.c.isel(r=0)
        res = [collapse_residual(ds.z.values, prof.values[k], ds.c_center.values[k], float(ds.tau[k]),
                                 C.diffusivity) for k in range(10, 51, 10)]
        print(f"{name}: local slope over tau in [1, 5]: {s.min():.3f} .. {s.max():.3f}; "
              f"collapse residual at tau = 1..5: {np.round(res, 3)}")
        assert s[-1] < -0.55                 # steeper than -1/2 by tau = 5: depletion from below
        if name == "1D":
            assert s.max() < -0.5
    assert float(dc.c_center[-1]) > float(d1.c_center[-1])


def test_column_against_linear_uptake_solution():
    r"""c << K: the Monod flux is the linear flux h c (h = J_0/K), whose surface value is
    exp(h^2 tau/D) erfc(h sqrt(tau/D)). K = 1e6 makes the Monod deviation c/K <= 1e-6.
    Refining means halving every cell: dz -> dz/2 and (ratio - 1) -> (ratio - 1)/2 (halving dz
    alone keeps the graded bulk cells, and their error, unchanged). The error must fall by more
    than 2.5x (measured order ~1.6 on the graded mesh) and be below 2e-4 on the finer mesh.
    """
    h = 5.5
    p = AgarParameters(depth=10.0, half_rate=1e6, surface_uptake=h * 1e6)
    errs = []
    for dz, ratio in ((0.04, 1.2), (0.02, 1.1)):
        ds = n3.solve_column(p, tau_end=2.0, save_every=0.25, dz=dz, ratio=ratio, rtol=1e-5, dz_max=0.5)
        tau = ds.tau.values[1:]
        exact = linear_uptake_surface(tau, h, p.diffusivity)
        err = float(np.max(np.abs(ds.c_center.values[1:] - exact)))
        prof_err = float(np.max(np.abs(ds.c.values[-1, 0] - linear_uptake_profile(ds.z.values, 2.0, h, p.diffusivity))))
        print(f"dz = {dz}: max surface error {err:.2e}, profile error at tau = 2 {prof_err:.2e}")
        errs.append(err)
    assert errs[1] < 2e-4
    assert errs[0] / errs[1] > 2.5


@pytest.mark.slow  # the default suite keeps the same comparison in test_scene_checks.py (run_scene's check)
def test_axisymmetric_matches_3d_box():
    """Coarse 3D quarter box vs the axisymmetric model at the same spacing: their difference in r_b(1)
    and c(r, 0) inside the biofilm must be below the axisymmetric model's own discretisation
    difference, measured by halving dr and dz once."""
    kw = dict(tau_end=1.0, save_every=0.5, ratio=1.3, dr_max=3.0, dz_max=0.5, r_band=(0.8, 2.0))
    a1 = n3.solve_axisymmetric(C, dr=0.2, dz=0.1, **kw)
    a2 = n3.solve_axisymmetric(C, dr=0.1, dz=0.05, **kw)
    bx = n3.solve_box(C, tau_end=1.0, save_every=0.5, dr=0.2, dz=0.1, r_band=(0.8, 2.0))
    d_rb_disc = abs(float(a1.r_b[-1] - a2.r_b[-1]))
    d_rb_box = abs(float(a1.r_b[-1] - bx.r_b[-1]))
    cs = bx.c_surface.isel(tau=-1)
    rr = np.hypot(*np.meshgrid(bx.x.values, bx.y.values, indexing="ij"))
    inside = rr < float(bx.r_b[-1]) - 0.4
    box_vals = cs.values[inside]
    ax1 = np.interp(rr[inside], a1.r.values, a1.c_surface.isel(tau=-1).values)
    ax2 = np.interp(rr[inside], a2.r.values, a2.c_surface.isel(tau=-1).values)
    d_c_box, d_c_disc = np.max(np.abs(box_vals - ax1)), np.max(np.abs(ax1 - ax2))
    print(f"r_b(1): axi {float(a1.r_b[-1]):.5f}, box {float(bx.r_b[-1]):.5f}, refined axi {float(a2.r_b[-1]):.5f}; "
          f"|box - axi| = {d_rb_box:.2e} vs discretisation {d_rb_disc:.2e}; "
          f"c(r,0): {d_c_box:.2e} vs {d_c_disc:.2e}")
    assert d_rb_box < d_rb_disc
    assert d_c_box < d_c_disc


@pytest.mark.parametrize("field, value", [("depth", 0.0), ("depth", -1.0), ("radius", 0.8),
                                          ("surface_uptake", -0.1)])
def test_bad_parameters(field, value):
    with pytest.raises(ParameterError) as exc:
        C.replace(**{field: value})
    assert field in str(exc.value)


def test_bad_numerics():
    with pytest.raises(ParameterError):
        n3.solve_axisymmetric(C, dr=-0.1)
    with pytest.raises(ParameterError):
        n3.solve_axisymmetric(C, tau_end=-1.0)
    with pytest.raises(ParameterError):
        n3.solve(C, geometry="sphere")


def test_biofilm_outgrowing_the_block_stops():
    """A weakly consuming biofilm (J_0 = 0.01, r_b ~ e^(0.7 tau)) on a small block (R_s = 3) outgrows it
    before tau = 5: a clear ConvergenceError naming tau, nothing returned."""
    p = C.replace(radius=3.0, surface_uptake=0.01)
    with pytest.raises(ConvergenceError, match="outgrew"):
        n3.solve_axisymmetric(p, tau_end=5.0, dr=0.1, dz=0.05, r_band=(0.9, 3.0))


@pytest.mark.slow
def test_axisymmetric_matches_3d_box_refined():
    """Refining both meshes once (dr 0.2 -> 0.1, dz 0.1 -> 0.05) the box-axisymmetric gap in r_b(1)
    stays below the axisymmetric discretisation difference of the finer pair's own refinement
    (dr 0.1 -> 0.05) and below the coarse gap."""
    kw = dict(tau_end=1.0, save_every=0.5, ratio=1.3, dr_max=3.0, dz_max=0.5, r_band=(0.8, 2.0))
    gaps = []
    for dr, dz in ((0.2, 0.1), (0.1, 0.05)):
        a = n3.solve_axisymmetric(C, dr=dr, dz=dz, **kw)
        b = n3.solve_box(C, tau_end=1.0, save_every=0.5, dr=dr, dz=dz, r_band=(0.8, 2.0))
        gaps.append(abs(float(a.r_b[-1] - b.r_b[-1])))
    a3 = n3.solve_axisymmetric(C, dr=0.05, dz=0.025, **kw)
    disc = abs(float(a.r_b[-1] - a3.r_b[-1]))
    print(f"|box - axi| r_b(1): {gaps[0]:.2e} (dr 0.2), {gaps[1]:.2e} (dr 0.1); axi discretisation {disc:.2e}")
    assert gaps[1] < disc and gaps[1] < gaps[0]


@pytest.mark.slow  # full-resolution FiPy runs (20 s each)
def test_against_independently_measured_facts():
    """docs/model.md section 13 records values measured by an earlier, independent implementation at D = 1.733:
    model C c(0, 0, 1) = 0.3459 (with a tight solver tolerance); thin agar B r_b(5) = 3.1657 and the
    depth-averaged plane model 3.1669. Agreement to 1e-3 relative (their stated digits)."""
    from comparisons.agar import scene_numerics

    Bd, Cd = B.replace(diffusivity=1.733), C.replace(diffusivity=1.733)
    c = n3.solve_axisymmetric(Cd, tau_end=1.0, save_every=0.5, **scene_numerics("C"))
    b = n3.solve_axisymmetric(Bd, **scene_numerics("B", params=Bd))
    pl = n3.solve_plane(Bd, dr=0.0125, inner_factor=1.0, rtol=5e-5)
    print(f"D = 1.733: C c(0,0,1) = {float(c.c_center[-1]):.5f} (independent measurement 0.3459, docs/model.md section 13); B r_b(5) = {float(b.r_b[-1]):.5f} "
          f"(3.1657); plane r_b(5) = {float(pl.r_b[-1]):.5f} (3.1669)")
    assert float(c.c_center[-1]) == pytest.approx(0.3459, rel=1e-3)
    assert float(b.r_b[-1]) == pytest.approx(3.1657, rel=1e-3)
    assert float(pl.r_b[-1]) == pytest.approx(3.1669, rel=1e-3)
