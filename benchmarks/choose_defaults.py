"""Choose every solver's default numerics: the cheapest point of its accuracy-cost Pareto front that meets its scene's target.

For each model family of `comparisons.figures.accuracy_cost.FAMILY_SPECS` (nutrient3d A, B, C,
1d, plane; Lagrangian flat and wrinkled; Eulerian polar and Cartesian once ``eulerian.defaults``
has a ``TABLE``), the script runs the family's ladder of settings and its converged reference
through the sweep cache (``OUT/cache/<family>``; the accuracy-cost figure's runs), measures
each run's error with the scene's target measure (`comparisons.studies.TARGETS`,
`comparisons.studies.target_error`), prints the Pareto front (error against solver wall
time) and the chosen point -- the cheapest run whose error meets the target, which is on
the front by construction -- beside the table's current default, and with ``--write``
writes the chosen rows into the tables the code reads:

* ``nutrient3d/defaults.json`` (rows B, C, 1d, plane);
* the generated block of ``lagrangian/defaults.py`` (rows flat, wrinkled, kinematic = model A);
* the generated block of ``eulerian/defaults.py`` (rows polar, cartesian), if it has one.

Wall times are the solvers' own (``wall_time_s``) and inflated when other jobs share the
machine (the load average is printed); the choice compares runs of one invocation.

Run: ``python benchmarks/choose_defaults.py [--models nutrient3d-C,lagrangian-flat] [--out DIR]
[--write] [--quick]`` (``--models all``: every family, ``--list``: their names).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: the order the families run in by default (Eulerian ones only when their table exists)
ORDER = ("nutrient3d-C", "nutrient3d-B", "nutrient3d-1d", "nutrient3d-plane", "nutrient3d-A",
         "lagrangian-flat", "lagrangian-wrinkled", "eulerian-polar", "eulerian-cartesian")


def available(specs):
    """The families that can choose a default now (an Eulerian family needs ``eulerian.defaults.TABLE``)."""
    out = []
    for key in ORDER:
        if key not in specs:
            continue
        if specs[key].table == "eulerian":
            try:
                import eulerian.defaults as ed
            except ImportError:
                continue
            if not hasattr(ed, "TABLE"):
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
        print(f"   {_fmt_settings(p['settings'], keys):<52}{p['error']:>10.2e}{p['wall']:>9.2f}  {ok:<6}"
              + " ".join(tags))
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
    """The table row of the chosen settings (row keys from the run; other keys, e.g. the grading, kept)."""
    row = dict(current)
    for k in fam_spec.row_keys:
        if k in settings:
            row[k] = settings[k]
        elif k == "inner_factor":
            row.pop(k, None)
    return row


def _py_literal(table):
    lines = ["TABLE = {"]
    for name, row in table.items():
        items = ", ".join(f"{json.dumps(k)}: {v!r}" for k, v in row.items())
        lines.append(f"    {json.dumps(name)}: {{{items}}},")
    lines.append("}")
    return "\n".join(lines)


def write_python_table(path, table):
    """Rewrite the generated ``TABLE = {...}`` block between the markers of a defaults module."""
    text = path.read_text()
    pat = re.compile(r"(# BEGIN TABLE[^\n]*\n)(.*?)(\n# END TABLE)", re.S)
    if not pat.search(text):
        raise SystemExit(f"{path}: no '# BEGIN TABLE' ... '# END TABLE' block to write")
    new = pat.sub(lambda m: m.group(1) + _py_literal(table) + m.group(3), text)
    if new != text:
        path.write_text(new)
    return new != text


def write_tables(rows_by_table):
    """Write the chosen rows: {'nutrient3d' | 'lagrangian' | 'eulerian': {row: settings}}."""
    for table, rows in rows_by_table.items():
        if not rows:
            continue
        if table == "nutrient3d":
            path = ROOT / "nutrient3d" / "defaults.json"
            data = json.loads(path.read_text())
            data["models"].update(rows)
            path.write_text(json.dumps(data, indent=2) + "\n")
            print(f"wrote {path.relative_to(ROOT)}: rows {', '.join(rows)}")
            continue
        mod = __import__(f"{table}.defaults", fromlist=["TABLE"])
        full = {**mod.TABLE, **rows}
        path = ROOT / table / "defaults.py"
        changed = write_python_table(path, full)
        print(f"{'wrote' if changed else 'unchanged'} {path.relative_to(ROOT)}: rows {', '.join(rows)}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default=None,
                    help="comma-separated families (default: every available one; 'all' the same)")
    ap.add_argument("--out", type=Path, default=Path("results/choose-defaults"), help="folder of the run cache")
    ap.add_argument("--write", action="store_true", help="write the chosen rows into the defaults tables")
    ap.add_argument("--quick", action="store_true", help="the figure's quick ladders (a smoke run; never written)")
    ap.add_argument("--list", action="store_true", help="list the families and exit")
    args = ap.parse_args(argv)

    from comparisons.figures.accuracy_cost import FAMILY_SPECS, run_family, table_row

    avail = available(FAMILY_SPECS)
    if args.list:
        for key in FAMILY_SPECS:
            print(key, "" if key in avail else "(not available: no defaults table yet)")
        return {}
    keys = avail if args.models in (None, "all") else [k.strip() for k in args.models.split(",") if k.strip()]
    for k in keys:
        if k not in FAMILY_SPECS:
            raise SystemExit(f"--models: unknown family {k!r}; one of {', '.join(FAMILY_SPECS)}")
        if k not in avail:
            raise SystemExit(f"--models: family {k!r} has no defaults table yet")
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    rows, summary = {}, {}
    for key in keys:
        spec = FAMILY_SPECS[key]
        fam = run_family(key, args.out / "cache" / (key + ("-quick" if args.quick else "")), args.quick, True)
        front, chosen = choose(fam["points"], fam["target"])
        report(spec, fam, front, chosen)
        d = next((p for p in fam["points"] if p["default"]), None)
        summary[key] = dict(target=fam["target_text"], front=[fam["points"][i] for i in front],
                            chosen=None if chosen is None else fam["points"][chosen], current=d)
        if chosen is not None:
            rows.setdefault(spec.table, {})[spec.row] = new_row(spec, table_row(spec),
                                                                fam["points"][chosen]["settings"])
    print(f"\nload average {os.getloadavg()[0]:.2f} at the end")
    if args.write:
        if args.quick:
            raise SystemExit("--write: not from the quick ladders")
        write_tables(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "choose-defaults.json", "w") as fh:
        json.dump(summary, fh, indent=1, default=lambda v: None if isinstance(v, float) and math.isinf(v) else str(v))
    return summary


if __name__ == "__main__":
    main()
