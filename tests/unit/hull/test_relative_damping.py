"""damping_velocity = "relative" (Fossen: D nu_r, nu_r = nu - nu_c) against the hand calculation.

3-DOF hull, no radiation memory, calm sea, constant thrust X and a current v_c^n over ground.
Steady state of (M_RB + A) nu' = tau - D nu_d - C_RB(nu) nu with r = 0:
  "ground":   m b_u u = X                    ->  u = X / (m b_u), no drift with the current
  "relative": m b_u (u - u_c) = X, m b_v (v - v_c) = 0 (body axes at psi) -> u = X/(m b_u) + u_c
"""
import math

import numpy as np
import pytest

from fmus.common.params import ParameterError
from fmus.common.seastate import SeaStateParams
from fmus.hull.model import HullModel
from fmus.hull.params import HullParams
from fmus.hull.radiation import HydroCoefficients

X_THRUST = 1.0e7          # [N]


def steady(damping_velocity, v_c, psi=0.0, t_end=40.0):
    hull = HullModel(HullParams(mode="3dof", damping_velocity=damping_velocity),
                     SeaStateParams(Hs=0.0), HydroCoefficients())
    eta_nu = np.zeros(12)
    eta_nu[5] = psi
    x = hull.initial(eta_nu)
    tau = np.array([X_THRUST, 0.0, 0.0, 0.0, 0.0, 0.0])
    for k in range(int(t_end / 0.05)):
        x = hull.step(k * 0.05, 0.05, x, tau, v_c=v_c)
    return hull, x


def test_ground_damping_ignores_the_current():
    hull, x = steady("ground", (1.0, 0.0, 0.0))
    m = hull.params.m
    # time constant M11 / (m b_u) ~ 1 s: after 40 s the transient is below 1e-12
    np.testing.assert_allclose(x[6:8], [X_THRUST / m, 0.0], atol=1e-9)


@pytest.mark.parametrize("beta_c", [0.0, math.pi / 2, 2.5])
def test_relative_damping_drifts_with_the_current(beta_c):
    v_c = (1.0 * math.cos(beta_c), 1.0 * math.sin(beta_c), 0.0)
    psi = 0.3
    hull, x = steady("relative", v_c, psi=psi)
    m = hull.params.m
    # current in body axes at psi: (u_c, v_c) = R(psi)^T v_c^n
    u_c = math.cos(psi) * v_c[0] + math.sin(psi) * v_c[1]
    v_cb = -math.sin(psi) * v_c[0] + math.cos(psi) * v_c[1]
    np.testing.assert_allclose(x[6:8], [X_THRUST / m + u_c, v_cb], atol=1e-9)
    # over ground the hull moves with the current plus its own speed through the water
    assert x[5] == pytest.approx(psi, abs=1e-12)
    # logged damping force: -m b (nu - nu_c) = -(X, 0)
    np.testing.assert_allclose(hull.forces(40.0, x, v_c)["damping"][[0, 1]], [-X_THRUST, 0.0], atol=1e-2)


def test_relative_damping_without_current_equals_ground():
    _, a = steady("ground", (0.0, 0.0, 0.0))
    _, b = steady("relative", (0.0, 0.0, 0.0))
    np.testing.assert_array_equal(a, b)


def test_unknown_damping_velocity_is_named():
    with pytest.raises(ParameterError, match="damping_velocity"):
        HullParams(damping_velocity="water")
