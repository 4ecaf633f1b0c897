"""Registry of figures: every module in this package is one figure.

A figure module ``foo_bar.py`` is the figure ``foo-bar``. Its docstring's first
line is its description, and it defines

``make(out_dir: Path, *, quick: bool = False, progress: bool = True, **options) -> dict``

which writes ``out_dir/NAME.png`` and the data drawn in it (``NAME.nc`` or
``.csv``), prints a short summary of the numbers the paper states for the
panel and returns them. The registry reads docstrings without importing the
modules, so ``biofilm figure --list`` is fast.
"""

from __future__ import annotations

import ast
import importlib
import inspect
from pathlib import Path

__all__ = ["available", "make_figure", "module_name", "script_main"]

_HERE = Path(__file__).parent


def module_name(figure: str) -> str:
    return figure.replace("-", "_")


def available() -> dict:
    """Figure name -> one-line description, in file-name order."""
    out = {}
    for path in sorted(_HERE.glob("*.py")):
        if path.name.startswith("_"):
            continue
        doc = ast.get_docstring(ast.parse(path.read_text())) or ""
        out[path.stem.replace("_", "-")] = doc.strip().splitlines()[0] if doc.strip() else ""
    return out


def make_figure(name: str, out_dir=Path("figures"), *, quick=False, progress=True, **options):
    """Make one figure (or every figure for ``name='all'``); returns its summary dict."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if name == "all":
        from chemomech.progress import progress_bar

        results = {}
        names = list(available())
        bar = progress_bar(len(names), "figures", progress, unit="figure", delay=0.0, leave=True)
        try:
            for fig in names:
                if hasattr(bar, "set_postfix_str"):
                    bar.set_postfix_str(fig)
                results[fig] = make_figure(fig, out_dir, quick=quick, progress=progress, **options)
                bar.update(1)
        finally:
            bar.close()
        print(f"all figures written to {out_dir.resolve()}")
        return results
    mod = importlib.import_module(f"{__name__}.{module_name(name)}")
    params = inspect.signature(mod.make).parameters
    takes_any = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    kwargs = {k: v for k, v in options.items() if takes_any or k in params}
    if "progress" in params:
        kwargs["progress"] = progress
    return mod.make(out_dir, quick=quick, **kwargs)


def script_main(module_file):
    """``python -m comparisons.figures.NAME [--out DIR] [--quick] ...``: the same as ``biofilm figure NAME``."""
    import sys

    from comparisons.cli import main

    sys.exit(main(["figure", Path(module_file).stem.replace("_", "-"), *sys.argv[1:]]))
