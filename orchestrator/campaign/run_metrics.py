"""The metrics of one run, picked from the scenario (uses the pure functions of orchestrator.metrics).

Scenario, from the system: a ``controller`` instance in mode ``turning_circle`` -> turning circle
(:func:`~orchestrator.metrics.turning_circle_metrics` with the controller's ``t_turn`` and
``delta_turn``); any other ``controller`` -> track keeping
(:func:`~orchestrator.metrics.tracking_metrics` on ``e_x, e_y, e_psi``, convergence bands
``|e_y| <= Phi_2`` and ``|e_psi| <= Phi_3`` as in the scenario plots, torque flag
``propulsion.sat_torque``); no controller -> no scenario metrics. Parameters are the run's
(wiring file plus overrides) or, when not set, the FMU's start values.

Besides the scenario metrics a campaign may ask for column statistics ``stat(instance.variable)``,
``stat`` one of final, min, max, maxabs, mean, rms over the whole recorded run.
"""
from __future__ import annotations

import re
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from ..errors import BadInput
from ..metrics import tracking_metrics, turning_circle_metrics
from ..system import System

TURNING: Dict[str, str] = {"advance": "m", "transfer": "m", "tactical_diameter": "m", "DT_prime": "-",
                           "lateral_drift": "m", "steady_diameter": "m", "t90": "s", "t180": "s"}
TRACKING: Dict[str, str] = {"t_converge": "s", "rms_e_x": "m", "max_e_x": "m", "rms_e_y": "m",
                            "max_e_y": "m", "rms_e_psi": "rad", "max_e_psi": "rad",
                            "torque_saturated_fraction": "-"}
DEFAULTS = {"turning_circle": ("advance", "transfer", "tactical_diameter", "DT_prime", "lateral_drift"),
            "track": tuple(TRACKING)}
STAT = re.compile(r"^(final|min|max|maxabs|mean|rms)\(([A-Za-z_]\w*)\.([A-Za-z_]\w*)\)$")
_STATS = {"final": lambda a: a[-1], "min": np.min, "max": np.max, "maxabs": lambda a: np.max(np.abs(a)),
          "mean": np.mean, "rms": lambda a: np.sqrt(np.mean(a ** 2))}
_NEEDS = {"turning_circle": ("hull.x", "hull.y", "hull.psi"),
          "track": ("controller.e_x", "controller.e_y", "controller.e_psi")}


def scenario(system: System) -> Optional[str]:
    """"turning_circle", "track" or None (see the module docstring)."""
    ctrl = system.components.get("controller")
    if ctrl is None:
        return None
    return "turning_circle" if ctrl.parameters.get("mode") == "turning_circle" else "track"


def parameter(system: System, inst: str, var: str, default: float) -> float:
    """The run's value of ``inst.var`` (wiring/overrides, else the FMU start value, else default)."""
    comp = system.components[inst]
    if var in comp.parameters:
        return float(comp.parameters[var])
    v = comp.model.variables.get(var)
    try:
        return float(v.start) if v is not None and v.start is not None else default
    except (TypeError, ValueError):
        return default


def check_metrics(names: Optional[Sequence[str]], system: System, where: str) -> Tuple[str, ...]:
    """Validated metric names (default: the scenario's); BadInput names the entry."""
    kind = scenario(system)
    if names is None:
        names = DEFAULTS.get(kind, ())
    columns = set(system.columns())
    known = {"turning_circle": TURNING, "track": TRACKING}.get(kind, {})
    for i, name in enumerate(names):
        m = STAT.match(name)
        col = f"{m.group(2)}.{m.group(3)}" if m else None
        if m and col not in columns:
            raise BadInput(f"{where}: metrics[{i}]: {col} is not recorded by {system.path}")
        if not m and name not in known:
            raise BadInput(f"{where}: metrics[{i}]: unknown metric {name!r} for a "
                           f"{kind or 'system without a controller'} scenario "
                           f"(known: {', '.join(known) or 'none'}; or stat(instance.variable))")
    missing = [c for c in _NEEDS.get(kind, ()) if c not in columns]
    if any(not STAT.match(n) for n in names) and missing:
        raise BadInput(f"{where}: metrics: the scenario metrics need recorded {', '.join(missing)}")
    return tuple(names)


def metric_unit(name: str, system: System) -> str:
    m = STAT.match(name)
    if m:
        var = system.components[m.group(2)].model.variables[m.group(3)]
        return var.unit or _bracket(var.description) or "-"
    return {**TURNING, **TRACKING}.get(name, "-")


def _bracket(text: str) -> str:
    m = re.search(r"\[([^\]]*)\]\s*$", text or "")
    return m.group(1) if m else ""


def _scenario_values(system: System, d: Dict[str, np.ndarray]) -> Dict[str, Optional[float]]:
    kind = scenario(system)
    t = d["time"]
    if kind == "turning_circle":
        t_turn = parameter(system, "controller", "t_turn", 0.0)
        delta = parameter(system, "controller", "delta_turn", np.radians(25.0))
        return turning_circle_metrics(t, d["hull.x"], d["hull.y"], d["hull.psi"], t_turn, delta)
    if kind == "track":
        errors = {a: d[f"controller.e_{a}"] for a in ("x", "y", "psi")}
        bounds = {"y": parameter(system, "controller", "Phi_2", 0.1),
                  "psi": parameter(system, "controller", "Phi_3", 0.01)}
        return tracking_metrics(t, errors, bounds, d.get("propulsion.sat_torque"))
    return {}


def compute_metrics(system: System, d: Dict[str, np.ndarray], names: Sequence[str]) -> Dict[str, Optional[float]]:
    """``names`` -> value (None where undefined, e.g. no convergence) from recorded columns ``d``."""
    if d["time"].size == 0:
        return {n: None for n in names}
    wanted = [n for n in names if not STAT.match(n)]
    scen = _scenario_values(system, d) if wanted else {}
    out: Dict[str, Optional[float]] = {}
    for name in names:
        m = STAT.match(name)
        if m:
            out[name] = float(_STATS[m.group(1)](np.asarray(d[f"{m.group(2)}.{m.group(3)}"], float)))
        else:
            v = scen.get(name)
            out[name] = None if v is None else float(v)
    return out
