"""Small picklable tasks for the sweep-runner tests (importable by worker processes)."""

import os
import time
from pathlib import Path


def square(x, marker_dir=None, delay=0.0):
    """x^2 after an optional delay; leaves a marker file per call to count executions.

    The environment variable ``SQUARE_DELAY`` (seconds), if set, replaces ``delay``: a run can be
    slowed without changing the task's arguments, so its cache keys stay those of a fast run.
    """
    if marker_dir is not None:
        Path(marker_dir).mkdir(parents=True, exist_ok=True)
        (Path(marker_dir) / f"{x}-{os.getpid()}-{time.time_ns()}").touch()
    time.sleep(float(os.environ.get("SQUARE_DELAY", delay)))
    return {"x": x, "y": x * x}


def dataset_task(n):
    import numpy as np
    import xarray as xr

    return xr.Dataset({"y": ("i", np.arange(n, dtype=float) ** 2)})


def failing(x):
    if x == 2:
        raise ValueError("x = 2 is bad")
    return {"x": x}
