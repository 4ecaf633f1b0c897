"""Wrinkle morphology (docs/model.md section 9): the flat-run onset shortcut against real wrinkled runs, the
regime conditions, the morphology map's centre- and rim-first regions and their boundary, one wrinkled run
through the CLI, the Python API and the sweep runner, the five figures in quick mode, and the morphology map's
refinement measure (`comparisons.figures.morphology.refinement`) on synthetic maps and (slow) on three xi of
the full map."""

import math

import numpy as np
import pytest
import xarray as xr

from chemomech import ModelParameters
from comparisons.analysis import prestress
from comparisons.studies import flat_onset_series, wrinkled_run
from comparisons.sweep import run_sweep
from comparisons.wrinkles import onsets, run_onset, strain_phases

#: the flat and the wrinkled runs at the same numerics (a run with wrinkling equals the flat run until its onset)
RUN = dict(tau_end=3.0, save_every=0.02, nodes=41, rtol=1e-5)
#: (xi, sigma_c, expected place): the Fig. 4D scene (centre, zigzag), rim-first at xi = 4 and 2, Fig. 4C (centre)
CASES = [(4.0, 2.08, "centre"), (4.0, 3.0, "rim"), (2.0, 3.0, "rim"), (36.0, 9.0, "centre")]


@pytest.fixture(scope="module")
def flat_series():
    return {xi: flat_onset_series(friction=xi, **RUN) for xi in {c[0] for c in CASES}}


@pytest.fixture(scope="module")
def wrinkled():
    return {(xi, sc): wrinkled_run(friction=xi, critical_stress=sc, closure="script", **RUN) for xi, sc, _ in CASES}


def test_flat_run_shortcut_equals_real_wrinkled_runs(flat_series, wrinkled):
    """Onset time, save, place and first pattern from one flat run per xi are those of the wrinkled runs."""
    for xi, sc, where in CASES:
        short = onsets(flat_series[xi], [sc])
        real = run_onset(wrinkled[(xi, sc)])
        assert short["index"][0] == real["index"], (xi, sc)
        assert abs(short["tau"][0] - real["tau"]) < RUN["save_every"], (xi, sc)
        # the same node; r/r_b differs a little, the wrinkled run having left the flat one within that save
        assert abs(short["r_over_rb"][0] - real["r_over_rb"]) < 1e-3, (xi, sc)
        assert bool(short["zigzag"][0]) == real["zigzag"], (xi, sc)
        assert ("rim" if short["rim"][0] else "centre") == where, (xi, sc)
    # a rim-first onset is stripes, a centre-first one zigzag (the centre is isotropic)
    assert [bool(onsets(flat_series[xi], [sc])["zigzag"][0]) for xi, sc, _ in CASES] == [True, False, False, True]


def test_first_onset_is_where_the_hoop_prestress_first_reaches_sigma_c(wrinkled):
    for (xi, sc), ds in wrinkled.items():
        k = run_onset(ds)["index"]
        _, stt0 = prestress(ds)
        assert (-stt0[:k]).max() < sc                      # nothing had reached sigma_c before
        A = ds.amplitude.values
        assert not (A[:k] > 0).any()
        np.testing.assert_array_equal(A[k] > 0, -stt0[k] > sc, err_msg=f"{xi}, {sc}")
        j = int(np.argmax(-stt0[k]))
        assert A[k, j] == A[k].max()


@pytest.mark.parametrize("closure", ["script", "si"])
def test_zigzag_only_where_twice_the_radial_exceeds_hoop_plus_sigma_c(closure):
    sc = 2.08
    ds = wrinkled_run(friction=4.0, critical_stress=sc, closure=closure, tau_end=2.5, save_every=0.05, nodes=41)
    srr0, stt0 = prestress(ds)
    S, A = ds.shape.values, ds.amplitude.values
    zig = 2 * (-srr0) > -stt0 + sc
    assert (S > 0).sum() > 50 and (~zig & (A > 0)).sum() > 50   # both patterns present
    assert not (S > 0)[~zig].any()                              # zigzag only where the condition holds
    assert (S > 0)[zig & (-stt0 > sc)].all()                    # and wherever it holds in the wrinkled film


