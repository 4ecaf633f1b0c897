"""Print the sizes issue 26 bounds: functions over 80 lines, modules over 600 lines, film-law dispatch.

    python benchmarks/architecture_counts.py [--limit-function 80] [--limit-module 600]

Walks the five packages (chemomech, lagrangian, eulerian, nutrient3d, comparisons) with `ast`:
a function's length is its source span (decorators excluded, docstring included); a module's is
its line count. Functions listed in docs/architecture.md ("Long functions, justified") are marked
as such. The film-law dispatch count is the number of places that choose among the film laws by
code: calls of `chemomech.codes.law_of` or its compiled twin `law_of_k` outside `chemomech`
(one home: the count inside chemomech is the home itself). Exit status 0 always: a report.
"""

from __future__ import annotations

import argparse
import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("chemomech", "lagrangian", "eulerian", "nutrient3d", "comparisons")


def justified():
    """Qualified names listed in docs/architecture.md under "Long functions, justified"."""
    doc = ROOT / "docs" / "architecture.md"
    if not doc.exists():
        return set()
    text = doc.read_text()
    part = text.split("## Long functions, justified", 1)[-1].split("\n## ", 1)[0] if "## Long functions" in text else ""
    return set(re.findall(r"`([\w./]+::[\w.]+)`", part))


def functions(path):
    tree = ast.parse(path.read_text())
    out = []

    def walk(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                name = prefix + child.name
                out.append((name, child.end_lineno - child.lineno + 1, child.lineno))
                walk(child, name + ".")
            elif isinstance(child, ast.ClassDef):
                walk(child, prefix + child.name + ".")

    walk(tree, "")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit-function", type=int, default=80)
    ap.add_argument("--limit-module", type=int, default=600)
    a = ap.parse_args(argv)
    ok = justified()
    long_f, long_m, dispatch, n_mod, n_lines = [], [], [], 0, 0
    for pkg in PACKAGES:
        for path in sorted((ROOT / pkg).rglob("*.py")):
            rel = path.relative_to(ROOT).as_posix()
            text = path.read_text()
            n_mod += 1
            lines = text.count("\n")
            n_lines += lines
            if lines > a.limit_module:
                long_m.append((rel, lines))
            for name, length, line in functions(path):
                if length > a.limit_function:
                    long_f.append((f"{rel}::{name}", length, line))
            if pkg != "chemomech":
                for k, row in enumerate(text.splitlines(), 1):
                    if re.search(r"\blaw_of(_k)?\(", row) and not row.lstrip().startswith(("#", "from ", "import ")):
                        dispatch.append(f"{rel}:{k}")
    print(f"{n_mod} modules, {n_lines} lines in {', '.join(PACKAGES)}")
    print(f"functions over {a.limit_function} lines: {len(long_f)} "
          f"({sum(1 for f in long_f if f[0] in ok)} of them justified in docs/architecture.md)")
    for name, length, line in sorted(long_f, key=lambda f: -f[1]):
        print(f"  {length:4d}  {name} (line {line}){'  [justified]' if name in ok else ''}")
    print(f"modules over {a.limit_module} lines: {len(long_m)}")
    for rel, lines in sorted(long_m, key=lambda m: -m[1]):
        print(f"  {lines:5d}  {rel}")
    print(f"film-law choices outside chemomech (law_of / law_of_k calls): {len(dispatch)}"
          + (": " + ", ".join(dispatch) if dispatch else ""))


if __name__ == "__main__":
    main()
