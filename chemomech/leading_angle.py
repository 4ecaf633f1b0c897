r"""Leading angle of the biofilm edge (main text Eq. 3; SI VIII).

.. math::

    \tan^2\phi = \frac{\tan\phi_0 + \zeta}{1/\tan\phi_0 - \zeta},\qquad
    \zeta = F_{e,\theta\theta}\,\frac{\eta v_b}{G_b},

with phi0 the initial (friction-free) angle. There is no steady state for
zeta >= 1/tan(phi0): the angle tends to 90 degrees as zeta -> 1/tan(phi0).
"""

from __future__ import annotations

import numpy as np

from .errors import ParameterError

__all__ = ["leading_angle", "max_scaled_friction"]


def max_scaled_friction(phi0):
    """The divergence zeta* = 1/tan(phi0) beyond which no steady angle exists."""
    return 1.0 / np.tan(phi0)


def leading_angle(zeta, phi0):
    """Steady leading angle phi (radians) for scaled friction zeta >= 0 and initial angle phi0.

    Parameters
    ----------
    zeta : array_like
        F_e,tt eta v_b / G_b, in [0, 1/tan(phi0)).
    phi0 : float
        Initial angle in (0, pi/2) radians.

    Raises
    ------
    ParameterError
        If phi0 is outside (0, pi/2), zeta < 0, or zeta >= 1/tan(phi0) (no steady state).

    >>> round(float(leading_angle(0.0, 0.3)), 12)
    0.3
    """
    phi0 = float(phi0)
    if not (0.0 < phi0 < np.pi / 2):
        raise ParameterError("phi0", phi0, "(0, pi/2) radians")
    zeta = np.asarray(zeta, dtype=float)
    if np.any(~np.isfinite(zeta)) or np.any(zeta < 0):
        raise ParameterError("zeta", zeta.tolist(), "[0, 1/tan(phi0))")
    zmax = max_scaled_friction(phi0)
    if np.any(zeta >= zmax * (1 - 1e-12)):
        raise ParameterError("zeta", zeta.tolist(), f"[0, {zmax:.6g}) = [0, 1/tan(phi0))",
                             "no steady leading angle exists for zeta >= 1/tan(phi0)")
    t0 = np.tan(phi0)
    return np.arctan(np.sqrt((t0 + zeta) / (1.0 / t0 - zeta)))
