"""The command line works, and the docstring examples of the core are true."""

import subprocess
import sys

import pytest

def test_doctests_are_collected_from_every_package():
    """pytest runs with --doctest-modules over every package (pyproject), so no module's examples are skipped."""
    import tomllib
    from pathlib import Path

    cfg = tomllib.loads((Path(__file__).parent.parent / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert "--doctest-modules" in cfg["addopts"]
    assert set(cfg["testpaths"]) >= {"chemomech", "lagrangian", "eulerian", "nutrient3d", "comparisons"}


def test_the_version_has_one_source():
    """pyproject.toml reads its version from ``chemomech.__version__``, which results and cache keys record
    (`chemomech.results.package_version`); the installed metadata says the same."""
    import tomllib
    from importlib.metadata import version
    from pathlib import Path

    import chemomech
    from chemomech.results import package_version

    cfg = tomllib.loads((Path(__file__).parent.parent / "pyproject.toml").read_text())
    assert "version" not in cfg["project"] and "version" in cfg["project"]["dynamic"]
    assert cfg["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "chemomech.__version__"}
    assert package_version() == chemomech.__version__ == version("biofilm-chemomech")


def _biofilm(*args):
    return subprocess.run([sys.executable, "-m", "comparisons", *args], capture_output=True, text=True, timeout=120)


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
