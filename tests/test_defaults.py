"""Every default is the cheapest setting that meets its scene's accuracy target (issue 15).

Three kinds of check:

* the code's defaults equal the tables ``benchmarks/choose_defaults.py`` writes
  (`nutrient3d.defaults.TABLE`, `lagrangian.defaults.TABLE`), every row is a point of its
  family's ladder (so the accuracy-cost figure marks it on the front), and the solvers, the
  figure scenes and the CLI read them (explicit settings still override);
* the target measure and the choice on synthetic data (analytic answers);
* per model, the default meets its target against the family's converged reference (slow:
  the reference runs take minutes), and a coarse default-suite version: against a reference
  with every cell halved and the tolerance / 8 over a shorter time, the default meets the
  target while the next coarser ladder point scores a larger error -- the same ordering the
  full check measures, so a later change that makes a default too coarse fails here too.
"""

import inspect
import math

import numpy as np
import pytest
from pathlib import Path

from comparisons.figures.accuracy_cost import FAMILY_SPECS, table_row
from comparisons.studies import TARGETS, Target, target_error

import nutrient3d.defaults as nd
import lagrangian.defaults as ld


# ---- the tables and who reads them ----------------------------------------------------------------

def test_code_defaults_equal_the_tables():
    assert nd.DEFAULTS == nd.TABLE["C"]
    assert (ld.DEFAULT_NODES, ld.DEFAULT_GRADING, ld.DEFAULT_RTOL) == tuple(ld.TABLE["flat"][k] for k in
                                                                           ("nodes", "grading", "rtol"))
    import lagrangian

    # the solver's numerics default to None: the row of the run's physics (lagrangian.defaults.resolve)
    sig = inspect.signature(lagrangian.solve).parameters
    assert (sig["nodes"].default, sig["grading"].default, sig["rtol"].default) == (None, None, None)
    for kw, row in ((dict(), "flat"), (dict(critical_stress=9.0), "wrinkled"), (dict(kinematic=True), "kinematic")):
        assert ld.resolve(**kw) == (row, ld.TABLE[row]), kw
    assert ld.resolve(critical_stress=9.0, rtol=1e-6)[1] == dict(ld.TABLE["wrinkled"], rtol=1e-6)
    from comparisons.agar import scene_numerics

    for name in ("B", "C", "1d"):
        assert scene_numerics(name) == nd.TABLE[name]


@pytest.mark.parametrize("physics", ["flat", "wrinkled", "kinematic"])
def test_lagrangian_runs_take_the_row_of_their_physics_and_record_it(tmp_path, physics):
    """API, CLI and a sweep task run the same settings (the physics' row) and record them (~0.5 s each)."""
    import xarray as xr

    from chemomech import ModelParameters
    from comparisons.cli import main
    from comparisons.studies import wrinkled_run
    from lagrangian import solve

    flags = {"flat": [], "wrinkled": ["--critical-stress", "9", "--friction", "36"], "kinematic": ["--kinematic"]}
    p = {"flat": ModelParameters(), "wrinkled": ModelParameters(friction=36.0, critical_stress=9.0),
         "kinematic": ModelParameters()}[physics]
    api = solve(p, kinematic=physics == "kinematic", tau_end=0.2, save_every=0.1)
    out = tmp_path / "run.nc"
    assert main(["run", "lagrangian", *flags[physics], "--tau-end", "0.2", "--save-every", "0.1", "--no-progress",
                 "--out", str(out)]) == 0
    with xr.open_dataset(out) as cli:
        for ds in (api, cli):
            assert ds.attrs["defaults_row"] == physics
            for k, v in ld.TABLE[physics].items():
                assert ds.attrs[k] == v, (k, ds.attrs[k], v)
        np.testing.assert_array_equal(cli["r_b"].values, api["r_b"].values)
    if physics == "wrinkled":
        swept = wrinkled_run(friction=36.0, critical_stress=9.0, tau_end=0.2, save_every=0.1)
        assert swept.attrs["rtol"] == ld.TABLE["wrinkled"]["rtol"]
        np.testing.assert_array_equal(swept["r_b"].values, api["r_b"].values)
    over = solve(p, kinematic=physics == "kinematic", tau_end=0.2, save_every=0.2, rtol=1e-6)
    assert over.attrs["rtol"] == 1e-6 and over.attrs["nodes"] == ld.TABLE[physics]["nodes"]


