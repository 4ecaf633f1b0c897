"""The study families: the solver families whose accuracy against cost the figures draw and whose defaults
``benchmarks/choose_defaults.py`` chooses, with the runs that make them.

Not a figure: the accuracy-cost figure (`comparisons.figures.accuracy_cost`) draws these families, the
script chooses the defaults on their fronts, the tests check them. `FAMILY_SPECS` holds the default-choosing
families (`Family`: ladder, reference, the row of the defaults table), `run_family` runs one (cached) and
returns its points; `FAMILIES` (and `FULL_ONLY`, the full figure's Cartesian ladder) are the figure's parts
in order, `PART` names each default-choosing family's part (its cache folder). The wrinkle scenes of main
Fig. 4C-D that fig4, s11 and s12 draw are run by `wrinkle_scene_runs`.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from comparisons.studies import relative_error
from comparisons.sweep import run_sweep

__all__ = ["CLOSURES", "CLOSURE_TEXT", "FAMILIES", "FAMILY_SPECS", "FIGURE_CACHE", "FULL_ONLY", "Family", "PART", "RETIME_BELOW",
           "WALLS_FILE", "is_row", "row_point", "run_family", "scene_label", "table_row", "wall_key",
           "wrinkle_scene_runs"]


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
        quick_base=dict(tau_end=0.5, backend="numpy"), row_keys=("dx", "eps_factor"),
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



# ------------------------------------------------------------------ the wrinkle scenes (fig4, s11, s12)

CLOSURES = ("script", "si")
#: the cache folder of the Fig. 4C-D panels' runs (fig4, switch)
FIGURE_CACHE = "wrinkle-figures"
CLOSURE_TEXT = {"script": "closure: authors' script", "si": "closure: SI-derived"}


def scene_label(scene):
    """Title of one of `comparisons.wrinkles.SCENES` (the first fig4's scenes, drawn by s11 and s12)."""
    from comparisons.wrinkles import SCENES

    xi, sc = SCENES[scene]["friction"], SCENES[scene]["critical_stress"]
    if scene == "4D":
        return f"xi = {xi:g}, sigma_c = 9 (4/36)^(2/3) = {sc:.2f} (centre-first)"
    return f"xi = {xi:g}, sigma_c = {sc:g} (the authors' script defaults: high friction)"


def wrinkle_scene_runs(out_dir, *, quick=False, progress=False, scheduler=None):
    """{scene: {'flat'|'script'|'si': Dataset}} of `comparisons.wrinkles.SCENES` (s11, s12), cached in
    ``out_dir/cache/wrinkle-scenes``."""
    from comparisons.wrinkles import SCENES, scene_runs

    todo = []
    for scene, kw in SCENES.items():
        xi, sc = kw["friction"], kw["critical_stress"]
        todo += [(scene, "flat", (xi, math.inf, "script"))] + [(scene, c, (xi, sc, c)) for c in CLOSURES]
    got = scene_runs(Path(out_dir) / "cache" / "wrinkle-scenes", [t[2] for t in todo], quick=quick,
                     progress=progress, scheduler=scheduler)
    out = {}
    for (scene, kind, _), ds in zip(todo, got):
        out.setdefault(scene, {})[kind] = ds
    return out
