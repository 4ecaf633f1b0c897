"""The Eulerian Cartesian default (issue 15): its table row, how the choice writes it, and its accuracy.

* the row of `eulerian.defaults.TABLE` is what the solver runs (spacing, interface width and, when
  the row names one, the transport scheme), and ``benchmarks/choose_defaults.py`` writes a chosen
  point's transport into the row;
* the ordering the family's choice rests on, coarse (tau 0-0.5, MUSCL at eps = dx against the
  Lagrangian solver): the r_b error falls with the spacing, and `comparisons.studies.eulerian_point` runs
  the Cartesian grid at the cell side it is given (the family's ``dx`` is the table's ``dr``);
* slow: the row meets the scene's target against the converged reference (tau 0-3, Lagrangian 801
  nodes). The row chosen by ``choose_defaults.py --models eulerian-cartesian --write`` (dr = eps = 0.1,
  MUSCL) scored 8.65e-3 there (`eulerian.defaults`); the earlier setting (dr 0.08, eps 1.6 dr, upwind)
  scored 1.29e-2, so the test fails should the table hold that row again.
"""

import importlib.util
from pathlib import Path

import pytest

from comparisons.figures.accuracy_cost import FAMILY_SPECS, table_row
from comparisons.studies import TARGETS, target_error

import eulerian.defaults as ed

KEY = "eulerian-cartesian"


def _choose_defaults():
    spec = importlib.util.spec_from_file_location(
        "choose_defaults", Path(__file__).resolve().parent.parent / "benchmarks" / "choose_defaults.py")
    cd = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cd)
    return cd


def test_cartesian_defaults_read_the_table_row():
    """Every key of the row (dr, eps_cells and a transport if it names one) is the solver's default."""
    row = ed.TABLE["cartesian"]
    for k, v in row.items():
        assert ed.DEFAULTS["cartesian"][k] == v, k
    assert ed.DEFAULTS["cartesian"]["transport"] in ed.TRANSPORTS
    from eulerian.solver import _defaults

    # the solver's numerics with nothing asked: the row's (an explicit transport still overrides)
    d = _defaults("cartesian", None)
    assert all(d[k] == v for k, v in row.items())
    other = next(t for t in ed.TRANSPORTS if t != ed.DEFAULTS["cartesian"]["transport"])
    assert _defaults("cartesian", other)["transport"] == other


def test_chosen_point_writes_its_transport_into_the_row(tmp_path):
    """A chosen Cartesian point of a named transport writes it into the row; the module reads it back."""
    cd = _choose_defaults()
    fam = FAMILY_SPECS[KEY]
    row = cd.new_row(fam, table_row(fam), dict(grid="cartesian", tau_end=3.0, dx=0.1, eps_factor=1.0,
                                               transport="muscl"))
    assert row["dr"] == 0.1 and row["eps_cells"] == 1.0 and row["transport"] == "muscl"
    # a point that names no transport ran with the row's own: the row keeps it
    keep = cd.new_row(fam, dict(table_row(fam), transport="upwind"), dict(dx=0.12, eps_factor=1.0))
    assert keep["transport"] == "upwind"
    import json

    f = tmp_path / "defaults.json"
    f.write_text(json.dumps({"rows": {"polar": dict(ed.TABLE["polar"])}}))
    assert cd.write_json_table(f, {"cartesian": row})
    table = json.loads(f.read_text())["rows"]
    defaults = {**dict(transport="upwind", dr=0.5), **table["cartesian"]}   # as eulerian.defaults reads it
    assert defaults["transport"] == "muscl" and defaults["dr"] == 0.1 and table["polar"] == ed.TABLE["polar"]


