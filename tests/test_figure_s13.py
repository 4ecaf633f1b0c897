"""s13's deviatoric-plane path: the laws' own properties along it (not numbers of the figure)."""

import numpy as np
import pytest

from chemomech import PlasticLaw
from comparisons.figures import s13


def test_von_mises_states_on_their_yield_surface_and_deformation_theory_colinear():
    vm = PlasticLaw("von-mises", s13.SIGMA_Y0, plastic_modulus=s13.MODULUS)
    E, s, sy, ep, states = s13.tensor_path(vm, steps=80)
    se = np.sqrt(1.5 * np.sum(s**2, axis=0))
    # states 1 and 2 are reached while yielding: the stress is on the current (hardened) surface
    assert se[states[:2]] == pytest.approx(sy[states[:2]], rel=1e-9)
    assert np.all(sy[states[:2]] > s13.SIGMA_Y0)
    # the stress deviator is traceless, the plastic deformation too; s = E - E^p (elastic part, s = E inside)
    assert np.abs(s.sum(axis=0)).max() < 1e-12 and np.abs(ep.sum(axis=0)).max() < 1e-12
    # state 3: F_e = I, but a residual stress is left (hysteresis) and the plastic deformation stays
    assert np.abs(E[:, states[2]]).max() < 1e-12 and se[states[2]] > 0.1 and np.linalg.norm(ep[:, states[2]]) > 0.1
    dt = PlasticLaw("deformation", s13.SIGMA_Y0, hardening_exponent=s13.EXPONENT)
    E, s, sy, ep, states = s13.tensor_path(dt, steps=80)
    # deformation theory: s = c(e) E (co-linear, c < 1 beyond yield), no history
    cross = s[0] * E[1] - s[1] * E[0]
    assert np.abs(cross).max() < 1e-12 and np.all(ep == 0.0)
    x, y = s13.pi_plane(*E)
    assert np.hypot(x, y) == pytest.approx(np.linalg.norm(E, axis=0), rel=1e-12, abs=1e-15)
