"""Quick mode of the `euler-vs-lagrange` figure: files written, numbers sane and honest."""

import math

import pytest


def _linted(fig, problems, style):
    problems.extend(style.lint(fig))
    return fig


@pytest.mark.slow  # 15-30 s; the default suite keeps test_eulerian.py::test_agrees_with_lagrangian_coarse
def test_euler_vs_lagrange_quick(tmp_path, monkeypatch):
    pytest.importorskip("lagrangian")
    import xarray as xr

    from comparisons import style
    from comparisons.figures import available, euler_vs_lagrange, make_figure

    assert "euler-vs-lagrange" in available()
    problems, draw = [], euler_vs_lagrange.draw
    monkeypatch.setattr(euler_vs_lagrange, "draw", lambda data, fig=None: _linted(draw(data, fig), problems, style))
    out = make_figure("euler-vs-lagrange", out_dir=tmp_path, quick=True, progress=False)
    assert not problems, "\n".join(problems)   # labels, symbols and panel letters (comparisons.style.lint)
    assert (tmp_path / "euler-vs-lagrange.png").stat().st_size > 10_000
    ds = xr.open_dataset(tmp_path / "euler-vs-lagrange.nc")
    assert set(ds["friction"].values) == {20.0, 4.0}
    for xi in (20, 4):
        # quick mode is coarse (dr = 0.04, eps = 0.08): r_b within 1% of the Lagrangian solver
        assert out[f"xi{xi}_r_b_max_rel_diff"] < 0.01
        assert math.isfinite(out[f"xi{xi}_v_max_rel_diff_interior"])
        assert out[f"xi{xi}_r_b_end_mm_eulerian"] > 2.0  # grew from 2 mm
