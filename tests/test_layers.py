"""The layering of the project, enforced on the import graph (parsed with `ast`).

* `chemomech` imports no other package of the project;
* `lagrangian`, `eulerian`, `nutrient3d` import only `chemomech` (and libraries);
* only `comparisons` may import the solvers.

And the repository stands alone: no tracked file refers to a path outside it.
"""

from __future__ import annotations

import ast
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PROJECT = ("chemomech", "lagrangian", "eulerian", "nutrient3d", "comparisons")
#: package -> the project packages it may import
ALLOWED = {
    "chemomech": set(),
    "lagrangian": {"chemomech"},
    "eulerian": {"chemomech"},
    "nutrient3d": {"chemomech"},
    "comparisons": {"chemomech", "lagrangian", "eulerian", "nutrient3d"},
}


def imported_packages(source: str) -> set[str]:
    """Top-level project packages imported anywhere in ``source`` (absolute imports only)."""
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        else:
            continue
        found.update(n.split(".")[0] for n in names if n.split(".")[0] in PROJECT)
    return found


def violations(root: Path = ROOT) -> list[str]:
    """Every import that breaks `ALLOWED`, as 'file: imports package'."""
    out = []
    for pkg, allowed in ALLOWED.items():
        for path in sorted((root / pkg).rglob("*.py")):
            for dep in sorted(imported_packages(path.read_text()) - allowed - {pkg}):
                out.append(f"{path.relative_to(root)}: imports {dep}")
    return out


def test_layers_hold():
    assert violations() == [], "layering violations:\n" + "\n".join(violations())


def test_layer_rule_catches_a_forbidden_import(tmp_path):
    """A synthetic tree where the core imports a solver and a solver imports another."""
    for pkg in PROJECT:
        (tmp_path / pkg).mkdir()
        (tmp_path / pkg / "__init__.py").write_text("import numpy\n")
    (tmp_path / "chemomech" / "bad.py").write_text("def f():\n    from comparisons.figures import make_figure\n")
    (tmp_path / "eulerian" / "bad.py").write_text("from lagrangian import solve\nfrom chemomech import monod\n")
    (tmp_path / "nutrient3d" / "ok.py").write_text("from .models import x\nfrom chemomech.results import y\n")
    assert violations(tmp_path) == ["chemomech/bad.py: imports comparisons", "eulerian/bad.py: imports lagrangian"]


def _tracked_files():
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / f for f in out.splitlines()]


#: references to places outside the repository (the development shelf beside it)
OUTSIDE = re.compile(r"\.\./shared|shared/SPEC|SPEC\.md|\bSPEC \d|/work/|seed/000_")


def test_no_tracked_file_points_outside_the_repository():
    bad = []
    for path in _tracked_files():
        if path.suffix in (".png", ".nc", ".pdf") or not path.is_file():
            continue
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        for i, line in enumerate(text.splitlines(), 1):
            if OUTSIDE.search(line) and path.name != "test_layers.py":
                bad.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()[:100]}")
    assert not bad, f"{len(bad)} references outside the repository:\n" + "\n".join(bad[:40])


def test_packaged_data_loads_through_importlib_resources():
    from comparisons.analysis import fei2021_dir, read_kymograph, read_velocity_profile

    assert (fei2021_dir() / "README.md").is_file()
    r, v, s = read_velocity_profile(6)
    assert len(r) == len(v) == len(s) > 10
    t, rb = read_kymograph()
    assert t[0] == 0 and 1.5 < rb[0] < 2.5  # the initial radius is about R_b0 = 2 mm
