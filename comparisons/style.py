r"""One figure style for the package: rcParams, the paper's symbols, units, panel letters, and the lint.

Every figure of `comparisons.figures` draws through this module:

* `apply` sets the package's rcParams (`RC`) once (idempotent; `figure` calls it): font sizes
  readable when the README shows a figure at page width, light grid, framed legends.
* `SYMBOLS` maps the code's names of the physical quantities to the paper's mathtext
  (``sigma_tt`` -> :math:`\sigma_{\theta\theta}`, ``A~`` -> :math:`\tilde A`, ``xi`` ->
  :math:`\xi`, ...); `label` writes an axis label with its unit (``label("r", "mm")`` ->
  ``"$r$ (mm)"``); `tex` rewrites a plain-text title or legend entry made from data (a solver
  family's name, a scene's label) with the same symbols, leaving ``$...$`` segments alone.
* `panel_letter` puts the paper's panel letter (bold, above the top-left corner) on an Axes, as
  a text artist with the gid `PANEL_GID`, which `lint` looks for.
* `figure` makes (or takes) the figure and its grid of panels (a full figure at most `MAX_WIDTH` wide:
  `readable_size`).
* `lint` walks a figure's Axes and returns the problems a referee would flag: an axis with data
  but no label, a label holding a code name (``sigma_tt``, ``r_b``, ``A~``, a bare ``xi``) outside
  mathtext or a dotted module path, a panel without its letter (figures of more than one panel).

>>> label("sigma_tt", "kPa", absolute=True)
'$|\\sigma_{\\theta\\theta}|$ (kPa)'
>>> tex("Lagrangian (xi = 20, tau 0-5), |sigma_tt| at r_b")
'Lagrangian ($\\xi$ = 20, $\\tau$ 0-5), $|\\sigma_{\\theta\\theta}|$ at $r_\\mathrm{b}$'
>>> code_names("r_b (mm)"), code_names("$r_b$ (mm)"), code_names("comparisons.studies.target_error")
(['r_b'], [], ['comparisons.studies.target_error'])
"""

from __future__ import annotations

import re

__all__ = ["MAX_WIDTH", "PANEL_GID", "RC", "SYMBOLS", "apply", "code_names", "figure", "label", "letter_panels", "lint",
           "readable_size", "sym", "panel_letter", "tex"]

#: the package's rcParams (set by `apply`)
RC = {
    "font.size": 10.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 10.5,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
    "legend.fontsize": 8.0,
    "legend.framealpha": 0.85,
    "legend.edgecolor": "0.8",
    "figure.titlesize": 11.0,
    "mathtext.fontset": "dejavusans",
    "axes.titlepad": 5.0,
    "lines.linewidth": 1.4,
    "image.cmap": "viridis",
    "savefig.facecolor": "white",
}

#: code name -> the paper's symbol (mathtext, without the dollars)
SYMBOLS = {
    "|sigma_tt|": r"|\sigma_{\theta\theta}|", "|sigma_rr|": r"|\sigma_{rr}|",
    "|s0_tt|": r"|\tilde\sigma^0_{\theta\theta}|", "s0_tt": r"\tilde\sigma^0_{\theta\theta}",
    "sigma_tt": r"\sigma_{\theta\theta}", "sigma_rr": r"\sigma_{rr}", "sigma_c": r"\sigma_\mathrm{c}",
    "sigma_Y": r"\sigma_\mathrm{Y}", "sigma_Y0": r"\tilde\sigma_\mathrm{Y}", "sigma_e": r"\sigma_\mathrm{e}", "eps_E": r"\epsilon_\mathrm{E}",
    "alpha_sigma": r"\alpha_\sigma", "alpha0": r"\alpha^0_\sigma", "alpha*": r"\alpha_\sigma^*",
    "alpha": r"\alpha_\sigma", "A~": r"\tilde A", "S~": r"\tilde S", "xi": r"\xi", "tau": r"\tau",
    "gamma": r"\gamma", "r_b": r"r_\mathrm{b}", "r_-w": r"r_{\mathrm{-w}}", "r*": r"r^*", "Q_0": r"\tilde Q_0",
    "J_0": r"J_0", "phi": r"\phi", "phi0": r"\phi_0", "eta": r"\eta", "v_b": r"v_\mathrm{b}", "G_b": r"G_\mathrm{b}",
    "lambda_g": r"\lambda_\mathrm{g}", "eps": r"\epsilon", "Delta": r"\Delta", "T_1": r"T_1", "K": r"\tilde K",
    "k_r": r"k_\mathrm{r}", "R_s": r"R_\mathrm{s}", "R_b0": r"R_\mathrm{b0}", "tau_0": r"\tau_0", "c_0": r"c_0",
    "R0": r"R_0", "eta_s": r"\eta_\mathrm{s}", "a_c": r"a_\mathrm{c}", "H_s": r"H_\mathrm{s}",
}

