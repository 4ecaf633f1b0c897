"""Default numerical settings and limits of the nutrient models (light module: no heavy imports).

The per-model defaults are the table ``defaults.json`` beside this module, written by
``benchmarks/choose_defaults.py``: for each agar model (B, C, the 1D column "1d", the
depth-averaged "plane") the cheapest point of its accuracy-cost Pareto front that meets the
accuracy target of its scene (`comparisons.studies.TARGETS`). The solvers fall back on the
row of their geometry (`GEOMETRY_ROW`): the axisymmetric model on model C's (the
production scene), the column on "1d", the plane model on "plane"; the thin agar B's row is
passed by its callers (`comparisons.agar.scene_numerics`, ``biofilm run nutrient3d --model
B``). A setting passed explicitly always overrides the table.
"""

import json
from pathlib import Path

#: the table file (JSON: {"models": {row: {setting: value}}})
TABLE_FILE = Path(__file__).with_name("defaults.json")
#: per-model default numerics: {"B" | "C" | "1d" | "plane": {"dr", "dz", "ratio", "rtol", ...}}
TABLE = json.loads(TABLE_FILE.read_text())["models"]
#: the table row each geometry's solver falls back on
GEOMETRY_ROW = {"axisymmetric": "C", "column": "1d", "plane": "plane"}
#: default numerical settings of the production model (model C's row)
DEFAULTS = TABLE["C"]
#: default numerical settings of the genuinely 3D check (`solve_box`; a check, not a model of the table)
BOX_DEFAULTS = {"dr": 0.1, "dz": 0.05, "ratio": 1.3}
#: the absolute time-error floor is ``ATOL_FACTOR * rtol`` unless ``atol`` is given
ATOL_FACTOR = 1e-3
#: largest radial / vertical cell away from the fine regions when a row does not set it
DR_MAX = 1.0
DZ_MAX = 0.25
#: radial refinement of the cells inside r_lo relative to dr when a row does not set it
INNER_FACTOR = 2.0
#: largest spacings: the initial biofilm (radius 1) spans at least 4 cells, the depth at least 2
DR_LIMIT = 0.25
DZ_LIMIT = 0.5
#: thinnest agar the models take (units R_b0 = 2 mm: 2 um). Thinner agar is a few gel pores (0.1-1 um)
#: thick, not the continuum the diffusion equation describes, and the nutrient under the biofilm is used
#: up within H_s / J_0 (< 5e-4 tau_0 at the default J_0), a transient the steppers then chase with very
#: many steps (measured: the 1D column took 17 s to tau = 5 at H_s = 1e-3 and over a minute at 1e-4)
DEPTH_MIN = 1e-3
#: smallest Monod half-rate K (units c_0). Below it the uptake phi(c) = c/(K + c) is zero-order
#: (phi = 1) wherever c exceeds 1e-12 c_0, far below any concentration the time-error control
#: resolves, so a smaller K changes no result; and the linearised flux's slope phi'(c) = K/(K + c)^2
#: underflows to 0/0 once K^2 does (K < ~1e-154: 'Factor is exactly singular')
HALF_RATE_MIN = 1e-12
#: bytes of memory per cell of a run (FiPy mesh, sparse LU fill, saved fields), measured upper bounds
BYTES_PER_CELL = {"axisymmetric": 6000, "plane": 3000, "column": 3000, "box": 20000}


def model_defaults(model):
    """The default numerics of table row ``model`` ("B", "C", "1d" or "plane"), as a new dict."""
    if model not in TABLE:
        from chemomech import ParameterError

        raise ParameterError("model", model, "one of " + ", ".join(TABLE))
    return dict(TABLE[model])
