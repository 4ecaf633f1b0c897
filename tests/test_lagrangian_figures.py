"""Every Lagrangian figure runs in quick mode and writes its picture and data (cheap checks)."""

import importlib

import numpy as np
import pytest

#: fig2 and s6 are made (and checked the same way) by the `figure all` test below, in its workers
FIGURES = ["fig3", "s7", "s8", "s10", "s13", "s14"]


def _check_written(out_dir, name, printed):
    """The figure's picture and data beside it, and its printed summary."""
    assert (out_dir / f"{name}.png").stat().st_size > 1000
    assert (out_dir / f"{name}.nc").exists() or (out_dir / f"{name}.csv").exists()
    assert name in printed


def linted(mod, monkeypatch):
    """Wrap ``mod.draw`` so that every figure ``make`` draws is checked by `comparisons.style.lint` (the
    problems found, in a list the test reads) before it is saved: the lint costs no extra run."""
    from comparisons import style

    problems, draw = [], mod.draw

    def checked(data, fig=None):
        fig = draw(data, fig)
        problems.extend(style.lint(fig))
        return fig

    monkeypatch.setattr(mod, "draw", checked)
    return problems


@pytest.mark.parametrize("name", FIGURES)
def test_figure_quick(name, tmp_path, capsys, monkeypatch):
    mod = importlib.import_module(f"comparisons.figures.{name}")
    problems = linted(mod, monkeypatch)
    out = mod.make(tmp_path, quick=True, progress=False)
    assert isinstance(out, dict) and out
    _check_written(tmp_path, name, capsys.readouterr().out)
    assert not problems, "\n".join(problems)   # the figure's labels, symbols and panel letters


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
    """`figure all` on two worker processes: every figure written (fig2 and s6: picture, data and
    printed summary, as `test_figure_quick` checks the others, which also checks the returned
    summary), each printed block whole, and a failing figure reported after the others finished
    (here: a name with no module)."""
    import comparisons.figures as figures
    from chemomech import ConvergenceError

    monkeypatch.setattr(figures, "available", lambda: {"fig2": "", "s6": "", "no-such": ""})
    with pytest.raises(ConvergenceError, match="1 of 3 figures failed: no-such"):
        figures.make_figure("all", tmp_path, quick=True, progress=False, workers=2)
    out = capsys.readouterr().out
    assert "--- fig2\nfig2: xi = 20" in out and "--- s6\ns6:" in out
    for name in ("fig2", "s6"):     # the summary as printed: the call raised, so it returned none
        printed = out.split(f"--- {name}\n", 1)[1].split("\n--- ", 1)[0]
        assert printed.startswith(f"{name}:") and "FAILED" not in printed
        _check_written(tmp_path, name, printed)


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


