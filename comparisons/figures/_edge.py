"""The biofilm edge's shared reading (fig2e, fig1c): the measured leading angles, main Eq. 3, the friction's units.

Moved here from ``fig2e.py`` unchanged, so that fig1c uses the same reading without a figure
module importing another.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["friction_per_velocity", "read_leading_angle", "steady_angle"]


def read_leading_angle(data_dir=None) -> dict:
    """The columns of ``leading_angle.csv`` (main Fig. 2E), as arrays by name."""
    from comparisons.analysis import fei2021_dir

    path = (Path(data_dir) if data_dir else fei2021_dir()) / "leading_angle.csv"
    d = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.asarray(d[name], float) for name in d.dtype.names}


def steady_angle(x, phi0, f_tt):
    """phi (radians) of main Eq. 3 at eta v_b/G_b = ``x``, NaN where no steady angle exists."""
    from chemomech.leading_angle import leading_angle, max_scaled_friction

    x = np.asarray(x, float)
    zeta = f_tt * x
    ok = zeta < max_scaled_friction(phi0) * (1 - 1e-9)
    out = np.full(x.shape, np.nan)
    out[ok] = leading_angle(zeta[ok], phi0)
    return out


def friction_per_velocity(friction, scales=None):
    """(eta/G_b)* in h/mm from the dimensionless xi (Methods): xi (H/R_b0) / (R_b0/tau_0)."""
    from chemomech import Scales

    sc = scales or Scales()
    return friction * (sc.thickness_um / 1000.0 / sc.length_mm) / (sc.length_mm / sc.time_h)
