"""The velocity-profile fit (`comparisons.fitting`, SI Fig. S1) and the figures built on it (s1, fig2e, kinematics).

* the MSD is the Methods' formula (hand-computed cases);
* the fit recovers known parameters from data the model made, with noise of the measured
  size, to within its own stated uncertainty;
* the grid sweep resumes after the process running it is killed;
* the fit gives the same optimum through a real Dask scheduler with two worker processes;
* main Eq. 3 has no steady leading angle where it has none, and fig2e marks it;
* bad ``--data`` is refused before any work, exit 2, naming ``--data``.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from comparisons.analysis import curve_squared_distances, methods_msd
from comparisons.cli import main
from comparisons.fit_defaults import FitSettings
from comparisons.fitting import (KYMOGRAPH_COLUMNS, PROFILE_COLUMNS, VelocityData, fit_cache_dir, grid_axes, msd,
                                 read_velocity_data)

ROOT = Path(__file__).resolve().parent.parent
#: the smallest settings that still exercise every step of the fit
TINY = FitSettings(grid=(4, 4), nodes=31, xatol=5e-2, maxiter=15, stencil=4, halfwidth=0.4, widenings=1,
                   bootstrap=100)


# ------------------------------------------------------------------------------ the MSD itself
def test_point_to_profile_distance_is_exact():
    # the profile (0, 0)-(5 mm, 3 um/min) is the diagonal of the normalised plane
    d = curve_squared_distances([5.0, 10.0, 2.5], [0.0, 3.0, 1.5], [0.0, 5.0], [0.0, 3.0])
    # (1, 0) -> diagonal: 1/2; (2, 1) -> the end point (1, 1): 1; (0.5, 0.5) lies on it: 0
    assert d == pytest.approx([0.5, 1.0, 0.0], abs=1e-15)
    # a kinked profile (0, 0)-(0.5, 0.5)-(1, 0) (normalised) and the point (0.5, 1) above the kink: both
    # segments' projections clip to the kink, so the distance is to the kink, (1 - 0.5)^2 = 0.25
    d = curve_squared_distances([2.5], [3.0], [0.0, 2.5, 5.0], [0.0, 1.5, 0.0])
    assert d[0] == pytest.approx(0.25, rel=1e-14)


def test_msd_is_the_methods_time_average_with_one_edge_point_per_time():
    # two times with N_1 = 1 and N_2 = 3 profile points, plus one edge point each
    data = VelocityData(hours=(1.0, 2.0), r_mm=(np.array([5.0]), np.array([0.0, 5.0, 10.0])),
                        v_um_per_min=(np.array([0.0]), np.array([3.0, 3.0, 3.0])),
                        v_std_um_per_min=(np.zeros(1), np.zeros(3)),
                        edge_radius_mm=np.array([10.0, 5.0]), edge_velocity_um_per_min=np.array([3.0, 6.0]),
                        files=(), kymograph_t_h=np.array([0.0, 3.0]), kymograph_radius_mm=np.array([1.0, 2.0]))
    # model: v = 3 r/5 on [0, 5] mm at t = 1 h; v = 0 on [0, 5] mm at t = 2 h
    model = {"r_mm": [[0.0, 5.0], [0.0, 5.0]], "v_um_per_min": [[0.0, 3.0], [0.0, 0.0]]}
    # t = 1 h: point (1, 0) -> 1/2; edge: ((10 - 5)/5)^2 + ((3 - 3)/3)^2 = 1           -> mean 3/4
    # t = 2 h: (0, 1) -> 1; (1, 1) -> 1; (2, 1) -> end (1, 0): 1 + 1 = 2;
    #          edge: ((5 - 5)/5)^2 + ((6 - 0)/3)^2 = 4                                  -> mean 8/4 = 2
    out = msd(model, data)
    assert out["per_time"] == pytest.approx([0.75, 2.0], rel=1e-14)
    assert out["msd"] == pytest.approx((0.75 + 2.0) / 2, rel=1e-14)
    pooled = (0.5 + 1 + 1 + 1 + 2 + 4) / 6
    assert abs(out["msd"] - pooled) > 0.1  # the time average is not the mean over pooled points
    assert methods_msd([[1.0], [3.0, 3.0]])["msd"] == 2.0
    assert msd({"error": "stopped"}, data)["msd"] == float("inf")


def test_packaged_data_msd_matches_the_figure_helper():
    """fitting.msd and analysis.velocity_msd (used by fig2) are the same formula on the same data."""
    from chemomech import ModelParameters
    from lagrangian import solve
    from comparisons.analysis import velocity_msd
    from comparisons.fitting import model_profiles

    data = read_velocity_data()
    assert data.hours == (1.0, 6.0, 16.0) and data.n_points == 9 + 13 + 23 + 3
    p = model_profiles(20.0, 2.0, data.hours, nodes=31)
    ds = solve(ModelParameters(), tau_end=1.6, save_every=0.05, nodes=31)
    assert msd(p, data)["msd"] == pytest.approx(velocity_msd(ds)["msd"], rel=1e-9)


# ------------------------------------------------------------------------------ recovery
@pytest.mark.slow
def test_fit_recovers_known_parameters_from_synthetic_data(tmp_path):
    """Data the model made at (12, 1.5) with the measured noise: the truth lies in the stated region."""
    from comparisons.fitting import fit_velocity, write_synthetic_data

    truth = (12.0, 1.5)
    folder = write_synthetic_data(tmp_path / "data", *truth, seed=3)
    ds = fit_velocity(folder, settings=TINY, cache_dir=tmp_path / "cache", progress=False)
    a = ds.attrs
    assert not a["near_region_open"]
    assert a["near_friction_min"] <= truth[0] <= a["near_friction_max"]
    assert a["near_uptake_rate_min"] <= truth[1] <= a["near_uptake_rate_max"]
    # and the region is informative: narrower than the grid box by far
    assert a["near_friction_max"] / a["near_friction_min"] < 3 and a["near_uptake_rate_max"] / a["near_uptake_rate_min"] < 3
    # the MSD at the optimum is at most the MSD at the truth (the optimiser did its job)
    from comparisons.fitting import model_runs

    (p,) = model_runs([truth], read_velocity_data(folder), TINY, tmp_path / "cache", workers=1)
    assert a["msd_opt"] <= msd(p, read_velocity_data(folder))["msd"] * (1 + 1e-6)


@pytest.mark.slow
def test_fit_finds_noise_free_synthetic_optimum_on_a_coarse_grid(tmp_path):
    """Noise-free model data at (10, 2) on a 3 x 3 grid: Nelder-Mead lands near the truth (MSD ~ 0)."""
    from comparisons.fitting import fit_velocity, write_synthetic_data

    folder = write_synthetic_data(tmp_path / "data", 10.0, 2.0, seed=0, nodes=31, radius_noise_mm=0.0,
                                  velocity_noise=False)
    st = FitSettings(grid=(3, 3), nodes=31, xatol=1e-2, maxiter=40, stencil=4, halfwidth=0.2, widenings=0,
                     bootstrap=0)
    ds = fit_velocity(folder, settings=st, cache_dir=tmp_path / "cache", progress=False)
    a = ds.attrs
    assert a["msd_opt"] < 1e-5 < a["grid_msd_best"]
    assert a["friction_opt"] == pytest.approx(10.0, rel=0.05)
    assert a["uptake_rate_opt"] == pytest.approx(2.0, rel=0.05)


# ------------------------------------------------------------------------------ resume
@pytest.mark.slow  # 2.6 s: the default suite resumes a killed sweep in test_sweep.py (the same runner)
def test_grid_sweep_resumes_after_the_process_is_killed(tmp_path, caplog):
    from comparisons.fitting import model_runs

    cache = tmp_path / "cache"
    st = FitSettings(grid=(4, 4), nodes=31)
    script = tmp_path / "run.py"
    script.write_text(textwrap.dedent(f"""
        from comparisons.fit_defaults import FitSettings
        from comparisons.fitting import fit_velocity
        fit_velocity(settings=FitSettings(grid=(4, 4), nodes=31), cache_dir={str(cache)!r}, progress=False,
                     workers=1)
    """))
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen([sys.executable, str(script)], env=env)
    try:
        deadline = time.time() + 60
        while time.time() < deadline and len(list(cache.glob("*.json"))) < 4 and proc.poll() is None:
            time.sleep(0.02)
    finally:
        proc.kill()
        proc.wait()
    done = len(list(cache.glob("*.json")))
    assert 4 <= done < 16, f"the sweep was not killed mid-grid ({done} of 16 runs cached)"
    data = read_velocity_data()
    xs, qs = grid_axes(st)
    caplog.set_level("INFO", logger="comparisons.sweep")
    runs = model_runs([(x, q) for x in xs for q in qs], data, st, cache, workers=1)
    assert len(runs) == 16 and all("r_mm" in r for r in runs)
    assert f"16 runs, {done} cached" in caplog.text  # only the rest was computed
    assert len(list(cache.glob("*.json"))) == 16


# ------------------------------------------------------------------------------ the command line
@contextlib.contextmanager
def _shared(tmp_path_factory, name):
    """A folder shared by the xdist workers of this run, held under a lock (the first worker fills it)."""
    import fcntl

    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent
    folder = root / name
    folder.mkdir(parents=True, exist_ok=True)
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield folder
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


@pytest.fixture(scope="module")
def quick_out(tmp_path_factory):
    """One quick fit through the command line, shared by the xdist workers; the figures reuse its cache."""
    with _shared(tmp_path_factory, "fit-quick") as out:
        if not (out / "fit-velocity.nc").exists():
            assert main(["fit", "velocity", "--quick", "--out", str(out), "--no-progress", "--bootstrap", "50"]) == 0
    return out


def test_fit_command_writes_the_landscape_optimum_and_uncertainty(quick_out, capsys):
    ds = xr.open_dataset(quick_out / "fit-velocity.nc")
    a = ds.attrs
    assert ds.msd.dims == ("friction", "uptake_rate") and np.isfinite(ds.msd).all()
    assert a["msd_opt"] <= a["grid_msd_best"] and a["msd_opt"] < a["msd_paper"]
    assert a["near_friction_min"] <= a["friction_opt"] <= a["near_friction_max"]
    assert ds.bootstrap_friction.size == 50
    assert (fit_cache_dir(quick_out, True)).is_dir()
    ds.close()


@pytest.fixture(scope="module")
def figures(quick_out, tmp_path_factory):
    """The three quick figures, made once (under the shared folder's lock) on the quick fit's cache."""
    import io
    import pickle

    from comparisons.figures import make_figure

    with _shared(tmp_path_factory, "fit-quick") as out:
        store = out / "figures.pickle"
        if store.exists():
            return pickle.loads(store.read_bytes())
        made = {}
        for name in ("s1", "fig2e", "kinematics"):
            buf = io.StringIO()
            with contextlib.redirect_stdout(buf):
                made[name] = (make_figure(name, out, quick=True, progress=False), buf.getvalue())
        store.write_bytes(pickle.dumps(made))
    return made


@pytest.mark.parametrize("name", ["s1", "fig2e", "kinematics"])
def test_quick_figure(quick_out, figures, name):
    summary, printed = figures[name]
    assert (quick_out / f"{name}.png").stat().st_size > 10_000
    assert (quick_out / f"{name}.nc").exists()
    assert summary and printed.startswith(name)


def test_s1_marks_the_fit_and_the_paper(quick_out, figures):
    s, printed = figures["s1"]
    fit = xr.open_dataset(quick_out / "fit-velocity.nc")
    assert s["friction_opt"] == fit.attrs["friction_opt"] and s["msd_paper"] == fit.attrs["msd_paper"]
    assert "xi* =" in printed and "paper's xi = 20, Q_0 = 2" in printed
    fit.close()


def test_kinematics_numbers(figures):
    s, printed = figures["kinematics"]
    for key in ("fit", "paper"):
        assert 0 < s[key]["mean_rel"] <= s[key]["max_rel"] < 1
        assert 0 < s[key]["stage2_start_h"] < s[key]["stage3_start_h"] < 20  # stages in SI III's order
    # fitted on 1-16 h, the fit should describe 0-16 h at least as well as the paper's values
    assert s["fit"]["mean_rel_fit_window"] <= s["paper"]["mean_rel_fit_window"]
    assert "relative difference| mean" in printed


# ------------------------------------------------------------------------------ leading angle
def test_leading_angle_has_no_steady_solution_where_eq3_has_none():
    from chemomech.errors import ParameterError
    from chemomech.leading_angle import leading_angle, max_scaled_friction

    phi0 = np.radians(25.0)
    zmax = max_scaled_friction(phi0)
    assert zmax == pytest.approx(1 / np.tan(phi0))
    z = np.linspace(0, zmax * 0.999, 50)
    phi = leading_angle(z, phi0)
    t0 = np.tan(phi0)
    assert np.tan(phi) ** 2 == pytest.approx((t0 + z) / (1 / t0 - z), rel=1e-10)  # main Eq. 3
    assert np.all(np.diff(phi) > 0) and phi[-1] > np.radians(85)  # -> 90 degrees at the bound
    for bad in (zmax, 1.5 * zmax):
        with pytest.raises(ParameterError, match="no steady"):
            leading_angle(bad, phi0)


def test_fig2e_marks_where_eq3_has_no_steady_angle(quick_out, figures):
    s, _ = figures["fig2e"]
    ds = xr.open_dataset(quick_out / "fig2e.nc")
    phi0 = np.radians(ds.phi0_deg.values)
    f = ds.f_tt.values
    bound = 1 / (f[None, :] * np.tan(phi0)[:, None])
    assert np.allclose(ds.no_steady_from.values, bound) and np.allclose(s["no_steady_from"], bound)
    x = ds.x.values
    beyond = x[None, None, :] >= bound[:, :, None] * (1 - 1e-9)
    theory = ds.phi_theory_deg.values
    assert np.isnan(theory[beyond]).all() and np.isfinite(theory[~beyond]).all()
    assert beyond.any()  # the drawn range reaches the bound for some curves
    # the friction was rescaled from the fit
    assert ds.friction_fit.values == pytest.approx(ds.friction_authors.values * ds.attrs["friction_rescale"])
    ds.close()


# ------------------------------------------------------------------------------ bad --data
def _profile(folder, hours, rows, header=",".join(PROFILE_COLUMNS)):
    folder.mkdir(parents=True, exist_ok=True)
    body = "\n".join(",".join(str(v) for v in r) for r in rows)
    (folder / f"velocity_profile_mine_t{hours}h.csv").write_text(f"{header}\n{body}\n")


def _kymo(folder, t_end=20.0):
    t = np.arange(0, t_end + 1e-9, 0.25)
    np.savetxt(folder / "kymograph_mine.csv", np.column_stack([t, 2 + 0.2 * t]), delimiter=",",
               header=",".join(KYMOGRAPH_COLUMNS), comments="")


GOOD = [(0.1, 0.1, 0.2), (0.5, 0.4, 0.2), (1.0, 0.9, 0.2)]


def _case(tmp_path, kind):
    d = tmp_path / kind
    if kind == "missing-folder":
        return d
    d.mkdir()
    if kind == "empty":
        return d
    if kind == "bad-header":
        _profile(d, 1, GOOD, header="r,v,s")
    elif kind == "not-numbers":
        _profile(d, 1, GOOD + [("a", "b", "c")])
    elif kind == "nan":
        _profile(d, 1, GOOD + [(1.5, "nan", 0.1)])
    elif kind == "too-few-rows":
        _profile(d, 1, GOOD[:2])
    elif kind == "r-not-increasing":
        _profile(d, 1, GOOD[::-1])
    elif kind == "negative-std":
        _profile(d, 1, [(0.1, 0.1, -0.2)] + GOOD[1:])
    elif kind == "no-kymograph":
        _profile(d, 1, GOOD)
        return d
    elif kind == "time-outside-kymograph":
        _profile(d, 30, GOOD)
    else:
        _profile(d, 1, GOOD)
    _kymo(d)
    return d


@pytest.mark.parametrize("kind", ["missing-folder", "empty", "bad-header", "not-numbers", "nan", "too-few-rows",
                                  "r-not-increasing", "negative-std", "no-kymograph", "time-outside-kymograph"])
def test_bad_data_is_refused_naming_data(tmp_path, capsys, kind):
    folder = _case(tmp_path, kind)
    out = tmp_path / "out"
    assert main(["fit", "velocity", "--data", str(folder), "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--data" in err and len(err.splitlines()) == 1, err
    assert not out.exists()  # nothing ran, nothing written


def test_good_user_data_is_read(tmp_path):
    folder = _case(tmp_path, "ok")
    data = read_velocity_data(folder)
    assert data.hours == (1.0,) and data.n_points == 4
    assert data.edge_radius_mm[0] == pytest.approx(2.2) and data.edge_velocity_um_per_min[0] == pytest.approx(0.2e3 / 60)


def test_bad_fit_flags(tmp_path, capsys):
    assert main(["fit", "velocity", "--out", str(tmp_path / "o"), "--bootstrap", "-1"]) == 2
    assert "--bootstrap" in capsys.readouterr().err
    for args, flag in ((["--bootstrap", "x"], "--bootstrap"), (["--no-such"], "--no-such")):
        with pytest.raises(SystemExit) as exc:
            main(["fit", "velocity", "--out", str(tmp_path / "o"), *args])
        assert exc.value.code == 2 and flag in capsys.readouterr().err
    assert main(["fit"]) == 2 and "velocity" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_out_that_is_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["fit", "velocity", "--out", str(f)]) == 2
    assert "--out" in capsys.readouterr().err


# ------------------------------------------------------------------------------ Dask
def _start(cmd, env):
    return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


@pytest.mark.slow
def test_fit_through_a_real_dask_scheduler_gives_the_local_optimum(tmp_path, capsys):
    pytest.importorskip("distributed")
    from distributed import Client

    sched_file = tmp_path / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    procs = []
    try:
        procs.append(_start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                             "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file)], env))
        deadline = time.time() + 60
        while time.time() < deadline and not sched_file.exists():
            time.sleep(0.1)
        assert sched_file.exists(), "the scheduler did not start"
        for _ in range(2):
            procs.append(_start([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                                 str(sched_file), "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                                 "--host", "127.0.0.1"], env))
        with Client(scheduler_file=str(sched_file), timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
            address = client.scheduler.address
        assert main(["fit", "velocity", "--quick", "--scheduler", address, "--out", str(tmp_path / "dask"),
                     "--no-progress", "--bootstrap", "20"]) == 0
    finally:
        for p in procs[::-1]:
            p.kill()
        for p in procs:
            p.wait(timeout=30)
    assert main(["fit", "velocity", "--quick", "--out", str(tmp_path / "local"), "--no-progress",
                 "--bootstrap", "20"]) == 0
    with xr.open_dataset(tmp_path / "dask" / "fit-velocity.nc") as d, \
            xr.open_dataset(tmp_path / "local" / "fit-velocity.nc") as loc:
        for key in ("friction_opt", "uptake_rate_opt", "msd_opt", "near_friction_min", "bootstrap_friction_p50"):
            assert d.attrs[key] == pytest.approx(loc.attrs[key], rel=1e-9), key
        np.testing.assert_allclose(d.msd.values, loc.msd.values, rtol=1e-12)
