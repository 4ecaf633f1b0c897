"""Default numerical settings of the Lagrangian solver (light module: no heavy imports).

``TABLE`` is written by ``benchmarks/choose_defaults.py`` (between the markers below; do not
edit it by hand): per scene, the cheapest point of its accuracy-cost Pareto front (nodes x
time tolerance) that meets the accuracy target of the scene (`comparisons.studies.TARGETS`):

* ``flat``: the default scene (xi = 20, tau 0 -> 5), the solver's defaults
  (`DEFAULT_NODES`, `DEFAULT_GRADING`, `DEFAULT_RTOL`). Kept at rtol 3e-5 by hand: the script
  chooses rtol 1e-4 (error 9.9e-4 against the 1e-3 target, 1.3x cheaper), but at that
  tolerance the wrinkle-onset classification of tests/test_morphology.py (41 nodes) changes,
  which the flat scene's target does not measure;
* ``wrinkled``: the Fig. 4C wrinkling scene (xi = 36, sigma_c = 9, script closure, tau 0 -> 6).
  Pinned to the ``flat`` row, which is what a wrinkling run uses (error 4.5e-3 on this scene,
  within its 1e-2 target): the script's choice, rtol 1e-3 (6.5e-3, about 5x cheaper), is not
  adopted because a wrinkling run must be the same through ``biofilm run lagrangian``,
  `lagrangian.solve` and the sweep tasks, and the solver has one default rtol;
* ``kinematic``: the reduced 2D nutrient model A (kinematic mode, docs/model.md section 5).

A setting passed explicitly to `lagrangian.solve` always overrides the table.
"""

# BEGIN TABLE (written by benchmarks/choose_defaults.py)
TABLE = {
    "flat": {"nodes": 101, "grading": 300.0, "rtol": 3e-05},
    "wrinkled": {"nodes": 101, "grading": 300.0, "rtol": 3e-05},
    "kinematic": {"nodes": 161, "grading": 30.0, "rtol": 3e-06},
}
# END TABLE

DEFAULT_NODES = TABLE["flat"]["nodes"]
DEFAULT_GRADING = TABLE["flat"]["grading"]
DEFAULT_RTOL = TABLE["flat"]["rtol"]
