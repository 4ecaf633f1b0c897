"""Accuracy against cost for every solver family, Pareto fronts and defaults marked.

Each panel is one solver family: error against a named reference versus the solver's
wall time (log-log), every point a real run (cached by its parameters in
``OUT/cache/accuracy-cost``), the non-dominated points joined as the Pareto front, the
scene's accuracy target as a dotted line, the solver's default setting (its row of the
defaults table) drawn as a star and the cheapest run meeting the target ringed: the point
``benchmarks/choose_defaults.py`` chooses as the default, so after the script has written
the tables the star sits in the ring, on the front -- except for models B and C, whose default is
the cheapest point meeting the target that also passes the figure runs' convergence check
(`comparisons.agar.convergence_check`, which this figure does not run): model B's star sits right of
its ring. The data beside the picture
(``accuracy-cost.csv``) holds every point with its settings and the machine it ran on.

Families (a family whose solver is not installed is skipped and said so). The families of
`FAMILY_SPECS` (the default-choosing ones) measure the error with their scene's target
measure (`comparisons.studies.TARGETS`, `comparisons.studies.target_error`) against their
finest run:

* Lagrangian flat: nodes x time tolerance, default scene (xi = 20, tau 0 -> 5): relative
  error of r_b(5) and sigma_tt(0, 5).
* Lagrangian wrinkled: the Fig. 4C scene: r_b(6) and the pattern boundaries relative to r_b.
* nutrient3d models C, B (axisymmetric FiPy, (dr, dz, grading, time tolerance)), the 1D
  column, the plane model and model A (Lagrangian kinematic mode, nodes x tolerance), saved
  every 0.1 as the figure runs are: relative error of r_b(tau) at every saved tau, and of
  c(0, 0, tau) at every saved tau >= 1 (10 h, where Fig. S2 draws it) where c > 1e-2, absolute
  error / 1e-2 below (so the bar 1e-3 is 1e-5 absolute there); the measure of
  tests/test_nutrient3d_convergence.py.
* Eulerian: polar grid, (dx, eps = 2 dx or dx) with LSODA and explicit Euler at fixed steps;
  reference: the Lagrangian solver; error = max relative difference of r_b(tau), tau 0-3.
* Eulerian Cartesian (full figure only): the (x, y) grid at eps = dx with MUSCL and upwind transport, and
  the table's row; reference: the Lagrangian solver (801 nodes); error = max relative difference of
  r_b(tau), tau 0-3. About 2 h of CPU on a 2-core machine (the cost grows like dx^-3); the quick
  figure leaves it out (`FULL_ONLY`): its one point would compile the Cartesian kernel (~15 s cold),
  which the quick merge figure compiles beside it.
* nutrient3d mesh: the genuinely 3D FiPy mesh (Grid3D quarter cylinder) against the axisymmetric
  (r, z) model at the same spacings; reference: a fine axisymmetric run; model C, tau 0-1.
* model choice: two reduced 2D models against the full 3D thin-agar model B, error in r_b(tau)
  relative to a fine B run: model A (Lagrangian kinematic mode, c = 1 at the rim, paper's
  parameters: it differs from B by its physics, docs/model.md section 5) and the depth-averaged plane model
  (uptake J_0/H_s, the exact thin-agar limit), beside a coarse full-3D B run.
"""

from __future__ import annotations

import csv
import json
import math
import platform
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from comparisons.figures._quick import polar_backend
from comparisons.studies import grid_axes, lagrangian_point, pareto_front, relative_error, run_parts
from comparisons.sweep import run_sweep

NAME = "accuracy-cost"
#: `figure all`'s cost hint (larger starts earlier): a long study figure
COST = 2


@dataclass(frozen=True)
class Family:
    """A family whose default numerics are chosen on its accuracy-cost front (``benchmarks/choose_defaults.py``).

    ``key`` names the scene's target (`comparisons.studies.TARGETS`) and the row of
    ``table`` (the solver package whose defaults table holds it); ``row_keys`` are the
    settings that make the row. Every setting is a ladder point; the error is
    `comparisons.studies.target_error` against the reference run.
    """

    key: str
    name: str
    table: str
    task: str
    base: dict
    ladder: tuple
    reference: dict
    quick_ladder: tuple
    quick_reference: dict
    quick_base: dict = field(default_factory=dict)
    row_keys: tuple = ()
    #: (setting, table key) pairs where the table names a setting otherwise (Eulerian: dx is 'dr')
    row_names: tuple = ()
    #: task of the reference run when it is another solver's (Eulerian: the Lagrangian solver)
    reference_task: str = ""

    @property
    def row(self) -> str:
        """The row of the defaults table: lagrangian 'flat', 'wrinkled', 'kinematic' (model A); nutrient3d the model."""
        return {"lagrangian-flat": "flat", "lagrangian-wrinkled": "wrinkled",
                "nutrient3d-A": "kinematic"}.get(self.key, self.key.split("-", 1)[1])

    def to_table(self, settings) -> dict:
        """The row-key part of ``settings`` under the table's names."""
        names = dict(self.row_names)
        return {names.get(k, k): settings[k] for k in self.row_keys if k in settings}

    def settings(self, quick):
        base = {**self.base, **(self.quick_base if quick else {})}
        ladder = self.quick_ladder if quick else self.ladder
        return [dict(base, **s) for s in ladder], dict(base, **(self.quick_reference if quick else self.reference))


