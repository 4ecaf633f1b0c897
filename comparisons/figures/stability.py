"""Stability maps: stable / inaccurate / unstable runs over (time step, resolution) per method.

Every cell of a map is a real run with a fixed time step (no error control; the Lagrangian
Newton tolerance is then rtol = 1e-7), cached by its
parameters in ``OUT/cache/stability``, and classified by the solver's own failure detection:

* ``unstable``: the solver stopped with a ConvergenceError (Newton failure, non-finite data,
  mass drift, ...): the message is kept in the data file;
* ``inaccurate``: it finished but differs from the adaptive reference run at the same resolution
  by more than the stated tolerance;
* ``rescued``: the requested step failed (the solver's Newton or state check rejected it) and
  the run finished only because the solver cut the step (Lagrangian: by 4 per failure);
* ``stable``: finished within tolerance with the requested step.

Maps (a method whose solver is not installed is skipped and said so):

* Lagrangian, TR-BDF2 with a fixed step over (step, friction xi = 2..200) at the default nodes;
* FiPy 1D agar column (Fig. S2C, model C) with the Newton-linearised Monod flux, BDF2 with a
  fixed step over (step, surface cell size); reference: adaptive BDF2 (tol 1e-6) at the same dz;
  tolerance 1e-3 in r_b and the surface concentration;
* Eulerian phase field (polar): explicit Euler over (step, dx) at xi = 20 and over (step, xi) at
  dx = 0.08, reference LSODA at the same setting (tolerance 1e-3 in r_b); and LSODA over the
  interface width eps/dx and dx, reference the Lagrangian solver (tolerance 1 % in r_b), where the
  solver's width and mass-drift checks stop runs whose interface is not resolved;
* Lagrangian, TR-BDF2 with a fixed step at high friction (xi = 200, tau 0 -> 3); reference: the
  adaptive run (rtol 1e-7) at the same node count; tolerance 1e-3 in r_b(3) and sigma_tt(0, 3).

The floating-point warnings of the unstable cells (numpy's overflow / invalid value, scipy's "lsoda:
excess work") are caught and counted in the printed summary (`expected_warnings`); any other warning
is shown.
"""

from __future__ import annotations

import csv
import json
import warnings
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from comparisons.studies import grid_axes, lagrangian_point, relative_error, run_parts
from comparisons.sweep import run_sweep

NAME = "stability"
#: `figure all`'s cost hint (larger starts earlier): a long study figure
COST = 1
CLASSES = ("stable", "inaccurate", "rescued", "unstable")


def _classify(r, ref, keys, tol):
    if r["status"] != "ok":
        return "unstable", np.inf
    err = max(relative_error(r[k], ref[k]) for k in keys)
    if r.get("rejected", 0) > 0:
        return "rescued", err
    return ("stable" if err <= tol else "inaccurate"), err


def _cells(grid, res, ref_of, keys, tol, x, y):
    """One classified map cell per run: settings ``grid[i]``, result ``res[i]``, reference ``ref_of(settings)``."""
    cells = []
    for s, r in zip(grid, res):
        cls, err = _classify(r, ref_of(s), keys, tol)
        cells.append(dict(x=s[x], y=s[y], cls=cls, error=err, rejected=r.get("rejected", 0),
                          message=r.get("message", ""), settings=s))
    return cells


def _lagrangian_map(cache, quick, progress, scheduler=None):
    xi, tau_end, tol = 200.0, 3.0, 1e-3
    nodes = [21] if quick else [21, 41, 81, 161]
    steps = [1.0, 0.1] if quick else [3.0, 1.5, 1.0, 0.6, 0.3, 0.1, 0.03]
    refs = run_sweep(lagrangian_point, [dict(nodes=n, rtol=1e-7, friction=xi, tau_end=tau_end) for n in nodes],
                     cache_dir=cache, workers=1, scheduler=scheduler, progress=progress, desc="lagrangian refs")
    grid = [dict(nodes=n, rtol=1e-7, friction=xi, tau_end=tau_end, fixed_step=dt) for n in nodes for dt in steps]
    res = run_sweep(lagrangian_point, grid, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress, desc="lagrangian map")
    cells = _cells(grid, res, lambda s: refs[nodes.index(s["nodes"])], ("r_b", "sigma_tt0"), tol, "fixed_step", "nodes")
    return dict(name=f"Lagrangian TR-BDF2, fixed step, xi = {xi:g}", xlabel="time step dtau",
                ylabel="mesh nodes", reference="adaptive run (rtol 1e-7) at the same nodes",
                tolerance=tol, cells=cells)


