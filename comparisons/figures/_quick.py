"""Cheaper drawing for the quick figures (``--quick``): the same panels, drawn with less work.

Measured on the quick figures (2-core VM): most of a figure's drawing time went to
matplotlib's mathtext parser, which typesets every log-axis tick label (``10^{-3}``) with
pyparsing; its cache holds 50 labels, fewer than a figure of several log panels draws in
each of its two passes (layout, then the picture), so every label was parsed again in
each pass (accuracy-cost: 172 parses, about half of its 7 s of drawing). `plain_log_ticks`
writes the same labels as plain text with Unicode superscripts (``10⁻³``, ``2×10⁻³``),
which the text engine lays out without the parser. `no_minor_log_ticks` leaves out the unlabelled
minor ticks of a log axis that spans more than a decade (matplotlib makes each tick as objects of
its own: the quick accuracy-cost figure has 374 ticks, and its drawing takes 2.44 s of CPU without
those minor ones against 2.82 s with them, stability 0.94 s against 1.03 s; means of 3 alternated
drawings in one process, 2-core VM). `save` applies both, lays the panels out
with fixed margins (`fixed_layout`) where the full figure measures them (``tight_layout``, or the
constrained layout engine of a figure made by `subplots`: 0.3-2.5 s of CPU per quick figure,
measured), and writes the PNG with light compression (zlib level 1 instead of 6: a larger file,
less CPU).

The quick figures' polar Eulerian runs use the numpy backend (`polar_backend`): they are too
short to repay numba's compile of the polar kernel.

The full figures are drawn and computed as before: all of this is applied only when ``quick``
is true.
"""

from __future__ import annotations

import re

__all__ = ["fixed_layout", "no_minor_log_ticks", "plain_log_ticks", "plain_label", "polar_backend", "save",
           "subplots"]

