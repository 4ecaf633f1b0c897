"""Bad input never runs: every flag is checked before any work, with exit code 2, a one-line
message naming the flag, and nothing written (the reliability issue's table, > 60 cases).

The cases run the command line in-process (`comparisons.cli.main`): validation happens before
any heavy import, so the whole table costs a few seconds.
"""

from __future__ import annotations

import pytest

from comparisons.cli import main

# (solver or command, arguments, the flag the message must name)
LAGRANGIAN = [
    (["--friction", "-1"], "--friction"),
    (["--friction", "nan"], "--friction"),
    (["--friction", "inf"], "--friction"),
    (["--friction", "0"], "--friction"),
    (["--kinematic", "--friction", "20"], "--friction"),
    (["--kinematic", "--compressible", "0.3"], "--compressible"),
    (["--kinematic", "--critical-stress", "5"], "--critical-stress"),
    (["--compressible", "0.5"], "--compressible"),
    (["--compressible", "0"], "--compressible"),
    (["--compressible", "-0.1"], "--compressible"),
    (["--compressible", "nan"], "--compressible"),
    (["--critical-stress", "0"], "--critical-stress"),
    (["--critical-stress", "-1"], "--critical-stress"),
    (["--critical-stress", "nan"], "--critical-stress"),
    (["--closure", "si"], "--closure"),  # no wrinkling without --critical-stress
    (["--critical-stress", "9", "--closure", "fenics"], "--closure"),
    (["--nodes", "2"], "--nodes"),
    (["--nodes", "10000000"], "--nodes"),  # memory estimate above the budget
    (["--nodes", "abc"], "--nodes"),
    (["--grading", "0.5"], "--grading"),
    (["--rtol", "0"], "--rtol"),
    (["--rtol", "1"], "--rtol"),
    (["--rtol", "nan"], "--rtol"),
    (["--tau-end", "0"], "--tau-end"),
    (["--tau-end", "-1"], "--tau-end"),
    (["--tau-end", "1000"], "--tau-end"),
    (["--save-every", "0"], "--save-every"),
    (["--save-every", "10"], "--save-every"),
    (["--fixed-step", "1e-9"], "--fixed-step"),  # step count above the limit
    (["--fixed-step", "0"], "--fixed-step"),
    (["--no-such-flag"], "--no-such-flag"),
    (["--plasticity", "plastic"], "--plasticity"),
    (["--yield-stress", "0.2"], "--yield-stress"),          # plastic flags need --plasticity
    (["--plastic-modulus", "0.1"], "--plastic-modulus"),
    (["--hardening-exponent", "2"], "--hardening-exponent"),
    (["--plasticity", "von-mises", "--yield-stress", "0"], "--yield-stress"),
    (["--plasticity", "von-mises", "--yield-stress", "-1"], "--yield-stress"),
    (["--plasticity", "von-mises", "--yield-stress", "nan"], "--yield-stress"),
    (["--plasticity", "deformation", "--hardening-exponent", "1"], "--hardening-exponent"),
    (["--plasticity", "deformation", "--hardening-exponent", "1000"], "--hardening-exponent"),
    (["--plasticity", "von-mises", "--plastic-modulus", "0"], "--plastic-modulus"),
    (["--plasticity", "von-mises", "--plastic-modulus", "1.5"], "--plastic-modulus"),
    (["--plasticity", "von-mises", "--hardening-exponent", "2"], "--hardening-exponent"),
    (["--plasticity", "deformation", "--plastic-modulus", "0.1"], "--plastic-modulus"),
    (["--plasticity", "von-mises", "--compressible", "0.3"], "--compressible"),
    (["--plasticity", "von-mises", "--critical-stress", "2"], "--critical-stress"),
    (["--kinematic", "--plasticity", "von-mises"], "--plasticity"),
]
EULERIAN = [
    (["--cells", "4"], "--cells"),
    (["--cells", "10000000"], "--cells"),
    (["--grid", "cartesian", "--cells", "100000"], "--cells"),
    (["--grid", "hexagonal"], "--grid"),
    (["--method", "explicit"], "--dt"),
    (["--method", "explicit", "--dt", "1e-9"], "--dt"),
    (["--method", "explicit", "--dt", "0"], "--dt"),
    (["--dt", "0.01"], "--dt"),
    (["--method", "explicit", "--dt", "0.001", "--rtol", "1e-3"], "--rtol"),
    (["--method", "runge-kutta", "--atol", "1e-6"], "--atol"),
    (["--rtol", "0"], "--rtol"),
    (["--rtol", "-1"], "--rtol"),
    (["--rtol", "nan"], "--rtol"),
    (["--atol", "0"], "--atol"),
    (["--interface-width", "-1"], "--interface-width"),
    (["--interface-width", "0"], "--interface-width"),
    (["--domain", "0"], "--domain"),
    (["--domain", "-5"], "--domain"),
    (["--friction", "-1"], "--friction"),
    (["--grid", "cartesian", "--friction", "0"], "--friction"),
    (["--tau-end", "0"], "--tau-end"),
    (["--save-every", "-1"], "--save-every"),
    (["--method", "Euler"], "--method"),
]
NUTRIENT3D = [
    (["--dr", "100"], "--dr"),
    (["--dz", "10"], "--dz"),
    (["--dr", "0"], "--dr"),
    (["--dz", "0"], "--dz"),
    (["--dr", "-1"], "--dr"),
    (["--ratio", "0"], "--ratio"),
    (["--ratio", "3"], "--ratio"),
    (["--rtol", "0"], "--rtol"),
    (["--rtol", "nan"], "--rtol"),
    (["--model", "A", "--diffusivity", "-1"], "--diffusivity"),
    (["--diffusivity", "0"], "--diffusivity"),
    (["--friction", "-1"], "--friction"),  # nutrient3d has no friction (kinematic biofilm)
    (["--model", "1d", "--dr", "0.05"], "--dr"),
    (["--model", "B", "--nodes", "41"], "--nodes"),
    (["--model", "A", "--mesh", "box"], "--mesh"),
    (["--model", "plane", "--dz", "0.01"], "--dz"),
    (["--model", "A", "--radius", "10"], "--radius"),
    (["--model", "1d", "--radius", "10"], "--radius"),
    (["--radius", "0.5"], "--radius"),
    (["--depth", "0"], "--depth"),
    (["--half-rate", "0"], "--half-rate"),
    (["--uptake", "-1"], "--uptake"),
    (["--tau-end", "nan"], "--tau-end"),
    (["--model", "D"], "--model"),
]
CASES = ([pytest.param(["run", "lagrangian", *a], f, id=f"lagrangian{' '.join(a)}") for a, f in LAGRANGIAN]
         + [pytest.param(["run", "eulerian", *a], f, id=f"eulerian{' '.join(a)}") for a, f in EULERIAN]
         + [pytest.param(["run", "nutrient3d", *a], f, id=f"nutrient3d{' '.join(a)}") for a, f in NUTRIENT3D])


