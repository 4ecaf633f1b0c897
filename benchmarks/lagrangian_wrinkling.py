"""Wrinkled Lagrangian runs of main Fig. 4C/4D with both closures: key numbers, cost and convergence.

For each scene (Fig. 4C: xi = 36, sigma_c = 9; Fig. 4D: xi = 4, sigma_c = 2.08; other
parameters default; tau 0 -> 6) and each closure ('script', 'si'):

* r_b at tau = 3, 4.5, 6 (30, 45, 60 h), at the solver's defaults (its ``wrinkled`` row);
* onset: the first time the flat run's |sigma_tt| reaches sigma_c (linear interpolation
  between saves every 0.01; the wrinkled run is bitwise the flat run until then), where
  (R0 and r/r_b of the first wrinkled nodes of the wrinkled run, saves every 0.01);
* the outer radii of the wrinkled (stripe) and zigzag regions at tau = 6
  (`comparisons.analysis.pattern_extent`);
* solver wall time (in process, after a warm-up, best of --repeat) at the defaults;
* the previous-step regime variant ('script' only): r_b(6) and the boundaries, and their
  difference to the current-state default;
* observed orders: in space (nodes 101/201/401/801 at rtol 1e-8; successive differences)
  and in the time tolerance (rtol 1e-3 ... 1e-7 at 101 nodes, against rtol 1e-9), of r_b(6)
  and the two boundaries.

Run: ``python benchmarks/lagrangian_wrinkling.py [--repeat 3] [--quick] [--out results/benchmarks]``
(writes ``OUT/lagrangian_wrinkling.json`` and prints a table).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

SCENES = {"4C": dict(friction=36.0, critical_stress=9.0), "4D": dict(friction=4.0, critical_stress=2.08)}
TIMES = (3.0, 4.5, 6.0)
SPACE = (101, 201, 401, 801)
RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
RTOL_REF = 1e-9


def _metrics(ds):
    from comparisons.analysis import pattern_extent

    ext = pattern_extent(ds)
    tau = ds.tau.values
    out = {f"r_b({t:g})": float(np.interp(t, tau, ds.r_b.values)) for t in TIMES}
    out["wrinkled_outer(6)"] = float(ext["wrinkled_outer"][-1])
    out["zigzag_outer(6)"] = float(ext["zigzag_outer"][-1])
    return out


def _run(p, **kw):
    from lagrangian import solve

    kw.setdefault("tau_end", 6.0)
    kw.setdefault("save_every", 1.5)
    return solve(p, **kw)


def _onset(p_flat, p):
    from comparisons.analysis import wrinkle_onset

    from lagrangian.defaults import TABLE

    # the flat run at the wrinkled run's numerics (its physics' row), so that both are the same run until the onset
    flat = _run(p_flat, save_every=0.01, rtol=TABLE["wrinkled"]["rtol"])
    s = (-flat.sigma_tt.values).max(axis=1)
    k = int(np.argmax(s >= p.critical_stress))
    t_on = float(np.interp(p.critical_stress, s[k - 1:k + 1], flat.tau.values[k - 1:k + 1]))
    j = int(np.argmax(-flat.sigma_tt.values[k]))
    on = wrinkle_onset(_run(p, save_every=0.01))
    return dict(tau_flat=t_on, R0_flat=float(flat.R0.values[j]), tau=on["tau"], R0=on["R0"],
                r_over_rb=on["r_over_rb"])


def _orders(values, keys):
    """Observed orders log2(d_k/d_{k+1}) of successive differences (refinement ratio 2)."""
    out = {}
    for key in keys:
        q = np.array([v[key] for v in values])
        d = np.abs(np.diff(q))
        out[key] = dict(values=q.tolist(), orders=np.log2(d[:-1] / d[1:]).tolist())
    return out


def _rtol_slopes(values, ref, keys):
    out = {}
    for key in keys:
        err = np.array([abs(v[key] - ref[key]) for v in values])
        slope = np.polyfit(np.log(RTOLS), np.log(np.maximum(err, 1e-300)), 1)[0]
        out[key] = dict(errors=err.tolist(), slope=float(slope))
    return out


def main(argv=None):
    from chemomech import ModelParameters

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="results/benchmarks")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="no convergence ladders")
    args = ap.parse_args(argv)
    keys = ("r_b(6)", "wrinkled_outer(6)", "zigzag_outer(6)")
    report = {}
    for scene, kw in SCENES.items():
        p_flat = ModelParameters(friction=kw["friction"])
        flat = _run(p_flat, save_every=0.1)
        report[f"{scene}/flat"] = dict(r_b={f"{t:g}": float(np.interp(t, flat.tau.values, flat.r_b.values))
                                            for t in TIMES})
        for closure in ("script", "si"):
            p = ModelParameters(closure=closure, **kw)
            _run(p, tau_end=0.5)  # warm-up
            runs = [_run(p, save_every=0.1) for _ in range(args.repeat)]
            row = dict(_metrics(runs[0]), wall_time=min(r.attrs["wall_time_s"] for r in runs),
                       steps=int(runs[0].attrs["stats_steps"]), onset=_onset(p_flat, p))
            if closure == "script":
                lag = [_run(p, save_every=0.1, wrinkle_regime="previous") for _ in range(args.repeat)]
                m = _metrics(lag[0])
                row["previous_regime"] = dict(m, wall_time=min(r.attrs["wall_time_s"] for r in lag),
                                              diff={k: m[k] - row[k] for k in keys})
            if not args.quick:
                row["space"] = _orders([_metrics(_run(p, nodes=n, rtol=1e-8)) for n in SPACE], keys)
                ref = _metrics(_run(p, rtol=RTOL_REF))
                row["time"] = _rtol_slopes([_metrics(_run(p, rtol=t)) for t in RTOLS], ref, keys)
            report[f"{scene}/{closure}"] = row
            print(scene, closure, json.dumps(row, indent=1), flush=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "lagrangian_wrinkling.json").write_text(json.dumps(report, indent=1))
    return report


if __name__ == "__main__":
    main()
