"""FMU state for every ShipSlave: get/set/free/serialize/deserialize of the whole internal state.

The state of a slave is every instance attribute except what is fixed at declaration (the variable
table and its caches, pythonfmu's bookkeeping): the declared variables' values, the physics object
(``self.model``: integrator state, radiation states, filters, the sea-state realization, controller
integrals), the step counter, the time and the call state. :meth:`StateMixin._get_fmu_state` takes a
deep copy, so the live instance and the saved state never share a mutable object;
:meth:`StateMixin._set_fmu_state` restores a deep copy, so one saved state can be restored many times.
Serialized states are pickles tagged with the model name; a state of another model is refused.
Hosts use this for rollback, step rejection and model-predictive control with the hull.
"""
from __future__ import annotations

import copy
import pickle
from typing import Any, Dict

#: attributes that describe the FMU rather than its state (set once when the variables are declared)
STATIC = frozenset({
    "vars", "log_queue", "instance_name", "resources", "visible", "guid", "modelName", "author",
    "description", "license", "copyright", "version", "default_experiment",
    "_inputs", "_outputs", "_parameters", "_parameter_vrs", "_real_attr", "_real_getters",
    "_real_setters", "_real_in", "_real_out", "_by_type", "_signal", "_tunable",
})
_TAG = "shipfmu-state-1"


class StateMixin:
    """FMI 2.0 FMU state (pythonfmu calls these methods; they never raise into it)."""

    def _state_items(self) -> Dict[str, Any]:
        return {k: v for k, v in vars(self).items() if k not in STATIC}

    def _get_fmu_state(self) -> Dict[str, Any]:
        try:
            return {"tag": _TAG, "model": type(self).__name__, "attrs": copy.deepcopy(self._state_items())}
        except Exception as exc:  # noqa: BLE001 - answered with fmi2Error, never raised into pythonfmu
            self._call_error(f"fmi2GetFMUstate: the state could not be copied: {type(exc).__name__}: {exc}")
            return {"tag": "invalid", "reason": str(exc)}

    def _set_fmu_state(self, state: Dict[str, Any]) -> None:
        reason = _refusal(state, type(self).__name__)
        if reason is not None:
            self._call_error(f"fmi2SetFMUstate: {reason}")
            return
        for name, value in copy.deepcopy(state["attrs"]).items():
            setattr(self, name, value)

    @staticmethod
    def _fmu_state_to_bytes(state: Dict[str, Any]) -> bytes:
        try:
            return pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # noqa: BLE001 - an invalid state serializes to an invalid state
            return pickle.dumps({"tag": "invalid", "reason": f"not serializable: {exc}"})

    @staticmethod
    def _fmu_state_from_bytes(data: bytes) -> Dict[str, Any]:
        try:
            state = pickle.loads(data)
        except Exception as exc:  # noqa: BLE001 - refused later by _set_fmu_state with the reason
            return {"tag": "invalid", "reason": f"bytes are not a serialized FMU state ({type(exc).__name__})"}
        return state if isinstance(state, dict) else {"tag": "invalid", "reason": "not a state"}


def _refusal(state: Any, model: str):
    """Why ``state`` cannot be restored into a ``model`` instance, or None."""
    if not isinstance(state, dict) or state.get("tag") != _TAG:
        reason = state.get("reason") if isinstance(state, dict) else None
        return f"not a valid FMU state of this model{f' ({reason})' if reason else ''}"
    if state.get("model") != model:
        return f"the state belongs to model {state.get('model')!r}, not {model!r}"
    return None
