"""The five scripts of examples/ run on their quick settings and compute what they say (docs/examples.md).

Each test imports a script by path and calls its ``main(["--quick", "--out", tmp])``, then checks
the files it wrote and its numbers against a fact it does not compute itself: another solver, a
bound of the equations, a direct solver run, the measured data.
"""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _load(stem):
    spec = importlib.util.spec_from_file_location(f"example_{stem}", EXAMPLES / f"{stem}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _run(stem, tmp_path, capsys):
    out = _load(stem).main(["--quick", "--out", str(tmp_path)])
    return out, capsys.readouterr().out


def test_every_example_has_a_docstring_quick_out_and_main_guard():
    scripts = sorted(EXAMPLES.glob("[0-9][0-9]_*.py"))
    assert len(scripts) == 5
    assert not (EXAMPLES / "__init__.py").exists()  # a folder of scripts, not a package
    for path in scripts:
        text = path.read_text()
        module = _load(path.stem)
        assert module.__doc__ and "Run\n---" in module.__doc__, path.name
        assert '"--quick"' in text and '"--out"' in text, path.name
        assert text.rstrip().endswith('if __name__ == "__main__":\n    main()'), path.name


def test_one_scene_per_solver(tmp_path, capsys):
    res, text = _run("01_one_scene_per_solver", tmp_path, capsys)
    assert (tmp_path / "biofilm_scene.csv").exists() and (tmp_path / "agar_scene.csv").exists()
    # the phase-field solver against the Lagrangian reference at every save (README: within 3 % at a
    # coarser grid than the default used here)
    assert res["max_relative_difference"] < 0.01
    assert np.all(np.diff(res["r_b_lagrangian"]) > 0) and res["r_b_lagrangian"][-1] > 1.0
    # the areal growth rate k_a = 2 phi(c) <= 2 bounds r_b(tau) by e^tau (docs/model.md section 5)
    tau_end = res["agar_tau_end"]
    for model, (r_b, c_center) in res["agar"].items():
        assert 1.0 < r_b[-1] < math.exp(tau_end), model
        assert 0.0 < c_center[-1] < 1.0, model
    # model A holds c = 1 at the rim, B and C deplete the agar around the disc too: A grows fastest
    assert res["agar"]["A"][0][-1] > max(res["agar"]["B"][0][-1], res["agar"]["C"][0][-1])
    assert "mm" in text and "c_0" in text


def test_sweep_on_dask(tmp_path, capsys):
    pytest.importorskip("distributed")
    import lagrangian
    from chemomech import ModelParameters

    res, text = _run("02_sweep_on_dask", tmp_path, capsys)
    assert "Dask" in res["where"] and (tmp_path / "sweep.csv").exists()
    assert any((tmp_path / "cache").iterdir())
    # more friction, slower spreading: r_b(30 h) falls with xi
    assert np.all(np.diff(res["r_b_mm"]) < 0)
    # main Fig. 3F: the edge more compressed at the lowest friction, the centre at the highest
    assert res["hoop_edge_kPa"][0] > res["hoop_centre_kPa"][0]
    assert res["hoop_centre_kPa"][-1] > res["hoop_edge_kPa"][-1]
    # the cluster returned the solver's own numbers: one point run directly
    xi = float(res["friction"][2])
    d = lagrangian.solve(ModelParameters(friction=xi), tau_end=res["tau"], save_every=res["tau"], nodes=res["nodes"])
    assert res["r_b_mm"][2] == pytest.approx(2.0 * float(d.r_b[-1]), rel=1e-12)
    assert res["hoop_centre_kPa"][2] == pytest.approx(-float(d.sigma_tt[-1, 0]), rel=1e-12)


def test_fit_velocity(tmp_path, capsys):
    import lagrangian
    import xarray as xr
    from chemomech import ModelParameters
    from comparisons.analysis import velocity_msd
    from comparisons.fit_defaults import FRICTION_RANGE, UPTAKE_RANGE

    ds, text = _run("03_fit_velocity", tmp_path, capsys)
    with xr.open_dataset(tmp_path / "fit-velocity.nc") as f:
        assert f.attrs["friction_opt"] == pytest.approx(ds.attrs["friction_opt"], rel=1e-12)
    a = ds.attrs
    assert FRICTION_RANGE[0] <= a["friction_opt"] <= FRICTION_RANGE[1]
    assert UPTAKE_RANGE[0] <= a["uptake_rate_opt"] <= UPTAKE_RANGE[1]
    # the MSD at the paper's (20, 2), from a direct run through the figures' own MSD (fig2's helper)
    direct = velocity_msd(lagrangian.solve(ModelParameters(), tau_end=1.6, save_every=0.05, nodes=a["nodes"]))["msd"]
    assert a["msd_paper"] == pytest.approx(direct, rel=1e-9)
    assert a["msd_opt"] <= direct  # the optimiser's point is at least as good as the paper's on these data
    assert "um/min" in text


def test_read_and_plot(tmp_path, capsys):
    res, text = _run("04_read_and_plot", tmp_path, capsys)
    assert res["png"].stat().st_size > 10_000 and res["nc"].exists()
    tau, r_b, c = res["tau"], res["r_b"], res["c"]
    assert res["scale_length_mm"] == 2.0 and res["scale_time_h"] == 10.0   # R_b0, tau_0 (docs/model.md section 1)
    assert r_b[0] == 1.0 and np.all(np.diff(r_b) > 0)
    # growth rate k_g <= 1 and a vertical stretch >= 1: r_b(tau) <= e^tau
    assert np.all(r_b[1:] < np.exp(tau[1:]))
    assert np.all((c >= 0) & (c <= 1 + 1e-12)) and np.allclose(c[:, -1], 1.0)   # c = 1 at the rim
    assert "mm" in text


def test_wrinkling_and_morphology(tmp_path, capsys):
    from comparisons.wrinkles import RIM_FROM

    res, text = _run("05_wrinkling_and_morphology", tmp_path, capsys)
    assert (tmp_path / "soft.nc").exists() and (tmp_path / "script.nc").exists()
    soft, script = res["soft"], res["script"]
    for s in (soft, script):
        on = s["onset"]
        assert on is not None and s["max_amplitude"] > 0
        # the wrinkled run is the flat run until its first wrinkle: its own onset is the flat prediction
        assert abs(on["tau"] - s["predicted_tau"]) <= s["save_every"]
    # soft agar: sigma_c was chosen on the flat run for the 0.4 % kymograph's onset; the wrinkled run meets it
    assert abs(soft["onset"]["tau"] - res["data_onset_tau"]) <= soft["save_every"]
    assert soft["onset"]["r_over_rb"] >= RIM_FROM and not soft["onset"]["zigzag"]
    # high friction: centre-first, and zigzag at once (the film is isotropic at the centre)
    assert script["onset"]["r_over_rb"] < RIM_FROM and script["onset"]["zigzag"]