def test_strain_phase_diagram_boundaries():
    """Isotropic pre-strain wrinkles where the incompressible law gives |s0| = F^-4 - F^2 = sigma_c; zigzag there."""
    from scipy.optimize import brentq

    sc = 2.08
    F = brentq(lambda f: f**-4 - f**2 - sc, 0.3, 1.0)
    e = np.linspace(0, 0.5, 501)
    ph = strain_phases(e, e, sc)
    first = e[np.argmax(ph > 0)]
    assert abs(first - (1 - F)) <= e[1] - e[0]
    assert set(np.unique(ph[ph > 0])) == {2}                    # the diagonal is zigzag (below) / distorted rings
    # small strains: linear elasticity's onset |eps_tt| + |eps_rr|/2 = sigma_c/4 (sigma_c = 0.1)
    small = 0.1
    ett = np.linspace(0, 0.05, 2001)
    k = int(np.argmax(strain_phases(ett, 0.0, small) > 0))
    assert ett[k] == pytest.approx(small / 4, rel=0.05)
    assert strain_phases(0.02, 0.05, small) > 2                 # above the diagonal: rings


def test_morphology_map_has_both_regions_and_its_boundary_is_where_centre_and_rim_tie(tmp_path):
    from comparisons.figures.morphology import jump_boundaries, onset_map

    xis = np.array([2.0, 36.0])
    scs = np.geomspace(0.5, 30.0, 61)
    step = scs[1] / scs[0] - 1
    series = run_sweep(flat_onset_series, [dict(friction=x, tau_end=6.0, save_every=0.05, nodes=41) for x in xis],
                       cache_dir=tmp_path, progress=False)
    m = onset_map(series, scs)
    ok = np.isfinite(m["tau"])
    assert (m["rim"] & ok).any() and (~m["rim"] & ok).any()
    # soft: rim at large sigma_c; xi = 36 centre mid-map. Not the top cell sigma_c = 30: at xi = 2 the flat
    # max |s0_tt| reaches 29.997 by tau = 6 at 41 nodes converged in time (rtol 1e-7; 30.009 at rtol 3e-5,
    # 29.9997 at 1e-4), so whether that cell wrinkles by tau = 6 is decided by the time error (~4e-4, within
    # the flat target 1e-3). The next cell (7 % lower) wrinkles with a margin far above that error.
    assert max(series[0]["hoop_max"]) > 1.05 * scs[-2]
    assert m["rim"][0, -2] and not m["rim"][1, 30]
    jumps = jump_boundaries(series, xis, scs, m)
    rim_jumps = [b for b in jumps if b["xi"] == 36.0 and b["rim_after"]]
    assert len(rim_jumps) == 1 and 10 < rim_jumps[0]["sigma_c"] < 16
    for b in jumps:
        # tied up to the grid: the off-centre maximum grows faster than the centre, so allow two steps
        assert abs(b["centre"] - b["off_centre"]) / b["sigma_c"] <= 2 * step, b
    b = rim_jumps[0]
    assert b["x_after"] > 0.95                                 # at xi = 36 the rim maximum is at the edge
    assert abs(b["centre"] - b["edge"]) / b["sigma_c"] <= 2 * step


