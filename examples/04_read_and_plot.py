"""Write a result file with a solver, open it with xarray, and plot it with units.

What it shows
-------------
Every solver returns one self-describing schema (docs/model.md section 8): an
``xarray.Dataset`` with the time coordinate ``tau``, the radius ``r_b(tau)``, the fields on
(``tau``, ``R0``) for the Lagrangian solver, each variable's ``long_name`` and ``units``, and the
scales (``scale_length_mm``, ``scale_time_h``, ...) and every parameter in ``attrs``.
`chemomech.results.write_atomic` writes it to netCDF (what ``biofilm run lagrangian --out
FILE.nc`` does). The script runs the default scene (xi = 20) to 50 h, writes
``lagrangian.nc``, opens it again with ``xarray.open_dataset`` (no project code needed to read
it), converts to mm, h and um/min with the scales stored in the file, and draws

* (left) r_b(t) in mm against t in h,
* (middle) the nutrient c(r) / c_0 at 10, 20, ..., 50 h against r in mm,
* (right) the radial velocity v(r) in um/min at the same times,

into ``read_and_plot.png``.

Run
---
    python examples/04_read_and_plot.py             # 0-50 h, saved every 1 h
    python examples/04_read_and_plot.py --quick     # 0-20 h at 51 nodes, seconds

``--out DIR`` (default ``./examples-output/04_read_and_plot``) receives ``lagrangian.nc`` and
``read_and_plot.png``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

NAME = "04_read_and_plot"


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="0-20 h at 51 nodes")
    ap.add_argument("--out", type=Path, default=Path("examples-output") / NAME, help="folder for the file and the PNG")
    return ap.parse_args(argv)


def write_result(path, *, quick):
    """Run the Lagrangian solver on the default scene and write its result to netCDF at ``path``."""
    import lagrangian
    from chemomech import ModelParameters
    from chemomech.results import write_atomic

    numerics = dict(nodes=51) if quick else {}
    ds = lagrangian.solve(ModelParameters(friction=20.0), tau_end=2.0 if quick else 5.0, save_every=0.1, **numerics)
    return write_atomic(ds, path)


def plot(ds, png):
    """Draw r_b(t), c(r) and v(r) of the Lagrangian Dataset ``ds`` (as read from the file) into ``png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    mm, h = ds.attrs["scale_length_mm"], ds.attrs["scale_time_h"]   # R_b0 in mm, tau_0 in h
    um_per_min = mm * 1000.0 / (h * 60.0)                            # R_b0 / tau_0 in um/min
    t_h = ds.tau.values * h
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    ax[0].plot(t_h, ds.r_b.values * mm, "k-")
    ax[0].set(xlabel="t (h)", ylabel="biofilm radius r_b (mm)", title=f"r_b(t), xi = {ds.attrs['friction']:g}")
    hours = np.arange(10.0, t_h[-1] + 1e-9, 10.0 if t_h[-1] > 25 else 5.0)
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(hours)))
    for t, col in zip(hours, colours):
        d = ds.sel(tau=t / h, method="nearest")
        ax[1].plot(d.r.values * mm, d.c.values, color=col, label=f"{t:g} h")
        ax[2].plot(d.r.values * mm, d.v.values * um_per_min, color=col)
    ax[1].set(xlabel="r (mm)", ylabel="nutrient c / c_0", title="nutrient in the biofilm", ylim=(0, 1.05))
    ax[2].set(xlabel="r (mm)", ylabel="radial velocity v (um/min)", title="velocity profile")
    ax[1].legend(fontsize=8)
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def main(argv=None):
    """Write, read back, plot; print what the file holds and where the PNG is; return the numbers."""
    import xarray as xr

    args = parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    nc = write_result(out / "lagrangian.nc", quick=args.quick)
    with xr.open_dataset(nc) as ds:
        ds.load()
    mm, h = ds.attrs["scale_length_mm"], ds.attrs["scale_time_h"]
    print(f"{nc}: solver {ds.attrs['solver']}, dims {dict(ds.sizes)}, variables {', '.join(ds.data_vars)}")
    print(f"  r_b: {ds.r_b.attrs['long_name']} [{ds.r_b.attrs['units']}]")
    for t in ds.tau.values[:: max(1, (ds.tau.size - 1) // 5)]:
        d = ds.sel(tau=t)
        print(f"  t = {t * h:5.1f} h: r_b = {float(d.r_b) * mm:6.3f} mm, centre nutrient c(0) = {float(d.c[0]):.3f} c_0")
    png = plot(ds, out / "read_and_plot.png")
    print(f"wrote {png}")
    return {"nc": Path(nc), "png": Path(png), "tau": ds.tau.values, "r_b": ds.r_b.values, "c": ds.c.values,
            "scale_length_mm": mm, "scale_time_h": h}


if __name__ == "__main__":
    main()