def _wrinkled_map(cache, quick, progress, scheduler=None):
    """Wrinkled Lagrangian run (Fig. 4C scene, script closure), fixed step against nodes, tau 0-6."""
    from comparisons.studies import wrinkled_point

    tol = 1e-3
    nodes = [51] if quick else [51, 101, 201]
    steps = [0.3, 0.1] if quick else [1.0, 0.3, 0.1, 0.03, 0.01]
    ref_rtol = 1e-6 if quick else 1e-8
    refs = run_sweep(wrinkled_point, [dict(nodes=n, rtol=ref_rtol) for n in nodes], cache_dir=cache, workers=1,
                     scheduler=scheduler, progress=progress, desc="wrinkled refs")
    grid = [dict(nodes=n, rtol=1e-6, fixed_step=dt) for n in nodes for dt in steps]
    res = run_sweep(wrinkled_point, grid, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                    desc="wrinkled map")
    cells = _cells(grid, res, lambda s: refs[nodes.index(s["nodes"])], ("r_b", "zigzag_outer"), tol,
                   "fixed_step", "nodes")
    return dict(name="Lagrangian TR-BDF2, wrinkled (xi = 36, sigma_c = 9), fixed step", xlabel="time step dtau",
                ylabel="mesh nodes", reference=f"adaptive run (rtol {ref_rtol:g}) at the same nodes", tolerance=tol,
                cells=cells)


def _lagrangian_xi_map(cache, quick, progress, scheduler=None):
    from lagrangian import DEFAULT_NODES

    tau_end, tol = 3.0, 1e-3
    xis = [2.0, 200.0] if quick else [2.0, 6.0, 20.0, 60.0, 200.0]
    steps = [1.0, 0.1] if quick else [3.0, 1.5, 1.0, 0.6, 0.3, 0.1, 0.03]
    refs = run_sweep(lagrangian_point, [dict(nodes=DEFAULT_NODES, rtol=1e-7, friction=x, tau_end=tau_end)
                                        for x in xis], cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                     desc="lagrangian xi refs")
    grid = [dict(nodes=DEFAULT_NODES, rtol=1e-7, friction=x, tau_end=tau_end, fixed_step=dt)
            for x in xis for dt in steps]
    res = run_sweep(lagrangian_point, grid, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress, desc="lagrangian xi")
    cells = _cells(grid, res, lambda s: refs[xis.index(s["friction"])], ("r_b", "sigma_tt0"), tol, "fixed_step",
                   "friction")
    return dict(name=f"Lagrangian TR-BDF2, fixed step, {DEFAULT_NODES} nodes", xlabel="time step dtau",
                ylabel="friction xi", reference="adaptive run (rtol 1e-7) at the same xi",
                tolerance=tol, cells=cells)


def _nutrient_map(cache, quick, progress, scheduler=None):
    from comparisons.studies import column_fixed_step_point

    tol = 1e-3
    dzs = [0.08] if quick else [0.16, 0.08, 0.04, 0.02, 0.01]
    steps = [1.0, 0.03] if quick else [1.0, 0.3, 0.1, 0.03, 0.01, 0.003]
    span = dict(tau_end=1.0) if quick else {}  # quick: the start-up layer only, where the cuts happen
    refs = run_sweep(column_fixed_step_point, [dict(dz=dz, tol=1e-6, **span) for dz in dzs], cache_dir=cache,
                     workers=1, scheduler=scheduler, progress=progress, desc="nutrient refs")
    grid = [dict(dz=dz, dt=dt, max_sweeps=4, **span) for dz in dzs for dt in steps]
    res = run_sweep(column_fixed_step_point, grid, cache_dir=cache, workers=1, scheduler=scheduler,
                    progress=progress, desc="nutrient map")
    cells = _cells(grid, res, lambda s: refs[dzs.index(s["dz"])], ("r_b", "c_top"), tol, "dt", "dz")
    return dict(name="FiPy 1D column (model C), BDF2 fixed step,\nNewton-linearised Monod flux, 4 sweeps",
                xlabel="time step dtau", ylabel="surface cell dz", reference="adaptive BDF2 (tol 1e-6), same dz",
                tolerance=tol, cells=cells)


