"""nutrient3d refuses what it cannot run before it allocates anything (issue 29, items 2 and 6).

Each reproduction of the issue is a case here. The mesh builders and the stepper are replaced by a
tripwire, so a refusal that comes only after a mesh was built -- the old order: the coarse pre-run,
then the run's mesh, then the memory check -- fails the test instead of allocating (the issue's
``--radius 1e6`` grew to 24 GB that way). The estimates themselves (`nutrient3d.meshes.graded_count`,
`radial_count`, `depth_count`) are checked against the meshes they stand for, and the vectorised
`graded` against the plain loop it replaced, bit for bit.
"""

from __future__ import annotations

import itertools
import signal

import numpy as np
import pytest

from chemomech import AGAR_MODELS, ParameterError
from comparisons.cli import main


class _Built(AssertionError):
    """A mesh or stepper was made before the refusal."""


@pytest.fixture
def tripwire(monkeypatch):
    """Every mesh builder and the stepper of `nutrient3d.models` raise `_Built` if called."""
    import nutrient3d.models as models

    def trip(name):
        def built(*args, **kwargs):
            raise _Built(f"{name} was called before the refusal")
        return built

    for name in ("axisymmetric_geometry", "plane_geometry", "column_geometry", "box_geometry", "NutrientStepper"):
        monkeypatch.setattr(models, name, trip(name))


#: (arguments of ``biofilm run nutrient3d``, the flag the message names); the issue's reproductions
REFUSED = [
    (["--model", "C", "--radius", "1e6", "--tau-end", "0.1"], "--radius"),     # grew to 24 GB
    (["--model", "1d", "--dz", "1e-9", "--ratio", "1"], "--dz"),               # looped in meshes.graded
    (["--model", "plane", "--dr", "1e-7", "--ratio", "1"], "--dr"),            # looped in meshes.graded
    (["--dr", "1e-5", "--dz", "1e-5", "--ratio", "1"], "--dr"),                # raw MemoryError (314 GiB)
    (["--depth", "1e6"], "--depth"),                                           # minutes, then the memory check
    (["--depth", "1e-9"], "--depth"),
    (["--model", "1d", "--depth", "1e-9"], "--depth"),                         # minutes of stepping
    (["--model", "plane", "--depth", "1e-9"], "--depth"),
    (["--half-rate", "1e-300"], "--half-rate"),                                # 'Factor is exactly singular'
    (["--model", "1d", "--half-rate", "1e-300"], "--half-rate"),
    (["--model", "plane", "--half-rate", "1e-300"], "--half-rate"),            # 'time step fell to 3e-13'
]


