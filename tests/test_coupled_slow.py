"""The coupled biofilm-agar run to tau = 5 (slow; the cheap checks: tests/test_coupled.py).

* the observed order of the macro step at tau 5 (r_b and c(0, 0) at three macro steps), with two
  Picard iterations (second order);
* ``biofilm run coupled`` writes the shared schema (model B, wrinkling) with its nutrient conserved,
  and stops cleanly on Ctrl-C.
"""

from __future__ import annotations

import numpy as np
import pytest

from chemomech import AGAR_MODELS, ModelParameters

pytest.importorskip("fipy")
pytestmark = pytest.mark.slow

COARSE = dict(dr=0.2, dz=0.2, nodes=41, rtol=1e-7, agar_rtol=1e-5, r_band=(0.9, 5.0))


def _ends(iterations, steps, tau_end=5.0):
    from comparisons.coupled import solve_coupled

    out = []
    for dt in steps:
        ds = solve_coupled(ModelParameters(), AGAR_MODELS["C"], tau_end=tau_end, save_every=tau_end, macro_step=dt,
                           iterations=iterations, **COARSE)
        out.append((float(ds.r_b[-1]), float(ds.c_center[-1])))
    return np.array(out)


def test_macro_step_order_at_tau_5():
    """Two Picard iterations: second order in the macro step at tau 5 (r_b and c(0, 0)).

    Measured (coarse, C, xi 20): r_b(5) = 4.13969, 4.12919, 4.12643 and c(0, 0, 5) = 0.0182619, 0.0183206,
    0.0183347 at macro steps 0.2, 0.1, 0.05: orders 1.93 and 2.06 (with a footprint frozen at its mean:
    4.18610, 4.14193, 4.12966, orders 1.85 and 1.99)."""
    out = _ends(2, (0.2, 0.1, 0.05))
    d = np.abs(np.diff(out, axis=0))
    order = np.log2(d[0] / d[1])
    assert np.all(order > 1.7), (out, order)


def test_run_coupled_writes_the_shared_schema(tmp_path):
    import subprocess
    import sys

    import xarray as xr

    out = tmp_path / "c.nc"
    proc = subprocess.run([sys.executable, "-m", "comparisons", "run", "coupled", "--model", "B", "--critical-stress",
                           "2.08", "--tau-end", "0.4", "--save-every", "0.2", "--dr", "0.1", "--dz", "0.01",
                           "--nodes", "41", "--out", str(out), "--no-progress"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    ds = xr.open_dataset(out)
    assert ds.attrs["solver"] == "coupled" and ds.sigma_tt.dims == ("tau", "R0")
    assert ds.c_agar.dims == ("tau", "r_agar", "z") and ds.tau.size == 3
    M0 = ds.attrs["initial_total"]
    assert np.all(np.abs(ds.nutrient_total + ds.uptake_total - M0) < 1e-12 * M0)


def test_run_coupled_stops_on_ctrl_c(tmp_path):
    import signal

    from test_interrupts import _interrupt

    code, err, files = _interrupt(tmp_path, ["coupled", "--tau-end", "10", "--macro-step", "0.01"], "coupled",
                                  signal.SIGINT)
    assert code == 130 and "interrupted at tau = " in err and "Traceback" not in err, err[-500:]
    assert files == []