def table_row(family: Family) -> dict:
    """The family's row of its solver's defaults table as the code reads it now, under the settings'
    names ({} if it has none)."""
    if family.table == "nutrient3d":
        from nutrient3d.defaults import TABLE
    elif family.table == "lagrangian":
        from lagrangian.defaults import TABLE
    else:
        import eulerian.defaults as mod

        TABLE = getattr(mod, "TABLE", getattr(mod, "DEFAULTS", {}))
    back = {t: k for k, t in family.row_names}
    return {back.get(k, k): v for k, v in TABLE.get(family.row, {}).items()}


def _spacings(pairs, rtols, ratio=1.15, **extra):
    return tuple(dict(dr=a, dz=b, ratio=ratio, rtol=t, **extra) for a, b in pairs for t in rtols)


_LAG_GRADING = 300.0
FAMILY_SPECS = {
    "lagrangian-flat": Family(
        key="lagrangian-flat", name="Lagrangian (xi = 20, tau 0-5)", table="lagrangian", task="lagrangian_point",
        base={}, ladder=tuple(dict(nodes=n, rtol=t) for n in (21, 41, 61, 101, 161, 241)
                              for t in (1e-3, 1e-4, 3e-5, 1e-5)),
        reference=dict(nodes=801, rtol=1e-7), quick_ladder=(dict(nodes=21, rtol=1e-3), dict(nodes=101, rtol=1e-3)),
        quick_reference=dict(nodes=161, rtol=1e-5), row_keys=("nodes", "rtol")),
    "lagrangian-wrinkled": Family(
        key="lagrangian-wrinkled", name="Lagrangian, wrinkled (Fig. 4C: xi = 36, sigma_c = 9, script closure, tau 0-6)",
        table="lagrangian", task="wrinkled_point", base={},
        ladder=tuple(dict(nodes=n, rtol=t) for n in (51, 101, 201, 401) for t in (1e-3, 1e-4, 3e-5, 1e-5)),
        reference=dict(nodes=801, rtol=1e-8), quick_ladder=(dict(nodes=51, rtol=1e-3), dict(nodes=101, rtol=1e-3)),
        quick_reference=dict(nodes=201, rtol=1e-6), row_keys=("nodes", "rtol")),
    "nutrient3d-A": Family(
        key="nutrient3d-A", name="model A: reduced 2D (Lagrangian kinematic), tau 0-5", table="lagrangian",
        task="model_a_point", base={},
        # c(0, tau) is compared: the centre cells of the default grading (h_centre/h_rim = 300) are coarse
        ladder=tuple(dict(nodes=n, rtol=t, grading=g) for g in (30.0, 100.0, 300.0) for n in (61, 101, 161, 241)
                     for t in (1e-4, 3e-5, 1e-5, 3e-6)),
        reference=dict(nodes=801, rtol=1e-8, grading=100.0),
        quick_ladder=(dict(nodes=21, rtol=1e-3), dict(nodes=41, rtol=1e-3)),
        quick_reference=dict(nodes=101, rtol=1e-6), quick_base=dict(tau_end=2.0),
        row_keys=("nodes", "rtol", "grading")),
    "nutrient3d-C": Family(
        key="nutrient3d-C", name="nutrient3d, model C (r, z) FiPy, tau 0-5", table="nutrient3d",
        task="nutrient3d_point", base=dict(model="C", geometry="axisymmetric"),
        ladder=_spacings([(0.2, 0.16), (0.1, 0.08), (0.07, 0.05), (0.05, 0.04), (0.035, 0.025)],
                         (3e-3, 1e-3, 3e-4))
        + _spacings([(0.2, 0.16), (0.1, 0.08), (0.07, 0.05), (0.05, 0.04), (0.035, 0.025)],
                    (3e-3, 1e-3, 3e-4), dz_max=0.1)
        + _spacings([(0.1, 0.08), (0.07, 0.05)], (1e-4,), dz_max=0.1),
        # the reference is finer than every ladder point in every spacing (dr 0.025 < 0.035, dz 0.015 <
        # 0.025, dz_max 0.05, dr_max 0.5) and 3x tighter in time than the tightest; a finer one (dr
        # 0.0125, dz 0.0075, ratio 1.04) did not finish within an hour on the shared 2-core machine
        reference=dict(dr=0.025, dz=0.015, ratio=1.08, rtol=3e-5, dz_max=0.05, dr_max=0.5),
        quick_ladder=_spacings([(0.2, 0.16)], (1e-2, 3e-3)), quick_reference=dict(dr=0.1, dz=0.08, ratio=1.15, rtol=1e-3),
        quick_base=dict(tau_end=1.0), row_keys=("dr", "dz", "ratio", "rtol", "dz_max")),
    "nutrient3d-B": Family(
        key="nutrient3d-B", name="nutrient3d, model B (thin agar, (r, z) FiPy), tau 0-5", table="nutrient3d",
        task="nutrient3d_point", base=dict(model="B", geometry="axisymmetric"),
        ladder=_spacings([(0.1, 0.025), (0.05, 0.0125), (0.025, 0.0125)], (1e-3, 3e-4, 1e-4), inner_factor=2.0)
        + _spacings([(0.05, 0.0125), (0.025, 0.00625), (0.0125, 0.00625)], (1e-3, 3e-4, 1e-4), inner_factor=1.0),
        reference=dict(dr=0.00625, dz=0.003125, ratio=1.04, rtol=1e-5, inner_factor=1.0),
        quick_ladder=_spacings([(0.1, 0.025)], (1e-2, 3e-3), inner_factor=2.0),
        quick_reference=dict(dr=0.05, dz=0.0125, ratio=1.15, rtol=1e-3, inner_factor=2.0),
        quick_base=dict(tau_end=1.0), row_keys=("dr", "dz", "ratio", "rtol", "inner_factor")),
    "nutrient3d-1d": Family(
        key="nutrient3d-1d", name="nutrient3d, 1D column (Fig. S2C, model C's parameters), tau 0-5",
        table="nutrient3d", task="nutrient3d_point", base=dict(model="C", geometry="column"),
        ladder=tuple(dict(dz=z, ratio=1.15, rtol=t, dz_max=m) for z in (0.1, 0.05, 0.025, 0.015)
                     for m in (0.25, 0.1, 0.05) for t in (1e-3, 3e-4, 1e-4) if z <= m),
        reference=dict(dz=0.001, ratio=1.02, rtol=1e-7, dz_max=0.02),
        quick_ladder=(dict(dz=0.1, ratio=1.15, rtol=3e-3), dict(dz=0.05, ratio=1.15, rtol=1e-3)),
        quick_reference=dict(dz=0.01, ratio=1.15, rtol=1e-4), row_keys=("dz", "ratio", "rtol", "dz_max")),
    "nutrient3d-plane": Family(
        key="nutrient3d-plane", name="nutrient3d, depth-averaged plane model (B's parameters), tau 0-5",
        table="nutrient3d", task="nutrient3d_point", base=dict(model="B", geometry="plane"),
        ladder=tuple(dict(dr=a, ratio=1.15, rtol=t, inner_factor=f) for a, f in ((0.1, 2.0), (0.05, 2.0),
                                                                                 (0.025, 2.0), (0.025, 1.0),
                                                                                 (0.0125, 1.0))
                     for t in (1e-3, 3e-4, 1e-4)),
        reference=dict(dr=0.003, ratio=1.04, rtol=1e-6, inner_factor=1.0),
        quick_ladder=(dict(dr=0.1, ratio=1.15, rtol=3e-3, inner_factor=2.0),
                      dict(dr=0.05, ratio=1.15, rtol=1e-3, inner_factor=2.0)),
        quick_reference=dict(dr=0.025, ratio=1.15, rtol=1e-4, inner_factor=2.0), quick_base=dict(tau_end=1.0),
        row_keys=("dr", "ratio", "rtol", "inner_factor")),
    # ready for the Eulerian second-order scheme: chosen once eulerian.defaults has a generated TABLE block
    "eulerian-polar": Family(
        key="eulerian-polar", name="Eulerian phase field, polar grid (xi = 20, tau 0-3)", table="eulerian",
        task="eulerian_point", base=dict(grid="polar", tau_end=3.0),
        # MUSCL (the default transport) at eps = dx and 2 dx, and the earlier upwind scheme beside it
        ladder=tuple(dict(dx=d, eps_factor=e) for d in (0.06, 0.04, 0.03, 0.025, 0.02) for e in (2.0, 1.0))
        + tuple(dict(dx=d, eps_factor=2.0, transport="upwind") for d in (0.04, 0.02)),
        reference=dict(tau_end=3.0, nodes=801, rtol=1e-7), reference_task="lagrangian_series",
        # quick: MUSCL only; the upwind scheme's py-pde LSODA took 5-10 s even at dx = 0.1 (2-core VM)
        quick_ladder=(dict(dx=0.1, eps_factor=1.0), dict(dx=0.1, eps_factor=2.0)),
        quick_reference=dict(tau_end=0.5, nodes=201, rtol=1e-6),
        # the numpy backend: two short runs do not repay the polar kernel's compile (`_quick.polar_backend`)
        quick_base=dict(tau_end=0.5, backend=polar_backend(True)), row_keys=("dx", "eps_factor"),
        row_names=(("dx", "dr"), ("eps_factor", "eps_cells"))),
    "eulerian-cartesian": Family(
        key="eulerian-cartesian", name="Eulerian phase field, Cartesian grid (xi = 20, tau 0-3)", table="eulerian",
        task="eulerian_point", base=dict(grid="cartesian", tau_end=3.0),
        # MUSCL (second order) and upwind as separate ladders at eps = dx; the table's row (dx = eps = 0.1,
        # MUSCL) is the finest MUSCL point. The earlier row (dx 0.08, eps 1.6 dx, upwind: 1.29e-2 in ~5e3 s,
        # twice the row's cost) is left out, as is MUSCL there (more again). The errors and the cost law
        # measured (~400 s CPU per point at dx = 0.16, ~dx^-3 beyond) are in the docstring of eulerian.defaults
        ladder=tuple(dict(dx=d, eps_factor=1.0, transport="muscl") for d in (0.16, 0.12, 0.1))
        + tuple(dict(dx=d, eps_factor=1.0, transport="upwind") for d in (0.16, 0.12)),
        reference=dict(tau_end=3.0, nodes=801, rtol=1e-7), reference_task="lagrangian_series",
        # quick: dx = 0.2 at eps = dx (eps = 1.6 dx there failed the mass guard by tau 0.5; 0.25 too)
        quick_ladder=(dict(dx=0.2, eps_factor=1.0, transport="muscl"),),
        quick_reference=dict(tau_end=0.5, nodes=401, rtol=1e-7),
        quick_base=dict(tau_end=0.5), row_keys=("dx", "eps_factor"),
        row_names=(("dx", "dr"), ("eps_factor", "eps_cells"))),
}