def test_quick_figures_drop_minor_log_ticks_only_where_majors_label_the_axis(tmp_path, monkeypatch):
    """`_quick.no_minor_log_ticks`: a log axis over several decades loses its (unlabelled) minor
    ticks in the quick figure and keeps the same labelled major ticks as the quick figure drawn with
    them; one within a decade, where matplotlib labels minor ticks, keeps them and their labels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from comparisons.figures import _quick

    seen = {}
    for drop, fn in ((False, lambda fig: None), (True, _quick.no_minor_log_ticks)):
        monkeypatch.setattr(_quick, "no_minor_log_ticks", fn)
        fig, (wide, narrow) = plt.subplots(1, 2, figsize=(10, 3))
        wide.loglog([1e-3, 1e2], [1e-5, 1.0])
        narrow.semilogx([2.0, 7.0], [0.0, 1.0])
        _quick.save(fig, tmp_path / f"m{drop}.png", dpi=40, quick=True, layout={})
        seen[drop] = dict(
            wide_minor=len(wide.xaxis.get_minorticklocs()), wide_major=list(wide.get_xticks()),
            wide_labels=[t.get_text() for t in wide.get_xticklabels() if t.get_text()],
            wide_minor_labels=[t.get_text() for t in wide.get_xticklabels(minor=True) if t.get_text()],
            narrow_minor=list(narrow.xaxis.get_minorticklocs()),
            narrow_labels=[t.get_text() for t in narrow.get_xticklabels(minor=True) if t.get_text()])
        plt.close(fig)
    kept, dropped = seen[False], seen[True]
    assert kept["wide_minor"] > 20 and not kept["wide_minor_labels"] and dropped["wide_minor"] == 0
    assert dropped["wide_major"] == kept["wide_major"] and dropped["wide_labels"] == kept["wide_labels"]
    assert dropped["narrow_minor"] == kept["narrow_minor"] and len(kept["narrow_minor"]) > 0
    assert dropped["narrow_labels"] == kept["narrow_labels"] and kept["narrow_labels"]


def test_quick_figures_have_no_layout_engine_and_fixed_margins(tmp_path):
    """`_quick.subplots`: the full figure keeps the constrained layout engine (the same pixels as
    ``plt.subplots(constrained_layout=True)``); the quick one has none, and `save(margins=)` lays it
    out with `fixed_layout`, which reads the topmost grid: a colour bar on the first panel (a grid
    nested in that panel's cell) leaves the margins and gaps at the inches asked for and stays
    inside the figure (reading the nested 1 x 2 grid gave gaps of the wrong width)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    from comparisons.figures._quick import save, subplots

    def draw(fig, ax, ax_inset):
        mesh = ax.pcolormesh(np.arange(12.0).reshape(3, 4))
        cbar = fig.colorbar(mesh, ax=ax, label="c / c_0")
        ax_inset.inset_axes([0.5, 0.5, 0.4, 0.4]).plot([0, 1])
        fig.suptitle("suptitle")
        return cbar.ax

    pixels = []  # one panel and its colour bar (a constrained layout of three panels: 0.6 s a drawing)
    for make in (lambda: plt.subplots(1, 1, figsize=(2, 2), dpi=20, squeeze=False, constrained_layout=True),
                 lambda: subplots(False, 1, 1, figsize=(2, 2), dpi=20, squeeze=False)):
        fig, axes = make()
        draw(fig, axes[0, 0], axes[0, 0])
        assert isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine)
        fig.canvas.draw()
        pixels.append(np.asarray(fig.canvas.buffer_rgba()).copy())
        plt.close(fig)
    np.testing.assert_array_equal(pixels[0], pixels[1])

    w, h = 9.0, 3.0
    fig, axes = subplots(True, 1, 3, figsize=(w, h))
    cax = draw(fig, axes[0], axes[1])
    assert fig.get_layout_engine() is None
    left, right, wspace, bottom, top = 0.5, 0.3, 1.2, 0.65, 0.75    # bottom, top: fixed_layout's defaults
    save(fig, tmp_path / "quick.png", dpi=30, quick=True, margins=dict(left=left, right=right, wspace=wspace))
    assert fig.get_layout_engine() is None and (tmp_path / "quick.png").stat().st_size > 0
    cell = [ax.get_position(original=True) for ax in axes]
    bar = cax.get_position(original=True)
    # exact up to rounding (1e-9): the positions are sums and ratios of the margins in inches
    assert cell[0].x0 == pytest.approx(left / w, abs=1e-9)
    assert cell[2].x1 == pytest.approx(1.0 - right / w, abs=1e-9)
    assert cell[0].y0 == pytest.approx(bottom / h, abs=1e-9)
    assert cell[0].y1 == pytest.approx(1.0 - (top + 0.3) / h, abs=1e-9)    # + 0.3 inch: the suptitle
    # the colour bar ends where its panel's cell does: the gap to the next panel is wspace inches
    assert (cell[1].x0 - bar.x1) * w == pytest.approx(wspace, abs=1e-9)
    assert (cell[2].x0 - cell[1].x1) * w == pytest.approx(wspace, abs=1e-9)
    assert cell[0].x1 < bar.x0
    drawn = cax.get_position()
    assert 0.0 <= drawn.x0 < drawn.x1 <= 1.0 and 0.0 <= drawn.y0 < drawn.y1 <= 1.0
    plt.close(fig)
