"""The Propulsion slave class in-process: protocol, outputs = physics, bad input."""
import math

import pytest
from numpy.testing import assert_allclose

from fmus.common.params import ParameterError
from fmus.propulsion.actuators import Commands, PropulsionModel, PropulsionParams
from fmus.propulsion.propulsion_fmu import Propulsion

LOADS = ("X_act", "Y_act", "Z_act", "K_act", "M_act", "N_act")


def make(**attrs):
    s = Propulsion(instance_name="x", resources="/tmp")
    for k, v in attrs.items():
        setattr(s, k, v)
    s.setup_experiment(0.0)
    s.enter_initialization_mode()
    return s


def test_outputs_equal_physics_closed_loop():
    s = make(F_th_cmd=3e7, F_sway_cmd=2e6, f_L_cmd=-1e6, u=3.2, v=0.1, r=0.004)
    s.exit_initialization_mode()
    ref = PropulsionModel().evaluate(Commands(3e7, 2e6, -1e6, 0.0), 3.2, 0.1, 0.004)
    assert_allclose([getattr(s, n) for n in LOADS], ref.tau, rtol=0, atol=0)
    assert (s.n_pr, s.T_pr, s.F_deliv, s.f_L, s.f_D, s.F_sway) == \
        (ref.n_pr, ref.T_pr, ref.F_deliv, ref.f_L, ref.f_D, ref.F_sway)
    assert s.sat_torque is False and s.sat_speed is False
    # inputs change between steps: outputs follow at t + h (algebraic, direct feedthrough)
    s.F_th_cmd = 8e7
    assert s.do_step(0.0, 0.05) is True
    assert s.sat_torque is True and s.F_deliv < 8e7
    assert_allclose(s.T_pr, s.T_max, rtol=1e-12)


def test_open_loop_mode_uses_rudder_angle():
    s = make(mode="open_loop", F_th_cmd=5e7, delta_cmd=math.radians(25), u=4.0)
    s.exit_initialization_mode()
    assert s.delta == pytest.approx(math.radians(25)) and s.f_L < 0 and s.N_act > 0
    assert s.sat_stall is True
    ref = PropulsionModel(PropulsionParams(mode="open_loop")).evaluate(
        Commands(5e7, 0.0, 0.0, math.radians(25)), 4.0, 0.0, 0.0)
    assert_allclose([getattr(s, n) for n in LOADS], ref.tau, rtol=0, atol=0)


def test_parameters_reach_the_model():
    s = make(D_pr=4.0, n_max=100.0, T_max=1e7, A_rud=5.0, F_sway_max=1e5, F_sway_cmd=1e6)
    s.exit_initialization_mode()
    assert s.model.p.propeller.D_pr == 4.0 and s.model.p.rudder.A_rud == 5.0
    assert s.F_sway == 1e5 and s.sat_thruster is True


@pytest.mark.parametrize("name,value", [("D_pr", 0.0), ("n_max", -5.0), ("T_max", 0.0),
                                        ("A_rud", 0.0), ("mode", "autopilot")])
def test_bad_parameter_refused_at_initialization(name, value):
    s = make(**{name: value})
    s.exit_initialization_mode()                      # refused: logged, fmi2Error, no exception
    assert isinstance(s.last_failure, ParameterError) and s.last_failure.field == name
    assert s.error_count == 1


@pytest.mark.parametrize("name", ["F_th_cmd", "F_sway_cmd", "f_L_cmd", "delta_cmd", "u", "v", "r"])
def test_nan_input_fails_the_step_naming_it(name):
    s = make()
    s.exit_initialization_mode()
    logged = []
    s.log = lambda msg, status=None, category=None: logged.append(msg)  # capture FMI log
    setattr(s, name, float("nan"))
    assert s.do_step(0.0, 0.05) is False
    assert any(f"input {name}" in m for m in logged)
