"""The shared result schema (SPEC section 7) and atomic netCDF output.

Every solver returns an ``xarray.Dataset`` with dimensionless values, the time
coordinate ``tau``, the biofilm radius ``r_b(tau)``, the scales as attributes
(``scale_length_mm`` ...) and every run parameter as attributes. Results are
written to ``FILE.nc.tmp`` and renamed to ``FILE.nc`` only when complete, so
an interrupted or failed run leaves no half-written file.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import logging
import os
import platform
import time
from pathlib import Path

from .parameters import Scales, as_attrs

__all__ = ["VARIABLE_ATTRS", "finalize_dataset", "write_atomic", "read_result", "machine_info", "key_digest",
           "cached_run"]

#: long names and units of the shared variables (values are dimensionless)
VARIABLE_ATTRS = {
    "tau": ("time", "tau_0 = 10 h"),
    "R0": ("material (initial) radial coordinate", "R_b0 = 2 mm"),
    "r": ("radial position", "R_b0 = 2 mm"),
    "z": ("depth coordinate (0 at the agar surface)", "R_b0 = 2 mm"),
    "x": ("x", "R_b0 = 2 mm"),
    "y": ("y", "R_b0 = 2 mm"),
    "r_b": ("biofilm radius", "R_b0 = 2 mm"),
    "v": ("radial velocity", "R_b0/tau_0 = 3.33 um/min"),
    "c": ("nutrient concentration", "c_0"),
    "c_surface": ("nutrient concentration at z = 0", "c_0"),
    "c_center": ("nutrient concentration at r = 0, z = 0", "c_0"),
    "uptake_total": ("cumulative nutrient taken up by the biofilm", "c_0 R_b0^3"),
    "growth_stretch": ("growth stretch lambda_g", "1"),
    "vertical_stretch": ("vertical stretch gamma (thickness / H)", "1"),
    "sigma_rr": ("radial Cauchy stress", "G_b = 1 kPa"),
    "sigma_tt": ("circumferential Cauchy stress", "G_b = 1 kPa"),
    "anisotropy": ("stress anisotropy alpha", "1"),
    "amplitude": ("wrinkle amplitude A~ = k_w A", "1"),
    "shape": ("wrinkle shape S~", "1"),
    "phase": ("diffuse interface (1 inside the biofilm)", "1"),
}


def machine_info() -> dict:
    """A few facts about the machine a result was computed on."""
    return {
        "machine": platform.machine(),
        "python": platform.python_version(),
        "cpu_count": os.cpu_count() or 0,
        "node": platform.node(),
    }


def finalize_dataset(ds, *, solver: str, params=None, scales: Scales | None = None, extra: dict | None = None):
    """Attach the schema's attributes: units, scales, parameters, solver and machine.

    Parameters
    ----------
    ds : xarray.Dataset
        The solver's result (modified in place and returned).
    solver : str
        Name of the solver (``'lagrangian'``, ``'eulerian'``, ``'nutrient3d'``).
    params : dataclass or sequence of dataclasses, optional
        Parameter objects; their fields become attributes.
    scales : Scales, optional
        Dimensional scales (default `Scales()`).
    extra : dict, optional
        More attributes (numerical settings, wall time, ...).
    """
    scales = scales or Scales()
    for name, (long_name, units) in VARIABLE_ATTRS.items():
        if name in ds.variables:
            ds[name].attrs.setdefault("long_name", long_name)
            ds[name].attrs.setdefault("units", "dimensionless, scaled by " + units)
    ds.attrs["solver"] = solver
    ds.attrs.update(as_attrs(scales, "scale_"))
    if params is not None:
        plist = params if isinstance(params, (list, tuple)) else [params]
        for p in plist:
            if dataclasses.is_dataclass(p):
                ds.attrs.update(as_attrs(p))
    ds.attrs.update({f"machine_{k}": v for k, v in machine_info().items()})
    ds.attrs["created"] = time.strftime("%Y-%m-%dT%H:%M:%S")
    for k, v in (extra or {}).items():
        if v is None:
            v = "none"
        elif isinstance(v, bool):
            v = int(v)
        ds.attrs[k] = v
    return ds


def write_atomic(ds, path) -> Path:
    """Write ``ds`` to netCDF at ``path`` via a temporary file renamed on success.

    Nothing is left at ``path`` (nor the temporary) if writing fails.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
    return path


def read_result(path):
    """Open a result file written by `write_atomic` (loaded into memory, file closed)."""
    import xarray as xr

    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def key_digest(key, length: int = 20) -> str:
    """Stable hex digest of a JSON-serialisable key (sorted keys; other objects by repr)."""
    text = json.dumps(key, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:length]


def cached_run(cache_dir, name: str, key: dict, compute):
    """The dataset stored as ``cache_dir/NAME-<digest of key>.nc``, or ``compute()`` stored there first.

    The key must hold every parameter that changes the result (physics and numerics).
    """
    path = Path(cache_dir) / f"{name}-{key_digest(key)}.nc"
    if path.exists():
        logging.getLogger(__name__).info("using cached %s", path)
        return read_result(path)
    ds = compute()
    ds.attrs["cache_key"] = json.dumps(key, sort_keys=True, default=repr)
    write_atomic(ds, path)
    return ds
