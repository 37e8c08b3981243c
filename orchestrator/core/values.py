"""Typed values for FMU variables: JSON values and ``--set`` strings checked against FMI types."""
from __future__ import annotations

import math
from typing import Any

from orchestrator.core.errors import BadInput
from orchestrator.core.model import Variable

_TRUE = {"true", "1", "yes", "on"}
_FALSE = {"false", "0", "no", "off"}


def coerce(var: Variable, value: Any, where: str) -> Any:
    """Return ``value`` as the Python type of ``var`` (float, int, bool, str) or raise BadInput.

    Strings (from the command line) are parsed for Real/Integer/Boolean variables.
    ``where`` prefixes the message (file and entry).
    """
    if isinstance(value, str) and var.type != "String":
        return _parse(var, value, where)
    ok = {
        "Real": isinstance(value, (int, float)) and not isinstance(value, bool),
        "Integer": (isinstance(value, int) and not isinstance(value, bool)) or
                   (isinstance(value, float) and value.is_integer()),
        "Boolean": isinstance(value, bool),
        "String": isinstance(value, str),
    }[var.type]
    if not ok:
        raise BadInput(f"{where}: {var.name} is {var.type}, got {type(value).__name__} {value!r}")
    if var.type == "Real":
        value = float(value)
        if not math.isfinite(value):
            raise BadInput(f"{where}: {var.name} = {value!r} is not finite")
        return value
    if var.type == "Integer":
        return int(value)
    return value


def _parse(var: Variable, text: str, where: str) -> Any:
    s = text.strip()
    try:
        if var.type == "Real":
            return coerce(var, float(s), where)
        if var.type == "Integer":
            return int(s)
    except ValueError:
        raise BadInput(f"{where}: {var.name} is {var.type}, got {text!r}") from None
    low = s.lower()
    if low in _TRUE:
        return True
    if low in _FALSE:
        return False
    raise BadInput(f"{where}: {var.name} is Boolean, got {text!r} (use true/false)")
