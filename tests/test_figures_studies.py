"""The study figures run in quick mode on real runs and write their data beside the picture."""

import csv

import pytest

from comparisons.figures import make_figure
from comparisons.studies import pareto_front


def test_pareto_front():
    cost = [1, 2, 3, 4, 5]
    err = [5, 6, 2, 3, 1]
    assert pareto_front(cost, err) == [0, 2, 4]


@pytest.mark.parametrize("name", ["accuracy-cost", "stability"])
def test_study_figure_quick(tmp_path, name):
    summary = make_figure(name, tmp_path, quick=True, progress=False)
    assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    rows = list(csv.DictReader(open(tmp_path / f"{name}.csv")))
    assert rows and summary
    # a second call finds every run in the cache (nothing recomputed): same numbers
    again = make_figure(name, tmp_path, quick=True, progress=False)
    assert again == summary
