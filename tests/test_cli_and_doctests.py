"""The command line works, and the docstring examples of the core are true."""

import doctest
import importlib
import subprocess
import sys

import pytest

CORE_MODULES = ["chemomech.errors", "chemomech.growth", "chemomech.mechanics", "chemomech.parameters",
                "chemomech.wrinkling", "chemomech.leading_angle"]


@pytest.mark.parametrize("modname", CORE_MODULES)
def test_doctests(modname):
    mod = importlib.import_module(modname)
    failures, _ = doctest.testmod(mod, optionflags=doctest.ELLIPSIS)
    assert failures == 0


def _biofilm(*args):
    return subprocess.run([sys.executable, "-m", "chemomech", *args], capture_output=True, text=True, timeout=120)


def test_help_and_figure_list():
    res = _biofilm("--help")
    assert res.returncode == 0 and "run" in res.stdout and "figure" in res.stdout
    res = _biofilm("run", "--help")
    assert res.returncode == 0
    for solver in ("lagrangian", "eulerian", "nutrient3d"):
        assert solver in res.stdout
    res = _biofilm("figure", "--list")
    assert res.returncode == 0


def test_unknown_figure_is_a_clear_error():
    res = _biofilm("figure", "no-such-figure")
    assert res.returncode == 2
    assert "unknown figure" in res.stderr
