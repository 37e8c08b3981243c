"""Allocation of (X, Y, N) to thrust, bow thruster and rudder lift."""
import numpy as np
import pytest

from fmus.common.params import ParameterError
from fmus.common.vessel import X_RUDDER, X_THRUSTER
from fmus.controller.allocation import AllocationParams, allocate, generalized_force

PAR = AllocationParams()


@pytest.mark.parametrize("tau", [(1e7, 2e6, -3e7), (-5e6, -1e6, 4e8), (0.0, 0.0, 0.0)])
def test_inverse(tau):
    cmd = allocate(PAR, np.array(tau))
    # exact 2x2 solve: relative round-off only
    np.testing.assert_allclose(generalized_force(PAR, cmd), tau, rtol=1e-12, atol=1e-6)


def test_pure_sway_and_pure_yaw_closed_form():
    # pure sway force Y at o: moments cancel, F_sway * 40 = -f_L * (-50)
    c = allocate(PAR, np.array([0.0, 9e6, 0.0]))
    np.testing.assert_allclose([c.F_sway, c.f_L], [5e6, 4e6], rtol=1e-12)
    # pure yaw moment N: equal and opposite forces, N / (X_THRUSTER - X_RUDDER) = N / 90 m
    c = allocate(PAR, np.array([0.0, 0.0, 9e7]))
    np.testing.assert_allclose([c.F_sway, c.f_L], [1e6, -1e6], rtol=1e-12)
    assert PAR.x_thruster == X_THRUSTER and PAR.x_rudder == X_RUDDER


def test_drag_compensation_adds_to_thrust():
    par = AllocationParams(drag_factor=0.1)
    c = allocate(par, np.array([1e7, 0.0, -9e7]))
    assert c.F_th == pytest.approx(1e7 + 0.1 * abs(c.f_L))
    np.testing.assert_allclose(generalized_force(par, c), [1e7, 0.0, -9e7], rtol=1e-12)


def test_coincident_actuators_rejected():
    with pytest.raises(ParameterError, match="x_rudder"):
        AllocationParams(x_thruster=10.0, x_rudder=10.5)
    with pytest.raises(ParameterError, match="drag_factor"):
        AllocationParams(drag_factor=-0.1)