def _row_settings(family, settings):
    """The table-row part of a run's settings (the keys the defaults table holds)."""
    return {k: settings[k] for k in family.row_keys if k in settings}


def row_point(family) -> dict:
    """The table's row as a ladder point's settings: its row keys and, if it names one, its transport."""
    return {k: v for k, v in table_row(family).items() if k in family.row_keys or k == "transport"}


def is_row(family, settings, row):
    """True if ``settings`` are the row ``row``: every row key of the family set in both and equal, or in
    neither (a point that sets a key the row leaves to the solver's fallback is another point: model C's
    ``dz_max = 0.1`` twin of its row, where the row runs the solver's 0.25), and the same transport scheme
    (a point naming one is the row only if the row names the same one: the Cartesian family's MUSCL and
    upwind ladders at one spacing are different points). Row entries outside the family's keys (the
    Lagrangian flat row's grading) are not compared."""
    return bool(row) and settings.get("transport") == row.get("transport") and all(
        (k in settings) == (k in row) and (k not in row or float(settings[k]) == float(row[k]))
        for k in family.row_keys)


#: the former private name (tests and scripts that still use it)
_is_row = is_row


#: the wall time of every point as the choice of the defaults measured it (``benchmarks/choose_defaults.py``
#: ``--repeat``: the least of the fresh timings of a point under `RETIME_BELOW`, else its sweep's wall), kept
#: beside the family's cache so the figure draws the fronts the choice saw
WALLS_FILE = "walls.json"


