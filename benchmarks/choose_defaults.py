"""Choose every solver's default numerics: the cheapest point of its accuracy-cost Pareto front that meets its scene's target.

For each model family of `comparisons.studies.families.FAMILY_SPECS` (nutrient3d A, B, C,
1d, plane; Lagrangian flat and wrinkled; Eulerian polar and Cartesian once ``eulerian.defaults``
has a ``TABLE``), the script runs the family's ladder of settings and its converged reference
through the sweep cache (``OUT/cache/accuracy-cost/<part>``: the accuracy-cost figure's own
cache, so ``biofilm figure accuracy-cost --out OUT`` draws the same runs), measures
each run's error with the scene's target measure (`comparisons.studies.TARGETS`,
`comparisons.studies.target_error`), prints the Pareto front (error against solver wall
time) and the chosen point -- the cheapest run whose error meets the target, which is on
the front by construction -- beside the table's current default, and with ``--write``
writes the chosen rows into the tables the code reads. For models B and C, whose figure runs
tests/test_nutrient3d_convergence.py checks, the chosen point is the cheapest that meets the target
*and* passes that check (every cell halved, and the time tolerance / 8, change it by at most the bar:
`comparisons.agar.convergence_check`, `CONVERGENCE`); so the test, the accuracy-cost figure and the
choice measure the same thing (`comparisons.studies.target_error` at the saved times the figures draw):

* ``nutrient3d/defaults.json`` (rows B, C, 1d, plane);
* ``lagrangian/defaults.json`` (rows flat, wrinkled, kinematic = model A);
* ``eulerian/defaults.json`` (rows polar, cartesian); a chosen Eulerian point that names its transport scheme (``transport='muscl'`` or ``'upwind'``, the Cartesian
  family's ladders) writes it into the row, which ``eulerian.defaults.DEFAULTS`` reads.

Wall times are the solvers' own (``wall_time_s``) and inflated when other jobs share the
machine (the load average is printed). A sweep's wall also holds the JIT compile of the first run
in each process, and the other points' load with ``--workers`` > 1. So every point under
``RETIME_BELOW`` (30 s) is timed ``--repeat`` more times, one after another in this process, and
the least of those walls kept (written to ``walls.json`` beside the cache, which the figure reads):
all cheap points stand on one footing, whether or not they meet the target. Run it on an idle
machine: the choice between two sub-second settings turns on these walls.

The Eulerian Cartesian family is the long one: its five points took 4.1e3 s of wall two at a time on the
2-core machine (its chosen point, dx = eps = 0.1, 1.4e3 s of them; `eulerian.defaults`). Its points are
independent: ``--workers 2`` runs them two at a time (the walls then share the machine; they are over
30 s, so ``--repeat`` leaves them; the choice, the cheapest point meeting the target, was the same in
both runs made: the points differ in cost by 1.3-2x).

``--compare`` times the previous defaults (`OLD`, the single setting every model used before
the per-model tables) against the tables now, side by side in one invocation, each in a fresh
process from an empty cache: ``biofilm figure s2`` + ``s3``, and ``biofilm run nutrient3d
--model C``.

Run: ``python benchmarks/choose_defaults.py [--models nutrient3d-C,lagrangian-flat] [--out DIR]
[--write] [--quick] [--compare]`` (``--models all``: every family, ``--list``: their names).
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: the order the families run in by default (Eulerian ones only when their table exists)
ORDER = ("nutrient3d-C", "nutrient3d-B", "nutrient3d-1d", "nutrient3d-plane", "nutrient3d-A",
         "lagrangian-flat", "lagrangian-wrinkled", "eulerian-polar", "eulerian-cartesian")


#: the defaults before the per-model tables (one nutrient3d setting for every model, B's figure
#: setting in comparisons.agar; the Lagrangian 101 nodes everywhere)
OLD = {
    "nutrient3d": {"B": {"dr": 0.0125, "dz": 0.00625, "ratio": 1.08, "rtol": 5e-05, "inner_factor": 1.0},
                   "C": {"dr": 0.025, "dz": 0.015, "ratio": 1.08, "rtol": 0.00025},
                   "1d": {"dz": 0.015, "ratio": 1.08, "rtol": 0.00025},
                   "plane": {"dr": 0.025, "ratio": 1.08, "rtol": 0.00025}},
    "lagrangian": {"flat": {"nodes": 101, "grading": 300.0, "rtol": 3e-05},
                   "wrinkled": {"nodes": 101, "grading": 300.0, "rtol": 3e-05},
                   "kinematic": {"nodes": 101, "grading": 300.0, "rtol": 3e-05}},
}

_PATCH = """
import json, sys
import nutrient3d.defaults as nd, lagrangian.defaults as ld
old = json.loads(sys.argv[1])
nd.TABLE.clear(); nd.TABLE.update(old["nutrient3d"]); nd.DEFAULTS.clear(); nd.DEFAULTS.update(old["nutrient3d"]["C"])
ld.TABLE.clear(); ld.TABLE.update(old["lagrangian"])
from comparisons.cli import main
sys.exit(main(sys.argv[2:]))
"""


def _timed_process(args, old):
    """Wall time of one ``biofilm`` invocation in a fresh process, with the old tables patched in or not."""
    import subprocess
    import sys
    import time

    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    cmd = ([sys.executable, "-c", _PATCH, json.dumps(OLD)] if old else
           [sys.executable, "-m", "comparisons"]) + args
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, cwd=ROOT)
    return time.perf_counter() - t0


def compare(out, rounds=1):
    """Old against new defaults, side by side: S2 + S3 from an empty cache, and the CLI model C run."""
    import shutil

    print(f"\ncompare (each a fresh process, empty cache; load average {os.getloadavg()[0]:.2f})")
    rows = {}
    labels = [(f"{kind} {k + 1}", kind == "old") for k in range(rounds) for kind in ("old", "new")]
    for label, old in labels:
        d = out / f"compare-{label.replace(' ', '-')}"
        shutil.rmtree(d, ignore_errors=True)
        t2 = _timed_process(["figure", "s2", "--out", str(d), "--no-progress"], old)
        t3 = _timed_process(["figure", "s3", "--out", str(d), "--no-progress"], old)
        tc = _timed_process(["run", "nutrient3d", "--model", "C", "--no-progress", "--out", str(d / "c.nc")], old)
        rows[label] = (t2, t3, tc)
        print(f"   {label:<8} s2 {t2:6.1f} s + s3 {t3:6.1f} s = {t2 + t3:6.1f} s;  run nutrient3d --model C "
              f"{tc:6.1f} s  (load {os.getloadavg()[0]:.2f})")
    o = [sum(v[i] for k, v in rows.items() if k.startswith("old")) for i in range(3)]
    n = [sum(v[i] for k, v in rows.items() if k.startswith("new")) for i in range(3)]
    print(f"   speed-up (old / new, summed over the rounds): s2 + s3 {(o[0] + o[1]) / (n[0] + n[1]):.2f}x, "
          f"run --model C {o[2] / n[2]:.2f}x")
    return rows


#: families whose chosen row is not written (the table keeps its row), and why. None now: the Lagrangian
#: flat row was kept at rtol 3e-5 for a wrinkle-onset test that read a knife-edge cell (fixed in
#: tests/test_morphology.py), and the wrinkled row at the flat row while the solver had one default rtol
#: (it now takes the row of the run's physics, `lagrangian.defaults.resolve`)
PINNED = {}


#: families whose figure runs tests/test_nutrient3d_convergence.py checks (the model of
#: `comparisons.agar.convergence_check`): the chosen point must pass that check too -- its error against
#: the converged run can meet the target while its grid and time errors, of opposite sign, do not each
#: (model B's dr 0.025, rtol 1e-3: 6.1e-4 against the converged run, yet c(0, 0, 1) moved by 1.6e-5 at
#: tol / 8 and 1.5e-5 with every cell halved, against the bar 1e-5 below c = 1e-2)
CONVERGENCE = {"nutrient3d-B": "B", "nutrient3d-C": "C"}
#: the settings of a nutrient ladder point that are numerics (the rest name the model and geometry)
_NUMERICS = ("dr", "dz", "ratio", "rtol", "inner_factor", "dr_max", "dz_max")


def converged_choice(key, fam):
    """The cheapest point of ``fam`` meeting its target whose figure run also passes the convergence check
    (`comparisons.agar.convergence_check`, in order of wall time until one passes), or None; each check printed."""
    from comparisons.agar import convergence_check

    bar = fam["target"]
    pts = fam["points"]
    for i in sorted((i for i, p in enumerate(pts) if p["error"] <= bar), key=lambda i: pts[i]["wall"]):
        num = {k: v for k, v in pts[i]["settings"].items() if k in _NUMERICS}
        errors, _ = convergence_check(CONVERGENCE[key], num)
        ok = max(errors.values()) <= bar
        print(f"   convergence check of {_fmt_settings(num, _NUMERICS)}: every cell halved {errors['grid']:.2e}, "
              f"rtol / 8 {errors['step']:.2e}: {'passes' if ok else 'fails'} (bar {bar:g})")
        if ok:
            return i
    return None


#: the family chosen on a sample of scenes, not on one (`run_wrinkled_sample`): its folder under OUT/cache
SAMPLE_FAMILIES = {"lagrangian-wrinkled": "wrinkled-sample"}
#: the quick sample (a smoke run of the machinery): issue 25's two bad cases
QUICK_SAMPLE = ("xi4-sc2.08-script", "xi36-sc9-si")


def _refinement(ref):
    """The reference's own refinement: half its nodes (every element doubled), its time tolerance x 10."""
    return dict(ref, nodes=(ref["nodes"] - 1) // 2 + 1, rtol=ref["rtol"] * 10)


def run_wrinkled_sample(cache, quick, *, repeat=0, workers=1, progress=True):
    """The wrinkled family on the scene sample `comparisons.studies.WRINKLED_SAMPLE` (issue 25 item 3).

    Every setting of the family's ladder (`FAMILY_SPECS['lagrangian-wrinkled']`, and the table's row) runs
    every scene (`comparisons.studies.wrinkled_series_point`, saved every 0.01 as the figure runs, through the
    sweep cache ``cache``); its error is the worst case over the scenes of the wrinkled target
    (`comparisons.studies.target_error`) against each scene's converged run (the family's reference), its
    ``masks`` the worst `comparisons.studies.pattern_mismatch` (how far its drawn stripe and zigzag regions
    reach beyond the converged run's, or fall short of them, in r/r_b), its
    wall the mean solver wall per run. The reference's own refinement (half its nodes, rtol x 10) is
    measured the same way and printed: it bounds the reference's error. ``repeat`` > 0 re-times the
    points under `RETIME_BELOW` s per run: every scene that many more times, the least wall of each kept
    (in ``cache/walls.json``, which a later invocation with ``--repeat 0`` reads).
    Returns the family dict of `report` / `choose` (points with ``scenes``: the per-scene errors).
    """
    from comparisons import studies
    from comparisons.studies.families import (FAMILY_SPECS, RETIME_BELOW, WALLS_FILE, is_row, row_point,
                                             wall_key)
    from comparisons.sweep import run_sweep

    key = "lagrangian-wrinkled"
    fam = FAMILY_SPECS[key]
    target = studies.TARGETS[key]
    names = list(QUICK_SAMPLE) if quick else [n for n, *_ in studies.WRINKLED_SAMPLE]
    settings, ref = fam.settings(quick)
    row = row_point(fam)
    if row and not any(is_row(fam, s, row) for s in settings):
        settings.append(dict(row))
    refine = _refinement(ref)
    every = [ref, refine] + settings
    tasks = [dict(s, **studies.sample_scene(n)) for s in every for n in names]
    res = run_sweep(studies.wrinkled_series_point, tasks, cache_dir=cache, workers=workers, progress=progress,
                    desc="wrinkled scene sample")
    by = [dict(zip(names, res[i * len(names):(i + 1) * len(names)])) for i in range(len(every))]
    ref_res = studies.sample_result(by[0])

    def measure(s, runs):
        out = studies.sample_result(runs)
        per = {}
        for n, r in runs.items():
            ok = r["status"] == "ok"
            per[n] = dict(error=studies.target_error(target, r, by[0][n]) if ok else float("inf"),
                          masks=studies.pattern_mismatch(r, by[0][n])["worst"] if ok else float("inf"),
                          wall=r["wall"])
        return dict(settings=s, error=studies.target_error(target, out, ref_res), wall=out["wall"],
                    masks=max(v["masks"] for v in per.values()), status=out["status"], scenes=per,
                    default=is_row(fam, s, row))

    refinement = measure(refine, by[1])
    points = [measure(s, runs) for s, runs in zip(settings, by[2:])]
    # the re-timed walls of an earlier invocation (per setting and scene), as `run_family` keeps them
    walls_path = Path(cache) / WALLS_FILE
    walls = json.loads(walls_path.read_text()) if walls_path.exists() else {}
    for p in points:
        for n in names:
            p["scenes"][n]["wall"] = float(walls.get(wall_key(dict(p["settings"], scene=n)), p["scenes"][n]["wall"]))
        p["wall"] = sum(v["wall"] for v in p["scenes"].values()) / len(names)
    if repeat > 0:
        cands = [p for p in points if p["wall"] < RETIME_BELOW and p["status"] == "ok"]
        fresh = {id(p): {n: [] for n in names} for p in cands}
        for _ in range(repeat):   # interleaved rounds, as `run_family`
            for p in cands:
                for n in names:
                    fresh[id(p)][n].append(float(studies.wrinkled_series_point(**p["settings"],
                                                                               **studies.sample_scene(n))["wall"]))
        for p in cands:
            for n in names:
                p["scenes"][n]["wall"] = min(fresh[id(p)][n])
                walls[wall_key(dict(p["settings"], scene=n))] = p["scenes"][n]["wall"]
            p["wall"] = sum(v["wall"] for v in p["scenes"].values()) / len(names)
        walls_path.write_text(json.dumps(walls, indent=0))
    ref_txt = f"each scene's run at nodes {ref['nodes']}, rtol {ref['rtol']:g}"
    return dict(name=f"Lagrangian, wrinkled: worst case over {len(names)} scenes (xi 2-200, k 0.5-3, both closures), "
                     "tau 0-6" + (" [quick]" if quick else ""),
                key=key, reference=ref_txt, metric="target measure, worst scene (comparisons.studies.target_error)",
                target=target.bar, target_text=target.describe(), points=points, refinement=refinement,
                scene_names=names)


def sample_choice(fam):
    """The cheapest point of a sample family meeting its target whose drawn patterns also stay within
    `comparisons.studies.MASK_TOLERANCE` of the converged runs' (``masks``, the check tests/test_wrinkled_defaults.py
    makes), or None."""
    from comparisons.studies import MASK_TOLERANCE

    bar = fam["target"]
    ok = [i for i, p in enumerate(fam["points"]) if p["error"] <= bar and p["masks"] <= MASK_TOLERANCE + 1e-12]
    return min(ok, key=lambda i: fam["points"][i]["wall"]) if ok else None


def report_sample(fam, chosen):
    """Print a sample family's per-scene errors of the table's row and of the chosen point, and the refinement."""
    from comparisons.studies import MASK_TOLERANCE

    ref = fam["refinement"]
    print(f"   the reference's own refinement ({_fmt_settings(ref['settings'], ('nodes', 'rtol'))} against it): "
          f"worst error {ref['error']:.2e}, masks {ref['masks']:.3f}, over the scenes:")
    show = [("refinement", ref)] + [(("current default" if p["default"] else "") +
                                     (" CHOSEN" if i == chosen else ""), p)
                                    for i, p in enumerate(fam["points"]) if p["default"] or i == chosen]
    for label, p in show:
        print(f"   {label.strip()}: {_fmt_settings(p['settings'], ('nodes', 'rtol'))}: worst error {p['error']:.2e}, "
              f"masks {p['masks']:.3f}, {p['wall']:.2f} s per run")
        for n, v in p["scenes"].items():
            print(f"      {n:<20} error {v['error']:.2e}  masks {v['masks']:.3f}  wall {v['wall']:.2f} s")
    print("   masks: how far a drawn stripe or zigzag region reaches beyond the converged run's, or falls short "
          "(r/r_b: a region the converged run lacks scores its distance from the converged run's pattern of that kind, "
          "1 if it has none); the choice needs the error <= the bar and the masks <= "
          f"{MASK_TOLERANCE:g} (comparisons.studies.MASK_TOLERANCE)")


def available(specs):
    """The families that can choose a default now (those of `ORDER` that `specs` holds)."""
    out = []
    for key in ORDER:
        if key not in specs:
            continue
        out.append(key)
    return out


def choose(points, bar):
    """(front indices by cost, index of the chosen point or None): the cheapest point with error <= bar."""
    import numpy as np

    from comparisons.studies import pareto_front

    wall = np.array([p["wall"] for p in points], float)
    err = np.array([p["error"] for p in points], float)
    front = pareto_front(wall, err)
    ok = [i for i in range(len(points)) if np.isfinite(err[i]) and err[i] <= bar]
    chosen = min(ok, key=lambda i: wall[i]) if ok else None
    return front, chosen


def _fmt_settings(s, keys):
    keys = tuple(keys) + tuple(k for k in ("transport",) if k in s and k not in keys)  # a variant's scheme too
    return ", ".join(f"{k} {s[k]:g}" if isinstance(s[k], float) else f"{k} {s[k]}" for k in keys if k in s)


def report(fam_spec, fam, front, chosen):
    """Print one family's points (front marked), the chosen point and the current default."""
    keys = fam_spec.row_keys
    pts = fam["points"]
    print(f"\n== {fam['key']}: {fam['name']}")
    print(f"   target {fam['target_text']}; reference {fam['reference']}")
    print(f"   {'settings':<52}{'error':>10}{'wall s':>9}  ")
    for i in sorted(range(len(pts)), key=lambda i: pts[i]["wall"]):
        p = pts[i]
        tags = []
        if i in front:
            tags.append("front")
        if p["default"]:
            tags.append("current default")
        if i == chosen:
            tags.append("CHOSEN")
        ok = "meets" if p["error"] <= fam["target"] else ""
        if "masks" in p:   # a sample family: the pattern masks' check too (`sample_choice`)
            from comparisons.studies import MASK_TOLERANCE

            ok = ok if p["masks"] <= MASK_TOLERANCE + 1e-12 else ("masks" if ok else "")
        masks = f"  masks {p['masks']:.3f}" if "masks" in p else ""
        print(f"   {_fmt_settings(p['settings'], keys):<52}{p['error']:>10.2e}{p['wall']:>9.2f}  {ok:<6}"
              + " ".join(tags) + masks)
    if chosen is None:
        print("   no point meets the target: the table keeps its row")
    else:
        c = pts[chosen]
        d = next((p for p in pts if p["default"]), None)
        line = f"   chosen: {_fmt_settings(c['settings'], keys)}: error {c['error']:.2e}, {c['wall']:.2f} s"
        if d is not None:
            line += (f"; current default {_fmt_settings(d['settings'], keys)}: error {d['error']:.2e}, "
                     f"{d['wall']:.2f} s ({d['wall'] / c['wall']:.1f}x the chosen wall time)")
        print(line)


def new_row(fam_spec, current, settings):
    """The table row of the chosen settings, under the table's names (row keys from the run; a row key
    the run left to the solver is dropped; other keys of the row, e.g. the Eulerian method, kept; an
    Eulerian point's named transport scheme written into the row)."""
    names = dict(fam_spec.row_names)
    row = {names.get(k, k): v for k, v in current.items()}
    for k in fam_spec.row_keys:
        if k not in settings:
            row.pop(names.get(k, k), None)
    row.update(fam_spec.to_table(settings))
    if fam_spec.table == "eulerian" and "transport" in settings:
        # a ladder point of a named transport scheme (the Cartesian family runs MUSCL and upwind side by
        # side): the row carries it, `eulerian.defaults.DEFAULTS` reads it (a point without one ran with
        # the row's own transport, which the row keeps)
        row["transport"] = settings["transport"]
    return row


def write_json_table(path, rows):
    """Merge the chosen ``rows`` ({row: settings}) into a defaults table file (JSON: ``{"rows" | "models":
    {row: settings}}``, the key its package reads); True if the file changed."""
    data = json.loads(path.read_text())
    key = "models" if "models" in data else "rows"
    new = {**data, key: {**data[key], **rows}}
    if new == data:
        return False
    path.write_text(json.dumps(new, indent=2) + "\n")
    return True


def write_tables(rows_by_table):
    """Write the chosen rows: {'nutrient3d' | 'lagrangian' | 'eulerian': {row: settings}} into the
    package's ``defaults.json``."""
    for table, rows in rows_by_table.items():
        if not rows:
            continue
        path = ROOT / table / "defaults.json"
        changed = write_json_table(path, rows)
        print(f"{'wrote' if changed else 'unchanged'} {path.relative_to(ROOT)}: rows {', '.join(rows)}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default=None,
                    help="comma-separated families (default: every available one; 'all' the same; 'none': no family, "
                         "e.g. with --compare)")
    ap.add_argument("--out", type=Path, default=Path("results/figures"),
                    help="the figures' output folder, whose cache/accuracy-cost holds the runs (default results/figures)")
    ap.add_argument("--write", action="store_true", help="write the chosen rows into the defaults tables")
    ap.add_argument("--quick", action="store_true", help="the figure's quick ladders (a smoke run; never written)")
    ap.add_argument("--list", action="store_true", help="list the families and exit")
    ap.add_argument("--compare", action="store_true",
                    help="after the families: time the old defaults against the tables, side by side")
    ap.add_argument("--rounds", type=int, default=1, help="--compare: alternating old/new rounds (default 1)")
    ap.add_argument("--workers", type=int, default=1,
                    help="local processes for a family's ladder (default 1: one point at a time, walls undisturbed)")
    ap.add_argument("--repeat", type=int, default=2,
                    help="time every point under 30 s this many more times, one after another, and keep the "
                         "least of those walls (default 2; 0: the cached walls only)")
    args = ap.parse_args(argv)
    if args.workers < 1:
        ap.error(f"--workers: {args.workers} is not an allowed value; allowed: an integer >= 1")

    from comparisons.studies.families import FAMILY_SPECS, PART, run_family, table_row

    avail = available(FAMILY_SPECS)
    if args.list:
        for key in FAMILY_SPECS:
            print(key, "" if key in avail else "(not available: no defaults table yet)")
        return {}
    keys = avail if args.models in (None, "all") else [k.strip() for k in args.models.split(",") if k.strip()]
    if args.models == "none":
        keys = []
    for k in keys:
        if k not in FAMILY_SPECS:
            raise SystemExit(f"--models: unknown family {k!r}; one of {', '.join(FAMILY_SPECS)}")
        if k not in avail:
            raise SystemExit(f"--models: family {k!r} has no defaults table yet")
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    rows, summary, families = {}, {}, []
    for key in keys:
        spec = FAMILY_SPECS[key]
        # the accuracy-cost figure's cache folder: `biofilm figure accuracy-cost --out OUT` draws these runs
        cache = args.out / "cache" / ("accuracy-cost" + ("-quick" if args.quick else "")) / PART[key]
        if key in SAMPLE_FAMILIES:
            cache = args.out / "cache" / (SAMPLE_FAMILIES[key] + ("-quick" if args.quick else ""))
            fam = run_wrinkled_sample(cache, args.quick, repeat=args.repeat, workers=args.workers)
            front, _ = choose(fam["points"], fam["target"])
            chosen = sample_choice(fam)
        else:
            fam = run_family(key, cache, args.quick, True, repeat=args.repeat, workers=args.workers)
            front, chosen = choose(fam["points"], fam["target"])
        if chosen is not None and key in CONVERGENCE and not args.quick:
            chosen = converged_choice(key, fam)
        report(spec, fam, front, chosen)
        if key in SAMPLE_FAMILIES:
            report_sample(fam, chosen)
        families.append((fam, chosen))
        d = next((p for p in fam["points"] if p["default"]), None)
        summary[key] = dict(target=fam["target_text"], front=[fam["points"][i] for i in front],
                            chosen=None if chosen is None else fam["points"][chosen], current=d)
        if chosen is not None and key in PINNED:
            print(f"   not written (pinned): {PINNED[key]}")
        elif chosen is not None:
            rows.setdefault(spec.table, {})[spec.row] = new_row(spec, table_row(spec),
                                                                fam["points"][chosen]["settings"])
    print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
    if args.write:
        if args.quick:
            raise SystemExit("--write: not from the quick ladders")
        write_tables(rows)
    if families:
        # the accuracy-cost panels of these families, the chosen defaults (the tables after --write) starred
        from comparisons.figures.accuracy_cost import draw_families, save_figure

        drawn = []
        for fam, chosen in families:
            pinned = fam["key"] in PINNED  # the table keeps its row: that is the default drawn
            pts = [dict(p, previous=p["default"] and not pinned, default=p["default"] if pinned else (i == chosen))
                   for i, p in enumerate(fam["points"])]
            drawn.append(dict(fam, points=pts, name=fam["name"] + "\n(star: chosen default, X: previous)"))
        args.out.mkdir(parents=True, exist_ok=True)
        save_figure(draw_families(drawn), args.out / "choose-defaults.png")
        print(f"wrote {args.out / 'choose-defaults.png'}")
    args.out.mkdir(parents=True, exist_ok=True)
    if args.compare:
        summary["compare"] = compare(args.out, args.rounds)
    with open(args.out / "choose-defaults.json", "w") as fh:
        json.dump(summary, fh, indent=1, default=lambda v: None if isinstance(v, float) and math.isinf(v) else str(v))
    return summary


if __name__ == "__main__":
    main()
