"""The layering of the project, enforced on the import graph (parsed with `ast`).

* `chemomech` imports no other package of the project;
* `lagrangian`, `eulerian`, `nutrient3d` import only `chemomech` (and libraries);
* only `comparisons` may import the solvers;
* no package has an import cycle among its own modules, counting the imports made inside
  functions (a function-local import hides a cycle from Python's import machinery, not from the
  reader: two modules that need each other are one idea split in two).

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


def module_names(root: Path, pkg: str) -> dict[str, Path]:
    """Dotted name -> file of every module of package `pkg` under `root` (a package is its ``__init__``)."""
    out = {}
    for path in sorted((root / pkg).rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _resolve(name: str, modules) -> str | None:
    """The module of `modules` that a dotted import name loads last (its longest module prefix)."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in modules:
            return ".".join(parts[:k])
    return None


def import_graph(root: Path, pkg: str) -> dict[str, set[str]]:
    """Module -> the modules of the same package it imports, anywhere in its source (function bodies too).

    Absolute (``import pkg.a``, ``from pkg.a import x``) and relative (``from .a import x``,
    ``from . import a``) imports; ``from m import x`` names the module ``m.x`` where that is a
    module, else ``m``.
    """
    modules = module_names(root, pkg)
    graph = {m: set() for m in modules}
    for mod, path in modules.items():
        here = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    anchor = ".".join(here.split(".")[:len(here.split(".")) - (node.level - 1)])
                    base = anchor + ("." + node.module if node.module else "")
                else:
                    base = node.module or ""
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
            for t in targets:
                dep = _resolve(t, modules) if t.split(".")[0] == pkg else None
                if dep is not None and dep != mod:
                    graph[mod].add(dep)
    return graph


def import_cycles(root: Path = ROOT, *, allowed_edges=()) -> list[tuple[str, ...]]:
    """The import cycles inside each project package: its strongly connected components of more than
    one module (Tarjan), each as a sorted tuple; `allowed_edges` (importer, imported) are left out."""
    cycles = []
    for pkg in PROJECT:
        if not (root / pkg).is_dir():
            continue
        graph = import_graph(root, pkg)
        for a, b in allowed_edges:
            graph.get(a, set()).discard(b)
        index, low, stack, on, count = {}, {}, [], set(), [0]

        def visit(v):
            index[v] = low[v] = count[0]
            count[0] += 1
            stack.append(v)
            on.add(v)
            for w in sorted(graph[v]):
                if w not in index:
                    visit(w)
                    low[v] = min(low[v], low[w])
                elif w in on:
                    low[v] = min(low[v], index[w])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1:
                    cycles.append(tuple(sorted(comp)))

        for v in sorted(graph):
            if v not in index:
                visit(v)
    return sorted(cycles)


#: Imports kept for a transition, each with the file whose import of the moved name still needs it
#: (`test_transitional_imports_are_still_needed` fails once nothing does: then delete the shim and
#: the entry). None left: the film law's shim in chemomech.mechanics went when eulerian/polar.py
#: moved to `chemomech.film`.
TRANSITIONAL: dict = {}
#: Import cycles in packages whose owners are still breaking them (issue 26 item 1), as the strongly
#: connected components found when this check was written (24 Dec 2026). A cycle found is known when
#: all its modules lie in one of these (a component may shrink while it is being broken, and bring in
#: no other module); a component with no cycle left inside it must be deleted here
#: (`test_known_cycles_are_still_there` fails then). None left. (Gone: the figures' ``script_main``
#: with the command line; eulerian's results <-> cartesian since `crossing` lives in
#: `eulerian.domain`; ``comparisons.cli`` <-> the report since the exit codes live in
#: `comparisons.exits`; ``comparisons.studies`` <-> ``comparisons.wrinkles`` since the wrinkling
#: scenes' single runs live in `comparisons.studies.runs`, which imports nothing of `comparisons`.)
KNOWN_CYCLES: set = set()


def _known(cycle) -> bool:
    return any(set(cycle) <= set(k) for k in KNOWN_CYCLES)


def test_no_import_cycle_inside_a_package():
    new = [c for c in import_cycles(allowed_edges=TRANSITIONAL) if not _known(c)]
    assert not new, "import cycles (function-local imports count):\n" + "\n".join(" <-> ".join(c) for c in new)


def test_known_cycles_are_still_there():
    found = import_cycles(allowed_edges=TRANSITIONAL)
    gone = sorted(k for k in KNOWN_CYCLES if not any(set(c) <= set(k) for c in found))
    assert not gone, "these cycles are gone: delete them from KNOWN_CYCLES: " + repr(gone)


def test_transitional_imports_are_still_needed():
    for edge, (path, line) in TRANSITIONAL.items():
        assert line in (ROOT / path).read_text(), (
            f"{path} no longer has {line!r}: remove the transitional import {edge} and its TRANSITIONAL entry")


def test_cycle_rule_catches_a_cycle(tmp_path):
    """A synthetic package: a <-> b through a function-local import, c -> d -> e -> c across a
    subpackage with a relative import, and an acyclic f -> a; another package with no cycle."""
    pkg = tmp_path / "chemomech"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("import numpy\nfrom .b import g\n")
    (pkg / "b.py").write_text("def g():\n    from chemomech.a import h\n    return h\n")
    (pkg / "c.py").write_text("from .sub import d\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "d.py").write_text("from .e import x\n")
    (pkg / "sub" / "e.py").write_text("def x():\n    from ..c import y\n")
    (pkg / "f.py").write_text("from . import a\nfrom .codes import Z\n")
    (pkg / "codes.py").write_text("Z = 1\n")
    (tmp_path / "eulerian").mkdir()
    (tmp_path / "eulerian" / "__init__.py").write_text("def __getattr__(n):\n    from . import solver\n")
    (tmp_path / "eulerian" / "solver.py").write_text("from chemomech.a import h\nfrom .model import m\n")
    (tmp_path / "eulerian" / "model.py").write_text("import chemomech.b\n")
    assert import_cycles(tmp_path) == [("chemomech.a", "chemomech.b"),
                                       ("chemomech.c", "chemomech.sub.d", "chemomech.sub.e")]
    assert import_graph(tmp_path, "chemomech")["chemomech.f"] == {"chemomech.a", "chemomech.codes"}
    # an allowed edge takes its cycle out, and only that one
    assert import_cycles(tmp_path, allowed_edges={("chemomech.b", "chemomech.a")}) == [
        ("chemomech.c", "chemomech.sub.d", "chemomech.sub.e")]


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