def test_sweep_cache_keys_cover_the_defaults_table():
    """A cached run made under an earlier table is not served: the sweep key carries the source digest of the
    solver packages (`chemomech.results.source_digest`), which covers lagrangian/defaults.py, the table's file
    (and package data such as nutrient3d/defaults.json: tests/test_cache.py::test_changed_package_data_recomputes)."""
    from pathlib import Path

    from chemomech.results import SOLVER_PACKAGES
    from comparisons.studies import wrinkled_run
    from comparisons.sweep import _stored_key

    assert "lagrangian" in SOLVER_PACKAGES
    assert Path(ld.__file__).parent == Path(__import__("lagrangian").__file__).parent
    assert "lagrangian" in _stored_key(wrinkled_run, dict(friction=36.0, critical_stress=9.0))["source_packages"]


@pytest.mark.parametrize("key", sorted(FAMILY_SPECS))
def test_every_table_row_is_a_point_of_its_family(key):
    """The default is one of the runs of its accuracy-cost family (chosen there; marked on the front)."""
    fam = FAMILY_SPECS[key]
    row = {k: v for k, v in table_row(fam).items() if k in fam.row_keys}
    assert row, f"{key}: no row '{fam.row}' in the {fam.table} table"
    ladder, _ = fam.settings(False)
    assert any(all(k in s and float(s[k]) == float(v) for k, v in row.items()) for s in ladder), (key, row)
    assert key in TARGETS


@pytest.mark.parametrize("key", sorted(FAMILY_SPECS))
def test_exactly_one_ladder_point_is_the_row(key):
    """The figure stars one point per family: `_is_row` holds for exactly one ladder point (model C's
    ladder has the row's spacings twice, with and without ``dz_max = 0.1``, and both were starred, one
    'OFF the front'); and the row itself, as `row_point` gives it, is the row."""
    from comparisons.figures.accuracy_cost import _is_row, row_point

    fam = FAMILY_SPECS[key]
    row = row_point(fam)
    ladder, _ = fam.settings(False)
    base = fam.base
    assert sum(_is_row(fam, dict(base, **s), row) for s in ladder) == 1, (key, row)
    assert _is_row(fam, dict(base, **row), row)


def test_targets_are_stated_for_every_family():
    assert set(FAMILY_SPECS) <= set(TARGETS)
    for t in TARGETS.values():
        assert 0 < t.bar < 0.1 and t.floors and t.statement


def test_solvers_fall_back_on_their_rows():
    """A setting left None takes the geometry's row; an explicit one overrides it."""
    from chemomech import AGAR_MODELS
    import nutrient3d as n3

    col = n3.solve_column(AGAR_MODELS["C"], tau_end=0.05, save_every=0.05)
    for k, v in nd.TABLE["1d"].items():
        assert col.attrs[k] == pytest.approx(v), k
    pl = n3.solve_plane(AGAR_MODELS["B"], tau_end=0.05, save_every=0.05)
    for k, v in nd.TABLE["plane"].items():
        assert pl.attrs[k] == pytest.approx(v), k
    over = n3.solve_column(AGAR_MODELS["C"], tau_end=0.05, save_every=0.05, dz=0.1, rtol=1e-3)
    assert (over.attrs["dz"], over.attrs["rtol"]) == (0.1, 1e-3)


