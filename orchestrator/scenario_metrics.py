"""Metrics of one finished run, chosen by its scenario (used by the report and by campaigns).

``scenario_metrics(out_dir)`` reads ``results.csv`` and ``run.json`` of a run and returns a flat
dict of numbers (None where undefined):

* turning circle (controller mode "turning_circle"): advance, transfer, tactical_diameter,
  DT_prime, lateral_drift, steady_diameter, plus the approach speed ``u_approach`` [m/s];
* track keeping: t_converge = the later of (a) the first time after which |e_y| <= Phi_2 and
  |e_psi| <= Phi_3 hold to the end and (b) the first time |e_x| <= Phi_1 (the surge error may leave
  its band later, while the torque is limited: paper Figure 10); rms_e_* / max_e_* for x, y, psi
  after (a); torque_saturated_fraction;
* 6-DOF runs also rms_z, rms_phi, rms_theta (after the first 10 s transient) [m, rad].
"""
from __future__ import annotations

from typing import Dict, Optional

import numpy as np

from orchestrator.metrics import tracking_metrics, turning_circle_metrics
from orchestrator.plots import read_results, scenario_info

#: boundary layers of the paper (0.1 m, 0.1 m, 0.01 rad) when the run does not override them
DEFAULT_PHI = (0.1, 0.1, 0.01)
TRANSIENT = 10.0   #: seconds excluded from the heave/pitch/roll statistics [s]


def _turning(d, ctrl) -> Dict[str, Optional[float]]:
    t_turn = float(ctrl.get("t_turn", 0.0))
    delta = float(ctrl.get("delta_turn", np.radians(25.0)))
    m = turning_circle_metrics(d["time"], d["hull.x"], d["hull.y"], d["hull.psi"], t_turn, delta)
    m["u_approach"] = float(np.interp(t_turn, d["time"], d["hull.u"]))
    return m


def _tracking(d, ctrl) -> Dict[str, Optional[float]]:
    phi = [float(ctrl.get(f"Phi_{i + 1}", DEFAULT_PHI[i])) for i in range(3)]
    errors = {"x": d["controller.e_x"], "y": d["controller.e_y"], "psi": d["controller.e_psi"]}
    sat = d.get("propulsion.sat_torque")
    m = tracking_metrics(d["time"], errors, {"y": phi[1], "psi": phi[2]}, sat)
    inside_x = np.nonzero(np.abs(errors["x"]) <= phi[0])[0]
    t_x = float(d["time"][inside_x[0]]) if inside_x.size else None
    m["t_x_inside"] = t_x
    if m["t_converge"] is not None and t_x is not None:
        m["t_converge"] = max(m["t_converge"], t_x)
    return m


def _motions(d) -> Dict[str, Optional[float]]:
    late = d["time"] >= d["time"][0] + TRANSIENT
    out: Dict[str, Optional[float]] = {}
    for key in ("z", "phi", "theta"):
        col = d.get(f"hull.{key}")
        out[f"rms_{key}"] = float(np.sqrt(np.mean(col[late] ** 2))) if col is not None and late.any() else None
    return out


def scenario_metrics(out_dir) -> Dict[str, Optional[float]]:
    """Flat dict of the run's metrics (see the module docstring)."""
    d = read_results(out_dir)
    if d["time"].size < 2:
        return {}
    info = scenario_info(out_dir)
    if info["kind"] == "turning_circle":
        m = _turning(d, info["controller"])
    elif "controller.e_x" in d:
        m = _tracking(d, info["controller"])
    else:
        m = {}
    if info["dof"] == 6:
        m.update(_motions(d))
    return m
