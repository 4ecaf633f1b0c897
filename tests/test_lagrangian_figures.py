"""Every Lagrangian figure runs in quick mode and writes its picture and data (cheap checks)."""

import importlib

import numpy as np
import pytest

FIGURES = ["fig2", "fig3", "s6", "s7", "s8", "s10", "s13", "s14"]


@pytest.mark.parametrize("name", FIGURES)
def test_figure_quick(name, tmp_path, capsys):
    mod = importlib.import_module(f"comparisons.figures.{name}")
    out = mod.make(tmp_path, quick=True, progress=False)
    assert (tmp_path / f"{name}.png").stat().st_size > 1000
    assert (tmp_path / f"{name}.nc").exists() or (tmp_path / f"{name}.csv").exists()
    assert isinstance(out, dict) and out
    assert name in capsys.readouterr().out


def test_fig2_msd_is_small_for_the_fitted_parameters(tmp_path):
    """The paper fitted xi = 20, Q_0 = 2 by minimising this MSD: it must beat a mis-fitted friction."""
    from chemomech import ModelParameters
    from lagrangian import solve
    from comparisons.analysis import velocity_msd

    fitted = velocity_msd(solve(ModelParameters(), tau_end=1.7, save_every=0.1, nodes=51))["msd"]
    off = velocity_msd(solve(ModelParameters(friction=200.0), tau_end=1.7, save_every=0.1, nodes=51))["msd"]
    assert fitted < off


def test_measure_above_and_max_hoop():
    from comparisons.analysis import max_hoop_compression, measure_above

    x = np.linspace(0, 1, 101)
    assert measure_above(x, np.sin(np.pi * x), 0.5) == pytest.approx(2 / 3, abs=1e-3)
    r, s, a = max_hoop_compression(x, -np.exp(-((x - 0.3137) ** 2) / 0.01), x)
    assert r == pytest.approx(0.3137, abs=1e-4) and s == pytest.approx(1.0, abs=1e-3)


def test_figure_all_runs_two_at_a_time_and_reports_failures(tmp_path, monkeypatch, capsys):
    """`figure all` on two worker processes: every figure written, each printed block whole,
    and a failing figure reported after the others finished (here: a name with no module)."""
    import comparisons.figures as figures
    from chemomech import ConvergenceError

    monkeypatch.setattr(figures, "available", lambda: {"fig2": "", "s6": "", "no-such": ""})
    with pytest.raises(ConvergenceError, match="1 of 3 figures failed: no-such"):
        figures.make_figure("all", tmp_path, quick=True, progress=False, workers=2)
    out = capsys.readouterr().out
    assert (tmp_path / "fig2.png").exists() and (tmp_path / "s6.png").exists()
    assert "--- fig2\nfig2: xi = 20" in out and "--- s6\ns6:" in out


def test_figure_job_runs_its_sweeps_in_its_own_process(tmp_path, monkeypatch):
    """Inside `figure all` a figure's sweeps run serially in its worker (`comparisons.sweep.default_workers`
    = 1): a nested pool there spawned fresh interpreters that imported the stack again. Alone, one worker
    per core."""
    import comparisons.figures as figures
    import comparisons.sweep as sweep

    monkeypatch.setattr(sweep, "_DEFAULT_WORKERS", None)
    seen = {}
    monkeypatch.setattr(figures, "make_figure", lambda *a, **k: seen.setdefault("workers", sweep.default_workers()))
    assert sweep.default_workers() is None
    name, summary, _, error = figures._figure_job("fig2", tmp_path, True, {}, False, True)
    assert error is None and seen["workers"] == 1


def test_quick_figures_label_log_axes_in_plain_text(tmp_path):
    """`_quick.plain_log_ticks`: the same tick positions, labels without mathtext (no '$'), the
    decades as 10 with superscripts; the full figure keeps matplotlib's mathtext labels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    labels = {}
    for quick in (False, True):
        fig, ax = plt.subplots()
        ax.loglog([1e-3, 1e2], [1e-5, 1.0])
        save(fig, tmp_path / f"q{quick}.png", dpi=50, quick=quick, layout={})
        labels[quick] = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
        ticks = ax.get_xticks()
        plt.close(fig)
        labels[(quick, "ticks")] = ticks
    np.testing.assert_array_equal(labels[(True, "ticks")], labels[(False, "ticks")])
    assert all(s.startswith("$") for s in labels[False])
    assert labels[True] and not any("$" in s for s in labels[True])
    assert "10⁻³" in labels[True] and "10²" in labels[True]
