"""Files: results written to netCDF atomically, output targets checked, temporaries cleaned.

`write_atomic` writes a `chemomech.schema.Result` or an ``xarray.Dataset`` straight through netCDF4
(no dask scheduler is started): to a temporary file in the target folder, renamed when complete,
removed on any failure or interrupt, so no half-written file is ever left; `atomic_file` does the
same for any file a caller writes; a full disk or a refused write is reported in one line
(`write_error`). Used through `chemomech.results`, which re-exports every name.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import secrets
import tempfile
import time
from pathlib import Path

import numpy as np

from .schema import Result, _attr_value

__all__ = ["write_atomic", "read_result", "check_output_path", "atomic_file", "remove_stale_temporaries",
           "resolve_target", "write_error", "make_folder", "STALE_SECONDS"]

log = logging.getLogger(__name__)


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