def wall_key(settings):
    """The key of a point's settings in `WALLS_FILE`."""
    return json.dumps(settings, sort_keys=True)


_wall_key = wall_key


#: points under this wall (s) are re-timed by ``run_family(repeat=...)`` (`benchmarks/choose_defaults.py`)
RETIME_BELOW = 30.0


def run_family(key, cache, quick, progress, scheduler=None, extra=(), repeat=0, workers=1):
    """Run family ``key`` of `FAMILY_SPECS` (and the table's current default if not on the ladder).

    Returns the family dict of the figure: name, reference, metric, target, points (each with
    its settings, error `target_error`, wall, status, ``default`` = it is the table's row).
    Walls come from ``cache/walls.json`` where it has the point (`WALLS_FILE`).
    ``workers``: local processes for the ladder (1, the figure's: its parts run one after another;
    ``benchmarks/choose_defaults.py --workers``). ``repeat`` > 0 runs every point under
    `RETIME_BELOW` s that many more times, uncached, one after another in this process (interleaved
    rounds), and keeps the least of those walls; the walls of all points are then written to `WALLS_FILE`.
    A sweep's wall is not the solver's cost alone: the first run in a process holds the JIT
    compile (the polar kernel's ~12 s beside a 0.3 s run), a ladder run ``workers`` at a time shares
    the machine, and on a loaded machine one timing of a sub-second run is mostly load. So every
    cheap point, not only those meeting the target, is timed on the same footing; the longer points
    keep their sweep wall (the compile is then a few per cent of it).
    """
    from comparisons import studies

    fam = FAMILY_SPECS[key]
    target = studies.TARGETS[key]
    task = getattr(studies, fam.task)
    settings, ref = fam.settings(quick)
    if fam.reference_task:  # another solver's run: only the reference's own settings
        ref = dict(fam.quick_reference if quick else fam.reference)
    base = {**fam.base, **(fam.quick_base if quick else {})}
    row_in = row_point(fam)
    # the full figure runs and marks the table's row; the quick one (a smoke run of the machinery)
    # runs its ladder only: the rows are fine settings (model B's cost 3.7 s of the quick figure)
    if row_in and not quick and not any(is_row(fam, s, row_in) for s in settings):
        settings.append(dict(base, **row_in))
    for s in extra:  # e.g. the previous defaults, run beside the ladder
        s = dict(base, **s)
        if s not in settings:
            settings.append(s)
    if fam.reference_task:
        r_ref = run_sweep(getattr(studies, fam.reference_task), [ref], cache_dir=cache, workers=1, progress=False)[0]
        res = [r_ref] + run_sweep(task, settings, cache_dir=cache, workers=workers, scheduler=scheduler,
                                  progress=progress, desc=key)
    else:
        res = run_sweep(task, [ref] + settings, cache_dir=cache, workers=workers, scheduler=scheduler,
                        progress=progress, desc=key)
    r_ref = res[0]
    walls_path = Path(cache) / WALLS_FILE
    walls = json.loads(walls_path.read_text()) if walls_path.exists() else {}
    points = [dict(settings=s, error=studies.target_error(target, r, r_ref),
                   wall=float(walls.get(wall_key(s), r["wall"])), status=r["status"],
                   default=is_row(fam, s, row_in)) for s, r in zip(settings, res[1:])]
    if repeat > 0:
        cands = [p for p in points if p["wall"] < RETIME_BELOW and p["status"] == "ok"]
        fresh = {id(p): [] for p in cands}
        for _ in range(repeat):   # interleaved rounds: a burst of load hits every point alike
            for p in cands:
                fresh[id(p)].append(float(task(**p["settings"])["wall"]))
        for p in cands:           # these timings only: the sweep's and earlier walls stood on other footings
            p["wall"] = min(fresh[id(p)])
        walls.update({wall_key(p["settings"]): p["wall"] for p in points})
        walls_path.write_text(json.dumps(walls, indent=0))
    ref_txt = ", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}" for k, v in ref.items()
                        if k not in base)
    tag = ", numpy backend" if base.get("backend") == "numpy" else ""
    return dict(name=fam.name + (f" [quick{tag}]" if quick else ""), key=key, reference=f"finest run: {ref_txt}",
                metric="target measure (comparisons.studies.target_error)", target=target.bar,
                target_text=target.describe(), points=points)