def _backend(quick):
    """The quick maps' Eulerian runs use the numpy backend (`_quick.polar_backend`; the full maps: the
    default, numba, not written into their cache keys)."""
    from comparisons.figures._quick import polar_backend

    return {"backend": polar_backend(quick)} if quick else {}


def _eulerian_refs(cache, dxs, tau_end, progress, scheduler, friction=20.0, quick=False):
    from comparisons.studies import eulerian_point

    return run_sweep(eulerian_point, [dict(dx=dx, tau_end=tau_end, friction=friction, **_backend(quick))
                                      for dx in dxs],
                     cache_dir=cache, workers=1, scheduler=scheduler, progress=progress, desc="eulerian refs")


def _eulerian_explicit_map(cache, quick, progress, scheduler=None):
    """Explicit Euler over (dt, dx) at xi = 20 to tau = 1; reference: LSODA at the same dx."""
    from comparisons.studies import eulerian_point

    tau_end, tol = (0.5 if quick else 1.0), 1e-3
    dxs = [0.1] if quick else [0.1, 0.08, 0.04]
    steps = [2e-3, 1e-3] if quick else [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6e-5]
    refs = _eulerian_refs(cache, dxs, tau_end, progress, scheduler, quick=quick)
    grid = [dict(dx=dx, tau_end=tau_end, method="explicit", dt=dt, **_backend(quick)) for dx in dxs for dt in steps]
    res = run_sweep(eulerian_point, grid, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                    desc="eulerian explicit")
    cells = _cells(grid, res, lambda s: refs[dxs.index(s["dx"])], ("r_b",), tol, "dt", "dx")
    return dict(name=f"Eulerian polar, explicit Euler, xi = 20, tau 0-{tau_end:g}", xlabel="time step dtau",
                ylabel="grid spacing dx (eps = 2 dx)", reference="LSODA at the same dx", tolerance=tol, cells=cells)


def _eulerian_xi_map(cache, quick, progress, scheduler=None):
    """Explicit Euler over (dt, xi) at dx = 0.08; the stable step grows with xi (SI: stiffness)."""
    from comparisons.studies import eulerian_point

    tau_end, tol, dx = (0.5 if quick else 1.0), 1e-3, (0.1 if quick else 0.08)
    xis = [4.0, 20.0] if quick else [4.0, 20.0, 100.0]
    steps = [2e-3] if quick else [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4]
    refs = run_sweep(eulerian_point, [dict(dx=dx, tau_end=tau_end, friction=x, **_backend(quick)) for x in xis],
                     cache_dir=cache, workers=1, scheduler=scheduler, progress=progress, desc="eulerian xi refs")
    grid = [dict(dx=dx, tau_end=tau_end, friction=x, method="explicit", dt=dt, **_backend(quick)) for x in xis
            for dt in steps]
    res = run_sweep(eulerian_point, grid, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                    desc="eulerian explicit xi")
    cells = _cells(grid, res, lambda s: refs[xis.index(s["friction"])], ("r_b",), tol, "dt", "friction")
    return dict(name=f"Eulerian polar, explicit Euler, dx = {dx:g}, tau 0-{tau_end:g}", xlabel="time step dtau",
                ylabel="friction xi", reference="LSODA at the same xi", tolerance=tol, cells=cells)