#: code words `tex` rewrites (longest first, so ``sigma_tt`` wins over ``sigma``)
_CODE = re.compile(r"(?<![\w\\$|])(" + "|".join(re.escape(k) for k in sorted(
    (k for k in SYMBOLS if k not in ("K", "eps")), key=len, reverse=True)) + r")(?![\w~])")
_MATH = re.compile(r"(\$[^$]*\$)")

#: the gid of a panel letter's text artist (`panel_letter`)
PANEL_GID = "panel-letter"

_APPLIED = False


def apply():
    """Set `RC` on matplotlib's rcParams (once; later calls do nothing)."""
    global _APPLIED
    if not _APPLIED:
        import matplotlib

        matplotlib.rcParams.update(RC)
        _APPLIED = True


def sym(name: str) -> str:
    """The paper's symbol of a code name, in dollars (``sym("xi")`` -> ``"$\\xi$"``); unknown names as mathtext."""
    return f"${SYMBOLS.get(name, name)}$"


def label(name: str, unit: str | None = None, *, absolute: bool = False, over: str | None = None) -> str:
    r"""An axis label: the quantity's symbol (`SYMBOLS`, or ``name`` itself as mathtext), ``|.|`` if
    ``absolute``, ``/ over`` if given, and the unit in brackets.

    >>> label("r", "mm"), label("sigma_tt", over="sigma_tt(0)")
    ('$r$ (mm)', '$\\sigma_{\\theta\\theta}/\\sigma_{\\theta\\theta}(0)$')
    """
    def one(n):
        if n.endswith(")") and "(" in n and n.split("(", 1)[0] in SYMBOLS:
            head, arg = n.split("(", 1)
            return f"{SYMBOLS[head]}({arg}"
        return SYMBOLS.get(n, n)

    body = one(name)
    if absolute:
        body = f"|{body}|"
    if over:
        body = f"{body}/{one(over)}"
    return f"${body}$" + (f" ({unit})" if unit else "")


def tex(text: str) -> str:
    """``text`` with every code name of `SYMBOLS` outside ``$...$`` written as the paper's symbol."""
    if not text:
        return text
    parts = _MATH.split(text)
    return "".join(p if p.startswith("$") and p.endswith("$") and len(p) > 1
                   else _CODE.sub(lambda m: f"${SYMBOLS[m.group(1)]}$", p) for p in parts)


# ------------------------------------------------------------------ panels

def panel_letter(ax, letter: str, *, x: float = -0.02, y: float = 1.02, size: float = 13.0):
    """The panel letter ``letter`` (bold) above the top-left corner of ``ax``, in axes fraction (x, y)."""
    return ax.text(x, y, letter, transform=ax.transAxes, fontsize=size, fontweight="bold", ha="right",
                   va="bottom", gid=PANEL_GID)


def letter_panels(axes, letters, **kwargs):
    """`panel_letter` on each of ``axes`` with the letters of ``letters`` (a string or a list), in order."""
    for ax, letter in zip(axes, letters):
        panel_letter(ax, letter, **kwargs)


#: the widest a full (not quick) figure is drawn, in inches: a wider ``figsize`` is shrunk (both sides, by
#: at most `MIN_SHRINK`), so 10 pt text stays readable at the gallery's page width (a 24 in figure shown
#: 900 px wide draws 10 pt at 5 px; at 14 in, 9 px)
MAX_WIDTH = 14.0
#: the least factor `readable_size` shrinks a figure by (more would crowd the panels of the widest grids)
MIN_SHRINK = 0.6


def readable_size(figsize):
    """``figsize`` shrunk (aspect kept) to at most `MAX_WIDTH` inches wide, by a factor of at least `MIN_SHRINK`.

    >>> readable_size((10, 4)), readable_size((20, 10)), readable_size((24, 12.5))
    ((10, 4), (14.0, 7.0), (14.4, 7.5))
    """
    if figsize is None:
        return None
    w, h = figsize
    k = max(MIN_SHRINK, min(1.0, MAX_WIDTH / w))
    return (w, h) if k == 1.0 else (round(w * k, 3), round(h * k, 3))


def figure(fig=None, nrows=1, ncols=1, *, figsize=None, quick=False, squeeze=True, **kwargs):
    """``(fig, axes)``: ``nrows`` x ``ncols`` panels on ``fig`` (made if None: constrained layout, or none when
    ``quick``, as `comparisons.figures._quick.subplots`; ``figsize`` in inches, shrunk by `readable_size` for a
    full figure; a quick figure keeps it, its fixed margins are set for it). `apply` first."""
    import matplotlib.pyplot as plt

    apply()
    if not quick:
        figsize = readable_size(figsize)
    if fig is None:
        fig = plt.figure(figsize=figsize, layout=None if quick else "constrained")
    elif figsize is not None:
        fig.set_size_inches(figsize)
    axes = fig.subplots(nrows, ncols, squeeze=squeeze, **kwargs)
    return fig, axes


