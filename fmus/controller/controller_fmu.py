"""FMU wrapper of the sliding-mode track-keeping controller (class ``Controller``; docs/controller.md).

Thin: declares the variables of docs/interfaces.md ("controller"), builds
:class:`fmus.controller.core.ControllerCore` from the parameters at exit_initialization_mode
(each bad value raises ParameterError naming it), and copies values in and out. Outputs at t
are computed from the inputs at t (direct feedthrough). The controller state (integrals of the
measured body velocities) starts at the measured (x, y, psi) of exit_initialization_mode and is
advanced in do_step with the trapezoid rule between the previous and the current inputs.
"""
from __future__ import annotations

import numpy as np
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Status

from fmus.common.fmi_slave import ShipSlave
from fmus.controller.allocation import AllocationParams
from fmus.controller.core import ControllerCore, ControllerParams
from fmus.controller.manoeuvre import TurningCircleParams
from fmus.controller.nominal import NominalParams
from fmus.controller.smc import SmcParams
from fmus.controller.trajectory import TrajectoryParams

INPUTS = (("x", "measured north position [m]"), ("y", "measured east position [m]"),
          ("psi", "measured heading [rad]"), ("u", "measured surge velocity [m/s]"),
          ("v", "measured sway velocity [m/s]"), ("r", "measured yaw rate [rad/s]"))
OUTPUTS = (
    ("F_th_cmd", "commanded propeller thrust, positive ahead [N]"),
    ("F_sway_cmd", "commanded bow thruster force, positive to starboard [N]"),
    ("f_L_cmd", "commanded rudder lift as body-y force, positive to starboard [N]"),
    ("delta_cmd", "commanded rudder angle (turning_circle mode; 0 in smc) [rad]"),
    ("e_x", "north position error x - x_d [m]"), ("e_y", "east position error y - y_d [m]"),
    ("e_psi", "heading error wrap(psi - psi_d) [rad]"),
    ("s_1", "surge sliding variable [m/s]"), ("s_2", "sway sliding variable [m/s]"),
    ("s_3", "yaw sliding variable [rad/s]"),
    ("x_d", "desired north position [m]"), ("y_d", "desired east position [m]"),
    ("psi_d", "desired heading [rad]"), ("u_d", "desired surge velocity [m/s]"),
    ("v_d", "desired sway velocity [m/s]"), ("r_d", "desired yaw rate [rad/s]"))
_SMC, _TRJ, _NOM = SmcParams(), TrajectoryParams(), NominalParams()
_ALC, _TRN = AllocationParams(), TurningCircleParams()
_U3 = (("m/s", "m/s", "rad/s"), ("m/s^2", "m/s^2", "rad/s^2"))
_DOF = ("surge", "sway", "yaw")
PARAMETERS = (
    ("mode", "smc", "operating mode: smc | turning_circle [-]"),
    ("formulation", _SMC.formulation, "tracking formulation: ned | paper [-]"),
    *((f"lambda_{i + 1}", _SMC.lambdas[i], f"{_DOF[i]} sliding-surface slope [1/s]") for i in range(3)),
    *((f"Phi_{i + 1}", _SMC.Phis[i], f"{_DOF[i]} boundary layer thickness on s [{_U3[0][i]}]")
      for i in range(3)),
    *((f"eta_{i + 1}", _SMC.etas[i], f"{_DOF[i]} reaching rate eta [{_U3[1][i]}]") for i in range(3)),
    *((f"F_{i + 1}", _SMC.Fs[i], f"{_DOF[i]} model-uncertainty bound F [{_U3[1][i]}]") for i in range(3)),
    ("x_start", _TRJ.x_start, "north position of the track start [m]"),
    ("y_line", _TRJ.y_line, "east position of the track start (line offset) [m]"),
    ("psi_line", _TRJ.psi_line, "direction of the track line [rad]"),
    ("u_peak", _TRJ.u_peak, "peak speed of the profile [m/s]"),
    ("t_start", _TRJ.t_start, "start time of the speed profile [s]"),
    ("t_accel", _TRJ.t_accel, "acceleration duration [s]"),
    ("t_hold", _TRJ.t_hold, "constant-speed duration [s]"),
    ("t_decel", _TRJ.t_decel, "deceleration duration [s]"),
    ("t_total", _TRJ.t_total, "total profile duration = t_accel + t_hold + t_decel [s]"),
    ("m", _NOM.m, "nominal mass [kg]"),
    ("k_zz", _NOM.k_zz, "nominal yaw radius of gyration [m]"),
    ("A11", _NOM.A11, "nominal surge added mass [kg]"),
    ("A22", _NOM.A22, "nominal sway added mass [kg]"),
    ("A66", _NOM.A66, "nominal yaw added inertia [kg m^2]"),
    ("A26", _NOM.A26, "nominal sway-yaw added mass coupling [kg m]"),
    ("b_u", _NOM.b_u, "nominal surge damping rate [1/s]"),
    ("b_v", _NOM.b_v, "nominal sway damping rate [1/s]"),
    ("b_r", _NOM.b_r, "nominal yaw damping rate [1/s]"),
    ("x_thruster", _ALC.x_thruster, "bow thruster position x [m]"),
    ("x_rudder", _ALC.x_rudder, "rudder centre of pressure x [m]"),
    ("drag_factor", _ALC.drag_factor, "rudder drag estimate / |lift| added to the thrust [-]"),
    ("F_th_fixed", _TRN.F_th_fixed, "turning_circle: fixed thrust command [N]"),
    ("delta_turn", _TRN.delta_turn, "turning_circle: rudder angle after t_turn [rad]"),
    ("t_turn", _TRN.t_turn, "turning_circle: time of the rudder step [s]"),
)


