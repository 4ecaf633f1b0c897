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
import re
import secrets
import tempfile
import time
from pathlib import Path

import numpy as np

from .parameters import Scales, as_attrs

__all__ = ["VARIABLE_ATTRS", "Result", "make_result", "save_times", "write_atomic", "read_result",
           "machine_info", "key_digest", "source_digest", "data_checksum", "cached_run", "fresh_cache",
           "cache_is_fresh", "check_output_path", "package_version", "atomic_file", "remove_stale_temporaries",
           "resolve_target", "write_error", "make_folder", "STALE_SECONDS"]

log = logging.getLogger(__name__)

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
    "plastic_strain": ("equivalent plastic strain (eps_bar_p; e - sigma_e in deformation theory)", "G_b = 1 kPa"),
    "phase": ("diffuse interface (1 inside the biofilm)", "1"),
}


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


def _attr_value(v):
    if v is None:
        return "none"
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating,)):
        return float(v)
    if isinstance(v, (int, float, str)):
        return v
    if isinstance(v, (list, tuple, np.ndarray)):
        arr = np.asarray(v)
        if arr.dtype.kind in "biuf":
            return arr
    return str(v)


class Result:
    """A solver's output: coordinates, variables and attributes, without xarray.

    The command line writes it straight to netCDF (`write_atomic`); `to_dataset`
    gives the ``xarray.Dataset`` every ``solve`` returns by default.

    Parameters
    ----------
    coords : dict
        Dimension name -> 1D array (the index coordinates, in dimension order).
    variables : dict
        Name -> ``(dims, array)`` or ``(dims, array, attrs)``.
    attrs : dict
        Global attributes.
    """

    def __init__(self, coords: dict, variables: dict, attrs: dict | None = None):
        self.coords = {k: np.asarray(v) for k, v in coords.items()}
        self.variables = {}
        for name, spec in variables.items():
            dims, arr = spec[0], np.asarray(spec[1])
            vattrs = dict(spec[2]) if len(spec) > 2 else {}
            dims = (dims,) if isinstance(dims, str) else tuple(dims)
            if arr.ndim != len(dims):
                raise ValueError(f"variable {name!r}: {arr.ndim}-dimensional data for dims {dims}")
            self.variables[name] = (dims, arr, vattrs)
        self.attrs = dict(attrs or {})
        for name, (long_name, units) in VARIABLE_ATTRS.items():
            target = self.variables[name][2] if name in self.variables else None
            if target is not None:
                target.setdefault("long_name", long_name)
                target.setdefault("units", "dimensionless, scaled by " + units)
        self.coord_attrs = {}
        for name in self.coords:
            if name in VARIABLE_ATTRS:
                long_name, units = VARIABLE_ATTRS[name]
                self.coord_attrs[name] = {"long_name": long_name, "units": "dimensionless, scaled by " + units}

    def __contains__(self, name):
        return name in self.variables or name in self.coords

    def __getitem__(self, name):
        """The array of a variable or coordinate."""
        if name in self.variables:
            return self.variables[name][1]
        return self.coords[name]

    def to_dataset(self):
        """The same content as an ``xarray.Dataset``."""
        import xarray as xr

        ds = xr.Dataset({k: (d, a, dict(at)) for k, (d, a, at) in self.variables.items()},
                        coords={k: (k, v, dict(self.coord_attrs.get(k, {}))) for k, v in self.coords.items()},
                        attrs=dict(self.attrs))
        return ds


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


# ------------------------------------------------------------------ netCDF

def _parts(obj):
    """(coords {name: (dims, array, attrs)}, variables {name: (dims, array, attrs)}, attrs) of a Result or Dataset."""
    if isinstance(obj, Result):
        coords = {k: ((k,), v, obj.coord_attrs.get(k, {})) for k, v in obj.coords.items()}
        return coords, obj.variables, obj.attrs
    coords, variables = {}, {}
    for name, var in obj.variables.items():
        entry = (tuple(var.dims), np.asarray(var.values), dict(var.attrs))
        if name in obj.dims and var.dims == (name,):
            coords[name] = entry
        else:
            variables[name] = entry
    return coords, variables, dict(obj.attrs)


def _nc_dtype(arr):
    if arr.dtype.kind in "US" or arr.dtype == object:
        return str, arr.astype(str)
    if arr.dtype.kind == "b":
        return "i1", arr.astype("i1")
    return arr.dtype, arr