def test_cli_uses_the_model_row_and_flags_override(tmp_path):
    from comparisons.cli import main
    from chemomech.results import read_result

    out = tmp_path / "b.nc"
    assert main(["run", "nutrient3d", "--model", "B", "--tau-end", "0.05", "--save-every", "0.05",
                 "--no-progress", "--out", str(out)]) == 0
    ds = read_result(out)
    for k, v in nd.TABLE["B"].items():
        assert ds.attrs[k] == pytest.approx(v), k
    out2 = tmp_path / "b2.nc"
    assert main(["run", "nutrient3d", "--model", "B", "--tau-end", "0.05", "--save-every", "0.05", "--dr", "0.1",
                 "--no-progress", "--out", str(out2)]) == 0
    assert read_result(out2).attrs["dr"] == 0.1


# ---- the measure and the choice --------------------------------------------------------------------

def test_target_error_is_relative_above_the_floor_and_absolute_below():
    t = Target(1e-3, (("r_b", 0.0), ("c_center", 1e-2)), "test")
    ref = {"status": "ok", "r_b": [1.0, 2.0, 3.0], "c_center": [1.0, 0.5, 5e-5]}
    run = {"status": "ok", "r_b": [1.0, 2.002, 3.0], "c_center": [0.0, 0.5004, 5.5e-5]}
    # r_b: 1e-3; c: 8e-4 relative at 0.5, 5e-6 / 1e-2 = 5e-4 below the floor; tau = 0 skipped
    assert target_error(t, run, ref) == pytest.approx(1e-3)
    assert target_error(t, dict(run, status="unstable"), ref) == math.inf
    w = TARGETS["lagrangian-wrinkled"]   # boundaries in r/r_b, absolute, matched within one save (0.01)
    ref = {"tau": [0.0, 3.0, 6.0], "r_b": [1.0, 4.0, 8.0], "wrinkled_outer": [0.0, 0.5, 1.0],
           "zigzag_outer": [0.0, 0.3, 0.6]}
    run = dict(ref, status="ok", wrinkled_outer=[0.0, 0.505, 1.0], r_b=[1.0, 4.0, 8.02])
    assert target_error(w, run, ref) == pytest.approx(0.005)      # 0.505 - 0.5; r_b 2.5e-3
    assert target_error(w, {"status": "ok", "series": run}, {"series": ref}) == pytest.approx(0.005)


def test_choice_is_the_cheapest_point_meeting_the_target_and_on_the_front():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "choose_defaults", Path(__file__).resolve().parent.parent / "benchmarks" / "choose_defaults.py")
    cd = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cd)
    pts = [dict(wall=w, error=e) for w, e in ((1, 1e-2), (2, 2e-3), (3, 9e-4), (4, 5e-3), (5, 1e-4), (6, 5e-4))]
    front, chosen = cd.choose(pts, 1e-3)
    assert front == [0, 1, 2, 4] and chosen == 2
    assert cd.choose(pts, 1e-5)[1] is None


def test_table_file_is_merged_in_place(tmp_path):
    """choose_defaults writes chosen rows into a package's defaults.json, keeping the other rows and keys."""
    import importlib.util
    import json
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "choose_defaults", Path(__file__).resolve().parent.parent / "benchmarks" / "choose_defaults.py")
    cd = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cd)
    f = tmp_path / "defaults.json"
    f.write_text(json.dumps({"about": "x", "rows": {"kinematic": {"nodes": 161}}}))
    assert cd.write_json_table(f, {"flat": {"nodes": 61, "rtol": 1e-4}})
    data = json.loads(f.read_text())
    assert data["about"] == "x" and data["rows"] == {"kinematic": {"nodes": 161}, "flat": {"nodes": 61, "rtol": 1e-4}}
    assert not cd.write_json_table(f, {"flat": {"nodes": 61, "rtol": 1e-4}})  # unchanged
    g = tmp_path / "models.json"   # nutrient3d's table keeps its key
    g.write_text(json.dumps({"models": {"C": {"dr": 0.1}}}))
    assert cd.write_json_table(g, {"B": {"dr": 0.0125}})
    assert json.loads(g.read_text())["models"] == {"C": {"dr": 0.1}, "B": {"dr": 0.0125}}