def _eulerian_eps_map(cache, quick, progress, scheduler=None):
    """LSODA over (eps/dx, dx) at xi = 20 to tau = 1; reference: the Lagrangian solver (1 % in r_b)."""
    from comparisons.studies import eulerian_point, lagrangian_series

    tau_end, tol = (0.5 if quick else 1.0), 1e-2
    ref = run_sweep(lagrangian_series, [dict(tau_end=tau_end, nodes=401)], cache_dir=cache, workers=1,
                    progress=False)[0]
    dxs = [0.1] if quick else [0.1, 0.08, 0.04]
    factors = [0.25, 2.0] if quick else [0.2, 0.3, 0.4, 0.6, 1.0, 2.0, 3.0]
    grid = [dict(dx=dx, tau_end=tau_end, eps_factor=f, **_backend(quick)) for dx in dxs for f in factors]
    res = run_sweep(eulerian_point, grid, cache_dir=cache, workers=1, scheduler=scheduler, progress=progress,
                    desc="eulerian eps")
    cells = _cells(grid, res, lambda s: ref, ("r_b",), tol, "eps_factor", "dx")
    return dict(name=f"Eulerian polar, LSODA, interface width, xi = 20, tau 0-{tau_end:g}", xlabel="eps / dx",
                ylabel="grid spacing dx", reference="the Lagrangian solver (401 nodes)", tolerance=tol, cells=cells)


MAPS = [("lagrangian", _lagrangian_map), ("lagrangian-wrinkled", _wrinkled_map), ("lagrangian-xi", _lagrangian_xi_map), ("nutrient", _nutrient_map),
        ("eulerian-explicit", _eulerian_explicit_map), ("eulerian-xi", _eulerian_xi_map),
        ("eulerian-eps", _eulerian_eps_map)]


def _tex(text):
    """A map's name or axis label with the paper's symbols (``dtau`` -> Delta tau, ``eps`` -> epsilon, ...)."""
    from comparisons import style

    import re

    for code, sym in (("dtau", r"$\Delta\tau$"), ("eps", r"$\epsilon$"), ("dx", r"$\Delta x$"), ("dz", r"$\Delta z$")):
        text = re.sub(rf"\b{code}\b", lambda _: sym, text)
    return style.tex(text)


#: the cells' colours by class
COLOURS = {"stable": "#4daf4a", "inaccurate": "#ffbf00", "rescued": "#984ea3", "unstable": "#e41a1c"}
#: the cells' fields in `compute`'s map Datasets
_CELL_FIELDS = ("x", "y", "cls", "error", "rejected", "settings", "message")


def _map_dataset(m):
    """One map (its cells) as a Dataset over ``cell``; the map's name, labels, reference and tolerance in its attrs."""
    import xarray as xr

    cells = m["cells"]
    data = {"x": [c["x"] for c in cells], "y": [c["y"] for c in cells], "cls": [c["cls"] for c in cells],
            "error": [c["error"] for c in cells], "rejected": [c.get("rejected", 0) for c in cells],
            "settings": [json.dumps(c["settings"]) for c in cells], "message": [c["message"] for c in cells]}
    return xr.Dataset({k: ("cell", np.asarray(v)) for k, v in data.items()},
                      attrs={k: m[k] for k in ("name", "xlabel", "ylabel", "reference", "tolerance")})


def _cell_dicts(ds):
    """A map Dataset's cells as dicts (Python numbers and strings, as the runs gave them)."""
    cols = {k: ds[k].values.tolist() for k in _CELL_FIELDS}
    return [dict(zip(_CELL_FIELDS, row)) for row in zip(*(cols[k] for k in _CELL_FIELDS))]


def compute(out_dir, *, quick: bool = False, progress: bool = True, scheduler=None, **opts) -> dict:
    """Every map's runs (cached in ``out_dir/cache``), the expected warnings caught and counted.

    Returns one Dataset per map (``map_{k}``, k = 0, 1, ... in `MAPS` order; cells over ``cell``) and "meta"
    (the skipped parts and the caught warnings' counts, JSON).
    """
    import xarray as xr

    cache = Path(out_dir) / "cache" / (NAME + ("-quick" if quick else ""))
    with expected_warnings() as caught:
        maps, skipped = run_parts(MAPS, cache, quick=quick, progress=progress, scheduler=scheduler)
    out = {f"map_{k}": _map_dataset(m) for k, m in enumerate(maps)}
    out["meta"] = xr.Dataset(attrs={"skipped": json.dumps(list(skipped)), "caught": json.dumps(caught.most_common()),
                                    "maps": len(maps), "quick": int(quick)})
    return out


def _maps(data):
    return [data[f"map_{k}"] for k in range(int(data["meta"].attrs["maps"]))]


