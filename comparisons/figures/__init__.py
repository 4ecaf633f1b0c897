"""Registry of figures: every module in this package is one figure.

A figure module ``foo_bar.py`` is the figure ``foo-bar``. Its docstring's first
line is its description (and names the paper's panels it redraws), and it defines

* ``compute(out_dir, *, quick=False, progress=True, **options)``: runs what the figure needs (cached in
  ``out_dir/cache``) and returns it as an xarray Dataset or a dict of them; no matplotlib;
* ``draw(data, fig=None)``: draws from that data only, onto ``fig`` or a new figure, in the package's style
  (`comparisons.style`: the paper's symbols, units, panel letters; `comparisons.style.lint` checks it);
  returns the figure;
* ``make(out_dir: Path, *, quick: bool = False, progress: bool = True, **options) -> dict``: compute, draw,
  write ``out_dir/NAME.png`` and the data drawn in it (``NAME.nc`` or ``.csv``), print a short summary of
  the numbers the paper states for the panel and return them;
* optionally ``READS`` (the figures whose cached runs it reads: `figure all` makes it after them) and ``COST``
  (a cost hint: of the figures ready to start, the larger starts first).

The registry reads docstrings and those declarations without importing the
modules, so ``biofilm figure --list`` is fast. A figure runs from the command line (``biofilm figure NAME``
or ``python -m comparisons figure NAME``); the modules import no command line, so no import cycle runs
through them.

`make_figure` gives ``make`` a staging folder inside ``out_dir`` (``.NAME.staging-PID-*``, whose
``cache`` is a link to ``out_dir/cache``, so the runs are cached where they always were) and
moves what the figure wrote into ``out_dir`` only once ``make`` has returned: a figure's
picture and data are replaced together, and a failed or interrupted figure (a full disk, a
killed process) leaves the previous pair as it was. A staging folder left by a killed process
is removed by the next figure made in that folder once it is `STALE_SECONDS` old.
"""

from __future__ import annotations

import ast
import contextlib
import errno
import importlib
import inspect
import os
from pathlib import Path

__all__ = ["available", "cost_hint", "figure_order", "make_figure", "module_name", "reads", "uses_scheduler"]

_HERE = Path(__file__).parent

#: the staging folders of `make_figure` in an output folder
_STAGING = ".{name}.staging-{pid}-"
#: the errors of a write the disk refused (no space, quota, file-size limit, read-only)
_WRITE_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS)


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


def uses_scheduler(figure: str) -> bool:
    """True if the figure's module passes a Dask ``scheduler`` on (it runs sweeps); read without importing it."""
    if figure == "all":
        return True
    tree = ast.parse((_HERE / f"{module_name(figure)}.py").read_text())
    return any((isinstance(node, ast.Name) and node.id == "scheduler")
               or (isinstance(node, ast.keyword) and node.arg == "scheduler") for node in ast.walk(tree))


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


def _declared(figure: str, name: str, default):
    """The module-level constant ``name`` of a figure's module (a literal), read without importing it."""
    path = _HERE / f"{module_name(figure)}.py"
    if not path.exists():
        return default
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == name for t in node.targets):
            return ast.literal_eval(node.value)
    return default


def reads(figure: str) -> tuple:
    """The figures whose cached runs ``figure`` reads (its module's ``READS``; () if none): `figure all`
    makes it after them."""
    return tuple(_declared(figure, "READS", ()))


def cost_hint(figure: str) -> float:
    """The figure's declared cost hint (its module's ``COST``, 0 if none): of the figures ready to start, the
    larger hint starts first (the longest first, and those that compile the numba kernels side by side)."""
    return float(_declared(figure, "COST", 0))


def figure_order(names) -> list:
    """``names`` in the order `figure all` starts them: every figure after the figures it `reads`; among the
    ready ones the largest `cost_hint` first, then those another figure reads, then the registry's order."""
    names = list(names)
    deps = {n: [d for d in reads(n) if d in names and d != n] for n in names}
    read_by_others = {d for n in names for d in deps[n]}
    key = {n: (-cost_hint(n), n not in read_by_others, k) for k, n in enumerate(names)}
    order, placed = [], set()
    while len(order) < len(names):
        ready = [n for n in names if n not in placed and all(d in placed for d in deps[n])]
        if not ready:  # a cycle of declarations: the rest in the registry's order
            ready = [n for n in names if n not in placed]
        nxt = min(ready, key=key.get)
        order.append(nxt)
        placed.add(nxt)
    return order


def _pool_results(pool, order, job_args):
    """Run the figures of ``order`` on ``pool``, each submitted once the figures it `reads` are done; yield
    each figure's `_figure_job` result as it finishes."""
    from concurrent.futures import FIRST_COMPLETED, wait

    names = set(order)
    deps = {n: [d for d in reads(n) if d in names and d != n] for n in order}
    pending, finished, running = list(order), set(), {}
    while pending or running:
        for n in [n for n in pending if all(d in finished for d in deps[n])] or ([] if running else pending[:1]):
            pending.remove(n)
            running[pool.submit(_figure_job, n, *job_args)] = n
        done, _ = wait(list(running), return_when=FIRST_COMPLETED)
        for fut in done:
            finished.add(running.pop(fut))
            yield fut.result()