def _call(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors (unknown flag, bad type or choice)
        code = exc.code
    return code, capsys.readouterr().err


def _files(folder):
    return sorted(p.name for p in folder.rglob("*"))


def test_the_table_is_large_enough():
    assert len(CASES) + len(FIGURE_CASES) + len(OUTPUT_CASES) >= 60


@pytest.mark.parametrize("argv, flag", CASES)
def test_bad_option_is_refused_before_any_work(argv, flag, tmp_path, capsys):
    out = tmp_path / "res" / "x.nc"
    code, err = _call([*argv, "--out", str(out), "--no-progress"], capsys)
    assert code == 2, err
    assert flag in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 2, err
    assert _files(tmp_path) == [], "nothing may be written"


def _output_cases(tmp):
    (tmp / "adir").mkdir()
    (tmp / "afile").write_text("x")
    return {"proc": "/proc/x.nc", "directory": str(tmp / "adir"), "parent-is-file": str(tmp / "afile" / "x.nc")}


OUTPUT_CASES = [(s, k) for s in ("lagrangian", "eulerian", "nutrient3d") for k in ("proc", "directory",
                                                                                   "parent-is-file")]


@pytest.mark.parametrize("solver, kind", OUTPUT_CASES)
def test_unwritable_output_is_refused_before_the_solve(solver, kind, tmp_path, capsys):
    paths = _output_cases(tmp_path)
    before = _files(tmp_path)
    code, err = _call(["run", solver, "--out", paths[kind], "--no-progress"], capsys)
    assert code == 2 and "--out" in err and "Traceback" not in err, err
    assert _files(tmp_path) == before


FIGURE_CASES = [
    pytest.param(["figure", "no-such-figure"], "unknown figure", id="unknown"),
    pytest.param(["figure", "s2", "--calibrate"], "--calibrate", id="calibrate-not-s3"),
    pytest.param(["figure"], "name a figure", id="no-name"),
    pytest.param(["run"], "name a solver", id="no-solver"),
    pytest.param(["figure", "fig2", "--out", "/proc/figs"], "--out", id="proc"),
]


@pytest.mark.parametrize("argv, text", FIGURE_CASES)
def test_bad_figure_command(argv, text, capsys):
    code, err = _call(argv, capsys)
    assert code == 2 and text in err, err


def test_figure_output_folder_that_is_a_file(tmp_path, capsys):
    f = tmp_path / "figs"
    f.write_text("not a folder")
    code, err = _call(["figure", "fig2", "--quick", "--out", str(f)], capsys)
    assert code == 2 and "--out" in err
    assert f.read_text() == "not a folder"


def test_dr_message_names_the_value_typed(tmp_path, capsys):
    code, err = _call(["run", "nutrient3d", "--dr", "-1", "--out", str(tmp_path / "x.nc")], capsys)
    assert code == 2 and "--dr = -1.0" in err


def test_metadata_records_what_ran(tmp_path):
    """The kinematic mode runs friction-free, and its file says so (it used to say friction = 20)."""
    from chemomech import ModelParameters
    from lagrangian import solve

    ds = solve(ModelParameters(friction=20.0), kinematic=True, tau_end=0.2, save_every=0.1, nodes=11)
    assert ds.attrs["friction"] == 0.0 and ds.attrs["kinematic"] == 1


def test_agar_radius_must_exceed_the_inoculum_and_nothing_more():
    """AgarParameters.radius (units R_b0): the agar must be wider than the initial biofilm (radius 1),
    and any wider agar is accepted: 1.0 is refused naming the parameter, 1.05 is a valid plate."""
    from chemomech import AgarParameters, ParameterError

    with pytest.raises(ParameterError, match="radius"):
        AgarParameters(radius=1.0)
    assert AgarParameters(radius=1.05).radius == 1.05
