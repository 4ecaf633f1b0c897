"""Default numerical settings of the Lagrangian solver (light module: no heavy imports).

``TABLE`` is read from ``defaults.json`` beside this module, which ``benchmarks/choose_defaults.py``
writes (do not edit it by hand): per physics, the cheapest point of its scene's accuracy-cost Pareto front
(nodes x time tolerance) that meets the scene's accuracy target (`comparisons.studies.TARGETS`):

* ``flat``: no wrinkling (critical_stress = inf; elastic, compressible or plastic). Chosen on
  the default scene (xi = 20, tau 0 -> 5): rel. 1e-3 in r_b(5) and sigma_tt(0, 5);
* ``wrinkled``: wrinkling (critical_stress finite), either closure. Chosen on the worst case over
  a sample of 9 scenes spanning the morphology map (`comparisons.studies.WRINKLED_SAMPLE`: xi 2-200,
  sigma_c = k xi^(2/3) with k 0.5-3, both closures, tau 0 -> 6, saves every 0.01) against each
  scene's run at 801 nodes, rtol 1e-8: rel. 1e-2 in r_b(tau) and abs. 1e-2 in the outer radius r/r_b
  of the stripe and of the zigzag region at every save, and the drawn pattern masks within
  `comparisons.studies.MASK_TOLERANCE` of the converged run's (issue 25; the previous row, 101
  nodes, rtol 1e-3, chosen on the Fig. 4C scene alone, scored 1.0 there: a region the converged
  run lacks). 201 nodes, rtol 3e-5: worst error 6.8e-3, masks 0.035, 1.8 s per run (2-core
  machine, load 4-7; the previous row 1.7 s);
* ``kinematic``: the kinematic mode (``kinematic=True``), chosen on the reduced 2D nutrient
  model A (docs/model.md section 5).

`lagrangian.solve` takes a setting left ``None`` (its default) from the row of the run's
physics (`physics_row`, `resolve`), and so does ``biofilm run lagrangian`` (the same
`resolve`); the sweep tasks leave them ``None``. The settings that ran are recorded in the
result's attributes (``nodes``, ``grading``, ``rtol``, and ``defaults_row``: the row the
unset ones came from). A setting passed explicitly always overrides the table.

`DEFAULT_NODES`, `DEFAULT_GRADING`, `DEFAULT_RTOL` are the ``flat`` row (the default scene).
"""

import json as _json
from pathlib import Path as _Path

#: the table file, written by ``benchmarks/choose_defaults.py`` (JSON: {"rows": {row: {setting: value}}})
TABLE_FILE = _Path(__file__).with_name("defaults.json")
TABLE = _json.loads(TABLE_FILE.read_text())["rows"]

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