def _write_netcdf(obj, path: Path):
    import netCDF4

    coords, variables, attrs = _parts(obj)
    dims = {}
    for dset in (coords, variables):
        for name, (d, arr, _) in dset.items():
            for dim, n in zip(d, arr.shape):
                if dims.setdefault(dim, n) != n:
                    raise ValueError(f"dimension {dim!r} has lengths {dims[dim]} and {n} ({name!r})")
    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        for dim, n in dims.items():
            nc.createDimension(dim, n)
        for dset in (coords, variables):
            for name, (d, arr, vattrs) in dset.items():
                dtype, data = _nc_dtype(arr)
                var = nc.createVariable(name, dtype, d)
                if data.ndim == 0:
                    var.assignValue(data)
                else:
                    var[...] = data
                for k, v in vattrs.items():
                    var.setncattr(k, _attr_value(v))
        for k, v in attrs.items():
            nc.setncattr(k, _attr_value(v))


#: the temporary files of `atomic_file`: ``.NAME.<8 characters>.tmp`` beside the target (the
#: pattern of `tempfile.mkstemp` too, which wrote them before); only names of our own outputs
_TEMP_RE = re.compile(r"^\..+\.(nc|json|png|csv)\.[a-z0-9_]{8}\.tmp$")
#: a temporary file of that pattern untouched this long was left by a killed process (SIGKILL, power
#: loss): the next write to its folder removes it. Ours live for seconds (written, then renamed).
STALE_SECONDS = 15 * 60