def test_packages_read_their_tables_from_json():
    """The solvers' tables are the JSON files beside their defaults modules (no source rewriting)."""
    import json

    import eulerian.defaults as ed
    import lagrangian.defaults as ld

    for mod in (ld, ed):
        assert mod.TABLE == json.loads(mod.TABLE_FILE.read_text())["rows"]
        assert "BEGIN TABLE" not in Path(mod.__file__).read_text()
    assert ld.DEFAULT_NODES == ld.TABLE["flat"]["nodes"]
    assert ed.DEFAULTS["cartesian"]["transport"] == ed.TABLE["cartesian"].get("transport", "upwind")


# ---- each default meets its target -----------------------------------------------------------------

def _task(key):
    from comparisons import studies

    return getattr(studies, FAMILY_SPECS[key].task)


def _default_settings(key, **changes):
    fam = FAMILY_SPECS[key]
    row = table_row(fam)
    return dict(fam.base, **{k: row[k] for k in fam.row_keys if k in row}, **changes)


def _scaled(settings, factor):
    """Every cell scaled by ``factor`` (spacings, largest cells, grading ratio - 1, node spacing) and the
    time tolerance by factor^3 (the BDF2 / TR-BDF2 local error ~ h^3: factor 1/2 halves the steps)."""
    out = dict(settings)
    for k in ("dr", "dz", "dr_max", "dz_max"):
        if k in out:
            out[k] = out[k] * factor
    if "ratio" in out:
        out["ratio"] = 1 + (out["ratio"] - 1) * factor
    if "nodes" in out:
        out["nodes"] = int(round((out["nodes"] - 1) / factor)) + 1
    out["rtol"] = out["rtol"] * factor**3
    return out


#: the coarse default-suite check of each model: the scene's end time, shortened for the agar models
COARSE = {
    "nutrient3d-C": dict(tau_end=1.0),
    "nutrient3d-B": dict(tau_end=1.0),
    "nutrient3d-1d": dict(tau_end=1.0),
    "nutrient3d-plane": dict(tau_end=1.0),
    "nutrient3d-A": dict(tau_end=2.0),
    "lagrangian-flat": dict(tau_end=5.0),
    "lagrangian-wrinkled": dict(tau_end=6.0),
}
#: the coarse checks measured above 3 s CPU (slow; the rest run in the default suite, 0.4-3 s each)
COARSE_SLOW = {"nutrient3d-B", "nutrient3d-C"}  # 13 s and 5 s CPU: the halved reference (B: 3600 radial cells)


@pytest.mark.parametrize("key", [pytest.param(k, marks=pytest.mark.slow) if k in COARSE_SLOW else k
                                 for k in COARSE])
def test_default_meets_its_target_coarse(key):
    """Against every cell halved and tol / 8 (the same scene, a shorter time for the agar models), the
    default meets the target and every cell doubled scores a larger error.

    For a second-order method the error against the halved run is 3/4 of the error against the converged
    run, so this misses a default too coarse by less than 4/3 (the slow test below catches it) but any
    coarsening by 2 (error x 4) fails it.
    """
    target = TARGETS[key]
    base = _default_settings(key, **COARSE[key])
    task = _task(key)
    ref = task(**_scaled(base, 0.5))
    e_default = target_error(target, task(**base), ref)
    e_coarse = target_error(target, task(**_scaled(base, 2.0)), ref)
    print(f"{key}: default error {e_default:.2e} (target {target.bar:g}), cells doubled {e_coarse:.2e}")
    assert e_default <= target.bar
    assert e_coarse > e_default