def test_wrinkled_run_is_the_same_through_the_cli_the_api_and_the_sweep_runner(tmp_path):
    from comparisons.cli import main
    from lagrangian import solve
    from lagrangian.defaults import TABLE

    nodes = TABLE["wrinkled"]["nodes"]     # the wrinkled row's, which the CLI takes

    out = tmp_path / "w.nc"
    assert main(["run", "lagrangian", "--critical-stress", "9", "--friction", "36", "--closure", "script",
                 "--tau-end", "3", "--out", str(out)]) == 0
    cli = xr.open_dataset(out)
    api = solve(ModelParameters(friction=36.0, critical_stress=9.0, closure="script"), tau_end=3.0, save_every=0.1,
                nodes=nodes)
    swept = run_sweep(wrinkled_run, [dict(friction=36.0, critical_stress=9.0, closure="script", tau_end=3.0,
                                          save_every=0.1, nodes=nodes)], cache_dir=tmp_path / "c",
                      workers=1, progress=False)[0]
    again = run_sweep(wrinkled_run, [dict(friction=36.0, critical_stress=9.0, closure="script", tau_end=3.0,
                                          save_every=0.1, nodes=nodes)], cache_dir=tmp_path / "c",
                      workers=1, progress=False)[0]            # from the cache
    assert cli.attrs["closure"] == "script" and float(cli.attrs["critical_stress"]) == 9.0
    for name in ("r", "amplitude", "shape", "sigma_tt", "r_b"):
        np.testing.assert_array_equal(cli[name].values, api[name].values, err_msg=name)
        np.testing.assert_array_equal(swept[name].values, api[name].values, err_msg=name)
        np.testing.assert_array_equal(again[name].values, api[name].values, err_msg=name)
    assert float(api.amplitude.max()) > 0                      # it did wrinkle (onset ~25 h)
    cli.close()


# --- the figures in quick mode, in one folder so that s11 and s12 share their runs ---

@pytest.fixture(scope="module")
def figdir(tmp_path_factory):
    return tmp_path_factory.mktemp("morph-figures")


def _make(name, figdir, capsys):
    from comparisons.figures import make_figure

    out = make_figure(name, figdir, quick=True, progress=False)
    text = capsys.readouterr().out
    assert (figdir / f"{name}.png").stat().st_size > 10_000
    assert (figdir / f"{name}.nc").exists() or (figdir / f"{name}.csv").exists()
    return out, text


def test_fig4_quick(figdir, capsys):
    """C soft, D stiff (sigma_c by xi^(2/3) from C's, fitted to the 0.4 % onset), and the script's scene."""
    out, text = _make("fig4", figdir, capsys)
    assert "closure: authors' script" in text and "r_b at 30/45/60 h" in text and "refinement" in text
    sc = out["scenes"]
    assert sc["C"]["friction"] < sc["D"]["friction"] == 20.0 and (sc["script"]["friction"], sc["script"]["critical_stress"]) == (36.0, 9.0)
    assert sc["D"]["critical_stress"] / sc["C"]["critical_stress"] == pytest.approx(
        (sc["D"]["friction"] / sc["C"]["friction"]) ** (2 / 3), rel=1e-12)
    for c in ("script", "si"):
        # the wrinkled runs of C wrinkle first at the 0.4 % data's onset (32.5 h), within one quick save
        assert out["C"][c]["onset_tau"] == pytest.approx(3.25, abs=0.05)
        assert out["C"][c]["onset_place"] == "rim" and out["script"][c]["onset_place"] == "centre"
        assert out["script"][c]["onset_pattern"] == "zigzag"
    for scene in ("C", "D", "script"):
        n = out[scene]
        assert n["si"]["r_b"][2] < n["script"]["r_b"][2] < n["flat"]["r_b"][2]
    ds = xr.open_dataset(figdir / "fig4.nc")
    assert list(ds.scene.values) == ["C", "D", "script"] and ds.amplitude.sizes["closure"] == 2
    assert np.isnan(ds.amplitude.values).any()
    ds.close()


def test_s11_quick(figdir, capsys):
    out, text = _make("s11", figdir, capsys)
    assert "s11" in text
    for scene in ("4C", "4D"):
        assert out[scene]["closures_agree_fraction"] == 1.0
        assert out[scene]["isotropic_onset_strain"] < out[scene]["linear_isotropic_onset"]   # nonlinear law
    assert out["4D"]["centre_wrinkles_h"] < out["4D"]["edge_wrinkles_h"]