def _spec_family(key):
    def run(cache, quick, progress, scheduler=None):
        return run_family(key, cache, quick, progress, scheduler)

    run.__name__ = f"_{key}_family"
    run.family = key
    return run


def _nutrient_error(r, r_ref):
    """max relative error of r_b(tau) and c(0, 0, tau > 0) (relative to max |c|); inf for a failed run.

    c(0, 0, tau = 0) is the surface value of the discontinuous start (c = 1 with a flux at the
    face), which depends on dz by construction: it is compared from the first saved tau > 0.
    """
    if r["status"] != "ok":
        return np.inf
    return max(relative_error(r["r_b"], r_ref["r_b"]), relative_error(r["c_center"][1:], r_ref["c_center"][1:]))


def _mesh_family(cache, quick, progress, scheduler=None):
    """The genuinely 3D FiPy mesh against the axisymmetric (r, z) model, model C to tau = 1."""
    from comparisons.studies import nutrient3d_point

    tau_end = 0.5 if quick else 1.0
    ref = dict(model="C", geometry="axisymmetric", dr=0.025, dz=0.0125, rtol=1e-4, tau_end=tau_end)
    if quick:
        ref.update(dr=0.1, dz=0.05, rtol=1e-3)
    spacings = [(0.2, 0.1)] if quick else [(0.2, 0.1), (0.1, 0.05), (0.07, 0.035)]
    settings = [dict(model="C", geometry=g, dr=a, dz=b, rtol=1e-3, tau_end=tau_end)
                for g in ("box", "axisymmetric") for a, b in spacings]
    res = run_sweep(nutrient3d_point, [ref] + settings, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="3D mesh vs axisymmetric")
    r_ref = res[0]
    points = []
    for s, r in zip(settings, res[1:]):
        err = _nutrient_error(r, r_ref)
        points.append(dict(settings=s, error=err, wall=r["wall"], status=r["status"], default=False,
                           marker="s" if s["geometry"] == "box" else "o"))
    return dict(name="nutrient3d: 3D Grid3D mesh (squares) vs axisymmetric (r, z) (circles), model C, "
                f"tau 0-{tau_end:g}" + (" [quick]" if quick else ""),
                reference=f"axisymmetric, dr {ref['dr']:g}, dz {ref['dz']:g}, rtol {ref['rtol']:g}",
                metric="max rel. error of r_b(tau), c(0,0,tau>0)", points=points)