def _make_all(out_dir, *, quick, progress, workers=None, **options):
    """Every figure, on ``workers`` processes (default: one per core, at most 2 figures at a time).

    Each figure's printed numbers appear as a block when it is done; a failing figure does
    not stop the others, and the failures are raised together at the end.
    """
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor

    from chemomech.progress import progress_bar
    from chemomech.results import cache_is_fresh

    names = list(available())
    order = figure_order(names)
    n = workers or min(2, os.cpu_count() or 1)
    results, errors = {}, []
    bar = progress_bar(len(names), "figures", progress, unit="figure", delay=0.0, leave=True)
    try:
        if n <= 1:
            jobs = (_figure_job(f, out_dir, quick, options, cache_is_fresh()) for f in order)
            done = iter(jobs)
        else:
            pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"))
            done = _pool_results(pool, order, (out_dir, quick, options, cache_is_fresh(), True))
        for name, summary, text, error in done:
            print(f"--- {name}\n{text.rstrip()}" + (f"\nFAILED: {error}" if error else ""))
            if error:
                errors.append(f"{name}: {error}")
            else:
                results[name] = summary
            bar.update(1)
    except BaseException:  # interrupted (Ctrl-C, or SIGTERM sent to this process alone): stop the workers now
        if n > 1:
            from comparisons.sweep import stop_workers

            _remove_stages_of(out_dir, stop_workers(pool))
            n = 1
        raise
    finally:
        bar.close()
        if n > 1:
            pool.shutdown(wait=False, cancel_futures=True)
    print(f"all figures written to {Path(out_dir).resolve()}")
    if errors:
        from chemomech.errors import ConvergenceError, WriteError

        message = f"{len(errors)} of {len(names)} figures failed: " + "; ".join(errors)
        if any(e.split(": ", 1)[1].startswith("WriteError: ") for e in errors):  # a full disk, say: exit 4, not 3
            raise WriteError(None, message)
        raise ConvergenceError(message)
    return {name: results[name] for name in names}


def make_figure(name: str, out_dir=Path("figures"), *, quick=False, progress=True, **options):
    """Make one figure (or every figure for ``name='all'``, two at a time); returns its summary dict.

    The figure is made in a staging folder and its files moved into ``out_dir`` together when it
    is done (see the module's docstring); a write the disk refuses raises
    `chemomech.errors.WriteError`.
    """
    from chemomech.results import make_folder

    out_dir = make_folder(out_dir)
    if name == "all":
        return _make_all(out_dir, quick=quick, progress=progress, **options)
    mod = importlib.import_module(f"{__name__}.{module_name(name)}")
    params = inspect.signature(mod.make).parameters
    takes_any = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    kwargs = {k: v for k, v in options.items() if takes_any or k in params}
    if "progress" in params:
        kwargs["progress"] = progress
    with _staged(out_dir, name) as stage:
        return mod.make(stage, quick=quick, **kwargs)


class _FinalPaths:
    """A text stream that shows the staging folder's paths as the output folder's (what the figure printed)."""

    def __init__(self, stream, stage: Path, out_dir: Path):
        self._stream, self._old, self._new = stream, str(stage), str(out_dir)

    def write(self, text):
        return self._stream.write(text.replace(self._old, self._new))

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _remove_stages_of(out_dir: Path, pids):
    """Remove the staging folders of the (stopped) worker processes ``pids`` in ``out_dir``."""
    import shutil

    for pid in pids:
        for p in Path(out_dir).glob(f".*.staging-{pid}-*"):
            shutil.rmtree(p, ignore_errors=True)


def _remove_stale_stages(out_dir: Path):
    import shutil
    import time

    from chemomech.results import STALE_SECONDS

    for p in out_dir.glob(".*.staging-*"):
        try:
            if p.is_dir() and not p.is_symlink() and time.time() - p.stat().st_mtime > STALE_SECONDS:
                shutil.rmtree(p, ignore_errors=True)
        except OSError:
            pass


def _commit(stage: Path, out_dir: Path):
    """Move every file the figure wrote in ``stage`` to the same place under ``out_dir`` (data first, pictures last)."""
    from chemomech.results import write_error

    files = [p for p in stage.rglob("*") if p.relative_to(stage).parts[0] != "cache" and p.is_file()]
    files.sort(key=lambda p: (p.suffix == ".png", str(p)))
    for f in files:
        dest = out_dir / f.relative_to(stage)
        try:
            dest.parent.mkdir(parents=True, exist_ok=True)
            os.replace(f, dest)
        except OSError as exc:
            raise write_error(dest, exc) from None


@contextlib.contextmanager
def _staged(out_dir: Path, name: str):
    """A staging folder for one figure in ``out_dir``: its files moved into ``out_dir`` on success, removed always."""
    import shutil
    import sys
    import tempfile

    from chemomech.results import make_folder, write_error

    _remove_stale_stages(out_dir)
    make_folder(out_dir / "cache")
    try:
        stage = Path(tempfile.mkdtemp(prefix=_STAGING.format(name=name, pid=os.getpid()), dir=out_dir))
    except OSError as exc:
        raise write_error(out_dir / f"{name}.png", exc) from None
    try:
        try:
            os.symlink(os.path.join("..", "cache"), stage / "cache")
        except OSError as exc:
            raise write_error(stage / "cache", exc) from None
        stdout = sys.stdout
        sys.stdout = _FinalPaths(stdout, stage, out_dir)
        try:
            yield stage
        except OSError as exc:  # a picture or table the disk refused (the data come as WriteError)
            if exc.errno not in _WRITE_ERRNOS or type(exc) is not OSError:
                raise
            raise write_error(Path(exc.filename) if exc.filename else out_dir / f"{name}.png", exc) from None
        finally:
            sys.stdout = stdout
        _commit(stage, out_dir)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