def _umask() -> int:
    """This process's umask (read without changing it where /proc tells; else set and restored)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    old = os.umask(0o022)
    os.umask(old)
    return old


def remove_stale_temporaries(folder, *, age: float = STALE_SECONDS) -> list:
    """Remove the temporary files of our pattern (`_TEMP_RE`) in ``folder`` older than ``age`` seconds.

    Returns the paths removed. A process killed while writing (SIGKILL) cannot remove its own.
    """
    removed = []
    now = time.time()
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    for e in entries:
        if not _TEMP_RE.match(e.name):
            continue
        with contextlib.suppress(OSError):
            if e.is_file(follow_symlinks=False) and now - e.stat(follow_symlinks=False).st_mtime > age:
                os.unlink(e.path)
                removed.append(Path(e.path))
                log.info("removed a stale temporary file %s", e.path)
    return removed


def resolve_target(path, *, flag: str = "path") -> Path:
    """The file a write to ``path`` replaces: ``path`` itself, or the target of a symbolic link.

    A symbolic link is followed (its target is written, the link kept); an existing target that is
    not a regular file (a device node, a FIFO, a socket, a folder) is refused with `ParameterError`
    naming ``flag``, so that no device is ever replaced by a result.
    """
    from .errors import ParameterError

    path = Path(path)
    target = Path(os.path.realpath(path)) if path.is_symlink() else path
    if target.exists() and not target.is_file():
        kind = _file_kind(target)
        raise ParameterError(flag, str(path), "a regular file or a new path",
                             hint=f"{target} is {kind}" + (f", the target of the link {path}" if target != path else ""),
                             problem="is not a regular file")
    return target


def _file_kind(path: Path) -> str:
    import stat

    mode = path.stat().st_mode
    for test, name in ((stat.S_ISREG, "a file"), (stat.S_ISDIR, "a folder"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def write_error(path, exc: OSError, *, need_bytes: int = 0):
    """`WriteError` of a failed write of ``path``: the OS reason in one line.

    ``exc`` may lack an errno (netCDF reports "NetCDF: HDF error"): the reason is then found
    from the file-size limit (``ulimit -f``) and the free space of the folder against
    ``need_bytes``, the size the write needed.
    """
    import errno as errno_mod
    import resource

    from .errors import WriteError

    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    code = getattr(exc, "errno", None)
    if code is None:
        soft = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
        try:
            st = os.statvfs(folder)
            free = st.f_bavail * st.f_frsize
        except OSError:
            free = None
        if soft != resource.RLIM_INFINITY and need_bytes >= soft:
            code = errno_mod.EFBIG
        elif free is not None and free < max(need_bytes, 1 << 20):
            code = errno_mod.ENOSPC
    if code in (errno_mod.ENOSPC,):
        msg = f"no space left on {folder} (writing {path.name})"
    elif code == errno_mod.EDQUOT:
        msg = f"disk quota exceeded on {folder} (writing {path.name})"
    elif code == errno_mod.EFBIG:
        soft = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
        limit = "" if soft == resource.RLIM_INFINITY else f"; the file-size limit (ulimit -f) is {soft:,} bytes"
        msg = f"cannot write {path}: file too large{limit}"
    elif code is not None:
        msg = f"cannot write {path}: {os.strerror(code)}"
    else:
        msg = f"cannot write {path}: {exc}"
    return WriteError(code, msg, str(path))


def make_folder(folder) -> Path:
    """``folder`` created with its parents if missing; `WriteError` if it cannot be (a file in the way ...)."""
    import errno as errno_mod

    from .errors import WriteError

    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        probe = folder
        while not probe.exists() and probe != probe.parent:
            probe = probe.parent
        raise WriteError(errno_mod.ENOTDIR, f"cannot make the folder {folder}: {probe} is {_file_kind(probe)}, "
                                            "not a folder", str(folder)) from None
    except OSError as exc:
        raise write_error(folder / ".", exc) from None
    return folder


@contextlib.contextmanager
def atomic_file(path, *, need_bytes: int = 0):
    """A temporary path beside ``path``, renamed to ``path`` when the block ends without error.

    The temporary file (``.NAME.<8 characters>.tmp``) is created with the permissions a new file
    gets here (0666 less the umask, as ``open`` gives), so the result is not private to its owner
    by accident. On any failure or interrupt it is removed and ``path`` left as it was; an
    `OSError` (and netCDF's errno-less RuntimeError) comes out as `chemomech.errors.WriteError`,
    the OS reason in one line. Stale temporary files of the same pattern (left by a killed
    process) are removed first (`remove_stale_temporaries`). A symbolic ``path`` is followed and
    a target that is not a regular file refused (`resolve_target`).
    """
    import errno as errno_mod

    from .errors import ParameterError, WriteError

    try:
        path = resolve_target(path)
    except ParameterError as exc:  # a folder or a device where the file should be: nothing replaces it
        code = errno_mod.EISDIR if Path(path).is_dir() else errno_mod.EEXIST
        raise WriteError(code, f"cannot write {path}: {exc.hint}; remove it or write elsewhere", str(path)) from None
    make_folder(path.parent)
    remove_stale_temporaries(path.parent)
    mode = 0o666 & ~_umask()
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            break
        except FileExistsError:
            continue
        except OSError as exc:
            raise write_error(path, exc) from None
    else:  # pragma: no cover - 100 collisions of 32 random bits
        raise FileExistsError(f"no free temporary name beside {path}")
    try:
        os.chmod(tmp, mode)  # as open() would create it, whatever the library that writes it does
        yield tmp
        os.replace(tmp, path)
    except WriteError:
        raise
    except (OSError, RuntimeError) as exc:
        if isinstance(exc, RuntimeError) and "NetCDF" not in str(exc) and "HDF" not in str(exc):
            raise
        raise write_error(path, exc, need_bytes=need_bytes) from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def _nbytes(obj) -> int:
    """The bytes of the data of a Result or Dataset (what its netCDF file needs, metadata aside)."""
    coords, variables, _ = _parts(obj)
    return int(sum(np.asarray(arr).nbytes for _, arr, _ in {**coords, **variables}.values()))


def write_atomic(obj, path) -> Path:
    """Write a `Result` or an ``xarray.Dataset`` to netCDF at ``path``, atomically.

    The data go to a uniquely named temporary file in the same folder, renamed to
    ``path`` when complete (`atomic_file`). On any failure or interrupt (KeyboardInterrupt,
    and SIGTERM once the command line has turned it into one) the temporary file is removed
    and ``path`` is left as it was; a write the disk or the file-size limit refuses raises
    `chemomech.errors.WriteError` saying so in one line. A symbolic link is followed (its
    target written); a device node or other non-regular file is refused (`ParameterError`).
    """
    path = Path(path)
    with atomic_file(path, need_bytes=_nbytes(obj) + (64 << 10)) as tmp:
        _write_netcdf(obj, Path(tmp))
    return resolve_target(path)


def read_result(path):
    """Open a result file written by `write_atomic` (loaded into memory, file closed)."""
    import xarray as xr

    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def check_output_path(path, *, flag: str = "--out"):
    """Refuse, before any work, an output file that could not be written.

    The path must not be a directory, a device node or another non-regular file (a symbolic
    link is followed: its target is checked, and written later); its parent must be a directory
    or creatable (no component a file) and writable. Raises `ParameterError` naming ``flag``.
    Returns the path that will be written (the link's target for a link).
    """
    from .errors import ParameterError

    path = Path(path)
    if path.is_dir():
        raise ParameterError(flag, str(path), "a file path, not an existing directory")
    path = resolve_target(path, flag=flag)
    parent = path.parent if str(path.parent) else Path(".")
    probe = parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise ParameterError(flag, str(path), f"a path whose folders can exist ({probe} is a file)")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise ParameterError(flag, str(path), f"a writable location ({probe} is not writable)")
    if probe == parent and path.exists() and not os.access(path, os.W_OK):
        raise ParameterError(flag, str(path), "a writable file")
    try:  # a real write test in the nearest existing folder (catches read-only and virtual file systems)
        if probe == parent:
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=parent)
            os.close(fd)
            os.unlink(tmp)
        else:
            os.rmdir(tempfile.mkdtemp(prefix=".probe.", dir=probe))
    except OSError as exc:
        raise ParameterError(flag, str(path), f"a writable location ({exc.strerror} in {probe})") from None
    return path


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