def _model_choice_family(cache, quick, progress, scheduler=None):
    """Reduced 2D model A versus the full 3D thin-agar model B (same expansion, docs/model.md section 5)."""
    from comparisons.studies import model_a_point, nutrient3d_point

    span = dict(tau_end=2.0) if quick else {}  # quick: tau 0-2
    ref = dict(model="B", geometry="axisymmetric", dr=0.05 if quick else 0.025, dz=0.005, rtol=1e-3, **span)
    candidates = [dict(model="B", geometry="plane", dr=0.1, rtol=3e-3, **span),
                  dict(model="B", geometry="plane", dr=0.05, rtol=1e-3, **span)]
    if not quick:
        candidates.insert(0, dict(model="B", geometry="axisymmetric", dr=0.1, dz=0.01, rtol=3e-3))
    res = run_sweep(nutrient3d_point, [ref] + candidates, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="model choice")
    a = run_sweep(model_a_point, [dict(**span)], cache_dir=cache, workers=1, progress=False)[0]
    r_ref = res[0]
    points = [dict(settings=dict(model="A: reduced 2D (Lagrangian kinematic)"),
                   error=relative_error(a["r_b"], r_ref["r_b"]), wall=a["wall"], status="ok", default=False)]
    for s, r in zip(candidates, res[1:]):
        points.append(dict(settings=s, error=relative_error(r["r_b"], r_ref["r_b"]), wall=r["wall"],
                           status=r["status"], default=False))
    return dict(name="model choice: reduced 2D (A; depth-averaged plane) vs full 3D thin agar (B)"
                + (", tau 0-2 [quick]" if quick else ""),
                reference=f"model B, dr {ref['dr']:g}, dz {ref['dz']:g} (paper's J_0 = 0.26)",
                metric="max rel. error of r_b(tau), tau 0-5", points=points)


FAMILIES = [("lagrangian", _spec_family("lagrangian-flat")), ("lagrangian-wrinkled", _spec_family("lagrangian-wrinkled")),
            ("eulerian-polar", _spec_family("eulerian-polar")), ("nutrient3d", _spec_family("nutrient3d-C")),
            ("nutrient3d-B", _spec_family("nutrient3d-B")), ("nutrient3d-1d", _spec_family("nutrient3d-1d")),
            ("nutrient3d-plane", _spec_family("nutrient3d-plane")), ("nutrient3d-A", _spec_family("nutrient3d-A")),
            ("nutrient3d-mesh", _mesh_family), ("model-choice", _model_choice_family)]
#: families of the full figure only (see the module docstring): the Eulerian Cartesian ladder
FULL_ONLY = [("eulerian-cartesian", _spec_family("eulerian-cartesian"))]
#: the part of the figure (its cache folder) of each default-choosing family, read off the parts
PART = {fn.family: name for name, fn in FAMILIES + FULL_ONLY if hasattr(fn, "family")}


