"""The study figures run in quick mode on real runs and write their data beside the picture."""

import csv

import pytest

from comparisons.figures import make_figure
from comparisons.studies import pareto_front


def test_pareto_front():
    cost = [1, 2, 3, 4, 5]
    err = [5, 6, 2, 3, 1]
    assert pareto_front(cost, err) == [0, 2, 4]


@pytest.mark.slow  # 20-40 s each: the Eulerian parts; the default suite runs the others below
@pytest.mark.parametrize("name", ["accuracy-cost", "stability"])
def test_study_figure_quick(tmp_path, name):
    summary = make_figure(name, tmp_path, quick=True, progress=False)
    assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    rows = list(csv.DictReader(open(tmp_path / f"{name}.csv")))
    assert rows and summary
    # a second call finds every run in the cache (nothing recomputed): same numbers
    again = make_figure(name, tmp_path, quick=True, progress=False)
    assert again == summary


@pytest.mark.parametrize("module, keys", [
    ("accuracy_cost", ("lagrangian", "lagrangian-wrinkled", "model-choice")),
    ("stability", ("lagrangian-wrinkled", "nutrient")),
])
def test_study_parts_quick(tmp_path, module, keys):
    """The non-Eulerian parts of the study figures on real quick runs, cached on a second call."""
    import importlib

    from comparisons.studies import run_parts

    mod = importlib.import_module(f"comparisons.figures.{module}")
    table = dict(getattr(mod, "FAMILIES", None) or getattr(mod, "MAPS"))
    parts = [(k, table[k]) for k in keys]
    first, skipped = run_parts(parts, tmp_path, quick=True, progress=False)
    assert not skipped and len(first) == len(keys)
    for part in first:
        items = part.get("points") or part.get("cells")
        assert items, part["name"]
        if "points" in part:  # accuracy-cost: every point ran and has a finite cost
            assert all(p["status"] == "ok" and p["wall"] > 0 for p in part["points"]), part["name"]
        else:  # stability: every cell classified by the solver's own detection
            assert all(c["cls"] in mod.CLASSES for c in part["cells"])
    again, _ = run_parts(parts, tmp_path, quick=True, progress=False)
    assert again == first  # every run served by the cache: the same numbers, walls included


def test_full_accuracy_cost_figure_draws_every_default_choosing_family():
    """Every family `benchmarks/choose_defaults.py` chooses a default on is a part of the full figure, under the
    part name whose cache folder the script fills (`PART`), so the figure marks each chosen default; the quick
    figure leaves out only `FULL_ONLY` (the Eulerian Cartesian ladder)."""
    from comparisons.figures import accuracy_cost as ac

    full = dict(ac.FAMILIES + ac.FULL_ONLY)
    for key in ac.FAMILY_SPECS:
        assert ac.PART[key] in full, key
        assert full[ac.PART[key]].__name__ == f"_{key}_family", key
    assert [k for k, _ in ac.FULL_ONLY] == ["eulerian-cartesian"]
    assert not set(dict(ac.FULL_ONLY)) & set(dict(ac.FAMILIES))