def _run(argv, tmp_path, capsys):
    out = tmp_path / "res" / "x.nc"
    code = main(["run", "nutrient3d", *argv, "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err
    return code, err, out


@pytest.mark.parametrize("argv, flag", REFUSED, ids=[" ".join(a) for a, _ in REFUSED])
def test_refused_before_any_mesh_is_built(argv, flag, tmp_path, capsys, tripwire):
    code, err, out = _run(argv, tmp_path, capsys)
    assert code == 2, err
    assert flag in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert not out.parent.exists()


def test_memory_budget_protects_before_the_pre_run(tmp_path, capsys, tripwire, monkeypatch):
    """``BIOFILM_MEMORY_GB`` refuses the default run before its coarse pre-run (it was checked after it)."""
    monkeypatch.setenv("BIOFILM_MEMORY_GB", "1e-5")  # 10 kB: below any mesh
    code, err, _ = _run(["--model", "C"], tmp_path, capsys)
    assert code == 2 and "BIOFILM_MEMORY_GB" in err and "--dr" in err, err
    import nutrient3d as n3

    for call in (lambda: n3.solve_axisymmetric(AGAR_MODELS["C"]), lambda: n3.solve_plane(AGAR_MODELS["B"]),
                 lambda: n3.solve_column(AGAR_MODELS["C"]), lambda: n3.solve_box(AGAR_MODELS["C"])):
        with pytest.raises(ParameterError, match="GiB"):
            call()


def _graded_loop(h0, length, ratio, h_max):
    """`graded` as it was written before it was vectorised (the readable reference)."""
    if length <= 0:
        return np.zeros(0)
    if h0 >= length:
        return np.array([float(length)])
    sizes, total, h = [], 0.0, h0
    while total < length * (1 - 1e-12):
        sizes.append(h)
        total += h
        h = min(h * ratio, h_max)
    sizes = np.asarray(sizes)
    if len(sizes) > 2 and total - length > 0.5 * sizes[-1]:
        sizes = sizes[:-1]
    rest = sizes[1:]
    return np.concatenate([[h0], rest * ((length - h0) / rest.sum())])


def test_graded_is_the_loop_bit_for_bit_and_its_count_bounds_it():
    from nutrient3d.meshes import graded, graded_count

    for h0, length, ratio, h_max in itertools.product((1e-4, 0.00625, 0.08, 0.25, 1.3), (0.05, 0.9, 3.0, 21.6),
                                                      (1.0, 1.04, 1.15, 1.3, 2.0), (0.02, 0.25, 1.0, 3.0)):
        ref = _graded_loop(h0, length, ratio, h_max)
        got = graded(h0, length, ratio, h_max)
        assert got.shape == ref.shape and np.array_equal(got, ref), (h0, length, ratio, h_max)
        assert 0 <= graded_count(h0, length, ratio, h_max) - len(ref) <= 4, (h0, length, ratio, h_max)


def test_graded_refuses_a_count_instead_of_looping():
    """3e9 cells of 1e-9 over a depth of 3 (``--dz 1e-9 --ratio 1``): refused at once, not looped over."""
    from nutrient3d.meshes import graded, graded_count

    assert graded_count(1e-9, 3.0, 1.0, 0.25) == pytest.approx(3e9, rel=1e-9)
    old = signal.signal(signal.SIGALRM, lambda *a: pytest.fail("graded looped over 3e9 cells"))
    signal.alarm(20)
    try:
        with pytest.raises(ParameterError, match="cells"):
            graded(1e-9, 3.0, 1.0, 0.25)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    # a long uniform tail is built without overflow in the geometric part (4e6 cells of a 1e6 deep block)
    h = graded(0.08, 1e6, 1.15, 0.25)
    assert len(h) <= graded_count(0.08, 1e6, 1.15, 0.25) and h.sum() == pytest.approx(1e6, rel=1e-12)


@pytest.mark.parametrize("radius, dr, band, ratio, dr_max, inner", [
    (22.5, 0.1, (0.9, 4.3), 1.15, 1.0, 2.0), (22.5, 0.0125, (0.9, 2.5), 1.15, 1.0, 1.0),
    (22.5, 0.4, (0.9, 11.25), 1.15, 1.0, 3.0), (5.0, 0.05, (0.0, 2.0), 1.0, 0.5, 1.0),
    (22.5, 0.025, (0.9, 23.0), 1.08, 0.5, 2.0)])
def test_counts_bound_the_meshes_they_estimate(radius, dr, band, ratio, dr_max, inner):
    from nutrient3d.meshes import depth_count, depth_spacing, radial_count, radial_spacing

    kw = dict(dr=dr, r_lo=band[0], r_hi=band[1], ratio=ratio, dr_max=dr_max, inner_factor=inner)
    n = len(radial_spacing(radius, **kw))
    assert n <= radial_count(radius, **kw) <= n + 8
    for depth, dz, dz_max in ((3.0, 0.08, 0.25), (0.05, 0.00625, 0.25), (3.0, 0.015, 0.05)):
        m = len(depth_spacing(depth, dz=dz, ratio=ratio, dz_max=dz_max))
        assert m <= depth_count(depth, dz=dz, ratio=ratio, dz_max=dz_max) <= m + 4


def test_deep_agar_keeps_its_uptake_surface():
    """At H_s = 1e4 the mesh's top face sat 1.7e-9 off z = 0 (a running sum of 1e4 cells; 3.9e-12 at
    H_s = 300 already) and the surface, found to 1e-12, was lost: no uptake element, an IndexError after
    the run. The tolerance follows the mesh's extent."""
    from nutrient3d.meshes import column_geometry

    g = column_geometry(1e4, dz=0.1, ratio=1.15, dz_max=1.0)
    assert len(g.cells) == 1 and g.cells[0] == len(g.spacing["z"]) - 1


def test_diffusion_matrix_is_linear_in_the_diffusivity():
    """The diffusion matrix is taken from FiPy with no cell term (it was the difference of a matrix with
    the cell term V lhs and that term): at D = 1e-12 it is 1e-12 times the matrix at D = 1, where the
    difference kept round-off of V lhs ~ 1e-17 against entries ~ 1e-11 and failed its own check."""
    from nutrient3d.meshes import axisymmetric_geometry, column_geometry
    from nutrient3d.stepper import NutrientStepper

    for g in (column_geometry(3.0, dz=0.1), axisymmetric_geometry(22.5, 3.0, dr=0.2, dz=0.16, r_lo=0.9, r_hi=2.0)):
        unit = NutrientStepper(g, AGAR_MODELS["C"].replace(diffusivity=1.0)).L_D
        small = NutrientStepper(g, AGAR_MODELS["C"].replace(diffusivity=1e-12)).L_D
        assert abs(small - 1e-12 * unit).max() <= 1e-12 * 1e-12 * abs(unit).max()


def test_small_diffusivity_runs_and_starves_the_biofilm(tmp_path, capsys):
    """``--model 1d --diffusivity 1e-12`` ended in 'FiPy diffusion matrix does not annihilate constants'.
    It runs: no nutrient reaches the surface (flux <= D c / d ~ 2e-11), so r_b stays 1 to ~1e-10."""
    from chemomech.results import read_result

    code, err, out = _run(["--model", "1d", "--diffusivity", "1e-12", "--tau-end", "0.5"], tmp_path, capsys)
    assert code == 0, err
    ds = read_result(out)
    assert float(ds.r_b[-1]) - 1.0 < 1e-9
    total = ds.nutrient_total + ds.uptake_total
    assert float(abs(total / ds.attrs["initial_total"] - 1).max()) < 1e-12


def test_api_refuses_the_physics_floors():
    import nutrient3d as n3

    with pytest.raises(ParameterError, match="half_rate"):
        n3.solve_column(AGAR_MODELS["C"].replace(half_rate=1e-300))
    with pytest.raises(ParameterError, match="depth"):
        n3.solve_plane(AGAR_MODELS["B"].replace(depth=1e-9))
