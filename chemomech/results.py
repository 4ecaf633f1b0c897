"""The shared result schema (docs/model.md section 8), netCDF output and the run cache.

Every solver builds a `Result` (coordinates, variables with their dimensions, and
attributes) and, unless asked for the light object, returns it as an
``xarray.Dataset``. The attributes follow one rule for every solver:

* ``solver``, the scales (``scale_length_mm`` ...), every physical parameter under its
  field name, the machine (``machine_*``) and the creation time;
* the numerical settings under their own names (``nodes``, ``cells``, ``dr``, ``rtol`` ...);
* ``wall_time_s``: the solver's wall time in seconds (setup excluded, see each solver);
* ``stats_<name>``: integer run statistics (steps, rejected steps, solves ...).

Output times follow one rule, `save_times`: 0, h, 2h, ... and always tau_end.

Files are written by `write_atomic` straight through netCDF4 (no dask scheduler is
started): to a temporary file in the target folder, renamed when complete, removed on
any failure or interrupt, so no half-written file is ever left.

`cached_run` is the one keyed run cache; its entries cannot lie (see its docstring).
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import functools
import hashlib
import json
import logging
import math
import os
import platform
import time
from pathlib import Path

import numpy as np

from .files import (STALE_SECONDS, _nc_dtype, _parts, atomic_file, check_output_path, make_folder,  # noqa: F401
                    read_result, remove_stale_temporaries, resolve_target, write_atomic, write_error)
from .parameters import Scales, as_attrs
from .schema import VARIABLE_ATTRS, Result, _attr_value  # noqa: F401

__all__ = ["VARIABLE_ATTRS", "Result", "make_result", "save_times", "write_atomic", "read_result",
           "machine_info", "key_digest", "source_digest", "data_checksum", "cached_run", "fresh_cache",
           "cache_is_fresh", "check_output_path", "package_version", "atomic_file", "remove_stale_temporaries",
           "resolve_target", "write_error", "make_folder", "STALE_SECONDS"]

log = logging.getLogger(__name__)



def save_times(tau_end: float, save_every: float) -> np.ndarray:
    """The saved times of every solver: 0, h, 2h, ... (h = save_every) and always tau_end.

    A multiple of h within 1e-9 tau_end of tau_end is replaced by tau_end itself
    (no near-duplicate last time).

    >>> save_times(1.0, 0.3).tolist()
    [0.0, 0.3, 0.6, 0.8999999999999999, 1.0]
    >>> save_times(1.0, 0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    """
    n = int(math.floor(tau_end / save_every + 1e-9))
    t = np.arange(n + 1) * save_every
    if tau_end - t[-1] > 1e-9 * tau_end:
        t = np.append(t, tau_end)
    else:
        t[-1] = tau_end
    return t


def machine_info() -> dict:
    """A few facts about the machine a result was computed on."""
    return {
        "machine": platform.machine(),
        "python": platform.python_version(),
        "cpu_count": os.cpu_count() or 0,
        "node": platform.node(),
    }


def package_version() -> str:
    """The version of this distribution: ``chemomech.__version__``, which pyproject.toml's version is read from.

    Not from the installed metadata: `importlib.metadata` costs 50 ms to import and search, a
    tenth of ``biofilm run lagrangian`` (measured), and a bare source tree has none.
    """
    from chemomech import __version__

    return __version__


def make_result(*, solver: str, coords: dict, variables: dict, params=None, settings: dict | None = None,
                stats: dict | None = None, wall_time_s: float | None = None, scales: Scales | None = None,
                extra: dict | None = None) -> Result:
    """A `Result` with the shared attributes (module docstring) attached.

    Parameters
    ----------
    solver : str
        ``'lagrangian'``, ``'eulerian'`` or ``'nutrient3d'``.
    coords, variables : dict
        As for `Result`.
    params : dataclass or sequence of dataclasses, optional
        Parameter objects; their fields become attributes.
    settings : dict
        The numerical settings that actually ran, under their own names.
    stats : dict
        Integer run statistics, stored as ``stats_<name>``.
    wall_time_s : float
        Solver wall time (s).
    extra : dict
        Further attributes (method descriptions, notes).
    """
    scales = scales or Scales()
    attrs = {"solver": solver, "package_version": package_version()}
    attrs.update(as_attrs(scales, "scale_"))
    if params is not None:
        for p in params if isinstance(params, (list, tuple)) else [params]:
            if dataclasses.is_dataclass(p):
                attrs.update(as_attrs(p))
    attrs.update({f"machine_{k}": v for k, v in machine_info().items()})
    attrs["created"] = time.strftime("%Y-%m-%dT%H:%M:%S")
    for k, v in (settings or {}).items():
        attrs[k] = v
    for k, v in (stats or {}).items():
        attrs[f"stats_{k}"] = int(v)
    if wall_time_s is not None:
        attrs["wall_time_s"] = float(wall_time_s)
    attrs.update(extra or {})
    return Result(coords, variables, {k: _attr_value(v) for k, v in attrs.items()})


# ------------------------------------------------------------------ cache

def key_digest(key, length: int = 20) -> str:
    """Stable hex digest of a JSON-serialisable key (sorted keys; other objects by repr)."""
    text = json.dumps(key, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:length]


#: the files of a package that `source_digest` reads: its code and the data it loads
_SOURCE_SUFFIXES = (".py", ".json", ".csv", ".toml", ".txt")


@functools.lru_cache(maxsize=None)
def source_digest(*packages: str) -> str:
    """Digest of the source of the named packages (every ``.py`` and package data file, path and content).

    A cache key that carries it changes whenever the code that produced a result
    changes, so a cached entry is never served to code that would compute otherwise.
    Names may be packages (``'lagrangian'``) or modules (``'comparisons.studies'``).
    A package's data files count as its code (``nutrient3d/defaults.json``, the table a run
    given no spacing falls back on); compiled files (``__pycache__``: bytecode, numba's cache)
    do not.
    """
    import importlib.util

    h = hashlib.sha256()
    for name in sorted(set(packages)):
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise ValueError(f"source_digest: cannot locate {name!r}")
        origin = Path(spec.origin)
        files = sorted(f for f in origin.parent.rglob("*") if f.is_file() and "__pycache__" not in f.parts
                       and f.suffix in _SOURCE_SUFFIXES) if origin.name == "__init__.py" else [origin]
        for f in files:
            h.update(f"{name}:{f.relative_to(origin.parent)}\n".encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:20]


def data_checksum(obj) -> str:
    """sha256 of every variable's name, dimensions, dtype and bytes (attributes excluded)."""
    coords, variables, _ = _parts(obj)
    h = hashlib.sha256()
    for name, (d, arr, _) in sorted({**coords, **variables}.items()):
        dtype, data = _nc_dtype(np.asarray(arr))
        data = np.ascontiguousarray(data)
        h.update(f"{name}|{','.join(d)}|{data.dtype.str if dtype is not str else 'str'}|{data.shape}\n".encode())
        h.update(data.tobytes() if dtype is not str else "\x00".join(data.ravel().tolist()).encode())
    return h.hexdigest()


_FRESH = contextvars.ContextVar("chemomech_fresh_cache", default=False)


@contextlib.contextmanager
def fresh_cache(on: bool = True):
    """Within this block `cached_run` and the sweep runner ignore (and overwrite) cached entries."""
    token = _FRESH.set(bool(on))
    try:
        yield
    finally:
        _FRESH.reset(token)


def cache_is_fresh() -> bool:
    """True inside `fresh_cache` (``--fresh`` on the command line)."""
    return _FRESH.get()


def full_key(key: dict, packages) -> dict:
    """The stored key: the caller's key plus the package version and the source digest."""
    return {"key": key, "package_version": package_version(), "source": source_digest(*packages),
            "source_packages": sorted(packages)}


#: the packages whose code produces a solver result
SOLVER_PACKAGES = ("chemomech", "lagrangian", "eulerian", "nutrient3d")


def load_verified(path: Path, stored_key: dict):
    """The dataset cached at ``path`` if its stored key and checksum match, else None (one warning)."""
    try:
        ds = read_result(path)
    except Exception as exc:  # noqa: BLE001 - unreadable entry: recompute
        log.warning("cache entry %s is unreadable (%s): recomputing", path, type(exc).__name__)
        return None
    text = json.dumps(stored_key, sort_keys=True, default=repr)
    if ds.attrs.get("cache_key") != text:
        log.warning("cache entry %s was made for another key or code version: recomputing", path)
        return None
    if ds.attrs.get("cache_checksum") != data_checksum(ds):
        log.warning("cache entry %s fails its checksum: recomputing", path)
        return None
    return ds


def cached_run(cache_dir, name: str, key: dict, compute, *, packages=SOLVER_PACKAGES):
    """The dataset stored as ``cache_dir/NAME-<digest>.nc``, or ``compute()`` stored there first.

    The cache cannot lie:

    * the digest covers ``key`` (every parameter that changes the result, physics and
      numerics), the package version and `source_digest` of ``packages``;
    * each entry stores that full key and a `data_checksum` of its data, both verified on
      read; an unreadable or mismatched entry is recomputed with one warning and replaced
      atomically;
    * inside `fresh_cache` (``--fresh``) entries are ignored and overwritten.

    ``compute`` may return a `Result` or an ``xarray.Dataset``; a Dataset is returned.
    """
    stored_key = full_key(key, packages)
    path = Path(cache_dir) / f"{name}-{key_digest(stored_key)}.nc"
    if path.exists() and not cache_is_fresh():
        ds = load_verified(path, stored_key)
        if ds is not None:
            log.info("using cached %s", path)
            return ds
    ds = compute()
    if isinstance(ds, Result):
        ds = ds.to_dataset()
    ds.attrs["cache_key"] = json.dumps(stored_key, sort_keys=True, default=repr)
    ds.attrs["cache_checksum"] = data_checksum(ds)
    write_atomic(ds, path)
    return ds
