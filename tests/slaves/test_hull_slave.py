"""Hull slave in-process: protocol, outputs vs the pure model, refused parameters, failing steps."""
import math

import numpy as np
import pytest

from fmus.common.params import ParameterError
from fmus.common.seastate import SeaStateParams
from fmus.hull.hull_fmu import Hull
from fmus.hull.model import HullModel
from fmus.hull.params import HullParams
from fmus.hull.radiation import load_hydro

H = 0.05


def make(**values):
    s = Hull(instance_name="x", resources="/tmp")
    for k, v in values.items():
        setattr(s, k, v)
    s.setup_experiment(0.0)
    s.enter_initialization_mode()
    return s


def logged(s):
    return " ".join(m.msg for m in s.log_queue)


def test_outputs_equal_the_pure_model():
    s = make(mode="6dof", Hs=5.0, y_init=9.0, x_init=1.0, u_init=1.0)
    s.exit_initialization_mode()
    assert (s.x, s.y, s.u) == (1.0, 9.0, 1.0)
    model = HullModel(HullParams(), SeaStateParams(Hs=5.0), load_hydro("auto"))
    x = model.initial(np.array([1.0, 9.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 0]))
    tau = np.array([2e7 + 1e5, 1e6, 0, 0, 0, 3e7])
    s.X_env, s.X_act, s.Y_act, s.N_act = 1e5, 2e7, 1e6, 3e7
    for k in range(40):
        assert s.do_step(k * H, H)
        x = model.step(k * H, H, x, tau)
    names = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
    assert [getattr(s, n) for n in names] == x[:12].tolist()          # same code: bit-for-bit
    f = model.forces(40 * H, x)
    assert [s.X_restoring, s.Z_restoring, s.M_restoring] == f["restoring"][[0, 2, 4]].tolist()
    assert s.X_damping == f["damping"][0]
    assert s.Z_restoring != 0.0 and s.X_damping < 0.0


def test_3dof_mode_keeps_heave_roll_pitch_zero():
    s = make(mode="3dof", Hs=5.0)
    s.exit_initialization_mode()
    s.X_act, s.Y_act, s.N_act = 2e7, 1e6, 3e7
    for k in range(100):
        assert s.do_step(k * H, H)
    assert (s.z, s.phi, s.theta, s.w, s.p, s.q) == (0.0,) * 6
    assert s.u > 0 and s.r > 0
    assert (s.X_restoring, s.Y_restoring, s.N_restoring) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("field,value", [("m", -5.0), ("draft", -1.0), ("block_dx", 0.0), ("block_dz", 0.0),
                                         ("mode", "2dof"), ("n_sub", 0), ("Hs", -1.0), ("dt_sub", -0.01),
                                         ("radiation", "maybe"), ("phi_init", 2.0)])
def test_bad_parameters_refused_at_initialization(field, value):
    s = make(**{field: value})
    s.exit_initialization_mode()                      # refused: logged, fmi2Error, no exception
    assert isinstance(s.last_failure, ParameterError) and s.last_failure.field == field
    assert s.error_count == 1
    assert f"initialization: {field} = " in logged(s)


def test_sub_step_larger_than_step_fails_first_step():
    s = make(dt_sub=0.1)
    s.exit_initialization_mode()
    assert not s.do_step(0.0, H)
    assert "dt_sub = 0.1 is out of range" in logged(s)


def test_dt_sub_sets_the_number_of_sub_steps():
    a, b = make(dt_sub=0.0125), make(n_sub=4)
    for s in (a, b):
        s.exit_initialization_mode()
        s.phi_init = 0.0
        s.Z_act = 1e6
        for k in range(10):
            assert s.do_step(k * H, H)
    assert a.z == b.z != 0.0


def test_non_finite_input_fails_the_step():
    s = make()
    s.exit_initialization_mode()
    s.K_env = math.nan
    assert not s.do_step(0.0, H)
    assert "K_env" in logged(s)


def test_diverging_state_fails_the_step_with_reason():
    s = make(Hs=0.0)
    s.exit_initialization_mode()
    s.K_act = 1e12
    ok = all(s.do_step(k * H, H) for k in range(200))
    assert not ok
    assert "phi" in logged(s) and "80 deg" in logged(s)
