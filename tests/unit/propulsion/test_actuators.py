"""Generalized actuator force about o: r x f, thrust on the centreline, thruster, assembly."""
import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.common.vessel import X_PROPELLER, Z_PROPELLER, X_RUDDER, Z_RUDDER, X_THRUSTER, Z_THRUSTER
from fmus.propulsion.actuators import (Commands, PropulsionModel, PropulsionParams, force_at)
from fmus.propulsion.thruster import ThrusterParams, side_thrust


def test_force_at_is_r_cross_f():
    rng = np.random.default_rng(3)
    for _ in range(20):
        r, f = rng.normal(size=3) * 30, rng.normal(size=3) * 1e6
        tau = force_at(tuple(r), tuple(f))
        assert_allclose(tau[:3], f, rtol=0)
        assert_allclose(tau[3:], np.cross(r, f), rtol=1e-13, atol=1e-6)


def test_thrust_on_centreline_gives_no_sway_roll_or_yaw():
    m = PropulsionModel()
    out = m.evaluate(Commands(F_th_cmd=3e7), u=3.0, v=0.0, r=0.0)
    X, Y, Z, K, M, N = out.tau
    assert Y == 0.0 and Z == 0.0 and K == 0.0 and N == 0.0
    assert_allclose(X, out.F_deliv - out.f_D, rtol=1e-15)
    assert_allclose(M, Z_PROPELLER * out.F_deliv - Z_RUDDER * out.f_D, rtol=1e-14)


def test_defaults_use_vessel_positions():
    p = PropulsionParams()
    assert (p.x_p, p.z_p) == (X_PROPELLER, Z_PROPELLER)
    assert (p.rudder.x_r, p.rudder.z_r) == (X_RUDDER, Z_RUDDER)
    assert (p.thruster.x_t, p.thruster.z_t) == (X_THRUSTER, Z_THRUSTER)


def test_total_is_sum_of_parts_and_yaw_sign_follows_lever_arm():
    m = PropulsionModel()
    out = m.evaluate(Commands(2e7, 1e6, -3e6, 0.0), u=3.0, v=0.2, r=0.01)
    p = m.p
    parts = (np.array(force_at((p.x_p, 0, p.z_p), (out.F_deliv, 0, 0)))
             + np.array(force_at((X_RUDDER, 0, Z_RUDDER), (-out.f_D, out.f_L, 0)))
             + np.array(force_at((X_THRUSTER, 0, Z_THRUSTER), (0, out.F_sway, 0))))
    assert_allclose(out.tau, parts, rtol=1e-14, atol=1e-6)
    assert_allclose(out.tau[5], X_RUDDER * -3e6 + X_THRUSTER * 1e6, rtol=1e-14)
    # rudder aft: a port lift (f_L < 0) turns the bow to starboard; moved forward, sign flips
    fwd = PropulsionModel(PropulsionParams(rudder=type(p.rudder)(x_r=+30.0)))
    assert fwd.evaluate(Commands(2e7, 0, -3e6, 0), 3.0, 0, 0).tau[5] < 0 < \
        m.evaluate(Commands(2e7, 0, -3e6, 0), 3.0, 0, 0).tau[5]


def test_positive_rudder_angle_turns_to_starboard_open_loop():
    m = PropulsionModel(PropulsionParams(mode="open_loop"))
    out = m.evaluate(Commands(F_th_cmd=5e7, delta_cmd=np.radians(25)), 4.0, 0.0, 0.0)
    assert out.f_L < 0 and out.tau[1] < 0 and out.tau[5] > 0


def test_thruster_saturation():
    p = ThrusterParams(F_sway_max=1e6)
    assert side_thrust(5e5, p) == (5e5, False)
    assert side_thrust(3e6, p) == (1e6, True)
    assert side_thrust(-3e6, p) == (-1e6, True)
    m = PropulsionModel(PropulsionParams(thruster=p))
    out = m.evaluate(Commands(F_sway_cmd=-4e6), 0.0, 0.0, 0.0)
    assert out.sat_thruster and out.F_sway == -1e6
    assert_allclose(out.tau[5], X_THRUSTER * -1e6)
    assert_allclose(out.tau[3], -Z_THRUSTER * -1e6)


def test_roll_reaction_of_shaft_torque_optional():
    base = PropulsionModel().evaluate(Commands(3e7), 3.0, 0, 0)
    rh = PropulsionModel(PropulsionParams(k_roll=1.0)).evaluate(Commands(3e7), 3.0, 0, 0)
    assert base.tau[3] == 0.0
    assert_allclose(rh.tau[3], -rh.T_pr)


@pytest.mark.parametrize("kw,field", [({"mode": "turbo"}, "mode"), ({"k_roll": 2.0}, "k_roll")])
def test_bad_parameters(kw, field):
    with pytest.raises(ParameterError, match=field):
        PropulsionParams(**kw)
