"""Default numerical settings of the Lagrangian solver (light module: no heavy imports).

``TABLE`` is written by ``benchmarks/choose_defaults.py`` (between the markers below; do not
edit it by hand): per physics, the cheapest point of its scene's accuracy-cost Pareto front
(nodes x time tolerance) that meets the scene's accuracy target (`comparisons.studies.TARGETS`):

* ``flat``: no wrinkling (critical_stress = inf; elastic, compressible or plastic). Chosen on
  the default scene (xi = 20, tau 0 -> 5): rel. 1e-3 in r_b(5) and sigma_tt(0, 5);
* ``wrinkled``: wrinkling (critical_stress finite), either closure. Chosen on the Fig. 4C
  scene (xi = 36, sigma_c = 9, script closure, tau 0 -> 6): rel. 1e-2 in r_b(6) and in the
  stripe and zigzag boundaries relative to r_b;
* ``kinematic``: the kinematic mode (``kinematic=True``), chosen on the reduced 2D nutrient
  model A (docs/model.md section 5).

`lagrangian.solve` takes a setting left ``None`` (its default) from the row of the run's
physics (`physics_row`, `resolve`), and so does ``biofilm run lagrangian`` (the same
`resolve`); the sweep tasks leave them ``None``. The settings that ran are recorded in the
result's attributes (``nodes``, ``grading``, ``rtol``, and ``defaults_row``: the row the
unset ones came from). A setting passed explicitly always overrides the table.

`DEFAULT_NODES`, `DEFAULT_GRADING`, `DEFAULT_RTOL` are the ``flat`` row (the default scene).
"""

# BEGIN TABLE (written by benchmarks/choose_defaults.py)
TABLE = {
    "flat": {"nodes": 101, "grading": 300.0, "rtol": 0.0001},
    "wrinkled": {"nodes": 101, "grading": 300.0, "rtol": 0.001},
    "kinematic": {"nodes": 161, "grading": 30.0, "rtol": 3e-06},
}
# END TABLE

DEFAULT_NODES = TABLE["flat"]["nodes"]
DEFAULT_GRADING = TABLE["flat"]["grading"]
DEFAULT_RTOL = TABLE["flat"]["rtol"]


def physics_row(*, kinematic=False, critical_stress=float("inf")) -> str:
    """The `TABLE` row of a run's physics: ``'kinematic'``, ``'wrinkled'`` (critical_stress finite) or ``'flat'``.

    >>> physics_row(), physics_row(critical_stress=9.0), physics_row(kinematic=True)
    ('flat', 'wrinkled', 'kinematic')
    """
    import math

    if kinematic:
        return "kinematic"
    return "wrinkled" if math.isfinite(critical_stress) else "flat"


def resolve(*, kinematic=False, critical_stress=float("inf"), nodes=None, grading=None, rtol=None):
    """(row, settings): ``nodes``, ``grading``, ``rtol`` with each ``None`` taken from the physics' row.

    >>> resolve(critical_stress=9.0, nodes=41)[1]["nodes"]
    41
    """
    row = physics_row(kinematic=kinematic, critical_stress=critical_stress)
    given = dict(nodes=nodes, grading=grading, rtol=rtol)
    return row, {k: TABLE[row][k] if v is None else v for k, v in given.items()}