def test_family_ladder_has_muscl_and_upwind_and_the_row():
    """MUSCL (the second-order scheme the issue asks for) and upwind are both ladders of the family,
    and the table's row is one of its points (so the figure marks it)."""
    ladder, ref = FAMILY_SPECS[KEY].settings(False)
    assert {s.get("transport") for s in ladder} >= {"muscl", "upwind"}
    row = ed.TABLE["cartesian"]
    assert any(s["dx"] == row["dr"] and s["eps_factor"] == row["eps_cells"] for s in ladder)
    assert ref["tau_end"] == 3.0 and ref["nodes"] == 801
    # that exactly one ladder point is the row, transport included, is checked for every family by
    # tests/test_defaults.py::test_exactly_one_ladder_point_is_the_row; here: the other scheme at the row's
    # cells is not the row (a point naming its transport was never the row: the chosen MUSCL point ran twice)
    from comparisons.figures.accuracy_cost import _is_row, row_point

    fam = FAMILY_SPECS[KEY]
    row_in = row_point(fam)
    same_cells = [s for s in ladder if s["dx"] == row["dr"] and s["eps_factor"] == row["eps_cells"]]
    other = {"muscl": "upwind", "upwind": "muscl"}[ed.DEFAULTS["cartesian"]["transport"]]
    assert not any(_is_row(fam, dict(s, transport=other), row_in) for s in same_cells)


@pytest.mark.slow  # the compiled Cartesian kernel's cold compile (~13-17 s) is slow-only, as in
# tests/test_eulerian_cartesian.py: 15.4 s of the default suite's 141 s (cold, idle 2-core VM)
def test_cartesian_error_falls_with_the_spacing_coarse():
    """The coarse ordering (tau 0-0.5, where the r_b error is set by eps: MUSCL at eps = dx against the
    Lagrangian solver, 401 nodes): dx = 0.16 scores below dx = 0.2, by about the polar front's eps order.

    Measured (load average ~9): 2.87e-2 at dx = 0.2, 2.0e-2 at 0.16 (ratio 1.43; eps^1.9 gives 1.53).
    The bounds: a smaller error, and a ratio above 1.2 (an order ~0.8 or better; the first-order
    upwind late-time error is not in this span) and below 2 (order < 3: no lucky cancellation)."""
    from chemomech import ModelParameters
    from comparisons import studies
    from comparisons.predict import expected_radius
    from eulerian.domain import required_domain

    ref = studies.lagrangian_series(tau_end=0.5, nodes=401, rtol=1e-7)
    target = TARGETS[KEY]
    p = ModelParameters(friction=20.0)
    e = []
    for dx in (0.2, 0.16):
        run = studies.eulerian_point(dx=dx, eps_factor=1.0, tau_end=0.5, grid="cartesian", transport="muscl")
        # dx is the cell side (2 domain / cells), as the table's dr: the half side is the domain the run
        # needs plus 4 dx to within one cell, an even count (it was the polar count: cells of side 2 dx)
        half = required_domain(p, 0.5, dx, expected_radius(p, 0.5)) + 4 * dx
        assert run["cells"] % 2 == 0 and half <= run["cells"] * dx / 2 < half + dx
        e.append(target_error(target, run, ref))
    print(f"{KEY}: r_b error to tau 0.5, MUSCL eps = dx: dx 0.2 {e[0]:.2e}, dx 0.16 {e[1]:.2e}")
    assert e[1] < e[0]
    assert 1.2 < e[0] / e[1] < 2.0


@pytest.mark.slow  # the row's run to tau 3: ~1.4e3 s CPU at dr 0.1 on the 2-core machine (eulerian.defaults)
def test_cartesian_default_meets_its_target_against_the_converged_reference():
    """The table's row, run as the family runs it, meets the scene's target against the Lagrangian solver."""
    from comparisons import studies

    fam = FAMILY_SPECS[KEY]
    row = ed.TABLE["cartesian"]
    run = studies.eulerian_point(**fam.base, dx=row["dr"], eps_factor=row["eps_cells"],
                                 transport=ed.DEFAULTS["cartesian"]["transport"])
    err = target_error(TARGETS[KEY], run, studies.lagrangian_series(**fam.reference))
    print(f"{KEY}: default error {err:.2e} against the Lagrangian solver (target {TARGETS[KEY].bar:g})")
    assert err <= TARGETS[KEY].bar
