"""Bad input, round two (issue 29): the cases that passed the first round's checks.

The Python API checks the type as well as the range of every public argument
(`chemomech.errors.check_real` / `check_flag` / `check_int` / `check_choice`); the command line
turns write failures, a cluster it cannot reach and bad environment variables into one line and
an exit code. Each test here failed before its fix.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from chemomech import AgarParameters, ModelParameters, ParameterError
from chemomech.errors import check_flag, check_int, check_real

# ------------------------------------------------------------------ item 7: the shared validators


@pytest.mark.parametrize("value", [9, 9.0, np.float32(9), np.float16(9), np.int8(9), np.uint64(9), np.array(9.0)])
def test_check_real_takes_every_real_type(value):
    out = check_real("x", value, 0, 9)
    assert out == 9.0 and type(out) is float


@pytest.mark.parametrize("value", [True, np.bool_(False), "0.1", None, [1.0], np.array([1.0]), 1j,
                                   math.nan, math.inf, -math.inf])
def test_check_real_refuses_what_is_not_a_finite_real(value):
    with pytest.raises(ParameterError, match=r"'x' = .*allowed: a real number in \[0, inf\)"):
        check_real("x", value, 0)


def test_check_real_bounds_and_infinity():
    assert check_real("x", math.inf, 0, low_open=True, allow_inf=True) == math.inf
    with pytest.raises(ParameterError, match=r"\(0, inf\]"):
        check_real("x", 0.0, 0, low_open=True, allow_inf=True)
    with pytest.raises(ParameterError, match=r"\[0, 1\)"):
        check_real("x", 1.0, 0, 1, high_open=True)
    with pytest.raises(ParameterError, match="is not a real number"):
        check_real("x", "1", 0, 1)


def test_check_flag_and_check_int():
    assert check_flag("f", np.bool_(True)) is True
    for bad in ("no", 0, 1, None, "False"):
        with pytest.raises(ParameterError, match="'f'.*True or False"):
            check_flag("f", bad)
    assert check_int("n", np.int32(20), 16) == 20 and check_int("n", 20.0, 16) == 20
    for bad in (20.5, "20", True, math.inf, 15):
        with pytest.raises(ParameterError, match="'n'"):
            check_int("n", bad, 16)


# ------------------------------------------------------------------ item 7: parameter sets


@pytest.mark.parametrize("field, value", [("friction", "20"), ("friction", True), ("uptake_rate", "2"),
                                          ("critical_stress", "inf"), ("poisson_ratio", "0.3"),
                                          ("residual_growth", False), ("yield_stress", None),
                                          ("growth_until", "3")])
def test_model_parameters_refuse_wrong_types(field, value):
    with pytest.raises(ParameterError, match=f"'{field}'.*is not a real number"):
        ModelParameters(**{field: value})


@pytest.mark.parametrize("value", ["no", "False", 0, 1, None])
def test_uniform_growth_is_a_bool(value):
    """'no' used to switch uniform growth on (any non-empty string is true)."""
    with pytest.raises(ParameterError, match="'uniform_growth'.*True or False"):
        ModelParameters(uniform_growth=value)


def test_numpy_scalars_are_numbers():
    """np.float32 used to be refused as out of range for the fields checked by isinstance."""
    p = ModelParameters(friction=np.float32(9), critical_stress=np.float32(2.0), wrinkle_shape=np.float64(0.5),
                        uniform_growth=np.bool_(False))
    assert (p.friction, p.critical_stress, p.wrinkle_shape) == (9.0, 2.0, 0.5)
    assert all(type(v) is float for v in (p.friction, p.critical_stress, p.wrinkle_shape))
    assert p.uniform_growth is False
    assert ModelParameters(friction=20) == ModelParameters(friction=20.0)
    assert AgarParameters(depth=np.float32(0.5)).depth == 0.5
    with pytest.raises(ParameterError, match="'depth'"):
        AgarParameters(depth="3")


# ------------------------------------------------------------------ item 7: eulerian.solve


@pytest.mark.parametrize("kwargs, name", [
    (dict(method="explicit", dt=math.inf), "dt"),         # returned one time, r_b = [1.0]
    (dict(method="explicit", dt=1e3), "dt"),              # "failed at tau = 1000" for a run to 0.2
    (dict(method="explicit", dt="0.01"), "dt"),
    (dict(atol="x"), "atol"),
    (dict(rtol=None), "rtol"),
    (dict(tau_end="1"), "tau_end"),
    (dict(save_every=True), "save_every"),
    (dict(cells="20"), "cells"),
    (dict(cells=20.5), "cells"),
    (dict(domain=math.nan), "domain"),
    (dict(interface_width="0.1"), "interface_width"),
    (dict(grid=["polar"]), "grid"),                       # unhashable: raw TypeError before
    (dict(wrinkle_regime=["current"]), "wrinkle_regime"),
    (dict(progress="no"), "progress"),
    (dict(dataset="no"), "dataset"),
    (dict(check_domain=0), "check_domain"),
    (dict(mass_tolerance="0.02"), "mass_tolerance"),
])
def test_eulerian_solve_refuses_bad_arguments(kwargs, name):
    import eulerian

    with pytest.raises(ParameterError, match=f"parameter '{name}'"):
        eulerian.solve(tau_end=kwargs.pop("tau_end", 0.2), backend="numpy", **kwargs)


def test_eulerian_solve_refuses_agar_parameters():
    """An AttributeError ('no attribute plasticity') before."""
    import eulerian

    with pytest.raises(ParameterError, match="'params'.*ModelParameters"):
        eulerian.solve(AgarParameters(), tau_end=0.2)


# ------------------------------------------------------------------ item 4: write failures

import errno  # noqa: E402
import os  # noqa: E402
import resource  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

from comparisons.cli import EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_WRITE, main  # noqa: E402

RUN = ["run", "lagrangian", "--tau-end", "0.5", "--no-progress"]


def _file_limit(nbytes):
    def set_limit():
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, resource.RLIM_INFINITY))
    return set_limit


def test_file_size_limit_is_one_line_and_its_own_exit_code(tmp_path):
    """Under ``ulimit -f`` netCDF raised a 29-line "NetCDF: HDF error" traceback (exit 1)."""
    out = tmp_path / "r.nc"
    proc = subprocess.run([sys.executable, "-m", "comparisons", *RUN, "--out", str(out)], capture_output=True,
                          text=True, preexec_fn=_file_limit(20 * 1024), timeout=300)
    assert proc.returncode == EXIT_WRITE, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "file too large" in lines[0] and "ulimit -f" in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr and list(tmp_path.iterdir()) == []


def test_no_space_left_names_the_folder(tmp_path, monkeypatch, capsys):
    import chemomech.files as results  # where write_atomic writes

    def full(obj, path):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(results, "_write_netcdf", full)
    assert main([*RUN, "--out", str(tmp_path / "r.nc")]) == EXIT_WRITE
    err = capsys.readouterr().err.strip()
    assert err == f"biofilm run lagrangian: no space left on {tmp_path} (writing r.nc); nothing written"
    assert list(tmp_path.iterdir()) == []


def test_netcdf_error_without_errno_is_diagnosed_from_the_free_space(tmp_path, monkeypatch, capsys):
    """netCDF reports a full disk as RuntimeError('NetCDF: HDF error'): the free space says why."""
    import chemomech.files as results  # where write_atomic writes

    def hdf_error(obj, path):
        raise RuntimeError("NetCDF: HDF error")

    class Full:
        f_bavail, f_frsize = 3, 4096

    monkeypatch.setattr(results, "_write_netcdf", hdf_error)
    monkeypatch.setattr(results.os, "statvfs", lambda folder: Full())
    assert main([*RUN, "--out", str(tmp_path / "r.nc")]) == EXIT_WRITE
    assert "no space left on" in capsys.readouterr().err


def test_figure_picture_and_data_are_replaced_together(tmp_path, monkeypatch, capsys):
    """A failed write left a truncated s13.png beside the previous run's s13.nc."""
    import chemomech.files as results  # where write_atomic writes

    out = tmp_path / "figs"
    assert main(["figure", "s13", "--quick", "--no-progress", "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert set(before) == {"s13.png", "s13.nc"}
    (out / "s13.png").write_bytes(b"old picture")  # what the failed run must leave as it was
    before["s13.png"] = b"old picture"

    def full(obj, path):
        Path(path).write_bytes(b"partial")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    from pathlib import Path

    monkeypatch.setattr(results, "_write_netcdf", full)
    capsys.readouterr()
    assert main(["figure", "s13", "--quick", "--no-progress", "--out", str(out)]) == EXIT_WRITE
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no space left on" in err[0]
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    assert sorted(p.name for p in out.iterdir()) == ["cache", "s13.nc", "s13.png"]  # no staging folder


# ------------------------------------------------------------------ item 5: what --out may replace


def _special_files(folder):
    """A FIFO and, where this user may make one, a character device (1, 3: /dev/null's) in ``folder``:
    never the system's own /dev/null, which the unfixed code replaced by a netCDF file."""
    import stat

    fifo = folder / "fifo"
    os.mkfifo(fifo)
    made = [fifo]
    try:
        os.mknod(folder / "null", stat.S_IFCHR | 0o666, os.makedev(1, 3))
        made.append(folder / "null")
    except (PermissionError, AttributeError):
        pass
    return made


def test_out_refuses_a_device_node(tmp_path, capsys):
    """As root a character device was replaced by a netCDF file, exit 0."""
    import stat

    for special in _special_files(tmp_path):
        kind = stat.S_IFMT(special.stat().st_mode)
        link = tmp_path / f"link-to-{special.name}.nc"
        link.symlink_to(special)
        for target in (special, link):
            assert main([*RUN, "--out", str(target)]) == EXIT_BAD_INPUT
            assert "--out" in capsys.readouterr().err
        assert stat.S_IFMT(special.stat().st_mode) == kind and link.is_symlink()


def test_out_follows_a_symbolic_link_and_says_so(tmp_path, capsys):
    real, link = tmp_path / "real.nc", tmp_path / "link.nc"
    link.symlink_to(real)
    assert main([*RUN, "--out", str(link)]) == 0
    assert link.is_symlink() and real.is_file()
    assert f"--out {link} is a symbolic link; writing its target {real}" in capsys.readouterr().err


def test_out_with_a_trailing_slash_is_no_file(tmp_path, capsys):
    """``--out newdir/`` wrote a file named newdir."""
    with pytest.raises(SystemExit) as info:
        main([*RUN, "--out", str(tmp_path / "newdir") + "/"])
    assert info.value.code == EXIT_BAD_INPUT and "names a folder" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("umask", [0o022, 0o002])
def test_results_honour_the_umask(tmp_path, umask):
    """Results were written with mode 0600 whatever the umask (mkstemp's mode)."""
    from chemomech.results import make_result, write_atomic

    res = make_result(solver="test", coords={"tau": np.arange(3.0)}, variables={"r_b": (("tau",), np.ones(3))})
    old = os.umask(umask)
    try:
        write_atomic(res, tmp_path / "r.nc")
    finally:
        os.umask(old)
    assert (tmp_path / "r.nc").stat().st_mode & 0o777 == 0o666 & ~umask


# ------------------------------------------------------------------ item 9: stale temporary files


def test_stale_temporary_files_of_our_pattern_are_removed(tmp_path):
    """A SIGKILL during a write left a hidden temporary file that nothing removed."""
    from chemomech.results import STALE_SECONDS, make_result, write_atomic

    old, fresh, other = (tmp_path / ".r.nc.k3j_2a9x.tmp", tmp_path / ".r.nc.b2c4d6e8.tmp",
                         tmp_path / ".notes.txt.abcdefgh.tmp")
    for p in (old, fresh, other):
        p.write_bytes(b"x")
    long_ago = time.time() - STALE_SECONDS - 60
    for p in (old, other):
        os.utime(p, (long_ago, long_ago))
    res = make_result(solver="test", coords={"tau": np.arange(3.0)}, variables={"r_b": (("tau",), np.ones(3))})
    write_atomic(res, tmp_path / "s.nc")
    assert not old.exists() and fresh.exists() and other.exists()


def test_stale_staging_folders_are_removed(tmp_path):
    from chemomech.results import STALE_SECONDS
    from comparisons.figures import make_figure

    stage = tmp_path / ".s13.staging-1-abc"
    stage.mkdir(parents=True)
    (stage / "s13.png").write_bytes(b"x")
    long_ago = time.time() - STALE_SECONDS - 60
    os.utime(stage, (long_ago, long_ago))
    make_figure("s13", tmp_path, quick=True, progress=False)
    assert not stage.exists() and (tmp_path / "s13.png").is_file()


# ------------------------------------------------------------------ item 3: SIGTERM of figure all


def _children(pid):
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(d))
    return out


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_sigterm_stops_figure_all_and_its_workers(tmp_path):
    """SIGTERM sent to `figure all` alone (kill, docker stop, Slurm) printed "interrupted" and kept
    running 27 s until every figure was written: its workers never saw the signal."""
    out = tmp_path / "figs"
    proc = subprocess.Popen([sys.executable, "-m", "comparisons", "figure", "all", "--quick", "--no-progress",
                             "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.time() + 120
        workers = []
        while time.time() < deadline and proc.poll() is None:  # both figure workers started (spawn: python -c)
            workers = [c for c in _children(proc.pid)
                       if "spawn_main" in open(f"/proc/{c}/cmdline").read().replace("\0", " ")]
            if len(workers) >= 2:
                break
            time.sleep(0.1)
        assert len(workers) >= 2 and proc.poll() is None
        time.sleep(2.0)  # the workers are importing or making their first figures
        proc.send_signal(signal.SIGTERM)
        t0 = time.time()
        _, err = proc.communicate(timeout=60)
        took = time.time() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == EXIT_INTERRUPTED and "interrupted" in err, err
    assert took < 10.0, f"figure all took {took:.1f} s to stop after SIGTERM"
    assert not any(_alive(w) for w in workers)
    assert not list(out.glob(".*staging*"))


# ------------------------------------------------------------------ item 6: raw tracebacks from the surroundings


@pytest.mark.parametrize("address, why", [("tcp://127.0.0.1:1", "cannot connect to 127.0.0.1:1"),
                                          ("127.0.0.1:1", "cannot connect"),
                                          ("notaurl", "SCHEME://HOST:PORT"),
                                          ("tcp://host", "SCHEME://HOST:PORT"),
                                          ("http://127.0.0.1:8786", "SCHEME://HOST:PORT")])
def test_figure_refuses_a_scheduler_it_cannot_use(tmp_path, capsys, address, why):
    """fig3 raised a raw OSError after 33 s (a refused port), notaurl a raw ValueError."""
    t0 = time.perf_counter()
    assert main(["figure", "fig3", "--quick", "--no-progress", "--scheduler", address,
                 "--out", str(tmp_path)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--scheduler" in err[0] and why in err[0], err
    assert time.perf_counter() - t0 < 10 and list(tmp_path.iterdir()) == []


def test_fit_refuses_a_malformed_scheduler_address(tmp_path, capsys):
    assert main(["fit", "velocity", "--quick", "--no-progress", "--scheduler", "notaurl",
                 "--out", str(tmp_path)]) == EXIT_BAD_INPUT
    assert "--scheduler" in capsys.readouterr().err


def test_a_server_that_is_not_dask_is_a_connection_error(tmp_path):
    """Whatever answers on the port but is not Dask (its reply read as a frame length: MemoryError). The
    failed client does not stay the process's default Dask client: left so, a later xarray ``to_netcdf`` in
    the same process took its file lock from that dead scheduler and failed after 30 s (seen in the suite)."""
    import socket
    import threading

    from comparisons.sweep import run_sweep
    from sweep_tasks import square

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()

    def answer():
        conn, _ = srv.accept()
        conn.sendall(b"\xff" * 64)
        time.sleep(1)
        conn.close()

    threading.Thread(target=answer, daemon=True).start()
    try:
        with pytest.raises(ConnectionError, match="cannot connect to the Dask scheduler"):
            run_sweep(square, [dict(x=1.0)], cache_dir=tmp_path, scheduler=f"tcp://127.0.0.1:{srv.getsockname()[1]}",
                      progress=False)
    finally:
        srv.close()
    import distributed
    import xarray as xr

    with pytest.raises(ValueError):
        distributed.default_client()
    xr.Dataset({"a": ("x", [1.0])}).to_netcdf(tmp_path / "after.nc")


def test_scheduler_is_refused_for_a_figure_without_sweeps(tmp_path, capsys):
    """`figure s13 --scheduler ...` ignored the flag silently (item 9)."""
    assert main(["figure", "s13", "--quick", "--scheduler", "tcp://127.0.0.1:8786", "--out", str(tmp_path)]) \
        == EXIT_BAD_INPUT
    assert "--scheduler" in capsys.readouterr().err and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("var, value", [("BIOFILM_MEMORY_GB", "inf"), ("BIOFILM_MEMORY_GB", "nan"),
                                        ("BIOFILM_MEMORY_GB", "-1"), ("BIOFILM_MAX_STEPS", "abc"),
                                        ("BIOFILM_MAX_STEPS", "nan"), ("BIOFILM_MAX_STEPS", "inf"),
                                        ("BIOFILM_MAX_STEPS", "0")])
def test_bad_environment_variables_are_named(tmp_path, monkeypatch, capsys, var, value):
    """inf gave an OverflowError, abc and nan a ValueError, as tracebacks."""
    monkeypatch.setenv(var, value)
    assert main([*RUN, "--out", str(tmp_path / "r.nc")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{var} = '{value}'" in err[0], err
    assert list(tmp_path.iterdir()) == []


def test_a_folder_where_a_cache_entry_should_be(tmp_path):
    from chemomech.errors import WriteError
    from chemomech.results import SOLVER_PACKAGES, cached_run, full_key, key_digest, make_result

    def compute():
        return make_result(solver="t", coords={"tau": np.arange(3.0)}, variables={"r_b": (("tau",), np.ones(3))})

    entry = tmp_path / f"x-{key_digest(full_key({'a': 1}, SOLVER_PACKAGES))}.nc"
    entry.mkdir()
    with pytest.raises(WriteError, match="is a folder; remove it"):
        cached_run(tmp_path, "x", {"a": 1}, compute)
    assert entry.is_dir()
    (tmp_path / "blocked").write_text("a file")
    with pytest.raises(WriteError, match="blocked is a file, not a folder"):
        cached_run(tmp_path / "blocked" / "cache", "x", {"a": 1}, compute)


def test_a_file_where_a_sweep_cache_folder_should_be(tmp_path):
    """A file in the place of a sweep's cache folder (fig3's cache/fig3-quick): a raw FileExistsError."""
    from chemomech.errors import WriteError
    from comparisons.sweep import run_sweep
    from sweep_tasks import square

    (tmp_path / "fig3-quick").write_text("in the way")
    with pytest.raises(WriteError, match="fig3-quick is a file, not a folder"):
        run_sweep(square, [dict(x=1.0)], cache_dir=tmp_path / "fig3-quick", workers=1, progress=False)


def test_a_read_only_cache_is_a_write_error(tmp_path, monkeypatch):
    """A read-only cache folder with --fresh: a raw OSError (simulated, as the tests may run as root, whom
    permissions do not stop; the command line turns WriteError into exit 4, as tested above)."""
    from chemomech.errors import WriteError
    from chemomech.results import fresh_cache
    from comparisons.sweep import run_sweep
    from sweep_tasks import dataset_task, square

    real_open = os.open

    def read_only(path, flags, *args, **kwargs):
        if str(path).startswith(str(tmp_path)) and flags & os.O_CREAT:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
        return real_open(path, flags, *args, **kwargs)

    monkeypatch.setattr(os, "open", read_only)
    for task, kw in ((square, dict(x=1.0)), (dataset_task, dict(n=3))):
        with fresh_cache(), pytest.raises(WriteError, match=f"cannot write {tmp_path}.*Permission denied"):
            run_sweep(task, [kw], cache_dir=tmp_path, workers=1, progress=False)
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ item 8: measured points the fit may use


def _packaged_copy(folder):
    import shutil

    from comparisons.analysis import fei2021_dir

    folder.mkdir()
    for p in fei2021_dir().glob("*.csv"):
        shutil.copy(p, folder / p.name)
    return folder


def test_fit_refuses_a_point_outside_the_colony(tmp_path, capsys):
    """A row r = 50 mm at 6 h moved the fit from xi* 6.9 to 5 (MSD 1.99), exit 0."""
    data = _packaged_copy(tmp_path / "data")
    prof = data / "velocity_profile_agar0.7_t6h.csv"
    prof.write_text(prof.read_text() + "50,1.0,0.1\n")
    assert main(["fit", "velocity", "--quick", "--no-progress", "--data", str(data),
                 "--out", str(tmp_path / "out")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "velocity_profile_agar0.7_t6h.csv: row 15 (r_mm = 50) lies beyond the colony" in err[0]
    assert "2.85 mm" in err[0] and not (tmp_path / "out").exists()


@pytest.mark.parametrize("row", ["2.7,500,0.1", "2.7,-80,0.1", "2.7,1.0,1000"])
def test_fit_refuses_a_speed_no_biofilm_has(tmp_path, row):
    from comparisons.fitting import DataError, read_velocity_data

    data = _packaged_copy(tmp_path / "data")
    prof = data / "velocity_profile_agar0.7_t6h.csv"
    prof.write_text(prof.read_text() + row + "\n")
    with pytest.raises(DataError, match="row 15 .* is not a biofilm's speed"):
        read_velocity_data(data)


def test_the_packaged_points_all_lie_in_the_colony():
    """The check does not touch the published data: every point within 5 % of the kymograph's radius."""
    from comparisons.fitting import read_velocity_data

    d = read_velocity_data()
    assert all(r.max() <= 1.05 * e for r, e in zip(d.r_mm, d.edge_radius_mm))


def test_a_byte_order_mark_is_read_past(tmp_path):
    """A UTF-8 BOM before the header was refused with a message that showed the same header (item 9)."""
    from comparisons.fitting import read_velocity_data

    data = _packaged_copy(tmp_path / "data")
    for p in data.glob("*.csv"):
        p.write_bytes(b"\xef\xbb\xbf" + p.read_bytes())
    with_bom, plain = read_velocity_data(data), read_velocity_data()
    assert with_bom.hours == plain.hours and all(np.array_equal(a, b) for a, b in zip(with_bom.r_mm, plain.r_mm))
    assert np.array_equal(with_bom.kymograph_radius_mm, plain.kymograph_radius_mm)


def test_an_invisible_character_in_a_header_is_shown(tmp_path):
    from comparisons.fitting import DataError, read_velocity_data

    data = _packaged_copy(tmp_path / "data")
    prof = data / "velocity_profile_agar0.7_t6h.csv"
    prof.write_text("r_mm\u200b," + prof.read_text().split(",", 1)[1])
    with pytest.raises(DataError, match=r"found 'r_mm\\u200b',v_mean"):
        read_velocity_data(data)


# ------------------------------------------------------------------ item 9: the smaller ones


@pytest.mark.parametrize("solver", ["lagrangian", "eulerian"])
def test_a_tiny_save_interval_is_blamed_on_save_every(tmp_path, capsys, solver):
    """``--save-every 1e-7`` was refused as a memory estimate naming --nodes."""
    assert main(["run", solver, "--save-every", "1e-7", "--out", str(tmp_path / "r.nc")]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "--save-every = 1e-07" in err and "saved times" in err and "--nodes" not in err


def test_eulerian_api_refuses_a_tiny_save_interval():
    import eulerian

    with pytest.raises(ParameterError, match="'save_every'.*saved times"):
        eulerian.solve(tau_end=1.0, save_every=1e-7, backend="numpy")


def test_closure_with_critical_stress_inf_says_what_is_wrong(tmp_path, capsys):
    """It said the closure 'applies with --critical-stress only', which was given (inf)."""
    assert main(["run", "lagrangian", "--critical-stress", "inf", "--closure", "si",
                 "--out", str(tmp_path / "r.nc")]) == EXIT_BAD_INPUT
    assert "a finite --critical-stress" in capsys.readouterr().err


@pytest.mark.parametrize("solver", ["lagrangian", "eulerian"])
def test_a_vanishing_friction_is_refused_at_once(tmp_path, capsys, solver):
    """``--friction 1e-9`` took 43 s to fail (and now 210 s to run): the stiffness grows as 1/xi."""
    t0 = time.perf_counter()
    assert main(["run", solver, "--friction", "1e-9", "--out", str(tmp_path / "r.nc")]) == EXIT_BAD_INPUT
    assert time.perf_counter() - t0 < 5
    err = capsys.readouterr().err
    assert "--friction = 1e-09" in err and "[0.0001, 1e+06]" in err


def test_figure_all_reports_a_write_failure_as_one(tmp_path, monkeypatch):
    """A full disk under `figure all` was reported as a numerical failure (exit 3)."""
    import comparisons.figures as figures
    from chemomech.errors import WriteError

    def full(name, *args, **kwargs):
        if name == "s13":
            raise WriteError(errno.ENOSPC, f"no space left on {tmp_path} (writing s13.nc)")
        return {}

    monkeypatch.setattr(figures, "available", lambda: {"s13": "", "s6": ""})
    monkeypatch.setattr(figures, "make_figure", full)
    with pytest.raises(WriteError, match="1 of 2 figures failed: s13: WriteError: no space left on"):
        figures._make_all(tmp_path, quick=True, progress=False, workers=1)
