"""Open-loop turning-circle command generator (paper section 4, Figure 7; ssp/turning_circle.json).

The paper keeps the propeller thrust at its maximum, 5e7 N, and puts the rudder at 0 deg during
a straight first segment and at 25 deg in the turning segment. Commands::

    F_th_cmd = F_th_fixed                         [N]
    delta_cmd = 0 for t < t_turn, delta_turn after [rad]  (positive = turn to starboard)
    F_sway_cmd = f_L_cmd = 0                      [N]

The paper does not give the time of the rudder step; t_turn (default 50 s) is ours and leaves
the barge time to gather speed. No FMI imports.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from fmus.common.params import require_finite, require_nonnegative, require_range

from .allocation import Commands


@dataclass(frozen=True)
class TurningCircleParams:
    """Fixed thrust and rudder step of the open-loop manoeuvre."""

    F_th_fixed: float = 5.0e7               #: propeller thrust command [N] (paper maximum)
    delta_turn: float = math.radians(25.0)  #: rudder angle after the step [rad] (+ = starboard turn)
    t_turn: float = 50.0                    #: time of the rudder step [s]

    def __post_init__(self):
        require_finite("F_th_fixed", self.F_th_fixed, "N")
        require_range("delta_turn", self.delta_turn, -0.5 * math.pi, 0.5 * math.pi, unit="rad")
        require_nonnegative("t_turn", self.t_turn, "s")


def turning_commands(par: TurningCircleParams, t: float):
    """Commands (F_th, F_sway, f_L) [N] and the rudder angle delta_cmd [rad] at time t [s]."""
    # t = t0 + k h is computed, so allow a rounding tolerance at the step instant
    delta = par.delta_turn if t >= par.t_turn - 1e-9 else 0.0
    return Commands(par.F_th_fixed, 0.0, 0.0), delta