def test_s12_quick(figdir, capsys):
    out, text = _make("s12", figdir, capsys)
    assert "s12" in text
    assert out["script"]["identical_before_onset"] and out["si"]["identical_before_onset"]
    assert out["si"]["r_b_ratio_60h"] < out["script"]["r_b_ratio_60h"] < 1.0
    assert out["script"]["mean_delta_sigma_tt_after_onset"] > 0 > out["script"]["mean_delta_alpha_after_onset"]


def test_morphology_quick(figdir, capsys):
    out, text = _make("morphology", figdir, capsys)
    assert "rim-first" in text
    assert out["has_rim_first"] and out["has_centre_first"]
    assert out["jump_mismatch_max"] <= 2 * out["sigma_c_step"]
    assert out["scenes"]["4C"]["r_over_rb"] < 0.5 and out["scenes"]["4C"]["zigzag"]
    # the map's refinement is printed with the figure and written beside it
    assert "refinement (" in text and (figdir / "morphology-refinement.csv").exists()
    assert set(out["refinement"]) >= {"place_max", "place_plateau_max", "tau_max", "flips", "numerics"}


def test_kymograph_vs_experiment_quick(figdir, capsys):
    import csv

    out, text = _make("kymograph-vs-experiment", figdir, capsys)
    assert "not reproduced" in text
    assert out["data"]["0.7"]["radial"]["t_h"] == 16.25 and out["data"]["0.7"]["zigzag"]["t_h"] == 22.25
    assert out["data"]["0.4"]["radial"]["t_h"] == 32.5 and out["data"]["0.4"]["zigzag"]["from_start"]
    assert out["sigma_c_07"] == pytest.approx(out["shortcut_sigma_c"], rel=0.02)
    assert out["sigma_c_04"] == pytest.approx(out["sigma_c_07"] * (4 / 20) ** (2 / 3))
    rows = list(csv.DictReader(open(figdir / "kymograph-vs-experiment.csv")))
    assert len(rows) == 4
    first = {(r["agar"], r["closure"]): float(r["model_first_h"]) for r in rows}
    assert abs(first[("0.7", "script")] - 16.25) < 0.3                         # the fit
    assert math.isfinite(first[("0.4", "script")])


def test_morphology_refinement_measure():
    from comparisons.figures.morphology import refinement

    xis, scs = np.array([4.0]), np.array([1.0, 2.0, 3.0, 4.0])
    m = dict(category=np.array([[2, 2, 3, 3]]), r_over_rb=np.array([[0.0, 0.1, 0.6, 0.9]]),
             tau=np.array([[1.0, 2.0, 3.0, 4.0]]))
    fine = dict(category=np.array([[2, 3, 3, 3]]), r_over_rb=np.array([[0.2, 0.51, 0.61, 0.9]]),
                tau=np.array([[1.0, 2.0, 3.001, 4.0]]))
    out = refinement(m, fine, xis, scs)
    assert out["place_max"] == pytest.approx(0.01)        # 0.6 -> 0.61, off the plateau
    assert out["place_plateau_max"] == pytest.approx(0.2)  # 0 -> 0.2, both on the central plateau
    assert out["tau_max"] == pytest.approx(1e-3)
    assert [(f["sigma_c"], f["beside_boundary"]) for f in out["flips"]] == [(2.0, True)]


@pytest.mark.slow
def test_morphology_map_numerics_are_converged_to_a_hundredth_of_r_b(tmp_path):
    """Three xi of the full map (2, 36, 200; 6 s here, load ~5): its onset places off the central plateau are
    within 0.01 r_b of the refined runs' (measured 0.0022; 0.0074 over all 23 xi) and every cell whose category
    differs sits beside a category boundary (none here; 1 of 3703 over the full map)."""
    from comparisons.figures.morphology import flat_series, grids, onset_map, refined, refinement

    _, scs, num = grids(False)
    xis = np.array([2.0, 36.0, 200.0])
    m = onset_map(flat_series(tmp_path, xis, num), scs)
    fine = onset_map(flat_series(tmp_path, xis, refined(num)), scs)
    out = refinement(m, fine, xis, scs)
    print(out)
    assert out["place_max"] <= 0.01
    assert all(f["beside_boundary"] for f in out["flips"])