class Controller(ShipSlave):
    """Sliding-mode track-keeping controller / turning-circle command generator."""

    direct_feedthrough = True
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=100.0, step_size=0.05)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.author = "shipfmu"
        self.description = "Sliding-mode track keeping (Khaled & Chalhoub 2010, section 3)"
        self.declare_table("input", INPUTS)
        self.declare_table("output", OUTPUTS)
        self.declare_table("parameter", PARAMETERS)

    def _params(self) -> ControllerParams:
        g = lambda *names: tuple(float(getattr(self, n)) for n in names)  # noqa: E731
        smc = SmcParams(lambdas=g("lambda_1", "lambda_2", "lambda_3"), Phis=g("Phi_1", "Phi_2", "Phi_3"),
                        etas=g("eta_1", "eta_2", "eta_3"), Fs=g("F_1", "F_2", "F_3"),
                        formulation=self.formulation)
        pick = lambda cls: cls(**{f: float(getattr(self, f)) for f in cls.__dataclass_fields__})  # noqa: E731
        return ControllerParams(mode=self.mode, smc=smc, trajectory=pick(TrajectoryParams),
                                nominal=pick(NominalParams), allocation=pick(AllocationParams),
                                turning=pick(TurningCircleParams))

    def _pose_nu(self):
        return (self.x, self.y, self.psi), (self.u, self.v, self.r)

    def setup_model(self) -> None:
        self.model = ControllerCore(self._params())
        self._checked_h = None

    def start_state(self) -> None:
        """The integral states start at the measured pose (paper: e(0) = (1, -1, 0) m, m, rad)."""
        self.model.reset(*self._pose_nu())

    def advance(self, t: float, h: float) -> None:
        if h != self._checked_h:
            self._check_step(h)
        self.model.advance(h, self._pose_nu()[1])

    def _check_step(self, h: float) -> None:
        """Warn once per step size if k_i h / Phi_i > 1: the sampled boundary layer then overshoots
        (unstable above 2, or above 1 with a one-step delay, e.g. a Jacobi master)."""
        self._checked_h = h
        smc = self.model.params.smc
        ratio = smc.k * h / np.asarray(smc.Phis)
        if self.model.params.mode == "smc" and np.any(ratio > 1.0):
            self.log(f"{self.instance_name}: step {h:g} s gives k_i h / Phi_i = "
                     f"{np.array2string(ratio, precision=2)} > 1; the boundary layers may chatter or "
                     "diverge: use a smaller step, larger Phi_i or smaller eta_i/F_i",
                     Fmi2Status.warning)

    def compute_outputs(self, t: float) -> None:
        for name, value in self.model.outputs(t, *self._pose_nu()).items():
            setattr(self, name, value)
