"""One sweep runner for every parameter sweep (fig3's xi sweep, the accuracy-cost and
stability studies, parameter fits).

A sweep maps a module-level function ``task(**kwargs) -> xarray.Dataset | dict``
over a list of keyword dictionaries. It runs locally in parallel by default
(a process pool, one worker per core) or on a Dask distributed cluster when
given a scheduler address (``tcp://host:8786``) or a ``distributed.Client``.

Every finished run is written to a cache folder at once, keyed by the task's
qualified name, its parameters, the package version and a digest of the code's
source (netCDF for datasets, JSON for dicts; each entry stores its key and a
checksum of its data, verified on read), in
the process that collects results, so an interrupted sweep resumes without
recomputing and no finished result is lost. Writes are atomic (temporary
file + rename).

Example
-------
>>> from comparisons.sweep import run_sweep
>>> # results = run_sweep(my_task, [{"xi": 2.0}, {"xi": 20.0}], cache_dir="results/cache/xi")
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

__all__ = ["run_sweep", "cache_key", "cached_result", "SweepError"]

log = logging.getLogger(__name__)


class SweepError(RuntimeError):
    """A task of the sweep failed; the message names its parameters."""


def _jsonable(v):
    if isinstance(v, (np.floating, float)):
        v = float(v)
        return "inf" if math.isinf(v) else ("nan" if math.isnan(v) else repr(v))
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in sorted(v.items())}
    if hasattr(v, "__dataclass_fields__"):
        import dataclasses

        return {"__class__": type(v).__name__, **_jsonable(dataclasses.asdict(v))}
    return v


def _task_name(task) -> str:
    return f"{task.__module__}.{task.__qualname__}"


def _stored_key(task, kwargs) -> dict:
    """What a cache entry is for: the task, its parameters, the package version and the code's digest.

    The digest covers the core and the solvers and the task's own module
    (`chemomech.results.source_digest`), so an entry made by other code is never served.
    """
    from chemomech.results import SOLVER_PACKAGES, full_key

    key = full_key({"task": _task_name(task), "kwargs": _jsonable(kwargs)}, SOLVER_PACKAGES + (task.__module__,))
    return json.loads(json.dumps(key, default=repr))  # as stored: JSON values only


def cache_key(task, kwargs: dict) -> str:
    """Stable hash of the task's qualified name, its parameters, the version and the source digest."""
    from chemomech.results import key_digest

    return key_digest(_stored_key(task, kwargs))


def _paths(cache_dir: Path, task, kwargs):
    stem = f"{task.__name__}-{cache_key(task, kwargs)}"
    return cache_dir / f"{stem}.nc", cache_dir / f"{stem}.json"


def _json_checksum(result) -> str:
    import hashlib

    return hashlib.sha256(json.dumps(result, sort_keys=True).encode()).hexdigest()


def cached_result(task, kwargs, cache_dir):
    """The cached result of ``task(**kwargs)``, or None (absent, unreadable or not matching: one warning).

    Inside `chemomech.results.fresh_cache` (``--fresh``) the cache is ignored.
    """
    from chemomech.results import cache_is_fresh, load_verified

    if cache_is_fresh():
        return None
    nc, js = _paths(Path(cache_dir), task, kwargs)
    stored = _stored_key(task, kwargs)
    if nc.exists():
        return load_verified(nc, stored)
    if js.exists():
        try:
            entry = json.loads(js.read_text())
            ok = entry.get("key") == stored and \
                entry.get("checksum") == _json_checksum(entry["result"])
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            log.warning("cache entry %s is unreadable (%s): recomputing", js, type(exc).__name__)
            return None
        if not ok:
            log.warning("cache entry %s does not match its key or checksum: recomputing", js)
            return None
        return entry["result"]
    return None