def draw(data, fig=None):
    """One panel per map: the class of every (x, y) cell, its error against the reference and the steps cut."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from comparisons import style

    maps = _maps(data)
    n = len(maps)
    fig, axes = grid_axes(n, ncol=3, width=5.6, height=4.8, fig=fig)
    for ax, ds in zip(axes, maps):
        m = ds.attrs
        cells = _cell_dicts(ds)
        xs = sorted({c["x"] for c in cells})
        ys = sorted({c["y"] for c in cells})
        Z = np.full((len(ys), len(xs)), np.nan)
        for c in cells:
            Z[ys.index(c["y"]), xs.index(c["x"])] = CLASSES.index(c["cls"])
        ax.imshow(Z, origin="lower", cmap=ListedColormap([COLOURS[k] for k in CLASSES]), vmin=-0.5,
                  vmax=len(CLASSES) - 0.5, aspect="auto")
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], rotation=45)
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
        for c in cells:
            if np.isfinite(c["error"]):
                label = f"{c['error']:.0e}" + (f"\n{c['rejected']} cut" if c.get("rejected") else "")
                ax.text(xs.index(c["x"]), ys.index(c["y"]), label, ha="center", va="center", fontsize=6.5)
        ax.set_xlabel(_tex(m["xlabel"]))
        ax.set_ylabel(_tex(m["ylabel"]))
        ax.set_title(f"{_tex(m['name'])}\nref: {_tex(m['reference'])}; tol {m['tolerance']:g}\n"
                     "cell: error vs ref, steps the solver had to cut", fontsize=8)
    style.letter_panels(axes, "ABCDEFGHIJKL")
    fig.legend(handles=[Patch(color=COLOURS[k], label=k) for k in CLASSES], loc="lower center", ncol=len(CLASSES))
    return fig


def _expected(w) -> bool:
    """A warning the maps expect from their deliberately unstable cells: numpy's floating-point
    RuntimeWarnings (overflow, invalid value, divide by zero) and scipy's integrator complaints."""
    if issubclass(w.category, RuntimeWarning) and any(
            t in str(w.message) for t in ("overflow", "invalid value", "divide by zero", "underflow")):
        return True
    return issubclass(w.category, UserWarning) and str(w.message).startswith(("lsoda:", "vode:", "dopri5:"))


@contextmanager
def expected_warnings():
    """Catch the warnings the unstable cells are expected to raise and count them (yields a Counter of
    message kinds); every other warning is shown as usual, once the block ends."""
    counts = Counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield counts
    for w in caught:
        if _expected(w):
            counts[str(w.message).split(" encountered")[0].split(" (")[0]] += 1
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def make(out_dir: Path, *, quick: bool = False, progress: bool = True, scheduler=None, **_):
    import matplotlib.pyplot as plt

    from comparisons.figures._quick import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = compute(out_dir, quick=quick, progress=progress, scheduler=scheduler)
    fig = draw(data)
    # quick: the gaps hold the four-line titles and the rotated tick labels
    save(fig, out_dir / f"{NAME}.png", dpi=130, quick=quick, layout=dict(rect=(0, 0.05, 1, 1)),
         margins=dict(top=0.9, hspace=1.8, wspace=1.1))
    plt.close(fig)
    maps = [dict(ds.attrs, cells=_cell_dicts(ds)) for ds in _maps(data)]
    skipped = json.loads(data["meta"].attrs["skipped"])
    caught = Counter(dict(json.loads(data["meta"].attrs["caught"])))
    with open(out_dir / f"{NAME}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["map", "x", "y", "class", "error", "steps_cut", "settings", "message"])
        for m in maps:
            for c in m["cells"]:
                w.writerow([m["name"].replace("\n", " "), c["x"], c["y"], c["cls"], c["error"], c.get("rejected", 0),
                            c["settings"], c["message"]])
    summary = {}
    for m in maps:
        counts = {k: sum(c["cls"] == k for c in m["cells"]) for k in CLASSES}
        summary[m["name"]] = counts
        print(f"{m['name']}: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    for s in skipped:
        print("skipped", s)
    if caught:
        print(f"{sum(caught.values())} floating-point and integrator warnings from the runs, expected of the "
              "unstable cells, caught (not shown): " + ", ".join(f"{k} {v}" for k, v in caught.most_common()))
    print(f"wrote {out_dir / (NAME + '.png')} and {NAME}.csv")
    return summary
