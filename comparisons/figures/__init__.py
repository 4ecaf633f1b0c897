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


def _cpu_seconds():
    """User + system CPU seconds of this process and of its finished child processes (sweeps)."""
    import resource

    return sum(r.ru_utime + r.ru_stime for r in (resource.getrusage(resource.RUSAGE_SELF),
                                                 resource.getrusage(resource.RUSAGE_CHILDREN)))


def _figure_job(name, out_dir, quick, options, fresh, serial_sweeps=False):
    """One figure in a worker process: its printed summary captured, returned with its result.

    ``serial_sweeps``: the figure's sweeps run in this process (`comparisons.sweep.local_workers`).
    """
    import contextlib
    import io
    import time

    from chemomech.results import fresh_cache

    if serial_sweeps:
        from comparisons.sweep import local_workers

        local_workers(1)

    text = io.StringIO()
    start, cpu = time.perf_counter(), _cpu_seconds()
    try:
        with contextlib.redirect_stdout(text), fresh_cache(fresh):
            summary = make_figure(name, out_dir, quick=quick, progress=False, **options)
        import pickle

        pickle.dumps(summary)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - reported by the parent, after the other figures
        return name, None, text.getvalue(), f"{type(exc).__name__}: {exc}"
    print(f"  ({name} made in {time.perf_counter() - start:.1f} s of wall time, "
          f"{_cpu_seconds() - cpu:.1f} s of CPU time)", file=text)
    return name, summary, text.getvalue(), None


#: made first, longest first: merge and euler-vs-lagrange compile the Cartesian and the polar
#: Eulerian kernels side by side (numba's disk cache then serves the later figures; merge's polar
#: run comes after its Cartesian ones; the quick figures' polar runs compile nothing, they use
#: numpy: `_quick.polar_backend`), then the long study figures and those whose cached runs
#: others reuse (s1: the fit that fig2e and kinematics read; fig4: s11, s12; s2: s3) ...
_FIRST = ("merge", "euler-vs-lagrange", "accuracy-cost", "stability", "s1", "fig4", "s2")
#: ... and those readers last, when the runs they read are in the cache
_LAST = ("fig2e", "kinematics", "s11", "s12", "s3")


def _make_all(out_dir, *, quick, progress, workers=None, **options):
    """Every figure, on ``workers`` processes (default: one per core, at most 2 figures at a time).

    Each figure's printed numbers appear as a block when it is done; a failing figure does
    not stop the others, and the failures are raised together at the end.
    """
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from chemomech.progress import progress_bar
    from chemomech.results import cache_is_fresh

    names = list(available())
    order = ([n for n in _FIRST if n in names] + [n for n in names if n not in _FIRST + _LAST]
             + [n for n in _LAST if n in names])
    n = workers or min(2, os.cpu_count() or 1)
    results, errors = {}, []
    bar = progress_bar(len(names), "figures", progress, unit="figure", delay=0.0, leave=True)
    try:
        if n <= 1:
            jobs = (_figure_job(f, out_dir, quick, options, cache_is_fresh()) for f in order)
            done = iter(jobs)
        else:
            pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"))
            futs = [pool.submit(_figure_job, f, out_dir, quick, options, cache_is_fresh(), True) for f in order]
            done = (f.result() for f in as_completed(futs))
        for name, summary, text, error in done:
            print(f"--- {name}\n{text.rstrip()}" + (f"\nFAILED: {error}" if error else ""))
            if error:
                errors.append(f"{name}: {error}")
            else:
                results[name] = summary
            bar.update(1)
    finally:
        bar.close()
        if n > 1:
            pool.shutdown(wait=False, cancel_futures=True)
    print(f"all figures written to {Path(out_dir).resolve()}")
    if errors:
        from chemomech.errors import ConvergenceError

        raise ConvergenceError(f"{len(errors)} of {len(names)} figures failed: " + "; ".join(errors))
    return {name: results[name] for name in names}


def make_figure(name: str, out_dir=Path("figures"), *, quick=False, progress=True, **options):
    """Make one figure (or every figure for ``name='all'``, two at a time); returns its summary dict."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if name == "all":
        return _make_all(out_dir, quick=quick, progress=progress, **options)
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