def _store(result, task, kwargs, cache_dir: Path):
    from chemomech.results import atomic_file

    nc, js = _paths(cache_dir, task, kwargs)
    stored = _stored_key(task, kwargs)
    if isinstance(result, dict):
        body = _jsonable_result(result)
        with atomic_file(js) as tmp, open(tmp, "w") as f:  # temporary file, renamed when written
            json.dump({"key": stored, "checksum": _json_checksum(body), "result": body}, f, indent=1)
    else:
        from chemomech.results import Result, data_checksum, write_atomic

        if isinstance(result, Result):
            result = result.to_dataset()
        result.attrs["sweep_task"] = _task_name(task)
        result.attrs["sweep_kwargs"] = json.dumps(_jsonable(kwargs), sort_keys=True)
        result.attrs["cache_key"] = json.dumps(stored, sort_keys=True, default=repr)
        result.attrs["cache_checksum"] = data_checksum(result)
        write_atomic(result, nc)


def _jsonable_result(d):
    if isinstance(d, dict):
        return {str(k): _jsonable_result(v) for k, v in d.items()}
    if isinstance(d, (list, tuple)):
        return [_jsonable_result(x) for x in d]
    if isinstance(d, np.ndarray):
        return d.tolist()
    if isinstance(d, (np.floating,)):
        return float(d)
    if isinstance(d, (np.integer,)):
        return int(d)
    return d


def _call(task, kwargs):
    return task(**kwargs)


#: seconds the workers of an interrupted pool get to stop on their own (`stop_workers`)
STOP_GRACE = 3.0


def stop_workers(pool, grace: float = STOP_GRACE):
    """Stop a `ProcessPoolExecutor` now: pending work cancelled, every worker interrupted.

    Each worker gets SIGINT (a KeyboardInterrupt, as Ctrl-C in a terminal would give it: it removes
    its temporary files and staging folder), ``grace`` seconds to end, then SIGTERM and finally
    SIGKILL. Used when the parent is interrupted by a signal sent to it alone (``kill``, ``docker
    stop``, Slurm: SIGTERM), which its workers never see: ``shutdown(wait=True)`` would wait for
    every running task to finish. Returns the process ids stopped.
    """
    import signal
    import time

    procs = [p for p in dict(getattr(pool, "_processes", None) or {}).values() if p is not None]
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(OSError, ValueError):
            if p.is_alive():
                os.kill(p.pid, signal.SIGINT)
    deadline = time.monotonic() + grace
    for p in procs:
        with contextlib.suppress(ValueError):
            p.join(max(0.0, deadline - time.monotonic()))
    for stop in ("terminate", "kill"):
        for p in procs:
            with contextlib.suppress(OSError, ValueError):
                if p.is_alive():
                    getattr(p, stop)()
        for p in procs:
            with contextlib.suppress(ValueError):
                p.join(1.0)
    return [p.pid for p in procs]


#: local worker processes of a sweep given no ``workers`` (None: one per core). `local_workers` sets it
#: for a whole process: ``figure all`` sets 1 in its figure workers, which already make two figures at a
#: time; a sweep's own pool there would start fresh interpreters (spawn) that import the whole stack
#: again, ~3 s of CPU each, for no speed-up on two cores (fig3 quick: 14.2 s of CPU in a worker
#: against 4.7 s in one process, measured)
_DEFAULT_WORKERS = None


def local_workers(n=None):
    """Set the local worker processes of this process's sweeps given no ``workers`` (None: one per core)."""
    global _DEFAULT_WORKERS
    _DEFAULT_WORKERS = n


def default_workers():
    """The local worker processes of a sweep given no ``workers`` (`local_workers`; None: one per core)."""
    return _DEFAULT_WORKERS


