"""FMU `propulsion` (class Propulsion): propeller with engine limits, rudder, side thruster.

Thin pythonfmu wrapper (docs/interfaces.md "propulsion") around
:class:`fmus.propulsion.actuators.PropulsionModel`. The model is algebraic (no state), so every
output depends directly on the inputs at the same instant (``direct_feedthrough = True``);
``do_step`` only re-evaluates the outputs at the end of the step with the held inputs.
Physics, calibration and conventions: docs/propulsion.md.
"""
from __future__ import annotations

import math

from fmus.common.fmi_slave import ShipSlave
from fmus.common.vessel import RHO_WATER, X_PROPELLER, Z_PROPELLER
from fmus.propulsion.actuators import Commands, PropulsionModel, PropulsionParams
from fmus.propulsion.propeller import PropellerParams, D_PR, N_MAX, T_MAX, W_F
from fmus.propulsion.rudder import RudderParams
from fmus.propulsion.thruster import ThrusterParams

_RUD = RudderParams()
_THR = ThrusterParams()

_PARAMETERS = (
    ("mode", "closed_loop", "rudder command: 'closed_loop' (lift f_L_cmd) or 'open_loop' "
                            "(angle delta_cmd) [-]"),
    ("D_pr", D_PR, "propeller diameter [m]"),
    ("n_max", N_MAX, "shaft speed limit [rad/s]"),
    ("T_max", T_MAX, "shaft torque limit [N m]"),
    ("w_f", W_F, "wake fraction [-]"),
    ("x_p", X_PROPELLER, "propeller position x, body axes [m]"),
    ("z_p", Z_PROPELLER, "propeller shaft depth z, body axes [m]"),
    ("k_roll", 0.0, "fraction of shaft torque reacted as roll moment, 0 = paper [-]"),
    ("A_rud", _RUD.A_rud, "rudder area [m^2]"),
    ("AR", _RUD.AR, "rudder aspect ratio [-]"),
    ("C_L_max", _RUD.C_L_max, "rudder stall lift coefficient [-]"),
    ("C_D0", _RUD.C_D0, "rudder profile drag coefficient [-]"),
    ("e_osw", _RUD.e_osw, "rudder span efficiency in C_L^2/(pi e AR) [-]"),
    ("delta_max", _RUD.delta_max, "rudder angle limit, open loop [rad]"),
    ("x_r", _RUD.x_r, "rudder centre of pressure x, body axes [m]"),
    ("z_r", _RUD.z_r, "rudder centre of pressure z, body axes [m]"),
    ("F_sway_max", _THR.F_sway_max, "side thruster force limit [N]"),
    ("x_t", _THR.x_t, "side thruster position x, body axes [m]"),
    ("z_t", _THR.z_t, "side thruster position z, body axes [m]"),
    ("rho", RHO_WATER, "water density [kg/m^3]"),
)
_INPUTS = (
    ("F_th_cmd", "commanded propeller thrust [N]"),
    ("F_sway_cmd", "commanded side thrust, body y [N]"),
    ("f_L_cmd", "commanded rudder lift, body y component (closed loop) [N]"),
    ("delta_cmd", "commanded rudder angle, positive turns to starboard (open loop) [rad]"),
    ("u", "surge velocity [m/s]"),
    ("v", "sway velocity [m/s]"),
    ("r", "yaw rate [rad/s]"),
)
_LOADS = (
    ("X_act", "actuator surge force about o, body axes [N]"),
    ("Y_act", "actuator sway force about o, body axes [N]"),
    ("Z_act", "actuator heave force about o, body axes [N]"),
    ("K_act", "actuator roll moment about o, body axes [N m]"),
    ("M_act", "actuator pitch moment about o, body axes [N m]"),
    ("N_act", "actuator yaw moment about o, body axes [N m]"),
)
_OUTPUTS = (
    ("n_pr", "shaft angular velocity [rad/s]"),
    ("T_pr", "shaft torque [N m]"),
    ("F_deliv", "deliverable propeller thrust [N]"),
    ("f_L", "rudder lift, body y component [N]"),
    ("f_D", "rudder drag, acting along -x [N]"),
    ("F_sway", "delivered side thrust, body y [N]"),
    ("delta", "rudder angle (closed loop: equivalent angle) [rad]"),
    ("V_rud", "rudder inflow speed from the actuator disk [m/s]"),
)
_FLAGS = (
    ("sat_speed", "shaft speed limit applied [-]"),
    ("sat_torque", "shaft torque limit applied [-]"),
    ("sat_stall", "rudder at stall: lift capped (closed loop) or beyond stall angle [-]"),
    ("sat_thruster", "side thrust limited [-]"),
)


class Propulsion(ShipSlave):
    """B4-70 propeller with speed/torque limits, rudder and bow thruster (paper eqs 13-19)."""

    direct_feedthrough = True

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.declare_table("parameter", _PARAMETERS)
        self.declare_table("input", _INPUTS)
        self.declare_table("output", _LOADS + _OUTPUTS)
        self.declare_table("output", _FLAGS, start=False)

    def setup_model(self) -> None:
        g = lambda n: float(getattr(self, n))  # noqa: E731
        params = PropulsionParams(
            mode=str(self.mode),
            propeller=PropellerParams(D_pr=g("D_pr"), n_max=g("n_max"), T_max=g("T_max"),
                                      w_f=g("w_f"), rho=g("rho")),
            rudder=RudderParams(A_rud=g("A_rud"), AR=g("AR"), C_L_max=g("C_L_max"),
                                C_D0=g("C_D0"), e_osw=g("e_osw"), delta_max=g("delta_max"),
                                x_r=g("x_r"), z_r=g("z_r"), rho=g("rho")),
            thruster=ThrusterParams(F_sway_max=g("F_sway_max"), x_t=g("x_t"), z_t=g("z_t")),
            x_p=g("x_p"), z_p=g("z_p"), k_roll=g("k_roll"))
        self.model = PropulsionModel(params)

    def compute_outputs(self, t: float) -> None:
        cmd = Commands(self.F_th_cmd, self.F_sway_cmd, self.f_L_cmd, self.delta_cmd)
        out = self.model.evaluate(cmd, self.u, self.v, self.r)
        (self.X_act, self.Y_act, self.Z_act, self.K_act, self.M_act, self.N_act) = out.tau
        self.n_pr, self.T_pr, self.F_deliv = out.n_pr, out.T_pr, out.F_deliv
        self.f_L, self.f_D, self.F_sway, self.delta = out.f_L, out.f_D, out.F_sway, out.delta
        self.V_rud = out.V_rud
        self.sat_speed, self.sat_torque = out.sat_speed, out.sat_torque
        self.sat_stall, self.sat_thruster = out.sat_stall, out.sat_thruster

    def advance(self, t: float, h: float) -> None:
        """Stateless: nothing to integrate (outputs are recomputed at t + h)."""
        if not math.isfinite(h) or h <= 0.0:
            raise ValueError(f"step size h = {h!r} must be > 0")
