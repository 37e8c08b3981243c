"""Restoring force of the block mesh: equilibrium and its linearization vs the box's stiffness."""
import numpy as np
from numpy.testing import assert_allclose

from fmus.common.seastate import SeaStateParams
from fmus.hull.model import HullModel
from fmus.hull.params import KG_DEFAULT, HullParams

RHO, G, L, B, T = 1025.0, 9.81, 100.0, 20.0, 4.8


def test_zero_at_equilibrium_and_linear_stiffness():
    model = HullModel(HullParams(), SeaStateParams(Hs=0.0))
    eta0 = np.zeros(6)
    # rho g V - m g rounds to ~1e-9 of the weight (9.7e7 N)
    assert_allclose(model.restoring(0.0, eta0), 0.0, atol=1e-7 * 9.84e6 * G)
    C = np.zeros((6, 6))
    for j, d in ((2, 1e-3), (3, 1e-5), (4, 1e-6)):
        e = np.zeros(6)
        e[j] = d
        C[:, j] = -(model.restoring(0.0, e) - model.restoring(0.0, -e)) / (2 * d)
    V = L * B * T
    # strips sample the waterplane at their centres: I_disc = I (1 - (d/extent)^2) (midpoint rule)
    gm_t = T / 2 + B**2 / (12 * T) * (1 - (2.0 / B) ** 2) - KG_DEFAULT
    gm_l = T / 2 + L**2 / (12 * T) * (1 - (5.0 / L) ** 2) - KG_DEFAULT
    assert_allclose(C[2, 2], RHO * G * L * B, rtol=1e-9)
    # the clipped ramps of tilted columns add O((dz/T)^2) = 7e-5 relative (test_hydrostatics)
    assert_allclose(C[3, 3], RHO * G * V * gm_t, rtol=1e-4)
    assert_allclose(C[4, 4], RHO * G * V * gm_l, rtol=1e-4)
    off = C[np.ix_([2, 3, 4], [2, 3, 4])] - np.diag(np.diag(C)[2:5])
    assert np.all(np.abs(off) < 1e-6 * np.abs(np.diag(C)[2:5]).max())