#: the families' fields kept in their Datasets' attrs (`families_data`)
_FAMILY_ATTRS = ("name", "key", "reference", "metric", "target", "target_text")
#: setting names as the axes write them
_SETTING_TEX = (("tau_end", r"$\tau_\mathrm{end}$"), ("eps_factor", r"$\epsilon/\Delta x$"),
                ("dz_max", r"$\Delta z_\mathrm{max}$"), ("dr_max", r"$\Delta r_\mathrm{max}$"),
                ("inner_factor", "inner factor"))


def _tex(text):
    """A family's name, reference or metric with the paper's symbols and the settings' names readable."""
    from comparisons import style

    for code, sym in _SETTING_TEX:
        text = text.replace(code, sym)
    return style.tex(text)


def metric_label(metric):
    """The y label of a family's panel: its error measure in words (the target measure of
    `comparisons.studies.TARGETS` is named, not its code path)."""
    if "target_error" in metric:
        return "error: the scene's target measure (relative)"
    return "error: " + _tex(metric)


def families_data(families, quick=False) -> dict:
    """The families (the dicts of `run_family` and the other parts) as `draw`'s data: ``family_{k}`` Datasets over
    ``point`` (settings as JSON, error, wall, status, default, previous, marker; the family's name, reference,
    metric and target in the attrs) and "meta"."""
    import xarray as xr

    out = {}
    for k, fam in enumerate(families):
        pts = fam["points"]
        cols = {"settings": [json.dumps(p["settings"]) for p in pts], "error": [float(p["error"]) for p in pts],
                "wall": [float(p["wall"]) for p in pts], "status": [p["status"] for p in pts],
                "default": [bool(p["default"]) for p in pts], "previous": [bool(p.get("previous", False)) for p in pts],
                "marker": [p.get("marker", "o") for p in pts]}
        ds = xr.Dataset({c: ("point", np.array(v, dtype=object if c in ("settings", "status", "marker") else None))
                         for c, v in cols.items()})
        ds.attrs.update({a: fam[a] for a in _FAMILY_ATTRS if a in fam})
        out[f"family_{k}"] = ds
    out["meta"] = xr.Dataset(attrs={"families": len(families), "quick": int(quick),
                                    "machine": f"{platform.machine()} {platform.node()}"})
    return out


def family_dicts(data) -> list:
    """`families_data`'s Datasets back as the family dicts (points with their settings as dicts)."""
    fams = []
    for k in range(int(data["meta"].attrs["families"])):
        ds = data[f"family_{k}"]
        cols = {c: ds[c].values.tolist() for c in ds.data_vars}
        pts = [dict(settings=json.loads(cols["settings"][i]), error=cols["error"][i], wall=cols["wall"][i],
                    status=cols["status"][i], default=bool(cols["default"][i]), previous=bool(cols["previous"][i]),
                    marker=cols["marker"][i]) for i in range(ds.sizes["point"])]
        fams.append(dict({a: ds.attrs[a] for a in _FAMILY_ATTRS if a in ds.attrs}, points=pts))
    return fams