@pytest.mark.slow  # the converged references take minutes (model C: ~30k cells, rtol 3e-5)
@pytest.mark.parametrize("key", sorted(FAMILY_SPECS))
def test_default_meets_its_target_against_the_converged_reference(key):
    """The table's row meets the scene's target against the family's finest run (what choose_defaults measured)."""
    fam = FAMILY_SPECS[key]
    if key == "eulerian-cartesian":
        pytest.skip("checked by tests/test_defaults_cartesian.py (its run to tau 3 takes ~25 min of CPU)")
    target = TARGETS[key]
    if fam.table == "eulerian":
        from comparisons import studies

        row = _eulerian_row(key)
        err = target_error(target, studies.eulerian_point(**fam.base, **row),
                           studies.lagrangian_series(**fam.reference))
        print(f"{key}: default error {err:.2e} against the Lagrangian solver (target {target.bar:g})")
        assert err <= target.bar
        return
    _, ref = fam.settings(False)
    task = _task(key)
    err = target_error(target, task(**_default_settings(key)), task(**ref))
    print(f"{key}: default error {err:.2e} against the converged reference (target {target.bar:g})")
    assert err <= target.bar


def _eulerian_row(key):
    """The Eulerian table row as `comparisons.studies.eulerian_point` settings (dx, eps = eps_factor dx)."""
    import eulerian.defaults as ed

    row = ed.TABLE[key.split("-", 1)[1]]
    return dict(dx=row["dr"], eps_factor=row["eps_cells"])


def test_eulerian_polar_default_meets_its_target_coarse():
    """The coarse version of the Eulerian polar check (tau 0-1, Lagrangian 401 nodes, rtol 1e-7): the
    table's row meets the target and the spacing doubled (eps with it) scores a larger error (measured
    7.7e-4 and 3.0e-3: the largest difference comes before tau = 1, so the row scores 7.7e-4 to tau = 3 too)."""
    from comparisons import studies

    import eulerian.defaults as ed

    assert ed.DEFAULTS["polar"]["dr"] == ed.TABLE["polar"]["dr"]
    assert ed.DEFAULTS["polar"]["eps_cells"] == ed.TABLE["polar"]["eps_cells"]
    target = TARGETS["eulerian-polar"]
    row = _eulerian_row("eulerian-polar")
    ref = studies.lagrangian_series(tau_end=1.0, nodes=401, rtol=1e-7)
    e_default = target_error(target, studies.eulerian_point(tau_end=1.0, **row), ref)
    e_coarse = target_error(target, studies.eulerian_point(tau_end=1.0, dx=2 * row["dx"],
                                                           eps_factor=row["eps_factor"]), ref)
    print(f"eulerian-polar: default error {e_default:.2e}, doubled {e_coarse:.2e}")
    assert e_default <= target.bar
    assert e_coarse > e_default


def test_repeat_retimes_every_cheap_point_and_keeps_only_the_fresh_walls(tmp_path, monkeypatch):
    """``run_family(repeat=n)``: every ok point under `RETIME_BELOW` is timed n more times -- those that
    miss the target too (a first run in a process holds the JIT compile, and `choose_defaults --workers`
    shares the machine) -- and its wall is the least of those timings only, never the sweep's."""
    import functools

    from comparisons import studies
    from comparisons.figures import accuracy_cost as ac

    key = "lagrangian-flat"
    first = ac.run_family(key, tmp_path, True, False)           # the sweep, cached
    real = getattr(studies, FAMILY_SPECS[key].task)
    calls = []

    @functools.wraps(real)        # same module and name: the cached sweep is served, only re-timing calls
    def slower(**kw):
        calls.append(kw)
        out = dict(real(**kw))
        out["wall"] = 1000.0 + len(calls)                        # dearer than any cached wall
        return out

    monkeypatch.setattr(studies, FAMILY_SPECS[key].task, slower)
    again = ac.run_family(key, tmp_path, True, False, repeat=2)
    cheap = [p for p in first["points"] if p["status"] == "ok" and p["wall"] < ac.RETIME_BELOW]
    assert any(p["error"] > TARGETS[key].bar for p in cheap)   # the family has points missing the target
    assert len(calls) == 2 * len(cheap)
    n = len(cheap)
    for i, p in enumerate(again["points"]):                    # round 1 is calls 1..n, round 2 n+1..2n
        assert p["wall"] == 1000.0 + 1 + i, (p["settings"], p["wall"])
    assert len(again["points"]) == n