def run_sweep(task, param_list, *, cache_dir, scheduler=None, workers=None, progress=True,
              desc=None, raise_errors=True):
    """Run ``task(**kw)`` for every ``kw`` in ``param_list``; return the results in order.

    Parameters
    ----------
    task : callable
        A module-level (picklable) function returning an ``xarray.Dataset`` or a dict of
        JSON-serialisable values.
    param_list : sequence of dict
        Keyword arguments of each run.
    cache_dir : path
        Folder of the cache; finished runs are stored there immediately.
    scheduler : str or distributed.Client, optional
        Dask scheduler address (``tcp://...``) or a client; None runs locally.
    workers : int, optional
        Local worker processes (default: `default_workers`, else the number of cores; 1 runs in
        this process).
    progress : bool
        Show a tqdm progress bar.
    raise_errors : bool
        If True (default) a failing task raises `SweepError` after the other finished results
        are stored; if False its result is ``{"error": message}`` (not cached).
    """
    from chemomech.progress import progress_bar

    from chemomech.results import make_folder

    cache_dir = make_folder(cache_dir)
    param_list = [dict(p) for p in param_list]
    results = [cached_result(task, kw, cache_dir) for kw in param_list]
    todo = [i for i, r in enumerate(results) if r is None]
    log.info("sweep %s: %d runs, %d cached", _task_name(task), len(param_list), len(param_list) - len(todo))
    bar = progress_bar(len(param_list), desc or task.__name__, progress, unit="run", delay=0.0)
    bar.update(len(param_list) - len(todo))
    errors = []

    def collect(i, fut_result, exc):
        if exc is not None:
            msg = f"{type(exc).__name__}: {exc}"
            errors.append(f"task {task.__name__}({param_list[i]}) failed: {msg}")
            results[i] = {"error": msg}
        else:
            _store(fut_result, task, param_list[i], cache_dir)
            results[i] = fut_result
        bar.update(1)

    try:
        if not todo:
            pass
        elif scheduler is not None:
            _run_dask(task, param_list, todo, scheduler, collect)
        else:
            n = workers or _DEFAULT_WORKERS or os.cpu_count() or 1
            if n <= 1 or len(todo) == 1:
                for i in todo:
                    try:
                        r = task(**param_list[i])
                    except Exception as exc:  # noqa: BLE001 - reported with its parameters
                        collect(i, None, exc)
                    else:
                        collect(i, r, None)
            else:
                pool = ProcessPoolExecutor(max_workers=min(n, len(todo)))
                try:
                    futs = {pool.submit(_call, task, param_list[i]): i for i in todo}
                    for fut in as_completed(futs):
                        exc = fut.exception()
                        collect(futs[fut], None if exc else fut.result(), exc)
                except BaseException:  # an interrupt (SIGTERM to this process alone) or a failed store
                    stop_workers(pool)
                    raise
                pool.shutdown(wait=True)
    finally:
        bar.close()
    if errors and raise_errors:
        raise SweepError("; ".join(errors))
    return results


def _drop_failed_default_client():
    """Close the default Dask client if it is one whose connection failed.

    A ``Client`` whose constructor fails (a port that answers garbage) has already made itself the
    default client; left so, dask and xarray (which picks its netCDF file locks from the default
    scheduler) try its dead address for the rest of the process (measured: a later ``to_netcdf``
    in the same process failed after 30 s connecting to it).
    """
    from distributed import default_client

    try:
        client = default_client()
    except ValueError:
        return
    if client.status != "running":          # a failed constructor leaves it "connecting"
        with contextlib.suppress(Exception):
            client.close(timeout=2)


def _run_dask(task, param_list, todo, scheduler, collect):
    from distributed import Client
    from distributed import as_completed as dask_completed

    own = not hasattr(scheduler, "submit")
    try:
        client = Client(scheduler) if own else scheduler
    except Exception as exc:  # noqa: BLE001 - whatever answered is no usable scheduler (a refused port, a
        # server that is not Dask: its reply read as a frame length gave a MemoryError of 3 EiB)
        _drop_failed_default_client()
        raise ConnectionError(f"cannot connect to the Dask scheduler {scheduler} "
                              f"({type(exc).__name__}: {str(exc)[:200]})") from None
    try:
        futs = []
        index = {}
        for i in todo:
            key = f"{task.__name__}-{cache_key(task, param_list[i])}"
            f = client.submit(_call, task, param_list[i], key=key, pure=False)
            futs.append(f)
            index[f.key] = i
        for fut in dask_completed(futs):
            i = index[fut.key]
            if fut.status == "error":
                collect(i, None, fut.exception())
            else:
                collect(i, fut.result(), None)
    finally:
        if own:
            with contextlib.suppress(Exception):
                client.close()
