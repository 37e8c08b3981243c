"""Rudder lift/drag (eqs 17-18), stall, sign conventions, closed and open loop."""
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.propulsion.rudder import Rudder, RudderParams, whicker_fehlner_slope

RUD = Rudder()
P = RUD.p
RHO = 1025.0


def qA(V):
    return 0.5 * RHO * V * V * P.A_rud


def test_default_geometry_and_slope():
    assert math.sqrt(P.AR * P.A_rud) < 4.8                    # AR-6 span fits under the draft
    assert_allclose(whicker_fehlner_slope(6.0), 4.176, atol=5e-4)  # docs/propulsion.md (Whicker & Fehlner)
    assert_allclose(math.degrees(RUD.alpha_stall), 17.15, atol=0.01)


def test_inflow_speed_actuator_disk():
    D = 3.0154
    A_disk = math.pi * D * D / 4
    V = RUD.inflow_speed(2.7, 3e7, D)
    assert_allclose(V, math.sqrt(2.7 ** 2 + 2 * 3e7 / (RHO * A_disk)), rtol=1e-14)
    Vs = [RUD.inflow_speed(2.7, F, D) for F in np.linspace(0, 5e7, 11)]
    assert np.all(np.diff(Vs) > 0)                              # V_rud grows with thrust
    assert RUD.inflow_speed(2.7, 0.0, D) == pytest.approx(2.7)
    assert RUD.inflow_speed(1.0, -1e7, D) == 0.0                # negative square guarded


def test_zero_lift_command_gives_zero_side_force():
    s = RUD.closed_loop(0.0, 100.0, 0.3)
    assert s.f_L == 0.0 and not s.sat_stall
    assert_allclose(s.f_D, qA(100.0) * P.C_D0, rtol=1e-14)


def test_small_angle_lift_follows_slope():
    V = 80.0
    for d in np.radians([0.25, 1.0, 3.0, -2.0]):
        s = RUD.open_loop(d, V, 0.0)
        CL = RUD.slope * d
        assert_allclose(s.f_L, -qA(V) * CL, rtol=1e-13)        # positive delta -> port force
        assert_allclose(s.f_D, qA(V) * (P.C_D0 + CL ** 2 / (math.pi * P.e_osw * P.AR)),
                        rtol=1e-13)
        assert not s.sat_stall


def test_closed_loop_drag_from_lift_and_equivalent_angle():
    V, f = 90.0, -2e6
    s = RUD.closed_loop(f, V, -1.5)
    CL = -f / qA(V)
    assert s.f_L == f
    assert_allclose(s.f_D, qA(V) * (P.C_D0 + CL ** 2 / (math.pi * P.e_osw * P.AR)), rtol=1e-13)
    back = RUD.open_loop(s.delta, V, -1.5)                      # same angle, same lift
    assert_allclose(back.f_L, f, rtol=1e-12)
    assert_allclose(back.f_D, s.f_D, rtol=1e-12)


def test_lift_saturates_at_stall_closed_loop():
    V = 60.0
    cap = qA(V) * P.C_L_max
    for f in (1.5 * cap, -3.0 * cap):
        s = RUD.closed_loop(f, V, 0.0)
        assert s.sat_stall and s.f_L == math.copysign(cap, f)
    s = RUD.closed_loop(0.999 * cap, V, 0.0)
    assert not s.sat_stall and s.f_L == 0.999 * cap
    s = RUD.closed_loop(1e5, 0.0, 0.0)                          # no inflow: no lift
    assert s.sat_stall and s.f_L == 0.0 and s.f_D == 0.0
    s = RUD.closed_loop(2e-7, 0.0, 0.0)                         # round-off command: not flagged
    assert not s.sat_stall and s.f_L == 0.0


def test_open_loop_stall_is_continuous_and_capped():
    a_s = RUD.alpha_stall
    for eps in (1e-9,):
        lo, hi = RUD.coefficients(a_s - eps), RUD.coefficients(a_s + eps)
        assert_allclose(lo, hi, atol=1e-7)
    alphas = np.radians(np.linspace(0, 180, 3601))
    CL = np.array([RUD.coefficients(a)[0] for a in alphas])
    CD = np.array([RUD.coefficients(a)[1] for a in alphas])
    assert CL.max() <= P.C_L_max * (1 + 1e-12)
    assert np.all(np.abs(np.diff(CL)) < 0.01) and np.all(np.abs(np.diff(CD)) < 0.01)  # no jumps
    assert np.all(CD >= P.C_D0 - 1e-15)
    assert_allclose(RUD.coefficients(math.pi / 2), (0.0, RUD.C_D_max), atol=1e-15)
    # odd lift, even drag
    assert_allclose(RUD.coefficients(-0.5), (-RUD.coefficients(0.5)[0], RUD.coefficients(0.5)[1]))
    s = RUD.open_loop(math.radians(25.0), 100.0, 0.0)
    assert s.sat_stall and abs(s.f_L) < qA(100.0) * P.C_L_max


def test_inflow_angle_sign_in_a_starboard_turn():
    """v < 0 and x_r r < 0 (starboard turn): the effective angle is smaller than delta."""
    d = math.radians(10.0)
    v_r = -0.6 + P.x_r * 0.02
    s = RUD.open_loop(d, 50.0, v_r)
    assert_allclose(s.alpha, d + math.atan2(v_r, 50.0), rtol=1e-15)
    assert s.alpha < d and abs(s.f_L) < abs(RUD.open_loop(d, 50.0, 0.0).f_L)


def test_delta_clipped_open_loop():
    s = RUD.open_loop(math.radians(60.0), 50.0, 0.0)
    assert s.delta == P.delta_max


@pytest.mark.parametrize("field,value", [("A_rud", 0.0), ("A_rud", -2.0), ("AR", 0.0),
                                         ("C_L_max", 0.0), ("e_osw", 1.5)])
def test_bad_parameters_name_the_field(field, value):
    with pytest.raises(ParameterError, match=field):
        RudderParams(**{field: value})
