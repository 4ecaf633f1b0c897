"""Where and when the first wrinkles appear: friction decides rim-first or centre-first (main Fig. 4).

What it shows
-------------
The paper's title claim: surface friction determines the morphology. A growing biofilm is
compressed in the hoop direction; it wrinkles (docs/model.md section 9) where the flat film's
hoop pre-stress |s0_tt| first reaches the critical stress sigma_c. With low friction the
edge is the most compressed and the first wrinkles are radial stripes near the rim; with high
friction the centre is, and the first wrinkles are at the centre, where the film is isotropic
and so zigzag at once. Two scenes, each a flat run and a run with wrinkling
(``ModelParameters(critical_stress=...)``, the authors' script closure):

* soft agar (0.4 %): xi = 20 x 0.159 = 3.19 (the friction ratio of 0.4 to 0.7 % agar from the
  leading-angle data, `comparisons.switch.agar_frictions`); sigma_c chosen from the flat run so
  that the first wrinkles come at the 0.4 % kymograph's onset, 32.5 h
  (`comparisons.switch.data_onsets`), as the paper's Fig. 4 caption chooses it;
* the authors' published script's scene, high friction: xi = 36, sigma_c = 9 kPa.

For each the script prints the onset read from the wrinkled run itself
(`comparisons.wrinkles.run_onset`: time in h, place as r/r_b and in mm, stripes or zigzag), the
onset the flat run predicts (`comparisons.wrinkles.onsets`: the two must agree, because a run with
wrinkling is the flat run until its first wrinkle), and the wrinkled region at the end. Why this
scene: it is the physics the paper is about, and the two runs check each other.

Run
---
    python examples/05_wrinkling_and_morphology.py           # 0-60 h, the solver's wrinkled row (201 nodes)
    python examples/05_wrinkling_and_morphology.py --quick   # 0-40 h, 41 nodes, rtol 1e-4, seconds

``--out DIR`` (default ``./examples-output/05_wrinkling_and_morphology``) receives the two wrinkled
runs (``soft.nc``, ``script.nc``).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

NAME = "05_wrinkling_and_morphology"


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="0-40 h at 41 nodes, rtol 1e-4, saved every 30 min")
    ap.add_argument("--out", type=Path, default=Path("examples-output") / NAME, help="folder for the runs")
    return ap.parse_args(argv)


def numerics(quick):
    """Nodes, tolerance, save interval and end time; the flat and wrinkled runs share them."""
    from lagrangian.defaults import TABLE

    if quick:
        return dict(nodes=41, rtol=1e-4, save_every=0.05, tau_end=4.0)
    row = TABLE["wrinkled"]  # what lagrangian.solve takes for a run with wrinkling
    return dict(nodes=row["nodes"], rtol=row["rtol"], save_every=0.01, tau_end=6.0)


def sigma_c_for_onset(flat, tau_on):
    """The critical stress at which the flat run ``flat`` first wrinkles at ``tau_on``.

    The running maximum over time of max_R |s0_tt| (the flat pre-stress), interpolated at ``tau_on``.
    """
    import numpy as np

    from comparisons.studies import onset_series

    s = onset_series(flat)
    return float(np.interp(tau_on, s["tau"], np.maximum.accumulate(s["hoop_max"])))


def scene(friction, critical_stress, num):
    """Flat and wrinkled Lagrangian runs at ``friction``; ``critical_stress`` None: chosen for the 0.4 % onset."""
    import lagrangian
    from chemomech import ModelParameters
    from comparisons.switch import data_onsets

    kw = dict(tau_end=num["tau_end"], save_every=num["save_every"], nodes=num["nodes"], rtol=num["rtol"])
    flat = lagrangian.solve(ModelParameters(friction=friction), **kw)
    if critical_stress is None:
        critical_stress = sigma_c_for_onset(flat, data_onsets()["0.4"]["tau"])
    wrinkled = lagrangian.solve(ModelParameters(friction=friction, critical_stress=critical_stress, closure="script"),
                                **kw)
    return flat, wrinkled, critical_stress


def main(argv=None):
    """Run both scenes; print and return where and when each first wrinkles."""
    import numpy as np

    from chemomech import Scales
    from chemomech.results import write_atomic
    from comparisons.studies import onset_series
    from comparisons.switch import agar_frictions, data_onsets
    from comparisons.wrinkles import REFERENCE, onsets, pattern_bounds, place_name, run_onset

    args = parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sc = Scales()
    num = numerics(args.quick)
    data = data_onsets()["0.4"]
    xi_soft = agar_frictions()["paper"]["soft"]
    print(f"Lagrangian runs to {sc.to_h(num['tau_end']):g} h: {num['nodes']} nodes, rtol {num['rtol']:g}, "
          f"saved every {sc.to_h(num['save_every']) * 60:g} min; the authors' script closure")
    found = {}
    for key, friction, sigma_c, how in (
            ("soft", xi_soft, None, f"soft agar (0.4 %), sigma_c for the data's onset at {data['t_h']:g} h"),
            ("script", REFERENCE[0], REFERENCE[1], "the authors' script scene (high friction)")):
        flat, ds, sigma_c = scene(friction, sigma_c, num)
        write_atomic(ds, out / f"{key}.nc")
        on = run_onset(ds)
        pred = onsets(onset_series(flat), [sigma_c])
        print(f"{how}: xi = {friction:.3g}, sigma_c = {sigma_c:.3g} kPa")
        if on is None:
            print("  no wrinkles by the end of the run")
            found[key] = dict(friction=friction, sigma_c=sigma_c, onset=None)
            continue
        k = on["index"]
        r_b = float(ds.r_b.values[k])
        print(f"  first wrinkles at {sc.to_h(on['tau']):.1f} h, r/r_b = {on['r_over_rb']:.2f} "
              f"({sc.to_mm(on['r_over_rb'] * r_b):.2f} mm of r_b = {sc.to_mm(r_b):.2f} mm): "
              f"{place_name(on['r_over_rb'])}, {'zigzag' if on['zigzag'] else 'stripes'}")
        print(f"  the flat run predicts {sc.to_h(pred['tau'][0]):.1f} h at r/r_b = {pred['r_over_rb'][0]:.2f}, "
              f"{'zigzag' if pred['zigzag'][0] else 'stripes'}")
        b = pattern_bounds(ds)
        inner, outer = b["wrinkled_inner"][-1], b["wrinkled_outer"][-1]
        end = (f"wrinkled from r = {sc.to_mm(inner):.2f} to {sc.to_mm(outer):.2f} mm" if math.isfinite(outer)
               else "no wrinkled region")
        zz = b["zigzag_outer"][-1]
        print(f"  at {sc.to_h(ds.tau.values[-1]):g} h (r_b = {sc.to_mm(ds.r_b.values[-1]):.2f} mm): {end}"
              + (f", zigzag out to {sc.to_mm(zz):.2f} mm" if math.isfinite(zz) else ""))
        found[key] = dict(friction=friction, sigma_c=sigma_c, onset=on, predicted_tau=float(pred["tau"][0]),
                          predicted_r_over_rb=float(pred["r_over_rb"][0]), save_every=num["save_every"],
                          max_amplitude=float(np.max(ds.amplitude.values)))
    print(f"wrote {out / 'soft.nc'} and {out / 'script.nc'}")
    found["data_onset_tau"] = data["tau"]
    return found


if __name__ == "__main__":
    main()
