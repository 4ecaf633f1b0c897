"""The figure lint (`comparisons.style.lint`): it rejects a bad figure, and every figure passes it.

The default suite lints a synthetic bad figure (every kind of problem, each reported), a good one (nothing
reported), and the cheap figures drawn from their own `compute` (fig2, s6, s13: ~1 s each on quick
settings); `tests/test_lagrangian_figures.py` and `tests/test_eulerian_figure.py` lint the figures they make
anyway (their `draw` wrapped, no extra run). The slow test draws every figure of the registry from its
quick `compute`, in one shared output folder so that the figures reading another's runs find them.
"""

import ast
import importlib
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from comparisons import style
from comparisons.figures import available, module_name

FIGURES_DIR = Path(__file__).resolve().parents[1] / "comparisons" / "figures"


def _bad_figure():
    """Two panels with data: one with no y label, a code name in its x label and no letter; one with a dotted
    module path for its y label, a bare Greek name and an underscore name in its legend, and its letter."""
    fig, (a, b) = plt.subplots(1, 2)
    a.plot([0, 1], [0, 1])
    a.set_xlabel("sigma_tt (kPa)")
    b.plot([0, 1], [1, 0], label="xi = 20, r_b at tau 5")
    b.set_xlabel("$r$ (mm)")
    b.set_ylabel("comparisons.studies.target_error")
    b.legend()
    style.panel_letter(b, "B")
    return fig


def test_lint_rejects_a_bad_figure():
    fig = _bad_figure()
    problems = style.lint(fig)
    plt.close(fig)
    text = "\n".join(problems)
    assert "the y axis has data and tick labels but no label" in text
    assert "'sigma_tt'" in text                                   # an underscore name outside mathtext
    assert "'comparisons.studies.target_error'" in text           # a dotted module path
    assert "'xi'" in text and "'r_b'" in text and "'tau'" in text  # in the legend
    assert sum("has no panel letter" in p for p in problems) == 1  # panel A only
    assert not any("the x axis" in p for p in problems)           # both x axes are labelled


def test_lint_passes_the_same_figure_written_in_the_style():
    fig, (a, b) = plt.subplots(1, 2)
    a.plot([0, 1], [0, 1])
    a.set(xlabel=style.label("sigma_tt", "kPa", absolute=True), ylabel=style.label("r", "mm"))
    b.plot([0, 1], [1, 0], label=style.tex("xi = 20, r_b at tau 5"))
    b.set(xlabel=style.label("r", "mm"), ylabel="error: the scene's target measure (relative)")
    b.legend()
    style.letter_panels((a, b), "AB")
    cb = fig.colorbar(a.imshow(np.eye(2)), ax=a, label=style.label("A~"))
    assert cb is not None
    assert style.lint(fig) == []
    plt.close(fig)


def test_lint_wants_a_colour_bar_label_and_no_letter_on_a_single_panel():
    fig, ax = plt.subplots()
    fig.colorbar(ax.imshow(np.eye(2)), ax=ax)
    ax.set(xlabel="$x$ (mm)", ylabel="$y$ (mm)")
    problems = style.lint(fig)
    plt.close(fig)
    assert problems == ["axes 1: colour bar without a label"]


@pytest.mark.parametrize("text, names", [
    ("r_b (mm)", ["r_b"]), ("$r_b$ (mm)", []), ("A~ (grey: flat)", ["A~"]), (r"$\tilde A$", []),
    ("stress anisotropy alpha", ["alpha"]), ("friction (dimensionless)", []), ("e.g. 0.7 % agar", []),
    ("data: kymograph_agar0.7.csv", ["kymograph_agar0"]), ("see comparisons.fitting", ["comparisons.fitting"]),
])
def test_code_names(text, names):
    assert style.code_names(text) == names


def test_every_figure_module_computes_and_draws_apart():
    """compute(out_dir, *, quick, progress, ...) and draw(data, fig=None) in every figure module; draw and
    compute take no matplotlib figure of their own making beyond draw's (compute imports no matplotlib)."""
    for name in available():
        tree = ast.parse((FIGURES_DIR / f"{module_name(name)}.py").read_text())
        funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
        assert {"compute", "draw", "make"} <= set(funcs), name
        args = [a.arg for a in funcs["draw"].args.args]
        assert args[:2] == ["data", "fig"] or args[:2] == ["ds", "fig"], (name, args)
        imports = [m for n in ast.walk(funcs["compute"]) if isinstance(n, (ast.Import, ast.ImportFrom))
                   for m in ([a.name for a in n.names] if isinstance(n, ast.Import) else [n.module or ""])]
        assert not any(m.startswith("matplotlib") for m in imports), (name, imports)


@pytest.mark.parametrize("name", ["fig2", "s6", "s13"])
def test_cheap_figures_pass_the_lint(name, tmp_path):
    mod = importlib.import_module(f"comparisons.figures.{module_name(name)}")
    data = mod.compute(tmp_path, quick=True, progress=False)
    given = plt.figure()
    fig = mod.draw(data, fig=given)
    assert fig is given                     # draws on the figure it is given
    problems = style.lint(fig)
    plt.close(fig)
    assert not problems, "\n".join(problems)


@pytest.fixture(scope="module")
def shared_out(tmp_path_factory):
    return tmp_path_factory.mktemp("figures")


@pytest.mark.slow  # every quick figure's runs: ~2-4 min on the 2-core machine from empty caches
@pytest.mark.parametrize("name", list(available()))
def test_every_figure_passes_the_lint(name, shared_out):
    mod = importlib.import_module(f"comparisons.figures.{module_name(name)}")
    fig = mod.draw(mod.compute(shared_out, quick=True, progress=False))
    problems = style.lint(fig)
    plt.close(fig)
    assert not problems, "\n".join(problems)


def test_figure_all_orders_every_reader_after_the_figures_it_reads():
    from comparisons.figures import figure_order, reads

    names = list(available())
    order = figure_order(names)
    assert sorted(order) == sorted(names)
    for n in names:
        for d in reads(n):
            assert d in names, (n, d)                       # a declared figure exists
            assert order.index(d) < order.index(n), (n, d)
    assert order[:4] == ["merge", "euler-vs-lagrange", "accuracy-cost", "stability"]  # the cost hints


def test_figure_all_starts_a_reader_only_once_its_figures_are_done(monkeypatch):
    """On a pool of two, 'b' reads 'a' (slow): 'b' starts after 'a' ends, while 'c' runs beside 'a'."""
    import threading
    import time
    from concurrent.futures import ThreadPoolExecutor

    import comparisons.figures as figures

    log, lock = [], threading.Lock()

    def job(name, *args):
        with lock:
            log.append(("start", name))
        time.sleep(0.3 if name == "a" else 0.05)
        with lock:
            log.append(("end", name))
        return name, {}, "", None

    monkeypatch.setattr(figures, "_figure_job", job)
    monkeypatch.setattr(figures, "reads", lambda n: ("a",) if n == "b" else ())
    with ThreadPoolExecutor(max_workers=2) as pool:
        got = [r[0] for r in figures._pool_results(pool, ["a", "b", "c"], ())]
    assert sorted(got) == ["a", "b", "c"]
    assert log.index(("start", "b")) > log.index(("end", "a"))
    assert log.index(("start", "c")) < log.index(("end", "a"))