_SUPERSCRIPT = str.maketrans("0123456789-+.", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺·")
_POWER = re.compile(r"\^\{([^{}]*)\}")


def plain_label(text: str) -> str:
    r"""A log formatter's mathtext label as plain text: ``$\mathdefault{10^{-3}}$`` -> ``10⁻³``.

    >>> plain_label(r"$\mathdefault{2\times10^{-3}}$"), plain_label(r"$\mathdefault{10^{2}}$"), plain_label("")
    ('2×10⁻³', '10²', '')
    """
    if not (text.startswith("$") and text.endswith("$")):
        return text
    body = text[1:-1]
    if body.startswith(r"\mathdefault{") and body.endswith("}"):
        body = body[len(r"\mathdefault{"):-1]
    body = body.replace(r"\times", "×").replace(r"\cdot", "·")
    body = _POWER.sub(lambda m: m.group(1).translate(_SUPERSCRIPT), body)
    if any(c in body for c in "\\{}^_$"):  # anything else: leave it to mathtext
        return text
    return body


def _plain_formatter(fmt):
    """A copy of the log formatter ``fmt`` whose labels are `plain_label` text (None: not a mathtext log formatter)."""
    from matplotlib.ticker import LogFormatterMathtext

    if not isinstance(fmt, LogFormatterMathtext) or getattr(fmt, "_plain", False):
        return None

    class Plain(type(fmt)):
        _plain = True

        def __call__(self, x, pos=None):
            return plain_label(super().__call__(x, pos))

    new = Plain.__new__(Plain)
    new.__dict__.update(fmt.__dict__)
    return new


def plain_log_ticks(fig):
    """Every log axis of ``fig`` (colour bars and insets too) labels its ticks in plain text (`plain_label`)."""
    for ax in fig.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() not in ("log", "symlog"):
                continue
            for get, put in ((axis.get_major_formatter, axis.set_major_formatter),
                             (axis.get_minor_formatter, axis.set_minor_formatter)):
                new = _plain_formatter(get())
                if new is not None:
                    put(new)


def no_minor_log_ticks(fig):
    """Drop the minor ticks of every log axis of ``fig`` that spans more than a decade and shows two
    major ticks or more.

    There matplotlib's log formatter labels the major ticks only (``minor_thresholds``), so the
    labels are the same. An axis of a decade or less keeps its minor ticks: it labels some of them,
    and they may be the only labels it has.
    """
    import math

    from matplotlib.ticker import NullLocator

    for ax in fig.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() != "log":
                continue
            lo, hi = sorted(axis.get_view_interval())
            if not (lo > 0.0 and math.log10(hi / lo) > 1.0):
                continue
            majors = [v for v in axis.get_major_locator()() if lo <= v <= hi]
            if len(majors) >= 2:
                axis.set_minor_locator(NullLocator())


def subplots(quick, *args, **kwargs):
    """``plt.subplots(*args, **kwargs)`` with constrained layout, or, when ``quick``, with no layout engine.

    The constrained layout engine measures every label in a drawing pass of its own; the quick
    figure is laid out by `save` with fixed margins instead (its ``margins``, `fixed_layout`).
    Without an engine ``fig.colorbar(..., ax=ax)`` takes its room from ``ax``'s grid cell
    (``make_axes_gridspec``): the gap after that cell must hold the colour bar's labels.
    """
    import matplotlib.pyplot as plt

    return plt.subplots(*args, **kwargs) if quick else plt.subplots(*args, layout="constrained", **kwargs)


def fixed_layout(fig, rect=(0.0, 0.0, 1.0, 1.0), *, left=0.85, right=0.2, bottom=0.65, top=0.75, wspace=0.95,
                 hspace=0.95):
    """Margins and gaps of a grid of panels in inches (no measuring pass): the quick stand-in of ``tight_layout``.

    ``tight_layout`` measures every tick label and title in a drawing pass of its own (0.4-1.5 s
    per quick figure, measured); these fixed margins leave room for one-line tick labels, an axis
    label and a two-line title per panel (a suptitle adds 0.3 inch on top). ``rect`` is
    ``tight_layout``'s (figure fractions). The grid is the figure's topmost one: a colour bar made
    without a layout engine splits its panel's cell into a nested grid, which follows the cell;
    axes outside any grid (insets) follow their parents.
    """
    w, h = fig.get_size_inches()
    x0, y0, x1, y1 = rect
    specs = [ax.get_subplotspec() for ax in fig.get_axes()]
    grids = [ss.get_topmost_subplotspec().get_gridspec() for ss in specs if ss is not None]
    if not grids:
        return
    nrows, ncols = grids[0].get_geometry()
    l_, r_ = x0 + left / w, x1 - right / w
    b_, t_ = y0 + bottom / h, y1 - (top + (0.3 if fig.get_suptitle() else 0.0)) / h
    ax_w = max((w * (r_ - l_) - (ncols - 1) * wspace) / ncols, 0.1)
    ax_h = max((h * (t_ - b_) - (nrows - 1) * hspace) / nrows, 0.1)
    fig.subplots_adjust(left=l_, right=r_, bottom=b_, top=t_, wspace=wspace / ax_w, hspace=hspace / ax_h)


def save(fig, path, *, dpi, quick=False, layout=None, margins=None, **kwargs):
    """Lay out and write ``fig`` to ``path`` at ``dpi``: as it always was, or cheaper when ``quick``.

    ``layout``: keyword arguments of ``fig.tight_layout`` (``{}`` for the defaults), or None for
    none (the figure's own layout engine, if any, runs in ``savefig``; a figure that has one, the
    constrained layout of `comparisons.style.figure`, is not re-laid out by ``tight_layout``). ``margins``: for a figure
    made by `subplots`, the keyword arguments of `fixed_layout` of its quick version (``{}`` for
    the defaults; not used by the full figure, whose constrained layout engine lays it out).
    Quick: `plain_log_ticks` and `no_minor_log_ticks` first, `fixed_layout` in place of
    ``tight_layout`` or of the layout engine, and zlib level 1 for the PNG.
    """
    if quick:
        plain_log_ticks(fig)
        no_minor_log_ticks(fig)
        kwargs.setdefault("pil_kwargs", {"compress_level": 1})
        if layout is not None or margins is not None:
            fixed_layout(fig, **{**(layout or {}), **(margins or {})})
    elif layout is not None and fig.get_layout_engine() is None:
        fig.tight_layout(**layout)  # a figure made with a layout engine (`comparisons.style.figure`) lays itself out
    fig.savefig(path, dpi=dpi, **kwargs)


def polar_backend(quick: bool) -> str:
    """``backend`` of `eulerian.solve` for a figure's polar-grid runs: 'numpy' when ``quick``, else 'numba'.

    The same rate and banded Jacobian either way (`eulerian.polar.interleaved_jacobian_numpy`;
    r_b of the quick euler-vs-lagrange runs agrees to 7e-13 and 7e-9). The quick figures' polar
    runs make about 2,200 rate calls and 100 Jacobians in all (euler-vs-lagrange, accuracy-cost,
    stability, merge): about 4 s of CPU with numpy, against 12-14 s for numba's cold compile of
    the polar kernel alone (compile probe, `figure all --quick` from an empty numba cache, 2-core
    VM). `figure all --quick` from empty caches, three runs alternated with the numba polar runs:
    95, 94 and 101 s of CPU against 108, 92 and 114 s (mean 97 against 105 s).
    """
    return "numpy" if quick else "numba"