def _readable_log_x(ax):
    """Wall-time tick labels that do not run into each other: decades only over more than two decades,
    else plain numbers at 1, 2, 5 (1 ... 7 within less than a decade) and no minor labels (matplotlib's
    default labels every minor tick of a short log axis in mathtext, which overlapped at 6.4 in)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    lo, hi = ax.get_xlim()
    ax.xaxis.set_minor_formatter(NullFormatter())
    decades = math.log10(hi / lo)
    if decades > 2:
        return
    subs = (1.0, 2.0, 5.0) if decades > 0.7 else (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0)
    ax.xaxis.set_major_locator(LogLocator(10, subs=subs))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))


def draw(data, fig=None):
    """One panel per family (lettered A, B, ...): error against wall time, the Pareto front, the target, the
    default (star) and the cheapest point meeting the target (ring), from `families_data`'s Datasets."""
    from comparisons import style

    families = family_dicts(data)
    quick = bool(data["meta"].attrs.get("quick"))
    n = len(families)
    fig, axes = grid_axes(n, ncol=2, width=6.4, height=4.9, fig=fig)
    for ax, fam in zip(axes, families):
        pts = [p for p in fam["points"] if np.isfinite(p["error"]) and p["error"] > 0]
        wall = np.array([p["wall"] for p in pts])
        err = np.array([p["error"] for p in pts])
        for mk in sorted({p.get("marker", "o") for p in pts}):
            sel = np.array([p.get("marker", "o") == mk for p in pts])
            ax.loglog(wall[sel], err[sel], mk, color="0.55", ms=5, label="runs" if mk == "o" else "runs (3D mesh)")
        front = pareto_front(wall, err)
        ax.loglog(wall[front], err[front], "-", color="C3", lw=1.5, label="Pareto front")
        bar = fam.get("target")
        for p in pts:
            if p.get("previous"):
                ax.loglog(p["wall"], p["error"], "X", color="0.2", ms=9, label="previous default")
        for p in pts:
            if p["default"]:
                on = " (on the front)" if any(pts[i] is p for i in front) else " (OFF the front)"
                ax.loglog(p["wall"], p["error"], "*", color="C0", ms=16, mec="k", label="default setting" + on)
        if bar is not None:
            ok = [p for p in pts if p["error"] <= bar]
            if ok:  # the cheapest run meeting the target: what benchmarks/choose_defaults.py chooses
                c = min(ok, key=lambda p: p["wall"])
                ax.loglog(c["wall"], c["error"], "o", mfc="none", mec="C2", ms=14, mew=2,
                          label="cheapest meeting the target")
            ax.axhline(bar, color="0.3", ls=":", lw=1, label=f"target {bar:g}")
        else:
            ax.axhline(1e-3, color="0.3", ls=":", lw=1, label="1e-3")
        if not quick:
            _readable_log_x(ax)
        ax.set_xlabel("solver wall time (s)")
        ax.set_ylabel(metric_label(fam["metric"]))
        ax.set_title(f"{_tex(fam['name'])}\nreference: {_tex(fam['reference'])}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=7.5)
    style.letter_panels(axes, [chr(ord("A") + k) for k in range(n)])
    machine = data["meta"].attrs["machine"].replace("_", "-")
    fig.suptitle(f"Accuracy against cost ({machine})", fontsize=10)
    return fig


def draw_families(families, fig=None, quick=False):
    """`draw` of the family dicts ``families`` (`run_family`'s; ``benchmarks/choose_defaults.py`` draws its own)."""
    return draw(families_data(families, quick), fig)


def save_figure(fig, path, quick=False):
    """Write the figure as the figure command does (the top 0.45 in held for the suptitle)."""
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    # the top 0.45 in for the suptitle (tight_layout alone laid the first titles over it)
    save(fig, path, dpi=130, quick=quick, layout={"rect": (0, 0, 1, 1 - 0.45 / fig.get_figheight())})
    plt.close(fig)


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """Every family's runs (cached in ``out_dir/cache``): `families_data`'s Datasets, and the skipped families
    (the meta Dataset's ``skipped``, JSON)."""
    cache = Path(out_dir) / "cache" / (NAME + ("-quick" if quick else ""))
    parts = FAMILIES + ([] if quick else FULL_ONLY)
    families, skipped = run_parts(parts, cache, quick=quick, progress=progress, scheduler=scheduler)
    data = families_data(families, quick)
    data["meta"].attrs["skipped"] = json.dumps(list(skipped))
    return data


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **_):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    save_figure(draw(data), out_dir / f"{NAME}.png", quick)
    families = family_dicts(data)
    skipped = json.loads(data["meta"].attrs["skipped"])
    machine = data["meta"].attrs["machine"]
    with open(out_dir / f"{NAME}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["family", "reference", "settings", "error", "wall_s", "status", "default", "machine"])
        for fam in families:
            for p in fam["points"]:
                w.writerow([fam["name"], fam["reference"], json.dumps(p["settings"]), p["error"], p["wall"],
                            p["status"], int(p["default"]), machine])
    summary = {}
    for fam in families:
        bar = fam.get("target", 1e-3)
        ok = [p for p in fam["points"] if p["error"] <= bar]
        best = min(ok, key=lambda p: p["wall"]) if ok else None
        dflt = next((p for p in fam["points"] if p["default"]), None)
        summary[fam["name"]] = dict(
            target=bar, cheapest_meeting_target=best and dict(settings=best["settings"], wall=best["wall"],
                                                              error=best["error"]),
            default=dflt and dict(settings=dflt["settings"], wall=dflt["wall"], error=dflt["error"]))
        line = f"{fam['name']}: "
        line += (f"cheapest setting meeting {bar:g}: {best['settings']} in {best['wall']:.3g} s "
                 f"(error {best['error']:.2g})") if best else f"no setting reached {bar:g}"
        if dflt:
            line += f"; default {dflt['settings']}: error {dflt['error']:.2g} in {dflt['wall']:.3g} s"
        print(line)
    for s in skipped:
        print("skipped", s)
    print(f"wrote {out_dir / (NAME + '.png')} and {NAME}.csv")
    return summary
