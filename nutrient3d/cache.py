"""Cache of expensive runs: netCDF files in ``out_dir/cache`` keyed by a hash of the run's parameters.

A figure asks `cached(out_dir, "C", key, compute)`; if ``cache/C-<hash>.nc`` exists it is read,
otherwise ``compute()`` runs and its dataset is written atomically (`chemomech.results.write_atomic`).
The key must hold every parameter that changes the result (physics and numerics).
"""

from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path

__all__ = ["cache_path", "cached"]

log = logging.getLogger(__name__)


def cache_path(out_dir, name: str, key: dict) -> Path:
    """``out_dir/cache/NAME-<12 hex digits of sha1(key)>.nc``."""
    text = json.dumps(key, sort_keys=True, default=repr)
    digest = hashlib.sha1(text.encode()).hexdigest()[:12]
    return Path(out_dir) / "cache" / f"{name}-{digest}.nc"


def cached(out_dir, name: str, key: dict, compute):
    """Return the cached dataset for ``key`` or compute, store and return it."""
    from chemomech.results import read_result, write_atomic

    path = cache_path(out_dir, name, key)
    if path.exists():
        log.info("using cached %s", path)
        return read_result(path)
    ds = compute()
    ds.attrs["cache_key"] = json.dumps(key, sort_keys=True, default=repr)
    write_atomic(ds, path)
    return ds
