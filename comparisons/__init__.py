"""comparisons: figure scripts and studies built on the solvers.

Each figure is a module of `comparisons.figures`; run one with
``biofilm figure NAME`` or ``python -m comparisons.figures.NAME``.
"""
