"""The free-edge stretch of the incompressible film (`chemomech.wrinkling.free_edge_stretch`, used by the
Lagrangian rim recovery): the relaxed radial stress vanishes there, flat and in stripes, for both closures."""

import numpy as np
import pytest

from chemomech import ModelParameters, plane_stress, wrinkle_closure
from chemomech.wrinkling import free_edge_stretch


@pytest.mark.parametrize("closure", ["script", "si"])
def test_relaxed_radial_stress_vanishes_at_the_free_edge_stretch(closure):
    Ftt = np.geomspace(0.05, 3.0, 61)   # a_tt = F_tt / 1.7 from 0.03 (stripes at sigma_c = 9) to 1.8
    lam = np.full_like(Ftt, 1.7)
    for sc in (np.inf, 0.5, 2.0, 9.0):
        Frr = free_edge_stretch(Ftt, lam, sc)
        gamma, srr, stt = plane_stress(Frr / lam, Ftt / lam, None)
        wr = wrinkle_closure(srr, stt, sc, closure=closure, vertical_stretch=gamma)
        # the residual of the closed form: rounding only (stresses are O(1-10) here)
        np.testing.assert_allclose(wr.sigma_rr, 0.0, atol=1e-12, err_msg=f"sigma_c {sc}")
        assert not (wr.phase == 2).any()                    # a free edge cannot be zigzag (sigma_rr = 0 > -sigma_c)
        if np.isfinite(sc):
            on = wr.phase == 1
            assert on.any() and (~on).any()                 # both branches of the closed form are exercised
            np.testing.assert_array_equal(Frr[~on], free_edge_stretch(Ftt, lam)[~on])


def test_lagrangian_rim_recovery_is_the_free_edge_stretch():
    from lagrangian.mesh import graded_mesh
    from lagrangian.model import ForceBalanceModel

    p = ModelParameters(friction=36.0, critical_stress=2.0)
    model = ForceBalanceModel(graded_mesh(11, 20.0), p, p.growth_law())
    for Ftt, lam in ((0.4, 1.3), (2.5, 1.1)):
        assert model.rim_stretch(1.0, Ftt, lam) == float(free_edge_stretch(Ftt, lam, 2.0))