# ------------------------------------------------------------------ lint

#: a code name: an identifier with an underscore (``sigma_tt``, ``r_b``, ``tau_end``), a tilde name
#: (``A~``), a bare Greek name, or a dotted module path
_UNDERSCORE = re.compile(r"(?<![\\\w])[A-Za-z]+[0-9]*_[-A-Za-z0-9(]+")
_TILDE = re.compile(r"\b[A-Za-z]~")
_GREEK = re.compile(r"(?<![\\\w])(sigma|alpha|gamma|xi|tau|phi|eta|lambda|epsilon|eps|Delta|theta)(?![\w])")
_DOTTED = re.compile(r"\b[a-z_][a-z0-9_]*\.[a-z_][a-z0-9_]*(\.[a-z_][a-z0-9_]*)*\b")


def code_names(text: str) -> list:
    """The code names in ``text`` outside its ``$...$`` segments (see `lint`)."""
    out = []
    for part in _MATH.split(text or ""):
        if part.startswith("$") and part.endswith("$") and len(part) > 1:
            continue
        for m in _DOTTED.finditer(part):
            if not re.fullmatch(r"[a-z]\.[a-z]\.?|e\.g|i\.e|et\.al", m.group(0)):
                out.append(m.group(0))
        part = _DOTTED.sub(" ", part)
        out += [m.group(0) for m in _UNDERSCORE.finditer(part)]
        out += [m.group(0) for m in _TILDE.finditer(part)]
        out += [m.group(0) for m in _GREEK.finditer(part)]
    return out


def _has_data(ax) -> bool:
    return bool(ax.lines or ax.collections or ax.images or ax.patches)


def _axis_shows_ticks(axis) -> bool:
    return any(t.get_visible() and t.get_text().strip() for t in axis.get_ticklabels())


def _is_colorbar(ax) -> bool:
    return getattr(ax, "_colorbar", None) is not None


def _texts(ax):
    """(where, text) of every label of ``ax`` that `lint` reads: axis labels, titles, legend entries."""
    out = [("x label", ax.get_xlabel()), ("y label", ax.get_ylabel())]
    for loc in ("left", "center", "right"):
        out.append(("title", ax.get_title(loc)))
    leg = ax.get_legend()
    if leg is not None:
        out += [("legend", t.get_text()) for t in leg.get_texts()]
        if leg.get_title() is not None:
            out.append(("legend title", leg.get_title().get_text()))
    return [(w, t) for w, t in out if t]


def lint(fig) -> list:
    """The problems of ``fig``'s Axes a referee would flag (an empty list: none).

    * an axis (x or y) of an Axes with data that shows tick labels but has no label (a colour
      bar: its long axis);
    * an axis label, title or legend entry holding a code name (`code_names`: ``sigma_tt``,
      ``r_b``, ``A~``, a bare ``xi``) outside mathtext, or a dotted module path;
    * when the figure has more than one panel (Axes with data in a grid cell, twins counted once,
      colour bars and insets not), a panel without its letter (`panel_letter`).

    The figure is drawn (without rendering) first, so tick labels are the ones the picture shows.
    """
    fig.draw_without_rendering()
    problems = []
    axes = fig.get_axes()
    panels = {}
    for k, ax in enumerate(axes):
        name = f"axes {k}" + (f" ({ax.get_title()!r})" if ax.get_title() else "")
        if not ax.get_visible() or not ax.axison and not _has_data(ax):
            continue
        if _is_colorbar(ax):
            cb = ax._colorbar
            long = ax.yaxis if cb.orientation == "vertical" else ax.xaxis
            if not long.get_label_text().strip():
                problems.append(f"{name}: colour bar without a label")
            for m in code_names(long.get_label_text()):
                problems.append(f"{name}: colour bar label {long.get_label_text()!r} holds the code name {m!r}")
            continue
        if _has_data(ax) and ax.axison:
            for which, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
                if axis.get_visible() and _axis_shows_ticks(axis) and not axis.get_label_text().strip():
                    problems.append(f"{name}: the {which} axis has data and tick labels but no label")
        for where, text in _texts(ax):
            for m in code_names(text):
                problems.append(f"{name}: {where} {text!r} holds the code name {m!r}")
        spec = ax.get_subplotspec()
        if spec is not None and _has_data(ax):
            key = (id(spec.get_gridspec()), spec.rowspan.start, spec.colspan.start)
            panels.setdefault(key, []).append(ax)
    for t in fig.texts:
        for m in code_names(t.get_text()):
            problems.append(f"figure text {t.get_text()!r} holds the code name {m!r}")
    if len(panels) > 1:
        for group in panels.values():
            letters = [t for ax in group for t in ax.texts if t.get_gid() == PANEL_GID]
            if not letters:
                problems.append(f"panel {group[0].get_title()!r} at {group[0].get_subplotspec().get_geometry()}"
                                " has no panel letter")
    return problems
